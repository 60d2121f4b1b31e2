"""NumPy reference twins of micro/kernels.py (same signatures, O(N^2) over images).

Written for clarity, not speed: every pair (i < j) and every periodic image within the
largest contact distance, vectorised over pairs.  Tests compare the numba kernels
against these.
"""

from __future__ import annotations

import math

import numpy as np

from micro.contact_kinds import KIND_HERTZ, KIND_SIMILARITY, KIND_SIMILARITY_PLASTIC
from micro.kernels import (
    CONTACT_EPS,
    INFO_CONTACTS,
    INFO_ENERGY,
    INFO_MAX_SECANT,
    INFO_MAX_STIFF,
    INFO_OVERRANGE,
    INFO_SUM_FORCE,
)


def plastic_force_work(params, delta, delta_max, R_i, R_j, mat_i, mat_j):
    """Vectorised (F, W, dF/ddelta) of the similarity-plastic law from its params
    ([m, n, A (n x n), E* (n x n), c^2]) at overlaps delta > 0 with committed largest
    overlaps delta_max >= 0 (written out again, independently of micro.contact and of
    micro.kernels.mj_unloading)."""
    m, n = params[0], int(params[1])
    A = params[2:2 + n * n].reshape(n, n)[mat_i, mat_j]
    Es = params[2 + n * n:2 + 2 * n * n].reshape(n, n)[mat_i, mat_j]
    c2 = params[2 + 2 * n * n]
    p = 1.0 + 0.5 / m
    Ds = 2.0 * R_i * R_j / (R_i + R_j)
    load = delta >= delta_max
    dm = np.where(load, delta, delta_max)
    Fm = A * Ds**2 * (dm / Ds) ** p
    Wm = Fm * dm / (p + 1.0)
    am = np.sqrt(2.0 * c2 * (Ds / 2.0) * dm)
    h = np.minimum(2.0 * Fm / (np.pi * am * Es), dm)
    y = np.minimum(np.where(load, 0.0, (dm - delta) / h), 1.0)
    sq = np.sqrt(1.0 - y * y)
    F = np.where(load, Fm, Fm * (2.0 / np.pi) * (np.arccos(y) - y * sq))
    W = np.where(load, Wm,
                 Wm - Fm * (2.0 / np.pi) * h * (y * np.arccos(y) - sq + sq**3 / 3 + 2 / 3))
    k = np.where(load, p * Fm / dm, 4.0 * Fm / (np.pi * h) * sq)
    return F, W, k


def dissipated_work(params, delta_max, R_i, R_j, mat_i, mat_j):
    """Work [J] left in a fully unloaded similarity-plastic contact (vectorised)."""
    F, W, _ = plastic_force_work(params, np.zeros_like(delta_max), delta_max, R_i, R_j,
                                 mat_i, mat_j)
    return W


def pair_force_energy(kind, params, delta, R_i, R_j, mat_i, mat_j):
    """Vectorised (F, U, dF/ddelta) of contacts with overlap delta > 0 (see kernels);
    the similarity-plastic law here without history (virgin loading)."""
    n = int(params[1])
    A = params[2:2 + n * n].reshape(n, n)[mat_i, mat_j]
    Rs = R_i * R_j / (R_i + R_j)
    if kind == KIND_SIMILARITY or kind == KIND_SIMILARITY_PLASTIC:
        p = 1.0 + 0.5 / params[0]
        Ds = 2.0 * Rs
        x = delta / Ds
        return (A * Ds**2 * x**p, A * Ds**3 * x ** (p + 1.0) / (p + 1.0),
                A * p * Ds * x ** (p - 1.0))
    if kind == KIND_HERTZ:
        return (A * np.sqrt(Rs) * delta**1.5, 0.4 * A * np.sqrt(Rs) * delta**2.5,
                1.5 * A * np.sqrt(Rs * delta))
    return A * delta, 0.5 * A * delta**2, A * np.ones_like(delta)


def _add_contacts(i, j, d, radii, material, kind, params, acc_f, stress, info, dmax=None):
    """Add the contacts among candidate pairs (i, j) at separations d (k, 3) [m];
    ``dmax`` (k,) the committed largest overlaps (similarity-plastic law; None: none)."""
    r = np.sqrt(np.sum(d * d, axis=1))
    touch = radii[i] + radii[j] - r > CONTACT_EPS * (radii[i] + radii[j])
    plastic = kind == KIND_SIMILARITY_PLASTIC and dmax is not None
    if plastic:
        # candidates with history but no overlap: their dissipated work
        idle = ~touch & (dmax > 0.0)
        if np.any(idle):
            info[INFO_ENERGY] += dissipated_work(params, dmax[idle], radii[i[idle]],
                                                 radii[j[idle]], material[i[idle]],
                                                 material[j[idle]]).sum()
    if not np.any(touch):
        return
    i, j, d, r = i[touch], j[touch], d[touch], r[touch]
    delta = radii[i] + radii[j] - r
    if plastic:
        F, U, k = plastic_force_work(params, delta, dmax[touch], radii[i], radii[j],
                                     material[i], material[j])
        carry = F > 0.0
        info[INFO_ENERGY] += U[~carry].sum()
        i, j, d, r, delta, F, U, k = (a[carry] for a in (i, j, d, r, delta, F, U, k))
        if len(F) == 0:
            return
    else:
        F, U, k = pair_force_energy(kind, params, delta, radii[i], radii[j], material[i],
                                    material[j])
    nvec = d / r[:, None]
    f = -F[:, None] * nvec
    np.add.at(acc_f, i, f)
    np.add.at(acc_f, j, -f)
    full = f[:, :, None] * d[:, None, :]
    stress[0] += full[:, 0, 0].sum()
    stress[1] += full[:, 1, 1].sum()
    stress[2] += full[:, 2, 2].sum()
    stress[3] += 0.5 * (full[:, 1, 2] + full[:, 2, 1]).sum()
    stress[4] += 0.5 * (full[:, 0, 2] + full[:, 2, 0]).sum()
    stress[5] += 0.5 * (full[:, 0, 1] + full[:, 1, 0]).sum()
    info[INFO_ENERGY] += U.sum()
    info[INFO_CONTACTS] += len(F)
    info[INFO_OVERRANGE] += np.sum(delta > np.minimum(radii[i], radii[j]))
    info[INFO_MAX_SECANT] = max(info[INFO_MAX_SECANT], float(np.max(F / delta)))
    info[INFO_MAX_STIFF] = max(info[INFO_MAX_STIFF], float(np.max(k)))
    info[INFO_SUM_FORCE] += F.sum()


def contact_forces(positions, radii, cell, material, kind, params, forces, stress, info):
    """Same outputs as :func:`micro.kernels.contact_forces`, by brute force in NumPy."""
    n = positions.shape[0]
    stress[:] = 0.0
    info[:] = 0.0
    rc = 2.0 * float(np.max(radii))
    s = [int(math.ceil(rc / L)) + 1 for L in cell]
    iu, ju = np.triu_indices(n, k=0)
    base = positions[ju] - positions[iu]
    base -= cell * np.round(base / cell)
    acc_f = np.zeros((n, 3))
    for a in range(-s[0], s[0] + 1):
        for b in range(-s[1], s[1] + 1):
            for c in range(-s[2], s[2] + 1):
                shift = np.array([a, b, c], dtype=np.float64) * cell
                self_pair = iu == ju
                positive = (a > 0) or (a == 0 and (b > 0 or (b == 0 and c > 0)))
                keep = ~self_pair | positive
                _add_contacts(iu[keep], ju[keep], base[keep] + shift, radii, material, kind,
                              params, acc_f, stress, info)
    forces[:, :] = acc_f
    stress[:] /= float(np.prod(cell))


def pair_forces(positions, radii, cell, material, kind, params, pairs, forces, stress, info):
    """Same outputs as :func:`micro.kernels.pair_forces` over the list ``pairs``, in NumPy
    (vectorised over the entries; ``pairs.cache`` is neither read nor written: the law is
    evaluated with ``**`` everywhere; of ``pairs.history`` only delta_max is read)."""
    n = int(pairs.n_pairs)
    i, j = pairs.pair_i[:n], pairs.pair_j[:n]
    d = positions[j] - positions[i] + pairs.shift[:n]
    stress[:] = 0.0
    info[:] = 0.0
    acc_f = np.zeros((positions.shape[0], 3))
    _add_contacts(i, j, d, radii, material, kind, params, acc_f, stress, info,
                  np.array(pairs.history[:n, 0]))
    forces[:, :] = acc_f
    stress[:] /= float(np.prod(cell))


def coordination_number(n_contacts, n_particles):
    """Mean contacts per particle Z = 2 N_c / N."""
    return 2.0 * n_contacts / n_particles
