//! `diffipc._core`: the Rust part of the Python package. A thin skin over the core crate:
//! arrays and errors are converted here, no physics is written here.

mod additive_ccd;
mod arrays;
mod barrier;
mod batch;
mod candidates;
mod ccd;
mod collision_handlers;
mod collisions;
mod convert;
mod distance;
mod enums;
mod friction;
mod linalg;
mod material;
mod mesh;
mod potentials;
mod rollout;
mod simulator;
mod state;
mod step_size;
mod stiffness;
mod tet_mesh;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    additive_ccd::register(m)?;
    barrier::register(m)?;
    batch::register(m)?;
    candidates::register(m)?;
    ccd::register(m)?;
    collision_handlers::register(m)?;
    collisions::register(m)?;
    distance::register(m)?;
    friction::register(m)?;
    linalg::register(m)?;
    material::register(m)?;
    mesh::register(m)?;
    potentials::register(m)?;
    rollout::register(m)?;
    simulator::register(m)?;
    stiffness::register(m)?;
    step_size::register(m)?;
    tet_mesh::register(m)?;
    Ok(())
}
