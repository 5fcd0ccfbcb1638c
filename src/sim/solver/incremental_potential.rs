//! The backward-Euler incremental potential of one time step, with its gradient and
//! PSD-projected Hessian.

use std::sync::Mutex;

use faer::sparse::{SparseColMat, Triplet};

use super::SolverOptions;
use crate::candidates::Candidates;
use crate::collisions::Collisions;
use crate::error::{Error, Result};
use crate::friction::{FrictionCollisions, FrictionPotential};
use crate::linalg::PSDProjectionMethod;
use crate::mesh::CollisionMesh;
use crate::potentials::BarrierPotential;
use crate::sim::{ElasticPotential, TetMesh};

/// $E(x) = \tfrac12 (x - \hat x)^T M (x - \hat x) + h^2 \Psi(x) + \kappa B(x) + h D((x - x_t)/h)$
/// for one step from $x_t$ (the [crate::sim::solver] module's formulation), evaluated on the
/// full mesh; barrier and friction live on the collision mesh (the boundary) and are mapped in.
pub(crate) struct IncrementalPotential<'a> {
    pub(crate) mesh: &'a TetMesh,
    pub(crate) collision_mesh: &'a CollisionMesh,
    pub(crate) elasticity: &'a ElasticPotential,
    /// Lumped mass of every vertex.
    pub(crate) masses: &'a [f64],
    pub(crate) options: &'a SolverOptions,
    /// $x_t$ on the collision mesh.
    pub(crate) collision_x_t: Vec<f64>,
    /// $\hat x$, full.
    pub(crate) x_hat: Vec<f64>,
    /// The barrier with stiffness $\kappa$.
    pub(crate) barrier: BarrierPotential,
    /// The lagged friction, when $\mu > 0$ and there are contacts at the lagging point.
    pub(crate) friction: Option<(FrictionCollisions, FrictionPotential)>,
    /// The broad phase of the last collision set built, reused while it holds.
    pub(crate) candidates: Mutex<Option<NearbyCandidates>>,
}

/// Broad-phase candidates built at `at` (collision-mesh positions) with their boxes inflated
/// `margin` beyond what a collision set needs.
///
/// A vertex that moves by at most $\delta$ in each coordinate moves every box it spans by at
/// most that, so two boxes that overlap at the new positions, inflated by $r$, overlapped at
/// `at` inflated by $r + \delta$. While no coordinate has moved more than `margin` since
/// `at`, these candidates hold every pair the collision set needs, and the narrow phase
/// (which keeps the pairs within $\hat d + d_{min}$) makes the same set from them. Newton's
/// iterates after a step's first move little, so one broad phase serves most of them.
pub(crate) struct NearbyCandidates {
    at: Vec<f64>,
    margin: f64,
    candidates: Candidates,
}

/// A point of the solve: the full positions, the collision mesh's positions and the
/// collisions there.
pub(crate) struct Iterate {
    pub(crate) x: Vec<f64>,
    pub(crate) collision_x: Vec<f64>,
    pub(crate) collisions: Collisions,
}

impl IncrementalPotential<'_> {
    /// The iterate at full positions `x` (collisions built there).
    pub(crate) fn iterate(&self, x: Vec<f64>) -> Result<Iterate> {
        let collision_x = self.collision_mesh.vertices(&x)?;
        let o = self.options;
        let mesh = self.collision_mesh;
        let mut cached = self.candidates.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        let moved =
            |c: &NearbyCandidates| c.at.iter().zip(&collision_x).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let nearby = match cached.take() {
            Some(c) if moved(&c) <= c.margin => c,
            _ => {
                // The margin: the activation distance again, which a step's iterates after its
                // first seldom leave.
                let margin = o.dhat + o.dmin;
                let radius = 0.5 * (o.dhat + o.dmin) + margin;
                let candidates = Candidates::build(mesh, &collision_x, None, radius, o.broad_phase)?;
                NearbyCandidates { at: collision_x.clone(), margin, candidates }
            }
        };
        let collisions =
            Collisions::from_candidates(&nearby.candidates, mesh, &collision_x, o.dhat, o.dmin, Default::default());
        *cached = Some(nearby);
        Ok(Iterate { x, collision_x, collisions: collisions? })
    }

    /// The friction velocities $(x - x_t)/h$ on the collision mesh.
    pub(crate) fn velocities(&self, collision_x: &[f64]) -> Vec<f64> {
        let h = self.options.dt;
        collision_x.iter().zip(&self.collision_x_t).map(|(x, x0)| (x - x0) / h).collect()
    }

    /// $\tfrac12 (x - \hat x)^T M (x - \hat x)$.
    fn inertia(&self, x: &[f64]) -> f64 {
        let mut total = 0.0;
        for ((row, hat), m) in x.chunks_exact(3).zip(self.x_hat.chunks_exact(3)).zip(self.masses) {
            let d: f64 = row.iter().zip(hat).map(|(a, b)| (a - b) * (a - b)).sum();
            total += 0.5 * m * d;
        }
        total
    }

    /// $E$ at `at`; $+\infty$ where an element is inverted (Neo-Hookean).
    pub(crate) fn value(&self, at: &Iterate) -> Result<f64> {
        let h = self.options.dt;
        let elastic = self.elasticity.value(self.mesh, &at.x)?;
        if !elastic.is_finite() {
            return Ok(f64::INFINITY);
        }
        let mut total = self.inertia(&at.x) + h * h * elastic;
        total += self.barrier.value(&at.collisions, self.collision_mesh, &at.collision_x)?;
        if let Some((collisions, potential)) = &self.friction {
            total += h * potential.value(collisions, self.collision_mesh, &self.velocities(&at.collision_x))?;
        }
        Ok(total)
    }

    /// $\nabla (\tfrac12 (x - \hat x)^T M (x - \hat x) + h^2 \Psi)$ at `x`: the gradient of the
    /// terms without contact, full and dense.
    pub(crate) fn inertia_elastic_gradient(&self, x: &[f64]) -> Result<Vec<f64>> {
        let h = self.options.dt;
        let mut gradient = self.elasticity.gradient(self.mesh, x)?;
        for (k, g) in gradient.iter_mut().enumerate() {
            *g = h * h * *g + self.masses[k / 3] * (x[k] - self.x_hat[k]);
        }
        Ok(gradient)
    }

    /// $\nabla E$ at `at`, full and dense.
    pub(crate) fn gradient(&self, at: &Iterate) -> Result<Vec<f64>> {
        let mut gradient = self.inertia_elastic_gradient(&at.x)?;
        let mut contact = self.barrier.gradient(&at.collisions, self.collision_mesh, &at.collision_x)?;
        if let Some((collisions, potential)) = &self.friction {
            let friction = potential.gradient(collisions, self.collision_mesh, &self.velocities(&at.collision_x))?;
            contact.iter_mut().zip(friction).for_each(|(c, f)| *c += f);
        }
        for (row, &v) in contact.chunks_exact(3).zip(self.collision_mesh.full_vertex_ids()) {
            gradient[3 * v..3 * v + 3].iter_mut().zip(row).for_each(|(g, c)| *g += c);
        }
        Ok(gradient)
    }

    /// $\nabla^2 E$ at `at` with every local Hessian (element, barrier, friction) projected to
    /// PSD by `psd`, full and sparse (both triangles); positive definite when projected, since
    /// the masses are positive. Unprojected it is the exact Hessian the adjoint needs.
    pub(crate) fn hessian(&self, at: &Iterate, psd: PSDProjectionMethod) -> Result<SparseColMat<usize, f64>> {
        let h = self.options.dt;
        let mut elastic = self.elasticity.hessian(self.mesh, &at.x, psd)?;
        elastic.val_mut().iter_mut().for_each(|v| *v *= h * h);
        let ndof = self.mesh.ndof();
        let mut triplets: Vec<Triplet<usize, usize, f64>> =
            (0..ndof).map(|k| Triplet::new(k, k, self.masses[k / 3])).collect();
        let map = self.collision_mesh.full_vertex_ids();
        let barrier = self.barrier.hessian(&at.collisions, self.collision_mesh, &at.collision_x, psd)?;
        push_mapped(&barrier, 1.0, map, &mut triplets);
        if let Some((collisions, potential)) = &self.friction {
            let velocities = self.velocities(&at.collision_x);
            let friction = potential.hessian(collisions, self.collision_mesh, &velocities, psd)?;
            push_mapped(&friction, 1.0 / h, map, &mut triplets);
        }
        let other = SparseColMat::try_new_from_triplets(ndof, ndof, &triplets).map_err(|e| Error::OutOfRange {
            name: "Hessian".into(),
            reason: format!("could not be assembled: {e:?}"),
        })?;
        if add_within_pattern(&mut elastic, &other) {
            return Ok(elastic);
        }
        faer::sparse::ops::add(elastic.as_ref(), other.as_ref())
            .map_err(|e| Error::OutOfRange { name: "Hessian".into(), reason: format!("could not be assembled: {e:?}") })
    }
}

/// Adds `other` into `matrix` in place when every entry of `other` lies in `matrix`'s
/// pattern (the masses, and contacts between vertices of one element or with a plane, always
/// do), returning whether it did; otherwise `matrix` is unchanged. Each entry becomes
/// `matrix + other` as faer's sparse `add` computes it, without building a new matrix.
/// Both patterns have sorted rows in every column.
fn add_within_pattern(matrix: &mut SparseColMat<usize, f64>, other: &SparseColMat<usize, f64>) -> bool {
    if matrix.nrows() != other.nrows() || matrix.ncols() != other.ncols() {
        return false;
    }
    let mut targets = Vec::with_capacity(other.val().len());
    for j in 0..other.ncols() {
        let range = matrix.col_range(j);
        let rows = &matrix.symbolic().row_idx()[range.clone()];
        let mut at = 0;
        for &i in &other.symbolic().row_idx()[other.col_range(j)] {
            while at < rows.len() && rows[at] < i {
                at += 1;
            }
            if at == rows.len() || rows[at] != i {
                return false;
            }
            targets.push(range.start + at);
        }
    }
    let values = matrix.val_mut();
    for (&k, &value) in targets.iter().zip(other.val()) {
        values[k] += value;
    }
    true
}

/// Pushes `scale * matrix` (over collision-mesh dofs) as triplets over full dofs, vertex `v`
/// of the collision mesh being full vertex `map[v]`.
fn push_mapped(
    matrix: &SparseColMat<usize, f64>,
    scale: f64,
    map: &[usize],
    out: &mut Vec<Triplet<usize, usize, f64>>,
) {
    let full = |k: usize| 3 * map[k / 3] + k % 3;
    for j in 0..matrix.ncols() {
        let range = matrix.col_range(j);
        for (&i, &value) in matrix.symbolic().row_idx()[range.clone()].iter().zip(&matrix.val()[range]) {
            out.push(Triplet::new(full(i), full(j), scale * value));
        }
    }
}
