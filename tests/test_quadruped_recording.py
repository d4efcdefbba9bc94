"""The quadruped's recording: twelve cylinders, four ground-reaction arrows, a tab per leg and
the supply's."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from rerun.chunk import RrdReader  # noqa: E402

from legsim.rigs.quadruped.analysis import QuadAnalysis  # noqa: E402
from legsim.run import run  # noqa: E402
from legsim.scenario.files import load_scenario  # noqa: E402
from legsim.viewer.recording import blueprint  # noqa: E402


def test_recording_has_every_cylinder_arrow_and_leg_tab(tmp_path):
    cfg = load_scenario("quad-leg-loss", {"sim.duration": 0.05, "quad.leg_loss_time": 0.02})
    out = run(cfg, tmp_path / "run")
    assert out.result.status == "completed"
    paths = {c.entity_path for c in RrdReader(tmp_path / "run" / "recording.rrd").stream()}
    for leg in ("FL", "FR", "HL", "HR"):
        for j in ("haa", "hip", "knee"):
            assert f"/scene/{leg}_{j}_cylinder/barrel" in paths
            assert f"/scene/{leg}_{j}_cylinder/rod" in paths
        assert f"/scene/ground_reaction/{leg}" in paths
        assert f"/plots/{leg}/force/{leg}_foot_fz" in paths
    assert "/scene/hole" in paths and "/events" in paths
    for sig in ("p_s", "Q_pump", "Q_draw", "power"):  # the shared supply, the default
        assert any(p.startswith("/plots/supply/") and p.endswith(f"supply_{sig}") for p in paths)
    layout = QuadAnalysis(cfg).layout()
    assert [name for name, _ in layout.plot_tabs] == ["supply", "FL", "FR", "HL", "HR"]
    ideal = QuadAnalysis(load_scenario("quad-stance", {"supply.model": "ideal"})).layout()
    assert [name for name, _ in ideal.plot_tabs] == ["FL", "FR", "HL", "HR"]
    assert blueprint(layout) is not None
