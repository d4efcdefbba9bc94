"""The quadruped's compiled per-sample paths against the Python they replace."""

from __future__ import annotations

import copy

import numpy as np

from controllers.base import HduMeasurement
from legsim.rigs.quadruped.rig import QuadrupedRig
from legsim.rigs.quadruped.sensing import FootForceSensors, QuadMeasured, foot_forces
from legsim.scenario.files import load_scenario
from legsim.scenario.resolve import with_overrides


def test_compiled_impedance_is_the_controller_objects_bit_for_bit():
    rig = QuadrupedRig(with_overrides(load_scenario("quad-stance"), {"sim.duration": 0.01}))
    fast = rig.joints
    assert fast.compiled is not None  # impedance, velocity law, feedforward: supported
    slow = copy.deepcopy(fast)
    rng = np.random.default_rng(3)
    x0 = np.array(rig.statics.x_home)
    for _ in range(50):
        x_r = x0 + rng.normal(0.0, 2e-3, 12)
        f_ff = rng.normal(0.0, 500.0, 12)
        x = x0 + rng.normal(0.0, 2e-3, 12)
        v = rng.normal(0.0, 0.05, 12)
        F = rng.normal(0.0, 800.0, 12)
        p = rng.uniform(1e6, 1e7, (2, 12))
        u_fast = np.array(fast.update(x_r, f_ff, QuadMeasured(x, v, F, p[0], p[1])))
        ms = [HduMeasurement(*(float(a[i]) for a in (x, v, F, p[0], p[1]))) for i in range(12)]
        u_slow = np.array(slow.update(x_r, f_ff, ms))
        assert np.array_equal(u_fast, u_slow)
        assert np.array_equal(fast.x_D, [c.x_D for c in slow.hdus])
        assert np.array_equal(fast.x_r, slow.x_r)


def test_foot_force_sensors_read_after_step1_the_last_steps_mj_contact_force():
    """The contact sensors keep the last mj_step2's forces through mj_step1 (a sample's read)."""
    rig = QuadrupedRig(with_overrides(load_scenario("quad-stance"), {"sim.duration": 0.01}))
    rig.coupling.step1()
    rig.data.xfrc_applied[rig.trunk, :2] = (300.0, -200.0)  # tangential foot forces too
    sensors = FootForceSensors(rig.model)
    for _ in range(3):
        rig.coupling.substeps(20, 2e-4)
        assert rig.data.ncon >= 4
        ref = foot_forces(rig.model, rig.data, rig.foot_geoms, np.zeros((4, 3)), np.zeros(6))
        rig.coupling.step1()
        got = sensors(rig.data)
        assert np.abs(ref[:, :2]).max() > 1.0
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-9)


def test_load_estimate_jacobians_from_cdof_are_mj_jac_site():
    import mujoco

    from legsim.rigs.quadruped.model import scene_path
    from legsim.rigs.quadruped.sensing import LoadEstimator
    from legsim.sim.model import model_of

    m = model_of(scene_path())
    est = LoadEstimator(m)
    rng = np.random.default_rng(3)
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    q, qd, gyro = 0.4 * rng.normal(size=12), rng.normal(size=12), rng.normal(size=3)
    f = 300.0 * rng.normal(size=(4, 3))
    f[2] = 0.0  # a foot in the air
    got = est.loads(quat, gyro, q, qd, f)
    d = est.data
    tau = est._bias[est.dofs].copy()
    for k, site in enumerate(est.sites):
        jac = np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jac, None, site)
        tau -= (jac.T @ f[k])[est.dofs]
    np.testing.assert_allclose(got, tau / d.ten_J[est._arm_index], rtol=1e-12, atol=1e-9)
