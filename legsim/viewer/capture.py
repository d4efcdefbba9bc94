"""The capture of pictures from a running headless viewer, through its client API.

``rerun.experimental.ViewerClient`` polls the viewer until the recording and its blueprint
views are loaded, puts the time cursor where asked (paused), paints the whole viewer until the
picture is steady, takes each visible view, and reads back each view's reports.
"""

from __future__ import annotations

import logging
import re
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from legsim.viewer.errors import SnapshotError, one_line
from legsim.viewer.pictures import decode_png
from legsim.viewer.viewer_process import POLL_S, QUIET_TARGETS, start_failure

if TYPE_CHECKING:
    from rerun.experimental import Recording, ViewerClient, ViewerState, ViewReport

__all__ = ["TOAST_FADE_S", "Capture", "capture", "slugify", "view_names", "wait_loaded"]

_log = logging.getLogger(__name__)

TOAST_FADE_S = 4.0
"""Painting time [s] after which a viewer notification has surely faded.

Measured on llvmpipe: a start-up notification was gone 0.6-2.9 s after the first frame had been
painted. Only used when the viewer logged something despite
:data:`legsim.viewer.viewer_process.VIEWER_RUST_LOG`.
"""


@dataclass(frozen=True)
class Capture:
    """What one viewer run saved and read back.

    Attributes:
        viewer_png: Picture of the whole viewer.
        view_pngs: Unique view name -> picture of that view (visible views only).
        reports: Unique view name -> the view's reports as ``"severity: summary (details)"``.
        time_s: Where the cursor stood [s] (sequence number on a sequence timeline), or None.
        errors: (view name, report) of every report of severity ``error``, in view order.
    """

    viewer_png: Path
    view_pngs: dict[str, Path]
    reports: dict[str, list[str]]
    time_s: float | None
    errors: list[tuple[str, ViewReport]]


def slugify(name: str) -> str:
    """Turn a view name into a file-name-safe slug.

    Lower case; every run of characters other than ASCII letters and digits becomes one ``_``;
    no ``_`` at either end. A name with nothing left becomes ``"view"``.

    Args:
        name: View name, e.g. ``"HDU p_1 [bar]"``.

    Returns:
        The slug, e.g. ``"hdu_p_1_bar"``.
    """
    slug = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")
    return slug or "view"


def _recording(state: ViewerState) -> Recording | None:
    """The active recording in a ``ViewerState`` (or the first one), if any."""
    recordings = [r for r in state.recordings if r.store_id.startswith("Recording:")]
    for rec in recordings:
        if rec.store_id == state.active_recording:
            return rec
    return recordings[0] if recordings else None


def _loaded(
    state: ViewerState, views: tuple[str, ...], last_views: tuple[str, ...] | None
) -> str | None:
    """None if the recording and its views (ids ``views``) are loaded, else what is missing."""
    rec = _recording(state)
    if state.loading:
        return "still loading: " + one_line(state.loading[0].status, 120)
    if rec is None or not rec.timelines:
        return "no recording with data yet"
    if not views:
        return "no views yet"
    if views == last_views:
        return None
    return "views still changing"


def wait_loaded(
    port: int,
    proc: subprocess.Popen[bytes],
    rrd_path: Path,
    log_path: Path,
    deadline: float,
    timeout_s: float,
) -> tuple[ViewerClient, ViewerState]:
    """Connect to the viewer and poll it until the recording and its blueprint views are loaded.

    Loaded means: nothing left in ``state.loading``, a recording with timelines, at least one
    view, and the same set of views in two polls in a row (so the default blueprint has
    replaced any heuristic views).

    Returns:
        The connected client and the last ``ViewerState``.
    """
    from rerun.experimental import ViewerClient

    client: ViewerClient | None = None
    last_views: tuple[str, ...] | None = None
    what = "viewer did not answer"
    while True:
        if proc.poll() is not None:
            raise start_failure(proc, log_path)
        try:
            if client is None:  # raises ConnectionError until the viewer listens
                client = ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
            state = client.get_state()
        except Exception as err:  # not up yet; the API raises RuntimeError & co.
            what = f"viewer did not answer ({one_line(str(err), 120)})"
        else:
            views = tuple(v.view_id for v in state.views)
            missing = _loaded(state, views, last_views)
            if missing is None:
                return client, state
            what = missing
            last_views = views if views else None
        if time.monotonic() > deadline:
            raise SnapshotError(
                f"recording {rrd_path} did not load within {timeout_s:g} s ({what}); "
                "raise timeout_s or check the file with 'rerun rrd verify'"
            )
        time.sleep(POLL_S)


def _move_cursor(client: ViewerClient, timeline: str, kind: str, time_s: float) -> int:
    """Ask for the cursor at ``time_s`` on a timeline of ``kind``; return the target [ns or seq]."""
    if kind == "sequence":
        target = int(round(time_s))
        client.set_time(timeline, sequence=target, play_state="paused")
    elif kind == "timestamp":
        target = round(time_s * 1e9)
        client.set_time(timeline, timestamp=float(time_s), play_state="paused")
    else:
        target = round(time_s * 1e9)
        client.set_time(timeline, duration=float(time_s), play_state="paused")
    return target


def _set_cursor(
    client: ViewerClient,
    state: ViewerState,
    rrd_path: Path,
    timeline: str,
    time_s: float,
    deadline: float,
    timeout_s: float,
) -> None:
    """Put the time cursor at ``time_s`` on ``timeline``, paused; wait until it stands there."""
    rec = _recording(state)
    kinds = {tl.name: tl.time_type for tl in rec.timelines}
    if timeline not in kinds:
        raise SnapshotError(
            f"timeline '{timeline}' is not in recording {rrd_path}; it has: "
            f"{', '.join(sorted(kinds))}"
        )
    kind = kinds[timeline]
    target = _move_cursor(client, timeline, kind, time_s)
    tolerance = 0 if kind == "sequence" else 1_000  # [ns]
    while True:
        rec = _recording(client.get_state())
        now = None if rec is None else rec.current_time
        on = rec is not None and rec.current_timeline == timeline
        if on and now is not None and abs(now - target) <= tolerance:
            return
        if time.monotonic() > deadline:
            raise SnapshotError(
                f"time cursor did not reach {time_s:g} on '{timeline}' within {timeout_s:g} s "
                f"(it is at {now} on '{None if rec is None else rec.current_timeline}')"
            )
        time.sleep(POLL_S)


def _cursor_seconds(state: ViewerState) -> float | None:
    """Where the cursor stands [s] (a sequence number on a sequence timeline), if anywhere."""
    rec = _recording(state)
    if rec is None or rec.current_time is None:
        return None
    kinds = {tl.name: tl.time_type for tl in rec.timelines}
    if kinds.get(rec.current_timeline) == "sequence":
        return float(rec.current_time)
    return rec.current_time / 1e9


def _settled_frame(client: ViewerClient, deadline: float, timeout_s: float) -> bytes:
    """Paint the whole viewer until two frames in a row are identical, and return the last.

    The viewer paints only when asked (headless), so this also drives its animations: the 3D
    camera easing onto the scene after the first frame, and the fade of any notification. A
    notification stands still while shown, so if the viewer logged anything (each log message
    is a notification), frames must also keep coming for :data:`TOAST_FADE_S` after it.
    """
    previous: np.ndarray | None = None
    frames = 0
    last_seq = -1  # the log buffer is bounded, so count by sequence number, not by length
    toast_clear_at = 0.0
    while True:
        png = client.take_screenshot()
        now = time.monotonic()
        logs = client.get_logs(after_sequence=last_seq if last_seq >= 0 else None)
        if logs:
            last_seq = max(e.sequence for e in logs)
        logs = [e for e in logs if not e.target.startswith(QUIET_TARGETS)]
        if logs:
            toast_clear_at = now + TOAST_FADE_S
            _log.debug("viewer logged: %s", "; ".join(e.message for e in logs[-3:]))
        frame = decode_png(png)
        if (
            previous is not None
            and frame.shape == previous.shape
            and np.array_equal(frame, previous)
            and now >= toast_clear_at
        ):
            return png
        previous = frame
        frames += 1
        if now > deadline:
            why = "the last two frames differed" if frames > 1 else "only one frame painted"
            raise SnapshotError(
                f"viewer picture did not settle within {timeout_s:g} s ({why}); raise timeout_s"
            )


def view_names(views: list) -> dict[str, str]:
    """Unique name of every view, by view id: a repeated name becomes ``"Name #2"``, ``#3``...

    Args:
        views: The ``ViewerState.views`` (each with ``view_id`` and ``name``), hidden ones too.

    Returns:
        View id -> unique name, in view order; a view without a name is ``"view"``.
    """
    keys: dict[str, str] = {}
    for view in views:
        key = view.name or "view"
        n = 2
        while key in keys.values():
            key = f"{view.name or 'view'} #{n}"
            n += 1
        keys[view.view_id] = key
    return keys


def _take_views(
    client: ViewerClient, views: list, keys: dict[str, str], out: Path
) -> dict[str, Path]:
    """Save ``out/view_<slug>.png`` for every visible view; a repeated slug gets ``_2``, ..."""
    view_pngs: dict[str, Path] = {}
    slugs: set[str] = set()
    for view in views:
        if not view.visible:
            continue
        key = keys[view.view_id]
        t_shot = time.monotonic()
        try:
            png = client.take_screenshot(view.view_id)
        except Exception as e:  # a view in a tab that is not shown (a quadruped leg's) has no
            if "not found" not in str(e).lower():  # pixels: the viewer says it is not found
                raise
            _log.info("view %r: not on screen (a hidden tab), skipped", key)
            continue
        slug = base = slugify(key)
        n = 2
        while slug in slugs:
            slug = f"{base}_{n}"
            n += 1
        slugs.add(slug)
        path = out / f"view_{slug}.png"
        path.write_bytes(png)
        view_pngs[key] = path
        _log.info("view %r: %.2f s", key, time.monotonic() - t_shot)
    return view_pngs


def _report_text(report: ViewReport) -> str:
    """One ``ViewReport`` as ``"severity: summary (details)"``."""
    text = f"{report.severity}: {one_line(report.summary)}"
    if report.details:
        text += f" ({one_line(report.details)})"
    return text


def capture(
    client: ViewerClient,
    state: ViewerState,
    out: Path,
    rrd_path: Path,
    time_s: float | None,
    timeline: str,
    deadline: float,
    timeout_s: float,
) -> Capture:
    """Move the cursor, save the steady whole-viewer picture and every view, read the reports.

    Args:
        client: Client connected to a viewer that has loaded the recording.
        state: The viewer's state once loaded (its views are the ones pictured).
        out: Folder of the pictures (``viewer.png``, ``view_<slug>.png``).
        rrd_path: The recording, for error messages.
        time_s: Cursor time on ``timeline`` [s]; None pauses the cursor where it is.
        timeline: Timeline to move the cursor on.
        deadline: ``time.monotonic()`` past which to give up [s].
        timeout_s: The whole snapshot's bound, for error messages [s].

    Returns:
        The pictures, the reports and the cursor time read back, and the error reports.
    """
    if time_s is not None:
        _set_cursor(client, state, rrd_path, timeline, time_s, deadline, timeout_s)
    else:  # a file opens playing: stop the cursor where it is, or the picture never settles
        client.set_time(play_state="paused")
    t_settle = time.monotonic()
    viewer_png = out / "viewer.png"
    viewer_png.write_bytes(_settled_frame(client, deadline, timeout_s))
    _log.info("viewer picture steady after %.2f s", time.monotonic() - t_settle)
    keys = view_names(state.views)
    view_pngs = _take_views(client, state.views, keys, out)
    final = client.get_state()
    reports = {
        keys.get(v.view_id, v.name): [_report_text(r) for r in v.reports] for v in final.views
    }
    errors = [
        (keys.get(v.view_id, v.name), r)
        for v in final.views
        for r in v.reports
        if r.severity == "error"
    ]
    return Capture(viewer_png, view_pngs, reports, _cursor_seconds(final), errors)
