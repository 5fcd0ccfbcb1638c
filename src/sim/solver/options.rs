//! The settings of the implicit-Euler IPC solver.

use crate::broad_phase::BroadPhaseMethod;
use crate::error::{Error, Result, check_dhat, check_dmin, check_finite, check_nonnegative, check_positive};
use crate::scalar::Derivatives;

/// How the barrier stiffness $\kappa$ is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BarrierStiffness {
    /// IPC's adaptive stiffness: at every step start
    /// [`initial_barrier_stiffness`](crate::stiffness::initial_barrier_stiffness) (with
    /// `min_scale`, 1e11 in IPC Toolkit) gives $(\kappa_0, \kappa_{max})$ and $\kappa =
    /// \max(\kappa_{prev}, \kappa_0)$; after every Newton iteration
    /// [`update_barrier_stiffness`](crate::stiffness::update_barrier_stiffness) may double it.
    Adaptive {
        /// The scale of the lower bound $\kappa_{min}$.
        min_scale: f64,
    },
    /// A fixed $\kappa$ (it multiplies the barrier in the incremental potential, so it has the
    /// units of energy and absorbs the $h^2$ of the other terms).
    Fixed(f64),
}

impl Default for BarrierStiffness {
    fn default() -> Self {
        Self::Adaptive { min_scale: 1e11 }
    }
}

/// The solver's settings; [`SolverOptions::default`] is the Python API's defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverOptions {
    /// The time step $h$ (s), > 0.
    pub dt: f64,
    /// The gravitational acceleration (m/s²), `[0, -9.8, 0]` by default (y is up).
    pub gravity: [f64; 3],
    /// The barrier's activation distance $\hat d$ (m), > 0.
    pub dhat: f64,
    /// The thickness $d_{min}$ (m), >= 0: contacts keep at least this distance.
    pub dmin: f64,
    /// Adaptive or fixed barrier stiffness.
    pub barrier_stiffness: BarrierStiffness,
    /// The friction coefficient $\mu$ (static = kinetic), >= 0; 0 turns friction off.
    pub friction_mu: f64,
    /// The friction's velocity threshold $\epsilon_v$ (m/s), > 0: below it friction is static.
    pub epsv: f64,
    /// How often a step is solved with the friction's normal forces and tangent bases lagged
    /// (1: from the step's start only; k: re-solved k - 1 more times from the last solution).
    pub lagged_iterations: usize,
    /// Newton stops when $\lVert \Delta x \rVert_\infty / h$ is below this times the
    /// bounding-box diagonal (a relative speed).
    pub newton_tolerance: f64,
    /// Newton iterations per solve before the step fails.
    pub max_newton_iterations: usize,
    /// Halvings of the line search before the step fails.
    pub max_line_search_steps: usize,
    /// Newton steps with the exact (unprojected) Hessian after each solve has converged: up to
    /// this many, each taken only when that Hessian is positive definite, the full step is
    /// collision free and the energy does not rise above its rounding. Newton with projected
    /// Hessians converges only linearly where a projection clipped; these steps converge
    /// quadratically, making the solution (and finite differences of rollouts) accurate to
    /// rounding at about the cost of one Newton iteration each. 0 (the default) turns them off.
    pub polish_steps: usize,
    /// Handwritten or autodiff derivatives for elasticity, barrier and friction.
    pub derivatives: Derivatives,
    /// The broad phase of collision sets and CCD.
    pub broad_phase: BroadPhaseMethod,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            dt: 0.01,
            gravity: [0.0, -9.8, 0.0],
            dhat: 1e-3,
            dmin: 0.0,
            barrier_stiffness: BarrierStiffness::default(),
            friction_mu: 0.0,
            epsv: 1e-3,
            lagged_iterations: 1,
            newton_tolerance: 1e-5,
            max_newton_iterations: 100,
            max_line_search_steps: 40,
            polish_steps: 0,
            derivatives: Derivatives::Handwritten,
            broad_phase: BroadPhaseMethod::default(),
        }
    }
}

impl SolverOptions {
    /// Fails, naming the setting, on any value out of its range.
    pub fn check(&self) -> Result<()> {
        check_positive("dt", self.dt)?;
        check_finite("gravity", &self.gravity)?;
        check_dhat(self.dhat)?;
        check_dmin(self.dmin)?;
        match self.barrier_stiffness {
            BarrierStiffness::Adaptive { min_scale } => check_positive("barrier_stiffness min_scale", min_scale)?,
            BarrierStiffness::Fixed(kappa) => check_positive("barrier_stiffness", kappa)?,
        }
        check_nonnegative("friction_mu", self.friction_mu)?;
        check_positive("epsv", self.epsv)?;
        check_positive("newton_tolerance", self.newton_tolerance)?;
        for (name, value) in [
            ("lagged_iterations", self.lagged_iterations),
            ("max_newton_iterations", self.max_newton_iterations),
            ("max_line_search_steps", self.max_line_search_steps),
        ] {
            if value == 0 {
                return Err(Error::OutOfRange { name: name.into(), reason: "must be at least 1".into() });
            }
        }
        Ok(())
    }
}
