"""Writing a run to a Rerun recording (``.rrd``), headless, in columns.

The run loop buffers every signal in numpy; this module sends each buffer to
Rerun in one `send_columns` call, logs the events as a text log and as
markers on the plots, lets the rig draw its 3D scene, and embeds a default
blueprint so the viewer opens on a useful layout.

For readability the plots show pressures in MPa, positions in mm and spool
travel in micrometres; each view's title and each series' name state the
unit. ``signals.npz`` stays in SI.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from legsim.sim.events import Event

TIMELINE = "sim_time"

_LEVEL = {"INFO": rr.TextLogLevel.INFO, "WARN": rr.TextLogLevel.WARN,
          "ERROR": rr.TextLogLevel.ERROR}


@dataclass(frozen=True)
class Series:
    """One plotted signal.

    Attributes:
        signal: Key in the signals dict.
        label: Legend label, with its unit.
        scale: Factor from SI to the plotted unit.
        color: RGB.
    """

    signal: str
    label: str
    scale: float = 1.0
    color: tuple[int, int, int] = (31, 119, 180)


@dataclass(frozen=True)
class PlotGroup:
    """One time-series view.

    Attributes:
        title: View title with its unit.
        entity: Entity path of the view's origin.
        series: The signals it shows.
        min_span: Smallest y span shown, in the plotted unit, or None: a nearly
            constant signal (the roll of a symmetric drop, 1e-13 deg) is shown over
            this span about its middle, not magnified to its round-off.
    """

    title: str
    entity: str
    series: tuple[Series, ...]
    min_span: float | None = None


SceneWriter = Callable[[rr.RecordingStream, dict[str, np.ndarray], rr.TimeColumn], None]
"""Logs a rig's 3D scene (static geometry, then time-varying columns)."""


@dataclass(frozen=True)
class RecordingLayout:
    """What a rig shows in the viewer.

    Attributes:
        plots: The time-series views, top to bottom.
        scene: Draws the 3D scene under ``/scene``.
        scene_title: Title of the 3D view.
        extra_views: More views placed under the 3D view.
        eye: Camera of the 3D view ``(position, look_target)`` [m], or None for
            the viewer's default.
        plot_columns: The plots fill a grid of this many columns, row by row
            (1: one column, top to bottom).
        plot_row_shares: Relative heights of the plot rows, or None for equal
            heights. The viewer labels a y axis only at powers of ten at least
            20 px apart, so a plot spanning e.g. -6000..6000 N needs some 250 px.
        plot_tabs: More plots in tabs beside ``plots`` (one tab per name, its
            plots top to bottom), e.g. one tab per leg; empty: no tabs.
        track: Entity the 3D camera follows (e.g. ``"/scene/trunk"`` of a walking
            robot), or None for a fixed camera.
        active_tab: The tab shown first (a name of ``plot_tabs`` or ``"main"``), or
            None for the main one.
    """

    plots: tuple[PlotGroup, ...]
    scene: SceneWriter
    scene_title: str = "3D"
    extra_views: tuple[rrb.View, ...] = field(default_factory=tuple)
    eye: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    plot_columns: int = 1
    plot_row_shares: tuple[float, ...] | None = None
    plot_tabs: tuple[tuple[str, tuple[PlotGroup, ...]], ...] = ()
    track: str | None = None
    active_tab: str | None = None

    @property
    def all_plots(self) -> tuple[PlotGroup, ...]:
        """``plots`` and every tab's plots."""
        return self.plots + tuple(g for _, gs in self.plot_tabs for g in gs)


EVENT_MARKER_GAP_S = 0.05
"""Smallest time between two event markers on a plot [s]; the event log keeps every event."""


def y_range(g: PlotGroup, signals: Mapping[str, np.ndarray]) -> tuple[float, float] | None:
    """The y range of a plot with a ``min_span`` whose data span less; else None."""
    if g.min_span is None:
        return None
    vals = [signals[s.signal] * s.scale for s in g.series if s.signal in signals]
    vals = [v[np.isfinite(v)] for v in vals]
    vals = [v for v in vals if v.size]
    if not vals:
        return None
    lo, hi = min(float(v.min()) for v in vals), max(float(v.max()) for v in vals)
    if hi - lo >= g.min_span:
        return None
    mid = 0.5 * (lo + hi)
    return mid - 0.5 * g.min_span, mid + 0.5 * g.min_span


def _plot_view(g: PlotGroup, signals: Mapping[str, np.ndarray] | None) -> rrb.TimeSeriesView:
    # Legend top right: the start of a run (drop, step, release) is what one looks at.
    r = None if signals is None else y_range(g, signals)
    return rrb.TimeSeriesView(origin=g.entity, name=g.title,
                              plot_legend=rrb.PlotLegend(corner=rrb.Corner2D.RightTop),
                              axis_y=None if r is None else rrb.ScalarAxis(range=r))


def _tab_index(layout: RecordingLayout) -> int | None:
    """Index of ``layout.active_tab`` among the tabs (``main`` first); ValueError if none."""
    if layout.active_tab is None:
        return None
    names = ["main", *(n for n, _ in layout.plot_tabs)]
    if layout.active_tab not in names:
        raise ValueError(f"active_tab {layout.active_tab!r}: not a tab ({', '.join(names)})")
    return names.index(layout.active_tab)


def blueprint(layout: RecordingLayout,
              signals: Mapping[str, np.ndarray] | None = None) -> rrb.Blueprint:
    """The default blueprint: 3D view and event log left, plots right.

    The 3D view has a light background (dark MuJoCo bodies stay visible) and the
    camera ``layout.eye``; the event log shows time, level and text (every event
    is under ``/events``, so the entity column says nothing); the plots fill
    ``layout.plot_columns`` columns with their legends in the top-right corner;
    with ``signals``, the plots with a ``min_span`` get their y range (`y_range`).
    """
    active = _tab_index(layout)
    views = [_plot_view(g, signals) for g in layout.plots]
    n = max(1, layout.plot_columns)
    rows = [views[i:i + n] for i in range(0, len(views), n)]
    right = rrb.Vertical(*[r[0] if len(r) == 1 else rrb.Horizontal(*r) for r in rows],
                         row_shares=None if layout.plot_row_shares is None
                         else list(layout.plot_row_shares))
    if layout.plot_tabs:
        right = rrb.Tabs(rrb.Vertical(right, name="main"),
                         *[rrb.Vertical(*[_plot_view(g, signals) for g in gs], name=name)
                           for name, gs in layout.plot_tabs],
                         active_tab=active)
    left = rrb.Vertical(
        rrb.Spatial3DView(
            origin="/scene", name=layout.scene_title,
            background=rrb.BackgroundKind.GradientBright,
            eye_controls=None if layout.eye is None else rrb.EyeControls3D(
                kind=rrb.Eye3DKind.Orbital, position=layout.eye[0], look_target=layout.eye[1],
                eye_up=(0.0, 0.0, 1.0), tracking_entity=layout.track),
        ),
        *layout.extra_views,
        rrb.TextLogView(
            origin="/events", name="Events",
            columns=rrb.TextLogColumns(
                timeline_columns=[TIMELINE],
                text_log_columns=["LogLevel", "Body"]),
        ),
        row_shares=[2, *([1] * len(layout.extra_views)), 1],
    )
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[2, 3]),
        rrb.TimePanel(state="collapsed"),
        collapse_panels=True,
    )


def marker_times(times: np.ndarray, gap: float = EVENT_MARKER_GAP_S) -> np.ndarray:
    """The event times that get a marker on the plots: each at least ``gap`` after the last.

    Contact chatter logs dozens of events within milliseconds; one marker per burst
    keeps the curves readable.

    Args:
        times: Sorted event times [s].
        gap: Smallest time between two markers [s].

    Returns:
        The kept times [s], a subset of ``times`` starting with the first.
    """
    kept: list[float] = []
    for t in times:
        if not kept or t - kept[-1] >= gap:
            kept.append(float(t))
    return np.array(kept)


def _log_events(rec: rr.RecordingStream, events: Sequence[Event], layout: RecordingLayout,
                signals: dict[str, np.ndarray]) -> None:
    if not events:
        return
    ev = sorted(events, key=lambda e: e.t)
    te = np.array([e.t for e in ev])
    rec.send_columns(
        "events",
        indexes=[rr.TimeColumn(TIMELINE, duration=te)],
        columns=rr.TextLog.columns(text=[f"{e.kind}: {e.text}" for e in ev],
                                   level=[_LEVEL.get(e.level, rr.TextLogLevel.INFO) for e in ev]),
    )
    t = signals["t"]
    if not t.size:  # a run stopped before its first sample: the log only, no plot to mark
        return
    tm = marker_times(te)
    for g in layout.all_plots:
        first = g.series[0]
        y = np.interp(tm, t, signals[first.signal]) * first.scale
        path = f"{g.entity}/events"
        rec.log(path, rr.SeriesPoints(names="events", colors=[(214, 39, 40)],
                                      marker_sizes=4.0, markers="diamond"), static=True)
        rec.send_columns(path, indexes=[rr.TimeColumn(TIMELINE, duration=tm)],
                         columns=rr.Scalars.columns(scalars=y))


def write_recording(
    path: Path,
    signals: dict[str, np.ndarray],
    events: Sequence[Event],
    layout: RecordingLayout,
    application_id: str = "legsim",
) -> None:
    """Write ``signals`` and ``events`` to ``path`` (whole or not at all).

    The file is written under a temporary name in the same folder and renamed
    when complete.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    rec = rr.RecordingStream(application_id, recording_id=str(uuid.uuid4()))
    try:
        rec.save(str(tmp), default_blueprint=blueprint(layout, signals))
        t = signals["t"]
        if t.size:
            times = rr.TimeColumn(TIMELINE, duration=t)
            for g in layout.all_plots:
                for s in g.series:
                    entity = f"{g.entity}/{s.signal.replace('.', '_')}"
                    rec.log(entity, rr.SeriesLines(names=s.label, colors=[s.color]),
                            static=True)
                    values = signals[s.signal] * s.scale
                    rec.send_columns(entity, indexes=[times],
                                     columns=rr.Scalars.columns(scalars=values))
            layout.scene(rec, signals, times)
        _log_events(rec, events, layout, signals)
        rec.flush()
        rec.disconnect()
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
