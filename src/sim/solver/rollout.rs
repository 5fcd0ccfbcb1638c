//! A recorded rollout and its backward pass: gradients of a loss over the trajectory by the
//! adjoint of each step's optimality condition.
//!
//! Step $t$ maps $(x_t, v_t)$ to the minimiser $x_{t+1}$ of its incremental potential, so on
//! the free dofs $r(x_{t+1}; x_t, v_t, f_t, \theta) = \nabla E = 0$ with
//! $$r = M(x_{t+1} - x_t - h v_t - h^2 g) - h^2 f_t + h^2 \nabla\Psi(x_{t+1}; E, \nu) + \kappa \nabla B(x_{t+1}) - F\!\left(x^{lag}, \tfrac{x_{t+1} - x_t}{h}; \mu\right),$$
//! ($F$ the lagged friction force, $-\nabla_v D$), fixed dofs keep $x_{t+1} = x_t$, and
//! $v_{t+1} = (x_{t+1} - x_t)/h$. By the implicit function theorem
//! $\partial x_{t+1}/\partial p = -A^{-1} \partial r/\partial p$ with $A = \partial r/\partial x_{t+1}$,
//! the exact (unprojected) Hessian of $E$ at $x_{t+1}$. The reverse sweep carries the
//! adjoints $\bar x_t = \partial L/\partial x_t$, $\bar v_t$ back from the last step: it solves
//! $A w = \bar x_{t+1}$ once per step and adds $-(\partial r/\partial p)^T w$ to every input $p$:
//! $\bar x_t \mathrel{+}= M w + (\partial F/\partial x^{lag})^T w - \tfrac1h (\partial F/\partial v)^T w$,
//! $\bar v_t \mathrel{+}= h M w$, $\bar f_t = h^2 w$, $\bar\theta \mathrel{-}= h^2 (\partial\nabla\Psi/\partial\theta)^T w$,
//! $\bar\rho \mathrel{-}= w^T \tfrac{M}{\rho}(x_{t+1} - x_t - h v_t - h^2 g)$ and
//! $\bar\mu \mathrel{+}= w^T F/\mu$.
//!
//! What is held fixed: the barrier stiffness $\kappa$ of each step (adaptive or not: the
//! value the step ended with), and the friction's contact set. The lagged normal forces,
//! tangent bases and closest points are functions of the lagging point; with one lagging
//! iteration that is the step's start $x_t$ and the backward pass differentiates through them
//! (the $\partial F/\partial x^{lag}$ term); with more, the later lagging points (earlier
//! solutions of the same step) are held fixed. The contact set of each state is the one the
//! forward pass saw: the gradient is that of the piecewise-smooth rollout where the set does
//! not change.

use std::sync::Arc;

use faer::sparse::SparseColMat;

use super::linear_solver::CholeskySolver;
use super::simulator::Model;
use super::{Simulator, StepDiagnostics};
use crate::error::{Error, Result};
use crate::friction::DiffWrt;
use crate::linalg::PSDProjectionMethod;

/// What the backward pass of one step needs beyond the states.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StepRecord {
    /// $\kappa$ at the end of the step (the barrier of the converged solution).
    pub(crate) barrier_stiffness: f64,
    /// $\kappa$ the last lagged friction was built with.
    pub(crate) friction_stiffness: f64,
    /// The last lagging point when it is not the step's start (more than one lagging iteration).
    pub(crate) lag: Option<Vec<f64>>,
}

/// A rollout of [`super::Simulator::rollout`]: `positions[0]` and `velocities[0]` are the
/// state before the first step, entry `t + 1` the state after step `t`; with what
/// [`Self::backward`] needs to differentiate a loss over it.
#[derive(Clone, Debug)]
pub struct Rollout {
    /// Flat row-major positions, one vector per state.
    pub positions: Vec<Vec<f64>>,
    /// Flat row-major velocities, one vector per state.
    pub velocities: Vec<Vec<f64>>,
    /// One entry per step.
    pub diagnostics: Vec<StepDiagnostics>,
    /// The external forces (N) of every step.
    pub external_forces: Vec<Vec<f64>>,
    pub(crate) records: Vec<StepRecord>,
    pub(crate) model: Arc<Model>,
}

/// The gradient of a loss with respect to everything a rollout depends on
/// ([`Rollout::backward`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Gradients {
    /// $\partial L/\partial x_0$ (flat row-major; the loss's units per metre).
    pub initial_positions: Vec<f64>,
    /// $\partial L/\partial v_0$ (zero on fixed vertices, whose velocity is held at zero).
    pub initial_velocities: Vec<f64>,
    /// $\partial L/\partial f_t$ for the external forces of every step (zero on fixed vertices).
    pub external_forces: Vec<Vec<f64>>,
    /// $\partial L/\partial E$: one entry for global parameters, one per element otherwise.
    pub youngs_modulus: Vec<f64>,
    /// $\partial L/\partial \nu$, as `youngs_modulus`.
    pub poisson_ratio: Vec<f64>,
    /// $\partial L/\partial \rho$ (the masses scale with the density; the barrier stiffness is held).
    pub density: f64,
    /// $\partial L/\partial \mu$ (at $\mu = 0$ too: the friction of the contacts the rollout had).
    pub friction_mu: f64,
}

/// What [`Rollout::backward`] needs of one step beyond the states, as plain data (to save and
/// restore a rollout, [`Rollout::step_records`], [`Rollout::from_parts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecordData {
    /// $\kappa$ at the end of the step.
    pub barrier_stiffness: f64,
    /// $\kappa$ the step's last lagged friction was built with.
    pub friction_stiffness: f64,
    /// The last lagging point (full positions) when it is not the step's start.
    pub lag: Option<Vec<f64>>,
}

impl Rollout {
    /// The number of steps.
    pub fn num_steps(&self) -> usize {
        self.records.len()
    }

    /// Each step's record, as plain data.
    pub fn step_records(&self) -> Vec<StepRecordData> {
        self.records
            .iter()
            .map(|r| StepRecordData {
                barrier_stiffness: r.barrier_stiffness,
                friction_stiffness: r.friction_stiffness,
                lag: r.lag.clone(),
            })
            .collect()
    }

    /// A rollout of `simulator`'s model (mesh, material, density, settings, obstacles, fixed
    /// vertices; its state is not used) from saved parts: the states, diagnostics, external
    /// forces and step records of an earlier [`Simulator::rollout`] of the same model. Fails on
    /// counts that do not match (T + 1 states, T of the rest), arrays of the wrong length or
    /// not finite, or stiffnesses that are not positive.
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts(
        simulator: &Simulator,
        positions: Vec<Vec<f64>>,
        velocities: Vec<Vec<f64>>,
        diagnostics: Vec<StepDiagnostics>,
        external_forces: Vec<Vec<f64>>,
        records: Vec<StepRecordData>,
    ) -> Result<Self> {
        let steps = records.len();
        for (name, len, expected) in [
            ("positions", positions.len(), steps + 1),
            ("velocities", velocities.len(), steps + 1),
            ("diagnostics", diagnostics.len(), steps),
            ("external_forces", external_forces.len(), steps),
        ] {
            if len != expected {
                return Err(Error::Shape {
                    name: name.into(),
                    expected: format!("{expected} entries for {steps} steps"),
                    got: format!("{len} entries"),
                });
            }
        }
        let mesh = simulator.mesh();
        for (name, frames) in
            [("positions", &positions), ("velocities", &velocities), ("external_forces", &external_forces)]
        {
            for (t, x) in frames.iter().enumerate() {
                mesh.check_positions(&format!("{name}[{t}]"), x)?;
            }
        }
        let records = records
            .into_iter()
            .enumerate()
            .map(|(t, r)| {
                crate::error::check_positive(&format!("records[{t}].barrier_stiffness"), r.barrier_stiffness)?;
                crate::error::check_positive(&format!("records[{t}].friction_stiffness"), r.friction_stiffness)?;
                if let Some(lag) = &r.lag {
                    mesh.check_positions(&format!("records[{t}].lag"), lag)?;
                }
                Ok(StepRecord {
                    barrier_stiffness: r.barrier_stiffness,
                    friction_stiffness: r.friction_stiffness,
                    lag: r.lag,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self { positions, velocities, diagnostics, external_forces, records, model: simulator.shared_model() })
    }

    /// The gradient of a loss $L(x_0, \dots, x_T, v_0, \dots, v_T)$ given its partial
    /// derivatives: `dloss_dpositions[t]` $= \partial L/\partial x_t$ and
    /// `dloss_dvelocities[t]` $= \partial L/\partial v_t$ (flat row-major, one per state, or
    /// an empty slice for a loss that does not depend on them). See [the module](self) for the
    /// adjoint and for what is held fixed. Each step costs one assembly and factorization of
    /// the exact Hessian at its solution (the symbolic factorization reused while the pattern
    /// holds), against the several Newton iterations of the forward step.
    ///
    /// Fails on arrays of the wrong number or length, non-finite entries, or an exact Hessian
    /// that is singular (a step that did not end at a strict minimum).
    pub fn backward(&self, dloss_dpositions: &[Vec<f64>], dloss_dvelocities: &[Vec<f64>]) -> Result<Gradients> {
        let m = &*self.model;
        let o = &m.options;
        let (h, ndof, steps) = (o.dt, m.mesh.ndof(), self.num_steps());
        let read = |name: &str, values: &[Vec<f64>]| -> Result<Vec<Vec<f64>>> {
            if values.is_empty() {
                return Ok(vec![vec![0.0; ndof]; steps + 1]);
            }
            if values.len() != steps + 1 {
                return Err(Error::Shape {
                    name: name.into(),
                    expected: format!("one entry per state ({})", steps + 1),
                    got: format!("{} entries", values.len()),
                });
            }
            for (t, v) in values.iter().enumerate() {
                m.mesh.check_positions(&format!("{name}[{t}]"), v)?;
            }
            Ok(values.to_vec())
        };
        let mut x_bar = read("dloss_dpositions", dloss_dpositions)?;
        let mut v_bar = read("dloss_dvelocities", dloss_dvelocities)?;
        let free = &m.free;
        let masses_per_density: Vec<f64> = m.masses.iter().map(|mass| mass / m.density).collect();
        let parameters = m.elasticity.parameters().len();
        let mut gradients = Gradients {
            initial_positions: Vec::new(),
            initial_velocities: Vec::new(),
            external_forces: vec![Vec::new(); steps],
            youngs_modulus: vec![0.0; parameters],
            poisson_ratio: vec![0.0; parameters],
            density: 0.0,
            friction_mu: 0.0,
        };
        let mut solver = CholeskySolver::default();
        for t in (0..steps).rev() {
            let (x_t, v_t, x_next) = (&self.positions[t], &self.velocities[t], &self.positions[t + 1]);
            let record = &self.records[t];
            // v_{t+1} = (x_{t+1} - x_t) / h on the free dofs.
            let (before, after) = x_bar.split_at_mut(t + 1);
            for k in 0..ndof {
                if free[k] {
                    after[0][k] += v_bar[t + 1][k] / h;
                    before[t][k] -= v_bar[t + 1][k] / h;
                }
            }
            let mut problem = m.problem(x_t, v_t, &self.external_forces[t])?;
            problem.barrier = problem.barrier.with_stiffness(record.barrier_stiffness);
            let lag_at = problem.iterate(record.lag.clone().unwrap_or_else(|| x_t.clone()))?;
            let lag_from_start = record.lag.is_none();
            problem.friction = m.lagged_friction(&lag_at, record.friction_stiffness, o.friction_mu)?;
            let at = problem.iterate(x_next.clone())?;
            let hessian = problem.hessian(&at, PSDProjectionMethod::None)?;

            // A_ff w_f = x̄_f; on fixed dofs w = x̄ - (A w_f) (their residual is x_{t+1} - x_t).
            let rhs: Vec<f64> = (0..ndof).map(|k| if free[k] { x_bar[t + 1][k] } else { 0.0 }).collect();
            let mut system = hessian.clone();
            super::simulator::fix_dofs(&mut system, free);
            let w = solver.solve_or_lu(&system, &rhs).ok_or_else(|| Error::NotConverged {
                what: format!("the backward pass of step {}", t + 1),
                reason: "the exact Hessian at the step's solution is singular".into(),
            })?;
            let coupling = multiply(&hessian, &w);
            let (before, after) = x_bar.split_at_mut(t + 1);
            let (x_prev, x_next_bar, v_prev) = (&mut before[t], &after[0], &mut v_bar[t]);
            let mut force_bar = vec![0.0; ndof];
            for k in 0..ndof {
                if free[k] {
                    let mass = m.masses[k / 3];
                    x_prev[k] += mass * w[k];
                    v_prev[k] += h * mass * w[k];
                    force_bar[k] = h * h * w[k];
                    let residual = x_next[k] - x_t[k] - h * v_t[k] - h * h * o.gravity[k % 3];
                    gradients.density -= w[k] * masses_per_density[k / 3] * residual;
                } else {
                    x_prev[k] += x_next_bar[k] - coupling[k];
                }
            }
            gradients.external_forces[t] = force_bar;

            // The elastic parameters: -h² (∂∇Ψ/∂θ)ᵀ w.
            let jacobian = m.elasticity.gradient_parameter_jacobian(&m.mesh, x_next)?;
            for (out, matrix) in [
                (&mut gradients.youngs_modulus, &jacobian.youngs_modulus),
                (&mut gradients.poisson_ratio, &jacobian.poisson_ratio),
            ] {
                for (c, g) in transpose_multiply(matrix, &w).into_iter().enumerate() {
                    out[c] -= h * h * g;
                }
            }

            // Friction: F depends on x_t through the velocity (x_{t+1} - x_t)/h and the lag.
            if let Some((collisions, potential)) = &problem.friction {
                let cm = &m.collision_mesh;
                let w_c = cm.vertices(&w)?;
                let zero = vec![0.0; w_c.len()];
                let velocities = problem.velocities(&at.collision_x);
                let normal = problem.barrier.with_stiffness(record.friction_stiffness);
                let lag = &lag_at.collision_x;
                let unit = potential.force(collisions, cm, lag, &zero, &velocities, &normal, o.dmin, true)?;
                gradients.friction_mu += unit.iter().zip(&w_c).map(|(f, w)| f * w).sum::<f64>();
                if o.friction_mu > 0.0 {
                    let jacobian =
                        |wrt| potential.force_jacobian(collisions, cm, lag, &zero, &velocities, &normal, wrt, o.dmin);
                    let mut x_c: Vec<f64> =
                        transpose_multiply(&jacobian(DiffWrt::Velocities)?, &w_c).iter().map(|g| -g / h).collect();
                    if lag_from_start {
                        let lagged = transpose_multiply(&jacobian(DiffWrt::LaggedDisplacements)?, &w_c);
                        x_c.iter_mut().zip(lagged).for_each(|(a, b)| *a += b);
                    }
                    for (g, d) in x_prev.iter_mut().zip(cm.to_full_dof(&x_c)?) {
                        *g += d;
                    }
                }
            }
        }
        let initial_positions = x_bar.swap_remove(0);
        let mut initial_velocities = v_bar.swap_remove(0);
        for (v, &f) in initial_velocities.iter_mut().zip(free) {
            if !f {
                *v = 0.0;
            }
        }
        Ok(Gradients { initial_positions, initial_velocities, ..gradients })
    }
}

/// $A x$ for a sparse `matrix` holding all its entries.
fn multiply(matrix: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; matrix.nrows()];
    for (j, &xj) in x.iter().enumerate().take(matrix.ncols()) {
        let range = matrix.col_range(j);
        for (&i, &a) in matrix.symbolic().row_idx()[range.clone()].iter().zip(&matrix.val()[range]) {
            y[i] += a * xj;
        }
    }
    y
}

/// $A^T w$ for a sparse `matrix`.
fn transpose_multiply(matrix: &SparseColMat<usize, f64>, w: &[f64]) -> Vec<f64> {
    (0..matrix.ncols())
        .map(|j| {
            let range = matrix.col_range(j);
            matrix.symbolic().row_idx()[range.clone()].iter().zip(&matrix.val()[range]).map(|(&i, &a)| a * w[i]).sum()
        })
        .collect()
}
