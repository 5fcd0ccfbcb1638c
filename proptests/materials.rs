//! Element elastic energies $V\Psi(F(x))$ of every material model: handwritten gradient and
//! Hessian vs autodiff (1e-8), autodiff vs central differences, on random rest tetrahedra at
//! scales 1e-2 to 10, for general deformations, near rest, nearly flat ($\det F$ down to
//! 1e-3) and, for the models that allow it, inverted elements; and the derivatives with
//! respect to Young's modulus and Poisson's ratio against autodiff over 14 inputs; the
//! closed-form eigensystem of $\partial P/\partial F$ against a numerical one, and the element
//! Hessian projected with it against its autodiff twin (autodiff $\partial^2\Psi/\partial
//! F^2$, numerical projection).

use diffipc::linalg::PSDProjectionMethod;
use diffipc::scalar::{Energy, Scalar, autodiff_hessian};
use diffipc::sim::MaterialModel;
use diffipc::sim::material::ElementEnergy;
use diffipc::sim::material::eigensystem::{signed_svd, symmetric_eigen3};
use diffipc::sim::tet_mesh::deformation_gradient;
use diffipc::verify::{CheckOptions, check_at_best_step, relative_error};
use nalgebra::{Matrix3, Rotation3, SVector, Unit, Vector3};
use proptest::prelude::*;

use crate::cases;

fn model() -> impl Strategy<Value = MaterialModel> {
    prop_oneof![
        Just(MaterialModel::NeoHookean),
        Just(MaterialModel::StableNeoHookean),
        Just(MaterialModel::FixedCorotated)
    ]
}

fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    (prop::array::uniform3(-1.0f64..1.0), 0.0f64..std::f64::consts::PI).prop_filter_map("axis", |(axis, angle)| {
        let axis = Vector3::from(axis);
        (axis.norm() > 0.1).then(|| Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle))
    })
}

/// Where the deformation's singular values are drawn from.
#[derive(Clone, Copy, Debug)]
enum Regime {
    General,
    NearRest,
    NearlyFlat,
    Inverted,
}

fn singular_values(regime: Regime) -> BoxedStrategy<Vector3<f64>> {
    match regime {
        Regime::General => prop::array::uniform3(0.5f64..2.0).prop_map(Vector3::from).boxed(),
        Regime::NearRest => {
            prop::array::uniform3(-1e-3f64..1e-3).prop_map(|d| Vector3::from(d).add_scalar(1.0)).boxed()
        }
        Regime::NearlyFlat => {
            (0.6f64..2.0, 0.6f64..2.0, -3.0f64..-2.0).prop_map(|(a, b, e)| Vector3::new(a, b, 10f64.powf(e))).boxed()
        }
        // |σ3| well below σ1, σ2: the fixed corotated energy is smooth there.
        Regime::Inverted => {
            (0.8f64..2.0, 0.8f64..2.0, -0.4f64..-1e-3).prop_map(|(a, b, c)| Vector3::new(a, b, c)).boxed()
        }
    }
}

/// A rest tetrahedron at `scale` (not too flat), a deformation $F = U \Sigma V^T$ and the
/// corners $x = F X + t$, so that $F(x) = F$.
fn element(regime: Regime) -> impl Strategy<Value = (Matrix3<f64>, f64, Matrix3<f64>, SVector<f64, 12>)> {
    (
        prop::array::uniform12(-1.0f64..1.0),
        prop::sample::select(vec![1e-2, 1.0, 10.0]),
        singular_values(regime),
        rotation(),
        rotation(),
        prop::array::uniform3(-1.0f64..1.0),
    )
        .prop_filter_map("a well-shaped rest tetrahedron", |(rest, scale, sigma, u, v, t)| {
            let rest = SVector::<f64, 12>::from(rest) * scale;
            let corner = |a: usize| Vector3::new(rest[3 * a], rest[3 * a + 1], rest[3 * a + 2]);
            let dm = Matrix3::from_columns(&[corner(1) - corner(0), corner(2) - corner(0), corner(3) - corner(0)]);
            let longest = dm.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
            let det = dm.determinant();
            (det > 0.05 * longest.powi(3)).then(|| {
                let f = u.matrix() * Matrix3::from_diagonal(&sigma) * v.matrix().transpose();
                let mut x = SVector::<f64, 12>::zeros();
                for a in 0..4 {
                    let p = f * corner(a) + Vector3::from(t) * scale;
                    x.fixed_rows_mut::<3>(3 * a).copy_from(&p);
                }
                (dm.try_inverse().expect("det > 0"), det / 6.0, f, x)
            })
        })
}

fn youngs_poisson() -> impl Strategy<Value = (f64, f64)> {
    ((3.0f64..7.0).prop_map(|e| 10f64.powf(e)), -0.5f64..0.49)
}

fn check(
    model: MaterialModel,
    (dm_inv, volume, f, x): (Matrix3<f64>, f64, Matrix3<f64>, SVector<f64, 12>),
    (e, nu): (f64, f64),
) -> Result<(), TestCaseError> {
    let energy =
        ElementEnergy { model, parameters: model.parameters(e, nu), rest_shape_inverse: dm_inv, rest_volume: volume };
    prop_assert!((energy.deformation_gradient(&x) - f).amax() < 1e-9 * f.amax());
    let options = CheckOptions { gradient_floor: 0.0, hessian_floor: 0.0, ..Default::default() };
    let check = check_at_best_step(&energy, &x, &options);
    prop_assert!(check.gradient_handwritten_vs_autodiff <= 1e-8, "{check:?}");
    prop_assert!(check.hessian_handwritten_vs_autodiff <= 1e-8, "{check:?}");
    prop_assert!(check.gradient_autodiff_vs_finite_difference <= 1e-5, "{check:?}");
    prop_assert!(check.hessian_autodiff_vs_finite_difference <= 1e-5, "{check:?}");
    check_projection(model, &energy, &f, &x)
}

/// The closed-form eigensystem of $\partial P/\partial F$ (signed SVD, eigenvalues) against a
/// numerical eigen-decomposition, and the projected element Hessian against its autodiff twin.
fn check_projection(
    model: MaterialModel,
    energy: &ElementEnergy,
    f: &Matrix3<f64>,
    x: &SVector<f64, 12>,
) -> Result<(), TestCaseError> {
    let svd = signed_svd(f);
    let reconstructed = svd.u * Matrix3::from_diagonal(&svd.sigma) * svd.v.transpose();
    prop_assert!((reconstructed - f).amax() <= 1e-13 * f.amax(), "{f} vs {reconstructed}");
    prop_assert!((svd.u.determinant() - 1.0).abs() < 1e-12 && (svd.v.determinant() - 1.0).abs() < 1e-12);
    prop_assert!(svd.sigma[0] >= svd.sigma[1] && svd.sigma[1] >= svd.sigma[2].abs());
    let stretch = model.stretch_hessian(&svd.sigma, &energy.parameters);
    let mut analytic: Vec<f64> =
        symmetric_eigen3(&stretch.scaling).0.iter().chain(&stretch.flip).chain(&stretch.twist).copied().collect();
    let dp = model.first_piola_derivative(f, &energy.parameters);
    let mut numeric: Vec<f64> = ((dp + dp.transpose()) * 0.5).symmetric_eigenvalues().iter().copied().collect();
    analytic.sort_by(f64::total_cmp);
    numeric.sort_by(f64::total_cmp);
    let scale = numeric.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for (a, n) in analytic.iter().zip(&numeric) {
        prop_assert!((a - n).abs() <= 1e-9 * scale, "{model:?} eigenvalues {analytic:?} vs {numeric:?}");
    }
    for method in [PSDProjectionMethod::Clamp, PSDProjectionMethod::Abs] {
        let (got, twin) = (energy.projected_hessian(x, method), energy.autodiff_projected_hessian(x, method));
        // Rounding is relative to the exact Hessian, which can be far larger than its projection.
        let scale = energy.projected_hessian(x, PSDProjectionMethod::None).amax();
        prop_assert!((got - twin).amax() <= 1e-9 * scale, "{model:?} {method:?}: {:e}", (got - twin).amax() / scale);
        let min = got.symmetric_eigenvalues().min();
        prop_assert!(min >= -1e-10 * scale, "{model:?} {method:?} not PSD: {min:e} of {scale:e}");
    }
    Ok(())
}

/// The element energy as a function of its corners and of $(E, \nu)$: 14 inputs, so the
/// autodiff Hessian holds the mixed derivatives $\partial \nabla W / \partial (E, \nu)$.
struct WithParameters(ElementEnergy);

impl Energy<14> for WithParameters {
    fn value<D: Scalar>(&self, x: &SVector<D, 14>) -> D {
        let corners: SVector<D, 12> = x.fixed_rows::<12>(0).into_owned();
        let f = deformation_gradient(&corners, &self.0.rest_shape_inverse);
        self.0.model.energy_density(&f, &self.0.model.parameters(x[12], x[13])) * self.0.rest_volume
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(32)))]

    #[test]
    fn general_deformations(model in model(), element in element(Regime::General), p in youngs_poisson()) {
        check(model, element, p)?;
    }

    #[test]
    fn near_rest(model in model(), element in element(Regime::NearRest), p in youngs_poisson()) {
        check(model, element, p)?;
    }

    #[test]
    fn nearly_flat(model in model(), element in element(Regime::NearlyFlat), p in youngs_poisson()) {
        check(model, element, p)?;
    }

    #[test]
    fn inverted(
        model in prop_oneof![Just(MaterialModel::StableNeoHookean), Just(MaterialModel::FixedCorotated)],
        element in element(Regime::Inverted),
        p in youngs_poisson(),
    ) {
        check(model, element, p)?;
    }

    #[test]
    fn neo_hookean_is_infinite_when_inverted(element in element(Regime::Inverted), (e, nu) in youngs_poisson()) {
        let (dm_inv, volume, _, x) = element;
        let model = MaterialModel::NeoHookean;
        let energy = ElementEnergy { model, parameters: model.parameters(e, nu), rest_shape_inverse: dm_inv, rest_volume: volume };
        prop_assert_eq!(energy.value(&x), f64::INFINITY);
    }

    /// $\partial W/\partial(E,\nu)$ and $\partial\nabla W/\partial(E,\nu)$ from the
    /// closed forms and the Lamé chain rule equal autodiff through the generic Lamé conversion.
    #[test]
    fn parameter_derivatives(model in model(), element in element(Regime::General), (e, nu) in youngs_poisson()) {
        let (dm_inv, volume, _, x) = element;
        let energy = ElementEnergy { model, parameters: model.parameters(e, nu), rest_shape_inverse: dm_inv, rest_volume: volume };
        let mut y = SVector::<f64, 14>::zeros();
        y.fixed_rows_mut::<12>(0).copy_from(&x);
        y[12] = e;
        y[13] = nu;
        let (_, gradient, hessian) = autodiff_hessian(&WithParameters(energy), &y);
        let jacobian = model.parameters_jacobian(e, nu);
        let [d_mu, d_lambda] = energy.parameter_gradient(&x);
        let [g_mu, g_lambda] = energy.gradient_parameter_derivative(&x);
        for c in 0..2 {
            let value = d_mu * jacobian[(0, c)] + d_lambda * jacobian[(1, c)];
            let expected = gradient[12 + c];
            prop_assert!((value - expected).abs() <= 1e-9 * expected.abs().max(1e-300), "{value} vs {expected}");
            let mixed = g_mu * jacobian[(0, c)] + g_lambda * jacobian[(1, c)];
            let expected: SVector<f64, 12> = hessian.fixed_view::<12, 1>(0, 12 + c).into_owned();
            let error = relative_error(&mixed, &expected, 0.0);
            prop_assert!(error <= 1e-8, "{error:e}");
        }
    }

    /// Young's modulus and Poisson's ratio outside $E > 0$, $-1 < \nu < 1/2$ are errors.
    #[test]
    fn bad_material_parameters_are_errors(e in -1e3f64..1e3, nu in -3.0f64..3.0) {
        let valid = e > 0.0 && nu > -1.0 && nu < 0.5;
        prop_assert_eq!(diffipc::sim::Material::neo_hookean(e, nu).is_ok(), valid);
    }
}
