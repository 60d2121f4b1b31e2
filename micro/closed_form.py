"""Closed-form hydrostatic compression of perfect cubic lattices of equal spheres.

In a Bravais lattice (sc, bcc, fcc) every particle is a centre of symmetry, so the net
force on each vanishes for any affine, isotropic deformation: the lattice compresses
affinely and no relaxation is needed.  With shells k of z_k neighbours at distance
r_k = s_k a (a the cubic lattice constant), per-particle volume v = a^3 / n_b and
distension alpha = v / (pi D^3 / 6) (paper Section 2.3.2),

    p(alpha) = 1/(6 v) sum_k z_k F(D - r_k) r_k      (sum over shells with r_k < D)

from the virial sigma = (1/V) sum f_ij (x) r_ij, p = -tr(sigma)/3 (pairs = N z / 2).
The energy per particle is 1/2 sum_k z_k U(D - r_k).  BCC: 8 neighbours at sqrt(3)/2 a,
6 at a (touching at alpha = 3/pi = 0.9549), 12 at sqrt(2) a, ...

Any diagonal affine map F = diag(s_x, s_y, s_z) of the touching lattice (uniaxial strain:
one s < 1, two s = 1) keeps every particle a centre of symmetry, so forces still vanish;
but a shell splits (|F r_n| differs within it), so the stress is a sum over the
neighbour *vectors* r_n of one particle (each contact shared by two particles):

    sigma = -(1/(2 v)) sum_n F(D - |F r_n|) (F r_n) (x) (F r_n) / |F r_n|,

v = det(F) a0^3 / n_b.  For a law with history (micro.contact.SimilarityPlasticLaw) the
force of neighbour n depends on its largest overlap so far along the path, tracked per
vector by :func:`lattice_stress_path` (docs/model/dem.md "Die compaction").
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["lattice_shells", "lattice_constant", "shell_contact_alpha",
           "lattice_pressure_closed_form", "lattice_energy_closed_form",
           "lattice_coordination_closed_form", "lattice_neighbours", "lattice_stress_path",
           "lattice_uniaxial_stress_closed_form", "touching_alpha"]

_BASIS = {
    "sc": np.array([[0.0, 0.0, 0.0]]),
    "bcc": np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]),
    "fcc": np.array([[0.0, 0.0, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5], [0.5, 0.5, 0.0]]),
}


def _check_kind(kind: str) -> np.ndarray:
    if kind not in _BASIS:
        raise ValueError(f"kind = {kind!r} is not known; allowed {sorted(_BASIS)}")
    return _BASIS[kind]


def lattice_shells(kind: str, n_shells: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """(s_k, z_k): neighbour distances in units of a and their multiplicities."""
    basis = _check_kind(kind)
    r = np.arange(-4, 5)
    cells = np.array(np.meshgrid(r, r, r, indexing="ij")).reshape(3, -1).T.astype(float)
    pts = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    d = np.sqrt(np.sum(pts * pts, axis=1))
    d = d[d > 1e-12]
    d = d[d < 3.5]  # complete shells only
    key = np.round(d, 9)
    _, inv, z = np.unique(key, return_inverse=True, return_counts=True)
    s = np.sqrt(np.bincount(inv, weights=d * d) / z)  # exact shell radius (not the rounded key)
    return s[:n_shells], z[:n_shells]


def lattice_constant(kind: str, diameter: float, alpha):
    """Cubic lattice constant a [m] at distension alpha: a^3 = n_b alpha pi D^3 / 6."""
    nb = len(_check_kind(kind))
    return (nb * np.asarray(alpha, dtype=np.float64) * math.pi * diameter**3 / 6.0) ** (1 / 3)


def shell_contact_alpha(kind: str, shell: int) -> float:
    """alpha at which neighbour shell ``shell`` (0 = nearest) first touches: 6/(pi n_b s^3)."""
    nb = len(_check_kind(kind))
    s, _ = lattice_shells(kind, shell + 1)
    return 6.0 / (math.pi * nb * float(s[shell]) ** 3)


def _shell_sum(kind, law, diameter, alpha, what):
    if not (diameter > 0.0):
        raise ValueError(f"diameter = {diameter} m is out of range; allowed > 0")
    alpha = np.asarray(alpha, dtype=np.float64)
    if np.any(~(alpha > 0.0)):
        raise ValueError("alpha <= 0 is out of range; allowed > 0")
    s, z = lattice_shells(kind)
    nb = len(_BASIS[kind])
    a = lattice_constant(kind, diameter, alpha)
    R = 0.5 * diameter
    out = np.zeros_like(a)
    for sk, zk in zip(s, z, strict=True):
        r = sk * a
        delta = np.maximum(diameter - r, 0.0)
        if what == "p":
            term = zk * np.asarray(law.force(delta, R, R)) * r
        elif what == "e":
            term = zk * np.asarray(law.energy(delta, R, R))
        else:
            term = zk * (delta > 0.0)
        out = out + term
    if what == "p":
        return out / (6.0 * a**3 / nb)
    if what == "e":
        return 0.5 * out
    return out


def lattice_pressure_closed_form(kind: str, law, diameter: float, alpha):
    """Hydrostatic pressure p(alpha) [Pa] of a perfect touching-start lattice."""
    return _shell_sum(kind, law, diameter, alpha, "p")


def lattice_energy_closed_form(kind: str, law, diameter: float, alpha):
    """Stored contact energy per particle [J] of the affinely compressed lattice."""
    return _shell_sum(kind, law, diameter, alpha, "e")


def lattice_coordination_closed_form(kind: str, diameter: float, alpha):
    """Number of neighbours in contact per particle."""
    from micro.contact import LinearLaw

    return _shell_sum(kind, LinearLaw(1.0), diameter, alpha, "z")


def touching_alpha(kind: str) -> float:
    """alpha0 of the touching lattice (nearest neighbours at distance D)."""
    return shell_contact_alpha(kind, 0)


def lattice_neighbours(kind: str, reach: float = 3.5) -> np.ndarray:
    """Neighbour vectors (n, 3) of one lattice point in units of the cubic constant a,
    all with |r| < reach (every vector, not shells)."""
    basis = _check_kind(kind)
    m = int(np.ceil(reach)) + 1
    r = np.arange(-m, m + 1)
    cells = np.array(np.meshgrid(r, r, r, indexing="ij")).reshape(3, -1).T.astype(float)
    pts = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    d = np.sqrt(np.sum(pts * pts, axis=1))
    return pts[(d > 1e-12) & (d < reach)]


def lattice_stress_path(kind: str, law, diameter: float, stretch):
    """Virial stress, energy and coordination of a perfect lattice along an affine path.

    stretch (k, 3): diagonal stretches of the *touching* lattice (constant
    a0 = lattice_constant(kind, D, touching_alpha(kind))) at each point, in path order.
    Returns (alpha (k,), stress (k, 6) [Pa] Voigt xx,yy,zz,yz,xz,xy (compression
    negative), energy per particle (k,) [J], contacts per particle (k,)).  For a law with
    history (``law.has_history``) each neighbour vector keeps its largest overlap over
    the path so far (the same history as the DEM's per contact); the energy is then the
    work done on the contacts.
    """
    if not (diameter > 0.0):
        raise ValueError(f"diameter = {diameter} m is out of range; allowed > 0")
    st = np.atleast_2d(np.asarray(stretch, dtype=np.float64))
    if st.shape[1] != 3 or not np.all(np.isfinite(st)) or np.any(st <= 0.0):
        raise ValueError("stretch is out of range; allowed (k, 3) finite values > 0")
    nb = len(_check_kind(kind))
    a0 = float(lattice_constant(kind, diameter, touching_alpha(kind)))
    reach = 1.05 * diameter / (a0 * float(np.min(st)))
    nbr = lattice_neighbours(kind, max(reach, 1.0)) * a0  # (n, 3) [m]
    R = 0.5 * diameter
    history = bool(getattr(law, "has_history", False))
    dmax = np.zeros(len(nbr))
    k = st.shape[0]
    stress = np.zeros((k, 6))
    energy = np.zeros(k)
    z = np.zeros(k)
    alpha = touching_alpha(kind) * np.prod(st, axis=1)
    for p in range(k):
        r = nbr * st[p]
        dist = np.sqrt(np.sum(r * r, axis=1))
        delta = np.maximum(diameter - dist, 0.0)
        if history:
            dmax = np.maximum(dmax, delta)
            F = np.asarray(law.force(delta, R, R, delta_max=dmax))
            U = np.asarray(law.energy(delta, R, R, delta_max=dmax))
        else:
            F = np.asarray(law.force(delta, R, R))
            U = np.asarray(law.energy(delta, R, R))
        v = np.prod(st[p]) * a0**3 / nb
        g = -F / np.where(dist > 0.0, dist, 1.0) / (2.0 * v)
        full = g[:, None, None] * r[:, :, None] * r[:, None, :]
        S = full.sum(axis=0)
        stress[p] = [S[0, 0], S[1, 1], S[2, 2], S[1, 2], S[0, 2], S[0, 1]]
        energy[p] = 0.5 * float(np.sum(U))
        z[p] = float(np.sum(F > 0.0)) if history else float(np.sum(delta > 0.0))
    return alpha, stress, energy, z


def lattice_uniaxial_stress_closed_form(kind: str, law, diameter: float, alpha, axis: int = 0):
    """Stress (k, 6) [Pa] of the touching lattice compressed along ``axis`` only
    (uniaxial strain, die compaction) monotonically to each alpha (k,) in the given order
    (stretch alpha / alpha0 on that axis, 1 on the others; alpha0 = touching_alpha)."""
    if axis not in (0, 1, 2):
        raise ValueError(f"axis = {axis!r} is out of range; allowed 0, 1, 2")
    a = np.atleast_1d(np.asarray(alpha, dtype=np.float64))
    st = np.ones((a.shape[0], 3))
    st[:, axis] = a / touching_alpha(kind)
    return lattice_stress_path(kind, law, diameter, st)[1]
