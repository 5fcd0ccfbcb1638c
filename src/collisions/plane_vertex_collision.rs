//! Plane-vertex collisions: a vertex near a static plane obstacle.

use nalgebra::{SMatrix, SVector};

use super::{CollisionStencil, Stencil};
use crate::mesh::Plane;
use crate::scalar::Scalar;

/// A vertex `p` against a plane through `o` with unit normal `n`: squared distance
/// $s = (n \cdot (p - o))^2$; the plane is fixed, so only `p` is differentiated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneVertexCollision {
    /// The plane's index in the mesh's planes.
    pub plane_id: usize,
    /// The stencil `[p]`: the vertex.
    pub vertex_ids: [usize; 1],
    /// The plane.
    pub plane: Plane,
    /// The weight $w$.
    pub weight: f64,
}

impl Stencil for PlaneVertexCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids
    }
}

macro_rules! impl_plane_vertex {
    ($dim:literal) => {
        impl CollisionStencil<$dim> for PlaneVertexCollision {
            fn weight(&self) -> f64 {
                self.weight
            }
            fn distance<D: Scalar>(&self, x: &SVector<D, $dim>) -> D {
                let (o, n) = (self.plane.origin(), self.plane.normal());
                let mut s = D::from(0.0);
                for i in 0..$dim {
                    s += (x[i] - o[i]) * n[i];
                }
                s * s
            }
            #[inline(always)]
            fn distance_gradient(&self, x: &SVector<f64, $dim>) -> SVector<f64, $dim> {
                let n = SVector::<f64, $dim>::from_column_slice(self.plane.normal());
                let o = SVector::<f64, $dim>::from_column_slice(self.plane.origin());
                2.0 * n.dot(&(x - o)) * n
            }
            fn distance_hessian(&self, _x: &SVector<f64, $dim>) -> SMatrix<f64, $dim, $dim> {
                let n = SVector::<f64, $dim>::from_column_slice(self.plane.normal());
                2.0 * n * n.transpose()
            }
        }
    };
}

impl_plane_vertex!(2);
impl_plane_vertex!(3);
