//! Adaptive barrier stiffness, IPC Toolkit's two functions.

use diffipc::stiffness as core;
use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::barrier::barrier_kind;
use crate::convert::IntoPy;

fn vector(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let array: PyArrayLike1<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        PyValueError::new_err(format!("{name}: expected a 1-D array of numbers (a flattened gradient)"))
    })?;
    Ok(array.as_array().iter().copied().collect())
}

/// The initial barrier stiffness and its maximum, `(kappa, max_kappa)`.
///
/// bbox_diagonal: length of the scene's bounding-box diagonal (a length). barrier: the
/// barrier function (e.g. `BarrierPotential.barrier`). dhat, dmin: distances (not squared).
/// average_mass: mean vertex mass (divide by the mean collision weight when area weighting).
/// grad_energy: gradient of the elastic/inertial energy; grad_barrier: gradient of the
/// barrier potential at stiffness 1 (same length). kappa_min = s * average_mass /
/// (4 d0 b''(d0 - dmin^2, dhat (dhat + 2 dmin))) with d0 = (1e-8 bbox_diagonal + dmin)^2,
/// s = min_barrier_stiffness_scale; max_kappa = 100 kappa_min; kappa = clamp(-grad_energy .
/// grad_barrier / |grad_barrier|^2, kappa_min, max_kappa).
#[pyfunction]
#[pyo3(signature = (bbox_diagonal, barrier, dhat, average_mass, grad_energy, grad_barrier, min_barrier_stiffness_scale = 1e11, dmin = 0.0))]
#[allow(clippy::too_many_arguments)]
pub fn initial_barrier_stiffness(
    bbox_diagonal: f64,
    barrier: &Bound<'_, PyAny>,
    dhat: f64,
    average_mass: f64,
    grad_energy: &Bound<'_, PyAny>,
    grad_barrier: &Bound<'_, PyAny>,
    min_barrier_stiffness_scale: f64,
    dmin: f64,
) -> PyResult<(f64, f64)> {
    let kind = barrier_kind(barrier)?;
    let (ge, gb) = (vector("grad_energy", grad_energy)?, vector("grad_barrier", grad_barrier)?);
    core::initial_barrier_stiffness(
        bbox_diagonal,
        &kind,
        dhat,
        average_mass,
        &ge,
        &gb,
        min_barrier_stiffness_scale,
        dmin,
    )
    .py()
}

/// The barrier stiffness after a step: doubled (at most max_barrier_stiffness) when the
/// squared minimum distance is below (dhat_epsilon_scale (bbox_diagonal + dmin))^2 and still
/// decreasing. prev_min_distance and min_distance are squared distances, as
/// `Collisions.compute_minimum_distance` returns them.
#[pyfunction]
#[pyo3(signature = (prev_min_distance, min_distance, max_barrier_stiffness, barrier_stiffness, bbox_diagonal, dhat_epsilon_scale = 1e-9, dmin = 0.0))]
pub fn update_barrier_stiffness(
    prev_min_distance: f64,
    min_distance: f64,
    max_barrier_stiffness: f64,
    barrier_stiffness: f64,
    bbox_diagonal: f64,
    dhat_epsilon_scale: f64,
    dmin: f64,
) -> PyResult<f64> {
    for (name, value) in [
        ("prev_min_distance", prev_min_distance),
        ("min_distance", min_distance),
        ("max_barrier_stiffness", max_barrier_stiffness),
        ("barrier_stiffness", barrier_stiffness),
        ("bbox_diagonal", bbox_diagonal),
        ("dhat_epsilon_scale", dhat_epsilon_scale),
        ("dmin", dmin),
    ] {
        if value.is_nan() || value < 0.0 {
            return Err(PyValueError::new_err(format!("{name}: must be >= 0 and not NaN, got {value}")));
        }
    }
    Ok(core::update_barrier_stiffness(
        prev_min_distance,
        min_distance,
        max_barrier_stiffness,
        barrier_stiffness,
        bbox_diagonal,
        dhat_epsilon_scale,
        dmin,
    ))
}

/// Registers this file's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(initial_barrier_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(update_barrier_stiffness, m)?)?;
    Ok(())
}
