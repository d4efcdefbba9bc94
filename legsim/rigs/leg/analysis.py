"""What a finished leg run means: its events, its metrics and its recording layout."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np

from legsim.config.record import Config
from legsim.rigs.leg.metrics import leg_events, leg_metrics
from legsim.rigs.leg.model import scene_path
from legsim.rigs.leg.signals import HDU_NAMES
from legsim.rigs.leg.statics import LegStatics, leg_statics
from legsim.rigs.spec import RigAnalysis
from legsim.sim.events import Event
from legsim.sim.model import model_of


class LegAnalysis(RigAnalysis):
    """The leg's `RigAnalysis`, from the configuration alone.

    Args:
        cfg: The run's configuration.
        statics: The leg's fixed quantities; computed from the model if None.

    Attributes:
        cfg: The configuration.
        statics: `LegStatics`.
        rate: Control rate [Hz].
        params: `HduParams` per HDU.
        drop_height: ``leg.drop_height`` [m].
        trapdoor_time: ``leg.trapdoor_time`` [s] (< 0: none).
        hold_carriage: ``leg.hold_carriage``.
        standing_height: Rail height of the reference posture standing [m].
        weight: Supported weight [N].
        impedance: The foot impedance mapped to the cylinders.
        geom: Leg geometry.
    """

    def __init__(self, cfg: Config, statics: LegStatics | None = None):
        self.cfg = cfg
        self.statics = st = leg_statics(cfg, self.model) if statics is None else statics
        self.rate = cfg["sim.control_rate"]
        self.params = {n: cfg.hdu_params(n) for n in HDU_NAMES}
        s = cfg.section("leg")
        self.drop_height = s["drop_height"]
        self.trapdoor_time = s["trapdoor_time"]
        self.hold_carriage = s["hold_carriage"]
        self.standing_height = st.standing_height
        self.weight = st.weight
        self.impedance = st.impedance
        self.geom = st.geom

    @property
    def model(self) -> mujoco.MjModel:
        """The leg's MuJoCo model (read only)."""
        return model_of(scene_path())

    def events(self, signals: Mapping[str, np.ndarray]) -> list[Event]:
        """See `legsim.rigs.leg.metrics.leg_events`."""
        return leg_events(self, signals)

    def metrics(self, signals: Mapping[str, np.ndarray]) -> dict[str, Any]:
        """See `legsim.rigs.leg.metrics.leg_metrics`."""
        return leg_metrics(self, signals)

    def layout(self) -> Any:
        """See `legsim.rigs.leg.recording.leg_layout`."""
        from legsim.rigs.leg.recording import leg_layout  # imports rerun: only to record
        from legsim.rigs.supply_recording import with_supply_tab

        return with_supply_tab(leg_layout(self), self.cfg)
