"""The peers' p-alpha crush curves (Herrmann 1969; Jutzi, Benz & Michel 2008 as Spheral's
PalphaPorosity): closed forms, round trips, slopes, twins and refusals."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from macro.material.crush import evaluate as ev
from macro.material.crush import herrmann as hm
from macro.material.crush import jutzi as jz
from macro.material.crush.kinds import KIND_HERRMANN, KIND_JUTZI

HERRMANN = hm.herrmann_params(246.6e6, 707.6e6, 1.0 / 0.7, 2.0)
# Spheral's PlanarCompaction-1d inputs (Jutzi et al. 2008, test 1): porous Al
JUTZI_AL = jz.jutzi_params(80e6, 700e6, 1.275, 5350.0, 4110.0, 2700.0)
# a law with a transition branch (Pt > Pe, n1 > 0) and a separate alphat
JUTZI_T = jz.jutzi_params(50e6, 900e6, 1.5, 4000.0, 2500.0, 2000.0, Pt=300e6, alphat=1.25,
                          n1=1.5, n2=3.0)


def test_herrmann_is_herrmanns_quadratic_and_rigid_below_pe():
    pe, ps, a0, _ = HERRMANN
    assert ev.crush_alpha(KIND_HERRMANN, HERRMANN, 0.5 * pe) == a0
    assert ev.crush_alpha(KIND_HERRMANN, HERRMANN, ps) == 1.0
    p = 0.5 * (pe + ps)
    assert ev.crush_alpha(KIND_HERRMANN, HERRMANN, p) == pytest.approx(1 + (a0 - 1) * 0.25,
                                                                       rel=1e-15)
    assert ev.crush_pressure(KIND_HERRMANN, HERRMANN, a0) == pe
    assert ev.crush_alpha0(KIND_HERRMANN, HERRMANN) == a0


@pytest.mark.parametrize("kind,params", [(KIND_HERRMANN, HERRMANN), (KIND_JUTZI, JUTZI_AL),
                                         (KIND_JUTZI, JUTZI_T)])
def test_round_trip_and_slope_against_finite_differences(kind, params):
    a0 = params[2]
    for a in np.linspace(1.002, a0 * (1 - 1e-6), 37):
        p = ev.crush_pressure(kind, params, a)
        assert ev.crush_alpha(kind, params, p) == pytest.approx(a, rel=1e-12, abs=1e-12)
        h = 1e-7 * (a - 1)
        fd = (ev.crush_pressure(kind, params, a + h) - ev.crush_pressure(kind, params, a - h)) / (
            2 * h)
        assert ev.crush_dpdalpha(kind, params, a) == pytest.approx(fd, rel=1e-5)


def test_herrmann_kernel_equals_numpy_twin():
    ps = np.linspace(0.0, 900e6, 41)
    np.testing.assert_allclose([ev.crush_alpha(KIND_HERRMANN, HERRMANN, p) for p in ps],
                               hm.herrmann_alpha_np(HERRMANN, ps), rtol=1e-15)
    a = np.linspace(1.0, HERRMANN[2], 41)
    np.testing.assert_allclose([ev.crush_pressure(KIND_HERRMANN, HERRMANN, x) for x in a],
                               hm.herrmann_pressure_np(HERRMANN, a), rtol=1e-14)


@pytest.mark.parametrize("params", [JUTZI_AL, JUTZI_T])
def test_jutzi_kernel_equals_the_solve_ivp_twin(params):
    """The closed-form elastic branch against Spheral's way (integrating Jutzi's
    dalpha/dp = alpha^2/K0 (1 - 1/h^2) with solve_ivp), the plastic branches as printed."""
    for p in np.concatenate([np.linspace(1e3, params[jz.JZ_PE] * 0.999, 7),
                             np.linspace(params[jz.JZ_PE], params[jz.JZ_PS] * 1.1, 9)]):
        assert jz.jutzi_alpha(params, p) == pytest.approx(jz.jutzi_alpha_reference(params, p),
                                                          rel=1e-11)


def test_jutzi_alphae_is_the_fixed_point_and_the_branches_join():
    """alpha(Pe) from the elastic branch (whose h uses alphae) is alphae; the plastic law
    at Pe gives alphae too, so alpha(p) is continuous there; the elastic slope at alpha0
    is Jutzi's dp/dalpha = K0 h^2 / (alpha^2 (h^2 - 1)) with h(alpha0)."""
    for P in (JUTZI_AL, JUTZI_T):
        pe, ae = P[jz.JZ_PE], P[jz.JZ_ALPHAE]
        assert jz.jutzi_elastic_pressure(P, ae) == pytest.approx(pe, rel=1e-12)
        below = ev.crush_alpha(KIND_JUTZI, P, pe * (1 - 1e-12))
        above = ev.crush_alpha(KIND_JUTZI, P, pe * (1 + 1e-12))
        assert below == pytest.approx(above, abs=1e-10)
        a0, K0, c0, cs = P[2], P[jz.JZ_K0], P[jz.JZ_C0], P[jz.JZ_CS0]
        h = 1 + (a0 - 1) * (c0 - cs) / (cs * (ae - 1))
        assert ev.crush_dpdalpha(KIND_JUTZI, P, a0) == pytest.approx(
            K0 * h * h / (a0 * a0 * (h * h - 1)), rel=1e-12)
    # porous Al of the Spheral test: alphae near alpha0 (elastic compaction to 80 MPa)
    assert JUTZI_AL[jz.JZ_ALPHAE] == pytest.approx(1.27383, abs=1e-5)


def test_jutzi_elastic_closed_form_against_quadrature():
    P = JUTZI_T
    a0, ae, K0, c0, cs = P[2], P[jz.JZ_ALPHAE], P[jz.JZ_K0], P[jz.JZ_C0], P[jz.JZ_CS0]

    def dpda(s):
        h = 1 + (s - 1) * (c0 - cs) / (cs * (ae - 1))
        return K0 * h * h / (s * s * (h * h - 1))

    for a in np.linspace(ae, a0, 5)[:-1]:
        q, _ = quad(dpda, a0, a, epsabs=0, epsrel=1e-13)
        assert jz.jutzi_elastic_pressure(P, a) == pytest.approx(q, rel=1e-11)


def test_rigid_elastic_branch_when_c0_equals_cs0():
    P = jz.jutzi_params(80e6, 700e6, 1.275, 5350.0, 5350.0, 2700.0)
    assert P[jz.JZ_ALPHAE] == 1.275
    assert ev.crush_alpha(KIND_JUTZI, P, 79e6) == 1.275
    assert ev.crush_pressure(KIND_JUTZI, P, 1.275) == 80e6


@pytest.mark.parametrize("kw,key", [
    (dict(Pe=-1.0, Ps=1e9, alpha0=1.4), "Pe"),
    (dict(Pe=1e8, Ps=1e8, alpha0=1.4), "Ps"),
    (dict(Pe=1e8, Ps=1e9, alpha0=1.0), "alpha0"),
    (dict(Pe=1e8, Ps=1e9, alpha0=1.4, n=0.1), "n"),
    (dict(Pe=1e8, Ps=math.nan, alpha0=1.4), "Ps"),
])
def test_herrmann_refuses_bad_input_naming_the_key(kw, key):
    with pytest.raises(ValueError, match=f"herrmann: {key} ="):
        hm.herrmann_params(**kw)


@pytest.mark.parametrize("kw,key", [
    (dict(c0=6000.0), "c0"),
    (dict(Pt=900e6), "Pt"),
    (dict(alphat=1.3), "alphat"),
    (dict(n2=0.0), "n2"),
    (dict(Pe=2e10, Ps=5e10), "Pe"),
    (dict(c0=1000.0), "Pe"),
])
def test_jutzi_refuses_bad_input_naming_the_key(kw, key):
    base = dict(Pe=80e6, Ps=700e6, alpha0=1.275, cS0=5350.0, c0=4110.0, rho_s0=2700.0)
    base.update(kw)
    with pytest.raises(ValueError, match=f"jutzi: {key} ="):
        jz.jutzi_params(**base)
