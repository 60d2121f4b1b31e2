"""The porosity models with their own update: epsilon-alpha (strain-based) and dynamic
Carroll-Holt pore collapse (an ODE for alpha): twins, identities, limits, refusals."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from macro.material.crush.kinds import KIND_CH_DYNAMIC, KIND_CH_FULL, KIND_CH_SIMPLE, KIND_EPS_ALPHA
from macro.material.crush.models import (
    DY_MAX_SUB,
    DY_RES,
    EA_EPS_C,
    EA_EPS_E,
    EA_EPS_X,
    ch_dynamic_params,
)
from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure_np
from macro.material.library import get_material
from macro.material.porosity import dynamic as dy
from macro.material.porosity import strain as st
from macro.material.porosity.algorithm1 import (
    ST_ALPHA,
    ST_DENSE,
    ST_ITER,
    ST_KLOAD,
    porosity_update,
)
from macro.material.porosity.models import model_eos_params, model_initial_state
from macro.material.porosity.models_reference import (
    dynamic_porosity_update_reference,
    strain_porosity_update_reference,
)
from macro.material.porosity.params import porosity_initial_state, porous_eos_params

MAT = get_material("nial_30_70")
EA = st.eps_alpha_params(MAT.alpha0, -0.01, -0.35, 0.98, 450.0, 5303.0)


def _ep(kind, law):
    return model_eos_params(MAT.rho_s, MAT.alpha0, MAT.Q, MAT.q, kind, law, MAT.nu_s)


def _dyn(a0=0.0, eta=0.0, static="ch_full"):
    return ch_dynamic_params(MAT.mu_s, MAT.Y, MAT.alpha0, a0, eta, MAT.rho_s, static)


# ------------------------------------------------------------------ epsilon-alpha


def test_epsilon_alpha_kernel_equals_the_rate_form_integrated_by_solve_ivp():
    for eps in np.concatenate([np.linspace(-1e-4, -0.0099, 5), np.linspace(-0.011, -0.5, 12)]):
        a, _ = st.eps_alpha_of_strain(EA, eps)
        assert a == pytest.approx(st.eps_alpha_of_strain_reference(EA, eps), rel=1e-11)


def test_epsilon_alpha_is_continuous_with_continuous_slope_at_eps_x():
    for key in (EA_EPS_E, EA_EPS_X, EA_EPS_C):
        e = EA[key]
        lo, hi = st.eps_alpha_of_strain(EA, e * (1 + 1e-12)), st.eps_alpha_of_strain(
            EA, e * (1 - 1e-12))
        assert lo[0] == pytest.approx(hi[0], abs=1e-10)
    e = EA[EA_EPS_X]
    assert st.eps_alpha_of_strain(EA, e * (1 + 1e-12))[1] == pytest.approx(
        st.eps_alpha_of_strain(EA, e * (1 - 1e-12))[1], rel=1e-9)
    for eps in (-0.004, -0.1, -0.4):  # slope against central differences
        h = 1e-7
        fd = (st.eps_alpha_of_strain(EA, eps + h)[0] - st.eps_alpha_of_strain(EA, eps - h)[0]) / (
            2 * h)
        assert st.eps_alpha_of_strain(EA, eps)[1] == pytest.approx(fd, rel=1e-6)


def test_epsilon_alpha_update_equals_its_twin_on_a_load_unload_reload_path():
    ep = _ep(KIND_EPS_ALPHA, EA)
    s = model_initial_state(ep, KIND_EPS_ALPHA, EA)
    r = s.copy()
    path = np.concatenate([np.linspace(1, 0.995, 4)[1:], [0.997, 1.0005, 0.999],
                           np.linspace(0.99, 0.8, 8), [0.81, 0.83], np.linspace(0.79, 0.72, 5)])
    for J in path:
        p, K = st.strain_porosity_update(ep, EA, J, s)
        pr, Kr = strain_porosity_update_reference(ep, EA, J, r)
        assert p == pytest.approx(pr, rel=1e-10, abs=1.0)
        assert K == pytest.approx(Kr, rel=1e-4)  # the twin's tangent: central differences
        exact = np.arange(s.size) != ST_KLOAD
        np.testing.assert_allclose(s[exact], r[exact], rtol=1e-10, atol=1e-12)
        assert s[ST_KLOAD] == pytest.approx(r[ST_KLOAD], rel=1e-4)


def test_epsilon_alpha_elastic_regime_is_reversible_and_plastic_compaction_is_not():
    ep = _ep(KIND_EPS_ALPHA, EA)
    s = model_initial_state(ep, KIND_EPS_ALPHA, EA)
    st.strain_porosity_update(ep, EA, 0.995, s)  # inside eps_e = -0.01
    assert s[ST_ALPHA] < MAT.alpha0
    p, _ = st.strain_porosity_update(ep, EA, 1.0, s)
    assert s[ST_ALPHA] == MAT.alpha0 and p == 0.0
    st.strain_porosity_update(ep, EA, 0.9, s)
    a = s[ST_ALPHA]
    p, _ = st.strain_porosity_update(ep, EA, 0.95, s)
    assert s[ST_ALPHA] == a  # held on unloading (Algorithm 1's Eq. 50-52)


def test_epsilon_alpha_pressure_is_eq12_at_the_solid_volume():
    ep = _ep(KIND_EPS_ALPHA, EA)
    s = model_initial_state(ep, KIND_EPS_ALPHA, EA)
    for J in (0.98, 0.9, 0.8):
        p, _ = st.strain_porosity_update(ep, EA, J, s)
        a = st.eps_alpha_of_strain_reference(EA, math.log(J))
        v0 = MAT.alpha0 * MAT.v_s0
        assert p == pytest.approx(float(porous_hugoniot_pressure_np(J * v0 / a, v0, MAT.v_s0,
                                                                    MAT.Q, MAT.q)), rel=1e-10)


@pytest.mark.parametrize("kw,key", [
    (dict(eps_e=0.1), "eps_e"), (dict(eps_x=-0.001), "eps_x"), (dict(kappa=1.5), "kappa"),
    (dict(c0=9000.0), "c0"), (dict(eps_x=-5.0), "eps_x"),
])
def test_epsilon_alpha_refuses_bad_input_naming_the_key(kw, key):
    base = dict(alpha0=MAT.alpha0, eps_e=-0.01, eps_x=-0.35, kappa=0.98, c0=450.0, cS0=5303.0)
    base.update(kw)
    with pytest.raises(ValueError, match=f"epsilon_alpha: {key} ="):
        st.eps_alpha_params(**base)


# ------------------------------------------------------------------ dynamic


@pytest.mark.parametrize("static,kind", [("ch_full", KIND_CH_FULL), ("ch", KIND_CH_SIMPLE)])
def test_dynamic_law_without_inertia_and_viscosity_is_algorithm1_without_the_fix(static, kind):
    """a0 = eta = 0: backward Euler solves Pi(J, alpha) = p_s(alpha), Algorithm 1's loading
    equation; on unloading alpha is held and p is Eq. 12 at the frozen alpha (Algorithm
    1's straight line is its secant: within 1 % of it)."""
    law = _dyn(0.0, 0.0, static)
    ep = _ep(KIND_CH_DYNAMIC, law)
    s = model_initial_state(ep, KIND_CH_DYNAMIC, law)
    ch = MAT.crush_params()
    ep1 = porous_eos_params(MAT.rho_s, MAT.alpha0, MAT.Q, MAT.q, kind, ch, MAT.nu_s, fix=False)
    s1 = porosity_initial_state(ep1, kind, ch)
    for J in np.linspace(1.0, 0.72, 40)[1:]:
        p, _ = dy.dynamic_porosity_update(ep, law, J, s, 1e-8)
        p1, _ = porosity_update(ep1, kind, ch, J, s1)
        assert p == pytest.approx(p1, rel=1e-9)
        assert s[ST_ALPHA] == pytest.approx(s1[ST_ALPHA], rel=1e-12)
    a = s[ST_ALPHA]
    v0 = MAT.alpha0 * MAT.v_s0
    for J in (0.7203, 0.7206, 0.721):  # unloading, still in compression
        p, _ = dy.dynamic_porosity_update(ep, law, J, s, 1e-8)
        p1, _ = porosity_update(ep1, kind, ch, J, s1)
        assert s[ST_ALPHA] == a
        assert p == pytest.approx(float(porous_hugoniot_pressure_np(J * v0 / a, v0, MAT.v_s0,
                                                                    MAT.Q, MAT.q)), rel=1e-12)
        assert p == pytest.approx(p1, rel=1e-2)


def test_dynamic_kernel_equals_its_twin_with_sub_steps():
    law = _dyn(2e-4, 50.0)  # large pores: tau of tens of ns, several sub-steps per step
    ep = _ep(KIND_CH_DYNAMIC, law)
    s = model_initial_state(ep, KIND_CH_DYNAMIC, law)
    r = s.copy()
    subs = []
    for J in np.concatenate([np.linspace(1.0, 0.85, 16)[1:], [0.86, 0.88], [0.84, 0.8]]):
        p, K = dy.dynamic_porosity_update(ep, law, J, s, 2e-8)
        pr, Kr = dynamic_porosity_update_reference(ep, law, J, r, 2e-8)
        subs.append(s[dy.DYN_SUB])
        assert p == pytest.approx(pr, rel=1e-9, abs=1.0)
        assert K == pytest.approx(Kr, rel=1e-9)
        same = np.arange(s.size) != ST_ITER  # brentq's iterations are not the kernel's
        np.testing.assert_allclose(s[same], r[same], rtol=1e-8, atol=1e-9)
    assert max(subs) > 1


def _lag_after_ramp(a0, eta, J_end=0.8, n=40, dt=5e-9):
    """alpha after a ramp to J_end in n steps of dt, minus the static law's alpha."""
    def run(a0, eta, n):
        law = _dyn(a0, eta)
        ep = _ep(KIND_CH_DYNAMIC, law)
        s = model_initial_state(ep, KIND_CH_DYNAMIC, law)
        for J in np.linspace(1.0, J_end, n + 1)[1:]:
            dy.dynamic_porosity_update(ep, law, J, s, dt)
        return s[ST_ALPHA]
    return run(a0, eta, n) - run(0.0, 0.0, 1)


def test_dynamic_tends_to_static_as_pore_radius_and_viscosity_vanish():
    """The lag alpha_dyn - alpha_static after a fast ramp (J 1 -> 0.8 in 0.2 us) vanishes
    as a0 and eta do: linearly in eta (the viscous steady lag c_v |alpha_dot| / k) and
    as a0^2 (the inertia coefficient B ~ rho_s a0^2) when only inertia is left."""
    lags = np.array([_lag_after_ramp(a0, eta) for a0, eta in
                     ((1e-4, 100.0), (1e-5, 10.0), (1e-6, 1.0), (1e-7, 0.1), (1e-8, 0.01))])
    assert np.all(lags > 0) and np.all(np.diff(lags) < 0)
    assert lags[-1] < 2e-4 * lags[0]
    np.testing.assert_allclose(lags[3:] / lags[2:-1], 0.1, rtol=0.01)  # ~ eta
    inertia = np.array([_lag_after_ramp(a0, 0.0) for a0 in (1e-5, 1e-6, 1e-7)])
    np.testing.assert_allclose(inertia[1:] / inertia[:-1], 0.01, rtol=0.05)  # ~ a0^2


def test_hollow_sphere_equation_conserves_energy():
    """The kernel's pieces (g1, g4, p_s, viscous term) form the Lagrange equation of the
    hollow sphere, M(alpha) = B g1, kinetic energy M alpha_dot^2 / 2 per unit solid volume:
    the work of the outer pressure equals kinetic energy plus the strength and viscous
    dissipation (integrated independently by solve_ivp)."""
    law = _dyn(5e-5, 20.0)
    B, cv = law[7], law[8]

    def P(t):
        return 6e8 * min(t / 2e-8, 1.0)

    def rhs(t, y):
        a, u, w_in, w_s, w_v = y
        g1, g4 = dy.inertia_g1_g4(a)
        ps, _ = dy.static_resistance(law, a)
        c = cv / (a * (a - 1.0))
        drive = P(t) - ps + c * u
        if u >= 0.0 and drive <= 0.0:
            return [0.0, 0.0, 0.0, 0.0, 0.0]
        acc = (B * g4 * u * u / 6.0 - drive) / (B * g1)
        return [u, acc, -P(t) * u, -ps * u, c * u * u]

    sol = solve_ivp(rhs, (0.0, 6e-8), [MAT.alpha0, 0.0, 0.0, 0.0, 0.0], method="LSODA",
                    rtol=1e-10, atol=1e-14, max_step=1e-10)
    a, u, w_in, w_s, w_v = sol.y[:, -1]
    kinetic = 0.5 * B * dy.inertia_g1_g4(a)[0] * u * u
    assert a < MAT.alpha0 - 0.05 and kinetic > 0.02 * w_in
    assert w_in == pytest.approx(kinetic + w_s + w_v, rel=1e-6)


def test_backward_euler_sub_steps_converge_to_the_ode():
    """Under a prescribed J(t) the kernel's alpha converges (first order) to a Radau
    integration of the same ODE."""
    law = _dyn(1e-4, 30.0)
    ep = _ep(KIND_CH_DYNAMIC, law)
    T, J1 = 4e-7, 0.85

    def J(t):
        return 1.0 + (J1 - 1.0) * min(t / T, 1.0)

    B, cv = law[7], law[8]

    def rhs(t, y):
        a, u = y
        Pi, _, _ = dy.matrix_pressure(ep, J(t), a)
        ps, _ = dy.static_resistance(law, a)
        c = cv / (a * (a - 1.0))
        drive = Pi - ps + c * u
        if u >= 0.0 and drive <= 0.0:
            return [0.0, 0.0]
        g1, g4 = dy.inertia_g1_g4(a)
        return [u, (B * g4 * u * u / 6.0 - drive) / (B * g1)]

    ref = solve_ivp(rhs, (0.0, T), [MAT.alpha0, 0.0], method="Radau", rtol=1e-10, atol=1e-13,
                    max_step=T / 2000).y[0, -1]
    errs = []
    n = 50  # solver steps; the sub-steps per time scale (DY_RES) set the accuracy
    for res in (4.0, 16.0, 64.0, 256.0):
        fine = law.copy()
        fine[DY_RES], fine[DY_MAX_SUB] = res, 1e6
        s = model_initial_state(ep, KIND_CH_DYNAMIC, fine)
        for k in range(1, n + 1):
            dy.dynamic_porosity_update(ep, fine, J(k * T / n), s, T / n)
        errs.append(abs(s[ST_ALPHA] - ref))
    assert errs[3] < errs[2] < errs[1] < errs[0]
    assert errs[2] / errs[3] > 3.0  # first order once h << tau: 4 for h / 4
    assert errs[0] < 2e-3 * (MAT.alpha0 - ref)  # the default DY_RES = 4


def test_dynamic_pores_never_reopen_and_close_to_dense():
    law = _dyn(3e-6, 10.0)
    ep = _ep(KIND_CH_DYNAMIC, law)
    s = model_initial_state(ep, KIND_CH_DYNAMIC, law)
    for J in np.linspace(1.0, 0.8, 20)[1:]:
        dy.dynamic_porosity_update(ep, law, J, s, 2e-8)
    a = s[ST_ALPHA]
    for J in np.linspace(0.8, 0.95, 10):
        dy.dynamic_porosity_update(ep, law, J, s, 2e-8)
        assert s[ST_ALPHA] <= a
        a = s[ST_ALPHA]
    for J in np.linspace(0.8, 0.6, 40):
        p, _ = dy.dynamic_porosity_update(ep, law, J, s, 2e-8)
    assert s[ST_DENSE] == 1.0 and s[ST_ALPHA] == 1.0 and math.isfinite(p)


@pytest.mark.parametrize("kw,key", [
    (dict(pore_radius=-1e-6), "pore_radius"), (dict(pore_radius=1.0), "pore_radius"),
    (dict(viscosity=-1.0), "viscosity"), (dict(viscosity=math.inf), "viscosity"),
    (dict(static="bcc"), "static"), (dict(rho_s=0.0), "rho_s"),
])
def test_dynamic_law_refuses_bad_input_naming_the_key(kw, key):
    base = dict(mu_s=MAT.mu_s, Y=MAT.Y, alpha0=MAT.alpha0, pore_radius=3e-6, viscosity=10.0,
                rho_s=MAT.rho_s)
    base.update(kw)
    with pytest.raises(ValueError, match=f"ch_dynamic: {key} ="):
        ch_dynamic_params(**base)
