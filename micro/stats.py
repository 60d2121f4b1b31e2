"""Packing statistics of a relaxed state: contacts, rattlers, forces, fabric, particle stress.

Per curve point (``compress(..., statistics=True)``), from the contacts that carry a
force (F > 0; for a law with history, unloaded contacts below their residual overlap do
not count):

- **rattlers**: particles with fewer than 4 force-carrying contacts (d + 1 in 3D, the
  least a frictionless sphere needs to be in stable equilibrium with contacts not all in
  one hemisphere), removed *iteratively* (removing one can leave a neighbour below 4);
  ``z_no_rattlers = 2 N_c' / N'`` over the N' remaining particles and the N_c' contacts
  between them, ``rattler_fraction = 1 - N'/N``;
- **contact forces**: mean <f> [N] over all force-carrying contacts, the moments
  <(f/<f>)^2>, <(f/<f>)^3>, the largest f/<f>, and the histogram of f/<f> as a
  probability density on FORCE_PDF_EDGES (the last bin takes everything above);
- **fabric tensor** phi = (1/N_c) sum_c n_c (x) n_c (unit normals; tr phi = 1, phi = I/3
  for an isotropic fabric), stored Voigt (xx, yy, zz, yz, xz, xy), and its deviatoric
  norm sqrt(3/2 phi':phi') (for an axisymmetric fabric diag(a, b, b): |a - b|);
- **per-particle stress**: the contact virial split evenly between the two particles,
  W_i = 1/2 sum_j f_ij (x) r_ij [N m] (f_ij on i from j, r_ij = x_j - x_i), so that
  sum_i W_i = V sigma exactly; the particle stress is W_i / (V/N) [Pa] (the mean volume
  per particle: the particle stresses average to the packing stress).

Kernels (numba) here, NumPy twins in micro/stats_reference.py.
"""

from __future__ import annotations

import math

import numpy as np

from micro.contact_kinds import KIND_SIMILARITY, KIND_SIMILARITY_PLASTIC
from micro.jit import kernel
from micro.kernels import CONTACT_EPS, mj_unloading, pair_force_energy

__all__ = ["FORCE_PDF_EDGES", "RATTLER_MIN_CONTACTS", "contact_table", "rattlers",
           "fabric_tensor", "particle_virial", "point_statistics", "fabric_deviator"]

#: a particle with fewer force-carrying contacts is a rattler (frictionless, 3D: d + 1)
RATTLER_MIN_CONTACTS = 4
#: bin edges of the f/<f> histogram (the last bin is open above)
FORCE_PDF_EDGES = np.linspace(0.0, 5.0, 26)


@kernel
def contact_table(positions, radii, cell, material, kind, params, pairs):
    """(i, j, F [N], r (k, 3) [m]) of every listed pair that carries a force F > 0,
    r = x_j - x_i + shift its separation; the law evaluated as in micro.kernels (the
    similarity power directly, without the series cache; ``pairs.history`` prepared for
    a law with history)."""
    n = pairs.n_pairs
    ci = np.empty(n, np.int64)
    cj = np.empty(n, np.int64)
    cf = np.empty(n)
    cr = np.empty((n, 3))
    n_mat = int(params[1])
    q = 0.5 / params[0]
    c_energy = 1.0 / (2.0 + q)
    plastic = kind == KIND_SIMILARITY_PLASTIC
    similarity = kind == KIND_SIMILARITY or plastic
    m = 0
    for k in range(n):
        i = pairs.pair_i[k]
        j = pairs.pair_j[k]
        dx = positions[j, 0] - positions[i, 0] + pairs.shift[k, 0]
        dy = positions[j, 1] - positions[i, 1] + pairs.shift[k, 1]
        dz = positions[j, 2] - positions[i, 2] + pairs.shift[k, 2]
        d = radii[i] + radii[j]
        r = math.sqrt(dx * dx + dy * dy + dz * dz)
        delta = d - r
        if delta <= CONTACT_EPS * d:
            continue
        if plastic and delta < pairs.history[k, 0]:
            h = pairs.history[k]
            F = mj_unloading(delta, h[0], h[1], h[2], h[1] * h[0] * c_energy)[0]
        elif similarity:
            A = params[2 + material[i] * n_mat + material[j]]
            Ds = 2.0 * radii[i] * radii[j] / d
            F = A * Ds * Ds * (delta / Ds) ** (1.0 + q)
        else:
            F = pair_force_energy(kind, params, delta, radii[i], radii[j], material[i],
                                  material[j])[0]
        if F <= 0.0:
            continue
        ci[m] = i
        cj[m] = j
        cf[m] = F
        cr[m, 0] = dx
        cr[m, 1] = dy
        cr[m, 2] = dz
        m += 1
    return ci[:m].copy(), cj[:m].copy(), cf[:m].copy(), cr[:m].copy()


@kernel
def rattlers(n_particles, ci, cj, min_contacts):
    """bool (n,): particles left with fewer than ``min_contacts`` contacts after removing
    such particles (and their contacts) iteratively until none is left."""
    out = np.zeros(n_particles, dtype=np.bool_)
    changed = True
    while changed:
        changed = False
        count = np.zeros(n_particles, np.int64)
        for c in range(ci.shape[0]):
            if not out[ci[c]] and not out[cj[c]]:
                count[ci[c]] += 1
                count[cj[c]] += 1
        for p in range(n_particles):
            if not out[p] and count[p] < min_contacts:
                out[p] = True
                changed = True
    return out


@kernel
def fabric_tensor(cr):
    """phi = (1/N_c) sum n (x) n (6,) Voigt xx, yy, zz, yz, xz, xy; zeros without contacts."""
    phi = np.zeros(6)
    nc = cr.shape[0]
    for c in range(nc):
        x, y, z = cr[c, 0], cr[c, 1], cr[c, 2]
        inv = 1.0 / (x * x + y * y + z * z)
        phi[0] += x * x * inv
        phi[1] += y * y * inv
        phi[2] += z * z * inv
        phi[3] += y * z * inv
        phi[4] += x * z * inv
        phi[5] += x * y * inv
    if nc > 0:
        phi /= nc
    return phi


@kernel
def particle_virial(n_particles, ci, cj, cf, cr):
    """W (n, 6) [N m] Voigt: W_i = 1/2 sum_j f_ij (x) r_ij over i's contacts
    (f_ij = -F r/|r| on i; f_ji (x) r_ji is the same tensor, so both get half)."""
    W = np.zeros((n_particles, 6))
    for c in range(ci.shape[0]):
        x, y, z = cr[c, 0], cr[c, 1], cr[c, 2]
        g = -0.5 * cf[c] / math.sqrt(x * x + y * y + z * z)
        w0, w1, w2 = g * x * x, g * y * y, g * z * z
        w3, w4, w5 = g * y * z, g * x * z, g * x * y
        for p in (ci[c], cj[c]):
            W[p, 0] += w0
            W[p, 1] += w1
            W[p, 2] += w2
            W[p, 3] += w3
            W[p, 4] += w4
            W[p, 5] += w5
    return W


def fabric_deviator(phi) -> float:
    """sqrt(3/2 phi':phi') of a Voigt fabric tensor (6,) (shear components counted twice)."""
    phi = np.asarray(phi, dtype=np.float64)
    tr = phi[0] + phi[1] + phi[2]
    d = phi[:3] - tr / 3.0
    return float(math.sqrt(1.5 * (np.sum(d * d) + 2.0 * np.sum(phi[3:] ** 2))))


def point_statistics(packing, law, history=None, skin_rel: float = 0.1) -> tuple[dict, dict]:
    """(scalars, per_particle) of a relaxed state (see the module docstring).

    scalars: z, z_no_rattlers, rattler_fraction, n_contacts, force_mean_N, force_m2,
    force_m3, force_max_rel, fabric (6,), fabric_deviator, force_pdf (len(edges) - 1,);
    per_particle: force (N, 3) [N] (the residual net force), contact_force (N,) [N]
    (sum of the magnitudes), contacts (N,), rattler (N,) bool, virial (N, 6) [N m],
    stress (N, 6) [Pa] (= virial / (V/N)).
    """
    from micro.history import empty_history, pair_list_with_history
    from micro.kernels import INFO_SIZE, pair_forces

    pos = np.array(packing.positions)
    params = np.ascontiguousarray(law.params, dtype=np.float64)
    hist = empty_history() if history is None else history
    skin = skin_rel * 2.0 * float(np.mean(packing.radii))
    pairs = pair_list_with_history(pos, packing.radii, packing.cell, packing.material,
                                   int(law.kind), params, skin, hist)
    forces, stress, info = np.zeros((packing.n, 3)), np.zeros(6), np.zeros(INFO_SIZE)
    pair_forces(pos, packing.radii, packing.cell, packing.material, int(law.kind), params,
                pairs, forces, stress, info)
    ci, cj, cf, cr = contact_table(pos, packing.radii, packing.cell, packing.material,
                                   int(law.kind), params, pairs)
    n = packing.n
    ratt = rattlers(n, ci, cj, RATTLER_MIN_CONTACTS)
    keep = ~ratt[ci] & ~ratt[cj]
    n_nr = int(np.sum(~ratt))
    contacts = np.bincount(ci, minlength=n) + np.bincount(cj, minlength=n)
    csum = np.bincount(ci, weights=cf, minlength=n) + np.bincount(cj, weights=cf, minlength=n)
    W = particle_virial(n, ci, cj, cf, cr)
    phi = fabric_tensor(cr)
    fmean = float(np.mean(cf)) if len(cf) else 0.0
    rel = cf / fmean if fmean > 0 else np.zeros(0)
    hist_f = np.zeros(len(FORCE_PDF_EDGES) - 1)
    if len(rel):
        clipped = np.minimum(rel, FORCE_PDF_EDGES[-1] * (1 - 1e-15))
        hist_f, _ = np.histogram(clipped, bins=FORCE_PDF_EDGES, density=True)
    scalars = {
        "z": 2.0 * len(cf) / n,
        "z_no_rattlers": 2.0 * int(np.sum(keep)) / n_nr if n_nr else 0.0,
        "rattler_fraction": 1.0 - n_nr / n,
        "n_contacts": float(len(cf)),
        "force_mean_N": fmean,
        "force_m2": float(np.mean(rel**2)) if len(rel) else 0.0,
        "force_m3": float(np.mean(rel**3)) if len(rel) else 0.0,
        "force_max_rel": float(np.max(rel)) if len(rel) else 0.0,
        "fabric": phi,
        "fabric_deviator": fabric_deviator(phi),
        "force_pdf": hist_f,
    }
    per_particle = {"force": forces, "contact_force": csum, "contacts": contacts,
                    "rattler": ratt, "virial": W, "stress": W * (n / packing.volume)}
    return scalars, per_particle
