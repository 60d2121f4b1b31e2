"""The low-pressure branch of Algorithm 1 (J >= J*, Eq. 30) with the paper's kinematics
and with the matrix on its own curve ("pores"; docs/model/porosity.md)."""

import numpy as np
import pytest

from macro.material.crush.carroll_holt import carroll_holt_params
from macro.material.crush.kinds import KIND_CH_SIMPLE
from macro.material.eos.porous_hugoniot import porous_hugoniot_pressure_np
from macro.material.porosity import algorithm1 as por
from macro.material.porosity.params import (
    PorositySolver,
    porosity_initial_state,
    porous_eos_params,
)
from macro.material.porosity.reference import porosity_update_reference

RHO_S0, ALPHA0, Q, QEXP, NU_S = 3412.0, 1.0 / 0.7, 47.27e9, 8.09, 0.34
MU_S = (0.3 * 221e9 + 0.7 * 70e9) / (2.0 * (1.0 + NU_S))
Y = 0.3 * 380e6 + 0.7 * 276e6
LAW = carroll_holt_params(MU_S, Y, ALPHA0)


def _ep(low_pressure, mode="solve"):
    return porous_eos_params(RHO_S0, ALPHA0, Q, QEXP, KIND_CH_SIMPLE, LAW, NU_S,
                             solver=PorositySolver(mode, low_pressure=low_pressure))


def _path(ep, Js, twin=False):
    s = porosity_initial_state(ep, KIND_CH_SIMPLE, LAW)
    update = porosity_update_reference if twin else por.porosity_update
    rows = []
    for J in Js:
        p, K = update(ep, KIND_CH_SIMPLE, LAW, J, s)
        rows.append(s.copy())
    return np.array(rows)


def _p12(ep, v):
    return porous_hugoniot_pressure_np(v, ep[por.EP_V0], ep[por.EP_VS0], ep[por.EP_Q],
                                       ep[por.EP_QEXP])


@pytest.mark.parametrize("mode", ["solve", "table"])
def test_pores_branch_keeps_the_matrix_on_eq12_and_the_pores_take_the_strain(mode):
    ep = _ep("pores", mode)
    J_star = ep[por.EP_JSTAR]
    Js = np.linspace(1.0, J_star, 400)[1:]
    r = _path(ep, Js)
    p, alpha, v_s = r[:, por.ST_P], r[:, por.ST_ALPHA], r[:, por.ST_VS]
    assert np.allclose(_p12(ep, v_s), p, rtol=1e-9, atol=1.0)  # the matrix on Eq. 12 (Pa)
    assert np.allclose(alpha * v_s, Js * ep[por.EP_V0], rtol=1e-12)
    assert np.all(np.diff(alpha) < 0.0) and alpha[0] < ALPHA0  # pores close from the start
    assert 1.0 - v_s.min() / ep[por.EP_VS0] < 0.004  # the solid compresses < 0.4 %
    paper = _path(_ep("paper", mode), Js)
    assert np.allclose(paper[:, por.ST_P], p, rtol=1e-14)  # same p(J): same mechanics
    assert 1.0 - paper[:, por.ST_VS].min() / ep[por.EP_VS0] > 0.11  # the paper's: 12 %


def test_pores_branch_is_continuous_with_the_eq12_branch_at_J_star():
    ep = _ep("pores")
    J_star = ep[por.EP_JSTAR]
    above = _path(ep, np.linspace(1.0, J_star * (1.0 + 1e-9), 300)[1:])[-1]
    below = _path(_ep("paper"), np.linspace(1.0, J_star * (1.0 - 1e-9), 300)[1:])[-1]
    for col in (por.ST_P, por.ST_ALPHA, por.ST_VS):
        assert above[col] == pytest.approx(below[col], rel=1e-6)


def test_pores_branch_compacts_permanently_below_the_crush_onset():
    """Unloaded from p = 100 MPa (< p_crit = 247 MPa): the paper's branch springs back to
    J = 1 (alpha = alpha0), the pores branch keeps its compaction (J_un < 1)."""
    for lp, permanent in (("paper", False), ("pores", True)):
        ep = _ep(lp)
        J_p = 1.0 - 100e6 / ep[por.EP_PSTAR] * (1.0 - ep[por.EP_JSTAR])
        r = _path(ep, np.concatenate([np.linspace(1.0, J_p, 200)[1:],
                                      np.linspace(J_p, 1.0, 200)[1:]]))
        J_un = r[-1, por.ST_JUN]
        assert (J_un < 0.96) == permanent
        assert (r[-1, por.ST_ALPHA] < ALPHA0 - 0.05) == permanent


def test_pores_branch_matches_its_reference_twin():
    ep = _ep("pores")
    Js = np.concatenate([np.linspace(1.0, 0.86, 200)[1:], np.linspace(0.86, 0.9, 50)[1:],
                         np.linspace(0.9, 0.74, 200)[1:]])
    a, b = _path(ep, Js), _path(ep, Js, twin=True)
    keep = np.arange(a.shape[1]) != por.ST_ITER
    assert np.allclose(a[:, keep], b[:, keep], rtol=1e-6, atol=1e-9)  # K_t: differences


def test_low_pressure_option_is_validated():
    with pytest.raises(ValueError, match="low_pressure"):
        PorositySolver(low_pressure="cold")


def test_pores_branch_heats_by_the_closed_form_hysteresis_of_a_cycle_below_p_crit():
    """Load on Eq. 30 to p = 200 MPa (< p_crit) and unload to p = 0 at J_un: the work in,
    v0 p* (1 - J_p)^2 / (2 (1 - J*)) (p linear in J), minus the work the Eq. 50 line gives
    back, v0 p_un (J_un - J_p)/2 with J_un = alpha/alpha0 and alpha v_s = J_p v0, p_H(v_s)
    = p_un, is booked as heat; the paper's branch books none (it returns along Eq. 30)."""
    from scipy.optimize import brentq

    from macro.material.build import porous_point, resolve_law
    from macro.material.library import get_material
    from macro.material.porous import SP_EOS_N, SP_EOS_OFF, SP_TS, porous_update

    nial = get_material("nial_30_70")
    kind, params, _ = resolve_law("ch", nial)
    for lp in ("paper", "pores"):
        pt = porous_point(nial, (kind, params), "shock", solver=PorositySolver(low_pressure=lp))
        e0 = int(pt.params[SP_EOS_OFF])
        ep = pt.params[e0:e0 + int(pt.params[SP_EOS_N])]
        J_star, p_star, v0, vs0 = (ep[por.EP_JSTAR], ep[por.EP_PSTAR], ep[por.EP_V0],
                                   ep[por.EP_VS0])
        p_un = 200e6
        J_p = 1.0 - p_un / p_star * (1.0 - J_star)
        v_s = brentq(lambda v, ep=ep, p_un=p_un: float(_p12(ep, v)) - p_un,
                      0.99 * vs0, vs0, xtol=1e-18)
        J_un = J_p * v0 / v_s / ALPHA0 if lp == "pores" else 1.0
        st = pt.states(1)[0].copy()
        for J in np.concatenate([np.linspace(1.0, J_p, 500)[1:],
                                 np.linspace(J_p, J_un, 500)[1:]]):
            porous_update(pt.params, st, J, 0.0, 0.0, 1.0, 1.0, 1e-8)
        assert st[por.ST_P] == pytest.approx(0.0, abs=1e-6 * p_un)  # back at p = 0
        heat = st[int(pt.params[SP_TS])] * nial.cp  # J/kg
        if lp == "paper":
            assert abs(heat) < 1e-6 * p_un * v0
            continue
        expected = v0 * (p_star * (1.0 - J_p) ** 2 / (2.0 * (1.0 - J_star))
                         - 0.5 * p_un * (J_un - J_p))
        assert heat == pytest.approx(expected, rel=1e-6)
        assert heat / nial.cp == pytest.approx(5.19, abs=0.01)  # K, 99 % of the 5.25 K of work


def test_table_mode_tabulates_the_pores_branch_and_agrees_with_the_solve():
    """In table mode the "pores" branch is read from the PCHIP table (no iteration, J*
    a break of the table) and agrees with the bracketed Newton solve."""
    Js = np.linspace(1.0, 0.72, 1500)[1:]
    a, b = _path(_ep("pores", "solve"), Js), _path(_ep("pores", "table"), Js)
    assert b[:, por.ST_ITER].max() == 0 and a[:, por.ST_ITER].max() > 0
    assert np.abs(a[:, por.ST_ALPHA] - b[:, por.ST_ALPHA]).max() < 1e-8
    assert np.all(np.abs(a[:, por.ST_P] - b[:, por.ST_P])
                  <= 1e-6 * np.maximum(a[:, por.ST_P], 1e6))
