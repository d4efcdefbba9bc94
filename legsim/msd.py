"""The ideal mass-spring-damper the paper compares its HDU against (Figs. 23-24).

``m x'' + C x' + K x = F(t)``, ``x`` the deflection [m] (positive when the
force presses), driven by a sampled force record (the simulated load-cell
signal), linearly interpolated, started at rest at ``F(t_0) / K``. Solved by
SciPy's ``solve_ivp`` (Radau, implicit: with ``m`` = 1.5 kg and ``C`` = 1e5
N s/m the fast pole is near 7e4 1/s), independently of the controllers'
discretised filters. ``m = 0`` leaves ``C x' + K x = F``, ``m = C = 0`` the
spring ``x = F / K``.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def msd_response(t: np.ndarray, force: np.ndarray, mass: float, damping: float,
                 stiffness: float) -> np.ndarray:
    """Deflection of the ideal mass-spring-damper on the samples ``t``.

    Args:
        t: Sample times [s], increasing, shape (n,).
        force: Force on the samples [N], shape (n,).
        mass: ``m`` [kg], >= 0.
        damping: ``C`` [N s/m], >= 0.
        stiffness: ``K`` [N/m], > 0.

    Returns:
        The deflection ``x(t)`` [m], shape (n,).
    """
    t = np.asarray(t, dtype=float)
    force = np.asarray(force, dtype=float)
    x0 = float(force[0]) / stiffness
    if mass <= 0.0 and damping <= 0.0:
        return force / stiffness
    step = float(np.min(np.diff(t))) if t.size > 1 else 1.0

    def f_of(tt: float) -> float:
        return float(np.interp(tt, t, force))

    if mass > 0.0:
        def rhs(tt, y):
            return [y[1], (f_of(tt) - damping * y[1] - stiffness * y[0]) / mass]
        y0 = [x0, 0.0]
    else:
        def rhs(tt, y):
            return [(f_of(tt) - stiffness * y[0]) / damping]
        y0 = [x0]
    sol = solve_ivp(rhs, (t[0], t[-1]), y0, method="Radau", t_eval=t, max_step=step,
                    rtol=1e-8, atol=1e-12)
    if not sol.success:
        raise RuntimeError(f"mass-spring-damper solve failed: {sol.message}")
    return sol.y[0]


def msd_amplitude(frequency: float, force_amplitude: float, mass: float, damping: float,
                  stiffness: float) -> float:
    """Steady sine amplitude ``|F| / |K - m w^2 + j C w|`` [m] at ``frequency`` [Hz]."""
    w = 2.0 * np.pi * frequency
    return force_amplitude / abs(complex(stiffness - mass * w * w, damping * w))
