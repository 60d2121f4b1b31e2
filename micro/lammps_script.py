"""LAMMPS input-script generation for the compression protocols (pure text).

One generator serves both launch routes of :func:`micro.lammps.compress_lammps`: the
in-process library (1 rank) and ``mpiexec -n N lmp -in script`` (N ranks) run the *same*
script, which writes its results to files (``print ... append``, ``write_dump``), so
the two routes can only differ by floating-point summation order across ranks.

Script outline (``units si``, ``atom_style sphere``, ``boundary p p p``)::

    read_data packing.data            # per-atom diameter, type = material + 1
    pair_style lepton/sphere <2 R_max>  # or table linear N, or granular hertz/material
    pair_coeff * * "<E(r, radi, radj)>"  # table: pair_coeff I J contact.table PAIR_I_J cut
    neighbor <skin> bin
    # for each compression step k:
    change_box all x final 0 Lx y final 0 Ly z final 0 Lz remap units box
    minimize 0 <ftol N> ...            # retried until fmax < ftol (label/jump loop)
    print "k pe p pxx pyy pzz pxy pxz pyz fmax fnorm" append results.txt
    write_dump all custom step_k.dump id x y z     # for the contact count

The pressure is from the virial only: ``compute p all pressure NULL virial`` (positive in
compression). ``thermo_modify norm no`` makes ``pe`` the total energy [J].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: column names of the per-step results file, in order
RESULT_COLUMNS = ("step", "pe", "p", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz",
                  "contacts_per_particle", "fmax", "fmean", "iterations")


def write_data_file(path, positions, radii, cell, material, n_types, density=1000.0) -> None:
    """LAMMPS data file, ``atom_style sphere`` (``id type diameter density x y z``), SI.

    Full ``repr`` precision so that the atoms are exactly the packing's. ``density``
    [kg/m^3] only sets the masses, i.e. the pseudo-time of the relaxation.
    """
    positions = np.asarray(positions, dtype=np.float64)
    radii = np.asarray(radii, dtype=np.float64)
    cell = np.asarray(cell, dtype=np.float64)
    lines = ["micro-rve packing (atom_style sphere, units si)", "",
             f"{len(radii)} atoms", f"{int(n_types)} atom types", ""]
    for k, ax in enumerate("xyz"):
        lines.append(f"0.0 {float(cell[k])!r} {ax}lo {ax}hi")
    lines += ["", "Atoms # sphere", ""]
    for i in range(len(radii)):
        x, y, z = (float(v) for v in positions[i])
        lines.append(f"{i + 1} {int(material[i]) + 1} {float(2.0 * radii[i])!r} "
                     f"{float(density)!r} {x!r} {y!r} {z!r}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def table_file_text(tables, header: str = "") -> str:
    """A ``pair_style table`` potential file: one section per type pair (SI units).

    tables : objects with ``keyword``, ``r_lo``, ``r_hi`` [m], ``energy`` (N,) [J],
             ``force`` (N,) [N] (F = -dE/dr, positive repulsive) and ``fprime_lo``,
             ``fprime_hi`` [N/m] (dF/dr at the two ends), sampled on LAMMPS' ``RSQ`` grid
             r_k^2 = r_lo^2 + (r_hi^2 - r_lo^2) k / (N - 1).
    Section layout (LAMMPS ``pair_style table`` docs)::

        KEYWORD
        N <N> RSQ <r_lo> <r_hi> FPRIME <dF/dr(r_lo)> <dF/dr(r_hi)>
        (blank)
        1 r_1 E_1 F_1
        ...

    With ``RSQ`` LAMMPS recomputes r from the grid formula (the r column is only checked),
    and a ``linear`` table of the same N with cutoff = r_hi uses the file values as its
    nodes directly (no re-splining). All numbers in full ``repr`` precision.
    """
    out = [f"# {line}" for line in header.splitlines()] if header else []
    for t in tables:
        e = np.asarray(t.energy, dtype=np.float64)
        f = np.asarray(t.force, dtype=np.float64)
        n = len(e)
        k = np.arange(n, dtype=np.float64)
        r = np.sqrt(t.r_lo * t.r_lo + (t.r_hi * t.r_hi - t.r_lo * t.r_lo) * k / (n - 1))
        out += ["", t.keyword,
                f"N {n} RSQ {float(t.r_lo)!r} {float(t.r_hi)!r} "
                f"FPRIME {float(t.fprime_lo)!r} {float(t.fprime_hi)!r}", ""]
        out += [f"{i + 1} {float(r[i])!r} {float(e[i])!r} {float(f[i])!r}" for i in range(n)]
    return "\n".join(out) + "\n"


def table_pair_commands(style: str, n_points: int, table_path: str, tables) -> list[str]:
    """``pair_style table <style> N`` and one ``pair_coeff I J file KEYWORD cutoff`` per
    type pair (``type_i <= type_j``, 1-based), cutoff = the section's r_hi [m]."""
    cmds = [f"pair_style table {style} {int(n_points)}"]
    for t in tables:
        cmds.append(f"pair_coeff {int(t.type_i)} {int(t.type_j)} {table_path} {t.keyword} "
                    f"{float(t.r_hi)!r}")
    return cmds


def granular_hertz_commands(youngs_modulus: float, poisson: float, damping: float) -> list[str]:
    """``pair_style granular`` Hertz contact (``hertz/material E damping nu``), no friction.

    LAMMPS: F = 4/3 E_eff sqrt(R_eff) delta^(3/2), 1/E_eff = 2 (1 - nu^2) / E for equal
    materials; ``damping viscoelastic`` adds a normal dashpot; tangential forces off.
    """
    return ["pair_style granular",
            f"pair_coeff * * hertz/material {float(youngs_modulus)!r} {float(damping)!r} "
            f"{float(poisson)!r} damping viscoelastic tangential linear_nohistory 0.0 0.0"]


@dataclass(frozen=True)
class ScriptSpec:
    """Everything :func:`compression_script` writes into one LAMMPS input script (SI units).

    data_file, results_file : paths LAMMPS reads / appends to (absolute for mpiexec runs)
    pair_commands : ``pair_style`` / ``pair_coeff`` lines of the contact law
    box_lengths : (k, 3) [m] cell edge lengths per point; row 0 is the initial cell (relaxed
                  too); rows 1..n_load-1 load; rows n_load.. unload, stopped (``jump``) at
                  the first point with p <= 0.
    n_load      : number of loading points (rows) in box_lengths
    skin        : [m] neighbour skin
    force_tol_rel : relaxation ends when max_i |f_i| <= force_tol_rel * mean contact force
                  (the criterion of :mod:`micro.compress`). LAMMPS wants an absolute
                  ``ftol`` [N]: each ``minimize`` gets ftol = force_tol_rel * (mean contact
                  force of the current state), and is repeated until the criterion holds
                  at its end (``min_modify norm max``: ftol bounds the largest per-atom
                  force magnitude).
    force_floor : [N] lower bound of ftol for states without contacts.
    dmax        : [m] largest atom move per line-search step (``min_modify dmax``).
    max_iter    : iterations of one ``minimize`` (evaluations: 10 x)
    max_retries : ``minimize`` (or damped chunk) repeats per point until the criterion holds
    relax       : "minimize" (``min_style fire``, or ``cg`` with the force-only ``line
                  forcezero`` search: energy-based line searches stall in SI units, where
                  energies are ~1e-9 J and changes fall below the machine-precision tests)
                  or "damped" (``fix nve/sphere`` + ``fix viscous``; for pair styles without
                  an energy such as granular), run in chunks of ``damp_steps``.
    timestep    : [s] (FIRE's initial step and the damped runs' step)
    damp_steps, viscous : damped relaxation chunk (steps) and drag [N s/m]
    dump_prefix : if given, ``write_dump`` id, positions and forces after every point
                  (``<prefix><k>.dump``).
    minimizer   : "fire" or "cg" (relax = "minimize")
    d_mean      : [m] mean diameter (mean contact force estimate from the virial)
    newton      : False writes ``newton off`` (required by MDR)
    atom_style  : "sphere", or "sphere 1" (dynamic radii, MDR)
    ramp_steps  : 0: ``change_box ... remap units box`` jumps; N > 0: ``fix deform`` over
                  N steps (``remap x units box``) to each point's box, then relax
    """

    data_file: str
    results_file: str
    pair_commands: tuple[str, ...]
    box_lengths: np.ndarray
    n_load: int
    skin: float
    force_tol_rel: float
    force_floor: float
    dmax: float
    max_iter: int
    max_retries: int = 20
    relax: str = "minimize"
    timestep: float = 0.0
    damp_steps: int = 0
    viscous: float = 0.0
    dump_prefix: str | None = None
    minimizer: str = "fire"
    d_mean: float = 1.0
    newton: bool = True
    atom_style: str = "sphere"
    ramp_steps: int = 0


def granular_mdr_commands(youngs_modulus: float, poisson: float, yield_stress: float,
                          psi_b: float) -> list[str]:
    """``pair_style granular`` with the MDR normal model (Zunker & Kamrin 2024), no
    adhesion (surface energy 0), no contact damping (the relaxation has its own drag),
    ``damping mdr 1`` (required by MDR), no friction.  MDR needs ``newton off`` and
    ``atom_style sphere 1`` (its fix GRANULAR/MDR grows the apparent radii)."""
    return ["pair_style granular",
            f"pair_coeff * * mdr {float(youngs_modulus)!r} {float(poisson)!r} "
            f"{float(yield_stress)!r} 0.0 {float(psi_b)!r} 0.0 damping mdr 1 "
            "tangential linear_nohistory 0.0 0.0"]


def compression_script(spec: ScriptSpec) -> str:
    """The whole LAMMPS input script for one compression curve (see :class:`ScriptSpec`)."""
    data_file, results_file = spec.data_file, spec.results_file
    pair_commands, n_load, skin = list(spec.pair_commands), spec.n_load, spec.skin
    force_tol_rel, force_floor, dmax = spec.force_tol_rel, spec.force_floor, spec.dmax
    max_iter, max_retries, relax = spec.max_iter, spec.max_retries, spec.relax
    timestep, damp_steps, viscous = spec.timestep, spec.damp_steps, spec.viscous
    dump_prefix, minimizer, d_mean = spec.dump_prefix, spec.minimizer, spec.d_mean
    box_lengths = np.asarray(spec.box_lengths, dtype=np.float64)
    out = [
        "# micro-rve: quasi-static compression, affine box schedule (generated by "
        "micro.lammps_script)",
        "units si",
        *([] if spec.newton else ["newton off"]),
        f"atom_style {spec.atom_style}",
        "boundary p p p",
        "atom_modify map array",
        "comm_modify vel yes",
        f"read_data {data_file}",
        *pair_commands,
        f"neighbor {float(skin)!r} bin",
        "neigh_modify every 1 delay 0 check yes",
        "compute p all pressure NULL virial",
        "compute contacts all contact/atom",
        "compute ncontact all reduce sum c_contacts",
        "variable fatom atom sqrt(fx*fx+fy*fy+fz*fz)",
        "compute fmaxatom all reduce max v_fatom",
        # mean contact force from the virial: tr(P) V = sum_c f_c r_c ~ N_c <f> d_mean
        f"variable fmean equal 3.0*c_p*vol/((0.5*c_ncontact+(c_ncontact==0))*{float(d_mean)!r})",
        f"variable ftolrel equal {float(force_tol_rel)!r}*v_fmean",
        f"variable ftol equal ternary(v_ftolrel>{float(force_floor)!r},v_ftolrel,"
        f"{float(force_floor)!r})",
        # every compute read by a variable between runs must be current: all in thermo
        "thermo_style custom step pe c_p c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6] "
        "c_ncontact c_fmaxatom v_fmean",
        "thermo_modify norm no",
        "thermo 0",
    ]
    if relax == "minimize":
        if minimizer == "fire":
            out += [f"timestep {float(timestep)!r}", "min_style fire",
                    f"min_modify dmax {float(dmax)!r} norm max"]
        else:
            out += [f"min_style {minimizer}",
                    f"min_modify dmax {float(dmax)!r} line forcezero norm max"]
    elif relax == "damped":
        if timestep <= 0.0 or damp_steps < 1 or viscous <= 0.0:
            raise ValueError("damped relaxation needs timestep > 0 s, damp_steps >= 1 and "
                             "viscous > 0 N s/m")
        out += [f"timestep {float(timestep)!r}", "fix integrate all nve/sphere",
                f"fix damp all viscous {float(viscous)!r}"]
    else:
        raise ValueError(f"relax = {relax!r} is out of range; allowed 'minimize' or 'damped'")
    fmt = " ".join([f"$({_THERMO[c]}:%.17g)" for c in RESULT_COLUMNS[:-1]] + ["${iters}"])
    out.append(f'print "# {" ".join(RESULT_COLUMNS)}" file {results_file} screen no')
    for k, (lx, ly, lz) in enumerate(box_lengths):
        tag = f"s{k}"
        out.append(f"# ---- point {k} ({'load' if k < n_load else 'unload'})")
        if k > 0 and spec.ramp_steps > 0:
            out += [f"fix ramp all deform 1 x final 0.0 {float(lx)!r} y final 0.0 "
                    f"{float(ly)!r} z final 0.0 {float(lz)!r} remap x units box",
                    f"run {int(spec.ramp_steps)} post no", "unfix ramp"]
        elif k > 0:
            out.append(f"change_box all x final 0.0 {float(lx)!r} y final 0.0 {float(ly)!r} "
                       f"z final 0.0 {float(lz)!r} remap units box")
        if k == 0:
            out += ["run 0 post no", "variable ftoluse equal $(v_ftol:%.17g)"]
        # later points start from the previous point's tolerance (computes are not current
        # after change_box), then the criterion is re-checked on the relaxed state
        out += ["variable t0 equal $(step)",
                f"variable r{tag} loop {int(max_retries)}", f"label retry_{tag}"]
        if relax == "minimize":
            out.append(f"minimize 0.0 ${{ftoluse}} {int(max_iter)} {int(10 * max_iter)}")
        else:
            out.append(f"run {int(damp_steps)} post no")
        out += ["variable ftoluse equal $(v_ftol:%.17g)",
                f'if "$(c_fmaxatom) <= ${{ftoluse}}" then "jump SELF done_{tag}"',
                f"next r{tag}", f"jump SELF retry_{tag}", f"label done_{tag}",
                f"variable r{tag} delete", "variable iters equal $(step-v_t0)",
                f'print "{fmt}" append {results_file} screen no']
        if dump_prefix is not None:
            out.append(f"write_dump all custom {dump_prefix}{k}.dump id x y z "
                       "modify format float %.17g sort id")
        if k >= n_load:
            out.append('if "$(c_p) <= 0.0" then "jump SELF finished"')
    out += ["label finished", 'print "micro-rve: done"']
    return "\n".join(out) + "\n"


#: LAMMPS thermo/variable expression of each results column
_THERMO = {"step": "step", "pe": "pe", "p": "c_p", "pxx": "c_p[1]", "pyy": "c_p[2]",
           "pzz": "c_p[3]", "pxy": "c_p[4]", "pxz": "c_p[5]", "pyz": "c_p[6]",
           "contacts_per_particle": "c_ncontact/atoms", "fmax": "c_fmaxatom",
           "fmean": "v_fmean"}


def read_results(path) -> np.ndarray:
    """The per-step results table written by the script, shape (k, len(RESULT_COLUMNS))."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] != len(RESULT_COLUMNS):
        raise RuntimeError(f"{path}: {data.shape[1]} columns; expected {len(RESULT_COLUMNS)}")
    return data


def read_dump_positions(path, n: int) -> np.ndarray:
    """Positions (n, 3) [m] ordered by atom id from a ``write_dump custom id x y z`` file."""
    with open(path) as f:
        lines = f.readlines()
    start = next(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS")) + 1
    arr = np.loadtxt(lines[start:start + n], ndmin=2)
    pos = np.empty((n, 3))
    pos[arr[:, 0].astype(np.int64) - 1] = arr[:, 1:4]
    return pos
