"""The 1D bar solver's driver: bodies in a line with penalty contacts (Sections 3-4).

:class:`Simulation` assembles the bodies (``macro.bar.bodies``) into the containers of
``macro.bar.kernels`` and advances them with its numba kernels (or their NumPy twins,
``backend="reference"``); it reports failures with the body, element, time and cause,
and offers the observables the result files record (energies, fields).

Everything per unit reference area A0 (the common cross-section): masses in kg/m2,
forces in Pa; the contact force of a pair is K gap A0 [N].
"""

from __future__ import annotations

import math

import numpy as np

from macro.bar import kernels, reference
from macro.bar.kernels import (
    CL_DT_NEXT,
    CL_DT_STABLE,
    CL_DT_USER,
    CL_SAFETY,
    CL_T,
    CL_T_STOP,
    CLOCK_SIZE,
    STATUS_DT_UNSTABLE,
    STATUS_DT_VANISHED,
    STATUS_INTERPENETRATION,
    STATUS_NONFINITE,
    STATUS_OK,
    Bodies,
    Contacts,
    Elements,
    Mesh,
    Nodes,
)
from macro.bar.mesh import lumped_masses
from macro.material.kinds import MAT_POROUS
from macro.material.porosity.algorithm1 import (
    ST_STATUS,
    porosity_status_message,
)
from macro.material.porosity.algorithm1 import STATUS_OK as POROSITY_OK

# ----------------------------------------------------------------------------- drivers

DEFAULT_AREA_M2 = 4e-5
"""Common contact/cross-section area A0 [m2] (Section 4.1)."""
DEFAULT_DT_SAFETY = 0.8
"""Safety factor on the stable step (docs/model/solver.md: the bound used is already a
Gershgorin bound; 0.8 leaves room for stiffening within a step)."""


class Contact:
    """A penalty contact between the last node of body ``a`` and the first of body ``b``.

    ``stiffness`` K [N/m3]: the force is K (x_a - x_b) A0 while x_a > x_b.
    """

    __slots__ = ("a", "b", "stiffness")

    def __init__(self, a: str, b: str, stiffness: float):
        if not (np.isfinite(stiffness) and stiffness > 0.0):
            raise ValueError(f"contact {a}__{b}: stiffness = {stiffness} N/m3 is out of "
                             "range; allowed > 0")
        self.a, self.b, self.stiffness = a, b, float(stiffness)

    @property
    def key(self) -> str:
        return f"{self.a}__{self.b}"


BACKENDS = {"numba": kernels, "reference": reference}
"""The kernel modules a Simulation can run on (same signatures)."""


def _kernels(backend: str):
    if backend not in BACKENDS:
        raise ValueError(f"backend = {backend!r}; allowed 'numba', 'reference'")
    return BACKENDS[backend].advance, BACKENDS[backend].force_pass


class Simulation:
    """Bodies in a line with penalty contacts, advanced by the central-difference scheme.

    ``dt`` [s] (optional) fixes the step; it is refused (ValueError) if above the
    stable step at t = 0 and the run stops with FloatingPointError if it becomes
    unstable later. Otherwise dt = dt_safety x the stable step, updated every step, and at most the step of
    a MAX_STRAIN_INCREMENT strain increment in any element.
    """

    def __init__(self, bodies, contacts=(), area=DEFAULT_AREA_M2, dt_safety=DEFAULT_DT_SAFETY,
                 dt=None, backend="numba"):
        if not bodies:
            raise ValueError("bodies: at least one body is needed")
        names = [b.name for b in bodies]
        if len(set(names)) != len(names):
            raise ValueError(f"body names must be unique; got {names}")
        if not (np.isfinite(area) and area > 0.0):
            raise ValueError(f"area = {area} m2 is out of range; allowed > 0")
        if not (0.0 < dt_safety <= 1.0):
            raise ValueError(f"dt_safety = {dt_safety} is out of range; allowed 0 < s <= 1")
        if dt is not None and not (np.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt = {dt} s is out of range; allowed > 0")
        self.bodies = list(bodies)
        self.contacts = list(contacts)
        self.area = float(area)
        self.dt_safety = float(dt_safety)
        self.dt_user = 0.0 if dt is None else float(dt)
        self._advance, self._force_pass = _kernels(backend)
        self._assemble()
        self.t = 0.0
        self.steps = 0
        self._initialize()

    # assembly ------------------------------------------------------------------
    def _assemble(self):
        bodies = self.bodies
        index = {b.name: k for k, b in enumerate(bodies)}
        node_off, elem_off = [], []
        n_nodes = n_elem = 0
        for b in bodies:
            node_off.append(n_nodes)
            elem_off.append(n_elem)
            n_nodes += b.X.size
            n_elem += b.elements
        self.node_offset = np.array(node_off + [n_nodes], dtype=np.int64)
        self.elem_offset = np.array(elem_off + [n_elem], dtype=np.int64)
        X = np.concatenate([b.X for b in bodies]).astype(np.float64)
        self.X = X
        self.x = X.copy()
        self.v = np.concatenate([np.full(b.X.size, float(b.velocity), dtype=np.float64)
                                 for b in bodies])
        self.a = np.zeros(n_nodes)
        self.f = np.zeros(n_nodes)
        self.mass = np.concatenate([lumped_masses(b.X, b.rho0) for b in bodies])
        self.inv_mass = 1.0 / self.mass
        for k, b in enumerate(bodies):
            if b.fixed_end == "front":
                i = self.node_offset[k]
            elif b.fixed_end == "back":
                i = self.node_offset[k + 1] - 1
            else:
                continue
            self.inv_mass[i] = 0.0
            self.v[i] = 0.0
        elem_node = np.concatenate(
            [self.node_offset[k] + np.arange(b.elements) for k, b in enumerate(bodies)]
        ).astype(np.int64)
        elem_body = np.concatenate(
            [np.full(b.elements, k) for k, b in enumerate(bodies)]).astype(np.int64)
        l0 = np.concatenate([np.diff(b.X) for b in bodies])
        if np.any(l0 <= 0.0):
            raise ValueError("element lengths must be > 0")
        width = max(b.params.size for b in bodies)
        body_params = np.zeros((len(bodies), max(width, 1)))
        for k, b in enumerate(bodies):
            body_params[k, :b.params.size] = b.params
        swidth = max(b.point.state0.size for b in bodies)
        self.state = np.zeros((n_elem, swidth))
        for k, b in enumerate(bodies):
            self.state[self.elem_offset[k]:self.elem_offset[k + 1], :b.point.state0.size] = \
                b.state0
        self.F11 = np.ones(n_elem)
        self.P11 = np.zeros(n_elem)
        self.sig = np.zeros((n_elem, 3))
        self.c_el = np.zeros(n_elem)
        self.w_el = np.zeros(n_elem)
        ca, cb, cea, ceb, cK = [], [], [], [], []
        for c in self.contacts:
            if c.a not in index or c.b not in index:
                raise ValueError(f"contact {c.key}: unknown body; bodies are {list(index)}")
            ka, kb = index[c.a], index[c.b]
            ca.append(self.node_offset[ka + 1] - 1)
            cb.append(self.node_offset[kb])
            cea.append(self.elem_offset[ka + 1] - 1)
            ceb.append(self.elem_offset[kb])
            cK.append(c.stiffness)
        self.contact_K = np.array(cK, dtype=np.float64)
        self.contact_f = np.zeros(len(cK))
        self.status = np.zeros(2, dtype=np.int64)
        self.clock = np.zeros(CLOCK_SIZE)
        self.nodes = Nodes(self.x, self.v, self.a, self.f)
        self.mesh = Mesh(elem_node, elem_body, l0, self.mass, self.inv_mass)
        self.body_table = Bodies(
            np.array([b.kind for b in bodies], dtype=np.int64), body_params,
            np.array([b.rho0 for b in bodies], dtype=np.float64),
            np.array([b.beta_c for b in bodies], dtype=np.float64),
            np.array([b.viscosity for b in bodies], dtype=np.float64))
        self.elements = Elements(self.state, self.F11, self.P11, self.sig, self.c_el,
                                 self.w_el)
        self.contact_table = Contacts(
            np.array(ca, dtype=np.int64), np.array(cb, dtype=np.int64),
            np.array(cea, dtype=np.int64), np.array(ceb, dtype=np.int64), self.contact_K,
            self.contact_f)

    def _containers(self):
        return (self.nodes, self.mesh, self.body_table, self.elements, self.contact_table,
                self.area, self.status)

    def _initialize(self):
        dt_stable = self._force_pass(0.0, *self._containers())
        self._check_status()
        self.a[:] = self.f * self.inv_mass
        self.dt_stable = float(dt_stable)
        if self.dt_user > 0.0:
            if self.dt_user > self.dt_stable:
                raise ValueError(f"dt = {self.dt_user:.6g} s is above the stable time step "
                                 f"{self.dt_stable:.6g} s of this scene; allowed <= "
                                 f"{self.dt_stable:.6g} s (or leave dt unset)")
            self.dt_next = self.dt_user
        else:
            cap = float(kernels.strain_increment_step(self.v, self.mesh))
            self.dt_next = min(self.dt_safety * self.dt_stable, cap)

    # stepping ------------------------------------------------------------------
    def _locate(self, e):
        k = int(np.searchsorted(self.elem_offset, e, side="right") - 1)
        return self.bodies[k].name, int(e - self.elem_offset[k])

    def _check_status(self):
        code, e = int(self.status[0]), int(self.status[1])
        if code == STATUS_OK:
            return
        if code == STATUS_DT_UNSTABLE:
            raise FloatingPointError(
                f"time step dt = {self.dt_user:.6g} s became unstable at t = {self.t:.6g} s "
                f"(stable step {self.clock[CL_DT_STABLE]:.6g} s); use a smaller dt or leave it "
                "unset")
        if code == STATUS_DT_VANISHED:
            raise FloatingPointError(f"time step vanished at t = {self.t:.6g} s")
        if code == STATUS_INTERPENETRATION:
            c = self.contacts[e]
            raise FloatingPointError(
                f"contact {c.a}/{c.b}: the penalty overlap exceeds an adjacent element's "
                f"length at t = {self.t:.6g} s (step {self.steps}); stiffness = "
                f"{c.stiffness:.3g} N/m3 is too soft for this impact: raise it")
        name, local = self._locate(e)
        what = "non-finite stress or wave speed" if code == STATUS_NONFINITE else \
            "inverted (or non-finite) element"
        cause = self._porosity_cause(name, local)
        raise FloatingPointError(f"{what} in body '{name}', element {local}, at "
                                 f"t = {self.t:.6g} s (step {self.steps}){cause}")

    def _porosity_cause(self, name: str, local: int) -> str:
        """'; cause: ...' from the porosity state of a porous element, '' otherwise."""
        k = [b.name for b in self.bodies].index(name)
        if self.bodies[k].kind != MAT_POROUS:
            return ""
        code = self.state[self.elem_offset[k] + local, ST_STATUS]
        if code == POROSITY_OK:
            return ""
        return f"; cause: {porosity_status_message(code)}"

    def advance_to(self, t_stop: float) -> int:
        """Advance to t_stop [s] in one kernel call; returns the number of steps taken."""
        clock = self.clock
        clock[CL_T] = self.t
        clock[CL_T_STOP] = float(t_stop)
        clock[CL_DT_NEXT] = self.dt_next
        clock[CL_DT_USER] = self.dt_user
        clock[CL_SAFETY] = self.dt_safety
        steps = self._advance(clock, *self._containers())
        self.steps += int(steps)
        self.t = float(clock[CL_T])
        self.dt_next = float(clock[CL_DT_NEXT])
        self._check_status()
        if not (np.all(np.isfinite(self.x)) and np.all(np.isfinite(self.v))):
            bad = int(np.flatnonzero(~(np.isfinite(self.x) & np.isfinite(self.v)))[0])
            k = int(np.searchsorted(self.node_offset, bad, side="right") - 1)
            raise FloatingPointError(f"non-finite position/velocity in body "
                                     f"'{self.bodies[k].name}', node "
                                     f"{bad - self.node_offset[k]}, at t = {self.t:.6g} s")
        return int(steps)

    # observables ---------------------------------------------------------------
    def energies(self) -> dict:
        """Kinetic, internal, contact and total energy [J/m2] and momentum [kg/(m s)]."""
        kin = 0.5 * float(np.sum(self.mass * self.v ** 2))
        internal = float(np.sum(self.w_el))
        gap = self.x[self.contact_table.a] - self.x[self.contact_table.b]
        contact = 0.5 * float(np.sum(self.contact_K * np.where(gap > 0.0, gap, 0.0) ** 2))
        mom = float(np.sum(self.mass * self.v))
        out = {"kinetic": kin, "internal": internal, "contact": contact,
               "total": kin + internal + contact, "momentum": mom}
        out.update(self.body_energy_balance())
        return out

    def body_energy_balance(self) -> dict:
        """Energy balance [J/m2] of every body whose material books heat (fields
        ``stored_energy`` and ``heat``, J/m3 of reference volume): {"<name>/internal": the
        work of its elements' stresses (the kernel's w_el, as in energy/internal),
        "<name>/stored": its recoverable elastic energy, "<name>/heat": its heat}
        (docs/results.md)."""
        out = {}
        for k, b in enumerate(self.bodies):
            if "heat" in b.state_fields and "stored_energy" in b.state_fields:
                s = self.body_elements(k)
                l0 = self.mesh.l0[s]
                out[f"{b.name}/internal"] = float(np.sum(self.w_el[s]))
                out[f"{b.name}/stored"] = float(np.dot(self.field(k, "stored_energy"), l0))
                out[f"{b.name}/heat"] = float(np.dot(self.field(k, "heat"), l0))
        return out

    def body_nodes(self, k):
        return slice(self.node_offset[k], self.node_offset[k + 1])

    def body_elements(self, k):
        return slice(self.elem_offset[k], self.elem_offset[k + 1])

    def field(self, k: int, name: str) -> np.ndarray:
        """Element field ``name`` of body k (copy), SI units."""
        b = self.bodies[k]
        s = self.body_elements(k)
        if name == "stress_xx":
            return self.sig[s, 0].copy()
        if name == "stress_yy":
            return self.sig[s, 1].copy()
        if name == "pressure":
            return -self.sig[s].sum(axis=1) / 3.0
        if name in b.state_fields:
            spec = b.state_fields[name]
            if callable(spec):
                return np.asarray(spec(self.state[s]), dtype=np.float64)
            return self.state[s, int(spec)].copy()
        raise ValueError(f"body '{b.name}': field {name!r} not available; allowed "
                         f"{list(b.available_fields)}")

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
        """Advance to t_end [s], calling writer.write_frame(self) at every output time.

        ``progress``: an object with update(dt_simulated) (e.g. a tqdm bar in us).
        Returns the list of frame times [s].
        """
        times = self.frame_times(t_end, output_interval)
        if writer is not None and self.t == 0.0:
            writer.write_frame(self)
        try:
            for t_next in times[times > self.t * (1.0 + 1e-12)]:
                t_prev = self.t
                self.advance_to(t_next)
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
        if writer is not None:
            writer.complete()
        return times
