//! Rollout gradients by the adjoint ([`Rollout::backward`]) against central finite
//! differences of whole rollouts, for every parameter kind, on scenes with active contact.
//!
//! The loss is a random linear functional of every state, $L = \sum_t c_t \cdot x_t + d_t \cdot
//! v_t$, so $\partial L/\partial x_t = c_t$ exactly; each parameter kind is perturbed along a
//! random direction. How the perturbations are chosen: small enough (1e-6 relative) that no
//! contact appears or disappears — the test asserts that every perturbed rollout has the same
//! number of collisions at every step as the unperturbed one — and large enough that the
//! solver's convergence error (Newton run to the rounding floor) is far below the difference.

use diffipc::collisions::Collisions;
use diffipc::mesh::CollisionMesh;
use diffipc::sim::{
    BarrierStiffness, ElasticPotential, Gradients, MaterialModel, Rollout, Simulator, SolverOptions, TetMesh,
};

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

/// Everything a rollout's loss is differentiated with respect to.
#[derive(Clone, Debug)]
struct Params {
    x0: Vec<f64>,
    v0: Vec<f64>,
    forces: Vec<Vec<f64>>,
    youngs_modulus: Vec<f64>,
    poisson_ratio: Vec<f64>,
    density: f64,
    mu: f64,
}

struct Scene {
    mesh: TetMesh,
    options: SolverOptions,
    ground: f64,
    fixed: Vec<usize>,
    params: Params,
}

impl Scene {
    fn simulator(&self, p: &Params, options: SolverOptions) -> Simulator {
        let elasticity = if p.youngs_modulus.len() == 1 {
            ElasticPotential::with_parameters(
                MaterialModel::NeoHookean,
                diffipc::sim::ElasticParameters::Global {
                    youngs_modulus: p.youngs_modulus[0],
                    poisson_ratio: p.poisson_ratio[0],
                },
            )
        } else {
            ElasticPotential::per_element(MaterialModel::NeoHookean, p.youngs_modulus.clone(), p.poisson_ratio.clone())
        }
        .unwrap();
        let options = SolverOptions { friction_mu: p.mu, ..options };
        let mut sim = Simulator::new(self.mesh.clone(), elasticity, p.density, options)
            .unwrap()
            .with_ground(self.ground)
            .unwrap();
        sim.fix_vertices(&self.fixed).unwrap();
        sim.set_state(&p.x0, &p.v0).unwrap();
        sim
    }

    fn run(&self, p: &Params) -> Rollout {
        self.simulator(p, self.options).rollout_with_forces(&p.forces).unwrap()
    }
}

/// A scene's options with the adaptive stiffness of a first run frozen (the backward pass
/// holds kappa fixed, so the finite differences must too) and Newton run to its floor and
/// polished by exact Newton steps (projected Newton alone converges only linearly, leaving an
/// error that finite differences would see as noise).
fn frozen(scene: &mut Scene) {
    let mut options = scene.options;
    options.newton_tolerance = 1e-14;
    options.max_newton_iterations = 200;
    options.polish_steps = 3;
    let warm = scene.simulator(&scene.params, options).rollout_with_forces(&scene.params.forces).unwrap();
    let kappa = warm.diagnostics.iter().map(|d| d.barrier_stiffness).fold(0.0, f64::max);
    options.barrier_stiffness = BarrierStiffness::Fixed(kappa);
    scene.options = options;
}

fn loss(rollout: &Rollout, c: &[Vec<f64>], d: &[Vec<f64>]) -> f64 {
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    rollout.positions.iter().zip(c).map(|(x, c)| dot(x, c)).sum::<f64>()
        + rollout.velocities.iter().zip(d).map(|(v, d)| dot(v, d)).sum::<f64>()
}

/// The number of collisions of each type (vertex-vertex, edge-vertex, edge-edge, face-vertex,
/// plane-vertex) at every state: the contact set, as far as a perturbation could change it.
fn collision_counts(mesh: &CollisionMesh, options: &SolverOptions, rollout: &Rollout) -> Vec<[usize; 5]> {
    rollout
        .positions
        .iter()
        .map(|x| {
            let x = mesh.vertices(x).unwrap();
            let c = Collisions::build(mesh, &x, options.dhat, options.dmin, options.broad_phase).unwrap();
            [c.vv().len(), c.ev().len(), c.ee().len(), c.fv().len(), c.pv().len()]
        })
        .collect()
}

/// Checks every parameter kind of `scene` (those with a nonzero `scale`).
fn check_scene(mut scene: Scene, seed: u64, kinds: &[&str]) {
    frozen(&mut scene);
    let base = scene.run(&scene.params);
    let mesh = scene.simulator(&scene.params, scene.options).collision_mesh().clone();
    let counts = collision_counts(&mesh, &scene.options, &base);
    assert!(counts.iter().flatten().any(|&c| c > 0), "the scene has no contact: {counts:?}");
    let mut rng = Lcg(seed);
    let ndof = scene.mesh.ndof();
    let states = base.positions.len();
    let c: Vec<Vec<f64>> = (0..states).map(|_| rng.vec(ndof)).collect();
    let d: Vec<Vec<f64>> = (0..states).map(|_| rng.vec(ndof).iter().map(|v| 0.01 * v).collect()).collect();
    let gradients: Gradients = base.backward(&c, &d).unwrap();
    let free: Vec<bool> = {
        let fixed = &scene.fixed;
        (0..ndof).map(|k| !fixed.contains(&(k / 3))).collect()
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    let mut failures = Vec::new();
    for &kind in kinds {
        let p = &scene.params;
        // (direction as a perturbation of Params, step, the adjoint's directional derivative)
        let (perturb, eps, adjoint): (Box<dyn Fn(&mut Params, f64)>, f64, f64) = match kind {
            "initial_positions" => {
                let dir = rng.vec(ndof);
                let adjoint = dot(&gradients.initial_positions, &dir);
                (
                    Box::new(move |q: &mut Params, e| q.x0.iter_mut().zip(&dir).for_each(|(x, d)| *x += e * d)),
                    1e-7,
                    adjoint,
                )
            }
            "initial_velocities" => {
                let dir: Vec<f64> = rng.vec(ndof).iter().zip(&free).map(|(d, &f)| if f { *d } else { 0.0 }).collect();
                let adjoint = dot(&gradients.initial_velocities, &dir);
                (
                    Box::new(move |q: &mut Params, e| q.v0.iter_mut().zip(&dir).for_each(|(v, d)| *v += e * d)),
                    1e-6,
                    adjoint,
                )
            }
            "external_forces" => {
                let dirs: Vec<Vec<f64>> = p.forces.iter().map(|_| rng.vec(ndof)).collect();
                let adjoint = gradients.external_forces.iter().zip(&dirs).map(|(g, d)| dot(g, d)).sum();
                (
                    Box::new(move |q: &mut Params, e| {
                        for (f, dir) in q.forces.iter_mut().zip(&dirs) {
                            f.iter_mut().zip(dir).for_each(|(f, d)| *f += e * d);
                        }
                    }),
                    1e-5,
                    adjoint,
                )
            }
            "youngs_modulus" => {
                let dir: Vec<f64> = rng.vec(p.youngs_modulus.len()).iter().map(|d| 0.5 + 0.5 * d.abs()).collect();
                let adjoint = dot(&gradients.youngs_modulus, &dir);
                let scale = p.youngs_modulus[0];
                (
                    Box::new(move |q: &mut Params, e| {
                        q.youngs_modulus.iter_mut().zip(&dir).for_each(|(y, d)| *y += e * scale * d)
                    }),
                    1e-6,
                    adjoint * scale,
                )
            }
            "poisson_ratio" => {
                let dir: Vec<f64> = rng.vec(p.poisson_ratio.len());
                let adjoint = dot(&gradients.poisson_ratio, &dir);
                (
                    Box::new(move |q: &mut Params, e| {
                        q.poisson_ratio.iter_mut().zip(&dir).for_each(|(v, d)| *v += e * d)
                    }),
                    1e-6,
                    adjoint,
                )
            }
            "density" => {
                let scale = p.density;
                (Box::new(move |q: &mut Params, e| q.density += e * scale), 1e-4, gradients.density * scale)
            }
            "friction_mu" => (Box::new(|q: &mut Params, e| q.mu += e), 1e-6, gradients.friction_mu),
            other => panic!("unknown kind {other}"),
        };
        // Central differences; one-sided (second order) where the parameter sits on its bound
        // (mu = 0).
        let one_sided = kind == "friction_mu" && scene.params.mu == 0.0;
        let at = |e: f64| {
            let mut q = scene.params.clone();
            perturb(&mut q, e);
            let rollout = scene.run(&q);
            assert_eq!(
                collision_counts(&mesh, &scene.options, &rollout),
                counts,
                "{kind}: a perturbation by {e} changed the contact set"
            );
            loss(&rollout, &c, &d)
        };
        let fd = if one_sided {
            (-3.0 * loss(&base, &c, &d) + 4.0 * at(eps) - at(2.0 * eps)) / (2.0 * eps)
        } else {
            (at(eps) - at(-eps)) / (2.0 * eps)
        };
        let error = (fd - adjoint).abs() / fd.abs().max(adjoint.abs()).max(1e-12);
        println!("{kind}: adjoint {adjoint:.10e} fd {fd:.10e} relative error {error:.2e}");
        if error > 1e-4 {
            failures
                .push(format!("{kind}: adjoint {adjoint} vs central differences {fd} (relative error {error:.2e})"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A 10 cm cube (resolution 2) whose bottom is `gap` above the ground at y = 0.
fn resting_cube(gap: f64, velocity: [f64; 3], mu: f64) -> Scene {
    let mesh = TetMesh::cube(2, 0.1).unwrap().translated([0.0, 0.05 + gap, 0.0]).unwrap();
    let ndof = mesh.ndof();
    let v0: Vec<f64> = (0..ndof).map(|k| velocity[k % 3]).collect();
    let steps = 4;
    let params = Params {
        x0: mesh.rest_positions().to_vec(),
        v0,
        forces: vec![vec![0.0; ndof]; steps],
        youngs_modulus: vec![1e5],
        poisson_ratio: vec![0.4],
        density: 1000.0,
        mu,
    };
    Scene { mesh, options: SolverOptions::default(), ground: 0.0, fixed: Vec::new(), params }
}

const ALL: [&str; 7] = [
    "initial_positions",
    "initial_velocities",
    "external_forces",
    "youngs_modulus",
    "poisson_ratio",
    "density",
    "friction_mu",
];

#[test]
fn a_cube_resting_on_the_ground() {
    check_scene(resting_cube(4e-4, [0.0, 0.0, 0.0], 0.3), 1, &ALL);
}

#[test]
fn a_cube_sliding_on_the_ground() {
    check_scene(resting_cube(4e-4, [0.5, 0.0, 0.2], 0.3), 2, &ALL);
}

#[test]
fn a_cube_sliding_without_friction_has_a_friction_gradient() {
    // At mu = 0 the forward pass has no friction, but dL/dmu is that of the rollout's contacts.
    check_scene(
        resting_cube(4e-4, [0.5, 0.0, 0.0], 0.0),
        3,
        &["friction_mu", "initial_positions", "initial_velocities"],
    );
}

#[test]
fn two_cubes_in_contact() {
    // A cube resting on another that rests on the ground, sliding over it with friction. The
    // upper cube is turned by 0.37 rad about the vertical so that no edge of one is parallel to
    // an edge of the other (parallel edges sit on the switch between distance types, where a
    // perturbation changes the contact set).
    let lower = TetMesh::cube(2, 0.1).unwrap().translated([0.0, 0.0504, 0.0]).unwrap();
    let cube = TetMesh::cube(2, 0.1).unwrap();
    let (sin, cos) = 0.37_f64.sin_cos();
    let turned: Vec<f64> = cube
        .rest_positions()
        .chunks_exact(3)
        .flat_map(|p| [cos * p[0] + sin * p[2] + 0.0137, p[1] + 0.1508, -sin * p[0] + cos * p[2] + 0.0071])
        .collect();
    let upper = TetMesh::new(turned, cube.tetrahedra().to_vec()).unwrap();
    let mesh = TetMesh::concatenate(&[lower.clone(), upper]).unwrap();
    let ndof = mesh.ndof();
    let v0: Vec<f64> = (0..ndof).map(|k| if k >= lower.ndof() && k % 3 == 0 { 0.3 } else { 0.0 }).collect();
    let steps = 3;
    let params = Params {
        x0: mesh.rest_positions().to_vec(),
        v0,
        forces: vec![vec![0.0; ndof]; steps],
        youngs_modulus: vec![1e5],
        poisson_ratio: vec![0.4],
        density: 1000.0,
        mu: 0.2,
    };
    let scene = Scene { mesh, options: SolverOptions::default(), ground: 0.0, fixed: Vec::new(), params };
    check_scene(scene, 4, &ALL);
}

#[test]
fn per_element_parameters_with_fixed_vertices() {
    // A cube hanging from its fixed top face, its bottom swinging onto the ground's barrier.
    let mut scene = resting_cube(6e-4, [0.3, 0.0, 0.0], 0.2);
    let top: Vec<usize> =
        (0..scene.mesh.num_vertices()).filter(|&v| scene.mesh.rest_positions()[3 * v + 1] > 0.1).collect();
    scene.fixed = top;
    let elements = scene.mesh.num_elements();
    let mut rng = Lcg(9);
    scene.params.youngs_modulus = (0..elements).map(|_| 1e5 * (1.0 + 0.3 * rng.next())).collect();
    scene.params.poisson_ratio = (0..elements).map(|_| 0.35 + 0.05 * rng.next()).collect();
    check_scene(scene, 5, &ALL);
}

#[test]
fn backward_rejects_malformed_adjoints() {
    let scene = resting_cube(4e-4, [0.0; 3], 0.0);
    let rollout = scene.run(&scene.params);
    let ndof = scene.mesh.ndof();
    let error = rollout.backward(&[vec![0.0; ndof]], &[]).unwrap_err().to_string();
    assert!(error.contains("dloss_dpositions"), "{error}");
    let mut short = vec![vec![0.0; ndof]; rollout.positions.len()];
    short[2].pop();
    assert!(rollout.backward(&[], &short).unwrap_err().to_string().contains("dloss_dvelocities[2]"));
    let mut nan = vec![vec![0.0; ndof]; rollout.positions.len()];
    nan[1][0] = f64::NAN;
    assert!(rollout.backward(&nan, &[]).is_err());
    // No loss, no gradient.
    let zero = rollout.backward(&[], &[]).unwrap();
    assert!(zero.initial_positions.iter().chain(&zero.initial_velocities).all(|&g| g == 0.0));
    assert_eq!(zero.external_forces.len(), rollout.num_steps());
}
