//! Which feature of an edge (an endpoint or its interior) is closest to a point.

use nalgebra::SVector;

use crate::scalar::Scalar;

/// The closest feature of an edge `(e0, e1)` to a point, named as in IPC Toolkit.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PointEdgeDistanceType {
    /// The point is closest to the edge's first vertex `e0`.
    P_E0,
    /// The point is closest to the edge's second vertex `e1`.
    P_E1,
    /// The point is closest to the interior of the edge.
    P_E,
    /// Determine the closest feature with [`point_edge_distance_type`].
    #[default]
    AUTO,
}

/// The closest feature of the edge `(e0, e1)` to the point `p`, from the parameter of the
/// point's projection $t = (p - e_0) \cdot (e_1 - e_0) / \lVert e_1 - e_0 \rVert^2$:
/// `P_E0` for $t < 0$, `P_E1` for $t > 1$, `P_E` otherwise.
///
/// Decided on the real parts, so it is the same for `f64` and dual inputs. A zero-length
/// edge gives `P_E0`.
pub fn point_edge_distance_type<D: Scalar, const DIM: usize>(
    p: &SVector<D, DIM>,
    e0: &SVector<D, DIM>,
    e1: &SVector<D, DIM>,
) -> PointEdgeDistanceType {
    let (p, e0, e1) = (p.map(|x| x.re()), e0.map(|x| x.re()), e1.map(|x| x.re()));
    let e = e1 - e0;
    let e_squared = e.dot(&e);
    if e_squared == 0.0 {
        return PointEdgeDistanceType::P_E0;
    }
    // Compare r·e with 0 and |e|² rather than dividing, so the boundaries are exact.
    let projection = (p - e0).dot(&e);
    if projection < 0.0 {
        PointEdgeDistanceType::P_E0
    } else if projection > e_squared {
        PointEdgeDistanceType::P_E1
    } else {
        PointEdgeDistanceType::P_E
    }
}
