"""Cuitino-Ortiz J2 viscoplasticity (Eqs. 16-19): closed forms, identities, twin."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from macro.material.strength import (
    J2_DW_P,
    J2_EPS_P,
    J2_EPS_P_RATE,
    J2_G,
    J2_G_N,
    J2_P1,
    J2_P3,
    J2_SIGMA_EQ,
    j2_flow_stress,
    j2_initial_state,
    j2_params,
    j2_state_size,
    j2_update,
    j2_update_reference,
)

SIGMA0 = 90e6  # Pa, Section 4
EPS0 = 0.01  # reference plastic strain: not in the paper; a test value
MU = 20e9  # Pa, of the order of the porous Ni/Al shear modulus


def paper_params(eps0=EPS0, epsdot0=1.0, n=10.0, m=200.0):
    return j2_params(SIGMA0, eps0, epsdot0, n, m)


def uniaxial_history(params, strains, dt, mu=MU, beta_c=0.0, kernel=j2_update):
    """Drive F = diag(1 + D, 1 - beta_c D, 1) (Eq. 65) through the given D values."""
    st = j2_initial_state(params)
    out = []
    for D in strains:
        d = kernel(params, st, 1.0 + D, 0.0, 0.0, 1.0 - beta_c * D, 1.0, dt, mu)
        out.append((np.array(d[:3]), st.copy()))
    return out


def test_layout_and_initial_state():
    p = paper_params()
    st = j2_initial_state(p)
    assert st.shape == (j2_state_size(),)
    assert np.all(st[J2_P1 : J2_P3 + 1] == 0.0)  # log F^p = 0
    assert st[J2_G] == SIGMA0 and st[J2_G_N] == SIGMA0 and st[J2_EPS_P] == 0.0


def test_flow_stress_eq19():
    p = paper_params()
    assert j2_flow_stress(p, 0.0) == SIGMA0
    assert j2_flow_stress(p, EPS0) == pytest.approx(SIGMA0 * 2.0**0.1, rel=1e-15)


def test_elastic_below_yield_is_hencky_deviator():
    p = paper_params()
    st = j2_initial_state(p)
    D = -0.5 * SIGMA0 / (2 * MU)  # half the uniaxial-strain yield strain
    F = np.array([1.0 + D, 1.0, 1.0])
    d = np.array(j2_update(p, st, F[0], 0.0, 0.0, F[1], F[2], 1e-8, MU)[:3])
    e = np.log(F)
    assert np.allclose(d, 2 * MU * (e - e.mean()) / np.prod(F), rtol=1e-14, atol=1e-6)
    assert st[J2_EPS_P] == 0.0 and st[J2_EPS_P_RATE] == 0.0 and st[J2_DW_P] == 0.0
    assert np.all(st[J2_P1 : J2_P3 + 1] == 0.0)  # log F^p = 0


def test_plastic_flow_is_isochoric_det_fp_is_one():
    p = paper_params()
    rng = np.random.default_rng(4)
    st = j2_initial_state(p)
    F = np.ones(3)
    for _ in range(300):
        F = np.clip(F * np.exp(rng.normal(0.0, 0.01, 3)), 0.4, 2.0)
        j2_update(p, st, F[0], 0.0, 0.0, F[1], F[2], 1e-7, MU)
    assert st[J2_EPS_P] > 0.1
    assert np.sum(st[J2_P1 : J2_P3 + 1]) == pytest.approx(0.0, abs=1e-13)  # det F^p = 1


@pytest.mark.parametrize("dt", [1e-12, 1e-9, 1e-6, 1e-2, 1e3])
@pytest.mark.parametrize("overstress", [1e-9, 1e-4, 0.1, 10.0])
def test_converged_stress_sits_on_rate_dependent_yield_surface(dt, overstress):
    """sqrt(3/2) |tau'| = g(eps_p_{n+1}) (dep / (epsdot0 dt) + 1)^(1/m) (Eqs. 18-19), from
    barely past yield to far past it, at time steps over fifteen decades."""
    p = paper_params()
    st = j2_initial_state(p)
    # pure shear-like F: sqrt(3/2)|tau'_tr| = 2 sqrt(3) mu a for F = diag(e^a, e^-a, 1)
    a = SIGMA0 * (1.0 + overstress) / (2.0 * math.sqrt(3.0) * MU)
    F = np.array([math.exp(-a), math.exp(a), 1.0])
    d = np.array(j2_update(p, st, F[0], 0.0, 0.0, F[1], F[2], dt, MU)[:3])
    tau = d * np.prod(F)
    sig = math.sqrt(1.5 * np.dot(tau, tau))
    dep = st[J2_EPS_P]
    assert dep > 0
    rate_factor = (dep / (1.0 * dt) + 1.0) ** (1.0 / 200.0)
    assert sig == pytest.approx(j2_flow_stress(p, dep) * rate_factor, rel=1e-12)
    assert st[J2_SIGMA_EQ] == pytest.approx(sig, rel=1e-12)
    assert st[J2_G] == pytest.approx(j2_flow_stress(p, dep), rel=1e-15)
    assert st[J2_EPS_P_RATE] == pytest.approx(dep / dt, rel=1e-15)
    # radial return: the trial direction is kept
    e = np.log(F)
    dev = e - e.mean()
    assert np.allclose(tau / np.linalg.norm(tau), dev / np.linalg.norm(dev), atol=1e-14)


def test_uniaxial_strain_matches_rate_independent_closed_form():
    """beta_c = 0, epsdot0 -> infinity (rate factor 1): with e = log F11 < 0 and the axial
    plastic log strain -eps_p, the deviator gives tau11 - tau22 = -(2 mu |e| - 3 mu eps_p),
    so on the yield surface 2 mu |e| - 3 mu eps_p = g(eps_p) and sigma11 - sigma22 = -g / J.
    First yield (the Hugoniot elastic limit) at |e| = sigma0 / (2 mu)."""
    p = paper_params(epsdot0=1e300)
    e_hel = SIGMA0 / (2 * MU)
    D = np.expm1(-np.linspace(0.0, 0.2, 401)[1:])
    hist = uniaxial_history(p, D, dt=1e-7)
    for Dk, (d, st) in zip(D, hist, strict=True):
        e = abs(math.log1p(Dk))
        J = 1.0 + Dk
        if e < e_hel * (1 - 1e-9):
            assert st[J2_EPS_P] == 0.0
            assert d[0] - d[1] == pytest.approx(-2 * MU * e / J, rel=1e-12)
            continue
        if e < e_hel * (1 + 1e-9):
            continue
        ep = brentq(lambda x, e=e: 2 * MU * e - 3 * MU * x - j2_flow_stress(p, x), 0.0, e)
        assert st[J2_EPS_P] == pytest.approx(ep, rel=1e-9)
        assert d[0] - d[1] == pytest.approx(-j2_flow_stress(p, ep) / J, rel=1e-9)
        assert d[1] == pytest.approx(d[2], rel=1e-12)
    assert hist[-1][1][J2_EPS_P] > 0.1


@pytest.mark.parametrize("rate", [1e2, 1e4, 1e6])
def test_rate_sensitivity_of_the_flow_stress(rate):
    """Perfect plasticity (1/n -> 0) at a constant axial log-strain rate: in steady flow the
    plastic rate is 2/3 of the axial rate and sigma = sigma0 (epsdot_p / epsdot0 + 1)^(1/m)."""
    epsdot0 = 1.0
    p = j2_params(SIGMA0, EPS0, epsdot0, 1e300, 200.0)
    t_end = 0.02 / rate
    nsteps = 400
    dt = t_end / nsteps
    D = np.expm1(-rate * dt * np.arange(1, nsteps + 1))
    d, st = uniaxial_history(p, D, dt)[-1]
    epdot = st[J2_EPS_P_RATE]
    assert epdot == pytest.approx(2.0 / 3.0 * rate, rel=1e-8)
    sig = abs(d[0] - d[1]) * (1.0 + D[-1])
    assert sig == pytest.approx(SIGMA0 * (epdot / epsdot0 + 1.0) ** (1 / 200.0), rel=1e-12)
    assert sig == pytest.approx(
        SIGMA0 * (2.0 / 3.0 * rate / epsdot0 + 1.0) ** (1 / 200.0), rel=1e-9
    )


@pytest.mark.parametrize("beta_c", [0.0, 0.375, 0.5])
def test_large_strain_stays_finite(beta_c):
    p = paper_params()
    D = np.linspace(0.0, -0.5, 201)[1:]
    hist = uniaxial_history(p, D, dt=1e-8, beta_c=beta_c)
    for d, st in hist:
        assert np.all(np.isfinite(d)) and np.all(np.isfinite(st))
    d, st = hist[-1]
    assert np.sum(st[J2_P1 : J2_P3 + 1]) == pytest.approx(0.0, abs=1e-13)  # det F^p = 1
    J = 0.5 * (1.0 + 0.5 * beta_c)
    assert math.sqrt(1.5 * np.dot(d, d)) * J == pytest.approx(st[J2_SIGMA_EQ], rel=1e-12)


def _energy_mismatch(nsteps):
    """Stress power minus (elastic energy change + plastic work) over a load-unload cycle."""
    p = paper_params()
    t = np.linspace(0.0, 1.0, nsteps + 1)[1:]
    D = -0.06 * np.sin(np.pi * t)  # compress to 6 % and release
    dt = 1e-5 / nsteps
    st = j2_initial_state(p)
    lnF_prev = np.zeros(3)
    power = wp = 0.0
    for Dk in D:
        F = np.array([1.0 + Dk, 1.0 - 0.375 * Dk, 1.0])
        d = np.array(j2_update(p, st, F[0], 0.0, 0.0, F[1], F[2], dt, MU)[:3])
        tau = d * np.prod(F)
        lnF = np.log(F)
        power += np.dot(tau, lnF - lnF_prev)  # backward Euler stress power, Kirchhoff
        lnF_prev = lnF
        assert st[J2_DW_P] >= 0.0
        wp += st[J2_DW_P]
    ee = np.log(F) - st[J2_P1 : J2_P3 + 1]
    dev = ee - ee.mean()
    w_el = MU * np.dot(dev, dev)
    return power - w_el - wp, wp


def test_dissipation_energy_balance_converges():
    """tau'_{n+1} : d log F = dW_e + sigma dep + mu |d eps^e_dev|^2 exactly per step (quadratic
    Hencky energy), so the balance error is first order in the step and vanishes under
    refinement; the plastic work itself is non-negative and converged."""
    m1, wp1 = _energy_mismatch(200)
    m2, wp2 = _energy_mismatch(400)
    m3, wp3 = _energy_mismatch(800)
    assert wp3 > 0.0
    assert abs(m3) < 1e-2 * wp3
    assert m1 > 0 and m2 > 0 and m3 > 0  # the per-step error term is a square
    assert m1 / m2 == pytest.approx(2.0, rel=0.1) and m2 / m3 == pytest.approx(2.0, rel=0.1)
    assert wp2 == pytest.approx(wp3, rel=2e-2)


def test_reference_twin_agrees_on_random_histories():
    p = paper_params()
    rng = np.random.default_rng(11)
    for _ in range(4):
        a = j2_initial_state(p)
        b = j2_initial_state(p)
        D = 0.0
        for _ in range(60):
            D = float(np.clip(D + rng.normal(-0.002, 0.004), -0.4, 0.05))
            beta = 0.375
            dt = 10 ** rng.uniform(-9, -5)
            mu = MU * rng.uniform(0.5, 1.5)
            F = (1 + D, 1 - beta * D, 1.0)
            ra = np.array(j2_update(p, a, F[0], 0.0, 0.0, F[1], F[2], dt, mu)[:3])
            rb = np.array(j2_update_reference(p, b, F[0], 0.0, 0.0, F[1], F[2], dt, mu)[:3])
            assert np.allclose(ra, rb, rtol=1e-9, atol=1e-6 * SIGMA0)
            assert np.allclose(a, b, rtol=1e-9, atol=1e-12)


def test_invalid_input_gives_nan_and_keeps_state():
    p = paper_params()
    st = j2_initial_state(p)
    for args in [
        (-0.1, 1.0, 1.0, 1e-8, MU),
        (0.9, 1.0, 1.0, 0.0, MU),
        (0.9, 1.0, 1.0, 1e-8, -1.0),
        (math.nan, 1.0, 1.0, 1e-8, MU),
    ]:
        assert all(math.isnan(x) for x in j2_update(p, st, args[0], 0.0, 0.0, *args[1:]))
        assert all(math.isnan(x) for x in j2_update_reference(p, st, args[0], 0.0, 0.0,
                                                                   *args[1:]))
    assert np.array_equal(st, j2_initial_state(p))


@pytest.mark.parametrize("field", ["sigma0", "eps0", "epsdot0", "n", "m"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan])
def test_bad_params_raise(field, bad):
    args = dict(sigma0=SIGMA0, eps0=EPS0, epsdot0=1.0, n=10.0, m=200.0)
    args[field] = bad
    with pytest.raises(ValueError, match=f"^{field} ="):
        j2_params(**args)
