"""The physics substeps between two control samples, compiled with numba.

`substeps` runs what `legsim.sim.coupling.Coupling.step2` and ``step1`` do,
``n`` times, without returning to Python: the hydraulics of every cylinder
(`legsim.hydraulics.compiled.advance`), the forces into ``d.ctrl``, and MuJoCo's own
``mj_step2`` and ``mj_step1``, called straight into ``libmujoco`` through
their C addresses (the library the ``mujoco`` package has already loaded).
The model and data arrays (``ten_length``, ``ten_velocity``, ``ctrl``) are the
bindings' numpy views on the ``mjData`` buffer, so nothing is copied.

One difference from the Python bindings: an ``mju_error`` inside MuJoCo (a
fatal error, e.g. its arena overflowing) is not turned into a Python
exception; MuJoCo's default handler prints it and ends the process with
status 1. Warnings (``d.warning``) are unaffected. Set ``LEGSIM_JIT=0`` to
run the pure-Python path instead (`available` is then False).
"""

from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

import mujoco
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from legsim.hydraulics import jitcache
from legsim.hydraulics.compiled import advance


@intrinsic
def _call_model_data(typingctx, fn, m, d):
    """Call the C function at address ``fn`` as ``void fn(const mjModel*, mjData*)``."""
    sig = types.void(types.intp, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        ptr = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [ptr, ptr])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(f, [builder.inttoptr(args[1], ptr), builder.inttoptr(args[2], ptr)])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _call_rne(typingctx, fn, m, d, flg_acc, result):
    """Call ``void mj_rne(const mjModel*, mjData*, int flg_acc, mjtNum* result)`` at ``fn``."""
    sig = types.void(types.intp, types.intp, types.intp, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        ptr = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [ptr, ptr, ir.IntType(32), ptr])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        flg = builder.trunc(args[3], ir.IntType(32))
        builder.call(f, [builder.inttoptr(args[1], ptr), builder.inttoptr(args[2], ptr), flg,
                         builder.inttoptr(args[4], ptr)])
        return context.get_dummy_value()

    return sig, codegen


@jitcache.njit_cached
def velocity_bias(fns, m, d, result):
    """Joint-space gravity and velocity-bias forces at ``d.qpos``, ``d.qvel`` into ``result``.

    ``mj_kinematics``, ``mj_comPos``, ``mj_comVel``, ``mj_tendon``, then
    ``mj_rne`` without acceleration: ``result = C(q, q') q' + g(q)`` [N or N m
    per dof]; ``d.cdof``, ``d.subtree_com``, ``d.site_xpos`` and ``d.ten_J`` are
    then those of the posture.

    Args:
        fns: `BIAS_ADDRESSES`.
        m: Address of the ``mjModel``.
        d: Address of the ``mjData``.
        result: Address of a float64 array of ``nv`` entries.
    """
    for i in range(4):
        _call_model_data(fns[i], m, d)
    _call_rne(fns[4], m, d, 0, result)


@jitcache.njit_cached
def substeps(n, dt, fn_step1, fn_step2, m, d, state, const, tendon, actuator, retracted,
             ten_length, ten_velocity, ctrl):
    """``n`` physics steps: (hydraulics, ctrl, ``mj_step2``), then ``mj_step1`` between.

    Starts right after an ``mj_step1`` and ends right after an ``mj_step2``,
    like ``step2`` followed by ``n - 1`` times ``step1, step2``.

    Args:
        n: Number of physics steps.
        dt: Physics step [s].
        fn_step1: Address of ``mj_step1``.
        fn_step2: Address of ``mj_step2``.
        m: Address of the ``mjModel``.
        d: Address of the ``mjData``.
        state: HDU states, shape (ncyl, 10) (`legsim.hydraulics.compiled.STATE_FIELDS`).
        const: HDU constants, shape (ncyl, `legsim.hydraulics.compiled.N_CONSTANTS`).
        tendon: Tendon id of each cylinder, shape (ncyl,).
        actuator: Actuator id of each cylinder, shape (ncyl,).
        retracted: Retracted pin-to-pin length of each cylinder, shape (ncyl,) [m].
        ten_length: ``d.ten_length`` [m].
        ten_velocity: ``d.ten_velocity`` [m/s].
        ctrl: ``d.ctrl`` (force of each cylinder actuator [N]).
    """
    ncyl = state.shape[0]
    for i in range(n):
        if i > 0:
            _call_model_data(fn_step1, m, d)
        for j in range(ncyl):
            k = tendon[j]
            x = ten_length[k] - retracted[j]
            ctrl[actuator[j]] = advance(state[j], const[j], x, ten_velocity[k], dt)
        _call_model_data(fn_step2, m, d)


@jitcache.njit_cached
def replay_kinematics(fn_kinematics, m, d, qpos, d_qpos, xpos, xquat, site_xpos, bodies,
                      sites, out_pos, out_quat, out_site):
    """Body poses and site positions along recorded joint positions (``mj_kinematics``).

    Args:
        fn_kinematics: Address of ``mj_kinematics``.
        m: Address of the ``mjModel``.
        d: Address of a scratch ``mjData``.
        qpos: Recorded joint positions, shape (n, nq).
        d_qpos: ``d.qpos``.
        xpos: ``d.xpos``.
        xquat: ``d.xquat``.
        site_xpos: ``d.site_xpos``.
        bodies: Body ids, shape (b,).
        sites: Site ids, shape (s,).
        out_pos: Output body positions, shape (n, b, 3) [m].
        out_quat: Output body quaternions wxyz, shape (n, b, 4).
        out_site: Output site positions, shape (n, s, 3) [m].
    """
    for i in range(qpos.shape[0]):
        d_qpos[:] = qpos[i]
        _call_model_data(fn_kinematics, m, d)
        for j in range(bodies.shape[0]):
            out_pos[i, j] = xpos[bodies[j]]
            out_quat[i, j] = xquat[bodies[j]]
        for j in range(sites.shape[0]):
            out_site[i, j] = site_xpos[sites[j]]


def _library() -> ctypes.CDLL | None:
    """The ``libmujoco`` the ``mujoco`` package loaded, or None if not found."""
    folder = Path(mujoco.__file__).parent
    pattern = {"win32": "mujoco*.dll", "darwin": "libmujoco*.dylib"}.get(sys.platform,
                                                                        "libmujoco.so*")
    for path in sorted(folder.glob(pattern)):
        try:
            return ctypes.CDLL(str(path))
        except OSError:
            continue
    return None


def _addresses(names: tuple[str, ...]) -> tuple[int, ...] | None:
    lib = _library()
    if lib is None or not hasattr(mujoco.MjData, "_address"):
        return None
    try:
        lib.mj_versionString.restype = ctypes.c_char_p
        if lib.mj_versionString().decode() != mujoco.mj_versionString():
            return None
        return tuple(ctypes.cast(getattr(lib, f), ctypes.c_void_p).value for f in names)
    except AttributeError:
        return None


_ON = os.environ.get("LEGSIM_JIT", "1") != "0"

STEP_ADDRESSES = _addresses(("mj_step1", "mj_step2", "mj_kinematics")) if _ON else None
"""``(mj_step1, mj_step2, mj_kinematics)`` C addresses, or None when the compiled
path is off."""

BIAS_ADDRESSES = (_addresses(("mj_kinematics", "mj_comPos", "mj_comVel", "mj_tendon",
                              "mj_rne")) if _ON else None)
"""The C addresses `velocity_bias` calls, or None when the compiled path is off."""

available = STEP_ADDRESSES is not None
"""Whether `Coupling` uses the compiled substeps."""

jitcache.guard(substeps, replay_kinematics, velocity_bias)


def kinematics_along(model: mujoco.MjModel, qpos: np.ndarray, bodies: np.ndarray,
                     sites: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """`replay_kinematics` on a scratch ``MjData``; None when the compiled path is off.

    Returns:
        Body positions (n, b, 3) [m], body quaternions wxyz (n, b, 4), site
        positions (n, s, 3) [m].
    """
    if not available:
        return None
    d = mujoco.MjData(model)
    n = qpos.shape[0]
    pos = np.empty((n, bodies.size, 3))
    quat = np.empty((n, bodies.size, 4))
    site = np.empty((n, sites.size, 3))
    replay_kinematics(STEP_ADDRESSES[2], model._address, d._address,
                      np.ascontiguousarray(qpos, dtype=float), d.qpos, d.xpos, d.xquat,
                      d.site_xpos, bodies.astype(np.intp), sites.astype(np.intp), pos, quat,
                      site)
    return pos, quat, site

