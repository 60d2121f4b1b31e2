"""Executors for impact runs: wall-time bookkeeping around any ``concurrent.futures``
executor, and :func:`run_scenes` (cached runs with the coupling law resolver).

:class:`TimingExecutor` wraps any ``concurrent.futures.Executor`` (or runs inline) and
writes ``<hash>.wall.json`` beside each result file it actually (re)computed, so a cached
run keeps the wall time of the run that made it.
"""

from __future__ import annotations

import json
import os
import time
from concurrent.futures import Executor, Future
from pathlib import Path

from coupling.resolve import make_resolver
from coupling.runs import run_many


def _timed_call(fn, *args):
    """Run ``fn(*args)`` (a run_cached-like call returning a result path) and write
    ``<path>.wall.json`` if the file was (re)written during the call."""
    t0 = time.time()
    w0 = time.perf_counter()
    path = Path(fn(*args))
    wall = time.perf_counter() - w0
    if path.is_file() and os.stat(path).st_mtime >= t0 - 1e-3:
        path.with_suffix(".wall.json").write_text(json.dumps({"wall_s": wall}) + "\n")
    return path


class TimingExecutor(Executor):
    """An Executor that times each submitted run: wraps ``inner`` (any Executor), or
    runs every call inline at ``submit`` when ``inner`` is None."""

    def __init__(self, inner: Executor | None = None):
        self.inner = inner

    def submit(self, fn, /, *args, **kwargs):
        if kwargs:
            raise ValueError("TimingExecutor.submit takes positional arguments only")
        if self.inner is not None:
            return self.inner.submit(_timed_call, fn, *args)
        fut = Future()
        try:
            fut.set_result(_timed_call(fn, *args))
        except Exception as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut

    def shutdown(self, wait=True, *, cancel_futures=False):
        if self.inner is not None:
            self.inner.shutdown(wait=wait, cancel_futures=cancel_futures)


def make_executor(workers: int = 1):
    """TimingExecutor inline (workers = 1) or over a spawn ProcessPoolExecutor."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers = {workers!r} is out of range; allowed an integer >= 1")
    if workers == 1:
        return TimingExecutor()
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    return TimingExecutor(ProcessPoolExecutor(max_workers=workers,
                                              mp_context=multiprocessing.get_context("spawn")))


def run_scenes(scenes, out_dir, executor=None, workers=1, cache_dir=None, progress=None):
    """coupling.runs.run_many of ``scenes`` with the coupling resolver (laws from
    ``cache_dir``) and wall-time sidecars; returns the result paths in order."""
    own = None
    if executor is None:
        own = executor = make_executor(workers)
    elif not isinstance(executor, TimingExecutor):
        executor = TimingExecutor(executor)
    try:
        return run_many(scenes, out_dir, executor=executor,
                        law_resolver=make_resolver(cache_dir), progress=progress)
    finally:
        if own is not None:
            own.shutdown()
