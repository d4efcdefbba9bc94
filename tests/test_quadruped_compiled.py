"""The quadruped's compiled per-sample paths against the Python they replace."""

from __future__ import annotations

import copy

import numpy as np

from controllers.base import HduMeasurement
from legsim.rigs.quadruped.rig import QuadrupedRig
from legsim.rigs.quadruped.sensing import FootForces, QuadMeasured, foot_forces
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


def test_foot_forces_from_efc_force_are_mj_contact_force():
    rig = QuadrupedRig(with_overrides(load_scenario("quad-stance"), {"sim.duration": 0.01}))
    rig.coupling.step1()
    rig.data.xfrc_applied[rig.trunk, :2] = (300.0, -200.0)  # tangential foot forces too
    rig.coupling.substeps(20, 2e-4)
    rig.coupling.step1()
    assert rig.data.ncon >= 4
    ref = foot_forces(rig.model, rig.data, rig.foot_geoms, np.zeros((4, 3)), np.zeros(6))
    got = FootForces(rig.model, rig.foot_geoms)(rig.data)
    assert np.abs(ref[:, :2]).max() > 1.0
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-9)
