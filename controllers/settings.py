"""Configuration keys and modes the paper's controllers add to the schema.

Imported by `legsim.config` at its end, so every scenario knows them. The
keys ``controller.stiffness``, ``controller.damping``, ``controller.mass``,
``controller.kp`` and ``controller.kx`` are in the base schema.
"""

from __future__ import annotations

from legsim import config

MODES = ("position", "stiffness", "damping", "impedance", "traditional-impedance")
"""Values of ``controller.mode``."""
DAMPING_LAWS = ("velocity", "literal", "literal-quasistatic")
"""Values of ``controller.damping_law``: the working velocity-feedback reading
(default), eqs. (24)-(34) as written, and those without their ``p'`` terms."""

KEYS = [
    config.Key("controller.feedforward", True, "", "external-load feedforward, eq. (19), in "
               "every mode (position mode included)"),
    config.Key("controller.feedforward_rate_filter", 10.0, "Hz", "cut-off of the low-pass on "
               "eq. (19)'s s (oil-compression) term; 0 drops the term", 0.0, 1e5),
    config.Key("controller.observer_gain", 1e7, "Pa s/m", "load-pressure observer gain g2 "
               "(g1 = 0); lag m_t / (A_p g2)", 0.0, 1e12, lo_open=True),
    config.Key("controller.moving_mass", 1.5, "kg", "controller's model of the mass between "
               "piston and force sensor m_t (observer)", 0.0, 1e4, lo_open=True),
    config.Key("controller.damping_law", "velocity", "", "damping and impedance modes: "
               "'velocity' x_D = x_r - (F + C_D v_f)/K_D, 'literal' eqs. (24)-(34), "
               "'literal-quasistatic' eqs. (30)-(34) without the p' terms",
               choices=DAMPING_LAWS),
    config.Key("controller.velocity_filter", 10.0, "Hz", "velocity law: cut-off of the "
               "first-order filter on the fed-back velocity", 0.0, 1e5, lo_open=True),
    config.Key("controller.damping_compensation", True, "", "velocity law, impedance mode: "
               "subtract the inner loop's own damping K_D/K_v from C_D"),
]

config.register(KEYS)
config.extend_choices("controller.mode", MODES)
