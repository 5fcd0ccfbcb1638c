//! The friction force at lagged positions and its Jacobians with respect to the rest
//! positions, the lagged displacements and the velocities.
//!
//! For one collision with stencil positions $x$ (lagged: rest plus lagged displacements) and
//! velocities $v$, the force on its stencil is
//! $F(x, v) = -w\, N(x)\, g(\lVert\tau\rVert)\, M(x)^T \tau$, $\tau = M(x)\, v$,
//! with $M = P^T \Gamma(\beta)$ ($P(x)$ the tangent basis, $\beta(x)$ the closest-point
//! coordinates, $\Gamma$ the relative-velocity map), $N(x) = -\kappa\, b'(s(x) - d_{min}^2,
//! \hat s)\, 2 \sqrt{s(x)}$ the normal force magnitude of the squared distance $s$, and
//! $g = \mu f_1 / y$ ([`smooth_mu_f1_over_x`]). It is $-\nabla_v D$ when $N$, $P$ and $\beta$ are
//! those the friction collisions were built with. $x$ is rest plus lagged displacements, so
//! the Jacobians with respect to either are the same.

use faer::sparse::SparseColMat;
use nalgebra::{SMatrix, SVector, Vector2, Vector3};
use num_dual::DualSVec64;

use super::edge_edge_closest_point::{edge_edge_closest_point, edge_edge_closest_point_jacobian};
use super::edge_edge_tangent_basis::{edge_edge_tangent_basis, edge_edge_tangent_basis_jacobian};
use super::friction_collision::{FrictionCollision, FrictionCollisionEnergy, FrictionCollisionKind};
use super::friction_collisions::FrictionCollisions;
use super::friction_potential::FrictionPotential;
use super::point_edge_closest_point::{point_edge_closest_point, point_edge_closest_point_jacobian};
use super::point_edge_tangent_basis::{
    point_edge_tangent_basis, point_edge_tangent_basis_2d, point_edge_tangent_basis_2d_jacobian,
    point_edge_tangent_basis_jacobian,
};
use super::point_point_tangent_basis::{
    point_point_tangent_basis, point_point_tangent_basis_2d, point_point_tangent_basis_2d_jacobian,
    point_point_tangent_basis_jacobian,
};
use super::point_triangle_closest_point::{point_triangle_closest_point, point_triangle_closest_point_jacobian};
use super::point_triangle_tangent_basis::{point_triangle_tangent_basis, point_triangle_tangent_basis_jacobian};
use super::smooth_mu::{smooth_mu_f1_over_x, smooth_mu_f2_x_minus_mu_f1_over_x3};
use crate::barrier::Barrier;
use crate::collisions::{CollisionStencil, Stencil};
use crate::distance::{
    PointEdgeDistanceType, PointTriangleDistanceType, point_edge_distance, point_edge_distance_gradient,
    point_triangle_distance, point_triangle_distance_gradient,
};
use crate::error::{Result, check_dhat, check_dmin, check_nonnegative, check_positive};
use crate::linalg::PSDProjectionMethod;
use crate::mesh::CollisionMesh;
use crate::potentials::BarrierPotential;
use crate::potentials::assembly::{HessianAssembly, HessianPattern, add_local_gradients};
use crate::scalar::{Derivatives, Scalar, constant, re};

/// The variable a friction force Jacobian is taken with respect to (IPC Toolkit's `DiffWRT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DiffWrt {
    /// The rest positions $x$ (the lagged positions are $x + u$).
    RestPositions,
    /// The lagged displacements $u$.
    LaggedDisplacements,
    /// The velocities $v$.
    Velocities,
}

/// The friction force of one collision as a function of its stencil's lagged positions and
/// velocities (both row-flattened, `N` entries), with the normal force magnitude recomputed
/// by `barrier` ($\hat d$, $\kappa$, $b$) and `dmin` from the squared distance of the stencil's
/// elements at `x` ([`Self::distance`]).
#[derive(Clone, Copy, Debug)]
pub struct FrictionCollisionForce<'a, C> {
    /// The friction collision (kind, stencil, weight, coefficients).
    pub friction: &'a FrictionCollision,
    /// The normal collision it was built from (the plane of a plane-vertex contact).
    pub normal: &'a C,
    /// The normal potential: $\hat d$, $\kappa$ and the barrier $b$.
    pub barrier: BarrierPotential,
    /// The minimum distance $d_{min}$ of the normal force.
    pub dmin: f64,
    /// The velocity threshold $\epsilon_v$.
    pub eps_v: f64,
    /// Leave $\mu$ out (as if $\mu_s = \mu_k = 1$).
    pub no_mu: bool,
}

/// The stencil's vertex `i` in 3D.
fn vertex3<D: Scalar, const N: usize>(x: &SVector<D, N>, i: usize) -> Vector3<D> {
    Vector3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2])
}

/// The stencil's vertex `i` in 2D.
fn vertex2<D: Scalar, const N: usize>(x: &SVector<D, N>, i: usize) -> Vector2<D> {
    Vector2::new(x[2 * i], x[2 * i + 1])
}

/// A 2D basis (2x1) in the 3x2 storage.
fn embed<D: Scalar>(t: SMatrix<D, 2, 1>) -> SMatrix<D, 3, 2> {
    let mut basis = SMatrix::<D, 3, 2>::from_element(constant(0.0));
    basis[(0, 0)] = t[0];
    basis[(1, 0)] = t[1];
    basis
}

/// The tangent basis (3x2, zero-padded in 2D) and closest-point coordinates of `c`'s type at
/// the stencil positions `x`. Plane-vertex contacts keep their fixed basis.
fn geometry<D: Scalar, const N: usize>(c: &FrictionCollision, x: &SVector<D, N>) -> (SMatrix<D, 3, 2>, Vector2<D>) {
    use FrictionCollisionKind as K;
    let zero = constant::<D>(0.0);
    let fixed = (c.tangent_basis.map(constant::<D>), Vector2::new(zero, zero));
    if c.dim == 3 {
        let p = |i: usize| vertex3(x, i);
        match c.kind {
            K::VertexVertex => (point_point_tangent_basis(&p(0), &p(1)), Vector2::new(zero, zero)),
            K::EdgeVertex => (
                point_edge_tangent_basis(&p(0), &p(1), &p(2)),
                Vector2::new(point_edge_closest_point(&p(0), &p(1), &p(2)), zero),
            ),
            K::EdgeEdge => (
                edge_edge_tangent_basis(&p(0), &p(1), &p(2), &p(3)),
                edge_edge_closest_point(&p(0), &p(1), &p(2), &p(3)),
            ),
            K::FaceVertex => (
                point_triangle_tangent_basis(&p(0), &p(1), &p(2), &p(3)),
                point_triangle_closest_point(&p(0), &p(1), &p(2), &p(3)),
            ),
            K::PlaneVertex => fixed,
        }
    } else {
        let p = |i: usize| vertex2(x, i);
        match c.kind {
            K::VertexVertex => (embed(point_point_tangent_basis_2d(&p(0), &p(1))), Vector2::new(zero, zero)),
            K::EdgeVertex => (
                embed(point_edge_tangent_basis_2d(&p(0), &p(1), &p(2))),
                Vector2::new(point_edge_closest_point(&p(0), &p(1), &p(2)), zero),
            ),
            // Edge-edge and face-vertex contacts do not occur in 2D.
            _ => fixed,
        }
    }
}

/// Copies `from` into `to` from row `row` on (the columns they share).
fn copy_block<const R: usize, const M: usize, const S: usize, const N: usize>(
    from: &SMatrix<f64, R, M>,
    to: &mut SMatrix<f64, S, N>,
    row: usize,
) {
    for j in 0..M.min(N) {
        for i in 0..R {
            to[(row + i, j)] = from[(i, j)];
        }
    }
}

/// $\partial\, \mathrm{vec}(P) / \partial x$ (6 x N: row $3k + d$ is $\partial P_{dk}$) and
/// $\partial \beta / \partial x$ (2 x N) of [`geometry`].
fn geometry_jacobian<const N: usize>(
    c: &FrictionCollision,
    x: &SVector<f64, N>,
) -> (SMatrix<f64, 6, N>, SMatrix<f64, 2, N>) {
    use FrictionCollisionKind as K;
    let mut basis = SMatrix::<f64, 6, N>::zeros();
    let mut beta = SMatrix::<f64, 2, N>::zeros();
    if c.dim == 3 {
        let p = |i: usize| vertex3(x, i);
        match c.kind {
            K::VertexVertex => copy_block(&point_point_tangent_basis_jacobian(&p(0), &p(1)), &mut basis, 0),
            K::EdgeVertex => {
                copy_block(&point_edge_tangent_basis_jacobian(&p(0), &p(1), &p(2)), &mut basis, 0);
                let alpha = point_edge_closest_point_jacobian::<3, 9>(&p(0), &p(1), &p(2));
                copy_block(&alpha.transpose(), &mut beta, 0);
            }
            K::EdgeEdge => {
                copy_block(&edge_edge_tangent_basis_jacobian(&p(0), &p(1), &p(2), &p(3)), &mut basis, 0);
                copy_block(&edge_edge_closest_point_jacobian(&p(0), &p(1), &p(2), &p(3)), &mut beta, 0);
            }
            K::FaceVertex => {
                copy_block(&point_triangle_tangent_basis_jacobian(&p(0), &p(1), &p(2), &p(3)), &mut basis, 0);
                copy_block(&point_triangle_closest_point_jacobian(&p(0), &p(1), &p(2), &p(3)), &mut beta, 0);
            }
            K::PlaneVertex => {}
        }
    } else {
        let p = |i: usize| vertex2(x, i);
        match c.kind {
            K::VertexVertex => copy_block(&point_point_tangent_basis_2d_jacobian(&p(0), &p(1)), &mut basis, 0),
            K::EdgeVertex => {
                copy_block(&point_edge_tangent_basis_2d_jacobian(&p(0), &p(1), &p(2)), &mut basis, 0);
                let alpha = point_edge_closest_point_jacobian::<2, 6>(&p(0), &p(1), &p(2));
                copy_block(&alpha.transpose(), &mut beta, 0);
            }
            _ => {}
        }
    }
    (basis, beta)
}

/// The relative-velocity weights $c(\beta) = c_0 + C \beta$ of a contact type: $c_0$ and the
/// rows of $C$ (4 x 2).
fn weight_map(kind: FrictionCollisionKind) -> ([f64; 4], [[f64; 2]; 4]) {
    use FrictionCollisionKind as K;
    match kind {
        K::VertexVertex => ([1.0, -1.0, 0.0, 0.0], [[0.0; 2]; 4]),
        // (1, α - 1, -α)
        K::EdgeVertex => ([1.0, -1.0, 0.0, 0.0], [[0.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [0.0, 0.0]]),
        // (1 - α, α, β - 1, -β)
        K::EdgeEdge => ([1.0, 0.0, -1.0, 0.0], [[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]),
        // (1, β + γ - 1, -β, -γ)
        K::FaceVertex => ([1.0, -1.0, 0.0, 0.0], [[0.0, 0.0], [1.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]),
        K::PlaneVertex => ([1.0, 0.0, 0.0, 0.0], [[0.0; 2]; 4]),
    }
}

fn weights<D: Scalar>(kind: FrictionCollisionKind, beta: &Vector2<D>) -> [D; 4] {
    let (c0, c) = weight_map(kind);
    std::array::from_fn(|i| beta[0] * c[i][0] + beta[1] * c[i][1] + c0[i])
}

impl<C> FrictionCollisionForce<'_, C> {
    /// $(\mu_s, \mu_k)$, or (1, 1) with `no_mu`.
    fn coefficients(&self) -> (f64, f64) {
        if self.no_mu { (1.0, 1.0) } else { (self.friction.mu_s, self.friction.mu_k) }
    }

    /// $N(s) = -\kappa\, b'(s - d_{min}^2, \hat s)\, 2\sqrt s$ and $dN/ds = -\kappa\, (2 \sqrt s\,
    /// b'' + b' / \sqrt s)$, $\hat s = \hat d (\hat d + 2 d_{min})$.
    pub fn normal_force(&self, s: f64) -> (f64, f64) {
        let activation = self.barrier.dhat * (self.barrier.dhat + 2.0 * self.dmin);
        let d = s - self.dmin * self.dmin;
        let b1 = self.barrier.barrier.first_derivative(d, activation);
        let b2 = self.barrier.barrier.second_derivative(d, activation);
        let root = s.sqrt();
        let kappa = self.barrier.stiffness;
        (-kappa * b1 * 2.0 * root, -kappa * (b2 * 2.0 * root + b1 / root))
    }
}

impl<C> FrictionCollisionForce<'_, C> {
    /// The squared distance between the stencil's elements at `x`, as IPC Toolkit 1.6.1's
    /// friction force computes it: point-edge and point-triangle of the type their closest
    /// features have at `x` (at lagged positions other than those the collisions were built
    /// at, they can differ from the normal collision's); the normal collision's own distance
    /// otherwise (vertex-vertex, plane-vertex, and edge-edge with its distance type, the
    /// line-line distance for the pairs that get friction).
    pub fn distance<D: Scalar, const N: usize>(&self, x: &SVector<D, N>) -> D
    where
        C: CollisionStencil<N>,
    {
        use FrictionCollisionKind as K;
        match (self.friction.kind, self.friction.dim) {
            (K::EdgeVertex, 3) => {
                point_edge_distance(&vertex3(x, 0), &vertex3(x, 1), &vertex3(x, 2), PointEdgeDistanceType::AUTO)
            }
            (K::EdgeVertex, 2) => {
                point_edge_distance(&vertex2(x, 0), &vertex2(x, 1), &vertex2(x, 2), PointEdgeDistanceType::AUTO)
            }
            (K::FaceVertex, 3) => point_triangle_distance(
                &vertex3(x, 0),
                &vertex3(x, 1),
                &vertex3(x, 2),
                &vertex3(x, 3),
                PointTriangleDistanceType::AUTO,
            ),
            _ => self.normal.distance(x),
        }
    }

    /// The gradient of [`Self::distance`].
    pub fn distance_gradient<const N: usize>(&self, x: &SVector<f64, N>) -> SVector<f64, N>
    where
        C: CollisionStencil<N>,
    {
        use FrictionCollisionKind as K;
        let mut gradient = SVector::<f64, N>::zeros();
        let (p, q) = (|i| vertex3(x, i), |i| vertex2(x, i));
        match (self.friction.kind, self.friction.dim) {
            (K::EdgeVertex, 3) => copy_block(
                &point_edge_distance_gradient::<3, 9>(&p(0), &p(1), &p(2), PointEdgeDistanceType::AUTO),
                &mut gradient,
                0,
            ),
            (K::EdgeVertex, 2) => copy_block(
                &point_edge_distance_gradient::<2, 6>(&q(0), &q(1), &q(2), PointEdgeDistanceType::AUTO),
                &mut gradient,
                0,
            ),
            (K::FaceVertex, 3) => copy_block(
                &point_triangle_distance_gradient(&p(0), &p(1), &p(2), &p(3), PointTriangleDistanceType::AUTO),
                &mut gradient,
                0,
            ),
            _ => gradient = self.normal.distance_gradient(x),
        }
        gradient
    }

    /// The force on the stencil (N entries) at lagged positions `x` and velocities `v`, for
    /// any scalar. The normal force enters to first order only (value and first derivative
    /// of the barrier), so dual numbers of first order differentiate it exactly.
    pub fn force<D: Scalar, const N: usize>(&self, x: &SVector<D, N>, v: &SVector<D, N>) -> SVector<D, N>
    where
        C: CollisionStencil<N>,
    {
        let c = self.friction;
        let (dim, zero) = (c.dim, constant::<D>(0.0));
        let (basis, beta) = geometry(c, x);
        let weights = weights(c.kind, &beta);
        let mut relative = [zero; 3];
        for (i, w) in weights.iter().enumerate().take(c.num_vertices) {
            for (d, r) in relative.iter_mut().enumerate().take(dim) {
                *r += *w * v[i * dim + d];
            }
        }
        let mut tau = [zero; 2];
        for (k, t) in tau.iter_mut().enumerate().take(dim - 1) {
            for (d, r) in relative.iter().enumerate().take(dim) {
                *t += basis[(d, k)] * *r;
            }
        }
        let squared = tau[0] * tau[0] + tau[1] * tau[1];
        let (mu_s, mu_k) = self.coefficients();
        // At rest g is not differentiable in τ, but it multiplies τ = 0, so its value suffices
        // (and no square root of 0 is differentiated).
        let g = if re(squared) == 0.0 {
            constant(smooth_mu_f1_over_x(0.0, mu_s, mu_k, self.eps_v))
        } else {
            smooth_mu_f1_over_x(squared.sqrt(), mu_s, mu_k, self.eps_v)
        };
        let s = self.distance(x);
        let (n, dn) = self.normal_force(re(s));
        let normal = (s - constant::<D>(re(s))) * dn + n;
        let scale = -(normal * g) * c.weight;
        let mut force = SVector::<D, N>::from_element(zero);
        for d in 0..dim {
            let q = (basis[(d, 0)] * tau[0] + basis[(d, 1)] * tau[1]) * scale;
            for (i, w) in weights.iter().enumerate().take(c.num_vertices) {
                force[i * dim + d] = *w * q;
            }
        }
        force
    }

    /// The friction collision with its basis, closest point, weights and normal force at `x`
    /// (the coefficients (1, 1) with `no_mu`).
    fn at<const N: usize>(&self, x: &SVector<f64, N>) -> FrictionCollision
    where
        C: CollisionStencil<N>,
    {
        let (basis, beta) = geometry(self.friction, x);
        let (mu_s, mu_k) = self.coefficients();
        FrictionCollision {
            tangent_basis: basis,
            closest_point: [beta[0], beta[1]],
            relative_velocity_weights: weights(self.friction.kind, &beta),
            normal_force: self.normal_force(self.distance(x)).0,
            mu_s,
            mu_k,
            ..*self.friction
        }
    }

    /// $\partial F / \partial v = -w N M^T H_u M$ with $H_u$ the Hessian of $\mu f_0(\lVert u
    /// \rVert)$ ([`FrictionCollisionEnergy::tangential_hessian`]): minus the Hessian of the
    /// friction energy at `x`.
    pub fn velocity_jacobian<const N: usize>(&self, x: &SVector<f64, N>, v: &SVector<f64, N>) -> SMatrix<f64, N, N>
    where
        C: CollisionStencil<N>,
    {
        let at = self.at(x);
        let energy = FrictionCollisionEnergy { collision: &at, eps_v: self.eps_v };
        -energy.hessian_with::<N>(&energy.tangential_hessian(&at.tangential_velocity(v)))
    }

    /// $\partial F / \partial x$ by the chain rule through $N(s(x))$, $P(x)$ and $\beta(x)$:
    /// with $q = P\tau$, $g' / y = $ [`smooth_mu_f2_x_minus_mu_f1_over_x3`] and
    /// $r = g \nabla N + N (g'/y)\, \tau^T \partial\tau$,
    /// $\partial F_{id} = -w [c_i q_d\, r + N g (q_d\, \partial c_i + c_i (\partial q_d|_\tau +
    /// (P \partial \tau)_d))]$, where
    /// $\partial\tau_k = \sum_d v_{rel,d}\, \partial P_{dk} + \sum_d P_{dk}\, \partial v_{rel,d}$.
    pub fn position_jacobian<const N: usize>(&self, x: &SVector<f64, N>, v: &SVector<f64, N>) -> SMatrix<f64, N, N>
    where
        C: CollisionStencil<N>,
    {
        let c = self.friction;
        let (dim, tangent_dim, n_vertices) = (c.dim, c.dim - 1, c.num_vertices);
        let (basis, beta) = geometry(c, x);
        let (dbasis, dbeta) = geometry_jacobian::<N>(c, x);
        let (_, weight_slopes) = weight_map(c.kind);
        let weights = weights(c.kind, &beta);
        let dweights: [SMatrix<f64, 1, N>; 4] =
            std::array::from_fn(|i| dbeta.row(0) * weight_slopes[i][0] + dbeta.row(1) * weight_slopes[i][1]);
        let mut relative = Vector3::<f64>::zeros();
        let mut drelative = SMatrix::<f64, 3, N>::zeros();
        for i in 0..n_vertices {
            for d in 0..dim {
                relative[d] += weights[i] * v[i * dim + d];
                let row = drelative.row(d) + dweights[i] * v[i * dim + d];
                drelative.set_row(d, &row);
            }
        }
        let tau = basis.transpose() * relative;
        let mut dtau = basis.transpose() * drelative;
        for k in 0..tangent_dim {
            for d in 0..dim {
                let row = dtau.row(k) + dbasis.row(3 * k + d) * relative[d];
                dtau.set_row(k, &row);
            }
        }
        let q = basis * tau;
        let mut dq = basis * dtau;
        for d in 0..dim {
            for k in 0..tangent_dim {
                let row = dq.row(d) + dbasis.row(3 * k + d) * tau[k];
                dq.set_row(d, &row);
            }
        }
        let y = tau.norm();
        let (mu_s, mu_k) = self.coefficients();
        let g = smooth_mu_f1_over_x(y, mu_s, mu_k, self.eps_v);
        // (g'/y) τ τᵀ ∂τ → 0 as τ → 0 (g'/y ~ 1/y): dropped at rest, where it is 0/0.
        let h = if y > 0.0 { smooth_mu_f2_x_minus_mu_f1_over_x3(y, mu_s, mu_k, self.eps_v) } else { 0.0 };
        let (n, dn) = self.normal_force(self.distance(x));
        let r = self.distance_gradient(x).transpose() * (g * dn) + (tau.transpose() * dtau) * (n * h);
        let mut jacobian = SMatrix::<f64, N, N>::zeros();
        for i in 0..n_vertices {
            for d in 0..dim {
                let row = r * (weights[i] * q[d]) + (dweights[i] * q[d] + dq.row(d) * weights[i]) * (n * g);
                jacobian.set_row(i * dim + d, &(row * -c.weight));
            }
        }
        jacobian
    }

    /// The handwritten Jacobian with respect to `wrt`.
    pub fn jacobian<const N: usize>(&self, x: &SVector<f64, N>, v: &SVector<f64, N>, wrt: DiffWrt) -> SMatrix<f64, N, N>
    where
        C: CollisionStencil<N>,
    {
        match wrt {
            DiffWrt::Velocities => self.velocity_jacobian(x, v),
            DiffWrt::RestPositions | DiffWrt::LaggedDisplacements => self.position_jacobian(x, v),
        }
    }

    /// The Jacobian with respect to `wrt` by forward-mode autodiff of [`Self::force`].
    pub fn autodiff_jacobian<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        v: &SVector<f64, N>,
        wrt: DiffWrt,
    ) -> SMatrix<f64, N, N>
    where
        C: CollisionStencil<N>,
    {
        type Dual<const N: usize> = DualSVec64<N>;
        let lift = |a: &SVector<f64, N>| a.map(Dual::<N>::from);
        match wrt {
            DiffWrt::Velocities => num_dual::jacobian(|vd: SVector<Dual<N>, N>| self.force(&lift(x), &vd), v).1,
            DiffWrt::RestPositions | DiffWrt::LaggedDisplacements => {
                num_dual::jacobian(|xd: SVector<Dual<N>, N>| self.force(&xd, &lift(v)), x).1
            }
        }
    }
}

/// A friction collision with its normal collision, as an assembly stencil.
struct Pair<'a, C> {
    friction: &'a FrictionCollision,
    normal: &'a C,
}

impl<C: Sync> Stencil for Pair<'_, C> {
    fn vertex_ids(&self) -> &[usize] {
        Stencil::vertex_ids(self.friction)
    }
}

fn pairs<'a, C>(friction: &'a [FrictionCollision], normals: &'a [C]) -> Vec<Pair<'a, C>> {
    friction.iter().zip(normals).map(|(friction, normal)| Pair { friction, normal }).collect()
}

/// Calls `$body` once per friction collision list with `$pairs` bound to its (friction,
/// normal) pairs and `$n` to its stencil size, for the dimension of the set.
macro_rules! for_each_pair_list {
    ($collisions:expr, |$pairs:ident, $n:ident| $body:block) => {{
        let collisions: &FrictionCollisions = $collisions;
        let normals = collisions.normals();
        if collisions.dim() == 2 {
            {
                const $n: usize = 4;
                let $pairs = pairs(collisions.vv(), &normals.vv);
                $body
            }
            {
                const $n: usize = 6;
                let $pairs = pairs(collisions.ev(), &normals.ev);
                $body
            }
            {
                const $n: usize = 2;
                let $pairs = pairs(collisions.pv(), &normals.pv);
                $body
            }
        } else {
            {
                const $n: usize = 6;
                let $pairs = pairs(collisions.vv(), &normals.vv);
                $body
            }
            {
                const $n: usize = 9;
                let $pairs = pairs(collisions.ev(), &normals.ev);
                $body
            }
            {
                const $n: usize = 12;
                let $pairs = pairs(collisions.ee(), &normals.ee);
                $body
            }
            {
                const $n: usize = 12;
                let $pairs = pairs(collisions.fv(), &normals.fv);
                $body
            }
            {
                const $n: usize = 3;
                let $pairs = pairs(collisions.pv(), &normals.pv);
                $body
            }
        }
    }};
}

impl FrictionPotential {
    /// The force of one collision with the normal force from `normal_potential` and `dmin`.
    pub fn collision_force<'a, C>(
        &self,
        friction: &'a FrictionCollision,
        normal: &'a C,
        normal_potential: &BarrierPotential,
        dmin: f64,
        no_mu: bool,
    ) -> FrictionCollisionForce<'a, C> {
        FrictionCollisionForce { friction, normal, barrier: *normal_potential, dmin, eps_v: self.eps_v, no_mu }
    }

    #[allow(clippy::too_many_arguments)]
    fn check_force(
        &self,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        rest_positions: &[f64],
        lagged_displacements: &[f64],
        velocities: &[f64],
        normal_potential: &BarrierPotential,
        dmin: f64,
    ) -> Result<Vec<f64>> {
        check_positive("eps_v", self.eps_v)?;
        collisions.check_mesh(mesh)?;
        mesh.check_vertices("rest_positions", rest_positions)?;
        mesh.check_vertices("lagged_displacements", lagged_displacements)?;
        mesh.check_vertices("velocities", velocities)?;
        check_dhat(normal_potential.dhat)?;
        check_nonnegative("barrier_stiffness", normal_potential.stiffness)?;
        check_dmin(dmin)?;
        Ok(rest_positions.iter().zip(lagged_displacements).map(|(x, u)| x + u).collect())
    }

    /// The friction force $F = \sum_k F_k$ (dense, [`CollisionMesh::ndof`] long) at the
    /// lagged positions `rest_positions + lagged_displacements` and `velocities` (all flat
    /// row-major, one row per vertex of `mesh`), with normal force magnitudes recomputed from
    /// `normal_potential` ($\hat d$, $\kappa$, $b$) and `dmin`; `no_mu` leaves $\mu$ out. See
    /// [`FrictionCollisionForce`]. Equals IPC Toolkit's `TangentialPotential::force`.
    #[allow(clippy::too_many_arguments)]
    pub fn force(
        &self,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        rest_positions: &[f64],
        lagged_displacements: &[f64],
        velocities: &[f64],
        normal_potential: &BarrierPotential,
        dmin: f64,
        no_mu: bool,
    ) -> Result<Vec<f64>> {
        let lagged = self.check_force(
            collisions,
            mesh,
            rest_positions,
            lagged_displacements,
            velocities,
            normal_potential,
            dmin,
        )?;
        let mut force = vec![0.0; velocities.len()];
        if collisions.is_empty() {
            return Ok(force);
        }
        for_each_pair_list!(collisions, |list, N| {
            add_local_gradients::<N, _>(
                &list,
                &lagged,
                |p, x| {
                    let kernel = self.collision_force(p.friction, p.normal, normal_potential, dmin, no_mu);
                    kernel.force(x, &p.gather::<N>(velocities))
                },
                &mut force,
            );
        });
        Ok(force)
    }

    /// $\partial F / \partial$ `wrt` (sparse `ndof x ndof`, column $j$ the derivative with
    /// respect to the $j$-th entry of `wrt`'s flat array), arguments as [`Self::force`] (with
    /// $\mu$). The rest positions and the lagged displacements enter only through their sum,
    /// so their Jacobians are equal. Equals IPC Toolkit's `TangentialPotential::force_jacobian`.
    #[allow(clippy::too_many_arguments)]
    pub fn force_jacobian(
        &self,
        collisions: &FrictionCollisions,
        mesh: &CollisionMesh,
        rest_positions: &[f64],
        lagged_displacements: &[f64],
        velocities: &[f64],
        normal_potential: &BarrierPotential,
        wrt: DiffWrt,
        dmin: f64,
    ) -> Result<SparseColMat<usize, f64>> {
        let lagged = self.check_force(
            collisions,
            mesh,
            rest_positions,
            lagged_displacements,
            velocities,
            normal_potential,
            dmin,
        )?;
        let ndof = velocities.len();
        let dim = collisions.dim();
        if dim == 0 || collisions.is_empty() {
            return Ok(SparseColMat::try_new_from_triplets(ndof, ndof, &[]).expect("an empty matrix forms"));
        }
        let mut stencils: Vec<&[usize]> = Vec::with_capacity(collisions.len());
        stencils.extend(collisions.iter().map(|c| Stencil::vertex_ids(c)));
        let mut jacobian = HessianAssembly::new(HessianPattern::new(ndof / dim, dim, &stencils));
        for_each_pair_list!(collisions, |list, N| {
            jacobian.add_local_hessians::<N, _>(
                &list,
                &lagged,
                |p, x| {
                    let kernel = self.collision_force(p.friction, p.normal, normal_potential, dmin, false);
                    let v = p.gather::<N>(velocities);
                    match self.derivatives {
                        Derivatives::Handwritten => kernel.jacobian(x, &v, wrt),
                        Derivatives::Autodiff => kernel.autodiff_jacobian(x, &v, wrt),
                    }
                },
                PSDProjectionMethod::None,
            );
        });
        Ok(jacobian.into_sparse())
    }
}
