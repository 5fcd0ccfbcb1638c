//! Edge-edge collisions: two edges closest in their interiors, or nearly parallel ones
//! (mollified, whatever their closest features).

use nalgebra::{SMatrix, SVector};

use super::{CollisionStencil, Stencil};
use crate::distance::{
    EdgeEdgeDistanceType, edge_edge_cross_squarednorm, edge_edge_cross_squarednorm_gradient, edge_edge_distance,
    edge_edge_distance_gradient, edge_edge_distance_hessian, edge_edge_mollifier, edge_edge_mollifier_gradient,
    edge_edge_mollifier_hessian, mollifier, mollifier_derivative,
};
use crate::scalar::Scalar;

/// Two edges `(ea0, ea1)`, `(eb0, eb1)` in contact: squared distance
/// [`edge_edge_distance`] of type `dtype` (`EA_EB`, the line-line distance, unless the pair is
/// nearly parallel), times the mollifier $m(x)$ with $x = \lVert (e_{a1} - e_{a0}) \times
/// (e_{b1} - e_{b0}) \rVert^2$ and threshold `eps_x` $= 10^{-3} \lVert e_a^{rest} \rVert^2
/// \lVert e_b^{rest} \rVert^2$.
///
/// A pair with $x <$ `eps_x` at build stays an edge-edge collision (so its mollifier smooths
/// the switch of type), keeping the distance type of its closest features.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeEdgeCollision {
    /// The first edge's row in the mesh's edge list.
    pub edge0_id: usize,
    /// The second edge's row.
    pub edge1_id: usize,
    /// The stencil `[ea0, ea1, eb0, eb1]`.
    pub vertex_ids: [usize; 4],
    /// The mollifier threshold $\epsilon_x$, from rest positions.
    pub eps_x: f64,
    /// The distance type the squared distance is computed with.
    pub dtype: EdgeEdgeDistanceType,
    /// The weight $w$.
    pub weight: f64,
}

impl Stencil for EdgeEdgeCollision {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertex_ids
    }
}

fn split<D: Scalar>(x: &SVector<D, 12>) -> [SVector<D, 3>; 4] {
    std::array::from_fn(|i| x.fixed_rows::<3>(i * 3).into_owned())
}

impl CollisionStencil<12> for EdgeEdgeCollision {
    fn weight(&self) -> f64 {
        self.weight
    }
    #[inline(always)]
    fn distance<D: Scalar>(&self, x: &SVector<D, 12>) -> D {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_distance(&a0, &a1, &b0, &b1, self.dtype)
    }
    #[inline(always)]
    fn distance_gradient(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_distance_gradient(&a0, &a1, &b0, &b1, self.dtype)
    }
    fn distance_hessian(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_distance_hessian(&a0, &a1, &b0, &b1, self.dtype)
    }
    fn is_mollified(&self) -> bool {
        true
    }
    #[inline(always)]
    fn mollifier<D: Scalar>(&self, x: &SVector<D, 12>) -> D {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_mollifier(&a0, &a1, &b0, &b1, self.eps_x)
    }
    #[inline(always)]
    fn mollifier_gradient(&self, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_mollifier_gradient(&a0, &a1, &b0, &b1, self.eps_x)
    }
    fn mollifier_hessian(&self, x: &SVector<f64, 12>) -> SMatrix<f64, 12, 12> {
        let [a0, a1, b0, b1] = split(x);
        edge_edge_mollifier_hessian(&a0, &a1, &b0, &b1, self.eps_x)
    }
    /// The cross product's squared norm once for both; as [`edge_edge_mollifier`] and
    /// [`edge_edge_mollifier_gradient`] (the same roundings).
    #[inline(always)]
    fn mollifier_with_gradient(&self, x: &SVector<f64, 12>) -> (f64, Option<SVector<f64, 12>>) {
        let [a0, a1, b0, b1] = split(x);
        let c = edge_edge_cross_squarednorm(&a0, &a1, &b0, &b1);
        if c >= self.eps_x {
            return (1.0, None);
        }
        let gradient = mollifier_derivative(c, self.eps_x) * edge_edge_cross_squarednorm_gradient(&a0, &a1, &b0, &b1);
        (mollifier(c, self.eps_x), Some(gradient))
    }
}
