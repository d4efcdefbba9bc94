"""Metrics of a bench run, from its configuration and its recorded signals."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from legsim.analysis.signals import dynamic_stiffness, static_stiffness, step_metrics
from legsim.analysis.supply import supply_metrics
from legsim.config.record import Config
from legsim.rigs.bench.force_metrics import school_metrics
from legsim.rigs.bench.paper_metrics import paper_metrics


def bench_metrics(cfg: Config, s: dict[str, np.ndarray]) -> dict[str, Any]:
    """Figures of a bench run: step response and/or position-loop stiffness.

    * A reference step gives ``rise_time_s`` (10-90 %), ``overshoot`` (fraction
      of the step), ``steady_state_error_m`` (last 10 % of the run) and
      ``peak_velocity_m_per_s``.
    * A sine load gives the loop's ``stiffness_dynamic_N_per_m`` (first
      harmonic of force over first harmonic of deflection) and, when the sine
      has an offset, ``stiffness_static_N_per_m`` (mean force over mean
      deflection), both over whole periods after the first one. Deflection is
      ``x_r - x_p`` (a pressing load pushes the piston back).
    * The paper's figures, `legsim.rigs.bench.paper_metrics.paper_metrics`.
    * The limit-cycle rule, the force school's figures and the rendered
      impedance under an imposed motion,
      `legsim.rigs.bench.force_metrics.school_metrics`.
    * On a shared supply, its figures (`legsim.analysis.supply.supply_metrics`).
    """
    out: dict[str, Any] = {}
    t = s["t"]
    if t.size < 2:
        return out
    out["x_p_min_m"] = float(np.min(s["x_p"]))
    out["x_p_max_m"] = float(np.max(s["x_p"]))
    out["pressure_min_pa"] = float(min(np.min(s["p_1"]), np.min(s["p_2"])))
    out["pressure_max_pa"] = float(max(np.max(s["p_1"]), np.max(s["p_2"])))
    out["load_force_error_rms_N"] = float(np.sqrt(np.mean((s["F"] - s["F_ref"]) ** 2)))
    if cfg["reference.kind"] == "step":
        x0 = cfg["reference.initial"]
        m = step_metrics(t, s["x_p"], s["v_p"], x0, x0 + cfg["reference.amplitude"],
                         cfg["reference.time"])
        out.update(rise_time_s=m.rise_time_s, overshoot=m.overshoot,
                   steady_state_error_m=m.steady_state_error_m,
                   peak_velocity_m_per_s=m.peak_velocity_m_per_s)
    if cfg["load.kind"] == "sine":
        f = cfg["load.frequency"]
        t_start = cfg["load.time"] + 1.0 / f
        if t[-1] - t_start >= 1.0 / f:
            defl = s["x_r"] - s["x_p"]
            out["stiffness_dynamic_N_per_m"] = dynamic_stiffness(t, s["F"], defl, f, t_start)
            out["stiffness_frequency_hz"] = f
            if cfg["load.offset"] != 0.0:
                out["stiffness_static_N_per_m"] = static_stiffness(t, s["F"], defl, f, t_start)
        else:
            out["stiffness_dynamic_N_per_m"] = math.nan
    out.update(paper_metrics(cfg, s))
    out.update(school_metrics(cfg, s))
    out.update(supply_metrics(s, cfg["supply.set_point"], cfg["supply.precharge"]))
    return out
