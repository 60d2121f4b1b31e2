"""Numba kernels of our DEM: contact law dispatch, cell list, forces, energy, virial.

Only arrays and scalars cross these functions (no Python objects), all float64/int64
contiguous.  A contact law arrives as ``(kind, params)`` (layout in micro/contact.py):
``params = [exponent, n_materials, A_00, A_01, ...]`` and F = A_ij g(delta, R_i, R_j).

Sign convention (docs/model/dem.md): sigma = (1/V) sum_contacts f_ij (x) r_ij with f_ij
the force on i from j and r_ij = x_j - x_i (minimum image / periodic image).  A repulsive
contact gives a negative (compressive) sigma, so p = -tr(sigma)/3 > 0 in compression and
p = -dU/dV under an affine volume change.

The neighbour search is rebuilt at every call (O(N), cheap next to the force loop), so
it is always valid however much the cell has shrunk.  It uses a linked-cell list with
cell edge >= the largest contact distance 2 R_max when that gives at least 3 cells per
side; otherwise it falls back to all pairs over every periodic image that can be in
contact (this also covers cells smaller than a contact distance, e.g. one BCC cell).

The NumPy twins with the same signatures are in micro/kernels_reference.py.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

KIND_SIMILARITY = 0
KIND_HERTZ = 1
KIND_LINEAR = 2

#: layout of the ``info`` output array
INFO_ENERGY = 0  # total contact energy [J]
INFO_CONTACTS = 1  # number of contacts (pairs with overlap > 0)
INFO_OVERRANGE = 2  # contacts with overlap > min(R_i, R_j) (outside every law's range)
INFO_MAX_SECANT = 3  # max F / delta over contacts [N/m]
INFO_SUM_FORCE = 4  # sum of contact force magnitudes [N]
INFO_MAX_STIFF = 5  # max dF/ddelta over contacts [N/m]
INFO_SIZE = 6

#: overlaps below CONTACT_EPS (R_i + R_j) are round-off of touching spheres, not contacts
CONTACT_EPS = 1e-14


@njit(cache=True)
def pair_force_energy(kind, params, delta, R_i, R_j, mat_i, mat_j):
    """(F [N], U [J], dF/ddelta [N/m]) of one contact with overlap delta > 0 [m].

    kind 0 similarity: F = A D*^2 (delta/D*)^p, p = 1 + 1/(2m), D* = 2 R_i R_j/(R_i+R_j)
    (paper Eq. 32); kind 1 Hertz: F = A sqrt(R*) delta^1.5; kind 2 linear: F = A delta.
    """
    n = int(params[1])
    A = params[2 + mat_i * n + mat_j]
    Rs = R_i * R_j / (R_i + R_j)
    if kind == KIND_SIMILARITY:
        p = 1.0 + 0.5 / params[0]
        Ds = 2.0 * Rs
        x = delta / Ds
        xp = x**p
        F = A * Ds * Ds * xp
        U = A * Ds * Ds * Ds * xp * x / (p + 1.0)
        k = A * p * Ds * xp / x
    elif kind == KIND_HERTZ:
        s = math.sqrt(Rs)
        sd = math.sqrt(delta)
        F = A * s * delta * sd
        U = 0.4 * A * s * delta * delta * sd
        k = 1.5 * A * s * sd
    else:
        F = A * delta
        U = 0.5 * A * delta * delta
        k = A
    return F, U, k


@njit(cache=True, inline="always")
def _add_contact(i, j, dx, dy, dz, radii, material, kind, params, forces, stress, info):
    """Add the contact of i with (an image of) j at separation (dx,dy,dz) = x_j - x_i."""
    Ri = radii[i]
    Rj = radii[j]
    r2 = dx * dx + dy * dy + dz * dz
    d = Ri + Rj
    if r2 >= d * d:
        return
    r = math.sqrt(r2)
    delta = d - r
    if delta <= CONTACT_EPS * d:
        return
    F, U, k = pair_force_energy(kind, params, delta, Ri, Rj, material[i], material[j])
    if r > 0.0:
        nx = dx / r
        ny = dy / r
        nz = dz / r
    else:
        nx = 0.0
        ny = 0.0
        nz = 0.0
    # force on i from j: -F n ; on j: +F n
    fx = -F * nx
    fy = -F * ny
    fz = -F * nz
    forces[i, 0] += fx
    forces[i, 1] += fy
    forces[i, 2] += fz
    forces[j, 0] -= fx
    forces[j, 1] -= fy
    forces[j, 2] -= fz
    stress[0] += fx * dx
    stress[1] += fy * dy
    stress[2] += fz * dz
    stress[3] += 0.5 * (fy * dz + fz * dy)
    stress[4] += 0.5 * (fx * dz + fz * dx)
    stress[5] += 0.5 * (fx * dy + fy * dx)
    info[INFO_ENERGY] += U
    info[INFO_CONTACTS] += 1.0
    if delta > min(Ri, Rj):
        info[INFO_OVERRANGE] += 1.0
    sec = F / delta
    if sec > info[INFO_MAX_SECANT]:
        info[INFO_MAX_SECANT] = sec
    if k > info[INFO_MAX_STIFF]:
        info[INFO_MAX_STIFF] = k
    info[INFO_SUM_FORCE] += F


@njit(cache=True)
def cell_list_shape(cell, rc):
    """Cells per side (int64[3]) with edge >= rc [m]; 0 where fewer than 3 fit."""
    nc = np.zeros(3, dtype=np.int64)
    for k in range(3):
        nk = int(math.floor(cell[k] / rc))
        nc[k] = nk if nk >= 3 else 0
    return nc


@njit(cache=True)
def _forces_images(positions, radii, cell, material, kind, params, forces, stress, info, rc):
    """All pairs over every periodic image within rc (small cells)."""
    n = positions.shape[0]
    sx = int(math.ceil(rc / cell[0]))
    sy = int(math.ceil(rc / cell[1]))
    sz = int(math.ceil(rc / cell[2]))
    for i in range(n):
        for j in range(i, n):
            bx = positions[j, 0] - positions[i, 0]
            by = positions[j, 1] - positions[i, 1]
            bz = positions[j, 2] - positions[i, 2]
            bx -= cell[0] * round(bx / cell[0])
            by -= cell[1] * round(by / cell[1])
            bz -= cell[2] * round(bz / cell[2])
            for a in range(-sx, sx + 1):
                for b in range(-sy, sy + 1):
                    for c in range(-sz, sz + 1):
                        if i == j:
                            # each self-image pair once: shift lexicographically positive
                            if a < 0 or (a == 0 and (b < 0 or (b == 0 and c <= 0))):
                                continue
                        dx = bx + a * cell[0]
                        dy = by + b * cell[1]
                        dz = bz + c * cell[2]
                        dij = radii[i] + radii[j]
                        if dx * dx + dy * dy + dz * dz >= dij * dij:
                            continue
                        _add_contact(i, j, dx, dy, dz, radii, material, kind, params,
                                     forces, stress, info)


@njit(cache=True)
def _forces_cells(positions, radii, cell, material, kind, params, forces, stress, info, nc):
    """Cell list (nc[k] >= 3 cells per side), particles sorted by cell, half-shell stencil.

    Each unordered pair of cells is visited once: the cell itself (pairs j > i) and the
    13 neighbour offsets that are lexicographically positive; minimum image distances.
    """
    n = positions.shape[0]
    ncell = nc[0] * nc[1] * nc[2]
    cell_of = np.empty(n, dtype=np.int64)
    count = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        c0 = min(max(int(positions[i, 0] / cell[0] * nc[0]), 0), nc[0] - 1)
        c1 = min(max(int(positions[i, 1] / cell[1] * nc[1]), 0), nc[1] - 1)
        c2 = min(max(int(positions[i, 2] / cell[2] * nc[2]), 0), nc[2] - 1)
        flat = (c0 * nc[1] + c1) * nc[2] + c2
        cell_of[i] = flat
        count[flat + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    start = count.copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[start[cell_of[i]]] = i
        start[cell_of[i]] += 1
    # count[c] .. count[c+1] are the particles of cell c in ``order``
    Lx = cell[0]
    Ly = cell[1]
    Lz = cell[2]
    for ca in range(nc[0]):
        for cb in range(nc[1]):
            for cc in range(nc[2]):
                A = (ca * nc[1] + cb) * nc[2] + cc
                for a in range(0, 2):
                    for b in range(-1 if a == 1 else 0, 2):
                        for c in range(-1 if (a == 1 or b == 1) else 0, 2):
                            same = a == 0 and b == 0 and c == 0
                            B = ((((ca + a) % nc[0]) * nc[1] + (cb + b) % nc[1]) * nc[2]
                                 + (cc + c) % nc[2])
                            for ka in range(count[A], count[A + 1]):
                                i = order[ka]
                                xi = positions[i, 0]
                                yi = positions[i, 1]
                                zi = positions[i, 2]
                                kb0 = ka + 1 if same else count[B]
                                for kb in range(kb0, count[B + 1]):
                                    j = order[kb]
                                    dx = positions[j, 0] - xi
                                    dy = positions[j, 1] - yi
                                    dz = positions[j, 2] - zi
                                    dx -= Lx * math.floor(dx / Lx + 0.5)
                                    dy -= Ly * math.floor(dy / Ly + 0.5)
                                    dz -= Lz * math.floor(dz / Lz + 0.5)
                                    dij = radii[i] + radii[j]
                                    if dx * dx + dy * dy + dz * dz >= dij * dij:
                                        continue
                                    _add_contact(i, j, dx, dy, dz, radii, material, kind,
                                                 params, forces, stress, info)


@njit(cache=True)
def contact_forces(positions, radii, cell, material, kind, params, forces, stress, info):
    """Contact forces [N], virial stress [Pa] and totals of a periodic packing.

    Fills ``forces`` (N,3), ``stress`` (6,) Voigt xx,yy,zz,yz,xz,xy of
    sigma = (1/V) sum f_ij (x) r_ij, and ``info`` (INFO_SIZE,) (energy, contacts,
    over-range contacts, max secant stiffness, sum of contact forces, max stiffness).
    """
    forces[:, :] = 0.0
    stress[:] = 0.0
    info[:] = 0.0
    rc = 2.0 * np.max(radii)
    nc = cell_list_shape(cell, rc)
    if nc[0] > 0 and nc[1] > 0 and nc[2] > 0:
        _forces_cells(positions, radii, cell, material, kind, params, forces, stress, info, nc)
    else:
        _forces_images(positions, radii, cell, material, kind, params, forces, stress, info,
                       rc)
    vol = cell[0] * cell[1] * cell[2]
    for k in range(6):
        stress[k] /= vol


@njit(cache=True)
def coordination_number(n_contacts, n_particles):
    """Mean contacts per particle Z = 2 N_c / N."""
    return 2.0 * n_contacts / n_particles
