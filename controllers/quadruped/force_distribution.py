"""A trunk wrench distributed over the stance feet (virtual model control), pure functions.

With the stance feet at ``r_i`` from the trunk's centre of mass (level frame)
and ground forces ``f_i`` on them, the wrench on the trunk is ``G f`` with the
grasp matrix (6 x 3n)::

    G = [[ I_3      ...  I_3     ],
         [ [r_1]x   ...  [r_n]x  ]]

The distribution is the least-norm solution ``f = G^T (G G^T + eps I)^-1 W``
(the pseudo-inverse ``G^+ W`` regularised by ``eps = 1e-9 tr(G G^T)``: exact to
about 1e-9 when the wrench is reachable, a damped least-squares answer when it
is not, as about the diagonal of a trot's two stance feet, where ``G G^T`` is
singular), then made friction-cone sane: each
normal force at least ``f_min``, each tangential force scaled into
``mu f_z``.

The solve is `distribute_into`, compiled (numba): ``G G^T`` in closed form,
``[[n I, -[c]x], [[c]x, sum (|r_i|^2 I - r_i r_i^T)]]`` with ``c = sum r_i``
(trace ``3 n + 2 sum |r_i|^2``), its Cholesky factor, and
``f_i = y_F + y_M x r_i`` for the solution ``y = (y_F, y_M)``.
"""

from __future__ import annotations

import math

import numpy as np

from legsim.hydraulics.jitcache import njit_cached


def skew(r: np.ndarray) -> np.ndarray:
    """``[r]x``, the cross-product matrix of a 3-vector, (3, 3)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def grasp_matrix(feet: np.ndarray) -> np.ndarray:
    """``G`` (6, 3n) of the feet ``feet`` (n, 3) [m] relative to the centre of mass."""
    rows: list[list[float]] = [[], [], [], [], [], []]
    for x, y, z in np.asarray(feet, float).tolist():
        rows[0] += (1.0, 0.0, 0.0)
        rows[1] += (0.0, 1.0, 0.0)
        rows[2] += (0.0, 0.0, 1.0)
        rows[3] += (0.0, -z, y)
        rows[4] += (z, 0.0, -x)
        rows[5] += (-y, x, 0.0)
    return np.array(rows).reshape(6, -1)


@njit_cached
def distribute_into(wrench, feet, use, mu, f_min, out):  # pragma: no cover - compiled
    """`distribute` over the feet ``feet[i]`` (4, 3) with ``use[i]``, into ``out`` (4, 3) [N].

    Feet not used get zero force. The regularised normal equations (module
    doc) are solved by a 6 x 6 Cholesky factorisation.
    """
    a = np.zeros((6, 6))
    n = 0
    cx = cy = cz = 0.0
    for i in range(feet.shape[0]):
        out[i, 0] = out[i, 1] = out[i, 2] = 0.0
        if not use[i]:
            continue
        n += 1
        x, y, z = feet[i, 0], feet[i, 1], feet[i, 2]
        cx += x
        cy += y
        cz += z
        r2 = x * x + y * y + z * z
        a[3, 3] += r2 - x * x
        a[4, 4] += r2 - y * y
        a[5, 5] += r2 - z * z
        a[3, 4] -= x * y
        a[3, 5] -= x * z
        a[4, 5] -= y * z
    if n == 0:
        return
    a[0, 0] = a[1, 1] = a[2, 2] = n
    # lower block [c]x (rows 3-5, columns 0-2); the upper one is its transpose
    a[4, 0], a[5, 0], a[5, 1] = cz, -cy, cx
    a[3, 1], a[3, 2], a[4, 2] = -cz, cy, -cx
    a[4, 3], a[5, 3], a[5, 4] = a[3, 4], a[3, 5], a[4, 5]
    eps = 1e-9 * (a[0, 0] + a[1, 1] + a[2, 2] + a[3, 3] + a[4, 4] + a[5, 5])
    for k in range(6):
        a[k, k] += eps
    for j in range(6):  # Cholesky, lower triangle in place
        s = a[j, j]
        for k in range(j):
            s -= a[j, k] * a[j, k]
        d = math.sqrt(s)
        a[j, j] = d
        for i in range(j + 1, 6):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / d
    y = np.empty(6)
    for i in range(6):  # L z = W
        s = wrench[i]
        for k in range(i):
            s -= a[i, k] * y[k]
        y[i] = s / a[i, i]
    for i in range(5, -1, -1):  # L^T y = z
        s = y[i]
        for k in range(i + 1, 6):
            s -= a[k, i] * y[k]
        y[i] = s / a[i, i]
    for i in range(feet.shape[0]):
        if not use[i]:
            continue
        x, yy, z = feet[i, 0], feet[i, 1], feet[i, 2]
        f0 = y[0] + y[4] * z - y[5] * yy  # y_F + y_M x r
        f1 = y[1] + y[5] * x - y[3] * z
        f2 = y[2] + y[3] * yy - y[4] * x
        f2 = max(f2, f_min)
        t = math.hypot(f0, f1)
        lim = mu * f2
        if t > lim:
            k = lim / t
            f0 *= k
            f1 *= k
        out[i, 0], out[i, 1], out[i, 2] = f0, f1, f2


def distribute(wrench: np.ndarray, feet: np.ndarray, mu: float, f_min: float) -> np.ndarray:
    """Ground forces (n, 3) [N] on the feet that best give ``wrench`` (force, moment) [N, N m].

    Args:
        wrench: Desired force and moment on the trunk, level frame, shape (6,).
        feet: Stance feet relative to the centre of mass, level frame (n, 3) [m].
        mu: Friction coefficient the distribution respects [-].
        f_min: Smallest normal force of a stance foot [N].
    """
    feet = np.asarray(feet, float).reshape(-1, 3)
    out = np.zeros_like(feet)
    if feet.shape[0]:
        distribute_into(np.asarray(wrench, float), feet, np.ones(feet.shape[0], np.bool_),
                        float(mu), float(f_min), out)
    return out
