"""2D scenes (macro.plane.scene, macro.plane.build) and the geometry hook of
macro.scene.parse_scene.

Claims: [run] geometry selects the parser (1D scenes parse unchanged, "bar" explicit
too); the packaged 2D scenes parse and build; unknown keys, an unmeshed body, an unknown
face, a boundary with two motions and out-of-range values are errors naming the key; the
canonical TOML reads back to the same scene; a gmsh mesh file with a named physical line
gives a node set that drives the body.
"""

import numpy as np
import pytest

from macro.plane.build import build_plane_simulation
from macro.plane.scene import PlaneScene, plane_scene_to_toml, with_plane_changes
from macro.scene import Scene, packaged_scene_text, parse_scene

SMALL = """
[run]
geometry = "plane_strain"
t_end = 2e-6
output_interval = 1e-6

[[body]]
name = "block"
material = "delrin_steel"
origin = [0.0, 0.0]
size = [0.004, 0.008]
elements = [2, 4]
record = ["pressure", "stress_yy"]

[[boundary]]
nodes = "block.left"
fix = "x"

[[boundary]]
nodes = "block.top"
component = "y"
velocity = -2.0
"""


def test_geometry_selects_the_parser_and_1d_scenes_are_unchanged():
    assert isinstance(parse_scene(packaged_scene_text("paper")), Scene)
    explicit = packaged_scene_text("paper").replace("[run]\n", '[run]\ngeometry = "bar"\n', 1)
    assert parse_scene(explicit).run == parse_scene(packaged_scene_text("paper")).run
    for name in ("paper_quasi3d", "taylor_bar"):
        assert isinstance(parse_scene(packaged_scene_text(name)), PlaneScene)
    with pytest.raises(ValueError, match="geometry = 'sphere'"):
        parse_scene(SMALL.replace("plane_strain", "sphere"))


def test_small_scene_builds_and_runs():
    scene = parse_scene(SMALL)
    sim, info = build_plane_simulation(scene)
    sim.run(2e-6, 1e-6)
    assert sim.field(0, "stress_yy").min() < 0.0
    assert info["pistons"]["block.top.y"]["fit"] == "velocity"


@pytest.mark.parametrize("edit, message", [
    (("[run]\n", "[run]\nfoo = 1\n"), "unknown key 'foo'"),
    (('name = "block"\n', 'name = "block"\ncolour = 3\n'), "unknown key 'colour'"),
    (("elements = [2, 4]\n", ""), "is not meshed"),
    (('nodes = "block.left"', 'nodes = "block.front"'), "node set 'front' is unknown"),
    (('nodes = "block.left"', 'nodes = "slab.left"'), "names no body"),
    (("velocity = -2.0", "velocity = -2.0\ndisplacement = {table = [[0, 0], [1, 1]]}"),
     "exactly one of velocity, displacement"),
    (("size = [0.004, 0.008]", "size = [0.004, -0.008]"), "out of range"),
    (('material = "delrin_steel"', 'material = "delrin_steel"\nrve = "ch"'),
     "applies only to porous"),
    (("fix = \"x\"", "fix = \"z\""), "fix = 'z'"),
])
def test_bad_scenes_are_refused_naming_the_key(edit, message):
    with pytest.raises(ValueError, match=message):
        parse_scene(SMALL.replace(*edit, 1))


def test_canonical_text_reads_back_to_the_same_scene():
    for text in (SMALL, packaged_scene_text("paper_quasi3d"), packaged_scene_text("taylor_bar")):
        scene = parse_scene(text)
        again = parse_scene(plane_scene_to_toml(scene))
        assert again.data == scene.data


def test_rve_change_applies_to_porous_bodies_only():
    scene = parse_scene(packaged_scene_text("paper_quasi3d"))
    assert with_plane_changes(scene, rve="ch_full").body("specimen")["rve"] == "ch_full"
    with pytest.raises(ValueError, match="porous"):
        with_plane_changes(parse_scene(SMALL), rve="ch")


def test_a_gmsh_mesh_file_with_a_named_line_drives_the_body(tmp_path):
    import meshio

    from macro.plane.mesh import face_edges, rectangle_mesh

    m = rectangle_mesh((0, 0), (0.004, 0.008), (2, 4))
    lid = face_edges(m, m.node_sets["top"])
    mesh = meshio.Mesh(np.column_stack([m.X, np.zeros(m.nodes)]),
                       [meshio.CellBlock("quad", m.conn), meshio.CellBlock("line", lid)],
                       cell_data={"gmsh:physical": [np.full(m.elements, 1),
                                                    np.full(len(lid), 2)],
                                  "gmsh:geometrical": [np.full(m.elements, 1),
                                                       np.full(len(lid), 2)]},
                       field_data={"part": np.array([1, 2]), "lid": np.array([2, 1])})
    path = tmp_path / "block.msh"
    mesh.write(path, file_format="gmsh22", binary=False)
    text = SMALL.replace('origin = [0.0, 0.0]\nsize = [0.004, 0.008]\nelements = [2, 4]',
                         f'mesh = "{path}"').replace('nodes = "block.top"',
                                                     'nodes = "block.lid"')
    sim, _ = build_plane_simulation(parse_scene(text))
    assert sim.nodes_of("block.lid").size == 3
    sim.run(2e-6, 1e-6)
    assert sim.field(0, "stress_yy").min() < 0.0
