//! Integration tests of the public Rust API: one binary, one module per concern.

mod barrier;
mod broad_phase;
mod ccd;
mod ccd_additive;
mod ccd_stepsize;
mod collisions;
mod distance_edge_edge;
mod distance_point;
mod friction;
mod friction_kernels;
mod linalg;
mod mesh;
mod potentials;
mod rollout_gradients;
mod scalar;
mod sim;
mod simulator;
mod stiffness;
mod verify;
mod vertex_repulsion;
mod voxelize;
