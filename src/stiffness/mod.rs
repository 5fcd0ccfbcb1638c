//! Adaptive barrier stiffness (Li et al. 2020, IPC, Sec. 4.3 and its supplement): an initial
//! $\kappa$ that balances the barrier against the elastic gradient, and its doubling when
//! the contact gap keeps closing.

mod initial_barrier_stiffness;
mod update_barrier_stiffness;

pub use initial_barrier_stiffness::initial_barrier_stiffness;
pub use update_barrier_stiffness::update_barrier_stiffness;
