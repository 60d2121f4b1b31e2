"""Newton's first point of the minimizer benchmark, logged iteration by iteration, and the
structure it ends in (is the iteration count growth, a stall, or a transformation?).

The case of benchmarks/minimizers.py (jittered BCC at alpha 1.42, similarity law kappa =
530 MPa, m = 3, force_tol_rel 1e-6 and the force floor), relaxed once by
micro.newton.newton_relax with ``trace``: one JSON line per outer iteration (max |f|, the
tolerance, E, trust radius, rho, CG steps and status, step cut) and per eigenvalue check
goes to ``--log``; ``--max-iter`` caps the outer iterations (no FIRE fallback, so the cap
is where it stops).  Printed: iterations, CG steps, the status counts, CPU s, E and E/N
at the end, and the neighbour-count histogram (centres closer than ``--cut`` x D) at the
start and at the end: a BCC lattice has 8 neighbours at 1.08 D, a close-packed one 12.
Usage::

    nice python benchmarks/newton_trace.py --size 16000 --max-iter 5000 --log t16k.jsonl
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import json
import os
import time
from pathlib import Path

import numpy as np


def _minimizers():
    spec = importlib.util.spec_from_file_location(
        "minimizers", Path(__file__).with_name("minimizers.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def neighbour_histogram(packing, cut_rel: float, diameter: float) -> np.ndarray:
    """Fraction of particles with 0..14 centres closer than cut_rel x diameter [m]."""
    from micro.kernels import pair_list

    pos = np.ascontiguousarray(packing.positions)
    pi, pj, sh, npairs = pair_list(pos, packing.radii, packing.cell,
                                   (cut_rel - 1.0) * diameter)[:4]
    pi, pj, sh = pi[:npairs], pj[:npairs], sh[:npairs]
    close = np.linalg.norm(pos[pj] - pos[pi] + sh, axis=1) < cut_rel * diameter
    z = np.bincount(pi[close], minlength=packing.n) + np.bincount(pj[close],
                                                                  minlength=packing.n)
    return np.bincount(z, minlength=15)[:15] / packing.n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=16000)
    ap.add_argument("--max-iter", type=int, default=5000, dest="max_iter")
    ap.add_argument("--log", default=None, help="JSON lines, one per outer iteration")
    ap.add_argument("--cut", type=float, default=1.08, help="neighbour distance / D")
    args = ap.parse_args(argv)
    from micro.contact import SimilarityLaw
    from micro.newton import NewtonOptions, newton_relax
    from micro.relax import force_floor

    mod = _minimizers()
    law = SimilarityLaw(530e6, 3.0)
    packing = mod._case(args.size)
    floor = force_floor(law, packing.radii, 1e-6)
    newton_relax(mod._case(16), law, 1e-6, 5, force_tol_abs=floor)  # compile
    steps = []
    log = open(args.log, "w") if args.log else None
    t0 = time.process_time()

    def trace(d):
        d = dict(d, cpu=time.process_time() - t0)
        if d["event"] == "iteration":
            steps.append(d)
        if log is not None:
            log.write(json.dumps(d) + "\n")
            log.flush()

    print(f"N = {packing.n}, load average {os.getloadavg()[0]:.2f}")
    res, rep = newton_relax(packing, law, 1e-6, args.max_iter, force_tol_abs=floor,
                            options=NewtonOptions(fallback=False), trace=trace)
    cpu = time.process_time() - t0
    status = collections.Counter(d["status"] for d in steps)
    rejected = sum(not d["accepted"] for d in steps)
    print(f"{rep.iterations} outer iterations, {rep.cg_iterations} CG steps, {rejected} "
          f"rejected, CG status {dict(status)}, {cpu:.1f} CPU s; {rep.reason}")
    print(f"E = {res.energy:.10e} J, E/N = {res.energy / packing.n:.4e} J, p = "
          f"{res.pressure:.6e} Pa, contacts per particle {res.coordination:.3f}, "
          f"lambda_min {rep.lambda_min:.3e} N/m")
    for name, pk in (("start", packing), ("end", res.packing)):
        h = neighbour_histogram(pk, args.cut, mod.D)
        shown = {k: round(float(v), 4) for k, v in enumerate(h) if v > 0}
        print(f"neighbours within {args.cut} D at the {name}: {shown}")
    print(f"load average after {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
