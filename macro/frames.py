"""The output-frame loop every solver shares: frame times, advance, write, fail, complete.

A solver is anything with ``t`` [s] and ``advance_to(t)``; a writer anything with
``write_frame(sim)``, ``fail(message)`` and ``complete()`` (``macro.results``,
``macro.plane.results``); a progress object anything with ``update(dt_simulated)``.
"""

from __future__ import annotations

import math

import numpy as np


def frame_times(t_end, output_interval) -> np.ndarray:
    """Output times [s] 0, dt, 2 dt, ... and t_end (ValueError on a bad t_end or
    interval)."""
    if not (np.isfinite(t_end) and t_end > 0.0):
        raise ValueError(f"t_end = {t_end} s is out of range; allowed > 0")
    if not (np.isfinite(output_interval) and 0.0 < output_interval <= t_end):
        raise ValueError(f"output_interval = {output_interval} s is out of range; "
                         f"allowed 0 < interval <= t_end = {t_end}")
    n = int(math.floor(t_end / output_interval + 1e-9))
    times = output_interval * np.arange(n + 1)
    if t_end - times[-1] > 1e-9 * output_interval:
        times = np.append(times, t_end)
    return times


def run_frames(sim, times, writer=None, progress=None, after_frame=None):
    """Advance ``sim`` through ``times`` (those after sim.t), writing every frame (the
    first at t = 0). A FloatingPointError or KeyboardInterrupt marks the file failed /
    interrupted with the time it stopped at and propagates; ``after_frame()`` runs after
    every advance (e.g. a warning check)."""
    if writer is not None and sim.t == 0.0:
        writer.write_frame(sim)
    try:
        for t_next in times[times > sim.t * (1.0 + 1e-12)]:
            t_prev = sim.t
            sim.advance_to(t_next)
            if after_frame is not None:
                after_frame()
            if writer is not None:
                writer.write_frame(sim)
            if progress is not None:
                progress.update(sim.t - t_prev)
    except FloatingPointError as exc:
        if writer is not None:
            writer.fail(f"failed: {exc}")
        raise
    except KeyboardInterrupt:
        if writer is not None:
            writer.fail(f"interrupted at t = {sim.t:.6g} s")
        raise
