"""Isotropic Hencky (logarithmic-strain) elasticity for diagonal deformation gradients.

The projectile of the paper (Section 4, Table 1) is modelled linear elastic; at finite
strain we read "linear" as linear in the logarithmic strain (Hencky):

    eps = log(F) (diagonal: eps_i = log F_i),
    W(F) = lam / 2 tr(eps)^2 + mu eps : eps          [J / m^3 of reference volume],
    tau = dW/d eps = lam tr(eps) I + 2 mu eps        (Kirchhoff stress),
    sigma = tau / J, J = F_1 F_2 F_3                  (Cauchy stress),
    P_i = dW/dF_i = tau_i / F_i                       (first Piola-Kirchhoff, Eq. 43).

For a general block-diagonal F (2D solvers) the same law is evaluated in the principal
axes of the left Cauchy-Green tensor b = F F^T (``macro.material.tensor2``):
eps_i = log(lambda_i) = log(b_i)/2, tau_i = lam tr(eps) + 2 mu eps_i, sigma = tau / J
rotated back to the frame. A diagonal F takes the diagonal formulas above.

The material-point call is :func:`hencky_update` (params ``[lam, mu, rho0]``, slots
``EL_*``), which also returns the spatial longitudinal wave speed bound
c = sqrt((lam + 2 mu + max_i |tau_i|) / rho0): along a principal axis dP_i/dF_i =
((lam + 2 mu) - tau_i) / F_i^2, so the Lagrangian speed is c_L,i <= sqrt((lam + 2 mu +
|tau_i|)/rho0) / F_i and the spatial one c_L,i F_i.

Derivations and deviations: ``docs/model/plunger_projectile.md``.
"""

import math

import numpy as np

from macro.jit import hot, kernel
from macro.material.tensor2 import det_block, left_cauchy_green, sym2_eigen, sym2_from_principal

EL_LAM = 0
"""Elastic params slot: Lame lambda [Pa]."""
EL_MU = 1
"""Elastic params slot: shear modulus mu [Pa]."""
EL_RHO0 = 2
"""Elastic params slot: reference density rho0 [kg/m3]."""
EL_N_PARAMS = 3

__all__ = [
    "EL_LAM",
    "EL_MU",
    "EL_RHO0",
    "hencky_update",
    "hencky_elastic_stress",
    "hencky_elastic_stress_reference",
    "hencky_energy_density",
    "lame_from_young_poisson",
    "bulk_modulus_from_young_poisson",
    "elastic_wave_speed",
]


@kernel
def hencky_elastic_stress(lam, mu, F11, F22, F33):
    """Cauchy stress [Pa] of isotropic Hencky elasticity for F = diag(F11, F22, F33).

    sigma_i = (lam tr(eps) + 2 mu eps_i) / J with eps_i = log F_i, J = F11 F22 F33.
    lam, mu: Lame constants [Pa]. A non-positive stretch (an inverted element) gives
    NaN in all three components; the caller checks finiteness (docs/architecture.md).
    """
    if not (F11 > 0.0 and F22 > 0.0 and F33 > 0.0):
        return math.nan, math.nan, math.nan
    e1 = math.log(F11)
    e2 = math.log(F22)
    e3 = math.log(F33)
    tr = e1 + e2 + e3
    inv_j = 1.0 / (F11 * F22 * F33)
    lt = lam * tr
    return (
        (lt + 2.0 * mu * e1) * inv_j,
        (lt + 2.0 * mu * e2) * inv_j,
        (lt + 2.0 * mu * e3) * inv_j,
    )


@hot(inline=True)
def hencky_update(params, F11, F12, F21, F22, F33):
    """(s11, s22, s33, s12, c): Cauchy stress [Pa] and spatial longitudinal wave speed
    [m/s] of Hencky elasticity (params ``[lam, mu, rho0]``) for the block-diagonal F.

    A diagonal F uses :func:`hencky_elastic_stress`; otherwise the principal axes of
    b = F F^T. NaN everywhere for an inverted F (J <= 0 or a non-positive stretch).
    """
    lam = params[EL_LAM]
    mu = params[EL_MU]
    rho0 = params[EL_RHO0]
    nan = math.nan
    if F12 == 0.0 and F21 == 0.0:
        s11, s22, s33 = hencky_elastic_stress(lam, mu, F11, F22, F33)
        J = F11 * F22 * F33
        tmax = max(abs(s11), abs(s22), abs(s33)) * J
        return s11, s22, s33, 0.0, math.sqrt(((lam + 2.0 * mu) + tmax) / rho0)
    J = det_block(F11, F12, F21, F22, F33)
    if not (J > 0.0 and F33 > 0.0):
        return nan, nan, nan, nan, nan
    b11, b22, b12, b33 = left_cauchy_green(F11, F12, F21, F22, F33)
    b1, b2, c2, s2 = sym2_eigen(b11, b22, b12)
    e1 = 0.5 * math.log(b1)
    e2 = 0.5 * math.log(b2)
    e3 = math.log(F33)
    lt = lam * (e1 + e2 + e3)
    t1 = lt + 2.0 * mu * e1
    t2 = lt + 2.0 * mu * e2
    t3 = lt + 2.0 * mu * e3
    s11, s22, s12 = sym2_from_principal(t1 / J, t2 / J, c2, s2)
    tmax = max(abs(t1), abs(t2), abs(t3))
    return s11, s22, t3 / J, s12, math.sqrt(((lam + 2.0 * mu) + tmax) / rho0)


def hencky_update_reference(params, F11, F12, F21, F22, F33):
    """NumPy twin of :func:`hencky_update`: the full 3x3 tensors, ``numpy.linalg.eigh``
    of b and the spectral sum (no diagonal shortcut)."""
    lam, mu, rho0 = (float(params[k]) for k in (EL_LAM, EL_MU, EL_RHO0))
    F = np.array([[F11, F12, 0.0], [F21, F22, 0.0], [0.0, 0.0, F33]], dtype=np.float64)
    J = float(np.linalg.det(F))
    if not (J > 0.0 and F33 > 0.0):
        return (math.nan,) * 5
    w, V = np.linalg.eigh(F @ F.T)
    eps = 0.5 * np.log(w)
    tau = lam * eps.sum() + 2.0 * mu * eps
    sig = (V * (tau / J)) @ V.T
    c = math.sqrt(((lam + 2.0 * mu) + float(np.max(np.abs(tau)))) / rho0)
    return float(sig[0, 0]), float(sig[1, 1]), float(sig[2, 2]), float(sig[0, 1]), c


def elastic_params(lam, mu, rho0):
    """Validated params ``[lam, mu, rho0]`` of :func:`hencky_update` (Pa, Pa, kg/m3)."""
    if not (np.isfinite(rho0) and rho0 > 0.0):
        raise ValueError(f"rho0 = {rho0} kg/m^3 is out of range; allowed > 0 (finite)")
    if not (np.isfinite(mu) and mu >= 0.0):
        raise ValueError(f"mu = {mu} Pa is out of range; allowed >= 0 (finite)")
    if not (np.isfinite(lam) and lam + 2.0 * mu > 0.0):
        raise ValueError(f"lam = {lam} Pa is out of range; allowed lam + 2 mu > 0")
    return np.array([lam, mu, rho0], dtype=np.float64)


def hencky_elastic_stress_reference(lam, mu, F11, F22, F33):
    """NumPy reference twin of :func:`hencky_elastic_stress` (same signature and result)."""
    F = np.array([F11, F22, F33], dtype=np.float64)
    if not np.all(F > 0.0):
        return math.nan, math.nan, math.nan
    eps = np.log(F)
    tau = lam * eps.sum() * np.ones(3) + 2.0 * mu * eps
    sigma = tau / np.prod(F)
    return float(sigma[0]), float(sigma[1]), float(sigma[2])


def hencky_energy_density(lam, mu, F11, F22, F33):
    """Hencky stored energy W = lam/2 tr(eps)^2 + mu eps:eps [J/m^3 reference volume]."""
    eps = np.log(np.array([F11, F22, F33], dtype=np.float64))
    return float(0.5 * lam * eps.sum() ** 2 + mu * np.dot(eps, eps))


def _check_young_poisson(E, nu):
    if not (np.isfinite(E) and E > 0.0):
        raise ValueError(f"E = {E} Pa is out of range; allowed > 0 (finite)")
    if not (np.isfinite(nu) and -1.0 < nu < 0.5):
        raise ValueError(f"nu = {nu} is out of range; allowed -1 < nu < 0.5")


def lame_from_young_poisson(E, nu):
    """Lame constants (lam, mu) [Pa] from Young's modulus E [Pa] and Poisson ratio nu.

    lam = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)).
    """
    _check_young_poisson(E, nu)
    lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    mu = E / (2.0 * (1.0 + nu))
    return float(lam), float(mu)


def bulk_modulus_from_young_poisson(E, nu):
    """Bulk modulus K = E / (3 (1 - 2 nu)) [Pa]."""
    _check_young_poisson(E, nu)
    return float(E / (3.0 * (1.0 - 2.0 * nu)))


def elastic_wave_speed(lam, mu, rho0):
    """Longitudinal (uniaxial-strain) wave speed sqrt((lam + 2 mu) / rho0) [m/s].

    This is the small-strain speed of the Hencky material of this module; rho0 in kg/m^3.
    """
    if not (np.isfinite(rho0) and rho0 > 0.0):
        raise ValueError(f"rho0 = {rho0} kg/m^3 is out of range; allowed > 0 (finite)")
    if not (np.isfinite(mu) and mu >= 0.0):
        raise ValueError(f"mu = {mu} Pa is out of range; allowed >= 0 (finite)")
    M = lam + 2.0 * mu
    if not (np.isfinite(M) and M > 0.0):
        raise ValueError(f"lam + 2 mu = {M} Pa is out of range; allowed > 0 (finite)")
    return float(math.sqrt(M / rho0))
