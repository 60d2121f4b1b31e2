"""Fits of the closed-form BCC curve: accuracy, convergence, monotonicity, diagnostics."""

import numpy as np
import pytest

from coupling.fit import FitReport, fit_law, plot_fit
from coupling.laws import ALPHA0_BCC, ChebyshevLaw, PolynomialLaw, TabulatedLaw

A0 = ALPHA0_BCC
M = 3.0  # paper Section 5.1: kappa = 530 MPa, m ~ 3
D = 1e-4  # particle diameter [m] (p does not depend on it)


def p_closed(alpha, m=M):
    """Closed-form BCC p(alpha) [Pa] (micro.closed_form), or the same affine-lattice
    formula sqrt3 K kappa (1-s)^e / s^2, s = (alpha/alpha0)^(1/3), if that is absent."""
    try:
        from micro.closed_form import lattice_pressure_closed_form
        from micro.contact import SimilarityLaw
    except ImportError:  # pragma: no cover
        s = (np.asarray(alpha) / A0) ** (1.0 / 3.0)
        return np.sqrt(3.0) * 530e6 * np.clip(1.0 - s, 0.0, None) ** (1 + 0.5 / m) / s**2
    return lattice_pressure_closed_form("bcc", SimilarityLaw(530e6, m), D, alpha)


DENSE = np.linspace(1.0, A0, 3001)[:-1]


def dense_error(law, m=M):
    """Max relative error against the closed form, floor 1e-3 max p (as FitReport)."""
    p = p_closed(DENSE, m)
    return float(np.max(np.abs(law.pressure(DENSE) - p) / np.maximum(p, 1e-3 * p.max())))


def data(n=60, m=M):
    a = np.linspace(1.0, A0, n)
    return a, p_closed(a, m)


def test_chebyshev_reproduces_closed_form_within_tolerance():
    a, p = data()
    law, rep = fit_law(a, p, kind="chebyshev", order=8, alpha0=A0, m=M)
    assert isinstance(law, ChebyshevLaw) and rep.kind == "chebyshev" and rep.order == 8
    assert dense_error(law) < 1e-6  # at every one of 3000 points, not only the data
    assert rep.max_rel_residual < 1e-6 and rep.rms_rel_residual <= rep.max_rel_residual
    assert rep.e == pytest.approx(1.0 + 1.0 / (2.0 * M))
    assert rep.condition_number < 1e3


def test_chebyshev_error_falls_exponentially_with_order():
    a, p = data()
    orders = np.array([2, 3, 4, 5, 6, 7, 8])
    err = np.array([dense_error(fit_law(a, p, kind="chebyshev", order=k, alpha0=A0, m=M)[0])
                    for k in orders])
    assert np.all(np.diff(err) < 0.0)
    slope = np.polyfit(orders, np.log10(err), 1)[0]
    assert slope < -0.7  # > 0.7 decades per order (spectral: w is analytic on [1, alpha0])


def test_table_error_falls_with_points_at_second_order_or_better():
    ns = np.array([6, 11, 21, 41, 81])
    err = []
    for n in ns:
        a, p = data(n)
        law, rep = fit_law(a, p, kind="table", alpha0=A0, m=M)
        assert isinstance(law, TabulatedLaw) and rep.max_rel_residual < 1e-12  # interpolates
        err.append(dense_error(law))
    err = np.array(err)
    assert np.all(np.diff(err) < 0.0)
    h = (A0 - 1.0) / (ns - 1)
    slope = np.polyfit(np.log(h), np.log(err), 1)[0]
    assert slope > 1.8


def test_variable_w_beats_p_and_keeps_the_law_monotone():
    a, p = data()
    law_w, _ = fit_law(a, p, kind="chebyshev", order=6, alpha0=A0, m=M)
    law_p, _ = fit_law(a, p, kind="chebyshev", order=6, alpha0=A0, e=1.0)
    assert dense_error(law_w) < 1e-3 * dense_error(law_p)
    # a plain monomial least-squares fit of p (what Eq. 64 invites) goes negative at alpha0
    naive = np.polynomial.Polynomial.fit(a, p, 6)
    assert naive(A0) < 0.0
    # ours: no sign change of dp/dalpha, no negative pressure, between any data points
    fine = np.linspace(1.0, A0, 20001)
    assert np.all(law_w.pressure(fine) >= 0.0)
    assert np.all(law_w.dpdalpha(fine[:-1]) < 0.0)


def test_polynomial_fit_is_eq64_and_valid():
    a, p = data()
    law, rep = fit_law(a, p, kind="polynomial", order=6, alpha0=A0)
    assert isinstance(law, PolynomialLaw) and law.coefficients.size == 7 and rep.e == 1.0
    np.testing.assert_allclose(np.polynomial.Polynomial(law.coefficients)(a), law.pressure(a),
                               rtol=1e-12, atol=1e-6 * p.max())
    # valid, but p ~ (alpha0 - alpha)^(7/6) costs a monomial of p dearly near first contact
    law_w, _ = fit_law(a, p, kind="chebyshev", order=6, alpha0=A0, m=M)
    assert 0.01 < dense_error(law) < 1.0 and dense_error(law) > 100.0 * dense_error(law_w)
    assert np.all(law.dpdalpha(DENSE) < 0.0) and np.all(law.pressure(DENSE) > 0.0)


def test_monotonicity_enforced_on_noisy_data():
    rng = np.random.default_rng(7)
    a, p = data(80)
    noisy = p * (1.0 + 0.02 * rng.standard_normal(p.size))
    noisy[-1] = 0.0
    assert np.any(np.diff(noisy[::-1]) < 0.0)  # the data themselves are not monotone
    for kind, order in (("table", None), ("chebyshev", 10), ("polynomial", 6)):
        law, rep = fit_law(a, noisy, kind=kind, order=order, alpha0=A0, m=M)
        fine = np.linspace(1.0, A0, 5001)
        pf = law.pressure(fine)
        assert np.all(np.diff(pf) <= 1e-14 * pf[:-1]), kind  # flat pieces: rounding only
        assert rep.max_rel_residual < 0.2, kind
    assert fit_law(a, noisy, kind="table", alpha0=A0, m=M)[1].constrained


def test_report_definitions_and_provenance():
    a, p = data(30)
    law, rep = fit_law(a, p, kind="chebyshev", order=4, alpha0=A0, m=M,
                       provenance={"packing": {"kind": "bcc"}})
    assert isinstance(rep, FitReport)
    used = a < A0
    r = (law.pressure(a[used]) - p[used]) / np.maximum(p[used], 1e-3 * p.max())
    assert rep.max_rel_residual == pytest.approx(np.max(np.abs(r)), rel=1e-12)
    assert rep.rms_rel_residual == pytest.approx(np.sqrt(np.mean(r**2)), rel=1e-12)
    assert rep.n_points == used.sum()
    prov = law.provenance
    assert prov["packing"] == {"kind": "bcc"} and prov["fit"]["order"] == 4
    assert len(prov["curve"]["sha256"]) == 64
    with pytest.raises(AttributeError):
        rep.order = 3


def test_alpha0_from_data_and_bad_input():
    a, p = data(30)
    law, rep = fit_law(a, p, kind="table", m=M)  # p = 0 at the last point: alpha0 = A0
    assert rep.alpha0 == a[-1]
    with pytest.raises(ValueError, match="kind"):
        fit_law(a, p, kind="spline")
    with pytest.raises(ValueError, match="order"):
        fit_law(a, p, kind="chebyshev", order=40, alpha0=A0)
    bad = p.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"p\[3\]"):
        fit_law(a, bad)
    with pytest.raises(ValueError, match="alpha0"):
        fit_law(a[:-1], p[:-1], kind="table")  # no zero-pressure point, no alpha0


def test_plot_fit_writes_png(tmp_path):
    a, p = data(30)
    law, rep = fit_law(a, p, kind="chebyshev", order=5, alpha0=A0, m=M)
    out = plot_fit(a, p, law, tmp_path / "fit.png", rep)
    assert out.stat().st_size > 1000 and out.read_bytes()[:4] == b"\x89PNG"
