//! Hyperelastic materials (`diffipc.material`): Neo-Hookean, stable Neo-Hookean and fixed
//! corotated, with torch-diffsim's names, and their energy assembled over a tetrahedral mesh.

use diffipc::sim::material::{ElementEnergy, Lame, check_youngs_poisson};
use diffipc::sim::{ElasticParameters, ElasticPotential, MaterialModel};
use nalgebra::Matrix3;
use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::convert::IntoPy;
use crate::linalg::PSDProjectionMethod;
use crate::potentials::{Derivatives, to_scipy_csc};
use crate::tet_mesh::{TetrahedralMesh, matrices_to_numpy};

/// Two 1-D arrays.
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// One number for every element, or one per element.
enum Values {
    Global(f64),
    PerElement(Vec<f64>),
}

impl Values {
    fn read(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(value) = obj.extract::<f64>() {
            return Ok(Values::Global(value));
        }
        let values: Vec<f64> = obj.extract().map_err(|_| {
            PyValueError::new_err(format!("{name}: expected a number or a 1-D sequence of one number per element"))
        })?;
        Ok(Values::PerElement(values))
    }
}

fn model_name(model: MaterialModel) -> &'static str {
    match model {
        MaterialModel::NeoHookean => "NeoHookean",
        MaterialModel::StableNeoHookean => "StableNeoHookean",
        MaterialModel::FixedCorotated => "FixedCorotated",
    }
}

fn parse_model(model: &str) -> PyResult<MaterialModel> {
    match model.to_ascii_lowercase().replace(['-', '_', ' '], "").as_str() {
        "neohookean" => Ok(MaterialModel::NeoHookean),
        "stableneohookean" => Ok(MaterialModel::StableNeoHookean),
        "fixedcorotated" => Ok(MaterialModel::FixedCorotated),
        _ => Err(PyValueError::new_err(format!(
            "model: expected \"NeoHookean\", \"StableNeoHookean\" or \"FixedCorotated\", got {model:?}"
        ))),
    }
}

/// Reads one (3, 3) or a batch (M, 3, 3) of deformation gradients; `true` when batched.
fn deformation_gradients(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<(Vec<Matrix3<f64>>, bool)> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|_| PyValueError::new_err(format!("{name}: expected an array of shape (3, 3) or (M, 3, 3)")))?;
    let shape = array.shape().to_vec();
    let batched = match shape.as_slice() {
        [3, 3] => false,
        [_, 3, 3] => true,
        _ => return Err(PyValueError::new_err(format!("{name}: expected shape (3, 3) or (M, 3, 3), got {shape:?}"))),
    };
    let values: Vec<f64> = array.as_array().iter().copied().collect();
    diffipc::error::check_finite(name, &values).py()?;
    Ok((values.chunks_exact(9).map(Matrix3::from_row_slice).collect(), batched))
}

/// A hyperelastic material: an energy density $\Psi(F)$ of the deformation gradient with
/// Young's modulus $E$ (`youngs_modulus`, Pa) and Poisson's ratio $\nu$ (`poissons_ratio`),
/// each one number or one per tetrahedron. Lamé parameters:
/// $\mu_L = E / (2(1 + \nu))$, $\lambda_L = E \nu / ((1 + \nu)(1 - 2\nu))$; $E > 0$ and
/// $-1 < \nu < 1/2$ or ValueError.
///
/// `model` is "NeoHookean" ($\frac{\mu}{2}(I_C - 3) - \mu \ln J + \frac{\lambda}{2}(\ln J)^2$,
/// infinite for $J \le 0$), "StableNeoHookean" (Smith et al. 2018, finite for inverted
/// elements, with the paper's $\mu = \frac43\mu_L$, $\lambda = \lambda_L + \frac56\mu_L$) or
/// "FixedCorotated" ($\mu\|F - R\|^2 + \frac{\lambda}{2}(J - 1)^2$), $I_C = \|F\|_F^2$,
/// $J = \det F$. Over a mesh the energy is $\Psi(x) = \sum_e V_e \Psi(F_e(x))$ (J when $E$ is
/// in Pa and lengths in m), with gradient, sparse Hessian and derivatives with respect to
/// $E$ and $\nu$. `derivatives` chooses handwritten kernels (default) or autodiff.
#[pyclass(module = "diffipc.material", subclass, frozen)]
pub struct Material {
    potential: ElasticPotential,
}

impl Material {
    /// The elastic energy over a mesh.
    pub(crate) fn potential(&self) -> &ElasticPotential {
        &self.potential
    }

    fn build(
        model: MaterialModel,
        youngs_modulus: &Bound<'_, PyAny>,
        poissons_ratio: &Bound<'_, PyAny>,
        derivatives: Derivatives,
    ) -> PyResult<Self> {
        let e = Values::read("youngs_modulus", youngs_modulus)?;
        let nu = Values::read("poissons_ratio", poissons_ratio)?;
        let parameters = match (e, nu) {
            (Values::Global(e), Values::Global(nu)) => {
                ElasticParameters::Global { youngs_modulus: e, poisson_ratio: nu }
            }
            (e, nu) => {
                let len = match (&e, &nu) {
                    (Values::PerElement(v), _) | (_, Values::PerElement(v)) => v.len(),
                    _ => unreachable!("one of them is per element"),
                };
                let expand = |name: &str, values: Values| -> PyResult<Vec<f64>> {
                    match values {
                        Values::Global(v) => Ok(vec![v; len]),
                        Values::PerElement(v) if v.len() == len => Ok(v),
                        Values::PerElement(v) => Err(PyValueError::new_err(format!(
                            "{name}: {} values, but the other parameter has {len}",
                            v.len()
                        ))),
                    }
                };
                if len == 0 {
                    return Err(PyValueError::new_err("youngs_modulus, poissons_ratio: empty per-element arrays"));
                }
                ElasticParameters::PerElement {
                    youngs_modulus: expand("youngs_modulus", e)?,
                    poisson_ratio: expand("poissons_ratio", nu)?,
                }
            }
        };
        for k in 0..parameters.len() {
            let (e, nu) = parameters.youngs_poisson(k);
            let at = if parameters.is_global() { String::new() } else { format!(" (element {k})") };
            if !(e.is_finite() && e > 0.0) {
                return Err(PyValueError::new_err(format!("youngs_modulus: must be finite and > 0, got {e}{at}")));
            }
            if !(nu > -1.0 && nu < 0.5) {
                return Err(PyValueError::new_err(format!("poissons_ratio: must be in (-1, 0.5), got {nu}{at}")));
            }
            check_youngs_poisson(e, nu).py()?;
        }
        let potential = ElasticPotential::with_parameters(model, parameters).py()?.with_derivatives(derivatives.into());
        Ok(Self { potential })
    }

    fn model(&self) -> MaterialModel {
        self.potential.model()
    }

    /// A per-pair value as a float (global) or an array (per element).
    fn per_pair<'py>(&self, py: Python<'py>, f: impl Fn(f64, f64) -> f64) -> PyResult<Bound<'py, PyAny>> {
        let parameters = self.potential.parameters();
        let values: Vec<f64> = (0..parameters.len())
            .map(|k| {
                let (e, nu) = parameters.youngs_poisson(k);
                f(e, nu)
            })
            .collect();
        if parameters.is_global() {
            Ok(values[0].into_pyobject(py)?.into_any())
        } else {
            Ok(PyArray1::from_vec(py, values).into_any())
        }
    }

    /// The model's parameters $(\mu, \lambda)$ for `count` inputs (repeated when global).
    fn model_parameters_for(&self, name: &str, count: usize) -> PyResult<Vec<Lame<f64>>> {
        let parameters = self.potential.parameters();
        if !parameters.is_global() && parameters.len() != count {
            return Err(PyValueError::new_err(format!(
                "{name}: {count} deformation gradients, but the material has {} per-element parameters",
                parameters.len()
            )));
        }
        Ok((0..count)
            .map(|e| {
                let (ym, nu) = parameters.youngs_poisson(if parameters.is_global() { 0 } else { e });
                self.model().parameters(ym, nu)
            })
            .collect())
    }

    fn mesh_positions<'py>(
        &self,
        mesh: &TetrahedralMesh,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<crate::arrays::Positions<'py>> {
        let parameters = self.potential.parameters();
        if !parameters.is_global() && parameters.len() != mesh.inner.num_elements() {
            return Err(PyValueError::new_err(format!(
                "mesh: has {} tetrahedra, but the material has {} per-element parameters",
                mesh.inner.num_elements(),
                parameters.len()
            )));
        }
        mesh.read_positions_view("x", x)
    }
}

#[pymethods]
#[allow(non_snake_case)]
impl Material {
    #[new]
    #[pyo3(signature = (model = "StableNeoHookean", youngs_modulus = None, poissons_ratio = None, derivatives = Derivatives::HANDWRITTEN))]
    fn new(
        py: Python<'_>,
        model: &str,
        youngs_modulus: Option<&Bound<'_, PyAny>>,
        poissons_ratio: Option<&Bound<'_, PyAny>>,
        derivatives: Derivatives,
    ) -> PyResult<Self> {
        let e = youngs_modulus.cloned().unwrap_or_else(|| 1e6_f64.into_pyobject(py).expect("float").into_any());
        let nu = poissons_ratio.cloned().unwrap_or_else(|| 0.45_f64.into_pyobject(py).expect("float").into_any());
        Self::build(parse_model(model)?, &e, &nu, derivatives)
    }

    /// Pickles as the constructor call of its class: `Material(model, E, nu, derivatives)`, or
    /// `NeoHookean(E, nu, derivatives)` and so on for the named models (per-element values kept).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let this = slf.get();
        let (e, nu) = (this.youngs_modulus(py)?, this.poissons_ratio(py)?);
        let derivatives = this.derivatives().into_pyobject(py)?.into_any();
        let class = slf.get_type();
        let args = if class.is(py.get_type::<Material>()) {
            PyTuple::new(py, [this.model_name().into_pyobject(py)?.into_any(), e, nu, derivatives])?
        } else {
            PyTuple::new(py, [e, nu, derivatives])?
        };
        Ok((class.into_any(), args))
    }

    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Material>().is_ok_and(|o| {
            let (a, b) = (&o.get().potential, &slf.get().potential);
            o.get_type().is(slf.get_type())
                && a.model() == b.model()
                && a.parameters() == b.parameters()
                && a.derivatives() == b.derivatives()
        })
    }

    /// The energy density's name: "NeoHookean", "StableNeoHookean" or "FixedCorotated".
    #[getter]
    fn model_name(&self) -> &'static str {
        model_name(self.model())
    }

    /// Young's modulus $E$ (Pa): a float, or an array of one per element.
    #[getter]
    fn youngs_modulus<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_pair(py, |e, _| e)
    }

    /// torch-diffsim's name for `youngs_modulus`.
    #[getter(E)]
    fn e<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.youngs_modulus(py)
    }

    /// Poisson's ratio $\nu$: a float, or an array of one per element.
    #[getter]
    fn poissons_ratio<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_pair(py, |_, nu| nu)
    }

    /// torch-diffsim's name for `poissons_ratio`.
    #[getter]
    fn nu<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.poissons_ratio(py)
    }

    /// The Lamé shear modulus $\mu_L = E / (2(1 + \nu))$ (Pa).
    #[getter]
    fn mu<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_pair(py, |e, nu| Lame::from_youngs_poisson(e, nu).mu)
    }

    /// Lamé's first parameter $\lambda_L = E\nu / ((1 + \nu)(1 - 2\nu))$ (Pa).
    #[getter]
    fn lam<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_pair(py, |e, nu| Lame::from_youngs_poisson(e, nu).lambda)
    }

    /// The parameters $(\mu, \lambda)$ the energy density is written in (Pa): the Lamé ones,
    /// or for StableNeoHookean $(\frac43\mu_L, \lambda_L + \frac56\mu_L)$.
    #[getter]
    fn model_parameters<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let model = self.model();
        Ok((
            self.per_pair(py, |e, nu| model.parameters(e, nu).mu)?,
            self.per_pair(py, |e, nu| model.parameters(e, nu).lambda)?,
        ))
    }

    /// How derivatives are computed (HANDWRITTEN or AUTODIFF).
    #[getter]
    fn derivatives(&self) -> Derivatives {
        match self.potential.derivatives() {
            diffipc::scalar::Derivatives::Handwritten => Derivatives::HANDWRITTEN,
            diffipc::scalar::Derivatives::Autodiff => Derivatives::AUTODIFF,
        }
    }

    /// $\Psi(F)$ (J/m^3 when $E$ is in Pa) of `F` (3, 3) -> float, or (M, 3, 3) -> (M,)
    /// (M = number of elements for per-element parameters). NeoHookean gives inf for
    /// $\det F \le 0$.
    #[pyo3(name = "energy_density")]
    fn energy_density_py<'py>(&self, py: Python<'py>, F: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (f, batched) = deformation_gradients("F", F)?;
        let parameters = self.model_parameters_for("F", f.len())?;
        let model = self.model();
        let psi: Vec<f64> = f.iter().zip(&parameters).map(|(f, p)| model.energy_density(f, p)).collect();
        if batched { Ok(PyArray1::from_vec(py, psi).into_any()) } else { Ok(psi[0].into_pyobject(py)?.into_any()) }
    }

    /// The first Piola-Kirchhoff stress $P = \partial\Psi/\partial F$ (Pa), same shape as `F`.
    /// NaN where a NeoHookean element is inverted.
    fn first_piola_kirchhoff_stress<'py>(&self, py: Python<'py>, F: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (f, batched) = deformation_gradients("F", F)?;
        let parameters = self.model_parameters_for("F", f.len())?;
        let model = self.model();
        let p: Vec<Matrix3<f64>> = f.iter().zip(&parameters).map(|(f, q)| model.first_piola(f, q)).collect();
        let array = matrices_to_numpy(py, &p)?;
        if batched { Ok(array.into_any()) } else { Ok(array.get_item(0)?) }
    }

    /// Same as `first_piola_kirchhoff_stress` (torch-diffsim's clamped variant's name; here
    /// exact, nothing is clamped).
    fn first_piola_kirchhoff_stress_analytic<'py>(
        &self,
        py: Python<'py>,
        F: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.first_piola_kirchhoff_stress(py, F)
    }

    /// Elastic forces on the 4 vertices of every element (M, 4, 3), $f_a = -V P \nabla N_a$ with
    /// $\nabla N_a$ row $a - 1$ of $D_m^{-1}$ ($a \ge 1$) and $\nabla N_0 = -\sum_a \nabla N_a$:
    /// minus the gradient of $V \Psi(F)$. `F`, `Dm_inv` (M, 3, 3), `volume` (M,).
    #[allow(non_snake_case)]
    fn compute_elastic_forces<'py>(
        &self,
        py: Python<'py>,
        F: &Bound<'py, PyAny>,
        Dm_inv: &Bound<'py, PyAny>,
        volume: Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (f, _) = deformation_gradients("F", F)?;
        let (dm_inv, _) = deformation_gradients("Dm_inv", Dm_inv)?;
        if dm_inv.len() != f.len() || volume.len() != f.len() {
            return Err(PyValueError::new_err(format!(
                "Dm_inv, volume: expected {} of each (one per F), got {} and {}",
                f.len(),
                dm_inv.len(),
                volume.len()
            )));
        }
        diffipc::error::check_finite("volume", &volume).py()?;
        let parameters = self.model_parameters_for("F", f.len())?;
        let model = self.model();
        let mut forces = Vec::with_capacity(12 * f.len());
        for e in 0..f.len() {
            let energy = ElementEnergy {
                model,
                parameters: parameters[e],
                rest_shape_inverse: dm_inv[e],
                rest_volume: volume[e],
            };
            let g = energy.pull_back(&model.first_piola(&f[e], &parameters[e]));
            forces.extend(g.iter().map(|v| -v));
        }
        Ok(PyArray1::from_vec(py, forces).reshape([f.len(), 4, 3])?.into_any())
    }

    /// $\Psi(x) = \sum_e V_e \Psi(F_e(x))$ over `mesh` at positions `x` (N, 3); inf when a
    /// NeoHookean element is inverted.
    fn energy(&self, py: Python<'_>, mesh: &TetrahedralMesh, x: &Bound<'_, PyAny>) -> PyResult<f64> {
        let x = self.mesh_positions(mesh, x)?;
        let x = x.as_slice();
        py.detach(|| self.potential.value(&mesh.inner, x)).py()
    }

    /// $\nabla\Psi(x)$, flat (3N,) row-major like `x.ravel()`; ValueError naming the element
    /// when a NeoHookean element is inverted.
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.mesh_positions(mesh, x)?;
        let x = x.as_slice();
        let g = py.detach(|| self.potential.gradient(&mesh.inner, x)).py()?;
        Ok(PyArray1::from_vec(py, g))
    }

    /// $\nabla^2\Psi(x)$ as a scipy.sparse.csc_matrix (3N x 3N), each element's stress derivative
    /// dP/dF projected by `project_hessian_to_psd` (NONE, CLAMP or ABS; in closed form from its
    /// eigensystem) before it is mapped to the element's 12 dof and assembled.
    #[pyo3(signature = (mesh, x, project_hessian_to_psd = PSDProjectionMethod::NONE))]
    fn hessian<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        x: &Bound<'py, PyAny>,
        project_hessian_to_psd: PSDProjectionMethod,
    ) -> PyResult<Bound<'py, PyAny>> {
        let x = self.mesh_positions(mesh, x)?;
        let x = x.as_slice();
        let h = py.detach(|| self.potential.hessian(&mesh.inner, x, project_hessian_to_psd.into())).py()?;
        to_scipy_csc(py, &h)
    }

    /// $(\partial\Psi/\partial E, \partial\Psi/\partial\nu)$: two arrays of length 1 (global
    /// parameters) or one entry per element (J/Pa and J).
    fn parameter_gradient<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<ArrayPair<'py>> {
        let x = self.mesh_positions(mesh, x)?;
        let x = x.as_slice();
        let g = py.detach(|| self.potential.parameter_gradient(&mesh.inner, x)).py()?;
        Ok((PyArray1::from_vec(py, g.youngs_modulus), PyArray1::from_vec(py, g.poisson_ratio)))
    }

    /// $(\partial\nabla\Psi/\partial E, \partial\nabla\Psi/\partial\nu)$: two scipy.sparse
    /// csc_matrix of shape (3N, P), P = 1 for global parameters or the number of elements.
    fn gradient_parameter_jacobian<'py>(
        &self,
        py: Python<'py>,
        mesh: &TetrahedralMesh,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let x = self.mesh_positions(mesh, x)?;
        let x = x.as_slice();
        let j = py.detach(|| self.potential.gradient_parameter_jacobian(&mesh.inner, x)).py()?;
        PyTuple::new(py, [to_scipy_csc(py, &j.youngs_modulus)?, to_scipy_csc(py, &j.poisson_ratio)?])
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let py = slf.py();
        let this = slf.get();
        let class = slf.get_type().name()?;
        let show = |v: Bound<'_, PyAny>| -> PyResult<String> {
            if let Ok(x) = v.extract::<f64>() { Ok(format!("{x:?}")) } else { Ok(format!("<{} values>", v.len()?)) }
        };
        let model = if class == "Material" { format!("model={:?}, ", this.model_name()) } else { String::new() };
        Ok(format!(
            "{class}({model}youngs_modulus={}, poissons_ratio={})",
            show(this.youngs_modulus(py)?)?,
            show(this.poissons_ratio(py)?)?
        ))
    }
}

macro_rules! material_class {
    ($name:ident, $model:expr, $doc:literal) => {
        #[doc = $doc]
        #[doc = ""]
        #[doc = "Arguments: `youngs_modulus` (Pa, default 1e6) and `poissons_ratio` (default 0.45), each a number or one per element, and `derivatives`. Everything else is inherited from `Material`."]
        #[pyclass(extends = Material, module = "diffipc.material", frozen)]
        pub struct $name;

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = (youngs_modulus = None, poissons_ratio = None, derivatives = Derivatives::HANDWRITTEN))]
            fn new(
                py: Python<'_>,
                youngs_modulus: Option<&Bound<'_, PyAny>>,
                poissons_ratio: Option<&Bound<'_, PyAny>>,
                derivatives: Derivatives,
            ) -> PyResult<PyClassInitializer<Self>> {
                let e = youngs_modulus.cloned().unwrap_or_else(|| 1e6_f64.into_pyobject(py).expect("float").into_any());
                let nu = poissons_ratio.cloned().unwrap_or_else(|| 0.45_f64.into_pyobject(py).expect("float").into_any());
                Ok(PyClassInitializer::from(Material::build($model, &e, &nu, derivatives)?).add_subclass($name))
            }
        }
    };
}

material_class!(
    NeoHookean,
    MaterialModel::NeoHookean,
    "Compressible Neo-Hookean: $\\Psi = \\frac{\\mu}{2}(I_C - 3) - \\mu \\ln J + \\frac{\\lambda}{2}(\\ln J)^2$ with the Lamé parameters; infinite for $J \\le 0$."
);
material_class!(
    StableNeoHookean,
    MaterialModel::StableNeoHookean,
    "Stable Neo-Hookean (Smith, de Goes and Kim 2018): $\\Psi = \\frac{\\mu}{2}(I_C - 3) + \\frac{\\lambda}{2}(J - 1)^2 - \\frac{3\\mu}{4}(J - 1) - \\frac{\\mu}{2}\\ln\\frac{I_C + 1}{4}$, $\\mu = \\frac43\\mu_L$, $\\lambda = \\lambda_L + \\frac56\\mu_L$; finite and smooth for inverted elements (torch-diffsim's class of this name is a different, Neo-Hookean-like energy)."
);
material_class!(
    FixedCorotated,
    MaterialModel::FixedCorotated,
    "Fixed corotated (Stomakhin et al. 2012): $\\Psi = \\mu\\|F - R\\|_F^2 + \\frac{\\lambda}{2}(J - 1)^2$, $R$ the rotation of the polar decomposition, with the Lamé parameters."
);

/// Registers this file's classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Material>()?;
    m.add_class::<NeoHookean>()?;
    m.add_class::<StableNeoHookean>()?;
    m.add_class::<FixedCorotated>()?;
    Ok(())
}
