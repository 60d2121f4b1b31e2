"""p(alpha) data -> RVE law, with fit diagnostics (docs/model/laws.md).

All fits work in the variable ``w = p**(1/e)`` with ``e`` the first-contact exponent
(``e = 1 + 1/(2m)`` for the similarity law, paper Eq. 32), near-linear in alpha where
``p ~ (alpha0 - alpha)**e`` would make a fit of p ring.  The condition ``p(alpha0) = 0``
is built into the basis, and monotonicity (``dw/dalpha <= 0``, ``w >= 0``) is
enforced: by isotonic regression of the data for tables, by a constrained least-squares
solve (SLSQP, constraints on the law's validation grid) for series when the plain
least-squares solution violates it.

Residuals are relative: ``r_i = (p_law(alpha_i) - p_i) / max(|p_i|, p_floor)`` with
``p_floor = 1e-3 max_i p_i`` (so points near first contact, where p -> 0, do not
dominate).  The condition number is the 2-norm condition number of the weighted,
column-scaled least-squares matrix actually solved (1 for a table, which interpolates).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from coupling.laws import (
    VALIDATION_POINTS,
    ChebyshevLaw,
    PolynomialLaw,
    RVELaw,
    TabulatedLaw,
    curve_sha256,
)

FIT_KINDS = ("table", "chebyshev", "polynomial", "asymptotic")
DEFAULT_ORDER = {"chebyshev": 12, "polynomial": 6, "asymptotic": 4}
P_FLOOR_FRACTION = 1e-3
"""Relative residuals use max(|p_i|, P_FLOOR_FRACTION * max p) as denominator."""
ALPHA_ROUNDOFF_ULPS = 16
"""alpha within ALPHA_ROUNDOFF_ULPS eps of 1 is alpha = 1 (round-off of a remapped cell)."""


def snap_full_density(alpha: np.ndarray) -> np.ndarray:
    """alpha with the values within ALPHA_ROUNDOFF_ULPS ulps of 1 set to exactly 1.

    A compression to ``alpha_min = 1`` measures alpha = v / v_s0 of the remapped cell:
    the product of three edges scaled by (alpha / alpha0)^(1/3), step after step, lands
    a few ulps off the target (0.9999999999999998 for 10 steps on BCC, 1.0000000000000004
    for 5 on SC).  That point is full density, not an overlap of solid volume, and a law
    starting a few ulps above 1 would not cover alpha = 1; a genuinely smaller alpha is
    kept (and refused by the fit).
    """
    alpha = np.array(alpha, dtype=np.float64)
    tol = ALPHA_ROUNDOFF_ULPS * np.finfo(np.float64).eps
    alpha[np.abs(alpha - 1.0) <= tol] = 1.0
    return alpha


@dataclass(frozen=True)
class FitReport:
    """Diagnostics of one fit.

    max_rel_residual, rms_rel_residual: over the data points on [alpha_lo, alpha0],
    relative to max(|p_i|, p_floor_Pa); condition_number: of the least-squares matrix
    (1.0 for a table); n_points: data points used; order: Chebyshev/polynomial degree
    or number of table nodes; e: exponent of w = p**(1/e); constrained: whether the
    monotonicity constraints were active.
    """

    kind: str
    order: int
    n_points: int
    max_rel_residual: float
    rms_rel_residual: float
    condition_number: float
    e: float
    alpha0: float
    p_floor_Pa: float
    constrained: bool

    def to_dict(self) -> dict:
        return asdict(self)

    def summary(self) -> str:
        return (f"{self.kind} fit, order {self.order}, {self.n_points} points: max relative "
                f"residual {self.max_rel_residual:.3e}, RMS {self.rms_rel_residual:.3e}, "
                f"condition number {self.condition_number:.3e} (e = {self.e:.6g}, "
                f"alpha0 = {self.alpha0:.6g})")


MONOTONE_TOLERANCE = 1e-3
"""A loading curve is non-monotone when p rises with alpha by more than this x max p."""
RESIDUAL_WARNING = 0.05
"""`rve fit` warns when the max relative residual of the fit exceeds this."""


def monotonicity_violation(alpha, p) -> tuple[float, float | None]:
    """(largest rise of p with increasing alpha / max p, alpha where it peaks).

    A loading curve has p non-increasing in alpha; with the points sorted by alpha, the
    rise at point i is p_i - min_{j<i} p_j (p above the lowest pressure met at smaller
    alpha).  Returns (0, None) for a monotone curve or one without positive pressure.
    """
    alpha = np.asarray(alpha, dtype=np.float64).ravel()
    p = np.asarray(p, dtype=np.float64).ravel()
    order = np.argsort(alpha, kind="stable")
    a, q = alpha[order], p[order]
    p_max = float(np.max(q)) if q.size else 0.0
    if q.size < 2 or not p_max > 0.0:
        return 0.0, None
    rise = q[1:] - np.minimum.accumulate(q[:-1])
    i = int(np.argmax(rise))
    if not rise[i] > 0.0:
        return 0.0, None
    return float(rise[i] / p_max), float(a[i + 1])


def exponent_of_m(m: float) -> float:
    """First-contact exponent e = 1 + 1/(2m) of the similarity law (paper Eq. 32)."""
    if not (np.isfinite(m) and m > 0.0):
        raise ValueError(f"m = {m!r} is out of range; allowed > 0")
    return 1.0 + 0.5 / m


def estimate_exponent(alpha, p, alpha0: float) -> float:
    """e from log p against log(alpha0 - alpha) over the lowest-pressure third of the
    positive points (clamped to [1, 3]; 1 if fewer than 3 points)."""
    sel = (p > 0.0) & (alpha < alpha0)
    a, q = alpha[sel], p[sel]
    if a.size < 3:
        return 1.0
    k = max(3, a.size // 3)
    idx = np.argsort(q)[:k]
    slope = np.polyfit(np.log(alpha0 - a[idx]), np.log(q[idx]), 1)[0]
    return float(np.clip(slope, 1.0, 3.0))


def _prepare(alpha, p, alpha0, m, e):
    alpha = snap_full_density(np.asarray(alpha, dtype=np.float64).ravel())
    p = np.asarray(p, dtype=np.float64).ravel()
    if alpha.shape != p.shape:
        raise ValueError(f"alpha and p: sizes differ ({alpha.size}, {p.size})")
    for name, arr in (("alpha", alpha), ("p", p)):
        if not np.all(np.isfinite(arr)):
            i = int(np.flatnonzero(~np.isfinite(arr))[0])
            raise ValueError(f"{name}[{i}] = {arr[i]!r} is not finite")
    if np.any(alpha < 1.0):
        i = int(np.argmin(alpha))
        raise ValueError(f"alpha[{i}] = {alpha[i]!r} is out of range; allowed >= 1")
    order = np.argsort(alpha, kind="stable")
    alpha, p = alpha[order], p[order]
    # average repeated alphas
    ua, inv = np.unique(alpha, return_inverse=True)
    if ua.size != alpha.size:
        p = np.bincount(inv, weights=p) / np.bincount(inv)
        alpha = ua
    positive = p > 0.0
    if not positive.any():
        raise ValueError("p: no positive pressure in the curve; nothing to fit")
    a_last = alpha[positive].max()
    if alpha0 is None:
        zeros = alpha[(~positive) & (alpha > a_last)]
        if zeros.size:
            alpha0 = float(zeros.min())
        else:
            raise ValueError("alpha0: the curve has no zero-pressure point after its last "
                             "positive one; give alpha0 (--alpha0)")
    alpha0 = float(alpha0)
    if not (np.isfinite(alpha0) and alpha0 > 1.0):
        raise ValueError(f"alpha0 = {alpha0!r} is out of range; allowed > 1")
    if a_last >= alpha0:
        raise ValueError(f"alpha0 = {alpha0!r}: the curve has p = {p[alpha == a_last][0]:.6g} Pa "
                         f"> 0 at alpha = {a_last!r} >= alpha0")
    keep = alpha < alpha0
    alpha, p = alpha[keep], p[keep]
    if alpha.size < 2:
        raise ValueError(f"alpha: fewer than 2 points below alpha0 = {alpha0:.6g}")
    if e is None:
        e = exponent_of_m(m) if m is not None else estimate_exponent(alpha, p, alpha0)
    e = float(e)
    if not (np.isfinite(e) and e >= 1.0):
        raise ValueError(f"e = {e!r} is out of range; allowed >= 1")
    return alpha, p, alpha0, e


def _residuals(law: RVELaw, alpha, p):
    p_floor = P_FLOOR_FRACTION * float(np.max(p))
    r = (law.pressure(alpha) - p) / np.maximum(np.abs(p), p_floor)
    return float(np.max(np.abs(r))), float(np.sqrt(np.mean(r**2))), p_floor


def _series_basis(kind, x, lo, a0, K):
    """Values and d/dalpha of the K basis functions phi_k(alpha) with phi_k(alpha0) = 0.

    chebyshev: phi_k = T_k(t) - 1, k = 1..K (t(alpha0) = 1 so T_k = 1 there);
    polynomial: the same Chebyshev basis (solved well-conditioned, then converted).
    """
    t = (2.0 * x - lo - a0) / (a0 - lo)
    V = np.polynomial.chebyshev.chebvander(t, K)  # T_0..T_K
    B = V[:, 1:] - 1.0
    D = np.zeros_like(B)
    for k in range(1, K + 1):
        ck = np.zeros(K + 1)
        ck[k] = 1.0
        D[:, k - 1] = np.polynomial.chebyshev.chebval(t, np.polynomial.chebyshev.chebder(ck))
    return B, D * (2.0 / (a0 - lo))


def _solve_series(kind, alpha, y, weights, lo, a0, K, monotone):
    """Weighted least squares for y = sum_k c_k phi_k(alpha); constrained if needed."""
    B, _ = _series_basis(kind, alpha, lo, a0, K)
    A = B * weights[:, None]
    b = y * weights
    scale = np.linalg.norm(A, axis=0)
    scale[scale == 0.0] = 1.0
    As = A / scale
    cond = float(np.linalg.cond(As))
    cs, *_ = np.linalg.lstsq(As, b, rcond=None)
    grid = np.linspace(lo, a0, VALIDATION_POINTS)
    Bg, Dg = _series_basis(kind, grid, lo, a0, K)
    Bgs, Dgs = Bg / scale, Dg / scale

    def ok(c):
        w, dw = Bgs @ c, Dgs @ c
        wmax = np.max(np.abs(w))
        return np.all(w >= -1e-12 * wmax) and np.all(dw <= 0.0)

    constrained = False
    if monotone and not ok(cs):
        from scipy.optimize import minimize

        bnorm = float(np.linalg.norm(b)) or 1.0
        wscale = float(np.max(np.abs(y))) or 1.0

        def fun(c):
            r = As @ c - b / bnorm
            return 0.5 * float(r @ r), As.T @ r

        cons = [{"type": "ineq", "fun": lambda c: -(Dgs @ c) / wscale * bnorm,
                 "jac": lambda c: -Dgs / wscale * bnorm},
                {"type": "ineq", "fun": lambda c: (Bgs @ c) / wscale * bnorm,
                 "jac": lambda c: Bgs / wscale * bnorm}]
        res = minimize(fun, cs / bnorm, jac=True, constraints=cons, method="SLSQP",
                       options={"maxiter": 500, "ftol": 1e-16})
        cs = res.x * bnorm
        constrained = True
    return cs / scale, cond, constrained


def fit_law(alpha, p, kind: str = "table", order: int | None = None,
            alpha0: float | None = None, m: float | None = None, e: float | None = None,
            monotone: bool = True, provenance: dict | None = None):
    """Fit an RVE law to p(alpha) data [Pa]; returns ``(law, FitReport)``.

    kind: "table" (monotone PCHIP of w through the data, or ``order`` nodes picked
    evenly from it), "chebyshev" (degree ``order`` series of w, default 12) or
    "polynomial" (monomial Eq. 64 of p, degree ``order``, default 6; e = 1) or
    "asymptotic" (p = A (alpha0 - alpha)^e q(alpha)^e with e = 1 + 1/(2m) exactly and
    q a Chebyshev series of degree ``order - 1``, default order 4, q(alpha0) = 1: the
    similarity law's onset at first contact; a ChebyshevLaw of w = p**(1/e); needs m
    or e; the provenance gives A [Pa] and e under ``fit.asymptote``).
    alpha0: first contact (default: the first zero-pressure point after the last
    positive one); m: similarity exponent giving e = 1 + 1/(2m); e: the exponent
    directly (default: from m, else estimated from the data near alpha0).
    """
    if kind not in FIT_KINDS:
        raise ValueError(f"kind = {kind!r} is out of range; allowed {', '.join(FIT_KINDS)}")
    if order is not None and (int(order) != order or order < 1):
        raise ValueError(f"order = {order!r} is out of range; allowed integer >= 1")
    if kind == "polynomial":
        e = 1.0
    if kind == "asymptotic" and m is None and e is None:
        raise ValueError("kind = 'asymptotic' needs the similarity exponent m "
                         "(e = 1 + 1/(2m)) or e; an exponent estimated from the data is "
                         "not an asymptote")
    sha = curve_sha256(np.asarray(alpha, dtype=np.float64).ravel(),
                       np.asarray(p, dtype=np.float64).ravel())
    alpha, p, alpha0, e = _prepare(alpha, p, alpha0, m, e)
    lo = float(alpha[0])
    constrained = False
    if kind == "table":
        q = np.maximum(p, 0.0)
        if monotone:
            from scipy.optimize import isotonic_regression

            q_iso = isotonic_regression(q, increasing=False).x
            constrained = bool(np.any(q_iso != q))
            q = q_iso
        nodes_a = np.append(alpha, alpha0)
        nodes_p = np.append(q, 0.0)
        if order is not None:
            if order < 2:
                raise ValueError(f"order = {order} is out of range for a table; allowed >= 2")
            idx = np.unique(np.round(np.linspace(0, nodes_a.size - 1, int(order))).astype(int))
            nodes_a, nodes_p = nodes_a[idx], nodes_p[idx]
        law_order = nodes_a.size
        law = TabulatedLaw(nodes_a, nodes_p, e=e)
        cond = 1.0
    else:
        K = int(order) if order is not None else DEFAULT_ORDER[kind]
        if alpha.size < K + 1:
            raise ValueError(f"order = {K} needs at least {K + 1} points below alpha0; "
                             f"the curve has {alpha.size}")
        y = np.maximum(p, 0.0) ** (1.0 / e)
        w_floor = (P_FLOOR_FRACTION * float(np.max(p))) ** (1.0 / e)
        weights = 1.0 / np.maximum(y, w_floor)
        series = "chebyshev" if kind == "asymptotic" else kind
        c, cond, constrained = _solve_series(series, alpha, y, weights, lo, alpha0, K,
                                             monotone)
        cheb = np.concatenate([[-np.sum(c)], c])  # c_0 makes w(alpha0) = 0
        law_order = K
        if kind in ("chebyshev", "asymptotic"):
            law = ChebyshevLaw(cheb, lo, alpha0, e=e)
        else:
            ser = np.polynomial.Chebyshev(cheb, domain=[lo, alpha0])
            mono = ser.convert(kind=np.polynomial.Polynomial).coef
            law = PolynomialLaw(mono, alpha0, alpha_lo=lo)
    mx, rms, p_floor = _residuals(law, alpha, p)
    report = FitReport(kind=kind, order=int(law_order), n_points=int(alpha.size),
                       max_rel_residual=mx, rms_rel_residual=rms, condition_number=cond,
                       e=e, alpha0=alpha0, p_floor_Pa=p_floor, constrained=constrained)
    prov = dict(provenance or {})
    prov["fit"] = report.to_dict()
    if kind == "asymptotic":
        prov["fit"]["asymptote"] = asymptote(law)
    prov.setdefault("curve", {})
    prov["curve"] = dict(prov["curve"], sha256=sha, sha256_of="alpha and p as given, "
                         "little-endian float64, concatenated", n_points=int(alpha.size))
    law = type(law).from_params(law.params, prov)
    return law, report


def asymptote(law: ChebyshevLaw) -> dict:
    """{"A_Pa", "e"} of p ~ A (alpha0 - alpha)^e at first contact of a series law in
    w = p**(1/e): w = -w'(alpha0)(alpha0 - alpha) + O(..^2), so A = (-w'(alpha0))^e."""
    lo, a0 = law.domain
    e = float(law.params[3])
    S = np.polynomial.Chebyshev(law.coefficients, domain=[lo, a0])
    slope = float(S.deriv()(a0))
    if not slope < 0.0:
        raise ValueError(f"asymptotic fit: dw/dalpha(alpha0) = {slope:.6g} is not < 0; the "
                         "law does not start as A (alpha0 - alpha)^e (raise the order)")
    return {"A_Pa": (-slope) ** e, "e": e}


def plot_fit(alpha, p, law: RVELaw, path, report: FitReport | None = None, title=None):
    """PNG of the data against the law (top) and the relative residuals (bottom)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    alpha = np.asarray(alpha, dtype=np.float64)
    p = np.asarray(p, dtype=np.float64)
    lo, a0 = law.domain
    grid = np.linspace(min(lo, float(alpha.min())), a0, 600)
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(6.0, 6.0),
                                   gridspec_kw={"height_ratios": [3, 1.4]})
    ax1.plot(alpha, p / 1e6, "o", ms=3, label="data")
    ax1.plot(grid, law.pressure(grid) / 1e6, "-", lw=1.2, label=f"law ({law.kind_name})")
    ax1.set_ylabel("p [MPa]")
    ax1.legend()
    if title or report is not None:
        import textwrap

        ax1.set_title("\n".join(textwrap.wrap(title or report.summary(), 80)), fontsize=8)
    sel = alpha <= a0
    p_floor = P_FLOOR_FRACTION * float(np.max(p[sel]))
    r = (law.pressure(alpha[sel]) - p[sel]) / np.maximum(np.abs(p[sel]), p_floor)
    ax2.plot(alpha[sel], r, ".", ms=3)
    ax2.axhline(0.0, color="k", lw=0.6)
    ax2.set_xlabel("alpha")
    ax2.set_ylabel("relative residual")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
