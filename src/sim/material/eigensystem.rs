//! The eigensystem of an isotropic energy density's Hessian $\partial^2\Psi/\partial F^2$ in
//! closed form, and its projection onto the positive semi-definite cone.
//!
//! For $\Psi(F) = \hat\Psi(\sigma)$ a symmetric function of the signed singular values of
//! $F = U \operatorname{diag}(\sigma) V^T$ ($U$, $V$ rotations; the smallest singular value
//! carries the sign of $J$), the nine eigenvectors of $\partial^2\Psi/\partial F^2$ are
//! $U M V^T$ for (Teran et al. 2005, "Robust quasistatic finite elements and flesh
//! simulation"; Smith et al. 2019, "Analytic eigensystems for isotropic distortion
//! energies"):
//! - three *scaling* modes $M = \operatorname{diag}(w)$, with $w$ the eigenvectors of the
//!   $3 \times 3$ Hessian $\partial^2\hat\Psi/\partial\sigma^2$ and its eigenvalues;
//! - for each pair $i < j$ a *flip* $M = (e_i e_j^T + e_j e_i^T)/\sqrt2$ with eigenvalue
//!   $(\hat\Psi_i - \hat\Psi_j)/(\sigma_i - \sigma_j)$ and a *twist*
//!   $M = (e_i e_j^T - e_j e_i^T)/\sqrt2$ with eigenvalue
//!   $(\hat\Psi_i + \hat\Psi_j)/(\sigma_i + \sigma_j)$ ($\hat\Psi_i = \partial\hat\Psi/
//!   \partial\sigma_i$).
//!
//! Each model writes these quotients without the division ([`StretchHessian`]), so they hold
//! at repeated singular values (the rest state among them). Projecting then needs a $3
//! \times 3$ SVD and the modes with negative eigenvalues only, instead of a $9 \times 9$
//! eigen-decomposition ([`project_stress_derivative`]).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::linalg::PSDProjectionMethod;

/// $\partial^2\hat\Psi/\partial\sigma^2$ and the flip and twist eigenvalues of
/// $\partial^2\Psi/\partial F^2$ at signed singular values $\sigma$; pair $k$ is $(k + 1,
/// k + 2) \bmod 3$, so `flip[k]` and `twist[k]` belong to the singular values other than
/// $\sigma_k$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StretchHessian {
    /// $\partial^2\hat\Psi/\partial\sigma_i\partial\sigma_j$.
    pub scaling: Matrix3<f64>,
    /// $(\hat\Psi_i - \hat\Psi_j)/(\sigma_i - \sigma_j)$ for the pair $(i, j)$ opposite $k$.
    pub flip: [f64; 3],
    /// $(\hat\Psi_i + \hat\Psi_j)/(\sigma_i + \sigma_j)$ for the pair $(i, j)$ opposite $k$.
    pub twist: [f64; 3],
}

/// $F = U \operatorname{diag}(\sigma) V^T$ with $U$, $V$ rotations ($\det = +1$),
/// $\sigma_0 \ge \sigma_1 \ge |\sigma_2|$ and $\operatorname{sign}\sigma_2 = \operatorname{sign}
/// \det F$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignedSvd {
    /// $U$.
    pub u: Matrix3<f64>,
    /// The signed singular values $\sigma$.
    pub sigma: Vector3<f64>,
    /// $V$.
    pub v: Matrix3<f64>,
}

/// The signed SVD of `f`: $V$ from the cyclic Jacobi eigen-decomposition of $F^T F$, then $U$
/// and $\sigma$ by Gram-Schmidt on the columns of $FV$ (so the small singular values keep
/// their absolute accuracy instead of the square roots of eigenvalues of $F^T F$). NaN if
/// `f` is not finite.
pub fn signed_svd(f: &Matrix3<f64>) -> SignedSvd {
    let (eigenvalues, mut v) = symmetric_eigen3(&(f.transpose() * f));
    // Descending order.
    let mut order = [0, 1, 2];
    order.sort_unstable_by(|&a, &b| eigenvalues[b].total_cmp(&eigenvalues[a]));
    v = Matrix3::from_columns(&[v.column(order[0]), v.column(order[1]), v.column(order[2])]);
    if v.determinant() < 0.0 {
        v.column_mut(2).neg_mut();
    }
    let b = f * v;
    let (b0, b1, b2) = (b.column(0).into_owned(), b.column(1).into_owned(), b.column(2).into_owned());
    let sigma0 = b0.norm();
    let u0 = if sigma0 > 0.0 { b0 / sigma0 } else { Vector3::x() };
    // Two Gram-Schmidt passes keep u1 orthogonal to u0 when sigma1 << sigma0.
    let mut r1 = b1 - u0 * u0.dot(&b1);
    r1 -= u0 * u0.dot(&r1);
    let sigma1 = r1.norm();
    let u1 = if sigma1 > f64::EPSILON * sigma0 && sigma1 > 0.0 { r1 / sigma1 } else { any_orthogonal(&u0) };
    let u2 = u0.cross(&u1);
    let sigma = Vector3::new(sigma0, sigma1, u2.dot(&b2));
    SignedSvd { u: Matrix3::from_columns(&[u0, u1, u2]), sigma, v }
}

/// A unit vector orthogonal to the unit vector `u`.
fn any_orthogonal(u: &Vector3<f64>) -> Vector3<f64> {
    let axis = if u.x.abs() <= u.y.abs() && u.x.abs() <= u.z.abs() {
        Vector3::x()
    } else if u.y.abs() <= u.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let w = u.cross(&axis);
    w / w.norm()
}

/// Eigenvalues and eigenvectors (columns) of the symmetric `a` by cyclic Jacobi rotations
/// (Golub and Van Loan, Matrix Computations, 4th ed., algorithms 8.5.1-8.5.3): converges
/// quadratically, in a few sweeps, and is exact for repeated eigenvalues.
pub fn symmetric_eigen3(a: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let mut a = (a + a.transpose()) * 0.5;
    let mut v = Matrix3::identity();
    for _ in 0..12 {
        let off = a[(0, 1)].powi(2) + a[(0, 2)].powi(2) + a[(1, 2)].powi(2);
        let diagonal = a[(0, 0)].powi(2) + a[(1, 1)].powi(2) + a[(2, 2)].powi(2);
        // Off-diagonal entries below the rounding of the diagonal ones: converged.
        if !(off > f64::EPSILON * f64::EPSILON * diagonal) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a[(p, q)];
            if apq == 0.0 {
                continue;
            }
            // The rotation zeroing a_pq: t = tan(theta) the smaller root of t^2 + 2 tau t = 1.
            let tau = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
            let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = t * c;
            // A <- J^T A J and V <- V J touch rows and columns p and q only.
            let r = 3 - p - q;
            let (app, aqq, arp, arq) = (a[(p, p)], a[(q, q)], a[(r, p)], a[(r, q)]);
            a[(p, p)] = app - t * apq;
            a[(q, q)] = aqq + t * apq;
            a[(p, q)] = 0.0;
            a[(q, p)] = 0.0;
            a[(r, p)] = c * arp - s * arq;
            a[(p, r)] = a[(r, p)];
            a[(r, q)] = s * arp + c * arq;
            a[(q, r)] = a[(r, q)];
            for k in 0..3 {
                let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                v[(k, p)] = c * vkp - s * vkq;
                v[(k, q)] = s * vkp + c * vkq;
            }
        }
    }
    (Vector3::new(a[(0, 0)], a[(1, 1)], a[(2, 2)]), v)
}

/// $\operatorname{vec}(u_i v_j^T)$ for columns $u_i$ of $U$ and $v_j$ of $V$ (column-major).
fn outer(u: &Vector3<f64>, v: &Vector3<f64>) -> SVector<f64, 9> {
    let m = u * v.transpose();
    SVector::from_column_slice(m.as_slice())
}

/// Projects the symmetric stress derivative `dp` $= \partial^2\Psi/\partial F^2$ at $F =
/// U\operatorname{diag}(\sigma)V^T$ (`svd`) in place by `method`, from its eigensystem
/// `stretch` (module docs): each mode $q$ with eigenvalue $\lambda < 0$ is moved to
/// $\max(\lambda, 0)$ (clamp) or $|\lambda|$ (abs) by a rank-one update $(\mu - \lambda)\,q
/// q^T$ ($\lambda = q^T\,dp\,q$), so the other modes keep `dp`'s values exactly.
pub fn project_stress_derivative(
    dp: &mut SMatrix<f64, 9, 9>,
    svd: &SignedSvd,
    stretch: &StretchHessian,
    method: PSDProjectionMethod,
) {
    // The multiple of the removed eigenvalue added back: mu - lambda = -lambda or -2 lambda.
    let shift = match method {
        PSDProjectionMethod::None => return,
        PSDProjectionMethod::Clamp => -1.0,
        PSDProjectionMethod::Abs => -2.0,
    };
    let (u, v) = (&svd.u, &svd.v);
    let column = |m: &Matrix3<f64>, k: usize| m.column(k).into_owned();
    // The shift uses dp's own value along q (its Rayleigh quotient) rather than the
    // closed-form eigenvalue: the two differ by rounding relative to dp's largest eigenvalue,
    // which would otherwise be left behind along a removed mode.
    let mut update = |q: SVector<f64, 9>| {
        let lambda = (q.transpose() * *dp * q)[0];
        *dp += q * q.transpose() * (shift * lambda);
    };
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        for (lambda, sign) in [(stretch.flip[k], 1.0), (stretch.twist[k], -1.0)] {
            if lambda < 0.0 {
                let q = (outer(&column(u, i), &column(v, j)) + outer(&column(u, j), &column(v, i)) * sign)
                    * std::f64::consts::FRAC_1_SQRT_2;
                update(q);
            }
        }
    }
    let scaling = &stretch.scaling;
    // Positive definite by its leading principal minors: no eigen-decomposition needed.
    let minor2 = scaling[(0, 0)] * scaling[(1, 1)] - scaling[(0, 1)] * scaling[(1, 0)];
    let definite = scaling[(0, 0)] > 0.0 && minor2 > 0.0 && scaling.determinant() > 0.0;
    if !definite {
        let (eigenvalues, w) = symmetric_eigen3(scaling);
        for m in 0..3 {
            if eigenvalues[m] < 0.0 {
                let q = (0..3).map(|k| outer(&column(u, k), &column(v, k)) * w[(k, m)]).sum();
                update(q);
            }
        }
    }
}
