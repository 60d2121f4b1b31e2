"""The `rve paper` report: each figure beside the paper's statement and our number.

:func:`write_report(out_dir, numbers, table)` writes ``out_dir/report.md`` from the
``numbers`` dict of :mod:`coupling.commands.paper` (the content of ``numbers.json``:
JSON keys are strings, so velocities, sigma_0 and beta_c keys are read back with
``float``). Where the paper makes a checkable claim (a trend, a number) the entry says
whether our run reproduces it ("yes" / "no" / "partly") and why; the verdicts are
computed, not written by hand.
"""

from __future__ import annotations

from pathlib import Path

from coupling import verdicts as V


def _f(x, fmt=".3g", none="n/a"):
    return none if x is None else format(x, fmt)


def _by_key(d: dict) -> list:
    """[(float key, value)] sorted by key (JSON turned the keys into strings)."""
    return sorted(((float(k), v) for k, v in d.items()), key=lambda kv: kv[0])


def _series(d: dict, unit="", fmt=".3g", key_fmt="g") -> str:
    return ", ".join(f"{k:{key_fmt}}: {_f(v, fmt)}{unit}" for k, v in _by_key(d))


def _monotone(values, increasing=True) -> bool:
    return all((b > a) if increasing else (b < a) for a, b in zip(values, values[1:], strict=False))


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def _combine(*flags: bool) -> str:
    """'yes' if every part of a claim holds, 'no' if none, else 'partly'."""
    return "yes" if all(flags) else ("no" if not any(flags) else "partly")


def _say(v: V.Verdict) -> str:
    return f"{v.word}: {v.text}."


def _entries(n: dict) -> list[dict]:
    """One dict per figure: id, title, images, paper, ours, verdict."""
    F = n["figures"]
    hug = n["hugoniot"]
    law = n["bcc_law"]
    out = []

    fx = hug["fix_simple"] or {}
    out.append(dict(
        id="5-6", title="U_s-u_p of the porous material, without and with the low-pressure fix",
        images=["figures/hugoniot/us_up.png", "figures/hugoniot/p_v.png"],
        paper="The porous Hugoniot shows an anomalous U_s-u_p branch at low pressure "
              "(Fig. 5); the fix of Eq. 30 removes it and bounds the bulk wave speed (Fig. 6).",
        ours=f"Without the fix U_s starts at {_f(hug['us_first_nofix_m_s'], '.0f')} m/s and dips "
             f"to {_f(hug['us_min_nofix_m_s'], '.0f')} m/s before rising; with it J* = "
             f"{_f(fx.get('J_star'), '.5f')}, p* = {_f((fx.get('p_star') or 0) / 1e6, '.1f')} MPa, "
             f"U_s* = {_f(fx.get('U_s_star'), '.0f')} m/s and U_s >= "
             f"{_f(hug['us_min_fix_m_s'], '.0f')} m/s (Ni/Al 30/70 at 70 % TMD; the paper's "
             "Figs. 5-6 show Al-2024 data, which we do not have).",
        verdict=_say(V.fig_5_6(fx.get("active"), hug["us_first_nofix_m_s"],
                               hug["us_min_nofix_m_s"], hug["us_first_fix_m_s"],
                               hug["us_min_fix_m_s"]))))
    out.append(dict(
        id="17", title="alpha(p) of the Carroll-Holt law (Eq. 26)",
        images=["figures/hugoniot/alpha_p.png"],
        paper="alpha stays at alpha0 until p_crit, then decreases towards 1 (Fig. 17).",
        ours=f"p_crit = {hug['p_crit_MPa']:.1f} MPa (Eq. 27), alpha1 = {hug['alpha1']:.5f}, "
             f"alpha2 = {hug['alpha2']:.5f}.",
        verdict=_say(V.fig_17(hug["alpha_p"]["p_Pa"], hug["alpha_p"]["alpha"],
                              hug["p_crit_MPa"] * 1e6, hug["alpha0"]))))

    f18 = F["18"]
    out.append(dict(
        id="18", title="contact-pair displacements at 52 m/s", images=["figures/fig_18.png"],
        paper="The contact pairs (x_p, y_1) and (y_N, z_1) move together while in contact.",
        ours=f"max x_p = {f18['max_x_p_mm']:.3f} mm, max y_N = {f18['max_y_N_mm']:.3f} mm; "
             f"largest pair mismatch {f18['max_mismatch_pp_um']:.1f} um (projectile-plunger), "
             f"{f18['max_mismatch_ps_um']:.1f} um (plunger-specimen), including separation.",
        verdict="shown (no number in the paper)."))
    f19 = F["19"]
    out.append(dict(
        id="19", title="energies and momentum at 52 m/s", images=["figures/fig_19.png"],
        paper="The total energy is preserved (a slight increase from the contact "
              "formulation); the momentum degrades as the system comes to rest.",
        ours=f"total energy / E0 from {f19['total_start']:.4f} to {f19['total_end']:.4f} "
             f"(max deviation {f19['total_max_dev']:.2e}); momentum / P0 at the end "
             f"{f19['momentum_end']:.3f}.",
        verdict=_say(V.fig_19(f19["total_max_dev"], f19["momentum_end"]))))
    for key in sorted((k for k in F if k == "20" or k.startswith("20_")), key=len):
        f20 = F[key]
        v20 = f20["velocity_m_s"]
        d20 = dict(_by_key(f20["max_interface_mm"]))
        out.append(dict(
            id=key.replace("_", " at "),
            title=f"effect of sigma_0 on the plunger displacement ({v20:g} m/s)",
            images=[f"figures/fig_{key}.png"],
            paper="Higher sigma_0 gives a softer response and smaller plunger stoppage "
                  "positions; sigma_0 = 90 MPa matches the 52 m/s test (the text studies "
                  "52 m/s, the caption says 130 m/s).",
            ours="max interface displacement: " + ", ".join(
                f"sigma_0 = {k / 1e6:g} MPa: {d:.3f} mm" for k, d in d20.items()) + ".",
            verdict=_say(V.fig_20(d20, v20))))
    out.append(dict(
        id="21", title="interface displacement at 52, 101, 130 m/s (CH)",
        images=["figures/fig_21.png"],
        paper="Compared with the tests; 1D predictions are stiffer for v_p > 100 m/s "
              "(attributed to the 1D constraint).",
        ours="max interface displacement: " + _series(F["21"]["max_interface_mm"], " mm", ".3f")
             + " (m/s).", verdict="shown; no test data in the repository to compare."))
    f22 = F["22"]["final_position_mm"]
    out.append(dict(
        id="22", title="material-point positions at 112 and 139 m/s (CH)",
        images=["figures/fig_22.png"],
        paper="Material-point trajectories follow the tests through several wave reflections.",
        ours="final positions of X0 = " + ", ".join(f"{x:g}" for x in F["22"]["X0_mm"])
             + " mm: " + "; ".join(f"{v:g} m/s: " + ", ".join(f"{p:.2f}" for p in pos)
                                   for v, pos in _by_key(f22)) + " mm.",
        verdict="shown; no test data in the repository."))
    f24 = F["24"]
    pr, cp = f24.get("precursor_speed_km_s"), f24.get("compaction_speed_km_s")
    out.append(dict(
        id="24", title="wave positions at 139 m/s", images=["figures/fig_24.png"],
        paper="A two-wave structure; simulated speeds 3.46 km/s (first) and 1.06 km/s "
              "(second); measured 2.7 and 0.46 km/s.",
        ours=f"precursor {_f(pr, '.2f')} km/s, compaction wave {_f(cp, '.2f')} km/s (lab frame; "
             f"material frame {_f(f24.get('precursor_material_speed_km_s'), '.2f')} / "
             f"{_f(f24.get('compaction_material_speed_km_s'), '.2f')} km/s).",
        verdict=_say(V.fig_24(pr, cp))))
    fc = F["26"]["full_compaction_us"]
    v130 = max(float(k) for k in fc)
    t130 = fc[[k for k in fc if float(k) == v130][0]]
    tc = F["25"]["t_contact_us"]
    out.append(dict(
        id="25", title="porosity and pressure profiles at 130 m/s", images=["figures/fig_25.png"],
        paper="At 130 m/s the pores have collapsed completely at the end of 90 us.",
        ours="mean porosity at t - t_c = " + ", ".join(
            f"{t:.0f} us: {p:.3f}" for t, p in zip(F["25"]["times_us"], F["25"]["mean_porosity"],
                                                     strict=True))
             + f"; every element dense (porosity < 1e-3) at t = {_f(t130, '.1f')} us after impact "
               f"(t - t_c = {_f(None if t130 is None else t130 - tc, '.1f')} us; contact at "
               f"t_c = {tc:.1f} us).",
        verdict=_say(V.fig_25(None if t130 is None else t130 - tc, v130))))
    f26 = F["26"]
    out.append(dict(
        id="26", title="bulk porosity and compression at 52, 101, 130 m/s (CH)",
        images=["figures/fig_26.png"],
        paper="Higher impact velocities give higher pressures and more consolidation.",
        ours="final bulk porosity " + _series(f26["final_bulk_porosity"], "", ".3f")
             + "; max y_N " + _series(f26["max_y_N_mm"], " mm", ".2f") + " (m/s).",
        verdict=_say(V.fig_26(dict(_by_key(f26["final_bulk_porosity"]))))))
    f27 = F["27"]
    out.append(dict(
        id="27", title="local porosity and pressure at material points (112 m/s)",
        images=["figures/fig_27.png"],
        paper="Local pressure drives the pore collapse at each material point.",
        ours="max pressure at X0 = " + ", ".join(
            f"{x:g} mm: {p:.0f} MPa" for x, p in zip(f27["X0_mm"], f27["max_pressure_MPa"],
                                                     strict=True))
             + "; final porosity " + ", ".join(f"{p:.3f}" for p in f27["final_porosity"]) + ".",
        verdict="shown."))
    if n.get("quasi3d"):
        out.append(_quasi3d_entry(n["quasi3d"]))
    f31 = F["31"]
    share = [p / t if t > 0 else float("nan") for p, t in zip(f31["dT_plastic_K"], f31["dT_K"],
                                                              strict=True)]
    out.append(dict(
        id="31", title="average temperature rise vs velocity", images=["figures/fig_31.png"],
        paper="Plastic dissipation dominates the heating at low to threshold velocities; the "
              "shock part dominates as the velocity increases.",
        ours="<dT> = " + ", ".join(f"{v:g} m/s: {t:.0f} K ({100 * s:.0f} % plastic)"
                                   for v, t, s in zip(f31["velocity_m_s"], f31["dT_K"], share,
                                                      strict=True)) + ".",
        verdict=_say(V.fig_31(f31["velocity_m_s"], f31["dT_K"], f31["dT_plastic_K"]))))

    f32 = F["32"]
    ch32, bcc32 = _by_key(f32["CH"]), dict(_by_key(f32["BCC"]))
    out.append(dict(
        id="32", title="BCC law vs CH: interface displacement (52, 101, 130 m/s)",
        images=["figures/fig_32.png", "figures/bcc_law.png"],
        paper="The BCC law (kappa = 530 MPa, m = 3, Eq. 64) changes the predictions mostly at "
              "the lower velocities.",
        ours="max interface displacement CH / BCC: " + ", ".join(
            f"{v:g} m/s: {1e3 * d:.3f} / {1e3 * bcc32[v]:.3f} mm "
            f"({100 * (bcc32[v] / d - 1):+.1f} %)" for v, d in ch32) + ". "
             f"BCC law: {law['kind']} fit, residual {_f(law['fit_max_rel_residual'], '.2e')} "
             f"(max rel.), p(alpha = 1) = {law['p_full_compaction_MPa']:.0f} MPa vs CH "
             f"p_crit = {law['p_ch_crit_MPa']:.0f} MPa; rescaled from alpha0 = "
             f"{law['alpha0_bcc']:.4f} to {law['alpha0_specimen']:.4f}.",
        verdict=_yes(abs(bcc32[ch32[0][0]] / ch32[0][1] - 1) >= abs(bcc32[ch32[-1][0]]
                                                                    / ch32[-1][1] - 1))
        + ": the relative difference is largest at the lowest velocity."))
    f33 = F["33"]
    out.append(dict(
        id="33", title="BCC vs CH material-point positions (112, 139 m/s)",
        images=[f"figures/fig_33_{float(v):g}.png" for v in f33],
        paper="BCC results (symbols) beside CH (dashed).",
        ours="; ".join(f"{float(v):g} m/s, final position of X0 = 0 mm: CH "
                       f"{1e3 * d['CH'][min(d['CH'], key=float)]:.2f} mm, BCC "
                       f"{1e3 * d['BCC'][min(d['BCC'], key=float)]:.2f} mm"
                       for v, d in f33.items()) + ".", verdict="shown."))
    f34 = F["34"]
    ch_phi = dict(_by_key(F["26"]["final_bulk_porosity"]))
    bcc_phi = _by_key(f34["final_bulk_porosity"])
    full_bcc = dict(_by_key(f34["full_compaction_us"]))
    out.append(dict(
        id="34", title="BCC: bulk porosity and compression", images=["figures/fig_34.png"],
        paper="CH delays pore collapse until p > p_crit, BCC decreases the porosity "
              "continuously at all levels of deformation; the constraints still give complete "
              "compaction at 130 m/s.",
        ours="final bulk porosity BCC / CH: " + ", ".join(
            f"{v:g} m/s: {p:.3f} / {ch_phi.get(v, float('nan')):.3f}" for v, p in bcc_phi)
             + "; BCC fully dense at " + ", ".join(
            f"{v:g} m/s: " + ("never" if t is None else f"{t:.1f} us")
            for v, t in full_bcc.items()) + ".",
        verdict=_yes(bcc_phi[0][1] < ch_phi.get(bcc_phi[0][0], 0.0))
        + f": at {bcc_phi[0][0]:g} m/s BCC leaves less porosity than CH; complete "
          f"compaction at the highest velocity: {_yes(full_bcc[max(full_bcc)] is not None)}."))

    f35 = _by_key(F["35"]["max_interface_mm"])
    out.append(dict(
        id="35", title="effect of beta_c on the plunger displacement (130 m/s)",
        images=["figures/fig_35.png"],
        paper="Relaxing the 1D constraint (beta_c from 0 to 0.5) moves the prediction towards "
              "the tests (larger displacement).",
        ours="max interface displacement: " + ", ".join(f"beta_c = {b:g}: {d:.3f} mm"
                                                        for b, d in f35) + ".",
        verdict=_yes(_monotone([d for _, d in f35]))
        + ": displacement grows with beta_c."))
    f36 = _by_key(F["36"]["min_mean_sigma22_MPa"])
    out.append(dict(
        id="36", title="average lateral stress sigma_22 vs beta_c (130 m/s)",
        images=["figures/fig_36.png"],
        paper="More lateral expansion relaxes the constraint stress sigma_22.",
        ours="most compressive mean sigma_22: " + ", ".join(f"beta_c = {b:g}: {s:.0f} MPa"
                                                            for b, s in f36) + ".",
        verdict=_yes(_monotone([abs(s) for _, s in f36], increasing=False))
        + ": |sigma_22| falls with beta_c."))
    for fid, what in (("37", "interface displacement"), ("38", "material-point positions"),
                      ("39", "bulk porosity and compression")):
        f = F[fid]
        if fid == "37":
            ours = "max interface displacement " + _series(f["max_interface_mm"], " mm", ".3f")
        elif fid == "38":
            ours = "final positions " + "; ".join(
                f"{v:g} m/s: " + ", ".join(f"{p:.2f}" for p in pos)
                for v, pos in _by_key(f["final_position_mm"])) + " mm"
        else:
            ours = "final bulk porosity " + _series(f["final_bulk_porosity"], "", ".3f")
        verdict = "shown; no test data in the repository."
        if fid == "39":
            ch0 = dict(_by_key(F["26"]["final_bulk_porosity"]))
            rel = dict(_by_key(f["final_bulk_porosity"]))
            verdict = _say(V.fig_39(rel, ch0))
        out.append(dict(id=fid, title=f"CH with beta_c = 0.375: {what}",
                        images=[f"figures/fig_{fid}.png"],
                        paper="With relaxed constraints the predictions approach the tests; "
                              "the final compacted state changes immediately (Fig. 39).",
                        ours=ours + ".", verdict=verdict))
    f40 = F["40"]["max_interface_mm"]
    keys = sorted(f40, key=float)
    b0, b1 = dict(_by_key(f40[keys[0]])), dict(_by_key(f40[keys[-1]]))
    f39 = dict(_by_key(F["39"]["final_bulk_porosity"]))
    out.append(dict(
        id="40", title="maximum compression vs velocity, beta_c = 0 and 0.375",
        images=["figures/fig_40.png"],
        paper="Relaxed constraints give larger plunger displacements (closer to the tests) "
              "and incomplete compaction at the higher velocities.",
        ours="max interface displacement beta_c = 0 / 0.375: " + ", ".join(
            f"{v:g} m/s: {b0[v]:.3f} / {b1.get(v, float('nan')):.3f} mm" for v in b0)
             + "; final bulk porosity with beta_c = 0.375 at the highest of 52/101/130 m/s: "
             f"{f39[max(f39)]:.3f}.",
        verdict=_combine(all(b1[v] > b0[v] for v in b0 if v in b1), f39[max(f39)] > 1e-3)
        + ": larger displacements with beta_c = 0.375: "
        + _yes(all(b1[v] > b0[v] for v in b0 if v in b1)) + "; "
        + ("incomplete" if f39[max(f39)] > 1e-3 else "complete")
        + f" compaction at {max(f39):g} m/s with beta_c = 0.375 (paper: incomplete)."))
    p27, p41 = max(F["27"]["max_pressure_MPa"]), max(F["41"]["max_pressure_MPa"])
    out.append(dict(
        id="41", title="local porosity and pressure at 112 m/s, beta_c = 0.375",
        images=["figures/fig_41.png"],
        paper="Relaxed constraints lower the maximum pressure at 112 m/s (Figs. 27 and 41).",
        ours=f"max pressure at the tracked points {p41:.0f} MPa (beta_c = 0.375) vs "
             f"{p27:.0f} MPa (beta_c = 0).",
        verdict=_yes(p41 < p27) + "."))
    return out


def _quasi3d_entry(q: dict) -> dict:
    """Figs. 28-30 from the summary of ``coupling.commands.paper.quasi3d_stage``."""
    def diffs(rows):
        return "; ".join(f"{1e6 * r['time']:.0f} us: pressure rms {r['pressure_rms']:.1%} of "
                         f"the 1D peak, porosity rms {r['porosity_rms']:.4f}" for r in rows)

    run = q["paper_run"]
    el = q["key"]["elements"]
    return dict(
        id="28-30", title="quasi-3D check: 1D vs 2D plane-strain profiles at 28, 52, 64 us",
        images=[f"quasi3d/{f}" for f in q["figure_files"]],
        paper="With a piston fitted to the 1D plunger displacement (6th-degree polynomial, "
              "Fig. 29a) the quasi-3D model reproduces the 1D pressure and porosity profiles "
              "at 28, 52, 64 us; the minor differences come from its coarser mesh and the "
              "curve-fitting error (Fig. 29b-d); Fig. 30 shows the maps.",
        ours=f"2D: {el[0]} x {el[1]} Q4 elements (plane strain, rollers), {run['steps']} steps, "
             f"energy balance {run['energy_drift']:.1e}, hourglass / internal "
             f"{run['hourglass_over_internal']:.1e}. Fitted piston: " + diffs(q["paper_piston"])
             + ". Same piston (the 1D plunger history): " + diffs(q["same_piston"]) + ".",
        verdict=_yes(bool(q["passed"])) + ": " + q["verdict"] + ".")


def report_text(numbers: dict, table=None, sensitivity=None, sleeve=None) -> str:
    """The Markdown text of the report (``sensitivity``: a Morris study dict or None;
    ``sleeve``: the table text of ``examples/sleeve_study.py`` or None)."""
    cfg = numbers["config"]
    t = numbers["timings_s"]
    law = numbers["bcc_law"]
    lines = ["# micro-rve: the paper's results reproduced", "",
             f"Mode **{cfg['mode']}**: meshes (projectile, plunger, specimen) = "
             f"{tuple(cfg['elements'])} elements, velocities {cfg['velocities']} m/s, "
             f"sigma_0 variants {[s / 1e6 for s in cfg['sigma0s_Pa']]} MPa, beta_c "
             f"{cfg['betas']}; {cfg['runs']} impact runs ({cfg['runs_cached_at_start']} cached "
             f"at the start), {cfg['workers']} worker(s).", "",
             "Wall time [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in t.items()) + ".", "",
             "Figures are in `figures/`, every number in `numbers.json`, one row per run in "
             "`runs_table.md` / `.csv`. Verdicts are computed from the runs; 'shown' means "
             "the paper makes no checkable claim we can test without its experimental data.",
             "", "## BCC law (Sections 2.3.2, 5.1)", "",
             f"- recipe: BCC lattice, 1 cell, similarity law kappa = 530 MPa, m = 3, our DEM "
             f"(`{Path(law['law_file']).name}`); {law['n_points']} points from alpha0 = "
             f"{law['alpha0_bcc']:.4f} to 1.",
             f"- DEM vs the lattice closed form: max relative difference "
             f"{law['dem_vs_closed_form_max_rel']:.1e} (where p > 1 % of p(1)).",
             f"- Eq. 64 fit (degree 6): max relative residual {_f(law['fit_max_rel_residual'], '.2e')}"
             f", RMS {_f(law['fit_rms_rel_residual'], '.2e')}. The paper's Table 2 is not used "
             "(its printed coefficients are negative over the upper third of the domain; "
             "docs/model/laws.md).",
             f"- mapped onto the specimen (alpha0 = {law['alpha0_specimen']:.4f}) by the affine "
             "map of alpha - 1 (docs/model/law_coupling.md)."]
    if law.get("lammps"):
        lines.append(f"- LAMMPS, same recipe: curve max relative difference "
                     f"{law['lammps']['curve_max_rel_diff']:.1e}.")
    if law.get("impact_dem_vs_lammps"):
        d = law["impact_dem_vs_lammps"]
        lines.append(f"- impact at {d['velocity_m_s']:g} m/s with the DEM and the LAMMPS law: "
                     f"max interface displacement {d['dem_mm']:.4f} vs {d['lammps_mm']:.4f} mm "
                     f"(relative difference {d['rel_diff']:.1e}).")
    lines += ["", "## Figures", "",
              "| Fig. | paper says | we get | reproduced? |", "| --- | --- | --- | --- |"]
    entries = _entries(numbers)
    for e in entries:
        lines.append(f"| {e['id']} | {e['paper']} | {e['ours']} | {e['verdict']} |")
    lines.append("")
    for e in entries:
        lines += [f"### Fig. {e['id']}: {e['title']}", ""]
        lines += [f"![Fig. {e['id']}]({img})" for img in e["images"]]
        lines += ["", f"- **Paper:** {e['paper']}", f"- **Ours:** {e['ours']}",
                  f"- **Reproduced:** {e['verdict']}", ""]
    if sensitivity is not None:
        lines += sensitivity_section(sensitivity)
    if sleeve is not None:
        lines += sleeve_section(sleeve)
    if table is not None:
        lines += ["## All runs", "", table.to_markdown()]
    return "\n".join(lines) + "\n"


def sensitivity_section(study: dict) -> list[str]:
    """Report lines of a Morris study (``coupling.sensitivity.run_study``'s dict)."""
    from coupling.sensitivity import indices_table

    f = ", ".join(f"{x['name']} ({x['low']:g} - {x['high']:g}{', log' if x['log'] else ''})"
                  for x in study["factors"])
    return ["## Weight of the unpublished inputs (Morris, docs/sensitivity.md)", "",
            f"{study['runs']} runs, {study['trajectories']} trajectories, mesh factor "
            f"{study['mesh']:g}; factors {f}. mu* is the change of each output over the "
            "factor's whole range (+- 95 %; sigma in brackets).", "", indices_table(study), ""]


def sleeve_section(table_md: str) -> list[str]:
    """Report lines of the sleeve study (``examples/sleeve_study.py``: its table and
    figure in ``sleeve/`` beside the report)."""
    return ["## Beyond the paper: the specimen in a steel sleeve (docs/model/plane.md)", "",
            "Axisymmetric 2D runs of the whole gas gun with the specimen in a rigid bore or "
            "a yielding 4340 steel sleeve, with and without friction at the wall; the "
            "equivalent beta_c is the 1D model's that gives the same plunger displacement.",
            "", "![sleeve study](sleeve/sleeve_study.png)", "", table_md.strip(), ""]


def write_report(out_dir, numbers: dict, table=None) -> Path:
    """Write ``out_dir/report.md``; returns its path. A Morris study in
    ``out_dir/sensitivity.json`` (``examples/paper/sensitivity.py --out out_dir``) and the
    sleeve study in ``out_dir/sleeve/`` (``examples/sleeve_study.py --out out_dir/sleeve``)
    are included when present (each costs minutes of CPU: not part of the paper run)."""
    import json

    path = Path(out_dir) / "report.md"
    sens = Path(out_dir) / "sensitivity.json"
    study = json.loads(sens.read_text()) if sens.is_file() else None
    sl = Path(out_dir) / "sleeve" / "sleeve_study.md"
    sleeve = sl.read_text() if sl.is_file() else None
    path.write_text(report_text(numbers, table, sensitivity=study, sleeve=sleeve))
    return path
