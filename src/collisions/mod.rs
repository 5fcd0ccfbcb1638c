//! Collision sets: the pairs of mesh elements closer than the activation distance, each
//! reduced to the type of its closest features (vertex-vertex, edge-vertex, edge-edge,
//! face-vertex, plane-vertex), with a weight and a squared distance that can be
//! differentiated by the handwritten kernels or by autodiff.
//!
//! [`Collisions::build`] runs the broad phase with inflation $(\hat d + d_{min}) / 2$ and keeps
//! the candidates with $s < (\hat d + d_{min})^2$, where $s$ is the squared distance; a
//! candidate whose closest features are lower-dimensional becomes that collision type and
//! duplicates merge by summing their weights, as in IPC Toolkit 1.6.1.
//! [`CollisionSetOptions::use_improved_max_approximator`] adds the correction terms of the
//! improved max approximator (Li et al. 2023), some with negative weights.

mod collision_distance;
mod collision_set;
mod edge_edge_collision;
mod edge_vertex_collision;
mod face_vertex_collision;
mod improved_max_approximator;
mod plane_vertex_collision;
mod vertex_vertex_collision;

pub use collision_distance::CollisionDistance;
pub use collision_set::{CollisionSetOptions, Collisions};
pub use edge_edge_collision::EdgeEdgeCollision;
pub use edge_vertex_collision::EdgeVertexCollision;
pub use face_vertex_collision::FaceVertexCollision;
pub use plane_vertex_collision::PlaneVertexCollision;
pub use vertex_vertex_collision::VertexVertexCollision;

use nalgebra::{SMatrix, SVector};

use crate::scalar::{Scalar, constant};

/// A set of mesh vertices whose row-flattened positions are the input of a local energy.
pub trait Stencil: Sync + Send {
    /// The mesh vertex ids, in stencil order.
    fn vertex_ids(&self) -> &[usize];

    /// The row-flattened positions `(x0, y0, [z0,] x1, ...)` of the stencil's vertices, read
    /// from `vertices` (flat row-major, `N / vertex_ids().len()` coordinates per vertex).
    #[inline(always)]
    fn gather<const N: usize>(&self, vertices: &[f64]) -> SVector<f64, N> {
        let ids = self.vertex_ids();
        // Dispatching on the dimension makes the per-vertex copies fixed-size (one bounds
        // check per vertex, no division per entry) also where the stencil size is only known
        // at run time (friction collisions).
        // The dimension is found by multiplying, not dividing: an integer division would
        // stand between every stencil's ids and its loads.
        if 3 * ids.len() == N {
            gather_fixed::<N, 3>(ids, vertices)
        } else if 2 * ids.len() == N {
            gather_fixed::<N, 2>(ids, vertices)
        } else {
            let dim = N / ids.len();
            SVector::from_fn(|i, _| vertices[ids[i / dim] * dim + i % dim])
        }
    }
}

/// [`Stencil::gather`] with `DIM` coordinates per vertex (`ids.len() == N / DIM`).
#[inline(always)]
fn gather_fixed<const N: usize, const DIM: usize>(ids: &[usize], vertices: &[f64]) -> SVector<f64, N> {
    // A loop of constant length (ids.len() is N / DIM) writing entry by entry, so that the
    // vector can live in registers: a slice copy, or a loop as long as `ids`, kept it on the
    // stack, written in 16- and 8-byte pieces that the wider loads after cannot forward from.
    // Whether it does stay in registers is up to the inlining: with link-time optimisation the
    // friction value still stalled here (see `FrictionCollision::tangential_velocity_in`).
    let mut x = SVector::<f64, N>::zeros();
    for k in 0..N / DIM {
        let from: &[f64; DIM] = vertices[ids[k] * DIM..][..DIM].try_into().expect("DIM entries");
        for (d, &value) in from.iter().enumerate() {
            x[k * DIM + d] = value;
        }
    }
    x
}

/// Adds the row-flattened stencil vector `local` (`N / ids.len()` coordinates per vertex)
/// into the flat row-major `global` at the vertices `ids`: the inverse of [`Stencil::gather`].
#[inline(always)]
pub(crate) fn scatter_add<const N: usize>(ids: &[usize], local: &SVector<f64, N>, global: &mut [f64]) {
    #[inline(always)]
    fn fixed<const N: usize, const DIM: usize>(ids: &[usize], local: &SVector<f64, N>, global: &mut [f64]) {
        for (k, &v) in ids.iter().enumerate().take(N / DIM) {
            let to: &mut [f64; DIM] = (&mut global[v * DIM..][..DIM]).try_into().expect("DIM entries");
            for (c, g) in to.iter_mut().enumerate() {
                *g += local[k * DIM + c];
            }
        }
    }
    match N / ids.len() {
        3 => fixed::<N, 3>(ids, local, global),
        2 => fixed::<N, 2>(ids, local, global),
        dim => {
            for (k, &v) in ids.iter().enumerate() {
                for c in 0..dim {
                    global[v * dim + c] += local[k * dim + c];
                }
            }
        }
    }
}

/// A collision with an `N`-entry stencil: its weight, its squared distance (generic over the
/// scalar, plus closed-form gradient and Hessian) and its mollifier (1 unless it is a nearly
/// parallel edge-edge pair).
pub trait CollisionStencil<const N: usize>: Stencil {
    /// The collision's weight $w$ (merged duplicates add up; area weighting scales it).
    fn weight(&self) -> f64;
    /// The squared distance $s(x)$ of the stencil positions `x`, by the collision's type.
    fn distance<D: Scalar>(&self, x: &SVector<D, N>) -> D;
    /// $\nabla s(x)$.
    fn distance_gradient(&self, x: &SVector<f64, N>) -> SVector<f64, N>;
    /// $\nabla^2 s(x)$.
    fn distance_hessian(&self, x: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// Whether the collision carries a mollifier $m(x)$ (otherwise $m = 1$).
    fn is_mollified(&self) -> bool {
        false
    }
    /// The mollifier $m(x)$; 1 for collisions that are not mollified.
    fn mollifier<D: Scalar>(&self, _x: &SVector<D, N>) -> D {
        constant(1.0)
    }
    /// $\nabla m(x)$.
    #[inline(always)]
    fn mollifier_gradient(&self, _x: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::zeros()
    }
    /// $\nabla^2 m(x)$.
    fn mollifier_hessian(&self, _x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        SMatrix::zeros()
    }
    /// $m(x)$ and $\nabla m(x)$ in one evaluation of what they share, the gradient `None`
    /// where it is zero (beyond the mollifier's threshold, or not mollified), so callers
    /// can skip a product with a zero vector.
    #[inline(always)]
    fn mollifier_with_gradient(&self, x: &SVector<f64, N>) -> (f64, Option<SVector<f64, N>>) {
        if self.is_mollified() { (self.mollifier(x), Some(self.mollifier_gradient(x))) } else { (1.0, None) }
    }
}
