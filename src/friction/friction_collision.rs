//! One friction collision: a normal collision's stencil with its lagged normal force,
//! closest point, tangent basis and friction coefficients.

use nalgebra::{SMatrix, SVector};

use crate::collisions::Stencil;
use crate::scalar::{Energy, Handwritten, Scalar, constant, re};

use super::smooth_mu::{smooth_mu_f0, smooth_mu_f0_at_rest, smooth_mu_f1_over_x, smooth_mu_f2};

/// The type of the normal collision a friction collision was built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrictionCollisionKind {
    /// Stencil `[v0, v1]`.
    VertexVertex,
    /// Stencil `[p, e0, e1]`.
    EdgeVertex,
    /// Stencil `[ea0, ea1, eb0, eb1]`.
    EdgeEdge,
    /// Stencil `[p, t0, t1, t2]`.
    FaceVertex,
    /// Stencil `[v]` against a static plane.
    PlaneVertex,
}

/// A contact's friction data, fixed at the lagged positions: the relative velocity of its
/// closest points is $v_{rel} = \sum_i c_i v_i$ (`relative_velocity_weights` $c_i$ over the
/// stencil's velocities $v_i$) and its tangential part $u = T^T v_{rel}$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionCollision {
    /// The normal collision type.
    pub kind: FrictionCollisionKind,
    /// The stencil's mesh vertex ids (the first `num_vertices` are used).
    pub vertex_ids: [usize; 4],
    /// The stencil size: 1 to 4.
    pub num_vertices: usize,
    /// The space dimension (2 or 3).
    pub dim: usize,
    /// The closest-point coordinates: $(\alpha, 0)$ edge-vertex, $(\alpha, \beta)$ edge-edge,
    /// $(\beta, \gamma)$ face-vertex, zeros otherwise.
    pub closest_point: [f64; 2],
    /// The tangent basis $T$: 3x2 in 3D; in 2D the unit tangent is the top of column 0.
    pub tangent_basis: SMatrix<f64, 3, 2>,
    /// The weights $c_i$ of $v_{rel} = \sum_i c_i v_i$.
    pub relative_velocity_weights: [f64; 4],
    /// The lagged normal force magnitude $\lambda = -\kappa\, b'(s - d_{min}^2, \hat s)\, 2 \sqrt{s}$.
    pub normal_force: f64,
    /// The normal collision's weight $w$.
    pub weight: f64,
    /// The static friction coefficient $\mu_s$.
    pub mu_s: f64,
    /// The kinetic friction coefficient $\mu_k$.
    pub mu_k: f64,
}

impl Stencil for FrictionCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids[..self.num_vertices]
    }
}

impl FrictionCollision {
    /// The number of tangent directions, `dim - 1`.
    fn tangent_dim(&self) -> usize {
        self.dim - 1
    }

    /// The tangential relative velocity $u = T^T \sum_i c_i v_i$ of the stencil velocities
    /// `v` (row-flattened), as a 2-vector (second entry 0 in 2D).
    #[inline(always)]
    pub fn tangential_velocity<D: Scalar, const N: usize>(&self, v: &SVector<D, N>) -> [D; 2] {
        // Fixed-size loops per dimension: the stencil's size N / dim is then known.
        if self.dim == 3 {
            self.tangential_velocity_of::<D, N, 3>(|i, d| v[i * 3 + d])
        } else {
            self.tangential_velocity_of::<D, N, 2>(|i, d| v[i * 2 + d])
        }
    }

    /// [`Self::tangential_velocity`] read straight from the velocities of the whole mesh
    /// (flat row-major), for a stencil of `N` entries.
    ///
    /// The same operations without the gathered stencil vector: whether that vector stays in
    /// registers depends on the compiler's inlining (with link-time optimisation it did not,
    /// and its wide loads waited on the narrow stores that had just filled it).
    #[inline(always)]
    pub fn tangential_velocity_in<const N: usize>(&self, velocities: &[f64]) -> [f64; 2] {
        let ids = &self.vertex_ids;
        if self.dim == 3 {
            self.tangential_velocity_of::<f64, N, 3>(|i, d| velocities[ids[i] * 3 + d])
        } else {
            self.tangential_velocity_of::<f64, N, 2>(|i, d| velocities[ids[i] * 2 + d])
        }
    }

    /// $u$ from `velocity(i, d)`, coordinate `d` of the stencil's vertex `i`.
    #[inline(always)]
    fn tangential_velocity_of<D: Scalar, const N: usize, const DIM: usize>(
        &self,
        velocity: impl Fn(usize, usize) -> D,
    ) -> [D; 2] {
        // v_rel = Σ_i c_i v_i first (as IPC Toolkit's Γ v), then u = Tᵀ v_rel.
        let mut relative = [constant::<D>(0.0); DIM];
        // N may pad the stencil (a 2D stencil in a 12-vector): vertices past the four weights
        // have none.
        for (i, &c) in self.relative_velocity_weights.iter().enumerate().take(N / DIM) {
            for (d, r) in relative.iter_mut().enumerate() {
                *r += velocity(i, d) * c;
            }
        }
        let mut u = [constant::<D>(0.0); 2];
        for (k, uk) in u.iter_mut().enumerate().take(DIM - 1) {
            for (d, r) in relative.iter().enumerate() {
                *uk += *r * self.tangent_basis[(d, k)];
            }
        }
        u
    }

    /// $M^T u$ scaled by `factor` (the gradient's chain rule through $u = M v$): on vertex
    /// $i$, $c_i\, T u$ times `factor`.
    fn tangential_map_transpose_times<const N: usize>(&self, u: &[f64; 2], factor: f64) -> SVector<f64, N> {
        if self.dim == 3 {
            self.tangential_map_transpose_times_fixed::<N, 3>(u, factor)
        } else {
            self.tangential_map_transpose_times_fixed::<N, 2>(u, factor)
        }
    }

    #[inline(always)]
    fn tangential_map_transpose_times_fixed<const N: usize, const DIM: usize>(
        &self,
        u: &[f64; 2],
        factor: f64,
    ) -> SVector<f64, N> {
        let mut tangent = [0.0; DIM];
        for (d, t) in tangent.iter_mut().enumerate() {
            *t = factor * (self.tangent_basis[(d, 0)] * u[0] + self.tangent_basis[(d, 1)] * u[1]);
        }
        let mut out = SVector::<f64, N>::zeros();
        for (i, &c) in self.relative_velocity_weights.iter().enumerate().take(N / DIM) {
            for (d, t) in tangent.iter().enumerate() {
                out[i * DIM + d] = c * t;
            }
        }
        out
    }

    /// The map $M = T^T \Gamma$ ((dim - 1) x N, padded to 2 rows) with $u = M v$.
    fn tangential_map<const N: usize>(&self) -> SMatrix<f64, 2, N> {
        let dim = self.dim;
        SMatrix::from_fn(|k, j| {
            if k < self.tangent_dim() {
                self.relative_velocity_weights[j / dim] * self.tangent_basis[(j % dim, k)]
            } else {
                0.0
            }
        })
    }
}

/// The friction dissipation of one collision as an [`Energy`] of its stencil velocities,
/// $D(v) = w \lambda\, \mu f_0(\lVert u \rVert)$ with $u = T^T \Gamma v$ and $\mu f_0$ =
/// [`smooth_mu_f0`] ($\mu_s$, $\mu_k$, `eps_v`); handwritten derivatives
/// $\nabla D = w \lambda M^T (\mu f_1 / y)\, u$ and
/// $\nabla^2 D = w \lambda M^T [(\mu f_1 / y) I + ((\mu f_1)' y - \mu f_1) / y^3\, u u^T] M$,
/// $y = \lVert u \rVert$, $M = T^T \Gamma$.
#[derive(Clone, Copy, Debug)]
pub struct FrictionCollisionEnergy<'a> {
    /// The collision.
    pub collision: &'a FrictionCollision,
    /// The velocity threshold $\epsilon_v$.
    pub eps_v: f64,
}

impl FrictionCollisionEnergy<'_> {
    /// The value at the tangential relative velocity `u`.
    #[inline(always)]
    pub fn value_at<D: Scalar>(&self, [u0, u1]: [D; 2]) -> D {
        let c = self.collision;
        let s = u0 * u0 + u1 * u1;
        // At rest: μf₀(y) = μf₀(0) + μ_s y² / ε_v + O(y³), written in s = y² so that no square
        // root of 0 is differentiated; the dropped terms have zero value, gradient and Hessian.
        // A branch, not a `select`: exact rest is rare, so the branch is well predicted, and
        // the usual case skips the rest form's division.
        let f0 = if re(s) == 0.0 {
            s * (c.mu_s / self.eps_v) + smooth_mu_f0_at_rest(c.mu_s, c.mu_k, self.eps_v)
        } else {
            smooth_mu_f0(s.sqrt(), c.mu_s, c.mu_k, self.eps_v)
        };
        f0 * self.scale()
    }

    fn scale(&self) -> f64 {
        self.collision.weight * self.collision.normal_force
    }

    /// The Hessian of $\mu f_0(\lVert u \rVert)$ with respect to $u$ (2x2, zero-padded in 2D):
    /// $(\mu f_1 / y)(I - \hat u \hat u^T) + (\mu f_1)'(y)\, \hat u \hat u^T$, $\hat u = u / y$.
    ///
    /// This equals $(\mu f_1 / y) I + ((\mu f_1)' y - \mu f_1) / y^3\, u u^T$ but does not
    /// cancel where the two terms do (sliding in 2D, where the exact Hessian is 0).
    pub fn tangential_hessian(&self, u: &[f64; 2]) -> SMatrix<f64, 2, 2> {
        let c = self.collision;
        let u = SVector::<f64, 2>::from_column_slice(u);
        let y = u.norm();
        let identity = if c.dim == 3 {
            SMatrix::<f64, 2, 2>::identity()
        } else {
            SMatrix::from_diagonal(&SVector::<f64, 2>::new(1.0, 0.0))
        };
        let f1_over_y = smooth_mu_f1_over_x(y, c.mu_s, c.mu_k, self.eps_v);
        if y == 0.0 {
            return f1_over_y * identity;
        }
        let unit = u / y;
        let along = unit * unit.transpose();
        f1_over_y * (identity - along) + smooth_mu_f2(y, c.mu_s, c.mu_k, self.eps_v) * along
    }

    /// The local Hessian with the tangential Hessian replaced by `inner`.
    pub fn hessian_with<const N: usize>(&self, inner: &SMatrix<f64, 2, 2>) -> SMatrix<f64, N, N> {
        let m = self.collision.tangential_map::<N>();
        self.scale() * m.transpose() * inner * m
    }
}

impl<const N: usize> Energy<N> for FrictionCollisionEnergy<'_> {
    #[inline(always)]
    fn value<D: Scalar>(&self, v: &SVector<D, N>) -> D {
        self.value_at(self.collision.tangential_velocity(v))
    }
}

impl<const N: usize> Handwritten<N> for FrictionCollisionEnergy<'_> {
    fn gradient(&self, v: &SVector<f64, N>) -> SVector<f64, N> {
        let c = self.collision;
        let u = SVector::<f64, 2>::from(c.tangential_velocity(v));
        let y = u.norm();
        let f1_over_y = smooth_mu_f1_over_x(y, c.mu_s, c.mu_k, self.eps_v);
        c.tangential_map_transpose_times::<N>(&[u[0], u[1]], self.scale() * f1_over_y)
    }

    fn hessian(&self, v: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let u = self.collision.tangential_velocity(v);
        self.hessian_with(&self.tangential_hessian(&u))
    }
}
