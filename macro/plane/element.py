"""The 4-node quadrilateral of the 2D solver: one-point integration, total Lagrangian,
Flanagan-Belytschko hourglass control (derivation: docs/model/plane.md).

Reference geometry (set up once, NumPy, :func:`element_geometry`): the centre gradients
b0_JI = dN_I/dX_J at xi = eta = 0 (the mean gradient over the element, Flanagan &
Belytschko 1981),

    b0_X = [Y1 - Y3, Y2 - Y0, Y3 - Y1, Y0 - Y2] / (2 A0),
    b0_Y = [X3 - X1, X0 - X2, X1 - X3, X2 - X0] / (2 A0),

the reference volume V0 = A0 (per unit thickness) or R_c A0 (per radian, R_c the mean
nodal radius), the hourglass vector Gamma_I = (h_I - (h . X) b0_XI - (h . Y) b0_YI) / 4
with h = (1, -1, 1, -1) (orthogonal to every linear field: sum Gamma = 0,
sum Gamma_I X_I = 0), the reference Gram matrix G0 = b0^T b0 and the mass ratio of the
stable-step bound.

Per step and element (kernels below, inlined into ``macro.plane.kernels``):

    F = sum_I x_I (x) b0_I (in plane), F33 = r_c / R_c (axisymmetric) or 1,
    P = J sigma F^-T (block diagonal), f_I = -V0 (P b0_I + e_r P33 / (4 R_c)),
    q = sum_I Gamma_I x_I (hourglass mode), Q = k_h q + c_h dq/dt, f_I -= Q Gamma_I,

so that the internal force is exactly d/dx of V0 W(F) + k_h |q|^2 / 2: the element is
energy consistent and, because q rotates with the body, objective.
"""

from __future__ import annotations

import math

import numpy as np

from macro.jit import kernel
from macro.plane.mesh import element_areas, lumped_masses

H_VECTOR = np.array([1.0, -1.0, 1.0, -1.0])
"""The hourglass base vector h of the bilinear quadrilateral."""


def element_geometry(X, conn, axisymmetric: bool):
    """Reference data of every element: b0 (ne x 8: b0_X then b0_Y), V0 (ne), Gamma
    (ne x 4), R_c (ne; 1 in plane strain), G0 (ne x 3: b0_X.b0_X, b0_Y.b0_Y, b0_X.b0_Y),
    mratio (ne) = (V0 / 4) / min_I int_e N_I (r) dA (>= 1; 1 for plane parallelograms)."""
    P = X[conn]
    x, y = P[..., 0], P[..., 1]
    A0 = element_areas(X, conn)
    bx = np.column_stack([y[:, 1] - y[:, 3], y[:, 2] - y[:, 0], y[:, 3] - y[:, 1],
                          y[:, 0] - y[:, 2]]) / (2.0 * A0[:, None])
    by = np.column_stack([x[:, 3] - x[:, 1], x[:, 0] - x[:, 2], x[:, 1] - x[:, 3],
                          x[:, 2] - x[:, 0]]) / (2.0 * A0[:, None])
    hx = x @ H_VECTOR
    hy = y @ H_VECTOR
    gam = 0.25 * (H_VECTOR[None, :] - hx[:, None] * bx - hy[:, None] * by)
    if axisymmetric:
        Rc = x.mean(axis=1)
        if np.any(Rc <= 0.0):
            e = int(np.flatnonzero(Rc <= 0.0)[0])
            raise ValueError(f"axisymmetric mesh: element {e} has mean radius {Rc[e]:.3g} m; "
                             "allowed > 0 (the mesh must lie in x = r >= 0)")
        if np.any(X[:, 0] < -1e-12 * np.ptp(X[:, 0])):
            raise ValueError("axisymmetric mesh: nodes at r < 0; allowed r >= 0")
    else:
        Rc = np.ones(conn.shape[0])
    V0 = A0 * Rc
    G0 = np.column_stack([np.sum(bx * bx, 1), np.sum(by * by, 1), np.sum(bx * by, 1)])
    shares = _element_mass_shares(X, conn, axisymmetric)
    mratio = (0.25 * V0) / shares.min(axis=1)
    mratio = np.maximum(mratio, 1.0)
    b0 = np.ascontiguousarray(np.column_stack([bx, by]))
    return b0, V0, np.ascontiguousarray(gam), Rc, G0, mratio


def _element_mass_shares(X, conn, axisymmetric):
    """(ne x 4) int_e N_I (r) dA of every element (unit density), by
    :func:`macro.plane.mesh.lumped_masses` on one element at a time (vectorised)."""
    ne = conn.shape[0]
    local = np.arange(4 * ne).reshape(ne, 4)
    m = lumped_masses(X[conn].reshape(-1, 2), local, np.ones(ne), axisymmetric)
    return m.reshape(ne, 4)


# ----------------------------------------------------------------------- inline kernels


@kernel(inline=True)
def center_deformation(b0, e, x, n0, n1, n2, n3):
    """(F11, F12, F21, F22) = sum_I x_I (x) b0_I of element e (x the current positions)."""
    x0 = x[n0, 0]
    x1 = x[n1, 0]
    x2 = x[n2, 0]
    x3 = x[n3, 0]
    y0 = x[n0, 1]
    y1 = x[n1, 1]
    y2 = x[n2, 1]
    y3 = x[n3, 1]
    F11 = x0 * b0[e, 0] + x1 * b0[e, 1] + x2 * b0[e, 2] + x3 * b0[e, 3]
    F12 = x0 * b0[e, 4] + x1 * b0[e, 5] + x2 * b0[e, 6] + x3 * b0[e, 7]
    F21 = y0 * b0[e, 0] + y1 * b0[e, 1] + y2 * b0[e, 2] + y3 * b0[e, 3]
    F22 = y0 * b0[e, 4] + y1 * b0[e, 5] + y2 * b0[e, 6] + y3 * b0[e, 7]
    return F11, F12, F21, F22


@kernel(inline=True)
def min_corner_cross(x, n0, n1, n2, n3):
    """Smallest corner cross product (x_{I+1} - x_I) x (x_{I-1} - x_I) [m2] of the
    quadrilateral: <= 0 means an inverted or non-convex element."""
    ax = x[n1, 0] - x[n0, 0]
    ay = x[n1, 1] - x[n0, 1]
    bx = x[n2, 0] - x[n1, 0]
    by = x[n2, 1] - x[n1, 1]
    cx = x[n3, 0] - x[n2, 0]
    cy = x[n3, 1] - x[n2, 1]
    dx = x[n0, 0] - x[n3, 0]
    dy = x[n0, 1] - x[n3, 1]
    # corner at node 0: next = a, prev = -d; cross(a, -d) = d x a
    c0 = dx * ay - dy * ax
    c1 = ax * by - ay * bx
    c2 = bx * cy - by * cx
    c3 = cx * dy - cy * dx
    return min(min(c0, c1), min(c2, c3))


@kernel(inline=True)
def first_piola(s11, s22, s33, s12, F11, F12, F21, F22, F33):
    """(P11, P12, P21, P22, P33) of P = J sigma F^-T for the block-diagonal F
    (J = det2 F33): P_in = F33 sigma_in cof(F_in), P33 = det2 s33."""
    P11 = F33 * (s11 * F22 - s12 * F12)
    P12 = F33 * (-s11 * F21 + s12 * F11)
    P21 = F33 * (s12 * F22 - s22 * F12)
    P22 = F33 * (-s12 * F21 + s22 * F11)
    P33 = (F11 * F22 - F12 * F21) * s33
    return P11, P12, P21, P22, P33


@kernel(inline=True)
def current_gram(G0, e, i11, i12, i21, i22):
    """(b.b, largest eigenvalue) of the current Gram matrix G = F^-T G0 F^-1 [1/m2]
    (the current centre gradients b_I = F^-T b0_I), from F^-1 = [[i11, i12], [i21, i22]]."""
    a = G0[e, 0]
    b = G0[e, 1]
    c = G0[e, 2]
    # G = Finv^T G0 Finv
    t11 = a * i11 + c * i21
    t12 = a * i12 + c * i22
    t21 = c * i11 + b * i21
    t22 = c * i12 + b * i22
    g11 = i11 * t11 + i21 * t21
    g22 = i12 * t12 + i22 * t22
    g12 = i11 * t12 + i21 * t22
    m = 0.5 * (g11 + g22)
    h = 0.5 * (g11 - g22)
    return g11 + g22, m + math.sqrt(h * h + g12 * g12)


@kernel(inline=True)
def hourglass_mode(gam, e, x, n0, n1, n2, n3):
    """(q_x, q_y) = sum_I Gamma_I x_I [m] of element e."""
    g0 = gam[e, 0]
    g1 = gam[e, 1]
    g2 = gam[e, 2]
    g3 = gam[e, 3]
    qx = g0 * x[n0, 0] + g1 * x[n1, 0] + g2 * x[n2, 0] + g3 * x[n3, 0]
    qy = g0 * x[n0, 1] + g1 * x[n1, 1] + g2 * x[n2, 1] + g3 * x[n3, 1]
    return qx, qy


@kernel(inline=True)
def damped_step(omega2, zeta):
    """Central-difference stable step 2/omega (sqrt(1 + zeta^2) - zeta) [s]."""
    return 2.0 / math.sqrt(omega2) * (math.sqrt(1.0 + zeta * zeta) - zeta)
