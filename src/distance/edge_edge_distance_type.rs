use nalgebra::Vector3;

/// Relative threshold below which two edges count as parallel:
/// $|u \times v|^2 < \tau |u|^2 |v|^2$ (the value IPC Toolkit 1.6.1 uses, found empirically).
pub const EDGE_EDGE_PARALLEL_THRESHOLD: f64 = 2.5e-16;

/// Which pair of features of two edges is closest, named as in IPC Toolkit.
///
/// `EA0_EB1` is the point-point pair (ea0, eb1), `EA_EB0` the point-edge pair (eb0, edge a),
/// `EA_EB` the line-line pair; `AUTO` asks [`edge_edge_distance_type`] to choose.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgeEdgeDistanceType {
    /// Vertex ea0 against vertex eb0.
    EA0_EB0,
    /// Vertex ea0 against vertex eb1.
    EA0_EB1,
    /// Vertex ea1 against vertex eb0.
    EA1_EB0,
    /// Vertex ea1 against vertex eb1.
    EA1_EB1,
    /// Vertex eb0 against the line of edge a.
    EA_EB0,
    /// Vertex eb1 against the line of edge a.
    EA_EB1,
    /// Vertex ea0 against the line of edge b.
    EA0_EB,
    /// Vertex ea1 against the line of edge b.
    EA1_EB,
    /// Line of edge a against line of edge b.
    EA_EB,
    /// Choose the type from the geometry.
    AUTO,
}

/// Which point-edge (or point-point) pair is closest for `p` against the edge (e0, e1), as
/// (vertex e0, vertex e1, interior) encoded into the edge-edge type the caller names.
fn point_segment_pair(
    p: &Vector3<f64>,
    e0: &Vector3<f64>,
    e1: &Vector3<f64>,
    [at_e0, at_e1, interior]: [EdgeEdgeDistanceType; 3],
) -> EdgeEdgeDistanceType {
    let e = e1 - e0;
    let t = (p - e0).dot(&e);
    if t <= 0.0 {
        at_e0
    } else if t >= e.norm_squared() {
        at_e1
    } else {
        interior
    }
}

/// The closest pair of features of edges (ea0, ea1) and (eb0, eb1), never `AUTO`.
///
/// With $u = e_{a1} - e_{a0}$, $v = e_{b1} - e_{b0}$, $w = e_{a0} - e_{b0}$ the closest points of
/// the two lines are clamped to the segments (the classical segment-segment algorithm). When
/// $|u \times v|^2 < 2.5 \cdot 10^{-16} |u|^2 |v|^2$ the edges count as parallel and
/// [`edge_edge_parallel_distance_type`] decides, so `EA_EB` (whose formula divides by
/// $|u \times v|^2$) is never returned for them. A zero-length edge is a point: the type is the
/// point-edge or point-point pair that is closest.
pub fn edge_edge_distance_type(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> EdgeEdgeDistanceType {
    use EdgeEdgeDistanceType::*;
    let u = ea1 - ea0;
    let v = eb1 - eb0;
    let w = ea0 - eb0;
    let a = u.norm_squared();
    let b = u.dot(&v);
    let c = v.norm_squared();
    let d = u.dot(&w);
    let e = v.dot(&w);

    // IPC Toolkit returns EA0_EB (EA_EB0) for a zero-length edge a (b) whatever the
    // projection; clamping to the other edge's endpoints gives the true closest pair.
    match (a == 0.0, c == 0.0) {
        (true, true) => return EA0_EB0,
        (true, false) => return point_segment_pair(ea0, eb0, eb1, [EA0_EB0, EA0_EB1, EA0_EB]),
        (false, true) => return point_segment_pair(eb0, ea0, ea1, [EA0_EB0, EA1_EB0, EA_EB0]),
        (false, false) => {}
    }

    if u.cross(&v).norm_squared() < EDGE_EDGE_PARALLEL_THRESHOLD * a * c {
        return edge_edge_parallel_distance_type(ea0, ea1, eb0, eb1);
    }

    // Closest points of the lines: s = s_num / det on edge a, t = t_num / t_den on edge b.
    let det = a * c - b * b;
    let s_num = b * e - c * d;
    let (t_num, t_den, interior) = if s_num <= 0.0 {
        (e, c, EA0_EB)
    } else if s_num >= det {
        (e + b, c, EA1_EB)
    } else {
        (a * e - b * d, det, EA_EB)
    };

    // With t clamped to an end of edge b, s is recomputed for that endpoint and clamped.
    let clamp_s = |s_num: f64, [at_ea0, at_ea1, inside]: [EdgeEdgeDistanceType; 3]| {
        if s_num <= 0.0 {
            at_ea0
        } else if s_num >= a {
            at_ea1
        } else {
            inside
        }
    };
    if t_num <= 0.0 {
        clamp_s(-d, [EA0_EB0, EA1_EB0, EA_EB0])
    } else if t_num >= t_den {
        clamp_s(b - d, [EA0_EB1, EA1_EB1, EA_EB1])
    } else {
        interior
    }
}

/// The closest pair of features of two parallel edges, never `EA_EB` nor `AUTO`.
///
/// eb0 and eb1 are projected on edge a as parameters $\alpha$, $\beta$ (edge a spans [0, 1]).
/// If the two intervals overlap, an endpoint of one edge lies over the other edge and the type
/// is that point-edge pair (eb0 first, then eb1, then ea0 or ea1 when edge b covers edge a);
/// otherwise the nearest endpoints form a point-point pair.
pub fn edge_edge_parallel_distance_type(
    ea0: &Vector3<f64>,
    ea1: &Vector3<f64>,
    eb0: &Vector3<f64>,
    eb1: &Vector3<f64>,
) -> EdgeEdgeDistanceType {
    use EdgeEdgeDistanceType::*;
    let u = ea1 - ea0;
    let a = u.norm_squared();
    if a == 0.0 {
        // Edge a is a point: only its vertex ea0 can be closest.
        return point_segment_pair(ea0, eb0, eb1, [EA0_EB0, EA0_EB1, EA0_EB]);
    }
    let alpha = (eb0 - ea0).dot(&u) / a;
    let beta = (eb1 - ea0).dot(&u) / a;
    let beta_over_a = (0.0..=1.0).contains(&beta);
    if (0.0..=1.0).contains(&alpha) {
        EA_EB0
    } else if alpha < 0.0 {
        // eb0 lies before ea0.
        if beta_over_a {
            EA_EB1
        } else if beta <= alpha {
            EA0_EB0
        } else if beta < 0.0 {
            EA0_EB1
        } else {
            EA0_EB
        }
    } else {
        // eb0 lies beyond ea1.
        if beta_over_a {
            EA_EB1
        } else if beta >= alpha {
            EA1_EB0
        } else if beta > 1.0 {
            EA1_EB1
        } else {
            EA1_EB
        }
    }
}
