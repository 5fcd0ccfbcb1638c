//! Lagged friction: smooth friction mollifiers and the static-to-kinetic blend, tangent
//! bases, closest points and relative velocities of every contact type, friction collision
//! sets built at the lagged state and the friction dissipative potential over velocities.
//!
//! The lagged quantities (normal force $\lambda$, tangent basis $T$, closest-point
//! coordinates) are fixed when [`FrictionCollisions::build`] runs; the potential
//! $D(v) = \sum_k w_k \lambda_k \mu f_0(\lVert T_k^T \Gamma_k v \rVert)$ is then a function of
//! the velocities $v$ only, with $\Gamma_k$ the relative-velocity map of collision $k$.
//! The friction force $F(x, v)$ ([`FrictionPotential::force`]) instead recomputes them at
//! given lagged positions $x$, so that it can be differentiated with respect to them too.

mod smooth_friction_mollifier;
mod smooth_mu;

pub use smooth_friction_mollifier::{
    SmoothFrictionMollifier, smooth_friction_f0, smooth_friction_f1, smooth_friction_f1_over_x, smooth_friction_f2,
    smooth_friction_f2_x_minus_f1_over_x3,
};
pub use smooth_mu::{
    SmoothMu, SmoothMuMollifier, smooth_mu, smooth_mu_derivative, smooth_mu_f0, smooth_mu_f0_at_rest, smooth_mu_f1,
    smooth_mu_f1_over_x, smooth_mu_f2, smooth_mu_f2_x_minus_mu_f1_over_x3, smooth_mu_second_derivative,
};

mod edge_edge_closest_point;
mod edge_edge_tangent_basis;
mod frames;
mod point_edge_closest_point;
mod point_edge_tangent_basis;
mod point_point_tangent_basis;
mod point_triangle_closest_point;
mod point_triangle_tangent_basis;
mod relative_velocity;

pub use edge_edge_closest_point::{edge_edge_closest_point, edge_edge_closest_point_jacobian};
pub use edge_edge_tangent_basis::{edge_edge_tangent_basis, edge_edge_tangent_basis_jacobian};
pub use point_edge_closest_point::{point_edge_closest_point, point_edge_closest_point_jacobian};
pub use point_edge_tangent_basis::{
    point_edge_tangent_basis, point_edge_tangent_basis_2d, point_edge_tangent_basis_2d_jacobian,
    point_edge_tangent_basis_jacobian,
};
pub use point_point_tangent_basis::{
    point_point_tangent_basis, point_point_tangent_basis_2d, point_point_tangent_basis_2d_jacobian,
    point_point_tangent_basis_jacobian,
};
pub use point_triangle_closest_point::{point_triangle_closest_point, point_triangle_closest_point_jacobian};
pub use point_triangle_tangent_basis::{point_triangle_tangent_basis, point_triangle_tangent_basis_jacobian};
pub use relative_velocity::{
    edge_edge_relative_velocity, edge_edge_relative_velocity_jacobian, point_edge_relative_velocity,
    point_edge_relative_velocity_jacobian, point_point_relative_velocity, point_point_relative_velocity_jacobian,
    point_triangle_relative_velocity, point_triangle_relative_velocity_jacobian, relative_velocity_matrix,
};

mod friction_collision;
mod friction_collisions;
mod friction_force;
mod friction_potential;

pub use friction_collision::{FrictionCollision, FrictionCollisionEnergy, FrictionCollisionKind};
pub use friction_collisions::{FrictionCoefficients, FrictionCollisions};
pub use friction_force::{DiffWrt, FrictionCollisionForce};
pub use friction_potential::FrictionPotential;
