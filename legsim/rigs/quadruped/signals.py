"""The signals a quadruped run records."""

from __future__ import annotations

from legsim.rigs.quadruped.legs import JOINTS, LEG_NAMES

HDU_NAMES = tuple(f"{leg}.{j}" for leg in LEG_NAMES for j in JOINTS)
"""The twelve HDUs, in qpos order: FL.haa, FL.hip, FL.knee, FR.haa, ..."""

HDU_FIELDS = ("x_p", "v_p", "x_r", "x_D", "F", "p_1", "p_2", "x_v", "u", "Q")
"""Per-HDU signals: piston position [m] and velocity [m/s], reference (feedforward shift
included) and desired displacement [m], load the controller gets [N] (estimated, positive
pressing), chamber pressures [Pa], spool [m], command [V], supply flow [m^3/s] (what the
valve draws from the supply: Q_1 if x_v > 0 else Q_2, never negative)."""

FOOT_FIELDS = ("x", "y", "z", "fx", "fy", "fz", "contact", "stance")
"""Per-foot signals, prefixed ``FL.foot.``: centre [m], ground force on the foot [N] (world),
contact (normal force above quad.contact_force), planned stance (1/0)."""

TRUNK = ("trunk.x", "trunk.y", "trunk.z", "trunk.qw", "trunk.qx", "trunk.qy", "trunk.qz",
         "trunk.roll", "trunk.pitch", "trunk.yaw", "trunk.vx", "trunk.vy", "trunk.vz")
"""Trunk position [m], orientation (quaternion), roll/pitch/yaw [rad], velocity (world) [m/s]."""

QUAD_SIGNALS = (
    "t", *TRUNK, "est.height", "est.vx", "v_des", "push_force_y", "hydraulic_power",
    *(f"{leg}.{j}.q" for leg in LEG_NAMES for j in JOINTS),
    *(f"{leg}.foot.{f}" for leg in LEG_NAMES for f in FOOT_FIELDS),
    *(f"{n}.{f}" for n in HDU_NAMES for f in HDU_FIELDS),
)
"""Every recorded signal, in row order (``hydraulic_power``: sum of p_s Q over the HDUs [W])."""
