"""The speed-accuracy trade of every knob, measured: error against a converged reference
versus wall time (DESIGN.md section 1 item 4, section 8). Results: docs/tradeoffs.md.

    .venv/bin/python benchmarks/tradeoffs.py [--quick] [--only mesh dt ...] [--md PATH]

Knobs (``--only`` names): ``mesh`` (specimen elements, with the measured convergence
order), ``bodies`` (projectile and plunger elements), ``dt`` (time-step safety factor),
``table`` (Algorithm 1 by PCHIP tables of n_table knots vs the exact solve), ``law``
(fit kind and order of the BCC law, on the law and on the impact it drives),
``packing`` (perfect and jittered packing size), ``tolerance`` (FIRE relaxation
tolerance), ``backend`` (numba vs the NumPy reference solver; our DEM vs LAMMPS).
The impact knobs use the paper's 130 m/s scene over [0, t_end] (benchmarks.tradeoffs_macro),
the particle knobs BCC packings (benchmarks.tradeoffs_micro).

Each knob's table replaces the block between ``<!-- table:NAME -->`` and
``<!-- /table:NAME -->`` of the Markdown file (``--md``, default docs/tradeoffs.md; the
blocks are appended when missing), so the hand-written text around them stays. Plots
(error vs wall time) go to ``<md folder>/tradeoffs/NAME.png`` (generated, not committed).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make ``benchmarks`` importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks import tradeoffs_macro as tm  # noqa: E402
from benchmarks import tradeoffs_micro as tu  # noqa: E402

KNOBS = ("mesh", "bodies", "dt", "table", "law", "packing", "tolerance", "backend")

SETS = {
    "default": dict(t_end=60e-6, mesh=(25, 50, 100, 200, 400, 800, 1600),
                    projectile=(80, 160, 320, 640, 1280), plunger=(16, 32, 63, 126, 252),
                    dt=(0.2, 0.4, 0.6, 0.8, 0.95), dt_ref=0.1, dt_elements=200,
                    n_table=(64, 128, 256, 512, 1024, 2048), n_table_bcc=(128, 512),
                    impact_laws=(("chebyshev", 4), ("chebyshev", 8), ("chebyshev", 12),
                                 ("polynomial", 6), ("table", 11), ("table", 41),
                                 ("table", 161)),
                    perfect=(1, 2, 4, 8, 12, 16, 20), disordered=(1, 2, 3, 4, 5, 6),
                    spread_cells=(2, 4),
                    tols=(1e-1, 1e-2, 1e-3, 1e-4, 1e-5), tol_ref=1e-7, tol_cells=4,
                    lammps_cells=4),
    "quick": dict(t_end=60e-6, mesh=(25, 50, 100, 200, 400), projectile=(80, 160, 320),
                  plunger=(16, 32, 63), dt=(0.4, 0.8, 0.95), dt_ref=0.2, dt_elements=100,
                  n_table=(64, 256, 1024), n_table_bcc=(512,),
                  impact_laws=(("chebyshev", 4), ("chebyshev", 12), ("table", 41)),
                  perfect=(1, 2, 4, 8), disordered=(1, 2, 3, 4), spread_cells=(2,), tols=(1e-2, 1e-4),
                  tol_ref=1e-6, tol_cells=3, lammps_cells=2),
}


# ------------------------------------------------------------------ formatting


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    if isinstance(v, int):
        return str(v)
    if not math.isfinite(v):
        return "nan"
    if v == 0.0:
        return "0"
    return f"{v:.3g}" if 1e-3 <= abs(v) < 1e4 else f"{v:.2e}"


PRECISE = ("final_porosity",)
"""Columns written with 6 significant digits (the value, not an error)."""


def md_table(rows, columns) -> str:
    """A Markdown table of ``rows`` (dicts) with ``columns`` [(key, header)]."""
    lines = ["| " + " | ".join(h for _, h in columns) + " |",
             "| " + " | ".join("---" for _ in columns) + " |"]
    for r in rows:
        lines.append("| " + " | ".join(f"{r[k]:.6g}" if k in PRECISE and k in r else
                                       _fmt(r.get(k)) for k, _ in columns) + " |")
    return "\n".join(lines)


IMPACT_COLS = [("label", "case"), ("elements", "elements (all bodies)"), ("steps", "steps"),
               ("wall_s", "wall [s]"), ("err_u", "error u_interface (rel. max)"),
               ("final_porosity", "mean porosity at t_end"),
               ("err_phi", "error porosity (abs.)")]


def replace_block(text: str, name: str, body: str) -> str:
    """``text`` with the block of table ``name`` replaced by ``body`` (appended if absent)."""
    begin, end = f"<!-- table:{name} -->", f"<!-- /table:{name} -->"
    block = f"{begin}\n{body.rstrip()}\n{end}"
    pat = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if pat.search(text):
        return pat.sub(lambda _m: block, text)
    return text.rstrip() + f"\n\n{block}\n"


def plot_tradeoff(path, series, xlabel="wall time [s]", ylabel="error", title=""):
    """Log-log error vs cost; ``series`` {label: (costs, errors, point labels)}.
    Zero errors (the reference) are left out. Returns the path or None without
    matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    for name, (xs, ys, labels) in series.items():
        pts = [(x, y, lab) for x, y, lab in zip(xs, ys, labels, strict=True)
               if y is not None and y > 0 and x is not None and x > 0]
        if not pts:
            continue
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
        for x, y, lab in pts:
            ax.annotate(lab, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    from matplotlib.ticker import NullFormatter

    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _impact_plot(path, rows, title):
    labels = [r["label"].split(" (")[0] for r in rows]
    walls = [r["wall_s"] for r in rows]
    return plot_tradeoff(path, {"interface displacement": (walls, [r["err_u"] for r in rows],
                                                            labels),
                                "porosity at t_end": (walls, [r["err_phi"] for r in rows],
                                                      labels)}, title=title)


# ------------------------------------------------------------------ knobs


def knob_mesh(cfg, figdir):
    rows, order_u, order_phi = tm.specimen_mesh_study(cfg["mesh"], t_end=cfg["t_end"])
    _impact_plot(figdir / "mesh.png", rows, "specimen mesh, 130 m/s")
    n_fit = [n for n in cfg["mesh"][:-1] if 4 * n <= cfg["mesh"][-1]]
    return (md_table(rows, IMPACT_COLS) +
            f"\n\nMeasured convergence order (log-log least squares of error against "
            f"h = 20 mm / n over n = {', '.join(map(str, n_fit))}): interface displacement "
            f"**{order_u:.2f}**, mean porosity **{order_phi:.2f}**."), dict(
        rows=rows, order_u=order_u, order_phi=order_phi)


def knob_bodies(cfg, figdir):
    out, raw = [], {}
    for body in ("projectile", "plunger"):
        rows = tm.body_mesh_study(body, cfg[body], t_end=cfg["t_end"])
        _impact_plot(figdir / f"mesh_{body}.png", rows, f"{body} mesh, 130 m/s")
        out.append(f"**{body}** (specimen 200 elements):\n\n" + md_table(rows, IMPACT_COLS))
        raw[body] = rows
    return "\n\n".join(out), raw


def knob_dt(cfg, figdir):
    rows = tm.dt_safety_study(cfg["dt"], reference=cfg["dt_ref"], t_end=cfg["t_end"],
                              elements={"specimen": cfg["dt_elements"]})
    _impact_plot(figdir / "dt.png", rows, "time-step safety factor, 130 m/s")
    return (f"Specimen {cfg['dt_elements']} elements.\n\n" + md_table(rows, IMPACT_COLS),
            rows)


def knob_table(cfg, figdir):
    rows = tm.porosity_table_study(cfg["n_table"], t_end=cfg["t_end"])
    _impact_plot(figdir / "porosity_table.png", rows, "porosity table vs solve, 130 m/s")
    with tempfile.TemporaryDirectory() as d:
        path, resolver = tm.bcc_law_file(d)
        brows = tm.porosity_table_study(cfg["n_table_bcc"], t_end=cfg["t_end"], rve=path,
                                        law_resolver=resolver)
    _impact_plot(figdir / "porosity_table_bcc.png", brows, "porosity table vs solve, BCC law")
    return ("Carroll-Holt (the paper scene's law):\n\n" + md_table(rows, IMPACT_COLS) +
            "\n\nThe BCC law (Chebyshev 12, rescaled to alpha0 = 1/0.7), where every "
            "solve iteration inverts the learned law numerically:\n\n" +
            md_table(brows, IMPACT_COLS)), dict(ch=rows, bcc=brows)


def knob_law(cfg, figdir):
    rows, laws = tm.law_fit_study()
    cols = [("label", "fit (kind, order / table nodes)"), ("err_max", "max abs(dp) / max p"),
            ("err_rel", "max abs(dp) / max(p, 1e-3 max p)"), ("fit_s", "fit wall [s]"),
            ("eval_ns", "ns per p(alpha)"), ("error", "refused")]
    ok = [r for r in rows if "err_max" in r]
    series = {}
    for kind in ("chebyshev", "polynomial", "table"):
        sel = [r for r in ok if r["label"].startswith(kind)]
        series[kind] = ([float(r["label"].split()[1]) for r in sel],
                        [r["err_max"] for r in sel], [r["label"].split()[1] for r in sel])
    plot_tradeoff(figdir / "law_fit.png", series, xlabel="order / table nodes",
                  ylabel="max abs(dp) / max p", title="BCC law vs closed form")
    chosen = {f"{k} {o}": laws[(k, o)] for k, o in cfg["impact_laws"] if (k, o) in laws}
    with tempfile.TemporaryDirectory() as d:
        irows = tm.law_impact_study(chosen, d, t_end=cfg["t_end"])
    _impact_plot(figdir / "law_impact.png", irows, "BCC law fits in the impact, 130 m/s")
    text = ("Fit of one DEM curve (1-cell perfect BCC, 160 steps from alpha0 = 1.4702 to 1) "
            "against the closed form on 2000 points of [1, alpha0):\n\n" + md_table(rows, cols)
            + "\n\nThe impact they drive (specimen 200 elements; reference: a PCHIP table "
            "through the closed form at 801 points):\n\n" + md_table(irows, IMPACT_COLS))
    return text, dict(fit=rows, impact=irows)


def knob_packing(cfg, figdir):
    perfect = tu.perfect_size_study(cfg["perfect"])
    dis = tu.disordered_size_study(cfg["disordered"])
    spreads = [tu.seed_spread(c) for c in cfg["spread_cells"]]
    plot_tradeoff(figdir / "packing.png",
                  {"jittered": ([r["wall_s"] for r in dis], [r["err_p"] for r in dis],
                                [str(r["particles"]) for r in dis])},
                  title="jittered BCC packing size")
    cols = [("label", "particles"), ("wall_s", "wall [s] per curve"),
            ("err_p", "max abs(dp) / max p"), ("not_converged", "steps not converged")]
    def scaling(rows, n_min):
        sel = [r for r in rows if r["particles"] >= n_min and r["wall_s"] > 0]
        b = tm.convergence_order([r["particles"] for r in sel], [r["wall_s"] for r in sel])
        last = sel[-1]
        ext = {n: last["wall_s"] * (n / last["particles"]) ** b for n in (16_000, 128_000)}
        return (f"wall ~ N^{b:.2f} (fit over N >= {n_min}); extrapolated "
                f"{ext[16_000]:.3g} s at 16 000 and {ext[128_000]:.3g} s at 128 000 particles")

    return ("Perfect lattices (10 steps, alpha0 -> 1.1; reference: closed form):\n\n" +
            md_table(perfect, cols[:3]) + "\n\nPerfect: " + scaling(perfect, 128) +
            f".\n\nJittered lattices (amplitude {tu.JITTER:g} D, 6 steps, alpha0 -> 1.2, "
            "force_tol_rel 1e-4, max_iter 100000; reference: the largest):\n\n" +
            md_table(dis, cols) + "\n\nJittered: " + scaling(dis, 16) + "." +
            "".join(f"\n\nSpread over {sp['seeds']} jitter seeds at {sp['particles']} "
                    f"particles: {sp['spread']:.3g} of max p (largest deviation of one "
                    f"seed's curve from the mean curve; {sp['wall_s']:.3g} s per curve)."
                    for sp in spreads)), dict(perfect=perfect, disordered=dis,
                                              spreads=spreads)


def knob_tolerance(cfg, figdir):
    rows = tu.tolerance_study(cfg["tols"], reference=cfg["tol_ref"], cells=cfg["tol_cells"])
    plot_tradeoff(figdir / "tolerance.png",
                  {"jittered": ([r["wall_s"] for r in rows], [r["err_p"] for r in rows],
                                [r["label"].split()[0] for r in rows])},
                  title="FIRE force tolerance")
    n = 2 * cfg["tol_cells"] ** 3
    cols = [("label", "force_tol_rel"), ("wall_s", "wall [s] per curve"),
            ("err_p", "max abs(dp) / max p"),
            ("diff_next", "same vs the next tighter tolerance"),
            ("not_converged", "steps not converged")]
    return f"Jittered BCC, {n} particles, 6 steps alpha0 -> 1.2:\n\n" + md_table(rows, cols), rows


def knob_backend(cfg, figdir):
    nb = tm.numba_vs_reference()
    lam = tu.lammps_vs_dem(cells=cfg["lammps_cells"])
    text = (f"Impact solver, {nb['steps']} steps of the paper scene: numba "
            f"{nb['numba'] * 1e6:.0f} us/step, NumPy reference {nb['reference'] * 1e6:.0f} "
            f"us/step (ratio {nb['reference'] / nb['numba']:.0f}x); largest difference of "
            f"the node positions {nb['max_dx_m']:.1e} m (equal accuracy: the same "
            "arithmetic).\n\n")
    if lam:
        cols = [("label", "packing, backend"), ("wall_s", "wall [s] per curve"),
                ("err_p", "max abs(dp) / max p")]
        dp = max(abs(a - b) for a, b in zip(lam[2]["pressure"], lam[3]["pressure"],
                                             strict=True)) / max(lam[2]["pressure"])
        text += ("DEM curves, force_tol_rel 1e-4, 6 steps alpha0 -> 1.2 (reference: the "
                 "closed form for the perfect lattice, our DEM at force_tol_rel 1e-7 for the "
                 "jittered one):\n\n" + md_table(lam, cols) +
                 f"\n\nJittered: LAMMPS vs our DEM differ by {dp:.1e} of max p.")
        for r in lam:
            r.pop("pressure")
    else:
        text += "LAMMPS is not available here: no DEM comparison."
    return text, dict(impact=nb, dem=lam)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sets (a few minutes)")
    ap.add_argument("--only", nargs="+", choices=KNOBS, default=list(KNOBS))
    ap.add_argument("--md", default=str(Path(__file__).resolve().parents[1] / "docs" /
                                        "tradeoffs.md"), help="Markdown file to update")
    args = ap.parse_args(argv)
    cfg = SETS["quick" if args.quick else "default"]
    md = Path(args.md)
    figdir = md.parent / "tradeoffs"
    raw = {}
    t_all = time.perf_counter()
    for name in args.only:
        t0 = time.perf_counter()
        body, raw[name] = globals()[f"knob_{name}"](cfg, figdir)
        wall = time.perf_counter() - t0
        body += f"\n\n(knob measured in {wall:.0f} s of wall time, set "\
                f"{'quick' if args.quick else 'default'}, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())})"
        print(f"## {name} ({wall:.0f} s)\n{body}\n", flush=True)
        # read-modify-write per knob: runs of other knobs may update the same file
        text = md.read_text() if md.is_file() else "# Speed-accuracy trade-offs\n"
        md.parent.mkdir(parents=True, exist_ok=True)
        md.write_text(replace_block(text, name, body))
        figdir.mkdir(parents=True, exist_ok=True)
        (figdir / f"{name}.json").write_text(json.dumps(raw[name], indent=1, default=float))
    print(f"total {time.perf_counter() - t_all:.0f} s; tables in {md}, plots in {figdir}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
