"""The settings of the force school's modes (``force``, ``force-impedance``), ``controller.*``.

Both modes share the inner force loop, so they share one record, as the
paper's modes share `controllers.settings.PaperSettings`. The loop's gains
are not settings: they are calibrated from the controller's model of its HDU
(`controllers.force_calibration.calibrate`) to the design targets stated
here, so that no scenario tunes them. A scenario of either mode can switch
to the other with ``--set controller.mode=...``; the fields ``stiffness`` and
``damping`` have the paper's names, so a paper scenario that sets only those
(``bench-impedance-release``) runs under ``force-impedance`` too.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from controllers.settings import check_fields, setting

FORCE_SENSORS = ("load_cell", "pressures")
"""Values of ``force_sensor``: the rod load cell's ``F``, or ``A_p (p_1 - p_2)`` from the
chamber pressure transducers."""


@dataclass(frozen=True)
class ForceSettings:
    """Options and design targets of the force loop and the impedance around it, SI units."""

    force_sensor: str = setting("load_cell", "", "force the loop closes on: 'load_cell' (the rod "
                                "load cell) or 'pressures' (A_p (p_1 - p_2) from the chamber "
                                "transducers)", choices=FORCE_SENSORS)
    velocity_compensation: bool = setting(True, "", "add the valve command that supplies the "
                                          "flow A_p v_p the moving piston displaces, at the "
                                          "valve's current pressure drop (Boaventura 2012)")
    compensation_lowpass: bool = setting(False, "", "low-pass the velocity the compensation "
                                         "uses (`controllers.velocity_compensation`): for an "
                                         "HDU that drives a light free load (the leg's links "
                                         "in the air: a leg applies it only there); the "
                                         "leg's default is true")
    compensation_filter: float = setting(0.0, "Hz", "that low-pass's cut-off; 0: the rule, the "
                                         "largest cut-off that drains less damping from a free "
                                         "load's oil column than the leakage gives it", 0.0, 1e6)
    phase_margin: float = setting(60.0, "deg", "calibration: phase margin of the blocked-rod "
                                  "force loop at its crossover (sets the P gain)", 20.0, 85.0)
    integral: bool = setting(True, "", "calibration: a PI whose zero sits on the model's "
                             "leakage pole (k_i = k_p w_l: no slow tail); false: a P loop")
    design_delay: int = setting(1, "-", "calibration: control samples of I/O delay the loop is "
                                "designed for (the lab sensors' one sample)", 0, 10)
    design_velocity_filter: float = setting(0.0, "Hz", "calibration: the velocity the "
                                            "compensation's filter is designed for: the low-pass "
                                            "of the differentiated displacement; 0: a velocity "
                                            "read directly (no filter needed). Default: the "
                                            "sensors' (sensors.velocity_filter if "
                                            "sensors.velocity_source = 'differentiated', else 0)",
                                            0.0, 1e5)
    stiffness: float = setting(1e6, "N/m", "force-impedance: desired stiffness K in "
                               "F_d = K (x_r - x_p) + D (v_r - v_p) + F_ff", 0.0, 1e9)
    damping: float = setting(0.0, "N s/m", "force-impedance: desired damping D", 0.0, 1e8)

    def __post_init__(self) -> None:
        """Every field within its range."""
        check_fields(self)

    def replace(self, **changes: Any) -> ForceSettings:
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)
