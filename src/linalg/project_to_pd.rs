use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix};

use super::symmetric_eigen::map_eigenvalues;

/// The symmetric matrix `a` (lower triangle read) made positive definite: with
/// $a = V \operatorname{diag}(λ) V^T$, returns $V \operatorname{diag}(μ) V^T$ with
/// $μ_i = $ `eps` where $λ_i \le 0$ and $μ_i = λ_i$ otherwise.
///
/// This is IPC Toolkit's rule (`project_to_pd`, default `eps = 1e-8`): positive eigenvalues
/// smaller than `eps` are kept. An `a` with no eigenvalue `<= 0` is returned exactly.
pub fn project_to_pd<R>(a: &OMatrix<f64, R, R>, eps: f64) -> OMatrix<f64, R, R>
where
    R: Dim,
    DefaultAllocator: Allocator<R, R>,
{
    map_eigenvalues(a, |lambda| if lambda <= 0.0 { eps } else { lambda })
}
