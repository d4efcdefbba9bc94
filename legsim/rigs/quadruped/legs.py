"""The quadruped's four `QuadLeg` records, read from its compiled model (the XML is the truth)."""

from __future__ import annotations

import mujoco
import numpy as np

from legsim.kinematics.quadruped import QuadLeg
from legsim.rigs.leg.model import geometry_from_model
from legsim.rigs.leg.model import scene_path as leg_scene_path
from legsim.rigs.quadruped.assembly import LEGS
from legsim.sim.model import custom_numeric, element_id, model_of

LEG_NAMES = tuple(m.name for m in LEGS)
"""FL, FR, HL, HR."""
JOINTS = ("haa", "hip", "knee")
"""Each leg's joints and cylinders, in qpos order."""


def quad_legs(model: mujoco.MjModel) -> tuple[QuadLeg, ...]:
    """The four legs of a compiled quadruped model.

    The planar part is the leg model's own geometry (`geometry_from_model` of
    ``models/hydraulic_leg``: the quadruped's legs are that leg); the hip
    position, leg plane offset and abduction pins are read from the quadruped.
    """
    planar = geometry_from_model(model_of(leg_scene_path()))
    out = []
    for mnt in LEGS:
        n = mnt.name
        sign = mnt.sign * np.array([1.0, float(mnt.side), 1.0])
        hip = np.array([mnt.x, mnt.y, 0.0])
        thigh = model.body_pos[element_id(model, mujoco.mjtObj.mjOBJ_BODY, f"{n}_thigh")]
        rod = model.site_pos[element_id(model, mujoco.mjtObj.mjOBJ_SITE, f"{n}_haa_cyl_rod")]
        base = model.site_pos[element_id(model, mujoco.mjtObj.mjOBJ_SITE, f"{n}_haa_cyl_base")]
        s = float(mnt.side)
        jid = element_id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{n}_haa_joint")
        lo, hi = (float(v) for v in model.jnt_range[jid])
        out.append(QuadLeg(
            name=n, planar=planar, hip=hip, sign=sign, plane_offset=s * float(thigh[1]),
            haa_rod=(s * float(rod[1]), float(rod[2])),
            haa_base=(s * float(base[1]), float(base[2])),
            haa_retracted_length=custom_numeric(model, f"{n}_haa_cylinder_retracted_length"),
            haa_stroke=custom_numeric(model, f"{n}_haa_cylinder_stroke"),
            haa_range=(lo, hi)))
    return tuple(out)
