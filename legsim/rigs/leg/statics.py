"""What a leg configuration fixes before its run starts: reference posture, loads, gains.

The same numbers serve three users: the configuration's checks (every foot
reference within reach, every piston reference within its stroke, before
anything is built), the live rig (its start and its controllers) and the
analysis of a finished run (supported weight, standing height, mapped gains),
so they are computed here once, from the configuration and the leg's model
(read, never stepped).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from controllers.leg import leg_preload, piston_references, preloads
from controllers.leg_impedance import CylinderImpedance, FootImpedance, map_foot_impedance
from controllers.modes import MODES
from legsim.config.key import ConfigError
from legsim.config.record import Config
from legsim.kinematics import leg as lk
from legsim.kinematics.leg import LegGeometry
from legsim.rigs.leg.model import geometry_from_model
from legsim.sim.model import element_id

HDU_NAMES = ("hip", "knee")


@dataclass(frozen=True)
class LegStatics:
    """The leg's fixed quantities for one configuration.

    Attributes:
        geom: Leg geometry (from the model).
        qadr: qpos addresses of the rail, hip and knee joints.
        foot_site: Id of the ``foot`` site.
        foot_ref: Foot reference relative to the hip axis, x and z [m].
        q_ref: Joint angles of the reference posture (hip, knee) [rad].
        f_hold: Cylinder forces holding the reference posture standing [N].
        weight: Supported weight: every mass above the ground times g [N].
        impedance: The foot impedance mapped to the cylinders.
        preload: Reference offsets for the supported weight (hip, knee) [m].
        x_ref: Piston references, preload included (hip, knee) [m].
        standing_height: Rail height of the reference posture standing on the
            ground, no penetration [m].
    """

    geom: LegGeometry
    qadr: tuple[int, int, int]
    foot_site: int
    foot_ref: tuple[float, float]
    q_ref: tuple[float, float]
    f_hold: tuple[float, float]
    weight: float
    impedance: CylinderImpedance
    preload: tuple[float, float]
    x_ref: tuple[float, float]
    standing_height: float


def set_pose(model: mujoco.MjModel, data: mujoco.MjData, qadr: tuple[int, int, int],
             rail: float, q: tuple[float, float]) -> None:
    """Reset ``data`` to the rail height [m] and joint angles [rad], at rest; forward."""
    mujoco.mj_resetData(model, data)
    data.qpos[qadr[0]] = rail
    data.qpos[qadr[1]], data.qpos[qadr[2]] = q
    mujoco.mj_forward(model, data)


def holding_forces(model: mujoco.MjModel, data: mujoco.MjData, st: LegStatics | None,
                   q: tuple[float, float], loaded: bool, *, geom: LegGeometry | None = None,
                   qadr: tuple[int, int, int] | None = None,
                   foot_site: int | None = None) -> tuple[tuple[float, float], float]:
    """Cylinder forces [N] holding posture ``q`` at rest, and the weight on the foot [N].

    ``loaded``: the foot carries every mass above the ground (standing); else
    the leg hangs in the air from the carriage. The geometry and ids come from
    ``st``, or from the keyword arguments while ``st`` is being computed.
    """
    geom = st.geom if st is not None else geom
    qadr = st.qadr if st is not None else qadr
    foot_site = st.foot_site if st is not None else foot_site
    set_pose(model, data, qadr, 2.0, q)  # well above the floor: no contact
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, foot_site)
    bias = data.qfrc_bias.copy()  # gravity only, qvel = 0
    weight = float(bias[0] / jacp[2, 0])  # rail row: the cylinders do not act on it
    f_z = weight if loaded else 0.0
    out = []
    for j, name in ((1, "hip"), (2, "knee")):
        r = lk.moment_arm(geom, name, q[j - 1])
        out.append(float((bias[j] - jacp[2, j] * f_z) / r))
    return (out[0], out[1]), weight


def _reference_posture(cfg: Config, model: mujoco.MjModel, geom: LegGeometry,
                       qadr: tuple[int, int, int]):
    s = cfg.section("leg")
    home = model.key_qpos[element_id(model, mujoco.mjtObj.mjOBJ_KEY, "home")]
    fx, fz = lk.foot_position(geom, float(home[qadr[1]]), float(home[qadr[2]]))
    foot_ref = (fx + s["foot_offset_x"], fz + s["foot_offset_z"])
    try:
        q_ref = lk.foot_ik(geom, *foot_ref)
    except ValueError as e:
        raise ConfigError(f"leg.foot_offset_x/z: {e}") from None
    for j, q in zip(HDU_NAMES, q_ref, strict=True):
        lo, hi = geom.joint_range(j)
        if not lo <= q <= hi:
            raise ConfigError(f"leg.foot_offset_x/z: the foot reference needs "
                              f"{j}_joint = {q:.3f} rad, outside its range [{lo}, {hi}]")
    return foot_ref, q_ref


def leg_statics(cfg: Config, model: mujoco.MjModel) -> LegStatics:
    """The `LegStatics` of a configuration on the leg's model (not changed).

    Raises:
        ConfigError: a foot reference out of reach or out of the joints' ranges, or a
            piston reference (preload included) outside its stroke.
    """
    geom = geometry_from_model(model)
    jnt = mujoco.mjtObj.mjOBJ_JOINT
    qadr = tuple(int(model.jnt_qposadr[element_id(model, jnt, j)])
                 for j in ("rail", "hip_joint", "knee_joint"))
    foot_site = element_id(model, mujoco.mjtObj.mjOBJ_SITE, "foot")
    foot_ref, q_ref = _reference_posture(cfg, model, geom, qadr)
    data = mujoco.MjData(model)
    f_hold, weight = holding_forces(model, data, None, q_ref, True, geom=geom, qadr=qadr,
                                    foot_site=foot_site)
    s = cfg.section("leg")
    imp = FootImpedance(s["foot_stiffness_x"], s["foot_stiffness_z"], s["foot_damping_x"],
                        s["foot_damping_z"])
    impedance = map_foot_impedance(geom, q_ref[0], q_ref[1], imp, s["impedance_space"])
    preload = leg_preload(impedance, preloads(MODES[cfg["controller.mode"]]),
                          f_hold if s["preload"] else None)
    x_ref = piston_references(geom, foot_ref, preload)
    # the force school's feedforward of F_hold moves the unloaded leg as far as a preload
    mode = MODES[cfg["controller.mode"]]
    x_weight = piston_references(geom, foot_ref, leg_preload(
        impedance, mode.spring, f_hold if s["preload"] else None))
    for j, n in enumerate(HDU_NAMES):
        x, stroke = x_weight[j], cfg[f"{n}.stroke"]
        if not 0.0 <= x <= stroke:
            raise ConfigError(f"the {n} piston reference {x * 1e3:.1f} mm (preload "
                              f"included) is outside the stroke [0, {stroke * 1e3:g}] mm: "
                              "stiffen leg.foot_stiffness_* or set leg.preload = false")
    standing = geom.foot_radius - lk.foot_position(geom, *q_ref)[1]
    return LegStatics(geom, qadr, foot_site, foot_ref, q_ref, f_hold, weight, impedance,
                      preload, x_ref, standing)
