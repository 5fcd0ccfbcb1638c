//! The elastic energy of a mesh, assembled in parallel.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use nalgebra::SVector;
use rayon::prelude::*;

use super::{ElasticParameters, ParameterGradient, ParameterJacobian};
use crate::collisions::Stencil;
use crate::error::{Error, Result};
use crate::linalg::PSDProjectionMethod;
use crate::potentials::assembly::{HessianAssembly, add_local_gradients};
use crate::scalar::{Derivatives, Handwritten, autodiff_gradient};
use crate::sim::TetMesh;
use crate::sim::material::{ElementEnergy, Lame, Material, MaterialModel};

/// The elastic energy $\Psi(x) = \sum_e V_e \Psi(F_e(x))$ of a [`TetMesh`] at positions $x$
/// (flat row-major, `mesh.ndof()` values) for a material model with global or per-element
/// parameters; gradient dense, Hessian sparse (faer CSC), each element's stress derivative
/// $\partial P/\partial F$ optionally projected to PSD first
/// ([`ElementEnergy::projected_hessian`]).
///
/// Derivatives come from the handwritten kernels by default, from autodiff with
/// [`Self::with_derivatives`]. The Neo-Hookean model is undefined for inverted elements:
/// its energy is $+\infty$ there and its derivatives an error naming the element.
///
/// ```
/// use diffipc::linalg::PSDProjectionMethod;
/// use diffipc::sim::{ElasticPotential, Material, TetMesh};
///
/// let mesh = TetMesh::cube(2, 1.0)?;
/// let elasticity = ElasticPotential::new(&Material::stable_neo_hookean(1e5, 0.3)?);
/// let mut x = mesh.rest_positions().to_vec();
/// assert!(elasticity.value(&mesh, &x)?.abs() < 1e-9);
/// x.iter_mut().step_by(3).for_each(|x| *x *= 1.1); // stretch along x
/// assert!(elasticity.value(&mesh, &x)? > 0.0);
/// let hessian = elasticity.hessian(&mesh, &x, PSDProjectionMethod::Clamp)?;
/// assert_eq!(hessian.nrows(), mesh.ndof());
/// # Ok::<(), diffipc::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct ElasticPotential {
    model: MaterialModel,
    parameters: ElasticParameters,
    model_parameters: Vec<Lame<f64>>,
    derivatives: Derivatives,
}

/// A tetrahedron as an assembly stencil: its vertices and its element index.
struct Element {
    vertices: [usize; 4],
    index: usize,
}

impl Stencil for Element {
    fn vertex_ids(&self) -> &[usize] {
        &self.vertices
    }
}

impl ElasticPotential {
    /// The energy of `material` on every element.
    pub fn new(material: &Material) -> Self {
        Self {
            model: material.model(),
            parameters: ElasticParameters::Global {
                youngs_modulus: material.youngs_modulus(),
                poisson_ratio: material.poisson_ratio(),
            },
            model_parameters: vec![material.parameters()],
            derivatives: Derivatives::Handwritten,
        }
    }

    /// The energy of `model` with `parameters`; fails if a pair is invalid
    /// ([`ElasticParameters::check`]).
    pub fn with_parameters(model: MaterialModel, parameters: ElasticParameters) -> Result<Self> {
        parameters.check()?;
        let model_parameters = parameters.model_parameters(model);
        Ok(Self { model, parameters, model_parameters, derivatives: Derivatives::Handwritten })
    }

    /// The energy of `model` with Young's modulus and Poisson's ratio given per element.
    pub fn per_element(model: MaterialModel, youngs_modulus: Vec<f64>, poisson_ratio: Vec<f64>) -> Result<Self> {
        Self::with_parameters(model, ElasticParameters::PerElement { youngs_modulus, poisson_ratio })
    }

    /// This potential computing its derivatives the way `derivatives` says.
    pub fn with_derivatives(mut self, derivatives: Derivatives) -> Self {
        self.derivatives = derivatives;
        self
    }

    /// The energy density model.
    pub fn model(&self) -> MaterialModel {
        self.model
    }

    /// The material parameters.
    pub fn parameters(&self) -> &ElasticParameters {
        &self.parameters
    }

    /// How derivatives are computed.
    pub fn derivatives(&self) -> Derivatives {
        self.derivatives
    }

    fn parameter_index(&self, element: usize) -> usize {
        if self.parameters.is_global() { 0 } else { element }
    }

    /// The energy of element `element` of `mesh` (panics if it is out of range).
    pub fn element_energy(&self, mesh: &TetMesh, element: usize) -> ElementEnergy {
        ElementEnergy {
            model: self.model,
            parameters: self.model_parameters[self.parameter_index(element)],
            rest_shape_inverse: mesh.rest_shape_inverses()[element],
            rest_volume: mesh.rest_volumes()[element],
        }
    }

    fn check(&self, mesh: &TetMesh, x: &[f64]) -> Result<()> {
        if !self.parameters.is_global() && self.parameters.len() != mesh.num_elements() {
            return Err(Error::Shape {
                name: "parameters".into(),
                expected: format!("{} per-element values, one per mesh element", mesh.num_elements()),
                got: format!("{} values", self.parameters.len()),
            });
        }
        mesh.check_positions("x", x)
    }

    /// [`Self::check`], and for a model undefined on inverted elements, that none is.
    fn check_derivable(&self, mesh: &TetMesh, x: &[f64]) -> Result<()> {
        self.check(mesh, x)?;
        if self.model.allows_inversion() {
            return Ok(());
        }
        let inverted = (0..mesh.num_elements()).into_par_iter().find_first(|&e| {
            let det = self.element_energy(mesh, e).deformation_gradient(&mesh.element_positions(e, x)).determinant();
            det.is_nan() || det <= 0.0
        });
        match inverted {
            None => Ok(()),
            Some(e) => {
                let det =
                    self.element_energy(mesh, e).deformation_gradient(&mesh.element_positions(e, x)).determinant();
                Err(Error::OutOfRange {
                    name: "x".into(),
                    reason: format!(
                        "element {e} is inverted or flat (det F = {det:e}); the {:?} energy is infinite there \
                         (use StableNeoHookean or FixedCorotated for meshes that may invert)",
                        self.model
                    ),
                })
            }
        }
    }

    fn elements(mesh: &TetMesh) -> Vec<Element> {
        mesh.tetrahedra().iter().enumerate().map(|(index, &vertices)| Element { vertices, index }).collect()
    }

    /// $\Psi(x)$ (J when $E$ is in Pa and lengths in m); $+\infty$ if a Neo-Hookean element
    /// is inverted.
    pub fn value(&self, mesh: &TetMesh, x: &[f64]) -> Result<f64> {
        use crate::scalar::Energy;
        self.check(mesh, x)?;
        Ok((0..mesh.num_elements())
            .into_par_iter()
            .with_min_len(256)
            .map(|e| self.element_energy(mesh, e).value(&mesh.element_positions(e, x)))
            .sum())
    }

    /// $\nabla\Psi(x)$, dense, flat row-major like `x`.
    pub fn gradient(&self, mesh: &TetMesh, x: &[f64]) -> Result<Vec<f64>> {
        self.check_derivable(mesh, x)?;
        let mut gradient = vec![0.0; mesh.ndof()];
        add_local_gradients::<12, _>(
            &Self::elements(mesh),
            x,
            |element, local| {
                let energy = self.element_energy(mesh, element.index);
                match self.derivatives {
                    Derivatives::Handwritten => energy.gradient(local),
                    Derivatives::Autodiff => autodiff_gradient(&energy, local).1,
                }
            },
            &mut gradient,
        );
        Ok(gradient)
    }

    /// $\nabla^2\Psi(x)$, `ndof x ndof` sparse, each element's stress derivative projected by
    /// `psd` in deformation-gradient space first ([`ElementEnergy::projected_hessian`];
    /// [`PSDProjectionMethod::None`] for the exact Hessian).
    pub fn hessian(&self, mesh: &TetMesh, x: &[f64], psd: PSDProjectionMethod) -> Result<SparseColMat<usize, f64>> {
        self.check_derivable(mesh, x)?;
        let mut assembly = HessianAssembly::new(mesh.hessian_pattern().clone());
        // Each element's stress derivative is projected in deformation-gradient space
        // (ElementEnergy::projected_hessian) and scattered at blocks found once per mesh.
        assembly.add_local_hessians_at::<12, 4>(mesh.hessian_blocks(), |e| {
            let (energy, local) = (self.element_energy(mesh, e), mesh.element_positions(e, x));
            match self.derivatives {
                Derivatives::Handwritten => energy.projected_hessian(&local, psd),
                Derivatives::Autodiff => energy.autodiff_projected_hessian(&local, psd),
            }
        })?;
        Ok(assembly.into_sparse())
    }

    /// $\partial\Psi/\partial E_k$ and $\partial\Psi/\partial\nu_k$ (one entry for global
    /// parameters, one per element otherwise), by the chain rule through the model's
    /// parameters: $\frac{\partial W_e}{\partial E} = V_e\left(\Psi_\mu \frac{\partial\mu}{\partial
    /// E} + \Psi_\lambda \frac{\partial\lambda}{\partial E}\right)$
    /// ([`MaterialModel::parameters_jacobian`]).
    pub fn parameter_gradient(&self, mesh: &TetMesh, x: &[f64]) -> Result<ParameterGradient> {
        self.check_derivable(mesh, x)?;
        let per_element: Vec<[f64; 2]> = (0..mesh.num_elements())
            .into_par_iter()
            .map(|e| {
                let [d_mu, d_lambda] = self.element_energy(mesh, e).parameter_gradient(&mesh.element_positions(e, x));
                let jacobian = self.youngs_poisson_jacobian(e);
                [0, 1].map(|c| d_mu * jacobian[(0, c)] + d_lambda * jacobian[(1, c)])
            })
            .collect();
        let (youngs_modulus, poisson_ratio) = if self.parameters.is_global() {
            let sum = |c: usize| per_element.iter().map(|d| d[c]).sum::<f64>();
            (vec![sum(0)], vec![sum(1)])
        } else {
            (per_element.iter().map(|d| d[0]).collect(), per_element.iter().map(|d| d[1]).collect())
        };
        Ok(ParameterGradient { youngs_modulus, poisson_ratio })
    }

    fn youngs_poisson_jacobian(&self, element: usize) -> nalgebra::Matrix2<f64> {
        let (e, nu) = self.parameters.youngs_poisson(self.parameter_index(element));
        self.model.parameters_jacobian(e, nu)
    }

    /// $\partial\nabla\Psi(x)/\partial E$ and $\partial\nabla\Psi(x)/\partial\nu$ as `ndof x P`
    /// sparse matrices ([`ParameterJacobian`]), from each element's
    /// [`ElementEnergy::gradient_parameter_derivative`] and the same chain rule as
    /// [`Self::parameter_gradient`].
    pub fn gradient_parameter_jacobian(&self, mesh: &TetMesh, x: &[f64]) -> Result<ParameterJacobian> {
        self.check_derivable(mesh, x)?;
        let locals: Vec<[SVector<f64, 12>; 2]> = (0..mesh.num_elements())
            .into_par_iter()
            .map(|e| {
                let [d_mu, d_lambda] =
                    self.element_energy(mesh, e).gradient_parameter_derivative(&mesh.element_positions(e, x));
                let jacobian = self.youngs_poisson_jacobian(e);
                [0, 1].map(|c| d_mu * jacobian[(0, c)] + d_lambda * jacobian[(1, c)])
            })
            .collect();
        let ndof = mesh.ndof();
        let matrix = |c: usize| -> SparseColMat<usize, f64> {
            if self.parameters.is_global() {
                let mut column = vec![0.0; ndof];
                for (tet, local) in mesh.tetrahedra().iter().zip(&locals) {
                    for (k, &v) in tet.iter().enumerate() {
                        for d in 0..3 {
                            column[3 * v + d] += local[c][3 * k + d];
                        }
                    }
                }
                let symbolic = SymbolicSparseColMat::new_checked(ndof, 1, vec![0, ndof], None, (0..ndof).collect());
                SparseColMat::new(symbolic, column)
            } else {
                let mut rows = Vec::with_capacity(12 * locals.len());
                let mut values = Vec::with_capacity(12 * locals.len());
                for (tet, local) in mesh.tetrahedra().iter().zip(&locals) {
                    let mut order = [0, 1, 2, 3];
                    order.sort_unstable_by_key(|&k| tet[k]);
                    for k in order {
                        for d in 0..3 {
                            rows.push(3 * tet[k] + d);
                            values.push(local[c][3 * k + d]);
                        }
                    }
                }
                let pointers = (0..=locals.len()).map(|e| 12 * e).collect();
                let symbolic = SymbolicSparseColMat::new_checked(ndof, locals.len(), pointers, None, rows);
                SparseColMat::new(symbolic, values)
            }
        };
        Ok(ParameterJacobian { youngs_modulus: matrix(0), poisson_ratio: matrix(1) })
    }
}
