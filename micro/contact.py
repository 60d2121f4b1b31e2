"""Normal contact laws between two spheres: force, energy, stiffness (SI units).

Every law here has the form F = A_ij g(delta, R_i, R_j), with the overlap
delta = gamma = R_i + R_j - r >= 0 [m] (paper Fig. 8), a pair prefactor A_ij that
depends only on the two materials, and a shape function g of the overlap and the radii:

=============  ====  =========================================  =========================
law            kind  g(delta, R_i, R_j)                         A_ij
=============  ====  =========================================  =========================
similarity     0     D*^2 (delta / D*)^p, p = 1 + 1/(2m)        K(m) kappa_ij
Hertz          1     sqrt(R*) delta^(3/2)                       4/3 E*_ij
linear         2     delta                                      k_ij
sim.-plastic   3     similarity on loading, elastic unloading   K(m) kappa_ij, E*_ij
                     from the largest overlap (history)
=============  ====  =========================================  =========================

R* = R_i R_j / (R_i + R_j) is the effective radius and D* = 2 R* the effective diameter
(D* = D for two equal spheres of diameter D).  The derivation of K(m), the choice of D*
and the mixing rules are in docs/model/contact.md.

The numba kernels see a law as ``(kind, params)`` with
``params = [exponent, n_materials, A_00, A_01, ..., A_(n-1)(n-1)]`` (row-major matrix):
exponent is m for the similarity law (unused otherwise).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from micro.contact_kinds import (
    KIND_HERTZ,
    KIND_LINEAR,
    KIND_SIMILARITY,
    KIND_SIMILARITY_PLASTIC,
)

__all__ = [
    "KIND_SIMILARITY",
    "KIND_HERTZ",
    "KIND_LINEAR",
    "KIND_SIMILARITY_PLASTIC",
    "SimilarityLaw",
    "SimilarityPlasticLaw",
    "HertzLaw",
    "LinearLaw",
    "similarity_prefactor",
    "similarity_contact_radius_factor",
    "similarity_mean_pressure_factor",
    "law_from_name",
]


def _as_tuple(name: str, value, unit: str, lo: float = 0.0, hi: float = math.inf,
              open_hi: bool = False) -> tuple[float, ...]:
    vals = (value,) if np.isscalar(value) else tuple(value)
    if len(vals) < 1:
        raise ValueError(f"{name} is empty; allowed one value per material")
    out = []
    for v in vals:
        v = float(v)
        ok = math.isfinite(v) and v > lo and (v < hi if open_hi else v <= hi)
        if not ok:
            rng = f"> {lo}" if hi == math.inf else f"{lo} < {name} {'<' if open_hi else '<='} {hi}"
            raise ValueError(f"{name} = {v}{' ' + unit if unit else ''} is out of range; "
                             f"allowed {rng}")
        out.append(v)
    return tuple(out)


def _effective_radius(R_i, R_j):
    R_i = np.asarray(R_i, dtype=np.float64)
    R_j = np.asarray(R_j, dtype=np.float64)
    if np.any(~(R_i > 0)) or np.any(~(R_j > 0)):
        raise ValueError("radius R_i or R_j <= 0 m is out of range; allowed > 0")
    return R_i * R_j / (R_i + R_j)


def _overlap(delta):
    d = np.asarray(delta, dtype=np.float64)
    if np.any(np.isnan(d)):
        raise ValueError("delta contains NaN; allowed finite overlaps [m]")
    return np.maximum(d, 0.0)


# ---------------------------------------------------------------------- similarity law
def _check_hardening_exponent(m) -> float:
    """m as float; ValueError unless 0 < m <= inf (m = inf is the rigid-plastic limit)."""
    m = float(m)
    if not (m > 0.0):  # also rejects NaN
        raise ValueError(f"m = {m} is out of range; allowed 0 < m <= inf")
    return m


def similarity_mean_pressure_factor(m: float) -> float:
    """alpha(m) = 3 * 6^(-1/m) in the mean contact pressure p_m = alpha kappa (a/R*)^(1/m).

    Rigid sphere of radius R* (two-sphere contact: the relative radius) indenting a
    half space of sigma = kappa eps^(1/m) (paper Eq. 31); p_m = F / (pi a^2) [Pa].
    Equivalently p_m = 3 kappa (a / (3 D*))^(1/m) with D* = 2 R*: Tabor's form, mean
    pressure 3 times the flow stress at the representative strain a/(3 D*)
    (Storakers, Biwa & Larsson 1997 Eq. 78 with n -> infinity, as transcribed in a
    secondary digest; docs/model/contact.md "Sources checked").  The fit is not exact
    at the ends: m = 1 gives 1/2, the exact (Hertz, nu = 1/2) value is 16/(9 pi) =
    0.566; m -> infinity gives 3 (Tabor; finite-element values are 2.8-3).
    m in (0, inf]; ValueError otherwise.
    """
    m = _check_hardening_exponent(m)
    return 3.0 * 6.0 ** (-1.0 / m)


def similarity_contact_radius_factor(m: float) -> float:
    """c^2(m) = 1.43 exp(-0.97/m): contact radius a^2 = 2 c^2 R* delta.

    Fit of the Biwa & Storakers (1995) similarity solution for a rigid sphere on a
    power-law half space; the same fit is used in an independent public contact code
    (docs/model/contact.md "Sources checked").  c^2 < 1 is sinking-in, c^2 > 1
    piling-up (a^2 = R* delta, c^2 = 1/2, is Hertz; a^2 = 2 R* delta, c^2 = 1, is the
    truncated sphere).  m = 1 gives 0.542 (exact Hertz: 1/2), m -> infinity gives
    1.43 (rigid-perfectly-plastic).  m in (0, inf]; ValueError otherwise.
    """
    m = _check_hardening_exponent(m)
    return 1.43 * math.exp(-0.97 / m)


def similarity_prefactor(m: float) -> float:
    """K(m) in F = K(m) kappa_ij D*^2 (delta/D*)^(1 + 1/(2m)) [dimensionless].

    delta = R_i + R_j - r is the total overlap, R* = R_i R_j/(R_i + R_j), D* = 2 R*,
    kappa_ij the series-combined strength (:meth:`SimilarityLaw.kappa_pair`).  Two
    spheres are a rigid sphere of radius R* indenting a half space of kappa_ij by the
    total overlap (Storakers, Biwa & Larsson 1997, Sec. 5).  From F = pi a^2 p_m with
    a^2 = 2 c^2 R* delta and p_m = alpha kappa (a/R*)^(1/m):
    F = pi alpha (2 c^2)^(1 + 1/(2m)) kappa R*^(1 - 1/(2m)) delta^(1 + 1/(2m)), so with
    R* = D*/2:  K(m) = pi alpha(m) (2 c^2(m))^(1 + 1/(2m)) 2^(-(1 - 1/(2m))).

    Limits (tested): m = 1 is Hertz for an incompressible linear solid (E = kappa,
    nu = 1/2): exact K = 16/(9 sqrt 2) = 1.2571, the fits give 1.2539 (-0.25 %);
    m -> infinity: K = 3 pi 1.43 = 13.477, F = 6 pi 1.43 kappa R* delta (constant
    mean pressure 3 kappa).  m in (0, inf]; ValueError otherwise.
    """
    m = _check_hardening_exponent(m)
    p = 1.0 + 0.5 / m
    c2 = similarity_contact_radius_factor(m)
    return math.pi * similarity_mean_pressure_factor(m) * (2.0 * c2) ** p * 2.0 ** (-(2.0 - p))


class _LawBase:
    kind: int
    #: True if the force depends on the contact's history (largest overlap so far)
    has_history = False

    # shape function g and its integral/derivative, vectorised NumPy
    def _pair_prefactor(self, mat_i: int, mat_j: int) -> float:
        n = self.n_materials
        if not (0 <= mat_i < n and 0 <= mat_j < n):
            raise ValueError(f"material index ({mat_i}, {mat_j}) is out of range; "
                             f"allowed 0..{n - 1}")
        return float(self.params[2 + mat_i * n + mat_j])

    @property
    def n_materials(self) -> int:
        return int(self.params[1])

    def force(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """Normal repulsive force F(delta) [N] for overlap delta [m] (0 for delta <= 0)."""
        A = self._pair_prefactor(mat_i, mat_j)
        return A * self._g(_overlap(delta), _effective_radius(R_i, R_j))

    def energy(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """Stored energy U(delta) = integral_0^delta F [J]; zero at first contact."""
        A = self._pair_prefactor(mat_i, mat_j)
        return A * self._G(_overlap(delta), _effective_radius(R_i, R_j))

    def stiffness(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """Contact stiffness dF/ddelta [N/m]."""
        A = self._pair_prefactor(mat_i, mat_j)
        return A * self._dg(_overlap(delta), _effective_radius(R_i, R_j))

    def max_overlap(self, R_i, R_j) -> float:
        """Largest overlap [m] the law accepts: min(R_i, R_j) (a centre inside the other)."""
        return float(np.minimum(R_i, R_j))

    def lammps_energy_expression(self, R_i: float | None = None, R_j: float | None = None,
                                 mat_i: int = 0, mat_j: int = 0) -> str:
        """Lepton *energy* expression U(r) [J] for ``pair_style lepton`` (fixed radii).

        Every law is F = A_ij g(delta, R*) with delta = R_i + R_j - r and
        R* = R_i R_j / (R_i + R_j); the energy is U = A_ij G(delta) with G' = g, so that
        F = -dU/dr (LAMMPS takes the force by Lepton's symbolic derivative).  The overlap
        enters as ``max(0, d - r)``, d = R_i + R_j, not as ``(d - r)^q * step(d - r)``:
        beyond contact but inside the cutoff (polydisperse pairs) a negative base to a
        fractional power is NaN in Lepton, and NaN * 0 is NaN.  Without radii
        (``R_i = R_j = None``) the expression uses ``radi``/``radj`` of
        ``pair_style lepton/sphere`` instead.
        """
        A = self._pair_prefactor(mat_i, mat_j)
        return self._lepton(A, R_i, R_j)

    def lammps_sphere_expression(self, mat_i: int = 0, mat_j: int = 0) -> str:
        """Energy expression with ``radi``/``radj`` for ``pair_style lepton/sphere``."""
        return self.lammps_energy_expression(None, None, mat_i, mat_j)


_LEPTON_OVERLAP = "max(0,radi+radj-r)"
"""Overlap delta [m] in Lepton for ``pair_style lepton/sphere``; 0 beyond contact."""


def _lepton_overlap(R_i: float, R_j: float) -> str:
    """Overlap delta [m] in Lepton for fixed radii [m]; 0 beyond contact."""
    return f"max(0,{R_i + R_j!r}-r)"


def _matrix_params(exponent: float, A: np.ndarray) -> np.ndarray:
    n = A.shape[0]
    out = np.empty(2 + n * n, dtype=np.float64)
    out[0] = exponent
    out[1] = n
    out[2:] = A.reshape(-1)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class SimilarityLaw(_LawBase):
    """Power-law similarity contact (paper Eq. 32; Storakers, Biwa & Larsson 1997).

    F = K(m) kappa_ij D*^2 (delta / D*)^(1 + 1/(2m))   [N]

    kappa [Pa] (one value, or one per material) and m (> 0) of sigma = kappa eps^(1/m)
    (paper Eq. 31).  Two spheres deform in series at the same contact pressure, so their
    compliances add: kappa_ij = (kappa_i^(-m) + kappa_j^(-m))^(-1/m) (for equal materials
    kappa_ii = 2^(-1/m) kappa; for m = 1 the Hertz-like 1/E* = 1/E_i + 1/E_j).  One m for
    all materials (different m do not mix in closed form; docs/model/contact.md).
    """

    kappa: float | tuple[float, ...] = 530e6
    m: float = 3.0

    def __post_init__(self) -> None:
        kap = _as_tuple("kappa", self.kappa, "Pa")
        if not (math.isfinite(float(self.m)) and float(self.m) > 0.0):
            raise ValueError(f"m = {self.m} is out of range; allowed > 0")
        object.__setattr__(self, "kappa", kap[0] if len(kap) == 1 else kap)
        object.__setattr__(self, "m", float(self.m))
        object.__setattr__(self, "_kap", kap)

    kind = KIND_SIMILARITY

    @property
    def exponent(self) -> float:
        """p = 1 + 1/(2m), the force exponent."""
        return 1.0 + 0.5 / self.m

    @property
    def K(self) -> float:
        """K(m), see :func:`similarity_prefactor`."""
        return similarity_prefactor(self.m)

    def kappa_pair(self, mat_i: int = 0, mat_j: int = 0) -> float:
        """kappa_ij = (kappa_i^-m + kappa_j^-m)^(-1/m) [Pa], computed without overflow."""
        ki, kj = self._kap[mat_i], self._kap[mat_j]
        kmin = min(ki, kj)
        return kmin * ((kmin / ki) ** self.m + (kmin / kj) ** self.m) ** (-1.0 / self.m)

    @property
    def params(self) -> np.ndarray:
        n = len(self._kap)
        A = np.array([[self.K * self.kappa_pair(i, j) for j in range(n)] for i in range(n)])
        return _matrix_params(self.m, A)

    def _g(self, d, Rs):
        Ds = 2.0 * Rs
        return Ds**2 * (d / Ds) ** self.exponent

    def _G(self, d, Rs):
        Ds = 2.0 * Rs
        p = self.exponent
        return Ds**3 * (d / Ds) ** (p + 1.0) / (p + 1.0)

    def _dg(self, d, Rs):
        Ds = 2.0 * Rs
        p = self.exponent
        return p * Ds * (d / Ds) ** (p - 1.0)

    def _lepton(self, A, R_i, R_j):
        # U = A D*^3 (delta/D*)^(p+1) / (p+1) = A D*^(2-p) delta^(p+1) / (p+1)
        p = self.exponent
        if R_i is None:
            Ds = "(2*radi*radj/(radi+radj))"
            return f"{A!r}*{Ds}^3*({_LEPTON_OVERLAP}/{Ds})^{p + 1.0!r}/{p + 1.0!r}"
        Ds = 2.0 * R_i * R_j / (R_i + R_j)
        C = A * Ds ** (2.0 - p) / (p + 1.0)
        return f"{C!r}*{_lepton_overlap(R_i, R_j)}^{p + 1.0!r}"


def _elastic_pair(name_E, E, nu, n: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(E, nu) per material, validated and broadcast to n materials."""
    E = _as_tuple(name_E, E, "Pa")
    nu = tuple(float(v) for v in ((nu,) if np.isscalar(nu) else nu))
    for v in nu:
        if not (math.isfinite(v) and -1.0 < v < 0.5):
            raise ValueError(f"nu = {v} is out of range; allowed -1 < nu < 0.5")
    if len(E) == 1 and n > 1:
        E = E * n
    if len(nu) == 1 and len(E) > 1:
        nu = nu * len(E)
    if len(E) != n or len(nu) != n:
        raise ValueError(f"{name_E} has {len(E)} and nu {len(nu)} values; allowed 1 or {n} "
                         "(one per material)")
    return E, nu


def _effective_modulus(E, nu, i: int, j: int) -> float:
    """E*_ij = 1 / ((1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j) [Pa] (Hertz)."""
    return 1.0 / ((1 - nu[i] ** 2) / E[i] + (1 - nu[j] ** 2) / E[j])


@dataclass(frozen=True)
class SimilarityPlasticLaw(SimilarityLaw):
    """Similarity loading, Mesarovic-Johnson elastic unloading: a contact with history.

    Loading (delta >= delta_max, the largest overlap so far): the similarity law,
    F_L = K(m) kappa_ij D*^2 (delta/D*)^(1 + 1/(2m)) (:class:`SimilarityLaw`).
    Unloading and reloading below delta_max: elastic unloading of the plastically
    indented contact (Mesarovic & Johnson 2000, the uniform-pressure case; the DEMsim
    model "Storakers-Mesarovic-Johnson" for m = infinity; derivation in
    docs/model/contact.md):

        a_m^2 = 2 c^2(m) R* delta_max,   p_0 = F_m / (pi a_m^2),   F_m = F_L(delta_max),
        h = min(2 p_0 a_m / E*_ij, delta_max)                      (elastic recovery),
        y = (delta_max - delta) / h,
        F = F_m (2/pi) (acos y - y sqrt(1 - y^2))   for y < 1,   0 for y >= 1,

    so the force vanishes at the residual overlap delta_r = delta_max - h > 0
    (permanent densification) and the unloading starts with the stiffness
    dF/ddelta = 4 F_m / (pi h) = 2 E* a_m (Sneddon's for any axisymmetric contact).
    ``h = delta_max`` where the elastic recovery would exceed the overlap (tiny
    overlaps, the elastic regime the rigid-plastic similarity law does not describe):
    then no permanent set.  E [Pa] and nu of the particles (one or one per material)
    give E*_ij only for the unloading.  ``energy`` is the work done on the contact
    (docs/model/contact.md): the loading work U_L(delta_max) minus what unloading has
    given back; at y >= 1 it is the dissipated work.
    """

    E: float | tuple[float, ...] = 200e9
    nu: float | tuple[float, ...] = 0.3

    kind = KIND_SIMILARITY_PLASTIC
    has_history = True

    def __post_init__(self) -> None:
        super().__post_init__()
        E, nu = _elastic_pair("E", self.E, self.nu, len(self._kap))
        object.__setattr__(self, "E", E[0] if len(set(E)) == 1 and len(E) == 1 else E)
        object.__setattr__(self, "nu", nu[0] if len(nu) == 1 else nu)
        object.__setattr__(self, "_E", E)
        object.__setattr__(self, "_nu", nu)

    def E_star(self, mat_i: int = 0, mat_j: int = 0) -> float:
        """Effective modulus E*_ij [Pa] of the unloading."""
        return _effective_modulus(self._E, self._nu, mat_i, mat_j)

    @property
    def params(self) -> np.ndarray:
        """[m, n, A_ij (n x n), E*_ij (n x n), c^2(m)] (micro/contact_kinds.py)."""
        n = len(self._kap)
        A = np.array([[self.K * self.kappa_pair(i, j) for j in range(n)] for i in range(n)])
        Es = np.array([[self.E_star(i, j) for j in range(n)] for i in range(n)])
        out = np.concatenate([[self.m, n], A.reshape(-1), Es.reshape(-1),
                              [similarity_contact_radius_factor(self.m)]])
        out.setflags(write=False)
        return out

    # ---------------------------------------------------------------- the unloading
    def _state(self, delta, R_i, R_j, mat_i, mat_j, delta_max):
        d = _overlap(delta)
        dm = d if delta_max is None else np.maximum(_overlap(delta_max), d)
        Rs = _effective_radius(R_i, R_j)
        A = self._pair_prefactor(mat_i, mat_j)
        return d, dm, Rs, A

    def recovery(self, delta_max, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """Elastic recovery h = min(2 F_m / (pi a_m E*), delta_max) [m] of a contact
        unloaded from delta_max; the residual overlap is delta_max - h."""
        dm = _overlap(delta_max)
        Rs = _effective_radius(R_i, R_j)
        Fm = self._pair_prefactor(mat_i, mat_j) * self._g(dm, Rs)
        am = np.sqrt(2.0 * similarity_contact_radius_factor(self.m) * Rs * dm)
        with np.errstate(divide="ignore", invalid="ignore"):
            hu = np.where(am > 0.0, 2.0 * Fm / (math.pi * np.where(am > 0, am, 1.0)
                                                * self.E_star(mat_i, mat_j)), 0.0)
        return np.minimum(hu, dm)

    def residual_overlap(self, delta_max, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """delta_r = delta_max - h [m]: where the unloaded contact carries no force."""
        return _overlap(delta_max) - self.recovery(delta_max, R_i, R_j, mat_i, mat_j)

    def unloading_stiffness(self, delta_max, R_i, R_j, mat_i: int = 0, mat_j: int = 0):
        """dF/ddelta = 4 F_m / (pi h) [N/m] at the start of unloading from delta_max
        (= 2 E* a_m unless the recovery was capped at delta_max)."""
        dm = _overlap(delta_max)
        Fm = self._pair_prefactor(mat_i, mat_j) * self._g(dm, _effective_radius(R_i, R_j))
        h = self.recovery(dm, R_i, R_j, mat_i, mat_j)
        return 4.0 * Fm / (math.pi * h)

    def _branches(self, delta, R_i, R_j, mat_i, mat_j, delta_max):
        d, dm, Rs, A = self._state(delta, R_i, R_j, mat_i, mat_j, delta_max)
        Fm = A * self._g(dm, Rs)
        h = self.recovery(dm, R_i, R_j, mat_i, mat_j)
        unload = d < dm
        with np.errstate(divide="ignore", invalid="ignore"):
            y = np.where(unload, (dm - d) / np.where(h > 0.0, h, 1.0), 0.0)
        y = np.minimum(y, 1.0)
        s = np.sqrt(1.0 - y * y)
        return d, dm, Rs, A, Fm, h, unload, y, s

    def force(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0, delta_max=None):
        """F [N] at overlap delta [m] of a contact whose largest overlap so far was
        delta_max [m] (None: delta itself, virgin loading)."""
        d, dm, Rs, A, Fm, h, unload, y, s = self._branches(delta, R_i, R_j, mat_i, mat_j,
                                                          delta_max)
        F_un = Fm * (2.0 / math.pi) * (np.arccos(y) - y * s)
        return np.where(unload, F_un, A * self._g(d, Rs))

    def energy(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0, delta_max=None):
        """Work done on the contact [J]: U_L(delta_max) - the work given back on unloading,
        U_L = F_L delta / (p + 1); at and beyond delta_r the dissipated work."""
        d, dm, Rs, A, Fm, h, unload, y, s = self._branches(delta, R_i, R_j, mat_i, mat_j,
                                                          delta_max)
        G = y * np.arccos(y) - s + s**3 / 3.0 + 2.0 / 3.0
        W_un = A * self._G(dm, Rs) - Fm * (2.0 / math.pi) * h * G
        return np.where(unload, W_un, A * self._G(d, Rs))

    def stiffness(self, delta, R_i, R_j, mat_i: int = 0, mat_j: int = 0, delta_max=None):
        """dF/ddelta [N/m] on the branch the contact is on."""
        d, dm, Rs, A, Fm, h, unload, y, s = self._branches(delta, R_i, R_j, mat_i, mat_j,
                                                          delta_max)
        with np.errstate(divide="ignore", invalid="ignore"):
            k_un = np.where(h > 0.0, 4.0 * Fm / (math.pi * np.where(h > 0.0, h, 1.0)) * s,
                            0.0)
        return np.where(unload, k_un, A * self._dg(d, Rs))

    def _lepton(self, A, R_i, R_j):
        raise ValueError("law = SimilarityPlasticLaw has history (largest overlap per "
                         "contact), which a Lepton or table pair style cannot hold; allowed "
                         "on LAMMPS only with pair = 'granular' (the MDR model, "
                         "docs/model/lammps.md)")


@dataclass(frozen=True)
class HertzLaw(_LawBase):
    """Hertz elastic contact: F = 4/3 E*_ij sqrt(R*) delta^(3/2) [N].

    E [Pa] and nu (one value or one per material); 1/E*_ij = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j.
    """

    E: float | tuple[float, ...] = 200e9
    nu: float | tuple[float, ...] = 0.3

    kind = KIND_HERTZ

    def __post_init__(self) -> None:
        E = _as_tuple("E", self.E, "Pa")
        nu = tuple(float(v) for v in ((self.nu,) if np.isscalar(self.nu) else self.nu))
        for v in nu:
            if not (math.isfinite(v) and -1.0 < v < 0.5):
                raise ValueError(f"nu = {v} is out of range; allowed -1 < nu < 0.5")
        if len(nu) == 1 and len(E) > 1:
            nu = nu * len(E)
        if len(nu) != len(E):
            raise ValueError(f"nu has {len(nu)} values; allowed {len(E)} to match E")
        object.__setattr__(self, "E", E[0] if len(E) == 1 else E)
        object.__setattr__(self, "nu", nu[0] if len(nu) == 1 else nu)
        object.__setattr__(self, "_E", E)
        object.__setattr__(self, "_nu", nu)

    def E_star(self, mat_i: int = 0, mat_j: int = 0) -> float:
        """Effective modulus E*_ij [Pa]."""
        return 1.0 / ((1 - self._nu[mat_i] ** 2) / self._E[mat_i]
                      + (1 - self._nu[mat_j] ** 2) / self._E[mat_j])

    @property
    def exponent(self) -> float:
        return 1.5

    @property
    def params(self) -> np.ndarray:
        n = len(self._E)
        A = np.array([[4.0 / 3.0 * self.E_star(i, j) for j in range(n)] for i in range(n)])
        return _matrix_params(1.0, A)

    def _g(self, d, Rs):
        return np.sqrt(Rs) * d**1.5

    def _G(self, d, Rs):
        return 0.4 * np.sqrt(Rs) * d**2.5

    def _dg(self, d, Rs):
        return 1.5 * np.sqrt(Rs) * np.sqrt(d)

    def _lepton(self, A, R_i, R_j):
        # U = (2/5) A sqrt(R*) delta^(5/2)
        if R_i is None:
            return f"{0.4 * A!r}*sqrt(radi*radj/(radi+radj))*{_LEPTON_OVERLAP}^2.5"
        Rs = R_i * R_j / (R_i + R_j)
        return f"{0.4 * A * math.sqrt(Rs)!r}*{_lepton_overlap(R_i, R_j)}^2.5"


@dataclass(frozen=True)
class LinearLaw(_LawBase):
    """Linear spring: F = k_ij delta [N]; k [N/m] one value or one per material.

    Mixed pairs: springs in series of twice the single stiffness,
    k_ij = 2 k_i k_j / (k_i + k_j) (k_ii = k_i).
    """

    k: float | tuple[float, ...] = 1.0

    kind = KIND_LINEAR

    def __post_init__(self) -> None:
        k = _as_tuple("k", self.k, "N/m")
        object.__setattr__(self, "k", k[0] if len(k) == 1 else k)
        object.__setattr__(self, "_k", k)

    @property
    def exponent(self) -> float:
        return 1.0

    @property
    def params(self) -> np.ndarray:
        k = self._k
        n = len(k)
        A = np.array([[2.0 * k[i] * k[j] / (k[i] + k[j]) for j in range(n)] for i in range(n)])
        return _matrix_params(1.0, A)

    def _g(self, d, Rs):
        return d * np.ones_like(Rs)

    def _G(self, d, Rs):
        return 0.5 * d * d * np.ones_like(Rs)

    def _dg(self, d, Rs):
        return np.where(d > 0.0, 1.0, 0.0) * np.ones_like(Rs)

    def _lepton(self, A, R_i, R_j):
        # U = A delta^2 / 2
        overlap = _LEPTON_OVERLAP if R_i is None else _lepton_overlap(R_i, R_j)
        return f"{0.5 * A!r}*{overlap}^2"


LAW_NAMES = ("similarity", "similarity-plastic", "hertz", "linear")


def law_from_name(name: str, kappa: float = 530e6, m: float = 3.0, E: float = 200e9,
                  nu: float = 0.3, k: float = 1.0e5):
    """Build a law by name (:data:`LAW_NAMES`) from CLI-style parameters
    ("similarity-plastic" takes kappa, m and, for its unloading, E, nu)."""
    if name == "similarity":
        return SimilarityLaw(kappa=kappa, m=m)
    if name == "similarity-plastic":
        return SimilarityPlasticLaw(kappa=kappa, m=m, E=E, nu=nu)
    if name == "hertz":
        return HertzLaw(E=E, nu=nu)
    if name == "linear":
        return LinearLaw(k=k)
    raise ValueError(f"law = {name!r} is not known; allowed {', '.join(LAW_NAMES)}")
