//! Vertex-vertex collisions: two vertices whose closest features are themselves.

use nalgebra::{SMatrix, SVector};

use super::{CollisionStencil, Stencil};
use crate::distance::{point_point_distance, point_point_distance_gradient, point_point_distance_hessian};
use crate::scalar::Scalar;

/// Two vertices in contact; squared distance $s = \lVert p_0 - p_1 \rVert^2$ with
/// `p0`, `p1` the positions of `vertex_ids`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VertexVertexCollision {
    /// The two vertices (the stencil).
    pub vertex_ids: [usize; 2],
    /// The weight $w$.
    pub weight: f64,
}

impl Stencil for VertexVertexCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids
    }
}

macro_rules! impl_vertex_vertex {
    ($dim:literal, $n:literal) => {
        impl CollisionStencil<$n> for VertexVertexCollision {
            fn weight(&self) -> f64 {
                self.weight
            }
            fn distance<D: Scalar>(&self, x: &SVector<D, $n>) -> D {
                point_point_distance::<D, $dim>(
                    &x.fixed_rows::<$dim>(0).into_owned(),
                    &x.fixed_rows::<$dim>($dim).into_owned(),
                )
            }
            #[inline(always)]
            fn distance_gradient(&self, x: &SVector<f64, $n>) -> SVector<f64, $n> {
                point_point_distance_gradient::<$dim, $n>(
                    &x.fixed_rows::<$dim>(0).into_owned(),
                    &x.fixed_rows::<$dim>($dim).into_owned(),
                )
            }
            fn distance_hessian(&self, x: &SVector<f64, $n>) -> SMatrix<f64, $n, $n> {
                point_point_distance_hessian::<$dim, $n>(
                    &x.fixed_rows::<$dim>(0).into_owned(),
                    &x.fixed_rows::<$dim>($dim).into_owned(),
                )
            }
        }
    };
}

impl_vertex_vertex!(2, 4);
impl_vertex_vertex!(3, 6);
