"""Memory estimate of a DEM run and the limit it must stay under (checked before allocating).

The estimate is linear in the number of particles N: ``BASE_BYTES + BYTES_PER_PARTICLE N``.
Measured peak resident memory of ``compress`` (jittered BCC, one step, statistics on;
this machine, 2026-12-13): 1.36 kB per particle at N = 128 000 and 1.29 kB at 432 000
above a base of ~190 MB (interpreter, NumPy/SciPy/ASE/numba and the compiled kernels):
positions, radii, forces, FIRE velocities and copies, the Verlet list (~8 entries per
particle, 88 B each with its cache and history), the cell list, the statistics.  We
round up to 1.5 kB and 256 MiB.

The limit: the environment variable ``MICRO_RVE_MEMORY_LIMIT`` (bytes, or with a binary
suffix K, M, G, T: "8G"), default half the physical memory of the machine.
"""

from __future__ import annotations

import os

__all__ = ["BYTES_PER_PARTICLE", "BASE_BYTES", "packing_memory_bytes", "memory_limit_bytes",
           "check_packing_memory", "MEMORY_LIMIT_ENV"]

BYTES_PER_PARTICLE = 1500
BASE_BYTES = 256 * 2**20
MEMORY_LIMIT_ENV = "MICRO_RVE_MEMORY_LIMIT"
_SUFFIX = {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


def packing_memory_bytes(n_particles: int) -> int:
    """Estimated peak memory [bytes] of relaxing/compressing a packing of N particles."""
    return int(BASE_BYTES + BYTES_PER_PARTICLE * int(n_particles))


def _physical_memory() -> int:
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # not POSIX: assume 8 GiB
        return 8 * 2**30


def memory_limit_bytes() -> int:
    """The limit [bytes]: ``MICRO_RVE_MEMORY_LIMIT`` or half the physical memory."""
    raw = os.environ.get(MEMORY_LIMIT_ENV, "").strip()
    if not raw:
        return _physical_memory() // 2
    text = raw.upper().removesuffix("B").removesuffix("I")
    scale = _SUFFIX.get(text[-1:], 1) if text else 1
    number = text[:-1] if text[-1:] in _SUFFIX else text
    try:
        value = float(number) * scale
    except ValueError:
        value = -1.0
    if not (value > 0.0):
        raise ValueError(f"{MEMORY_LIMIT_ENV} = {raw!r} is out of range; allowed a positive "
                         "number of bytes, optionally with K, M, G or T (e.g. 8G)")
    return int(value)


def check_packing_memory(n_particles: int, what: str) -> None:
    """ValueError (naming ``what``, e.g. "cells = 1000") if N particles would need more
    memory than :func:`memory_limit_bytes`."""
    need = packing_memory_bytes(n_particles)
    limit = memory_limit_bytes()
    if need > limit:
        raise ValueError(f"{what} is out of range: {int(n_particles)} particles need about "
                         f"{need / 2**30:.3g} GiB, above the limit {limit / 2**30:.3g} GiB "
                         f"({MEMORY_LIMIT_ENV}, default half the physical memory)")
