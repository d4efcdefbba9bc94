"""The leg kinematics compiled with numba, and batch kernels over the quadruped's four legs.

The math is not written twice: every function of `legsim.kinematics.leg_math`
is compiled here from its own source, cloned with globals in which the
functions it calls are the compiled clones (as `legsim.hydraulics.compiled`
does for the plant). The compiled functions take a leg's constants row as a
float64 array (`rows` stacks the four legs' rows, shape (4, `N_QUAD`)) and
return the same floats as the Python API of `legsim.kinematics.quadruped`,
which runs the same source in Python (a test compares them on a table of
postures, out-of-reach points included). Out of reach, the compiled inverse
kinematics gives NaN instead of raising.

Array shapes below: ``q`` joint angles per leg (4, 3) [rad] (HAA, hip,
knee), feet points (4, 3) [m] and Jacobians (4, 3, 3) [m/rad] in each leg's
canonical frame.
"""

from __future__ import annotations

from types import FunctionType, ModuleType

import numpy as np
from numba import njit

from legsim import jit
from legsim.kinematics import leg_math

SOURCES = ("legsim.kinematics.leg_math", "legsim.kinematics.compiled")
"""The modules compiled into the kernels here (the stamp of `legsim.jit.guard`)."""

_jit = njit(cache=False)


def compiled_module(module: ModuleType) -> ModuleType:
    """A module of ``module``'s functions compiled, calling each other compiled.

    Its number constants are copied, so ``lm.D`` reads as in the source.
    """
    out = ModuleType(f"{module.__name__}__compiled")
    g = dict(vars(module))
    for name, value in vars(module).items():
        if isinstance(value, FunctionType) and value.__module__ == module.__name__:
            g[name] = _jit(FunctionType(value.__code__, g, name, value.__defaults__,
                                        value.__closure__))
            setattr(out, name, g[name])
        elif isinstance(value, int | float) and not isinstance(value, bool):
            setattr(out, name, value)
    return out


lm = compiled_module(leg_math)
"""`legsim.kinematics.leg_math`, compiled (``lm.foot_ik(row, x, y, z)`` etc.)."""
_foot = lm.foot_point_and_jacobian
_ik = lm.foot_ik
_pistons = lm.piston_positions
_arms = lm.moment_arms


def rows(legs) -> np.ndarray:
    """The legs' constants rows as one array, shape (len(legs), `N_QUAD`)."""
    return np.array([leg.row for leg in legs], dtype=np.float64)


@jit.njit_cached
def feet_and_jacobians(r, q, p, jac):  # pragma: no cover - compiled
    """Each leg's canonical foot point into ``p`` and its Jacobian into ``jac`` at ``q``."""
    for k in range(r.shape[0]):
        pk, jk = _foot(r[k], q[k, 0], q[k, 1], q[k, 2])
        for i in range(3):
            p[k, i] = pk[i]
            jac[k, i, 0], jac[k, i, 1], jac[k, i, 2] = jk[i]


@jit.njit_cached
def piston_positions(r, q, out):  # pragma: no cover - compiled
    """Piston positions of each leg's posture ``q`` into ``out`` (3 n,) [m], leg by leg."""
    for k in range(r.shape[0]):
        out[3 * k], out[3 * k + 1], out[3 * k + 2] = _pistons(r[k], q[k, 0], q[k, 1], q[k, 2])


@jit.njit_cached
def inverse_kinematics(r, p, q):  # pragma: no cover - compiled
    """Each leg's angles putting its foot at canonical ``p[k]`` into ``q[k]``.

    A point out of reach leaves ``q[k]`` as it was.

    Returns:
        The number of points out of reach.
    """
    missed = 0
    for k in range(r.shape[0]):
        a, qh, qk = _ik(r[k], p[k, 0], p[k, 1], p[k, 2])
        if a != a:
            missed += 1
            continue
        q[k, 0], q[k, 1], q[k, 2] = a, qh, qk
    return missed


@jit.njit_cached
def cylinder_loads(r, q, jac, f, use, out):  # pragma: no cover - compiled
    """Cylinder loads ``-J^T f / r`` [N] of canonical foot forces ``f`` (4, 3) [N] into ``out``.

    ``out`` (3 n,), leg by leg (HAA, hip, knee); ``jac`` the Jacobians at
    ``q``, ``r`` the moment arms at ``q``; legs with ``use[k]`` false get 0.
    Positive pressing (what `controllers.quadruped.joints.QuadJoints` takes).
    """
    for k in range(r.shape[0]):
        if not use[k]:
            out[3 * k] = out[3 * k + 1] = out[3 * k + 2] = 0.0
            continue
        r0, r1, r2 = _arms(r[k], q[k, 0], q[k, 1], q[k, 2])
        y0, y1, y2 = f[k, 0], f[k, 1], f[k, 2]
        out[3 * k] = -(jac[k, 0, 0] * y0 + jac[k, 1, 0] * y1 + jac[k, 2, 0] * y2) / r0
        out[3 * k + 1] = -(jac[k, 0, 1] * y0 + jac[k, 1, 1] * y1 + jac[k, 2, 1] * y2) / r1
        out[3 * k + 2] = -(jac[k, 0, 2] * y0 + jac[k, 1, 2] * y1 + jac[k, 2, 2] * y2) / r2


@jit.njit_cached
def moment_arms(r, q, out):  # pragma: no cover - compiled
    """Moment arms of each leg at ``q`` into ``out`` (3 n,) [m], leg by leg."""
    for k in range(r.shape[0]):
        out[3 * k], out[3 * k + 1], out[3 * k + 2] = _arms(r[k], q[k, 0], q[k, 1], q[k, 2])


jit.guard(feet_and_jacobians, piston_positions, inverse_kinematics, cylinder_loads,
               moment_arms, sources=SOURCES)
