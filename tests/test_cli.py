"""The command line end to end: files written, recording readable, clear errors."""

import json
import subprocess
import sys

import numpy as np
import pytest
from rerun.chunk import RrdReader

from legsim.cli import main

SIGNALS = ("t", "x_r", "x_p", "v_p", "F", "F_ref", "p_1", "p_2", "p_L", "x_v", "u")


def legsim(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "legsim.cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


@pytest.fixture(scope="module")
def step_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "step"
    r = legsim("run", "bench-position-step", "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out, r


def test_run_writes_all_four_files(step_run):
    out, r = step_run
    assert sorted(p.name for p in out.iterdir()) == [
        "metrics.json", "recording.rrd", "scenario.toml", "signals.npz"]
    assert "rerun " in r.stdout  # tells how to open the recording


def test_signals_are_whole_and_the_step_is_calibrated(step_run):
    out, _ = step_run
    s = np.load(out / "signals.npz")
    n = s["t"].size
    assert n == 501  # 0.5 s at 1 kHz, both ends
    for k in SIGNALS:
        assert s[k].shape == (n,), k
        assert np.all(np.isfinite(s[k])), k
    # rise time from the signals themselves, independent of metrics.py
    t, x = s["t"], s["x_p"]
    y = (x - 0.025) / 0.005
    t10 = t[np.argmax(y >= 0.1)]
    t90 = t[np.argmax(y >= 0.9)]
    assert 0.030 <= t90 - t10 <= 0.050
    assert y.max() - 1 < 0.05
    assert abs(y[-50:].mean() - 1) < 0.01
    assert s["p_1"].min() >= 0 and s["p_1"].max() <= 21e6
    assert s["p_2"].min() >= 0 and s["p_2"].max() <= 21e6
    m = json.loads((out / "metrics.json").read_text())
    for k in ("sim_time_s", "wall_time_s", "steps", "real_time_factor", "rise_time_s",
              "overshoot", "steady_state_error_m"):
        assert k in m, k
    assert m["steps"] == 5000 and m["sim_time_s"] == pytest.approx(0.5)
    assert m["rise_time_s"] == pytest.approx(t90 - t10, abs=1.5e-3)


def test_recording_reads_back_with_the_logged_signals(step_run):
    out, _ = step_run
    s = np.load(out / "signals.npz")
    found = {}
    for chunk in RrdReader(str(out / "recording.rrd")).stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            if name.endswith("Scalars:scalars"):
                col = batch.column(name).to_pylist()
                found.setdefault(chunk.entity_path, []).extend(v[0] for v in col)
    x_p = np.array(found["/plots/position/x_p"])
    assert x_p.size == s["x_p"].size
    np.testing.assert_allclose(x_p, s["x_p"] * 1e3)  # logged in mm
    p1 = np.array(found["/plots/pressure/p_1"])
    np.testing.assert_allclose(p1, s["p_1"] * 1e-6)
    assert "/plots/force/F" in found and "/plots/valve/x_v" in found


def test_scenario_toml_reruns_the_same_run(step_run, tmp_path):
    out, _ = step_run
    r = legsim("run", str(out / "scenario.toml"), "--out", str(tmp_path / "again"), "--no-rrd")
    assert r.returncode == 0, r.stderr
    a, b = np.load(out / "signals.npz"), np.load(tmp_path / "again" / "signals.npz")
    for k in a.files:
        np.testing.assert_array_equal(a[k], b[k])


def test_position_hold_reports_stiffness(tmp_path):
    r = legsim("run", "bench-position-hold", "--out", str(tmp_path / "h"), "--no-rrd")
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "h" / "metrics.json").read_text())
    assert m["stiffness_static_N_per_m"] > 1e6 and m["stiffness_dynamic_N_per_m"] > 1e6
    assert "stiffness_static_N_per_m" in r.stdout


def test_list_shows_every_scenario_with_a_description(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "bench-position-step" in out and "bench-position-hold" in out
    for line in out.strip().splitlines():
        assert len(line.split(None, 1)) == 2, line


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["run", "no-such-scenario"], "unknown scenario"),
        (["run", "bench-position-step", "--set", "controller.stiffnes=1e6"],
         "did you mean controller.stiffness?"),
        (["run", "bench-position-step", "--set", "hdu.supply_pressure=-1"],
         "hdu.supply_pressure = -1 Pa"),
        (["run", "bench-position-step", "--set", "sim.timestep=abc"], "must be a number"),
        (["run", "bench-position-step", "--set", "load.kind=squre"], "allowed: none, step"),
        (["run", "bench-position-step", "--set", "nonsense"], "expected KEY=VALUE"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, fragment, capsys, tmp_path):
    code = main([*args, "--out", str(tmp_path / "x")] if args[0] == "run" else args)
    err = capsys.readouterr().err
    assert code == 2
    assert fragment in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
