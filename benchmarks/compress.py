"""Our numba DEM against LAMMPS on the same compression (DESIGN.md section 8).

Jittered BCC packings (compressed to alpha 1.42, jitter 1 % of a diameter) are compressed
to alpha 1.40 in ``--steps`` steps with the similarity law (kappa = 530 MPa, m = 3) and
force_tol_rel = ``--tol``, on

- our DEM (``micro.compress.compress``, FIRE in numba),
- LAMMPS, 1 rank, ``pair_style lepton`` (in-process library),
- LAMMPS, 1 rank, ``pair_style table`` (the law tabulated, spline, ``--table-points``),
- LAMMPS, 2 ranks (``mpiexec -n 2 lmp``), unless ``--no-mpi``.

Printed per size, from the same run: wall time per curve [s], relaxation iterations,
particle force evaluations per second (iterations x N / wall time), the ratio of wall
times ours / LAMMPS and the 2-rank speed-up, and the largest relative difference of the
two p(alpha) curves (the table row: the same against ours).  Usage::

    python benchmarks/compress.py --sizes 2000,16000 [--sizes 128000] [--no-mpi]
        [--protocol uniaxial] [--plastic]

Sizes are rounded to the nearest 2 n^3 (BCC cells).  ``--protocol uniaxial`` runs every
row as die compaction (the x edge shortened, the others fixed) instead of hydrostatic.
``--plastic`` adds, per size, our similarity-plastic law (m = 20, kappa = 500 MPa,
E = 200 GPa, loading the same jittered BCC to alpha 1.30 in ``--plastic-steps`` steps and
unloading in steps of d_alpha/10) against LAMMPS ``pair granular`` MDR (Y = kappa) on the
same packing: wall and CPU time, the unloading modulus, the zero-pressure alpha and the
permanent densification of both, and the cost of one force evaluation of the plastic
kernel against the elastic one (same packing and list, ns per particle).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np


def _bcc_cells(n_target: int) -> int:
    return max(1, int(round((n_target / 2.0) ** (1.0 / 3.0))))


def _count_dem_iterations():
    """Wrap micro.relax.relax (imported at call time by compress) to count FIRE iterations."""
    import micro.relax as relax_module

    original = relax_module.relax
    counter = {"iterations": 0}

    def counting(*args, **kwargs):
        res = original(*args, **kwargs)
        counter["iterations"] += int(res.iterations)
        return res

    relax_module.relax = counting
    return counter, lambda: setattr(relax_module, "relax", original)


def run(sizes, steps: int, tol: float, mpi: bool, max_iter: int = 200_000,
        table_points: int | None = None, deformation: str = "hydrostatic") -> list[dict]:
    from micro import packing as pk
    from micro.compress import CompressionProtocol, compress
    from micro.contact import SimilarityLaw
    from micro.lammps import TABLE_POINTS_DEFAULT, compress_lammps

    table_points = TABLE_POINTS_DEFAULT if table_points is None else table_points

    D = 2.0e-5
    law = SimilarityLaw(kappa=530e6, m=3.0)
    prot = CompressionProtocol(alpha_min=1.40, steps=steps, force_tol_rel=tol,
                               max_iter=max_iter, deformation=deformation)
    # with a capped budget, one LAMMPS minimize per point (no re-runs of an unconverged
    # one), so that both codes get the same number of iterations per point
    retries = 20 if max_iter >= 200_000 else 1
    # warm up numba (compilation is not part of the measurement)
    compress(pk.jittered(pk.bcc(cells=2, diameter=D).scaled_to_alpha(1.42), 0.01 * D, 0),
             law, CompressionProtocol(alpha_min=1.41, steps=1, force_tol_rel=1e-3))
    rows = []
    for n_target in sizes:
        cells = _bcc_cells(n_target)
        packing = pk.jittered(pk.bcc(cells=cells, diameter=D).scaled_to_alpha(1.42),
                              0.01 * D, seed=1)
        n = packing.n
        row = {"n": n}
        counter, restore = _count_dem_iterations()
        try:
            t = time.perf_counter()
            ours = compress(packing, law, prot)
            row["dem_s"] = time.perf_counter() - t
        finally:
            restore()
        row["dem_iter"] = counter["iterations"]
        row["dem_not_converged"] = len(ours.provenance["not_converged"])
        t = time.perf_counter()
        lmp1 = compress_lammps(packing, law, prot, ranks=1, max_retries=retries)
        row["lmp1_s"] = time.perf_counter() - t
        row["lmp1_iter"] = int(sum(lmp1.provenance["iterations"]))
        row["lmp1_not_converged"] = len(lmp1.provenance["not_converged"])
        row["max_rel_dp"] = float(np.max(np.abs(lmp1.pressure - ours.pressure)
                                         / np.abs(ours.pressure)))
        t = time.perf_counter()
        tab = compress_lammps(packing, law, prot, ranks=1, pair="table",
                              table_points=table_points, max_retries=retries)
        row["tab_s"] = time.perf_counter() - t
        row["tab_points"] = table_points
        row["tab_iter"] = int(sum(tab.provenance["iterations"]))
        row["tab_not_converged"] = len(tab.provenance["not_converged"])
        row["max_rel_dp_tab"] = float(np.max(np.abs(tab.pressure - ours.pressure)
                                             / np.abs(ours.pressure)))
        if mpi:
            t = time.perf_counter()
            lmp2 = compress_lammps(packing, law, prot, ranks=2, max_retries=retries)
            row["lmp2_s"] = time.perf_counter() - t
            row["lmp2_iter"] = int(sum(lmp2.provenance["iterations"]))
            row["max_rel_dp_2v1"] = float(np.max(np.abs(lmp2.pressure - lmp1.pressure)
                                                 / np.abs(lmp1.pressure)))
        rows.append(row)
        _print_row(row)
        sys.stdout.flush()
    return rows


def _print_row(r: dict) -> None:
    n = r["n"]
    dem_rate = r["dem_iter"] * n / r["dem_s"]
    l1_rate = r["lmp1_iter"] * n / r["lmp1_s"]
    print(f"N = {n}", flush=True)
    print(f"  ours (numba DEM)  : {r['dem_s']:8.2f} s/curve, {r['dem_iter']:7d} iterations, "
          f"{dem_rate:10.3e} particle-force evaluations/s")
    print(f"  LAMMPS 1 rank     : {r['lmp1_s']:8.2f} s/curve, {r['lmp1_iter']:7d} iterations, "
          f"{l1_rate:10.3e} particle-force evaluations/s")
    print(f"  ratio ours/LAMMPS : wall {r['dem_s'] / r['lmp1_s']:.3f}, "
          f"per evaluation {(r['dem_s'] / max(r['dem_iter'], 1)) / (r['lmp1_s'] / max(r['lmp1_iter'], 1)):.3f}")
    print(f"  max |p_LAMMPS - p_ours| / p_ours = {r['max_rel_dp']:.2e}; points not converged:"
          f" ours {r['dem_not_converged']}, LAMMPS {r['lmp1_not_converged']}")
    if "tab_s" in r:
        tab_rate = r["tab_iter"] * n / r["tab_s"]
        per_eval = ((r["dem_s"] / max(r["dem_iter"], 1))
                    / (r["tab_s"] / max(r["tab_iter"], 1)))
        print(f"  LAMMPS table, 1 rank: {r['tab_s']:8.2f} s/curve, {r['tab_iter']:7d} "
              f"iterations, {tab_rate:10.3e} particle-force evaluations/s "
              f"(spline, N = {r['tab_points']})")
        print(f"  ratio ours/LAMMPS-table : wall {r['dem_s'] / r['tab_s']:.3f}, per evaluation "
              f"{per_eval:.3f}; max |p_table - p_ours| / p_ours = {r['max_rel_dp_tab']:.2e}; "
              f"points not converged: {r['tab_not_converged']}")
    if "lmp2_s" in r:
        l2_rate = r["lmp2_iter"] * n / r["lmp2_s"]
        print(f"  LAMMPS 2 ranks    : {r['lmp2_s']:8.2f} s/curve, {r['lmp2_iter']:7d} "
              f"iterations, {l2_rate:10.3e} particle-force evaluations/s, speed-up "
              f"{r['lmp1_s'] / r['lmp2_s']:.2f}; max |p_2 - p_1| / p_1 = "
              f"{r['max_rel_dp_2v1']:.2e}")


def _kernel_ns(packing, law, history, repeats: int = 50) -> float:
    """CPU ns per particle of one list force evaluation (min of 5 x ``repeats``)."""
    from micro.history import empty_history, pair_list_with_history
    from micro.kernels import INFO_SIZE, pair_forces

    history = empty_history() if history is None else history
    pos = np.array(packing.positions)
    pl = pair_list_with_history(pos, packing.radii, packing.cell, packing.material,
                                int(law.kind), law.params, 0.1 * 2 * float(np.mean(packing.radii)), history)
    f, s, info = np.zeros((packing.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
    args = (pos, packing.radii, packing.cell, packing.material, int(law.kind), law.params, pl,
            f, s, info)
    pair_forces(*args)
    best = np.inf
    for _ in range(5):
        t = time.process_time()
        for _ in range(repeats):
            pair_forces(*args)
        best = min(best, (time.process_time() - t) / repeats)
    return 1e9 * best / packing.n


def run_plastic(sizes, steps: int, tol: float, deformation: str = "hydrostatic",
                alpha_min: float = 1.30) -> list[dict]:
    """Our plastic law against LAMMPS MDR on jittered BCC packings (see the docstring)."""
    from micro import packing as pk
    from micro.compress import CompressionProtocol, compress
    from micro.contact import SimilarityLaw, SimilarityPlasticLaw
    from micro.lammps import compress_lammps
    from micro.relax import relax

    D = 2.0e-5
    law = SimilarityPlasticLaw(kappa=500e6, m=20.0, E=200e9, nu=0.3)
    prot = CompressionProtocol(alpha_min=alpha_min, steps=steps, unload=True, unload_refine=10,
                               force_tol_rel=tol, deformation=deformation)
    compress(pk.bcc(1, D).scaled_to_alpha(1.45), law,  # warm up numba
             CompressionProtocol(alpha_min=1.44, steps=1, unload=True))
    rows = []
    for n_target in sizes:
        cells = _bcc_cells(n_target)
        packing = pk.jittered(pk.bcc(cells=cells, diameter=D).scaled_to_alpha(1.42),
                              0.01 * D, seed=1)
        row = {"n": packing.n}
        w, c = time.perf_counter(), time.process_time()
        ours = compress(packing, law, prot)
        row["ours_wall_s"], row["ours_cpu_s"] = time.perf_counter() - w, time.process_time() - c
        w = time.perf_counter()
        mdr = compress_lammps(packing, law, prot, pair="granular")
        row["mdr_wall_s"] = time.perf_counter() - w
        row["ours"], row["mdr"] = ours.provenance["unloading"], mdr.provenance["unloading"]
        row["p_ratio"] = float(mdr.loading().pressure[-1] / ours.loading().pressure[-1])
        state = relax(packing.scaled_to_alpha(alpha_min), law)
        row["ns_plastic"] = _kernel_ns(state.packing, law, state.history)
        row["ns_elastic"] = _kernel_ns(state.packing, SimilarityLaw(500e6, 20.0), None)
        rows.append(row)
        _print_plastic(row)
        sys.stdout.flush()
    return rows


def _print_plastic(r: dict) -> None:
    o, m = r["ours"], r["mdr"]
    print(f"N = {r['n']} (similarity-plastic m = 20 vs LAMMPS MDR, load 1.42 -> 1.30, unload)",
          flush=True)
    print(f"  ours: {r['ours_wall_s']:.2f} s wall, {r['ours_cpu_s']:.2f} s CPU; "
          f"MDR (damped dynamics): {r['mdr_wall_s']:.2f} s wall")
    print(f"  p at alpha_min MDR/ours = {r['p_ratio']:.3f}; K_unload ours "
          f"{o['bulk_modulus_Pa']:.4g} Pa, MDR {m['bulk_modulus_Pa']:.4g} Pa")
    print(f"  alpha(p = 0) ours {o['alpha_zero_pressure']}, MDR {m['alpha_zero_pressure']}; "
          f"permanent densification ours {o.get('permanent_densification')}, MDR "
          f"{m.get('permanent_densification')}")
    print(f"  one force evaluation: plastic kernel {r['ns_plastic']:.1f} ns/particle, elastic "
          f"{r['ns_elastic']:.1f} (ratio {r['ns_plastic'] / r['ns_elastic']:.3f})")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="2000,16000",
                    help="comma-separated particle counts (default 2000,16000; 128000 optional)")
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-6, help="force_tol_rel of the protocol")
    ap.add_argument("--no-mpi", action="store_true", help="skip the 2-rank LAMMPS run")
    ap.add_argument("--max-iter", type=int, default=200_000, dest="max_iter",
                    help="relaxation iterations allowed per point (default 200000); a small "
                         "cap gives a fixed work budget per point for the largest sizes, "
                         "whose points are then reported as not converged")
    ap.add_argument("--table-points", type=int, default=None, dest="table_points",
                    help="N of the pair_style table row (default "
                         "micro.lammps.TABLE_POINTS_DEFAULT)")
    ap.add_argument("--protocol", choices=("hydrostatic", "uniaxial"), default="hydrostatic",
                    help="hydrostatic (default) or uniaxial (die compaction along x)")
    ap.add_argument("--plastic", action="store_true",
                    help="also compare our similarity-plastic law with LAMMPS MDR per size")
    ap.add_argument("--plastic-only", action="store_true", dest="plastic_only",
                    help="only the plastic rows")
    ap.add_argument("--plastic-steps", type=int, default=10, dest="plastic_steps",
                    help="loading steps of the plastic rows (1.42 -> 1.30; default 10)")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    if not args.plastic_only:
        run(sizes, args.steps, args.tol, not args.no_mpi, args.max_iter, args.table_points,
            args.protocol)
    if args.plastic or args.plastic_only:
        run_plastic(sizes, args.plastic_steps, args.tol, args.protocol)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
