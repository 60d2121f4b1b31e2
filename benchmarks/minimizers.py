"""Minimizers side by side on the compression benchmark: ours (FIRE, Newton), LAMMPS
(``min_style fire``, ``cg``, ``hftn``, ``pair_style table``), from the same start.

The case of benchmarks/compress.py: a jittered BCC (remapped to alpha 1.42, centres moved
by up to 1 % of a diameter, seed 1), similarity law kappa = 530 MPa, m = 3, compressed to
alpha 1.40 in ``--steps`` steps, every point relaxed to max_i |f_i| <= ``--tol`` x mean
contact force (and the force floor of micro.relax.force_floor).  Each code follows its
own path (each point starts from its own previous relaxed state, remapped).

Printed per size and code: iterations (ours FIRE: force evaluations; Newton: outer
iterations, CG steps, FIRE fallback iterations; LAMMPS: minimizer iterations), CPU seconds
(``time.process_time``; LAMMPS runs in this process on one rank), energy [J], pressure
[Pa] and contacts per particle at the first and last point, whether the code's energy is
no higher than our FIRE's at every point (``E <= E_FIRE (1 + 1e-6)``: the only runs
compared), the anchor (the fastest LAMMPS minimizer that qualifies) and the ratio of
CPU times ours-Newton / anchor; for Newton the smallest Hessian eigenvalue (rattlers
aside) at every point, and the load average.  Usage::

    python benchmarks/minimizers.py --sizes 1000,2000,16000 [--codes fire,newton,cg]
    nice -n 10 python benchmarks/minimizers.py --sizes 128000 --codes fire,newton

Sizes are rounded to the nearest 2 n^3 (BCC cells).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

import numpy as np

D = 2.0e-5
ALPHA_START = 1.42
ALPHA_END = 1.40
ENERGY_MARGIN = 1e-6
CODES = ("fire", "newton", "lmp-fire", "lmp-cg", "lmp-hftn")


def _case(n_target: int):
    from micro import packing as pk

    cells = max(1, int(round((n_target / 2.0) ** (1.0 / 3.0))))
    return pk.jittered(pk.bcc(cells=cells, diameter=D).scaled_to_alpha(ALPHA_START),
                       0.01 * D, seed=1)


def _ours(packing, law, alphas, tol, solver: str, options=None) -> dict:
    """Our curve: relax at alphas[0], then remap the relaxed state to each next alpha."""
    from micro.newton import newton_relax
    from micro.relax import fire_relax, force_floor, relax

    floor = force_floor(law, packing.radii, tol)
    rows = []
    current = packing
    cpu = 0.0
    for k, a in enumerate(alphas):
        pk_k = current if k == 0 else current.scaled_to_alpha(float(a))
        t = time.process_time()
        if solver == "fire":
            res = relax(pk_k, law, tol, 400_000, raise_on_fail=False, force_tol_abs=floor)
            extra = {"iterations": res.iterations}
        else:
            res, rep = newton_relax(pk_k, law, tol, 2000, force_tol_abs=floor, options=options,
                                    fire=fire_relax)
            extra = {"iterations": rep.iterations, "cg": rep.cg_iterations,
                     "fire_pre": rep.fire_pre_iterations,
                     "fire_iterations": rep.fire_iterations, "fell_back": rep.fell_back,
                     "lambda_min": rep.lambda_min, "lambda_scale": rep.lambda_scale,
                     "rattlers": rep.rattlers, "escapes": rep.escapes,
                     "reason": rep.reason, "seconds": rep.seconds}
        dt = time.process_time() - t
        cpu += dt
        current = res.packing
        rows.append({"alpha": float(pk_k.alpha), "energy": res.energy,
                     "pressure": res.pressure, "z": res.coordination,
                     "converged": res.converged, "cpu": dt, **extra})
    return {"rows": rows, "cpu": cpu}


def _lammps(packing, law, protocol, minimizer: str, table_points: int) -> dict:
    """One LAMMPS curve (table pair style, 1 rank, in this process) with ``minimizer``.

    The script of micro.lammps_script.compression_script (the one compress_lammps runs)
    with min_style fire, cg (line forcezero) or hftn; pair_style table spline.
    """
    from micro.lammps import (
        _box_schedule,
        contact_tables,
        load_lammps,
        table_types,
    )
    from micro.lammps_script import (
        compression_script,
        read_results,
        table_file_text,
        table_pair_commands,
        write_data_file,
    )
    from micro.relax import force_floor

    radii = packing.radii
    d_min, d_mean = 2.0 * float(np.min(radii)), 2.0 * float(np.mean(radii))
    tol = protocol.force_tol_rel
    atom_type, type_radius, type_material = table_types(packing)
    tables = contact_tables(law, type_radius, type_material, table_points)
    lengths, _, n_load = _box_schedule(packing, protocol)
    r_max = float(np.max(radii))
    strain = 1.0 - (protocol.alpha_min / packing.alpha) ** (1.0 / 3.0)
    k_max = float(law.stiffness(max(strain, 1e-3) * 2.0 * r_max, r_max, r_max))
    mass = 1000.0 * 4.0 / 3.0 * math.pi * float(np.min(radii)) ** 3
    wd = tempfile.mkdtemp(prefix="micro-rve-minimizers-")
    try:
        data, script_path = os.path.join(wd, "packing.data"), os.path.join(wd, "run.in")
        results, log = os.path.join(wd, "results.txt"), os.path.join(wd, "log.lammps")
        table_path = os.path.join(wd, "contact.table")
        write_data_file(data, packing.positions, radii, packing.cell, atom_type,
                        len(type_radius), 1000.0)
        with open(table_path, "w") as f:
            f.write(table_file_text(tables))
        script = compression_script(
            data_file=data, results_file=results,
            pair_commands=table_pair_commands("spline", table_points, table_path, tables),
            box_lengths=lengths, n_load=n_load, skin=0.1 * d_mean, force_tol_rel=tol,
            force_floor=force_floor(law, radii, tol), dmax=0.02 * d_min,
            max_iter=protocol.max_iter, max_retries=20, relax="minimize",
            minimizer=minimizer, timestep=0.1 * math.sqrt(mass / k_max), d_mean=d_mean)
        if minimizer == "hftn":
            # no line search to choose, and only the 2-norm of the whole force vector for
            # ftol (min_modify norm max is refused): |F|_2 <= ftol implies the max-norm
            # criterion, so hftn stops on a stricter test than the others
            script = script.replace(" line forcezero norm max", "")
        with open(script_path, "w") as f:
            f.write(script)
        lammps = load_lammps()
        t = time.process_time()
        lmp = lammps.lammps(cmdargs=["-log", log, "-screen", "none", "-nocite"])
        try:
            lmp.file(script_path)
        finally:
            lmp.close()
        cpu = time.process_time() - t
        table = read_results(results)
    finally:
        shutil.rmtree(wd, ignore_errors=True)
    rows = []
    for k in range(table.shape[0]):
        ftol = max(tol * table[k, 11], force_floor(law, radii, tol))
        rows.append({"alpha": float(np.prod(lengths[k]) / packing.solid_volume),
                     "energy": float(table[k, 1]), "pressure": float(table[k, 2]),
                     "z": float(table[k, 9]), "converged": bool(table[k, 10] <= ftol),
                     "iterations": int(table[k, 12])})
    return {"rows": rows, "cpu": cpu}


def run(sizes, steps: int, tol: float, codes, table_points: int = 10_000,
        newton_options=None) -> list[dict]:
    from micro.compress import CompressionProtocol
    from micro.contact import SimilarityLaw
    from micro.newton import newton_relax
    from micro.relax import relax

    law = SimilarityLaw(kappa=530e6, m=3.0)
    prot = CompressionProtocol(alpha_min=ALPHA_END, steps=steps, force_tol_rel=tol,
                               max_iter=400_000)
    warm = _case(16)
    relax(warm, law)
    newton_relax(warm, law)
    out = []
    for n_target in sizes:
        packing = _case(n_target)
        alphas = prot.alphas(packing.alpha)
        res = {"n": packing.n, "load_before": os.getloadavg()}
        for code in codes:
            if code in ("fire", "newton"):
                res[code] = _ours(packing, law, alphas, tol, code, newton_options)
            else:
                try:
                    res[code] = _lammps(packing, law, prot, code.split("-", 1)[1],
                                        table_points)
                except Exception as exc:  # a minimizer that crashes LAMMPS is a result
                    res[code] = {"failed": str(exc).splitlines()[0], "cpu": math.nan,
                                 "rows": []}
            print(f"  N = {packing.n} {code}: {res[code]['cpu']:.2f} CPU s "
                  f"(load {os.getloadavg()[0]:.2f})", file=sys.stderr, flush=True)
        res["load_after"] = os.getloadavg()
        _report(res, codes)
        out.append(res)
    return out


def _qualifies(rows, ref_rows) -> bool:
    return all(r["converged"] and r["energy"] <= f["energy"] * (1.0 + ENERGY_MARGIN)
               for r, f in zip(rows, ref_rows, strict=True))


def _report(res: dict, codes) -> None:
    n = res["n"]
    ref = res.get("fire")
    print(f"N = {n} (load average before {res['load_before'][0]:.2f}, after "
          f"{res['load_after'][0]:.2f})")
    print("| code | iterations | CPU s | E first [J] | E last [J] | p last [Pa] | Z last | "
          "E <= FIRE at every point |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    ok = {}
    for code in codes:
        rows = res[code]["rows"]
        if "failed" in res[code]:
            ok[code] = False
            print(f"| {code} | failed: {res[code]['failed']} | | | | | | False |")
            continue
        its = sum(r["iterations"] for r in rows)
        if code == "newton":
            its = (f"{its} + {sum(r['cg'] for r in rows)} CG"
                   + (f" + {sum(r['fire_pre'] for r in rows)} FIRE before"
                      if any(r["fire_pre"] for r in rows) else "")
                   + (f" + {sum(r['fire_iterations'] for r in rows)} FIRE"
                      if any(r["fell_back"] for r in rows) else ""))
        ok[code] = _qualifies(rows, ref["rows"]) if ref else None
        print(f"| {code} | {its} | {res[code]['cpu']:.2f} | {rows[0]['energy']:.7e} | "
              f"{rows[-1]['energy']:.7e} | {rows[-1]['pressure']:.7e} | "
              f"{rows[-1]['z']:.3f} | {ok[code]} |")
    if ref:
        for code in codes:
            if "failed" in res[code]:
                continue
            de = [(r["energy"] - f["energy"]) / f["energy"]
                  for r, f in zip(res[code]["rows"], ref["rows"], strict=True)]
            dp = [(r["pressure"] - f["pressure"]) / f["pressure"]
                  for r, f in zip(res[code]["rows"], ref["rows"], strict=True)]
            print(f"  {code}: (E - E_FIRE)/E_FIRE per point "
                  f"{', '.join(f'{v:.2e}' for v in de)}; (p - p_FIRE)/p_FIRE "
                  f"{', '.join(f'{v:.2e}' for v in dp)}")
    if "newton" in codes:
        for r in res["newton"]["rows"]:
            print(f"  newton alpha {r['alpha']:.5f}: lambda_min {r['lambda_min']:.3e} N/m "
                  f"(mean contact stiffness {r['lambda_scale']:.3e}), rattlers {r['rattlers']},"
                  f" escapes {r['escapes']}, {r['reason']}; CPU s "
                  f"{json.dumps({k: round(v, 2) for k, v in r['seconds'].items()})}")
    lmp = [c for c in codes if c.startswith("lmp-") and ok.get(c)]
    if lmp and "newton" in codes:
        anchor = min(lmp, key=lambda c: res[c]["cpu"])
        print(f"  anchor: {anchor} ({res[anchor]['cpu']:.2f} CPU s); ours Newton / anchor = "
              f"{res['newton']['cpu'] / res[anchor]['cpu']:.3f} "
              f"(speed-up {res[anchor]['cpu'] / res['newton']['cpu']:.1f}x); Newton qualifies:"
              f" {ok['newton']}")
    if "fire" in codes and "newton" in codes:
        print(f"  ours Newton / ours FIRE = {res['newton']['cpu'] / res['fire']['cpu']:.3f}")
    sys.stdout.flush()


def main(argv=None) -> int:
    from micro.newton import NewtonOptions

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="1000,2000", help="comma-separated particle counts")
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--codes", default=",".join(CODES),
                    help=f"comma-separated subset of {','.join(CODES)} (fire first)")
    ap.add_argument("--table-points", type=int, default=10_000, dest="table_points")
    ap.add_argument("--preconditioner", default=None, help="Newton preconditioner")
    ap.add_argument("--fire-tol", type=float, default=None, dest="fire_tol",
                    help="Newton's FIRE pre-relaxation tolerance (0: none)")
    args = ap.parse_args(argv)
    codes = [c for c in args.codes.split(",") if c]
    for c in codes:
        if c not in CODES:
            raise ValueError(f"code {c!r} is not known; allowed {CODES}")
    kw = {}
    if args.preconditioner is not None:
        kw["preconditioner"] = args.preconditioner
    if args.fire_tol is not None:
        kw["fire_tol_rel"] = args.fire_tol
    run([int(s) for s in args.sizes.split(",") if s], args.steps, args.tol, codes,
        args.table_points, NewtonOptions(**kw))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
