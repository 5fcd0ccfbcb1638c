//! The simulator: state, set-up checks, and the Newton solve of each step.

use std::sync::Arc;
use std::time::Instant;

use super::incremental_potential::{IncrementalPotential, Iterate};
use super::linear_solver::CholeskySolver;
use super::planes::{first_vertex_too_close, plane_step_bound};
use super::rollout::{Rollout, StepRecord};
use super::{BarrierStiffness, SolverOptions, StepDiagnostics};
use crate::barrier::BarrierKind;
use crate::ccd::{TightInclusionCcd, compute_collision_free_stepsize_assuming_intersection_free};
use crate::collisions::Collisions;
use crate::error::{Error, Result, check_finite, check_positive};
use crate::friction::{FrictionCollisions, FrictionPotential};
use crate::intersections::has_intersections;
use crate::linalg::PSDProjectionMethod;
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
/// let rollout = sim.rollout(5)?;
/// assert_eq!(rollout.positions.len(), 6);
/// assert!(rollout.diagnostics.iter().all(|d| d.newton_iterations >= 1));
/// # Ok::<(), diffipc::Error>(())
/// ```
pub struct Simulator {
    model: Arc<Model>,
    x: Vec<f64>,
    v: Vec<f64>,
    external_forces: Vec<f64>,
    kappa: Option<f64>,
    time: f64,
    steps: usize,
    linear_solver: CholeskySolver,
}

/// What a simulation is of, apart from its state: shared, copy on write, with the rollouts
/// recorded from it (a rollout's backward pass needs the model it ran).
#[derive(Clone, Debug)]
pub(crate) struct Model {
    pub(crate) mesh: TetMesh,
    pub(crate) collision_mesh: CollisionMesh,
    pub(crate) elasticity: ElasticPotential,
    pub(crate) density: f64,
    pub(crate) masses: Vec<f64>,
    pub(crate) options: SolverOptions,
    /// `free[k]` is false for the coordinates of fixed vertices.
    pub(crate) free: Vec<bool>,
}

impl Model {
    /// The incremental potential of the step from positions `x_t` and velocities `v_t` under
    /// the external forces `forces` (N), its barrier of stiffness 1 and without friction.
    pub(crate) fn problem(&self, x_t: &[f64], v_t: &[f64], forces: &[f64]) -> Result<IncrementalPotential<'_>> {
        let o = &self.options;
        let h = o.dt;
        let mut x_hat = x_t.to_vec();
        let (mut largest_drift, mut largest_push, mut inertia) = (0.0_f64, 0.0_f64, 0.0);
        for (k, hat) in x_hat.iter_mut().enumerate() {
            if self.free[k] {
                let (drift, push) = (h * v_t[k], h * h * (o.gravity[k % 3] + forces[k] / self.masses[k / 3]));
                *hat += drift + push;
                (largest_drift, largest_push) = (largest_drift.max(drift.abs()), largest_push.max(push.abs()));
                inertia += self.masses[k / 3] * (drift + push) * (drift + push);
            }
        }
        // Finite inputs can still overflow the energy (say velocities of 1e160); Newton would
        // then stop at once, as if converged, on an infinite energy.
        if !(inertia / (h * h)).is_finite() {
            return Err(Error::OutOfRange {
                name: "velocities, external_forces or dt".into(),
                reason: format!(
                    "the step's inertia energy overflows (largest |dt v| = {largest_drift:e}, largest \
                     |dt^2 (g + f / m)| = {largest_push:e}, dt = {h:e})"
                ),
            });
        }
        Ok(IncrementalPotential {
            mesh: &self.mesh,
            collision_mesh: &self.collision_mesh,
            elasticity: &self.elasticity,
            masses: &self.masses,
            options: o,
            collision_x_t: self.collision_mesh.vertices(x_t)?,
            x_hat,
            barrier: BarrierPotential::new(o.dhat)?.with_derivatives(o.derivatives),
            friction: None,
            candidates: Default::default(),
        })
    }

    /// The friction lagged at `at` with barrier stiffness `kappa` and coefficient `mu`
    /// (`None` without contacts there).
    pub(crate) fn lagged_friction(
        &self,
        at: &Iterate,
        kappa: f64,
        mu: f64,
    ) -> Result<Option<(FrictionCollisions, FrictionPotential)>> {
        if at.collisions.is_empty() {
            return Ok(None);
        }
        let o = &self.options;
        let collisions =
            FrictionCollisions::build(&self.collision_mesh, &at.collision_x, &at.collisions, o.dhat, kappa, mu)?;
        Ok(Some((collisions, FrictionPotential::new(o.epsv)?.with_derivatives(o.derivatives))))
    }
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
            model: Arc::new(Model {
                mesh,
                collision_mesh,
                elasticity,
                density,
                masses,
                options,
                free: vec![true; ndof],
            }),
            v: vec![0.0; ndof],
            x,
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
        Arc::make_mut(&mut self.model).collision_mesh.add_plane(plane)?;
        self.check_state(&self.x)?;
        Ok(self)
    }

    /// This simulation with a ground plane $y = $ `height` (normal $+y$).
    pub fn with_ground(self, height: f64) -> Result<Self> {
        self.with_plane(Plane::new(&[0.0, height, 0.0], &[0.0, 1.0, 0.0])?)
    }

    /// Fixes `vertices` where they are now: their velocity is zero from now on.
    pub fn fix_vertices(&mut self, vertices: &[usize]) -> Result<()> {
        let n = self.model.mesh.num_vertices();
        for (i, &v) in vertices.iter().enumerate() {
            if v >= n {
                return Err(Error::IndexOutOfRange { name: "fixed_vertices".into(), index: i, value: v, len: n });
            }
        }
        let model = Arc::make_mut(&mut self.model);
        for &v in vertices {
            model.free[3 * v..3 * v + 3].fill(false);
            self.v[3 * v..3 * v + 3].fill(0.0);
        }
        Ok(())
    }

    /// The vertices held fixed.
    pub fn fixed_vertices(&self) -> Vec<usize> {
        (0..self.model.mesh.num_vertices()).filter(|&v| !self.model.free[3 * v]).collect()
    }

    /// Sets the positions and velocities (flat row-major, `3 * num_vertices` each); fails,
    /// changing nothing, on a wrong length, a non-finite value or an intersecting state.
    pub fn set_state(&mut self, x: &[f64], v: &[f64]) -> Result<()> {
        self.model.mesh.check_positions("positions", x)?;
        self.model.mesh.check_positions("velocities", v)?;
        self.check_state(x)?;
        self.x = x.to_vec();
        self.v = v.to_vec();
        for (v, &free) in self.v.iter_mut().zip(&self.model.free) {
            if !free {
                *v = 0.0;
            }
        }
        Ok(())
    }

    /// Sets the external force on every vertex (N, flat row-major), held over the next steps.
    pub fn set_external_forces(&mut self, forces: &[f64]) -> Result<()> {
        self.model.mesh.check_positions("external_forces", forces)?;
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
        if let BarrierStiffness::Adaptive { .. } = self.model.options.barrier_stiffness {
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
        match self.model.options.barrier_stiffness {
            BarrierStiffness::Fixed(kappa) => Some(kappa),
            BarrierStiffness::Adaptive { .. } => self.kappa,
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &TetMesh {
        &self.model.mesh
    }

    /// The collision mesh (the boundary surface, with the obstacles as planes).
    pub fn collision_mesh(&self) -> &CollisionMesh {
        &self.model.collision_mesh
    }

    /// The elastic energy.
    pub fn elasticity(&self) -> &ElasticPotential {
        &self.model.elasticity
    }

    /// The density (kg/m³).
    pub fn density(&self) -> f64 {
        self.model.density
    }

    /// The lumped mass of every vertex (kg).
    pub fn masses(&self) -> &[f64] {
        &self.model.masses
    }

    /// The settings.
    pub fn options(&self) -> &SolverOptions {
        &self.model.options
    }

    /// The mechanical energy at the current state (J): kinetic, elastic, and gravitational
    /// potential relative to the origin ($-m\, g \cdot x$).
    pub fn mechanical_energy(&self) -> Result<f64> {
        let g = self.model.options.gravity;
        let mut total = self.model.elasticity.value(&self.model.mesh, &self.x)?;
        for ((x, v), m) in self.x.chunks_exact(3).zip(self.v.chunks_exact(3)).zip(&self.model.masses) {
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
        if !self.model.elasticity.value(&self.model.mesh, x)?.is_finite() {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: "an element is inverted or degenerate (the Neo-Hookean energy is infinite)".into(),
            });
        }
        let collision_x = self.model.collision_mesh.vertices(x)?;
        if let Some((v, k, h)) =
            first_vertex_too_close(&self.model.collision_mesh, &collision_x, self.model.options.dmin)
        {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: format!(
                    "vertex {} is {h} above obstacle plane {k}; the start must lie above every plane (farther than dmin = {})",
                    self.model.collision_mesh.to_full_vertex_id(v),
                    self.model.options.dmin
                ),
            });
        }
        if has_intersections(&self.model.collision_mesh, &collision_x, self.model.options.broad_phase)? {
            return Err(Error::OutOfRange {
                name: "positions".into(),
                reason: "the boundary surface intersects itself; a simulation must start intersection free".into(),
            });
        }
        if self.model.options.dmin > 0.0 {
            let o = &self.model.options;
            let collisions =
                Collisions::build(&self.model.collision_mesh, &collision_x, o.dhat, o.dmin, o.broad_phase)?;
            let distance = collisions.compute_minimum_distance(&self.model.collision_mesh, &collision_x)?.sqrt();
            if distance <= o.dmin {
                return Err(Error::OutOfRange {
                    name: "positions".into(),
                    reason: format!("two boundary elements are {distance} apart, not farther than dmin = {}", o.dmin),
                });
            }
        }
        Ok(())
    }

    /// Takes `n` steps under the held external forces; the rollout holds the state before the
    /// first step and after each, and what [`Rollout::backward`] needs. A step that fails is an
    /// error naming it; the simulation then holds the last good state.
    pub fn rollout(&mut self, n: usize) -> Result<Rollout> {
        let forces = vec![self.external_forces.clone(); n];
        self.rollout_with_forces(&forces)
    }

    /// Takes one step per entry of `forces`, step `t` under the external forces `forces[t]`
    /// (N, flat row-major; the controls of a trajectory optimisation). The held external
    /// forces are unchanged after. Fails before any step on a force of the wrong length or
    /// not finite.
    pub fn rollout_with_forces(&mut self, forces: &[Vec<f64>]) -> Result<Rollout> {
        for (t, f) in forces.iter().enumerate() {
            self.model.mesh.check_positions(&format!("external_forces[{t}]"), f)?;
        }
        let mut rollout = self.empty_rollout();
        for f in forces {
            self.extend_rollout(&mut rollout, f)?;
        }
        Ok(rollout)
    }

    /// The model (everything but the state), shared with the rollouts recorded from it.
    pub(crate) fn shared_model(&self) -> Arc<Model> {
        Arc::clone(&self.model)
    }

    /// A rollout of no steps from the current state, to grow by [`Self::extend_rollout`] (a
    /// caller stepping with progress reports in between).
    pub fn empty_rollout(&self) -> Rollout {
        Rollout {
            positions: vec![self.x.clone()],
            velocities: vec![self.v.clone()],
            diagnostics: Vec::new(),
            external_forces: Vec::new(),
            records: Vec::new(),
            model: Arc::clone(&self.model),
        }
    }

    /// Takes one step under the external forces `forces` (N, flat row-major; the held
    /// external forces are unchanged) and appends it to `rollout`, which must end in this
    /// simulation's current state (built by [`Self::empty_rollout`] and extended since).
    pub fn extend_rollout(&mut self, rollout: &mut Rollout, forces: &[f64]) -> Result<StepDiagnostics> {
        self.model.mesh.check_positions("external_forces", forces)?;
        let current = rollout.positions.last().is_some_and(|x| x == &self.x)
            && rollout.velocities.last().is_some_and(|v| v == &self.v);
        if !Arc::ptr_eq(&rollout.model, &self.model) || !current {
            return Err(Error::OutOfRange {
                name: "rollout".into(),
                reason: "does not end in this simulation's current state (a rollout grows only from the \
                         simulation that began it, step after step)"
                    .into(),
            });
        }
        let held = std::mem::replace(&mut self.external_forces, forces.to_vec());
        let result = self.advance();
        self.external_forces = held;
        let (diagnostics, record) = result?;
        rollout.positions.push(self.x.clone());
        rollout.velocities.push(self.v.clone());
        rollout.diagnostics.push(diagnostics);
        rollout.external_forces.push(forces.to_vec());
        rollout.records.push(record);
        Ok(diagnostics)
    }

    /// Advances one time step; on failure the state is unchanged.
    pub fn step(&mut self) -> Result<StepDiagnostics> {
        self.advance().map(|(diagnostics, _)| diagnostics)
    }

    /// One step, with what its backward pass needs.
    fn advance(&mut self) -> Result<(StepDiagnostics, StepRecord)> {
        let start = Instant::now();
        let model = Arc::clone(&self.model);
        let o = model.options;
        let h = o.dt;
        check_finite("positions", &self.x)?;
        check_finite("velocities", &self.v)?;
        let x_t = self.x.clone();
        let bbox_diagonal = world_bbox_diagonal_length(&x_t, 3)?;
        let mut problem = model.problem(&x_t, &self.v, &self.external_forces)?;
        let mut at = problem.iterate(x_t.clone())?;
        let (mut kappa, kappa_max) = self.step_stiffness(&problem, &at, bbox_diagonal)?;
        problem.barrier = problem.barrier.with_stiffness(kappa);

        let (steps, time) = (self.steps, self.time);
        let what = move || format!("step {} (t = {time})", steps + 1);
        let mut diagnostics = StepDiagnostics::default();
        let mut record = StepRecord { barrier_stiffness: kappa, friction_stiffness: kappa, lag: None };
        let mut prev_min_distance = at.collisions.compute_minimum_distance(&model.collision_mesh, &at.collision_x)?;
        for lag in 0..o.lagged_iterations {
            record.friction_stiffness = kappa;
            record.lag = (lag > 0).then(|| at.x.clone());
            problem.friction =
                if o.friction_mu > 0.0 { model.lagged_friction(&at, kappa, o.friction_mu)? } else { None };
            let mut converged = false;
            // E at `at` when known: the line search computes it at the point it accepts, and it
            // holds unless the stiffness changes after.
            let mut energy_at: Option<f64> = None;
            // Whether the linear solver holds the factored Hessian of this problem at the
            // previous iterate (the stiffness may have grown since, which only shrinks the
            // Newton step the factor overestimates).
            let mut previous_factor = false;
            let tolerance = o.newton_tolerance * bbox_diagonal;
            for _ in 0..o.max_newton_iterations {
                let gradient = self.free_gradient(&problem, &at)?;
                // Near convergence the Hessian barely changes from one iterate to the next, and
                // the step with the previous factor (a chord step) is the Newton step to a few
                // percent (within 5% at every converging iteration of the cube benchmark). Below
                // half the tolerance it settles convergence without assembling and factoring
                // the Hessian again, which a step otherwise spends its last iteration on.
                if previous_factor
                    && self
                        .linear_solver
                        .solve_with_last_factor(&gradient)
                        .is_some_and(|d| max_abs(&d) / h < CHORD_STEP_MARGIN * tolerance)
                {
                    converged = true;
                    break;
                }
                let direction = self.newton_step(&problem, &at, &gradient, PSDProjectionMethod::Clamp)?;
                let direction = direction.ok_or_else(|| Error::NotConverged {
                    what: what(),
                    reason: "the Newton system is not positive definite (sparse Cholesky failed)".into(),
                })?;
                previous_factor = true;
                if max_abs(&direction) / h < tolerance {
                    converged = true;
                    break;
                }
                // The Newton decrement -g·Δx is the decrease the quadratic model promises; below
                // the rounding of E no step can show progress: converged.
                let decrement = -gradient.iter().zip(&direction).map(|(g, d)| g * d).sum::<f64>();
                let energy = match energy_at {
                    Some(energy) => energy,
                    None => problem.value(&at)?,
                };
                if decrement <= ROUND_OFF_DECREMENT * energy.abs() {
                    converged = true;
                    break;
                }
                let (next, halvings, next_energy) = match self.line_search(&problem, &at, energy, &direction)? {
                    LineSearch::Moved(next, halvings, next_energy) => (next, halvings, next_energy),
                    LineSearch::Failed(reason) => return Err(Error::NotConverged { what: what(), reason }),
                };
                at = next;
                energy_at = Some(next_energy);
                diagnostics.newton_iterations += 1;
                diagnostics.line_search_steps += halvings;
                let min_distance = at.collisions.compute_minimum_distance(&model.collision_mesh, &at.collision_x)?;
                if matches!(o.barrier_stiffness, BarrierStiffness::Adaptive { .. }) {
                    let previous = kappa;
                    kappa = update_barrier_stiffness(
                        prev_min_distance,
                        min_distance,
                        kappa_max,
                        kappa,
                        bbox_diagonal,
                        DHAT_EPSILON_SCALE,
                        o.dmin,
                    );
                    if kappa != previous {
                        problem.barrier = problem.barrier.with_stiffness(kappa);
                        energy_at = None;
                    }
                }
                prev_min_distance = min_distance;
            }
            if converged {
                self.polish(&problem, &mut at, bbox_diagonal)?;
            } else {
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
        record.barrier_stiffness = kappa;
        drop(problem);
        for (k, (v, (x, x0))) in self.v.iter_mut().zip(at.x.iter().zip(&x_t)).enumerate() {
            *v = if model.free[k] { (x - x0) / h } else { 0.0 };
        }
        self.x = at.x;
        self.kappa = Some(kappa);
        self.time += h;
        self.steps += 1;
        diagnostics.time = self.time;
        diagnostics.seconds = start.elapsed().as_secs_f64();
        Ok((diagnostics, record))
    }

    /// The gradient of `problem` at `at`, zero on fixed dofs.
    fn free_gradient(&self, problem: &IncrementalPotential, at: &Iterate) -> Result<Vec<f64>> {
        let mut gradient = problem.gradient(at)?;
        for (g, &free) in gradient.iter_mut().zip(&self.model.free) {
            if !free {
                *g = 0.0;
            }
        }
        Ok(gradient)
    }

    /// The Newton step for `gradient` (of `problem` at `at`, zero on fixed dofs) with local
    /// Hessians projected by `psd` (fixed rows and columns those of the identity); no step
    /// when the system is not positive definite.
    fn newton_step(
        &mut self,
        problem: &IncrementalPotential,
        at: &Iterate,
        gradient: &[f64],
        psd: PSDProjectionMethod,
    ) -> Result<Option<Vec<f64>>> {
        let mut hessian = problem.hessian(at, psd)?;
        fix_dofs(&mut hessian, &self.model.free);
        let mut direction = self.linear_solver.solve(&hessian, gradient);
        direction.iter_mut().flatten().for_each(|d| *d = -*d);
        Ok(direction)
    }

    /// Up to [`SolverOptions::polish_steps`] exact Newton steps from the converged `at`; stops
    /// at the first that the exact Hessian, the CCD or the energy refuses.
    fn polish(&mut self, problem: &IncrementalPotential, at: &mut Iterate, bbox_diagonal: f64) -> Result<()> {
        let mut energy = None;
        for _ in 0..self.model.options.polish_steps {
            let gradient = self.free_gradient(problem, at)?;
            let Some(direction) = self.newton_step(problem, at, &gradient, PSDProjectionMethod::None)? else { break };
            if max_abs(&direction) <= f64::EPSILON * bbox_diagonal
                || self.collision_free_fraction(at, &direction)? < 1.0
            {
                break;
            }
            let current = match energy {
                Some(e) => e,
                None => problem.value(at)?,
            };
            let next = problem.iterate(at.x.iter().zip(&direction).map(|(x, d)| x + d).collect())?;
            let next_energy = problem.value(&next)?;
            if next_energy > current + ROUND_OFF_DECREMENT * current.abs() {
                break;
            }
            *at = next;
            energy = Some(next_energy);
        }
        Ok(())
    }

    /// $(\kappa, \kappa_{max})$ for a step: fixed, or adaptive from the step's start `at`.
    fn step_stiffness(&self, problem: &IncrementalPotential, at: &Iterate, bbox_diagonal: f64) -> Result<(f64, f64)> {
        let min_scale = match self.model.options.barrier_stiffness {
            BarrierStiffness::Fixed(kappa) => return Ok((kappa, kappa)),
            BarrierStiffness::Adaptive { min_scale } => min_scale,
        };
        let o = &self.model.options;
        let unit = problem.barrier.with_stiffness(1.0);
        let grad_barrier = self.model.collision_mesh.to_full_dof(&unit.gradient(
            &at.collisions,
            &self.model.collision_mesh,
            &at.collision_x,
        )?)?;
        let grad_energy = problem.inertia_elastic_gradient(&at.x)?;
        let average_mass = self.model.masses.iter().sum::<f64>() / self.model.masses.len() as f64;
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

    /// The largest fraction of the step `direction` from `at` the CCD proves collision free
    /// (tight-inclusion CCD for self-contact with $d_{min}$, the exact bound for the planes).
    fn collision_free_fraction(&self, at: &Iterate, direction: &[f64]) -> Result<f64> {
        let (o, mesh) = (&self.model.options, &self.model.collision_mesh);
        let end: Vec<f64> = at.x.iter().zip(direction).map(|(x, d)| x + d).collect();
        let collision_end = mesh.vertices(&end)?;
        let ccd = compute_collision_free_stepsize_assuming_intersection_free(
            mesh,
            &at.collision_x,
            &collision_end,
            o.broad_phase,
            o.dmin,
            &TightInclusionCcd::default(),
        )?;
        Ok(ccd.min(plane_step_bound(mesh, &at.collision_x, &collision_end, o.dmin)))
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
        let o = &self.model.options;
        let ccd = self.collision_free_fraction(at, direction)?;
        let mut alpha = ccd;
        for halvings in 0..=o.max_line_search_steps {
            if alpha > 0.0 {
                let trial: Vec<f64> = at.x.iter().zip(direction).map(|(x, d)| x + alpha * d).collect();
                let next = problem.iterate(trial)?;
                let next_energy = problem.value(&next)?;
                if next_energy <= energy {
                    return Ok(LineSearch::Moved(next, halvings, next_energy));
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
/// far below any physical change, just above the rounding of sums of many terms (with their
/// cancellations). A polishing step may raise the energy by as much.
const ROUND_OFF_DECREMENT: f64 = 1e-10;

/// The fraction of the Newton tolerance below which the step with the previous iterate's
/// factor counts as converged (that step is within 5% of the Newton step where it matters).
const CHORD_STEP_MARGIN: f64 = 0.5;

/// $\lVert v \rVert_\infty$.
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// How a line search ended.
enum LineSearch {
    /// At the new iterate, after this many halvings, with the energy there.
    Moved(Iterate, usize, f64),
    /// No decrease though the model promises one.
    Failed(String),
}

/// Replaces the rows and columns of fixed dofs by those of the identity, so their Newton
/// step is zero (their gradient entries are zeroed by the caller).
pub(crate) fn fix_dofs(matrix: &mut faer::sparse::SparseColMat<usize, f64>, free: &[bool]) {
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
