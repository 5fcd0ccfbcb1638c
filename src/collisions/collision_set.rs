//! The collision set of a mesh: build from the broad phase or from candidates, typed
//! accessors, and the minimum distance.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::{
    CollisionStencil, EdgeEdgeCollision, EdgeVertexCollision, FaceVertexCollision, PlaneVertexCollision,
    VertexVertexCollision,
};
use crate::broad_phase::BroadPhaseMethod;
use crate::candidates::{
    AllPairs, Candidates, EdgeEdgeCandidate, EdgeVertexCandidate, FaceVertexCandidate, PairFilter,
    VertexVertexCandidate,
};
use crate::distance::{
    EdgeEdgeDistanceType, PointEdgeDistanceType, PointTriangleDistanceType, edge_edge_cross_squarednorm,
    edge_edge_distance, edge_edge_distance_type, edge_edge_mollifier_threshold, point_edge_distance,
    point_edge_distance_type, point_point_distance, point_triangle_distance, point_triangle_distance_type,
};
use crate::error::{Error, Result, check_dhat, check_dmin};
use crate::mesh::{CollisionMesh, point};

/// How a collision set weighs its collisions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CollisionSetOptions {
    /// Scale each collision by the areas of its elements, as IPC Toolkit does: a
    /// vertex-vertex candidate by $(a_{v_0} + a_{v_1}) / 2$, an edge-vertex candidate by
    /// $a_v / 2$, an edge-edge candidate by $(a_{e_a} + a_{e_b}) / 4$, a face-vertex candidate
    /// by $a_v / 4$ and a plane-vertex pair by $a_v / 2$ (vertex and edge areas of
    /// [`CollisionMesh::vertex_areas`] and [`CollisionMesh::edge_areas`]); a demoted candidate
    /// keeps its candidate's weight.
    pub use_area_weighting: bool,
    /// Use the improved max approximator of Li et al. 2023, as IPC Toolkit 1.6.1's
    /// `IMPROVED_MAX_APPROX` builds it: correction terms of lower-dimensional collisions
    /// (some with negative weights) are added so that features shared by several candidates
    /// are not counted several times; see [`Collisions::from_candidates`]. Supported for
    /// triangle surfaces (with codimensional vertices) in 3D and polylines in 2D.
    pub use_improved_max_approximator: bool,
}

/// The collisions of a mesh at some positions: every pair of elements closer than the
/// activation distance, by the type of its closest features.
///
/// Remembers the mesh's sizes and dimension, so potentials can refuse a different mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Collisions {
    options: CollisionSetOptions,
    vv: Vec<VertexVertexCollision>,
    ev: Vec<EdgeVertexCollision>,
    ee: Vec<EdgeEdgeCollision>,
    fv: Vec<FaceVertexCollision>,
    pv: Vec<PlaneVertexCollision>,
    dim: usize,
    mesh_sizes: [usize; 4],
    dhat: f64,
    dmin: f64,
}

/// A candidate (or an improved-max-approximator correction term) resolved to the type of its
/// closest features, before merging.
pub(super) enum Resolved {
    VertexVertex([usize; 2], f64),
    EdgeVertex(EdgeVertexCollision),
    EdgeEdge(EdgeEdgeCollision),
    /// A correction term of the improved max approximator carried by a nearly parallel
    /// edge pair: the edge `edge0_id` against one vertex (`dtype`) of edge `edge1_id`.
    EdgeEdgeCorrection(EdgeEdgeCollision),
    FaceVertex(FaceVertexCollision),
}

/// What each candidate needs: positions, the mesh, the activity threshold and the options.
pub(super) struct Context<'a> {
    pub(super) mesh: &'a CollisionMesh,
    pub(super) vertices: &'a [f64],
    /// $(\hat d + d_{min})^2$: a pair is active below it.
    pub(super) active_below: f64,
    pub(super) area_weighting: bool,
}

impl<'a> Context<'a> {
    fn new(mesh: &'a CollisionMesh, vertices: &'a [f64], dhat: f64, dmin: f64, options: CollisionSetOptions) -> Self {
        Self { mesh, vertices, active_below: (dhat + dmin) * (dhat + dmin), area_weighting: options.use_area_weighting }
    }

    /// Whether a pair at `squared_distance` is active (closer than $\hat d + d_{min}$).
    pub(super) fn is_active(&self, squared_distance: f64) -> bool {
        squared_distance < self.active_below
    }

    pub(super) fn edge_vertex(&self, edge_id: usize, vertex_id: usize, weight: f64) -> Resolved {
        let [e0, e1] = self.mesh.edges()[edge_id];
        Resolved::EdgeVertex(EdgeVertexCollision { edge_id, vertex_id, vertex_ids: [vertex_id, e0, e1], weight })
    }

    fn vertex_vertex_distance<const DIM: usize>(&self, v0: usize, v1: usize) -> f64 {
        point_point_distance(&point::<DIM>(self.vertices, v0), &point::<DIM>(self.vertices, v1))
    }

    pub(super) fn point_point_active<const DIM: usize>(&self, v0: usize, v1: usize) -> bool {
        self.is_active(self.vertex_vertex_distance::<DIM>(v0, v1))
    }

    fn vertex_vertex_candidate<const DIM: usize>(&self, c: &VertexVertexCandidate) -> Option<Resolved> {
        let (v0, v1) = (c.vertex0_id, c.vertex1_id);
        self.point_point_active::<DIM>(v0, v1).then(|| {
            let weight =
                if self.area_weighting { 0.5 * (self.mesh.vertex_area(v0) + self.mesh.vertex_area(v1)) } else { 1.0 };
            Resolved::VertexVertex([v0, v1], weight)
        })
    }

    /// The squared distance of vertex `v` to edge `edge_id`, and its type.
    pub(super) fn edge_vertex_distance<const DIM: usize>(
        &self,
        edge_id: usize,
        v: usize,
    ) -> (PointEdgeDistanceType, f64) {
        let [e0, e1] = self.mesh.edges()[edge_id];
        let (p, a, b) =
            (point::<DIM>(self.vertices, v), point::<DIM>(self.vertices, e0), point::<DIM>(self.vertices, e1));
        let dtype = point_edge_distance_type(&p, &a, &b);
        (dtype, point_edge_distance(&p, &a, &b, dtype))
    }

    /// Vertex `vertex` against edge `edge_id` with weight `weight`, as the collision of its
    /// closest features, or nothing if inactive.
    pub(super) fn point_edge_term<const DIM: usize>(
        &self,
        edge_id: usize,
        vertex: usize,
        weight: f64,
    ) -> Option<Resolved> {
        let [e0, e1] = self.mesh.edges()[edge_id];
        let (dtype, distance) = self.edge_vertex_distance::<DIM>(edge_id, vertex);
        if !self.is_active(distance) {
            return None;
        }
        Some(match dtype {
            PointEdgeDistanceType::P_E0 => Resolved::VertexVertex([vertex, e0], weight),
            PointEdgeDistanceType::P_E1 => Resolved::VertexVertex([vertex, e1], weight),
            _ => self.edge_vertex(edge_id, vertex, weight),
        })
    }

    fn edge_vertex_candidate<const DIM: usize>(&self, c: &EdgeVertexCandidate) -> Option<Resolved> {
        let v = c.vertex_id;
        let weight = if self.area_weighting { 0.5 * self.mesh.vertex_area(v) } else { 1.0 };
        self.point_edge_term::<DIM>(c.edge_id, v, weight)
    }

    /// The positions of edges `edge0_id` and `edge1_id`, their squared distance and its type.
    fn edge_edge_distance(&self, edge0_id: usize, edge1_id: usize) -> ([Vector3<f64>; 4], EdgeEdgeDistanceType, f64) {
        let edges = self.mesh.edges();
        let ([a0, a1], [b0, b1]) = (edges[edge0_id], edges[edge1_id]);
        let x = |i| point::<3>(self.vertices, i);
        let (ea0, ea1, eb0, eb1) = (x(a0), x(a1), x(b0), x(b1));
        let dtype = edge_edge_distance_type(&ea0, &ea1, &eb0, &eb1);
        let distance = edge_edge_distance(&ea0, &ea1, &eb0, &eb1, dtype);
        ([ea0, ea1, eb0, eb1], dtype, distance)
    }

    fn edge_edge_candidate(&self, c: &EdgeEdgeCandidate) -> Option<Resolved> {
        let edges = self.mesh.edges();
        let ([a0, a1], [b0, b1]) = (edges[c.edge0_id], edges[c.edge1_id]);
        let ([ea0, ea1, eb0, eb1], dtype, distance) = self.edge_edge_distance(c.edge0_id, c.edge1_id);
        if !self.is_active(distance) {
            return None;
        }
        let rest = |i| point::<3>(self.mesh.rest_positions(), i);
        let eps_x = edge_edge_mollifier_threshold(&rest(a0), &rest(a1), &rest(b0), &rest(b1));
        let weight = if self.area_weighting {
            0.25 * (self.mesh.edge_area(c.edge0_id) + self.mesh.edge_area(c.edge1_id))
        } else {
            1.0
        };
        let edge_edge = |dtype| {
            Resolved::EdgeEdge(EdgeEdgeCollision {
                edge0_id: c.edge0_id,
                edge1_id: c.edge1_id,
                vertex_ids: [a0, a1, b0, b1],
                eps_x,
                dtype,
                weight,
            })
        };
        // Nearly parallel pairs stay edge-edge whatever their closest features, so the
        // mollifier can take the barrier smoothly to zero as the edges become parallel.
        if edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1) < eps_x {
            return Some(edge_edge(dtype));
        }
        use EdgeEdgeDistanceType::*;
        Some(match dtype {
            EA0_EB0 => Resolved::VertexVertex([a0, b0], weight),
            EA0_EB1 => Resolved::VertexVertex([a0, b1], weight),
            EA1_EB0 => Resolved::VertexVertex([a1, b0], weight),
            EA1_EB1 => Resolved::VertexVertex([a1, b1], weight),
            EA_EB0 => self.edge_vertex(c.edge0_id, b0, weight),
            EA_EB1 => self.edge_vertex(c.edge0_id, b1, weight),
            EA0_EB => self.edge_vertex(c.edge1_id, a0, weight),
            EA1_EB => self.edge_vertex(c.edge1_id, a1, weight),
            EA_EB | AUTO => edge_edge(EA_EB),
        })
    }

    /// The squared distance of vertex `v` to face `face_id`, and its type.
    fn face_vertex_distance(&self, face_id: usize, v: usize) -> (PointTriangleDistanceType, f64) {
        let face = self.mesh.faces()[face_id];
        let x = |i| point::<3>(self.vertices, i);
        let (p, t0, t1, t2) = (x(v), x(face[0]), x(face[1]), x(face[2]));
        let dtype = point_triangle_distance_type(&p, &t0, &t1, &t2);
        (dtype, point_triangle_distance(&p, &t0, &t1, &t2, dtype))
    }

    fn face_vertex_candidate(&self, c: &FaceVertexCandidate) -> Option<Resolved> {
        let face = self.mesh.faces()[c.face_id];
        let v = c.vertex_id;
        let (dtype, distance) = self.face_vertex_distance(c.face_id, v);
        if !self.is_active(distance) {
            return None;
        }
        let weight = if self.area_weighting { 0.25 * self.mesh.vertex_area(v) } else { 1.0 };
        let face_edges = self.mesh.faces_to_edges()[c.face_id];
        use PointTriangleDistanceType::*;
        Some(match dtype {
            P_T0 => Resolved::VertexVertex([v, face[0]], weight),
            P_T1 => Resolved::VertexVertex([v, face[1]], weight),
            P_T2 => Resolved::VertexVertex([v, face[2]], weight),
            P_E0 => self.edge_vertex(face_edges[0], v, weight),
            P_E1 => self.edge_vertex(face_edges[1], v, weight),
            P_E2 => self.edge_vertex(face_edges[2], v, weight),
            P_T | AUTO => Resolved::FaceVertex(FaceVertexCollision {
                face_id: c.face_id,
                vertex_id: v,
                vertex_ids: [v, face[0], face[1], face[2]],
                weight,
            }),
        })
    }
}

/// The activity test of the candidate functions above, made in the broad phase: a pair it
/// fails would be dropped by them, so it is never listed.
impl PairFilter for Context<'_> {
    fn vertex_vertex(&self, vertex0: usize, vertex1: usize) -> bool {
        match self.mesh.dim() {
            2 => self.point_point_active::<2>(vertex0, vertex1),
            _ => self.point_point_active::<3>(vertex0, vertex1),
        }
    }
    fn edge_vertex(&self, edge: usize, vertex: usize) -> bool {
        let (_, distance) = match self.mesh.dim() {
            2 => self.edge_vertex_distance::<2>(edge, vertex),
            _ => self.edge_vertex_distance::<3>(edge, vertex),
        };
        self.is_active(distance)
    }
    fn edge_edge(&self, edge0: usize, edge1: usize) -> bool {
        self.is_active(self.edge_edge_distance(edge0, edge1).2)
    }
    fn face_vertex(&self, face: usize, vertex: usize) -> bool {
        self.is_active(self.face_vertex_distance(face, vertex).1)
    }
}

fn check_candidate_ids<T>(name: &str, list: &[T], ids: impl Fn(&T) -> [(usize, usize, &'static str); 2]) -> Result<()> {
    for (index, candidate) in list.iter().enumerate() {
        for (id, len, what) in ids(candidate) {
            if id >= len {
                return Err(Error::OutOfRange {
                    name: name.to_owned(),
                    reason: format!("candidate {index} refers to {what} {id}, but the mesh has {len}"),
                });
            }
        }
    }
    Ok(())
}

impl Collisions {
    /// The collisions of `mesh` at `vertices` (flat row-major, [`CollisionMesh::ndof`] values)
    /// with activation distance `dhat` and thickness `dmin`, candidates found by `method`
    /// with inflation $(\hat d + d_{min}) / 2$; unweighted.
    pub fn build(
        mesh: &CollisionMesh,
        vertices: &[f64],
        dhat: f64,
        dmin: f64,
        method: BroadPhaseMethod,
    ) -> Result<Self> {
        Self::build_with_options(mesh, vertices, dhat, dmin, method, CollisionSetOptions::default())
    }

    /// [`Collisions::build`] with the weighting of `options`.
    pub fn build_with_options(
        mesh: &CollisionMesh,
        vertices: &[f64],
        dhat: f64,
        dmin: f64,
        method: BroadPhaseMethod,
        options: CollisionSetOptions,
    ) -> Result<Self> {
        check_build_arguments(mesh, vertices, dhat, dmin, options)?;
        // One entry into the thread pool for the broad and the narrow phase's loops.
        crate::parallel::in_thread_pool(|| {
            let inflation = 0.5 * (dhat + dmin);
            // The broad phase lists only the pairs within the activation distance (most of the
            // overlapping ones are not), by the test `from_candidates` makes. The improved max
            // approximator's correction terms are taken over all candidates, so it gets them all.
            let candidates = if options.use_improved_max_approximator {
                Candidates::build_for_checked_mesh(mesh, vertices, None, inflation, method, &AllPairs)?
            } else {
                let near = Context::new(mesh, vertices, dhat, dmin, options);
                Candidates::build_for_checked_mesh(mesh, vertices, None, inflation, method, &near)?
            };
            Self::from_candidates(&candidates, mesh, vertices, dhat, dmin, options)
        })
    }

    /// The collisions among `candidates` (of `mesh`) at `vertices`: each candidate within
    /// $\hat d + d_{min}$ becomes the collision of its closest features; duplicates merge by
    /// summing weights. Plane-vertex pairs come from [`CollisionMesh::planes`].
    ///
    /// With `options.use_improved_max_approximator`, correction terms are added as IPC
    /// Toolkit 1.6.1 does (per face-vertex candidate minus its edges, per edge-edge candidate
    /// minus its four edge-vertex sub-pairs, per 2D edge-vertex candidate minus its
    /// endpoints, each distinct lower-dimensional pair added back once, plus interior
    /// vertices), so collisions may have negative weights, and terms that cancel leave no
    /// collision. Edge-edge terms merge by (unordered edge pair, distance type), as ipctk does;
    /// the result then depends on each edge-edge candidate's edge order, and equals ipctk's
    /// for candidates ordered smaller edge first (diffipc's broad phases, ipctk's HashGrid).
    /// Fails for 3D edge-vertex or 2D vertex-vertex (codimensional) candidates.
    pub fn from_candidates(
        candidates: &Candidates,
        mesh: &CollisionMesh,
        vertices: &[f64],
        dhat: f64,
        dmin: f64,
        options: CollisionSetOptions,
    ) -> Result<Self> {
        check_build_arguments(mesh, vertices, dhat, dmin, options)?;
        let (nv, ne, nf) = (mesh.num_vertices(), mesh.num_edges(), mesh.num_faces());
        check_candidate_ids("candidates.vv", &candidates.vv, |c| {
            [(c.vertex0_id, nv, "vertex"), (c.vertex1_id, nv, "vertex")]
        })?;
        check_candidate_ids("candidates.ev", &candidates.ev, |c| {
            [(c.edge_id, ne, "edge"), (c.vertex_id, nv, "vertex")]
        })?;
        check_candidate_ids("candidates.ee", &candidates.ee, |c| [(c.edge0_id, ne, "edge"), (c.edge1_id, ne, "edge")])?;
        check_candidate_ids("candidates.fv", &candidates.fv, |c| {
            [(c.face_id, nf, "face"), (c.vertex_id, nv, "vertex")]
        })?;
        if mesh.dim() == 2 && !(candidates.ee.is_empty() && candidates.fv.is_empty()) {
            return Err(Error::OutOfRange {
                name: "candidates".into(),
                reason: "a 2D mesh has only vertex-vertex and edge-vertex candidates".into(),
            });
        }

        let improved = options.use_improved_max_approximator;
        if improved && (!candidates.ev.is_empty() && mesh.dim() == 3 || !candidates.vv.is_empty() && mesh.dim() == 2) {
            return Err(Error::OutOfRange {
                name: "use_improved_max_approximator".into(),
                reason: "the improved max approximator supports face-vertex, edge-edge and codimensional vertex-vertex \
                         candidates in 3D and edge-vertex candidates in 2D, not codimensional edges (3D) or vertices (2D)"
                    .into(),
            });
        }
        let context = Context::new(mesh, vertices, dhat, dmin, options);
        let mut resolved: Vec<Resolved> = Vec::new();
        if mesh.dim() == 2 {
            resolved.par_extend(candidates.vv.par_iter().filter_map(|c| context.vertex_vertex_candidate::<2>(c)));
            resolved.par_extend(candidates.ev.par_iter().filter_map(|c| context.edge_vertex_candidate::<2>(c)));
        } else {
            resolved.par_extend(candidates.vv.par_iter().filter_map(|c| context.vertex_vertex_candidate::<3>(c)));
            resolved.par_extend(candidates.ev.par_iter().filter_map(|c| context.edge_vertex_candidate::<3>(c)));
            resolved.par_extend(candidates.ee.par_iter().filter_map(|c| context.edge_edge_candidate(c)));
            resolved.par_extend(candidates.fv.par_iter().filter_map(|c| context.face_vertex_candidate(c)));
        }
        if improved {
            if mesh.dim() == 2 {
                resolved.extend(context.edge_vertex_corrections(&candidates.ev));
            } else {
                resolved.extend(context.face_vertex_corrections(&candidates.fv));
                resolved.extend(context.edge_edge_corrections(&candidates.ee));
            }
        }

        let mut collisions =
            Collisions { options, dim: mesh.dim(), mesh_sizes: mesh_sizes(mesh), dhat, dmin, ..Default::default() };
        let mut vv_raw = Vec::new();
        let mut ev_raw = Vec::new();
        let mut ee_raw = Vec::new();
        for r in resolved {
            match r {
                Resolved::VertexVertex([a, b], weight) => vv_raw.push(([a.min(b), a.max(b)], weight)),
                Resolved::EdgeVertex(c) => ev_raw.push(c),
                Resolved::EdgeEdge(c) if improved => ee_raw.push((0u8, c)),
                Resolved::EdgeEdge(c) => collisions.ee.push(c),
                // A correction not met by a candidate's collision takes the orientation with
                // the smaller edge first when both orientations meet, as ipctk does.
                Resolved::EdgeEdgeCorrection(c) => ee_raw.push((1 + u8::from(c.edge0_id > c.edge1_id), c)),
                Resolved::FaceVertex(c) => collisions.fv.push(c),
            }
        }
        // The same closest features reached from several candidates (or correction terms)
        // are one collision whose weight is the sum of theirs; terms that cancel (to
        // rounding, with area weighting) leave no collision.
        vv_raw.par_sort_by_key(|&(ids, _)| ids);
        collisions.vv = merge(
            vv_raw,
            |(ids, _)| *ids,
            |(_, w)| w,
            |(ids, weight)| VertexVertexCollision { vertex_ids: ids, weight },
        );
        ev_raw.par_sort_by_key(|c| (c.edge_id, c.vertex_id));
        collisions.ev = merge(ev_raw, |c| (c.edge_id, c.vertex_id), |c| &mut c.weight, |c| c);
        if improved {
            // ipctk 1.6.1 keys edge-edge collisions by the unordered edge pair and the
            // distance type without swapping the type with the edges, so a correction
            // "edge b against vertex i of edge a" merges with "edge a against vertex i of
            // edge b"; replicated so that the potentials agree.
            let key = |c: &EdgeEdgeCollision| (c.edge0_id.min(c.edge1_id), c.edge0_id.max(c.edge1_id), c.dtype as u8);
            ee_raw.par_sort_by_key(|(priority, c)| (key(c), *priority));
            collisions.ee = merge(ee_raw, |(_, c)| key(c), |(_, c)| &mut c.weight, |(_, c)| c);
        }
        collisions.pv = plane_vertex_collisions(mesh, vertices, &context);
        Ok(collisions)
    }

    /// The options the set was built with.
    pub fn options(&self) -> CollisionSetOptions {
        self.options
    }

    /// The activation distance $\hat d$ the set was built with.
    pub fn dhat(&self) -> f64 {
        self.dhat
    }

    /// The thickness $d_{min}$ the set was built with.
    pub fn dmin(&self) -> f64 {
        self.dmin
    }

    /// The dimension of the mesh the set was built for (0 for an empty default set).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The vertex-vertex collisions, sorted by vertex ids (smaller id first).
    pub fn vv(&self) -> &[VertexVertexCollision] {
        &self.vv
    }

    /// The edge-vertex collisions, sorted by (edge, vertex).
    pub fn ev(&self) -> &[EdgeVertexCollision] {
        &self.ev
    }

    /// The edge-edge collisions (3D).
    pub fn ee(&self) -> &[EdgeEdgeCollision] {
        &self.ee
    }

    /// The face-vertex collisions (3D).
    pub fn fv(&self) -> &[FaceVertexCollision] {
        &self.fv
    }

    /// The plane-vertex collisions.
    pub fn pv(&self) -> &[PlaneVertexCollision] {
        &self.pv
    }

    /// The number of collisions of all types.
    pub fn len(&self) -> usize {
        self.vv.len() + self.ev.len() + self.ee.len() + self.fv.len() + self.pv.len()
    }

    /// Whether there is no collision.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Fails unless `mesh` has the dimension and the numbers of vertices, edges, faces and
    /// planes of the mesh this set was built for.
    pub fn check_mesh(&self, mesh: &CollisionMesh) -> Result<()> {
        if self.dim == 0 && self.is_empty() {
            return Ok(());
        }
        let sizes = mesh_sizes(mesh);
        if mesh.dim() != self.dim || sizes != self.mesh_sizes {
            return Err(Error::Shape {
                name: "mesh".into(),
                expected: format!(
                    "the mesh the collisions were built for ({}D, {} vertices, {} edges, {} faces, {} planes)",
                    self.dim, self.mesh_sizes[0], self.mesh_sizes[1], self.mesh_sizes[2], self.mesh_sizes[3]
                ),
                got: format!(
                    "{}D, {} vertices, {} edges, {} faces, {} planes",
                    mesh.dim(),
                    sizes[0],
                    sizes[1],
                    sizes[2],
                    sizes[3]
                ),
            });
        }
        Ok(())
    }

    /// The smallest squared distance $s$ over all collisions at `vertices` (each by its
    /// collision type, as IPC Toolkit), or infinity without collisions.
    pub fn compute_minimum_distance(&self, mesh: &CollisionMesh, vertices: &[f64]) -> Result<f64> {
        self.check_mesh(mesh)?;
        mesh.check_vertices("vertices", vertices)?;
        Ok(match self.dim {
            2 => self.minimum_distance_dim::<2, 4, 6>(vertices),
            _ => self.minimum_distance_dim::<3, 6, 9>(vertices),
        })
    }

    fn minimum_distance_dim<const DIM: usize, const NVV: usize, const NEV: usize>(&self, vertices: &[f64]) -> f64
    where
        VertexVertexCollision: CollisionStencil<NVV>,
        EdgeVertexCollision: CollisionStencil<NEV>,
        PlaneVertexCollision: CollisionStencil<DIM>,
    {
        fn min_over<const N: usize, C: CollisionStencil<N>>(list: &[C], vertices: &[f64]) -> f64 {
            list.par_iter().map(|c| c.distance(&c.gather::<N>(vertices))).reduce(|| f64::INFINITY, f64::min)
        }
        let mut minimum = min_over::<NVV, _>(&self.vv, vertices)
            .min(min_over::<NEV, _>(&self.ev, vertices))
            .min(min_over::<DIM, _>(&self.pv, vertices));
        if DIM == 3 {
            minimum = minimum.min(min_over::<12, _>(&self.ee, vertices)).min(min_over::<12, _>(&self.fv, vertices));
        }
        minimum
    }
}

/// Merges runs of equal `key` in `sorted` by summing weights (the first item of a run is
/// kept otherwise) and drops merged weights that cancel to rounding: $|w| \le 10^{-12}
/// \sum_i |w_i|$.
fn merge<T, K: PartialEq, C>(
    sorted: Vec<T>,
    key: impl Fn(&T) -> K,
    weight: impl Fn(&mut T) -> &mut f64,
    finish: impl Fn(T) -> C,
) -> Vec<C> {
    let mut out = Vec::new();
    let mut keep = |mut item: T, magnitude: f64| {
        if weight(&mut item).abs() > 1e-12 * magnitude {
            out.push(finish(item));
        }
    };
    let mut current: Option<(T, f64)> = None;
    for mut item in sorted {
        match current.as_mut() {
            Some((first, magnitude)) if key(first) == key(&item) => {
                let w = *weight(&mut item);
                *weight(first) += w;
                *magnitude += w.abs();
            }
            _ => {
                let magnitude = weight(&mut item).abs();
                if let Some((done, m)) = current.replace((item, magnitude)) {
                    keep(done, m);
                }
            }
        }
    }
    if let Some((done, m)) = current {
        keep(done, m);
    }
    out
}

fn mesh_sizes(mesh: &CollisionMesh) -> [usize; 4] {
    [mesh.num_vertices(), mesh.num_edges(), mesh.num_faces(), mesh.planes().len()]
}

fn check_build_arguments(
    mesh: &CollisionMesh,
    vertices: &[f64],
    dhat: f64,
    dmin: f64,
    options: CollisionSetOptions,
) -> Result<()> {
    mesh.check_vertices("vertices", vertices)?;
    check_dhat(dhat)?;
    check_dmin(dmin)?;
    let _ = options;
    Ok(())
}

fn plane_vertex_collisions(mesh: &CollisionMesh, vertices: &[f64], context: &Context) -> Vec<PlaneVertexCollision> {
    let dim = mesh.dim();
    let mut out = Vec::new();
    for (plane_id, plane) in mesh.planes().iter().enumerate() {
        out.par_extend((0..mesh.num_vertices()).into_par_iter().filter_map(|v| {
            let signed = plane.signed_distance(&vertices[v * dim..(v + 1) * dim]);
            (signed * signed < context.active_below).then(|| PlaneVertexCollision {
                plane_id,
                vertex_ids: [v],
                plane: *plane,
                weight: if context.area_weighting { 0.5 * mesh.vertex_area(v) } else { 1.0 },
            })
        }));
    }
    out
}

/// Taking a set apart and putting it back together exactly (serialization, e.g. Python
/// pickling): the parts are what [`Collisions::build`] leaves, list for list.
impl Collisions {
    /// The numbers of vertices, edges, faces and planes of the mesh the set was built for.
    pub fn mesh_sizes(&self) -> [usize; 4] {
        self.mesh_sizes
    }

    /// A set from its parts (as the accessors return them), for the mesh of dimension `dim`
    /// (2 or 3; 0 for an empty default set) with `mesh_sizes` = [vertices, edges, faces,
    /// planes]; `dhat` (a distance) and `dmin` the build's.
    ///
    /// Nothing is recomputed, so the parts are checked instead: every id in range for
    /// `mesh_sizes`, stencils with the vertices their kind names, no edge-edge or face-vertex
    /// collision in 2D, planes of dimension `dim`, and finite weights, `eps_x`, `dhat`, `dmin`.
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts(
        options: CollisionSetOptions,
        vv: Vec<VertexVertexCollision>,
        ev: Vec<EdgeVertexCollision>,
        ee: Vec<EdgeEdgeCollision>,
        fv: Vec<FaceVertexCollision>,
        pv: Vec<PlaneVertexCollision>,
        dim: usize,
        mesh_sizes: [usize; 4],
        dhat: f64,
        dmin: f64,
    ) -> Result<Self> {
        let set = Self { options, vv, ev, ee, fv, pv, dim, mesh_sizes, dhat, dmin };
        set.check_parts()?;
        Ok(set)
    }

    fn check_parts(&self) -> Result<()> {
        let out_of_range = |name: &str, reason: String| Err(Error::OutOfRange { name: name.to_owned(), reason });
        if !(self.dim == 2 || self.dim == 3 || (self.dim == 0 && self.is_empty())) {
            return out_of_range("dim", format!("must be 2 or 3, got {}", self.dim));
        }
        if self.dim == 2 && !(self.ee.is_empty() && self.fv.is_empty()) {
            return out_of_range("ee, fv", "a 2D set has no edge-edge or face-vertex collisions".into());
        }
        // An empty set built with no dhat keeps 0.
        if self.dhat != 0.0 {
            check_dhat(self.dhat)?;
        }
        check_dmin(self.dmin)?;
        let [nv, ne, nf, np] = self.mesh_sizes;
        let in_range = |name: &str, row: usize, ids: &[usize], len: usize| match ids.iter().find(|&&i| i >= len) {
            Some(&value) => Err(Error::IndexOutOfRange { name: name.to_owned(), index: row, value, len }),
            None => Ok(()),
        };
        // Weights (areas, counts of merged duplicates) are >= 0 but for the improved max
        // approximator's corrections; mollifier thresholds always are.
        let signed_weights = self.options.use_improved_max_approximator;
        let finite = |name: &str, index: usize, value: f64| {
            if !value.is_finite() {
                Err(Error::NotFinite { name: name.to_owned(), index, value })
            } else if value < 0.0 && !(signed_weights && name.ends_with("weight")) {
                out_of_range(name, format!("row {index}: must be >= 0, got {value}"))
            } else {
                Ok(())
            }
        };
        for (i, c) in self.vv.iter().enumerate() {
            in_range("vv vertex_ids", i, &c.vertex_ids, nv)?;
            finite("vv weight", i, c.weight)?;
        }
        for (i, c) in self.ev.iter().enumerate() {
            in_range("ev vertex_ids", i, &c.vertex_ids, nv)?;
            in_range("ev edge_id", i, &[c.edge_id], ne)?;
            if c.vertex_ids[0] != c.vertex_id {
                return out_of_range("ev vertex_ids", format!("row {i}: the stencil must start with vertex_id"));
            }
            finite("ev weight", i, c.weight)?;
        }
        for (i, c) in self.ee.iter().enumerate() {
            in_range("ee vertex_ids", i, &c.vertex_ids, nv)?;
            in_range("ee edge ids", i, &[c.edge0_id, c.edge1_id], ne)?;
            finite("ee weight", i, c.weight)?;
            finite("ee eps_x", i, c.eps_x)?;
        }
        for (i, c) in self.fv.iter().enumerate() {
            in_range("fv vertex_ids", i, &c.vertex_ids, nv)?;
            in_range("fv face_id", i, &[c.face_id], nf)?;
            if c.vertex_ids[0] != c.vertex_id {
                return out_of_range("fv vertex_ids", format!("row {i}: the stencil must start with vertex_id"));
            }
            finite("fv weight", i, c.weight)?;
        }
        for (i, c) in self.pv.iter().enumerate() {
            in_range("pv vertex_ids", i, &c.vertex_ids, nv)?;
            in_range("pv plane_id", i, &[c.plane_id], np)?;
            if c.plane.dim() != self.dim {
                return out_of_range("pv plane", format!("row {i}: a {}D plane in a {}D set", c.plane.dim(), self.dim));
            }
            finite("pv weight", i, c.weight)?;
        }
        Ok(())
    }
}
