"""The paper's Carroll-Holt impact figures (Figs. 18-27, 31, 35-41) into one folder.

    python examples/paper/figures.py --out DIR [--quick] [--workers N] [--t-end-us T]

The same run plan (``coupling.paper_plan``) and figures (``coupling.paper_figures``) as
``rve paper``, without the BCC law: the runs are cached by configuration in ``DIR/runs``
(a second call is instant, an interrupted call resumes), the figures go to
``DIR/figures``, their numbers to ``DIR/numbers.json``. ``--quick``: the coarse plan of
``rve paper --quick``. ``rve paper`` adds the EOS figures, the BCC law and the report.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path


def make_figures(out, quick=False, workers=1, t_end=None, progress=True) -> dict:
    """Run (or reuse) the CH runs of the paper plan and draw their figures into ``out``;
    return the numbers (by figure) with the wall times."""
    from coupling.executors import run_scenes
    from coupling.outcomes import jsonable
    from coupling.paper_figures import figures
    from coupling.paper_plan import FULL, QUICK, run_plan
    from coupling.progress import progress as bar
    from macro.results import read_results

    cfg = QUICK if quick else FULL
    if t_end is not None:
        cfg = dataclasses.replace(cfg, t_end=float(t_end),
                                  output_interval=min(0.5e-6, float(t_end) / 10))
    out = Path(out)
    plan = run_plan(cfg, {"ch": "ch"})
    t0 = time.perf_counter()
    with bar(total=len(plan), desc="paper runs", unit="run") as pb:
        paths = run_scenes(list(plan.values()), out / "runs", workers=workers,
                           progress=pb if progress else None)
    wall_runs = time.perf_counter() - t0
    runs = {k: read_results(p) for k, p in zip(plan, paths, strict=True)}
    nums = figures(cfg, runs, out)
    nums["runs"] = {"n": len(plan), "wall_s": wall_runs, "workers": workers, "mode": cfg.name}
    (out / "numbers.json").write_text(json.dumps(jsonable(nums), indent=1) + "\n")
    return nums


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--quick", action="store_true", help="the coarse plan (CI)")
    ap.add_argument("--workers", type=int, default=1, help="parallel runs [1]")
    ap.add_argument("--t-end-us", type=float, default=None, dest="t_end_us",
                    help="shorter runs [us] (smoke tests; default the scene's 150 us)")
    a = ap.parse_args(argv)
    if a.workers < 1:
        raise SystemExit(f"--workers = {a.workers} is out of range; allowed >= 1")
    if a.t_end_us is not None and not a.t_end_us > 0:
        raise SystemExit(f"--t-end-us = {a.t_end_us} is out of range; allowed > 0")
    n = make_figures(a.out, quick=a.quick, workers=a.workers,
                     t_end=None if a.t_end_us is None else a.t_end_us / 1e6)
    print(f"figures.py: {n['runs']['n']} runs in {n['runs']['wall_s']:.1f} s, figures "
          f"{n['wall_s']:.1f} s -> {a.out}/figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
