"""Snapshots of a saved run in the real Rerun viewer (``legsim snapshot RUN_DIR``).

A run directory holds ``recording.rrd``, ``metrics.json`` and ``signals.npz``.
:func:`telling_moment` picks the time a person would look at first, from the
metrics and the signals alone; :func:`snapshot_run` puts the viewer's time
cursor there and saves the pictures (see :mod:`legsim.viewer.snapshot`).

This module does not import MuJoCo.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from legsim.viewer.snapshot import SnapshotResult, snapshot

__all__ = ["Moment", "RunDirError", "load_run", "snapshot_run", "telling_moment"]

RELEASE_LAG_S = 0.005
"""Time after a load release at which to look [s]: the piston has started to move."""

STEP_FALLBACK_RISE_S = 0.02
"""Time after a reference step at which to look when the run has no rise time [s]."""


class RunDirError(ValueError):
    """The run directory, or a file in it, is missing or unreadable (one-line message)."""


@dataclass(frozen=True)
class Moment:
    """A time of a run worth looking at.

    Attributes:
        time_s: Simulation time [s].
        reason: Why this time, in a few words (e.g. ``"peak ground force 3857 N"``).
    """

    time_s: float
    reason: str


def _event_time(metrics: Mapping[str, Any], kind: str) -> float | None:
    """Time [s] of the first event of ``kind`` in ``metrics["events"]``, if any."""
    times = [float(e["t_s"]) for e in metrics.get("events") or () if e.get("kind") == kind]
    return min(times) if times else None


def telling_moment(metrics: Mapping[str, Any], signals: Mapping[str, np.ndarray]) -> Moment:
    """The most telling time of a run, derived from its metrics and signals.

    In order of preference:

    1. a leg run (signal ``foot_force_z`` with some contact), or a run with several feet
       (signals ``<leg>.foot.fz``, the quadruped): the time of the peak (total) ground
       reaction;
    2. a load release (event ``release``): the release time + :data:`RELEASE_LAG_S`;
    3. a reference step (event ``reference_step``): the step time + the rise time
       (``rise_time_s``, else :data:`STEP_FALLBACK_RISE_S`);
    4. otherwise the middle of the run.

    The time is clipped to the simulated span.

    Args:
        metrics: Contents of the run's ``metrics.json`` (keys used: ``events``,
            ``rise_time_s``, ``sim_time_s``); may be empty.
        signals: The run's signals (``signals.npz``) in SI units; ``t`` [s] is used if
            present; may be empty.

    Returns:
        The moment, with the reason it was chosen.

    Raises:
        RunDirError: If neither the metrics nor the signals tell how long the run was.
    """
    t = np.asarray(signals["t"], dtype=float) if "t" in signals else np.empty(0)
    if t.size:
        t0, t1 = float(t[0]), float(t[-1])
    elif metrics.get("sim_time_s") is not None:
        t0, t1 = 0.0, float(metrics["sim_time_s"])
    else:
        raise RunDirError("the run has no signals.npz time and no sim_time_s in metrics.json; "
                          "give --time")

    def clip(x: float) -> float:
        return min(max(x, t0), t1)

    force = signals.get("foot_force_z")
    feet = [k for k in signals if k.endswith(".foot.fz")]
    if force is None and feet:
        force = sum(np.asarray(signals[k], dtype=float) for k in feet)
    if force is not None and t.size and np.size(force) == t.size:
        f = np.asarray(force, dtype=float)
        if np.nanmax(f) > 0.0:
            i = int(np.nanargmax(f))
            return Moment(float(t[i]), f"peak ground force {f[i]:.0f} N")
    release = _event_time(metrics, "release")
    if release is not None:
        return Moment(clip(release + RELEASE_LAG_S),
                      f"load release at {release:g} s + {RELEASE_LAG_S * 1e3:g} ms")
    step = _event_time(metrics, "reference_step")
    if step is not None:
        rise = metrics.get("rise_time_s")
        if rise is None or not math.isfinite(float(rise)):
            rise, what = STEP_FALLBACK_RISE_S, f"{STEP_FALLBACK_RISE_S * 1e3:g} ms"
        else:
            what = f"rise time {float(rise) * 1e3:.3g} ms"
        return Moment(clip(step + float(rise)), f"reference step at {step:g} s + {what}")
    return Moment(0.5 * (t0 + t1), "middle of the run")


def load_run(run_dir: str | Path) -> tuple[Path, dict[str, Any], dict[str, np.ndarray]]:
    """Check a run directory and read what :func:`telling_moment` needs.

    Args:
        run_dir: Output directory of ``legsim run``.

    Returns:
        The recording's path, the metrics (empty if ``metrics.json`` is missing) and the
        signals (empty if ``signals.npz`` is missing).

    Raises:
        RunDirError: If the directory or its ``recording.rrd`` is missing, or a file is
            unreadable.
    """
    d = Path(run_dir)
    if not d.is_dir():
        raise RunDirError(f"no run directory at {d}; run 'legsim run SCENARIO --out {d}' first")
    rrd = d / "recording.rrd"
    if not rrd.is_file():
        raise RunDirError(f"{d} has no recording.rrd; run the scenario again without --no-rrd")
    metrics: dict[str, Any] = {}
    signals: dict[str, np.ndarray] = {}
    try:
        if (d / "metrics.json").is_file():
            metrics = json.loads((d / "metrics.json").read_text(encoding="utf-8"))
        if (d / "signals.npz").is_file():
            with np.load(d / "signals.npz") as npz:
                signals = {k: npz[k] for k in npz.files}
    except (OSError, ValueError) as e:
        raise RunDirError(f"cannot read the run in {d}: {e}") from e
    return rrd, metrics, signals


def snapshot_run(
    run_dir: str | Path,
    time_s: float | None = None,
    out_dir: str | Path | None = None,
    window_size: tuple[int, int] = (1600, 900),
    timeout_s: float = 60.0,
) -> tuple[SnapshotResult, Moment]:
    """Take pictures of a run's recording in the real Rerun viewer, headless.

    Args:
        run_dir: Output directory of ``legsim run``.
        time_s: Where to put the time cursor [s]; None: :func:`telling_moment`.
        out_dir: Folder for the pictures; None: ``run_dir/snapshots``.
        window_size: Viewer size (width, height) [px].
        timeout_s: Bound on the whole snapshot [s].

    Returns:
        What :func:`legsim.viewer.snapshot.snapshot` saved, and the moment shown.

    Raises:
        RunDirError: If the run directory or its recording is missing or unreadable.
        SnapshotError: If the viewer cannot start, the recording does not load
            in time, or a view reports an error.
    """
    rrd, metrics, signals = load_run(run_dir)
    given = None if time_s is None else Moment(float(time_s), "given")
    moment = given or telling_moment(metrics, signals)
    out = Path(run_dir) / "snapshots" if out_dir is None else Path(out_dir)
    result = snapshot(rrd, out, time_s=moment.time_s, window_size=window_size,
                      timeout_s=timeout_s)
    return result, moment
