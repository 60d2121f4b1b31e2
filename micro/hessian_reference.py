"""NumPy reference twins of micro/hessian.py: brute-force contacts, H v and a dense H.

Written for clarity, not speed (O(N^2) over every periodic image in range, vectorised
over pairs); tests equate the numba kernels with these and both with finite
differences of the forces of :func:`micro.kernels.contact_forces`.
"""

from __future__ import annotations

import math

import numpy as np

from micro.kernels import CONTACT_EPS
from micro.kernels_reference import pair_force_energy


def contact_list_reference(positions, radii, cell, material, kind, params):
    """Every contact (i <= j, each periodic image): (i, j, n (c,3), k, t, F, U) arrays.

    n = r_vec / r from i to its contacting image of j, k = dF/d delta [N/m],
    t = F / r [N/m], F [N], U [J] (laws of :mod:`micro.kernels_reference`).
    """
    n = positions.shape[0]
    rc = 2.0 * float(np.max(radii))
    s = [int(math.ceil(rc / L)) + 1 for L in cell]
    iu, ju = np.triu_indices(n, k=0)
    base = positions[ju] - positions[iu]
    base -= cell * np.round(base / cell)
    out = {key: [] for key in ("i", "j", "n", "k", "t", "F", "U")}
    for a in range(-s[0], s[0] + 1):
        for b in range(-s[1], s[1] + 1):
            for c in range(-s[2], s[2] + 1):
                positive = (a > 0) or (a == 0 and (b > 0 or (b == 0 and c > 0)))
                keep = (iu != ju) | positive
                i, j = iu[keep], ju[keep]
                d = base[keep] + np.array([a, b, c], dtype=np.float64) * cell
                r = np.sqrt(np.sum(d * d, axis=1))
                dsum = radii[i] + radii[j]
                touch = dsum - r > CONTACT_EPS * dsum
                if not np.any(touch):
                    continue
                i, j, d, r = i[touch], j[touch], d[touch], r[touch]
                F, U, k = pair_force_energy(kind, params, radii[i] + radii[j] - r, radii[i],
                                            radii[j], material[i], material[j])
                for key, val in zip("ijnktFU", (i, j, d / r[:, None], k, F / r, F, U),
                                    strict=True):
                    out[key].append(val)
    if not out["i"]:
        return (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)),
                *(np.zeros(0) for _ in range(4)))
    return tuple(np.concatenate(out[key]) for key in ("i", "j", "n", "k", "t", "F", "U"))


def contact_blocks_reference(normal, stiffness, tension):
    """K_c = k n n^T - t (I - n n^T) per contact, shape (c, 3, 3) [N/m] (Eq. N3)."""
    nn = normal[:, :, None] * normal[:, None, :]
    eye = np.eye(3)[None, :, :]
    return stiffness[:, None, None] * nn - tension[:, None, None] * (eye - nn)


def hessian_dense_reference(positions, radii, cell, material, kind, params):
    """The dense Hessian d^2 E / dx dx (3N x 3N) [N/m], row 3 i + a for x_i,a."""
    n = positions.shape[0]
    i, j, nrm, k, t, _, _ = contact_list_reference(positions, radii, cell, material, kind,
                                                   params)
    K = contact_blocks_reference(nrm, k, t)
    H = np.zeros((n, 3, n, 3))
    for c in range(len(i)):
        H[i[c], :, i[c], :] += K[c]
        H[j[c], :, j[c], :] += K[c]
        H[i[c], :, j[c], :] -= K[c]
        H[j[c], :, i[c], :] -= K[c]
    return H.reshape(3 * n, 3 * n)


def hessian_vector_reference(positions, radii, cell, material, kind, params, v):
    """H v (N, 3) [N] by the contact blocks and np.add.at (twin of hessian_vector)."""
    i, j, nrm, k, t, _, _ = contact_list_reference(positions, radii, cell, material, kind,
                                                   params)
    w = np.einsum("cab,cb->ca", contact_blocks_reference(nrm, k, t), v[j] - v[i])
    out = np.zeros_like(v)
    np.add.at(out, i, -w)
    np.add.at(out, j, w)
    return out
