"""Progress bars that are quiet when stderr is not a terminal (CI, pipes)."""

from __future__ import annotations

import sys

from tqdm import tqdm


def progress(total: float | None = None, desc: str = "", unit: str = "it", **kwargs) -> tqdm:
    """A tqdm bar on stderr, disabled when stderr is not a TTY."""
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr,
                disable=not sys.stderr.isatty(), dynamic_ncols=True, **kwargs)
