//! `diffipc._core`: the Rust part of the Python package. A thin skin over the core crate:
//! arrays and errors are converted here, no physics is written here.

mod arrays;
mod convert;
mod distance;
mod enums;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    distance::register(m)?;
    Ok(())
}
