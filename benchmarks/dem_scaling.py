"""Cost of our numba DEM: ns per contact evaluation, seconds per p(alpha) curve.

    python benchmarks/dem_scaling.py [--sizes 10 20] [--steps 10]

For BCC packings of c^3 cells (2 c^3 particles; c = 10 -> 2000, c = 20 -> 16000,
c = 40 -> 128000) it prints, per particle (so that a cost linear in N is a constant
column):
  * the Verlet pair-list build (micro.kernels.pair_list, skin 0.1 d) at alpha = 1.0,
  * one force evaluation over that list (micro.kernels.pair_forces: forces, virial,
    energy; 8 contacts per particle at alpha = 1.0),
  * one FIRE iteration (micro.relax.fire_relax, --fire-iters iterations on a jittered
    lattice at alpha = 1.40, list rebuilds included) -- the cost that sets a curve's time,
  * seconds per curve: a perfect lattice (no relaxation needed) and a jittered lattice
    (FIRE relaxation at every step) from alpha0 to 1.0 in --steps steps,
and, on a small packing (4^3 cells, 128 particles), the NumPy-reference / numba ratio.
Numbers are machine dependent; record them in docs/performance_dem.md with the machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from micro import kernels_reference as ref
from micro.compress import CompressionProtocol, compress
from micro.contact import SimilarityLaw
from micro.history import empty_history
from micro.kernels import INFO_CONTACTS, INFO_SIZE, contact_forces, pair_forces, pair_list
from micro.packing import bcc, jittered
from micro.relax import NEIGHBOUR_SKIN_REL, fire_relax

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


def _list_times(pk, repeats):
    """(s per pair-list build, s per list force evaluation, contacts) at this state."""
    pos = np.array(pk.positions)
    skin = NEIGHBOUR_SKIN_REL * D
    lst = pair_list(pos, pk.radii, pk.cell, skin)  # compile / warm up
    t = time.perf_counter()
    for _ in range(repeats):
        lst = pair_list(pos, pk.radii, pk.cell, skin)
    t_build = (time.perf_counter() - t) / repeats
    f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
    # lst.cache: the similarity power cache (micro.kernels.pair_forces), zeros after a build
    args = (pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params, lst, f, s, info)
    pair_forces(*args)
    t = time.perf_counter()
    for _ in range(repeats):
        pair_forces(*args)
    return t_build, (time.perf_counter() - t) / repeats, int(info[INFO_CONTACTS])


def _fire_time(c, iters):
    """s per FIRE iteration on a jittered c^3 BCC at alpha 1.40 (``iters`` iterations)."""
    pk = jittered(bcc(c, D).scaled_to_alpha(1.42), 0.01 * D, seed=1).scaled_to_alpha(1.40)
    f, s, info = np.zeros((pk.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)

    def run(n_it):
        pos = np.array(pk.positions)
        t = time.perf_counter()
        it, _, _, _ = fire_relax(pos, pk.radii, pk.cell, pk.material, LAW.kind, LAW.params,
                                 empty_history(), (1e-14, 0.0, n_it, NEIGHBOUR_SKIN_REL), f, s, info)
        return (time.perf_counter() - t) / max(it, 1)

    run(2)  # compile / warm up
    return run(iters)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 20], help="BCC cells per side")
    ap.add_argument("--steps", type=int, default=10, help="curve steps")
    ap.add_argument("--jitter-max", type=int, default=2000, dest="jitter_max",
                    help="largest packing for the (relaxing) jittered curve")
    ap.add_argument("--fire-iters", type=int, default=200, dest="fire_iters",
                    help="FIRE iterations timed per size")
    args = ap.parse_args()
    print("ns per particle:  build = pair-list build, forces = one force evaluation over "
          "the list, FIRE = one relaxation iteration")
    print(f"{'particles':>9} {'contacts':>9} {'build':>7} {'forces':>7} {'FIRE':>7} "
          f"{'s/curve lattice':>16} {'s/curve jittered':>17}")
    for c in args.sizes:
        pk = bcc(c, D).scaled_to_alpha(1.0)
        t_build, t_force, nc = _list_times(pk, repeats=5)
        t_fire = _fire_time(c, args.fire_iters)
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
        ns = 1e9 / pk.n
        print(f"{pk.n:>9d} {nc:>9d} {ns * t_build:>7.1f} {ns * t_force:>7.1f} "
              f"{ns * t_fire:>7.1f} {t_lat:>16.3f} {t_jit}{flag}", flush=True)
    small = bcc(4, D).scaled_to_alpha(1.0)
    t_nb, nc = _eval_time(contact_forces, small, repeats=50)
    t_np, _ = _eval_time(ref.contact_forces, small, repeats=3)
    print(f"reference/numba on {small.n} particles ({nc} contacts): {t_np / t_nb:.0f}x "
          f"({1e3 * t_np:.1f} ms vs {1e3 * t_nb:.3f} ms)")


if __name__ == "__main__":
    main()
