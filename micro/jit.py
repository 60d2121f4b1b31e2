"""The numba decorators of ``micro/``: the JIT flags are chosen here, once.

``kernel = njit(cache=True)``.  Why these flags:

- ``cache=True``: the compiled machine code is stored on disk, so a fresh process (a
  test run, ``rve compress``) loads it instead of compiling for seconds. numba keys a
  function's cache on its own source file only, so a kernel that calls a kernel of another
  file could keep stale code; the cache folder is therefore named by the SHA-256 of every
  ``micro`` source (:data:`CACHE_DIR`; the same rule as ``macro/jit.py``, which micro may
  not import): an edit of the package gives a new, empty cache.  Containers that cross a kernel boundary are module-level
  ``collections.namedtuple`` classes (e.g. :class:`micro.kernels.PairList`), which the
  cache can key on.
- no ``fastmath``: it lets LLVM assume no NaN/inf, which breaks the NaN checks of the
  relaxation (a non-finite force must stop it, not pass silently).
- no ``parallel``: on the 2-core machines this runs on, threads have not been measured to
  win for these kernels (DESIGN.md section 8: measure first).
- no private ``_nrt=False`` (macro/ uses it on allocation-free kernels): the micro kernels
  allocate (pair lists, cell lists), which needs numba's reference counting.

``inline_kernel`` adds ``inline="always"`` (numba IR inlining) for the few small helpers
called inside hot loops (the Hertz/linear law, the minimum image).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from numba import config, njit

__all__ = ["kernel", "inline_kernel", "CACHE_DIR"]

_ROOT = Path(__file__).resolve().parent
_SHA = hashlib.sha256(b"".join(p.relative_to(_ROOT).as_posix().encode() + b"\0" + p.read_bytes()
                               for p in sorted(_ROOT.rglob("*.py")))).hexdigest()
CACHE_DIR = (Path(os.environ.get("NUMBA_CACHE_DIR") or Path.home() / ".cache" / "micro-rve"
                  / "numba") / f"micro-{_SHA[:16]}")
"""Where the machine code of ``micro`` kernels is cached (named by the package's sources)."""


def _cached(**options):
    """A decorator ``njit(cache=True, **options)`` whose cache lives in CACHE_DIR."""
    def decorate(fn):
        previous = config.CACHE_DIR
        config.CACHE_DIR = str(CACHE_DIR)
        try:
            return njit(cache=True, **options)(fn)
        finally:
            config.CACHE_DIR = previous
    return decorate


kernel = _cached()
inline_kernel = _cached(inline="always")
