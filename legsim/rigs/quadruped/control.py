"""The quadruped's HDU controllers from a configuration: `QuadJoints`, or the hybrid.

``quad.swing_mode = "position"`` (the default) makes a force-school
``controller.mode`` hybrid per leg (`controllers.quadruped.hybrid.HybridJoints`):
the position mode while the leg's measured foot force says swing,
``controller.mode`` in stance. The paper's modes are not switched (their
impedance swings the leg; bit for bit the runs without the hybrid), nor is
any mode under ``quad.swing_mode = "same"``. The position mode's settings are
the paper's defaults with the leg's (`legsim.rigs.leg.keys.LEG_CONTROLLER_DEFAULTS`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from controllers.modes import MODES
from controllers.quadruped.hybrid import HybridJoints
from controllers.quadruped.joints import QuadJoints
from controllers.settings import PaperSettings
from legsim.config.key import ConfigError
from legsim.config.record import Config
from legsim.hydraulics.params import HduParams
from legsim.rigs.leg.keys import LEG_CONTROLLER_DEFAULTS


def hybrid_joints(cfg: Config, ground: QuadJoints, models: Sequence[HduParams], dt: float,
                  q_map: tuple[float, float, float]) -> QuadJoints | HybridJoints:
    """``ground`` itself, or the hybrid of a position-mode swing and ``ground`` (module doc).

    Args:
        cfg: The run's configuration.
        ground: The controllers of ``controller.mode``.
        models: The controllers' models of the HDUs (12).
        dt: Control period [s].
        q_map: The impedance's mapping posture [rad].

    Raises:
        ConfigError: ``quad.liftoff_force`` not below ``quad.touchdown_force``.
    """
    s = cfg.section("quad")
    if not s["liftoff_force"] < s["touchdown_force"]:
        raise ConfigError("quad.liftoff_force must be below quad.touchdown_force")
    if s["swing_mode"] == "same" or ground.mode.reference != "force":
        return ground
    fields = PaperSettings.__dataclass_fields__
    settings = PaperSettings().replace(
        **{k: v for k, v in LEG_CONTROLLER_DEFAULTS.items() if k in fields})
    air = QuadJoints(ground.legs, MODES["position"], settings, models, dt, q_map,
                     np.array([s[f"foot_stiffness_{a}"] for a in "xyz"]), np.zeros(3))
    return HybridJoints(air, ground, s["touchdown_force"], s["liftoff_force"])
