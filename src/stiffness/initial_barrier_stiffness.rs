use crate::barrier::Barrier;
use crate::error::{Error, Result, check_dhat, check_dmin, check_finite, check_positive};

/// The initial barrier stiffness and its upper bound, `(kappa, max_kappa)`.
///
/// With $d_0 = (10^{-8} \ell + d_{min})^2$ (a squared distance: $\ell$ = `bbox_diagonal`, the
/// length of the scene's bounding-box diagonal) and $\hat s = \hat d (\hat d + 2 d_{min})$,
/// $\kappa_{min} = s\, \bar m / (4 d_0\, b''(d_0 - d_{min}^2, \hat s))$ with $s$ =
/// `min_barrier_stiffness_scale` (1e11 in IPC Toolkit) and $\bar m$ = `average_mass`;
/// $\kappa_{max} = 100 \kappa_{min}$; and
/// $\kappa = \mathrm{clamp}(-\nabla E \cdot \nabla B / \lVert \nabla B \rVert^2, \kappa_{min}, \kappa_{max})$,
/// where `grad_energy` is $\nabla E$ (the elastic/inertial energy's gradient) and
/// `grad_barrier` is $\nabla B$ (the barrier potential's gradient at $\kappa = 1$); if
/// $\nabla B = 0$, $\kappa = \mathrm{clamp}(1, \kappa_{min}, \kappa_{max})$. When $d_0$ lies past the
/// barrier's support it is moved to $d_{min} \hat d + \hat d^2 / 2$.
///
/// `dhat` and `dmin` are distances (not squared). With area-weighted collisions pass
/// `average_mass / mean(weight)`, as IPC Toolkit advises.
#[allow(clippy::too_many_arguments)]
pub fn initial_barrier_stiffness<B: Barrier + ?Sized>(
    bbox_diagonal: f64,
    barrier: &B,
    dhat: f64,
    average_mass: f64,
    grad_energy: &[f64],
    grad_barrier: &[f64],
    min_barrier_stiffness_scale: f64,
    dmin: f64,
) -> Result<(f64, f64)> {
    check_positive("bbox_diagonal", bbox_diagonal)?;
    check_dhat(dhat)?;
    check_positive("average_mass", average_mass)?;
    check_positive("min_barrier_stiffness_scale", min_barrier_stiffness_scale)?;
    check_dmin(dmin)?;
    if grad_energy.len() != grad_barrier.len() {
        return Err(Error::Shape {
            name: "grad_barrier".into(),
            expected: format!("{} entries, as grad_energy", grad_energy.len()),
            got: format!("{}", grad_barrier.len()),
        });
    }
    check_finite("grad_energy", grad_energy)?;
    check_finite("grad_barrier", grad_barrier)?;

    let activation = dhat * (dhat + 2.0 * dmin);
    let dmin_squared = dmin * dmin;
    let mut d0 = (1e-8 * bbox_diagonal + dmin).powi(2);
    if d0 - dmin_squared >= activation {
        d0 = dmin * dhat + 0.5 * dhat * dhat;
    }
    let min_stiffness = min_barrier_stiffness_scale * average_mass
        / (4.0 * d0 * barrier.second_derivative(d0 - dmin_squared, activation));
    let max_stiffness = 100.0 * min_stiffness;

    let grad_barrier_squared: f64 = grad_barrier.iter().map(|g| g * g).sum();
    let kappa = if grad_barrier_squared == 0.0 {
        1.0
    } else {
        -grad_energy.iter().zip(grad_barrier).map(|(e, b)| e * b).sum::<f64>() / grad_barrier_squared
    };
    Ok((kappa.max(min_stiffness).min(max_stiffness), max_stiffness))
}
