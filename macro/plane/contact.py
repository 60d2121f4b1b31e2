"""Penalty contact of the 2D solver: node-to-segment between bodies, nodes on rigid walls.

Node-to-segment (one pass): every node of the slave node set is checked against the
boundary segments (a, b) of the master node set. With t = x_b - x_a, the projection
xi = (x_s - x_a) . t / |t|^2 in [-tol, 1 + tol] and the outward normal of the master face
n = (t_y, -t_x)/|t| (counterclockwise elements lie to the left of their boundary edges),
the gap is g = (x_s - x_a) . n; the closest penetrating segment (-depth < g < 0) acts.
Normal force on the slave node f_n = -k g n with k = K A_s (K [N/m3] the penalty per unit
contact area as in the 1D solver, A_s the slave node's tributary area per unit thickness
or per radian), the reaction -(1 - xi) f, -xi f on a, b. Coulomb friction (mu) by an
elastic-slip tangential spring of the same k: f_t <- f_t - k du_t (du_t the slip
increment of the step along the segment), capped at mu |f_n|. A normal damping force
-c dg/dt, c = 2 zeta sqrt(k m_eff) (m_eff = m_s m_m / (m_s + m_m), m_m = (1 - xi) m_a +
xi m_b; dg/dt from the increments of the step; only on nodes already in contact at the
last pass, so that a node arriving at speed gets no damping impulse), removes the
chatter of the penalty spring, whose undamped oscillation at omega dt ~ 1.6 otherwise
gains or loses energy whenever the step changes (docs/model/plane.md); f_n + f_d is
kept >= 0 (no adhesion).
Rigid walls: the same with a fixed plane (point p, normal n): g = (x - p) . n,
m_eff = m_s.

The work of all contact forces is booked by the solver (trapezoid of the force times the
nodal displacement increments): contact energy = stored penalty energy + friction
dissipation. Stable step per slave node (Gershgorin): omega^2 <= omega_e^2 + k (1/m_s +
1/m_master,min), omega_e^2 the largest element bound at the node, damped by zeta:
dt = 2/omega (sqrt(1 + zeta^2) - zeta).
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

from macro.jit import hot

Contacts = namedtuple("Contacts", ["slave", "area", "sl_off", "seg", "sg_off", "K", "mu",
                                   "zeta", "depth", "mmin", "ft", "fn", "force", "closed"])
"""Node-to-segment contacts: slave nodes and tributary areas (concatenated, offsets
sl_off per contact), master segments (n x 2 node pairs, offsets sg_off), per contact the
penalty K [N/m3], friction mu, damping ratio zeta, capture depth [m], smallest master
node mass [kg/m or kg/rad]; per slave node the tangential force ft [N/m or N/rad] and
normal force fn; per contact the sum of normal forces and a 'closed once' flag."""
Walls = namedtuple("Walls", ["node", "area", "off", "point", "normal", "K", "mu", "zeta",
                             "ft", "fn", "force", "closed"])
"""Rigid walls: nodes and tributary areas (offsets off per wall), per wall point (2),
unit normal (2), K [N/m3], mu, damping ratio zeta; per node ft, fn; per wall the force
vector (2) on the bodies and a 'closed once' flag."""

PENALTY_SCALE = 1.0
"""The automatic penalty K = PENALTY_SCALE x min(rho0 c0^2 / h) of the faces in contact
[N/m3]: the stiffness of one element layer of the softer face. Stiffer penalties make
the contact spring the fastest mode of the mesh and its chatter costs energy accuracy
(docs/model/plane.md: 1e16 N/m3 on 0.5 mm steel elements, 20 x this, drifts 4 % in a
wall rebound; this value, 0.1 %)."""

XI_TOL = 1e-3
"""Projection tolerance on xi: a node at a segment end is caught by either segment."""

STATUS_INTERPENETRATION = 5


@dataclass(frozen=True)
class Contact:
    """Penalty contact: the nodes of ``slave`` ("body.set") against the boundary segments
    of ``master`` ("body.set"); ``stiffness`` K [N/m3] (None: automatic,
    :data:`PENALTY_SCALE` x the smaller rho0 c0^2 / h of the two faces), Coulomb
    ``friction`` mu, normal ``damping`` (fraction of critical)."""

    slave: str
    master: str
    stiffness: float | None = None
    friction: float = 0.0
    damping: float = 0.1

    def __post_init__(self):
        if self.stiffness is not None and not (math.isfinite(self.stiffness)
                                               and self.stiffness > 0.0):
            raise ValueError(f"contact {self.key}: stiffness = {self.stiffness} N/m3 is out "
                             "of range; allowed > 0")
        if not (math.isfinite(self.friction) and self.friction >= 0.0):
            raise ValueError(f"contact {self.key}: friction = {self.friction} is out of "
                             "range; allowed >= 0")
        if not (math.isfinite(self.damping) and 0.0 <= self.damping <= 1.0):
            raise ValueError(f"contact {self.key}: damping = {self.damping} is out of "
                             "range; allowed 0 <= damping <= 1 (fraction of critical)")
        if self.slave.split(".")[0] == self.master.split(".")[0]:
            raise ValueError(f"contact {self.key}: slave and master are on the same body "
                             "(self-contact is not supported)")

    @property
    def key(self) -> str:
        return f"{self.slave}__{self.master}".replace(".", "_")


@hot(inline=True)
def _apply(f, fc, i, fx, fy):
    f[i, 0] += fx
    f[i, 1] += fy
    fc[i, 0] += fx
    fc[i, 1] += fy


@hot(inline=True)
def _friction(ft_old, du_t, kn, fnv, mu):
    """Tangential force of the elastic-slip Coulomb spring after a slip increment du_t."""
    ft = ft_old - kn * du_t
    cap = mu * fnv
    if ft > cap:
        ft = cap
    elif ft < -cap:
        ft = -cap
    return ft


@hot(inline=True)
def _damping(dt, kn, m_eff, zeta, dg):
    """Normal damping force -c dg/dt of the penalty (0 at the initial pass dt = 0)."""
    if dt > 0.0 and zeta > 0.0:
        return -2.0 * zeta * math.sqrt(kn * m_eff) * dg / dt
    return 0.0


@hot
def contact_pass(dt, nodes, con, status):
    """Node-to-segment penalty forces into nodes.f and nodes.fc; returns the contacts'
    stable step [s] (inf without contacts); dt [s] the step just taken (0: at rest)."""
    x = nodes.x
    dx = nodes.dx
    f = nodes.f
    fc = nodes.fc
    mass = nodes.mass
    om2 = nodes.omega2
    dt_min = math.inf
    for k in range(con.K.size):
        con.force[k] = 0.0
        K = con.K[k]
        mu = con.mu[k]
        depth = con.depth[k]
        zeta = con.zeta[k]
        inv_mm = 1.0 / con.mmin[k]
        damp = math.sqrt(1.0 + zeta * zeta) - zeta
        for s in range(con.sl_off[k], con.sl_off[k + 1]):
            i = con.slave[s]
            kn = K * con.area[s]
            w2 = om2[i] + kn * (1.0 / mass[i] + inv_mm)
            dts = 2.0 / math.sqrt(w2) * damp
            if dts < dt_min:
                dt_min = dts
            best = -1
            bg = -math.inf
            bxi = 0.0
            bnx = 0.0
            bny = 0.0
            for m in range(con.sg_off[k], con.sg_off[k + 1]):
                a = con.seg[m, 0]
                b = con.seg[m, 1]
                tx = x[b, 0] - x[a, 0]
                ty = x[b, 1] - x[a, 1]
                L2 = tx * tx + ty * ty
                rx = x[i, 0] - x[a, 0]
                ry = x[i, 1] - x[a, 1]
                xi = (rx * tx + ry * ty) / L2
                if xi < -XI_TOL or xi > 1.0 + XI_TOL:
                    continue
                L = math.sqrt(L2)
                nx = ty / L
                ny = -tx / L
                g = rx * nx + ry * ny
                if g < 0.0 and g > bg and g > -depth:
                    best = m
                    bg = g
                    bxi = min(max(xi, 0.0), 1.0)
                    bnx = nx
                    bny = ny
            if best < 0:
                if con.fn[s] > 0.0 and status[0] == 0:
                    # it was in contact and is now out of reach: through or deeper than depth
                    for m in range(con.sg_off[k], con.sg_off[k + 1]):
                        a = con.seg[m, 0]
                        b = con.seg[m, 1]
                        tx = x[b, 0] - x[a, 0]
                        ty = x[b, 1] - x[a, 1]
                        L2 = tx * tx + ty * ty
                        rx = x[i, 0] - x[a, 0]
                        ry = x[i, 1] - x[a, 1]
                        xi = (rx * tx + ry * ty) / L2
                        g = (rx * ty - ry * tx) / math.sqrt(L2)
                        if -XI_TOL <= xi <= 1.0 + XI_TOL and g <= -depth:
                            status[0] = STATUS_INTERPENETRATION
                            status[1] = k
                con.fn[s] = 0.0
                con.ft[s] = 0.0
                continue
            a = con.seg[best, 0]
            b = con.seg[best, 1]
            dgx = dx[i, 0] - (1.0 - bxi) * dx[a, 0] - bxi * dx[b, 0]
            dgy = dx[i, 1] - (1.0 - bxi) * dx[a, 1] - bxi * dx[b, 1]
            mm = (1.0 - bxi) * mass[a] + bxi * mass[b]
            fnv = -kn * bg
            if con.fn[s] > 0.0:
                fnv += _damping(dt, kn, mass[i] * mm / (mass[i] + mm), zeta,
                                dgx * bnx + dgy * bny)
            if fnv < 0.0:
                fnv = 0.0
            con.fn[s] = fnv
            con.force[k] += fnv
            con.closed[k] = 1
            ftv = 0.0
            if mu > 0.0:
                ftv = _friction(con.ft[s], -dgx * bny + dgy * bnx, kn, fnv, mu)
            con.ft[s] = ftv
            fx = fnv * bnx - ftv * bny
            fy = fnv * bny + ftv * bnx
            _apply(f, fc, i, fx, fy)
            _apply(f, fc, a, -(1.0 - bxi) * fx, -(1.0 - bxi) * fy)
            _apply(f, fc, b, -bxi * fx, -bxi * fy)
    return dt_min


@hot
def wall_pass(dt, nodes, walls):
    """Rigid-wall penalty forces into nodes.f and nodes.fc; returns the walls' stable step
    [s] (inf without walls); dt [s] the step just taken (0: at rest)."""
    x = nodes.x
    dx = nodes.dx
    f = nodes.f
    fc = nodes.fc
    dt_min = math.inf
    for w in range(walls.K.size):
        px = walls.point[w, 0]
        py = walls.point[w, 1]
        nx = walls.normal[w, 0]
        ny = walls.normal[w, 1]
        K = walls.K[w]
        mu = walls.mu[w]
        zeta = walls.zeta[w]
        damp = math.sqrt(1.0 + zeta * zeta) - zeta
        walls.force[w, 0] = 0.0
        walls.force[w, 1] = 0.0
        for s in range(walls.off[w], walls.off[w + 1]):
            i = walls.node[s]
            kn = K * walls.area[s]
            dts = 2.0 / math.sqrt(nodes.omega2[i] + kn / nodes.mass[i]) * damp
            if dts < dt_min:
                dt_min = dts
            g = (x[i, 0] - px) * nx + (x[i, 1] - py) * ny
            if not g < 0.0:
                walls.fn[s] = 0.0
                walls.ft[s] = 0.0
                continue
            fnv = -kn * g
            if walls.fn[s] > 0.0:
                fnv += _damping(dt, kn, nodes.mass[i], zeta, dx[i, 0] * nx + dx[i, 1] * ny)
            if fnv < 0.0:
                fnv = 0.0
            walls.fn[s] = fnv
            walls.closed[w] = 1
            ftv = 0.0
            if mu > 0.0:
                ftv = _friction(walls.ft[s], -dx[i, 0] * ny + dx[i, 1] * nx, kn, fnv, mu)
            walls.ft[s] = ftv
            fx = fnv * nx - ftv * ny
            fy = fnv * ny + ftv * nx
            _apply(f, fc, i, fx, fy)
            walls.force[w, 0] += fx
            walls.force[w, 1] += fy
    return dt_min
