"""The signals a quadruped run records."""

from __future__ import annotations

from legsim.rigs.quadruped.legs import JOINTS, LEG_NAMES

HDU_NAMES = tuple(f"{leg}.{j}" for leg in LEG_NAMES for j in JOINTS)
"""The twelve HDUs, in qpos order: FL.haa, FL.hip, FL.knee, FR.haa, ..."""

HDU_FIELDS = ("x_p", "v_p", "x_r", "x_D", "F", "p_1", "p_2", "x_v", "u")
"""Per-HDU signals: piston position [m] and velocity [m/s], reference (feedforward shift
included) and desired displacement [m], load the controller gets [N] (estimated, positive
pressing), chamber pressures [Pa], spool [m], command [V]. The supply flow each HDU
draws, and the hydraulic power, are computed from these after the run
(`legsim.rigs.quadruped.power`)."""

FOOT_FIELDS = ("x", "y", "z", "fx", "fy", "fz", "contact", "stance")
"""Per-foot signals, prefixed ``FL.foot.``: centre [m], ground force on the foot [N] (world),
contact (normal force above quad.contact_force), planned stance (1/0)."""

TRUNK = ("trunk.x", "trunk.y", "trunk.z", "trunk.qw", "trunk.qx", "trunk.qy", "trunk.qz",
         "trunk.roll", "trunk.pitch", "trunk.yaw", "trunk.vx", "trunk.vy", "trunk.vz")
"""Trunk position [m], orientation (quaternion), roll/pitch/yaw [rad], velocity (world) [m/s]."""

QUAD_SIGNALS = (
    "t", *TRUNK, "est.height", "est.vx", "v_des", "push_force_y",
    *(f"{leg}.{j}.q" for leg in LEG_NAMES for j in JOINTS),
    *(f"{leg}.foot.{f}" for leg in LEG_NAMES for f in FOOT_FIELDS),
    *(f"{n}.{f}" for n in HDU_NAMES for f in HDU_FIELDS),
)
"""Every recorded signal, in row order."""

FEET_COLUMN = QUAD_SIGNALS.index(f"{LEG_NAMES[0]}.foot.{FOOT_FIELDS[0]}")
"""Row index of the first per-foot signal (then 4 x `FOOT_FIELDS`)."""
HDU_COLUMN = QUAD_SIGNALS.index(f"{HDU_NAMES[0]}.{HDU_FIELDS[0]}")
"""Row index of the first per-HDU signal (then 12 x `HDU_FIELDS`, to the end)."""
