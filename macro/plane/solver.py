"""The 2D solver's driver: bodies, boundary conditions, walls and contacts (plane strain or
axisymmetric), advanced by the kernels of ``macro.plane.kernels`` (or their NumPy twins).

:class:`PlaneSimulation` assembles the data (``macro.plane.bodies``,
``macro.plane.boundary``, ``macro.plane.contact``) into the kernel containers, runs, and
reports failures with the body, element, time and cause, as the 1D ``Simulation`` does.
Units: plane strain per unit thickness (masses kg/m, forces N/m, energies J/m);
axisymmetric per radian inside the kernels, reported for the full 2 pi revolution
(energies J, forces N).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from macro.material.kinds import MAT_POROUS
from macro.material.point import material_update
from macro.material.porosity.algorithm1 import ST_STATUS, porosity_status_message
from macro.material.porosity.algorithm1 import STATUS_OK as POROSITY_OK
from macro.plane import kernels, reference
from macro.plane.boundary import COMPONENTS, Drive, Fix, Wall
from macro.plane.contact import PENALTY_SCALE, Contact, Contacts, Walls
from macro.plane.element import element_geometry
from macro.plane.kernels import (
    CL_DT_FLOOR,
    CL_DT_NEXT,
    CL_DT_STABLE,
    CL_DT_USER,
    CL_SAFETY,
    CL_T,
    CL_T_STOP,
    CLOCK_SIZE,
    DT_COLLAPSE,
    DT_ELEMENT,
    DT_NAMES,
    MAX_STRAIN_INCREMENT,
    STATUS_DT_UNSTABLE,
    STATUS_DT_VANISHED,
    STATUS_INTERPENETRATION,
    STATUS_INVERTED,
    STATUS_OK,
    TALLY_SIZE,
    TL_BOUNDARY_WORK,
    TL_CONTACT_WORK,
    Bodies,
    Drives,
    Elements,
    Mesh,
    Nodes,
)
from macro.plane.mesh import face_edges, lumped_masses, tributary_areas

GEOMETRIES = ("plane_strain", "axisymmetric")
DEFAULT_DT_SAFETY = 0.8
"""Safety factor on the stable step (as the 1D solver; the bound is already an upper
bound of the element frequencies)."""
HOURGLASS_WARNING = 0.1
"""A body whose hourglass energy exceeds this fraction of its internal energy at a frame
gets a RuntimeWarning (once)."""
BACKENDS = {"numba": kernels, "reference": reference}


def _kernels(backend):
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r}; allowed 'numba', 'reference'")
    mod = BACKENDS[backend]
    return mod.advance, mod.force_pass, mod.apply_drives


class PlaneSimulation:
    """Bodies (``macro.plane.bodies.Body``) with fixes, drives, walls and contacts.

    ``geometry``: "plane_strain" or "axisymmetric" (x = r, y = z, the axis at x = 0,
    whose nodes get x fixed). ``dt`` [s] fixes the step (refused above the stable step
    at t = 0, FloatingPointError if it becomes unstable later); otherwise dt_safety x
    the stable step of the last pass, every step.
    """

    def __init__(self, bodies, geometry="plane_strain", fixes=(), drives=(), walls=(),
                 contacts=(), dt_safety=DEFAULT_DT_SAFETY, dt=None, backend="numba"):
        if geometry not in GEOMETRIES:
            raise ValueError(f"geometry = {geometry!r}; allowed {GEOMETRIES}")
        if not bodies:
            raise ValueError("bodies: at least one body is needed")
        names = [b.name for b in bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"body names must be unique; got {names}")
        if not (0.0 < dt_safety <= 1.0):
            raise ValueError(f"dt_safety = {dt_safety} is out of range; allowed 0 < s <= 1")
        if dt is not None and not (np.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt = {dt} s is out of range; allowed > 0")
        self.geometry = geometry
        self.axisymmetric = geometry == "axisymmetric"
        self.scale = 2.0 * math.pi if self.axisymmetric else 1.0
        self.bodies = list(bodies)
        self.fixes = list(fixes)
        self.drives = list(drives)
        self.walls = list(walls)
        self.contacts = list(contacts)
        self.dt_safety = float(dt_safety)
        self.dt_user = 0.0 if dt is None else float(dt)
        self._advance, self._force_pass, self._apply_drives = _kernels(backend)
        self._warned = set()
        self._assemble()
        self.t = 0.0
        self.steps = 0
        self._initialize()

    # assembly ------------------------------------------------------------------
    def nodes_of(self, ref: str) -> np.ndarray:
        """Global node indices of the node set ``ref`` = "body.set"."""
        body, _, name = str(ref).partition(".")
        if body not in self._index or not name:
            raise ValueError(f"node set {ref!r}: allowed 'body.set' with body one of "
                             f"{list(self._index)}")
        k = self._index[body]
        return self.bodies[k].mesh.node_set(name, f"body '{body}'") + self.node_offset[k]

    def _body_of_set(self, ref):
        return self._index[str(ref).partition(".")[0]]

    def _assemble(self):
        bodies = self.bodies
        self._index = {b.name: k for k, b in enumerate(bodies)}
        ax = self.axisymmetric
        self.node_offset = np.cumsum([0] + [b.mesh.nodes for b in bodies])
        self.elem_offset = np.cumsum([0] + [b.elements for b in bodies])
        n, ne = int(self.node_offset[-1]), int(self.elem_offset[-1])
        X = np.concatenate([b.mesh.X for b in bodies])
        conn = np.concatenate([b.mesh.conn + self.node_offset[k] for k, b in enumerate(bodies)])
        geo = [element_geometry(b.mesh.X, b.mesh.conn, ax) for b in bodies]
        b0, V0, gam, Rc, G0, mratio = (np.ascontiguousarray(np.concatenate([g[i] for g in geo]))
                                       for i in range(6))
        mass = np.concatenate([lumped_masses(b.mesh.X, b.mesh.conn,
                                             np.full(b.elements, b.point.rho0), ax)
                               for b in bodies])
        v = np.concatenate([np.tile(np.asarray(b.velocity, dtype=np.float64), (b.mesh.nodes, 1))
                            for b in bodies])
        inv_mass = np.repeat((1.0 / mass)[:, None], 2, axis=1)
        self.X = X
        self.mass = mass
        fixed = np.zeros((n, 2), dtype=bool)
        for fx in self.fixes:
            if not isinstance(fx, Fix):
                raise ValueError(f"fixes: {fx!r} is not a Fix")
            for c in COMPONENTS[fx.components]:
                fixed[self.nodes_of(fx.nodes), c] = True
        if ax:
            fixed[np.abs(X[:, 0]) <= 1e-12 * max(np.ptp(X[:, 0]), 1e-300), 0] = True
        # drives
        dn, dc, dcur, first, last = [], [], [], [], []
        t0s, Ts, coefs = [], [], []
        seg = 0
        driven = np.zeros((n, 2), dtype=bool)
        for j, dr in enumerate(self.drives):
            if not isinstance(dr, Drive):
                raise ValueError(f"drives: {dr!r} is not a Drive")
            comp = COMPONENTS[dr.component][0]
            nodes = self.nodes_of(dr.nodes)
            if np.any(driven[nodes, comp]):
                raise ValueError(f"drive {dr.nodes}: a node is driven twice in {dr.component}")
            if np.any(fixed[nodes, comp]):
                raise ValueError(f"drive {dr.nodes}: a node is also fixed in {dr.component}")
            driven[nodes, comp] = True
            ns = dr.curve.t0.size
            for i in nodes:
                dn.append(i)
                dc.append(comp)
                dcur.append(j)
                first.append(seg)
                last.append(seg + ns)
            t0s.append(dr.curve.t0)
            Ts.append(dr.curve.T)
            coefs.append(dr.curve.coef)
            seg += ns
        v[fixed] = 0.0
        inv_mass[fixed | driven] = 0.0
        self.fixed = fixed
        self.driven = driven
        width = max(b.point.params.size for b in bodies)
        params = np.zeros((len(bodies), width))
        for k, b in enumerate(bodies):
            params[k, :b.point.params.size] = b.point.params
        swidth = max(b.point.state0.size for b in bodies)
        state = np.zeros((ne, swidth))
        for k, b in enumerate(bodies):
            state[self.elem_offset[k]:self.elem_offset[k + 1], :b.point.state0.size] = \
                b.point.state0
        z2 = np.zeros((n, 2))
        self.nodes = Nodes(X, X.copy(), v, z2.copy(), z2.copy(), z2.copy(), z2.copy(),
                           z2.copy(), mass, inv_mass, np.zeros(n))
        elem_body = np.concatenate([np.full(b.elements, k) for k, b in enumerate(bodies)])
        self.mesh = Mesh(np.ascontiguousarray(conn), elem_body.astype(np.int64),
                         self.elem_offset.astype(np.int64), b0, V0, gam, Rc, G0, mratio,
                         1 if ax else 0)
        self.body_table = Bodies(
            np.array([b.point.kind for b in bodies], dtype=np.int64), params,
            np.array([b.point.rho0 for b in bodies]), np.array([b.viscosity for b in bodies]),
            np.array([b.bulk_viscosity[0] for b in bodies]),
            np.array([b.bulk_viscosity[1] for b in bodies]),
            np.array([b.hourglass for b in bodies]),
            np.array([b.hourglass_viscosity for b in bodies]))
        F = np.zeros((ne, 5))
        F[:, [0, 3, 4]] = 1.0
        self.elements = Elements(state, F, np.zeros((ne, 5)), np.zeros((ne, 4)), np.zeros(ne),
                                 np.zeros(ne), np.zeros(ne), np.zeros((ne, 4)), np.zeros(ne),
                                 np.zeros(ne))
        self.drive_table = Drives(
            np.array(dn, dtype=np.int64), np.array(dc, dtype=np.int64),
            np.array(dcur, dtype=np.int64), np.array(first, dtype=np.int64),
            np.array(last, dtype=np.int64),
            np.concatenate(t0s) if t0s else np.zeros(1), np.concatenate(Ts) if Ts else np.ones(1),
            np.ascontiguousarray(np.concatenate(coefs)) if coefs else np.zeros((1, 8)),
            np.zeros(len(dn)))
        self.contact_table = self._assemble_contacts()
        self.wall_table = self._assemble_walls()
        self.status = np.zeros(4, dtype=np.int64)
        self.clock = np.zeros(CLOCK_SIZE)
        self.tally = np.zeros(TALLY_SIZE)

    def _face_modulus(self, ref, segments):
        """rho0 c0^2 / h [N/m3] of the face ``ref`` (c0 the body's wave speed at rest, h its
        shortest segment): the stiffness of one element layer."""
        b = self.bodies[self._body_of_set(ref)]
        pt = b.point
        c0 = material_update(pt.kind, pt.params, pt.state0.copy(), 1.0, 0.0, 0.0, 1.0, 1.0,
                             kernels.NOMINAL_DT_AT_REST)[4]
        h = float(np.hypot(*(self.X[segments[:, 1]] - self.X[segments[:, 0]]).T).min())
        return pt.rho0 * c0 * c0 / h

    def _face(self, ref, what):
        """(global nodes, their tributary areas, global boundary segments) of node set ref."""
        k = self._body_of_set(ref)
        mesh = self.bodies[k].mesh
        local = self.nodes_of(ref) - self.node_offset[k]
        edges = face_edges(mesh, local)
        if edges.size == 0:
            raise ValueError(f"{what}: node set {ref!r} holds no boundary segment (a face "
                             "needs two neighbouring boundary nodes)")
        area = tributary_areas(mesh.X, edges, local, self.axisymmetric)
        off = int(self.node_offset[k])
        return local + off, area, edges + off

    def _assemble_contacts(self):
        slave, area, sl_off, seg, sg_off = [], [], [0], [], [0]
        K, mu, zeta, depth, mmin = [], [], [], [], []
        for c in self.contacts:
            if not isinstance(c, Contact):
                raise ValueError(f"contacts: {c!r} is not a Contact")
            s_nodes, s_area, s_seg = self._face(c.slave, f"contact {c.key}")
            keep = s_area > 0.0
            if not keep.any():
                raise ValueError(f"contact {c.key}: slave set names no boundary nodes")
            _, _, m_seg = self._face(c.master, f"contact {c.key}")
            slave += list(s_nodes[keep])
            area += list(s_area[keep])
            sl_off.append(len(slave))
            seg += [tuple(e) for e in m_seg]
            sg_off.append(len(seg))
            K.append(c.stiffness if c.stiffness is not None else PENALTY_SCALE * min(
                self._face_modulus(c.slave, s_seg), self._face_modulus(c.master, m_seg)))
            mu.append(c.friction)
            zeta.append(c.damping)
            L = np.hypot(*(self.X[m_seg[:, 1]] - self.X[m_seg[:, 0]]).T)
            depth.append(float(L.min()))
            mmin.append(float(self.mass[np.unique(m_seg)].min()))
        nc = len(self.contacts)
        return Contacts(np.array(slave, dtype=np.int64), np.array(area, dtype=np.float64),
                        np.array(sl_off, dtype=np.int64),
                        np.array(seg, dtype=np.int64).reshape(-1, 2),
                        np.array(sg_off, dtype=np.int64), np.array(K, dtype=np.float64),
                        np.array(mu, dtype=np.float64), np.array(zeta, dtype=np.float64),
                        np.array(depth, dtype=np.float64),
                        np.array(mmin, dtype=np.float64), np.zeros(len(slave)),
                        np.zeros(len(slave)), np.zeros(nc), np.zeros(nc, dtype=np.int64))

    def _assemble_walls(self):
        node, area, off, K = [], [], [0], []
        for w in self.walls:
            if not isinstance(w, Wall):
                raise ValueError(f"walls: {w!r} is not a Wall")
            got = {}
            moduli = []
            for ref in w.nodes:
                nodes, a, seg = self._face(ref, f"wall {w.name}")
                moduli.append(self._face_modulus(ref, seg))
                for i, ai in zip(nodes, a, strict=True):
                    got[int(i)] = got.get(int(i), 0.0) + ai
            K.append(w.stiffness if w.stiffness is not None else PENALTY_SCALE * min(moduli))
            keep = [i for i in sorted(got) if got[i] > 0.0]
            node += keep
            area += [got[i] for i in keep]
            off.append(len(node))
        nw = len(self.walls)
        return Walls(np.array(node, dtype=np.int64), np.array(area, dtype=np.float64),
                     np.array(off, dtype=np.int64),
                     np.array([w.point for w in self.walls], dtype=np.float64).reshape(-1, 2),
                     np.array([w.normal for w in self.walls], dtype=np.float64).reshape(-1, 2),
                     np.array(K, dtype=np.float64),
                     np.array([w.friction for w in self.walls], dtype=np.float64),
                     np.array([w.damping for w in self.walls], dtype=np.float64),
                     np.zeros(len(node)), np.zeros(len(node)), np.zeros((nw, 2)),
                     np.zeros(nw, dtype=np.int64))

    def _containers(self):
        return (self.nodes, self.mesh, self.body_table, self.elements, self.contact_table,
                self.wall_table)

    def _initialize(self):
        dt_stable, _ = self._force_pass(0.0, *self._containers(), self.status)
        self._check_status()
        nd = self.nodes
        nd.a[:] = nd.f * nd.inv_mass
        self._apply_drives(0.0, nd, self.drive_table, False)
        dtab = self.drive_table
        dtab.reaction[:] = nd.mass[dtab.node] * nd.a[dtab.node, dtab.comp] - \
            nd.f[dtab.node, dtab.comp]
        nd.fc_prev[:] = nd.fc
        self.dt_stable = float(dt_stable)
        if self.dt_user > 0.0:
            if self.dt_user > self.dt_stable:
                raise ValueError(f"dt = {self.dt_user:.6g} s is above the stable time step "
                                 f"{self.dt_stable:.6g} s of this scene; allowed <= "
                                 f"{self.dt_stable:.6g} s (or leave dt unset)")
            self.dt_next = self.dt_user
        else:
            self.dt_next = self.dt_safety * self.dt_stable
            rate = self._initial_rate()
            if rate > 0.0:
                self.dt_next = min(self.dt_next, MAX_STRAIN_INCREMENT / rate)

    def _initial_rate(self):
        """Largest |Fdot| [1/s] of the initial velocities."""
        v = self.nodes.v[self.mesh.conn]  # (ne, 4, 2)
        bx, by = self.mesh.b0[:, :4], self.mesh.b0[:, 4:]
        Fd = np.stack([np.sum(v[..., 0] * bx, 1), np.sum(v[..., 0] * by, 1),
                       np.sum(v[..., 1] * bx, 1), np.sum(v[..., 1] * by, 1)])
        return float(np.max(np.abs(Fd))) if Fd.size else 0.0

    # stepping ------------------------------------------------------------------
    def locate(self, e: int):
        """(body name, local element index, location text) of global element e."""
        k = int(np.searchsorted(self.elem_offset, e, side="right") - 1)
        local = int(e - self.elem_offset[k])
        return self.bodies[k].name, local, self.bodies[k].mesh.where(local)

    def _cause(self, e):
        name, local, _ = self.locate(e)
        k = self._index[name]
        b = self.bodies[k]
        if b.point.kind == MAT_POROUS:
            code = self.elements.state[e, ST_STATUS]
            if code != POROSITY_OK:
                return f"; cause: {porosity_status_message(code)}"
        return ""

    def _check_status(self):
        code, e = int(self.status[0]), int(self.status[1])
        if code == STATUS_OK:
            return
        when = f"at t = {self.t:.6g} s (step {self.steps})"
        if code == STATUS_DT_UNSTABLE:
            raise FloatingPointError(
                f"time step dt = {self.dt_user:.6g} s became unstable {when} (stable step "
                f"{self.clock[CL_DT_STABLE]:.6g} s); use a smaller dt or leave it unset")
        if code == STATUS_DT_VANISHED:
            cause = ""
            if int(self.status[2]) == DT_ELEMENT and int(self.status[3]) >= 0:
                e = int(self.status[3])
                F = self.elements.F[e]
                J = (F[0] * F[3] - F[1] * F[2]) * F[4]
                cause = (f", set by {self.time_step_limiter()} (J = {J:.3g}: it is being "
                         f"crushed towards a limit of its material){self._cause(e)}")
            raise FloatingPointError(
                f"time step collapsed to {self.clock[CL_DT_STABLE]:.3g} s, below "
                f"{DT_COLLAPSE:g} of the initial stable step {self.dt_stable:.3g} s, "
                f"{when}{cause}")
        if code == STATUS_INTERPENETRATION:
            c = self.contacts[e]
            raise FloatingPointError(
                f"contact {c.key}: a slave node of {c.slave} went through the master face "
                f"{c.master} (deeper than the capture depth) {when}; stiffness = "
                f"{self.contact_table.K[e]:.3g} N/m3 is too soft for this impact: raise it")
        name, local, where = self.locate(e)
        if code == STATUS_INVERTED:
            raise FloatingPointError(
                f"inverted element in body '{name}', element {local}{where}, {when}; cause: "
                f"negative Jacobian (a corner of the quadrilateral folded){self._cause(e)}")
        raise FloatingPointError(
            f"non-finite stress or wave speed in body '{name}', element {local}{where}, "
            f"{when}{self._cause(e) or '; cause: the material update failed'}")

    def advance_to(self, t_stop: float) -> int:
        """Advance to t_stop [s] in one kernel call; returns the number of steps taken."""
        c = self.clock
        c[CL_T], c[CL_T_STOP], c[CL_DT_NEXT] = self.t, float(t_stop), self.dt_next
        c[CL_DT_USER], c[CL_SAFETY] = self.dt_user, self.dt_safety
        c[CL_DT_FLOOR] = DT_COLLAPSE * self.dt_stable
        steps = self._advance(c, *self._containers(), self.drive_table, self.tally,
                              self.status)
        self.steps += int(steps)
        self.t = float(c[CL_T])
        self.dt_next = float(c[CL_DT_NEXT])
        self._check_status()
        nd = self.nodes
        ok = np.isfinite(nd.x).all(axis=1) & np.isfinite(nd.v).all(axis=1)
        if not ok.all():
            bad = int(np.flatnonzero(~ok)[0])
            k = int(np.searchsorted(self.node_offset, bad, side="right") - 1)
            raise FloatingPointError(f"non-finite position/velocity in body "
                                     f"'{self.bodies[k].name}', node "
                                     f"{bad - self.node_offset[k]}, at t = {self.t:.6g} s")
        return int(steps)

    def time_step_limiter(self) -> str:
        """What set the last stable step: an element (body, index), contact, wall or the
        strain-increment cap."""
        kind, idx = int(self.status[2]), int(self.status[3])
        text = DT_NAMES.get(kind, "?")
        if kind == DT_ELEMENT and idx >= 0:
            name, local, where = self.locate(idx)
            text += f" {local}{where} of body '{name}'"
        return text

    # observables ---------------------------------------------------------------
    def energies(self) -> dict:
        """kinetic, internal, hourglass, contact (stored + dissipated), boundary_work and
        total = kinetic + internal + hourglass + contact - boundary_work [J, or J/m in plane
        strain]; momentum (2) [kg m/s or kg/s per m]."""
        s = self.scale
        nd = self.nodes
        kin = 0.5 * s * float(np.sum(nd.mass[:, None] * nd.v ** 2))
        internal = s * float(np.sum(self.elements.work))
        hg = s * float(np.sum(self.elements.hg_work))
        contact = -s * float(self.tally[TL_CONTACT_WORK])
        bw = s * float(self.tally[TL_BOUNDARY_WORK])
        mom = s * np.sum(nd.mass[:, None] * nd.v, axis=0)
        if self.axisymmetric:
            mom[0] = 0.0  # radial momentum of a revolution body vanishes
        return {"kinetic": kin, "internal": internal, "hourglass": hg, "contact": contact,
                "boundary_work": bw, "total": kin + internal + hg + contact - bw,
                "momentum": mom}

    def body_energies(self, k: int) -> dict:
        """internal and hourglass energy of body k [J or J/m]."""
        sl = self.body_elements(k)
        return {"internal": self.scale * float(np.sum(self.elements.work[sl])),
                "hourglass": self.scale * float(np.sum(self.elements.hg_work[sl]))}

    def body_nodes(self, k):
        return slice(int(self.node_offset[k]), int(self.node_offset[k + 1]))

    def body_elements(self, k):
        return slice(int(self.elem_offset[k]), int(self.elem_offset[k + 1]))

    def field(self, k: int, name: str) -> np.ndarray:
        """Element field ``name`` of body k (a copy, SI units)."""
        b = self.bodies[k]
        sl = self.body_elements(k)
        sig = self.elements.sig[sl]
        qb = self.elements.qb[sl]
        if name == "pressure":  # the material pressure (without the bulk viscosity)
            return -sig[:, :3].sum(axis=1) / 3.0 - qb
        simple = {"stress_xx": 0, "stress_yy": 1, "stress_zz": 2, "stress_xy": 3}
        if name in simple:
            return sig[:, simple[name]].copy()
        if name == "von_mises":
            m = sig[:, :3].mean(axis=1)
            d = sig[:, :3] - m[:, None]
            return np.sqrt(1.5 * (np.sum(d * d, axis=1) + 2.0 * sig[:, 3] ** 2))
        if name == "density":
            F = self.elements.F[sl]
            return b.point.rho0 / ((F[:, 0] * F[:, 3] - F[:, 1] * F[:, 2]) * F[:, 4])
        if name == "bulk_viscosity":
            return qb.copy()
        if name in b.point.fields:
            spec = b.point.fields[name]
            st = self.elements.state[sl]
            if callable(spec):
                return np.asarray(spec(st), dtype=np.float64)
            return st[:, int(spec)].copy()
        raise ValueError(f"body '{b.name}': field {name!r} not available; allowed "
                         f"{list(b.available_fields)}")

    def contact_forces(self) -> np.ndarray:
        """Normal force of every contact [N, or N/m in plane strain]."""
        return self.scale * self.contact_table.force.copy()

    def wall_forces(self) -> np.ndarray:
        """Force (x, y) of every wall on the bodies [N or N/m] (axisymmetric: x is 0)."""
        f = self.scale * self.wall_table.force.copy()
        if self.axisymmetric:
            f[:, 0] = 0.0
        return f

    def drive_forces(self) -> np.ndarray:
        """Reaction force of every drive on its nodes [N or N/m] (the piston force)."""
        d = self.drive_table
        out = np.zeros(len(self.drives))
        np.add.at(out, d.curve, d.reaction)
        return self.scale * out

    def check_hourglass(self, limit=HOURGLASS_WARNING):
        """RuntimeWarning (once per body) when the magnitude of a body's hourglass energy
        exceeds ``limit`` x its internal energy (the hourglass stiffness follows the
        current element shape, so its work is not a potential and can be negative)."""
        for k, b in enumerate(self.bodies):
            en = self.body_energies(k)
            if b.name in self._warned or en["internal"] <= 0.0:
                continue
            if abs(en["hourglass"]) > limit * en["internal"]:
                self._warned.add(b.name)
                warnings.warn(f"body '{b.name}': hourglass energy {en['hourglass']:.3g} is "
                              f"{abs(en['hourglass']) / en['internal']:.1%} of its internal "
                              f"energy at t = {self.t:.6g} s (bound {limit:.0%}): refine the "
                              "mesh or raise hourglass", RuntimeWarning, stacklevel=2)

    def check_contacts(self):
        """RuntimeWarning for every contact or wall that never closed."""
        for c, closed in zip(self.contacts, self.contact_table.closed, strict=True):
            if not closed:
                warnings.warn(f"contact {c.key}: the bodies never met (no slave node of "
                              f"{c.slave} touched {c.master} up to t = {self.t:.6g} s)",
                              RuntimeWarning, stacklevel=2)
        for w, closed in zip(self.walls, self.wall_table.closed, strict=True):
            if not closed:
                warnings.warn(f"wall {w.name}: no node touched it up to t = {self.t:.6g} s",
                              RuntimeWarning, stacklevel=2)

    def frame_times(self, t_end, output_interval):
        if not (np.isfinite(t_end) and t_end > 0.0):
            raise ValueError(f"t_end = {t_end} s is out of range; allowed > 0")
        if not (np.isfinite(output_interval) and 0.0 < output_interval <= t_end):
            raise ValueError(f"output_interval = {output_interval} s is out of range; "
                             f"allowed 0 < interval <= t_end = {t_end}")
        n = int(math.floor(t_end / output_interval + 1e-9))
        times = output_interval * np.arange(n + 1)
        if t_end - times[-1] > 1e-9 * output_interval:
            times = np.append(times, t_end)
        return times

    def run(self, t_end, output_interval, writer=None, progress=None):
        """Advance to t_end [s], calling writer.write_frame(self) at every output time;
        checks the hourglass energy at every frame and the contacts at the end. Returns
        the frame times [s]."""
        times = self.frame_times(t_end, output_interval)
        if writer is not None and self.t == 0.0:
            writer.write_frame(self)
        try:
            for t_next in times[times > self.t * (1.0 + 1e-12)]:
                t_prev = self.t
                self.advance_to(t_next)
                self.check_hourglass()
                if writer is not None:
                    writer.write_frame(self)
                if progress is not None:
                    progress.update(self.t - t_prev)
        except FloatingPointError as exc:
            if writer is not None:
                writer.fail(f"failed: {exc}")
            raise
        except KeyboardInterrupt:
            if writer is not None:
                writer.fail(f"interrupted at t = {self.t:.6g} s")
            raise
        self.check_contacts()
        if writer is not None:
            writer.complete()
        return times
