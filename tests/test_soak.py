"""Soak: 60 s of the bench holding position under random disturbances."""

import os

import numpy as np
import pytest

from legsim.config import load_scenario
from legsim.loop import simulate
from legsim.run import build_rig


def rss_bytes():
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")
def test_sixty_seconds_of_random_load_no_drift_and_flat_memory():
    cfg = load_scenario("bench-position-hold", {
        "sim.duration": 60.0, "load.kind": "random", "load.amplitude": 1000.0,
        "load.offset": 0.0, "load.bandwidth": 10.0, "sim.seed": 3})
    rig = build_rig(cfg)
    samples = []

    def progress(f):
        samples.append((f, rss_bytes()))

    r = simulate(rig, cfg["sim.duration"], cfg["sim.timestep"], cfg["sim.control_rate"],
                 progress=progress)
    assert r.status == "completed", r.message
    s = r.signals
    t = s["t"]
    early = (t > 5) & (t < 15)
    late = t > 50
    dev = s["x_p"] - s["x_r"]
    mean_p = 0.5 * (s["p_1"] + s["p_2"])
    print(f"deviation rms early {np.std(dev[early]):.3e} late {np.std(dev[late]):.3e} m; "
          f"mean chamber pressure {mean_p[early].mean():.4e} -> {mean_p[late].mean():.4e} Pa")
    # no drift: the steady state at the end is the steady state after the start
    assert abs(dev[late].mean() - dev[early].mean()) < 0.2 * np.std(dev[early]) + 1e-7
    assert mean_p[late].mean() == pytest.approx(mean_p[early].mean(), rel=0.01)
    assert np.std(dev[late]) == pytest.approx(np.std(dev[early]), rel=0.3)
    # memory flat: the buffers are allocated up front, nothing grows per step
    rss = [b for f, b in samples if f >= 0.1]
    growth = max(rss) - min(rss)
    print(f"RSS growth over the run {growth / 1e6:.2f} MB")
    assert growth < 5e6
