"""Hydraulic power drawn from the supply by one HDU (pure)."""

from __future__ import annotations

import numpy as np

from legsim.hydraulics import equations as hy
from legsim.hydraulics.params import HduParams


def supply_flow(p: HduParams, x_v: float, p_1: float, p_2: float) -> float:
    """Flow an HDU draws from its supply [m^3/s].

    The metering land open to supply plus the null leakage of the two supply
    lands (`legsim.hydraulics.equations`).

    ``x_v >= 0``: ``Q_1`` (supply to chamber 1); ``x_v < 0``: ``-Q_2`` (supply to chamber 2).
    """
    q1, q2 = hy.valve_flows(x_v, p_1, p_2, p.supply_pressure, p.return_pressure, p.k_d,
                            p.laminar_drop)
    q = q1 if x_v >= 0.0 else -q2
    ps = p.supply_pressure
    return q + p.valve_leakage * ((ps - p_1) + (ps - p_2))


def hydraulic_power(params: dict[str, HduParams], signals) -> np.ndarray:
    """Sum of ``p_s Q`` over the HDUs at each sample [W], from recorded x_v, p_1, p_2."""
    total = None
    for n, p in params.items():
        xv, p1, p2 = signals[f"{n}.x_v"], signals[f"{n}.p_1"], signals[f"{n}.p_2"]
        q = np.fromiter((supply_flow(p, a, b, c) for a, b, c in zip(xv, p1, p2, strict=True)),
                        float, xv.size)
        total = p.supply_pressure * q if total is None else total + p.supply_pressure * q
    return total
