"""`rve compress`: packing + contact law -> p(alpha) compression curve (CSV or HDF5).

    rve compress bcc --cells 4 --kappa 530e6 --m 3 --diameter 50e-6 --alpha-min 1.0 \\
        --steps 40 [--contact similarity|hertz|linear] [--backend numba|lammps] [--ranks N] \\
        [--pair lepton|table|granular [--table-points N]] [--unload] [--jitter A --seed S] \\
        [--protocol hydrostatic|uniaxial [--axis x|y|z]] --out curve.csv
    rve compress FILE.extxyz|FILE.data ...   (a packing from a file)
    rve compress random --n 200 --fraction 0.6 [--polydispersity 0.2] ...
    rve compress binary --n 2000 --fraction 0.70 [--size-ratio 4] [--solver newton] ...
    rve compress polydisperse --n 2000 --fraction 0.70 [--polydispersity 0.5] ...

The default is the paper's BCC packing (Section 2.3.2, Fig. 7) with the similarity law
kappa = 530 MPa, m = 3 (Section 5.1).  All lengths in metres (``--jitter`` too).
The curve is written point by point as it goes (numba backend), so an interrupted run
keeps what it has.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

LATTICES = ("bcc", "fcc", "sc")
DENSE = ("binary", "polydisperse")
CONTACT_LAWS = ("similarity", "similarity-plastic", "hertz", "linear")


def add_arguments(parser) -> None:
    parser.add_argument("packing", nargs="?", default="bcc",
                        help="bcc | fcc | sc | random | binary | polydisperse | a packing "
                             "file (.extxyz, LAMMPS .data); binary and polydisperse are "
                             "dense disordered packings quenched overlap-free at --fraction "
                             "(micro/growth.py)")
    g = parser.add_argument_group("packing")
    g.add_argument("--cells", type=int, default=4, help="lattice cells per side (default 4)")
    g.add_argument("--diameter", type=float, default=50e-6, help="particle diameter [m]")
    g.add_argument("--n", type=int, default=128, help="particles of a random packing")
    g.add_argument("--size-ratio", type=float, default=4.0, dest="size_ratio",
                   help="binary: large / small median diameter (default 4; --diameter is "
                        "the large one; Ni/Al 30/70 by mass, Ni small)")
    g.add_argument("--fraction", type=float, default=0.6,
                   help="solid fraction of a random, binary or polydisperse packing "
                        "(default 0.6)")
    g.add_argument("--polydispersity", type=float, default=None,
                   help="lognormal sigma of the diameters of a random packing (none) or a "
                        "polydisperse one (0.5)")
    g.add_argument("--jitter", type=float, default=0.0,
                   help="random displacement amplitude of every centre [m]")
    g.add_argument("--seed", type=int, default=0, help="random seed (jitter, random packing)")
    c = parser.add_argument_group("contact law")
    c.add_argument("--contact", choices=CONTACT_LAWS, default="similarity", dest="law",
                   help="contact law; similarity-plastic: similarity loading, elastic "
                        "(Mesarovic-Johnson) unloading from the largest overlap, with "
                        "--E/--nu of the particles for the unloading")
    from coupling.cli_common import deprecated_alias

    deprecated_alias(c, "--law", "--contact", dest="law", choices=CONTACT_LAWS)
    c.add_argument("--kappa", type=float, default=530e6, help="similarity kappa [Pa] (530e6)")
    c.add_argument("--m", type=float, default=3.0, help="similarity exponent m (3)")
    c.add_argument("--E", type=float, default=200e9, dest="E",
                   help="Young's modulus [Pa] (hertz; similarity-plastic unloading)")
    c.add_argument("--nu", type=float, default=0.3,
                   help="Poisson ratio (hertz; similarity-plastic unloading)")
    c.add_argument("--k", type=float, default=1e5, help="linear stiffness [N/m]")
    p = parser.add_argument_group("protocol")
    p.add_argument("--alpha-min", type=float, default=1.0, dest="alpha_min",
                   help="final distension (default 1.0; may be < 1)")
    p.add_argument("--steps", type=int, default=40, help="loading steps (default 40)")
    p.add_argument("--alpha-start", type=float, default=None, dest="alpha_start",
                   help="first relaxed alpha below the packing's alpha0: the curve is "
                        "alpha0, then --steps steps from here to --alpha-min (skips the "
                        "floppy range of a binary or polydisperse packing, ~1.35 at 0.70)")
    p.add_argument("--unload", action="store_true", help="unload until p = 0 afterwards")
    p.add_argument("--unload-refine", type=int, default=1, dest="unload_refine",
                   help="unloading step = loading step / N (default 1; plastic contacts "
                        "recover over a few per cent of their overlap: use 10-50)")
    p.add_argument("--protocol", choices=("hydrostatic", "uniaxial"), default="hydrostatic",
                   help="hydrostatic (isotropic remap, default) or uniaxial (die compaction: "
                        "the --axis edge shortened, the two others fixed)")
    p.add_argument("--axis", choices=("x", "y", "z"), default="x",
                   help="compressed axis of the uniaxial protocol (default x)")
    p.add_argument("--force-tol", type=float, default=1e-6, dest="force_tol",
                   help="relaxation tolerance relative to the mean contact force")
    p.add_argument("--max-iter", type=int, default=100_000, dest="max_iter",
                   help="relaxation iterations per step")
    p.add_argument("--solver", choices=("fire", "newton"), default="fire",
                   help="relaxation of each point (numba backend): fire (default, every "
                        "law) or newton (trust-region Newton on the contact Hessian, FIRE "
                        "as its fallback; laws without history; docs/model/newton.md)")
    b = parser.add_argument_group("backend")
    b.add_argument("--backend", choices=("numba", "lammps"), default="numba",
                   help="numba (our DEM, default) or lammps (the LAMMPS Python module)")
    b.add_argument("--ranks", type=int, default=1, help="MPI ranks (lammps backend)")
    b.add_argument("--oversubscribe", action="store_true",
                   help="allow more MPI ranks than cores (slow: busy-polling ranks wait)")
    b.add_argument("--pair", choices=("lepton", "table", "granular"), default="lepton",
                   help="LAMMPS pair style (lammps backend): lepton (any law and packing; "
                        "default), table (the law tabulated per pair of atom types: equal "
                        "spheres and few (radius, material) combinations, faster), granular "
                        "(Hertz law, one material)")
    from micro.lammps import TABLE_POINTS_DEFAULT, TABLE_POINTS_RANGE

    b.add_argument("--table-points", type=int, default=None, dest="table_points",
                   help=f"points N of pair_style table (--pair table only; default "
                        f"{TABLE_POINTS_DEFAULT}, allowed {TABLE_POINTS_RANGE[0]}.."
                        f"{TABLE_POINTS_RANGE[1]})")
    o = parser.add_argument_group("output")
    o.add_argument("--stats", action="store_true",
                   help="record packing statistics per point (rattler-free coordination, "
                        "contact-force moments and histogram, fabric tensor; micro.stats)")
    o.add_argument("--dump", default=None, metavar="FRAMES.extxyz",
                   help="write one extxyz frame per point (positions, radius, forces, "
                        "per-particle stress; ASE and OVITO read it)")
    parser.add_argument("--out", required=True, help="output curve (.csv, or .h5/.hdf5)")


def build_packing(args):
    """The packing the arguments describe (lattice, random or file, then jitter)."""
    from micro import packing as pk

    name = args.packing
    if name in LATTICES:
        packing = pk.lattice(name, args.cells, args.diameter)
    elif name == "random":
        packing = pk.random_packing(args.n, args.fraction, args.diameter, args.seed,
                                    polydispersity=args.polydispersity)
    elif name in DENSE:
        from micro.growth import binary_mixture, dense_polydisperse

        if name == "binary":
            packing, _ = binary_mixture(args.n, args.fraction, size_ratio=args.size_ratio,
                                        diameter_large=args.diameter, seed=args.seed)
        else:
            sigma = 0.5 if args.polydispersity is None else args.polydispersity
            packing, _ = dense_polydisperse(args.n, args.fraction, sigma=sigma,
                                            diameter=args.diameter, seed=args.seed)
    else:
        path = Path(name)
        if not path.exists():
            raise FileNotFoundError(f"packing '{name}' is neither {', '.join(LATTICES)}, "
                                    "random, nor an existing file")
        if path.suffix in (".data", ".lmp", ".lammps"):
            packing = pk.read_lammps_data(path)
        else:
            packing = pk.read_extxyz(path)
    if args.jitter:
        packing = pk.jittered(packing, args.jitter, args.seed)
    return packing


def build_law(args, n_materials: int = 1):
    """The contact law of the arguments, its parameters repeated for ``n_materials``
    materials (a binary packing: both materials get the same values)."""
    from micro.contact import law_from_name

    def each(v):
        return v if n_materials == 1 else (v,) * n_materials

    return law_from_name(args.law, kappa=each(args.kappa), m=args.m, E=each(args.E),
                         nu=each(args.nu), k=each(args.k))


def _write(curve, out: Path) -> None:
    if out.suffix in (".h5", ".hdf5"):
        if out.exists():
            out.unlink()
        curve.to_hdf5(out)
    else:
        curve.to_csv(out)


def _cores() -> int:
    """Cores this process may run on."""
    import os

    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def run(args) -> int:
    from coupling.outpaths import check_output_file
    from coupling.progress import progress
    from micro.compress import CompressionProtocol, compress

    out = check_output_file(args.out, "--out")
    if getattr(args, "dump", None) is not None:
        check_output_file(args.dump, "--dump")
    if not out.parent.exists():
        raise FileNotFoundError(f"output folder {out.parent} does not exist")
    if args.ranks < 1:
        raise ValueError(f"ranks = {args.ranks} is out of range; allowed >= 1")
    cores = _cores()
    if args.ranks > cores and not getattr(args, "oversubscribe", False):
        raise ValueError(f"ranks = {args.ranks} is out of range; allowed <= {cores} (the cores "
                         "available here), or pass --oversubscribe")
    dump = getattr(args, "dump", None)
    if dump is not None and not Path(dump).parent.exists():
        raise FileNotFoundError(f"dump folder {Path(dump).parent} does not exist")
    pair = getattr(args, "pair", "lepton")
    table_points = getattr(args, "table_points", None)
    if args.backend != "lammps" and pair != "lepton":
        raise ValueError(f"pair = {pair!r} is out of range for backend = {args.backend!r}; "
                         "allowed only with backend = 'lammps'")
    if table_points is not None and pair != "table":
        raise ValueError(f"table_points = {table_points} is out of range for pair = "
                         f"{pair!r}; allowed only with pair = 'table'")
    if pair == "table":
        from micro.lammps import TABLE_POINTS_DEFAULT, check_table_points

        table_points = check_table_points(TABLE_POINTS_DEFAULT if table_points is None
                                          else table_points)
    from micro.relax import check_solver

    # the law's parameters and the solver are checked before any packing is made
    check_solver(getattr(args, "solver", "fire"), build_law(args))
    protocol = CompressionProtocol(alpha_min=args.alpha_min, steps=args.steps,
                                   unload=args.unload, force_tol_rel=args.force_tol,
                                   max_iter=args.max_iter,
                                   deformation=getattr(args, "protocol", "hydrostatic"),
                                   axis="xyz".index(getattr(args, "axis", "x")),
                                   unload_refine=getattr(args, "unload_refine", 1),
                                   solver=getattr(args, "solver", "fire"),
                                   alpha_start=getattr(args, "alpha_start", None))
    packing = build_packing(args)
    law = build_law(args, len(packing.material_names))
    targets = protocol.alphas(packing.alpha)  # checks alpha_min and alpha_start first
    t0 = time.perf_counter()
    planned = len(targets) + (args.steps * protocol.unload_refine if args.unload else 0)
    if args.backend == "lammps":
        from micro.lammps import compress_lammps

        kw = {"table_points": table_points} if pair == "table" else {}
        curve = compress_lammps(packing, law, protocol, ranks=args.ranks, pair=pair,
                                statistics=getattr(args, "stats", False), frames=dump, **kw)
        _write(curve, out)
    else:
        partial = out if out.suffix not in (".h5", ".hdf5") else None
        with progress(total=planned, desc="rve compress", unit="step") as bar:
            def tick(i, n, alpha, p):
                bar.update(1)
                bar.set_postfix(alpha=f"{alpha:.4f}", p=f"{p:.3e} Pa", refresh=False)

            curve = compress(packing, law, protocol, progress=tick, partial_path=partial,
                             statistics=getattr(args, "stats", False), frames=dump)
        _write(curve, out)
    wall = time.perf_counter() - t0
    prov = curve.provenance
    n_load = int((curve.branch == 0).sum())
    contacts = curve.coordination[-1] * packing.n / 2 if len(curve) else 0
    print(f"rve compress: {len(curve)} points ({n_load} load, {len(curve) - n_load} unload), "
          f"{packing.n} particles, {contacts:.0f} contacts at the last point, "
          f"p_max = {curve.pressure.max() if len(curve) else 0.0:.4g} Pa, "
          f"wall {wall:.2f} s -> {out}")
    bad = prov.get("not_converged") or []
    if bad:
        print(f"rve compress: warning: {len(bad)} step(s) did not reach the force tolerance "
              f"(see the provenance line of {out})", file=sys.stderr)
    if dump is not None:
        print(f"rve compress: {len(curve)} frames -> {dump}")
    un = prov.get("unloading")
    if un and un.get("alpha_zero_pressure") is not None:
        print(f"rve compress: unloading modulus {un['bulk_modulus_Pa']:.4g} Pa, zero pressure "
              f"at alpha = {un['alpha_zero_pressure']:.6g} (permanent densification "
              f"{un['permanent_densification']:.4g})")
    if un and un.get("bulk_modulus_warning"):
        print(f"rve compress: warning: {un['bulk_modulus_warning']}", file=sys.stderr)
    from coupling.cli_common import set_result

    set_result(args, out=str(out), points=len(curve), load_points=n_load,
               unload_points=len(curve) - n_load, particles=packing.n,
               contacts_last=float(contacts), alpha0=float(packing.alpha),
               p_max_Pa=float(curve.pressure.max()) if len(curve) else 0.0, wall_s=wall,
               not_converged=len(bad), unloading=un or None, dump=dump,
               interrupted=bool(prov.get("interrupted")))
    if prov.get("interrupted"):
        print(f"rve compress: interrupted after {len(curve)} points "
              f"(alpha = {prov['stopped_at']['last_alpha']:.6g}); they are kept in {out}",
              file=sys.stderr)
        return 130
    return 0
