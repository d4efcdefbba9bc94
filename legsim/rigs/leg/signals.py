"""The signals a leg run records, and the contact threshold that makes ``foot_contact``."""

from __future__ import annotations

HDU_NAMES = ("hip", "knee")
"""The leg's HDUs, in signal order."""

CONTACT_FORCE_N = 1.0
"""Ground reaction above which the foot counts as in contact [N]."""

HDU_FIELDS = ("x_p", "v_p", "x_r", "x_D", "F", "p_1", "p_2", "p_L", "p_L_hat", "x_v", "u",
              "F_d")
"""Per-HDU signals, prefixed ``hip.`` and ``knee.``: piston position [m] and
velocity [m/s], reference (coupling included) and desired displacement [m],
load the controller gets [N] (positive pressing: the quasi-static load estimated from
the encoders and the foot force sensor, `legsim.rigs.leg.sensing`; under the force school,
the rod load cell's reading), chamber and load pressures [Pa],
observed load pressure [Pa] (NaN without an observer), spool [m], command [V], desired
force of the HDU's force loop [N] (the force school; NaN under the paper's modes)."""

MEASURED_FIELDS = ("x_p", "v_p", "p_1", "p_2")
"""Per-HDU readings of its sensors, prefixed ``hip.meas.`` and ``knee.meas.``: piston
position [m] and velocity [m/s], chamber pressures [Pa] (the load ``F`` the controller
gets is ``hip.F``, estimated from the encoders and the foot force sensor)."""

LEG_SIGNALS = (
    "t", "carriage_z", "foot_x", "foot_z", "foot_force_z", "foot_contact",
    "hip.q", "knee.q", "carriage_force_z",
    *(f"hip.{f}" for f in HDU_FIELDS), *(f"knee.{f}" for f in HDU_FIELDS),
    *(f"{n}.meas.{f}" for n in HDU_NAMES for f in MEASURED_FIELDS),
)
"""Recorded signals: time [s]; rail height = hip axis height [m]; foot centre,
world x and z [m]; vertical ground reaction [N]; foot contact (1 if the
reaction exceeds `CONTACT_FORCE_N`); joint angles [rad] (with ``carriage_z``
the whole configuration, for the 3D replay); external force on the carriage
[N] (positive down); then the per-HDU signals of `HDU_FIELDS`; then what the HDUs'
sensors read (`MEASURED_FIELDS`)."""
