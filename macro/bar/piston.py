"""A velocity boundary for the 1D solver, as a driver-level hook: one end node of a body
moves at a prescribed constant velocity (a piston), without touching the kernels.

The central-difference kernels accelerate every node by its force times its inverse mass
(``macro.bar.kernels``); a node whose inverse mass is 0 keeps its velocity exactly, which
is how a fixed end is held at rest. :func:`drive_end` sets that node's inverse mass to 0
and its velocity to the piston's, in the solver's own arrays (the kernel containers hold
the same arrays), and lets the solver re-evaluate its groups and next steps (the strain-
increment cap sees the piston's velocity jump).
"""

from __future__ import annotations

import math


def drive_end(sim, body: str, end: str, velocity: float) -> int:
    """Drive the ``end`` ("front" | "back") node of ``body`` at ``velocity`` [m/s] (> 0
    towards +x) from now on; returns the node's global index. ValueError on bad input."""
    names = [b.name for b in sim.bodies]
    if body not in names:
        raise ValueError(f"body = {body!r} is out of range; allowed one of {names}")
    if end not in ("front", "back"):
        raise ValueError(f"end = {end!r} is out of range; allowed 'front', 'back'")
    if isinstance(velocity, bool) or not isinstance(velocity, int | float) or \
            not math.isfinite(velocity):
        raise ValueError(f"velocity = {velocity!r} m/s is out of range; allowed a finite "
                         "number")
    k = names.index(body)
    i = int(sim.node_offset[k] if end == "front" else sim.node_offset[k + 1] - 1)
    sim.inv_mass[i] = 0.0
    sim.v[i] = float(velocity)
    sim._regroup()  # the next steps with the strain-increment cap of the new velocity
    return i
