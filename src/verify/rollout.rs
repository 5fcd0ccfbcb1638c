//! Rollout gradients ([`Rollout::backward`]) against central finite differences of whole
//! rollouts, for every parameter kind.
//!
//! The loss is a random linear functional of every state, $L = \sum_t c_t \cdot x_t + d_t \cdot
//! v_t$, so $\partial L/\partial x_t = c_t$ exactly; each parameter kind is perturbed along a
//! random direction. The perturbations are small (1e-6 relative) so that no contact appears or
//! disappears — each check reports whether every perturbed rollout kept the contact set (the
//! number of collisions of each type at every state) — and large enough that the solver's
//! convergence error is far below the difference: [`RolloutScene::frozen`] runs Newton to its
//! floor and polishes it with exact Newton steps, and freezes the adaptive barrier stiffness
//! (the backward pass holds it fixed, so the differences must too).

use std::fmt;

use crate::collisions::Collisions;
use crate::error::Result;
use crate::mesh::CollisionMesh;
use crate::sim::{
    BarrierStiffness, ElasticParameters, ElasticPotential, MaterialModel, Rollout, Simulator, SolverOptions, TetMesh,
};

/// Everything a rollout's loss is differentiated with respect to.
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutInputs {
    /// Initial positions (flat row-major).
    pub positions: Vec<f64>,
    /// Initial velocities (flat row-major).
    pub velocities: Vec<f64>,
    /// External forces of every step (the number of steps).
    pub forces: Vec<Vec<f64>>,
    /// Young's modulus: one value (global) or one per element.
    pub youngs_modulus: Vec<f64>,
    /// Poisson's ratio, as `youngs_modulus`.
    pub poisson_ratio: Vec<f64>,
    /// Density (kg/m³).
    pub density: f64,
    /// Friction coefficient.
    pub friction_mu: f64,
}

/// A scene whose rollout gradients are checked: a mesh above the ground $y$ = `ground`,
/// fixed vertices, settings and the inputs of the rollout.
#[derive(Clone, Debug)]
pub struct RolloutScene {
    /// The mesh (its rest shape; the start is `inputs.positions`).
    pub mesh: TetMesh,
    /// The material model.
    pub model: MaterialModel,
    /// The settings (`friction_mu` is taken from the inputs).
    pub options: SolverOptions,
    /// The ground's height.
    pub ground: f64,
    /// Fixed vertices.
    pub fixed: Vec<usize>,
    /// The inputs of the unperturbed rollout.
    pub inputs: RolloutInputs,
}

impl RolloutScene {
    /// A scene at rest in `mesh`'s rest positions with `steps` steps and no external forces,
    /// global parameters `youngs_modulus` and `poisson_ratio`, density 1000 and no friction.
    pub fn new(mesh: TetMesh, steps: usize, youngs_modulus: f64, poisson_ratio: f64, ground: f64) -> Self {
        let ndof = mesh.ndof();
        let inputs = RolloutInputs {
            positions: mesh.rest_positions().to_vec(),
            velocities: vec![0.0; ndof],
            forces: vec![vec![0.0; ndof]; steps],
            youngs_modulus: vec![youngs_modulus],
            poisson_ratio: vec![poisson_ratio],
            density: 1000.0,
            friction_mu: 0.0,
        };
        Self {
            mesh,
            model: MaterialModel::NeoHookean,
            options: SolverOptions::default(),
            ground,
            fixed: Vec::new(),
            inputs,
        }
    }

    /// The simulation of `inputs` at its start.
    pub fn simulator(&self, inputs: &RolloutInputs) -> Result<Simulator> {
        let parameters = if inputs.youngs_modulus.len() == 1 && inputs.poisson_ratio.len() == 1 {
            ElasticParameters::Global {
                youngs_modulus: inputs.youngs_modulus[0],
                poisson_ratio: inputs.poisson_ratio[0],
            }
        } else {
            ElasticParameters::PerElement {
                youngs_modulus: inputs.youngs_modulus.clone(),
                poisson_ratio: inputs.poisson_ratio.clone(),
            }
        };
        let elasticity = ElasticPotential::with_parameters(self.model, parameters)?;
        let options = SolverOptions { friction_mu: inputs.friction_mu, ..self.options };
        let mut sim =
            Simulator::new(self.mesh.clone(), elasticity, inputs.density, options)?.with_ground(self.ground)?;
        sim.fix_vertices(&self.fixed)?;
        sim.set_state(&inputs.positions, &inputs.velocities)?;
        Ok(sim)
    }

    /// The rollout of `inputs`.
    pub fn run(&self, inputs: &RolloutInputs) -> Result<Rollout> {
        self.simulator(inputs)?.rollout_with_forces(&inputs.forces)
    }

    /// This scene with Newton run to its rounding floor and polished by 3 exact Newton steps,
    /// and the barrier stiffness fixed at the largest its adaptive rule reached in a first run.
    pub fn frozen(mut self) -> Result<Self> {
        self.options.newton_tolerance = 1e-14;
        self.options.max_newton_iterations = 200;
        self.options.polish_steps = 3;
        let warm = self.run(&self.inputs)?;
        let kappa = warm.diagnostics.iter().map(|d| d.barrier_stiffness).fold(0.0, f64::max);
        self.options.barrier_stiffness = BarrierStiffness::Fixed(kappa);
        Ok(self)
    }
}

/// A kind of rollout input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RolloutParameter {
    /// $x_0$.
    InitialPositions,
    /// $v_0$.
    InitialVelocities,
    /// The external forces of every step.
    ExternalForces,
    /// $E$ (global or per element).
    YoungsModulus,
    /// $\nu$ (global or per element).
    PoissonRatio,
    /// $\rho$.
    Density,
    /// $\mu$ (one-sided differences at $\mu = 0$).
    FrictionMu,
}

impl RolloutParameter {
    /// Every kind.
    pub const ALL: [Self; 7] = [
        Self::InitialPositions,
        Self::InitialVelocities,
        Self::ExternalForces,
        Self::YoungsModulus,
        Self::PoissonRatio,
        Self::Density,
        Self::FrictionMu,
    ];
}

/// One parameter kind's check: the adjoint's directional derivative against central
/// differences of whole rollouts.
#[derive(Clone, Debug, PartialEq)]
pub struct RolloutGradientCheck {
    /// The parameter kind.
    pub parameter: RolloutParameter,
    /// $\nabla L \cdot \delta$ from [`Rollout::backward`].
    pub adjoint: f64,
    /// The same by differences.
    pub finite_difference: f64,
    /// $|a - b| / \max(|a|, |b|)$.
    pub relative_error: f64,
    /// Whether every perturbed rollout had the unperturbed one's contact set (else the
    /// difference is not a derivative of one smooth piece).
    pub contact_set_unchanged: bool,
}

/// A deterministic sequence in [-1, 1].
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// The number of collisions of each type (vertex-vertex, edge-vertex, edge-edge, face-vertex,
/// plane-vertex) at every state.
fn contact_set(mesh: &CollisionMesh, options: &SolverOptions, rollout: &Rollout) -> Result<Vec<[usize; 5]>> {
    rollout
        .positions
        .iter()
        .map(|x| {
            let x = mesh.vertices(x)?;
            let c = Collisions::build(mesh, &x, options.dhat, options.dmin, options.broad_phase)?;
            Ok([c.vv().len(), c.ev().len(), c.ee().len(), c.fv().len(), c.pv().len()])
        })
        .collect()
}

/// Checks each of `parameters` on `scene` (use [`RolloutScene::frozen`] first), the loss's
/// weights and the directions drawn from `seed`.
pub fn check_rollout_gradients(
    scene: &RolloutScene,
    parameters: &[RolloutParameter],
    seed: u64,
) -> Result<Vec<RolloutGradientCheck>> {
    let base = scene.run(&scene.inputs)?;
    let mesh = scene.simulator(&scene.inputs)?.collision_mesh().clone();
    let contacts = contact_set(&mesh, &scene.options, &base)?;
    let mut rng = Lcg(seed);
    let ndof = scene.mesh.ndof();
    let states = base.positions.len();
    let c: Vec<Vec<f64>> = (0..states).map(|_| rng.vec(ndof)).collect();
    let d: Vec<Vec<f64>> = (0..states).map(|_| rng.vec(ndof).iter().map(|v| 0.01 * v).collect()).collect();
    let loss = |r: &Rollout| -> f64 {
        r.positions.iter().zip(&c).map(|(x, c)| dot(x, c)).sum::<f64>()
            + r.velocities.iter().zip(&d).map(|(v, d)| dot(v, d)).sum::<f64>()
    };
    let gradients = base.backward(&c, &d)?;
    let free: Vec<bool> = (0..ndof).map(|k| !scene.fixed.contains(&(k / 3))).collect();
    let mut checks = Vec::with_capacity(parameters.len());
    for &parameter in parameters {
        let p = &scene.inputs;
        // The direction δ as a perturbation of the inputs, the difference step, and ∇L·δ.
        type Perturb = Box<dyn Fn(&mut RolloutInputs, f64)>;
        let (perturb, step, adjoint): (Perturb, f64, f64) = match parameter {
            RolloutParameter::InitialPositions => {
                let dir = rng.vec(ndof);
                let adjoint = dot(&gradients.initial_positions, &dir);
                (Box::new(move |q, e| q.positions.iter_mut().zip(&dir).for_each(|(x, d)| *x += e * d)), 1e-7, adjoint)
            }
            RolloutParameter::InitialVelocities => {
                let dir: Vec<f64> = rng.vec(ndof).iter().zip(&free).map(|(d, &f)| if f { *d } else { 0.0 }).collect();
                let adjoint = dot(&gradients.initial_velocities, &dir);
                (Box::new(move |q, e| q.velocities.iter_mut().zip(&dir).for_each(|(v, d)| *v += e * d)), 1e-6, adjoint)
            }
            RolloutParameter::ExternalForces => {
                let dirs: Vec<Vec<f64>> = p.forces.iter().map(|_| rng.vec(ndof)).collect();
                let adjoint = gradients.external_forces.iter().zip(&dirs).map(|(g, d)| dot(g, d)).sum();
                let perturb = move |q: &mut RolloutInputs, e: f64| {
                    for (f, dir) in q.forces.iter_mut().zip(&dirs) {
                        f.iter_mut().zip(dir).for_each(|(f, d)| *f += e * d);
                    }
                };
                (Box::new(perturb), 1e-5, adjoint)
            }
            RolloutParameter::YoungsModulus => {
                let scale = p.youngs_modulus[0];
                let dir: Vec<f64> =
                    rng.vec(p.youngs_modulus.len()).iter().map(|d| scale * (0.5 + 0.5 * d.abs())).collect();
                let adjoint = dot(&gradients.youngs_modulus, &dir);
                (
                    Box::new(move |q, e| q.youngs_modulus.iter_mut().zip(&dir).for_each(|(y, d)| *y += e * d)),
                    1e-6,
                    adjoint,
                )
            }
            RolloutParameter::PoissonRatio => {
                let dir = rng.vec(p.poisson_ratio.len());
                let adjoint = dot(&gradients.poisson_ratio, &dir);
                (
                    Box::new(move |q, e| q.poisson_ratio.iter_mut().zip(&dir).for_each(|(v, d)| *v += e * d)),
                    1e-6,
                    adjoint,
                )
            }
            RolloutParameter::Density => {
                let scale = p.density;
                (Box::new(move |q, e| q.density += e * scale), 1e-4, gradients.density * scale)
            }
            RolloutParameter::FrictionMu => (Box::new(|q, e| q.friction_mu += e), 1e-6, gradients.friction_mu),
        };
        let mut unchanged = true;
        let mut at = |e: f64| -> Result<f64> {
            let mut q = scene.inputs.clone();
            perturb(&mut q, e);
            let rollout = scene.run(&q)?;
            unchanged &= contact_set(&mesh, &scene.options, &rollout)? == contacts;
            Ok(loss(&rollout))
        };
        // Central differences; one-sided (second order) where the parameter is on its bound.
        let finite_difference = if parameter == RolloutParameter::FrictionMu && scene.inputs.friction_mu == 0.0 {
            (-3.0 * loss(&base) + 4.0 * at(step)? - at(2.0 * step)?) / (2.0 * step)
        } else {
            (at(step)? - at(-step)?) / (2.0 * step)
        };
        let relative_error =
            (finite_difference - adjoint).abs() / finite_difference.abs().max(adjoint.abs()).max(1e-300);
        checks.push(RolloutGradientCheck {
            parameter,
            adjoint,
            finite_difference,
            relative_error,
            contact_set_unchanged: unchanged,
        });
    }
    Ok(checks)
}

/// The rollout-gradient rows of a report, printable as a table.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RolloutReport {
    /// (scene name, check) rows.
    pub rows: Vec<(String, RolloutGradientCheck)>,
}

impl RolloutReport {
    /// The rows out of `tolerance` (relative) or whose perturbation changed the contact set.
    pub fn failing(&self, tolerance: f64) -> Vec<&(String, RolloutGradientCheck)> {
        self.rows.iter().filter(|(_, c)| !(c.relative_error <= tolerance && c.contact_set_unchanged)).collect()
    }
}

impl fmt::Display for RolloutReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let width = self.rows.iter().map(|(s, _)| s.len()).chain([5]).max().unwrap_or(5);
        writeln!(
            f,
            "{:<width$}  {:<18}  {:>17}  {:>17}  {:>9}  contacts",
            "scene", "parameter", "adjoint", "differences", "rel err"
        )?;
        for (scene, c) in &self.rows {
            writeln!(
                f,
                "{:<width$}  {:<18}  {:>17.10e}  {:>17.10e}  {:>9.1e}  {}",
                scene,
                format!("{:?}", c.parameter),
                c.adjoint,
                c.finite_difference,
                c.relative_error,
                if c.contact_set_unchanged { "kept" } else { "CHANGED" }
            )?;
        }
        Ok(())
    }
}

/// The scenes of the built-in report: a 10 cm cube (resolution 2) resting and sliding on the
/// ground with friction, and a cube sliding over another (turned so no edges are parallel),
/// 3-4 steps each; every parameter kind.
pub fn builtin_rollout_report(seed: u64) -> Result<RolloutReport> {
    let cube = |gap: f64| TetMesh::cube(2, 0.1).and_then(|m| m.translated([0.0, 0.05 + gap, 0.0]));
    let mut sliding = RolloutScene::new(cube(4e-4)?, 4, 1e5, 0.4, 0.0);
    sliding.inputs.friction_mu = 0.3;
    let resting = sliding.clone();
    sliding.inputs.velocities = (0..sliding.mesh.ndof()).map(|k| [0.5, 0.0, 0.2][k % 3]).collect();
    let (sin, cos) = 0.37_f64.sin_cos();
    let base = TetMesh::cube(2, 0.1)?;
    let turned: Vec<f64> = base
        .rest_positions()
        .chunks_exact(3)
        .flat_map(|p| [cos * p[0] + sin * p[2] + 0.0137, p[1] + 0.1508, -sin * p[0] + cos * p[2] + 0.0071])
        .collect();
    let lower = cube(4e-4)?;
    let lower_dofs = lower.ndof();
    let stacked = TetMesh::concatenate(&[lower, TetMesh::new(turned, base.tetrahedra().to_vec())?])?;
    let mut two = RolloutScene::new(stacked, 3, 1e5, 0.4, 0.0);
    two.inputs.friction_mu = 0.2;
    two.inputs.velocities =
        (0..two.mesh.ndof()).map(|k| if k >= lower_dofs && k % 3 == 0 { 0.3 } else { 0.0 }).collect();
    let mut report = RolloutReport::default();
    for (name, scene) in [("cube resting", resting), ("cube sliding", sliding), ("two cubes", two)] {
        for check in check_rollout_gradients(&scene.frozen()?, &RolloutParameter::ALL, seed)? {
            report.rows.push((name.to_owned(), check));
        }
    }
    Ok(report)
}
