"""Events and metrics of a quadruped run, from the recorded signals.

Definitions (all from ``signals.npz``, sampled at the control rate):

* **Contact** per foot: ``FL.foot.contact`` (normal force above
  ``quad.contact_force``); touchdowns and lift-offs are its 0 -> 1 and 1 -> 0
  transitions; **chatter** is the leg's rule
  (`legsim.rigs.leg.metrics.chatter_episodes`) on each foot's touchdowns.
* **Fall** (event ``fall``, ERROR): the first sample where the trunk origin is
  below ``quad.fall_height`` or ``|roll|`` or ``|pitch|`` exceeds
  ``quad.fall_tilt``.
* **Stall**: `legsim.analysis.stall.find_stalls` on each HDU's ``v_p``.
* ``trunk_height_*``: of ``trunk.z``; ``roll_*``, ``pitch_*``: RMS and extremes.
* ``ground_force_ratio``: mean over the last 20 % of the run of the sum of the
  four feet's normal forces over the weight (standing: 1).
* ``peak_ground_force_N``: largest sum of the normal forces; per foot
  ``FL.peak_ground_force_N``.
* **Supply.** Shared (``supply.model = "shared"``, the default): the supply's
  figures (`legsim.analysis.supply.supply_metrics`: minimum pressure at the P
  ports and its ratio to the precharge, time below 0.8 of the set point, ...)
  and ``mean_hydraulic_power_W``, the mean of the pump's ``p Q_pump``
  (``supply.power``: what the power unit delivers; ``hdu_power_mean_W`` is the
  HDUs' intake ``p_s Q_draw``). Ideal: ``mean_hydraulic_power_W`` is the mean
  of the sum of ``p_s Q`` over the twelve HDUs at their constant
  ``supply_pressure`` (`legsim.rigs.quadruped.power.hydraulic_power`).
  ``hydraulic_power_source`` says which.
* Forward motion, from the first sample where ``v_des`` reaches its final
  value (after the ramp) to the end: ``forward_speed_m_per_s`` (distance over
  time of the trunk's x), ``cost_of_transport`` = hydraulic energy over
  ``m g`` distance (NaN without forward motion).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from legsim.analysis.stall import find_stalls, stall_events
from legsim.analysis.supply import supply_metrics
from legsim.rigs.leg.metrics import chatter_episodes, contact_transitions
from legsim.rigs.quadruped.legs import LEG_NAMES
from legsim.rigs.quadruped.power import hydraulic_power
from legsim.sim.events import Event


def fall_time(rig: Any, s: dict[str, np.ndarray]) -> float:
    """Time of the first fall sample [s], NaN if none."""
    sec = rig.section
    bad = ((s["trunk.z"] < sec["fall_height"]) | (np.abs(s["trunk.roll"]) > sec["fall_tilt"])
           | (np.abs(s["trunk.pitch"]) > sec["fall_tilt"]))
    i = np.nonzero(bad)[0]
    return float(s["t"][i[0]]) if i.size else math.nan


def _forward_window(s: dict[str, np.ndarray]) -> np.ndarray | None:
    vd = s["v_des"]
    if not np.any(vd != 0.0):
        return None
    final = vd[-1]
    i = np.nonzero(np.abs(vd - final) < 1e-9)[0]
    if final == 0.0 or i.size < 2:
        return None
    return np.arange(i[0], vd.size)


def quad_events(rig: Any, s: dict[str, np.ndarray]) -> list[Event]:
    """Touchdowns, lift-offs, chatter per foot, stalls per HDU, push, leg loss, fall."""
    t = s["t"]
    ev: list[Event] = []
    if t.size < 2:
        return ev
    for leg in LEG_NAMES:
        down, up = contact_transitions(t, s[f"{leg}.foot.contact"])
        f = s[f"{leg}.foot.fz"]
        for td in down:
            i = int(np.searchsorted(t, td))
            peak = float(np.max(f[i:i + int(0.1 * rig.rate) + 1]))
            ev.append(Event(td, "touchdown", f"{leg} touchdown (peak {peak:.0f} N in 100 ms)"))
        for lo in up:
            ev.append(Event(lo, "liftoff", f"{leg} lift-off"))
        for a, b, n in chatter_episodes(down):
            ev.append(Event(a, "chatter", f"{leg} foot chatter: {n} touchdowns in "
                                          f"{(b - a) * 1e3:.0f} ms", "WARN"))
    for n, p in rig.params.items():
        ev.extend(stall_events(n, t, s[f"{n}.v_p"], p))
    sec = rig.section
    if sec["push_force"] != 0.0 and sec["push_time"] <= t[-1]:
        ev.append(Event(sec["push_time"], "push", f"lateral push {sec['push_force']:g} N for "
                                                  f"{sec['push_duration'] * 1e3:g} ms"))
    if sec["lost_leg"] != "none" and sec["leg_loss_time"] <= t[-1]:
        ev.append(Event(sec["leg_loss_time"], "leg_loss",
                        f"the ground under {sec['lost_leg']} vanishes", "WARN"))
    tf = fall_time(rig, s)
    if tf == tf:
        ev.append(Event(tf, "fall", f"fall: trunk below {sec['fall_height']:g} m or tilted "
                                    f"beyond {math.degrees(sec['fall_tilt']):.0f} deg", "ERROR"))
    return sorted(ev, key=lambda e: e.t)


def _stats(out: dict[str, Any], name: str, x: np.ndarray) -> None:
    out[f"{name}_rms"] = float(np.sqrt(np.mean(x * x)))
    out[f"{name}_min"] = float(np.min(x))
    out[f"{name}_max"] = float(np.max(x))


def _power(rig: Any, s: dict[str, np.ndarray], out: dict[str, Any]) -> np.ndarray:
    """The hydraulic power at each sample [W]; the supply's figures into ``out``.

    Shared supply: the pump's ``p Q_pump``; ideal: the sum over the HDUs.
    """
    if "supply.p_s" in s:
        cfg = rig.cfg
        out.update(supply_metrics(s, cfg["supply.set_point"], cfg["supply.precharge"]))
        out["hdu_power_mean_W"] = float(np.mean(s["supply.p_s"] * s["supply.Q_draw"]))
        out["hydraulic_power_source"] = "shared supply: pump p Q_pump"
        power = s["supply.power"]
    else:
        out["hydraulic_power_source"] = "ideal supply: sum of supply_pressure Q_s per HDU"
        power = hydraulic_power(rig.params, s)
    out["mean_hydraulic_power_W"] = float(np.mean(power))
    return power


def quad_metrics(rig: Any, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """Figures of a quadruped run for metrics.json (definitions in the module docstring)."""
    t = s["t"]
    out: dict[str, Any] = {}
    if t.size < 2:
        return out
    st = rig.statics
    z = s["trunk.z"]
    out["mass_kg"] = st.mass
    out["standing_height_m"] = rig.standing_height
    out["trunk_height_mean_m"] = float(np.mean(z))
    out["trunk_height_min_m"] = float(np.min(z))
    out["trunk_height_max_m"] = float(np.max(z))
    _stats(out, "roll_rad", s["trunk.roll"])
    _stats(out, "pitch_rad", s["trunk.pitch"])
    tf = fall_time(rig, s)
    out["fall"] = tf == tf
    out["fall_time_s"] = tf
    fz = sum(s[f"{leg}.foot.fz"] for leg in LEG_NAMES)
    tail = t >= t[0] + 0.8 * (t[-1] - t[0])
    out["ground_force_ratio"] = float(np.mean(fz[tail]) / st.weight)
    out["weight_N"] = st.weight
    out["peak_ground_force_N"] = float(np.max(fz))
    chatter = 0
    for leg in LEG_NAMES:
        down, up = contact_transitions(t, s[f"{leg}.foot.contact"])
        out[f"{leg}.touchdowns"] = len(down)
        out[f"{leg}.liftoffs"] = len(up)
        out[f"{leg}.peak_ground_force_N"] = float(np.max(s[f"{leg}.foot.fz"]))
        chatter += len(chatter_episodes(down))
    out["chatter_events"] = chatter
    stalls = 0
    for n, p in rig.params.items():
        k = len(find_stalls(t, s[f"{n}.v_p"], p))
        out[f"{n}.stall_events"] = k
        stalls += k
        out[f"{n}.pressure_min_pa"] = float(min(np.min(s[f"{n}.p_1"]), np.min(s[f"{n}.p_2"])))
        out[f"{n}.pressure_max_pa"] = float(max(np.max(s[f"{n}.p_1"]), np.max(s[f"{n}.p_2"])))
    out["stall_events"] = stalls
    power = _power(rig, s, out)
    w = _forward_window(s)
    out["forward_speed_m_per_s"] = math.nan
    out["cost_of_transport"] = math.nan
    if w is not None:
        dt = float(t[w[-1]] - t[w[0]])
        dist = float(s["trunk.x"][w[-1]] - s["trunk.x"][w[0]])
        energy = float(np.sum(power[w]) / rig.rate)
        out["forward_speed_m_per_s"] = dist / dt if dt > 0 else math.nan
        out["forward_energy_J"] = energy
        out["cost_of_transport"] = energy / (st.weight * dist) if dist > 0 else math.nan
    return out
