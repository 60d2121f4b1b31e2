"""Cost of our numba DEM: ns per contact evaluation, seconds per p(alpha) curve.

    python benchmarks/dem_scaling.py [--sizes 10 20] [--steps 10]

For BCC packings of c^3 cells (2 c^3 particles; c = 10 -> 2000, c = 20 -> 16000) at
alpha = 1.0 (8 contacts per particle) it prints
  * ns per contact evaluation of micro.kernels.contact_forces (cell list, forces, virial),
  * seconds per curve: a perfect lattice (no relaxation needed) and a jittered lattice
    (FIRE relaxation at every step) from alpha0 to 1.0 in --steps steps,
and, on a small packing (4^3 cells, 128 particles), the NumPy-reference / numba ratio.
Numbers are machine dependent; record them in docs/performance.md with the machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from micro import kernels_reference as ref
from micro.compress import CompressionProtocol, compress
from micro.contact import SimilarityLaw
from micro.kernels import INFO_CONTACTS, INFO_SIZE, contact_forces
from micro.packing import bcc, jittered

D = 50e-6
LAW = SimilarityLaw(530e6, 3.0)


def _eval_time(fn, pk, repeats):
    f = np.zeros((pk.n, 3))
    s = np.zeros(6)
    info = np.zeros(INFO_SIZE)
    args = (np.array(pk.positions), pk.radii, pk.cell, pk.material, LAW.kind, LAW.params,
            f, s, info)
    fn(*args)  # compile / warm up
    t = time.perf_counter()
    for _ in range(repeats):
        fn(*args)
    return (time.perf_counter() - t) / repeats, int(info[INFO_CONTACTS])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 20], help="BCC cells per side")
    ap.add_argument("--steps", type=int, default=10, help="curve steps")
    ap.add_argument("--jitter-max", type=int, default=2000, dest="jitter_max",
                    help="largest packing for the (relaxing) jittered curve")
    args = ap.parse_args()
    print(f"{'particles':>9} {'contacts':>9} {'ns/contact':>11} {'s/curve lattice':>16} "
          f"{'s/curve jittered':>17}")
    for c in args.sizes:
        pk = bcc(c, D).scaled_to_alpha(1.0)
        dt, nc = _eval_time(contact_forces, pk, repeats=5)
        proto = CompressionProtocol(alpha_min=1.0, steps=args.steps)
        t = time.perf_counter()
        compress(bcc(c, D), LAW, proto)
        t_lat = time.perf_counter() - t
        if pk.n <= args.jitter_max:
            t = time.perf_counter()
            cj = compress(jittered(bcc(c, D), 1e-3 * D, 1), LAW, proto)
            t_jit = f"{time.perf_counter() - t:17.3f}"
            iters = sum(1 for _ in cj.provenance["not_converged"])
            flag = "" if not iters else f" ({iters} steps not converged)"
        else:
            t_jit, flag = f"{'skipped':>17}", ""
        print(f"{pk.n:>9d} {nc:>9d} {1e9 * dt / nc:>11.1f} {t_lat:>16.3f} {t_jit}{flag}")
    small = bcc(4, D).scaled_to_alpha(1.0)
    t_nb, nc = _eval_time(contact_forces, small, repeats=50)
    t_np, _ = _eval_time(ref.contact_forces, small, repeats=3)
    print(f"reference/numba on {small.n} particles ({nc} contacts): {t_np / t_nb:.0f}x "
          f"({1e3 * t_np:.1f} ms vs {1e3 * t_nb:.3f} ms)")


if __name__ == "__main__":
    main()
