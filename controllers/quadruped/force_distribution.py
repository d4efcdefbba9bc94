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
"""

from __future__ import annotations

import numpy as np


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


_DIAG = np.diag_indices(6)


def distribute(wrench: np.ndarray, feet: np.ndarray, mu: float, f_min: float) -> np.ndarray:
    """Ground forces (n, 3) [N] on the feet that best give ``wrench`` (force, moment) [N, N m].

    Args:
        wrench: Desired force and moment on the trunk, level frame, shape (6,).
        feet: Stance feet relative to the centre of mass, level frame (n, 3) [m].
        mu: Friction coefficient the distribution respects [-].
        f_min: Smallest normal force of a stance foot [N].
    """
    n = feet.shape[0]
    if n == 0:
        return np.zeros((0, 3))
    g = grasp_matrix(feet)
    ggt = g @ g.T
    ggt[_DIAG] += 1e-9 * np.trace(ggt)
    f = (g.T @ np.linalg.solve(ggt, wrench)).reshape(n, 3)
    rows = f.tolist()
    ts = np.hypot(f[:, 0], f[:, 1]).tolist()
    for r, t in zip(rows, ts, strict=True):  # the friction cone, foot by foot (a few feet)
        r[2] = max(r[2], f_min)
        lim = mu * r[2]
        if t > lim:
            k = lim / t
            r[0] *= k
            r[1] *= k
    return np.array(rows)
