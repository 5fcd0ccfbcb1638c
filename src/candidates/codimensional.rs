//! Codimensional vertices and edges: those on no edge or face, and edges on no face.

use rayon::prelude::*;

/// The vertices (ascending) that are on no edge and no face.
pub(crate) fn codimensional_vertices(num_vertices: usize, edges: &[[usize; 2]], faces: &[[usize; 3]]) -> Vec<usize> {
    let mut used = vec![false; num_vertices];
    for &vertex in edges.iter().flatten().chain(faces.iter().flatten()) {
        used[vertex] = true;
    }
    (0..num_vertices).filter(|&vertex| !used[vertex]).collect()
}

/// The edges (ascending rows) that are a side of no face.
///
/// Faces are listed per vertex (a counting sort, linear time), then each edge scans the few
/// faces around its first vertex for its second.
pub(crate) fn codimensional_edges(num_vertices: usize, edges: &[[usize; 2]], faces: &[[usize; 3]]) -> Vec<usize> {
    if faces.is_empty() {
        return (0..edges.len()).collect();
    }
    let mut starts = vec![0_usize; num_vertices + 1];
    for &vertex in faces.iter().flatten() {
        starts[vertex + 1] += 1;
    }
    for v in 1..starts.len() {
        starts[v] += starts[v - 1];
    }
    let mut cursor = starts.clone();
    let mut faces_of_vertex = vec![0_usize; starts[num_vertices]];
    for (face_id, face) in faces.iter().enumerate() {
        for &vertex in face {
            faces_of_vertex[cursor[vertex]] = face_id;
            cursor[vertex] += 1;
        }
    }
    (0..edges.len())
        .into_par_iter()
        .filter(|&edge_id| {
            let [a, b] = edges[edge_id];
            !faces_of_vertex[starts[a]..starts[a + 1]].iter().any(|&face_id| a != b && faces[face_id].contains(&b))
        })
        .collect()
}
