"""Contact laws: derivative identities, exponents, scaling, mixing, LAMMPS expressions."""

import math

import numpy as np
import pytest

from micro.contact import (
    HertzLaw,
    LinearLaw,
    SimilarityLaw,
    similarity_contact_radius_factor,
    similarity_mean_pressure_factor,
    similarity_prefactor,
)

R = 25e-6
LAWS = [SimilarityLaw(530e6, 3.0), SimilarityLaw(1e6, 1.0), SimilarityLaw(1e10, 20.0),
        HertzLaw(200e9, 0.3), LinearLaw(1e5)]


@pytest.mark.parametrize("law", LAWS, ids=lambda x: repr(x))
@pytest.mark.parametrize("radii", [(R, R), (R, 0.4 * R)])
def test_force_is_derivative_of_energy_and_stiffness_of_force(law, radii):
    Ri, Rj = radii
    for delta in (1e-3 * R, 3e-2 * R, 0.2 * R):
        h = 1e-6 * delta
        dE = (law.energy(delta + h, Ri, Rj) - law.energy(delta - h, Ri, Rj)) / (2 * h)
        assert dE == pytest.approx(law.force(delta, Ri, Rj), rel=1e-8)
        # F = -dE/dr with r = R_i + R_j - delta
        r = Ri + Rj - delta
        hr = 1e-3 * delta  # r is large next to delta: a wider step against round-off
        dEdr = (law.energy(Ri + Rj - (r + hr), Ri, Rj)
                - law.energy(Ri + Rj - (r - hr), Ri, Rj)) / (2 * hr)
        assert -dEdr == pytest.approx(law.force(delta, Ri, Rj), rel=1e-5)
        dF = (law.force(delta + h, Ri, Rj) - law.force(delta - h, Ri, Rj)) / (2 * h)
        assert dF == pytest.approx(law.stiffness(delta, Ri, Rj), rel=1e-7)


def test_zero_at_first_contact_and_no_tension():
    for law in LAWS:
        assert law.force(0.0, R, R) == 0.0
        assert law.energy(0.0, R, R) == 0.0
        assert law.force(-1e-6, R, R) == 0.0


def _loglog_slope(law, d1=1e-4 * R, d2=1e-3 * R):
    return math.log(law.force(d2, R, R) / law.force(d1, R, R)) / math.log(d2 / d1)


def test_m1_has_hertz_exponent_and_exponent_formula():
    assert _loglog_slope(SimilarityLaw(1e9, 1.0)) == pytest.approx(1.5, abs=1e-12)
    assert _loglog_slope(HertzLaw(1e9, 0.3)) == pytest.approx(1.5, abs=1e-12)
    for m in (2.0, 3.0, 7.0):
        assert _loglog_slope(SimilarityLaw(1e9, m)) == pytest.approx(1 + 0.5 / m, abs=1e-12)


def test_m_to_infinity_is_linear_with_constant_mean_pressure():
    law = SimilarityLaw(1e8, 1e9)
    assert _loglog_slope(law) == pytest.approx(1.0, abs=1e-8)
    # mean pressure over the contact area a^2 = 2 c^2 R* delta tends to alpha kappa_ii,
    # alpha -> 3 (Tabor), kappa_ii -> kappa
    Rs = 0.5 * R
    for delta in (1e-3 * R, 1e-1 * R):
        a2 = 2 * similarity_contact_radius_factor(law.m) * Rs * delta
        pm = law.force(delta, R, R) / (math.pi * a2)
        assert pm == pytest.approx(3.0 * 1e8, rel=1e-6)


def test_prefactor_reproduces_indentation_similarity_solution():
    # F = pi a^2 alpha kappa_ij (a/R*)^(1/m), a^2 = 2 c^2 R* delta (Biwa & Storakers)
    for m in (1.0, 3.0, 10.0):
        law = SimilarityLaw(530e6, m)
        Ri, Rj, delta = R, 0.7 * R, 1e-2 * R
        Rs = Ri * Rj / (Ri + Rj)
        a = math.sqrt(2 * similarity_contact_radius_factor(m) * Rs * delta)
        F = math.pi * a * a * similarity_mean_pressure_factor(m) * law.kappa_pair() * (a / Rs) ** (1 / m)
        assert law.force(delta, Ri, Rj) == pytest.approx(F, rel=1e-12)
    assert similarity_prefactor(3.0) == pytest.approx(SimilarityLaw(1.0, 3.0).K)


def test_kappa_and_diameter_scaling():
    law = SimilarityLaw(530e6, 3.0)
    law2 = SimilarityLaw(2 * 530e6, 3.0)
    assert law2.force(1e-7, R, R) == pytest.approx(2 * law.force(1e-7, R, R), rel=1e-13)
    # F = K kappa D*^2 f(delta / D*): scaling all lengths by s scales F by s^2, E by s^3
    s = 7.0
    assert law.force(s * 1e-7, s * R, s * R) == pytest.approx(s**2 * law.force(1e-7, R, R),
                                                              rel=1e-12)
    assert law.energy(s * 1e-7, s * R, s * R) == pytest.approx(
        s**3 * law.energy(1e-7, R, R), rel=1e-12)


def test_mixing_rules():
    m = 3.0
    one = SimilarityLaw(1e9, m)
    assert one.kappa_pair() == pytest.approx(2 ** (-1 / m) * 1e9)
    two = SimilarityLaw((1e9, 3e8), m)
    k01 = (1e9 ** -m + 3e8 ** -m) ** (-1 / m)
    assert two.kappa_pair(0, 1) == pytest.approx(k01) == two.kappa_pair(1, 0)
    assert two.force(1e-7, R, R, 0, 1) == pytest.approx(two.force(1e-7, R, R, 1, 0))
    # no overflow for large m and kappa
    big = SimilarityLaw((1e10, 1e6), 20.0)
    assert np.all(np.isfinite(big.params))
    # Hertz: 1/E* = sum (1 - nu^2)/E
    h = HertzLaw((200e9, 70e9), (0.3, 0.33))
    assert h.E_star(0, 1) == pytest.approx(1 / ((1 - 0.09) / 200e9 + (1 - 0.33**2) / 70e9))
    assert LinearLaw((1.0, 3.0)).params[2:].reshape(2, 2)[0, 1] == pytest.approx(1.5)


@pytest.mark.parametrize("bad", [dict(kappa=-1.0), dict(kappa=0.0), dict(m=0.0), dict(m=-2.0),
                                 dict(kappa=float("nan")), dict(m=float("inf"))])
def test_invalid_similarity_inputs_raise(bad):
    kw = dict(kappa=530e6, m=3.0)
    kw.update(bad)
    with pytest.raises(ValueError, match="kappa|m ="):
        SimilarityLaw(**kw)


def test_invalid_other_inputs_raise():
    with pytest.raises(ValueError, match="E ="):
        HertzLaw(E=-1.0)
    with pytest.raises(ValueError, match="nu ="):
        HertzLaw(E=1e9, nu=0.5)
    with pytest.raises(ValueError, match="k ="):
        LinearLaw(k=0.0)
    with pytest.raises(ValueError, match="radius"):
        SimilarityLaw().force(1e-7, 0.0, R)


def _lepton_eval(expr, r, radi=None, radj=None):
    py = expr.replace("^", "**")
    env = {"r": r, "radi": radi, "radj": radj, "step": lambda x: 1.0 if x > 0 else 0.0,
           "sqrt": math.sqrt, "max": max}
    return eval(py, {"__builtins__": {}}, env)  # noqa: S307 - test of our own expression


@pytest.mark.parametrize("law", LAWS, ids=lambda x: repr(x))
def test_lammps_energy_expressions(law):
    Ri, Rj = R, 0.6 * R
    e_fixed = law.lammps_energy_expression(Ri, Rj)
    e_sphere = law.lammps_sphere_expression()
    for delta in (1e-3 * R, 5e-2 * R):
        r = Ri + Rj - delta
        E = law.energy(delta, Ri, Rj)
        assert _lepton_eval(e_fixed, r) == pytest.approx(E, rel=1e-10)
        assert _lepton_eval(e_sphere, r, Ri, Rj) == pytest.approx(E, rel=1e-10)
        h = 1e-7 * delta
        F = -(_lepton_eval(e_fixed, r + h) - _lepton_eval(e_fixed, r - h)) / (2 * h)
        assert F == pytest.approx(law.force(delta, Ri, Rj), rel=1e-6)
    assert _lepton_eval(e_fixed, Ri + Rj + 1e-9) == 0.0


@pytest.mark.parametrize("law", LAWS, ids=lambda x: repr(x))
def test_lammps_energy_expressions_are_real_zero_beyond_contact(law):
    """Beyond contact but inside a cutoff the energy is a real 0, not a negative base to a
    fractional power (NaN in Lepton, a complex number in Python) times step() = 0."""
    Ri, Rj = R, 0.6 * R
    for r in (1.001 * (Ri + Rj), 2.0 * (Ri + Rj)):
        for e in (_lepton_eval(law.lammps_energy_expression(Ri, Rj), r),
                  _lepton_eval(law.lammps_sphere_expression(), r, Ri, Rj)):
            assert isinstance(e, float) and e == 0.0
