"""The run loop: physics at ``sim.timestep``, controllers at ``sim.control_rate``.

A `Rig` (the bench, the leg) owns its MuJoCo model, its cylinders and its
controllers. The loop only sequences them::

    for each control sample k (t_k = k / rate):
        mj_step1                      fresh kinematics
        row = rig.sample(t_k)         sensors -> controllers -> held commands;
                                      the row of recorded signals (and of the
                                      shared supply, if the coupling has one)
        rig.check(t_k, row)           divergence -> SimulationDiverged
        coupling.substeps(N, dt)      N physics steps with held commands:
                                      step2, then (step1, step2) N - 1 times

Signals are recorded into a preallocated array at the control rate. A run
ends ``completed``, ``interrupted`` (Ctrl-C or SIGTERM) or ``diverged``; in
the last two cases the result holds every sample taken up to that moment.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from legsim.sim.coupling import Coupling
from legsim.sim.events import Event, SimulationDiverged


@dataclass
class RunResult:
    """What a run produced.

    Attributes:
        signals: 1-D arrays of equal length, sampled at the control rate, SI units.
        status: ``"completed"``, ``"interrupted"`` or ``"diverged"``.
        message: Why the run stopped early, or empty.
        steps: Physics steps taken.
        wall_time_s: Wall-clock time of the loop [s].
        events: Events found during or after the run.
    """

    signals: dict[str, np.ndarray]
    status: str
    message: str
    steps: int
    wall_time_s: float
    events: list[Event] = field(default_factory=list)

    @property
    def sim_time_s(self) -> float:
        """Simulated time reached [s]."""
        t = self.signals.get("t")
        return float(t[-1]) if t is not None and t.size else 0.0


class Rig(ABC):
    """A model with its cylinders and controllers, sampled by the loop.

    What a finished run means (its events, metrics and recording) is not the
    live rig's business: it is computed from the configuration and the
    signals alone (`legsim.rigs.spec.RigAnalysis`); `analysis` hands over the
    one this rig already holds, so nothing is computed twice.

    Attributes:
        coupling: The MuJoCo coupling of the rig's cylinders.
        signal_names: Names of the columns `sample` returns, in order.
    """

    coupling: Coupling
    signal_names: tuple[str, ...]

    @abstractmethod
    def sample(self, k: int, t: float) -> tuple[float, ...] | np.ndarray:
        """Read sensors, run the controllers, hold their commands; return the row.

        The row is a tuple, or a 1-D array the rig may reuse: the loop copies it
        before the next sample.
        """

    @abstractmethod
    def check(self, t: float, row: tuple[float, ...] | np.ndarray) -> None:
        """Raise `SimulationDiverged` if the row is not physical."""

    @abstractmethod
    def analysis(self) -> Any:
        """The `legsim.rigs.spec.RigAnalysis` of this rig's configuration."""


def signal_names(rig: Rig) -> tuple[str, ...]:
    """The columns a run of ``rig`` records: the rig's, then its shared supply's if any."""
    supply = rig.coupling.supply
    return rig.signal_names + (supply.signal_names if supply is not None else ())


def simulate(
    rig: Rig,
    duration: float,
    timestep: float,
    control_rate: float,
    progress: Callable[[float], None] | None = None,
) -> RunResult:
    """Run ``rig`` for ``duration`` [s] of simulated time.

    Args:
        rig: The rig, at its initial state.
        duration: Simulated time [s].
        timestep: Physics step [s]; divides the control period.
        control_rate: Controller rate [Hz].
        progress: Called now and then with the fraction done, if given.

    Returns:
        The `RunResult`; never raises for divergence or interruption.
    """
    period = 1.0 / control_rate
    n_sub = round(period / timestep)
    n_ctrl = round(duration * control_rate) + 1
    names = signal_names(rig)
    n_rig = len(rig.signal_names)
    supply = rig.coupling.supply
    buf = np.full((n_ctrl, len(names)), np.nan)
    coupling = rig.coupling
    model, data = coupling.model, coupling.data
    model.opt.timestep = timestep
    status, message, k = "completed", "", 0
    every = max(1, n_ctrl // 100)
    wall0 = time.perf_counter()
    step1 = coupling.step1
    substeps = coupling.substeps
    try:
        for k in range(n_ctrl):
            t = k * period
            step1()
            row = rig.sample(k, t)
            buf[k, :n_rig] = row
            if supply is not None:
                buf[k, n_rig:] = supply.row()
            rig.check(t, row)
            if k == n_ctrl - 1:
                k += 1
                break
            substeps(n_sub, timestep)
            if progress is not None and k % every == 0:
                progress(k / n_ctrl)
    except KeyboardInterrupt:
        status, message = "interrupted", f"interrupted at t = {k * period:.6g} s"
    except SimulationDiverged as e:
        status, message = "diverged", str(e)
        k += 1  # keep the offending sample
    wall = time.perf_counter() - wall0
    if progress is not None:
        progress(1.0)
    n = min(k, n_ctrl)
    signals = {name: buf[:n, i].copy() for i, name in enumerate(names)}
    steps = int(round(data.time / timestep))
    return RunResult(signals, status, message, steps, wall)
