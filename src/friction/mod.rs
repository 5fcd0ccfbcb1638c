//! Lagged friction: smooth friction mollifiers and the static-to-kinetic blend, tangent
//! bases, closest points and relative velocities of every contact type, friction collision
//! sets built at the lagged state and the friction dissipative potential over velocities.
//!
//! The lagged quantities (normal force $\lambda$, tangent basis $T$, closest-point
//! coordinates) are fixed when [`FrictionCollisions::build`] runs; the potential
//! $D(v) = \sum_k w_k \lambda_k \mu f_0(\lVert T_k^T \Gamma_k v \rVert)$ is then a function of
//! the velocities $v$ only, with $\Gamma_k$ the relative-velocity map of collision $k$.

mod smooth_friction_mollifier;
mod smooth_mu;

pub use smooth_friction_mollifier::{
    SmoothFrictionMollifier, smooth_friction_f0, smooth_friction_f1, smooth_friction_f1_over_x, smooth_friction_f2,
    smooth_friction_f2_x_minus_f1_over_x3,
};
pub use smooth_mu::{
    SmoothMu, SmoothMuMollifier, smooth_mu, smooth_mu_derivative, smooth_mu_f0, smooth_mu_f1, smooth_mu_f1_over_x,
    smooth_mu_f2, smooth_mu_f2_x_minus_mu_f1_over_x3, smooth_mu_second_derivative,
};
