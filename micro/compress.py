"""Quasi-static compression of a packing (hydrostatic or die): protocol, curve, driver.

The protocol (docs/model/dem.md): from the packing's own distension alpha0 = v / v_s0
(paper Section 2.3.2) the cell and all centres are remapped affinely in ``steps`` equal
steps of alpha down to ``alpha_min`` -- isotropically (``deformation="hydrostatic"``,
the default) or along one axis with the other two cell edges fixed
(``deformation="uniaxial"``: uniaxial strain, die compaction); after each remap the
particles are relaxed in the fixed cell (FIRE, :mod:`micro.relax`) and the virial stress
tensor, energy, coordination and residual force are recorded.  With ``unload=True`` the
cell is then expanded again in steps of the same size until the pressure drops to zero.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["CompressionProtocol", "CompressionCurve", "compress", "CSV_HEADER",
           "DEFORMATIONS", "STRESS_MEASURES"]

#: the stored columns of a curve CSV, in order
CSV_COLUMNS = ("alpha", "pressure_Pa", "sxx_Pa", "syy_Pa", "szz_Pa", "syz_Pa", "sxz_Pa",
               "sxy_Pa", "coordination", "residual_force_N", "energy_J", "branch")
#: columns derived from the stress and the protocol's axis, written for readers of the CSV
#: (``rve fit --stress axial``) and recomputed on reading
CSV_DERIVED = ("axial_stress_Pa", "lateral_ratio")
#: the header of a curve CSV (per-point statistics, if any, follow as more columns)
CSV_HEADER = CSV_COLUMNS + CSV_DERIVED
#: affine remaps of the cell: isotropic, or one axis with the two others fixed
DEFORMATIONS = ("hydrostatic", "uniaxial")
#: scalar stress measures a law can be fitted to (:meth:`CompressionCurve.stress_measure`)
STRESS_MEASURES = ("mean", "axial")
AXIS_NAMES = "xyz"


STEPS_MAX = 10_000
"""Most loading increments of a compression: each is a full FIRE relaxation of the
packing (~1 ms for two particles, seconds for thousands), so 1e4 steps is already hours
for a packing of a few thousand; it resolves the distension to ~4e-5, finer than the
relaxation tolerance moves p(alpha); the paper's curves take 40 (docs/input_bounds.md)."""


def _provenance(line: str, where: str) -> dict:
    """The JSON object of a '# provenance:' line (ValueError naming ``where``)."""
    try:
        prov = json.loads(line.split(":", 1)[1])
    except json.JSONDecodeError as exc:
        raise ValueError(f"{where}: provenance is not JSON ({exc.msg})") from None
    if not isinstance(prov, dict):
        raise ValueError(f"{where}: provenance = {type(prov).__name__}; allowed a JSON object")
    return prov


def _csv_row(line: str, header, where: str) -> list[float]:
    """The floats of one curve CSV data line: one per header column, a number each, the
    curve columns (:data:`CSV_COLUMNS`) finite (ValueError naming ``where``)."""
    cells = line.strip().split(",")
    if len(cells) != len(header):
        raise ValueError(f"{where}: {len(cells)} values; allowed {len(header)} (one per "
                         "header column)")
    row = []
    for k, (name, cell) in enumerate(zip(header, cells, strict=True)):
        try:
            v = float(cell)
        except ValueError:
            raise ValueError(f"{where}: {name} = {cell.strip()!r} is not a number") from None
        if k < len(CSV_COLUMNS) and not math.isfinite(v):
            raise ValueError(f"{where}: {name} = {v} is out of range; allowed finite")
        row.append(v)
    return row


@dataclass(frozen=True)
class CompressionProtocol:
    """How to compress: alpha0 -> alpha_min in ``steps`` affine remaps (+ optional unload).

    alpha_min : final distension (> 0; may be below 1, overlapping solid volume)
    steps : number of loading increments (>= 1)
    unload : also unload, in steps of the same size, until the pressure reaches zero
    force_tol_rel : relaxation stops when max_i |f_i| <= tol * mean |f_contact|
    max_iter : FIRE iterations allowed per step (non-convergence is reported)
    deformation : "hydrostatic" (isotropic remap, the default) or "uniaxial" (the edge
        ``axis`` shortened, the two others fixed: uniaxial strain, die compaction)
    axis : 0, 1, 2 (x, y, z): the compressed axis of the uniaxial protocol
    unload_refine : the unloading step is the loading step / unload_refine (integer
        >= 1; a plastic contact recovers over a small fraction of its overlap, so the
        start of the unloading and its zero-pressure point need finer steps)
    alpha_start : None (default: ``steps`` equal steps from alpha0) or a distension
        below alpha0: the curve is alpha0 (the packing as given), then alpha_start,
        ..., alpha_min in ``steps`` equal steps (skips the floppy range of a packing
        made overlap-free at alpha0, micro/growth.py, whose relaxation is slow and whose
        pressure is ~0 until it jams; unloading steps are then (alpha_start -
        alpha_min) / steps)
    solver : the relaxation of each point: "fire" (FIRE, micro/relax.py: the default,
        every law) or "newton" (trust-region Newton on the contact Hessian with FIRE as
        its fallback, micro/newton.py: laws without history, our backend only;
        docs/model/newton.md)
    """

    alpha_min: float = 1.0
    steps: int = 40
    unload: bool = False
    force_tol_rel: float = 1e-6
    max_iter: int = 100_000
    deformation: str = "hydrostatic"
    axis: int = 0
    unload_refine: int = 1
    solver: str = "fire"
    alpha_start: float | None = None

    def __post_init__(self) -> None:
        from micro.relax import SOLVERS

        if self.solver not in SOLVERS:
            raise ValueError(f"solver = {self.solver!r} is out of range; allowed "
                             f"{', '.join(SOLVERS)}")
        r = self.unload_refine
        if isinstance(r, bool) or int(r) != r or int(r) < 1:
            raise ValueError(f"unload_refine = {r!r} is out of range; allowed integer >= 1")
        object.__setattr__(self, "unload_refine", int(r))
        if self.deformation not in DEFORMATIONS:
            raise ValueError(f"deformation = {self.deformation!r} is out of range; allowed "
                             f"{', '.join(DEFORMATIONS)}")
        if isinstance(self.axis, bool) or self.axis not in (0, 1, 2):
            raise ValueError(f"axis = {self.axis!r} is out of range; allowed 0, 1, 2 (x, y, z)")
        a = float(self.alpha_min)
        if not (math.isfinite(a) and a > 0.0):
            raise ValueError(f"alpha_min = {self.alpha_min} is out of range; allowed > 0")
        if int(self.steps) != self.steps or not 1 <= int(self.steps) <= STEPS_MAX:
            raise ValueError(f"steps = {self.steps} is out of range; allowed an integer "
                             f"1 <= steps <= {STEPS_MAX}")
        t = float(self.force_tol_rel)
        if not (math.isfinite(t) and 0.0 < t < 1.0):
            raise ValueError(f"force_tol_rel = {self.force_tol_rel} is out of range; "
                             "allowed 0 < tol < 1")
        if int(self.max_iter) != self.max_iter or int(self.max_iter) < 1:
            raise ValueError(f"max_iter = {self.max_iter} is out of range; allowed integer >= 1")
        object.__setattr__(self, "alpha_min", a)
        object.__setattr__(self, "steps", int(self.steps))
        object.__setattr__(self, "unload", bool(self.unload))
        object.__setattr__(self, "force_tol_rel", t)
        object.__setattr__(self, "max_iter", int(self.max_iter))
        if self.alpha_start is not None:
            b = self.alpha_start
            if isinstance(b, bool) or not isinstance(b, int | float) or not (
                    math.isfinite(b) and b > a):
                raise ValueError(f"alpha_start = {b!r} is out of range; allowed above "
                                 f"alpha_min = {a} (and below the packing's alpha0)")
            object.__setattr__(self, "alpha_start", float(b))

    def alphas(self, alpha0: float) -> np.ndarray:
        """Loading targets alpha0 (included), ..., alpha_min: steps + 1 values (steps + 2
        with alpha_start: alpha0, then alpha_start ... alpha_min)."""
        if not (self.alpha_min < alpha0):
            why = (" (alpha0 = cell volume / sphere volume <= 1: the spheres hold more "
                   "volume than the cell; check the packing's radii and cell)"
                   if alpha0 <= 1.0 else "")
            raise ValueError(f"alpha_min = {self.alpha_min} is out of range; allowed below "
                             f"the packing's alpha0 = {alpha0:.6g}{why}")
        if self.alpha_start is None:
            return np.linspace(alpha0, self.alpha_min, self.steps + 1)
        if not (self.alpha_start < alpha0):
            raise ValueError(f"alpha_start = {self.alpha_start} is out of range; allowed "
                             f"below the packing's alpha0 = {alpha0:.6g}")
        return np.concatenate([[alpha0], np.linspace(self.alpha_start, self.alpha_min,
                                                     self.steps + 1)])

    def unload_alphas(self, alpha0: float) -> np.ndarray:
        """Unloading targets beyond alpha_min: steps of (alpha0 - alpha_min) / (steps x
        unload_refine), at most 10 x steps x unload_refine of them (the drivers stop at
        the first p <= 0)."""
        n = 10 * self.steps * self.unload_refine
        top = alpha0 if self.alpha_start is None else self.alpha_start
        d = (top - self.alpha_min) / (self.steps * self.unload_refine)
        return self.alpha_min + d * np.arange(1, n + 1)

    def stretch(self, alpha0: float, alpha) -> np.ndarray:
        """Cell stretches (k, 3) from alpha0 to each alpha (k,): (alpha/alpha0)^(1/3) on
        every axis (hydrostatic) or alpha/alpha0 on ``axis`` and 1 elsewhere (uniaxial)."""
        r = np.atleast_1d(np.asarray(alpha, dtype=np.float64)) / float(alpha0)
        if self.deformation == "hydrostatic":
            return np.repeat((r ** (1.0 / 3.0))[:, None], 3, axis=1)
        out = np.ones((r.shape[0], 3))
        out[:, self.axis] = r
        return out

    def remap(self, packing, alpha: float):
        """``packing`` affinely remapped to distension ``alpha`` by this deformation."""
        if self.deformation == "hydrostatic":
            return packing.scaled_to_alpha(alpha)
        return packing.scaled_along(self.axis, alpha)

    def describe(self) -> str:
        """One line for file headers: the deformation (and axis)."""
        if self.deformation == "hydrostatic":
            return "hydrostatic (isotropic affine remap)"
        return (f"uniaxial strain along {AXIS_NAMES[self.axis]} (die compaction: the "
                f"{AXIS_NAMES[self.axis]} edge shortened, the other two edges fixed)")

    def as_dict(self) -> dict:
        """JSON-able record of the protocol (curve provenance)."""
        return {"alpha_min": self.alpha_min, "steps": self.steps, "unload": self.unload,
                "force_tol_rel": self.force_tol_rel, "max_iter": self.max_iter,
                "deformation": self.deformation, "axis": self.axis,
                "unload_refine": self.unload_refine, "solver": self.solver,
                "alpha_start": self.alpha_start}


def _ro(a, dtype=np.float64, shape=None) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(a, dtype=dtype))
    if shape is not None:
        a = a.reshape(shape)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class CompressionCurve:
    """A p(alpha) curve with the full virial stress (SI units).

    alpha (k,), pressure (k,) [Pa] = -tr(sigma)/3 (positive in compression),
    stress (k, 6) [Pa] Voigt (xx, yy, zz, yz, xz, xy) of sigma = (1/V) sum f_ij (x) r_ij,
    coordination (k,) mean contacts per particle, residual_force (k,) max |f_i| [N] after
    relaxation, energy (k,) contact energy [J] (for a law with history: the work done on
    the contacts, docs/model/contact.md), branch (k,) int64 0 load, 1 unload,
    provenance: JSON-able dict (packing, law, protocol, backend, convergence, timing),
    stats: per-point packing statistics, name -> array with first dimension k
    (:mod:`micro.stats`; empty unless asked for).
    """

    alpha: np.ndarray
    pressure: np.ndarray
    stress: np.ndarray
    coordination: np.ndarray
    residual_force: np.ndarray
    energy: np.ndarray
    branch: np.ndarray
    provenance: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        a = _ro(self.alpha).reshape(-1)
        k = a.shape[0]
        object.__setattr__(self, "alpha", a)
        for name in ("pressure", "coordination", "residual_force", "energy"):
            v = _ro(getattr(self, name)).reshape(-1)
            if v.shape != (k,):
                raise ValueError(f"{name} has shape {v.shape}; allowed ({k},) like alpha")
            object.__setattr__(self, name, v)
        s = _ro(self.stress)
        if s.shape != (k, 6):
            raise ValueError(f"stress has shape {s.shape}; allowed ({k}, 6) Voigt")
        object.__setattr__(self, "stress", s)
        b = _ro(self.branch, np.int64).reshape(-1)
        if b.shape != (k,) or np.any((b != 0) & (b != 1)):
            raise ValueError("branch must hold one 0 (load) or 1 (unload) per point")
        object.__setattr__(self, "branch", b)
        object.__setattr__(self, "provenance", dict(self.provenance))
        stats = {}
        for name, v in dict(self.stats).items():
            v = _ro(v)
            if v.ndim < 1 or v.shape[0] != k:
                raise ValueError(f"stats[{name!r}] has shape {v.shape}; allowed first "
                                 f"dimension {k} (one row per point)")
            stats[str(name)] = v
        object.__setattr__(self, "stats", stats)

    def __len__(self) -> int:
        return int(self.alpha.shape[0])

    # ------------------------------------------------------------------ protocol, stresses
    @property
    def deformation(self) -> str:
        """"hydrostatic" or "uniaxial", from the provenance (hydrostatic if not recorded)."""
        prot = self.provenance.get("protocol") or {}
        return str(prot.get("deformation", "hydrostatic"))

    @property
    def axis(self) -> int:
        """The compressed axis (0, 1, 2) of a uniaxial curve (0 if not recorded)."""
        prot = self.provenance.get("protocol") or {}
        return int(prot.get("axis", 0))

    def axial_stress(self) -> np.ndarray:
        """-sigma_aa along the compressed axis [Pa], positive in compression (k,)."""
        return -self.stress[:, self.axis].copy()

    def lateral_stress(self) -> np.ndarray:
        """Mean of -sigma over the two other normal components [Pa] (k,)."""
        lat = [c for c in range(3) if c != self.axis]
        return -0.5 * (self.stress[:, lat[0]] + self.stress[:, lat[1]])

    def lateral_ratio(self) -> np.ndarray:
        """sigma_lateral / sigma_axial (k,); NaN where the axial stress is 0 (no load)."""
        ax = self.axial_stress()
        out = np.full(len(self), np.nan)
        ok = ax != 0.0
        out[ok] = self.lateral_stress()[ok] / ax[ok]
        return out

    def stress_measure(self, measure: str = "mean") -> np.ndarray:
        """The scalar stress a law is fitted to [Pa]: "mean" = pressure -tr(sigma)/3,
        "axial" = :meth:`axial_stress` (a uniaxial curve drives a uniaxial-strain solver)."""
        if measure == "mean":
            return self.pressure.copy()
        if measure == "axial":
            return self.axial_stress()
        raise ValueError(f"measure = {measure!r} is out of range; allowed "
                         f"{', '.join(STRESS_MEASURES)}")

    def loading(self) -> CompressionCurve:
        """The loading branch only."""
        return self._select(self.branch == 0)

    def unloading(self) -> CompressionCurve:
        """The unloading branch only."""
        return self._select(self.branch == 1)

    def _select(self, mask) -> CompressionCurve:
        return CompressionCurve(self.alpha[mask], self.pressure[mask], self.stress[mask],
                                self.coordination[mask], self.residual_force[mask],
                                self.energy[mask], self.branch[mask], self.provenance,
                                {n: v[mask] for n, v in self.stats.items()})

    def as_table(self) -> np.ndarray:
        """(k, 12) float64 in the column order :data:`CSV_COLUMNS`."""
        return np.column_stack([self.alpha, self.pressure, self.stress, self.coordination,
                                self.residual_force, self.energy,
                                self.branch.astype(np.float64)])

    def _scalar_stats(self) -> list[str]:
        return [n for n, v in self.stats.items() if v.ndim == 1]

    # ------------------------------------------------------------------ CSV
    def to_csv(self, path: str | Path) -> None:
        """CSV: '#' comment lines (the protocol; one '# provenance: {json}'), the header
        row :data:`CSV_HEADER` (+ the scalar per-point statistics), one row a point.

        Written to ``.<name>.<pid>.tmp`` beside ``path`` and renamed onto it when
        complete: an error or a kill mid-write leaves the previous file intact."""
        path = Path(path)
        extra = self._scalar_stats()
        prot = self.provenance.get("protocol") or {}
        desc = CompressionProtocol(**{k: prot[k] for k in ("deformation", "axis")
                                      if k in prot}).describe()
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            self._write_csv(tmp, extra, desc)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)

    def _write_csv(self, path: Path, extra, desc: str) -> None:
        with path.open("w", newline="") as fh:
            fh.write("# micro-rve compression curve; SI units; pressure = -tr(sigma)/3, "
                     "positive in compression; stress Voigt xx,yy,zz,yz,xz,xy; "
                     "axial_stress = -sigma along the protocol's axis, lateral_ratio = "
                     "sigma_lateral / sigma_axial\n")
            fh.write(f"# protocol: {desc}\n")
            fh.write(f"# provenance: {json.dumps(self.provenance, default=str)}\n")
            w = csv.writer(fh)
            w.writerow(CSV_HEADER + tuple(extra))
            ax, lr = self.axial_stress(), self.lateral_ratio()
            for i, row in enumerate(self.as_table()):
                w.writerow([repr(float(v)) for v in row[:-1]] + [str(int(row[-1]))]
                           + [repr(float(ax[i])), repr(float(lr[i]))]
                           + [repr(float(self.stats[n][i])) for n in extra])

    @classmethod
    def read_csv(cls, path: str | Path) -> CompressionCurve:
        """Read what :meth:`to_csv` wrote (also files of the 12-column header before the
        derived columns existed); extra columns become ``stats``."""
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"curve file {path} does not exist")
        prov: dict = {}
        rows = []
        header = None
        with path.open() as fh:
            for lineno, line in enumerate(fh, start=1):
                if line.startswith("#"):
                    if line.startswith("# provenance:"):
                        prov = _provenance(line, f"{path}, line {lineno}")
                    continue
                if header is None:
                    header = tuple(c.strip() for c in line.strip().split(","))
                    if header[:len(CSV_COLUMNS)] != CSV_COLUMNS:
                        raise ValueError(f"{path} header {header} does not start with the "
                                         f"curve columns {CSV_COLUMNS}")
                    continue
                if line.strip():
                    rows.append(_csv_row(line, header, f"{path}, line {lineno}"))
        if header is None:
            raise ValueError(f"{path} has no header row; allowed a micro-rve curve CSV")
        t = np.array(rows, dtype=np.float64).reshape(-1, len(header))
        stats = {n: t[:, i] for i, n in enumerate(header)
                 if i >= len(CSV_COLUMNS) and n not in CSV_DERIVED}
        return cls(t[:, 0], t[:, 1], t[:, 2:8], t[:, 8], t[:, 9], t[:, 10],
                   t[:, 11].astype(np.int64), prov, stats)

    # ------------------------------------------------------------------ HDF5
    def to_hdf5(self, path: str | Path, group: str = "/") -> None:
        """HDF5: datasets alpha, pressure, stress, coordination, residual_force, energy,
        branch, axial_stress, lateral_ratio under ``group``, the statistics under
        ``group/stats``; attributes ``provenance`` (JSON), ``protocol`` and ``units``."""
        import h5py

        with h5py.File(path, "a") as f:
            g = f.require_group(group)
            derived = {"axial_stress": self.axial_stress(),
                       "lateral_ratio": self.lateral_ratio()}
            for name in ("alpha", "pressure", "stress", "coordination", "residual_force",
                         "energy", "branch", *derived):
                if name in g:
                    del g[name]
                g.create_dataset(name, data=derived[name] if name in derived
                                 else getattr(self, name))
            if "stats" in g:
                del g["stats"]
            if self.stats:
                sg = g.create_group("stats")
                for name, v in self.stats.items():
                    sg.create_dataset(name, data=v)
            prot = self.provenance.get("protocol") or {}
            g.attrs["protocol"] = CompressionProtocol(
                **{k: prot[k] for k in ("deformation", "axis") if k in prot}).describe()
            g.attrs["provenance"] = json.dumps(self.provenance, default=str)
            g.attrs["units"] = json.dumps({"alpha": "1", "pressure": "Pa", "stress": "Pa",
                                           "coordination": "1", "residual_force": "N",
                                           "energy": "J", "branch": "0 load, 1 unload",
                                           "axial_stress": "Pa", "lateral_ratio": "1",
                                           "stats": "see micro.stats"})

    @classmethod
    def read_hdf5(cls, path: str | Path, group: str = "/") -> CompressionCurve:
        import h5py

        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"curve file {path} does not exist")
        with h5py.File(path, "r") as f:
            g = f[group]
            data = {n: g[n][()] for n in ("alpha", "pressure", "stress", "coordination",
                                          "residual_force", "energy", "branch")}
            prov = json.loads(g.attrs.get("provenance", "{}"))
            stats = {n: g["stats"][n][()] for n in g["stats"]} if "stats" in g else {}
        return cls(provenance=prov, stats=stats, **data)


def _law_provenance(law) -> dict:
    d = {"law": type(law).__name__, "kind": int(law.kind)}
    for name in ("kappa", "m", "E", "nu", "k"):
        if hasattr(law, name):
            v = getattr(law, name)
            d[name] = list(v) if isinstance(v, tuple) else float(v)
    return d


def compress(packing, law, protocol: CompressionProtocol, progress=None,
             partial_path: str | Path | None = None, *, statistics: bool = False,
             frames: str | Path | None = None) -> CompressionCurve:
    """Compress ``packing`` with contact ``law`` following ``protocol`` on our numba DEM.

    Each loading step remaps the cell and centres affinely to the next alpha
    (``protocol.remap``: isotropic, or one axis for the uniaxial protocol), relaxes the
    particles (FIRE, fixed cell) to max |f_i| <= force_tol_rel * mean contact force, and
    records alpha, virial stress and pressure, coordination, residual force and energy.
    ``progress`` (optional) is called with ``(i_step, n_steps_planned, alpha, p)``.
    ``partial_path`` (optional CSV) is rewritten after every point.  On
    ``KeyboardInterrupt`` the points so far are returned with
    ``provenance["stopped_at"]`` set (and written to ``partial_path``).
    Non-converged steps are listed in ``provenance["not_converged"]``.  A law with
    history (``law.has_history``) carries the committed contact history from step to
    step (micro/history.py).  With ``protocol.unload`` the provenance gets
    ``"unloading"`` (:func:`micro.unloading.unloading_summary`: the unloading bulk
    modulus, the alpha of zero pressure and the permanent densification).
    ``statistics=True`` records per point the packing statistics of
    :func:`micro.stats.point_statistics` in ``curve.stats`` (rattler-free coordination,
    contact-force moments and histogram, fabric tensor); ``frames`` (path) writes one
    extxyz frame per point (micro/frames.py: positions, radius, residual and contact
    force, per-particle stress), replacing the file.
    """
    from micro.memory import check_packing_memory
    from micro.relax import check_initial_overlaps, check_solver, force_floor, relax

    if not isinstance(protocol, CompressionProtocol):
        raise ValueError("protocol must be a CompressionProtocol")
    check_packing_memory(packing.n, f"packing with N = {packing.n}")
    alpha0 = packing.alpha
    targets = protocol.alphas(alpha0)
    check_initial_overlaps(packing, law)
    check_solver(protocol.solver, law)
    t0 = time.perf_counter()
    rows: list[tuple] = []
    not_conv: list[dict] = []
    prov = {
        "backend": "numba",
        "packing": {"n": packing.n, "alpha0": alpha0, "cell_m": packing.cell.tolist(),
                    "material_names": list(packing.material_names),
                    "mean_diameter_m": float(2.0 * np.mean(packing.radii))},
        "contact": _law_provenance(law),
        "protocol": protocol.as_dict(),
        "sign": "pressure = -tr(sigma)/3 > 0 in compression",
    }

    stat_rows: list[dict] = []
    if frames is not None:
        Path(frames).unlink(missing_ok=True)

    def make(extra=None) -> CompressionCurve:
        p = dict(prov)
        p["not_converged"] = list(not_conv)
        p["wall_time_s"] = time.perf_counter() - t0
        if extra:
            p.update(extra)
        if rows:
            t = np.array([r[:-1] for r in rows], dtype=np.float64)
            br = np.array([r[-1] for r in rows], dtype=np.int64)
        else:
            t = np.zeros((0, 11))
            br = np.zeros(0, np.int64)
        stats = {}
        if stat_rows and len(stat_rows) == len(rows):
            stats = {name: np.array([r[name] for r in stat_rows]) for name in stat_rows[0]}
            from micro.stats import FORCE_PDF_EDGES

            stats["force_pdf_edges"] = np.repeat(FORCE_PDF_EDGES[None, :], len(rows), axis=0)
        return CompressionCurve(t[:, 0], t[:, 1], t[:, 2:8], t[:, 8], t[:, 9], t[:, 10], br, p,
                                stats)

    planned = len(targets) + (protocol.steps * protocol.unload_refine if protocol.unload else 0)
    current = packing
    i_step = 0

    f_scale = [0.0]  # largest mean contact force met so far [N]
    floor = force_floor(law, packing.radii, protocol.force_tol_rel)
    history = [None]  # committed contact history (laws with history), step to step

    def record(pk, branch):
        nonlocal current, i_step
        res = relax(pk, law, force_tol_rel=protocol.force_tol_rel,
                    max_iter=protocol.max_iter, raise_on_fail=False,
                    force_tol_abs=max(floor, protocol.force_tol_rel * 1e-3 * f_scale[0]),
                    history=history[0], solver=protocol.solver)
        history[0] = res.history
        f_scale[0] = max(f_scale[0], res.mean_contact_force)
        current = res.packing
        if not res.converged:
            not_conv.append({"step": i_step, "alpha": float(pk.alpha),
                             "iterations": res.iterations,
                             "residual_force_N": res.max_force})
        s = res.stress
        p = -(s[0] + s[1] + s[2]) / 3.0
        if not all(math.isfinite(v) for v in (*s, res.energy, res.max_force)):
            raise FloatingPointError(f"non-finite stress/energy at step {i_step}, "
                                     f"alpha = {pk.alpha}")
        rows.append((pk.alpha, p, *s, res.coordination, res.max_force, res.energy, branch))
        if statistics or frames is not None:
            from micro.stats import point_statistics

            scalars, per_particle = point_statistics(res.packing, law, res.history)
            if statistics:
                stat_rows.append(scalars)
            if frames is not None:
                from micro.frames import write_frame

                write_frame(frames, res.packing, per_particle,
                            {"step": i_step, "alpha": float(pk.alpha), "pressure_Pa": float(p),
                             "branch": int(branch)})
        i_step += 1
        if partial_path is not None:
            make({"partial": True}).to_csv(partial_path)
        if progress is not None:
            progress(i_step - 1, planned, float(pk.alpha), float(p))
        return p

    zero = None  # (alpha_lo, alpha_hi) refined around the first zero of the unloading p
    try:
        for a in targets:
            record(protocol.remap(current, float(a)) if i_step else current, 0)
        if protocol.unload:
            p_max = max(r[1] for r in rows)
            for a in protocol.unload_alphas(alpha0):
                before = (current, history[0])
                p = record(protocol.remap(current, float(a)), 1)
                if p <= 1e-9 * p_max:
                    zero = _refine_zero(before, float(a), protocol, law, relax,
                                        1e-9 * p_max, max(floor, protocol.force_tol_rel
                                                          * 1e-3 * f_scale[0]))
                    break
    except KeyboardInterrupt:
        # step = number of points recorded = index of the step that did not finish
        curve = make({"stopped_at": {"step": i_step, "last_alpha": float(current.alpha)},
                      "interrupted": True})
        if partial_path is not None:
            curve.to_csv(partial_path)
        return curve
    curve = make()
    if protocol.unload and np.any(curve.branch == 1):
        from micro.unloading import unloading_summary

        curve = make({"unloading": unloading_summary(curve, alpha0, zero)})
    return curve


def _refine_zero(before, alpha_hi, protocol, law, relax, p_zero, force_tol_abs):
    """(alpha_lo, alpha_hi): bisection of the first unloading zero of p between the last
    point with p > p_zero (state ``before`` = (packing, history)) and ``alpha_hi``, each
    trial relaxed from the last positive state with its history, to a width of 1e-4
    unloading steps (not recorded as curve points)."""
    state, hist = before
    lo, hi = float(state.alpha), alpha_hi
    width = 1e-4 * (hi - lo)
    for _ in range(40):
        if hi - lo <= width:
            break
        mid = 0.5 * (lo + hi)
        res = relax(protocol.remap(state, mid), law, force_tol_rel=protocol.force_tol_rel,
                    max_iter=protocol.max_iter, raise_on_fail=False,
                    force_tol_abs=force_tol_abs, history=hist, solver=protocol.solver)
        if res.pressure > p_zero:
            lo, state, hist = mid, res.packing, res.history
        else:
            hi = mid
    return lo, hi
