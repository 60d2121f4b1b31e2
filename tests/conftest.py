"""Shared test configuration: a non-interactive plotting backend; with NUMBA_DISABLE_JIT=1
the tests marked ``jit`` (too slow in pure Python) are skipped."""

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

JIT_DISABLED = os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0")


def pytest_collection_modifyitems(config, items):
    if not JIT_DISABLED:
        return
    skip = pytest.mark.skip(reason="needs numba's JIT to run in reasonable time")
    for item in items:
        if "jit" in item.keywords:
            item.add_marker(skip)
