"""Figures of a shared supply's recorded signals (`legsim.sim.supply_link.SUPPLY_SIGNALS`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

LOW_PRESSURE_FRACTION = 0.8
"""A supply pressure below this fraction of the set point counts as low."""


def supply_metrics(s: Mapping[str, np.ndarray], set_point: float, precharge: float,
                   fraction: float = LOW_PRESSURE_FRACTION) -> dict[str, Any]:
    """Minimum and mean supply pressure, time below ``fraction`` of the set point, power.

    Args:
        s: Signals with ``t``, ``supply.p_s``, ``supply.power``, ``supply.Q_draw``.
        set_point: The pump's set point [Pa].
        precharge: The accumulator's precharge [Pa] (the minimum is reported against it).
        fraction: Of the set point, below which the pressure counts as low.

    Returns:
        ``supply_pressure_min_pa``, ``supply_pressure_min_over_precharge``,
        ``supply_pressure_mean_pa``, ``supply_time_below_s`` (below ``fraction``
        ``set_point``, sample-and-hold at the control rate),
        ``supply_low_fraction``, ``hydraulic_power_mean_W`` (the pump's ``p Q``),
        ``supply_draw_max_m3_per_s``; empty if the signals hold no supply.
    """
    if "supply.p_s" not in s or s["t"].size < 2:
        return {}
    t, p = s["t"], s["supply.p_s"]
    dt = float(t[1] - t[0])
    return {
        "supply_pressure_min_pa": float(np.min(p)),
        "supply_pressure_min_over_precharge": float(np.min(p)) / precharge,
        "supply_pressure_mean_pa": float(np.mean(p)),
        "supply_low_fraction": fraction,
        "supply_time_below_s": float(np.count_nonzero(p < fraction * set_point)) * dt,
        "hydraulic_power_mean_W": float(np.mean(s["supply.power"])),
        "supply_draw_max_m3_per_s": float(np.max(s["supply.Q_draw"])),
    }
