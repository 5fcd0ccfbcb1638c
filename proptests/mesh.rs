//! Mesh files and connectivity under arbitrary input: errors, never panics.

use std::collections::BTreeSet;

use diffipc::mesh::{self, CollisionMesh, io};
use proptest::prelude::*;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(default)
}

fn cube_bytes() -> Vec<u8> {
    std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/meshes/cube.ply")).expect("shared data")
}

const ASCII_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
                         element face 2\nproperty list uchar int vertex_indices\nelement note 1\nproperty list uchar uchar text\n\
                         end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n2 7 7\n";

const OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 -1\nf 1 2 3 -2\n";

/// Overwrites bytes at chosen positions and optionally cuts the tail.
fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], cut: Option<usize>) -> Vec<u8> {
    for &(position, value) in edits {
        let n = bytes.len();
        bytes[position % n] = value;
    }
    if let Some(cut) = cut {
        bytes.truncate(cut % (bytes.len() + 1));
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn mutated_binary_ply_is_read_or_rejected_without_panicking(
        edits in prop::collection::vec((any::<usize>(), any::<u8>()), 0..6), cut in prop::option::of(any::<usize>())
    ) {
        let _ = io::parse_ply(&mutate(cube_bytes(), &edits, cut));
    }

    #[test]
    fn mutated_ascii_ply_and_obj_are_read_or_rejected_without_panicking(
        edits in prop::collection::vec((any::<usize>(), prop::sample::select(b" \n-019/.xe".to_vec())), 0..6),
        cut in prop::option::of(any::<usize>())
    ) {
        if let Ok(mesh) = io::parse_ply(&mutate(ASCII_PLY.as_bytes().to_vec(), &edits, cut)) {
            prop_assert!(mesh.faces.iter().flatten().all(|&v| v < mesh.num_vertices()));
        }
        let obj = mutate(OBJ.as_bytes().to_vec(), &edits, cut);
        if let Ok(mesh) = io::parse_obj(&String::from_utf8_lossy(&obj)) {
            prop_assert!(mesh.faces.iter().flatten().all(|&v| v < mesh.num_vertices()));
        }
    }

    #[test]
    fn edges_are_the_unique_face_edges_sorted_by_larger_then_smaller_index(
        faces in prop::collection::vec(prop::array::uniform3(0usize..40), 0..80)
    ) {
        let expected: BTreeSet<(usize, usize)> = faces
            .iter()
            .flat_map(|f| [(f[0], f[1]), (f[1], f[2]), (f[2], f[0])])
            .filter(|(a, b)| a != b)
            .map(|(a, b)| (a.max(b), a.min(b)))
            .collect();
        let edges = mesh::edges(&faces);
        prop_assert_eq!(edges, expected.into_iter().map(|(max, min)| [min, max]).collect::<Vec<_>>());
    }

    #[test]
    fn collision_meshes_from_arbitrary_indices_are_built_or_rejected(
        num_vertices in 0usize..12,
        faces in prop::collection::vec(prop::array::uniform3(0usize..14), 0..10),
        extra_edges in prop::collection::vec(prop::array::uniform2(0usize..14), 0..5),
    ) {
        let positions: Vec<f64> = (0..3 * num_vertices).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut edges = mesh::edges(&faces);
        edges.extend(extra_edges.iter().copied());
        let in_range = edges.iter().flatten().chain(faces.iter().flatten()).all(|&v| v < num_vertices);
        let distinct = edges.iter().all(|e| e[0] != e[1]) && faces.iter().all(|f| f[0] != f[1] && f[1] != f[2] && f[2] != f[0]);
        let valid = in_range && distinct;
        match CollisionMesh::new(positions, 3, edges, faces) {
            Ok(mesh) => {
                prop_assert!(valid);
                prop_assert!(mesh.vertex_areas().iter().chain(mesh.edge_areas()).all(|a| a.is_finite() && *a >= 0.0));
            }
            Err(error) => prop_assert!(!valid, "{error}"),
        }
    }
}
