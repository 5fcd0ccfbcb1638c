//! The simulator: state, set-up checks, and the Newton solve of each step.

use std::time::Instant;

use super::incremental_potential::{IncrementalPotential, Iterate};
use super::linear_solver::CholeskySolver;
use super::planes::{first_vertex_too_close, plane_step_bound};
use super::{BarrierStiffness, SolverOptions, StepDiagnostics, Trajectory};
use crate::barrier::BarrierKind;
use crate::ccd::{TightInclusionCcd, compute_collision_free_stepsize_assuming_intersection_free};
use crate::collisions::Collisions;
use crate::error::{Error, Result, check_finite, check_positive};
use crate::friction::{FrictionCollisions, FrictionPotential};
use crate::intersections::has_intersections;
use crate::mesh::{CollisionMesh, Plane, world_bbox_diagonal_length};
use crate::potentials::BarrierPotential;
use crate::sim::{ElasticPotential, TetMesh};
use crate::stiffness::{initial_barrier_stiffness, update_barrier_stiffness};

/// IPC Toolkit's scale of the distance below which the adaptive stiffness grows.
const DHAT_EPSILON_SCALE: f64 = 1e-9;

/// An implicit-Euler IPC simulation of one tetrahedral mesh: elasticity, gravity and external
/// forces, barrier contact (self-contact of the boundary surface and half-space obstacles
/// such as a ground plane), lagged friction, fixed vertices; see [the module](super) for the
/// formulation.
///
/// Every step starts from an intersection-free state and only takes steps the CCD proves
/// collision free, so no iterate ever penetrates; a step that does not converge is an error
/// and leaves the state as it was.
///
/// ```
/// use diffipc::sim::{ElasticPotential, Material, Simulator, SolverOptions, TetMesh};
///
/// // A 10 cm cube centred at the origin, 1 mm above the ground.
/// let mesh = TetMesh::cube(2, 0.1)?;
/// let elasticity = ElasticPotential::new(&Material::neo_hookean(1e5, 0.4)?);
/// let mut sim = Simulator::new(mesh, elasticity, 1000.0, SolverOptions::default())?.with_ground(-0.051)?;
/// let trajectory = sim.rollout(5)?;
/// assert_eq!(trajectory.positions.len(), 6);
/// assert!(trajectory.diagnostics.iter().all(|d| d.newton_iterations >= 1));
/// # Ok::<(), diffipc::Error>(())
/// ```
pub struct Simulator {
    mesh: TetMesh,
    collision_mesh: CollisionMesh,
    elasticity: ElasticPotential,
    density: f64,
    masses: Vec<f64>,
    options: SolverOptions,
    x: Vec<f64>,
    v: Vec<f64>,
    /// `free[k]` is false for the coordinates of fixed vertices.
    free: Vec<bool>,
    external_forces: Vec<f64>,
    kappa: Option<f64>,
    time: f64,
    steps: usize,
    linear_solver: CholeskySolver,
}

impl Simulator {
    /// A simulation of `mesh` at rest (positions = rest positions, zero velocities) with
    /// `elasticity`, uniform `density` (kg/m³) and `options`. Fails on settings out of range
    /// ([`SolverOptions::check`]), a density that is not positive, or an intersecting start.
    pub fn new(mesh: TetMesh, elasticity: ElasticPotential, density: f64, options: SolverOptions) -> Result<Self> {
        options.check()?;
        check_positive("density", density)?;
        elasticity.parameters().check()?;
        let masses = mesh.lumped_masses(density)?;
        let collision_mesh = mesh.collision_mesh()?;
        let x = mesh.rest_positions().to_vec();
        let ndof = mesh.ndof();
        let elasticity = elasticity.with_derivatives(options.derivatives);
        let sim = Self {
            mesh,
            collision_mesh,
            elasticity,
            density,
            masses,
            options,
            v: vec![0.0; ndof],
            x,
            free: vec![true; ndof],
            external_forces: vec![0.0; ndof],
            kappa: None,
            time: 0.0,
            steps: 0,
            linear_solver: CholeskySolver::default(),
        };
        sim.check_state(&sim.x)?;
        Ok(sim)
    }

    /// This simulation with the half-space obstacle `plane` (its normal points to the free
    /// side); fails if a boundary vertex is not above it (farther than `dmin`).
    pub fn with_plane(mut self, plane: Plane) -> Result<Self> {
        self.collision_mesh.add_plane(plane)?;
        self.check_state(&self.x)?;
        Ok(self)
    }

    /// This simulation with a ground plane $y = $ `height` (normal $+y$).
    pub fn with_ground(self, height: f64) -> Result<Self> {
        self.with_plane(Plane::new(&[0.0, height, 0.0], &[0.0, 1.0, 0.0])?)
    }

    /// Fixes `vertices` where they are now: their velocity is zero from now on.
    pub fn fix_vertices(&mut self, vertices: &[usize]) -> Result<()> {
        let n = self.mesh.num_vertices();
        for (i, &v) in vertices.iter().enumerate() {
            if v >= n {
                return Err(Error::IndexOutOfRange { name: "fixed_vertices".into(), index: i, value: v, len: n });
            }
        }
        for &v in vertices {
            self.free[3 * v..3 * v + 3].fill(false);
            self.v[3 * v..3 * v + 3].fill(0.0);
        }
        Ok(())
    }

    /// The vertices held fixed.
    pub fn fixed_vertices(&self) -> Vec<usize> {
        (0..self.mesh.num_vertices()).filter(|&v| !self.free[3 * v]).collect()
    }

    /// Sets the positions and velocities (flat row-major, `3 * num_vertices` each); fails,
    /// changing nothing, on a wrong length, a non-finite value or an intersecting state.
    pub fn set_state(&mut self, x: &[f64], v: &[f64]) -> Result<()> {
        self.mesh.check_positions("positions", x)?;
        self.mesh.check_positions("velocities", v)?;
        self.check_state(x)?;
        self.x = x.to_vec();
        self.v = v.to_vec();
        for (v, &free) in self.v.iter_mut().zip(&self.free) {
            if !free {
                *v = 0.0;
            }
        }
        Ok(())
    }

    /// Sets the external force on every vertex (N, flat row-major), held over the next steps.
    pub fn set_external_forces(&mut self, forces: &[f64]) -> Result<()> {
        self.mesh.check_positions("external_forces", forces)?;
        self.external_forces = forces.to_vec();
        Ok(())
    }

    /// The external force on every vertex (flat row-major, N).
    pub fn external_forces(&self) -> &[f64] {
        &self.external_forces
    }

    /// The positions (flat row-major).
    pub fn positions(&self) -> &[f64] {
        &self.x
    }

    /// The velocities (flat row-major).
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// The simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Restores the clock of a saved simulation (for unpickling and checkpoints): the simulated
    /// `time` (s), the number of steps taken and the adaptive barrier stiffness carried into the
    /// next step (`None`: none yet; ignored with a fixed stiffness). Fails, changing nothing, on
    /// a time that is not finite or a stiffness that is not positive and finite.
    pub fn restore_progress(&mut self, time: f64, num_steps: usize, barrier_stiffness: Option<f64>) -> Result<()> {
        check_finite("time", &[time])?;
        if let Some(kappa) = barrier_stiffness {
            check_positive("barrier_stiffness", kappa)?;
        }
        self.time = time;
        self.steps = num_steps;
        if let BarrierStiffness::Adaptive { .. } = self.options.barrier_stiffness {
            self.kappa = barrier_stiffness;
        }
        Ok(())
    }

    /// The number of steps taken.
    pub fn num_steps(&self) -> usize {
        self.steps
    }

    /// The barrier stiffness of the last step (`None` before the first adaptive step).
    pub fn barrier_stiffness(&self) -> Option<f64> {
        match self.options.barrier_stiffness {
            BarrierStiffness::Fixed(kappa) => Some(kappa),
            BarrierStiffness::Adaptive { .. } => self.kappa,
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &TetMesh {
        &self.mesh
    }

    /// The collision mesh (the boundary surface, with the obstacles as planes).
    pub fn collision_mesh(&self) -> &CollisionMesh {
        &self.collision_mesh
    }

    /// The elastic energy.
    pub fn elasticity(&self) -> &ElasticPotential {
        &self.elasticity
    }

    /// The density (kg/m³).
    pub fn density(&self) -> f64 {
        self.density
    }

    /// The lumped mass of every vertex (kg).
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// The settings.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// The mechanical energy at the current state (J): kinetic, elastic, and gravitational
    /// potential relative to the origin ($-m\, g \cdot x$).
    pub fn mechanical_energy(&self) -> Result<f64> {
        let g = self.options.gravity;
        let mut total = self.elasticity.value(&self.mesh, &self.x)?;
        for ((x, v), m) in self.x.chunks_exact(3).zip(self.v.chunks_exact(3)).zip(&self.masses) {
            total += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            total -= m * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
        }
        Ok(total)
    }

    /// Fails unless positions `x` are a valid start: finite, no inverted element, the boundary
    /// free of self-intersections, every pair farther apart than `dmin`, every boundary
    /// vertex farther than `dmin` above every plane.
    fn check_state(&self, x: &[f64]) -> Result<()> {
        check_finite("positions", x)?;
        if !self.elasticity.value(&self.mesh, x)?.is_finite() {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: "an element is inverted or degenerate (the Neo-Hookean energy is infinite)".into(),
            });
        }
        let collision_x = self.collision_mesh.vertices(x)?;
        if let Some((v, k, h)) = first_vertex_too_close(&self.collision_mesh, &collision_x, self.options.dmin) {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: format!(
                    "vertex {} is {h} above obstacle plane {k}; the start must lie above every plane (farther than dmin = {})",
                    self.collision_mesh.to_full_vertex_id(v),
                    self.options.dmin
                ),
            });
        }
        if has_intersections(&self.collision_mesh, &collision_x, self.options.broad_phase)? {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: "the boundary surface intersects itself; a simulation must start intersection free".into(),
            });
        }
        if self.options.dmin > 0.0 {
            let o = &self.options;
            let collisions = Collisions::build(&self.collision_mesh, &collision_x, o.dhat, o.dmin, o.broad_phase)?;
            let distance = collisions.compute_minimum_distance(&self.collision_mesh, &collision_x)?.sqrt();
            if distance <= o.dmin {
                return Err(Error::OutOfRange {
                    name: "positions".into(),
                    reason: format!("two boundary elements are {distance} apart, not farther than dmin = {}", o.dmin),
                });
            }
        }
        Ok(())
    }

    /// Takes `n` steps; the trajectory holds the state before the first step and after each.
    /// A step that fails is an error naming it; the simulation then holds the last good state.
    pub fn rollout(&mut self, n: usize) -> Result<Trajectory> {
        let mut trajectory = Trajectory {
            positions: vec![self.x.clone()],
            velocities: vec![self.v.clone()],
            diagnostics: Vec::with_capacity(n),
        };
        for _ in 0..n {
            let diagnostics = self.step()?;
            trajectory.positions.push(self.x.clone());
            trajectory.velocities.push(self.v.clone());
            trajectory.diagnostics.push(diagnostics);
        }
        Ok(trajectory)
    }

    /// Advances one time step; on failure the state is unchanged.
    pub fn step(&mut self) -> Result<StepDiagnostics> {
        let start = Instant::now();
        let o = self.options;
        let h = o.dt;
        check_finite("positions", &self.x)?;
        check_finite("velocities", &self.v)?;
        let x_t = self.x.clone();
        let mut x_hat = x_t.clone();
        for (k, hat) in x_hat.iter_mut().enumerate() {
            if self.free[k] {
                *hat += h * self.v[k] + h * h * (o.gravity[k % 3] + self.external_forces[k] / self.masses[k / 3]);
            }
        }
        let collision_x_t = self.collision_mesh.vertices(&x_t)?;
        let bbox_diagonal = world_bbox_diagonal_length(&x_t, 3)?;
        let derivatives = o.derivatives;
        let mut problem = IncrementalPotential {
            mesh: &self.mesh,
            collision_mesh: &self.collision_mesh,
            elasticity: &self.elasticity,
            masses: &self.masses,
            options: &self.options,
            collision_x_t,
            x_hat,
            barrier: BarrierPotential::new(o.dhat)?.with_derivatives(derivatives),
            friction: None,
        };
        let mut at = problem.iterate(x_t.clone())?;
        let (mut kappa, kappa_max) = self.step_stiffness(&problem, &at, bbox_diagonal)?;
        problem.barrier = problem.barrier.with_stiffness(kappa);

        let what = || format!("step {} (t = {})", self.steps + 1, self.time);
        let mut diagnostics = StepDiagnostics::default();
        let mut prev_min_distance = at.collisions.compute_minimum_distance(&self.collision_mesh, &at.collision_x)?;
        for _ in 0..o.lagged_iterations {
            problem.friction = if o.friction_mu > 0.0 && !at.collisions.is_empty() {
                let collisions = FrictionCollisions::build(
                    &self.collision_mesh,
                    &at.collision_x,
                    &at.collisions,
                    o.dhat,
                    kappa,
                    o.friction_mu,
                )?;
                Some((collisions, FrictionPotential::new(o.epsv)?.with_derivatives(derivatives)))
            } else {
                None
            };
            let mut converged = false;
            for _ in 0..o.max_newton_iterations {
                let mut gradient = problem.gradient(&at)?;
                for (g, &free) in gradient.iter_mut().zip(&self.free) {
                    if !free {
                        *g = 0.0;
                    }
                }
                let mut hessian = problem.hessian(&at)?;
                fix_dofs(&mut hessian, &self.free);
                let rhs: Vec<f64> = gradient.iter().map(|g| -g).collect();
                let direction = self.linear_solver.solve(&hessian, &rhs).ok_or_else(|| Error::NotConverged {
                    what: what(),
                    reason: "the Newton system is not positive definite (sparse Cholesky failed)".into(),
                })?;
                let step_norm = direction.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
                if step_norm / h < o.newton_tolerance * bbox_diagonal {
                    converged = true;
                    break;
                }
                // The Newton decrement -g·Δx is the decrease the quadratic model promises; below
                // the rounding of E no step can show progress: converged.
                let decrement = -gradient.iter().zip(&direction).map(|(g, d)| g * d).sum::<f64>();
                let energy = problem.value(&at)?;
                if decrement <= ROUND_OFF_DECREMENT * energy.abs() {
                    converged = true;
                    break;
                }
                let (next, halvings) = match self.line_search(&problem, &at, energy, &direction)? {
                    LineSearch::Moved(next, halvings) => (next, halvings),
                    LineSearch::Failed(reason) => return Err(Error::NotConverged { what: what(), reason }),
                };
                at = next;
                diagnostics.newton_iterations += 1;
                diagnostics.line_search_steps += halvings;
                let min_distance = at.collisions.compute_minimum_distance(&self.collision_mesh, &at.collision_x)?;
                if matches!(o.barrier_stiffness, BarrierStiffness::Adaptive { .. }) {
                    kappa = update_barrier_stiffness(
                        prev_min_distance,
                        min_distance,
                        kappa_max,
                        kappa,
                        bbox_diagonal,
                        DHAT_EPSILON_SCALE,
                        o.dmin,
                    );
                    problem.barrier = problem.barrier.with_stiffness(kappa);
                }
                prev_min_distance = min_distance;
            }
            if !converged {
                return Err(Error::NotConverged {
                    what: what(),
                    reason: format!("Newton's method took {} iterations without converging", o.max_newton_iterations),
                });
            }
        }
        diagnostics.energy = problem.value(&at)?;
        diagnostics.min_distance = prev_min_distance.sqrt();
        diagnostics.barrier_stiffness = kappa;
        diagnostics.num_collisions = at.collisions.len();
        diagnostics.symbolic_factorizations = self.linear_solver.symbolic_factorizations;
        drop(problem);
        for (k, (v, (x, x0))) in self.v.iter_mut().zip(at.x.iter().zip(&x_t)).enumerate() {
            *v = if self.free[k] { (x - x0) / h } else { 0.0 };
        }
        self.x = at.x;
        self.kappa = Some(kappa);
        self.time += h;
        self.steps += 1;
        diagnostics.time = self.time;
        diagnostics.seconds = start.elapsed().as_secs_f64();
        Ok(diagnostics)
    }

    /// $(\kappa, \kappa_{max})$ for a step: fixed, or adaptive from the step's start `at`.
    fn step_stiffness(&self, problem: &IncrementalPotential, at: &Iterate, bbox_diagonal: f64) -> Result<(f64, f64)> {
        let min_scale = match self.options.barrier_stiffness {
            BarrierStiffness::Fixed(kappa) => return Ok((kappa, kappa)),
            BarrierStiffness::Adaptive { min_scale } => min_scale,
        };
        let o = &self.options;
        let unit = problem.barrier.with_stiffness(1.0);
        let grad_barrier = self.collision_mesh.to_full_dof(&unit.gradient(
            &at.collisions,
            &self.collision_mesh,
            &at.collision_x,
        )?)?;
        let grad_energy = problem.inertia_elastic_gradient(&at.x)?;
        let average_mass = self.masses.iter().sum::<f64>() / self.masses.len() as f64;
        let (kappa0, kappa_max) = initial_barrier_stiffness(
            bbox_diagonal,
            &BarrierKind::default(),
            o.dhat,
            average_mass,
            &grad_energy,
            &grad_barrier,
            min_scale,
            o.dmin,
        )?;
        Ok((self.kappa.unwrap_or(0.0).max(kappa0), kappa_max))
    }

    /// Backtracking from the largest collision-free fraction of `direction`: halves until the
    /// energy does not increase from `energy` (its value at `at`).
    fn line_search(
        &self,
        problem: &IncrementalPotential,
        at: &Iterate,
        energy: f64,
        direction: &[f64],
    ) -> Result<LineSearch> {
        let o = &self.options;
        let end: Vec<f64> = at.x.iter().zip(direction).map(|(x, d)| x + d).collect();
        let collision_end = self.collision_mesh.vertices(&end)?;
        let ccd = compute_collision_free_stepsize_assuming_intersection_free(
            &self.collision_mesh,
            &at.collision_x,
            &collision_end,
            o.broad_phase,
            o.dmin,
            &TightInclusionCcd::default(),
        )?;
        let mut alpha = ccd.min(plane_step_bound(&self.collision_mesh, &at.collision_x, &collision_end, o.dmin));
        for halvings in 0..=o.max_line_search_steps {
            if alpha > 0.0 {
                let trial: Vec<f64> = at.x.iter().zip(direction).map(|(x, d)| x + alpha * d).collect();
                let next = problem.iterate(trial)?;
                if problem.value(&next)? <= energy {
                    return Ok(LineSearch::Moved(next, halvings));
                }
            }
            alpha *= 0.5;
        }
        Ok(LineSearch::Failed(format!(
            "the line search found no decrease of the energy ({energy}) in {} halvings from the collision-free \
             step {ccd}",
            o.max_line_search_steps
        )))
    }
}

/// The Newton decrement, relative to the energy, below which an iterate counts as converged:
/// far below any physical change, just above the rounding of sums of many terms.
const ROUND_OFF_DECREMENT: f64 = 1e-10;

/// How a line search ended.
enum LineSearch {
    /// At the new iterate, after this many halvings.
    Moved(Iterate, usize),
    /// No decrease though the model promises one.
    Failed(String),
}

/// Replaces the rows and columns of fixed dofs by those of the identity, so their Newton
/// step is zero (their gradient entries are zeroed by the caller).
fn fix_dofs(matrix: &mut faer::sparse::SparseColMat<usize, f64>, free: &[bool]) {
    if free.iter().all(|&f| f) {
        return;
    }
    let (symbolic, values) = matrix.parts_mut();
    for j in 0..symbolic.ncols() {
        let range = symbolic.col_range(j);
        for (&i, value) in symbolic.row_idx()[range.clone()].iter().zip(&mut values[range]) {
            if !free[i] || !free[j] {
                *value = if i == j { 1.0 } else { 0.0 };
            }
        }
    }
}
