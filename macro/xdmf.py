"""XDMF sidecars of result files: ``run.h5`` -> ``run.xdmf``, a time series that ParaView,
VisIt and meshio (``meshio.xdmf.TimeSeriesReader``) open.

No data is copied: the XDMF (XML) names datasets of the HDF5 file, and what it needs per
frame that the result file does not hold as whole datasets (the positions of all bodies
at frame k as one array, a field of every body at frame k) is added to the result file as
HDF5 *virtual datasets* (group ``/xdmf``) that map slices of the frame datasets (h5py
``VirtualLayout``; source file "." so the result file can be moved). One uniform grid per
frame, all bodies in it:

- 2D files (``macro.plane.results``): Quadrilateral topology, XYZ geometry (z = 0), node
  ``velocity`` (3 components, z = 0), element fields (NaN in bodies that do not record one);
- 1D files (``macro.results``): Polyline topology (two-node elements), XYZ geometry
  (x along the bar, y = z = 0), node ``velocity``, element fields.

``write_xdmf(h5_path)`` writes both the virtual datasets and the XML; call it once the
result file is closed (complete, failed or interrupted: it describes the frames there are).
"""

from __future__ import annotations

import json
from pathlib import Path
from xml.etree import ElementTree as ET

import h5py
import numpy as np

__all__ = ["write_xdmf"]


def _vds(f, name, shape, parts, fill=np.nan):
    """Virtual dataset ``name`` of ``shape`` from parts [(dest index tuple, source
    dataset, source selection)] (replaced if it exists)."""
    if name in f:
        del f[name]
    lay = h5py.VirtualLayout(shape=shape, dtype="f8")
    for dest, src, sel in parts:
        lay[dest] = h5py.VirtualSource(src)[sel]
    f.create_virtual_dataset(name, lay, fillvalue=fill)


def _item(parent, h5name, path, dims, number="Float"):
    it = ET.SubElement(parent, "DataItem", Dimensions=" ".join(map(str, dims)),
                       NumberType=number, Precision="8", Format="HDF")
    it.text = f"{h5name}:{path}"
    return it


def _bodies(f):
    order = json.loads(f["bodies"].attrs.get("order", "[]")) or sorted(f["bodies"])
    return [f["bodies"][n] for n in order]


def _layout_2d(f):
    """(node offsets, element offsets, connectivity, field names, frames) of a 2D file."""
    bodies = _bodies(f)
    noff = np.cumsum([0] + [g["X"].shape[0] for g in bodies])
    conn = np.concatenate([g["connectivity"][()] + noff[k] for k, g in enumerate(bodies)])
    eoff = np.cumsum([0] + [g["connectivity"].shape[0] for g in bodies])
    return bodies, noff, eoff, conn


def _layout_1d(f):
    bodies = _bodies(f)
    noff = np.cumsum([0] + [g["X"].shape[0] for g in bodies])
    conn = np.concatenate([np.column_stack([np.arange(g["X"].shape[0] - 1),
                                            np.arange(1, g["X"].shape[0])]) + noff[k]
                           for k, g in enumerate(bodies)])
    eoff = np.cumsum([0] + [g["X"].shape[0] - 1 for g in bodies])
    return bodies, noff, eoff, conn


def write_xdmf(h5_path, xdmf_path=None) -> str:
    """Add the ``/xdmf`` virtual datasets to the result file ``h5_path`` (1D or 2D) and
    write the XDMF beside it (default: the same name with ``.xdmf``); returns its path."""
    h5_path = Path(h5_path)
    xdmf_path = Path(xdmf_path) if xdmf_path else h5_path.with_suffix(".xdmf")
    with h5py.File(h5_path, "a") as f:
        plane = "geometry" in f.attrs
        bodies, noff, eoff, conn = (_layout_2d if plane else _layout_1d)(f)
        n, ne = int(noff[-1]), int(eoff[-1])
        frames = int(f["time"].shape[0])
        skip = {"X", "x", "v", "connectivity"}
        fields = sorted({k for g in bodies for k in g if k not in skip})
        if "xdmf" in f:
            del f["xdmf"]
        f.create_dataset("xdmf/topology", data=conn.astype(np.int64))
        for k in range(frames):
            geo, vel = [], []
            for j, g in enumerate(bodies):
                sl = slice(int(noff[j]), int(noff[j + 1]))
                if plane:
                    geo.append(((sl, slice(0, 2)), g["x"], np.s_[k, :, :]))
                    vel.append(((sl, slice(0, 2)), g["v"], np.s_[k, :, :]))
                else:
                    geo.append(((sl, 0), g["x"], np.s_[k, :]))
                    vel.append(((sl, 0), g["v"], np.s_[k, :]))
            _vds(f, f"xdmf/geometry/{k}", (n, 3), geo, fill=0.0)
            _vds(f, f"xdmf/velocity/{k}", (n, 3), vel, fill=0.0)
            for name in fields:
                parts = [((slice(int(eoff[j]), int(eoff[j + 1])),), g[name], np.s_[k, :])
                         for j, g in enumerate(bodies) if name in g]
                _vds(f, f"xdmf/{name}/{k}", (ne,), parts)
        times = f["time"][()]
    root = ET.Element("Xdmf", Version="3.0")
    domain = ET.SubElement(root, "Domain")
    series = ET.SubElement(domain, "Grid", Name="run", GridType="Collection",
                           CollectionType="Temporal")
    h5name = h5_path.name
    for k in range(frames):
        grid = ET.SubElement(series, "Grid", Name=f"frame{k}", GridType="Uniform")
        ET.SubElement(grid, "Time", Value=repr(float(times[k])))
        topo = ET.SubElement(grid, "Topology",
                             TopologyType="Quadrilateral" if plane else "Polyline",
                             NumberOfElements=str(ne), NodesPerElement="4" if plane else "2")
        _item(topo, h5name, "/xdmf/topology", conn.shape, "Int")
        geom = ET.SubElement(grid, "Geometry", GeometryType="XYZ")
        _item(geom, h5name, f"/xdmf/geometry/{k}", (n, 3))
        att = ET.SubElement(grid, "Attribute", Name="velocity", AttributeType="Vector",
                            Center="Node")
        _item(att, h5name, f"/xdmf/velocity/{k}", (n, 3))
        for name in fields:
            att = ET.SubElement(grid, "Attribute", Name=name, AttributeType="Scalar",
                                Center="Cell")
            _item(att, h5name, f"/xdmf/{name}/{k}", (ne,))
    ET.indent(root)
    xdmf_path.write_text('<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode")
                         + "\n")
    return str(xdmf_path)
