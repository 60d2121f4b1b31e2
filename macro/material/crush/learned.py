"""Numba evaluators of *learned* crush curves (RVE laws p(alpha)), kinds 2-4.

A learned law reaches the kernels as ``(kind, params)`` (kind codes in
``macro/material/crush/kinds.py``).  ``alpha`` is the distension (porous volume over solid
volume, >= 1), ``p`` the pressure [Pa].  Every params array starts with the same
4-entry header

    params[0] = n         number of nodes / coefficients (stored as a float)
    params[1] = alpha_lo  lower end of the fitted domain (>= 1)
    params[2] = alpha0    distension of first contact, p(alpha0) = 0 (upper end)
    params[3] = e         exponent of the first-contact power law (>= 1)

followed by the arrays of the kind:

* ``KIND_TABLE`` (2): ``[hdr(4), alpha_1..alpha_n, w_1..w_n, s_1..s_n]``: a monotone
  piecewise-cubic Hermite (PCHIP) interpolant of ``w(alpha) = p**(1/e)`` with nodes
  ``alpha_1 = alpha_lo < ... < alpha_n = alpha0`` (increasing), values ``w_i >= 0``
  (non-increasing, ``w_n = 0``) and slopes ``s_i = dw/dalpha <= 0`` at the nodes
  (Fritsch-Carlson slopes, computed by ``coupling/laws.py``).
* ``KIND_CHEBYSHEV`` (3): ``[hdr(4), c_0..c_{n-1}]``: ``w(alpha) = sum_k c_k T_k(t)``,
  ``t = (2 alpha - alpha_lo - alpha0) / (alpha0 - alpha_lo)`` in [-1, 1], and
  ``p = w**e``.
* ``KIND_POLYNOMIAL`` (4): ``[hdr(4), c_0..c_{n-1}]``: the monomial ``p = sum_i c_i
  alpha**i`` of paper Eq. 64 (c_i in Pa); ``e`` must be 1 (no transform).

Why ``w = p**(1/e)``: near first contact every contact of a lattice carries a force
``F ~ delta**(1 + 1/(2m))`` (similarity law, paper Eq. 32) and ``delta`` is linear in
``alpha0 - alpha``, so ``p ~ (alpha0 - alpha)**e`` with ``e = 1 + 1/(2m)``.  A polynomial
in ``alpha`` cannot follow a fractional power at the end of its interval and rings
(wrong-sign slopes, negative pressures); ``w`` is an analytic function with a
non-vanishing slope at ``alpha0``, so PCHIP and Chebyshev series of ``w`` converge fast
and stay monotone (docs/model/laws.md).  ``e = 1`` gives a plain table/series of p.

Behaviour outside the domain (defined, not an error):

* ``alpha >= alpha0``: ``p = 0``, ``dp/dalpha = 0``.
* ``alpha < alpha_lo``: linear continuation ``p(alpha_lo) + p'(alpha_lo) (alpha -
  alpha_lo)`` (the solver switches to the dense EOS at alpha = 1 anyway).
* inverse: ``p <= 0`` gives ``alpha0``; ``p`` above the pressure of the (continued) law
  at ``alpha = 1`` gives 1.  A NaN argument gives NaN (the driver checks finiteness).

The inverse solves the monotone law in the ``w`` variable with a safeguarded Newton
iteration inside a bracket that always shrinks (bisection when a Newton step leaves
it), to ``|d alpha| <= 1e-15 (1 + alpha)``.  For the table the bracket is first
narrowed to one interval by bisection over the nodes.

NumPy/SciPy reference twins with the same signatures (``*_reference``) are at the end
of the module; the tests compare them with the kernels.
"""

from __future__ import annotations

import numpy as np

from macro.jit import kernel
from macro.material.crush.kinds import KIND_CHEBYSHEV, KIND_POLYNOMIAL, KIND_TABLE

HEADER = 4
"""Number of header entries in every learned params array."""
LEARNED_N = 0
"""Header slot: number of nodes / coefficients (stored as a float)."""
LEARNED_ALPHA_LO = 1
"""Header slot: lower end alpha_lo of the fitted domain (>= 1)."""
LEARNED_ALPHA0 = 2
"""Header slot: alpha0, distension of first contact (p(alpha0) = 0; the upper end)."""
LEARNED_EXPONENT = 3
"""Header slot: exponent e of the first-contact power law (>= 1)."""


@kernel
def _n(params):
    return int(params[0] + 0.5)


@kernel
def _table_w(params, alpha):
    """Cubic Hermite value and slope of w at alpha in [alpha_1, alpha_n] (KIND_TABLE)."""
    n = _n(params)
    xs = params[HEADER:HEADER + n]
    # interval i with xs[i] <= alpha <= xs[i+1] by bisection
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= alpha:
            lo = mid
        else:
            hi = mid
    return _table_w_interval(params, lo, alpha)


@kernel
def _table_w_interval(params, i, alpha):
    n = _n(params)
    x0 = params[HEADER + i]
    x1 = params[HEADER + i + 1]
    y0 = params[HEADER + n + i]
    y1 = params[HEADER + n + i + 1]
    s0 = params[HEADER + 2 * n + i]
    s1 = params[HEADER + 2 * n + i + 1]
    h = x1 - x0
    t = (alpha - x0) / h
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = t3 - 2.0 * t2 + t
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = t3 - t2
    w = h00 * y0 + h10 * h * s0 + h01 * y1 + h11 * h * s1
    dh00 = (6.0 * t2 - 6.0 * t) / h
    dh10 = 3.0 * t2 - 4.0 * t + 1.0
    dh01 = (-6.0 * t2 + 6.0 * t) / h
    dh11 = 3.0 * t2 - 2.0 * t
    dw = dh00 * y0 + dh10 * s0 + dh01 * y1 + dh11 * s1
    return w, dw


@kernel
def _chebyshev_w(params, alpha):
    """Chebyshev series value and slope of w at alpha (KIND_CHEBYSHEV)."""
    n = _n(params)
    a_lo = params[1]
    a0 = params[2]
    scale = 2.0 / (a0 - a_lo)
    t = (2.0 * alpha - a_lo - a0) / (a0 - a_lo)
    # T_k and T_k' by the three-term recurrences
    t_prev = 1.0
    t_cur = t
    d_prev = 0.0
    d_cur = 1.0
    w = params[HEADER]
    dw = 0.0
    if n > 1:
        w += params[HEADER + 1] * t_cur
        dw += params[HEADER + 1] * d_cur
    for k in range(2, n):
        t_next = 2.0 * t * t_cur - t_prev
        d_next = 2.0 * t_cur + 2.0 * t * d_cur - d_prev
        w += params[HEADER + k] * t_next
        dw += params[HEADER + k] * d_next
        t_prev = t_cur
        t_cur = t_next
        d_prev = d_cur
        d_cur = d_next
    return w, dw * scale


@kernel
def _polynomial_w(params, alpha):
    """Horner value and slope of p = sum c_i alpha^i (KIND_POLYNOMIAL, Eq. 64)."""
    n = _n(params)
    w = 0.0
    dw = 0.0
    for i in range(n - 1, -1, -1):
        dw = dw * alpha + w
        w = w * alpha + params[HEADER + i]
    return w, dw


@kernel
def learned_w(kind, params, alpha):
    """(w, dw/dalpha) of the law's transformed variable, p = max(w, 0)**e, no clamping.

    Valid for alpha_lo <= alpha <= alpha0; the validation in ``coupling/laws.py`` reads
    it to catch negative or rising w that ``learned_pressure`` would clamp away.
    """
    if kind == KIND_TABLE:
        return _table_w(params, alpha)
    elif kind == KIND_CHEBYSHEV:
        return _chebyshev_w(params, alpha)
    elif kind == KIND_POLYNOMIAL:
        return _polynomial_w(params, alpha)
    return np.nan, np.nan


@kernel
def _p_dp_inside(kind, params, alpha):
    """p and dp/dalpha for alpha_lo <= alpha < alpha0, p = max(w, 0)**e."""
    e = params[3]
    w, dw = learned_w(kind, params, alpha)
    if w <= 0.0:
        return 0.0, 0.0
    if e == 1.0:
        return w, dw
    we1 = w ** (e - 1.0)
    return we1 * w, e * we1 * dw


@kernel
def _p_dp(kind, params, alpha):
    a_lo = params[1]
    a0 = params[2]
    if alpha != alpha:
        return np.nan, np.nan
    if alpha >= a0:
        return 0.0, 0.0
    if alpha < a_lo:
        p_lo, dp_lo = _p_dp_inside(kind, params, a_lo)
        return p_lo + dp_lo * (alpha - a_lo), dp_lo
    return _p_dp_inside(kind, params, alpha)


@kernel
def learned_pressure(kind, params, alpha):
    """Pressure p(alpha) [Pa] of a learned law (kinds 2-4; layouts in the module doc)."""
    p, _ = _p_dp(kind, params, alpha)
    return p


@kernel
def learned_dpdalpha(kind, params, alpha):
    """Slope dp/dalpha [Pa] of a learned law (<= 0 on a valid law)."""
    _, dp = _p_dp(kind, params, alpha)
    return dp


@kernel
def learned_alpha0(kind, params):
    """Distension of first contact alpha0 (p = 0 for alpha >= alpha0)."""
    return params[2]


@kernel
def _solve_w(kind, params, target, lo, hi):
    """alpha in [lo, hi] with w(alpha) = target, w non-increasing (safeguarded Newton)."""
    if kind == KIND_TABLE:
        n = _n(params)
        ys = params[HEADER + n:HEADER + 2 * n]
        # node values decrease with index; find i with ys[i] >= target >= ys[i+1]
        i_lo = 0
        i_hi = n - 1
        while i_hi - i_lo > 1:
            mid = (i_lo + i_hi) // 2
            if ys[mid] >= target:
                i_lo = mid
            else:
                i_hi = mid
        lo = params[HEADER + i_lo]
        hi = params[HEADER + i_hi]
        if ys[i_lo] == target:
            return lo
    x = 0.5 * (lo + hi)
    for _ in range(200):
        if kind == KIND_TABLE:
            w, dw = _table_w(params, x)
        else:
            w, dw = learned_w(kind, params, x)
        g = w - target
        if g > 0.0:
            lo = x  # w too large: alpha must grow
        elif g < 0.0:
            hi = x
        else:
            return x
        x_new = x - g / dw if dw < 0.0 else 0.5 * (lo + hi)
        if not (lo < x_new < hi):
            x_new = 0.5 * (lo + hi)
        if abs(x_new - x) <= 1e-15 * (1.0 + abs(x)) or hi - lo <= 1e-15 * (1.0 + hi):
            return x_new
        x = x_new
    return x


@kernel
def learned_alpha(kind, params, p):
    """Inverse alpha(p) of a learned law: alpha0 for p <= 0, 1 above p(1)."""
    a_lo = params[1]
    a0 = params[2]
    e = params[3]
    if p != p:
        return np.nan
    if p <= 0.0:
        return a0
    p_lo, dp_lo = _p_dp_inside(kind, params, a_lo)
    if p >= p_lo:
        if dp_lo >= 0.0:
            return max(1.0, a_lo) if p == p_lo else 1.0
        a = a_lo + (p - p_lo) / dp_lo
        return a if a > 1.0 else 1.0
    target = p if e == 1.0 else p ** (1.0 / e)
    return _solve_w(kind, params, target, a_lo, a0)


# ----------------------------------------------------------------------------------
# NumPy / SciPy reference twins (same signatures), used by the tests.


def _w_reference(kind, params, alpha):
    params = np.asarray(params, dtype=np.float64)
    n = int(round(params[0]))
    a_lo, a0 = params[1], params[2]
    if kind == KIND_TABLE:
        from scipy.interpolate import CubicHermiteSpline

        xs = params[HEADER:HEADER + n]
        spl = CubicHermiteSpline(xs, params[HEADER + n:HEADER + 2 * n],
                                 params[HEADER + 2 * n:HEADER + 3 * n])
        return float(spl(alpha)), float(spl.derivative()(alpha))
    if kind == KIND_CHEBYSHEV:
        from numpy.polynomial import Chebyshev

        ser = Chebyshev(params[HEADER:HEADER + n], domain=[a_lo, a0])
        return float(ser(alpha)), float(ser.deriv()(alpha))
    if kind == KIND_POLYNOMIAL:
        from numpy.polynomial import Polynomial

        poly = Polynomial(params[HEADER:HEADER + n])
        return float(poly(alpha)), float(poly.deriv()(alpha))
    raise ValueError(f"kind = {kind} is out of range; allowed 2, 3, 4")


def _p_dp_reference(kind, params, alpha):
    a_lo, a0, e = float(params[1]), float(params[2]), float(params[3])
    if np.isnan(alpha):
        return np.nan, np.nan
    if alpha >= a0:
        return 0.0, 0.0
    x = max(alpha, a_lo)
    w, dw = _w_reference(kind, params, x)
    if w <= 0.0:
        p, dp = 0.0, 0.0
    else:
        p, dp = w**e, e * w ** (e - 1.0) * dw
    if alpha < a_lo:
        return p + dp * (alpha - a_lo), dp
    return p, dp


def learned_pressure_reference(kind, params, alpha):
    """NumPy/SciPy twin of :func:`learned_pressure`."""
    return _p_dp_reference(kind, params, alpha)[0]


def learned_dpdalpha_reference(kind, params, alpha):
    """NumPy/SciPy twin of :func:`learned_dpdalpha`."""
    return _p_dp_reference(kind, params, alpha)[1]


def learned_alpha0_reference(kind, params):
    """Python twin of :func:`learned_alpha0`."""
    return float(params[2])


def learned_alpha_reference(kind, params, p):
    """SciPy (brentq on p(alpha) - p) twin of :func:`learned_alpha`."""
    from scipy.optimize import brentq

    a_lo, a0 = float(params[1]), float(params[2])
    if np.isnan(p):
        return np.nan
    if p <= 0.0:
        return a0
    p_lo, dp_lo = _p_dp_reference(kind, params, a_lo)
    if p >= p_lo:
        if dp_lo >= 0.0:
            return 1.0
        return max(1.0, a_lo + (p - p_lo) / dp_lo)
    return brentq(lambda a: learned_pressure_reference(kind, params, a) - p, a_lo, a0,
                  xtol=1e-15, rtol=1e-15, maxiter=500)
