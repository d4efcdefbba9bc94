"""The quadruped's whole-body layer: trunk posture by a virtual model, stance and a trot.

Each control sample, from what the robot measures (`BodyMeasurement`: the
IMU's orientation and rate, the joint angles and velocities, the foot force
sensors), in the **level frame** (the trunk frame turned back by its roll
and pitch: z up, x along the heading):

1. **Estimate** the trunk height above the feet in contact (``h = r_foot -
   mean p_z``) and its velocity from the stance legs' kinematics
   (``v = -omega x p - R_rp J q'``, averaged, low-passed at
   ``velocity_filter``).
2. **Gait**: standing, every foot in stance; trot, `controllers.quadruped.gait`.
3. **Virtual model**: the trunk wrench ``W = (F, M)``, with ``F_z = m g +
   k_z (h_d - h) - d_z v_z``, ``F_xy = d_xy m (v_des - v)``, roll and pitch
   ``M = -k_att angle - d_att omega``, yaw ``-d_yaw omega_z``; distributed over
   the stance feet in contact (or over all stance feet while none touches)
   by `controllers.quadruped.force_distribution.distribute_into`.
4. **Foot references**: stance, the touchdown point sliding back at the
   desired speed, at ground height ``-(h_d - r_foot)``; swing, the gait's
   trajectory to the Raibert target. Expressed in the trunk frame
   (``R_rp^T p``), so that a tilted trunk finds its stance feet where a level
   one would have them: the foot springs right the trunk.
5. Each leg's reference point and ground force go to `QuadJoints`
   (inverse kinematics, the force as each HDU's feedforward load).

**Lost foothold** (standing only): the one stance foot that stops touching
while the other three touch is left out of the distribution at once (the
other three carry the wrench, touching or not); after ``loss_delay``
without contact it is taken out of the stance set, its leg is lifted by
``swing_height``, and the trunk is moved over the centroid of the remaining
feet (the stance references shift the other way, at ``shift_speed``), so
that the centre of mass gets inside their support triangle instead of on
its edge. Meanwhile the stance references stay in the trunk frame (no
``R_rp^T`` tilt compensation): the trunk tips about the diagonal of the two
feet beside the lost one, and the opposite foot chasing the ground would
push it further over (27 deg of the 30 deg fall limit with it, 14 deg
without); it lands back level once the centre of mass is inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.quadruped import gait
from controllers.quadruped.force_distribution import distribute_into
from legsim.kinematics import quadruped as qk
from legsim.kinematics.quadruped import QuadLeg

G = 9.81


@dataclass(frozen=True)
class WholeBodySettings:
    """The whole-body layer's settings, SI units (the ``quad.*`` keys).

    Attributes:
        mass: Robot mass the virtual model supports [kg].
        height: Trunk height reference, trunk origin above the ground [m].
        foot_radius: Foot sphere radius [m].
        gait: ``"stand"`` or ``"trot"``.
        period: Trot cycle [s].
        duty: Stance fraction of the cycle [-].
        swing_height: Swing foot lift [m].
        raibert_gain: ``k`` of the foot placement [s].
        speed: Forward speed reference after ``speed_time`` [m/s].
        speed_time: Time the forward speed starts [s].
        speed_ramp: Time to reach it [s].
        k_z: Height stiffness of the virtual model [N/m].
        d_z: Height damping [N s/m].
        k_att: Roll and pitch stiffness [N m/rad].
        d_att: Roll and pitch damping [N m s/rad].
        d_xy: Horizontal velocity gain (times the mass) [1/s].
        d_yaw: Yaw rate damping [N m s/rad].
        mu: Friction coefficient the distribution respects [-].
        f_min: Smallest normal force of a stance foot [N].
        velocity_filter: Cut-off of the velocity estimate's low-pass [Hz].
        contact_force: Normal force above which a foot is in contact [N].
        loss_delay: Time without contact that makes a stance foot lost [s].
        shift_speed: Speed of the trunk shift after a lost foothold [m/s].
    """

    mass: float
    height: float
    foot_radius: float
    gait: str = "stand"
    period: float = 0.5
    duty: float = 0.6
    swing_height: float = 0.08
    raibert_gain: float = 0.05
    speed: float = 0.0
    speed_time: float = 0.0
    speed_ramp: float = 1.0
    k_z: float = 2e4
    d_z: float = 2e3
    k_att: float = 2e3
    d_att: float = 200.0
    d_xy: float = 4.0
    d_yaw: float = 100.0
    mu: float = 0.5
    f_min: float = 10.0
    velocity_filter: float = 10.0
    contact_force: float = 20.0
    loss_delay: float = 0.03
    shift_speed: float = 1.0


@dataclass(frozen=True, slots=True)
class BodyMeasurement:
    """What the whole-body layer reads at a sample.

    Attributes:
        quat: IMU orientation of the trunk (w, x, y, z).
        gyro: IMU angular velocity, trunk frame [rad/s], (3,).
        q: Joint angles per leg (4, 3) [rad] (HAA, hip, knee).
        qd: Joint velocities (4, 3) [rad/s].
        foot_force: Ground force on each foot, world frame (4, 3) [N].
    """

    quat: np.ndarray
    gyro: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    foot_force: np.ndarray


def _rot_rp(roll: float, pitch: float) -> tuple[tuple[float, float, float], ...]:
    """``R_rp = R_y(pitch) R_x(roll)``: trunk -> level frame, its rows as floats."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return ((cp, sp * sr, sp * cr), (0.0, cr, -sr), (-sp, cp * sr, cp * cr))


class WholeBody:
    """Trunk posture, stance and trot above `controllers.quadruped.joints.QuadJoints`.

    Args:
        legs: The four legs.
        s: Settings.
        dt: Control period [s].

    Attributes (the last sample's, for the recording):
        stance: Desired stance per leg (4,).
        contact: Contact per foot (4,).
        f_des: Desired ground forces, level frame (4, 3) [N].
        p_ref: Foot reference points, level frame (4, 3) [m].
        height: Height estimate [m].
        velocity: Velocity estimate, level frame (3,) [m/s].
        v_des: Forward speed reference [m/s].
        rpy: Roll, pitch, yaw from the IMU [rad].
    """

    def __init__(self, legs: tuple[QuadLeg, ...], s: WholeBodySettings, dt: float):
        self.legs, self.s, self.dt = legs, s, dt
        home = (0.0, 0.9, -1.8)
        self.nominal = np.array([leg.hip + leg.sign * qk.foot_position(leg, home) for leg in legs])
        self.ground_z = -(s.height - s.foot_radius)
        self.nominal[:, 2] = self.ground_z
        self.stance = np.ones(4, bool)
        self.contact = np.ones(4, bool)
        self.f_des = np.zeros((4, 3))
        self.p_ref = self.nominal.copy()
        self._p_td = self.nominal.copy()
        self._p_lo = self.nominal.copy()
        self._t_td = np.zeros(4)
        self.q_ref = [home] * 4
        self.height = s.height
        self.velocity = np.zeros(3)
        self.v_des = 0.0
        self.rpy = (0.0, 0.0, 0.0)
        self._a_v = 1.0 - math.exp(-2.0 * math.pi * s.velocity_filter * dt)
        self._yaw0: float | None = None
        self.lost: int | None = None
        self._miss = np.zeros(4)
        self._shift = np.zeros(3)
        self._hip = [leg.hip.tolist() for leg in legs]
        self._nominal = self.nominal.tolist()
        self._sign = [leg.sign.tolist() for leg in legs]
        self._out: int | None = None  # standing: the foot the distribution leaves out

    def _estimate(self, m: BodyMeasurement, rrp, feet_h: list, w: list[float]) -> None:
        c = self.contact
        if not c.any():
            return
        idx = np.nonzero(c)[0].tolist()
        n = len(idx)
        h = 0.0
        for i in idx:
            h += feet_h[i][2]
        self.height = float(self.s.foot_radius - h / n)
        wx, wy, wz = w
        v0 = v1 = v2 = 0.0
        qd = m.qd.tolist()
        (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = rrp
        for i in idx:
            (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = self._jac[i]
            g0, g1, g2 = self._sign[i]
            d0, d1, d2 = qd[i]
            t0 = g0 * (j00 * d0 + j01 * d1 + j02 * d2)  # v_t = sign (J q')
            t1 = g1 * (j10 * d0 + j11 * d1 + j12 * d2)
            t2 = g2 * (j20 * d0 + j21 * d1 + j22 * d2)
            px, py, pz = feet_h[i]
            v0 -= wy * pz - wz * py
            v1 -= wz * px - wx * pz
            v2 -= wx * py - wy * px
            v0 -= a0 * t0 + a1 * t1 + a2 * t2  # R_rp v_t
            v1 -= b0 * t0 + b1 * t1 + b2 * t2
            v2 -= c0 * t0 + c1 * t1 + c2 * t2
        a = self._a_v
        u0, u1, u2 = self.velocity.tolist()
        self.velocity[:] = (u0 + a * (v0 / n - u0), u1 + a * (v1 / n - u1),
                            u2 + a * (v2 / n - u2))

    def _wrench(self, w: list[float]) -> np.ndarray:
        s = self.s
        roll, pitch, yaw = self.rpy
        v0, v1, v2 = self.velocity.tolist()
        return np.array([s.d_xy * s.mass * (self.v_des - v0), -s.d_xy * s.mass * v1,
                         s.mass * G + s.k_z * (s.height - self.height) - s.d_z * v2,
                         -s.k_att * roll - s.d_att * w[0], -s.k_att * pitch - s.d_att * w[1],
                         -s.d_yaw * w[2]])

    def _stand(self) -> None:
        """Standing: every foot in stance, unless one lost its foothold (module doc)."""
        s = self.s
        if self.lost is None:
            miss = self.stance & ~self.contact
            self._miss = np.where(miss, self._miss + self.dt, 0.0)
            if self._out is None and int(miss.sum()) == 1:  # one foot unloaded, three touch
                self._out = int(np.nonzero(miss)[0][0])
            elif self._out is not None and self.contact[self._out]:
                self._out = None  # it touches again before loss_delay: no loss
            lost = np.nonzero(self._miss > s.loss_delay)[0]
            if lost.size and int(self.contact.sum()) >= 2:
                self.lost = int(lost[0])
                self.stance[self.lost] = False
                self._out = self.lost
        if self.lost is None:
            return
        keep = np.arange(4) != self.lost
        target = np.zeros(3)
        target[:2] = self.nominal[keep, :2].mean(axis=0)
        step = target - self._shift
        n = float(np.linalg.norm(step))
        lim = s.shift_speed * self.dt
        self._shift += step if n <= lim else step * (lim / n)
        self.p_ref = self.nominal - self._shift
        self.p_ref[self.lost, 2] += s.swing_height

    def _gait(self, t: float) -> None:
        s = self.s
        if s.gait != "trot":
            self._stand()
            return
        t_st = s.duty * s.period
        vd, gz, duty, k = self.v_des, self.ground_z, s.duty, s.raibert_gain
        vx, vy, _ = self.velocity.tolist()
        p_ref, stance = self.p_ref.tolist(), self.stance.tolist()
        p_td, p_lo, t_td = self._p_td, self._p_lo, self._t_td
        # floats, the operations of gait.raibert_target and gait.swing_point in their order
        for i, ph in enumerate(gait.phases(t, s.period)):
            st = gait.in_stance(ph, duty)
            if st and not stance[i]:  # touchdown (planned)
                p_td[i] = p_ref[i]
                p_td[i, 2] = gz
                t_td[i] = t
            elif stance[i] and not st:  # lift-off
                p_lo[i] = p_ref[i]
            stance[i] = st
            if st:
                x, y, z = p_td[i].tolist()
                p_ref[i] = (x - vd * (t - float(t_td[i])), y, z)
            else:
                n0, n1, _ = self._nominal[i]
                tx = n0 + 0.5 * t_st * vx + k * (vx - vd)
                ty = n1 + 0.5 * t_st * vy + k * (vy - 0.0)
                u = gait.swing_progress(ph, duty)
                b = u * u * (3.0 - 2.0 * u)
                x0, y0, _ = p_lo[i].tolist()
                p_ref[i] = (x0 + b * (tx - x0), y0 + b * (ty - y0),
                            gz + s.swing_height * 64.0 * (u * (1.0 - u)) ** 3)
        self.stance[:] = stance
        self.p_ref[:] = p_ref

    def update(self, t: float, m: BodyMeasurement) -> tuple[np.ndarray, np.ndarray]:
        """One sample: joint references (4, 3) [rad] and feedforward cylinder loads (12,) [N].

        The loads are ``F = -J_c(q)^T f`` of each leg's desired ground force
        ``f`` (canonical frame) at the measured posture: positive pressing,
        what `QuadJoints` takes.
        """
        s = self.s
        self.rpy = roll, pitch, yaw = gait.rpy_from_quat(m.quat)
        if self._yaw0 is None:
            self._yaw0 = yaw
        rrp = _rot_rp(roll, pitch)
        qs = m.q.tolist()
        legs = self.legs
        feet_h, jac = [], []
        (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = rrp
        for i, leg in enumerate(legs):
            p, j = qk.foot_point_and_jacobian(leg, qs[i])
            h, g = self._hip[i], self._sign[i]
            x, y, z = h[0] + g[0] * p[0], h[1] + g[1] * p[1], h[2] + g[2] * p[2]
            feet_h.append((a0 * x + a1 * y + a2 * z, b0 * x + b1 * y + b2 * z,
                           c0 * x + c1 * y + c2 * z))  # R_rp p
            jac.append(j)
        self._jac = jac
        self.contact = m.foot_force[:, 2] > s.contact_force
        g0, g1, g2 = m.gyro.tolist()
        w = [a0 * g0 + a1 * g1 + a2 * g2, b0 * g0 + b1 * g1 + b2 * g2,
             c0 * g0 + c1 * g1 + c2 * g2]
        self._estimate(m, rrp, feet_h, w)
        self.v_des = gait.speed_profile(t, s.speed_time, s.speed, s.speed_ramp)
        self._gait(t)
        use = self.stance & self.contact
        if self._out is not None:  # lost foothold: the other three carry, touching or not
            use = self.stance.copy()
            use[self._out] = False
        if not use.any():
            use = self.stance
        f = np.zeros((4, 3))
        used = use.tolist()
        distribute_into(self._wrench(w), np.array(feet_h), use, s.mu, s.f_min, f)
        self.f_des = f
        return self._joint_targets(qs, jac, used, rrp, f.tolist())

    def _joint_targets(self, qs, jac, used, rrp, f_l) -> tuple[np.ndarray, np.ndarray]:
        """Joint references from ``p_ref`` and feedforward loads ``-J_c^T f`` (see `update`)."""
        (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = rrp
        q_ref = []
        loads = [0.0] * 12
        p_ref = self.p_ref.tolist()
        upright = self._out is None  # a foot out: the references stay in the trunk frame
        for i, leg in enumerate(self.legs):
            h, g = self._hip[i], self._sign[i]
            x, y, z = p_ref[i]  # R_rp^T p, then to the canonical frame
            pt = ((a0 * x + b0 * y + c0 * z, a1 * x + b1 * y + c1 * z,
                   a2 * x + b2 * y + c2 * z) if upright else (x, y, z))
            try:
                q = qk.foot_ik(leg, (g[0] * (pt[0] - h[0]), g[1] * (pt[1] - h[1]),
                                     g[2] * (pt[2] - h[2])))
            except ValueError:
                q = self.q_ref[i]
            q_ref.append(q)
            if used[i]:
                arms = qk.moment_arms(leg, qs[i]).tolist()
                x, y, z = f_l[i]
                y0 = g[0] * (a0 * x + b0 * y + c0 * z)  # sign R_rp^T f
                y1 = g[1] * (a1 * x + b1 * y + c1 * z)
                y2 = g[2] * (a2 * x + b2 * y + c2 * z)
                (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = jac[i]
                loads[3 * i] = -(j00 * y0 + j10 * y1 + j20 * y2) / arms[0]  # -J^T f / r
                loads[3 * i + 1] = -(j01 * y0 + j11 * y1 + j21 * y2) / arms[1]
                loads[3 * i + 2] = -(j02 * y0 + j12 * y1 + j22 * y2) / arms[2]
        self.q_ref = q_ref
        return np.array(q_ref), np.array(loads)
