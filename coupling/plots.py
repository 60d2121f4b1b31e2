"""The paper's impact figures (Section 4: Figs. 18-27, 31; Section 5.2: Figs. 35-40).

One function per figure: ``fig_NN(results..., path)`` writes a PNG (matplotlib, Agg)
and returns the numbers it plotted as a small dict (SI-derived units named in the
keys: ``_mm``, ``_us``, ``_MPa``, ``_K``, ``_km_s``). ``results`` are
``macro.results.Results`` of runs of the paper's scene (projectile -> plunger ->
specimen); several-run figures take a dict {value: Results} (impact velocity [m/s],
sigma_0 [Pa] or beta_c).

Conventions (docs/figures.md):
- time t = 0 is the projectile-plunger impact (bodies start in contact), except for
  Figs. 24 and 25, whose time origin t_c is the start of the plunger-specimen contact:
  the first time the contact force reaches 0.1 % of its peak (the first nonzero force
  of the discrete model comes early, see :func:`contact_onset`), interpolated
  linearly between output frames;
- displacements u = x - X; "interface displacement" is the plunger's last node y_N,
  which the penalty contact keeps within micrometres of the specimen's first node;
- specimen positions are measured from the specimen's initial front (X0 = 0 at the
  plunger face, 20 mm at the anvil);
- bulk porosity = volume-averaged element porosity sum(phi_e l_e) / sum(l_e) with the
  current element lengths l_e (= 1 - V_solid / V in 1D; with beta_c > 0 the lateral
  stretch is left out of the weights);
- <dT> (Eq. 63): the paper averages its N nodes; we average the N element values
  (equal initial lengths, hence equal masses: the mass average).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np

PAPER_STATEMENTS = {
    "wave_speeds_km_s": {"precursor": 3.46, "compaction": 1.06},
    "wave_speeds_measured_km_s": {"precursor": 2.7, "compaction": 0.46},
    "full_compaction_130_us": 90.0,
}
"""Numbers the paper states in the text (Section 4.2) for comparison."""


# ---------------------------------------------------------------------------- helpers
def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path) -> str:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(p, dpi=110)
    _plt().close(fig)
    return str(p)


def body_names(res) -> list[str]:
    """Body names in scene order (the result file's groups are alphabetical)."""
    return [b["name"] for b in tomllib.loads(res.scene)["body"]]


def _roles(res):
    names = body_names(res)
    if len(names) < 3:
        raise ValueError(f"results hold bodies {names}; the paper's figures need "
                         "projectile, plunger and specimen (3 bodies in impact order)")
    spec = names[-1]
    if "porosity" not in res.bodies[spec].fields:
        raise ValueError(f"body '{spec}' has no recorded 'porosity' field")
    return names[0], names[1], spec


def _check(res, need=()):
    if res.time.size < 2:
        raise ValueError(f"results hold {res.time.size} frame(s); allowed >= 2")
    _, _, spec = _roles(res)
    missing = [f for f in need if f not in res.bodies[spec].fields]
    if missing:
        raise ValueError(f"specimen fields {missing} not recorded; recorded "
                         f"{sorted(res.bodies[spec].fields)}")


def _group(results, what):
    if not isinstance(results, dict) or not results:
        raise ValueError(f"{what}: allowed a non-empty dict {{value: Results}}")
    for r in results.values():
        _check(r)
    return dict(sorted(results.items()))


def interface_displacement(res) -> np.ndarray:
    """Plunger-specimen interface displacement y_N - Y_N [m] per frame."""
    _, plunger, _ = _roles(res)
    return res.bodies[plunger].displacement[:, -1]


def contact_onset(res, frac=1e-3) -> float:
    """Start t_c [s] of the plunger-specimen contact: the first time the contact force
    reaches ``frac`` of its maximum over the run, interpolated linearly between output
    frames; NaN if the bodies never touch.

    (The strictly first nonzero force comes microseconds early: the discrete mesh
    carries a dispersive forerunner of micro-newtons ahead of the stress wave; 0.1 % of
    the peak force marks the wave's arrival at the interface.)"""
    _, plunger, spec = _roles(res)
    key = f"{plunger}__{spec}"
    if key not in res.contacts:
        raise ValueError(f"no contact {key!r} in results; contacts are {list(res.contacts)}")
    f = res.contacts[key]
    fmax = float(f.max())
    if not fmax > 0.0:
        return float("nan")
    if not (0.0 <= frac < 1.0):
        raise ValueError(f"frac = {frac} is out of range; allowed 0 <= frac < 1")
    if frac == 0.0:  # the literal "first nonzero force": the first such frame
        return float(res.time[int(np.argmax(f > 0.0))])
    thr = frac * fmax
    k = int(np.argmax(f >= thr))
    if k == 0:
        return float(res.time[0])
    f0, f1 = f[k - 1], f[k]
    return float(res.time[k - 1] + (res.time[k] - res.time[k - 1]) * (thr - f0) / (f1 - f0))


def bulk_porosity(res) -> np.ndarray:
    """Volume-averaged specimen porosity per frame: sum(phi_e l_e) / sum(l_e)."""
    _, _, spec = _roles(res)
    b = res.bodies[spec]
    le = np.diff(b.x, axis=1)
    return np.sum(b.fields["porosity"] * le, axis=1) / np.sum(le, axis=1)


def full_compaction_time(res, tol=1e-3) -> float:
    """First time [s] at which every specimen element has porosity < ``tol``; NaN if
    never within the run."""
    _, _, spec = _roles(res)
    ok = np.all(res.bodies[spec].fields["porosity"] < tol, axis=1)
    k = np.flatnonzero(ok)
    return float(res.time[k[0]]) if k.size else float("nan")


def material_point_positions(res, X0_m) -> np.ndarray:
    """Current positions [m] (frames x points) of specimen material points at initial
    distances ``X0_m`` [m] from the specimen front, relative to that front's initial
    position; linear in X between nodes (the elements' interpolation)."""
    _, _, spec = _roles(res)
    b = res.bodies[spec]
    X = b.X - b.X[0]
    X0 = np.atleast_1d(np.asarray(X0_m, dtype=np.float64))
    if np.any(X0 < 0.0) or np.any(X0 > X[-1] * (1 + 1e-12)):
        raise ValueError(f"X0 = {X0.tolist()} m is out of range; allowed 0 <= X0 <= "
                         f"{X[-1]:.6g} m (the specimen)")
    e = np.clip(np.searchsorted(X, X0, side="right") - 1, 0, X.size - 2)
    w = (X0 - X[e]) / (X[e + 1] - X[e])
    u = b.x - b.X[None, :]
    return X0[None, :] + (1.0 - w)[None, :] * u[:, e] + w[None, :] * u[:, e + 1]


def element_at(res, X0_m) -> int:
    """Index of the specimen element holding material point X0 [m] (from its front)."""
    _, _, spec = _roles(res)
    X = res.bodies[spec].X - res.bodies[spec].X[0]
    return int(np.clip(np.searchsorted(X, X0_m, side="right") - 1, 0, X.size - 2))


def _label_v(v):
    return f"{v:g} m/s"


# ---------------------------------------------------------------------------- figures
def fig_18(res, path) -> dict:
    """Fig. 18: contact-pair displacements x_p, y_1 (projectile-plunger) and y_N, z_1
    (plunger-specimen) vs time (paper: 52 m/s)."""
    _check(res)
    proj, plunger, spec = _roles(res)
    t = res.time * 1e6
    u = {"x_p": res.bodies[proj].displacement[:, -1], "y_1": res.bodies[plunger].displacement[:, 0],
         "y_N": res.bodies[plunger].displacement[:, -1], "z_1": res.bodies[spec].displacement[:, 0]}
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for (k, val), st in zip(u.items(), ("-", "--", "-", "--"), strict=True):
        ax.plot(t, val * 1e3, st, label=k)
    ax.set_xlabel("time t [us]")
    ax.set_ylabel("displacement [mm]")
    ax.set_title(f"paper Fig. 18: contact-pair displacements, v_p = {_v0(res):g} m/s")
    ax.legend()
    _save(fig, path)
    return {"velocity_m_s": _v0(res),
            "max_x_p_mm": float(u["x_p"].max() * 1e3), "max_y_N_mm": float(u["y_N"].max() * 1e3),
            "max_mismatch_pp_um": float(np.abs(u["x_p"] - u["y_1"]).max() * 1e6),
            "max_mismatch_ps_um": float(np.abs(u["y_N"] - u["z_1"]).max() * 1e6)}


def _v0(res) -> float:
    return float(tomllib.loads(res.scene)["body"][0].get("velocity", 0.0))


def fig_19(res, path) -> dict:
    """Fig. 19: energies (total, kinetic, potential = internal + contact) / E0 and
    momentum / P0 vs time; E0 = m_p v_p^2 / 2 and P0 = m_p v_p are the initial kinetic
    energy and momentum (only the projectile moves at t = 0), per unit area."""
    _check(res)
    e0, p0 = float(res.energy["kinetic"][0]), float(res.momentum[0])
    if not (e0 > 0.0 and p0 != 0.0):
        raise ValueError(f"initial kinetic energy {e0} J/m2 and momentum {p0}: allowed > 0")
    t = res.time * 1e6
    tot = res.energy["total"] / e0
    kin = res.energy["kinetic"] / e0
    pot = (res.energy["internal"] + res.energy["contact"]) / e0
    mom = res.momentum / p0
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, tot, label="T.E.")
    ax.plot(t, kin, label="K.E.")
    ax.plot(t, pot, label="P.E. (internal + contact)")
    ax.plot(t, mom, "--", label="L.M.")
    ax.set_xlabel("time t [us]")
    ax.set_ylabel("E / E0, P / P0 [-]")
    ax.set_title(f"paper Fig. 19: energies and momentum, v_p = {_v0(res):g} m/s")
    ax.legend()
    _save(fig, path)
    return {"E0_J_m2": e0, "P0_kg_m_s": p0, "total_start": float(tot[0]),
            "total_end": float(tot[-1]), "total_max_dev": float(np.abs(tot - tot[0]).max()),
            "kinetic_end": float(kin[-1]), "potential_end": float(pot[-1]),
            "momentum_end": float(mom[-1])}


def _interface_plot(results, path, title, label):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    out = {}
    for key, r in results.items():
        u = interface_displacement(r) * 1e3
        ax.plot(r.time * 1e6, u, label=label(key))
        out[key] = float(u.max())
    ax.set_xlabel("time t [us]")
    ax.set_ylabel("plunger-specimen interface displacement y_N [mm]")
    ax.set_title(title, fontsize=10)
    ax.legend()
    _save(fig, path)
    return out


def fig_20(results_by_sigma0, path) -> dict:
    """Fig. 20: interface displacement vs time for several sigma_0 [Pa] at one impact
    velocity (the paper's text: 52 m/s, where sigma_0 = 90 MPa was calibrated; its
    caption: 130 m/s)."""
    res = _group(results_by_sigma0, "fig_20")
    vs = {_v0(r) for r in res.values()}
    if len(vs) != 1:
        raise ValueError(f"fig_20: the runs have impact velocities {sorted(vs)}; one expected")
    v = vs.pop()
    m = _interface_plot(res, path, "paper Fig. 20: effect of sigma_0 on the plunger "
                        f"displacement, v_p = {v:g} m/s",
                        lambda s: f"sigma_0 = {s / 1e6:g} MPa")
    return {"max_interface_mm": m, "velocity_m_s": v}


def fig_21(results_by_velocity, path, figure="21", beta_c=None) -> dict:
    """Fig. 21 (Fig. 37 with beta_c = 0.375): interface displacement vs time per impact
    velocity [m/s]."""
    res = _group(results_by_velocity, f"fig_{figure}")
    extra = "" if beta_c is None else f", beta_c = {beta_c:g}"
    m = _interface_plot(res, path, f"paper Fig. {figure}: plunger-specimen interface "
                        f"displacement{extra}", _label_v)
    return {"max_interface_mm": m}


def fig_22(results_by_velocity, path, X0_mm=(0, 2, 4, 7, 8.8, 10, 12.4, 14, 16, 18),
           figure="22", beta_c=None) -> dict:
    """Fig. 22 (Fig. 38): material-point positions (current, from the specimen's initial
    front) vs time at the initial positions ``X0_mm`` [mm], one panel per velocity."""
    res = _group(results_by_velocity, f"fig_{figure}")
    plt = _plt()
    fig, axes = plt.subplots(1, len(res), figsize=(5 * len(res), 4), squeeze=False)
    out = {}
    X0 = np.asarray(X0_mm, dtype=np.float64)
    for ax, (v, r) in zip(axes[0], res.items(), strict=True):
        pos = material_point_positions(r, X0 * 1e-3) * 1e3
        for j in range(X0.size):
            ax.plot(r.time * 1e6, pos[:, j], label=f"X0 = {X0[j]:g} mm")
        ax.set_xlabel("time t [us]")
        ax.set_ylabel("material point position x [mm]")
        ax.set_title(f"v_p = {_label_v(v)}")
        out[v] = [float(p) for p in pos[-1]]
    axes[0][-1].legend(fontsize=7)
    extra = "" if beta_c is None else f", beta_c = {beta_c:g}"
    fig.suptitle(f"paper Fig. {figure}: material point positions in the specimen{extra}")
    _save(fig, path)
    return {"X0_mm": [float(x) for x in X0], "final_position_mm": out}


def fig_24(res, path, p_threshold=1e6, eps_threshold=1e-2) -> dict:
    """Fig. 24: wave positions vs time after the plunger-specimen contact begins, and
    the lab-frame speeds of the elastic precursor (first pressure >= p_threshold [Pa])
    and of the plastic compaction wave (first plastic strain >= eps_threshold), from
    coupling.waves.specimen_fronts; also where and when pores first collapse (alpha
    below alpha0 - 1e-3). Paper: 139 m/s."""
    from coupling.waves import pore_collapse_onset, specimen_fronts

    _check(res, ("pressure", "plastic_strain", "alpha"))
    _, _, spec = _roles(res)
    b = res.bodies[spec]
    fronts = specimen_fronts(res.time, b.X, b.x, b.fields["pressure"],
                             b.fields["plastic_strain"], p_threshold=p_threshold,
                             eps_threshold=eps_threshold)
    tc = contact_onset(res)
    t_pc, X_pc = pore_collapse_onset(res.time, b.X, b.fields["alpha"],
                                     float(b.fields["alpha"][0].max()))
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    out = {"t_contact_us": tc * 1e6, "pore_collapse_onset_us": (t_pc - tc) * 1e6,
           "pore_collapse_onset_X0_mm": X_pc * 1e3}
    for key, mark, name in (("precursor", "o", "elastic precursor"),
                            ("compaction", "s", "plastic compaction wave")):
        f = fronts[key]
        tt = (f.t - tc) * 1e6
        ax.plot(tt, f.position * 1e3, mark, ms=3, label=f"{name}: {f.speed / 1e3:.2f} km/s")
        ax.plot(tt, (f.speed * f.t + f.intercept) * 1e3, "k-", lw=0.8)
        out[f"{key}_speed_km_s"] = f.speed / 1e3
        out[f"{key}_material_speed_km_s"] = fronts[key + "_material"].speed / 1e3
        out[f"{key}_points"] = int(f.t.size)
        out[f"{key}_rvalue"] = f.rvalue
    ax.set_xlabel("time after plunger-specimen contact t - t_c [us]")
    ax.set_ylabel("wave position in specimen x [mm]")
    ax.set_title(f"paper Fig. 24: wave positions, v_p = {_v0(res):g} m/s (paper: 3.46, "
                 "1.06 km/s)", fontsize=9)
    ax.legend(fontsize=8)
    _save(fig, path)
    return out


def fig_25(res, path, times_us=(24.0, 72.0, 96.0)) -> dict:
    """Fig. 25: porosity (solid) and pressure (dashed) profiles along the specimen
    (initial position X0) at times ``times_us`` after the plunger-specimen contact
    begins (:func:`contact_onset`); the nearest output frame is used."""
    _check(res, ("pressure",))
    _, _, spec = _roles(res)
    b = res.bodies[spec]
    tc = contact_onset(res)
    Xc = (0.5 * (b.X[1:] + b.X[:-1]) - b.X[0]) * 1e3
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax2 = ax.twinx()
    used, mean_phi, max_p = [], [], []
    for ts in times_us:
        k = int(np.argmin(np.abs(res.time - (tc + ts * 1e-6))))
        line = ax.plot(Xc, b.fields["porosity"][k], label=f"t - t_c = {ts:g} us")
        ax2.plot(Xc, b.fields["pressure"][k] / 1e6, "--", color=line[0].get_color())
        used.append(float((res.time[k] - tc) * 1e6))
        mean_phi.append(float(b.fields["porosity"][k].mean()))
        max_p.append(float(b.fields["pressure"][k].max() / 1e6))
    ax.set_xlabel("initial position in specimen X0 [mm]")
    ax.set_ylabel("porosity [-] (solid)")
    ax2.set_ylabel("pressure [MPa] (dashed)")
    ax.set_title(f"paper Fig. 25: porosity and pressure, v_p = {_v0(res):g} m/s", fontsize=10)
    ax.legend(fontsize=8)
    _save(fig, path)
    return {"t_contact_us": tc * 1e6, "times_us": used, "mean_porosity": mean_phi,
            "max_pressure_MPa": max_p}


def fig_26(results_by_velocity, path, figure="26", beta_c=None) -> dict:
    """Fig. 26 (Fig. 39): bulk porosity (dashed) and bulk compression (plunger position
    y_N, solid) vs time per impact velocity."""
    res = _group(results_by_velocity, f"fig_{figure}")
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax2 = ax.twinx()
    out = {"initial_bulk_porosity": {}, "final_bulk_porosity": {}, "max_y_N_mm": {},
           "full_compaction_us": {}}
    for v, r in res.items():
        phi = bulk_porosity(r)
        yN = interface_displacement(r) * 1e3
        line = ax.plot(r.time * 1e6, yN, label=_label_v(v))
        ax2.plot(r.time * 1e6, phi, "--", color=line[0].get_color())
        out["initial_bulk_porosity"][v] = float(phi[0])
        out["final_bulk_porosity"][v] = float(phi[-1])
        out["max_y_N_mm"][v] = float(yN.max())
        out["full_compaction_us"][v] = full_compaction_time(r) * 1e6
    ax.set_xlabel("time t [us]")
    ax.set_ylabel("bulk compression y_N [mm] (solid)")
    ax2.set_ylabel("bulk porosity [-] (dashed)")
    extra = "" if beta_c is None else f", beta_c = {beta_c:g}"
    ax.set_title(f"paper Fig. {figure}: bulk porosity and compression{extra}", fontsize=10)
    ax.legend(fontsize=8)
    _save(fig, path)
    return out


def fig_27(res, path, X0_mm=(0.0, 7.0, 8.8, 12.4)) -> dict:
    """Fig. 27: local porosity (dashed) and pressure (solid) of the elements holding the
    material points X0_mm vs their current coordinate (element centre, from the
    specimen's initial front); paper: 112 m/s."""
    _check(res, ("pressure",))
    _, _, spec = _roles(res)
    b = res.bodies[spec]
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax2 = ax.twinx()
    out = {"X0_mm": [float(x) for x in X0_mm], "max_pressure_MPa": [], "final_porosity": [],
           "final_position_mm": []}
    for x0 in X0_mm:
        e = element_at(res, x0 * 1e-3)
        xc = (0.5 * (b.x[:, e] + b.x[:, e + 1]) - b.X[0]) * 1e3
        line = ax2.plot(xc, b.fields["pressure"][:, e] / 1e6, label=f"X0 = {x0:g} mm")
        ax.plot(xc, b.fields["porosity"][:, e], "--", color=line[0].get_color())
        out["max_pressure_MPa"].append(float(b.fields["pressure"][:, e].max() / 1e6))
        out["final_porosity"].append(float(b.fields["porosity"][-1, e]))
        out["final_position_mm"].append(float(xc[-1]))
    ax.set_xlabel("current coordinate x [mm]")
    ax.set_ylabel("porosity [-] (dashed)")
    ax2.set_ylabel("pressure [MPa] (solid)")
    ax.set_title(f"paper Fig. 27: local porosity and pressure, v_p = {_v0(res):g} m/s",
                 fontsize=10)
    ax2.legend(fontsize=8)
    _save(fig, path)
    return out


def fig_31(results_by_velocity, path) -> dict:
    """Fig. 31: average temperature rise <dT> (Eq. 63, mean of the element values) and
    its plastic part <dT^p> at the end of each run vs impact velocity."""
    res = _group(results_by_velocity, "fig_31")
    for r in res.values():
        _check(r, ("temperature_rise", "plastic_temperature_rise"))
    v = np.array(list(res))
    dT = np.array([_spec(r).fields["temperature_rise"][-1].mean() for r in res.values()])
    dTp = np.array([_spec(r).fields["plastic_temperature_rise"][-1].mean()
                    for r in res.values()])
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(v, dT, "o-", label="<dT> (total)")
    ax.plot(v, dTp, "s--", label="<dT^p> (plastic)")
    ax.set_xlabel("impact velocity v_p [m/s]")
    ax.set_ylabel("average temperature rise [K]")
    ax.set_title("paper Fig. 31: average temperature rise (Eq. 63), 70 % TMD", fontsize=10)
    ax.legend()
    _save(fig, path)
    return {"velocity_m_s": v.tolist(), "dT_K": dT.tolist(), "dT_plastic_K": dTp.tolist()}


def _spec(res):
    return res.bodies[_roles(res)[2]]


def fig_35(results_by_beta, path) -> dict:
    """Fig. 35: interface displacement at 130 m/s for several beta_c."""
    res = _group(results_by_beta, "fig_35")
    m = _interface_plot(res, path, "paper Fig. 35: effect of beta_c on the plunger "
                        "displacement, v_p = 130 m/s", lambda b: f"beta_c = {b:g}")
    return {"max_interface_mm": m}


def fig_36(results_by_beta, path) -> dict:
    """Fig. 36: average lateral stress sigma_22 over the specimen (mean of the element
    values) vs time at 130 m/s for several beta_c; compression negative."""
    res = _group(results_by_beta, "fig_36")
    for r in res.values():
        _check(r, ("stress_yy",))
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    out = {}
    for b, r in res.items():
        s22 = _spec(r).fields["stress_yy"].mean(axis=1) / 1e6
        ax.plot(r.time * 1e6, s22, label=f"beta_c = {b:g}")
        out[b] = float(s22.min())
    ax.set_xlabel("time t [us]")
    ax.set_ylabel("average sigma_22 in specimen [MPa]")
    ax.set_title("paper Fig. 36: average lateral stress sigma_22, v_p = 130 m/s", fontsize=10)
    ax.legend()
    _save(fig, path)
    return {"min_mean_sigma22_MPa": out}


def fig_37(results_by_velocity, path, beta_c=0.375) -> dict:
    """Fig. 37: Fig. 21 with relaxed lateral constraint (beta_c = 0.375)."""
    return fig_21(results_by_velocity, path, figure="37", beta_c=beta_c)


def fig_38(results_by_velocity, path, beta_c=0.375, **kw) -> dict:
    """Fig. 38: Fig. 22 with beta_c = 0.375."""
    return fig_22(results_by_velocity, path, figure="38", beta_c=beta_c, **kw)


def fig_39(results_by_velocity, path, beta_c=0.375) -> dict:
    """Fig. 39: Fig. 26 with beta_c = 0.375."""
    return fig_26(results_by_velocity, path, figure="39", beta_c=beta_c)


def fig_40(results_by_beta_velocity, path) -> dict:
    """Fig. 40: maximum plunger displacement (max over time of y_N) vs impact velocity,
    one line per beta_c; input {beta_c: {velocity: Results}}."""
    if not isinstance(results_by_beta_velocity, dict) or not results_by_beta_velocity:
        raise ValueError("fig_40: allowed a non-empty dict {beta_c: {velocity: Results}}")
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    out = {}
    for b, runs in sorted(results_by_beta_velocity.items()):
        runs = _group(runs, f"fig_40 beta_c = {b}")
        v = list(runs)
        m = [float(interface_displacement(r).max() * 1e3) for r in runs.values()]
        ax.plot(v, m, "o-", label=f"beta_c = {b:g}")
        out[b] = dict(zip(v, m, strict=True))
    ax.set_xlabel("impact velocity v_p [m/s]")
    ax.set_ylabel("maximum plunger displacement [mm]")
    ax.set_title("paper Fig. 40: maximum compression of the specimen", fontsize=10)
    ax.legend()
    _save(fig, path)
    return {"max_interface_mm": out}
