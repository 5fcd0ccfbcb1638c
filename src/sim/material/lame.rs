//! Lamé parameters from Young's modulus and Poisson's ratio.

use nalgebra::Matrix2;

use crate::error::{Error, Result, check_positive};
use crate::scalar::Scalar;

/// The two parameters $(\mu, \lambda)$ an energy density is written in (Pa when Young's
/// modulus is in Pa), for any scalar so derivatives can be taken with respect to them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lame<D = f64> {
    /// The shear modulus $\mu$ (or the model's reparameterised first parameter).
    pub mu: D,
    /// Lamé's first parameter $\lambda$ (or the model's reparameterised second parameter).
    pub lambda: D,
}

impl<D: Scalar> Lame<D> {
    /// The Lamé parameters of an isotropic linear material with Young's modulus $E$ and
    /// Poisson's ratio $\nu$: $\mu = \frac{E}{2(1 + \nu)}$,
    /// $\lambda = \frac{E \nu}{(1 + \nu)(1 - 2\nu)}$ (inputs not checked; see
    /// [`check_youngs_poisson`]).
    pub fn from_youngs_poisson(youngs_modulus: D, poisson_ratio: D) -> Self {
        let (e, nu) = (youngs_modulus, poisson_ratio);
        let one = D::from(1.0);
        Self { mu: e / ((one + nu) * 2.0), lambda: e * nu / ((one + nu) * (one - nu * 2.0)) }
    }
}

impl Lame<f64> {
    /// These parameters as constants of the scalar type `D` (for an energy generic over it).
    pub fn to_scalar<D: Scalar>(&self) -> Lame<D> {
        Lame { mu: D::from(self.mu), lambda: D::from(self.lambda) }
    }

    /// $\partial(\mu, \lambda) / \partial(E, \nu)$ of [`Lame::from_youngs_poisson`]: rows
    /// $\mu, \lambda$, columns $E, \nu$, with $\partial\mu/\partial E = \frac{1}{2(1+\nu)}$,
    /// $\partial\mu/\partial\nu = -\frac{E}{2(1+\nu)^2}$,
    /// $\partial\lambda/\partial E = \frac{\nu}{(1+\nu)(1-2\nu)}$,
    /// $\partial\lambda/\partial\nu = \frac{E(1 + 2\nu^2)}{(1+\nu)^2(1-2\nu)^2}$.
    pub fn youngs_poisson_jacobian(youngs_modulus: f64, poisson_ratio: f64) -> Matrix2<f64> {
        let (e, nu) = (youngs_modulus, poisson_ratio);
        let (a, b) = (1.0 + nu, 1.0 - 2.0 * nu);
        Matrix2::new(1.0 / (2.0 * a), -e / (2.0 * a * a), nu / (a * b), e * (1.0 + 2.0 * nu * nu) / (a * a * b * b))
    }
}

/// Fails with [`Error::OutOfRange`] unless Young's modulus is positive and finite and
/// Poisson's ratio is in the open interval $(-1, 1/2)$ where $\mu > 0$ and $\lambda$ is
/// finite (the bulk modulus $E / (3(1 - 2\nu))$ is positive).
pub fn check_youngs_poisson(youngs_modulus: f64, poisson_ratio: f64) -> Result<()> {
    check_positive("youngs_modulus", youngs_modulus)?;
    if poisson_ratio > -1.0 && poisson_ratio < 0.5 {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            name: "poisson_ratio".into(),
            reason: format!("must be in (-1, 0.5), got {poisson_ratio}"),
        })
    }
}
