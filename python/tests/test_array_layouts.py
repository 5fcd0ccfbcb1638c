"""Every memory layout of the same numbers gives the same results, bit for bit.

C-ordered float64 positions are read in place (no copy); Fortran order, strided views,
slices, float32 and integer positions are converted once; int32, int64, unsigned and
Fortran-ordered index arrays are converted to the core's indices. The results must not
depend on which path an array took (float32 is compared with the float64 of the same
rounded values).
"""

import numpy as np
import pytest
import scipy.sparse

import diffipc
import diffipc.material
import diffipc.mesh


def layouts(x):
    """The same values as `x` (C float64) in other layouts: Fortran order, a strided view,
    a slice of a larger array, a transposed view, and a read-only array."""
    doubled = np.repeat(x, 2, axis=0)
    wide = np.zeros((len(x) + 3, x.shape[1] + 2))
    wide[2:-1, 1:-1] = x
    readonly = x.copy()
    readonly.flags.writeable = False
    out = {
        "fortran": np.asfortranarray(x),
        "strided rows": doubled[::2],
        "slice": wide[2:-1, 1:-1],
        "transposed": np.ascontiguousarray(x.T).T,
        "readonly": readonly,
        "list": x.tolist(),
    }
    for name, y in out.items():
        assert np.array_equal(np.asarray(y), x), name
    assert not out["fortran"].flags.c_contiguous and not out["strided rows"].flags.c_contiguous
    return out


def same(a, b):
    if scipy.sparse.issparse(a):
        a, b = a.toarray(), b.toarray()
    if isinstance(a, tuple):
        return all(same(p, q) for p, q in zip(a, b))
    return np.array_equal(np.asarray(a), np.asarray(b))


@pytest.fixture(scope="module")
def scene():
    V, F = diffipc.icosphere(2)
    squashed = V.copy()
    squashed[:, 1] *= 0.02
    E = diffipc.edges(F)
    mesh = diffipc.CollisionMesh(V, E, F)
    collisions = diffipc.Collisions()
    collisions.build(mesh, squashed, 0.05)
    assert len(collisions) > 0
    return dict(V=V, F=F, E=E, mesh=mesh, X=squashed, collisions=collisions)


def queries(scene):
    """name -> function of the (N, 3) positions, each a hot path."""
    mesh, collisions = scene["mesh"], scene["collisions"]
    B = diffipc.BarrierPotential(0.05, 10.0)
    friction = diffipc.FrictionCollisions()
    friction.build(mesh, scene["X"], collisions, B, 0.5)
    D = diffipc.FrictionPotential(1e-3)
    rest = scene["V"]

    def build_collisions(x):
        c = diffipc.Collisions()
        c.build(mesh, x, 0.05)
        return c.to_array("fv"), c.to_array("ee"), c.to_array("ev"), c.to_array("vv")

    def build_candidates(x):
        c = diffipc.Candidates()
        c.build(mesh, x, np.add(x, 0.01), inflation_radius=0.01)
        return c.to_array("fv"), c.to_array("ee")

    def build_friction(x):
        f = diffipc.FrictionCollisions()
        f.build(mesh, x, collisions, B, 0.5)
        return f.normal_force_magnitudes

    return {
        "collisions build": build_collisions,
        "candidates build": build_candidates,
        "minimum distance": lambda x: collisions.compute_minimum_distance(mesh, x),
        "barrier value": lambda x: B(collisions, mesh, x),
        "barrier gradient": lambda x: B.gradient(collisions, mesh, x),
        "barrier hessian": lambda x: B.hessian(collisions, mesh, x),
        "friction build": build_friction,
        "friction value": lambda x: D(friction, mesh, (x - scene["X"]) * 1e-2),
        "friction gradient": lambda x: D.gradient(friction, mesh, (x - scene["X"]) * 1e-2),
        "friction hessian": lambda x: D.hessian(friction, mesh, (x - scene["X"]) * 1e-2),
        "friction force": lambda x: D.force(friction, mesh, rest, x - rest, x * 1e-3, B),
        "step size": lambda x: diffipc.compute_collision_free_stepsize(mesh, rest, x),
        "step is free": lambda x: diffipc.is_step_collision_free(mesh, rest, x),
        "has intersections": lambda x: diffipc.has_intersections(mesh, x),
        "mesh vertices": lambda x: mesh.vertices(x),
        "bbox diagonal": lambda x: diffipc.world_bbox_diagonal_length(x),
    }


def test_layouts_give_the_same_results(scene):
    X = scene["X"]
    for name, query in queries(scene).items():
        expected = query(X)
        for layout, Y in layouts(X).items():
            if name == "friction force" and layout == "list":
                continue  # x - rest on a list is not an array operation
            assert same(query(Y), expected), (name, layout)


def test_float32_is_the_float64_of_the_same_values(scene):
    X32 = scene["X"].astype(np.float32)
    X64 = X32.astype(np.float64)
    for name, query in queries(scene).items():
        if name == "friction force":
            continue  # x - rest mixes the dtypes in numpy before diffipc sees them
        assert same(query(X32), query(X64)), name
        assert same(query(np.asfortranarray(X32)), query(X64)), name


def test_index_dtypes_and_orders_give_the_same_mesh(scene):
    V, E, F = scene["V"], scene["E"], scene["F"]
    expected = diffipc.CollisionMesh(V, E, F)
    for dtype in (np.int64, np.int32, np.uint32, np.int16):
        for order in ("C", "F"):
            e, f = np.asarray(E, dtype=dtype, order=order), np.asarray(F, dtype=dtype, order=order)
            assert diffipc.CollisionMesh(V, e, f) == expected, (dtype, order)
            assert diffipc.CollisionMesh(np.asfortranarray(V), e, f) == expected, (dtype, order)
    assert diffipc.CollisionMesh(V, E[::1], np.vstack([F, F])[: len(F)]) == expected
    assert np.array_equal(diffipc.edges(np.asfortranarray(F.astype(np.int32))), diffipc.edges(F))


def test_tetrahedral_mesh_layouts():
    cube = diffipc.mesh.TetrahedralMesh.create_cube(2, 1.0)
    x = cube.vertices * 1.1
    F = cube.compute_deformation_gradient(x)
    material = diffipc.material.StableNeoHookean(1e5, 0.4)
    expected = [material.energy(cube, x), material.gradient(cube, x), material.hessian(cube, x)]
    for layout, y in layouts(x).items():
        assert np.array_equal(cube.compute_deformation_gradient(y), F), layout
        got = [material.energy(cube, y), material.gradient(cube, y), material.hessian(cube, y)]
        assert all(same(g, e) for g, e in zip(got, expected)), layout
    t32 = np.asfortranarray(cube.tetrahedra.astype(np.int32))
    assert diffipc.mesh.TetrahedralMesh(np.asfortranarray(cube.vertices), t32) == cube
