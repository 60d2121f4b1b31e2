"""NumPy/Python twins of the kernels of micro/stats.py (same signatures)."""

from __future__ import annotations

import numpy as np

from micro.contact_kinds import KIND_SIMILARITY_PLASTIC
from micro.kernels import CONTACT_EPS
from micro.kernels_reference import pair_force_energy, plastic_force_work

__all__ = ["contact_table", "rattlers", "fabric_tensor", "particle_virial"]


def contact_table(positions, radii, cell, material, kind, params, pairs):
    """Same as :func:`micro.stats.contact_table`, vectorised over the list entries."""
    n = int(pairs.n_pairs)
    i, j = pairs.pair_i[:n], pairs.pair_j[:n]
    r = positions[j] - positions[i] + pairs.shift[:n]
    dist = np.sqrt(np.sum(r * r, axis=1))
    d = radii[i] + radii[j]
    delta = d - dist
    touch = delta > CONTACT_EPS * d
    i, j, r, delta = i[touch], j[touch], r[touch], delta[touch]
    if kind == KIND_SIMILARITY_PLASTIC:
        F = plastic_force_work(params, delta, pairs.history[:n, 0][touch], radii[i], radii[j],
                               material[i], material[j])[0]
    else:
        F = pair_force_energy(kind, params, delta, radii[i], radii[j], material[i],
                              material[j])[0]
    carry = F > 0.0
    return i[carry], j[carry], F[carry], r[carry]


def rattlers(n_particles, ci, cj, min_contacts):
    """Same as :func:`micro.stats.rattlers`, with sets: peel the graph."""
    alive = set(range(n_particles))
    edges = list(zip(ci.tolist(), cj.tolist(), strict=True))
    while True:
        count = dict.fromkeys(alive, 0)
        for a, b in edges:
            if a in alive and b in alive:
                count[a] += 1
                count[b] += 1
        gone = {p for p, c in count.items() if c < min_contacts}
        if not gone:
            break
        alive -= gone
    out = np.ones(n_particles, dtype=bool)
    out[list(alive)] = False
    return out


def fabric_tensor(cr):
    """Same as :func:`micro.stats.fabric_tensor`."""
    if len(cr) == 0:
        return np.zeros(6)
    nvec = cr / np.linalg.norm(cr, axis=1)[:, None]
    t = np.einsum("ci,cj->ij", nvec, nvec) / len(cr)
    return np.array([t[0, 0], t[1, 1], t[2, 2], t[1, 2], t[0, 2], t[0, 1]])


def particle_virial(n_particles, ci, cj, cf, cr):
    """Same as :func:`micro.stats.particle_virial`."""
    f = -cf[:, None] * cr / np.linalg.norm(cr, axis=1)[:, None]
    full = 0.5 * f[:, :, None] * cr[:, None, :]
    voigt = np.stack([full[:, 0, 0], full[:, 1, 1], full[:, 2, 2],
                      0.5 * (full[:, 1, 2] + full[:, 2, 1]), 0.5 * (full[:, 0, 2] + full[:, 2, 0]),
                      0.5 * (full[:, 0, 1] + full[:, 1, 0])], axis=1)
    W = np.zeros((n_particles, 6))
    np.add.at(W, ci, voigt)
    np.add.at(W, cj, voigt)
    return W
