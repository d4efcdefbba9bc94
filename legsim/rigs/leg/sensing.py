"""What the leg's controllers get: each HDU's sensors and the load its cylinder carries.

A leg has no load cell that reads the quasi-static load of a cylinder (a rod
load cell also reads the links' inertial force, which, fed back through the
compliance law, makes the position-based impedance oscillate: the reflected
link inertia, tens of kg at the cylinder, resonates on K_D inside the position
loop's bandwidth). So the load is estimated from what the leg measures, the
joint encoders and the foot force sensor (`legsim.sensors.joints`), on the
controller's rigid-body model of the leg (the leg's MJCF, evaluated on a data
record of its own, never the simulated one)::

    F_j = (G_j(q_m, q'_m) - J_j(q_m)^T f_m) / r_j(q_m)

``G_j`` the joint's gravity and velocity-bias torque (``mj_rne`` without
acceleration), ``J_j`` the foot Jacobian's column, ``r_j = dL_j/dq_j`` the
cylinder's moment arm (MuJoCo's tendon Jacobian). The vertical rail of the
test rig enters neither ``G`` nor ``J`` (a translating base adds no
velocity-product torque), so the estimate needs no rail measurement. Each
HDU's own sensors (`legsim.sensors.suite.HduSensors`) then read the piston
and the chambers; their load-cell channel is not used (``F`` is this
estimate).

**The force school** (``rod_load_cells``) closes each HDU's force loop on the
force the HDU itself puts on its rod, as HyQ's load cells read it: there the
HDUs' load-cell channel is on (the ``sensors.force_*`` noise and bandwidth)
and reads the rod force; the load estimate is still computed (``loads``).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from controllers.base import HduMeasurement
from legsim.config.record import Config
from legsim.sensors.joints import JointSensors
from legsim.sensors.params import LegSensorParams, SensorParams
from legsim.sensors.suite import HduSensors, sensor_rng
from legsim.sim.model import element_id


class LoadEstimator:
    """``F_j = (G_j - J_j^T f) / r_j`` on the controller's model of the leg (see the module doc).

    Args:
        model: The leg's MuJoCo model (read; the estimator steps a data record of its own).
        rail_height: Rail coordinate the model is evaluated at [m] (it does not matter).
    """

    def __init__(self, model: mujoco.MjModel, rail_height: float):
        self.model = model
        self.data = mujoco.MjData(model)
        jnt = mujoco.mjtObj.mjOBJ_JOINT
        self.qadr = [int(model.jnt_qposadr[element_id(model, jnt, j)])
                     for j in ("rail", "hip_joint", "knee_joint")]
        self.dofs = [int(model.jnt_dofadr[element_id(model, jnt, j)])
                     for j in ("hip_joint", "knee_joint")]
        self.tendons = [element_id(model, mujoco.mjtObj.mjOBJ_TENDON, f"{n}_cylinder")
                        for n in ("hip", "knee")]
        self.foot_site = element_id(model, mujoco.mjtObj.mjOBJ_SITE, "foot")
        self.data.qpos[self.qadr[0]] = rail_height
        self._bias = np.zeros(model.nv)
        self._jac = np.zeros((3, model.nv))
        # each cylinder's moment arm dL/dq: its entry of the sparse tendon Jacobian,
        # resolved once from the model's sparsity
        self._arm_index = []
        for tendon, dof in zip(self.tendons, self.dofs, strict=True):
            a, n = int(model.ten_J_rowadr[tendon]), int(model.ten_J_rownnz[tendon])
            self._arm_index.append(next(a + i for i in range(n)
                                        if int(model.ten_J_colind[a + i]) == dof))

    def loads(self, q: tuple[float, float], qd: tuple[float, float],
              f: tuple[float, float]) -> tuple[float, float]:
        """Quasi-static cylinder loads (hip, knee) [N], positive pressing.

        Args:
            q: Measured joint angles (hip, knee) [rad].
            qd: Measured joint velocities [rad/s].
            f: Measured foot force on the foot, world x and z [N].
        """
        m, d = self.model, self.data
        (ah, ak), (dh, dk) = self.qadr[1:], self.dofs
        d.qpos[ah], d.qpos[ak] = q
        d.qvel[dh], d.qvel[dk] = qd
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        mujoco.mj_tendon(m, d)
        mujoco.mj_rne(m, d, 0, self._bias)
        ih, ik = self._arm_index
        rh, rk = float(d.ten_J[ih]), float(d.ten_J[ik])
        fh, fk = float(self._bias[dh]) / rh, float(self._bias[dk]) / rk
        fx, fz = f
        if fx or fz:
            jac = self._jac
            mujoco.mj_jacSite(m, d, jac, None, self.foot_site)
            fh -= (jac[0, dh] * fx + jac[2, dh] * fz) / rh
            fk -= (jac[0, dk] * fx + jac[2, dk] * fz) / rk
        return fh, fk


class LegSensing:
    """The leg's sensing: encoders, foot force, the load estimate and each HDU's sensors.

    Args:
        cfg: The run's configuration (``sensors.*``, ``sim.seed``).
        model: The leg's MuJoCo model (read only).
        rail_height: Rail coordinate for the estimator's model [m].
    """

    def __init__(self, cfg: Config, model: mujoco.MjModel, rail_height: float,
                 rod_load_cells: bool = False):
        rate = cfg["sim.control_rate"]
        dt, n = 1.0 / rate, round(cfg["sim.duration"] * rate) + 1
        seed = cfg["sim.seed"]
        self.rod_load_cells = rod_load_cells
        hdu = cfg.record("sensors", SensorParams)
        if not rod_load_cells:
            # the HDUs' F is the estimate below, not a load cell: that channel is switched off
            hdu = dataclasses.replace(hdu, force_noise=0.0, force_bandwidth=0.0)
        self.hdus = (HduSensors(hdu, dt, n, sensor_rng(seed, 0)),
                     HduSensors(hdu, dt, n, sensor_rng(seed, 1)))
        self.joints = JointSensors(cfg.record("sensors", LegSensorParams), dt, n,
                                   sensor_rng(seed, 2))
        self.estimator = LoadEstimator(model, rail_height)
        self.loads = (0.0, 0.0)
        self.foot_force = (0.0, 0.0)

    def read(self, k: int, pistons: tuple[tuple[float, float], tuple[float, float]],
             pressures: tuple[tuple[float, float], tuple[float, float]],
             q: tuple[float, float], qd: tuple[float, float],
             f: tuple[float, float],
             rods: tuple[float, float] = (0.0, 0.0)) -> tuple[HduMeasurement, HduMeasurement]:
        """Both HDUs' measurements of sample ``k`` from the true signals.

        Args:
            k: Control sample index.
            pistons: True (position [m], velocity [m/s]) of each piston (hip, knee).
            pressures: True (p_1, p_2) of each HDU [Pa].
            q: True joint angles [rad].
            qd: True joint velocities [rad/s].
            f: True foot force, world x and z [N].
            rods: True force each HDU puts on its rod [N], positive pressing (read by
                the rod load cells, ``rod_load_cells``).

        Sets ``foot_force``, the measured foot force (x, z) [N], and ``loads``.
        """
        q_m, qd_m, f_m = self.joints.read(k, q, qd, f)
        self.foot_force = f_m
        self.loads = loads = self.estimator.loads(q_m, qd_m, f_m)
        forces = rods if self.rod_load_cells else loads
        return tuple(s.read(k, x, v, F, p1, p2) for s, (x, v), F, (p1, p2)
                     in zip(self.hdus, pistons, forces, pressures, strict=True))
