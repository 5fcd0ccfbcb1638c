use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix};

use super::PSDProjectionMethod;
use super::symmetric_eigen::map_eigenvalues;

/// The symmetric matrix `a` (lower triangle read) projected onto the positive semi-definite
/// cone: with $a = V \operatorname{diag}(λ) V^T$, returns $V \operatorname{diag}(μ) V^T$ with
/// $μ_i = \max(λ_i, 0)$ for [`PSDProjectionMethod::Clamp`], $|λ_i|$ for
/// [`PSDProjectionMethod::Abs`], and `a` itself for [`PSDProjectionMethod::None`].
///
/// Works for fixed-size and dynamic matrices (code generic over `const N` needs no extra
/// bound); an `a` safely inside the cone is returned exactly.
///
/// ```
/// use diffipc::linalg::{PSDProjectionMethod, project_to_psd};
/// use nalgebra::Matrix2;
/// let a = Matrix2::new(1.0, 2.0, 2.0, 1.0); // eigenvalues 3 and -1
/// let p = project_to_psd(&a, PSDProjectionMethod::Clamp);
/// assert!((p - Matrix2::new(1.5, 1.5, 1.5, 1.5)).amax() < 1e-14);
/// ```
pub fn project_to_psd<R>(a: &OMatrix<f64, R, R>, method: PSDProjectionMethod) -> OMatrix<f64, R, R>
where
    R: Dim,
    DefaultAllocator: Allocator<R, R>,
{
    match method {
        PSDProjectionMethod::None => a.clone(),
        _ => map_eigenvalues(a, |lambda| method.map_eigenvalue(lambda)),
    }
}
