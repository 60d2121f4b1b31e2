"""Morris sensitivity of the paper scene's headline outputs to its unpublished inputs.

    python examples/paper/sensitivity.py --out DIR [--trajectories R] [--mesh M] [--workers N]

``coupling.sensitivity`` (SALib Morris screening): eps0 of the hardening law, C of the
artificial viscosity (eta of Eq. 42), the plunger-specimen contact stiffness and, as a
yardstick, the calibrated sigma_0; each design point runs the paper scene at 52, 101, 130
and 139 m/s (cached in ``DIR/runs``). Prints the mu* table (markdown); everything goes
to ``DIR/sensitivity.json``. docs/sensitivity.md has a measured table.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--trajectories", type=int, default=4, help="Morris trajectories [4]")
    ap.add_argument("--mesh", type=float, default=1.0,
                    help="factor on every body's element count [1]")
    ap.add_argument("--workers", type=int, default=1, help="parallel runs [1]")
    a = ap.parse_args(argv)
    if a.workers < 1 or a.trajectories < 2 or not a.mesh > 0:
        raise SystemExit("--workers >= 1, --trajectories >= 2 and --mesh > 0 are required")
    from coupling.outcomes import jsonable
    from coupling.progress import progress
    from coupling.sensitivity import FACTORS, VELOCITIES, indices_table, run_study

    n = a.trajectories * (len(FACTORS) + 1) * len(VELOCITIES)
    with progress(total=n, desc="sensitivity runs", unit="run") as bar:
        study = run_study(a.out, trajectories=a.trajectories, mesh=a.mesh,
                          workers=a.workers, progress=bar)
    Path(a.out, "sensitivity.json").write_text(json.dumps(jsonable(study), indent=1) + "\n")
    print(indices_table(study))
    capped = sum(r["t_dense130_capped"] for r in study["outputs"])
    print(f"\n{study['runs']} runs; t_dense130 capped at t_end in {capped} design points")
    return 0


if __name__ == "__main__":
    sys.exit(main())
