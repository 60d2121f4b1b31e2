"""Compression frames: one extended-XYZ frame per curve point (ASE and OVITO read them).

``compress(..., frames="frames.extxyz")`` (``rve compress --dump frames.extxyz``) appends,
after every recorded point, the relaxed packing with per-atom arrays

    radius [L], material, residual_force (3) [F], contact_force [F] (sum of |F_c|),
    contacts (force-carrying), rattler (0/1), particle_stress (6, Voigt xx yy zz yz xz xy) [S]

(micro/stats.py), and in the comment line the point (``step``, ``alpha``,
``pressure_Pa``, ``branch``) and the units.  ASE writes every float as ``%16.8f``, so SI
values of micron particles (1e-5 m, 1e-9 N) would lose their digits: lengths are stored
in ``length_unit_m`` (a power of ten below the mean diameter, as
:func:`micro.packing.write_extxyz`), forces in ``force_unit_N`` and stresses in
``stress_unit_Pa`` (1e-6 x the power of ten of the frame's largest value, so that the
largest has 7 digits before the point and 8 after); multiply by the unit for SI.
:func:`read_frames` does that and returns SI values.  ``ase.io.read(path, index=":")``
gives the raw frames.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = ["write_frame", "read_frames"]


def _unit(values, fallback: float) -> float:
    m = float(np.max(np.abs(values))) if np.size(values) else 0.0
    if not (m > 0.0 and math.isfinite(m)):
        return fallback
    return 10.0 ** (math.floor(math.log10(m)) - 6)


def write_frame(path, packing, per_particle: dict, point: dict, append: bool = True) -> None:
    """Append (or write) one frame: ``packing`` [SI] with the arrays of
    :func:`micro.stats.point_statistics` ``per_particle`` and the ``point`` info."""
    from ase.io import write

    length_unit = 10.0 ** math.floor(math.log10(2.0 * float(np.mean(packing.radii))))
    force_unit = _unit(per_particle["contact_force"], 1.0)
    stress_unit = _unit(per_particle["stress"], 1.0)
    scaled = packing.replace(positions=packing.positions / length_unit,
                             radii=packing.radii / length_unit, cell=packing.cell / length_unit)
    atoms = scaled.to_ase()
    atoms.set_array("residual_force", np.asarray(per_particle["force"]) / force_unit)
    atoms.set_array("contact_force", np.asarray(per_particle["contact_force"]) / force_unit)
    atoms.set_array("contacts", np.asarray(per_particle["contacts"], dtype=np.int64))
    atoms.set_array("rattler", np.asarray(per_particle["rattler"], dtype=np.int64))
    atoms.set_array("particle_stress", np.asarray(per_particle["stress"]) / stress_unit)
    for k, v in point.items():
        atoms.info[k] = v
    atoms.info["length_unit_m"] = length_unit
    atoms.info["force_unit_N"] = force_unit
    atoms.info["stress_unit_Pa"] = stress_unit
    atoms.info["units"] = ("lengths x length_unit_m; residual_force, contact_force x "
                           "force_unit_N; particle_stress (Voigt xx yy zz yz xz xy) x "
                           "stress_unit_Pa")
    write(str(path), atoms, format="extxyz", append=append)


def read_frames(path) -> list[tuple]:
    """[(packing, arrays, info)] of every frame, SI units (arrays: residual_force [N],
    contact_force [N], contacts, rattler (bool), particle_stress [Pa])."""
    from ase.io import read

    from micro.packing import from_ase

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"frames file {path} does not exist")
    out = []
    for atoms in read(str(path), index=":", format="extxyz"):
        L = float(atoms.info["length_unit_m"])
        fu, su = float(atoms.info["force_unit_N"]), float(atoms.info["stress_unit_Pa"])
        pk = from_ase(atoms)
        cell = pk.cell * L
        pos = np.mod(pk.positions * L, cell)
        pk = pk.replace(positions=np.where(pos >= cell, 0.0, pos), radii=pk.radii * L,
                        cell=cell)
        arrays = {"residual_force": atoms.arrays["residual_force"] * fu,
                  "contact_force": atoms.arrays["contact_force"] * fu,
                  "contacts": atoms.arrays["contacts"].astype(np.int64),
                  "rattler": atoms.arrays["rattler"].astype(bool),
                  "particle_stress": atoms.arrays["particle_stress"] * su}
        info = {k: v for k, v in atoms.info.items()}
        if isinstance(info.get("material_names"), str):
            info["material_names"] = json.loads(info["material_names"])
        out.append((pk, arrays, info))
    return out
