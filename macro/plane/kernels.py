"""Numba kernels of the explicit 2D solver: plane strain and axisymmetric Q4 elements.

Per step (central difference, as the 1D solver, ``macro.bar.kernels``):

    x_{n+1} = x_n + dx,  dx = dt v_n + dt^2/2 a_n       (prescribed components: x = X + u(t))
    f_{n+1} = f_int(x_{n+1}) + f_contact + f_wall       (:func:`force_pass`)
    a_{n+1} = f / m,  v_{n+1} = v_n + dt/2 (a_n + a_{n+1})   (prescribed: u', u''; fixed: 0)

Element (``macro.plane.element``): centre F, material point (``macro.material.point``),
artificial viscosity sigma^v = 2 eta dev D (Eq. 42, eta = C rho c h as in 1D) plus the bulk
viscosity q = rho h (Q2 h tr(D)^2 - Q1 c tr(D)) in compression (tr D < 0), P = J sigma
F^-T, nodal forces, Flanagan-Belytschko hourglass forces. Work: internal (trapezoid of
P : dF V0, elastic + plastic + viscous), hourglass (trapezoid of Q . dq), contact and
boundary (trapezoid of the nodal contact / reaction forces times dx).

Stable step per element: omega^2 <= 4 c^2 (b.b + 1/(4 r_c^2)) mratio + 4 k_h Gamma.Gamma
mratio / (rho0 V0) (docs/model/plane.md: the Rayleigh quotient of the one-point element
with the longitudinal modulus rho c^2 and the current centre gradients b), damped by
zeta = omega M_v / (2 rho c^2) with M_v = 4 eta / 3 + rho h (Q1 c + Q2 h |tr D|):
dt_e = 2/omega (sqrt(1 + zeta^2) - zeta). The next step is dt_safety x the minimum over
elements, contact and wall nodes, and at most MAX_STRAIN_INCREMENT / max|Fdot|; it is
recomputed every step (and a user step is checked against it every step).

Containers (namedtuples of arrays): :data:`Nodes`, :data:`Mesh`, :data:`Bodies`,
:data:`Elements`, ``macro.plane.contact.Contacts``/``Walls``, :data:`Drives`; the float64
``clock`` (``CL_*``), ``tally`` (``TL_*``) and the int64 ``status`` [code, index, what set
the step (``DT_*``), its index]. The NumPy twin is ``macro.plane.reference``.
"""

from __future__ import annotations

import math
from collections import namedtuple

from macro.jit import hot
from macro.material.elastic import hencky_update
from macro.material.j2_metal import j2_metal_update
from macro.material.kinds import MAT_ELASTIC, MAT_J2_METAL, MAT_MIE_GRUNEISEN, MAT_POROUS
from macro.material.mie_gruneisen import mie_gruneisen_update
from macro.material.point import material_update
from macro.material.porous import porous_update
from macro.plane.boundary import curve_eval
from macro.plane.contact import contact_pass, wall_pass
from macro.plane.element import (
    center_deformation,
    current_gram,
    first_piola,
    hourglass_mode,
    min_corner_cross,
)

Nodes = namedtuple("Nodes", ["X", "x", "v", "a", "f", "dx", "fc", "fc_prev", "mass",
                             "inv_mass", "omega2"])
"""Per node (n x 2 unless noted): reference and current positions [m], velocity [m/s],
acceleration [m/s2], force [N per m of thickness, or N per radian], the last position
increment [m], contact/wall force of this and of the last pass, mass (n) [kg/m or
kg/rad], inverse mass per component (0: fixed or prescribed), omega2 (n): the largest
element frequency bound at the node [1/s2]."""
Mesh = namedtuple("Mesh", ["conn", "elem_body", "body_off", "b0", "V0", "gam", "Rc", "G0",
                           "mratio", "axisym"])
"""Per element: nodes (ne x 4), body, (body_off: the first element of every body and the
total, nb + 1), centre gradients b0 (ne x 8), reference volume V0 [m2 or m3/rad],
hourglass vector (ne x 4), mean reference radius (1 in plane strain), reference Gram
matrix (ne x 3) [1/m2], mass ratio of the step bound; axisym 0 or 1."""
Bodies = namedtuple("Bodies", ["kind", "params", "rho0", "visc", "q1", "q2", "hg_k",
                               "hg_v"])
"""Per body: material kind, params row (padded), rho0 [kg/m3], Eq. 42 coefficient C, bulk
viscosity Q1 (linear) and Q2 (quadratic), hourglass stiffness and viscosity coefficients."""
Elements = namedtuple("Elements", ["state", "F", "P", "sig", "qb", "c", "work", "hg",
                                   "hg_work", "rate"])
"""Per element: material state row, F and P of the last pass (F11, F12, F21, F22, F33),
Cauchy stress (s11, s22, s33, s12) [Pa] including viscosity, bulk viscous pressure [Pa],
wave speed [m/s], internal work [J/m or J/rad], hourglass (Q_x, Q_y [N/m], q_x, q_y [m]),
hourglass work, largest |Fdot| [1/s]."""
Drives = namedtuple("Drives", ["node", "comp", "curve", "first", "last", "t0", "T", "coef",
                               "reaction"])
"""Prescribed components: node, component (0 x, 1 y), curve index and the segment range
first..last of that curve in t0, T, coef (``macro.plane.boundary``); the reaction force of
the last pass per component [N/m or N/rad]."""

CL_T = 0
CL_T_STOP = 1
CL_DT_NEXT = 2
CL_DT_USER = 3
CL_SAFETY = 4
CL_DT_STABLE = 5
CL_DT_FLOOR = 6  # a stable step below this stops the run (STATUS_DT_VANISHED) [s]
CLOCK_SIZE = 7

TL_CONTACT_WORK = 0  # work of contact and wall forces on the bodies [J/m or J/rad]
TL_BOUNDARY_WORK = 1  # work of the reactions at prescribed components
TALLY_SIZE = 2

DT_ELEMENT = 0
DT_CONTACT = 1
DT_WALL = 2
DT_STRAIN = 3
DT_USER = 4
DT_NAMES = {DT_ELEMENT: "element", DT_CONTACT: "contact", DT_WALL: "wall",
            DT_STRAIN: "strain increment cap", DT_USER: "user step"}

MAX_STRAIN_INCREMENT = 0.02
"""Largest |Fdot| dt per step the adaptive step allows (as in the 1D solver)."""
NOMINAL_DT_AT_REST = 1e-12
"""Step [s] passed to rate-dependent materials by the initial force pass (dt = 0)."""
DT_VANISHED = 1e-30
DT_COLLAPSE = 1e-4
"""A stable step below DT_COLLAPSE x the initial stable step stops the run: an element is
being crushed towards a pole of its material (e.g. Mie-Gruneisen at J = 1 - 1/s), and
the steps would shrink without end instead of failing."""
SHEAR_ROUNDOFF = 1e-12
"""|F12|, |F21| below this are set to 0 (a uniaxial motion computes them as +-1e-14 from
the different summation orders at its nodes; at 0 the material points take their
diagonal paths, as in the 1D solver, ~2x cheaper for the porous specimen)."""

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_DT_UNSTABLE = 2
STATUS_INVERTED = 3
STATUS_DT_VANISHED = 4
STATUS_INTERPENETRATION = 5


@hot(inline=True)
def _begin(e, x, mesh):
    """(ok, (F11, F12, F21, F22, F33, r_c)) of element e at the positions x; ok False for
    a folded corner or (axisymmetric) a centre at r <= 0."""
    conn = mesh.conn
    n0 = conn[e, 0]
    n1 = conn[e, 1]
    n2 = conn[e, 2]
    n3 = conn[e, 3]
    F11, F12, F21, F22 = center_deformation(mesh.b0, e, x, n0, n1, n2, n3)
    if abs(F12) < SHEAR_ROUNDOFF and abs(F21) < SHEAR_ROUNDOFF:
        F12 = 0.0  # round-off shear of a uniaxial motion: the materials' diagonal path
        F21 = 0.0
    F33 = 1.0
    rc = 0.0
    ok = min_corner_cross(x, n0, n1, n2, n3) > 0.0
    if mesh.axisym:
        rc = 0.25 * (x[n0, 0] + x[n1, 0] + x[n2, 0] + x[n3, 0])
        F33 = rc / mesh.Rc[e]
        ok = ok and rc > 0.0
    return ok, (F11, F12, F21, F22, F33, rc)


@hot(inline=True)
def _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems):
    """Viscosity, P, work, nodal and hourglass forces and the stable step of element e of
    body b with F = Fv (F11, F12, F21, F22, F33, r_c) and the material's (s11, s22, s33,
    s12, c) = sv; returns (ok, stable step [s], |Fdot| [1/s]); ok False for a non-finite
    stress or wave speed."""
    F11, F12, F21, F22, F33, rc = Fv
    s11, s22, s33, s12, c = sv
    x = nodes.x
    f = nodes.f
    om2 = nodes.omega2
    conn = mesh.conn
    b0 = mesh.b0
    gam = mesh.gam
    Fe = elems.F
    Pe = elems.P
    axisym = mesh.axisym
    det2 = F11 * F22 - F12 * F21
    inv_det = 1.0 / det2
    i11 = F22 * inv_det
    i12 = -F12 * inv_det
    i21 = -F21 * inv_det
    i22 = F11 * inv_det
    bb_in, smax2 = current_gram(mesh.G0, e, i11, i12, i21, i22)
    bb = bb_in + 0.25 / (rc * rc) if axisym else bb_in
    h = 1.0 / math.sqrt(smax2)
    rho0 = bodies.rho0[b]
    rho = rho0 / (det2 * F33)
    qb = 0.0
    Mv = 0.0
    rate = 0.0
    if dt > 0.0:
        inv_dt = 1.0 / dt
        d11 = (F11 - Fe[e, 0]) * inv_dt
        d12 = (F12 - Fe[e, 1]) * inv_dt
        d21 = (F21 - Fe[e, 2]) * inv_dt
        d22 = (F22 - Fe[e, 3]) * inv_dt
        d33 = (F33 - Fe[e, 4]) * inv_dt
        rate = max(max(abs(d11), abs(d12)), max(abs(d21), abs(d22)))
        # L = Fdot F^-1 (in plane) and L33 = Fdot33 / F33
        L11 = d11 * i11 + d12 * i21
        L12 = d11 * i12 + d12 * i22
        L21 = d21 * i11 + d22 * i21
        L22 = d21 * i12 + d22 * i22
        L33 = d33 / F33
        trD = L11 + L22 + L33
        eta = bodies.visc[b] * rho * c * h
        t3 = trD * (1.0 / 3.0)
        s11 += 2.0 * eta * (L11 - t3)
        s22 += 2.0 * eta * (L22 - t3)
        s33 += 2.0 * eta * (L33 - t3)
        s12 += eta * (L12 + L21)
        Mv = 4.0 / 3.0 * eta
        if trD < 0.0:
            qb = rho * h * (bodies.q2[b] * h * trD * trD - bodies.q1[b] * c * trD)
            s11 -= qb
            s22 -= qb
            s33 -= qb
            Mv += rho * h * (bodies.q1[b] * c - bodies.q2[b] * h * trD)
    P11, P12, P21, P22, P33 = first_piola(s11, s22, s33, s12, F11, F12, F21, F22, F33)
    if not (math.isfinite(P11 + P12 + P21 + P22 + P33 + c) and c > 0.0):
        return False, 0.0, 0.0  # a NaN or inf in any of them makes the sum non-finite
    V0 = mesh.V0[e]
    if dt > 0.0:
        elems.work[e] += 0.5 * V0 * ((Pe[e, 0] + P11) * (F11 - Fe[e, 0])
                                     + (Pe[e, 1] + P12) * (F12 - Fe[e, 1])
                                     + (Pe[e, 2] + P21) * (F21 - Fe[e, 2])
                                     + (Pe[e, 3] + P22) * (F22 - Fe[e, 3])
                                     + (Pe[e, 4] + P33) * (F33 - Fe[e, 4]))
    Fe[e, 0] = F11
    Fe[e, 1] = F12
    Fe[e, 2] = F21
    Fe[e, 3] = F22
    Fe[e, 4] = F33
    Pe[e, 0] = P11
    Pe[e, 1] = P12
    Pe[e, 2] = P21
    Pe[e, 3] = P22
    Pe[e, 4] = P33
    elems.sig[e, 0] = s11
    elems.sig[e, 1] = s22
    elems.sig[e, 2] = s33
    elems.sig[e, 3] = s12
    elems.qb[e] = qb
    elems.c[e] = c
    elems.rate[e] = rate
    # hourglass: Q = k_h q + c_h dq/dt with the current b.b (flattened elements stiffen)
    qx, qy = hourglass_mode(gam, e, x, conn[e, 0], conn[e, 1], conn[e, 2], conn[e, 3])
    kh = bodies.hg_k[b] * rho * c * c * V0 * bb_in
    Qx = kh * qx
    Qy = kh * qy
    hg = elems.hg
    if dt > 0.0:
        if bodies.hg_v[b] > 0.0:
            ch = bodies.hg_v[b] * rho * c * V0 * math.sqrt(bb_in) / dt
            Qx += ch * (qx - hg[e, 2])
            Qy += ch * (qy - hg[e, 3])
        elems.hg_work[e] += 0.5 * ((hg[e, 0] + Qx) * (qx - hg[e, 2])
                                   + (hg[e, 1] + Qy) * (qy - hg[e, 3]))
    hg[e, 0] = Qx
    hg[e, 1] = Qy
    hg[e, 2] = qx
    hg[e, 3] = qy
    # nodal forces f_I = -V0 (P b0_I + e_r P33 N_I / R_c) - Q Gamma_I
    hoop = 0.25 * P33 / mesh.Rc[e] if axisym else 0.0
    for k in range(4):
        n = conn[e, k]
        bx = b0[e, k]
        by = b0[e, 4 + k]
        gk = gam[e, k]
        f[n, 0] -= V0 * (P11 * bx + P12 * by + hoop) + Qx * gk
        f[n, 1] -= V0 * (P21 * bx + P22 * by) + Qy * gk
    # stable step
    mr = mesh.mratio[e]
    gg = gam[e, 0] ** 2 + gam[e, 1] ** 2 + gam[e, 2] ** 2 + gam[e, 3] ** 2
    w2 = 4.0 * mr * (c * c * bb + kh * gg / (rho0 * V0))
    w = math.sqrt(w2)
    zeta = w * Mv / (2.0 * rho * c * c)
    for k in range(4):
        n = conn[e, k]
        if w2 > om2[n]:
            om2[n] = w2
    return True, 2.0 / w * (math.sqrt(1.0 + zeta * zeta) - zeta), rate


# One loop per material kind: the update of that kind called directly. A loop over the
# generic dispatcher (macro.material.point.material_update) pays ~100-300 ns per element
# for the branches it does not take (measured: docs/model/plane.md, "Cost"), because
# the porous branch is inlined into it; the generic loop stays for any other kind.


@hot
def _elastic_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status):
    p = bodies.params[b]
    dt_min, e_min, rate_max = math.inf, -1, 0.0
    for e in range(e0, e1):
        ok, Fv = _begin(e, nodes.x, mesh)
        if not ok:
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0, e, 0.0
        sv = hencky_update(p, Fv[0], Fv[1], Fv[2], Fv[3], Fv[4])
        ok, dte, rate = _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems)
        if not ok:
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0, e, 0.0
        if dte < dt_min:
            dt_min, e_min = dte, e
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def _mie_gruneisen_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status):
    p = bodies.params[b]
    dt_min, e_min, rate_max = math.inf, -1, 0.0
    for e in range(e0, e1):
        ok, Fv = _begin(e, nodes.x, mesh)
        if not ok:
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0, e, 0.0
        sv = mie_gruneisen_update(p, elems.state[e], Fv[0], Fv[1], Fv[2], Fv[3], Fv[4])
        ok, dte, rate = _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems)
        if not ok:
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0, e, 0.0
        if dte < dt_min:
            dt_min, e_min = dte, e
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def _porous_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status):
    p = bodies.params[b]
    dtm = dt if dt > 0.0 else NOMINAL_DT_AT_REST
    dt_min, e_min, rate_max = math.inf, -1, 0.0
    for e in range(e0, e1):
        ok, Fv = _begin(e, nodes.x, mesh)
        if not ok:
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0, e, 0.0
        sv = porous_update(p, elems.state[e], Fv[0], Fv[1], Fv[2], Fv[3], Fv[4], dtm)
        ok, dte, rate = _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems)
        if not ok:
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0, e, 0.0
        if dte < dt_min:
            dt_min, e_min = dte, e
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def _j2_metal_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status):
    p = bodies.params[b]
    dtm = dt if dt > 0.0 else NOMINAL_DT_AT_REST
    dt_min, e_min, rate_max = math.inf, -1, 0.0
    for e in range(e0, e1):
        ok, Fv = _begin(e, nodes.x, mesh)
        if not ok:
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0, e, 0.0
        sv = j2_metal_update(p, elems.state[e], Fv[0], Fv[1], Fv[2], Fv[3], Fv[4], dtm)
        ok, dte, rate = _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems)
        if not ok:
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0, e, 0.0
        if dte < dt_min:
            dt_min, e_min = dte, e
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def _generic_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status):
    p = bodies.params[b]
    kind = bodies.kind[b]
    dtm = dt if dt > 0.0 else NOMINAL_DT_AT_REST
    dt_min, e_min, rate_max = math.inf, -1, 0.0
    for e in range(e0, e1):
        ok, Fv = _begin(e, nodes.x, mesh)
        if not ok:
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0, e, 0.0
        sv = material_update(kind, p, elems.state[e], Fv[0], Fv[1], Fv[2], Fv[3], Fv[4], dtm)
        ok, dte, rate = _finish(dt, e, b, Fv, sv, nodes, mesh, bodies, elems)
        if not ok:
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0, e, 0.0
        if dte < dt_min:
            dt_min, e_min = dte, e
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def element_pass(dt, nodes, mesh, bodies, elems, status):
    """Internal and hourglass forces of every element into nodes.f, stresses, work;
    returns (stable step [s], index of the element that sets it, largest |Fdot| [1/s]).
    ``dt`` = 0: the evaluation at rest (no viscosity, no work). Bodies one after the
    other, each through the loop of its material kind."""
    dt_min = math.inf
    e_min = -1
    rate_max = 0.0
    for b in range(bodies.kind.size):
        e0 = mesh.body_off[b]
        e1 = mesh.body_off[b + 1]
        kind = bodies.kind[b]
        if kind == MAT_POROUS:
            dte, eb, rate = _porous_elements(dt, e0, e1, b, nodes, mesh, bodies, elems, status)
        elif kind == MAT_ELASTIC:
            dte, eb, rate = _elastic_elements(dt, e0, e1, b, nodes, mesh, bodies, elems,
                                              status)
        elif kind == MAT_MIE_GRUNEISEN:
            dte, eb, rate = _mie_gruneisen_elements(dt, e0, e1, b, nodes, mesh, bodies,
                                                    elems, status)
        elif kind == MAT_J2_METAL:
            dte, eb, rate = _j2_metal_elements(dt, e0, e1, b, nodes, mesh, bodies, elems,
                                               status)
        else:
            dte, eb, rate = _generic_elements(dt, e0, e1, b, nodes, mesh, bodies, elems,
                                              status)
        if status[0] != STATUS_OK:
            return 0.0, eb, 0.0
        if dte < dt_min:
            dt_min = dte
            e_min = eb
        rate_max = max(rate_max, rate)
    return dt_min, e_min, rate_max


@hot
def force_pass(dt, nodes, mesh, bodies, elems, contacts, walls, status):
    """Forces of every element, contact and wall at the positions ``nodes.x``; returns
    (the stable step [s] unscaled, largest |Fdot| [1/s]) and writes what sets the step
    into status[2:4]."""
    nodes.f[:] = 0.0
    nodes.fc[:] = 0.0
    nodes.omega2[:] = 0.0
    dte, emin, rate = element_pass(dt, nodes, mesh, bodies, elems, status)
    if status[0] != STATUS_OK:
        return 0.0, 0.0
    dtc = contact_pass(dt, nodes, contacts, status)
    dtw = wall_pass(dt, nodes, walls)
    status[2] = DT_ELEMENT
    status[3] = emin
    dtm = dte
    if dtc < dtm:
        dtm = dtc
        status[2] = DT_CONTACT
        status[3] = -1
    if dtw < dtm:
        dtm = dtw
        status[2] = DT_WALL
        status[3] = -1
    return dtm, rate


@hot
def apply_drives(t, nodes, drives, positions):
    """Prescribed components at time t: positions (x = X + u, dx the increment) when
    ``positions``, else velocity and acceleration (u', u'')."""
    x = nodes.x
    for d in range(drives.node.size):
        i = drives.node[d]
        k = drives.comp[d]
        u, du, d2u = curve_eval(t, drives.first[d], drives.last[d], drives.t0, drives.T,
                                drives.coef)
        if positions:  # after the predictor: dx becomes the whole increment of the step
            xn = nodes.X[i, k] + u
            nodes.dx[i, k] = xn - (x[i, k] - nodes.dx[i, k])
            x[i, k] = xn
        else:
            nodes.v[i, k] = du
            nodes.a[i, k] = d2u


@hot
def advance(clock, nodes, mesh, bodies, elems, contacts, walls, drives, tally, status):
    """Advance from clock[CL_T] to clock[CL_T_STOP] (the last step cut to land on it),
    starting with the step clock[CL_DT_NEXT]; returns the number of steps."""
    t = clock[CL_T]
    t_stop = clock[CL_T_STOP]
    dt_next = clock[CL_DT_NEXT]
    dt_user = clock[CL_DT_USER]
    safety = clock[CL_SAFETY]
    x = nodes.x
    v = nodes.v
    a = nodes.a
    f = nodes.f
    dx = nodes.dx
    fc = nodes.fc
    fcp = nodes.fc_prev
    im = nodes.inv_mass
    n = x.shape[0]
    steps = 0
    while t < t_stop and status[0] == STATUS_OK:
        dt = dt_next
        if t + dt > t_stop:  # land on t_stop in equal steps (no short last step)
            dt = (t_stop - t) / math.ceil((t_stop - t) / dt * (1.0 - 1e-12))
        if not (dt > DT_VANISHED):
            if t_stop - t <= 1e-12 * max(abs(t_stop), DT_VANISHED):
                t = t_stop
                break
            status[0] = STATUS_DT_VANISHED
            break
        for i in range(n):
            for k in range(2):
                d = dt * v[i, k] + 0.5 * dt * dt * a[i, k]
                dx[i, k] = d
                x[i, k] += d
        apply_drives(t + dt, nodes, drives, True)
        dt_stable, rate = force_pass(dt, nodes, mesh, bodies, elems, contacts, walls,
                                     status)
        wc = 0.0
        for i in range(n):
            for k in range(2):
                an = f[i, k] * im[i, k]
                v[i, k] += 0.5 * dt * (a[i, k] + an)
                a[i, k] = an
                wc += 0.5 * (fcp[i, k] + fc[i, k]) * dx[i, k]
                fcp[i, k] = fc[i, k]
        tally[TL_CONTACT_WORK] += wc
        apply_drives(t + dt, nodes, drives, False)
        wb = 0.0
        for d in range(drives.node.size):
            i = drives.node[d]
            k = drives.comp[d]
            r = nodes.mass[i] * a[i, k] - f[i, k]
            wb += 0.5 * (drives.reaction[d] + r) * dx[i, k]
            drives.reaction[d] = r
        tally[TL_BOUNDARY_WORK] += wb
        t += dt
        steps += 1
        clock[CL_DT_STABLE] = dt_stable
        if dt_stable < clock[CL_DT_FLOOR] and status[0] == STATUS_OK:
            status[0] = STATUS_DT_VANISHED
            break
        if dt_user > 0.0:
            if dt_user > dt_stable and status[0] == STATUS_OK:
                status[0] = STATUS_DT_UNSTABLE
            dt_next = dt_user
        else:
            dt_next = safety * dt_stable
            if rate > 0.0 and MAX_STRAIN_INCREMENT / rate < dt_next:
                dt_next = MAX_STRAIN_INCREMENT / rate
                status[2] = DT_STRAIN
    clock[CL_T] = t
    clock[CL_DT_NEXT] = dt_next
    return steps
