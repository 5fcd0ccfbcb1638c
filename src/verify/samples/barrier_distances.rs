use nalgebra::SVector;

use super::SampleRng;

/// `count` distances `d` in $(0, \hat d)$ for a barrier with activation distance `dhat`:
/// a third spread over decades near 0 ($10^{-8} \hat d$ to $10^{-2} \hat d$), a third just
/// below $\hat d$ (gaps $10^{-5} \hat d$ to $10^{-2} \hat d$), and a third uniform.
pub fn barrier_distance_samples(dhat: f64, count: usize, rng: &mut SampleRng) -> Vec<SVector<f64, 1>> {
    (0..count)
        .map(|i| {
            let d = match i % 3 {
                0 => dhat * rng.log_uniform(-8.0, -2.0),
                1 => dhat * (1.0 - rng.log_uniform(-5.0, -2.0)),
                _ => dhat * rng.uniform(0.01, 0.99),
            };
            SVector::<f64, 1>::new(d)
        })
        .collect()
}
