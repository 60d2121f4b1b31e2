"""Beyond the paper: the specimen inside a steel sleeve (axisymmetric 2D), the plunger a
deformable body sliding in the bore, Coulomb friction at the sleeve wall.

The whole gas gun in one axisymmetric scene (``sleeve_scene_text``): the projectile
(Delrin/steel, in the barrel: rollers on its lateral face, uniaxial strain as in the 1D
model) hits the plunger (304 steel), which drives the specimen (Ni/Al, Carroll-Holt, 70 %
TMD) sitting on a rigid anvil inside a sleeve of 4340 steel (J2, Johnson-Cook hardening)
of wall thickness ``wall`` (None: a rigid bore, a rigid wall at r = R). Coulomb friction
``friction`` acts between the specimen and the bore; the plunger slides in the bore
without friction (a plunger that fills the bore and rubs on it is jammed by its own
Poisson expansion: with mu = 0.3 the friction on its 31.5 mm length exceeds the axial
force it carries, and a real plunger has a clearance). The cases show how the sleeve's
compliance and the friction change the plunger displacement, the porosity and the
lateral stress at the specimen's wall, and which beta_c of the 1D model (Eq. 65) gives
the same plunger displacement (``equivalent_beta_c``, from a scan of the 1D paper scene
over beta_c).

``main(quick=True)`` runs the rigid frictionless bore on coarse meshes and returns the
ratio of its largest plunger displacement to the 1D model's at beta_c = 0 (the 1D
uniaxial-strain specimen): 1 within the mesh error, the physical number the test checks.
``main(quick=False)`` runs the study and writes ``sleeve_study.png`` and a table.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

R_SPECIMEN = math.sqrt(4e-5 / math.pi)
"""Specimen (and bore, plunger, projectile) radius [m]: the 1D cross-section A0 = 4e-5 m2."""
L_SPECIMEN, L_PLUNGER, L_PROJECTILE = 0.02, 0.0315, 0.32
PENALTY = 1e15
"""Contact and anvil penalty [N/m3]: 0.5 um of overlap at 500 MPa (the automatic
one-layer penalty of the porous specimen at rest would let it sink ~25 um into the bore)."""

QUICK = {"radial": 2, "specimen": 20, "plunger": 16, "projectile": 40, "sleeve_radial": 2}
FULL = {"radial": 6, "specimen": 60, "plunger": 32, "projectile": 80, "sleeve_radial": 3}


def sleeve_scene_text(wall=None, friction=0.0, mesh=QUICK, t_end=150e-6, velocity=130.0):
    """TOML of the sleeve scene: ``wall`` the sleeve's wall thickness [m] (None: a rigid
    bore), ``friction`` mu between the specimen and the bore (the plunger slides without
    friction), ``mesh`` element counts. With a sleeve the plunger-specimen contact is
    two-pass (each face is slave once): the yielding sleeve opens a gap beside the plunger
    into which the specimen's outer corner rises, its nodes leave the plunger's bottom
    face, and with one pass the plunger's corner then sank unchecked into the specimen
    and the run gained 36 % energy between 80 and 100 us (4 mm sleeve, full meshes)."""
    R, nr = R_SPECIMEN, mesh["radial"]
    z_pl, z_pr = L_SPECIMEN, L_SPECIMEN + L_PLUNGER
    lines = [f'[run]\ngeometry = "axisymmetric"\nt_end = {t_end!r}\noutput_interval = 1e-6\n',
             f'[[body]]\nname = "projectile"\nmaterial = "delrin_steel"\norigin = [0.0, {z_pr!r}]'
             f'\nsize = [{R!r}, {L_PROJECTILE!r}]\nelements = [{max(nr // 2, 1)}, '
             f'{mesh["projectile"]}]\nvelocity = [0.0, {-velocity!r}]\n',
             f'[[body]]\nname = "plunger"\nmaterial = "steel_304"\norigin = [0.0, {z_pl!r}]\n'
             f'size = [{R!r}, {L_PLUNGER!r}]\nelements = [{nr}, {mesh["plunger"]}]\n',
             f'[[body]]\nname = "specimen"\nmaterial = "nial_30_70"\nrve = "ch"\nheating = "all"'
             f'\nsigma_0 = 90e6\norigin = [0.0, 0.0]\nsize = [{R!r}, {L_SPECIMEN!r}]\n'
             f'elements = [{nr}, {mesh["specimen"]}]\n'
             'record = ["pressure", "porosity", "stress_xx", "stress_yy", "temperature_rise"]\n']
    if wall is not None:
        ns = int(round(z_pr / (L_SPECIMEN / mesh["specimen"]) / 2))
        lines.append(f'[[body]]\nname = "sleeve"\nmaterial = "steel_4340"\norigin = [{R!r}, 0.0]'
                     f'\nsize = [{wall!r}, {z_pr!r}]\nelements = [{mesh["sleeve_radial"]}, {ns}]'
                     '\nrecord = ["stress_zz", "plastic_strain"]\n')
    lines.append('[[boundary]]\nnodes = "projectile.right"\nfix = "x"\n')
    anvil = '["specimen.bottom", "sleeve.bottom"]' if wall is not None else '["specimen.bottom"]'
    lines.append(f'[[wall]]\nname = "anvil"\nnodes = {anvil}\npoint = [0.0, 0.0]\n'
                 f'normal = [0.0, 1.0]\nstiffness = {PENALTY!r}\n')
    lines.append(f'[[contact]]\nslave = "plunger.top"\nmaster = "projectile.bottom"\n'
                 f'stiffness = {PENALTY!r}\n')
    lines.append(f'[[contact]]\nslave = "specimen.top"\nmaster = "plunger.bottom"\n'
                 f'stiffness = {PENALTY!r}\n')
    if wall is not None:  # second pass: the plunger's corner on the specimen's face
        lines.append(f'[[contact]]\nslave = "plunger.bottom"\nmaster = "specimen.top"\n'
                     f'stiffness = {PENALTY!r}\n')
    for part, mu in (("specimen", friction), ("plunger", 0.0)):
        if wall is None:
            lines.append(f'[[wall]]\nname = "bore_{part}"\nnodes = ["{part}.right"]\n'
                         f'point = [{R!r}, 0.0]\nnormal = [-1.0, 0.0]\nfriction = {mu!r}\n'
                         f'stiffness = {PENALTY!r}\n')
        else:
            lines.append(f'[[contact]]\nslave = "{part}.right"\nmaster = "sleeve.left"\n'
                         f'friction = {mu!r}\nstiffness = {PENALTY!r}\n')
    return "\n".join(lines)


def run_case(text):
    """Run one sleeve scene; returns its histories: time [s], plunger displacement (the
    specimen's impacted face, mean) [m], mean porosity, the lateral stress at the
    specimen's wall (outer column of elements, mean) [Pa], and the sleeve's largest
    plastic strain, the energy balance (total / initial - 1)."""
    from macro.plane.build import build_plane_simulation
    from macro.scene import parse_scene

    sim, _ = build_plane_simulation(parse_scene(text))
    names = [b.name for b in sim.bodies]
    k = names.index("specimen")
    top = sim.nodes_of("specimen.top")
    mesh = sim.bodies[k].mesh
    outer = np.flatnonzero(np.isclose(mesh.X[mesh.conn].mean(axis=1)[:, 0],
                                      mesh.X[mesh.conn].mean(axis=1)[:, 0].max()))
    out = {"t": [], "u": [], "porosity": [], "lateral": [], "sleeve_ep": [], "energy": []}
    e0 = sim.energies()["total"]  # the projectile's kinetic energy (no boundary work)
    t_end = parse_scene(text).run["t_end"]
    failure = ""
    for t in np.arange(1e-6, t_end + 1e-12, 1e-6):
        try:
            sim.advance_to(t)
        except FloatingPointError as exc:  # keep the history so far, say where it stopped
            failure = str(exc)
            break
        out["t"].append(sim.t)
        out["u"].append(-float(np.mean(sim.nodes.x[top, 1] - sim.X[top, 1])))
        out["porosity"].append(float(np.mean(sim.field(k, "porosity"))))
        out["lateral"].append(float(np.mean(sim.field(k, "stress_xx")[outer])))
        out["energy"].append(sim.energies()["total"] / e0 - 1.0)
        out["sleeve_ep"].append(float(sim.field(names.index("sleeve"), "plastic_strain").max())
                                if "sleeve" in names else 0.0)
    hist = {key: np.array(v) for key, v in out.items()}
    hist["failure"] = failure
    return hist


def one_d_plunger(beta_c=0.0, mesh=QUICK, t_end=150e-6, velocity=130.0):
    """Largest plunger displacement [m] of the 1D paper scene (same axial meshes) at
    lateral relaxation beta_c, and its history (t [s], u [m])."""
    from macro.scene import build_simulation, paper_scene

    scene = paper_scene({f"body.{n}.elements": mesh[n]
                         for n in ("projectile", "plunger", "specimen")},
                        velocity=velocity, t_end=t_end, output_interval=1e-6,
                        beta_c=float(beta_c))
    sim, _ = build_simulation(scene)
    k = [b.name for b in sim.bodies].index("plunger")
    i = sim.node_offset[k + 1] - 1
    t, u = [], []
    for tt in np.arange(1e-6, t_end + 1e-12, 1e-6):
        sim.advance_to(tt)
        t.append(sim.t)
        u.append(sim.x[i] - sim.X[i])
    return float(np.max(u)), (np.array(t), np.array(u))


def equivalent_beta_c(u_max, betas, u_of_beta, tol=0.01):
    """The beta_c whose 1D largest plunger displacement equals u_max (linear
    interpolation of the scan); within ``tol`` (relative) below the beta_c = 0 value: 0
    (the uniaxial 1D model, to the mesh error); NaN outside the scan."""
    order = np.argsort(u_of_beta)
    u, b = np.asarray(u_of_beta)[order], np.asarray(betas)[order]
    if u[0] * (1.0 - tol) <= u_max < u[0]:
        return float(b[0])
    if not (u[0] <= u_max <= u[-1]):
        return math.nan
    return float(np.interp(u_max, u, b))


def main(quick=True, out=None):
    """quick: the rigid frictionless bore against the 1D model at beta_c = 0 on coarse
    meshes; returns u_max(2D) / u_max(1D). Otherwise the study (figure + table)."""
    if quick:
        u2d = run_case(sleeve_scene_text(None, 0.0, QUICK, t_end=100e-6))["u"].max()
        u1d, _ = one_d_plunger(0.0, QUICK, t_end=100e-6)
        print(f"rigid frictionless bore: plunger {u2d * 1e3:.3f} mm, 1D beta_c = 0: "
              f"{u1d * 1e3:.3f} mm")
        return u2d / u1d
    return study(out or Path("."))


def study(folder, mesh=FULL):
    """Run the cases, the 1D beta_c scan, write ``sleeve_study.png`` and return the table."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    cases = [("rigid bore, mu = 0", None, 0.0), ("rigid bore, mu = 0.1", None, 0.1),
             ("rigid bore, mu = 0.3", None, 0.3), ("steel 8 mm, mu = 0", 8e-3, 0.0),
             ("steel 4 mm, mu = 0", 4e-3, 0.0), ("steel 2 mm, mu = 0", 2e-3, 0.0),
             ("steel 4 mm, mu = 0.1", 4e-3, 0.1), ("steel 4 mm, mu = 0.3", 4e-3, 0.3)]
    betas = np.round(np.arange(0.0, 0.85, 0.1), 2)
    scan = [one_d_plunger(b, mesh) for b in betas]
    u_beta = np.array([s[0] for s in scan])
    rows, runs = [], {}
    for label, wall, mu in cases:
        r = run_case(sleeve_scene_text(wall, mu, mesh))
        print(f"{label}: u_max {1e3 * r['u'].max():.3f} mm {r['failure']}", flush=True)
        runs[label] = r
        kmax = int(np.argmax(r["u"]))
        rows.append({"case": label + (f" (stopped at {r['t'][-1] * 1e6:.0f} us: "
                                      "element folded)" if r["failure"] else ""),
                     "u_max_mm": 1e3 * r["u"].max(),
                     "porosity_end": r["porosity"][-1],
                     "lateral_MPa": -1e-6 * r["lateral"][kmax],
                     "sleeve_ep": r["sleeve_ep"].max(),
                     "beta_c": equivalent_beta_c(r["u"].max(), betas, u_beta),
                     "energy": float(np.max(np.abs(r["energy"])))})
    _figure(folder / "sleeve_study.png", runs, betas, scan)
    lines = ["| case | plunger max [mm] | porosity at 150 us | lateral stress at max [MPa] | "
             "sleeve plastic strain | equivalent 1D beta_c | energy balance |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    def beta_text(r):
        if not math.isnan(r["beta_c"]):
            return f"{r['beta_c']:.3f}"
        return ("stiffer than beta_c = 0" if r["u_max_mm"] < 1e3 * u_beta[0]
                else f"> {betas[-1]:.1f}")

    lines += [f"| {r['case']} | {r['u_max_mm']:.3f} | {r['porosity_end']:.4f} | "
              f"{r['lateral_MPa']:.0f} | {r['sleeve_ep']:.3f} | {beta_text(r)} | "
              f"{r['energy']:.1e} |"
              for r in rows]
    lines.append("")
    lines.append("1D scan: " + ", ".join(f"beta_c {b:.1f}: {u * 1e3:.3f} mm"
                                         for b, u in zip(betas, u_beta, strict=True)))
    (folder / "sleeve_study.md").write_text("\n".join(lines) + "\n")
    return rows


def _figure(path, runs, betas, scan):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    for label, r in runs.items():
        t = r["t"] * 1e6
        ax[0].plot(t, r["u"] * 1e3, label=label)
        ax[1].plot(t, r["porosity"], label=label)
        ax[2].plot(t, -r["lateral"] / 1e6, label=label)
        if r["failure"]:
            ax[0].plot(t[-1], r["u"][-1] * 1e3, "kx")
    for b, (_, (t, u)) in zip(betas, scan, strict=True):
        if b in (0.0, 0.3, 0.5):
            ax[0].plot(t * 1e6, u * 1e3, "k:", lw=0.8)
            ax[0].text(t[-1] * 1e6, u[-1] * 1e3, f" 1D {b:.1f}", fontsize=6)
    ax[0].set_ylabel("plunger displacement [mm] (dotted: 1D, beta_c)")
    ax[1].set_ylabel("mean porosity")
    ax[2].set_ylabel("lateral stress at the wall [MPa]")
    for a in ax:
        a.set_xlabel("time [us]")
    ax[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--full":
        for row in main(quick=False, out=Path(sys.argv[2] if len(sys.argv) > 2 else ".")):
            print(row)
    else:
        print(f"u_max(2D rigid bore) / u_max(1D beta_c = 0) = {main():.4f}")
