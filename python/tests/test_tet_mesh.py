"""diffipc.mesh.TetrahedralMesh and diffipc.material: geometry, files and derivatives."""

import pathlib

import meshio
import numpy as np
import pytest
import scipy.sparse

import diffipc
from diffipc.material import FixedCorotated, Material, NeoHookean, StableNeoHookean
from diffipc.mesh import TetrahedralMesh

MODELS = [NeoHookean, StableNeoHookean, FixedCorotated]


def single_tet():
    vertices = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    return TetrahedralMesh(vertices, np.array([[0, 1, 2, 3]], dtype=np.int32))


@pytest.mark.parametrize("resolution,size", [(1, 1.0), (3, 0.7), (4, 2.5)])
def test_cube_fills_its_volume_and_counts(resolution, size):
    mesh = TetrahedralMesh.create_cube(resolution, size)
    r = resolution
    assert mesh.num_vertices == (r + 1) ** 3
    assert mesh.num_elements == 6 * r**3
    assert mesh.total_rest_volume == pytest.approx(size**3, rel=1e-13)
    assert mesh.rest_volume.sum() == pytest.approx(size**3, rel=1e-13)
    assert (mesh.rest_volumes > 0).all()
    # Boundary: 12 r^2 triangles, 6 r^2 + 2 vertices (a triangulated sphere: V - E + F = 2).
    assert mesh.boundary_faces.shape == (12 * r**2, 3)
    assert len(mesh.boundary_vertices) == (r + 1) ** 3 - max(r - 1, 0) ** 3
    v, e, f = len(mesh.boundary_vertices), len(mesh.boundary_edges), len(mesh.boundary_faces)
    assert v - e + f == 2
    assert np.abs(mesh.vertices).max() == pytest.approx(size / 2)


def test_boundary_is_outward_and_maps_to_the_collision_mesh():
    mesh = TetrahedralMesh.create_box([2, 3, 1], [1.0, 2.0, 0.5])
    x = mesh.vertices
    f = mesh.boundary_faces
    # Outward orientation: the divergence theorem gives the volume, sum (c . n) / 3.
    n = np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]]) / 2
    c = x[f].mean(axis=1)
    assert (c * n).sum() / 3 == pytest.approx(1.0, rel=1e-12)
    cm = mesh.collision_mesh()
    assert isinstance(cm, diffipc.CollisionMesh)
    assert cm.num_vertices == len(mesh.boundary_vertices)
    np.testing.assert_array_equal(cm.vertices(x), x[mesh.boundary_vertices])
    np.testing.assert_array_equal(mesh.boundary_vertices[mesh.surface_faces], f)
    ids = mesh.surface_vertex_ids
    assert (ids[mesh.boundary_vertices] == np.arange(len(mesh.boundary_vertices))).all()
    assert (ids >= -1).all() and (ids == -1).sum() == mesh.num_vertices - cm.num_vertices


def test_beam_and_masses():
    mesh = TetrahedralMesh.create_beam(6, 2, 3.0, 0.2)
    assert mesh.total_rest_volume == pytest.approx(3.0 * 0.04, rel=1e-12)
    assert mesh.vertices[:, 0].min() == 0.0 and mesh.vertices[:, 0].max() == pytest.approx(3.0)
    masses = mesh.lumped_masses(1000.0)
    assert masses.shape == (mesh.num_vertices,)
    assert masses.sum() == pytest.approx(1000.0 * 0.12, rel=1e-12)
    per_element = mesh.lumped_masses(np.full(mesh.num_elements, 500.0))
    np.testing.assert_allclose(per_element, masses / 2, rtol=1e-14)


def test_rest_shapes_and_inverses():
    mesh = TetrahedralMesh.create_cube(2, 1.0)
    x, t = mesh.vertices, mesh.tetrahedra
    dm = np.stack([x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]], x[t[:, 3]] - x[t[:, 0]]], axis=-1)
    np.testing.assert_allclose(mesh.Dm, dm, atol=1e-15)
    np.testing.assert_allclose(mesh.rest_shape_matrices @ mesh.Dm_inv, np.broadcast_to(np.eye(3), dm.shape), atol=1e-13)
    np.testing.assert_allclose(mesh.rest_volumes, np.linalg.det(dm) / 6, rtol=1e-13)


def test_deformation_gradient_of_an_affine_map(rng):
    mesh = TetrahedralMesh.create_cube(2, 1.0)
    a = rng.normal(size=(3, 3)) + 2 * np.eye(3)
    b = rng.normal(size=3)
    x = mesh.vertices @ a.T + b
    f = mesh.compute_deformation_gradient(x)
    assert f.shape == (mesh.num_elements, 3, 3)
    np.testing.assert_allclose(f, np.broadcast_to(a, f.shape), atol=1e-13)
    # Fortran-ordered and int input work the same.
    np.testing.assert_allclose(mesh.compute_deformation_gradient(np.asfortranarray(x)), f, atol=0)


def test_msh_and_meshio_round_trips(tmp_path):
    mesh = TetrahedralMesh.create_box([2, 1, 3], [1.0, 0.5, 1.5])
    for version in ["2.2", "4.1"]:
        path = tmp_path / f"box{version}.msh"
        mesh.write_msh(path, version=version)
        back = TetrahedralMesh.from_msh(path)
        np.testing.assert_array_equal(back.vertices, mesh.vertices)
        np.testing.assert_array_equal(back.tetrahedra, mesh.tetrahedra)
        # meshio reads what we write.
        read = meshio.read(path)
        np.testing.assert_array_equal(read.cells_dict["tetra"], mesh.tetrahedra)
    m = mesh.to_meshio()
    vtu = tmp_path / "box.vtu"
    meshio.write(vtu, m)
    for back in [TetrahedralMesh.from_file(vtu), diffipc.mesh.read(vtu), diffipc.mesh.from_meshio(meshio.read(vtu))]:
        np.testing.assert_allclose(back.vertices, mesh.vertices, atol=0)
        np.testing.assert_array_equal(back.tetrahedra, mesh.tetrahedra)
    with pytest.raises(ValueError, match="tetra"):
        TetrahedralMesh.from_meshio(meshio.Mesh(mesh.vertices, [("triangle", mesh.boundary_faces)]))


def test_bad_meshes_raise_naming_the_argument():
    x = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="inverted"):
        TetrahedralMesh(x, [[0, 2, 1, 3]])
    with pytest.raises(ValueError, match="degenerate"):
        TetrahedralMesh(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]), [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match="tetrahedra"):
        TetrahedralMesh(x, [[0, 1, 2, 4]])
    with pytest.raises(ValueError, match="tetrahedra"):
        TetrahedralMesh(x, [[0, 1, 2]])
    with pytest.raises(ValueError, match="vertices"):
        TetrahedralMesh(x[:, :2], [[0, 1, 2, 3]])
    bad = x.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="vertices"):
        TetrahedralMesh(bad, [[0, 1, 2, 3]])
    with pytest.raises(ValueError, match="resolution"):
        TetrahedralMesh.create_cube(0, 1.0)
    with pytest.raises(ValueError):
        TetrahedralMesh.create_cube(2, -1.0)
    mesh = single_tet()
    with pytest.raises(ValueError, match="current_vertices"):
        mesh.compute_deformation_gradient(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="density"):
        mesh.lumped_masses(-1.0)
    with pytest.raises(OSError):
        TetrahedralMesh.from_msh("/nonexistent/file.msh")


def test_repr():
    assert "num_elements=48" in repr(TetrahedralMesh.create_cube(2, 1.0))
    assert repr(StableNeoHookean(1e5, 0.3)) == "StableNeoHookean(youngs_modulus=100000.0, poissons_ratio=0.3)"
    assert "model=\"FixedCorotated\"" in repr(Material("FixedCorotated", 1e5, 0.3))


# ---- materials ----

def deformed(mesh, rng, scale=0.05):
    return mesh.vertices + scale * rng.normal(size=mesh.vertices.shape)


def test_lame_parameters_and_torch_diffsim_names():
    m = NeoHookean(youngs_modulus=1e6, poissons_ratio=0.45)
    assert m.E == m.youngs_modulus == 1e6 and m.nu == m.poissons_ratio == 0.45
    assert m.mu == pytest.approx(1e6 / 2.9) and m.lam == pytest.approx(0.45e6 / (1.45 * 0.1))
    assert m.model_parameters == pytest.approx((m.mu, m.lam))
    s = StableNeoHookean(1e6, 0.45)
    assert s.model_parameters == pytest.approx((4 / 3 * s.mu, s.lam + 5 / 6 * s.mu))
    assert isinstance(s, Material) and s.model_name == "StableNeoHookean"


@pytest.mark.parametrize("model", MODELS)
def test_rest_state_is_free_and_densities_agree(model, rng):
    material = model(1e5, 0.3)
    mesh = TetrahedralMesh.create_cube(2, 1.0)
    assert material.energy(mesh, mesh.vertices) == pytest.approx(0, abs=1e-9)
    assert np.abs(material.gradient(mesh, mesh.vertices)).max() < 1e-8
    x = deformed(mesh, rng)
    f = mesh.compute_deformation_gradient(x)
    psi = material.energy_density(f)
    assert psi.shape == (mesh.num_elements,)
    assert material.energy(mesh, x) == pytest.approx((psi * mesh.rest_volume).sum(), rel=1e-12)
    assert material.energy_density(f[0]) == pytest.approx(psi[0], rel=1e-14)
    # The element forces are minus the assembled gradient.
    forces = material.compute_elastic_forces(f, mesh.Dm_inv, mesh.rest_volume)
    assembled = np.zeros_like(x)
    np.add.at(assembled, mesh.tetrahedra, forces)
    np.testing.assert_allclose(assembled.ravel(), -material.gradient(mesh, x), atol=1e-9 * np.abs(forces).max())


def central_gradient(f, x, h):
    g = np.zeros(x.size)
    for i in range(x.size):
        e = np.zeros(x.size)
        e[i] = h
        g[i] = (f((x.ravel() + e).reshape(x.shape)) - f((x.ravel() - e).reshape(x.shape))) / (2 * h)
    return g


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("near_inversion", [False, True])
def test_gradient_and_hessian_match_finite_differences(model, near_inversion, rng):
    material = model(1e4, 0.35)
    mesh = TetrahedralMesh.create_cube(1, 1.0)
    x = deformed(mesh, rng, 0.05)
    if near_inversion:
        # Squash to 15% height: every det F is small (and stays positive for Neo-Hookean).
        x[:, 2] *= 0.15
    assert (np.linalg.det(mesh.compute_deformation_gradient(x)) > 0).all()
    h = 1e-6
    g = material.gradient(mesh, x)
    fd = central_gradient(lambda y: material.energy(mesh, y), x, h)
    np.testing.assert_allclose(g, fd, rtol=1e-5, atol=1e-5 * np.abs(g).max())
    hess = material.hessian(mesh, x)
    assert isinstance(hess, scipy.sparse.csc_matrix) and hess.shape == (x.size, x.size)
    fd_h = np.column_stack([
        (material.gradient(mesh, (x.ravel() + h * e).reshape(x.shape))
         - material.gradient(mesh, (x.ravel() - h * e).reshape(x.shape))) / (2 * h)
        for e in np.eye(x.size)
    ])
    dense = hess.toarray()
    np.testing.assert_allclose(dense, dense.T, atol=1e-9 * np.abs(dense).max())
    np.testing.assert_allclose(dense, fd_h, rtol=1e-4, atol=1e-5 * np.abs(dense).max())
    # Autodiff gives the same.
    autodiff = model(1e4, 0.35, derivatives=diffipc.Derivatives.AUTODIFF)
    np.testing.assert_allclose(autodiff.gradient(mesh, x), g, rtol=1e-9, atol=1e-9 * np.abs(g).max())
    np.testing.assert_allclose(autodiff.hessian(mesh, x).toarray(), dense, rtol=1e-8, atol=1e-8 * np.abs(dense).max())
    # The projected Hessian is positive semi-definite.
    projected = material.hessian(mesh, x, project_hessian_to_psd=diffipc.PSDProjectionMethod.CLAMP).toarray()
    assert np.linalg.eigvalsh(projected).min() > -1e-8 * np.abs(projected).max()


@pytest.mark.parametrize("model", MODELS)
def test_parameter_derivatives_match_finite_differences(model, rng):
    mesh = TetrahedralMesh.create_cube(1, 1.0)
    x = deformed(mesh, rng, 0.08)
    e0, nu0 = 2e4, 0.3
    d_e, d_nu = model(e0, nu0).parameter_gradient(mesh, x)
    fd_e = (model(e0 * (1 + 1e-6), nu0).energy(mesh, x) - model(e0 * (1 - 1e-6), nu0).energy(mesh, x)) / (2e-6 * e0)
    fd_nu = (model(e0, nu0 + 1e-6).energy(mesh, x) - model(e0, nu0 - 1e-6).energy(mesh, x)) / 2e-6
    assert d_e.shape == (1,) and d_e[0] == pytest.approx(fd_e, rel=1e-6)
    assert d_nu[0] == pytest.approx(fd_nu, rel=1e-5)
    # Per element: one column per element, and the columns sum to the global one.
    n = mesh.num_elements
    per = model(np.full(n, e0), np.full(n, nu0))
    pe, pnu = per.parameter_gradient(mesh, x)
    assert pe.shape == (n,) and pe.sum() == pytest.approx(d_e[0], rel=1e-12)
    je, jnu = model(e0, nu0).gradient_parameter_jacobian(mesh, x)
    assert je.shape == (x.size, 1)
    fd_je = (model(e0 * (1 + 1e-6), nu0).gradient(mesh, x) - model(e0 * (1 - 1e-6), nu0).gradient(mesh, x)) / (2e-6 * e0)
    np.testing.assert_allclose(je.toarray()[:, 0], fd_je, rtol=1e-5, atol=1e-6 * np.abs(fd_je).max())
    pje, _ = per.gradient_parameter_jacobian(mesh, x)
    assert pje.shape == (x.size, n)
    np.testing.assert_allclose(np.asarray(pje.sum(axis=1)).ravel(), je.toarray()[:, 0], atol=1e-12 * np.abs(fd_je).max())
    assert jnu.shape == (x.size, 1)


def test_bad_materials_and_inputs_raise():
    with pytest.raises(ValueError, match="poissons_ratio"):
        StableNeoHookean(1e5, 0.5)
    with pytest.raises(ValueError, match="youngs_modulus"):
        NeoHookean(-1.0, 0.3)
    with pytest.raises(ValueError, match="youngs_modulus"):
        NeoHookean(float("nan"), 0.3)
    with pytest.raises(ValueError, match="element 1"):
        FixedCorotated([1e5, -2.0], 0.3)
    with pytest.raises(ValueError, match="model"):
        Material("Hookean", 1e5, 0.3)
    mesh = single_tet()
    with pytest.raises(ValueError, match="per-element"):
        NeoHookean([1e5, 1e5], 0.3).energy(mesh, mesh.vertices)
    with pytest.raises(ValueError, match="F"):
        NeoHookean().energy_density(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="F"):
        NeoHookean().energy_density(np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="x"):
        NeoHookean().gradient(mesh, np.zeros((5, 3)))
    inverted = mesh.vertices.copy()
    inverted[3, 2] = -1.0
    with pytest.raises(ValueError, match="inverted"):
        NeoHookean().gradient(mesh, inverted)
    assert NeoHookean().energy(mesh, inverted) == np.inf
    # The invertible models are finite there.
    assert np.isfinite(StableNeoHookean().energy(mesh, inverted))
    assert np.isfinite(FixedCorotated().gradient(mesh, inverted)).all()


# ---------------------------------------------------------------- voxelized surfaces

MESHES = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "meshes"


def enclosed_volume(vertices, faces):
    """Divergence theorem: V = sum_f f0 . (f1 x f2) / 6 over an outward closed surface."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0


def test_the_bunny_voxelizes_to_a_sound_mesh_of_its_volume():
    vertices, faces = diffipc.read_mesh(MESHES / "bunny.ply")
    mesh = diffipc.mesh.from_surface(vertices, faces, 12)
    assert isinstance(mesh, TetrahedralMesh)
    assert mesh.tetrahedra.shape == (mesh.num_elements, 4) and mesh.num_elements % 6 == 0
    assert mesh.vertices.shape == (mesh.num_vertices, 3)
    assert (mesh.rest_volumes > 0).all()
    assert mesh.total_rest_volume == pytest.approx(enclosed_volume(vertices, faces), rel=0.15)
    # Every vertex used, all inside the bunny's box up to one cell.
    assert np.array_equal(np.unique(mesh.tetrahedra), np.arange(mesh.num_vertices))
    h = (vertices.max(0) - vertices.min(0)).max() / 12
    assert (mesh.vertices >= vertices.min(0) - h).all() and (mesh.vertices <= vertices.max(0) + h).all()
    # A closed boundary: every undirected edge in exactly two boundary faces.
    f = mesh.boundary_faces
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()
    same = TetrahedralMesh.from_surface(vertices.astype(np.float32).astype(np.float64), faces.astype(np.int32), 12)
    assert same.num_elements == mesh.num_elements


def test_the_unit_cube_voxelizes_to_every_cell():
    vertices, faces = diffipc.read_mesh(MESHES / "cube.ply")
    mesh = TetrahedralMesh.from_surface(vertices, faces, 4)
    assert (mesh.num_vertices, mesh.num_elements) == (125, 6 * 64)
    assert mesh.total_rest_volume == pytest.approx(1.0, abs=1e-12)


def test_malformed_surfaces_raise_naming_the_argument():
    vertices, faces = diffipc.read_mesh(MESHES / "cube.ply")
    nan = vertices.copy()
    nan[2, 1] = np.nan
    cases = [
        ((vertices[:, :2], faces, 4), "vertices"),
        ((nan, faces, 4), "vertices"),
        ((vertices, faces[:, :2], 4), "faces"),
        ((vertices, faces + 1, 4), "faces"),
        ((vertices, -faces, 4), "faces"),
        ((vertices, faces, 0), "resolution"),
        ((vertices, faces, -3), "resolution"),
        ((vertices, faces[:, ::-1], 4), "inward"),
        ((vertices, faces[:0], 4), "faces"),
    ]
    for args, needle in cases:
        with pytest.raises(ValueError, match=needle):
            TetrahedralMesh.from_surface(*args)


@pytest.mark.parametrize("name,binary", [("s.ply", True), ("s.ply", False), ("s.OBJ", True)])
def test_write_surface_round_trips_through_diffipc_and_meshio(tmp_path, name, binary):
    vertices, faces = diffipc.read_mesh(MESHES / "bunny.ply")
    path = tmp_path / name
    diffipc.mesh.write_surface(path, vertices, faces, binary=binary)
    read_vertices, read_faces = diffipc.read_mesh(path)
    assert np.array_equal(read_vertices, vertices) and np.array_equal(read_faces, faces)
    other = meshio.read(path, file_format="obj" if name.endswith("OBJ") else None)
    assert np.array_equal(other.points, vertices)
    assert np.array_equal(other.cells_dict["triangle"], faces)


def test_write_surface_rejects_bad_input(tmp_path):
    vertices, faces = diffipc.read_mesh(MESHES / "cube.ply")
    with pytest.raises(ValueError, match="path"):
        diffipc.mesh.write_surface(tmp_path / "s.stl", vertices, faces)
    with pytest.raises(ValueError, match="faces"):
        diffipc.mesh.write_surface(tmp_path / "s.ply", vertices, faces + 1)
    with pytest.raises(ValueError, match="vertices"):
        diffipc.mesh.write_surface(tmp_path / "s.obj", np.full((8, 3), np.inf), faces)
    with pytest.raises(OSError):
        diffipc.mesh.write_surface(tmp_path / "missing" / "s.ply", vertices, faces)
