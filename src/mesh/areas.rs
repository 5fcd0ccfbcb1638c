//! Vertex and edge areas: the collision weights of IPC Toolkit (barycentric by default).
//!
//! Rules (IPC Toolkit 1.6.1's, checked against `ipctk.CollisionMesh` on the shared meshes and
//! on meshes with codimensional and degenerate elements):
//! - 3D, vertex in at least one face: the sum over its faces of area/3 (zero-area faces give 0,
//!   with no fallback to edges); else, vertex in at least one edge: the sum over its edges of
//!   length/2; else (a codimensional point): 1.
//! - 2D: the sum over its edges of length/2, or 1 in no edge (faces play no part).
//! - 3D edge in at least one face: the sum over its faces of area/3; else its length.
//! - 2D edge: its length.

use nalgebra::SVector;

use super::points::point;

fn edge_length<const DIM: usize>(positions: &[f64], edge: [usize; 2]) -> f64 {
    (point::<DIM>(positions, edge[1]) - point::<DIM>(positions, edge[0])).norm()
}

fn triangle_area(positions: &[f64], face: [usize; 3]) -> f64 {
    let a: SVector<f64, 3> = point(positions, face[0]);
    0.5 * (point::<3>(positions, face[1]) - a).cross(&(point::<3>(positions, face[2]) - a)).norm()
}

fn vertex_areas_dim<const DIM: usize>(positions: &[f64], edges: &[[usize; 2]], faces: &[[usize; 3]]) -> Vec<f64> {
    let num_vertices = positions.len() / DIM;
    let mut areas = vec![0.0; num_vertices];
    let mut in_face = vec![false; num_vertices];
    if DIM == 3 {
        for &face in faces {
            let third = triangle_area(positions, face) / 3.0;
            for v in face {
                areas[v] += third;
                in_face[v] = true;
            }
        }
    }
    let mut in_edge = vec![false; num_vertices];
    for &edge in edges {
        if in_face[edge[0]] && in_face[edge[1]] {
            continue;
        }
        let half = edge_length::<DIM>(positions, edge) / 2.0;
        for v in edge {
            if !in_face[v] {
                areas[v] += half;
                in_edge[v] = true;
            }
        }
    }
    for v in 0..num_vertices {
        if !in_face[v] && !in_edge[v] {
            areas[v] = 1.0;
        }
    }
    areas
}

/// The collision weight of each vertex (see the module doc for the rules).
pub(crate) fn vertex_areas(positions: &[f64], dim: usize, edges: &[[usize; 2]], faces: &[[usize; 3]]) -> Vec<f64> {
    match dim {
        2 => vertex_areas_dim::<2>(positions, edges, faces),
        _ => vertex_areas_dim::<3>(positions, edges, faces),
    }
}

/// The collision weight of each edge; `faces_to_edges[f][j]` is the edge of face `f` between
/// its corners `j` and `j + 1`.
pub(crate) fn edge_areas(
    positions: &[f64],
    dim: usize,
    edges: &[[usize; 2]],
    faces: &[[usize; 3]],
    faces_to_edges: &[[usize; 3]],
) -> Vec<f64> {
    let mut areas = vec![0.0; edges.len()];
    let mut in_face = vec![false; edges.len()];
    if dim == 3 {
        for (&face, face_edges) in faces.iter().zip(faces_to_edges) {
            let third = triangle_area(positions, face) / 3.0;
            for &e in face_edges {
                areas[e] += third;
                in_face[e] = true;
            }
        }
    }
    for (e, &edge) in edges.iter().enumerate() {
        if !in_face[e] {
            areas[e] = match dim {
                2 => edge_length::<2>(positions, edge),
                _ => edge_length::<3>(positions, edge),
            };
        }
    }
    areas
}
