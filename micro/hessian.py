"""Numba kernels of the contact Hessian: forces + per-contact stiffness, H v, sparse H.

The elastic contact energy of a packing is E(x) = sum_c U(delta_c), a sum of central
pair potentials of the overlap delta = R_i + R_j - r, r = |x_j - x_i + s| (s the image
shift of the pair list, :func:`micro.kernels.build_pairs`).  With n = r_vec / r,
F = dU/d delta >= 0 the contact force and k = dF/d delta its stiffness, the second
derivative of U with respect to the relative position r_vec is the 3x3 block
(docs/model/newton.md, Eq. N3)

    K = k n n^T - (F / r) (I - n n^T),

and the Hessian of E has the blocks H_ii += K, H_jj += K, H_ij = H_ji -= K per contact.
So a contact is stored as (i, j, n, k, t = F/r) and

    (H v)_i -= K (v_j - v_i),   (H v)_j += K (v_j - v_i)

with K u = (k + t) n (n . u) - t u: one pass over the contacts, linear in N
(:func:`hessian_vector`).  :func:`hessian_blocks` assembles H (or its positive
semi-definite normal part, t = 0, for preconditioners) in block sparse row form.

Laws (``kind``, ``params`` as in micro/contact.py, F = A_ij g):
similarity F = A D*^2 x^p (x = delta/D*, p = 1 + 1/(2m)), k = p F/delta,
U = F delta/(p + 1); Hertz F = A sqrt(R*) delta^1.5, k = 1.5 F/delta, U = 0.4 F delta;
linear F = A delta, k = A, U = F delta/2.  Unlike :func:`micro.kernels.pair_forces`
there is no power cache: one ``pow`` per contact and evaluation.

Containers (numba accepts these namedtuples of arrays; one signature each):
``Particles(positions, radii, cell, material)``, ``ContactLaw(kind, params)``,
``PairList(i, j, shift, count)`` and ``Contacts(i, j, normal, stiffness, tension,
count)``, ``count`` an int64 array of one element.  NumPy twins:
micro/hessian_reference.py.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from micro.jit import inline_kernel, kernel
from micro.kernels import (
    CONTACT_EPS,
    INFO_CONTACTS,
    INFO_ENERGY,
    INFO_MAX_SECANT,
    INFO_MAX_STIFF,
    INFO_OVERRANGE,
    INFO_SUM_FORCE,
    KIND_HERTZ,
    KIND_SIMILARITY,
)

__all__ = ["Particles", "ContactLaw", "PairList", "Contacts", "elastic_pair",
           "elastic_contacts", "hessian_vector", "hessian_blocks", "empty_contacts",
           "hessian_matrix", "particles_of", "law_of", "evaluate_contacts",
           "hessian_block_diagonal", "block_solve"]

Particles = namedtuple("Particles", "positions radii cell material")
ContactLaw = namedtuple("ContactLaw", "kind params")
PairList = namedtuple("PairList", "i j shift count")
Contacts = namedtuple("Contacts", "i j normal stiffness tension count")


def empty_contacts(capacity: int) -> Contacts:
    """Contacts arrays for up to ``capacity`` contacts (one per listed pair at most)."""
    cap = max(int(capacity), 1)
    return Contacts(np.zeros(cap, np.int64), np.zeros(cap, np.int64), np.zeros((cap, 3)),
                    np.zeros(cap), np.zeros(cap), np.zeros(1, np.int64))


@inline_kernel
def elastic_pair(kind, params, delta, R_i, R_j, mat_i, mat_j):
    """(F [N], U [J], k = dF/d delta [N/m]) of one contact of overlap delta > 0 [m]."""
    n = int(params[1])
    A = params[2 + mat_i * n + mat_j]
    if kind == KIND_SIMILARITY:
        p = 1.0 + 0.5 / params[0]
        Ds = 2.0 * R_i * R_j / (R_i + R_j)
        F = A * Ds * Ds * (delta / Ds) ** p
        return F, F * delta / (p + 1.0), p * F / delta
    if kind == KIND_HERTZ:
        Rs = R_i * R_j / (R_i + R_j)
        F = A * math.sqrt(Rs * delta) * delta
        return F, 0.4 * F * delta, 1.5 * F / delta
    F = A * delta
    return F, 0.5 * F * delta, A


@kernel
def elastic_contacts(particles, law, pairs, contacts, forces, stress, info):
    """Forces [N], virial stress [Pa], totals and the contact list of the Hessian.

    Same ``forces``, ``stress`` (Voigt xx, yy, zz, yz, xz, xy of
    sigma = (1/V) sum f_ij (x) r_ij) and ``info`` layout as
    :func:`micro.kernels.pair_forces`, over the first ``pairs.count[0]`` listed pairs
    (a list with a skin no particle has moved half of since its build).  Every pair in
    contact (overlap above CONTACT_EPS (R_i + R_j)) is stored in ``contacts`` (i, j,
    unit normal n = r_vec/r from i to j, k = dF/d delta [N/m], t = F/r [N/m]); its
    number goes to ``contacts.count[0]`` and is returned.
    """
    pos = particles.positions
    radii = particles.radii
    cell = particles.cell
    mat = particles.material
    kind = law.kind
    params = law.params
    forces[:, :] = 0.0
    s_xx = 0.0
    s_yy = 0.0
    s_zz = 0.0
    s_yz = 0.0
    s_xz = 0.0
    s_xy = 0.0
    energy = 0.0
    nc = 0
    overrange = 0
    max_secant = 0.0
    sum_force = 0.0
    max_stiff = 0.0
    for k in range(pairs.count[0]):
        i = pairs.i[k]
        j = pairs.j[k]
        dx = pos[j, 0] - pos[i, 0] + pairs.shift[k, 0]
        dy = pos[j, 1] - pos[i, 1] + pairs.shift[k, 1]
        dz = pos[j, 2] - pos[i, 2] + pairs.shift[k, 2]
        d = radii[i] + radii[j]
        r2 = dx * dx + dy * dy + dz * dz
        if r2 >= d * d:
            continue
        r = math.sqrt(r2)
        delta = d - r
        if delta <= CONTACT_EPS * d:
            continue
        F, U, kc = elastic_pair(kind, params, delta, radii[i], radii[j], mat[i], mat[j])
        inv_r = 1.0 / r
        nx = dx * inv_r
        ny = dy * inv_r
        nz = dz * inv_r
        fx = -F * nx
        fy = -F * ny
        fz = -F * nz
        forces[i, 0] += fx
        forces[i, 1] += fy
        forces[i, 2] += fz
        forces[j, 0] -= fx
        forces[j, 1] -= fy
        forces[j, 2] -= fz
        s_xx += fx * dx
        s_yy += fy * dy
        s_zz += fz * dz
        s_yz += fy * dz
        s_xz += fx * dz
        s_xy += fx * dy
        energy += U
        contacts.i[nc] = i
        contacts.j[nc] = j
        contacts.normal[nc, 0] = nx
        contacts.normal[nc, 1] = ny
        contacts.normal[nc, 2] = nz
        contacts.stiffness[nc] = kc
        contacts.tension[nc] = F * inv_r
        nc += 1
        if delta > min(radii[i], radii[j]):
            overrange += 1
        max_secant = max(max_secant, F / delta)
        max_stiff = max(max_stiff, kc)
        sum_force += F
    contacts.count[0] = nc
    inv_vol = 1.0 / (cell[0] * cell[1] * cell[2])
    stress[0] = s_xx * inv_vol
    stress[1] = s_yy * inv_vol
    stress[2] = s_zz * inv_vol
    stress[3] = s_yz * inv_vol
    stress[4] = s_xz * inv_vol
    stress[5] = s_xy * inv_vol
    info[:] = 0.0
    info[INFO_ENERGY] = energy
    info[INFO_CONTACTS] = nc
    info[INFO_OVERRANGE] = overrange
    info[INFO_MAX_SECANT] = max_secant
    info[INFO_SUM_FORCE] = sum_force
    info[INFO_MAX_STIFF] = max_stiff
    return nc


@kernel
def hessian_vector(contacts, v, out):
    """out = H v [N] for displacements v (N, 3) [m]: Eq. N5 of docs/model/newton.md.

    Per contact c = (i, j): u = v_j - v_i, w = K u = (k + t) n (n . u) - t u,
    out_i -= w, out_j += w.  One pass over the contacts (no allocation).
    """
    out[:, :] = 0.0
    for c in range(contacts.count[0]):
        i = contacts.i[c]
        j = contacts.j[c]
        nx = contacts.normal[c, 0]
        ny = contacts.normal[c, 1]
        nz = contacts.normal[c, 2]
        kc = contacts.stiffness[c]
        t = contacts.tension[c]
        ux = v[j, 0] - v[i, 0]
        uy = v[j, 1] - v[i, 1]
        uz = v[j, 2] - v[i, 2]
        a = (kc + t) * (nx * ux + ny * uy + nz * uz)
        wx = a * nx - t * ux
        wy = a * ny - t * uy
        wz = a * nz - t * uz
        out[i, 0] -= wx
        out[i, 1] -= wy
        out[i, 2] -= wz
        out[j, 0] += wx
        out[j, 1] += wy
        out[j, 2] += wz


@kernel
def _block_counts(contacts, n, indptr):
    """indptr of the block rows: one diagonal block + one block per contact end."""
    indptr[:] = 0
    for i in range(n):
        indptr[i + 1] = 1
    for c in range(contacts.count[0]):
        i = contacts.i[c]
        j = contacts.j[c]
        if i != j:
            indptr[i + 1] += 1
            indptr[j + 1] += 1
    for i in range(n):
        indptr[i + 1] += indptr[i]


@kernel
def hessian_blocks(contacts, n, tangential, indptr, indices, data):
    """Block sparse row form of H (3x3 blocks): fills indptr (n+1,), indices, data.

    Row i holds its diagonal block first, then one block -K per contact of i (column
    indices unsorted; a pair listed through two periodic images gives two blocks of the
    same column, to be summed).  ``tangential`` scales the -t (I - n n^T) term: 1.0
    gives H, 0.0 the normal stiffness sum k n n^T, -1.0 the absolute blocks
    k n n^T + t (I - n n^T) (the last two positive semi-definite: preconditioners).  Self-image contacts (i = j) contribute nothing
    (K + K - K - K).  Sizes: indptr from :func:`_block_counts`; returns the block count.
    """
    _block_counts(contacts, n, indptr)
    fill = indptr[:-1].copy()
    for i in range(n):
        indices[fill[i]] = i
        data[fill[i], :, :] = 0.0
        fill[i] += 1
    for c in range(contacts.count[0]):
        i = contacts.i[c]
        j = contacts.j[c]
        if i == j:
            continue
        kc = contacts.stiffness[c]
        t = contacts.tension[c] * tangential
        bi = fill[i]
        bj = fill[j]
        fill[i] += 1
        fill[j] += 1
        indices[bi] = j
        indices[bj] = i
        di = indptr[i]
        dj = indptr[j]
        for a in range(3):
            na = contacts.normal[c, a]
            for b in range(3):
                kab = (kc + t) * na * contacts.normal[c, b]
                if a == b:
                    kab -= t
                data[bi, a, b] = -kab
                data[bj, a, b] = -kab
                data[di, a, b] += kab
                data[dj, a, b] += kab
    return indptr[n]


def hessian_matrix(contacts: Contacts, n: int, tangential: float = 1.0):
    """H (3n x 3n, scipy.sparse.bsr_matrix with 3x3 blocks, canonical) of a contact list.

    ``tangential`` scales the -t (I - n n^T) term of every block: 1 (or True) gives H,
    0 (False) the normal stiffness sum_c k n n^T, -1 the absolute blocks
    |K| = k n n^T + t (I - n n^T) (both positive semi-definite).  Sorted, duplicates
    summed.
    """
    import scipy.sparse as sp

    nc = int(contacts.count[0])
    indptr = np.zeros(n + 1, np.int64)
    cap = n + 2 * nc
    indices = np.zeros(cap, np.int64)
    data = np.zeros((cap, 3, 3))
    nb = hessian_blocks(contacts, int(n), float(tangential), indptr, indices, data)
    H = sp.bsr_matrix((data[:nb], indices[:nb], indptr), shape=(3 * n, 3 * n))
    H.sum_duplicates()  # also sorts the column indices
    return H


def particles_of(packing, positions=None) -> Particles:
    """Particles container of a packing (``positions`` (N,3) [m] replaces its centres)."""
    pos = np.ascontiguousarray(packing.positions if positions is None else positions,
                               dtype=np.float64)
    return Particles(pos, packing.radii, packing.cell, packing.material)


def law_of(law) -> ContactLaw:
    """ContactLaw container (kind, params) of a micro.contact law."""
    return ContactLaw(int(law.kind), np.ascontiguousarray(law.params, dtype=np.float64))


def evaluate_contacts(packing, law, positions=None):
    """(contacts, forces (N,3) [N], stress (6,) [Pa], info) at the packing's centres (or
    ``positions``), with a pair list built without skin: a one-off evaluation."""
    from micro.kernels import INFO_SIZE, pair_list

    parts = particles_of(packing, positions)
    pi, pj, sh, npairs = pair_list(parts.positions, parts.radii, parts.cell, 0.0)[:4]
    pairs = PairList(pi, pj, sh, np.array([npairs], np.int64))
    contacts = empty_contacts(npairs)
    forces = np.zeros((packing.n, 3))
    stress = np.zeros(6)
    info = np.zeros(INFO_SIZE)
    elastic_contacts(parts, law_of(law), pairs, contacts, forces, stress, info)
    return contacts, forces, stress, info


@kernel
def hessian_block_diagonal(contacts, tangential, out):
    """The 3x3 diagonal blocks H_ii = sum_{c at i} K_c (n, 3, 3) [N/m] into ``out``.

    ``tangential`` as in :func:`hessian_blocks` (0.0: the normal stiffness
    sum k n n^T, positive semi-definite); self-image contacts contribute nothing.
    """
    out[:, :, :] = 0.0
    for c in range(contacts.count[0]):
        i = contacts.i[c]
        j = contacts.j[c]
        if i == j:
            continue
        kc = contacts.stiffness[c]
        t = contacts.tension[c] * tangential
        for a in range(3):
            na = contacts.normal[c, a]
            for b in range(3):
                kab = (kc + t) * na * contacts.normal[c, b]
                if a == b:
                    kab -= t
                out[i, a, b] += kab
                out[j, a, b] += kab


@kernel
def block_solve(blocks_inv, r, out):
    """out_i = B_i r_i for (n, 3, 3) blocks B (a block-Jacobi preconditioner step)."""
    for i in range(r.shape[0]):
        for a in range(3):
            out[i, a] = (blocks_inv[i, a, 0] * r[i, 0] + blocks_inv[i, a, 1] * r[i, 1]
                         + blocks_inv[i, a, 2] * r[i, 2])
