"""Metrics of the force school's bench experiments and the limit-cycle rule on every bench run.

Added to ``metrics.json`` by `legsim.rigs.bench.metrics.bench_metrics`:

* ``oscillation_*`` and ``limit_cycle`` (every run): `legsim.analysis.limit_cycle`,
  on the tested piston's velocity and the load-cell force, with the run's inputs
  (`excitation`) taken out; null where the run has no quiet window.
* Force-school modes (``Mode.reference = "force"``), with ``F_d`` the
  desired force and ``F`` the load cell:

  - ``force_error_rms_N``, ``force_error_max_N``: ``F - F_d`` from
    `SETTLE_S` after the last input change (a force step, the start of a
    sine or of an imposed motion) to the end;
  - a force step: ``force_rise_time_s`` (10-90 %), ``force_overshoot``
    (fraction of the step) and ``force_step_error_N`` (mean ``|F - F_d|``
    over the last 10 % of the run);
  - a sine force reference: ``force_gain`` and ``force_phase_deg``, the
    first harmonic of ``F`` over that of ``F_d`` at its frequency, over
    whole periods from one period (at least `SETTLE_S`) after its start,
    the harmonics of an imposed motion fitted out.
* An imposed motion (``load.source = "position"``, ``load.motion_amplitude``
  > 0), any mode: the rendered impedance ``F / (x_r - x_p)`` at the motion's
  frequency, ``impedance_magnitude_N_per_m`` and ``impedance_phase_deg``,
  over whole periods from one period (at least `SETTLE_S`) after its start.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from controllers.modes import MODES
from legsim.analysis.frequency import response
from legsim.analysis.limit_cycle import HARMONICS, RANDOM_FACTOR, oscillation
from legsim.analysis.signals import step_metrics, whole_cycles
from legsim.config.record import Config
from legsim.inputs.loads import read_table

SETTLE_S = 0.2
"""Time left for the transient of an input change before a window opens [s]."""


def tracks_force(cfg: Config) -> bool:
    """The run's mode is one of the force school's."""
    return MODES[cfg["controller.mode"]].reference == "force"


def motion(cfg: Config) -> float:
    """Frequency of the imposed motion [Hz], 0 without one."""
    moving = cfg["load.source"] == "position" and cfg["load.motion_amplitude"] > 0.0
    return cfg["load.motion_frequency"] if moving else 0.0


def excitation(cfg: Config) -> tuple[float, list[float], float]:
    """The run's inputs: last aperiodic change [s], periodic frequencies [Hz], random band [Hz]."""
    changes, drives, below = [0.0], [], 0.0
    if cfg["reference.kind"] == "step":
        changes.append(cfg["reference.time"])
    if cfg["reference.kind"] == "sine":
        changes.append(cfg["reference.time"] + cfg["reference.cycles"] / cfg["reference.frequency"])
    kind, t0 = cfg["load.kind"], cfg["load.time"]
    if kind in ("step", "sine", "random"):
        changes.append(t0)
    if kind == "ramp":
        changes.append(t0 + cfg["load.ramp_time"])
        changes.append(max(cfg["load.release_time"], 0.0))
    if kind == "sine":
        drives.append(cfg["load.frequency"])
    if kind == "random":
        below = RANDOM_FACTOR * cfg["load.bandwidth"]
    if kind == "table":
        changes.append(float(read_table(Path(cfg["load.file"]))[0][-1]))
    if motion(cfg):
        changes.append(t0)
        drives.append(motion(cfg))
    if tracks_force(cfg) and cfg["reference.force_kind"] != "constant":
        changes.append(cfg["reference.force_time"])
        if cfg["reference.force_kind"] == "sine":
            drives.append(cfg["reference.force_frequency"])
    return max(changes), drives, below


def oscillation_metrics(cfg: Config, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """``oscillation_*`` and ``limit_cycle`` of the tested piston (the module docstring)."""
    quiet, drives, below = excitation(cfg)
    o = oscillation(s["t"], s["v_p"], s["F"], quiet, drives, below)
    names = ("limit_cycle", "oscillation_peak_m_per_s", "oscillation_force_peak_N",
             "oscillation_decay_ratio", "oscillation_frequency_hz")
    if not o.evaluated:  # no quiet window: null, not a number
        return dict.fromkeys(names)
    return dict(zip(names, (o.limit_cycle, o.peak, o.force_peak, o.decay_ratio,
                            o.frequency_hz), strict=True))


def _sine_window(t: np.ndarray, start: float, f: float) -> np.ndarray | None:
    """Whole periods from one period (at least `SETTLE_S`) after ``start``; None if none fit."""
    t0 = start + max(1.0 / f, SETTLE_S)
    return whole_cycles(t, t0, f) if t[-1] - t0 >= 1.0 / f else None


def _nuisance(f: float) -> list[float]:
    """The harmonics of a periodic input at ``f`` [Hz] (none for 0)."""
    return [k * f for k in range(1, HARMONICS + 1)] if f > 0.0 else []


def force_metrics(cfg: Config, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """The force-tracking figures of a force-school run (the module docstring)."""
    out: dict[str, Any] = {}
    t, F, Fd = s["t"], s["F"], s["F_d"]
    kind, tf = cfg["reference.force_kind"], cfg["reference.force_time"]
    starts = [0.0, tf if kind != "constant" else 0.0, cfg["load.time"] if motion(cfg) else 0.0]
    w = t >= max(starts) + SETTLE_S
    if w.sum() > 1:
        e = F[w] - Fd[w]
        out["force_error_rms_N"] = float(np.sqrt(np.mean(e**2)))
        out["force_error_max_N"] = float(np.max(np.abs(e)))
    f0, a = cfg["reference.force_initial"], cfg["reference.force_amplitude"]
    if kind == "step" and a != 0.0:
        m = step_metrics(t, F, np.zeros_like(F), f0, f0 + a, tf)
        out.update(force_rise_time_s=m.rise_time_s, force_overshoot=m.overshoot,
                   force_step_error_N=m.steady_state_error_m)
    if kind == "sine":
        f = cfg["reference.force_frequency"]
        m = _sine_window(t, tf, f)
        if m is not None:
            h = response(t[m], F[m], Fd[m], f, _nuisance(motion(cfg)))
            out["force_gain"] = abs(h)
            out["force_phase_deg"] = math.degrees(math.atan2(h.imag, h.real))
    return out


def impedance_metrics(cfg: Config, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """The rendered impedance ``F / (x_r - x_p)`` at an imposed motion's frequency."""
    f = motion(cfg)
    if not f:
        return {}
    t = s["t"]
    m = _sine_window(t, cfg["load.time"], f)
    if m is None:
        return {}
    others = (_nuisance(cfg["reference.force_frequency"])
              if tracks_force(cfg) and cfg["reference.force_kind"] == "sine" else [])
    z = response(t[m], s["F"][m], (s["x_r"] - s["x_p"])[m], f, others)
    return {"impedance_magnitude_N_per_m": abs(z),
            "impedance_phase_deg": math.degrees(math.atan2(z.imag, z.real))}


def school_metrics(cfg: Config, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """Every metric of this module for one bench run."""
    out = oscillation_metrics(cfg, s)
    if tracks_force(cfg):
        out.update(force_metrics(cfg, s))
    out.update(impedance_metrics(cfg, s))
    return out
