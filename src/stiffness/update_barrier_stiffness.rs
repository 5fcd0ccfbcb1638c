/// The barrier stiffness after one step: doubled (up to `max_barrier_stiffness`) when the
/// minimum distance keeps decreasing while already tiny, unchanged otherwise.
///
/// `prev_min_distance` and `min_distance` are **squared** minimum distances (as
/// `Collisions::compute_minimum_distance` returns them) of the previous and current
/// iterate. With $\epsilon = (\sigma (\ell + d_{min}))^2$, $\sigma$ = `dhat_epsilon_scale`
/// (1e-9 in IPC Toolkit) and $\ell$ = `bbox_diagonal`: if both distances are below
/// $\epsilon$ and the current one is smaller, $\kappa \leftarrow \min(2\kappa, \kappa_{max})$.
pub fn update_barrier_stiffness(
    prev_min_distance: f64,
    min_distance: f64,
    max_barrier_stiffness: f64,
    barrier_stiffness: f64,
    bbox_diagonal: f64,
    dhat_epsilon_scale: f64,
    dmin: f64,
) -> f64 {
    let epsilon = (dhat_epsilon_scale * (bbox_diagonal + dmin)).powi(2);
    if prev_min_distance < epsilon && min_distance < epsilon && min_distance < prev_min_distance {
        (2.0 * barrier_stiffness).min(max_barrier_stiffness)
    } else {
        barrier_stiffness
    }
}
