"""What a finished bench run means: its events, its metrics and its recording layout."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from legsim.analysis.stall import stall_events
from legsim.config.record import Config
from legsim.rigs.bench.metrics import bench_metrics
from legsim.rigs.bench.model import BENCH_SCENE, piston_offset
from legsim.rigs.spec import RigAnalysis
from legsim.sim.events import Event
from legsim.sim.model import model_of


class BenchAnalysis(RigAnalysis):
    """The bench's `RigAnalysis`, from the configuration alone.

    Args:
        cfg: The run's configuration.
        x_offset: Piston position at ``qpos = 0`` [m]; computed from the model if None.
    """

    def __init__(self, cfg: Config, x_offset: float | None = None):
        self.cfg = cfg
        self.params = cfg.hdu_params("hdu")
        self.x_offset = piston_offset(model_of(BENCH_SCENE)) if x_offset is None else x_offset

    def events(self, signals: Mapping[str, np.ndarray]) -> list[Event]:
        """Reference steps, load releases and stalls of the tested HDU (`legsim.analysis.stall`)."""
        ev = []
        cfg = self.cfg
        if cfg["reference.kind"] == "step":
            ev.append(Event(cfg["reference.time"], "reference_step",
                            f"reference step of {cfg['reference.amplitude'] * 1e3:g} mm"))
        if cfg["load.kind"] == "ramp" and cfg["load.release_time"] >= 0:
            ev.append(Event(cfg["load.release_time"], "release", "load released to zero"))
        if signals["t"].size > 1:
            ev.extend(stall_events("tested", signals["t"], signals["v_p"], self.params))
        return ev

    def metrics(self, signals: Mapping[str, np.ndarray]) -> dict[str, Any]:
        """See `legsim.rigs.bench.metrics.bench_metrics`."""
        return bench_metrics(self.cfg, signals)

    def layout(self) -> Any:
        """See `legsim.rigs.bench.recording.bench_layout`."""
        from legsim.rigs.bench.recording import bench_layout  # imports rerun: only to record
        from legsim.rigs.supply_recording import with_supply_tab

        return with_supply_tab(bench_layout(self.params, model_of(BENCH_SCENE), self.x_offset),
                               self.cfg)
