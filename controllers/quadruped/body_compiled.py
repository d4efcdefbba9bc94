"""The whole-body layer's per-sample leg work in two compiled calls (numba).

`controllers.quadruped.whole_body.WholeBody.update` calls `sense` (IMU
angles, the level frame, feet and Jacobians at the measured posture,
contact, the height and velocity estimate) and `targets` (inverse
kinematics of the foot references, the feedforward loads ``-J_c^T f``),
with the gait and the force distribution between them. These are the
operations of the Python layer they replace, in the same order, on the
compiled kinematics of `legsim.kinematics.compiled` (the same source as the
Python API) and `controllers.quadruped.gait.rpy_from_quat` compiled from its
own source. Frames and equations: `controllers.quadruped.whole_body`.

Shapes: ``r`` the legs' constants rows (4, `N_QUAD`); per leg (4, 3) joint
angles [rad], points [m], forces [N]; Jacobians (4, 3, 3) [m/rad]; ``rrp``
the trunk -> level rotation ``R_rp`` (3, 3).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from controllers.quadruped import gait
from legsim import jit
from legsim.kinematics import compiled as kc
from legsim.kinematics import leg_math as lm

SOURCES = (*kc.SOURCES, "controllers.quadruped.gait", "controllers.quadruped.body_compiled")
"""The modules compiled into the kernels here (the stamp of `legsim.jit.guard`)."""

_rpy = njit(cache=False)(gait.rpy_from_quat)
_HX, _SX = lm.HIP_X, lm.SIGN_X


@njit(cache=False)
def rot_rp(roll, pitch, out):  # pragma: no cover - compiled
    """``R_rp = R_y(pitch) R_x(roll)`` (trunk -> level frame) into ``out`` (3, 3)."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    out[0, 0], out[0, 1], out[0, 2] = cp, sp * sr, sp * cr
    out[1, 0], out[1, 1], out[1, 2] = 0.0, cr, -sr
    out[2, 0], out[2, 1], out[2, 2] = -sp, cp * sr, cp * cr


@njit(cache=False)
def estimate(r, feet, jac, qd, rrp, w, contact, foot_radius, a_v, velocity,
             height):  # pragma: no cover - compiled
    """Height ``r_foot - mean p_z`` [m] of the feet in contact; low-passes ``velocity``.

    ``v = -omega x p - R_rp sign (J q')`` averaged over the feet in contact,
    into ``velocity`` (3,) [m/s] by ``v += a_v (v_new - v)``. No foot in
    contact: returns ``height`` and leaves ``velocity``.
    """
    n = 0
    h = 0.0
    for i in range(4):
        if contact[i]:
            n += 1
            h += feet[i, 2]
    if n == 0:
        return height
    wx, wy, wz = w[0], w[1], w[2]
    v0 = v1 = v2 = 0.0
    for i in range(4):
        if not contact[i]:
            continue
        g, d0, d1, d2 = r[i], qd[i, 0], qd[i, 1], qd[i, 2]
        t0 = g[_SX] * (jac[i, 0, 0] * d0 + jac[i, 0, 1] * d1 + jac[i, 0, 2] * d2)
        t1 = g[_SX + 1] * (jac[i, 1, 0] * d0 + jac[i, 1, 1] * d1 + jac[i, 1, 2] * d2)
        t2 = g[_SX + 2] * (jac[i, 2, 0] * d0 + jac[i, 2, 1] * d1 + jac[i, 2, 2] * d2)
        px, py, pz = feet[i, 0], feet[i, 1], feet[i, 2]
        v0 -= wy * pz - wz * py
        v1 -= wz * px - wx * pz
        v2 -= wx * py - wy * px
        v0 -= rrp[0, 0] * t0 + rrp[0, 1] * t1 + rrp[0, 2] * t2  # R_rp v_t
        v1 -= rrp[1, 0] * t0 + rrp[1, 1] * t1 + rrp[1, 2] * t2
        v2 -= rrp[2, 0] * t0 + rrp[2, 1] * t1 + rrp[2, 2] * t2
    u0, u1, u2 = velocity[0], velocity[1], velocity[2]
    velocity[0] = u0 + a_v * (v0 / n - u0)
    velocity[1] = u1 + a_v * (v1 / n - u1)
    velocity[2] = u2 + a_v * (v2 / n - u2)
    return foot_radius - h / n


@jit.njit_cached
def sense(r, quat, gyro, q, qd, force, contact_force, foot_radius, a_v, rpy, rrp, feet, jac,
          w, contact, velocity, height):  # pragma: no cover - compiled
    """One sample's measurement side into the output arrays; returns the height estimate [m].

    Args:
        r: The legs' constants rows.
        quat: IMU orientation (w, x, y, z).
        gyro: IMU rate, trunk frame (3,) [rad/s].
        q: Joint angles (4, 3) [rad].
        qd: Joint velocities (4, 3) [rad/s].
        force: Foot forces, world (4, 3) [N].
        contact_force: Normal force above which a foot is in contact [N].
        foot_radius: Foot radius [m].
        a_v: The velocity filter's factor [-].
        rpy: Output: roll, pitch, yaw (3,) [rad].
        rrp: Output: ``R_rp``.
        feet: Output: feet relative to the trunk, level frame (4, 3) [m].
        jac: Output: the feet's Jacobians at ``q`` (canonical).
        w: Output: rates in the level frame (3,) [rad/s].
        contact: Output: contact per foot (4,) bool.
        velocity: The velocity estimate (3,) [m/s], updated (`estimate`).
        height: The last height estimate [m].
    """
    roll, pitch, yaw = _rpy(quat)
    rpy[0], rpy[1], rpy[2] = roll, pitch, yaw
    rot_rp(roll, pitch, rrp)
    p = np.empty((4, 3))
    kc.feet_and_jacobians(r, q, p, jac)
    for k in range(4):
        g = r[k]
        x = g[_HX] + g[_SX] * p[k, 0]
        y = g[_HX + 1] + g[_SX + 1] * p[k, 1]
        z = g[_HX + 2] + g[_SX + 2] * p[k, 2]
        for i in range(3):
            feet[k, i] = rrp[i, 0] * x + rrp[i, 1] * y + rrp[i, 2] * z  # R_rp p
        contact[k] = force[k, 2] > contact_force
    g0, g1, g2 = gyro[0], gyro[1], gyro[2]
    for i in range(3):
        w[i] = rrp[i, 0] * g0 + rrp[i, 1] * g1 + rrp[i, 2] * g2
    return estimate(r, feet, jac, qd, rrp, w, contact, foot_radius, a_v, velocity, height)


@jit.njit_cached
def targets(r, p_ref, rrp, upright, q, jac, use, f, q_ref, loads):  # pragma: no cover - compiled
    """Joint references into ``q_ref`` and feedforward loads ``-J_c^T f`` into ``loads`` (12,).

    Args:
        r: The legs' constants rows.
        p_ref: Foot references, level frame (4, 3) [m].
        rrp: ``R_rp`` of the sample (`sense`).
        upright: Take ``p_ref`` to the trunk frame by ``R_rp^T`` (else as it is).
        q: Measured joint angles (4, 3) [rad].
        jac: The feet's Jacobians at ``q`` (`sense`).
        use: Legs whose desired force becomes a load; the others get 0 [N].
        f: Desired ground forces, level frame (4, 3) [N].
        q_ref: The last references (4, 3) [rad], updated; a point out of reach keeps
            its leg's.
        loads: Output (12,) [N].

    Returns:
        The number of references out of reach.
    """
    pts = np.empty((4, 3))
    fc = np.empty((4, 3))
    for k in range(4):
        g = r[k]
        x, y, z = p_ref[k, 0], p_ref[k, 1], p_ref[k, 2]
        if upright:  # R_rp^T p
            x, y, z = (rrp[0, 0] * x + rrp[1, 0] * y + rrp[2, 0] * z,
                       rrp[0, 1] * x + rrp[1, 1] * y + rrp[2, 1] * z,
                       rrp[0, 2] * x + rrp[1, 2] * y + rrp[2, 2] * z)
        pts[k, 0] = g[_SX] * (x - g[_HX])  # to the canonical frame
        pts[k, 1] = g[_SX + 1] * (y - g[_HX + 1])
        pts[k, 2] = g[_SX + 2] * (z - g[_HX + 2])
        x, y, z = f[k, 0], f[k, 1], f[k, 2]
        for i in range(3):  # sign R_rp^T f
            fc[k, i] = g[_SX + i] * (rrp[0, i] * x + rrp[1, i] * y + rrp[2, i] * z)
    missed = kc.inverse_kinematics(r, pts, q_ref)
    kc.cylinder_loads(r, q, jac, fc, use, loads)
    return missed


jit.guard(sense, targets, sources=SOURCES)
