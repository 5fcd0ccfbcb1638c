//! Face-vertex collisions: a vertex closest to the interior of a triangle.

use nalgebra::{SMatrix, SVector};

use super::{CollisionStencil, Stencil};
use crate::distance::{point_plane_distance, point_plane_distance_gradient, point_plane_distance_hessian};
use crate::scalar::Scalar;

/// A vertex `p` against the interior of a face `(t0, t1, t2)`: squared distance to the face's
/// plane, $s = (n \cdot (p - t_0))^2 / \lVert n \rVert^2$, $n = (t_1 - t_0) \times (t_2 - t_0)$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceVertexCollision {
    /// The face's row in the mesh's face list.
    pub face_id: usize,
    /// The vertex.
    pub vertex_id: usize,
    /// The stencil `[p, t0, t1, t2]`: the vertex, then the face's three vertices.
    pub vertex_ids: [usize; 4],
    /// The weight $w$.
    pub weight: f64,
}

impl Stencil for FaceVertexCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids
    }
}

impl CollisionStencil<12> for FaceVertexCollision {
    fn weight(&self) -> f64 {
        self.weight
    }
    #[inline(always)]
    fn distance<D: Scalar>(&self, x: &SVector<D, 12>) -> D {
        let v = |i: usize| x.fixed_rows::<3>(i * 3).into_owned();
        point_plane_distance(&v(0), &v(1), &v(2), &v(3))
    }
    #[inline(always)]
    fn distance_gradient(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let v = |i: usize| x.fixed_rows::<3>(i * 3).into_owned();
        point_plane_distance_gradient(&v(0), &v(1), &v(2), &v(3))
    }
    fn distance_hessian(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
        let v = |i: usize| x.fixed_rows::<3>(i * 3).into_owned();
        point_plane_distance_hessian(&v(0), &v(1), &v(2), &v(3))
    }
}
