//! Hyperelastic materials: an energy density $\Psi(F)$ of the deformation gradient, written
//! once generic over the scalar, with closed-form stress $P = \partial\Psi/\partial F$ and
//! stress derivative $\partial P/\partial F$, and the per-element energy
//! $W(x) = V \Psi(F(x))$ over a tetrahedron's 12 dof ([`ElementEnergy`]).
//!
//! Models ([`MaterialModel`]): Neo-Hookean, stable Neo-Hookean (Smith et al. 2018) and fixed
//! corotated (Stomakhin et al. 2012). Each is built from Young's modulus $E$ and Poisson's
//! ratio $\nu$ through the Lamé parameters ([`Lame::from_youngs_poisson`]), reparameterised
//! for the stable Neo-Hookean model as its paper prescribes ([`MaterialModel::parameters`]).
//! All three densities are linear in their two parameters, $\Psi = \mu \Psi_\mu(F) + \lambda
//! \Psi_\lambda(F)$, which makes derivatives with respect to them closed-form.

pub mod eigensystem;
mod element_energy;
pub mod fixed_corotated;
pub mod invariants;
mod lame;
pub mod neo_hookean;
pub mod stable_neo_hookean;

pub use element_energy::ElementEnergy;
pub use lame::{Lame, check_youngs_poisson};

use eigensystem::StretchHessian;
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector3};

use crate::error::Result;
use crate::linalg::PSDProjectionMethod;
use crate::scalar::Scalar;

/// Which energy density.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MaterialModel {
    /// $\frac{\mu}{2}(I_C - 3) - \mu \ln J + \frac{\lambda}{2}(\ln J)^2$
    /// ([`neo_hookean`]); $+\infty$ for inverted elements.
    NeoHookean,
    /// Smith et al. 2018 ([`stable_neo_hookean`]): defined and smooth for inverted elements.
    #[default]
    StableNeoHookean,
    /// $\mu\|F - R\|^2 + \frac{\lambda}{2}(J - 1)^2$ ([`fixed_corotated`]).
    FixedCorotated,
}

impl MaterialModel {
    /// Whether the energy is finite for inverted elements ($J \le 0$).
    pub fn allows_inversion(self) -> bool {
        self != Self::NeoHookean
    }

    /// The model's parameters from Young's modulus $E$ and Poisson's ratio $\nu$, for any
    /// scalar: the Lamé parameters $(\mu_L, \lambda_L)$ ([`Lame::from_youngs_poisson`]) for
    /// Neo-Hookean and fixed corotated; for stable Neo-Hookean the paper's reparameterisation
    /// $\mu = \frac43 \mu_L$, $\lambda = \lambda_L + \frac56 \mu_L$ (so its small-strain limit
    /// is linear elasticity with $E$ and $\nu$).
    pub fn parameters<D: Scalar>(self, youngs_modulus: D, poisson_ratio: D) -> Lame<D> {
        let lame = Lame::from_youngs_poisson(youngs_modulus, poisson_ratio);
        match self {
            Self::StableNeoHookean => Lame { mu: lame.mu * (4.0 / 3.0), lambda: lame.lambda + lame.mu * (5.0 / 6.0) },
            Self::NeoHookean | Self::FixedCorotated => lame,
        }
    }

    /// $\partial(\mu, \lambda)/\partial(E, \nu)$ of [`Self::parameters`] (rows $\mu, \lambda$;
    /// columns $E, \nu$).
    pub fn parameters_jacobian(self, youngs_modulus: f64, poisson_ratio: f64) -> Matrix2<f64> {
        let jacobian = Lame::youngs_poisson_jacobian(youngs_modulus, poisson_ratio);
        match self {
            Self::StableNeoHookean => Matrix2::new(4.0 / 3.0, 0.0, 5.0 / 6.0, 1.0) * jacobian,
            Self::NeoHookean | Self::FixedCorotated => jacobian,
        }
    }

    /// $\Psi(F)$ with parameters `parameters`, for any scalar (both $F$ and the parameters may
    /// carry derivatives).
    pub fn energy_density<D: Scalar>(self, f: &Matrix3<D>, parameters: &Lame<D>) -> D {
        match self {
            Self::NeoHookean => neo_hookean::energy_density(f, parameters),
            Self::StableNeoHookean => stable_neo_hookean::energy_density(f, parameters),
            Self::FixedCorotated => fixed_corotated::energy_density(f, parameters),
        }
    }

    /// The first Piola-Kirchhoff stress $P = \partial\Psi/\partial F$ (Pa).
    pub fn first_piola(self, f: &Matrix3<f64>, parameters: &Lame<f64>) -> Matrix3<f64> {
        match self {
            Self::NeoHookean => neo_hookean::first_piola(f, parameters),
            Self::StableNeoHookean => stable_neo_hookean::first_piola(f, parameters),
            Self::FixedCorotated => fixed_corotated::first_piola(f, parameters),
        }
    }

    /// $\partial\operatorname{vec}(P)/\partial\operatorname{vec}(F)$ (9 x 9, column-major
    /// $\operatorname{vec}$, see [`invariants`]).
    pub fn first_piola_derivative(self, f: &Matrix3<f64>, parameters: &Lame<f64>) -> SMatrix<f64, 9, 9> {
        match self {
            Self::NeoHookean => neo_hookean::first_piola_derivative(f, parameters),
            Self::StableNeoHookean => stable_neo_hookean::first_piola_derivative(f, parameters),
            Self::FixedCorotated => fixed_corotated::first_piola_derivative(f, parameters),
        }
    }

    /// The closed-form eigensystem of $\partial^2\Psi/\partial F^2$ at signed singular values
    /// `sigma` ([`eigensystem`]).
    pub fn stretch_hessian(self, sigma: &Vector3<f64>, parameters: &Lame<f64>) -> StretchHessian {
        match self {
            Self::NeoHookean => neo_hookean::stretch_hessian(sigma, parameters),
            Self::StableNeoHookean => stable_neo_hookean::stretch_hessian(sigma, parameters),
            Self::FixedCorotated => fixed_corotated::stretch_hessian(sigma, parameters),
        }
    }

    /// [`Self::first_piola_derivative`] (symmetrised) projected onto the positive
    /// semi-definite cone by `method`, in closed form from its eigensystem
    /// ([`eigensystem::project_stress_derivative`]): equal to
    /// [`project_to_psd`](crate::linalg::project_to_psd) of it, to rounding.
    pub fn projected_stress_derivative(
        self,
        f: &Matrix3<f64>,
        parameters: &Lame<f64>,
        method: PSDProjectionMethod,
    ) -> SMatrix<f64, 9, 9> {
        let dp = self.first_piola_derivative(f, parameters);
        let mut dp = (dp + dp.transpose()) * 0.5;
        if method != PSDProjectionMethod::None {
            let svd = eigensystem::signed_svd(f);
            eigensystem::project_stress_derivative(
                &mut dp,
                &svd,
                &self.stretch_hessian(&svd.sigma, parameters),
                method,
            );
        }
        dp
    }

    /// $(\Psi_\mu, \Psi_\lambda) = (\partial\Psi/\partial\mu, \partial\Psi/\partial\lambda)$,
    /// independent of the parameters (the densities are linear in them).
    pub fn energy_density_parameter_gradient(self, f: &Matrix3<f64>) -> [f64; 2] {
        match self {
            Self::NeoHookean => neo_hookean::parameter_gradient(f),
            Self::StableNeoHookean => stable_neo_hookean::parameter_gradient(f),
            Self::FixedCorotated => fixed_corotated::parameter_gradient(f),
        }
    }

    /// $(\partial P/\partial\mu, \partial P/\partial\lambda)$, independent of the parameters.
    pub fn first_piola_parameter_derivative(self, f: &Matrix3<f64>) -> [Matrix3<f64>; 2] {
        match self {
            Self::NeoHookean => neo_hookean::first_piola_parameter_derivative(f),
            Self::StableNeoHookean => stable_neo_hookean::first_piola_parameter_derivative(f),
            Self::FixedCorotated => fixed_corotated::first_piola_parameter_derivative(f),
        }
    }
}

/// A material: a model with Young's modulus $E$ (Pa) and Poisson's ratio $\nu$, and the
/// model's parameters derived from them ([`MaterialModel::parameters`]).
///
/// ```
/// use diffipc::sim::{Material, MaterialModel};
///
/// let rubber = Material::new(MaterialModel::NeoHookean, 1e6, 0.45)?;
/// // mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 nu)).
/// assert!((rubber.parameters().mu - 1e6 / 2.9).abs() < 1e-6);
/// assert!((rubber.parameters().lambda - 0.45e6 / (1.45 * 0.1)).abs() < 1e-4);
/// assert!(Material::new(MaterialModel::NeoHookean, 1e6, 0.5).is_err());
/// # Ok::<(), diffipc::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    model: MaterialModel,
    youngs_modulus: f64,
    poisson_ratio: f64,
    parameters: Lame<f64>,
}

impl Material {
    /// A material of `model`; fails with [`Error::OutOfRange`](crate::Error::OutOfRange)
    /// unless $E > 0$ (finite) and $-1 < \nu < 1/2$.
    pub fn new(model: MaterialModel, youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        check_youngs_poisson(youngs_modulus, poisson_ratio)?;
        Ok(Self { model, youngs_modulus, poisson_ratio, parameters: model.parameters(youngs_modulus, poisson_ratio) })
    }

    /// A Neo-Hookean material ([`Self::new`]).
    pub fn neo_hookean(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        Self::new(MaterialModel::NeoHookean, youngs_modulus, poisson_ratio)
    }

    /// A stable Neo-Hookean material ([`Self::new`]).
    pub fn stable_neo_hookean(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        Self::new(MaterialModel::StableNeoHookean, youngs_modulus, poisson_ratio)
    }

    /// A fixed corotated material ([`Self::new`]).
    pub fn fixed_corotated(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        Self::new(MaterialModel::FixedCorotated, youngs_modulus, poisson_ratio)
    }

    /// The energy density model.
    pub fn model(&self) -> MaterialModel {
        self.model
    }

    /// Young's modulus $E$ (Pa).
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// Poisson's ratio $\nu$.
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }

    /// The model's parameters $(\mu, \lambda)$ (Pa).
    pub fn parameters(&self) -> Lame<f64> {
        self.parameters
    }

    /// $\Psi(F)$ (J/m³ when $E$ is in Pa).
    pub fn energy_density<D: Scalar>(&self, f: &Matrix3<D>) -> D {
        let p = self.parameters.to_scalar::<D>();
        self.model.energy_density(f, &p)
    }

    /// $P = \partial\Psi/\partial F$.
    pub fn first_piola(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        self.model.first_piola(f, &self.parameters)
    }
}
