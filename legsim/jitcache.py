"""Keeping numba's on-disk cache of legsim's compiled code honest.

numba checks a cached function against its own source file only; the
compiled plant (`legsim.plant_jit`) also compiles `legsim.hydraulics`, and
the compiled substeps (`legsim.coupling_jit`) compile the plant. After an
edit of one of those files the cache would hand back the old physics. So
each cached function gets a stamp, a hash of all the sources compiled into
it, next to its cache index; when the stamp differs its cache is flushed and
the function compiles afresh (a few seconds, once).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

SOURCES = ("hydraulics.py", "plant.py", "plant_jit.py", "coupling_jit.py")
"""The files of this package that go into the compiled code."""


def sources_hash() -> str:
    """SHA-1 of the compiled sources, in `SOURCES` order."""
    h = hashlib.sha1()
    here = Path(__file__).parent
    for name in SOURCES:
        h.update((here / name).read_bytes())
    return h.hexdigest()


def guard(*dispatchers) -> None:
    """Flush the on-disk cache of each numba dispatcher whose sources changed.

    Args:
        *dispatchers: ``@njit(cache=True)`` functions.
    """
    digest = sources_hash()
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
