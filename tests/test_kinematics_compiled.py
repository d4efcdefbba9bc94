"""The compiled leg kinematics and the whole-body layer's kernels against the Python API."""

import math

import mujoco
import numpy as np
import pytest

from controllers.quadruped import gait
from controllers.quadruped.whole_body import BodyMeasurement, WholeBody, WholeBodySettings
from legsim.kinematics import compiled as kc
from legsim.kinematics import leg as lk
from legsim.kinematics import leg_math
from legsim.kinematics import quadruped as qk
from legsim.rigs.quadruped.legs import quad_legs
from legsim.rigs.quadruped.model import scene_path

TOL = {"rtol": 1e-12, "atol": 1e-15}


@pytest.fixture(scope="module")
def legs():
    return quad_legs(mujoco.MjModel.from_xml_path(str(scene_path())))


def _postures(leg, rng, n=60):
    """A grid over the HAA range and the stance region, and random postures beyond it."""
    grid = [(a, h, k) for a in np.linspace(*leg.haa_range, 3) for h in (0.3, 0.9, 1.6)
            for k in (-2.5, -1.8, -1.0)]
    rand = np.column_stack([rng.uniform(-0.6, 0.6, n), rng.uniform(-0.5, 2.5, n),
                            rng.uniform(-3.0, 0.0, n)])
    return np.vstack([grid, rand])


def test_compiled_kinematics_equal_the_python_api_on_a_table_of_postures(legs):
    """Each leg's table of postures at once (one row per posture), reach and beyond."""
    rng = np.random.default_rng(7)
    for leg in legs:
        q = _postures(leg, rng)
        n = len(q)
        rows = np.repeat(kc.rows([leg]), n, axis=0)
        p, jac = np.empty((n, 3)), np.empty((n, 3, 3))
        kc.feet_and_jacobians(rows, q, p, jac)
        pistons, arms = np.empty(3 * n), np.empty(3 * n)
        kc.piston_positions(rows, q, pistons)
        kc.moment_arms(rows, q, arms)
        for i in range(n):
            p_ref, j_ref = qk.foot_point_and_jacobian(leg, q[i])
            np.testing.assert_allclose(p[i], p_ref, **TOL)
            np.testing.assert_allclose(jac[i], j_ref, **TOL)
            np.testing.assert_allclose(pistons[3 * i:3 * i + 3], qk.piston_positions(leg, q[i]),
                                       **TOL)
            np.testing.assert_allclose(arms[3 * i:3 * i + 3], qk.moment_arms(leg, q[i]), **TOL)
        missed = 0
        for scale in (1.0, 0.3, 1.7):  # on the leg, and (mostly) out of its reach
            pts = scale * p
            got = np.full((n, 3), 9.0)
            k_out = kc.inverse_kinematics(rows, pts, got)
            for i in range(n):
                try:
                    want = qk.foot_ik(leg, pts[i])
                except ValueError:
                    assert (got[i] == 9.0).all()  # out of reach: left as it was
                    k_out -= 1
                else:
                    np.testing.assert_allclose(got[i], want, **TOL)
            assert k_out == 0
            missed += int((got == 9.0).all(axis=1).sum())
        assert 0 < missed < 3 * n  # the table has points out of reach, and not only those


def test_out_of_reach_is_signalled_by_both(legs):
    leg = legs[0]
    rows = kc.rows([leg])
    far = (2.0, 0.1, -2.0)  # metres beyond the leg
    inside = (0.1, 0.0, 0.0)  # on the abduction axis, inside the plane offset
    for p in (far, inside):
        with pytest.raises(ValueError):
            qk.foot_ik(leg, p)
        assert all(math.isnan(v) for v in leg_math.foot_ik(leg.row, *p))
        q = np.zeros((1, 3))
        assert kc.inverse_kinematics(rows, np.array([p]), q) == 1
    with pytest.raises(ValueError, match="reaches from"):
        lk.foot_ik(leg.planar, 2.0, -2.0)


def test_batch_kernels_equal_the_python_api_leg_by_leg(legs):
    rng = np.random.default_rng(11)
    rows = kc.rows(legs)
    for _ in range(20):
        q = np.column_stack([rng.uniform(-0.3, 0.3, 4), rng.uniform(0.3, 1.6, 4),
                             rng.uniform(-2.5, -1.0, 4)])
        p, jac = np.empty((4, 3)), np.empty((4, 3, 3))
        kc.feet_and_jacobians(rows, q, p, jac)
        pistons, arms = np.empty(12), np.empty(12)
        kc.piston_positions(rows, q, pistons)
        kc.moment_arms(rows, q, arms)
        f = rng.normal(0.0, 200.0, (4, 3))
        use = np.array([True, False, True, True])
        loads = np.empty(12)
        kc.cylinder_loads(rows, q, jac, f, use, loads)
        pts = p.copy()
        pts[1] *= 3.0  # out of reach: that leg keeps its angles
        q_ik = np.full((4, 3), 9.0)
        assert kc.inverse_kinematics(rows, pts, q_ik) == 1
        for k, leg in enumerate(legs):
            np.testing.assert_allclose(p[k], qk.foot_position(leg, q[k]), **TOL)
            np.testing.assert_allclose(jac[k], qk.foot_jacobian(leg, q[k]), **TOL)
            np.testing.assert_allclose(pistons[3 * k:3 * k + 3], qk.piston_positions(leg, q[k]),
                                       **TOL)
            np.testing.assert_allclose(arms[3 * k:3 * k + 3], qk.moment_arms(leg, q[k]), **TOL)
            want = -qk.cylinder_jacobian(leg, q[k]).T @ f[k] if use[k] else np.zeros(3)
            np.testing.assert_allclose(loads[3 * k:3 * k + 3], want, rtol=1e-12, atol=1e-9)
            if k == 1:
                assert (q_ik[k] == 9.0).all()
            else:
                np.testing.assert_allclose(q_ik[k], q[k], rtol=0, atol=1e-10)


def _quat(roll, pitch, yaw):
    """(w, x, y, z) of z-y-x angles [rad]."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def _r_rp(roll, pitch):
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    return ry @ rx


@pytest.mark.parametrize("off", [None, 2])
def test_whole_body_update_is_the_kinematics_of_its_references_and_forces(legs, off):
    """Feet, height, IK of the references and ``-J_c^T f`` by the Python API.

    All feet down: the references are taken back to the trunk frame by ``R_rp^T``;
    one foot off the ground (HL) is left out of the distribution and the
    references stay in the trunk frame (`WholeBody` module doc).
    """
    s = WholeBodySettings(mass=80.0, height=0.5, foot_radius=0.03)
    wb = WholeBody(legs, s, 0.004)
    rng = np.random.default_rng(5)
    roll, pitch = 0.04, -0.03
    q = np.array([[0.02, 0.9, -1.8]] * 4) + rng.normal(0.0, 0.05, (4, 3))
    force = np.array([[0.0, 0.0, 250.0]] * 4)
    if off is not None:
        force[off, 2] = 0.0
    m = BodyMeasurement(_quat(roll, pitch, 0.2), rng.normal(0.0, 0.1, 3), q,
                        rng.normal(0.0, 0.2, (4, 3)), force)
    wb.p_ref[3] = (3.0, 0.0, -3.0)  # HR's reference out of reach: its last one is kept
    q_ref, loads = wb.update(0.0, m)
    assert wb.rpy == gait.rpy_from_quat(m.quat)
    np.testing.assert_allclose(wb.rpy, (roll, pitch, 0.2), atol=1e-12)
    r = _r_rp(*wb.rpy[:2])
    feet = np.array([r @ (leg.hip + leg.sign * qk.foot_position(leg, q[k]))
                     for k, leg in enumerate(legs)])
    down = [k != off for k in range(4)]
    assert wb.contact.tolist() == down
    assert wb.height == pytest.approx(s.foot_radius - feet[down, 2].mean(), abs=1e-14)
    for k, leg in enumerate(legs):
        if k == 3:
            np.testing.assert_array_equal(q_ref[k], (0.0, 0.9, -1.8))
        else:
            pt = leg.sign * ((r.T @ wb.p_ref[k] if off is None else wb.p_ref[k]) - leg.hip)
            np.testing.assert_allclose(q_ref[k], qk.foot_ik(leg, pt), **TOL)
        f_c = leg.sign * (r.T @ wb.f_des[k])
        want = -qk.cylinder_jacobian(leg, q[k]).T @ f_c if k != off else np.zeros(3)
        np.testing.assert_allclose(loads[3 * k:3 * k + 3], want, rtol=1e-12, atol=1e-9)
    assert off is None or not wb.f_des[off].any()


@pytest.mark.parametrize("name", ["legsim.kinematics.compiled",
                                  "controllers.quadruped.body_compiled"])
def test_the_cache_stamp_covers_every_module_the_kernels_are_built_from(name):
    """An edit of a compiled-in module must flush the kernels' disk cache (`legsim.jit.guard`)."""
    import ast
    import importlib
    import importlib.util
    from pathlib import Path

    module = importlib.import_module(name)
    tree = ast.parse(Path(importlib.util.find_spec(name).origin).read_text())
    imported = {f"{node.module}.{a.name}" if importlib.util.find_spec(
        f"{node.module}.{a.name}") else node.module
        for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module
        and node.module.split(".")[0] in ("legsim", "controllers") for a in node.names}
    imported.discard("legsim.jit")
    assert imported | {name} <= set(module.SOURCES)
