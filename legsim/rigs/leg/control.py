"""The leg's controller from a configuration: one `LegController`, or the hybrid switch.

``leg.swing_mode = "position"`` makes the leg hybrid
(`controllers.leg_switch.SwitchingLegController`): the position mode in the
air, ``controller.mode`` (a force-school mode) on the ground. The position
mode's settings are the paper's defaults with the leg's
(`legsim.rigs.leg.keys.LEG_CONTROLLER_DEFAULTS`): the scenario's
``controller.*`` keys are the ground mode's.
"""

from __future__ import annotations

from controllers.leg import LegController
from controllers.leg_impedance import FootImpedance
from controllers.leg_switch import SwitchingLegController
from controllers.modes import MODES
from controllers.settings import PaperSettings
from legsim.config.key import ConfigError
from legsim.config.record import Config
from legsim.hydraulics.params import HduParams
from legsim.rigs.leg.keys import LEG_CONTROLLER_DEFAULTS
from legsim.rigs.leg.statics import LegStatics


def check_swing(cfg: Config) -> None:
    """A hybrid leg needs a force-school ground mode.

    Raises:
        ConfigError: ``leg.swing_mode`` set with a mode of the paper.
    """
    if cfg["leg.swing_mode"] != "none" and MODES[cfg["controller.mode"]].reference != "force":
        raise ConfigError(f"leg.swing_mode = {cfg['leg.swing_mode']!r} switches to a force-"
                          f"school mode on the ground; controller.mode = "
                          f"{cfg['controller.mode']!r} is not one (use force-impedance)")
    if not cfg["leg.liftoff_force"] < cfg["leg.touchdown_force"]:
        raise ConfigError("leg.liftoff_force must be below leg.touchdown_force")


def leg_controller(cfg: Config, st: LegStatics, models: tuple[HduParams, HduParams],
                   period: float) -> LegController | SwitchingLegController:
    """The leg's controller for a configuration (see the module doc).

    Args:
        cfg: The run's configuration.
        st: The leg's statics.
        models: Each controller's model of its HDU (hip, knee).
        period: Control period [s].
    """
    s = cfg.section("leg")
    mode = MODES[cfg["controller.mode"]]
    imp = FootImpedance(s["foot_stiffness_x"], s["foot_stiffness_z"],
                        s["foot_damping_x"], s["foot_damping_z"])
    hold = st.f_hold if s["preload"] else None

    def build(m, settings) -> LegController:
        return LegController(st.geom, m, settings, models, period, st.foot_ref, imp,
                             s["impedance_space"], hold, s["liftoff_force"])

    ground = build(mode, cfg.record("controller", mode.settings))
    if s["swing_mode"] == "none":
        return ground
    fields = PaperSettings.__dataclass_fields__
    air = build(MODES["position"], PaperSettings().replace(
        **{k: v for k, v in LEG_CONTROLLER_DEFAULTS.items() if k in fields}))
    return SwitchingLegController(air, ground, s["touchdown_force"], s["liftoff_force"])
