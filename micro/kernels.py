"""Numba kernels of our DEM: contact law dispatch, cell list, forces, energy, virial.

Only arrays and scalars cross these functions (no Python objects), all float64/int64
contiguous.  A contact law arrives as ``(kind, params)`` (layout in micro/contact.py):
``params = [exponent, n_materials, A_00, A_01, ...]`` and F = A_ij g(delta, R_i, R_j).

Sign convention (docs/model/dem.md): sigma = (1/V) sum_contacts f_ij (x) r_ij with f_ij
the force on i from j and r_ij = x_j - x_i (minimum image / periodic image).  A repulsive
contact gives a negative (compressive) sigma, so p = -tr(sigma)/3 > 0 in compression and
p = -dU/dV under an affine volume change.

Neighbours come from a Verlet pair list (:func:`build_pairs`): every pair (and periodic
image) closer than R_i + R_j + skin, with the image shift stored per pair, built by a
linked-cell list with cell edge >= 2 R_max + skin when that gives at least 3 cells per
side, otherwise by all pairs over every periodic image in range (this also covers cells
smaller than a contact distance, e.g. one BCC cell).  :func:`contact_forces` builds a
list without skin at every call (always valid however much the cell has shrunk); the
relaxation (micro/relax.py) keeps one list with a skin and rebuilds it only when some
particle has moved half the skin, as LAMMPS does (``neigh_modify check yes``).

A list travels as one :class:`PairList` (a namedtuple of arrays, which numba passes
as plain arguments: no Python object inside a kernel).  The NumPy twins with the same
signatures are in micro/kernels_reference.py; the JIT flags in micro/jit.py.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from micro.contact_kinds import KIND_HERTZ, KIND_SIMILARITY, KIND_SIMILARITY_PLASTIC
from micro.jit import inline_kernel, kernel

PairList = namedtuple("PairList", ["pair_i", "pair_j", "shift", "n_pairs", "cache",
                                   "history"])
PairList.__doc__ = """A Verlet pair list (:func:`pair_list`), its power cache and contact history.

pair_i, pair_j : int64 (cap,) the two particles of entry k (k < n_pairs)
shift   : float64 (cap, 3) [m] image shift: x_j - x_i + shift[k] is the pair's separation
n_pairs : int64, number of valid entries (cap >= n_pairs)
cache   : float64 (cap, 2) the similarity law's (1/x0, x0^q) of its last pow per entry
          (zeros: none yet; :func:`pair_forces`)
history : float64 (cap, 3) per entry (delta_max [m], F_m [N], h [m]): the committed
          largest overlap, the loading force there and the elastic recovery of a law
          with history (zeros: virgin contact; filled by micro.history)
"""

#: columns of ``PairList.history``
HIST_DELTA_MAX = 0
HIST_FORCE_MAX = 1
HIST_RECOVERY = 2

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


@inline_kernel
def pair_force_energy(kind, params, delta, R_i, R_j, mat_i, mat_j):
    """(F [N], U [J], dF/ddelta [N/m]) of one Hertz or linear contact, overlap delta > 0 [m].

    kind 1 Hertz: F = A sqrt(R*) delta^1.5; kind 2 linear: F = A delta.  The similarity
    law (kind 0, paper Eq. 32) is evaluated in :func:`pair_forces` itself, with its power
    cache.
    """
    n = int(params[1])
    A = params[2 + mat_i * n + mat_j]
    Rs = R_i * R_j / (R_i + R_j)
    if kind == KIND_HERTZ:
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


@kernel
def cell_list_shape(cell, rc):
    """Cells per side (int64[3]) with edge >= rc [m]; 0 where fewer than 3 fit."""
    nc = np.zeros(3, dtype=np.int64)
    for k in range(3):
        nk = int(math.floor(cell[k] / rc))
        nc[k] = nk if nk >= 3 else 0
    return nc


@kernel
def _pairs_images(positions, radii, cell, skin, rc, pair_i, pair_j, shift):
    """All pairs over every periodic image within R_i + R_j + skin (small cells)."""
    n = positions.shape[0]
    sx = int(math.ceil(rc / cell[0]))
    sy = int(math.ceil(rc / cell[1]))
    sz = int(math.ceil(rc / cell[2]))
    cap = pair_i.shape[0]
    k = 0
    for i in range(n):
        for j in range(i, n):
            rx = positions[j, 0] - positions[i, 0]
            ry = positions[j, 1] - positions[i, 1]
            rz = positions[j, 2] - positions[i, 2]
            bx = rx - cell[0] * round(rx / cell[0])
            by = ry - cell[1] * round(ry / cell[1])
            bz = rz - cell[2] * round(rz / cell[2])
            cut = radii[i] + radii[j] + skin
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
                        if dx * dx + dy * dy + dz * dz >= cut * cut:
                            continue
                        if k < cap:
                            pair_i[k] = i
                            pair_j[k] = j
                            shift[k, 0] = dx - rx
                            shift[k, 1] = dy - ry
                            shift[k, 2] = dz - rz
                        k += 1
    return k


@inline_kernel
def _minimum_image(r, L):
    """Minimum image of a difference r in (-L, L) [m] in a period L [m]."""
    if r > 0.5 * L:
        return r - L
    if r < -0.5 * L:
        return r + L
    return r


@kernel
def _pairs_cells(positions, radii, cell, skin, nc, pair_i, pair_j, shift):
    """Cell list (nc[k] >= 3 cells per side), particles sorted by cell, half-shell stencil.

    Each unordered pair of cells is visited once: the cell itself (pairs j > i) and the
    13 neighbour offsets that are lexicographically positive; minimum image distances.
    """
    n = positions.shape[0]
    ncell = nc[0] * nc[1] * nc[2]
    cell_of = np.empty(n, dtype=np.int64)
    count = np.zeros(ncell + 1, dtype=np.int64)
    sx = nc[0] / cell[0]
    sy = nc[1] / cell[1]
    sz = nc[2] / cell[2]
    for i in range(n):
        c0 = min(max(int(positions[i, 0] * sx), 0), nc[0] - 1)
        c1 = min(max(int(positions[i, 1] * sy), 0), nc[1] - 1)
        c2 = min(max(int(positions[i, 2] * sz), 0), nc[2] - 1)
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
    # count[c] .. count[c+1] are the particles of cell c in ``order``.  Positions are in
    # [0, L) (wrapped by the callers), so a raw difference lies in (-L, L) and its
    # minimum image is one conditional shift by L; cell indices wrap by one shift too.
    Lx = cell[0]
    Ly = cell[1]
    Lz = cell[2]
    cap = pair_i.shape[0]
    k = 0
    for ca in range(nc[0]):
        for cb in range(nc[1]):
            for cc in range(nc[2]):
                A = (ca * nc[1] + cb) * nc[2] + cc
                for a in range(0, 2):
                    wa = ca + a
                    if wa >= nc[0]:
                        wa -= nc[0]
                    for b in range(-1 if a == 1 else 0, 2):
                        wb = cb + b
                        if wb >= nc[1]:
                            wb -= nc[1]
                        elif wb < 0:
                            wb += nc[1]
                        for c in range(-1 if (a == 1 or b == 1) else 0, 2):
                            same = a == 0 and b == 0 and c == 0
                            wc = cc + c
                            if wc >= nc[2]:
                                wc -= nc[2]
                            elif wc < 0:
                                wc += nc[2]
                            B = (wa * nc[1] + wb) * nc[2] + wc
                            for ka in range(count[A], count[A + 1]):
                                i = order[ka]
                                xi = positions[i, 0]
                                yi = positions[i, 1]
                                zi = positions[i, 2]
                                Ri = radii[i] + skin
                                kb0 = ka + 1 if same else count[B]
                                for kb in range(kb0, count[B + 1]):
                                    j = order[kb]
                                    rx = positions[j, 0] - xi
                                    ry = positions[j, 1] - yi
                                    rz = positions[j, 2] - zi
                                    dx = _minimum_image(rx, Lx)
                                    dy = _minimum_image(ry, Ly)
                                    dz = _minimum_image(rz, Lz)
                                    cut = Ri + radii[j]
                                    if dx * dx + dy * dy + dz * dz >= cut * cut:
                                        continue
                                    if k < cap:
                                        pair_i[k] = i
                                        pair_j[k] = j
                                        shift[k, 0] = dx - rx
                                        shift[k, 1] = dy - ry
                                        shift[k, 2] = dz - rz
                                    k += 1
    return k


@kernel
def build_pairs(positions, radii, cell, skin, pair_i, pair_j, shift):
    """Candidate pairs (Verlet list) of a periodic packing; returns their number.

    Every pair (i, j) (and every periodic image of it) whose centre distance is below
    R_i + R_j + skin [m] is stored as ``pair_i[k], pair_j[k]`` with the image shift
    ``shift[k]`` [m], so that x_j - x_i + shift[k] is that image's separation.  The
    shifts stay valid while the particles move (positions are not re-wrapped between
    builds), and no pair missing from the list can come into contact before some
    particle has moved by skin/2 since the build.  Stores at most ``len(pair_i)`` pairs
    but always returns the full number, so a caller whose arrays were too short
    reallocates and calls again.  Linked cells of edge >= 2 R_max + skin when at least
    3 fit per side, otherwise all pairs over every periodic image in range.
    """
    rc = 2.0 * np.max(radii) + skin
    nc = cell_list_shape(cell, rc)
    if nc[0] > 0 and nc[1] > 0 and nc[2] > 0:
        return _pairs_cells(positions, radii, cell, skin, nc, pair_i, pair_j, shift)
    return _pairs_images(positions, radii, cell, skin, rc, pair_i, pair_j, shift)


@kernel
def pair_list(positions, radii, cell, skin):
    """The :class:`PairList` of :func:`build_pairs`, arrays sized to fit, cache zeroed."""
    cap = 8 * positions.shape[0] + 64
    while True:
        pair_i = np.empty(cap, dtype=np.int64)
        pair_j = np.empty(cap, dtype=np.int64)
        shift = np.empty((cap, 3))
        npairs = build_pairs(positions, radii, cell, skin, pair_i, pair_j, shift)
        if npairs <= cap:
            return PairList(pair_i, pair_j, shift, npairs, np.zeros((cap, 2)),
                            np.zeros((cap, 3)))
        cap = npairs + npairs // 8 + 64


@inline_kernel
def mj_unloading(delta, delta_max, F_max, h, U_max):
    """(F [N], W [J], dF/ddelta [N/m]) of a contact unloaded from delta_max [m].

    Mesarovic-Johnson elastic unloading of a plastically indented contact (uniform
    pressure at delta_max; docs/model/contact.md): y = (delta_max - delta) / h,
    F = F_max (2/pi) (acos y - y sqrt(1 - y^2)) for y < 1, 0 beyond (the residual overlap
    delta_max - h); W = U_max - F_max (2/pi) h G(y), G = y acos y - s + s^3/3 + 2/3,
    s = sqrt(1 - y^2) (G' = acos y - y s, G(0) = 0), U_max the loading work to delta_max.
    """
    y = (delta_max - delta) / h
    if y >= 1.0:
        return 0.0, U_max - F_max * (4.0 / (3.0 * math.pi)) * h, 0.0
    s = math.sqrt(1.0 - y * y)
    ac = math.acos(y)
    F = F_max * (2.0 / math.pi) * (ac - y * s)
    W = U_max - F_max * (2.0 / math.pi) * h * (y * ac - s + s * s * s / 3.0 + 2.0 / 3.0)
    return F, W, F_max * (4.0 / math.pi) / h * s


#: largest relative change of x = delta/D* since the last pow for which the similarity
#: kernel updates x^q by the binomial series to t^4: the first term left out,
#: |binom(q, 5)| t^5 <= 0.03 x 1e-15, is below the round-off of the result for q <= 1
#: (m >= 1/2; for m < 1/2 the kernel always calls pow)
SERIES_MAX_REL_CHANGE = 1e-3


@kernel
def pair_forces_history(positions, radii, cell, material, params, pairs, forces, stress, info):
    """:func:`pair_forces` for the similarity-plastic law (kind 3), with contact history.

    The similarity law (with the power cache of :func:`pair_forces`) while delta >= the
    entry's committed largest overlap ``pairs.history[k, 0]``, :func:`mj_unloading`
    below it (history columns (delta_max, F_max, h) from micro.history; zeros: virgin
    loading).  A contact with history that carries no force (delta <= delta_r, or no
    overlap) still adds its dissipated work to the energy, which for this law is the
    work done on the contacts; only contacts with F > 0 are counted.  The history is
    read, never written: it changes only when the driver commits an equilibrium state.
    """
    pair_i = pairs.pair_i
    pair_j = pairs.pair_j
    shift = pairs.shift
    cache = pairs.cache
    hist = pairs.history
    npairs = pairs.n_pairs
    forces[:, :] = 0.0
    s_xx = 0.0
    s_yy = 0.0
    s_zz = 0.0
    s_yz = 0.0
    s_xz = 0.0
    s_xy = 0.0
    energy = 0.0
    contacts = 0
    overrange = 0
    max_secant = 0.0
    sum_force = 0.0
    max_stiff = 0.0
    n_mat = int(params[1])
    q = 0.5 / params[0]
    p = 1.0 + q
    c_energy = 1.0 / (p + 1.0)
    c1 = q
    c2 = c1 * (q - 1.0) / 2.0
    c3 = c2 * (q - 2.0) / 3.0
    c4 = c3 * (q - 3.0) / 4.0
    t_max = SERIES_MAX_REL_CHANGE if q <= 1.0 else -1.0
    for k in range(npairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = positions[j, 0] - positions[i, 0] + shift[k, 0]
        dy = positions[j, 1] - positions[i, 1] + shift[k, 1]
        dz = positions[j, 2] - positions[i, 2] + shift[k, 2]
        Ri = radii[i]
        Rj = radii[j]
        d = Ri + Rj
        r2 = dx * dx + dy * dy + dz * dz
        if r2 >= d * d:
            if hist[k, 0] > 0.0:  # open contact: its dissipated work
                energy += hist[k, 1] * (hist[k, 0] * c_energy
                                        - (4.0 / (3.0 * math.pi)) * hist[k, 2])
            continue
        r = math.sqrt(r2)
        delta = d - r
        if delta <= CONTACT_EPS * d:
            if hist[k, 0] > 0.0:
                energy += hist[k, 1] * (hist[k, 0] * c_energy
                                        - (4.0 / (3.0 * math.pi)) * hist[k, 2])
            continue
        # reciprocals off the dependency chain r2 -> r -> delta -> F -> force
        inv_r = 1.0 / r if r > 0.0 else 0.0
        if delta < hist[k, 0]:
            # below the committed largest overlap: elastic unloading / reloading
            F, U, kc = mj_unloading(delta, hist[k, 0], hist[k, 1], hist[k, 2],
                                    hist[k, 1] * hist[k, 0] * c_energy)
            if F <= 0.0:
                energy += U
                continue
            secant = F / delta
        else:
            A = params[2] if n_mat == 1 else params[2 + material[i] * n_mat + material[j]]
            Ds = 2.0 * Ri * Rj / d
            inv_Ds = 0.5 * d / (Ri * Rj)
            # x^q: binomial series about the entry's last pow while |x/x0 - 1| <= t_max
            # (cache[k] = (1/x0, x0^q); zeros force a pow); see SERIES_MAX_REL_CHANGE
            x = delta * inv_Ds
            t = x * cache[k, 0] - 1.0
            if abs(t) <= t_max:
                xq = cache[k, 1] * (1.0 + t * (c1 + t * (c2 + t * (c3 + t * c4))))
            else:
                xq = x**q
                cache[k, 0] = 1.0 / x
                cache[k, 1] = xq
            secant = A * Ds * xq
            F = secant * delta
            U = F * delta * c_energy
            kc = p * secant
        # force on i from j: -F n, on j: +F n; g = -F / r so that f_i = g r
        g = -F * inv_r
        fx = g * dx
        fy = g * dy
        fz = g * dz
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
        contacts += 1
        if delta > min(Ri, Rj):
            overrange += 1
        max_secant = max(max_secant, secant)
        max_stiff = max(max_stiff, kc)
        sum_force += F
    inv_vol = 1.0 / (cell[0] * cell[1] * cell[2])
    stress[0] = s_xx * inv_vol
    stress[1] = s_yy * inv_vol
    stress[2] = s_zz * inv_vol
    stress[3] = s_yz * inv_vol
    stress[4] = s_xz * inv_vol
    stress[5] = s_xy * inv_vol
    info[:] = 0.0
    info[INFO_ENERGY] = energy
    info[INFO_CONTACTS] = contacts
    info[INFO_OVERRANGE] = overrange
    info[INFO_MAX_SECANT] = max_secant
    info[INFO_SUM_FORCE] = sum_force
    info[INFO_MAX_STIFF] = max_stiff


@kernel
def pair_forces(positions, radii, cell, material, kind, params, pairs, forces, stress, info):
    """Contact forces, virial stress and totals over the entries of a :class:`PairList`.

    Same outputs as :func:`contact_forces`; ``pairs`` must come from :func:`pair_list`
    with a skin no particle has moved half of since.  A pair at separation
    r = x_j - x_i + shift (|r| < R_i + R_j, overlap delta = R_i + R_j - |r| above
    CONTACT_EPS (R_i + R_j)) adds -F r/|r| to f_i, +F r/|r| to f_j and (-F/|r|) r (x) r
    to V sigma.  The sums are kept in local scalars (not in the output arrays, which
    the compiler cannot prove distinct from ``forces``) and stored once at the end.

    Similarity law: F = A D*^2 x x^q (x = delta/D*, q = 1/(2m)), F/delta = A D* x^q,
    dF/ddelta = p F/delta, U = F delta/(p + 1): one power per contact, which
    ``pairs.cache`` (zeros after a build) keeps per list entry
    (1/x0, x0^q) of its last pow: while |t| = |x/x0 - 1| <= SERIES_MAX_REL_CHANGE,
    x^q = x0^q (1 + t)^q by the binomial series to t^4 (c_n = binom(q, n)), otherwise
    pow and the entry is refreshed.  Other laws: :func:`pair_force_energy`.  (Written
    inline: a helper taking the arrays, even ``inline="always"``, cost ~2x here.)

    Similarity-plastic law (kind 3): :func:`pair_forces_history` (its own loop, so that
    this one is the same code as without history).
    """
    pair_i = pairs.pair_i
    pair_j = pairs.pair_j
    shift = pairs.shift
    cache = pairs.cache
    if kind == KIND_SIMILARITY_PLASTIC:
        pair_forces_history(positions, radii, cell, material, params, pairs, forces, stress,
                            info)
        return
    npairs = pairs.n_pairs
    forces[:, :] = 0.0
    s_xx = 0.0
    s_yy = 0.0
    s_zz = 0.0
    s_yz = 0.0
    s_xz = 0.0
    s_xy = 0.0
    energy = 0.0
    contacts = 0
    overrange = 0
    max_secant = 0.0
    sum_force = 0.0
    max_stiff = 0.0
    similarity = kind == KIND_SIMILARITY
    n_mat = int(params[1])
    q = 0.5 / params[0] if similarity else 0.0
    p = 1.0 + q
    c_energy = 1.0 / (p + 1.0)
    c1 = q
    c2 = c1 * (q - 1.0) / 2.0
    c3 = c2 * (q - 2.0) / 3.0
    c4 = c3 * (q - 3.0) / 4.0
    t_max = SERIES_MAX_REL_CHANGE if q <= 1.0 else -1.0
    for k in range(npairs):
        i = pair_i[k]
        j = pair_j[k]
        dx = positions[j, 0] - positions[i, 0] + shift[k, 0]
        dy = positions[j, 1] - positions[i, 1] + shift[k, 1]
        dz = positions[j, 2] - positions[i, 2] + shift[k, 2]
        Ri = radii[i]
        Rj = radii[j]
        d = Ri + Rj
        r2 = dx * dx + dy * dy + dz * dz
        if r2 >= d * d:
            continue
        r = math.sqrt(r2)
        delta = d - r
        if delta <= CONTACT_EPS * d:
            continue
        # reciprocals off the dependency chain r2 -> r -> delta -> F -> force
        inv_r = 1.0 / r if r > 0.0 else 0.0
        if similarity:
            A = params[2] if n_mat == 1 else params[2 + material[i] * n_mat + material[j]]
            Ds = 2.0 * Ri * Rj / d
            inv_Ds = 0.5 * d / (Ri * Rj)
            # x^q: binomial series about the entry's last pow while |x/x0 - 1| <= t_max
            # (cache[k] = (1/x0, x0^q); zeros force a pow); see SERIES_MAX_REL_CHANGE
            x = delta * inv_Ds
            t = x * cache[k, 0] - 1.0
            if abs(t) <= t_max:
                xq = cache[k, 1] * (1.0 + t * (c1 + t * (c2 + t * (c3 + t * c4))))
            else:
                xq = x**q
                cache[k, 0] = 1.0 / x
                cache[k, 1] = xq
            secant = A * Ds * xq
            F = secant * delta
            U = F * delta * c_energy
            kc = p * secant
        else:
            F, U, kc = pair_force_energy(kind, params, delta, Ri, Rj, material[i],
                                         material[j])
            secant = F / delta
        # force on i from j: -F n, on j: +F n; g = -F / r so that f_i = g r
        g = -F * inv_r
        fx = g * dx
        fy = g * dy
        fz = g * dz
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
        contacts += 1
        if delta > min(Ri, Rj):
            overrange += 1
        max_secant = max(max_secant, secant)
        max_stiff = max(max_stiff, kc)
        sum_force += F
    inv_vol = 1.0 / (cell[0] * cell[1] * cell[2])
    stress[0] = s_xx * inv_vol
    stress[1] = s_yy * inv_vol
    stress[2] = s_zz * inv_vol
    stress[3] = s_yz * inv_vol
    stress[4] = s_xz * inv_vol
    stress[5] = s_xy * inv_vol
    info[:] = 0.0
    info[INFO_ENERGY] = energy
    info[INFO_CONTACTS] = contacts
    info[INFO_OVERRANGE] = overrange
    info[INFO_MAX_SECANT] = max_secant
    info[INFO_SUM_FORCE] = sum_force
    info[INFO_MAX_STIFF] = max_stiff


@kernel
def contact_forces(positions, radii, cell, material, kind, params, forces, stress, info):
    """Contact forces [N], virial stress [Pa] and totals of a periodic packing.

    Fills ``forces`` (N,3), ``stress`` (6,) Voigt xx,yy,zz,yz,xz,xy of
    sigma = (1/V) sum f_ij (x) r_ij, and ``info`` (INFO_SIZE,) (energy, contacts,
    over-range contacts, max secant stiffness, sum of contact forces, max stiffness).
    One-off evaluation: a pair list without skin, then :func:`pair_forces`.
    """
    pairs = pair_list(positions, radii, cell, 0.0)
    pair_forces(positions, radii, cell, material, kind, params, pairs, forces, stress, info)


@kernel
def coordination_number(n_contacts, n_particles):
    """Mean contacts per particle Z = 2 N_c / N."""
    return 2.0 * n_contacts / n_particles
