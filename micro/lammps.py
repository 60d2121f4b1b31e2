"""Locating and loading the LAMMPS shipped by the PyPI ``lammps[mpi]`` wheels.

The ``lammps`` wheel links against ``libmpi.so.12`` from the ``mpich`` wheel but does
not find it on its own (DESIGN.md section 11). :func:`load_lammps` loads that library
with ``RTLD_GLOBAL`` before importing :mod:`lammps`, so users need no environment
variable. :func:`lammps_executables` finds ``lmp`` and ``mpiexec`` for multi-rank runs.
"""

from __future__ import annotations

import ctypes
import dataclasses
import functools
import importlib.util
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

import numpy as np

MPI_LIBRARY_NAME = "libmpi.so.12"


def _mpi_library_candidates() -> list[str]:
    """Possible paths of ``libmpi.so.12``, most likely first."""
    candidates = [os.path.join(sys.prefix, "lib", MPI_LIBRARY_NAME)]
    try:
        import importlib.metadata as metadata

        dist = metadata.distribution("mpich")
        for f in dist.files or ():
            if str(f).endswith(MPI_LIBRARY_NAME):
                candidates.append(os.path.normpath(str(dist.locate_file(f))))
    except Exception:  # mpich wheel absent or without a RECORD: try the others
        pass
    candidates.append(os.path.join(sys.base_prefix, "lib", MPI_LIBRARY_NAME))
    seen: list[str] = []
    for c in candidates:
        if c not in seen:
            seen.append(c)
    return seen


def find_mpi_library() -> str | None:
    """Path of the ``libmpi.so.12`` shipped by the ``mpich`` wheel, or None."""
    for path in _mpi_library_candidates():
        if os.path.isfile(path):
            return path
    return None


def lammps_available() -> bool:
    """True if the :mod:`lammps` Python module is installed (it may still fail to load)."""
    return importlib.util.find_spec("lammps") is not None


@functools.cache
def load_lammps():
    """Import and return the :mod:`lammps` module, loading MPI first.

    Raises ImportError with a clear message if the module or ``libmpi.so.12`` is absent.
    """
    if not lammps_available():
        raise ImportError(
            "the 'lammps' Python module is not installed; install it with "
            "pip install 'lammps[mpi]'"
        )
    path = find_mpi_library()
    if path is None:
        raise ImportError(
            f"{MPI_LIBRARY_NAME} not found (looked in {_mpi_library_candidates()}); "
            "install the MPI wheel with pip install 'lammps[mpi]'"
        )
    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
    import lammps

    return lammps


def _find_executable(name: str) -> str:
    """Path of an executable shipped in the environment's bin directory (or on PATH)."""
    candidates = []
    if name == "lmp" and lammps_available():
        # the real binary inside the package first (bin/lmp is a Python wrapper around it)
        spec = importlib.util.find_spec("lammps")
        if spec is not None and spec.origin is not None:
            candidates.append(os.path.join(os.path.dirname(spec.origin), "lmp"))
    candidates.append(os.path.join(sys.prefix, "bin", name))
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    found = shutil.which(name)
    if found is None:
        raise FileNotFoundError(
            f"executable {name!r} not found in {candidates} or on PATH; "
            "install pip install 'lammps[mpi]'"
        )
    return found


def lammps_executables() -> tuple[str, str]:
    """Paths ``(lmp, mpiexec)`` of the LAMMPS and MPICH executables of this environment."""
    return _find_executable("lmp"), _find_executable("mpiexec")


def lammps_version() -> str:
    """LAMMPS version string of the loaded library, e.g. ``'22 Jul 2025 (20250722)'``."""
    lammps = load_lammps()
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        return str(lmp.version())
    finally:
        lmp.close()


# ---------------------------------------------------------------------- contact laws
def lepton_energy_expression(law, mat_i: int = 0, mat_j: int = 0) -> str:
    """Pair energy U(r, radi, radj) [J] for ``pair_style lepton/sphere``: the contact
    law's own :meth:`~micro.contact.SimilarityLaw.lammps_sphere_expression` (one
    implementation, in :mod:`micro.contact`).

    All laws of :mod:`micro.contact` are F = A_ij g(delta, R*) with delta = radi + radj - r
    and R* = radi radj / (radi + radj); the energy is U = A_ij G(delta) with G' = g:

    - similarity (paper Eq. 32): g = D*^2 (delta/D*)^p, G = D*^3 (delta/D*)^(p+1)/(p+1),
      D* = 2 R*, p = 1 + 1/(2m);
    - Hertz: g = sqrt(R*) delta^(3/2), G = (2/5) sqrt(R*) delta^(5/2);
    - linear: g = delta, G = delta^2 / 2.

    The overlap enters as ``max(0, radi+radj-r)``, not as ``(...)*step(...)``: beyond
    contact but inside the cutoff (polydisperse pairs) a negative base to a fractional
    power is NaN in Lepton, and NaN * 0 is NaN. LAMMPS takes F = -dU/dr by Lepton's
    symbolic derivative, so the force is exactly A_ij g.
    """
    return law.lammps_sphere_expression(mat_i, mat_j)


# ---------------------------------------------------------------------- geometry helpers
def contact_pairs(positions: np.ndarray, radii: np.ndarray, cell: np.ndarray):
    """Pairs (i, j) with i < j in contact (r < R_i + R_j) in the periodic cell, and overlaps [m].

    Minimum-image distances through ``scipy.spatial.cKDTree(boxsize=cell)``.
    """
    from scipy.spatial import cKDTree

    cell = np.asarray(cell, dtype=np.float64)
    pos = np.mod(np.asarray(positions, dtype=np.float64), cell)
    pos = np.where(pos >= cell, 0.0, pos)
    tree = cKDTree(pos, boxsize=cell)
    pairs = tree.query_pairs(2.0 * float(np.max(radii)), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros((0, 2), np.int64), np.zeros(0)
    d = pos[pairs[:, 0]] - pos[pairs[:, 1]]
    d -= cell * np.round(d / cell)
    r = np.sqrt(np.sum(d * d, axis=1))
    overlap = radii[pairs[:, 0]] + radii[pairs[:, 1]] - r
    keep = overlap > 0.0
    return pairs[keep].astype(np.int64), overlap[keep]


def contact_energy(law, positions, radii, cell, material) -> float:
    """Total stored contact energy [J] of a configuration, sum of ``law.energy`` per contact."""
    pairs, overlap = contact_pairs(positions, radii, cell)
    total = 0.0
    for a in np.unique(material):
        for b in np.unique(material):
            sel = (material[pairs[:, 0]] == a) & (material[pairs[:, 1]] == b)
            if np.any(sel):
                total += float(np.sum(law.energy(overlap[sel], radii[pairs[sel, 0]],
                                                 radii[pairs[sel, 1]], int(a), int(b))))
    return total


# ---------------------------------------------------------------------- pair_style table
#: largest number of LAMMPS atom types (distinct (radius, material)) for pair = "table"
MAX_TABLE_TYPES = 20
#: allowed range of ``table_points`` (N of ``pair_style table``)
TABLE_POINTS_RANGE = (100, 200_000)
#: default ``table_points`` (docs/model/lammps.md, "pair_style table": measured error)
TABLE_POINTS_DEFAULT = 10_000
#: interpolation styles of ``pair_style table`` we allow
TABLE_STYLES = ("linear", "spline")


@dataclass(frozen=True)
class ContactTable:
    """One section of a ``pair_style table`` file: the law of the type pair (type_i, type_j).

    type_i <= type_j are LAMMPS types (1-based), radius_i/j [m] and mat_i/j their radius and
    material; energy (N,) [J] and force (N,) [N] (F = -dE/dr) on the RSQ grid
    r_k = sqrt(r_lo^2 + (r_hi^2 - r_lo^2) k/(N-1)), r_hi = radius_i + radius_j (contact),
    r_lo = r_hi - law.max_overlap (the deepest overlap the law accepts);
    fprime_lo/hi = dF/dr [N/m] at r_lo and at r_hi (the one-sided limit delta -> 0+).
    """

    type_i: int
    type_j: int
    keyword: str
    radius_i: float
    radius_j: float
    mat_i: int
    mat_j: int
    r_lo: float
    r_hi: float
    energy: np.ndarray
    force: np.ndarray
    fprime_lo: float
    fprime_hi: float


def check_table_points(table_points) -> int:
    """table_points as int; ValueError unless an integer in TABLE_POINTS_RANGE."""
    lo, hi = TABLE_POINTS_RANGE
    ok = isinstance(table_points, (int, np.integer)) and not isinstance(table_points, bool)
    if not ok or not (lo <= int(table_points) <= hi):
        raise ValueError(f"table_points = {table_points!r} is out of range; allowed integer "
                         f"{lo} <= table_points <= {hi}")
    return int(table_points)


def table_types(packing, max_types: int = MAX_TABLE_TYPES):
    """LAMMPS atom types for ``pair_style table``: one per distinct (radius, material).

    A table is a function of r only, so every type must have one radius (and material).
    Returns ``(atom_type (N,) int64 0-based, type_radius (T,) [m], type_material (T,))``,
    types ordered by (radius, material). Exact equality of radii (a packing whose radii
    differ by round-off gets one type per value). ValueError if T > max_types.
    """
    keys = np.column_stack([packing.radii, packing.material.astype(np.float64)])
    uniq, inverse = np.unique(keys, axis=0, return_inverse=True)
    if len(uniq) > max_types:
        raise ValueError(
            f"pair = 'table' needs one LAMMPS type per distinct (radius, material); this "
            f"packing has {len(uniq)} (allowed at most {max_types}); use pair = 'lepton' "
            "(lepton/sphere takes per-atom radii) for polydisperse packings")
    return (np.ascontiguousarray(inverse.reshape(-1), dtype=np.int64),
            np.ascontiguousarray(uniq[:, 0]), np.ascontiguousarray(uniq[:, 1], dtype=np.int64))


def contact_table(law, R_i: float, R_j: float, mat_i: int, mat_j: int, n_points: int,
                  type_i: int = 1, type_j: int = 1) -> ContactTable:
    """The law of one sphere pair tabulated for ``pair_style table`` (see ContactTable).

    E(r) = law.energy(delta), F(r) = law.force(delta) = -dE/dr, delta = R_i + R_j - r >= 0,
    on LAMMPS' RSQ grid over [r_lo, r_hi] = [R_i + R_j - min(R_i, R_j), R_i + R_j]: the
    whole range of the law (a centre inside the other sphere is beyond it), whatever the
    protocol; a pair closer than r_lo stops LAMMPS ("Pair distance < table inner cutoff").
    """
    n = check_table_points(n_points)
    R_i, R_j = float(R_i), float(R_j)
    r_hi = R_i + R_j
    r_lo = r_hi - float(law.max_overlap(R_i, R_j))
    k = np.arange(n, dtype=np.float64)
    # the grid exactly as LAMMPS computes it from "RSQ r_lo r_hi" (pair_table.cpp)
    r = np.sqrt(r_lo * r_lo + (r_hi * r_hi - r_lo * r_lo) * k / (n - 1))
    delta = np.maximum(r_hi - r, 0.0)
    delta[-1] = 0.0
    energy = np.ascontiguousarray(law.energy(delta, R_i, R_j, mat_i, mat_j), dtype=np.float64)
    force = np.ascontiguousarray(law.force(delta, R_i, R_j, mat_i, mat_j), dtype=np.float64)
    if not (np.all(np.isfinite(energy)) and np.all(np.isfinite(force))):
        raise FloatingPointError(f"contact table of types ({type_i}, {type_j}) is not finite")
    tiny = np.nextafter(0.0, 1.0)  # dF/dr at contact as the limit delta -> 0+ (linear: -k)
    fp_lo = -float(law.stiffness(r_hi - r_lo, R_i, R_j, mat_i, mat_j))
    fp_hi = -float(law.stiffness(tiny, R_i, R_j, mat_i, mat_j))
    for a in (energy, force):
        a.setflags(write=False)
    return ContactTable(int(type_i), int(type_j), f"PAIR_{type_i:02d}_{type_j:02d}", R_i, R_j,
                        int(mat_i), int(mat_j), r_lo, r_hi, energy, force, fp_lo, fp_hi)


def contact_tables(law, type_radius, type_material, n_points: int) -> list[ContactTable]:
    """One ContactTable per type pair i <= j (types 1-based, from :func:`table_types`)."""
    out = []
    t = len(type_radius)
    for a in range(t):
        for b in range(a, t):
            out.append(contact_table(law, type_radius[a], type_radius[b],
                                     int(type_material[a]), int(type_material[b]), n_points,
                                     a + 1, b + 1))
    return out


# ---------------------------------------------------------------------- driver
PAIR_STYLES = ("lepton", "table", "granular")


def _box_schedule(packing, protocol) -> tuple[np.ndarray, np.ndarray, int]:
    """Cell edge lengths (k, 3) [m], their alphas (k,) and the number of loading points.

    Loading: ``protocol.alphas(alpha0)`` (alpha0 included), the targets of
    :func:`micro.compress.compress`; unloading (if asked): ``protocol.unload_alphas``;
    the script stops at the first p <= 0.
    Affine remap by ``protocol.stretch``: L = L0 (alpha / alpha0)^(1/3) per edge
    (hydrostatic), or L_axis = L0_axis alpha / alpha0 with the other edges fixed
    (uniaxial; ``change_box`` then changes one edge only).
    """
    alpha0 = packing.alpha
    load = np.asarray(protocol.alphas(alpha0), dtype=np.float64)
    alphas = [load]
    if protocol.unload:
        alphas.append(protocol.unload_alphas(alpha0))
    alpha = np.concatenate(alphas)
    lengths = packing.cell[None, :] * protocol.stretch(alpha0, alpha)
    lengths[0] = packing.cell
    # the alpha reported is that of the cell LAMMPS is given (identical up to round-off)
    alpha = np.prod(lengths, axis=1) / packing.solid_volume
    return lengths, alpha, len(load)


def _pair_commands(law, packing, pair: str, opts=None) -> list[str]:
    from micro.contact import KIND_HERTZ
    from micro.lammps_script import granular_hertz_commands, granular_mdr_commands

    n_types = len(packing.material_names)
    if pair == "lepton":
        cutoff = 2.0 * float(np.max(packing.radii))
        radii = packing.radii
        if np.all(radii == radii[0]):
            # equal spheres: plain ``pair_style lepton`` with the radii as numbers (a
            # smaller expression tree, evaluated faster than lepton/sphere's)
            R = float(radii[0])
            style = "lepton"
        else:
            R = None
            style = "lepton/sphere"
        cmds = [f"pair_style {style} {cutoff!r}"]
        for i in range(n_types):
            for j in range(i, n_types):
                expr = (lepton_energy_expression(law, i, j) if R is None
                        else law.lammps_energy_expression(R, R, i, j))
                cmds.append(f'pair_coeff {i + 1} {j + 1} "{expr}"')
        return cmds
    if law.kind != KIND_HERTZ and not getattr(law, "has_history", False):
        raise ValueError(f"pair = 'granular' needs a HertzLaw or a law with history; got "
                         f"{type(law).__name__} (use pair = 'lepton')")
    if n_types != 1 or len(np.atleast_1d(law.E)) != 1:
        raise ValueError(f"pair = 'granular' supports one material; got {n_types} "
                         "(use pair = 'lepton' for mixtures)")
    if law.kind == KIND_HERTZ:
        return granular_hertz_commands(float(law.E), float(law.nu), damping=0.0)
    opts = LammpsOptions() if opts is None else opts
    Y = float(np.atleast_1d(law.kappa)[0]) if opts.mdr_yield is None else opts.mdr_yield
    return granular_mdr_commands(float(np.atleast_1d(law.E)[0]),
                                 float(np.atleast_1d(law.nu)[0]), Y, opts.mdr_psi_b)


@dataclass(frozen=True)
class LammpsOptions:
    """Knobs of the LAMMPS backend (:func:`compress_lammps`), validated on creation.

    dmax_rel : ``min_modify dmax`` as a fraction of the smallest diameter, in (0, 0.5].
    skin_rel : neighbour skin as a fraction of the mean diameter, in (0, 1].
    max_retries : ``minimize`` (or damped chunk) repeats per point, integer >= 1.
    density : [kg/m^3] particle density (masses: the pseudo-time of the relaxation).
    damp_steps : steps per damped-dynamics chunk (pair = "granular"), integer >= 1.
    minimizer : "fire" (default) or "cg".
    table_points, table_style : N and interpolation ("linear" or "spline") of
            ``pair_style table`` (pair = "table" only); N in TABLE_POINTS_RANGE.
    mdr_yield : [Pa] yield stress Y of the MDR model (pair = "granular" with a law with
            history); None: the law's kappa (docs/model/lammps.md, "MDR").
    mdr_psi_b : MDR's bulk-response trigger psi_b in [0, 1] (free-area fraction).
    ramp_steps : 0: each point's box by one ``change_box`` jump; N > 0: by ``fix deform``
            over N time steps (incremental history models: MDR defaults to 500).
    """

    dmax_rel: float = 0.02
    skin_rel: float = 0.1
    max_retries: int = 20
    density: float = 1000.0
    damp_steps: int = 2000
    minimizer: str = "fire"
    table_points: int = TABLE_POINTS_DEFAULT
    table_style: str = "spline"
    mdr_yield: float | None = None
    mdr_psi_b: float = 0.5
    ramp_steps: int = 0

    def __post_init__(self) -> None:
        if self.mdr_yield is not None and not (math.isfinite(self.mdr_yield)
                                               and self.mdr_yield > 0.0):
            raise ValueError(f"mdr_yield = {self.mdr_yield} Pa is out of range; allowed > 0")
        if not (0.0 <= self.mdr_psi_b <= 1.0):
            raise ValueError(f"mdr_psi_b = {self.mdr_psi_b} is out of range; allowed 0..1")
        if isinstance(self.ramp_steps, bool) or int(self.ramp_steps) != self.ramp_steps \
                or self.ramp_steps < 0:
            raise ValueError(f"ramp_steps = {self.ramp_steps} is out of range; allowed "
                             "integer >= 0")
        for name, lo, hi in (("dmax_rel", 0.0, 0.5), ("skin_rel", 0.0, 1.0)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo < v <= hi):
                raise ValueError(f"{name} = {v} is out of range; allowed {lo} < {name} <= {hi}")
        for name in ("max_retries", "damp_steps"):
            v = getattr(self, name)
            if isinstance(v, bool) or int(v) != v or v < 1:
                raise ValueError(f"{name} = {v} is out of range; allowed integer >= 1")
        if not (math.isfinite(self.density) and self.density > 0.0):
            raise ValueError(f"density = {self.density} kg/m^3 is out of range; allowed > 0")
        if self.minimizer not in ("fire", "cg"):
            raise ValueError(f"minimizer = {self.minimizer!r} is out of range; allowed "
                             "'fire' or 'cg'")
        check_table_points(self.table_points)
        if self.table_style not in TABLE_STYLES:
            raise ValueError(f"table_style = {self.table_style!r} is out of range; allowed "
                             f"{TABLE_STYLES}")


def lammps_options(options: LammpsOptions | None = None, **overrides) -> LammpsOptions:
    """``options`` (default: the defaults) with some fields replaced; ValueError naming an
    unknown field."""
    base = LammpsOptions() if options is None else options
    names = {f.name for f in dataclasses.fields(LammpsOptions)}
    for k in overrides:
        if k not in names:
            raise ValueError(f"{k} is not a LAMMPS backend option; allowed {sorted(names)}")
    return dataclasses.replace(base, **overrides) if overrides else base


def compress_lammps(packing, law, protocol, ranks: int = 1, pair: str = "lepton", *,
                    workdir: str | None = None, keep_files: bool = False,
                    options: LammpsOptions | None = None, statistics: bool = False,
                    frames=None, **option_overrides):
    """Compress ``packing`` with ``law`` following ``protocol`` on LAMMPS (paper Sec. 2.3.2).

    The same protocol as :func:`micro.compress.compress`: affine remaps of the cell
    (``change_box ... remap units box``; isotropic, or one edge for the uniaxial
    protocol) to ``protocol.alphas(alpha0)``, a relaxation
    at each point until max_i |f_i| <= force_tol_rel * mean contact force, then the virial
    stress (``compute pressure NULL virial``), the energy (``pe``, J), the contacts per
    particle (``compute contact/atom``) and the residual force; optional unloading.

    ranks : 1 runs in this process (the ``lammps`` module); N > 1 runs
            ``mpiexec -n N lmp -in script`` on this machine. Both run the same script.
    pair  : "lepton" (``pair_style lepton`` for equal spheres, ``lepton/sphere`` with
            radi/radj otherwise; any law and any number of materials; relaxed by
            ``minimize``, FIRE by default, ``minimizer="cg"`` optional), "table"
            (``pair_style table``: the law's E(r) and F(r) tabulated per pair of atom
            types, one type per distinct (radius, material), at most MAX_TABLE_TYPES, so
            equal spheres and binary mixtures but not polydisperse packings; relaxed like
            lepton) or "granular"
            (``pair_style granular`` ``hertz/material``, HertzLaw only; it has no energy, so
            it is relaxed by damped dynamics and the energy is summed here from the
            relaxed positions with ``law.energy``).
    options : :class:`LammpsOptions` (dmax, skin, retries, density, damped chunk,
            minimizer, table); ``option_overrides`` replace single fields, e.g.
            ``table_points=2000`` or ``max_retries=1``.
    statistics, frames : as in :func:`micro.compress.compress`; computed here with our
            kernels (micro/stats.py) from the positions LAMMPS dumps after every point
            (laws without history only: our forces equal LAMMPS' for the same law).
    Files (data, script, results, log) live in a temporary directory (or ``workdir``),
    deleted at the end unless ``keep_files``.
    Returns a :class:`micro.compress.CompressionCurve` (provenance backend "lammps").
    """
    from micro.compress import CompressionCurve, CompressionProtocol, _law_provenance
    from micro.lammps_script import (
        ScriptSpec,
        compression_script,
        read_dump_positions,
        read_results,
        table_file_text,
        table_pair_commands,
        write_data_file,
    )
    from micro.relax import force_floor as relax_force_floor

    if not isinstance(protocol, CompressionProtocol):
        raise ValueError("protocol must be a CompressionProtocol")
    if int(ranks) != ranks or ranks < 1:
        raise ValueError(f"ranks = {ranks} is out of range; allowed integer >= 1")
    if pair not in PAIR_STYLES:
        raise ValueError(f"pair = {pair!r} is out of range; allowed {PAIR_STYLES}")
    if protocol.solver != "fire":
        raise ValueError(f"solver = {protocol.solver!r} is out of range for the LAMMPS "
                         "backend; allowed 'fire' (LAMMPS relaxes with its own min_style: "
                         "the option 'minimizer')")
    opts = lammps_options(options, **option_overrides)
    want_stats = bool(statistics) or frames is not None
    if want_stats and getattr(law, "has_history", False):
        raise ValueError("statistics/frames on the LAMMPS backend need a law without history "
                         "(they are recomputed from the dumped positions with our kernels); "
                         "allowed: the numba backend for SimilarityPlasticLaw")
    if getattr(law, "has_history", False) and pair != "granular":
        raise ValueError(f"pair = {pair!r} is out of range for law = {type(law).__name__}: a "
                         "contact history cannot live in a Lepton expression or a table; "
                         "allowed pair = 'granular' (the MDR model, docs/model/lammps.md)")
    dmax_rel, skin_rel, max_retries = opts.dmax_rel, opts.skin_rel, opts.max_retries
    density, damp_steps, minimizer = opts.density, opts.damp_steps, opts.minimizer
    table_points, table_style = opts.table_points, opts.table_style
    ranks = int(ranks)
    atom_type, n_types = packing.material, len(packing.material_names)
    if pair == "table":
        atom_type, type_radius, type_material = table_types(packing)
        n_types = len(type_radius)
        tables = contact_tables(law, type_radius, type_material, table_points)
        pair_cmds: list[str] = []  # written once the work directory exists
    else:
        pair_cmds = _pair_commands(law, packing, pair, opts)
    lengths, alpha, n_load = _box_schedule(packing, protocol)

    radii = packing.radii
    d_min, d_mean, r_max = 2.0 * float(np.min(radii)), 2.0 * float(np.mean(radii)), float(np.max(radii))
    tol = protocol.force_tol_rel
    # tolerance floor (states with few or no contacts), the same as our backend's
    force_floor = relax_force_floor(law, radii, tol)
    # pseudo-dynamics (FIRE, damped runs): dt from the stiffest contact expected at
    # alpha_min on the lightest particle; viscous drag ~ sqrt(k m) for the damped runs
    strain = 1.0 - float(np.min(protocol.stretch(packing.alpha, protocol.alpha_min)))
    k_max = float(law.stiffness(max(strain, 1e-3) * 2.0 * r_max, r_max, r_max))
    mdr = pair == "granular" and getattr(law, "has_history", False)
    if mdr:  # elastic unloading is far stiffer than plastic loading
        k_max = max(k_max, float(law.unloading_stiffness(max(strain, 1e-3) * 2.0 * r_max,
                                                         r_max, r_max)))
    mass = density * 4.0 / 3.0 * math.pi * float(np.min(radii)) ** 3
    dt = 0.1 * math.sqrt(mass / k_max)
    relax_kw: dict = {"relax": "minimize", "minimizer": minimizer, "timestep": dt}
    if pair == "granular":
        relax_kw = {"relax": "damped", "timestep": dt, "damp_steps": int(damp_steps),
                    "viscous": 0.5 * math.sqrt(k_max * mass)}
    if mdr:  # MDR: newton off, dynamic radii, its history updated step by step: ramps
        relax_kw.update(newton=False, atom_style="sphere 1",
                        ramp_steps=int(opts.ramp_steps or 500))
    elif opts.ramp_steps:
        relax_kw["ramp_steps"] = int(opts.ramp_steps)

    own_dir = workdir is None
    wd = tempfile.mkdtemp(prefix="micro-rve-lammps-") if own_dir else os.fspath(workdir)
    wd = os.path.abspath(wd)  # mpiexec runs with cwd = wd: the script's paths are absolute
    os.makedirs(wd, exist_ok=True)
    t0 = time.perf_counter()
    try:
        data, script_path = os.path.join(wd, "packing.data"), os.path.join(wd, "compress.in")
        results, log = os.path.join(wd, "results.txt"), os.path.join(wd, "log.lammps")
        write_data_file(data, packing.positions, radii, packing.cell, atom_type, n_types,
                        density)
        if pair == "table":
            table_path = os.path.join(wd, "contact.table")
            with open(table_path, "w") as f:
                f.write(table_file_text(tables, header=(
                    "micro-rve contact law for pair_style table: r [m], E [J], F = -dE/dr [N]"
                    f"\nlaw: {_law_provenance(law)}")))
            pair_cmds = table_pair_commands(table_style, table_points, table_path, tables)
        dump_prefix = (os.path.join(wd, "point_") if pair == "granular" or want_stats
                       else None)
        script = compression_script(ScriptSpec(
            data_file=data, results_file=results, pair_commands=tuple(pair_cmds),
            box_lengths=lengths, n_load=n_load, skin=skin_rel * d_mean,
            force_tol_rel=tol, force_floor=force_floor, dmax=dmax_rel * d_min,
            max_iter=protocol.max_iter, max_retries=max_retries, dump_prefix=dump_prefix,
            d_mean=d_mean,
            **relax_kw))
        with open(script_path, "w") as f:
            f.write(script)
        if ranks == 1:
            lammps = load_lammps()
            lmp = lammps.lammps(cmdargs=["-log", log, "-screen", "none", "-nocite"])
            try:
                version = str(lmp.version())
                lmp.file(script_path)
            finally:
                lmp.close()
        else:
            exe, mpiexec = lammps_executables()
            cmd = [mpiexec, "-n", str(ranks), exe, "-in", script_path, "-log", log,
                   "-screen", "none", "-nocite"]
            env = dict(os.environ)
            mpi = find_mpi_library()
            if mpi is not None:  # the real lmp binary finds libmpi.so.12 through this
                env["LD_LIBRARY_PATH"] = os.pathsep.join(
                    p for p in (os.path.dirname(mpi), env.get("LD_LIBRARY_PATH", "")) if p)
            proc = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, env=env)
            if proc.returncode != 0:
                tail = open(log).read()[-2000:] if os.path.exists(log) else proc.stderr[-2000:]
                raise RuntimeError(f"LAMMPS ({' '.join(cmd)}) failed with code "
                                   f"{proc.returncode}:\n{tail}")
            version = lammps_version()
        table = read_results(results)
        k = table.shape[0]
        energy = table[:, 1].copy()
        points = None
        if want_stats:
            points = [packing.replace(positions=_wrapped(read_dump_positions(
                f"{dump_prefix}{i}.dump", packing.n), lengths[i]), cell=lengths[i])
                for i in range(k)]
        if mdr:
            energy = _path_work(lengths[:k], table)
        elif pair == "granular":
            energy = np.array([contact_energy(law, read_dump_positions(f"{dump_prefix}{i}.dump",
                                                                       packing.n),
                                              radii, lengths[i], packing.material)
                               for i in range(k)])
    finally:
        if own_dir and not keep_files:
            shutil.rmtree(wd, ignore_errors=True)
    wall = time.perf_counter() - t0

    if not np.all(np.isfinite(table)):
        bad = int(np.argwhere(~np.all(np.isfinite(table), axis=1))[0, 0])
        raise FloatingPointError(f"LAMMPS returned a non-finite value at point {bad}, "
                                 f"alpha = {alpha[bad]}")
    pxx, pyy, pzz, pxy, pxz, pyz = (table[:, c] for c in range(3, 9))
    # Cauchy stress sigma = -P (pressure tensor), Voigt (xx, yy, zz, yz, xz, xy)
    stress = -np.column_stack([pxx, pyy, pzz, pyz, pxz, pxy])
    fmax, fmean, iters = table[:, 10], table[:, 11], table[:, 12]
    ftol = np.maximum(tol * fmean, force_floor)
    not_conv = [{"step": i, "alpha": float(alpha[i]), "iterations": int(iters[i]),
                 "residual_force_N": float(fmax[i])} for i in range(k) if fmax[i] > ftol[i]]
    prov = {
        "backend": "lammps",
        "lammps_version": version,
        "pair_style": pair_cmds[0].split()[1] + ((" mdr" if mdr else " hertz/material")
                                                  if pair == "granular" else ""),
        **({"mdr": {"model": "MDR (Zunker & Kamrin 2024): elastic-perfectly plastic, "
                             "rigid-flat partition, apparent radius growth",
                    "E_Pa": float(np.atleast_1d(law.E)[0]),
                    "nu": float(np.atleast_1d(law.nu)[0]),
                    "Y_Pa": float(pair_cmds[1].split()[6]),
                    "psi_b": opts.mdr_psi_b, "ramp_steps": relax_kw["ramp_steps"],
                    "energy": "work done on the cell along the path (trapezoid of "
                              "V sigma : d ln L); pair granular reports no energy"}}
           if mdr else {}),
        "pair_commands": pair_cmds,
        "ranks": ranks,
        **({"table": {"style": table_style, "points": table_points,
                      "types": [{"radius_m": float(r), "material": int(m)}
                                for r, m in zip(type_radius, type_material, strict=True)],
                      "r_range": "[R_i + R_j - min(R_i, R_j), R_i + R_j] per type pair"}}
           if pair == "table" else {}),
        "relaxation": (f"minimize {minimizer}, min_modify norm max, dmax = {dmax_rel} d_min"
                       if pair != "granular" else
                       f"damped dynamics nve/sphere + viscous, {relax_kw}"),
        "packing": {"n": packing.n, "alpha0": packing.alpha, "cell_m": packing.cell.tolist(),
                    "material_names": list(packing.material_names),
                    "mean_diameter_m": d_mean},
        "contact": _law_provenance(law),
        "protocol": protocol.as_dict(),
        "iterations": [int(v) for v in iters],
        "not_converged": not_conv,
        "wall_time_s": wall,
        "sign": "pressure = -tr(sigma)/3 > 0 in compression (virial only)",
    }
    branch = (np.arange(k) >= n_load).astype(np.int64)
    stats = {}
    if points is not None:
        stats = _point_statistics(points, law, alpha[:k], table[:, 2], branch, statistics,
                                  frames)
    curve = CompressionCurve(alpha[:k], table[:, 2], stress, table[:, 9], fmax, energy,
                             branch, prov, stats)
    if protocol.unload and np.any(branch == 1):
        from micro.unloading import unloading_summary

        prov["unloading"] = unloading_summary(curve, packing.alpha)
        curve = CompressionCurve(alpha[:k], table[:, 2], stress, table[:, 9], fmax, energy,
                                 branch, prov, stats)
    return curve


def _path_work(lengths, table) -> np.ndarray:
    """Work [J] done on the cell up to each point: trapezoid of V sum_k sigma_kk d ln L_k
    (sigma = -P from the results table, negative in compression, where d ln L < 0;
    normal components only: the remaps are diagonal; -p dV for a hydrostatic path).
    For a quasi-static path it is the work done on the contacts."""
    V = np.prod(lengths, axis=1)
    sig = -table[:, 3:6]  # pxx, pyy, pzz -> Cauchy normal stresses
    dlnL = np.diff(np.log(lengths), axis=0)
    inc = 0.5 * np.sum((V[:-1, None] * sig[:-1] + V[1:, None] * sig[1:]) * dlnL, axis=1)
    return np.concatenate([[0.0], np.cumsum(inc)])


def _wrapped(positions, cell):
    """Centres in [0, L) per axis."""
    pos = np.mod(positions, cell)
    return np.where(pos >= cell, 0.0, pos)


def _point_statistics(points, law, alpha, pressure, branch, statistics, frames) -> dict:
    """micro.stats per point of a LAMMPS curve (and the extxyz frames), from the dumped
    positions with our kernels."""
    from micro.stats import FORCE_PDF_EDGES, point_statistics

    if frames is not None:
        from pathlib import Path

        from micro.frames import write_frame

        Path(frames).unlink(missing_ok=True)
    rows = []
    for i, pk in enumerate(points):
        scalars, per_particle = point_statistics(pk, law)
        rows.append(scalars)
        if frames is not None:
            write_frame(frames, pk, per_particle,
                        {"step": i, "alpha": float(alpha[i]), "pressure_Pa": float(pressure[i]),
                         "branch": int(branch[i])})
    if not statistics:
        return {}
    out = {name: np.array([r[name] for r in rows]) for name in rows[0]}
    out["force_pdf_edges"] = np.repeat(FORCE_PDF_EDGES[None, :], len(rows), axis=0)
    return out
