"""NumPy twins of micro/history.py and of a force evaluation with contact history.

Brute force over periodic images like :mod:`micro.kernels_reference`; each candidate
contact looks its committed delta_max up in the :class:`micro.history.ContactHistory` by
the same key (canonical (i, j) and fractional separation within 1/2 per axis), written
here with Python dictionaries instead of sorted keys and binary search.
"""

from __future__ import annotations

import math

import numpy as np

from micro.history import ContactHistory
from micro.kernels import INFO_ENERGY
from micro.kernels_reference import _add_contacts

__all__ = ["canonical_reference", "lookup_reference", "contact_forces_with_history",
           "commit_history_reference"]


def canonical_reference(i, j, d, cell):
    """Vectorised canonical form (i, j, frac) of candidates (i, j) at separations d."""
    i, j, d = np.array(i), np.array(j), np.array(d, dtype=np.float64)
    swap = i > j
    i[swap], j[swap] = j[swap].copy(), i[swap].copy()
    d[swap] *= -1.0
    same = i == j
    neg = (d[:, 0] < 0) | ((d[:, 0] == 0) & ((d[:, 1] < 0) | ((d[:, 1] == 0) & (d[:, 2] < 0))))
    d[same & neg] *= -1.0
    return i, j, d / cell


def _table(history):
    table: dict = {}
    for h in range(len(history.delta_max)):
        key = (int(history.pair_i[h]), int(history.pair_j[h]))
        table.setdefault(key, []).append(h)
    return table


def lookup_reference(history, i, j, frac, table=None):
    """(delta_max (k,), row (k,)) of canonical candidates from ``history``: the stored
    largest overlap (0 where no row matches) and the matching row (-1 if none)."""
    table = _table(history) if table is None else table
    out = np.zeros(len(i))
    row = np.full(len(i), -1, dtype=np.int64)
    for c in range(len(i)):
        for h in table.get((int(i[c]), int(j[c])), ()):
            if np.all(np.abs(history.frac[h] - frac[c]) < 0.5):
                out[c] = history.delta_max[h]
                row[c] = h
                break
    return out, row


def _candidates(positions, radii, cell):
    """Every pair (i <= j) and image within 2 R_max + one cell: (i, j, d) blocks."""
    n = positions.shape[0]
    rc = 2.0 * float(np.max(radii))
    s = [int(math.ceil(rc / L)) + 1 for L in cell]
    iu, ju = np.triu_indices(n, k=0)
    base = positions[ju] - positions[iu]
    base -= cell * np.round(base / cell)
    for a in range(-s[0], s[0] + 1):
        for b in range(-s[1], s[1] + 1):
            for c in range(-s[2], s[2] + 1):
                shift = np.array([a, b, c], dtype=np.float64) * cell
                positive = (a > 0) or (a == 0 and (b > 0 or (b == 0 and c > 0)))
                keep = (iu != ju) | positive
                yield iu[keep], ju[keep], base[keep] + shift


def contact_forces_with_history(positions, radii, cell, material, kind, params, history,
                                forces, stress, info):
    """Forces [N], virial stress [Pa] and totals with the committed contact history (the
    outputs of micro.history.pair_list_with_history + micro.kernels.pair_forces; the
    energy counts the dissipated work of every stored row without overlap, the numba
    kernel that of the rows its pair list holds: equal while no stored contact has
    opened by more than the skin)."""
    from micro.kernels_reference import dissipated_work

    stress[:] = 0.0
    info[:] = 0.0
    acc_f = np.zeros((positions.shape[0], 3))
    table = _table(history)
    used = np.zeros(len(history.delta_max), dtype=bool)
    for i, j, d in _candidates(positions, radii, cell):
        r = np.sqrt(np.sum(d * d, axis=1))
        near = r < radii[i] + radii[j]
        if not np.any(near):
            continue
        i, j, d = i[near], j[near], d[near]
        ci, cj, frac = canonical_reference(i, j, d, cell)
        dmax, row = lookup_reference(history, ci, cj, frac, table)
        used[row[row >= 0]] = True
        _add_contacts(i, j, d, radii, material, kind, params, acc_f, stress, info, dmax)
    idle = ~used
    if np.any(idle):
        hi, hj = history.pair_i[idle], history.pair_j[idle]
        info[INFO_ENERGY] += dissipated_work(params, history.delta_max[idle], radii[hi],
                                             radii[hj], material[hi], material[hj]).sum()
    forces[:, :] = acc_f
    stress[:] /= float(np.prod(cell))


def commit_history_reference(positions, radii, cell, history, skin):
    """The committed history at this state: rows of ``history`` whose pair is within
    R_i + R_j + skin and every overlapping pair, delta_max = max(old, overlap)."""
    rows_i, rows_j, rows_f, rows_d = [], [], [], []
    table = _table(history)
    for i, j, d in _candidates(positions, radii, cell):
        r = np.sqrt(np.sum(d * d, axis=1))
        near = r < radii[i] + radii[j] + skin
        i, j, d, r = i[near], j[near], d[near], r[near]
        ci, cj, frac = canonical_reference(i, j, d, cell)
        old, _ = lookup_reference(history, ci, cj, frac, table)
        dsum = radii[i] + radii[j]
        delta = dsum - r
        keep = ((old > 0.0) & (r < dsum + skin)) | (delta > 1e-14 * dsum)
        rows_i.append(ci[keep])
        rows_j.append(cj[keep])
        rows_f.append(frac[keep])
        rows_d.append(np.maximum(old[keep], delta[keep]))
    pi, pj = np.concatenate(rows_i), np.concatenate(rows_j)
    frac, dm = np.concatenate(rows_f), np.concatenate(rows_d)
    order = np.lexsort((frac[:, 2], frac[:, 1], frac[:, 0], pj, pi))
    return ContactHistory(pi[order].astype(np.int64), pj[order].astype(np.int64),
                          np.ascontiguousarray(frac[order]), dm[order])
