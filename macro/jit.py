"""The numba compile flags of every ``macro`` kernel, in one place.

Two decorators:

- ``kernel`` = ``numba.njit(cache=True)``: a scalar or array kernel.
- ``hot`` = ``numba.njit(cache=True, _nrt=False)``: a kernel of the element loop that
  allocates nothing and only borrows the arrays its caller holds. Compiled without
  numba's reference counting (NRT): the atomic increments and decrements of every array
  argument and row view are not needed (they cost a quarter of the impact run,
  docs/performance_impact.md). A ``hot`` kernel that allocates does not compile (numba
  TypingError), so the condition cannot be broken silently.

``_nrt`` is an underscore (private) option of ``numba.njit``, mapped to the compiler flag
``nrt`` in ``numba.core.options``; it is verified on numba 0.68. If the installed numba
does not know it, ``hot`` falls back to ``kernel`` (same results, slower), and
``HOT_WITHOUT_NRT`` says which one is in use.

Neither decorator uses ``fastmath`` (it would break the NaN checks) nor ``parallel``
(measured to lose on two cores for these loops). ``inline="always"`` is passed where a
kernel asks for it (``kernel(inline=True)``).

With ``NUMBA_DISABLE_JIT=1`` both return the plain Python function (numba's own
behaviour), which is how CI exercises the pure-Python path of every kernel.

**The machine-code cache cannot go stale.** numba's ``cache=True`` keys a function's
cached code on its own source file only: a kernel that calls (or inlines) a kernel of
another file keeps its stale machine code when only that other file changes. So every
``macro`` kernel is cached in :data:`CACHE_DIR`, a folder named by the SHA-256 of all the
``macro`` sources: any edit of the package gives a new, empty cache (recompiled once),
never old code. Root: ``$NUMBA_CACHE_DIR`` if set, else ``~/.cache/micro-rve/numba``.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from numba import config, njit
from numba.core import cpu

__all__ = ["kernel", "hot", "HOT_WITHOUT_NRT", "CACHE_DIR", "source_fingerprint"]


def source_fingerprint(folder) -> str:
    """SHA-256 (hex) of every ``*.py`` under ``folder``: relative path and bytes, sorted."""
    root = Path(folder)
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(p.relative_to(root).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


CACHE_DIR = (Path(os.environ.get("NUMBA_CACHE_DIR") or Path.home() / ".cache" / "micro-rve"
                  / "numba")
             / f"macro-{source_fingerprint(Path(__file__).resolve().parent)[:16]}")
"""Where the machine code of ``macro`` kernels is cached (named by the package's sources)."""

HOT_WITHOUT_NRT = hasattr(cpu.CPUTargetOptions, "_nrt")
"""True when the installed numba accepts ``_nrt=False`` (``hot`` kernels then run
without reference counting)."""

_HOT_OPTIONS = {"cache": True, "_nrt": False} if HOT_WITHOUT_NRT else {"cache": True}


def _jit(opts, fn):
    """``njit(**opts)(fn)`` with the cache located in CACHE_DIR (numba reads
    ``config.CACHE_DIR`` when the decorator builds the function's cache)."""
    previous = config.CACHE_DIR
    config.CACHE_DIR = str(CACHE_DIR)
    try:
        return njit(**opts)(fn)
    finally:
        config.CACHE_DIR = previous


def _decorate(options, fn, inline):
    opts = dict(options, inline="always") if inline else options
    if fn is None:
        return lambda f: _jit(opts, f)
    return _jit(opts, fn)


def kernel(fn=None, *, inline=False):
    """``@kernel`` / ``@kernel(inline=True)``: ``numba.njit(cache=True)``."""
    return _decorate({"cache": True}, fn, inline)


def hot(fn=None, *, inline=False):
    """``@hot``: ``numba.njit(cache=True, _nrt=False)`` (no reference counting), or
    ``kernel`` where numba refuses the option (see the module docstring)."""
    return _decorate(_HOT_OPTIONS, fn, inline)
