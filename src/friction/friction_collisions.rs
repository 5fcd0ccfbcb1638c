//! The friction collisions of a collision set at the lagged positions.

use nalgebra::{SMatrix, SVector, Vector2, Vector3};
use rayon::prelude::*;

use super::edge_edge_closest_point::edge_edge_closest_point;
use super::edge_edge_tangent_basis::edge_edge_tangent_basis;
use super::friction_collision::{FrictionCollision, FrictionCollisionKind};
use super::point_edge_closest_point::point_edge_closest_point;
use super::point_edge_tangent_basis::{point_edge_tangent_basis, point_edge_tangent_basis_2d};
use super::point_point_tangent_basis::{point_point_tangent_basis, point_point_tangent_basis_2d};
use super::point_triangle_closest_point::point_triangle_closest_point;
use super::point_triangle_tangent_basis::point_triangle_tangent_basis;
use crate::barrier::Barrier;
use crate::collisions::{
    CollisionStencil, Collisions, EdgeEdgeCollision, EdgeVertexCollision, FaceVertexCollision, PlaneVertexCollision,
    VertexVertexCollision,
};
use crate::distance::edge_edge_cross_squarednorm;
use crate::error::{Error, Result, check_dhat, check_nonnegative};
use crate::mesh::{CollisionMesh, point};
use crate::potentials::BarrierPotential;

/// Friction coefficients: one pair for every contact, or one pair per vertex.
#[derive(Clone, Copy, Debug)]
pub enum FrictionCoefficients<'a> {
    /// The same static and kinetic coefficients everywhere.
    Uniform {
        /// $\mu_s$.
        mu_s: f64,
        /// $\mu_k$.
        mu_k: f64,
    },
    /// Per-vertex coefficients; a contact takes, on each side, the average weighted by the
    /// closest point's coordinates, and blends the two sides by their mean (IPC Toolkit's
    /// default `blend_mu`).
    PerVertex {
        /// $\mu_s$ of every mesh vertex.
        mu_s: &'a [f64],
        /// $\mu_k$ of every mesh vertex.
        mu_k: &'a [f64],
    },
}

/// The friction collisions of a mesh: one per normal collision (vertex-vertex, edge-vertex,
/// edge-edge, face-vertex, plane-vertex), with the lagged normal force, closest point,
/// tangent basis and coefficients.
///
/// As in IPC Toolkit 1.6.1, nearly parallel edge-edge collisions (those whose
/// $\lVert a \times b \rVert^2$ is below the mollifier threshold $\epsilon_x$) get no friction.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrictionCollisions {
    vv: Vec<FrictionCollision>,
    ev: Vec<FrictionCollision>,
    ee: Vec<FrictionCollision>,
    fv: Vec<FrictionCollision>,
    pv: Vec<FrictionCollision>,
    normals: NormalCollisions,
    dim: usize,
    mesh_sizes: [usize; 4],
}

/// The normal collisions the friction collisions were built from, list for list and row for
/// row (the edge-edge list without the pairs that got no friction): the friction force
/// recomputes their distances at other lagged positions.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct NormalCollisions {
    pub(super) vv: Vec<VertexVertexCollision>,
    pub(super) ev: Vec<EdgeVertexCollision>,
    pub(super) ee: Vec<EdgeEdgeCollision>,
    pub(super) fv: Vec<FaceVertexCollision>,
    pub(super) pv: Vec<PlaneVertexCollision>,
}

/// Everything a normal collision needs to become a friction collision.
struct Lagged<'a> {
    vertices: &'a [f64],
    barrier: BarrierPotential,
    dmin: f64,
    coefficients: FrictionCoefficients<'a>,
}

impl Lagged<'_> {
    /// $\lambda = -\kappa\, b'(s - d_{min}^2, \hat s)\, 2 \sqrt{s}$: the normal force of a
    /// collision at squared distance $s$ (the barrier's derivative with respect to the
    /// distance, not its square).
    fn normal_force(&self, s: f64) -> f64 {
        let activation = self.barrier.dhat * (self.barrier.dhat + 2.0 * self.dmin);
        let b1 = self.barrier.barrier.first_derivative(s - self.dmin * self.dmin, activation);
        -self.barrier.stiffness * b1 * 2.0 * s.sqrt()
    }

    /// (μ_s, μ_k) of a stencil whose relative velocity weights are `c` over `ids`: the side
    /// with positive weights against the side with negative ones.
    fn coefficients(&self, ids: &[usize], c: &[f64]) -> (f64, f64) {
        match self.coefficients {
            FrictionCoefficients::Uniform { mu_s, mu_k } => (mu_s, mu_k),
            FrictionCoefficients::PerVertex { mu_s, mu_k } => {
                let side = |mu: &[f64], positive: bool| -> f64 {
                    ids.iter()
                        .zip(c)
                        .filter(|(_, w)| (**w > 0.0) == positive && **w != 0.0)
                        .map(|(&v, w)| w.abs() * mu[v])
                        .sum()
                };
                let blend = |mu: &[f64]| 0.5 * (side(mu, true) + side(mu, false));
                (blend(mu_s), blend(mu_k))
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn collision<const N: usize, C: CollisionStencil<N>>(
        &self,
        normal: &C,
        kind: FrictionCollisionKind,
        dim: usize,
        closest_point: [f64; 2],
        tangent_basis: SMatrix<f64, 3, 2>,
        weights: &[f64],
    ) -> FrictionCollision {
        let ids = normal.vertex_ids();
        let mut vertex_ids = [0; 4];
        vertex_ids[..ids.len()].copy_from_slice(ids);
        let mut relative_velocity_weights = [0.0; 4];
        relative_velocity_weights[..weights.len()].copy_from_slice(weights);
        let s = normal.distance(&normal.gather::<N>(self.vertices));
        let (mu_s, mu_k) = self.coefficients(ids, weights);
        FrictionCollision {
            kind,
            vertex_ids,
            num_vertices: ids.len(),
            dim,
            closest_point,
            tangent_basis,
            relative_velocity_weights,
            normal_force: self.normal_force(s),
            weight: normal.weight(),
            mu_s,
            mu_k,
        }
    }
}

/// A 2D basis (2x1) in the 3x2 storage.
fn embed_2d(t: SMatrix<f64, 2, 1>) -> SMatrix<f64, 3, 2> {
    let mut basis = SMatrix::<f64, 3, 2>::zeros();
    basis[(0, 0)] = t[0];
    basis[(1, 0)] = t[1];
    basis
}

impl FrictionCollisions {
    /// Friction collisions of `collisions` (built for `mesh`) at the lagged `vertices`, with
    /// normal forces from the clamped log barrier with activation distance `dhat` and stiffness
    /// `barrier_stiffness`, and the friction coefficient `mu` (static = kinetic), as in the
    /// IPC Toolkit tutorial.
    pub fn build(
        mesh: &CollisionMesh,
        vertices: &[f64],
        collisions: &Collisions,
        dhat: f64,
        barrier_stiffness: f64,
        mu: f64,
    ) -> Result<Self> {
        check_nonnegative("mu", mu)?;
        let barrier = BarrierPotential::new(dhat)?.with_stiffness(barrier_stiffness);
        Self::build_with_coefficients(
            mesh,
            vertices,
            collisions,
            &barrier,
            FrictionCoefficients::Uniform { mu_s: mu, mu_k: mu },
        )
    }

    /// Friction collisions with normal forces from `barrier` (its barrier, $\hat d$ and
    /// $\kappa$; $d_{min}$ is the collision set's) and the given coefficients.
    pub fn build_with_coefficients(
        mesh: &CollisionMesh,
        vertices: &[f64],
        collisions: &Collisions,
        barrier: &BarrierPotential,
        coefficients: FrictionCoefficients<'_>,
    ) -> Result<Self> {
        collisions.check_mesh(mesh)?;
        mesh.check_vertices("vertices", vertices)?;
        check_dhat(barrier.dhat)?;
        check_nonnegative("barrier_stiffness", barrier.stiffness)?;
        match coefficients {
            FrictionCoefficients::Uniform { mu_s, mu_k } => {
                check_nonnegative("mu_s", mu_s)?;
                check_nonnegative("mu_k", mu_k)?;
            }
            FrictionCoefficients::PerVertex { mu_s, mu_k } => {
                for (name, mu) in [("mu_s", mu_s), ("mu_k", mu_k)] {
                    if mu.len() != mesh.num_vertices() {
                        return Err(Error::Shape {
                            name: name.into(),
                            expected: format!("one coefficient per vertex ({})", mesh.num_vertices()),
                            got: format!("{} coefficients", mu.len()),
                        });
                    }
                    for (i, &m) in mu.iter().enumerate() {
                        check_nonnegative(&format!("{name}[{i}]"), m)?;
                    }
                }
            }
        }
        let lagged = Lagged { vertices, barrier: *barrier, dmin: collisions.dmin(), coefficients };
        let dim = mesh.dim();
        let mesh_sizes = [mesh.num_vertices(), mesh.num_edges(), mesh.num_faces(), mesh.planes().len()];
        let normals = NormalCollisions {
            vv: collisions.vv().to_vec(),
            ev: collisions.ev().to_vec(),
            ee: Vec::new(),
            fv: collisions.fv().to_vec(),
            pv: collisions.pv().to_vec(),
        };
        let mut out = Self { dim, mesh_sizes, normals, ..Self::default() };
        // One entry into the thread pool for the five lists' loops.
        crate::parallel::in_thread_pool(|| {
            if dim == 2 {
                out.build_2d(collisions, &lagged);
            } else {
                out.build_3d(collisions, &lagged);
            }
        });
        Ok(out)
    }

    fn build_3d(&mut self, collisions: &Collisions, lagged: &Lagged) {
        use FrictionCollisionKind as K;
        let x = |i: usize| point::<3>(lagged.vertices, i);
        self.vv = collisions
            .vv()
            .par_iter()
            .map(|c| {
                let [v0, v1] = c.vertex_ids;
                lagged.collision::<6, _>(
                    c,
                    K::VertexVertex,
                    3,
                    [0.0; 2],
                    point_point_tangent_basis(&x(v0), &x(v1)),
                    &[1.0, -1.0],
                )
            })
            .collect();
        self.ev = collisions
            .ev()
            .par_iter()
            .map(|c| {
                let [p, e0, e1] = c.vertex_ids.map(x);
                let alpha = point_edge_closest_point(&p, &e0, &e1);
                let basis = point_edge_tangent_basis(&p, &e0, &e1);
                lagged.collision::<9, _>(c, K::EdgeVertex, 3, [alpha, 0.0], basis, &[1.0, alpha - 1.0, -alpha])
            })
            .collect();
        // Nearly parallel pairs get no friction. They are filtered first (a cross product
        // each), so that the friction collisions are then written in place by an indexed
        // parallel map, not gathered from per-thread pieces and copied together.
        self.normals.ee = collisions
            .ee()
            .iter()
            .filter(|c| {
                let [ea0, ea1, eb0, eb1] = c.vertex_ids.map(x);
                edge_edge_cross_squarednorm(&ea0, &ea1, &eb0, &eb1) >= c.eps_x
            })
            .copied()
            .collect();
        self.ee = self
            .normals
            .ee
            .par_iter()
            .map(|c| {
                let [ea0, ea1, eb0, eb1] = c.vertex_ids.map(x);
                let coordinates: Vector2<f64> = edge_edge_closest_point(&ea0, &ea1, &eb0, &eb1);
                let (alpha, beta) = (coordinates[0], coordinates[1]);
                let basis = edge_edge_tangent_basis(&ea0, &ea1, &eb0, &eb1);
                let weights = [1.0 - alpha, alpha, beta - 1.0, -beta];
                lagged.collision::<12, _>(c, K::EdgeEdge, 3, [alpha, beta], basis, &weights)
            })
            .collect();
        self.fv = collisions
            .fv()
            .par_iter()
            .map(|c| {
                let [p, t0, t1, t2] = c.vertex_ids.map(x);
                let coordinates = point_triangle_closest_point(&p, &t0, &t1, &t2);
                let (beta, gamma) = (coordinates[0], coordinates[1]);
                let basis = point_triangle_tangent_basis(&p, &t0, &t1, &t2);
                let weights = [1.0, beta + gamma - 1.0, -beta, -gamma];
                lagged.collision::<12, _>(c, K::FaceVertex, 3, [beta, gamma], basis, &weights)
            })
            .collect();
        self.pv = collisions
            .pv()
            .iter()
            .map(|c| {
                let normal = Vector3::from_column_slice(c.plane.normal());
                let basis = point_point_tangent_basis(&Vector3::zeros(), &normal);
                lagged.collision::<3, _>(c, K::PlaneVertex, 3, [0.0; 2], basis, &[1.0])
            })
            .collect();
    }

    fn build_2d(&mut self, collisions: &Collisions, lagged: &Lagged) {
        use FrictionCollisionKind as K;
        let x = |i: usize| point::<2>(lagged.vertices, i);
        self.vv = collisions
            .vv()
            .iter()
            .map(|c| {
                let [v0, v1] = c.vertex_ids;
                let basis = embed_2d(point_point_tangent_basis_2d(&x(v0), &x(v1)));
                lagged.collision::<4, _>(c, K::VertexVertex, 2, [0.0; 2], basis, &[1.0, -1.0])
            })
            .collect();
        self.ev = collisions
            .ev()
            .iter()
            .map(|c| {
                let [p, e0, e1] = c.vertex_ids.map(x);
                let alpha = point_edge_closest_point(&p, &e0, &e1);
                let basis = embed_2d(point_edge_tangent_basis_2d(&p, &e0, &e1));
                lagged.collision::<6, _>(c, K::EdgeVertex, 2, [alpha, 0.0], basis, &[1.0, alpha - 1.0, -alpha])
            })
            .collect();
        self.pv = collisions
            .pv()
            .iter()
            .map(|c| {
                let normal = SVector::<f64, 2>::from_column_slice(c.plane.normal());
                let basis = embed_2d(point_point_tangent_basis_2d(&SVector::zeros(), &normal));
                lagged.collision::<2, _>(c, K::PlaneVertex, 2, [0.0; 2], basis, &[1.0])
            })
            .collect();
    }

    /// The normal collisions, aligned with the friction collision lists.
    pub(super) fn normals(&self) -> &NormalCollisions {
        &self.normals
    }

    /// The friction collisions from vertex-vertex collisions.
    pub fn vv(&self) -> &[FrictionCollision] {
        &self.vv
    }

    /// The friction collisions from edge-vertex collisions.
    pub fn ev(&self) -> &[FrictionCollision] {
        &self.ev
    }

    /// The friction collisions from edge-edge collisions (3D).
    pub fn ee(&self) -> &[FrictionCollision] {
        &self.ee
    }

    /// The friction collisions from face-vertex collisions (3D).
    pub fn fv(&self) -> &[FrictionCollision] {
        &self.fv
    }

    /// The friction collisions from plane-vertex collisions.
    pub fn pv(&self) -> &[FrictionCollision] {
        &self.pv
    }

    /// The number of friction collisions.
    pub fn len(&self) -> usize {
        self.vv.len() + self.ev.len() + self.ee.len() + self.fv.len() + self.pv.len()
    }

    /// Whether there is no friction collision.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The space dimension (0 for an empty default set).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Every friction collision, in the order vv, ev, ee, fv, pv.
    pub fn iter(&self) -> impl Iterator<Item = &FrictionCollision> {
        self.vv.iter().chain(&self.ev).chain(&self.ee).chain(&self.fv).chain(&self.pv)
    }

    /// Fails unless `mesh` has the dimension and the numbers of vertices, edges, faces and
    /// planes of the mesh these collisions were built for.
    pub fn check_mesh(&self, mesh: &CollisionMesh) -> Result<()> {
        if self.dim == 0 && self.is_empty() {
            return Ok(());
        }
        let sizes = [mesh.num_vertices(), mesh.num_edges(), mesh.num_faces(), mesh.planes().len()];
        if mesh.dim() != self.dim || sizes != self.mesh_sizes {
            let [v, e, f, p] = self.mesh_sizes;
            return Err(Error::Shape {
                name: "mesh".into(),
                expected: format!(
                    "the mesh the friction collisions were built for ({}D, {v} vertices, {e} edges, {f} faces, {p} planes)",
                    self.dim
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
}

/// Taking a set apart and putting it back together exactly (serialization, e.g. Python
/// pickling).
impl FrictionCollisions {
    /// The numbers of vertices, edges, faces and planes of the mesh the set was built for.
    pub fn mesh_sizes(&self) -> [usize; 4] {
        self.mesh_sizes
    }

    /// The normal collisions the friction collisions were built from, list for list and row
    /// for row with [`Self::vv`] .. [`Self::pv`] (as a set with no dhat: only its lists mean
    /// something).
    pub fn normal_collisions(&self) -> Collisions {
        let n = &self.normals;
        Collisions::from_parts(
            Default::default(),
            n.vv.clone(),
            n.ev.clone(),
            n.ee.clone(),
            n.fv.clone(),
            n.pv.clone(),
            self.dim,
            self.mesh_sizes,
            0.0,
            0.0,
        )
        .unwrap_or_default()
    }

    /// A set from its parts: the five friction lists `[vv, ev, ee, fv, pv]`, the normal
    /// collisions they came from (aligned row for row, as [`Self::normal_collisions`]
    /// returns them), the dimension and the mesh sizes [vertices, edges, faces, planes].
    ///
    /// Nothing is recomputed, so the parts are checked: `normals` as
    /// [`Collisions::from_parts`] checks a set, the lists aligned with it, each collision of
    /// its list's kind and stencil size, of dimension `dim`, with vertex ids in range and
    /// finite data.
    pub fn from_parts(
        lists: [Vec<FrictionCollision>; 5],
        normals: &Collisions,
        dim: usize,
        mesh_sizes: [usize; 4],
    ) -> Result<Self> {
        let normals = Collisions::from_parts(
            Default::default(),
            normals.vv().to_vec(),
            normals.ev().to_vec(),
            normals.ee().to_vec(),
            normals.fv().to_vec(),
            normals.pv().to_vec(),
            dim,
            mesh_sizes,
            0.0,
            0.0,
        )?;
        let [vv, ev, ee, fv, pv] = lists;
        let expected = [
            ("vv", FrictionCollisionKind::VertexVertex, 2, normals.vv().len(), &vv),
            ("ev", FrictionCollisionKind::EdgeVertex, 3, normals.ev().len(), &ev),
            ("ee", FrictionCollisionKind::EdgeEdge, 4, normals.ee().len(), &ee),
            ("fv", FrictionCollisionKind::FaceVertex, 4, normals.fv().len(), &fv),
            ("pv", FrictionCollisionKind::PlaneVertex, 1, normals.pv().len(), &pv),
        ];
        for (name, kind, size, normal_len, list) in expected {
            if list.len() != normal_len {
                return Err(Error::Shape {
                    name: name.to_owned(),
                    expected: format!("{normal_len} friction collisions (one per normal collision)"),
                    got: list.len().to_string(),
                });
            }
            for (i, c) in list.iter().enumerate() {
                if c.kind != kind || c.num_vertices != size || c.dim != dim {
                    return Err(Error::OutOfRange {
                        name: name.to_owned(),
                        reason: format!(
                            "row {i}: expected a {kind:?} collision of {size} vertices in {dim}D, got {:?} of {} in {}D",
                            c.kind, c.num_vertices, c.dim
                        ),
                    });
                }
                if let Some(&value) = c.vertex_ids[..size].iter().find(|&&v| v >= mesh_sizes[0]) {
                    return Err(Error::IndexOutOfRange {
                        name: format!("{name} vertex_ids"),
                        index: i,
                        value,
                        len: mesh_sizes[0],
                    });
                }
                let values = c
                    .closest_point
                    .iter()
                    .chain(c.tangent_basis.iter())
                    .chain(&c.relative_velocity_weights)
                    .chain([&c.normal_force, &c.weight, &c.mu_s, &c.mu_k]);
                if let Some(&value) = values.into_iter().find(|v| !v.is_finite()) {
                    return Err(Error::NotFinite { name: name.to_owned(), index: i, value });
                }
            }
        }
        let normals = NormalCollisions {
            vv: normals.vv().to_vec(),
            ev: normals.ev().to_vec(),
            ee: normals.ee().to_vec(),
            fv: normals.fv().to_vec(),
            pv: normals.pv().to_vec(),
        };
        Ok(Self { vv, ev, ee, fv, pv, normals, dim, mesh_sizes })
    }
}
