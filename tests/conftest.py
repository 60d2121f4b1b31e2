"""Shared test configuration: a non-interactive plotting backend, nothing else global."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
