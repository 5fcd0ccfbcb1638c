//! The correction terms of the improved max approximator (Li, Kaufman, Jiang 2023,
//! "Convergent Incremental Potential Contact"), as IPC Toolkit 1.6.1 builds them for
//! `IMPROVED_MAX_APPROX`.
//!
//! The plain IPC sum counts a closest feature once per candidate that reaches it: a point
//! above a vertex of a closed fan of $k$ triangles gets $k$ copies of the vertex-vertex
//! barrier. The approximator adds lower-dimensional terms by inclusion-exclusion:
//!
//! - per face-vertex candidate $(f, p)$, $-b(p, e)$ for each edge $e$ of $f$, and $+b(p, e)$
//!   once per distinct pair $(e, p)$ those candidates reach: an edge shared by $n$ candidate
//!   faces ends with weight $1 - n$;
//! - per distinct unordered pair $\{p, q\}$ reached by those candidates (not sharing an
//!   edge), $+b(p, q)$ for each of $p$, $q$ that is an interior vertex (an endpoint of an
//!   edge of two or more faces);
//! - per edge-edge candidate $(e_a, e_b)$, $-b(e, v)$ for each of its four edge-vertex
//!   sub-pairs ($e_a$ against $e_{b0}$, $e_{b1}$; $e_b$ against $e_{a0}$, $e_{a1}$), and
//!   $+b(e, v)$ once per distinct sub-pair: a vertex with $n$ candidate edges ends with
//!   weight $1 - n$ against the other edge;
//! - in 2D, per edge-vertex candidate $(e, p)$, $-b(p, v)$ for each endpoint $v$ of $e$, and
//!   $+b(p, v)$ once per distinct ordered pair $(p, v)$.
//!
//! Each term counts only when its own squared distance is below $(\hat d + d_{min})^2$ and
//! becomes the collision of its closest features. A sub-pair of a nearly parallel
//! (mollified) edge-edge candidate keeps the pair's mollifier: it is an edge-edge collision
//! with the edge-vertex (or vertex-vertex) distance type of the sub-pair. With area
//! weighting a term with vertex $p$ of a face-vertex candidate weighs $a_p / 4$, an edge-edge
//! sub-pair with edge $e$ weighs $a_e / 4$, a 2D term with vertex $p$ weighs $a_p / 2$.
//!
//! These rules were pinned down against ipctk 1.6.1 by experiment (the face counts are per
//! candidate, not per mesh valence; the vertex term uses the interior flag, so on open
//! surfaces the sum is not exact, as in ipctk).

use super::EdgeEdgeCollision;
use super::collision_set::{Context, Resolved};
use crate::candidates::{EdgeEdgeCandidate, EdgeVertexCandidate, FaceVertexCandidate};
use crate::distance::{
    EdgeEdgeDistanceType, PointEdgeDistanceType, edge_edge_cross_squarednorm, edge_edge_mollifier_threshold,
};
use crate::mesh::point;

/// Sorted distinct pairs.
fn distinct(mut pairs: Vec<(usize, usize)>) -> Vec<(usize, usize)> {
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

impl Context<'_> {
    /// Whether `vertex` is an endpoint of an edge bounding two or more faces.
    fn is_interior_vertex(&self, vertex: usize) -> bool {
        let edge_faces = self.mesh.edge_face_adjacencies();
        self.mesh.vertex_edge_adjacencies().neighbors(vertex).iter().any(|&e| edge_faces.neighbors(e).len() >= 2)
    }

    /// The weight of a term whose vertex `vertex` comes from a face-vertex candidate.
    fn face_vertex_term_weight(&self, vertex: usize) -> f64 {
        if self.area_weighting { 0.25 * self.mesh.vertex_area(vertex) } else { 1.0 }
    }

    /// The corrections of the face-vertex candidates (3D).
    pub(super) fn face_vertex_corrections(&self, candidates: &[FaceVertexCandidate]) -> Vec<Resolved> {
        let faces_to_edges = self.mesh.faces_to_edges();
        let faces = self.mesh.faces();
        let mut out = Vec::new();
        let mut edge_pairs = Vec::with_capacity(3 * candidates.len());
        let mut vertex_pairs = Vec::with_capacity(3 * candidates.len());
        for c in candidates {
            let weight = self.face_vertex_term_weight(c.vertex_id);
            for &e in &faces_to_edges[c.face_id] {
                out.extend(self.point_edge_term::<3>(e, c.vertex_id, -weight));
                edge_pairs.push((e, c.vertex_id));
            }
            for &q in &faces[c.face_id] {
                vertex_pairs.push((c.vertex_id.min(q), c.vertex_id.max(q)));
            }
        }
        for (e, p) in distinct(edge_pairs) {
            out.extend(self.point_edge_term::<3>(e, p, self.face_vertex_term_weight(p)));
        }
        let neighbors = self.mesh.vertex_vertex_adjacencies();
        for (p, q) in distinct(vertex_pairs) {
            if neighbors.contains(p, q) || !self.point_point_active::<3>(p, q) {
                continue;
            }
            let mut weight = 0.0;
            if self.is_interior_vertex(q) {
                weight += self.face_vertex_term_weight(p);
            }
            if self.is_interior_vertex(p) {
                weight += self.face_vertex_term_weight(q);
            }
            if weight != 0.0 {
                out.push(Resolved::VertexVertex([p, q], weight));
            }
        }
        out
    }

    /// The corrections of the edge-edge candidates (3D).
    pub(super) fn edge_edge_corrections(&self, candidates: &[EdgeEdgeCandidate]) -> Vec<Resolved> {
        let edges = self.mesh.edges();
        let x = |i| point::<3>(self.vertices, i);
        let rest = |i| point::<3>(self.mesh.rest_positions(), i);
        let weight_of = |e: usize| if self.area_weighting { 0.25 * self.mesh.edge_area(e) } else { 1.0 };
        let mut out = Vec::new();
        let mut pairs = Vec::with_capacity(4 * candidates.len());
        for c in candidates {
            let (ea, eb) = (c.edge0_id, c.edge1_id);
            let ([a0, a1], [b0, b1]) = (edges[ea], edges[eb]);
            let eps_x = edge_edge_mollifier_threshold(&rest(a0), &rest(a1), &rest(b0), &rest(b1));
            let mollified = edge_edge_cross_squarednorm(&x(a0), &x(a1), &x(b0), &x(b1)) < eps_x;
            for (e, f, i, v) in [(ea, eb, 0, b0), (ea, eb, 1, b1), (eb, ea, 0, a0), (eb, ea, 1, a1)] {
                pairs.push((e, v));
                if mollified {
                    out.extend(self.mollified_edge_vertex_term(e, f, i, v, eps_x, -weight_of(e)));
                } else {
                    out.extend(self.point_edge_term::<3>(e, v, -weight_of(e)));
                }
            }
        }
        for (e, v) in distinct(pairs) {
            out.extend(self.point_edge_term::<3>(e, v, weight_of(e)));
        }
        out
    }

    /// Edge `e` against vertex `v`, the endpoint `i` of edge `f`, carried by the nearly
    /// parallel pair `(e, f)` so it keeps that pair's mollifier.
    fn mollified_edge_vertex_term(
        &self,
        e: usize,
        f: usize,
        i: usize,
        v: usize,
        eps_x: f64,
        weight: f64,
    ) -> Option<Resolved> {
        use EdgeEdgeDistanceType::*;
        let ([e0, e1], [f0, f1]) = (self.mesh.edges()[e], self.mesh.edges()[f]);
        let (point_dtype, distance) = self.edge_vertex_distance::<3>(e, v);
        if !self.is_active(distance) {
            return None;
        }
        let dtype = match (point_dtype, i) {
            (PointEdgeDistanceType::P_E0, 0) => EA0_EB0,
            (PointEdgeDistanceType::P_E0, _) => EA0_EB1,
            (PointEdgeDistanceType::P_E1, 0) => EA1_EB0,
            (PointEdgeDistanceType::P_E1, _) => EA1_EB1,
            (_, 0) => EA_EB0,
            (_, _) => EA_EB1,
        };
        Some(Resolved::EdgeEdgeCorrection(EdgeEdgeCollision {
            edge0_id: e,
            edge1_id: f,
            vertex_ids: [e0, e1, f0, f1],
            eps_x,
            dtype,
            weight,
        }))
    }

    /// The corrections of the edge-vertex candidates (2D).
    pub(super) fn edge_vertex_corrections(&self, candidates: &[EdgeVertexCandidate]) -> Vec<Resolved> {
        let edges = self.mesh.edges();
        let weight_of = |p: usize| if self.area_weighting { 0.5 * self.mesh.vertex_area(p) } else { 1.0 };
        let mut out = Vec::new();
        let mut pairs = Vec::with_capacity(2 * candidates.len());
        for c in candidates {
            for v in edges[c.edge_id] {
                pairs.push((c.vertex_id, v));
                if self.point_point_active::<2>(c.vertex_id, v) {
                    out.push(Resolved::VertexVertex([c.vertex_id, v], -weight_of(c.vertex_id)));
                }
            }
        }
        for (p, v) in distinct(pairs) {
            if self.point_point_active::<2>(p, v) {
                out.push(Resolved::VertexVertex([p, v], weight_of(p)));
            }
        }
        out
    }
}
