//! The implicit-Euler IPC simulator.
//!
//! Each step from $(x_t, v_t)$ minimises the backward-Euler incremental potential
//! $$E(x) = \tfrac12 (x - \hat x)^T M (x - \hat x) + h^2 \Psi(x) + \kappa B(x) + h\, D\!\left(\frac{x - x_t}{h}\right),
//! \qquad \hat x = x_t + h v_t + h^2 (g + M^{-1} f_{ext}),$$
//! with $M$ the lumped masses, $\Psi$ the elastic energy ([`crate::sim::ElasticPotential`]),
//! $B$ the barrier potential of the boundary surface's collisions and of its vertices against
//! half-space obstacles ([`crate::potentials::BarrierPotential`], stiffness 1) and $D$ the
//! lagged friction potential ([`crate::friction::FrictionPotential`], normal forces and
//! tangent bases from a lagging point, built with stiffness $\kappa$ and coefficient $\mu$).
//! $\kappa$ multiplies $B$ directly (IPC's convention: it absorbs the $h^2$ of the other
//! terms), and the friction term's gradient is $h^2$ times minus the friction force.
//! Then $v_{t+1} = (x_{t+1} - x_t)/h$.
//!
//! Newton's method: the gradient, and the Hessian with every local Hessian (element,
//! collision, friction contact) projected to PSD, assembled sparse and factorized by faer's
//! sparse Cholesky, whose symbolic factorization is reused while the pattern holds; fixed
//! vertices' rows and columns are those of the identity. The line search starts from the
//! largest step the CCD proves collision free (tight-inclusion CCD for self-contact with
//! $d_{min}$, an exact bound for the planes), then halves until the energy does not
//! increase; so no iterate ever intersects. Newton stops when
//! $\lVert \Delta x \rVert_\infty / h < \varepsilon\, \ell$ ($\ell$ the bounding-box diagonal of
//! $x_t$, $\varepsilon$ = `newton_tolerance`). With `lagged_iterations` $k > 1$ the step is
//! solved again $k - 1$ times with the friction re-lagged at the last solution.

mod diagnostics;
mod incremental_potential;
mod linear_solver;
mod options;
mod planes;
mod rollout;
mod simulator;

pub use diagnostics::StepDiagnostics;
pub use options::{BarrierStiffness, SolverOptions};
pub use rollout::{Gradients, Rollout, StepRecordData};
pub use simulator::Simulator;
