//! Half-space obstacles in the solver: the start-state check and the largest safe step.

use crate::mesh::CollisionMesh;

/// The first vertex (and the plane's index) of `mesh` at `vertices` that is not farther than
/// `dmin` above every plane, if any.
pub(crate) fn first_vertex_too_close(mesh: &CollisionMesh, vertices: &[f64], dmin: f64) -> Option<(usize, usize, f64)> {
    let dim = mesh.dim();
    mesh.planes().iter().enumerate().find_map(|(k, plane)| {
        vertices.chunks_exact(dim).enumerate().find_map(|(v, p)| {
            let h = plane.signed_distance(p);
            (h.is_nan() || h <= dmin).then_some((v, k, h))
        })
    })
}

/// The fraction of the gap above `dmin` a step may close at most, as the conservative
/// rescaling of the narrow-phase CCD.
const CONSERVATIVE_RESCALING: f64 = 0.8;

/// The largest $\alpha \in [0, 1]$ such that moving every vertex linearly from `vertices_t0`
/// towards `vertices_t1` keeps it farther than `dmin` above every plane: each vertex that would
/// end within `dmin` may close at most [`CONSERVATIVE_RESCALING`] of its gap above `dmin`.
/// Exact for linear motion (the height is linear in $\alpha$).
pub(crate) fn plane_step_bound(mesh: &CollisionMesh, vertices_t0: &[f64], vertices_t1: &[f64], dmin: f64) -> f64 {
    let dim = mesh.dim();
    let mut alpha: f64 = 1.0;
    for plane in mesh.planes() {
        for (p0, p1) in vertices_t0.chunks_exact(dim).zip(vertices_t1.chunks_exact(dim)) {
            let (h0, h1) = (plane.signed_distance(p0), plane.signed_distance(p1));
            if h1 <= dmin && h1 < h0 {
                alpha = alpha.min(CONSERVATIVE_RESCALING * (h0 - dmin) / (h0 - h1));
            }
        }
    }
    alpha.max(0.0)
}
