"""Events and metrics of a leg run, from the recorded signals.

Definitions (all from ``signals.npz``, sampled at the control rate):

* **Contact**: ``foot_contact = 1`` when the vertical ground reaction exceeds
  `CONTACT_FORCE_N`. A **touchdown** is a 0 -> 1 transition, a **lift-off**
  a 1 -> 0 transition; the first sample counts as a touchdown only if the
  run starts in the air (it never does with contact at t = 0).
* **Stall**: `legsim.analysis.stall.find_stalls` on each HDU's ``v_p`` with that HDU's
  parameters: the one rule of every scenario.
* ``standing_height_m``: rail height at which the reference posture stands on
  the ground (foot sphere touching, no penetration) [m].
* ``max_compression_m``: largest drop of ``carriage_z`` below the standing
  height after the first touchdown (or over the run if it starts standing).
* ``rebound_height_m``: largest rise of ``carriage_z`` above the standing
  height after the moment of maximum compression (0 if it never rises above).
* ``settling_time_s``: time from the last disturbance (first touchdown, end
  of the last pulse, or the trapdoor) until the settled signal stays within
  ``max(1 mm, 5 %`` of its largest excursion``)`` of its final value (mean of
  the last 5 % of the run); NaN if it is still outside in the last 5 %. The
  settled signal is ``carriage_z``, or ``foot_z`` once the carriage is clamped.
* ``steady_ground_force_N``: mean ground reaction over the last 20 % of the
  run; ``supported_weight_N``: every mass above the ground times g.
* **Foot chatter** (``chatter_events``, event ``chatter``, level WARN): at
  least `CHATTER_MIN_TOUCHDOWNS` touchdowns each less than `CHATTER_GAP_S`
  after the one before. The slowest way the leg can bounce on its own is the
  body on the leg's spring, 4-6 Hz for 31.7 kg on 2e4-4e4 N/m, and the
  critically damped rubber foot does not bounce at all; touchdowns 20 times a
  second or faster are a limit cycle of the control loop on the stiff foot
  (a compliance too soft for it, see ``FOOT_STIFFNESS_NOTE``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from legsim.analysis.stall import find_stalls, stall_events, stall_speed
from legsim.analysis.supply import supply_metrics
from legsim.rigs.leg.signals import CONTACT_FORCE_N, HDU_NAMES  # noqa: F401
from legsim.sim.events import Event

CHATTER_GAP_S = 0.05
"""Touchdowns closer than this belong to one chatter episode [s]."""
CHATTER_MIN_TOUCHDOWNS = 3
"""Touchdowns an episode needs to count as chatter [-]."""


def contact_transitions(t: np.ndarray, contact: np.ndarray) -> tuple[list[float], list[float]]:
    """Touchdown and lift-off times [s] from the 0/1 contact signal."""
    c = contact > 0.5
    dc = np.diff(c.astype(np.int8))
    down = [float(t[i + 1]) for i in np.nonzero(dc == 1)[0]]
    up = [float(t[i + 1]) for i in np.nonzero(dc == -1)[0]]
    return down, up


def settling_time(t: np.ndarray, y: np.ndarray, t0: float) -> float:
    """Time after ``t0`` [s] until ``y`` stays within its band of the final value [s]."""
    after = t >= t0
    if after.sum() < 20:
        return math.nan
    ta, ya = t[after], y[after]
    tail = max(1, int(0.05 * ta.size))
    final = float(np.mean(ya[-tail:]))
    dev = np.abs(ya - final)
    band = max(1e-3, 0.05 * float(np.max(dev)))
    outside = np.nonzero(dev > band)[0]
    if outside.size == 0:
        return 0.0
    last = int(outside[-1])
    if last >= ta.size - tail:
        return math.nan
    return float(ta[last + 1] - t0)


def _disturbance_time(rig: Any, t: np.ndarray, touchdowns: list[float]) -> float:
    t0 = 0.0
    if touchdowns and rig.drop_height > 0.0:
        t0 = touchdowns[0]
    s = rig.cfg.section("leg")
    if s["pulse_count"] > 0 and s["pulse_force"] != 0.0:
        end = s["pulse_time"] + (s["pulse_count"] - 1) * s["pulse_period"] + s["pulse_duration"]
        if end <= t[-1]:
            t0 = max(t0, end)
    if 0.0 <= rig.trapdoor_time <= t[-1]:
        t0 = max(t0, rig.trapdoor_time)
    return t0


def chatter_episodes(touchdowns: list[float]) -> list[tuple[float, float, int]]:
    """Foot chatter episodes (start [s], last touchdown [s], touchdowns) from touchdown times."""
    if not touchdowns:
        return []
    td = np.asarray(touchdowns)
    runs = np.split(td, np.nonzero(np.diff(td) >= CHATTER_GAP_S)[0] + 1)
    return [(float(r[0]), float(r[-1]), int(r.size)) for r in runs
            if r.size >= CHATTER_MIN_TOUCHDOWNS]


def leg_events(rig: Any, s: dict[str, np.ndarray]) -> list[Event]:
    """Touchdowns, lift-offs, stalls per HDU, force pulses and the trapdoor.

    ``rig`` is the run's `legsim.rigs.leg.analysis.LegAnalysis` (its facts, not a live rig).
    """
    t = s["t"]
    ev: list[Event] = []
    if t.size < 2:
        return ev
    down, up = contact_transitions(t, s["foot_contact"])
    f = s["foot_force_z"]
    for td in down:
        i = int(np.searchsorted(t, td))
        peak = float(np.max(f[i:i + int(0.1 * rig.rate) + 1]))
        ev.append(Event(td, "touchdown", f"foot touchdown (peak reaction {peak:.0f} N "
                                         "within 100 ms)"))
    for lo in up:
        ev.append(Event(lo, "liftoff", "foot lift-off"))
    for a, b, n in chatter_episodes(down):
        ev.append(Event(a, "chatter", f"foot chatter: {n} touchdowns in {(b - a) * 1e3:.0f} ms "
                                      "(the compliance is too soft for the stiff foot; see "
                                      "leg.foot_stiffness_z)", "WARN"))
    for n in HDU_NAMES:
        ev.extend(stall_events(n, t, s[f"{n}.v_p"], rig.params[n]))
    sec = rig.cfg.section("leg")
    if sec["pulse_force"] != 0.0:
        for i in range(sec["pulse_count"]):
            a = sec["pulse_time"] + i * sec["pulse_period"]
            if a <= t[-1]:
                ev.append(Event(a, "pulse", f"force pulse {sec['pulse_force']:g} N on the "
                                            f"carriage for {sec['pulse_duration'] * 1e3:g} ms"))
    if 0.0 <= rig.trapdoor_time <= t[-1]:
        held = " (carriage clamped)" if rig.hold_carriage else ""
        ev.append(Event(rig.trapdoor_time, "trapdoor", f"ground vanishes{held}", "WARN"))
    return ev


def leg_metrics(rig: Any, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """Figures of a leg run for metrics.json (definitions in the module docstring).

    ``rig`` is the run's `legsim.rigs.leg.analysis.LegAnalysis` (its facts, not a live rig).
    """
    t = s["t"]
    out: dict[str, Any] = {}
    if t.size < 2:
        return out
    down, up = contact_transitions(t, s["foot_contact"])
    z = s["carriage_z"]
    h = rig.standing_height
    out["touchdown_times_s"] = down
    out["liftoff_times_s"] = up
    out["peak_ground_force_N"] = float(np.max(s["foot_force_z"]))
    out["standing_height_m"] = h
    i0 = int(np.searchsorted(t, down[0])) if (down and rig.drop_height > 0.0) else 0
    za = z[i0:]
    i_min = int(np.argmin(za))
    out["max_compression_m"] = float(max(0.0, h - za[i_min]))
    out["rebound_height_m"] = float(max(0.0, np.max(za[i_min:]) - h))
    t_dist = _disturbance_time(rig, t, down)
    clamped = rig.hold_carriage and 0.0 <= rig.trapdoor_time <= t[-1]
    out["settling_time_s"] = settling_time(t, s["foot_z"] if clamped else z, t_dist)
    tail = t >= t[0] + 0.8 * (t[-1] - t[0])
    out["steady_ground_force_N"] = float(np.mean(s["foot_force_z"][tail]))
    out["supported_weight_N"] = rig.weight
    out["chatter_events"] = len(chatter_episodes(down))
    total = 0
    for n in HDU_NAMES:
        p = rig.params[n]
        st = find_stalls(t, s[f"{n}.v_p"], p)
        total += len(st)
        out[f"{n}.stall_events"] = len(st)
        out[f"{n}.stall_speed_m_per_s"] = stall_speed(p)
        out[f"{n}.peak_speed_m_per_s"] = float(np.max(np.abs(s[f"{n}.v_p"])))
        out[f"{n}.peak_force_N"] = float(np.max(np.abs(s[f"{n}.F"])))
        out[f"{n}.pressure_min_pa"] = float(min(np.min(s[f"{n}.p_1"]), np.min(s[f"{n}.p_2"])))
        out[f"{n}.pressure_max_pa"] = float(max(np.max(s[f"{n}.p_1"]), np.max(s[f"{n}.p_2"])))
        out[f"{n}.x_p_min_m"] = float(np.min(s[f"{n}.x_p"]))
        out[f"{n}.x_p_max_m"] = float(np.max(s[f"{n}.x_p"]))
        out[f"{n}.stiffness_N_per_m"] = rig.impedance.stiffness[HDU_NAMES.index(n)]
        out[f"{n}.damping_N_s_per_m"] = rig.impedance.damping[HDU_NAMES.index(n)]
    out["stall_events"] = total
    cfg = rig.cfg
    out.update(supply_metrics(s, cfg["supply.set_point"], cfg["supply.precharge"]))
    return out
