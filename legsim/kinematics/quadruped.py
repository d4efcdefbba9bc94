"""Kinematics of one quadruped leg: the planar leg on an abduction (HAA) joint (no MuJoCo).

Each leg is described in its **canonical frame** (``models/hydraulic_quadruped``):
origin on the abduction axis, x along the leg model's forward, y outward,
z up. The trunk frame is the canonical frame with its axes' signs
``sign = (s_x, s_y, 1)`` (`QuadLeg.sign`; hind legs s_x = -1, right legs
s_y = -1) about the leg's abduction point ``hip`` [m]::

    p_trunk = hip + sign * p_canonical          (element-wise)

The abduction angle ``a`` turns the leg about canonical +x (positive: foot
outward). The leg plane lies ``d`` outward of the axis; in it the planar leg
(`legsim.kinematics.leg`) puts the foot at ``(x, z)(q_hip, q_knee)``::

    p = R_x(a) (x, d, z)

The abduction cylinder runs from a base pin ``b`` fixed on the trunk to a rod
pin ``r`` on the hip link, both in the canonical y-z plane:
``L(a) = |b - R_x(a) r|``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from legsim.kinematics import leg as lk
from legsim.kinematics.leg import LegGeometry


@dataclass(frozen=True)
class QuadLeg:
    """One leg of the quadruped.

    Attributes:
        name: ``FL``, ``FR``, ``HL`` or ``HR``.
        planar: The planar leg's geometry (hip and knee, their cylinders).
        hip: Abduction point in the trunk frame [m], shape (3,).
        sign: Canonical -> trunk axis signs, shape (3,).
        plane_offset: Leg plane outward of the abduction axis [m].
        haa_rod: Abduction rod pin (y, z) on the hip link at a = 0 [m].
        haa_base: Abduction base pin (y, z) on the trunk [m].
        haa_retracted_length: Abduction cylinder length at piston 0 [m].
        haa_stroke: Abduction cylinder stroke [m].
        haa_range: Abduction range (lower, upper) [rad].
    """

    name: str
    planar: LegGeometry
    hip: np.ndarray
    sign: np.ndarray
    plane_offset: float
    haa_rod: tuple[float, float]
    haa_base: tuple[float, float]
    haa_retracted_length: float
    haa_stroke: float
    haa_range: tuple[float, float]

    def __post_init__(self) -> None:
        """Precompute the planar leg's constants (the hot loop calls these functions often)."""
        g = self.planar
        tri = {}
        for j in ("hip", "knee"):
            # the planar leg's own triangle (legsim.kinematics.leg): pin radii and gamma - theta
            if j == "hip":
                b, r = g.hip_cyl_base_in_carriage, g.hip_cyl_rod_in_thigh
            else:
                b = (g.knee_cyl_base_in_thigh[0] - g.knee_in_thigh[0],
                     g.knee_cyl_base_in_thigh[1] - g.knee_in_thigh[1])
                r = g.knee_cyl_rod_in_shank
            tri[j] = (math.hypot(*b), math.hypot(*r),
                      math.atan2(r[0], r[1]) - math.atan2(b[0], b[1]),
                      float(getattr(g, f"{j}_axis_sign")), g.retracted_length(j))
        object.__setattr__(self, "_tri", tri)


def _rot(theta: float, v: tuple[float, float]) -> tuple[float, float]:
    """``v`` (x, z) turned by ``theta`` about +y (`legsim.kinematics.leg` convention)."""
    c, s = math.cos(theta), math.sin(theta)
    return v[0] * c + v[1] * s, -v[0] * s + v[1] * c


def _rx(a: float, y: float, z: float) -> tuple[float, float]:
    c, s = math.cos(a), math.sin(a)
    return c * y - s * z, s * y + c * z


def planar_foot(leg: QuadLeg, q_hip: float, q_knee: float):
    """Planar foot (x, z) and the shank vector (x, z) relative to the hip axis [m]."""
    g = leg.planar
    th = g.hip_axis_sign * q_hip
    kx, kz = _rot(th, g.knee_in_thigh)
    sx, sz = _rot(th + g.knee_axis_sign * q_knee, g.foot_in_shank)
    return kx + sx, kz + sz, sx, sz


def foot_position(leg: QuadLeg, q) -> np.ndarray:
    """Foot centre in the canonical frame [m], shape (3,), for (HAA, hip, knee) [rad]."""
    x, z, _, _ = planar_foot(leg, q[1], q[2])
    y2, z2 = _rx(q[0], leg.plane_offset, z)
    return np.array([x, y2, z2])


def foot_jacobian(leg: QuadLeg, q) -> np.ndarray:
    """``d p / d (a, q_hip, q_knee)`` in the canonical frame [m/rad], shape (3, 3)."""
    return np.array(foot_point_and_jacobian(leg, q)[1])


def foot_point_and_jacobian(leg: QuadLeg, q):
    """`foot_position` and `foot_jacobian` at once, as plain floats (rows of the Jacobian).

    Returns:
        ``((x, y, z), ((J_00, J_01, J_02), (J_10, ...), (J_20, ...)))``.
    """
    a = q[0]
    g = leg.planar
    x, z, sx, sz = planar_foot(leg, q[1], q[2])
    sh, sk = g.hip_axis_sign, g.knee_axis_sign
    # planar columns: d/dtheta R(theta) v = (z, -x) of the rotated vector
    jh = (sh * z, -sh * x)
    jk = (sk * sz, -sk * sx)
    c, s = math.cos(a), math.sin(a)
    d = leg.plane_offset
    p = (x, c * d - s * z, s * d + c * z)  # _rx(a, d, z)
    return p, ((0.0, jh[0], jk[0]),
               (-s * d - c * z, -s * jh[1], -s * jk[1]),
               (c * d - s * z, c * jh[1], c * jk[1]))


def foot_ik(leg: QuadLeg, p) -> tuple[float, float, float]:
    """(HAA, hip, knee) [rad] that put the foot at canonical ``p`` [m].

    Raises:
        ValueError: the point is out of the leg's reach.
    """
    x, y, z = float(p[0]), float(p[1]), float(p[2])
    d = leg.plane_offset
    r2 = y * y + z * z - d * d
    if r2 <= 0.0:
        raise ValueError(f"foot point ({x:.3f}, {y:.3f}, {z:.3f}) m is inside the leg plane "
                         f"offset {d:.4f} m of the abduction axis")
    zl = -math.sqrt(r2)
    a = math.atan2(z, y) - math.atan2(zl, d)
    a = (a + math.pi) % (2.0 * math.pi) - math.pi
    qh, qk = lk.foot_ik(leg.planar, x, zl)
    return a, qh, qk


def _planar_length(leg: QuadLeg, joint: str, q: float) -> tuple[float, float]:
    """Planar cylinder length [m] and moment arm [m] (law of cosines, as the leg's)."""
    a, c, off, s, _ = leg._tri[joint]
    gamma = off + s * q
    length = math.sqrt(max(0.0, a * a + c * c - 2.0 * a * c * math.cos(gamma)))
    return length, s * a * c * math.sin(gamma) / length


def haa_length(leg: QuadLeg, a: float) -> float:
    """Abduction cylinder pin-to-pin length [m] at HAA angle ``a`` [rad]."""
    ry, rz = _rx(a, *leg.haa_rod)
    return math.hypot(leg.haa_base[0] - ry, leg.haa_base[1] - rz)


def haa_moment_arm(leg: QuadLeg, a: float) -> float:
    """``dL/da`` of the abduction cylinder [m]."""
    ry, rz = _rx(a, *leg.haa_rod)
    dy, dz = leg.haa_base[0] - ry, leg.haa_base[1] - rz
    # d(R r)/da = (-(R r)_z, (R r)_y)
    return -(dy * -rz + dz * ry) / math.hypot(dy, dz)


def piston_positions(leg: QuadLeg, q: tuple[float, float, float]) -> tuple[float, float, float]:
    """Piston positions (HAA, hip, knee) [m] of a posture."""
    lh = _planar_length(leg, "hip", q[1])[0]
    lk_ = _planar_length(leg, "knee", q[2])[0]
    return (haa_length(leg, q[0]) - leg.haa_retracted_length,
            lh - leg._tri["hip"][4], lk_ - leg._tri["knee"][4])


def moment_arms(leg: QuadLeg, q: tuple[float, float, float]) -> np.ndarray:
    """Moment arms ``dL_j/dq_j`` (HAA, hip, knee) [m], shape (3,)."""
    return np.array([haa_moment_arm(leg, q[0]), _planar_length(leg, "hip", q[1])[1],
                     _planar_length(leg, "knee", q[2])[1]])


def cylinder_jacobian(leg: QuadLeg, q: tuple[float, float, float]) -> np.ndarray:
    """``J_c = d p / d (L_haa, L_hip, L_knee) = J diag(1/r)``, canonical frame, (3, 3) [-]."""
    return foot_jacobian(leg, q) / moment_arms(leg, q)[None, :]


def joint_angles_from_pistons(leg: QuadLeg, x: tuple[float, float, float]) -> tuple[float, ...]:
    """(HAA, hip, knee) [rad] from piston positions [m] (what the encoders imply).

    HAA by a few Newton steps on `haa_length` from mid-range.
    """
    target = x[0] + leg.haa_retracted_length
    a = 0.5 * (leg.haa_range[0] + leg.haa_range[1])
    for _ in range(6):
        a -= (haa_length(leg, a) - target) / haa_moment_arm(leg, a)
    return (a, lk.joint_angle(leg.planar, "hip", x[1] + leg.planar.retracted_length("hip")),
            lk.joint_angle(leg.planar, "knee", x[2] + leg.planar.retracted_length("knee")))
