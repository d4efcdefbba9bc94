"""The quadruped's foot forces in one compiled call (numba): see `sensing.FootForces`."""

from __future__ import annotations

from legsim.hydraulics.jitcache import njit_cached


@njit_cached
def pyramid_foot_forces(n, geom, efc_address, dim, frame, friction, efc_force, leg_of,
                        out):  # pragma: no cover - compiled
    """Sum each foot's contact forces (world) into ``out`` (4, 3) [N]; False if one is not 3-D.

    Pyramidal cone, condim 3: normal ``e_0 + e_1 + e_2 + e_3``, tangential
    ``(e_0 - e_1) mu_1`` and ``(e_2 - e_3) mu_2`` (MuJoCo's pyramid decoding),
    rotated by the contact frame (rows: normal, tangent 1, tangent 2); the
    force acts on geom2 from geom1.
    """
    out[:, :] = 0.0
    for i in range(n):
        k = leg_of[geom[i, 1]]
        sign = 1.0
        if k < 0:
            k = leg_of[geom[i, 0]]
            sign = -1.0
            if k < 0:
                continue
        a = efc_address[i]
        if a < 0:
            continue
        if dim[i] != 3:
            return False
        e0, e1, e2, e3 = efc_force[a], efc_force[a + 1], efc_force[a + 2], efc_force[a + 3]
        fn = e0 + e1 + e2 + e3
        f1 = (e0 - e1) * friction[i, 0]
        f2 = (e2 - e3) * friction[i, 1]
        for c in range(3):
            out[k, c] += sign * (fn * frame[i, c] + f1 * frame[i, 3 + c] + f2 * frame[i, 6 + c])
    return True
