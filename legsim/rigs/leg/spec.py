"""The hydraulic leg as a rig plug-in: keys, checks, rig, analysis."""

from __future__ import annotations

from legsim.config.record import Config
from legsim.rigs.leg.keys import LEG_CONTROLLER_DEFAULTS, LEG_KEYS
from legsim.rigs.spec import RigSpec
from legsim.sensors.params import LEG_PROFILES


def validate(cfg: Config) -> None:
    """The leg's checks before anything is built: reach, joint ranges, strokes.

    Computes the leg's statics on its model (read, not stepped): the foot
    reference within reach and within the joints' ranges, each piston
    reference (preload included) within its stroke.

    Raises:
        legsim.config.key.ConfigError: one line naming the keys.
    """
    from legsim.rigs.leg.control import check_swing
    from legsim.rigs.leg.model import scene_path
    from legsim.rigs.leg.statics import leg_statics
    from legsim.sim.model import model_of

    check_swing(cfg)
    leg_statics(cfg, model_of(scene_path()))


def build(cfg: Config):
    """The live `legsim.rigs.leg.rig.LegRig`."""
    from legsim.rigs.leg.rig import LegRig

    return LegRig(cfg)


def analysis(cfg: Config):
    """The `legsim.rigs.leg.analysis.LegAnalysis` of a configuration."""
    from legsim.rigs.leg.analysis import LegAnalysis

    return LegAnalysis(cfg)


RIG = RigSpec(
    name="leg",
    summary="a planar hydraulic leg of HyQReal2's class on a vertical rail: hip and knee HDUs",
    keys=LEG_KEYS,
    hdu_sections=("hip", "knee"),
    validate=validate,
    build=build,
    analysis=analysis,
    controller_defaults=LEG_CONTROLLER_DEFAULTS,
    key_hints={"load": "leg.pulse_force or leg.random_force (the force on the carriage)",
               "reference": "leg.foot_offset_x or leg.foot_offset_z (the foot reference)",
               "hdu": "hip.* or knee.*", "load_hdu": "hip.* or knee.*"},
    sensor_profiles=LEG_PROFILES,
    references=("position", "force"),
)
