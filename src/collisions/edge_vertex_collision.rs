//! Edge-vertex collisions: a vertex closest to the interior of an edge, in 2D or 3D.

use nalgebra::{SMatrix, SVector};

use super::{CollisionStencil, Stencil};
use crate::distance::{point_line_distance, point_line_distance_gradient, point_line_distance_hessian};
use crate::scalar::Scalar;

/// A vertex `p` against the interior of an edge `(e0, e1)`: squared distance to the edge's
/// line, $s = \lVert (e_1 - e_0) \times (p - e_0) \rVert^2 / \lVert e_1 - e_0 \rVert^2$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeVertexCollision {
    /// The edge's row in the mesh's edge list.
    pub edge_id: usize,
    /// The vertex.
    pub vertex_id: usize,
    /// The stencil `[p, e0, e1]`: the vertex, then the edge's two vertices.
    pub vertex_ids: [usize; 3],
    /// The weight $w$.
    pub weight: f64,
}

impl Stencil for EdgeVertexCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids
    }
}

macro_rules! impl_edge_vertex {
    ($dim:literal, $n:literal) => {
        impl CollisionStencil<$n> for EdgeVertexCollision {
            fn weight(&self) -> f64 {
                self.weight
            }
            fn distance<D: Scalar>(&self, x: &SVector<D, $n>) -> D {
                let v = |i: usize| x.fixed_rows::<$dim>(i * $dim).into_owned();
                point_line_distance::<D, $dim>(&v(0), &v(1), &v(2))
            }
            #[inline(always)]
            fn distance_gradient(&self, x: &SVector<f64, $n>) -> SVector<f64, $n> {
                let v = |i: usize| x.fixed_rows::<$dim>(i * $dim).into_owned();
                point_line_distance_gradient::<$dim, $n>(&v(0), &v(1), &v(2))
            }
            fn distance_hessian(&self, x: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                let v = |i: usize| x.fixed_rows::<$dim>(i * $dim).into_owned();
                point_line_distance_hessian::<$dim, $n>(&v(0), &v(1), &v(2))
            }
        }
    };
}

impl_edge_vertex!(2, 6);
impl_edge_vertex!(3, 9);
