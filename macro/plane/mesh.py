"""Quadrilateral meshes of the 2D solver: rectangles or files, node sets, boundary edges.

Coordinates are (x, y) for plane strain and (r, z) for axisymmetry (x = r >= 0, the axis
of symmetry is x = 0); the impact axis of the packaged scenes is y. Elements are 4-node
quadrilaterals with counterclockwise node order; a mesh is data only
(:class:`QuadMesh`). Node sets are named index arrays: every mesh has ``all`` and the
faces of its bounding box ``left`` (x min), ``right`` (x max), ``bottom`` (y min),
``top`` (y max); a mesh file adds its own (meshio ``point_sets`` and the nodes of
``line`` cell sets, e.g. gmsh physical lines).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FACES = ("left", "right", "bottom", "top")


@dataclass(frozen=True)
class QuadMesh:
    """Reference node coordinates X [m] (nodes x 2), connectivity (elements x 4, int64,
    counterclockwise), node sets (name -> sorted int64 node indices) and, for
    structured rectangles, ``shape`` = (nx, ny) (element e is column e % nx, row
    e // nx)."""

    X: np.ndarray
    conn: np.ndarray
    node_sets: dict = field(default_factory=dict)
    shape: tuple | None = None

    def __post_init__(self):
        X = np.ascontiguousarray(self.X, dtype=np.float64)
        conn = np.ascontiguousarray(self.conn, dtype=np.int64)
        if X.ndim != 2 or X.shape[1] != 2 or X.shape[0] < 4:
            raise ValueError(f"mesh: X has shape {X.shape}; allowed (nodes >= 4, 2)")
        if not np.all(np.isfinite(X)):
            raise ValueError("mesh: X has non-finite coordinates")
        if conn.ndim != 2 or conn.shape[1] != 4 or conn.shape[0] < 1:
            raise ValueError(f"mesh: connectivity has shape {conn.shape}; allowed "
                             "(elements >= 1, 4)")
        if conn.min() < 0 or conn.max() >= X.shape[0]:
            raise ValueError(f"mesh: connectivity names nodes outside 0..{X.shape[0] - 1}")
        area = element_areas(X, conn)
        if np.any(area <= 0.0):
            e = int(np.flatnonzero(area <= 0.0)[0])
            raise ValueError(f"mesh: element {e} has area {area[e]:.3g} m2; allowed > 0 "
                             "(counterclockwise nodes, not degenerate)")
        corner = corner_cross_products(X, conn)
        if np.any(corner <= 0.0):
            e = int(np.flatnonzero(np.any(corner <= 0.0, axis=1))[0])
            raise ValueError(f"mesh: element {e} is not convex (a corner Jacobian <= 0)")
        sets = {"all": np.arange(X.shape[0], dtype=np.int64)}
        sets.update(_box_faces(X, conn))
        for name, nodes in self.node_sets.items():
            sets[str(name)] = np.unique(np.asarray(nodes, dtype=np.int64))
        object.__setattr__(self, "X", X)
        object.__setattr__(self, "conn", conn)
        object.__setattr__(self, "node_sets", sets)

    @property
    def nodes(self) -> int:
        return self.X.shape[0]

    @property
    def elements(self) -> int:
        return self.conn.shape[0]

    def node_set(self, name: str, owner: str = "mesh") -> np.ndarray:
        """The nodes of set ``name``; ValueError naming the known sets, or if it is empty."""
        if name not in self.node_sets:
            raise ValueError(f"{owner}: node set {name!r} is unknown; allowed "
                             f"{sorted(self.node_sets)}")
        nodes = self.node_sets[name]
        if nodes.size == 0:
            raise ValueError(f"{owner}: node set {name!r} names no nodes")
        return nodes

    def where(self, e: int) -> str:
        """' (column i, row j)' of element e in a structured mesh, '' otherwise."""
        if self.shape is None:
            return ""
        nx = self.shape[0]
        return f" (column {e % nx}, row {e // nx})"

    def translated(self, offset) -> QuadMesh:
        """The same mesh moved by ``offset`` [m] (2 values)."""
        return QuadMesh(X=self.X + np.asarray(offset, dtype=np.float64), conn=self.conn,
                        node_sets={k: v for k, v in self.node_sets.items()
                                   if k not in FACES and k != "all"}, shape=self.shape)


def element_areas(X, conn):
    """Reference areas [m2] of the quadrilaterals (shoelace)."""
    x = X[conn, 0]
    y = X[conn, 1]
    return 0.5 * ((x[:, 0] - x[:, 2]) * (y[:, 1] - y[:, 3])
                  + (x[:, 1] - x[:, 3]) * (y[:, 2] - y[:, 0]))


def corner_cross_products(X, conn):
    """(elements x 4) cross products (x_{I+1} - x_I) x (x_{I-1} - x_I) at each corner:
    all positive for a convex counterclockwise quadrilateral."""
    P = X[conn]
    nxt = np.roll(P, -1, axis=1) - P
    prv = np.roll(P, 1, axis=1) - P
    return nxt[..., 0] * prv[..., 1] - nxt[..., 1] * prv[..., 0]


def _box_faces(X, conn):
    """Nodes on the bounding-box lines that lie on the mesh boundary."""
    span = np.ptp(X, axis=0)
    tol = 1e-9 * max(float(span.max()), 1e-300)
    on_boundary = np.zeros(X.shape[0], dtype=bool)
    on_boundary[np.unique(boundary_edges(conn))] = True
    lo, hi = X.min(axis=0), X.max(axis=0)
    out = {}
    for name, axis, value in (("left", 0, lo[0]), ("right", 0, hi[0]),
                              ("bottom", 1, lo[1]), ("top", 1, hi[1])):
        out[name] = np.flatnonzero(on_boundary & (np.abs(X[:, axis] - value) <= tol))
    return out


def rectangle_mesh(origin, size, elements) -> QuadMesh:
    """A structured nx x ny mesh of the rectangle [x0, x0 + w] x [y0, y0 + h].

    origin = (x0, y0) [m], size = (w, h) [m], elements = (nx, ny). Node (i, j) is
    i + (nx + 1) j; element (i, j) is i + nx j with nodes (i, j), (i+1, j), (i+1, j+1),
    (i, j+1) (counterclockwise)."""
    (x0, y0), (w, h) = (tuple(map(float, origin)), tuple(map(float, size)))
    nx, ny = (int(n) for n in elements)
    if not (w > 0.0 and h > 0.0 and np.isfinite(w) and np.isfinite(h)):
        raise ValueError(f"size = {size} m is out of range; allowed two lengths > 0")
    if nx < 1 or ny < 1 or (nx, ny) != tuple(elements):
        raise ValueError(f"elements = {elements} is out of range; allowed two integers >= 1")
    xs = x0 + np.linspace(0.0, w, nx + 1)
    ys = y0 + np.linspace(0.0, h, ny + 1)
    gx, gy = np.meshgrid(xs, ys)
    X = np.column_stack([gx.ravel(), gy.ravel()])
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    n0 = (i + (nx + 1) * j).ravel()
    conn = np.column_stack([n0, n0 + 1, n0 + nx + 2, n0 + nx + 1])
    return QuadMesh(X=X, conn=conn, shape=(nx, ny))


def read_mesh(path) -> QuadMesh:
    """A quadrilateral mesh from a file meshio reads (gmsh .msh, .vtu, .xdmf, ...).

    Only ``quad`` cells become elements (ValueError if there are none or if triangles are
    mixed in); a third coordinate must be 0; clockwise quads are reordered. Node sets:
    meshio ``point_sets``, the nodes of the ``line`` cells of every ``cell_sets`` entry,
    and of every named gmsh physical line (``field_data`` + ``gmsh:physical``)."""
    import meshio

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"mesh file {str(p)!r} not found")
    m = meshio.read(p)
    pts = np.asarray(m.points, dtype=np.float64)
    if pts.shape[1] == 3:
        if np.any(np.abs(pts[:, 2]) > 1e-12 * max(np.ptp(pts[:, :2]), 1e-300)):
            raise ValueError(f"mesh file {p.name}: the z coordinates are not 0; allowed a "
                             "planar mesh in the x-y plane")
        pts = pts[:, :2]
    kinds = [c.type for c in m.cells]
    if "triangle" in kinds:
        raise ValueError(f"mesh file {p.name}: has triangles; the 2D solver takes 4-node "
                         "quadrilaterals only")
    quads = [c.data for c in m.cells if c.type == "quad"]
    if not quads:
        raise ValueError(f"mesh file {p.name}: has no quad cells (found {kinds})")
    conn = np.concatenate(quads).astype(np.int64)
    flip = element_areas(pts, conn) < 0.0
    conn[flip] = conn[flip][:, ::-1]
    used = np.unique(conn)
    remap = -np.ones(pts.shape[0], dtype=np.int64)
    remap[used] = np.arange(used.size)
    sets = {}
    for name, idx in getattr(m, "point_sets", {}).items():
        idx = remap[np.asarray(idx, dtype=np.int64)]
        sets[name] = idx[idx >= 0]
    for name, blocks in getattr(m, "cell_sets", {}).items():
        nodes = []
        for cb, sel in zip(m.cells, blocks, strict=False):
            if cb.type == "line" and sel is not None and len(sel):
                nodes.append(cb.data[np.asarray(sel, dtype=np.int64)].ravel())
        if nodes:
            idx = remap[np.concatenate(nodes)]
            sets[name] = idx[idx >= 0]
    physical = m.cell_data.get("gmsh:physical")  # gmsh physical lines with names
    for name, (tag, dim) in getattr(m, "field_data", {}).items():
        if int(dim) != 1 or physical is None or name in sets:
            continue
        nodes = [cb.data[np.asarray(tags) == tag].ravel()
                 for cb, tags in zip(m.cells, physical, strict=True) if cb.type == "line"]
        if nodes:
            idx = remap[np.concatenate(nodes)]
            sets[name] = idx[idx >= 0]
    return QuadMesh(X=pts[used], conn=remap[conn], node_sets=sets)


def boundary_edges(conn) -> np.ndarray:
    """(edges x 2) node pairs of the edges owned by one element only, oriented as in their
    element (counterclockwise: the element lies to the left, the outward normal of edge
    (a, b) is (dy, -dx))."""
    e = np.stack([conn, np.roll(conn, -1, axis=1)], axis=-1).reshape(-1, 2)
    key = np.sort(e, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return e[counts[inv.ravel()] == 1]


def face_edges(mesh: QuadMesh, nodes) -> np.ndarray:
    """Boundary edges with both nodes in ``nodes`` (the segments of a face)."""
    edges = boundary_edges(mesh.conn)
    inside = np.zeros(mesh.nodes, dtype=bool)
    inside[np.asarray(nodes, dtype=np.int64)] = True
    return edges[inside[edges[:, 0]] & inside[edges[:, 1]]]


def tributary_areas(X, edges, nodes, axisymmetric: bool) -> np.ndarray:
    """Area [m2 per unit thickness, or m2 per radian] of the face ``edges`` belonging to
    each of ``nodes``: half of each adjacent edge length (plane strain), or int N_I r ds
    = L (2 r_I + r_J) / 6 (axisymmetric, per radian)."""
    index = {int(n): k for k, n in enumerate(nodes)}
    out = np.zeros(len(nodes))
    for a, b in edges:
        L = float(np.hypot(*(X[b] - X[a])))
        if axisymmetric:
            ra, rb = X[a, 0], X[b, 0]
            wa, wb = L * (2 * ra + rb) / 6.0, L * (ra + 2 * rb) / 6.0
        else:
            wa = wb = 0.5 * L
        if int(a) in index:
            out[index[int(a)]] += wa
        if int(b) in index:
            out[index[int(b)]] += wb
    return out


_GAUSS = np.array([-1.0, 1.0]) / np.sqrt(3.0)


def lumped_masses(X, conn, rho_e, axisymmetric: bool) -> np.ndarray:
    """Row-sum lumped nodal masses [kg per unit thickness, or kg per radian]:
    m_I = sum_e rho_e int N_I (r) dA by 2 x 2 Gauss quadrature (exact for bilinear
    elements)."""
    m = np.zeros(X.shape[0])
    P = X[conn]  # (ne, 4, 2)
    for xi in _GAUSS:
        for eta in _GAUSS:
            N = 0.25 * np.array([(1 - xi) * (1 - eta), (1 + xi) * (1 - eta),
                                 (1 + xi) * (1 + eta), (1 - xi) * (1 + eta)])
            dxi = 0.25 * np.array([-(1 - eta), (1 - eta), (1 + eta), -(1 + eta)])
            deta = 0.25 * np.array([-(1 - xi), -(1 + xi), (1 + xi), (1 - xi)])
            Jxx = P[:, :, 0] @ dxi
            Jxy = P[:, :, 0] @ deta
            Jyx = P[:, :, 1] @ dxi
            Jyy = P[:, :, 1] @ deta
            detJ = Jxx * Jyy - Jxy * Jyx
            w = rho_e * detJ
            if axisymmetric:
                w = w * (P[:, :, 0] @ N)
            np.add.at(m, conn, w[:, None] * N[None, :])
    return m
