"""Trot timing, swing trajectories and Raibert foot placement (pure functions).

**Trot**: the diagonal pairs (FL, HR) and (FR, HL) alternate; leg ``i`` has
phase ``phi_i = frac(t / T + o_i)`` with offsets 0 and 0.5, and is in stance
for ``phi < duty``. Stance lasts ``T_st = duty T``, swing ``T_sw = (1 - duty) T``.

**Swing**: from the lift-off point ``p_0`` to the target ``p_1`` (level frame)
with ``s`` the swing's progress in [0, 1]: horizontally the smoothstep
``p_0 + (3 s^2 - 2 s^3)(p_1 - p_0)`` (zero velocity at both ends), vertically
the ground height plus ``h 64 s^3 (1 - s)^3`` (peak ``h`` at mid-swing, zero
velocity at both ends).

**Raibert placement** (horizontal)::

    p_1 = p_hip + v T_st / 2 + k (v - v_des)

``p_hip`` the foot's nominal point under the hip, ``v`` the trunk velocity.
"""

from __future__ import annotations

import math

import numpy as np

TROT_OFFSETS = (0.0, 0.5, 0.5, 0.0)
"""Phase offsets of FL, FR, HL, HR: the diagonals (FL, HR) and (FR, HL)."""


def phases(t: float, period: float, offsets=TROT_OFFSETS) -> tuple[float, ...]:
    """Each leg's gait phase in [0, 1) at time ``t`` [s] for a cycle ``period`` [s]."""
    c = t / period
    return tuple((c + o) % 1.0 for o in offsets)


def in_stance(phase: float, duty: float) -> bool:
    """A leg is in stance in the first ``duty`` of its cycle."""
    return phase < duty


def swing_progress(phase: float, duty: float) -> float:
    """Progress through the swing in [0, 1] (0 at lift-off)."""
    return min(1.0, max(0.0, (phase - duty) / (1.0 - duty)))


def swing_point(p0: np.ndarray, p1: np.ndarray, s: float, ground_z: float,
                height: float) -> np.ndarray:
    """Swing foot point [m] at progress ``s``: smoothstep in x-y, a lift of ``height`` in z."""
    b = s * s * (3.0 - 2.0 * s)
    out = p0 + b * (p1 - p0)
    out[2] = ground_z + height * 64.0 * (s * (1.0 - s)) ** 3
    return out


def raibert_target(p_hip: np.ndarray, v: np.ndarray, v_des: np.ndarray, t_stance: float,
                   gain: float) -> np.ndarray:
    """Horizontal touchdown target ``p_hip + v T_st / 2 + k (v - v_des)`` [m], shape (2,)."""
    return p_hip[:2] + 0.5 * t_stance * v[:2] + gain * (v[:2] - v_des[:2])


def speed_profile(t: float, start: float, speed: float, ramp: float) -> float:
    """Forward speed reference [m/s]: 0 until ``start``, then a linear ramp to ``speed``."""
    if t <= start:
        return 0.0
    if ramp <= 0.0:
        return speed
    return speed * min(1.0, (t - start) / ramp)


def rpy_from_quat(q: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw [rad] (z-y-x) of a unit quaternion (w, x, y, z).

    Plain float arithmetic: `controllers.quadruped.body_compiled` compiles this source.
    """
    w, x, y, z = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw
