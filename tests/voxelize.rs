//! Tetrahedral meshes voxelized from triangle surfaces (TetMesh::from_surface).

use std::collections::HashMap;

use diffipc::Error;
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::intersections::has_intersections;
use diffipc::mesh::{TriangleMesh, read_mesh};
use diffipc::sim::TetMesh;
use nalgebra::Vector3;

fn shared_mesh(name: &str) -> TriangleMesh {
    read_mesh(format!("{}/../shared/data/meshes/{name}", env!("CARGO_MANIFEST_DIR"))).expect("a shared mesh")
}

/// The volume a closed outward surface encloses, by the divergence theorem:
/// $\frac{1}{6} \sum_f f_0 \cdot (f_1 \times f_2)$.
fn enclosed_volume(vertices: &[f64], faces: &[[usize; 3]]) -> f64 {
    let p = |v: usize| Vector3::new(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]);
    faces.iter().map(|f| p(f[0]).dot(&p(f[1]).cross(&p(f[2]))) / 6.0).sum()
}

/// Every tetrahedron positive, the boundary closed (each edge in exactly two boundary faces,
/// used once in each direction), enclosing the mesh's volume, and free of self-intersections.
fn assert_sound(mesh: &TetMesh) {
    assert!(mesh.rest_volumes().iter().all(|&v| v > 0.0));
    let faces = mesh.boundary().faces();
    let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
    for f in faces {
        for k in 0..3 {
            *directed.entry((f[k], f[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "edge {a}-{b} used {count} times in one direction");
        assert_eq!(directed.get(&(b, a)), Some(&1), "edge {a}-{b} is on the boundary of one face only");
    }
    let surface = enclosed_volume(mesh.rest_positions(), faces);
    assert!((surface - mesh.total_rest_volume()).abs() < 1e-9 * mesh.total_rest_volume());
    let collision = mesh.collision_mesh().expect("a collision mesh");
    let vertices = collision.vertices(mesh.rest_positions()).expect("surface vertices");
    assert!(!has_intersections(&collision, &vertices, BroadPhaseMethod::HashGrid).expect("checked"));
}

#[test]
fn the_unit_cube_surface_fills_every_cell() {
    let cube = shared_mesh("cube.ply");
    let mesh = TetMesh::from_surface(&cube.vertices, &cube.faces, 4).expect("a voxelized cube");
    assert_eq!((mesh.num_elements(), mesh.num_vertices()), (6 * 64, 125));
    assert!((mesh.total_rest_volume() - 1.0).abs() < 1e-12);
    assert_sound(&mesh);
    // The same vertices as the structured cube of the same resolution.
    let reference = TetMesh::cube(4, 1.0).expect("a cube");
    let mut ours: Vec<[u64; 3]> =
        mesh.rest_positions().chunks_exact(3).map(|p| [p[0], p[1], p[2]].map(f64::to_bits)).collect();
    let mut theirs: Vec<[u64; 3]> =
        reference.rest_positions().chunks_exact(3).map(|p| [p[0], p[1], p[2]].map(f64::to_bits)).collect();
    ours.sort();
    theirs.sort();
    assert_eq!(ours, theirs);
}

#[test]
fn the_bunny_keeps_its_volume_and_a_closed_boundary_without_intersections() {
    let bunny = shared_mesh("bunny.ply");
    let enclosed = enclosed_volume(&bunny.vertices, &bunny.faces);
    assert!(enclosed > 0.0, "the bunny's faces point outward");
    let mesh = TetMesh::from_surface(&bunny.vertices, &bunny.faces, 12).expect("a voxelized bunny");
    let ratio = mesh.total_rest_volume() / enclosed;
    assert!((ratio - 1.0).abs() < 0.15, "voxel volume / enclosed volume = {ratio}");
    assert_sound(&mesh);
}

#[test]
fn a_small_hole_is_bridged_and_islands_are_dropped() {
    let cube = shared_mesh("cube.ply");
    // Without one triangle the winding number stays above 1/2 at every centre but near it.
    let open: Vec<[usize; 3]> = cube.faces[1..].to_vec();
    let mesh = TetMesh::from_surface(&cube.vertices, &open, 4).expect("an open cube");
    assert_eq!(mesh.num_elements(), 6 * 64);
    // A second, smaller cube far away: only the larger one stays.
    let mut vertices = cube.vertices.clone();
    vertices.extend(cube.vertices.iter().enumerate().map(|(i, &x)| 0.6 * x + if i % 3 == 0 { 3.0 } else { 0.0 }));
    let mut faces = cube.faces.clone();
    faces.extend(cube.faces.iter().map(|f| f.map(|v| v + 8)));
    let mesh = TetMesh::from_surface(&vertices, &faces, 14).expect("two cubes");
    let lo = mesh.rest_positions().chunks_exact(3).map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let hi = mesh.rest_positions().chunks_exact(3).map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    assert!(lo < -0.4 && hi < 0.6, "x in [{lo}, {hi}]: the small cube was dropped");
    assert_sound(&mesh);
}

/// A triangle soup of the unit cube surfaces at integer `cells`: its winding number is 1 at
/// those cells' centres and 0 at the others'.
fn cells_surface(cells: &[[usize; 3]]) -> (Vec<f64>, Vec<[usize; 3]>) {
    let cube = shared_mesh("cube.ply");
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for (c, cell) in cells.iter().enumerate() {
        vertices.extend(cube.vertices.iter().enumerate().map(|(i, &x)| x + 0.5 + cell[i % 3] as f64));
        faces.extend(cube.faces.iter().map(|f| f.map(|v| v + 8 * c)));
    }
    (vertices, faces)
}

#[test]
fn cells_meeting_along_an_edge_or_at_a_corner_only_are_filled_to_a_manifold() {
    // Cells (0,0,0) and (1,1,0) share only an edge, joined through the layer above.
    let edge = [[0, 0, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1]];
    // Cells (1,1,1) and (2,2,2) share only a corner, joined by a path around it.
    let corner = [[1, 1, 1], [1, 1, 0], [2, 1, 0], [3, 1, 0], [3, 2, 0], [3, 2, 1], [3, 2, 2], [2, 2, 2]];
    for (cells, resolution) in [(&edge[..], 2), (&corner[..], 3)] {
        let (vertices, faces) = cells_surface(cells);
        let mesh = TetMesh::from_surface(&vertices, &faces, resolution).expect("a voxelized set of cells");
        assert!(mesh.num_elements() > 6 * cells.len(), "cells were added");
        assert_sound(&mesh);
    }
}

#[test]
fn malformed_surfaces_are_errors_that_say_why() {
    let cube = shared_mesh("cube.ply");
    let (v, f) = (&cube.vertices, &cube.faces);
    assert!(matches!(TetMesh::from_surface(&v[..23], f, 4), Err(Error::Shape { .. })));
    let mut nan = v.clone();
    nan[5] = f64::NAN;
    assert!(matches!(TetMesh::from_surface(&nan, f, 4), Err(Error::NotFinite { index: 5, .. })));
    let mut past = f.clone();
    past[3][1] = 8;
    assert!(matches!(TetMesh::from_surface(v, &past, 4), Err(Error::IndexOutOfRange { index: 3, value: 8, .. })));
    assert!(matches!(TetMesh::from_surface(v, &[], 4), Err(Error::Shape { .. })));
    let zero = TetMesh::from_surface(v, f, 0).expect_err("resolution 0").to_string();
    assert!(zero.contains("resolution"), "{zero}");
    assert!(TetMesh::from_surface(v, f, usize::MAX).is_err());
    let inward: Vec<[usize; 3]> = f.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let message = TetMesh::from_surface(v, &inward, 4).expect_err("inward faces").to_string();
    assert!(message.contains("inward"), "{message}");
    // A single flat triangle encloses nothing.
    let flat = TetMesh::from_surface(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], &[[0, 1, 2]], 4)
        .expect_err("nothing inside")
        .to_string();
    assert!(flat.contains("no cell centre"), "{flat}");
    let point = TetMesh::from_surface(&[1.0; 9], &[[0, 1, 2]], 4).expect_err("a point").to_string();
    assert!(point.contains("single point"), "{point}");
}
