//! Which feature of a triangle (a vertex, an edge or its interior) is closest to a point.

use nalgebra::{SVector, Vector3};

use super::point_edge_distance::point_edge_distance;
use super::point_edge_distance_type::{PointEdgeDistanceType, point_edge_distance_type};
use crate::scalar::Scalar;

/// The closest feature of a triangle `(t0, t1, t2)` to a point, named as in IPC Toolkit.
///
/// Edge `i` runs from `t_i` to `t_{i+1}`: `P_E0` is `t0 t1`, `P_E1` is `t1 t2`, `P_E2` is `t2 t0`.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PointTriangleDistanceType {
    /// The point is closest to vertex `t0`.
    P_T0,
    /// The point is closest to vertex `t1`.
    P_T1,
    /// The point is closest to vertex `t2`.
    P_T2,
    /// The point is closest to the interior of edge `t0 t1`.
    P_E0,
    /// The point is closest to the interior of edge `t1 t2`.
    P_E1,
    /// The point is closest to the interior of edge `t2 t0`.
    P_E2,
    /// The point is closest to the interior of the triangle.
    P_T,
    /// Determine the closest feature with [`point_triangle_distance_type`].
    #[default]
    AUTO,
}

const VERTEX_TYPES: [PointTriangleDistanceType; 3] =
    [PointTriangleDistanceType::P_T0, PointTriangleDistanceType::P_T1, PointTriangleDistanceType::P_T2];
const EDGE_TYPES: [PointTriangleDistanceType; 3] =
    [PointTriangleDistanceType::P_E0, PointTriangleDistanceType::P_E1, PointTriangleDistanceType::P_E2];

/// Triangles thinner than this relative to their longest edge (height / length, squared)
/// count as degenerate: their normal is then mostly rounding error.
const DEGENERATE_RELATIVE_HEIGHT_SQUARED: f64 = 2.5e-16;

/// Whether the triangle `(t0, t1, t2)` is degenerate (collinear or coincident vertices, up
/// to rounding): $\lVert n \rVert^2 \le 2.5 \cdot 10^{-16} \ell^4$ with
/// $n = (t_1 - t_0) \times (t_2 - t_0)$ and $\ell$ its longest edge, i.e. its height over the
/// longest edge is below $1.6 \cdot 10^{-8} \ell$ (the tolerance of the edge-edge parallel test).
pub fn is_triangle_degenerate(t0: &Vector3<f64>, t1: &Vector3<f64>, t2: &Vector3<f64>) -> bool {
    let normal = (t1 - t0).cross(&(t2 - t0));
    let longest_squared = (t1 - t0).norm_squared().max((t2 - t1).norm_squared()).max((t0 - t2).norm_squared());
    normal.norm_squared() <= DEGENERATE_RELATIVE_HEIGHT_SQUARED * longest_squared * longest_squared
}

/// The closest feature of the triangle `(t0, t1, t2)` to the point `p`, from the Voronoi
/// regions of the triangle's features.
///
/// Vertex `t_i` is closest when $(p - t_i) \cdot (t_j - t_i) \le 0$ for both other vertices
/// $t_j$; the interior of edge `(t_i, t_j)` when the projection of `p` onto the triangle's
/// plane lies outside that edge's line and its parameter along the edge is in $(0, 1)$; the
/// interior of the triangle when the projection is inside all three edges' lines; otherwise
/// (a point on a boundary between regions, where rounding failed every test above, such as a
/// point in the triangle's plane just beyond a vertex) the closest of the edges' features.
/// Decided on the real parts, so it is the same for
/// `f64` and dual inputs. A degenerate triangle ([`is_triangle_degenerate`]) has no
/// interior: the type is that of the closest of the point-edge distances to its three edges
/// (the first on ties), as a vertex or an edge type.
pub fn point_triangle_distance_type<D: Scalar>(
    p: &SVector<D, 3>,
    t0: &SVector<D, 3>,
    t1: &SVector<D, 3>,
    t2: &SVector<D, 3>,
) -> PointTriangleDistanceType {
    let p = p.map(|x| x.re());
    let t = [t0.map(|x| x.re()), t1.map(|x| x.re()), t2.map(|x| x.re())];
    if is_triangle_degenerate(&t[0], &t[1], &t[2]) {
        return closest_edge_type(&p, &t);
    }
    let normal = (t[1] - t[0]).cross(&(t[2] - t[0]));
    for i in 0..3 {
        let (ti, tj, tk) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
        let r = p - ti;
        if r.dot(&(tj - ti)) <= 0.0 && r.dot(&(tk - ti)) <= 0.0 {
            return VERTEX_TYPES[i];
        }
    }
    let mut inside = true;
    for i in 0..3 {
        let (ti, tj) = (t[i], t[(i + 1) % 3]);
        let (e, r) = (tj - ti, p - ti);
        // With the vertices counter-clockwise about the normal, the triangle lies to the
        // left of each edge; (e × r)·n < 0 puts p's projection to the right, outside.
        let outside = e.cross(&r).dot(&normal) < 0.0;
        let projection = r.dot(&e);
        if outside && projection > 0.0 && projection < e.norm_squared() {
            return EDGE_TYPES[i];
        }
        inside &= !outside;
    }
    if inside {
        PointTriangleDistanceType::P_T
    } else {
        // Outside the triangle but on the boundary between Voronoi regions, where rounding
        // failed every vertex and edge test (a point in the triangle's plane exactly beyond
        // a vertex, say): the closest boundary feature decides.
        closest_edge_type(&p, &t)
    }
}

/// The type of the closest of the point-edge distances from `p` to the triangle's edges.
fn closest_edge_type(p: &Vector3<f64>, t: &[Vector3<f64>; 3]) -> PointTriangleDistanceType {
    let mut best = (f64::INFINITY, PointTriangleDistanceType::P_T0);
    for i in 0..3 {
        let j = (i + 1) % 3;
        let distance = point_edge_distance(p, &t[i], &t[j], PointEdgeDistanceType::AUTO);
        if distance < best.0 {
            let dtype = match point_edge_distance_type(p, &t[i], &t[j]) {
                PointEdgeDistanceType::P_E0 => VERTEX_TYPES[i],
                PointEdgeDistanceType::P_E1 => VERTEX_TYPES[j],
                _ => EDGE_TYPES[i],
            };
            best = (distance, dtype);
        }
    }
    best.1
}
