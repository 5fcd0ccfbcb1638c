"""Collision meshes and edges, equal to IPC Toolkit 1.6.1's; bad input raises ValueError."""

import pathlib
import pickle

import numpy as np
import pytest

import diffipc

ipctk = pytest.importorskip("ipctk")
meshio = pytest.importorskip("meshio")

DATA = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"
SURFACES = ["bunny.ply", "cube.ply", "two-cubes-close.ply", "thick-cloth/t0.ply"]


def load(name):
    m = meshio.read(DATA / name)
    return np.asarray(m.points, dtype=float), np.asarray(m.cells_dict["triangle"])


@pytest.mark.parametrize("name", SURFACES)
def test_mesh_matches_ipctk(name):
    V, F = load(name)
    E = ipctk.edges(F)
    assert np.array_equal(diffipc.edges(F), E)
    ours, theirs = diffipc.CollisionMesh(V, E, F), ipctk.CollisionMesh(V, E, F)
    assert ours.num_vertices == theirs.num_vertices and ours.dim == theirs.dim
    assert np.array_equal(ours.edges, theirs.edges) and np.array_equal(ours.faces, theirs.faces)
    assert np.array_equal(ours.rest_positions, theirs.rest_positions)
    assert np.allclose(ours.vertex_areas, theirs.vertex_areas, rtol=1e-12, atol=0)
    assert np.allclose(ours.edge_areas, theirs.edge_areas, rtol=1e-12, atol=0)
    assert np.array_equal(ours.codim_vertices, theirs.codim_vertices)
    assert np.array_equal(ours.codim_edges, theirs.codim_edges)
    assert np.array_equal(ours.faces_to_edges, theirs.faces_to_edges)
    assert diffipc.world_bbox_diagonal_length(V) == pytest.approx(ipctk.world_bbox_diagonal_length(V), rel=1e-14)


def test_read_mesh_equals_meshio():
    V, F = load("bunny.ply")
    ours_v, ours_f = diffipc.read_mesh(DATA / "bunny.ply")
    assert np.array_equal(ours_v, V) and np.array_equal(ours_f, F)


def test_read_mesh_errors_name_the_problem(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.ply"):
        diffipc.read_mesh(tmp_path / "missing.ply")
    (tmp_path / "folder.ply").mkdir()
    with pytest.raises(OSError):
        diffipc.read_mesh(tmp_path / "folder.ply")  # a directory, not a file
    bad = tmp_path / "extra.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                   "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 2\n")
    with pytest.raises(ValueError, match="face 0: its line has more values"):
        diffipc.read_mesh(bad)
    # Files a Windows tool wrote with a byte order mark, or an old Mac tool with \r line ends.
    cube_v, cube_f = diffipc.read_mesh(DATA / "cube.ply")
    obj = "".join(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in cube_v)
    obj += "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in cube_f)
    for name, text in [("bom.obj", "\ufeff" + obj), ("cr.obj", obj.replace("\n", "\r"))]:
        (tmp_path / name).write_bytes(text.encode())
        v, f = diffipc.read_mesh(tmp_path / name)
        assert np.array_equal(v, cube_v) and np.array_equal(f, cube_f), name


def test_boolean_complex_and_wrapped_inputs_are_refused():
    V, F = load("cube.ply")
    E = diffipc.edges(F)
    for bad, what in [(V > 0, "boolean"), (V + 0j, "complex")]:
        with pytest.raises(ValueError, match=f"rest_positions: expected real coordinates, got a {what} array"):
            diffipc.CollisionMesh(bad, E, F)
    # uint64 indices of 2^63 and more are out of range, not wrapped to negative numbers.
    huge = F.astype(np.uint64)
    huge[0, 0] = 2**64 - 1
    with pytest.raises(ValueError, match="18446744073709551615"):
        diffipc.CollisionMesh(V, E, huge)


def test_full_mesh_map_matches_ipctk():
    V, F = load("two-cubes-close.ply")
    E = ipctk.edges(F)
    ours = diffipc.CollisionMesh.build_from_full_mesh(V, E, F)
    theirs = ipctk.CollisionMesh.build_from_full_mesh(V, E, F)
    assert ours.num_vertices == theirs.num_vertices and ours.full_num_vertices == theirs.full_num_vertices
    assert np.array_equal(ours.rest_positions, theirs.rest_positions)
    assert np.array_equal(ours.vertices(V + 1.0), theirs.vertices(V + 1.0))


def test_array_flavours_are_accepted():
    V, F = load("cube.ply")
    E = diffipc.edges(F)
    reference = diffipc.CollisionMesh(V, E, F)
    for v, e, f in [(np.asfortranarray(V), E.astype(np.int32), F.astype(np.int32)),
                    (V.astype(np.float32).astype(float), np.asfortranarray(E), F.astype(np.uint32)),
                    (np.hstack([V, V])[:, :3], E[:, ::-1][:, ::-1], F.tolist())]:
        mesh = diffipc.CollisionMesh(v, e, f)
        assert np.array_equal(mesh.edges, reference.edges) and np.array_equal(mesh.rest_positions, reference.rest_positions)


def test_mesh_pickles_and_reprs():
    V, F = load("cube.ply")
    mesh = diffipc.CollisionMesh(V, diffipc.edges(F), F)
    back = pickle.loads(pickle.dumps(mesh))
    assert np.array_equal(back.rest_positions, mesh.rest_positions) and np.array_equal(back.faces, mesh.faces)
    assert "num_vertices=8" in repr(mesh)


@pytest.mark.parametrize("bad_faces,message", [
    (np.array([[0, 1, -1]]), "faces.*>= 0"),
    (np.array([[0, 1, 99]]), "faces"),
    (np.array([[0, 1]]), "faces.*shape"),
    (np.array([[0.0, 1.0, 2.0]]), "faces.*integer"),
])
def test_bad_faces_raise(bad_faces, message):
    V, _ = load("cube.ply")
    with pytest.raises(ValueError, match=message):
        diffipc.CollisionMesh(V, np.array([[0, 1], [1, 2], [0, 2]]), bad_faces)


def test_bad_positions_raise():
    V, F = load("cube.ply")
    E = diffipc.edges(F)
    bad = V.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="rest_positions.*finite"):
        diffipc.CollisionMesh(bad, E, F)
    bad[3, 1] = np.inf
    with pytest.raises(ValueError, match="rest_positions"):
        diffipc.CollisionMesh(bad, E, F)
    with pytest.raises(ValueError, match="rest_positions.*shape"):
        diffipc.CollisionMesh(np.zeros((8, 4)), E, F)
    with pytest.raises(ValueError, match="rest_positions"):
        diffipc.CollisionMesh(np.zeros(8), E, F)
    with pytest.raises(ValueError, match="edges"):
        diffipc.CollisionMesh(V, np.array([[0, 8]]), None)
