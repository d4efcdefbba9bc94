"""Keeping numba's on-disk cache of the compiled plant honest (`legsim.jit`, with its sources).

The compiled plant (`legsim.hydraulics.compiled`) also compiles
`legsim.hydraulics.equations`, `legsim.hydraulics.friction` and
`legsim.hydraulics.stiffness`, and the compiled substeps (`legsim.sim.compiled`)
compile the plant: `SOURCES` lists them, and `guard` stamps each cached
function with their hash (`legsim.jit.guard`), so that an edit of one of
them flushes the cache instead of handing back the old physics.
"""

from __future__ import annotations

from pathlib import Path

from legsim import jit

SOURCES = ("legsim.hydraulics.equations", "legsim.hydraulics.friction",
           "legsim.hydraulics.stiffness", "legsim.hydraulics.plant", "legsim.hydraulics.supply",
           "legsim.hydraulics.compiled", "legsim.sim.compiled")
"""The modules whose source goes into the compiled code (by import name, so the
stamp follows a module wherever it moves; `tests/test_plant_jit.py` checks that
every module the compiled code is built from is listed)."""

njit_cached = jit.njit_cached


def source_files() -> list[Path]:
    """The files of `SOURCES`, in order."""
    return jit.source_files(SOURCES)


def sources_hash() -> str:
    """SHA-1 of the compiled sources, in `SOURCES` order."""
    return jit.sources_hash(SOURCES)


def guard(*dispatchers) -> None:
    """Flush the on-disk cache of each numba dispatcher whose `SOURCES` changed.

    Args:
        *dispatchers: ``@njit(cache=True)`` functions.
    """
    jit.guard(*dispatchers, sources=SOURCES)
