//! Drops a stack of cubes on the ground and prints each step's diagnostics.
//!
//! `cargo run --release --example simulate [cubes] [steps] [resolution]`

use diffipc::sim::{ElasticPotential, Material, Simulator, SolverOptions, TetMesh};

fn main() -> diffipc::Result<()> {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (cubes, steps, resolution) =
        (args.first().copied().unwrap_or(5), args.get(1).copied().unwrap_or(60), args.get(2).copied().unwrap_or(2));
    let (size, gap) = (0.1, 0.005);
    let speed = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let cube = TetMesh::cube(resolution, size)?;
    let per_cube = cube.num_vertices();
    let bodies: Vec<TetMesh> = (0..cubes)
        .map(|k| cube.translated([0.0 * k as f64, gap + 0.5 * size + k as f64 * (size + gap), 0.0]))
        .collect::<diffipc::Result<_>>()?;
    let mesh = TetMesh::concatenate(&bodies)?;
    let options = SolverOptions { dmin: 1e-4, friction_mu: 0.5, ..SolverOptions::default() };
    let elasticity = ElasticPotential::new(&Material::neo_hookean(1e6, 0.4)?);
    let mut sim = Simulator::new(mesh, elasticity, 1000.0, options)?.with_ground(0.0)?;
    for _ in 0..steps {
        let d = sim.step()?;
        let lows: Vec<String> = (0..cubes)
            .map(|k| {
                let low = (k * per_cube..(k + 1) * per_cube)
                    .map(|v| sim.positions()[3 * v + 1])
                    .fold(f64::INFINITY, f64::min);
                format!("{low:.5}")
            })
            .collect();
        println!(
            "t={:.2} vmax={:.3} newton={} ls={} collisions={} dmin={:.2e} kappa={:.3e} {:.1} ms  lows {}",
            d.time,
            speed(sim.velocities()),
            d.newton_iterations,
            d.line_search_steps,
            d.num_collisions,
            d.min_distance,
            d.barrier_stiffness,
            1e3 * d.seconds,
            lows.join(" ")
        );
    }
    Ok(())
}
