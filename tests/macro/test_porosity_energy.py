"""Heat from the work of Algorithm 1's path (macro/material/porosity/energy.py, the
volumetric heating of macro/material/porous.py), against independent integrals."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from macro.material.build import porous_point, resolve_law
from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure_np
from macro.material.library import get_material
from macro.material.moduli import porous_bulk_modulus
from macro.material.porosity import algorithm1 as por
from macro.material.porosity.energy import (
    dense_stored_energy,
    stored_volumetric_energy,
    stored_volumetric_energy_np,
)
from macro.material.porosity.reference import _reference_loading
from macro.material.porous import SP_EOS_N, SP_EOS_OFF, SP_TP, SP_TS, porous_update

NIAL = get_material("nial_30_70")


def _point(rve="ch", heating="all"):
    kind, params, _ = resolve_law(rve, NIAL)
    pt = porous_point(NIAL, (kind, params), heating)
    e0 = int(pt.params[SP_EOS_OFF])
    ep = pt.params[e0:e0 + int(pt.params[SP_EOS_N])]
    return pt, ep, kind, params


def _drive(pt, Js, beta=0.0, dt=1e-8):
    """Drive one element along J (F = diag(1 + D, 1 - beta D, 1) with J = det F)."""
    st = pt.states(1)[0].copy()
    out = []
    for J in Js:
        # (1 + D)(1 - beta D) = J
        D = J - 1.0 if beta == 0.0 else ((1 - beta) - math.sqrt((1 - beta) ** 2
                                                                 - 4 * beta * (J - 1))) / (2 * beta)
        r = porous_update(pt.params, st, 1.0 + D, 0.0, 0.0, 1.0 - beta * D, 1.0, dt)
        out.append((1.0 + D, 1.0 - beta * D, r))
    return st, out


def _loading_work(ep, kind, law, J_end):
    """v0 int_{J_end}^{1} p(J) dJ on the loading curve of the reference (brentq) solve,
    by adaptive quadrature with the kinks (crush onset on Eq. 30, J*) as break points."""
    def p(J):
        return _reference_loading(ep, kind, law, J)[0]

    J_star, p_star = ep[por.EP_JSTAR], ep[por.EP_PSTAR]
    p_crit = (2.0 / 3.0) * NIAL.Y * math.log(NIAL.alpha0 / (NIAL.alpha0 - 1.0))
    J_on = 1.0 - (1.0 - J_star) * p_crit / p_star
    pts = [x for x in (J_star, J_on) if J_end < x < 1.0]
    W, err = quad(p, J_end, 1.0, points=pts, epsabs=0.0, epsrel=1e-11, limit=400)
    return W * ep[por.EP_V0]


def test_loading_to_J070_books_the_pore_collapse_work_the_unloading_line_cannot_return():
    pt, ep, kind, law = _point()
    J_end = 0.70
    st, _ = _drive(pt, np.linspace(1.0, J_end, 3001)[1:])
    W = _loading_work(ep, kind, law, J_end)
    p_f, alpha_f, _ = _reference_loading(ep, kind, law, J_end)
    J_un = alpha_f / NIAL.alpha0
    E_f = 0.5 * p_f * (J_un - J_end) * ep[por.EP_V0]
    dT = (W - E_f) / NIAL.cp
    booked = st[int(pt.params[SP_TS])]
    assert booked == pytest.approx(dT, rel=2e-4)
    assert booked == pytest.approx(53.95, abs=0.05)  # K (docs/model/thermal.md)
    assert W / NIAL.cp == pytest.approx(55.30, abs=0.05)  # of which 1.35 K stay stored


def test_no_volumetric_heat_on_the_elastic_low_pressure_branch():
    pt, ep, _, _ = _point()
    p_crit = (2.0 / 3.0) * NIAL.Y * math.log(NIAL.alpha0 / (NIAL.alpha0 - 1.0))
    J_on = 1.0 - (1.0 - ep[por.EP_JSTAR]) * p_crit / ep[por.EP_PSTAR]
    st, _ = _drive(pt, np.linspace(1.0, J_on + 1e-4, 400)[1:])
    assert st[por.ST_ALPHA] == NIAL.alpha0
    assert abs(st[int(pt.params[SP_TS])]) < 1e-12  # K: loading = unloading line there
    assert st[int(pt.params[SP_TP])] > 0.1  # the J2 deviator still yields and heats


def test_an_unload_reload_excursion_adds_no_heat():
    pt, ep, kind, law = _point()
    down = np.linspace(1.0, 0.80, 1001)[1:]
    a, _ = _drive(pt, np.concatenate([down, np.linspace(0.80, 0.75, 301)[1:]]))
    b0, _ = _drive(pt, down)
    J_un = b0[por.ST_JUN]
    excursion = np.concatenate([np.linspace(0.80, J_un + 0.01, 200)[1:],  # into tension
                                np.linspace(J_un + 0.01, 0.80, 200)[1:],
                                np.linspace(0.80, 0.75, 301)[1:]])
    st = b0.copy()
    for J in excursion:
        porous_update(pt.params, st, J, 0.0, 0.0, 1.0, 1.0, 1e-8)
    its = int(pt.params[SP_TS])
    assert st[its] == pytest.approx(a[its], rel=1e-6)
    W = _loading_work(ep, kind, law, 0.75)
    p_f, alpha_f, _ = _reference_loading(ep, kind, law, 0.75)
    E_f = 0.5 * p_f * (alpha_f / NIAL.alpha0 - 0.75) * ep[por.EP_V0]
    assert st[its] == pytest.approx((W - E_f) / NIAL.cp, rel=1e-3)


def test_a_dense_load_unload_cycle_dissipates_nothing():
    pt, ep, _, _ = _point("dense")
    Js = np.concatenate([np.linspace(1.0, 0.97, 300)[1:], np.linspace(0.97, 1.0, 300)[1:]])
    st, _ = _drive(pt, Js)
    assert st[int(pt.params[SP_TS])] == 0.0


@pytest.mark.parametrize("v_rel", [0.97, 0.99, 1.01])
def test_dense_stored_energy_is_the_integral_of_eq12(v_rel):
    _, ep, _, _ = _point()
    v_s0, v0 = ep[por.EP_VS0], ep[por.EP_V0]
    v = v_rel * v_s0

    def p(x):
        return float(porous_hugoniot_pressure_np(x, v0, v_s0, ep[por.EP_Q], ep[por.EP_QEXP]))

    exact = quad(p, v, v_s0, epsabs=0.0, epsrel=1e-13)[0]
    assert exact > 0.0
    assert dense_stored_energy(ep, v) == pytest.approx(exact, rel=1e-10)


def test_tension_stored_energy_is_the_integral_of_eq52():
    pt, ep, _, _ = _point()
    st, _ = _drive(pt, np.linspace(1.0, 0.80, 400)[1:])
    J_un, alpha = st[por.ST_JUN], st[por.ST_ALPHA]
    J = J_un * 1.02
    porous_update(pt.params, st, J, 0.0, 0.0, 1.0, 1.0, 1e-8)
    assert st[por.ST_BRANCH] == por.BR_TENSION
    K = porous_bulk_modulus(ep[por.EP_KS], ep[por.EP_NUS], 1.0 - 1.0 / alpha)
    exact = quad(lambda x: -K * (J_un / x - 1.0), J_un, J, epsrel=1e-13)[0] * ep[por.EP_V0]
    row = st[:por.STATE_SIZE]
    assert stored_volumetric_energy(ep, row) == pytest.approx(exact, rel=1e-10)
    assert stored_volumetric_energy_np(ep, row[None, :])[0] == pytest.approx(exact, rel=1e-10)


CRUSH_PATH = np.concatenate([np.linspace(1.0, 0.80, 2001)[1:], np.linspace(0.80, 0.83, 301)[1:],
                             np.linspace(0.83, 0.68, 3001)[1:], np.linspace(0.68, 0.69, 201)[1:]])
DENSE_PATH = np.concatenate([np.linspace(1.0, 0.985, 1501)[1:], np.linspace(0.985, 0.99, 501)[1:],
                             np.linspace(0.99, 0.98, 1001)[1:]])


@pytest.mark.parametrize("rve,Js,beta", [("ch", CRUSH_PATH, 0.0), ("ch", CRUSH_PATH, 0.375),
                                         ("dense", DENSE_PATH, 0.3)])
def test_heat_plus_stored_energy_is_the_work_of_the_returned_stresses(rve, Js, beta):
    """Along load -> unload -> reload (-> full compaction), the work of the stresses the
    material returns, int tau : d ln F (trapezoid in the test), equals the heat it books
    plus the elastic energy it stores (its own fields). The dense solid books plastic heat
    only (its volumetric response is elastic), which isolates the J2 part."""
    pt, _, _, _ = _point(rve)
    st, path = _drive(pt, Js, beta=beta)
    W = 0.0
    F_prev, tau_prev = np.ones(3), np.zeros(3)
    for F11, F22, r in path:
        F = np.array([F11, F22, 1.0])
        tau = F11 * F22 * np.array(r[:3])  # Kirchhoff = J sigma (diagonal)
        W += 0.5 * float(np.dot(tau_prev + tau, np.log(F) - np.log(F_prev)))
        F_prev, tau_prev = F, tau
    s = st[None, :]
    heat = float(pt.fields["heat"](s)[0])
    stored = float(pt.fields["stored_energy"](s)[0])
    assert st[por.ST_DENSE] == 1.0
    assert heat > 0.1 * W > 0.0
    if rve == "dense":
        assert st[int(pt.params[SP_TS])] == 0.0 and st[int(pt.params[SP_TP])] > 0.0
    assert heat + stored == pytest.approx(W, rel=1e-3)
