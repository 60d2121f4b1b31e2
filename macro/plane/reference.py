"""NumPy reference twin of ``macro.plane.kernels`` and ``macro.plane.contact`` (same
signatures): elements vectorised with einsum (the material update per element through
``macro.material.point.material_update_reference``), contacts and walls as plain Python
loops over nodes. Tests equate it with the numba kernels on small meshes; the benchmark
prints the ratio.
"""

from __future__ import annotations

import math

import numpy as np

from macro.material.point import material_update_reference
from macro.plane.boundary import curve_eval_py
from macro.plane.contact import XI_TOL
from macro.plane.kernels import (
    CL_DT_FLOOR,
    CL_DT_NEXT,
    CL_DT_STABLE,
    CL_DT_USER,
    CL_SAFETY,
    CL_T,
    CL_T_STOP,
    DT_CONTACT,
    DT_ELEMENT,
    DT_STRAIN,
    DT_VANISHED,
    DT_WALL,
    MAX_STRAIN_INCREMENT,
    NOMINAL_DT_AT_REST,
    SHEAR_ROUNDOFF,
    STATUS_DT_UNSTABLE,
    STATUS_DT_VANISHED,
    STATUS_INTERPENETRATION,
    STATUS_INVERTED,
    STATUS_NONFINITE,
    STATUS_OK,
    TL_BOUNDARY_WORK,
    TL_CONTACT_WORK,
)

_H = np.array([1.0, -1.0, 1.0, -1.0])


def element_pass(dt, nodes, mesh, bodies, elems, status):
    """NumPy twin of macro.plane.kernels.element_pass."""
    x = nodes.x
    P4 = x[mesh.conn]  # (ne, 4, 2)
    ne = mesh.conn.shape[0]
    nxt = np.roll(P4, -1, axis=1) - P4
    prv = np.roll(P4, 1, axis=1) - P4
    cross = nxt[..., 0] * prv[..., 1] - nxt[..., 1] * prv[..., 0]
    bad = ~np.all(cross > 0.0, axis=1)
    bx, by = mesh.b0[:, :4], mesh.b0[:, 4:]
    F = np.empty((ne, 5))
    F[:, 0] = np.einsum("ei,ei->e", P4[..., 0], bx)
    F[:, 1] = np.einsum("ei,ei->e", P4[..., 0], by)
    F[:, 2] = np.einsum("ei,ei->e", P4[..., 1], bx)
    F[:, 3] = np.einsum("ei,ei->e", P4[..., 1], by)
    rc = P4[..., 0].mean(axis=1)
    F[:, 4] = rc / mesh.Rc if mesh.axisym else 1.0
    snap = (np.abs(F[:, 1]) < SHEAR_ROUNDOFF) & (np.abs(F[:, 2]) < SHEAR_ROUNDOFF)
    F[snap, 1:3] = 0.0
    if mesh.axisym:
        bad |= ~(rc > 0.0)
    if bad.any():
        status[0] = STATUS_INVERTED
        status[1] = int(np.flatnonzero(bad)[0])
        return 0.0, int(status[1]), 0.0
    eb = mesh.elem_body
    dtm = dt if dt > 0.0 else NOMINAL_DT_AT_REST
    out = np.array([material_update_reference(bodies.kind[eb[e]], bodies.params[eb[e]],
                                              elems.state[e], *F[e], dtm) for e in range(ne)])
    s = out[:, :4].copy()
    c = out[:, 4]
    det2 = F[:, 0] * F[:, 3] - F[:, 1] * F[:, 2]
    Finv = np.stack([np.stack([F[:, 3], -F[:, 1]], -1), np.stack([-F[:, 2], F[:, 0]], -1)],
                    1) / det2[:, None, None]
    b_cur = np.einsum("eji,ejk->eik", np.stack([bx, by], 1), Finv)  # (ne, 4, 2) = b0 Finv
    G = np.einsum("eik,eil->ekl", b_cur, b_cur)
    bb_in = np.trace(G, axis1=1, axis2=2)
    bb = bb_in + 0.25 / rc ** 2 if mesh.axisym else bb_in
    smax2 = np.linalg.eigvalsh(G)[:, 1]
    h = 1.0 / np.sqrt(smax2)
    rho0 = bodies.rho0[eb]
    rho = rho0 / (det2 * F[:, 4])
    qb = np.zeros(ne)
    Mv = np.zeros(ne)
    rate = np.zeros(ne)
    if dt > 0.0:
        Fd = (F - elems.F) / dt
        rate = np.max(np.abs(Fd[:, :4]), axis=1)
        L = np.einsum("eij,ejk->eik", Fd[:, :4].reshape(ne, 2, 2), Finv)
        L33 = Fd[:, 4] / F[:, 4]
        trD = L[:, 0, 0] + L[:, 1, 1] + L33
        eta = bodies.visc[eb] * rho * c * h
        s[:, 0] += 2 * eta * (L[:, 0, 0] - trD / 3)
        s[:, 1] += 2 * eta * (L[:, 1, 1] - trD / 3)
        s[:, 2] += 2 * eta * (L33 - trD / 3)
        s[:, 3] += eta * (L[:, 0, 1] + L[:, 1, 0])
        comp = trD < 0.0
        q1, q2 = bodies.q1[eb], bodies.q2[eb]
        qb = np.where(comp, rho * h * (q2 * h * trD ** 2 - q1 * c * trD), 0.0)
        s[:, :3] -= qb[:, None]
        Mv = 4.0 / 3.0 * eta + np.where(comp, rho * h * (q1 * c - q2 * h * trD), 0.0)
    J = det2 * F[:, 4]
    sig = np.zeros((ne, 2, 2))
    sig[:, 0, 0], sig[:, 1, 1], sig[:, 0, 1], sig[:, 1, 0] = s[:, 0], s[:, 1], s[:, 3], s[:, 3]
    Pin = J[:, None, None] * np.einsum("eij,ekj->eik", sig, Finv)  # J sigma F^-T
    P = np.column_stack([Pin[:, 0, 0], Pin[:, 0, 1], Pin[:, 1, 0], Pin[:, 1, 1],
                         J * s[:, 2] / F[:, 4]])
    ok = np.all(np.isfinite(P), axis=1) & np.isfinite(c) & (c > 0.0)
    if not ok.all():
        status[0] = STATUS_NONFINITE
        status[1] = int(np.flatnonzero(~ok)[0])
        return 0.0, int(status[1]), 0.0
    V0 = mesh.V0
    if dt > 0.0:
        elems.work[:] += 0.5 * V0 * np.sum((elems.P + P) * (F - elems.F), axis=1)
    elems.F[:] = F
    elems.P[:] = P
    elems.sig[:] = s
    elems.qb[:] = qb
    elems.c[:] = c
    elems.rate[:] = rate
    q = np.einsum("ei,eik->ek", mesh.gam, P4)
    kh = bodies.hg_k[eb] * rho * c * c * V0 * bb_in
    Q = kh[:, None] * q
    if dt > 0.0:
        ch = bodies.hg_v[eb] * rho * c * V0 * np.sqrt(bb_in)
        Q += ch[:, None] * (q - elems.hg[:, 2:]) / dt
        elems.hg_work[:] += 0.5 * np.sum((elems.hg[:, :2] + Q) * (q - elems.hg[:, 2:]), axis=1)
    elems.hg[:, :2] = Q
    elems.hg[:, 2:] = q
    fe = np.zeros((ne, 4, 2))
    fe[..., 0] = -V0[:, None] * (P[:, 0:1] * bx + P[:, 1:2] * by)
    fe[..., 1] = -V0[:, None] * (P[:, 2:3] * bx + P[:, 3:4] * by)
    if mesh.axisym:
        fe[..., 0] -= (V0 * 0.25 * P[:, 4] / mesh.Rc)[:, None]
    fe -= mesh.gam[:, :, None] * Q[:, None, :]
    np.add.at(nodes.f, mesh.conn, fe)
    gg = np.sum(mesh.gam ** 2, axis=1)
    w2 = 4.0 * mesh.mratio * (c * c * bb + kh * gg / (rho0 * V0))
    zeta = np.sqrt(w2) * Mv / (2.0 * rho * c * c)
    dte = 2.0 / np.sqrt(w2) * (np.sqrt(1 + zeta ** 2) - zeta)
    np.maximum.at(nodes.omega2, mesh.conn, np.repeat(w2[:, None], 4, axis=1))
    e_min = int(np.argmin(dte))
    return float(dte[e_min]), e_min, float(rate.max())


def _damping(dt, kn, m_eff, zeta, dg):
    if dt > 0.0 and zeta > 0.0:
        return -2.0 * zeta * math.sqrt(kn * m_eff) * dg / dt
    return 0.0


def contact_pass(dt, nodes, con, status):
    """Plain-Python twin of macro.plane.contact.contact_pass."""
    x, dx, f, fc, mass = nodes.x, nodes.dx, nodes.f, nodes.fc, nodes.mass
    dt_min = math.inf
    for k in range(con.K.size):
        con.force[k] = 0.0
        zeta = con.zeta[k]
        damp = math.sqrt(1 + zeta ** 2) - zeta
        for s in range(con.sl_off[k], con.sl_off[k + 1]):
            i = con.slave[s]
            kn = con.K[k] * con.area[s]
            dt_min = min(dt_min, damp * 2.0 / math.sqrt(
                nodes.omega2[i] + kn * (1 / mass[i] + 1 / con.mmin[k])))
            segs = con.seg[con.sg_off[k]:con.sg_off[k + 1]]
            t = x[segs[:, 1]] - x[segs[:, 0]]
            r = x[i] - x[segs[:, 0]]
            L = np.hypot(t[:, 0], t[:, 1])
            xi = np.sum(r * t, axis=1) / L ** 2
            nrm = np.column_stack([t[:, 1], -t[:, 0]]) / L[:, None]
            g = np.sum(r * nrm, axis=1)
            inside = (xi >= -XI_TOL) & (xi <= 1 + XI_TOL)
            cand = inside & (g < 0.0) & (g > -con.depth[k])
            if not cand.any():
                if con.fn[s] > 0.0 and status[0] == STATUS_OK and np.any(
                        inside & (g <= -con.depth[k])):
                    status[0] = STATUS_INTERPENETRATION
                    status[1] = k
                con.fn[s] = 0.0
                con.ft[s] = 0.0
                continue
            m = int(np.flatnonzero(cand)[np.argmax(g[cand])])
            a, b = segs[m]
            xim = min(max(xi[m], 0.0), 1.0)
            n = nrm[m]
            du = dx[i] - (1 - xim) * dx[a] - xim * dx[b]
            mm = (1 - xim) * mass[a] + xim * mass[b]
            fnv = -kn * g[m]
            if con.fn[s] > 0.0:
                fnv += _damping(dt, kn, mass[i] * mm / (mass[i] + mm), zeta, float(du @ n))
            fnv = max(fnv, 0.0)
            con.fn[s] = fnv
            con.force[k] += fnv
            con.closed[k] = 1
            ft = 0.0
            if con.mu[k] > 0.0:
                tang = np.array([-n[1], n[0]])
                ft = float(np.clip(con.ft[s] - kn * du @ tang, -con.mu[k] * fnv,
                                   con.mu[k] * fnv))
            con.ft[s] = ft
            F = fnv * n + ft * np.array([-n[1], n[0]])
            for node, w in ((i, 1.0), (a, -(1 - xim)), (b, -xim)):
                f[node] += w * F
                fc[node] += w * F
    return dt_min


def wall_pass(dt, nodes, walls):
    """Plain-Python twin of macro.plane.contact.wall_pass."""
    x, dx, f, fc = nodes.x, nodes.dx, nodes.f, nodes.fc
    dt_min = math.inf
    for w in range(walls.K.size):
        zeta = walls.zeta[w]
        damp = math.sqrt(1 + zeta ** 2) - zeta
        n = walls.normal[w]
        tang = np.array([-n[1], n[0]])
        walls.force[w] = 0.0
        for s in range(walls.off[w], walls.off[w + 1]):
            i = walls.node[s]
            kn = walls.K[w] * walls.area[s]
            dt_min = min(dt_min, damp * 2.0 / math.sqrt(nodes.omega2[i] + kn / nodes.mass[i]))
            g = float((x[i] - walls.point[w]) @ n)
            if not g < 0.0:
                walls.fn[s] = walls.ft[s] = 0.0
                continue
            fnv = -kn * g
            if walls.fn[s] > 0.0:
                fnv += _damping(dt, kn, nodes.mass[i], zeta, float(dx[i] @ n))
            fnv = max(fnv, 0.0)
            walls.fn[s] = fnv
            walls.closed[w] = 1
            ft = 0.0
            if walls.mu[w] > 0.0:
                ft = float(np.clip(walls.ft[s] - kn * dx[i] @ tang, -walls.mu[w] * fnv,
                                   walls.mu[w] * fnv))
            walls.ft[s] = ft
            F = fnv * n + ft * tang
            f[i] += F
            fc[i] += F
            walls.force[w] += F
    return dt_min


def force_pass(dt, nodes, mesh, bodies, elems, contacts, walls, status):
    """NumPy twin of macro.plane.kernels.force_pass."""
    nodes.f[:] = 0.0
    nodes.fc[:] = 0.0
    nodes.omega2[:] = 0.0
    dte, emin, rate = element_pass(dt, nodes, mesh, bodies, elems, status)
    if status[0] != STATUS_OK:
        return 0.0, 0.0
    dtc = contact_pass(dt, nodes, contacts, status)
    dtw = wall_pass(dt, nodes, walls)
    status[2], status[3] = DT_ELEMENT, emin
    dtm = dte
    if dtc < dtm:
        dtm, status[2], status[3] = dtc, DT_CONTACT, -1
    if dtw < dtm:
        dtm, status[2], status[3] = dtw, DT_WALL, -1
    return dtm, rate


def apply_drives(t, nodes, drives, positions):
    """Plain-Python twin of macro.plane.kernels.apply_drives."""
    for d in range(drives.node.size):
        i, k = drives.node[d], drives.comp[d]
        sl = slice(drives.first[d], drives.last[d])
        u, du, d2u = curve_eval_py(t, drives.t0[sl], drives.T[sl], drives.coef[sl])
        if positions:
            xn = nodes.X[i, k] + u
            nodes.dx[i, k] = xn - (nodes.x[i, k] - nodes.dx[i, k])
            nodes.x[i, k] = xn
        else:
            nodes.v[i, k], nodes.a[i, k] = du, d2u


def advance(clock, nodes, mesh, bodies, elems, contacts, walls, drives, tally, status):
    """NumPy twin of macro.plane.kernels.advance."""
    t, t_stop, dt_next = clock[CL_T], clock[CL_T_STOP], clock[CL_DT_NEXT]
    dt_user, safety = clock[CL_DT_USER], clock[CL_SAFETY]
    steps = 0
    while t < t_stop and status[0] == STATUS_OK:
        dt = dt_next
        if t + dt > t_stop:
            dt = (t_stop - t) / math.ceil((t_stop - t) / dt * (1.0 - 1e-12))
        if not (dt > DT_VANISHED):
            if t_stop - t <= 1e-12 * max(abs(t_stop), DT_VANISHED):
                t = t_stop
                break
            status[0] = STATUS_DT_VANISHED
            break
        nodes.dx[:] = dt * nodes.v + 0.5 * dt * dt * nodes.a
        nodes.x[:] += nodes.dx
        apply_drives(t + dt, nodes, drives, True)
        dt_stable, rate = force_pass(dt, nodes, mesh, bodies, elems, contacts, walls, status)
        an = nodes.f * nodes.inv_mass
        nodes.v[:] += 0.5 * dt * (nodes.a + an)
        nodes.a[:] = an
        tally[TL_CONTACT_WORK] += float(np.sum(0.5 * (nodes.fc_prev + nodes.fc) * nodes.dx))
        nodes.fc_prev[:] = nodes.fc
        apply_drives(t + dt, nodes, drives, False)
        i, k = drives.node, drives.comp
        r = nodes.mass[i] * nodes.a[i, k] - nodes.f[i, k]
        tally[TL_BOUNDARY_WORK] += float(np.sum(0.5 * (drives.reaction + r) * nodes.dx[i, k]))
        drives.reaction[:] = r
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


__all__ = ["element_pass", "contact_pass", "wall_pass", "force_pass", "apply_drives",
           "advance", "STATUS_NONFINITE"]
