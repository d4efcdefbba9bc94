"""Keeping numba's on-disk cache of legsim's compiled code honest.

numba checks a cached function against its own source file only; the
compiled plant (`legsim.hydraulics.compiled`) also compiles `legsim.hydraulics.equations`,
`legsim.hydraulics.friction` and `legsim.hydraulics.stiffness`, and
the compiled substeps (`legsim.sim.compiled`) compile the plant. After an
edit of one of those files the cache would hand back the old physics. So
each cached function gets a stamp, a hash of all the sources compiled into
it, next to its cache index; when the stamp differs its cache is flushed and
the function compiles afresh (a few seconds, once).

Where numba finds no writable folder for its cache (an installed legsim in a
read-only site-packages, with no writable ``~/.cache`` and no
``NUMBA_CACHE_DIR``), `njit_cached` compiles without a cache instead of
failing at import: every process then compiles afresh.
"""

from __future__ import annotations

import hashlib
import importlib.util
import warnings
from pathlib import Path

SOURCES = ("legsim.hydraulics.equations", "legsim.hydraulics.friction",
           "legsim.hydraulics.stiffness", "legsim.hydraulics.plant",
           "legsim.hydraulics.compiled", "legsim.sim.compiled")
"""The modules whose source goes into the compiled code (by import name, so the
stamp follows a module wherever it moves; `tests/test_plant_jit.py` checks that
every module the compiled code is built from is listed)."""


def source_files(sources: tuple[str, ...] = SOURCES) -> list[Path]:
    """The files of ``sources`` (module import names; `SOURCES` by default), in order."""
    out = []
    for name in sources:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ModuleNotFoundError(f"jitcache: compiled source {name} not found")
        out.append(Path(spec.origin))
    return out


def sources_hash(sources: tuple[str, ...] = SOURCES) -> str:
    """SHA-1 of the compiled sources, in order (`SOURCES` by default)."""
    h = hashlib.sha1()
    for path in source_files(sources):
        h.update(path.read_bytes())
    return h.hexdigest()


def njit_cached(fn):
    """``numba.njit(cache=True)(fn)``, or ``njit(fn)`` where numba has nowhere to cache it."""
    from numba import njit

    try:
        return njit(cache=True)(fn)
    except RuntimeError as e:  # "cannot cache function ...: no locator available for file ..."
        if "no locator available" not in str(e):
            raise
        warnings.warn("legsim: numba finds no writable cache folder (next to the installed "
                      "package, or ~/.cache/numba); the compiled code is compiled in every "
                      "process. Set NUMBA_CACHE_DIR to a writable folder to keep it.",
                      RuntimeWarning, stacklevel=1)  # one line, not one per function
        return njit(fn)


def guard(*dispatchers, sources: tuple[str, ...] = SOURCES) -> None:
    """Flush the on-disk cache of each numba dispatcher whose sources changed.

    Args:
        *dispatchers: ``@njit(cache=True)`` functions.
        sources: The modules compiled into them (import names), besides their own
            file (which numba checks itself); `SOURCES`, the plant's, by default.
    """
    digest = sources_hash(sources)
    for f in dispatchers:
        cache = getattr(f, "_cache", None)
        path = getattr(cache, "cache_path", None)
        if path is None:
            continue
        stamp = Path(path) / f"{f.py_func.__module__}.{f.py_func.__qualname__}.legsim-sources"
        try:
            if stamp.is_file() and stamp.read_text() == digest:
                continue
            cache.flush()
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest)
        except OSError:
            continue
