//! What a step reports.

/// Per-step diagnostics of [`super::Simulator::step`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepDiagnostics {
    /// Newton iterations that moved the state (over all lagging iterations).
    pub newton_iterations: usize,
    /// Halvings of the line search, summed over the iterations.
    pub line_search_steps: usize,
    /// The smallest distance between boundary elements in contact (or to an obstacle plane)
    /// at the end of the step, among pairs closer than $\hat d + d_{min}$ (m); $\infty$ when
    /// none is that close.
    pub min_distance: f64,
    /// The incremental potential at the solution.
    pub energy: f64,
    /// The barrier stiffness $\kappa$ at the end of the step.
    pub barrier_stiffness: f64,
    /// The number of collisions at the end of the step.
    pub num_collisions: usize,
    /// Symbolic factorizations computed since the simulation began (a new one is needed only
    /// when the Hessian's sparsity pattern changes).
    pub symbolic_factorizations: usize,
    /// The simulated time after the step (s).
    pub time: f64,
    /// The wall-clock time the step took (s).
    pub seconds: f64,
}
