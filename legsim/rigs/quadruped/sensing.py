"""What the quadruped's controllers get: HDU sensors, IMU, foot forces, cylinder loads.

As on the leg (`legsim.rigs.leg.sensing`), no rod load cell feeds the
compliance laws: each cylinder's quasi-static load is estimated from the
joint encoders, the IMU and the four foot force sensors on the controller's
rigid-body model of the robot (the robot's MJCF on a data record of its
own)::

    F_j = (G_j(q_m, q'_m, R, omega) - sum_feet J_foot,j^T f_m) / r_j

``G_j`` the joint's gravity and velocity-bias torque (``mj_rne`` without
acceleration, trunk at rest in translation), ``J_foot`` each foot's Jacobian
column, ``r_j`` the moment arm (tendon Jacobian). The joint encoders, the IMU
and the foot force sensors are ideal here (the true joint angles and rates,
orientation, rate and contact forces); each HDU's own sensors follow
``sensors.*`` as on the bench and the leg.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from controllers.base import HduMeasurement
from legsim.config.record import Config
from legsim.rigs.quadruped.legs import JOINTS, LEG_NAMES
from legsim.sensors.params import SensorParams
from legsim.sensors.suite import HduSensors, sensor_rng
from legsim.sim.model import element_id


def foot_forces(model: mujoco.MjModel, data: mujoco.MjData, foot_geoms: dict[int, int],
                out: np.ndarray, wrench: np.ndarray) -> np.ndarray:
    """Ground force on each foot, world frame, into ``out`` (4, 3) [N].

    Sum of `mj_contactForce` over each foot's contacts, rotated from the
    contact frame (rows: normal, tangent 1, tangent 2) to the world.

    Read after ``mj_step1``: the contacts are the current ones, but
    ``efc_force`` is still the previous ``mj_step2``'s, laid out for the
    previous contact set (or unset arena memory). When a contact comes or
    goes the rows no longer match and ``mj_contactForce`` returns another
    contact's force or NaN; so the constraint forces are solved here at the
    current state and the held actuator forces (``mj_fwdActuation``,
    ``mj_fwdAcceleration``, ``mj_fwdConstraint``; ``mj_step2`` repeats them
    with the new forces, the state is not advanced).
    """
    out[:] = 0.0
    n = data.ncon
    if not n:
        return out
    mujoco.mj_fwdActuation(model, data)
    mujoco.mj_fwdAcceleration(model, data)
    mujoco.mj_fwdConstraint(model, data)
    con = data.contact
    geoms = con.geom.tolist()
    frames = con.frame
    for i in range(n):
        g1, g2 = geoms[i]
        k = foot_geoms.get(g2, -1)
        sign = 1.0  # the force acts on geom2 from geom1
        if k < 0:
            k = foot_geoms.get(g1, -1)
            sign = -1.0
            if k < 0:
                continue
        mujoco.mj_contactForce(model, data, i, wrench)
        out[k] += sign * (wrench[:3] @ frames[i].reshape(3, 3))
    return out


class LoadEstimator:
    """``F_j = (G_j - sum J^T f) / r_j`` on the controller's model (see the module doc)."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        jnt = mujoco.mjtObj.mjOBJ_JOINT
        self.dofs = np.array([int(model.jnt_dofadr[element_id(model, jnt, f"{n}_{j}_joint")])
                              for n in LEG_NAMES for j in JOINTS])
        self.qadr = np.array([int(model.jnt_qposadr[element_id(model, jnt, f"{n}_{j}_joint")])
                              for n in LEG_NAMES for j in JOINTS])
        self.sites = [element_id(model, mujoco.mjtObj.mjOBJ_SITE, f"{n}_foot")
                      for n in LEG_NAMES]
        tendons = [element_id(model, mujoco.mjtObj.mjOBJ_TENDON, f"{n}_{j}_cylinder")
                   for n in LEG_NAMES for j in JOINTS]
        self._arm_index = []
        for tendon, dof in zip(tendons, self.dofs, strict=True):
            a, n = int(model.ten_J_rowadr[tendon]), int(model.ten_J_rownnz[tendon])
            self._arm_index.append(next(a + i for i in range(n)
                                        if int(model.ten_J_colind[a + i]) == dof))
        self._arm_index = np.array(self._arm_index)
        self._bias = np.zeros(model.nv)
        self._jac = np.zeros((3, model.nv))
        self.data.qpos[2] = 1.0

    def loads(self, quat: np.ndarray, gyro: np.ndarray, q: np.ndarray, qd: np.ndarray,
              f: np.ndarray) -> np.ndarray:
        """Quasi-static cylinder loads (12,) [N], positive pressing.

        Args:
            quat: Trunk orientation (w, x, y, z).
            gyro: Trunk angular velocity, trunk frame [rad/s].
            q: Joint angles (12,) [rad].
            qd: Joint velocities (12,) [rad/s].
            f: Ground force on each foot, world (4, 3) [N].
        """
        m, d = self.model, self.data
        d.qpos[3:7] = quat
        d.qpos[self.qadr] = q
        d.qvel[:] = 0.0
        d.qvel[3:6] = gyro
        d.qvel[self.dofs] = qd
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        mujoco.mj_tendon(m, d)
        mujoco.mj_rne(m, d, 0, self._bias)
        tau = self._bias[self.dofs].copy()
        jac = self._jac
        for k, site in enumerate(self.sites):
            fk = f[k]
            if fk[0] or fk[1] or fk[2]:
                mujoco.mj_jacSite(m, d, jac, None, site)
                cols = self.dofs[3 * k:3 * k + 3]
                tau[3 * k:3 * k + 3] -= fk @ jac[:, cols]
        return tau / d.ten_J[self._arm_index]


class QuadSensing:
    """The quadruped's sensing: the load estimate and each HDU's sensors.

    Args:
        cfg: The run's configuration (``sensors.*``, ``sim.seed``).
        model: The robot's MuJoCo model (read only).
    """

    def __init__(self, cfg: Config, model: mujoco.MjModel):
        rate = cfg["sim.control_rate"]
        dt, n = 1.0 / rate, round(cfg["sim.duration"] * rate) + 1
        seed = cfg["sim.seed"]
        hdu = dataclasses.replace(cfg.record("sensors", SensorParams), force_noise=0.0,
                                  force_bandwidth=0.0)
        self.hdus = tuple(HduSensors(hdu, dt, n, sensor_rng(seed, i)) for i in range(12))
        self.estimator = LoadEstimator(model)
        self.loads = np.zeros(12)

    def read(self, k: int, x: np.ndarray, v: np.ndarray, p1: np.ndarray, p2: np.ndarray,
             quat: np.ndarray, gyro: np.ndarray, q: np.ndarray, qd: np.ndarray,
             f: np.ndarray) -> list[HduMeasurement]:
        """The twelve HDUs' measurements of sample ``k`` from the true signals."""
        self.loads = loads = self.estimator.loads(quat, gyro, q, qd, f)
        hs = self.hdus
        return [hs[i].read(k, x[i], v[i], loads[i], p1[i], p2[i]) for i in range(12)]
