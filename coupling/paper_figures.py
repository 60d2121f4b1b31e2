"""The paper's impact figures from the runs of its plan (``coupling.paper_plan``).

:func:`figures` draws Figs. 18-27, 31 (CH), 32-34 (BCC against CH, when the plan has BCC
runs) and 35-41 (the relaxed 1D constraint) with ``coupling.plots`` and
``coupling.plots_compare`` and returns the numbers each figure reports; ``rve paper`` and
``examples/paper/figures.py`` both call it.
"""

from __future__ import annotations

import time
from pathlib import Path

from coupling import plots
from coupling import plots_compare as pc
from coupling.paper_plan import SIGMA0_PAPER, PaperConfig, RunKey

THREE = (52.0, 101.0, 130.0)
"""The velocities of the interface-displacement and bulk-porosity figures [m/s]."""
TWO = (112.0, 139.0)
"""The velocities of the material-point figures (Figs. 14-15, 22) [m/s]."""

def figures(cfg: PaperConfig, runs: dict, out: Path) -> dict:
    """Every impact figure of the plan into ``out/figures`` from ``runs`` {RunKey:
    macro.results.Results}; returns the numbers of each figure (and ``wall_s``). The
    BCC figures (32-34) are drawn when the plan has BCC runs."""
    t0 = time.perf_counter()
    fd = out / "figures"
    fd.mkdir(parents=True, exist_ok=True)
    s0, br = SIGMA0_PAPER, cfg.beta_relaxed
    v130 = cfg.nearest(130.0)

    def by_v(law, beta, vs=None):
        vs = cfg.velocities if vs is None else [cfg.nearest(v) for v in vs]
        return {v: runs[RunKey(law, beta, v, s0)] for v in dict.fromkeys(vs)}

    def sigma_runs(v):
        return {s: runs[RunKey("ch", 0.0, v, s)] for s in cfg.sigma0s
                if RunKey("ch", 0.0, v, s) in runs}

    ch, rel = by_v("ch", 0.0), by_v("ch", br)
    n = {}
    n["18"] = plots.fig_18(ch[cfg.nearest(52)], fd / "fig_18.png")
    n["19"] = plots.fig_19(ch[cfg.nearest(52)], fd / "fig_19.png")
    v20 = cfg.nearest(cfg.sigma0_velocities[0])
    n["20"] = plots.fig_20(sigma_runs(v20), fd / "fig_20.png")
    for v in cfg.sigma0_velocities[1:]:
        n[f"20_{cfg.nearest(v):g}"] = plots.fig_20(sigma_runs(cfg.nearest(v)),
                                                   fd / f"fig_20_{cfg.nearest(v):g}.png")
    n["21"] = plots.fig_21(by_v("ch", 0.0, THREE), fd / "fig_21.png")
    n["22"] = plots.fig_22(by_v("ch", 0.0, TWO), fd / "fig_22.png")
    n["24"] = plots.fig_24(ch[cfg.nearest(139)], fd / "fig_24.png")
    n["25"] = plots.fig_25(ch[v130], fd / "fig_25.png")
    n["26"] = plots.fig_26(by_v("ch", 0.0, THREE), fd / "fig_26.png")
    n["27"] = plots.fig_27(ch[cfg.nearest(112)], fd / "fig_27.png")
    vs31 = sorted(cfg.velocities + cfg.fig31_extra)
    n["31"] = plots.fig_31({v: runs[RunKey("ch", 0.0, v, s0)] for v in vs31},
                           fd / "fig_31.png")
    n.update(_bcc_figures(cfg, by_v, fd, n) if RunKey("bcc", 0.0, v130, s0) in runs else {})
    n.update(_beta_figures(cfg, runs, by_v, fd, ch, rel))
    n["wall_s"] = time.perf_counter() - t0
    return n


def _bcc_figures(cfg, by_v, fd, n):
    """Figs. 32-34: the BCC law against CH."""
    out = {}
    pair3 = {"CH": by_v("ch", 0.0, THREE), "BCC": by_v("bcc", 0.0, THREE)}
    out["32"] = pc.plot_interface_displacement(
        pair3, fd / "fig_32.png",
        title="paper Fig. 32: BCC (symbols) vs CH (solid), interface displacement")
    pair2 = {"CH": by_v("ch", 0.0, TWO), "BCC": by_v("bcc", 0.0, TWO)}
    out["33"] = {v: pc.plot_material_points(pair2, v, fd / f"fig_33_{v:g}.png")
                 for v in dict.fromkeys(cfg.nearest(x) for x in TWO)}
    out["34"] = plots.fig_26(by_v("bcc", 0.0, THREE), fd / "fig_34.png", figure="34")
    out["34"]["full_compaction_us_ch"] = n["26"]["full_compaction_us"]
    return out


def _beta_figures(cfg, runs, by_v, fd, ch, rel):
    """Figs. 35-41: the relaxed 1D constraint beta_c."""
    s0, br, v130 = SIGMA0_PAPER, cfg.beta_relaxed, cfg.nearest(130.0)
    n = {}
    by_beta = {b: runs[RunKey("ch", b, v130, s0)] for b in cfg.betas}
    n["35"] = plots.fig_35(by_beta, fd / "fig_35.png")
    n["36"] = plots.fig_36(by_beta, fd / "fig_36.png")
    n["37"] = plots.fig_37(by_v("ch", br, THREE), fd / "fig_37.png", beta_c=br)
    n["38"] = plots.fig_38(by_v("ch", br, TWO), fd / "fig_38.png", beta_c=br)
    n["39"] = plots.fig_39(by_v("ch", br, THREE), fd / "fig_39.png", beta_c=br)
    n["40"] = plots.fig_40({0.0: ch, br: rel}, fd / "fig_40.png")
    n["41"] = plots.fig_27(rel[cfg.nearest(112)], fd / "fig_41.png")
    return n
