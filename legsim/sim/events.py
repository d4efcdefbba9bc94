"""What a run reports besides its signals: events, and the divergence that stops it."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco


class SimulationDiverged(RuntimeError):
    """A signal left its physical bounds or became non-finite.

    Attributes:
        t: Simulated time [s].
        signal: Name of the offending signal.
        value: Its value.
    """

    def __init__(self, t: float, signal: str, value: float, hint: str = ""):
        self.t, self.signal, self.value = t, signal, value
        tail = f" ({hint})" if hint else ""
        super().__init__(f"simulation diverged at t = {t:.6g} s: {signal} = {value:.6g}{tail}")


@dataclass(frozen=True)
class Event:
    """Something that happened at a time, for the recording and the metrics.

    Attributes:
        t: Time [s].
        kind: Short tag (``"stall"``, ``"touchdown"``, ``"release"``, ...).
        text: Human-readable description.
        level: ``"INFO"``, ``"WARN"`` or ``"ERROR"``.
    """

    t: float
    kind: str
    text: str
    level: str = "INFO"


def check_finite(t: float, names: tuple[str, ...], row: tuple[float, ...]) -> None:
    """Raise `SimulationDiverged` for the first non-finite entry of ``row``."""
    for name, value in zip(names, row, strict=True):
        if not math.isfinite(value):
            raise SimulationDiverged(t, name, value)


BAD_STATE_WARNINGS = tuple(int(w) for w in (
    mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS))
"""MuJoCo's warnings of a state gone bad (it resets the state when it raises them)."""


def check_mujoco_state(t: float, counts) -> None:
    """Raise `SimulationDiverged` for the first of `BAD_STATE_WARNINGS` that has a count.

    Args:
        t: Simulated time [s].
        counts: ``data.warning.number`` (a view: take it once, read it each sample).
    """
    for w in BAD_STATE_WARNINGS:
        n = counts[w]
        if n:
            raise SimulationDiverged(t, f"MuJoCo {mujoco.mjtWarning(w).name}", float(n))
