"""Planar kinematics of the hydraulic leg and its two cylinders (no MuJoCo).

Conventions (those of ``models/hydraulic_leg``):

* The leg moves in the x-z plane: x forward, z up. Points are ``(x, z)`` pairs [m].
* Both hinges turn about ``(0, s, 0)`` with ``s = +1`` (``hip_axis_sign``,
  ``knee_axis_sign``). A joint angle ``q`` turns its child body by ``theta = s * q``
  about +y, which maps ``(x, z)`` to ``(x cos(theta) + z sin(theta),
  -x sin(theta) + z cos(theta))``: a link hanging down swings its far end towards -x.
* ``q_hip`` is the thigh's angle from the straight-down leg; ``q_knee`` is the shank's
  angle relative to the thigh. Standing: ``q_hip = 0.9``, ``q_knee = -1.8`` [rad]; the
  knee is behind the hip and bent backward.
* The foot position is relative to the hip axis, in the (non-rotating) carriage frame.
* A cylinder is the straight line between two pins. Its pin-to-pin length ``L``
  follows the law of cosines in the triangle (joint axis, base pin, rod pin). The
  piston position is ``x_p = L - L_min`` [m], in ``[0, stroke]``. A positive cylinder
  force pushes the pins apart and gives the joint torque ``moment_arm * F``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from legsim.kinematics import leg_math as lm

JOINTS = ("hip", "knee")


def _rotate(theta: float, v: tuple[float, float]) -> np.ndarray:
    """Rotates an x-z vector by ``theta`` about +y.

    Args:
        theta: Angle [rad].
        v: Vector ``(x, z)``.

    Returns:
        The rotated vector, shape (2,).
    """
    c, s = math.cos(theta), math.sin(theta)
    return np.array([v[0] * c + v[1] * s, -v[0] * s + v[1] * c])


def _polar(v: tuple[float, float] | np.ndarray) -> float:
    """Angle of an x-z vector such that rotation by ``theta`` adds ``theta`` [rad]."""
    return math.atan2(v[0], v[1])


def _wrap_near(angle: float, centre: float) -> float:
    """Returns ``angle + 2 pi k`` closest to ``centre`` [rad]."""
    return centre + (angle - centre + math.pi) % (2.0 * math.pi) - math.pi


def _check_pair(name: str, value: tuple[float, float]) -> None:
    if len(value) != 2 or not all(math.isfinite(float(c)) for c in value):
        raise ValueError(f"{name} must be two finite numbers (x, z) [m], got {value!r}")


@dataclass(frozen=True)
class LegGeometry:
    """Geometry of the planar two-link leg and its two cylinders.

    Equations: with ``theta_h = hip_axis_sign * q_hip`` and
    ``theta_k = knee_axis_sign * q_knee``, the foot is at
    ``R(theta_h) (knee_in_thigh + R(theta_k) foot_in_shank)``. A cylinder whose base pin
    is at ``b`` in the parent frame and rod pin at ``r`` in the child frame (both
    relative to the joint axis) has ``L^2 = |b|^2 + |r|^2 - 2 |b| |r| cos(gamma)`` with
    ``gamma = polar(r) + theta - polar(b)`` and ``dL/dq = s |b| |r| sin(gamma) / L``.

    There are no default lengths: the model's XML is the single source of truth, read
    with ``legsim.rigs.leg.model.geometry_from_model``.

    Attributes:
        knee_in_thigh: Knee axis in the thigh frame (origin at the hip axis) [m].
        foot_in_shank: Foot sphere centre in the shank frame (origin at the knee) [m].
        foot_radius: Foot sphere radius [m].
        hip_cyl_base_in_carriage: Hip cylinder base pin, carriage frame, relative to the
            hip axis [m].
        hip_cyl_rod_in_thigh: Hip cylinder rod pin in the thigh frame [m].
        knee_cyl_base_in_thigh: Knee cylinder base pin in the thigh frame (origin at the
            hip axis) [m].
        knee_cyl_rod_in_shank: Knee cylinder rod pin in the shank frame [m].
        hip_retracted_length: Hip cylinder pin-to-pin length with the piston at 0 [m].
        hip_stroke: Hip cylinder piston travel [m].
        knee_retracted_length: Knee cylinder pin-to-pin length with the piston at 0 [m].
        knee_stroke: Knee cylinder piston travel [m].
        hip_range: Hip joint limits (lower, upper) [rad].
        knee_range: Knee joint limits (lower, upper) [rad].
        hip_axis_sign: +1 if the hip hinge axis is +y, -1 if it is -y.
        knee_axis_sign: +1 if the knee hinge axis is +y, -1 if it is -y.
    """

    knee_in_thigh: tuple[float, float]
    foot_in_shank: tuple[float, float]
    foot_radius: float
    hip_cyl_base_in_carriage: tuple[float, float]
    hip_cyl_rod_in_thigh: tuple[float, float]
    knee_cyl_base_in_thigh: tuple[float, float]
    knee_cyl_rod_in_shank: tuple[float, float]
    hip_retracted_length: float
    hip_stroke: float
    knee_retracted_length: float
    knee_stroke: float
    hip_range: tuple[float, float]
    knee_range: tuple[float, float]
    hip_axis_sign: int = 1
    knee_axis_sign: int = 1

    def __post_init__(self) -> None:
        for name in (
            "knee_in_thigh",
            "foot_in_shank",
            "hip_cyl_base_in_carriage",
            "hip_cyl_rod_in_thigh",
            "knee_cyl_base_in_thigh",
            "knee_cyl_rod_in_shank",
        ):
            _check_pair(name, getattr(self, name))
        for name in (
            "foot_radius",
            "hip_retracted_length",
            "hip_stroke",
            "knee_retracted_length",
            "knee_stroke",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be a positive length [m], got {value!r}")
        for name in ("hip_axis_sign", "knee_axis_sign"):
            if getattr(self, name) not in (1, -1):
                raise ValueError(f"{name} must be +1 or -1, got {getattr(self, name)!r}")
        for name in ("thigh_length", "shank_length"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        for joint in JOINTS:
            lo, hi = getattr(self, f"{joint}_range")
            if not lo < hi:
                raise ValueError(f"{joint}_range must be (lower, upper) with lower < upper")
            base, rod = _pins(self, joint)
            if np.linalg.norm(base) == 0.0 or np.linalg.norm(rod) == 0.0:
                raise ValueError(f"{joint} cylinder pins must not lie on the joint axis")
            # L(q) must be monotonic on the range, so that joint_angle is an inverse.
            s = self._sign(joint)
            g_lo = _polar(rod) + s * lo - _polar(base)
            g_hi = _polar(rod) + s * hi - _polar(base)
            g_min, g_max = min(g_lo, g_hi), max(g_lo, g_hi)
            k_lo = math.floor(g_min / math.pi)
            if math.floor(g_max / math.pi) != k_lo and g_max != (k_lo + 1) * math.pi:
                raise ValueError(
                    f"{joint}_range {lo, hi} makes the {joint} cylinder pass through a dead "
                    "centre (pins in line with the axis): its length is not monotonic"
                )
        object.__setattr__(self, "_row", lm.planar_row(self))  # legsim.kinematics.leg_math

    @property
    def thigh_length(self) -> float:
        """Hip axis to knee axis [m]."""
        return math.hypot(*self.knee_in_thigh)

    @property
    def shank_length(self) -> float:
        """Knee axis to foot centre [m]."""
        return math.hypot(*self.foot_in_shank)

    def retracted_length(self, joint: str) -> float:
        """Pin-to-pin length of a cylinder with its piston at 0 [m]."""
        return getattr(self, f"{_joint(joint)}_retracted_length")

    def stroke(self, joint: str) -> float:
        """Piston travel of a cylinder [m]."""
        return getattr(self, f"{_joint(joint)}_stroke")

    def joint_range(self, joint: str) -> tuple[float, float]:
        """Joint limits (lower, upper) [rad]."""
        return getattr(self, f"{_joint(joint)}_range")

    def _sign(self, joint: str) -> int:
        return getattr(self, f"{_joint(joint)}_axis_sign")


def _joint(joint: str) -> str:
    if joint not in JOINTS:
        raise ValueError(f"unknown joint {joint!r}; valid names: {', '.join(JOINTS)}")
    return joint


def _pins(geom: LegGeometry, joint: str) -> tuple[np.ndarray, np.ndarray]:
    """Base pin (parent frame) and rod pin (child frame), both relative to the joint axis."""
    if _joint(joint) == "hip":
        return np.array(geom.hip_cyl_base_in_carriage), np.array(geom.hip_cyl_rod_in_thigh)
    base = np.array(geom.knee_cyl_base_in_thigh) - np.array(geom.knee_in_thigh)
    return base, np.array(geom.knee_cyl_rod_in_shank)


def _triangle(geom: LegGeometry, joint: str) -> tuple[float, float, float]:
    """Returns ``(a, c, offset)``: pin radii [m] and ``gamma - theta`` [rad]."""
    base, rod = _pins(geom, joint)
    return float(np.linalg.norm(base)), float(np.linalg.norm(rod)), _polar(rod) - _polar(base)


def foot_position(geom: LegGeometry, q_hip: float, q_knee: float) -> tuple[float, float]:
    """Foot sphere centre relative to the hip axis.

    Args:
        geom: Leg geometry.
        q_hip: Hip angle [rad].
        q_knee: Knee angle [rad].

    Returns:
        ``(x, z)`` of the foot centre in the carriage frame [m].
    """
    th = geom.hip_axis_sign * q_hip
    tk = geom.knee_axis_sign * q_knee
    p = _rotate(th, geom.knee_in_thigh) + _rotate(th + tk, geom.foot_in_shank)
    return float(p[0]), float(p[1])


def foot_jacobian(geom: LegGeometry, q_hip: float, q_knee: float) -> np.ndarray:
    """Jacobian of the foot position with respect to the joint angles.

    Args:
        geom: Leg geometry.
        q_hip: Hip angle [rad].
        q_knee: Knee angle [rad].

    Returns:
        ``J`` of shape (2, 2), ``J[i, j] = d(x, z)[i] / d(q_hip, q_knee)[j]`` [m/rad].
    """
    th = geom.hip_axis_sign * q_hip
    tk = geom.knee_axis_sign * q_knee
    knee = _rotate(th, geom.knee_in_thigh)
    shank = _rotate(th + tk, geom.foot_in_shank)
    foot = knee + shank
    # d/dtheta R(theta) v = (z, -x) of the rotated vector.
    jac = np.empty((2, 2))
    jac[:, 0] = geom.hip_axis_sign * np.array([foot[1], -foot[0]])
    jac[:, 1] = geom.knee_axis_sign * np.array([shank[1], -shank[0]])
    return jac


def foot_ik(geom: LegGeometry, x: float, z: float) -> tuple[float, float]:
    """Joint angles that put the foot centre at ``(x, z)`` relative to the hip axis.

    Takes the knee branch of the leg's knee range (bent backward for the default
    geometry, as in the standing pose). Joint limits are not enforced; check the result
    against ``geom.hip_range`` and ``geom.knee_range`` if that matters.

    Args:
        geom: Leg geometry.
        x: Foot x relative to the hip axis [m].
        z: Foot z relative to the hip axis [m].

    Returns:
        ``(q_hip, q_knee)`` [rad], each wrapped to lie closest to its range's centre.

    Raises:
        ValueError: If the point is closer than ``|l1 - l2|`` or farther than
            ``l1 + l2`` from the hip axis.
    """
    q_hip, q_knee = lm.planar_ik(geom._row, float(x), float(z))
    if q_hip != q_hip:
        l1, l2 = geom.thigh_length, geom.shank_length
        raise ValueError(
            f"foot point ({x:.4f}, {z:.4f}) m is {math.hypot(x, z):.4f} m from the hip axis; "
            f"the leg reaches from {abs(l1 - l2):.4f} m to {l1 + l2:.4f} m"
        )
    return q_hip, q_knee


def cylinder_length(geom: LegGeometry, joint: str, q: float) -> float:
    """Pin-to-pin length of a cylinder (law of cosines).

    Args:
        geom: Leg geometry.
        joint: ``"hip"`` or ``"knee"``.
        q: That joint's angle [rad].

    Returns:
        Length ``L`` [m].
    """
    a, c, offset = _triangle(geom, joint)
    gamma = offset + geom._sign(joint) * q
    return math.sqrt(max(0.0, a * a + c * c - 2.0 * a * c * math.cos(gamma)))


def moment_arm(geom: LegGeometry, joint: str, q: float) -> float:
    """Moment arm ``dL/dq`` of a cylinder about its joint [m].

    A cylinder force ``F`` [N] (positive pushes) gives the joint torque
    ``moment_arm * F`` [N m].

    Args:
        geom: Leg geometry.
        joint: ``"hip"`` or ``"knee"``.
        q: That joint's angle [rad].

    Returns:
        ``dL/dq`` [m/rad].
    """
    a, c, offset = _triangle(geom, joint)
    s = geom._sign(joint)
    gamma = offset + s * q
    return s * a * c * math.sin(gamma) / cylinder_length(geom, joint, q)


def joint_angle(geom: LegGeometry, joint: str, length: float) -> float:
    """Joint angle at which a cylinder has a given pin-to-pin length.

    Inverse of :func:`cylinder_length` on the branch the joint range lies on (the
    range never crosses a dead centre; ``LegGeometry`` checks that).

    Args:
        geom: Leg geometry.
        joint: ``"hip"`` or ``"knee"``.
        length: Pin-to-pin length ``L`` [m].

    Returns:
        The joint angle ``q`` [rad], closest to its range's centre.

    Raises:
        ValueError: If no pose gives that length.
    """
    a, c, offset = _triangle(geom, joint)
    if not abs(a - c) <= length <= a + c:
        raise ValueError(
            f"{joint} cylinder length {length:.5f} m is impossible: the pins allow "
            f"{abs(a - c):.5f} m to {a + c:.5f} m"
        )
    s = geom._sign(joint)
    mid = s * 0.5 * sum(geom.joint_range(joint))
    gamma = math.acos(min(1.0, max(-1.0, (a * a + c * c - length * length) / (2 * a * c))))
    if math.sin(offset + mid) < 0.0:
        gamma = -gamma
    return s * _wrap_near(gamma - offset, mid)


def piston_position(geom: LegGeometry, joint: str, q: float) -> float:
    """Piston position ``x_p = L(q) - L_min`` of a cylinder [m]."""
    return cylinder_length(geom, joint, q) - geom.retracted_length(joint)


def piston_positions_for_foot(geom: LegGeometry, x: float, z: float) -> tuple[float, float]:
    """Piston positions that put the foot centre at ``(x, z)`` relative to the hip axis.

    Args:
        geom: Leg geometry.
        x: Foot x relative to the hip axis [m].
        z: Foot z relative to the hip axis [m].

    Returns:
        ``(x_p_hip, x_p_knee)`` [m]; not clipped to ``[0, stroke]``.

    Raises:
        ValueError: If the point is out of the leg's reach.
    """
    q_hip, q_knee = foot_ik(geom, x, z)
    return piston_position(geom, "hip", q_hip), piston_position(geom, "knee", q_knee)
