"""The quadruped leg's numpy kinematics against MuJoCo on the generated model."""

import mujoco
import numpy as np
import pytest

from legsim.kinematics import quadruped as qk
from legsim.rigs.quadruped.legs import JOINTS, quad_legs
from legsim.rigs.quadruped.model import scene_path


@pytest.fixture(scope="module")
def setup():
    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    return m, mujoco.MjData(m), quad_legs(m)


def _random_pose(m, d, legs, rng):
    mujoco.mj_resetDataKeyframe(m, d, 0)
    d.qpos[:3] = (0.1, -0.2, 1.0)
    d.qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
    qs = []
    for i, g in enumerate(legs):
        q = (rng.uniform(*g.haa_range), rng.uniform(0.3, 1.6), rng.uniform(-2.5, -1.0))
        d.qpos[7 + 3 * i:10 + 3 * i] = q
        qs.append(q)
    mujoco.mj_forward(m, d)
    return qs


def test_feet_pistons_ik_and_moment_arms_match_mujoco(setup):
    m, d, legs = setup
    rng = np.random.default_rng(3)
    for _ in range(5):
        qs = _random_pose(m, d, legs, rng)
        base = d.qpos[:3]
        for i, g in enumerate(legs):
            q = qs[i]
            p = base + g.hip + g.sign * qk.foot_position(g, q)
            np.testing.assert_allclose(p, d.site(f"{g.name}_foot").xpos, atol=1e-12)
            xm = [d.ten_length[m.tendon(f"{g.name}_{j}_cylinder").id] for j in JOINTS]
            lmin = (g.haa_retracted_length, g.planar.retracted_length("hip"),
                    g.planar.retracted_length("knee"))
            np.testing.assert_allclose(qk.piston_positions(g, q), np.subtract(xm, lmin),
                                       atol=1e-12)
            np.testing.assert_allclose(qk.foot_ik(g, qk.foot_position(g, q)), q, atol=1e-10)
            np.testing.assert_allclose(qk.joint_angles_from_pistons(g, qk.piston_positions(g, q)),
                                       q, atol=1e-10)
            # moment arms: MuJoCo's tendon Jacobian at each cylinder's own joint dof
            jac = np.zeros((m.ntendon, m.nv))
            mujoco.mju_sparse2dense(jac, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr,
                                    m.ten_J_colind)
            arms = [jac[m.tendon(f"{g.name}_{j}_cylinder").id, 6 + 3 * i + k]
                    for k, j in enumerate(JOINTS)]
            np.testing.assert_allclose(qk.moment_arms(g, q), arms, atol=1e-12)


def test_foot_jacobian_is_the_derivative(setup):
    _, _, legs = setup
    q0 = np.array([0.1, 0.9, -1.8])
    h = 1e-6
    for g in legs:
        num = np.column_stack([(qk.foot_position(g, q0 + h * e) - qk.foot_position(g, q0 - h * e))
                               / (2 * h) for e in np.eye(3)])
        np.testing.assert_allclose(qk.foot_jacobian(g, tuple(q0)), num, atol=1e-8)


def test_abduction_moves_every_foot_outward(setup):
    m, d, legs = setup
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    y0 = [d.site(f"{g.name}_foot").xpos[1] for g in legs]
    for i in range(4):
        d.qpos[7 + 3 * i] = 0.2
    mujoco.mj_forward(m, d)
    for g, y in zip(legs, y0, strict=True):
        assert abs(d.site(f"{g.name}_foot").xpos[1]) > abs(y) + 0.05
