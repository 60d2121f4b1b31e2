"""The "asymptotic" fit (coupling.fit): p ~ A (alpha0 - alpha)^(1 + 1/(2m)) at first
contact, where the Eq. 64 polynomial has a finite slope."""

import numpy as np
import pytest

from coupling.fit import fit_law
from micro.closed_form import lattice_pressure_closed_form
from micro.contact import SimilarityLaw

A0 = 8.0 / (np.pi * np.sqrt(3.0))
E = 1.0 + 1.0 / 6.0  # m = 3
DELTA = np.array([1e-4, 1e-5])


def log_slope(law):
    """d ln p / d ln(alpha0 - alpha) between alpha0 - 1e-4 and alpha0 - 1e-5."""
    q = law.pressure(A0 - DELTA)
    return float(np.diff(np.log(q))[0] / np.diff(np.log(DELTA))[0])


def test_asymptotic_fit_of_a_power_times_a_linear_factor_is_exact():
    """p = A d^e (1 + b d)^e, d = alpha0 - alpha: w = p^(1/e) is a quadratic in alpha,
    so order 2 reproduces it and its A to round-off."""
    A, b = 4e8, 1.5
    a = np.linspace(1.0, A0, 25)
    d = A0 - a
    p = A * d ** E * (1.0 + b * d) ** E
    law, rep = fit_law(a, p, kind="asymptotic", order=2, m=3.0, alpha0=A0)
    assert rep.max_rel_residual < 1e-10
    assert law.provenance["fit"]["asymptote"]["A_Pa"] == pytest.approx(A, rel=1e-9)
    assert law.provenance["fit"]["asymptote"]["e"] == E


def test_asymptotic_fit_of_the_bcc_similarity_lattice_keeps_the_onset_exponent():
    """On the BCC shell-sum closed form (kappa = 530 MPa, m = 3) the asymptotic fit starts
    as (alpha0 - alpha)^(7/6) with the closed form's prefactor; Eq. 64 starts linearly."""
    a = np.linspace(1.0, A0, 41)
    p = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 1e-4, a)
    asym, rep = fit_law(a, p, kind="asymptotic", m=3.0, alpha0=A0)
    poly, _ = fit_law(a, p, kind="polynomial", alpha0=A0)
    assert rep.max_rel_residual < 1e-3
    assert log_slope(asym) == pytest.approx(E, abs=1e-3)
    assert log_slope(poly) == pytest.approx(1.0, abs=1e-3)
    d = 1e-6
    A_exact = lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, 3.0), 1e-4,
                                           np.array([A0 - d]))[0] / d ** E
    assert asym.provenance["fit"]["asymptote"]["A_Pa"] == pytest.approx(A_exact, rel=5e-3)


def test_asymptotic_fit_needs_the_exponent():
    a = np.linspace(1.0, A0, 10)
    with pytest.raises(ValueError, match="asymptotic.*needs the similarity exponent m"):
        fit_law(a, (A0 - a) ** 2, kind="asymptotic", alpha0=A0)
