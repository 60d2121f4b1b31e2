"""`rve calibrate`: fit scene parameters to measured displacement histories.

``rve calibrate DATA.csv [DATA2.csv ...] [--scene S] [--velocity V [V2 ...]]
--param sigma_0=90e6:10e6:1e9 [--param beta_c=0.2:0:1] [--point X0] [--time-offset T]
[--set KEY=VALUE ...] [--out DIR]``

Each CSV holds time [s] (t = 0 at the first plunger-specimen contact), displacement [m]
and optionally the 1-sigma uncertainty [m] of the plunger-specimen interface (or, with
``--point X0``, of the specimen's material point X0 [m] behind its front face). One
``--velocity`` per file (or one for all) sets the impact velocity of that record;
``--set`` changes the base scene (coupling.sweep keys, e.g. a coarser mesh). Prints the
fitted values with their 1-sigma uncertainties; with ``--out`` writes
``calibration.json``, ``calibration.md`` and ``fit_<i>.csv`` (measured vs model).
"""

from __future__ import annotations


def add_arguments(parser):
    parser.add_argument("data", nargs="+", help="measured history CSV file(s)")
    parser.add_argument("--scene", default=None, help="base scene TOML (default: the paper's)")
    parser.add_argument("--velocity", type=float, nargs="+", default=None,
                        help="impact velocity [m/s] of each record (one, or one per file)")
    parser.add_argument("--param", action="append", required=True,
                        metavar="KEY=X0[:LOWER:UPPER]",
                        help="a parameter to fit and its start value and bounds (SI); "
                             "repeatable; e.g. sigma_0=90e6:10e6:1e9, beta_c=0.2:0:1")
    parser.add_argument("--point", type=float, default=None, metavar="X0",
                        help="fit a specimen material point at X0 [m] behind its front "
                             "face instead of the plunger-specimen interface")
    parser.add_argument("--time-offset", type=float, default=0.0, dest="time_offset",
                        help="added to the records' times [s] (their t = 0 is the first "
                             "plunger-specimen contact) [0]")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        dest="fixed", help="a change of the base scene (repeatable)")
    parser.add_argument("--diff-step", type=float, default=None, dest="diff_step",
                        help="relative finite-difference step [0.02]")
    parser.add_argument("--max-solves", type=int, default=50, dest="max_nfev",
                        help="at most this many residual evaluations (least_squares "
                             "max_nfev; Jacobian solves not counted) [50]")
    parser.add_argument("--out", default=None, metavar="DIR", help="output folder")


def parse_param(text: str) -> tuple[str, object]:
    """``"sigma_0=90e6:10e6:1e9"`` -> ("sigma_0", (9e7, 1e7, 1e9)); ``"sigma_0=90e6"`` ->
    ("sigma_0", 9e7) (default bounds)."""
    if "=" not in text:
        raise ValueError(f"--param {text!r}: allowed KEY=X0[:LOWER:UPPER]")
    key, spec = text.split("=", 1)
    parts = spec.split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"--param {text!r}: {spec!r} is not numbers X0[:LOWER:UPPER]") from None
    if len(vals) == 1:
        return key.strip(), vals[0]
    if len(vals) == 3:
        return key.strip(), tuple(vals)
    raise ValueError(f"--param {text!r}: allowed KEY=X0 or KEY=X0:LOWER:UPPER")


def run(args) -> int:
    from coupling.calibrate import (
        DEFAULT_DIFF_STEP,
        Experiment,
        calibrate,
        read_history,
        write_calibration,
    )
    from coupling.progress import progress
    from coupling.resolve import make_resolver
    from coupling.sweep import apply_changes, parse_set_option
    from macro.scene import load_scene, packaged_scene_text, parse_scene

    base = parse_scene(packaged_scene_text("paper")) if args.scene is None \
        else load_scene(args.scene)
    fixed = dict(parse_set_option(s) for s in args.fixed)
    params = dict(parse_param(p) for p in args.param)
    vel = args.velocity
    if vel is not None and len(vel) not in (1, len(args.data)):
        raise ValueError(f"--velocity: {len(vel)} values for {len(args.data)} files; "
                         "allowed one, or one per file")
    if args.max_nfev < 1:
        raise ValueError(f"--max-solves = {args.max_nfev} is out of range; allowed >= 1")
    if args.out:
        from coupling.outpaths import check_output_folder

        check_output_folder(args.out, "--out")
    exps = []
    for i, path in enumerate(args.data):
        changes = dict(fixed)
        if vel is not None:
            changes["velocity"] = vel[0] if len(vel) == 1 else vel[i]
        scene = apply_changes(base, changes) if changes else base
        exps.append(Experiment(scene, read_history(path), point_m=args.point,
                               time_offset_s=args.time_offset))
    with progress(total=None, desc="calibrate", unit="solve") as bar:
        result = calibrate(exps, params, diff_step=args.diff_step or DEFAULT_DIFF_STEP,
                           law_resolver=make_resolver(), max_nfev=args.max_nfev,
                           progress=bar)
    print(result.to_markdown(), end="")
    if args.out:
        for p in write_calibration(result, exps, args.out):
            print(f"rve calibrate: wrote {p}")
    return 0 if result.success else 1
