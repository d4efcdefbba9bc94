"""numba compilation with an honest on-disk cache, for any of legsim's compiled code.

numba checks a cached function against its own source file only; compiled
code built from other modules' source (the plant's clones,
`legsim.hydraulics.compiled`; the leg kinematics', `legsim.kinematics.compiled`)
would get the old code back from the cache after an edit of those modules.
So `guard` gives each cached function a stamp, a hash of all the sources
compiled into it, next to its cache index; when the stamp differs its cache
is flushed and the function compiles afresh (a few seconds, once).

Where numba finds no writable folder for its cache (an installed legsim in a
read-only site-packages, with no writable ``~/.cache`` and no
``NUMBA_CACHE_DIR``), `njit_cached` compiles without a cache instead of
failing at import: every process then compiles afresh.

No legsim imports: every layer may use this module.
"""

from __future__ import annotations

import hashlib
import importlib.util
import warnings
from pathlib import Path


def source_files(sources: tuple[str, ...]) -> list[Path]:
    """The files of the modules ``sources`` (import names), in order."""
    out = []
    for name in sources:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ModuleNotFoundError(f"jitcache: compiled source {name} not found")
        out.append(Path(spec.origin))
    return out


def sources_hash(sources: tuple[str, ...]) -> str:
    """SHA-1 of the modules ``sources``' files, in order."""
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


def guard(*dispatchers, sources: tuple[str, ...]) -> None:
    """Flush the on-disk cache of each numba dispatcher whose sources changed.

    Args:
        *dispatchers: ``@njit(cache=True)`` functions.
        sources: The modules compiled into them (import names).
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
