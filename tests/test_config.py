"""The configuration: each rig's keys, foreign keys refused, checks before anything is built."""

import inspect

import pytest

from controllers.base import ForceReference, HduMeasurement
from controllers.leg import LegController
from controllers.leg_impedance import map_foot_impedance
from controllers.modes import MODES, make
from controllers.settings import PaperSettings
from legsim.cli import main
from legsim.config.key import ConfigError
from legsim.hydraulics.params import HduParams
from legsim.rigs.table import RIGS
from legsim.scenario.files import list_scenarios, load_scenario
from legsim.scenario.resolve import resolve, with_overrides
from legsim.scenario.schema import every_schema, schema

BENCH_ONLY = ("reference.", "load.", "hdu.", "load_hdu.")
LEG_ONLY = ("hip.", "knee.", "leg.", "sensors.encoder_", "sensors.foot_force_")


@pytest.mark.parametrize(("scenario", "key", "hint"), [
    ("leg-drop", "load.amplitude", "leg.random_force"),
    ("leg-drop", "hdu.stroke", "hip.stroke or knee.stroke"),
    ("leg-stance", "reference.initial", "leg.foot_offset_z"),
    ("bench-position-step", "hip.stroke", "hdu.stroke"),
    ("bench-position-step", "leg.drop_height", "load."),
])
def test_a_key_of_the_other_rig_is_refused_with_the_nearest_key(scenario, key, hint):
    with pytest.raises(ConfigError, match="does not apply to the") as e:
        load_scenario(scenario, {key: 1.0})
    assert hint in str(e.value) and "\n" not in str(e.value)


def test_the_cli_refuses_a_foreign_key_with_exit_2_and_one_line(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", "leg-drop", "--set", "load.amplitude=500", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "load.amplitude: does not apply to the leg rig" in err and "did you mean" in err


def test_each_rig_has_only_its_own_keys():
    for mode in MODES:
        bench, leg = schema("bench", mode), schema("leg", mode)
        assert not [k for k in bench if k.startswith(LEG_ONLY)]
        assert not [k for k in leg if k.startswith(BENCH_ONLY)]
        shared = set(bench) & set(leg)
        assert all(k == "description" or k.startswith(("sim.", "controller.", "sensors.", "model.",
                                                       "supply."))
                   for k in shared)


def test_a_leg_runs_scenario_toml_holds_only_the_legs_keys(tmp_path):
    assert main(["run", "leg-stance", "--set", "sim.duration=0.05", "--out",
                 str(tmp_path / "r"), "--no-rrd", "--quiet"]) == 0
    text = (tmp_path / "r" / "scenario.toml").read_text()
    tables = {line.strip("[]") for line in text.splitlines() if line.startswith("[")}
    assert tables == {"sim", "controller", "sensors", "model", "supply", "hip", "knee", "leg"}
    cfg = load_scenario(str(tmp_path / "r" / "scenario.toml"))  # and it reads back whole
    assert cfg.values == load_scenario("leg-stance", {"sim.duration": 0.05}).values


def test_the_leg_declares_its_controller_defaults_once():
    leg, bench = resolve({"sim.model": "leg"}), resolve({"sim.model": "bench"})
    assert leg["controller.feedforward"] is False and leg["controller.velocity_filter"] == 5.0
    assert bench["controller.feedforward"] is True and bench["controller.velocity_filter"] == 10.0
    assert resolve({"sim.model": "leg", "controller.feedforward": True})["controller.feedforward"]
    assert RIGS["leg"].controller_defaults == {"feedforward": False, "velocity_filter": 5.0,
                                               "compensation_lowpass": True}


def test_hip_and_knee_errors_surface_before_anything_is_built(monkeypatch):
    import legsim.rigs.leg.rig as leg_rig

    def never(*a, **k):
        raise AssertionError("the rig was built before the configuration was checked")

    monkeypatch.setattr(leg_rig.LegRig, "__init__", never)
    with pytest.raises(ConfigError, match=r"hip\.supply_pressure = 400000 Pa: must be greater "
                                          r"than hip\.return_pressure"):
        load_scenario("leg-drop", {"hip.supply_pressure": 4e5})
    with pytest.raises(ConfigError, match="knee.static_friction"):
        load_scenario("leg-drop", {"knee.static_friction": 1.0, "knee.coulomb_friction": 50.0})
    # the reach checks: a foot reference out of reach, a piston reference outside its stroke
    with pytest.raises(ConfigError, match="leg.foot_offset_x/z"):
        load_scenario("leg-drop", {"leg.foot_offset_z": 0.3})
    with pytest.raises(ConfigError, match="outside the stroke"):
        load_scenario("leg-stance", {"controller.mode": "stiffness",
                                     "leg.foot_stiffness_z": 500.0, "leg.foot_stiffness_x": 500.0})


def test_an_unknown_mode_is_a_config_error_on_every_rig():
    for rig in RIGS:
        with pytest.raises(ConfigError, match="controller.mode = 'admittance': unknown; "
                                              "allowed: position, stiffness"):
            resolve({"sim.model": rig, "controller.mode": "admittance"})


def test_controllers_get_typed_frozen_settings_not_dictionaries():
    s = load_scenario("bench-impedance-sine").record("controller", PaperSettings)
    assert isinstance(s, PaperSettings) and s.stiffness == 1e6 and s.damping == 5e4
    with pytest.raises(AttributeError):
        s.damping = 0.0  # frozen
    with pytest.raises(TypeError, match="PaperSettings"):
        make("impedance", {"stiffness": 1e6, "damping": 5e4}, HduParams(), 1e-3)
    with pytest.raises(ValueError, match="velocity_filter"):
        PaperSettings(velocity_filter=0.0)


def test_every_mode_and_the_force_and_leg_controllers_share_one_interface():
    from controllers.base import Controller
    from controllers.force import ForceController

    for mode in MODES.values():
        c = mode.build(mode.settings(), HduParams(), 1e-3)
        assert isinstance(c, Controller)
        ref = ForceReference(0.025) if mode.reference == "force" else 0.025
        c.reset(ref, HduMeasurement(0.025, 0.0, 0.0))
        assert c.update(ref, HduMeasurement(0.025, 0.0, 0.0)) == pytest.approx(0.0, abs=1e-9)
    assert issubclass(ForceController, Controller) and issubclass(LegController, Controller)


def test_the_impedance_space_has_no_code_default():
    """The documented default lives in the configuration (leg.impedance_space = cylinder)."""
    for f in (map_foot_impedance, LegController.__init__):
        assert inspect.signature(f).parameters["space"].default is inspect.Parameter.empty
    assert load_scenario("leg-drop")["leg.impedance_space"] == "cylinder"


def test_with_overrides_moves_between_rigs_and_keeps_only_the_keys_that_apply():
    cfg = load_scenario("bench-position-step")
    leg = with_overrides(cfg, {"sim.model": "leg"})
    assert leg.rig == "leg" and not [k for k in leg.values if k.startswith(BENCH_ONLY)]


def test_every_shipped_scenario_resolves():
    for name, _ in list_scenarios():
        cfg = load_scenario(name)
        assert set(cfg.values) == set(schema(cfg.rig, cfg["controller.mode"]))


def test_legsim_keys_lists_one_rigs_keys_and_marks_the_rest(capsys):
    assert main(["keys", "--rig", "leg"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = [line.split(" ", 1)[0] for line in lines]
    # every mode the leg runs (the paper's and, since issue 13, the force school's)
    assert set(names) == {k for (rig, _), keys in every_schema().items() if rig == "leg"
                          for k in keys}
    assert set(schema("leg", "position")) < set(names)
    assert "controller.feedforward = True; leg rig: False" in "\n".join(lines)
    assert main(["keys", "load."]) == 0
    assert all("(bench only)" in line for line in capsys.readouterr().out.splitlines())
    assert main(["keys", "--rig", "boat"]) == 2
