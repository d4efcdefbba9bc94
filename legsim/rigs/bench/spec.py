"""The HDU test bench as a rig plug-in (paper Fig. 4): keys, checks, rig, analysis."""

from __future__ import annotations

from pathlib import Path

from legsim.config.key import ConfigError
from legsim.config.record import Config
from legsim.inputs.loads import LoadFileError, read_table
from legsim.rigs.bench.keys import BENCH_KEYS
from legsim.rigs.spec import RigSpec


def validate(cfg: Config) -> None:
    """The bench's cross-field checks: references and motions in the stroke, a readable table.

    The reference (and the position source's motion about it) must stay
    inside the stroke; a position source applies no load profile.

    Raises:
        ConfigError: one line naming the key.
    """
    stroke = cfg["hdu.stroke"]
    x0 = cfg["reference.initial"]
    if not 0.0 <= x0 <= stroke:
        raise ConfigError(f"reference.initial = {x0:g} m: must be in [0, hdu.stroke "
                          f"({stroke:g} m)]")
    x1 = x0 + cfg["reference.amplitude"]
    if cfg["reference.kind"] == "step" and not 0.0 <= x1 <= stroke:
        raise ConfigError(f"reference.amplitude = {cfg['reference.amplitude']:g} m: the "
                          f"step ends at {x1:g} m, outside the stroke [0, {stroke:g}] m")
    a = abs(cfg["reference.amplitude"])
    if cfg["reference.kind"] == "sine" and not (x0 - a >= 0.0 and x0 + a <= stroke):
        raise ConfigError(f"reference.amplitude = {cfg['reference.amplitude']:g} m: the "
                          f"sine about {x0:g} m leaves the stroke [0, {stroke:g}] m")
    if cfg["load.source"] == "position":
        if cfg["load.kind"] != "none":
            raise ConfigError(f"load.kind = {cfg['load.kind']!r}: the position source "
                              "(load.source = \"position\") applies no load profile; use "
                              "load.kind = \"none\"")
        a = cfg["load.motion_amplitude"]
        if x0 - a < 0.0 or x0 + a > stroke:
            raise ConfigError(f"load.motion_amplitude = {a:g} m: the motion about "
                              f"reference.initial ({x0:g} m) leaves the stroke [0, {stroke:g}] m")
    if cfg["load.kind"] == "table":
        if not cfg["load.file"]:
            raise ConfigError("load.file: must name a CSV file (header t,F) when load.kind = "
                              "\"table\"")
        try:
            read_table(Path(cfg["load.file"]))
        except LoadFileError as e:
            raise ConfigError(f"load.file: {e}") from None


def build(cfg: Config):
    """The live `legsim.rigs.bench.rig.BenchRig`."""
    from legsim.rigs.bench.rig import BenchRig

    return BenchRig(cfg)


def analysis(cfg: Config):
    """The `legsim.rigs.bench.analysis.BenchAnalysis` of a configuration."""
    from legsim.rigs.bench.analysis import BenchAnalysis

    return BenchAnalysis(cfg)


RIG = RigSpec(
    name="bench",
    summary="the HDU test bench: the tested HDU against a load HDU through a load cell",
    keys=BENCH_KEYS,
    hdu_sections=("hdu", "load_hdu"),
    validate=validate,
    build=build,
    analysis=analysis,
    key_hints={"leg": "load.* (the load profile on the tested piston)",
               "hip": "hdu.*", "knee": "hdu.*"},
    references=("position", "force"),
)
