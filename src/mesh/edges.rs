//! The unique undirected edges of a triangle mesh.

/// The unique undirected edges of `faces`, each as `[min, max]`, sorted by `(max, min)`.
///
/// The order is IPC Toolkit's (`ipctk.edges`, checked on the shared meshes and on random
/// faces), so edge indices, and with them collision sets, agree with it. Repeated indices in
/// a face (degenerate faces) contribute no self-edge `[i, i]`.
pub fn edges(faces: &[[usize; 3]]) -> Vec<[usize; 2]> {
    let mut edges: Vec<[usize; 2]> = faces
        .iter()
        .flat_map(|f| [[f[0], f[1]], [f[1], f[2]], [f[2], f[0]]])
        .filter(|e| e[0] != e[1])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable_by_key(|e| (e[1], e[0]));
    edges.dedup();
    edges
}
