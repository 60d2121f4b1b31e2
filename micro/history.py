"""Per-contact history (largest overlap) carried across pair-list rebuilds and steps.

A contact law with history (:class:`micro.contact.SimilarityPlasticLaw`) needs, for
every contact, the largest overlap delta_max it has reached.  The Verlet list
(:class:`micro.kernels.PairList`) is rebuilt whenever particles have moved half the
skin, and a new list is built at every compression step, so the history lives outside
any list, as a :class:`ContactHistory`: one row per contact that has ever overlapped,
keyed by the particle pair and the periodic image it is seen through.

*The key.* A list entry is (i, j, shift) with separation s = x_j - x_i + shift. Its
canonical form has i <= j (swap and negate s otherwise) and, for a particle and its own
image (i = j, s an exact lattice vector), s lexicographically positive.  The entry is
keyed by (i, j) and its *fractional* separation f = s / L (per axis).  Two images of the
same pair differ by a whole cell edge, |f - f'| >= 1 in some component, while a
relaxation moves a contact's f by far less than 1/2 between builds, and the affine
remaps of the protocols (diagonal stretches of the cell and the centres) leave f
unchanged.  So an entry of a new list matches a stored row if (i, j) agree and
max_k |f_k - f'_k| < 1/2; wrapping positions into the cell does not change s.

*When it changes.* The history is *committed* (:func:`commit_history`) only at an
equilibrium state: at the end of a relaxation, delta_max <- max(delta_max, delta) per
entry.  During the relaxation the law is evaluated with the committed history, so at
fixed history it is a function of the overlaps alone (a potential: FIRE minimises the
work function of micro.contact), and the path the minimiser takes (FIRE overshoots,
half steps back) leaves no trace.  A contact whose gap exceeds the Verlet skin at a
commit (it left the list) loses its history.

Kernels here (numba, ``micro.jit.kernel``) with NumPy twins in micro/history_reference.py.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from micro.contact_kinds import KIND_SIMILARITY_PLASTIC
from micro.jit import kernel
from micro.kernels import pair_list

__all__ = ["ContactHistory", "empty_history", "canonical_entry", "restore_history",
           "prepare_history", "commit_history", "pair_list_with_history"]

ContactHistory = namedtuple("ContactHistory", ["pair_i", "pair_j", "frac", "delta_max"])
ContactHistory.__doc__ = """Committed contact history, rows sorted by (pair_i, pair_j).

pair_i <= pair_j : int64 (k,) the particles
frac      : float64 (k, 3) canonical separation / cell edge per axis (see module doc)
delta_max : float64 (k,) [m] largest overlap reached (> 0)
"""


def empty_history() -> ContactHistory:
    """A history without contacts (a virgin packing)."""
    return ContactHistory(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)),
                          np.zeros(0))


@kernel
def canonical_entry(positions, cell, i, j, shift_k):
    """(i, j, fx, fy, fz) of a list entry in canonical form (module docstring)."""
    sx = positions[j, 0] - positions[i, 0] + shift_k[0]
    sy = positions[j, 1] - positions[i, 1] + shift_k[1]
    sz = positions[j, 2] - positions[i, 2] + shift_k[2]
    if i > j:
        i, j = j, i
        sx, sy, sz = -sx, -sy, -sz
    elif i == j:
        if sx < 0.0 or (sx == 0.0 and (sy < 0.0 or (sy == 0.0 and sz < 0.0))):
            sx, sy, sz = -sx, -sy, -sz
    return i, j, sx / cell[0], sy / cell[1], sz / cell[2]


@kernel
def restore_history(positions, cell, n_particles, pairs, history):
    """Copy the committed delta_max of every matching stored row into ``pairs.history``
    (column 0; other entries 0); returns the number of entries matched."""
    keys = history.pair_i * n_particles + history.pair_j
    matched = 0
    for k in range(pairs.n_pairs):
        pairs.history[k, 0] = 0.0
        i, j, fx, fy, fz = canonical_entry(positions, cell, pairs.pair_i[k], pairs.pair_j[k],
                                           pairs.shift[k])
        key = i * n_particles + j
        lo = np.searchsorted(keys, key)
        for h in range(lo, keys.shape[0]):
            if keys[h] != key:
                break
            if (abs(history.frac[h, 0] - fx) < 0.5 and abs(history.frac[h, 1] - fy) < 0.5
                    and abs(history.frac[h, 2] - fz) < 0.5):
                pairs.history[k, 0] = history.delta_max[h]
                matched += 1
                break
    return matched


@kernel
def prepare_history(radii, material, params, pairs):
    """Columns 1, 2 of ``pairs.history`` from column 0 (delta_max): the loading force
    F_m = A D*^2 (delta_max/D*)^p and the elastic recovery
    h = min(2 F_m / (pi a_m E*), delta_max), a_m^2 = 2 c^2 R* delta_max (params layout of
    KIND_SIMILARITY_PLASTIC: [m, n, A (n x n), E* (n x n), c^2])."""
    n_mat = int(params[1])
    p = 1.0 + 0.5 / params[0]
    c2 = params[2 + 2 * n_mat * n_mat]
    for k in range(pairs.n_pairs):
        dm = pairs.history[k, 0]
        if dm <= 0.0:
            pairs.history[k, 1] = 0.0
            pairs.history[k, 2] = 0.0
            continue
        i = pairs.pair_i[k]
        j = pairs.pair_j[k]
        mij = material[i] * n_mat + material[j]
        A = params[2 + mij]
        Es = params[2 + n_mat * n_mat + mij]
        Rs = radii[i] * radii[j] / (radii[i] + radii[j])
        Ds = 2.0 * Rs
        Fm = A * Ds * Ds * (dm / Ds) ** p
        am = math.sqrt(2.0 * c2 * Rs * dm)
        pairs.history[k, 1] = Fm
        pairs.history[k, 2] = min(2.0 * Fm / (math.pi * am * Es), dm)


@kernel
def pair_list_with_history(positions, radii, cell, material, kind, params, skin, history):
    """:func:`micro.kernels.pair_list` with the committed ``history`` restored and
    prepared on its entries if the law (``kind``, ``params``) has history
    (KIND_SIMILARITY_PLASTIC); the plain list otherwise (history zeros, unused)."""
    pairs = pair_list(positions, radii, cell, skin)
    if kind == KIND_SIMILARITY_PLASTIC:
        restore_history(positions, cell, positions.shape[0], pairs, history)
        prepare_history(radii, material, params, pairs)
    return pairs


@kernel
def commit_history(positions, radii, cell, pairs):
    """The new committed history of an equilibrium state: per list entry
    delta_max' = max(delta_max, current overlap), rows with delta_max' > 0, canonical,
    sorted by (pair_i, pair_j).  ``positions`` as the list's shifts refer to them (not
    re-wrapped since the build)."""
    n = pairs.n_pairs
    dnew = np.zeros(n)
    count = 0
    for k in range(n):
        i = pairs.pair_i[k]
        j = pairs.pair_j[k]
        dx = positions[j, 0] - positions[i, 0] + pairs.shift[k, 0]
        dy = positions[j, 1] - positions[i, 1] + pairs.shift[k, 1]
        dz = positions[j, 2] - positions[i, 2] + pairs.shift[k, 2]
        d = radii[i] + radii[j]
        delta = d - math.sqrt(dx * dx + dy * dy + dz * dz)
        dm = max(pairs.history[k, 0], delta)
        if dm > 1e-14 * d:
            dnew[k] = dm
            count += 1
    pi = np.empty(count, np.int64)
    pj = np.empty(count, np.int64)
    frac = np.empty((count, 3))
    dmax = np.empty(count)
    keys = np.empty(count, np.int64)
    c = 0
    npart = positions.shape[0]
    for k in range(n):
        if dnew[k] > 0.0:
            i, j, fx, fy, fz = canonical_entry(positions, cell, pairs.pair_i[k],
                                               pairs.pair_j[k], pairs.shift[k])
            pi[c] = i
            pj[c] = j
            frac[c, 0] = fx
            frac[c, 1] = fy
            frac[c, 2] = fz
            dmax[c] = dnew[k]
            keys[c] = i * npart + j
            c += 1
    order = np.argsort(keys, kind="mergesort")
    return ContactHistory(pi[order], pj[order], frac[order], dmax[order])


def has_history(kind: int) -> bool:
    """True for the law kinds whose force depends on a contact's history."""
    return int(kind) == KIND_SIMILARITY_PLASTIC
