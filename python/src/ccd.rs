//! Continuous collision detection of single primitive pairs: `(is_colliding, toi)`.

use diffipc::ccd::{self as core, CcdOptions};
use pyo3::prelude::*;

use crate::arrays::Points;
use crate::convert::IntoPy;

fn options(min_distance: f64, tmax: f64, tolerance: f64, max_iterations: usize) -> CcdOptions {
    CcdOptions { min_distance, tmax, tolerance, max_iterations }
}

/// `(True, toi)` at the first (conservative) time of impact in [0, tmax], else `(False, tmax)`:
/// the answer of every Python CCD call.
pub(crate) fn answer(toi: Option<f64>, tmax: f64) -> (bool, f64) {
    match toi {
        Some(t) => (true, t),
        None => (false, tmax),
    }
}

/// Defines a Python CCD function over K points at t0 then K at t1, in 2D/3D or 3D only.
macro_rules! ccd_function {
    ($name:ident, [$($arg:ident),+], $read:ident, $signature:literal) => {
        #[doc = concat!(
            "Conservative continuous collision detection (`", stringify!($name), "`): linear ",
            "trajectories from the `_t0` to the `_t1` positions; returns (is_colliding, toi), toi the ",
            "earliest time in [0, tmax] at which the primitives may be within `min_distance` (a ",
            "distance). Never misses a contact; an iteration cap ends it conservatively."
        )]
        #[pyfunction]
        #[pyo3(signature = ($($arg),+, min_distance = 0.0, tmax = 1.0, tolerance = 1e-6, max_iterations = crate::convert::Count(10_000_000)))]
        #[pyo3(text_signature = $signature)]
        #[allow(clippy::too_many_arguments)]
        pub fn $name(
            py: Python<'_>,
            $($arg: &Bound<'_, PyAny>,)+
            min_distance: f64,
            tmax: f64,
            tolerance: f64,
            max_iterations: crate::convert::Count,
        ) -> PyResult<(bool, f64)> {
            let options = options(min_distance, tmax, tolerance, max_iterations.0);
            ccd_function!(@body py, core::$name, [$($arg),+], options, $read)
                .map(|toi| answer(toi, tmax))
        }
    };
    (@body $py:ident, $core:path, [$($arg:ident),+], $options:ident, read) => {
        match Points::read([$(stringify!($arg)),+], [$($arg),+])? {
            Points::D2([$($arg),+]) => $py.detach(|| $core($(&$arg),+, &$options)).py(),
            Points::D3([$($arg),+]) => $py.detach(|| $core($(&$arg),+, &$options)).py(),
        }
    };
    (@body $py:ident, $core:path, [$($arg:ident),+], $options:ident, read_3d) => {{
        let [$($arg),+] = Points::read_3d([$(stringify!($arg)),+], [$($arg),+], stringify!($core))?;
        $py.detach(|| $core($(&$arg),+, &$options)).py()
    }};
}

ccd_function!(
    point_point_ccd,
    [p0_t0, p1_t0, p0_t1, p1_t1],
    read,
    "(p0_t0, p1_t0, p0_t1, p1_t1, min_distance=0.0, tmax=1.0, tolerance=1e-06, max_iterations=10000000)"
);
ccd_function!(
    point_edge_ccd,
    [p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1],
    read,
    "(p_t0, e0_t0, e1_t0, p_t1, e0_t1, e1_t1, min_distance=0.0, tmax=1.0, tolerance=1e-06, max_iterations=10000000)"
);
ccd_function!(
    edge_edge_ccd,
    [ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1],
    read_3d,
    "(ea0_t0, ea1_t0, eb0_t0, eb1_t0, ea0_t1, ea1_t1, eb0_t1, eb1_t1, min_distance=0.0, tmax=1.0, tolerance=1e-06, max_iterations=10000000)"
);
ccd_function!(
    point_triangle_ccd,
    [p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1],
    read_3d,
    "(p_t0, t0_t0, t1_t0, t2_t0, p_t1, t0_t1, t1_t1, t2_t1, min_distance=0.0, tmax=1.0, tolerance=1e-06, max_iterations=10000000)"
);

/// Registers this file's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(point_point_ccd, m)?)?;
    m.add_function(wrap_pyfunction!(point_edge_ccd, m)?)?;
    m.add_function(wrap_pyfunction!(edge_edge_ccd, m)?)?;
    m.add_function(wrap_pyfunction!(point_triangle_ccd, m)?)?;
    Ok(())
}
