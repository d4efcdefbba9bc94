"""The leg kinematics as plain functions of floats and a constants row: one source, two runs.

`legsim.kinematics.leg` and `legsim.kinematics.quadruped` call these
functions from Python; `legsim.kinematics.compiled` compiles the same
functions (this module's source, cloned) with numba for the whole-body
layer's hot path. So whatever is written here must stay plain float
arithmetic, ``math`` functions, tuples, indexing of the row ``c`` and calls
of this module's functions: no numpy, no objects, no exceptions. A point out
of reach gives NaN angles (the Python API turns them into a ValueError).

The **row** ``c`` (a tuple in Python, a float64 array in compiled code)
holds a leg's constants, columns named by the indices below: first the
planar leg's (`planar_row`, from a `legsim.kinematics.leg.LegGeometry`:
axis signs, link vectors and lengths, each cylinder's triangle ``(a, c,
gamma - theta, s, L_min)``), then the quadruped leg's (`quad_row`, from a
`legsim.kinematics.quadruped.QuadLeg`: plane offset, abduction pins and
retracted length, abduction point ``hip`` and axis signs ``sign`` in the
trunk frame). Equations: the docstrings of those two modules.
"""

from __future__ import annotations

import math

(SH, SK, KX, KZ, FX, FZ, L1, L2, OFF_K, KNEE_MID, HIP_MID, KNEE_FLIP) = range(12)
TRI_HIP, TRI_KNEE = 12, 17
"""First column of each planar cylinder's triangle ``(a, c, offset, s, L_min)``."""
N_PLANAR = 22
(D, ROD_Y, ROD_Z, BASE_Y, BASE_Z, HAA_LMIN, HIP_X, HIP_Y, HIP_Z, SIGN_X, SIGN_Y,
 SIGN_Z) = range(N_PLANAR, N_PLANAR + 12)
N_QUAD = N_PLANAR + 12

NAN = float("nan")


def _polar(x: float, z: float) -> float:
    return math.atan2(x, z)


def planar_row(g) -> tuple[float, ...]:
    """The planar constants of a `LegGeometry` ``g``, shape (`N_PLANAR`,) (Python only)."""
    sh, sk = float(g.hip_axis_sign), float(g.knee_axis_sign)
    off_k = _polar(*g.foot_in_shank) - _polar(*g.knee_in_thigh)
    knee_mid = sk * 0.5 * sum(g.knee_range)
    row = [sh, sk, *g.knee_in_thigh, *g.foot_in_shank, math.hypot(*g.knee_in_thigh),
           math.hypot(*g.foot_in_shank), off_k, knee_mid, sh * 0.5 * sum(g.hip_range),
           -1.0 if math.sin(knee_mid + off_k) < 0.0 else 1.0]
    base_k = (g.knee_cyl_base_in_thigh[0] - g.knee_in_thigh[0],
              g.knee_cyl_base_in_thigh[1] - g.knee_in_thigh[1])
    for b, r, s, lmin in ((g.hip_cyl_base_in_carriage, g.hip_cyl_rod_in_thigh, sh,
                           g.hip_retracted_length),
                          (base_k, g.knee_cyl_rod_in_shank, sk, g.knee_retracted_length)):
        row += [math.hypot(*b), math.hypot(*r), _polar(*r) - _polar(*b), s, lmin]
    return tuple(float(v) for v in row)


def quad_row(planar: tuple[float, ...], plane_offset: float, haa_rod, haa_base,
             haa_retracted_length: float, hip, sign) -> tuple[float, ...]:
    """A quadruped leg's row, shape (`N_QUAD`,): ``planar`` then the abduction's constants."""
    return tuple(float(v) for v in (*planar, plane_offset, *haa_rod, *haa_base,
                                    haa_retracted_length, *hip, *sign))


def wrap_near(angle: float, centre: float) -> float:
    """``angle + 2 pi k`` closest to ``centre`` [rad]."""
    return centre + (angle - centre + math.pi) % (2.0 * math.pi) - math.pi


def planar_foot(c, q_hip: float, q_knee: float) -> tuple[float, float, float, float]:
    """Planar foot (x, z) and the shank vector (x, z) relative to the hip axis [m]."""
    th = c[SH] * q_hip
    co, si = math.cos(th), math.sin(th)
    kx, kz = c[KX] * co + c[KZ] * si, -c[KX] * si + c[KZ] * co
    tk = th + c[SK] * q_knee
    co, si = math.cos(tk), math.sin(tk)
    sx, sz = c[FX] * co + c[FZ] * si, -c[FX] * si + c[FZ] * co
    return kx + sx, kz + sz, sx, sz


def planar_ik(c, x: float, z: float) -> tuple[float, float]:
    """(q_hip, q_knee) [rad] putting the planar foot at (x, z) [m]; NaN out of reach.

    The knee branch of the knee range; each angle wrapped nearest its range's
    centre (`legsim.kinematics.leg.foot_ik`).
    """
    l1, l2 = c[L1], c[L2]
    r = math.hypot(x, z)
    if not abs(l1 - l2) <= r <= l1 + l2:
        return NAN, NAN
    cos_delta = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    delta = math.acos(min(1.0, max(-1.0, cos_delta)))
    if c[KNEE_FLIP] < 0.0:
        delta = -delta
    tk = wrap_near(delta - c[OFF_K], c[KNEE_MID])
    co, si = math.cos(tk), math.sin(tk)
    f0, f1 = c[FX], c[FZ]
    v0, v1 = c[KX] + (f0 * co + f1 * si), c[KZ] + (-f0 * si + f1 * co)
    th = wrap_near(_polar(x, z) - _polar(v0, v1), c[HIP_MID])
    return c[SH] * th, c[SK] * tk


def planar_length(c, k: int, q: float) -> tuple[float, float]:
    """Length [m] and moment arm ``dL/dq`` [m] of the planar cylinder at column ``k``.

    ``k`` is `TRI_HIP` or `TRI_KNEE`; law of cosines in the triangle (axis, pins).
    """
    a, cc, s = c[k], c[k + 1], c[k + 3]
    gamma = c[k + 2] + s * q
    length = math.sqrt(max(0.0, a * a + cc * cc - 2.0 * a * cc * math.cos(gamma)))
    return length, s * a * cc * math.sin(gamma) / length


def haa_length(c, a: float) -> float:
    """Abduction cylinder pin-to-pin length [m] at HAA angle ``a`` [rad]."""
    co, s = math.cos(a), math.sin(a)
    ry, rz = co * c[ROD_Y] - s * c[ROD_Z], s * c[ROD_Y] + co * c[ROD_Z]
    return math.hypot(c[BASE_Y] - ry, c[BASE_Z] - rz)


def haa_moment_arm(c, a: float) -> float:
    """``dL/da`` of the abduction cylinder [m]."""
    co, s = math.cos(a), math.sin(a)
    ry, rz = co * c[ROD_Y] - s * c[ROD_Z], s * c[ROD_Y] + co * c[ROD_Z]
    dy, dz = c[BASE_Y] - ry, c[BASE_Z] - rz
    # d(R r)/da = (-(R r)_z, (R r)_y)
    return -(dy * -rz + dz * ry) / math.hypot(dy, dz)


def foot_point_and_jacobian(c, a: float, q_hip: float, q_knee: float):
    """Canonical foot point [m] and ``d p / d (a, q_hip, q_knee)`` [m/rad], as floats.

    Returns:
        ``((x, y, z), ((J_00, J_01, J_02), (J_10, ...), (J_20, ...)))``.
    """
    x, z, sx, sz = planar_foot(c, q_hip, q_knee)
    sh, sk = c[SH], c[SK]
    # planar columns: d/dtheta R(theta) v = (z, -x) of the rotated vector
    jh0, jh1 = sh * z, -sh * x
    jk0, jk1 = sk * sz, -sk * sx
    co, s = math.cos(a), math.sin(a)
    d = c[D]
    return (x, co * d - s * z, s * d + co * z), ((0.0, jh0, jk0),
                                                  (-s * d - co * z, -s * jh1, -s * jk1),
                                                  (co * d - s * z, co * jh1, co * jk1))


def foot_ik(c, x: float, y: float, z: float) -> tuple[float, float, float]:
    """(HAA, hip, knee) [rad] putting the foot at canonical (x, y, z) [m]; NaN out of reach."""
    d = c[D]
    r2 = y * y + z * z - d * d
    if r2 <= 0.0:
        return NAN, NAN, NAN
    zl = -math.sqrt(r2)
    a = math.atan2(z, y) - math.atan2(zl, d)
    a = (a + math.pi) % (2.0 * math.pi) - math.pi
    qh, qk = planar_ik(c, x, zl)
    if qh != qh:
        return NAN, NAN, NAN
    return a, qh, qk


def piston_positions(c, a: float, q_hip: float, q_knee: float) -> tuple[float, float, float]:
    """Piston positions (HAA, hip, knee) [m] of a posture [rad]."""
    return (haa_length(c, a) - c[HAA_LMIN],
            planar_length(c, TRI_HIP, q_hip)[0] - c[TRI_HIP + 4],
            planar_length(c, TRI_KNEE, q_knee)[0] - c[TRI_KNEE + 4])


def moment_arms(c, a: float, q_hip: float, q_knee: float) -> tuple[float, float, float]:
    """Moment arms ``dL_j/dq_j`` (HAA, hip, knee) [m] of a posture [rad]."""
    return (haa_moment_arm(c, a), planar_length(c, TRI_HIP, q_hip)[1],
            planar_length(c, TRI_KNEE, q_knee)[1])
