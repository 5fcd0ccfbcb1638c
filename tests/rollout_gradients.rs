//! Rollout gradients by the adjoint ([`diffipc::sim::Rollout::backward`]) against central
//! finite differences of whole rollouts ([`diffipc::verify::rollout`]: how the loss and the
//! perturbations are chosen), for every parameter kind, on scenes with active contact.

use diffipc::sim::TetMesh;
use diffipc::verify::{RolloutParameter, RolloutScene, builtin_rollout_report, check_rollout_gradients};

const TOLERANCE: f64 = 1e-4;

fn assert_within(scene: RolloutScene, parameters: &[RolloutParameter], seed: u64) {
    let checks = check_rollout_gradients(&scene.frozen().unwrap(), parameters, seed).unwrap();
    for c in &checks {
        println!("{c:?}");
        assert!(c.contact_set_unchanged, "{:?}: a perturbation changed the contact set", c.parameter);
        assert!(c.relative_error <= TOLERANCE, "{c:?}");
    }
}

#[test]
fn the_builtin_scenes_resting_sliding_and_two_cubes() {
    let report = builtin_rollout_report(1).unwrap();
    println!("{report}");
    assert_eq!(report.rows.len(), 3 * RolloutParameter::ALL.len());
    assert!(report.failing(TOLERANCE).is_empty(), "{report}");
}

fn sliding_cube(gap: f64, velocity: [f64; 3], mu: f64) -> RolloutScene {
    let mesh = TetMesh::cube(2, 0.1).unwrap().translated([0.0, 0.05 + gap, 0.0]).unwrap();
    let mut scene = RolloutScene::new(mesh, 4, 1e5, 0.4, 0.0);
    scene.inputs.velocities = (0..scene.mesh.ndof()).map(|k| velocity[k % 3]).collect();
    scene.inputs.friction_mu = mu;
    scene
}

#[test]
fn a_cube_sliding_without_friction_has_a_friction_gradient() {
    // At mu = 0 the forward pass has no friction, but dL/dmu is that of the rollout's contacts
    // (one-sided differences).
    let parameters = [RolloutParameter::FrictionMu, RolloutParameter::InitialPositions];
    assert_within(sliding_cube(4e-4, [0.5, 0.0, 0.0], 0.0), &parameters, 3);
}

#[test]
fn per_element_parameters_with_fixed_vertices() {
    // A cube hanging from its fixed top face, its bottom sliding on the ground's barrier.
    let mut scene = sliding_cube(6e-4, [0.3, 0.0, 0.0], 0.2);
    scene.fixed = (0..scene.mesh.num_vertices()).filter(|&v| scene.mesh.rest_positions()[3 * v + 1] > 0.1).collect();
    let elements = scene.mesh.num_elements();
    scene.inputs.youngs_modulus = (0..elements).map(|e| 1e5 * (1.0 + 0.3 * ((e as f64) * 0.7).sin())).collect();
    scene.inputs.poisson_ratio = (0..elements).map(|e| 0.35 + 0.05 * ((e as f64) * 1.3).cos()).collect();
    assert_within(scene, &RolloutParameter::ALL, 5);
}

#[test]
fn backward_rejects_malformed_adjoints() {
    let scene = sliding_cube(4e-4, [0.0; 3], 0.0);
    let rollout = scene.run(&scene.inputs).unwrap();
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
