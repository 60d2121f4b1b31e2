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
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["lattice_shells", "lattice_constant", "shell_contact_alpha",
           "lattice_pressure_closed_form", "lattice_energy_closed_form",
           "lattice_coordination_closed_form"]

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
