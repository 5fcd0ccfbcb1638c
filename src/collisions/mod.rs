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
    fn gather<const N: usize>(&self, vertices: &[f64]) -> SVector<f64, N> {
        let ids = self.vertex_ids();
        let dim = N / ids.len();
        SVector::from_fn(|i, _| vertices[ids[i / dim] * dim + i % dim])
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
    fn mollifier_gradient(&self, _x: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::zeros()
    }
    /// $\nabla^2 m(x)$.
    fn mollifier_hessian(&self, _x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        SMatrix::zeros()
    }
}
