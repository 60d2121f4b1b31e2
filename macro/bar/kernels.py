"""Numba kernels of the explicit central-difference 1D Lagrangian solver (Secs. 3.1-3.2).

Kinematics (Eq. 65): per two-node element e with nodes i, i + 1 and reference length
l0, D = (x_{i+1} - x_i - l0) / l0, F = diag(1 + D, 1 - beta_c D, 1), J = det F.
Stress (Eqs. 40-43): sigma = sigma^e (the material point, ``macro.material.point``) +
sigma^v (Eq. 42); the axial first Piola stress P11 = J sigma11 / F11 acts on the nodes as
forces per unit reference area: +P11 on node i, -P11 on node i + 1.
Time integration (Eqs. 44-46, Newmark beta = 0, gamma = 1/2):
    x_{n+1} = x_n + dt v_n + dt^2 / 2 a_n,  a_{n+1} = f(x_{n+1}) / m,
    v_{n+1} = v_n + dt / 2 (a_n + a_{n+1}).
Penalty contact (Section 4.1): between the last node a of one body and the first node
b of the next, f = K (x_a - x_b) per unit area when x_a > x_b (K [N/m3]), else 0.
Bookkeeping (Eqs. 60-62) per unit area: internal work as the trapezoidal integral of
P11 dF11 l0 over time (elastic, plastic and viscous work).
Stable step: per element dt_e = l0 / c_L (c_L = c / F11 the Lagrangian speed from the
material's spatial speed c) times the damped factor of the viscosity; per contact node
the Gershgorin bound of the element and the penalty spring.

The solver's arrays reach the kernels grouped in five containers (namedtuples of
arrays, free to pass under numba): :data:`Nodes`, :data:`Mesh`, :data:`Bodies`,
:data:`Elements`, :data:`Contacts`, plus the float64 ``clock`` (``CL_*`` slots) and the
int64 ``status`` [code, index]. The NumPy twins are in ``macro.bar.reference``.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from macro.jit import hot
from macro.material.point import material_update
from macro.viscosity import damped_stable_factor, lew_viscous_stress, viscous_damping_ratio

Nodes = namedtuple("Nodes", ["x", "v", "a", "f"])
"""Positions [m], velocities [m/s], accelerations [m/s2] and forces per unit area [Pa]
of every node."""
Mesh = namedtuple("Mesh", ["elem_node", "elem_body", "l0", "mass", "inv_mass"])
"""First node and body of every element, reference lengths l0 [m], lumped nodal masses
per unit area [kg/m2] and their inverses (0 at a fixed node)."""
Bodies = namedtuple("Bodies", ["kind", "params", "rho0", "beta_c", "visc"])
"""Per body: material kind code, params row (padded), reference density [kg/m3],
lateral relaxation beta_c, artificial-viscosity coefficient C."""
Elements = namedtuple("Elements", ["state", "F11", "P11", "sig", "c", "work"])
"""Per element: material state row, F11 and P11 [Pa] of the last step, Cauchy stress
(s11, s22, s33) [Pa], spatial wave speed c [m/s], internal work per unit area [J/m2]."""
Contacts = namedtuple("Contacts", ["a", "b", "ea", "eb", "K", "force"])
"""Per contact: the two nodes, their adjacent elements, the penalty stiffness K [N/m3]
and the last contact force [N]."""

CL_T = 0  # time [s]
CL_T_STOP = 1  # time to stop at [s]
CL_DT_NEXT = 2  # step to take next [s]
CL_DT_USER = 3  # fixed step [s] (0: adaptive)
CL_SAFETY = 4  # safety factor on the stable step
CL_DT_STABLE = 5  # stable step of the last force pass [s]
CLOCK_SIZE = 6

MAX_STRAIN_INCREMENT = 0.02
"""Largest axial strain increment |dD| per step allowed by the adaptive step: dt <=
0.02 l0 / |v_{i+1} - v_i|. Not binding in ordinary runs (the wave-speed bound is ~10x
smaller); it protects the first steps of an impact at a velocity jump (a body moving
into a fixed end), where the wave-speed bound of the material at rest is blind to it."""

NOMINAL_DT_AT_REST = 1e-12
"""Step [s] passed to rate-dependent materials by the initial force pass (dt = 0)."""
DT_VANISHED = 1e-30
"""A step [s] at or below this is no step: the run stops (STATUS_DT_VANISHED)."""

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_DT_UNSTABLE = 2
STATUS_INVERTED = 3
STATUS_DT_VANISHED = 4
STATUS_INTERPENETRATION = 5


@hot
def force_pass(dt, nodes, mesh, bodies, elems, contacts, area, status):
    """One pass over elements and contacts at the positions ``nodes.x``: nodal forces,
    element stresses, internal work; returns the stable time step [s] (unscaled).
    ``dt`` = 0 is the initial evaluation at rest (no work, no viscosity)."""
    # container fields into locals once: inside the loop LLVM cannot prove that the stores
    # into f, sig, ... leave the containers alone, and would reload every data pointer
    x = nodes.x
    f = nodes.f
    elem_node = mesh.elem_node
    elem_body = mesh.elem_body
    l0 = mesh.l0
    kinds = bodies.kind
    params = bodies.params
    body_rho0 = bodies.rho0
    body_beta = bodies.beta_c
    body_visc = bodies.visc
    state = elems.state
    F11 = elems.F11
    P11 = elems.P11
    sig = elems.sig
    c_el = elems.c
    work = elems.work
    f[:] = 0.0
    dt_min = np.inf
    dt_mat = dt if dt > 0.0 else NOMINAL_DT_AT_REST
    for e in range(l0.size):
        i = elem_node[e]
        b = elem_body[e]
        L0 = l0[e]
        D = (x[i + 1] - x[i] - L0) / L0
        beta = body_beta[b]
        f11 = 1.0 + D
        f22 = 1.0 - beta * D
        if not (f11 > 0.0 and f22 > 0.0):
            status[0] = STATUS_INVERTED
            status[1] = e
            return 0.0
        J = f11 * f22
        rho0 = body_rho0[b]
        s11, s22, s33, _, c = material_update(kinds[b], params[b], state[e], f11, 0.0, 0.0,
                                              f22, 1.0, dt_mat)
        cL = c / f11
        zeta = 0.0
        Cv = body_visc[b]
        if Cv > 0.0 and dt > 0.0:
            eta = Cv * (rho0 / J) * c * (L0 * f11)
            fd11 = (f11 - F11[e]) / dt
            v11, v22, v33 = lew_viscous_stress(eta, f11, f22, 1.0, fd11, -beta * fd11, 0.0)
            s11 += v11
            s22 += v22
            s33 += v33
            zeta = viscous_damping_ratio(eta, rho0, cL, L0, J, f11, f22, beta)
        p11 = J * s11 / f11
        if not (math.isfinite(p11) and math.isfinite(s22) and math.isfinite(c) and c > 0.0):
            status[0] = STATUS_NONFINITE
            status[1] = e
            return 0.0
        work[e] += 0.5 * (P11[e] + p11) * (f11 - F11[e]) * L0
        F11[e] = f11
        P11[e] = p11
        sig[e, 0] = s11
        sig[e, 1] = s22
        sig[e, 2] = s33
        c_el[e] = c
        f[i] += p11
        f[i + 1] -= p11
        dte = L0 / cL * damped_stable_factor(zeta)
        if dte < dt_min:
            dt_min = dte
    dtc = contact_pass(x, f, mesh, elems, contacts, area, status)
    return min(dt_min, dtc)


@hot
def contact_pass(x, f, mesh, elems, contacts, area, status):
    """Penalty forces of every contact into ``f``, contact forces [N] into
    ``contacts.force``; returns the contact nodes' stable step [s] (Gershgorin:
    omega^2 <= (2 c_L / l0)^2 + 2 K / m). A penalty overlap deeper than an adjacent
    element sets STATUS_INTERPENETRATION."""
    dt_min = np.inf
    l0 = mesh.l0
    mass = mesh.mass
    F11 = elems.F11
    c_el = elems.c
    ca = contacts.a
    cb = contacts.b
    cea = contacts.ea
    ceb = contacts.eb
    cK = contacts.K
    cforce = contacts.force
    for k in range(ca.size):
        ia = ca[k]
        ib = cb[k]
        K = cK[k]
        gap = x[ia] - x[ib]
        fc = 0.0
        if gap > 0.0:
            fc = K * gap
            f[ia] -= fc
            f[ib] += fc
            la = l0[cea[k]] * F11[cea[k]]
            lb = l0[ceb[k]] * F11[ceb[k]]
            if gap > min(la, lb) and status[0] == STATUS_OK:
                status[0] = STATUS_INTERPENETRATION
                status[1] = k
        cforce[k] = fc * area
        for side in range(2):
            node = ia if side == 0 else ib
            e = cea[k] if side == 0 else ceb[k]
            we = 2.0 * c_el[e] / F11[e] / l0[e]
            om = math.sqrt(we * we + 2.0 * K / mass[node])
            dtc = 2.0 / om
            if dtc < dt_min:
                dt_min = dtc
    return dt_min


@hot
def strain_increment_step(v, mesh):
    """dt [s] that keeps every element's strain increment |v_{i+1} - v_i| dt / l0 at
    MAX_STRAIN_INCREMENT (inf when all elements are at rest)."""
    rate = 0.0
    elem_node = mesh.elem_node
    l0 = mesh.l0
    for e in range(l0.size):
        i = elem_node[e]
        r = abs(v[i + 1] - v[i]) / l0[e]
        if r > rate:
            rate = r
    if rate > 0.0:
        return MAX_STRAIN_INCREMENT / rate
    return np.inf


@hot
def advance(clock, nodes, mesh, bodies, elems, contacts, area, status):
    """Advance the central-difference scheme from clock[CL_T] to clock[CL_T_STOP] (the
    last step is cut to land on it), starting with the step clock[CL_DT_NEXT]. Returns
    the number of steps; updates clock (t, next step, last stable step) and ``status``
    [code, index] (STATUS_*)."""
    t = clock[CL_T]
    t_stop = clock[CL_T_STOP]
    dt_next = clock[CL_DT_NEXT]
    dt_user = clock[CL_DT_USER]
    safety = clock[CL_SAFETY]
    x = nodes.x
    v = nodes.v
    a = nodes.a
    f = nodes.f
    inv_mass = mesh.inv_mass
    steps = 0
    n = x.size
    while t < t_stop and status[0] == STATUS_OK:
        dt = dt_next
        if t + dt > t_stop:
            dt = t_stop - t
        if not (dt > DT_VANISHED):
            if t_stop - t <= 1e-12 * max(abs(t_stop), DT_VANISHED):
                t = t_stop
                break
            status[0] = STATUS_DT_VANISHED
            break
        for i in range(n):
            x[i] += dt * v[i] + 0.5 * dt * dt * a[i]
        dt_stable = force_pass(dt, nodes, mesh, bodies, elems, contacts, area, status)
        for i in range(n):
            an = f[i] * inv_mass[i]
            v[i] += 0.5 * dt * (a[i] + an)
            a[i] = an
        t += dt
        steps += 1
        clock[CL_DT_STABLE] = dt_stable
        if dt_user > 0.0:
            if dt_user > dt_stable and status[0] == STATUS_OK:
                status[0] = STATUS_DT_UNSTABLE
            dt_next = dt_user
        else:
            dt_next = min(safety * dt_stable, strain_increment_step(v, mesh))
    clock[CL_T] = t
    clock[CL_DT_NEXT] = dt_next
    return steps
