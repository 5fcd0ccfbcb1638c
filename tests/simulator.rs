//! The implicit-Euler IPC simulator on scenes that prove it: free fall, tetrahedra and cube
//! stacks on the ground, a cube on a slope at the friction threshold, and bad input.

use diffipc::Error;
use diffipc::broad_phase::BroadPhaseMethod;
use diffipc::intersections::has_intersections;
use diffipc::mesh::Plane;
use diffipc::scalar::Derivatives;
use diffipc::sim::{ElasticPotential, Material, Rollout, Simulator, SolverOptions, TetMesh};

fn neo_hookean(youngs_modulus: f64) -> ElasticPotential {
    ElasticPotential::new(&Material::neo_hookean(youngs_modulus, 0.4).unwrap())
}

/// Checks every state of `trajectory`: the boundary never intersects itself, no boundary
/// vertex is below the ground `ground`, and every step's minimum distance exceeds `dmin`.
fn assert_never_penetrates(sim: &Simulator, trajectory: &Rollout, ground: f64, dmin: f64) {
    let mesh = sim.collision_mesh();
    for (t, x) in trajectory.positions.iter().enumerate() {
        let vertices = mesh.vertices(x).unwrap();
        assert!(!has_intersections(mesh, &vertices, BroadPhaseMethod::BruteForce).unwrap(), "state {t} intersects");
        let lowest = vertices.chunks_exact(3).map(|p| p[1]).fold(f64::INFINITY, f64::min);
        assert!(lowest - ground > dmin, "state {t}: a vertex is {} above the ground", lowest - ground);
    }
    for (t, d) in trajectory.diagnostics.iter().enumerate() {
        assert!(d.min_distance > dmin, "step {t}: minimum distance {} <= dmin {dmin}", d.min_distance);
    }
}

fn centroid(x: &[f64], vertices: std::ops::Range<usize>) -> [f64; 3] {
    let n = vertices.len() as f64;
    let mut c = [0.0; 3];
    for v in vertices {
        (0..3).for_each(|k| c[k] += x[3 * v + k] / n);
    }
    c
}

fn lowest_and_highest(x: &[f64], vertices: std::ops::Range<usize>) -> (f64, f64) {
    vertices.map(|v| x[3 * v + 1]).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)))
}

#[test]
fn free_fall_is_exact() {
    // Implicit Euler of a uniform field is exact on the velocity: v_n = n h g.
    let mesh = TetMesh::cube(2, 0.1).unwrap();
    let mut sim = Simulator::new(mesh, neo_hookean(1e5), 1000.0, SolverOptions::default()).unwrap();
    let trajectory = sim.rollout(5).unwrap();
    for (n, v) in trajectory.velocities.iter().enumerate() {
        for row in v.chunks_exact(3) {
            assert!((row[1] + 9.8 * 0.01 * n as f64).abs() < 1e-9, "{row:?} after {n} steps");
            assert!(row[0].abs() < 1e-9 && row[2].abs() < 1e-9);
        }
    }
    assert!(trajectory.diagnostics.iter().all(|d| d.newton_iterations == 1 && d.num_collisions == 0));
    assert!((sim.time() - 0.05).abs() < 1e-15);
}

#[test]
fn two_tetrahedra_fall_onto_each_other() {
    let tet = |dx: f64, y: f64| {
        TetMesh::new(vec![dx, y, 0.0, 0.1 + dx, y, 0.0, dx, y, -0.1, dx, y + 0.1, 0.0], vec![[0, 1, 2, 3]]).unwrap()
    };
    // The upper one falls apex down onto the lower one's slanted face.
    let upper = TetMesh::new(
        vec![0.03, 0.13, -0.03, 0.13, 0.23, -0.03, 0.03, 0.23, -0.13, 0.03, 0.23, -0.03],
        vec![[0, 1, 2, 3]],
    );
    let upper = upper.unwrap_or_else(|_| {
        TetMesh::new(
            vec![0.03, 0.13, -0.03, 0.03, 0.23, -0.03, 0.13, 0.23, -0.03, 0.03, 0.23, -0.13],
            vec![[0, 1, 2, 3]],
        )
        .unwrap()
    });
    let mesh = TetMesh::concatenate(&[tet(0.0, 0.002), upper]).unwrap();
    let options = SolverOptions { dmin: 1e-4, ..SolverOptions::default() };
    let mut sim = Simulator::new(mesh, neo_hookean(1e5), 1000.0, options).unwrap().with_ground(0.0).unwrap();
    let e0 = sim.mechanical_energy().unwrap();
    let trajectory = sim.rollout(50).unwrap();
    assert_never_penetrates(&sim, &trajectory, 0.0, 1e-4);
    // The upper tetrahedron hit the lower one's slanted face: only that contact can push it
    // sideways (gravity and the frictionless ground are vertical).
    let sideways = trajectory
        .velocities
        .iter()
        .map(|v| v[12..].chunks_exact(3).map(|r| r[0].abs() + r[2].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    assert!(sideways > 0.05, "the tetrahedra never met (sideways speed {sideways})");
    let (lower_low, _) = lowest_and_highest(sim.positions(), 0..4);
    assert!(lower_low < 2e-3, "the lower tetrahedron did not land ({lower_low})");
    // Implicit Euler dissipates: the mechanical energy never rises above the start.
    let e1 = sim.mechanical_energy().unwrap();
    assert!(e1 < e0, "{e1} >= {e0}");
}

/// `count` cubes of side `size` (one cell of 6 tetrahedra each) stacked along y with gaps `gap`, the lowest `gap` above y = 0.
fn cube_stack(count: usize, size: f64, gap: f64) -> TetMesh {
    let cube = TetMesh::cube(1, size).unwrap();
    let cubes: Vec<TetMesh> =
        (0..count).map(|k| cube.translated([0.0, gap + 0.5 * size + k as f64 * (size + gap), 0.0]).unwrap()).collect();
    TetMesh::concatenate(&cubes).unwrap()
}

#[test]
fn five_cubes_stack_and_settle() {
    // With friction: without it the single-cell cubes, whose 6 tetrahedra make them shear a
    // little under load, slide off one another (a frictionless stack is only neutrally stable).
    let (size, gap) = (0.1, 0.005);
    let options = SolverOptions { dmin: 1e-4, friction_mu: 0.5, ..SolverOptions::default() };
    let mut sim =
        Simulator::new(cube_stack(5, size, gap), neo_hookean(1e6), 1000.0, options).unwrap().with_ground(0.0).unwrap();
    let trajectory = sim.rollout(60).unwrap();
    assert_never_penetrates(&sim, &trajectory, 0.0, 1e-4);
    // Stacked in order, each cube on the one below (no penetration is checked above), the
    // lowest on the ground.
    let x = sim.positions();
    let centroids: Vec<f64> = (0..5).map(|k| centroid(x, 8 * k..8 * (k + 1))[1]).collect();
    assert!(lowest_and_highest(x, 0..8).0 < 2e-3);
    for k in 1..5 {
        let spacing = centroids[k] - centroids[k - 1];
        assert!((spacing - size).abs() < 0.05 * size, "cubes {} and {k} are {spacing} apart", k - 1);
    }
    // Settled: every speed small.
    let speed = sim.velocities().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(speed < 0.01, "still moving at {speed} m/s");
}

/// A cube of side 0.1 resting on the plane through the origin tilted by atan(1/2) about z,
/// after 1 s with friction coefficient `mu`: how far it moved down the slope.
fn slope_displacement(mu: f64) -> f64 {
    let theta = 0.5_f64.atan();
    let (s, c) = theta.sin_cos();
    let gap = 5e-4;
    let cube = TetMesh::cube(1, 0.1).unwrap();
    // Rotate the cube by theta about z, its bottom face parallel to the slope, `gap` above it.
    let positions = cube
        .rest_positions()
        .chunks_exact(3)
        .flat_map(|p| {
            let (x, y) = (p[0], p[1] + 0.05 + gap);
            [c * x - s * y, s * x + c * y, p[2]]
        })
        .collect();
    let mesh = TetMesh::new(positions, cube.tetrahedra().to_vec()).unwrap();
    let slope = Plane::new(&[0.0, 0.0, 0.0], &[-s, c, 0.0]).unwrap();
    let simulator = |mu: f64, mesh: TetMesh| {
        let options = SolverOptions { friction_mu: mu, ..SolverOptions::default() };
        Simulator::new(mesh, neo_hookean(1e6), 1000.0, options).unwrap().with_plane(slope).unwrap()
    };
    // Let it land with a friction that holds it firmly (0.2 s), then start from that resting
    // state (velocity zero) with `mu` and measure over 1 s: at mu = tan(theta) kinetic friction
    // exactly balances gravity, so a landing speed would be kept, not lost.
    let mut settling = simulator(2.0, mesh.clone());
    settling.rollout(20).unwrap();
    let mut sim = simulator(mu, mesh);
    sim.set_state(settling.positions(), &vec![0.0; settling.positions().len()]).unwrap();
    let start = centroid(sim.positions(), 0..8);
    sim.rollout(100).unwrap();
    let end = centroid(sim.positions(), 0..8);
    // Down the slope is -(c, s, 0).
    -((end[0] - start[0]) * c + (end[1] - start[1]) * s)
}

#[test]
fn a_cube_on_a_slope_holds_at_the_friction_threshold_and_slides_below_it() {
    // tan(theta) = 0.5: mu = 0.5 holds it (the smooth friction creeps at most ~epsv = 1e-3 m/s);
    // mu = 0.49 lets it accelerate at g (sin - 0.49 cos) = 0.0876 m/s², 4.4 cm over 1 s.
    let held = slope_displacement(0.5);
    assert!(held.abs() < 2e-3, "mu = 0.5 moved {held} m");
    let slid = slope_displacement(0.49);
    let expected = 0.5 * 9.8 * (0.5_f64.atan().sin() - 0.49 * 0.5_f64.atan().cos());
    assert!(slid > 0.7 * expected && slid < 1.3 * expected, "mu = 0.49 moved {slid} m, expected about {expected}");
}

#[test]
fn two_cubes_fall_with_friction() {
    let options = SolverOptions { friction_mu: 0.1, lagged_iterations: 2, ..SolverOptions::default() };
    let mut sim =
        Simulator::new(cube_stack(2, 0.1, 0.01), neo_hookean(1e6), 1000.0, options).unwrap().with_ground(0.0).unwrap();
    let trajectory = sim.rollout(40).unwrap();
    assert_never_penetrates(&sim, &trajectory, 0.0, 0.0);
    let (low, _) = lowest_and_highest(sim.positions(), 8..16);
    let (_, high) = lowest_and_highest(sim.positions(), 0..8);
    assert!(low > high && low < high + 2e-3);
}

#[test]
fn handwritten_and_autodiff_derivatives_give_the_same_trajectory() {
    let run = |derivatives| {
        let options =
            SolverOptions { friction_mu: 0.3, newton_tolerance: 1e-7, derivatives, ..SolverOptions::default() };
        let mut sim = Simulator::new(cube_stack(2, 0.1, 0.002), neo_hookean(1e5), 1000.0, options)
            .unwrap()
            .with_ground(0.0)
            .unwrap();
        sim.set_state(&sim.positions().to_vec(), &[0.3, 0.0, 0.1].repeat(16)).unwrap();
        sim.rollout(12).unwrap()
    };
    let (a, b) = (run(Derivatives::Handwritten), run(Derivatives::Autodiff));
    assert!(a.diagnostics.iter().any(|d| d.num_collisions > 0));
    for (xa, xb) in a.positions.iter().zip(&b.positions) {
        let difference = xa.iter().zip(xb).fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(difference < 1e-7, "trajectories differ by {difference} m");
    }
}

#[test]
fn fixed_vertices_stay_and_the_rest_hangs() {
    let mesh = TetMesh::beam(4, 1, 0.4, 0.1).unwrap();
    let mut sim = Simulator::new(mesh, neo_hookean(1e5), 1000.0, SolverOptions::default()).unwrap();
    let clamped: Vec<usize> =
        (0..sim.mesh().num_vertices()).filter(|&v| sim.mesh().rest_positions()[3 * v] == 0.0).collect();
    sim.fix_vertices(&clamped).unwrap();
    let rest = sim.positions().to_vec();
    sim.rollout(10).unwrap();
    for &v in &clamped {
        assert_eq!(&sim.positions()[3 * v..3 * v + 3], &rest[3 * v..3 * v + 3]);
    }
    let tip = (0..sim.mesh().num_vertices()).map(|v| sim.positions()[3 * v + 1] - rest[3 * v + 1]).fold(0.0, f64::min);
    assert!(tip < -1e-3, "the free end did not sag ({tip})");
    assert_eq!(sim.fixed_vertices(), clamped);
}

#[test]
fn bad_input_is_refused_before_any_step() {
    let mesh = || TetMesh::cube(2, 0.1).unwrap();
    let new = |options: SolverOptions, density: f64| Simulator::new(mesh(), neo_hookean(1e5), density, options);
    let named = |result: Result<Simulator, Error>, needle: &str| match result {
        Err(e) => assert!(e.to_string().contains(needle), "{e} does not name {needle}"),
        Ok(_) => panic!("accepted bad {needle}"),
    };
    named(new(SolverOptions { dt: 0.0, ..SolverOptions::default() }, 1000.0), "dt");
    named(new(SolverOptions { dt: -0.01, ..SolverOptions::default() }, 1000.0), "dt");
    named(new(SolverOptions { dhat: 0.0, ..SolverOptions::default() }, 1000.0), "dhat");
    named(new(SolverOptions::default(), -1.0), "density");
    named(new(SolverOptions { epsv: f64::NAN, ..SolverOptions::default() }, 1000.0), "epsv");
    assert!(Material::neo_hookean(1e5, 0.5).is_err() && Material::neo_hookean(1e5, -1.0).is_err());
    // Two cubes overlapping.
    let overlapping = TetMesh::concatenate(&[mesh(), mesh().translated([0.05, 0.02, 0.01]).unwrap()]).unwrap();
    named(Simulator::new(overlapping, neo_hookean(1e5), 1000.0, SolverOptions::default()), "intersects");
    // Below the ground.
    named(new(SolverOptions::default(), 1000.0).unwrap().with_ground(0.0), "plane");
    // NaN in the state, wrong lengths, bad fixed vertex: errors, and the state is kept.
    let mut sim = new(SolverOptions::default(), 1000.0).unwrap();
    let mut x = sim.positions().to_vec();
    x[7] = f64::NAN;
    let v = vec![0.0; x.len()];
    assert!(matches!(sim.set_state(&x, &v), Err(Error::NotFinite { index: 7, .. })));
    assert!(sim.set_state(&x[..9], &v).is_err());
    assert!(sim.fix_vertices(&[1000]).is_err());
    assert!(sim.positions().iter().all(|p| p.is_finite()));
    assert_eq!(sim.rollout(1).unwrap().positions.len(), 2);
    // Finite velocities whose inertia energy overflows: an error, no step taken (Newton used to
    // stop at once on the infinite energy and report a step).
    let x = sim.positions().to_vec();
    sim.set_state(&x, &vec![1e160; x.len()]).unwrap();
    let steps = sim.num_steps();
    named(sim.step().map(|_| new(SolverOptions::default(), 1000.0).unwrap()), "inertia energy overflows");
    assert_eq!((sim.num_steps(), sim.positions()), (steps, &x[..]));
}

#[test]
fn the_bunny_dropped_on_the_ground_lands_without_penetrating() {
    let path = format!("{}/../shared/data/meshes/bunny.ply", env!("CARGO_MANIFEST_DIR"));
    let bunny = diffipc::mesh::read_mesh(path).unwrap();
    let mesh = TetMesh::from_surface(&bunny.vertices, &bunny.faces, 8).unwrap();
    let ground = mesh.rest_positions().chunks_exact(3).map(|p| p[1]).fold(f64::INFINITY, f64::min) - 0.005;
    let options = SolverOptions { friction_mu: 0.3, ..SolverOptions::default() };
    let mut sim = Simulator::new(mesh, neo_hookean(1e5), 1000.0, options).unwrap().with_ground(ground).unwrap();
    let trajectory = sim.rollout(12).unwrap();
    assert_never_penetrates(&sim, &trajectory, ground, 0.0);
    assert!(trajectory.diagnostics.last().unwrap().num_collisions > 0, "the bunny never reached the ground");
}

#[test]
fn a_simulation_restored_from_its_state_and_progress_resumes_bit_for_bit() {
    let new = || {
        Simulator::new(TetMesh::cube(2, 0.1).unwrap(), neo_hookean(1e5), 1000.0, SolverOptions::default())
            .unwrap()
            .with_ground(-0.052)
            .unwrap()
    };
    let mut original = new();
    original.rollout(3).unwrap();
    let mut restored = new();
    restored.set_state(original.positions(), original.velocities()).unwrap();
    restored.restore_progress(original.time(), original.num_steps(), original.barrier_stiffness()).unwrap();
    assert_eq!((restored.time(), restored.num_steps()), (original.time(), original.num_steps()));
    assert_eq!(restored.barrier_stiffness(), original.barrier_stiffness());
    let (a, b) = (original.rollout(2).unwrap(), restored.rollout(2).unwrap());
    assert_eq!(a.positions, b.positions);
    assert_eq!(a.velocities, b.velocities);
    assert!(matches!(restored.restore_progress(f64::NAN, 0, None), Err(Error::NotFinite { .. })));
    assert!(matches!(restored.restore_progress(0.0, 0, Some(-1.0)), Err(Error::OutOfRange { .. })));
    assert_eq!(restored.num_steps(), 5);
}
