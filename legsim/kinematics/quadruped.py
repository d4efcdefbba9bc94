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
from dataclasses import dataclass, field

import numpy as np

from legsim.kinematics import leg as lk
from legsim.kinematics import leg_math as lm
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
        row: The leg's constants (`legsim.kinematics.leg_math.quad_row`), made here.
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
    row: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        """The leg's constants row (`legsim.kinematics.leg_math`), built once."""
        row = lm.quad_row(self.planar._row, self.plane_offset, self.haa_rod, self.haa_base,
                          self.haa_retracted_length, self.hip, self.sign)
        object.__setattr__(self, "row", row)


def planar_foot(leg: QuadLeg, q_hip: float, q_knee: float):
    """Planar foot (x, z) and the shank vector (x, z) relative to the hip axis [m]."""
    return lm.planar_foot(leg.row, q_hip, q_knee)


def foot_position(leg: QuadLeg, q) -> np.ndarray:
    """Foot centre in the canonical frame [m], shape (3,), for (HAA, hip, knee) [rad]."""
    return np.array(foot_point_and_jacobian(leg, q)[0])


def foot_jacobian(leg: QuadLeg, q) -> np.ndarray:
    """``d p / d (a, q_hip, q_knee)`` in the canonical frame [m/rad], shape (3, 3)."""
    return np.array(foot_point_and_jacobian(leg, q)[1])


def foot_point_and_jacobian(leg: QuadLeg, q):
    """`foot_position` and `foot_jacobian` at once, as plain floats (rows of the Jacobian).

    Returns:
        ``((x, y, z), ((J_00, J_01, J_02), (J_10, ...), (J_20, ...)))``.
    """
    return lm.foot_point_and_jacobian(leg.row, float(q[0]), float(q[1]), float(q[2]))


def foot_ik(leg: QuadLeg, p) -> tuple[float, float, float]:
    """(HAA, hip, knee) [rad] that put the foot at canonical ``p`` [m].

    Raises:
        ValueError: the point is out of the leg's reach.
    """
    x, y, z = float(p[0]), float(p[1]), float(p[2])
    q = lm.foot_ik(leg.row, x, y, z)
    if q[0] != q[0]:
        d = leg.plane_offset
        if y * y + z * z - d * d <= 0.0:
            raise ValueError(f"foot point ({x:.3f}, {y:.3f}, {z:.3f}) m is inside the leg "
                             f"plane offset {d:.4f} m of the abduction axis")
        lk.foot_ik(leg.planar, x, -math.sqrt(y * y + z * z - d * d))  # raises, saying why
    return q


def haa_length(leg: QuadLeg, a: float) -> float:
    """Abduction cylinder pin-to-pin length [m] at HAA angle ``a`` [rad]."""
    return lm.haa_length(leg.row, a)


def haa_moment_arm(leg: QuadLeg, a: float) -> float:
    """``dL/da`` of the abduction cylinder [m]."""
    return lm.haa_moment_arm(leg.row, a)


def piston_positions(leg: QuadLeg, q: tuple[float, float, float]) -> tuple[float, float, float]:
    """Piston positions (HAA, hip, knee) [m] of a posture."""
    return lm.piston_positions(leg.row, float(q[0]), float(q[1]), float(q[2]))


def moment_arms(leg: QuadLeg, q: tuple[float, float, float]) -> np.ndarray:
    """Moment arms ``dL_j/dq_j`` (HAA, hip, knee) [m], shape (3,)."""
    return np.array(lm.moment_arms(leg.row, float(q[0]), float(q[1]), float(q[2])))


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
