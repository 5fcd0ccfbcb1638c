//! Deterministic generators of sample inputs for derivative checks and benchmarks.
//!
//! The inputs that break kernels are the near-degenerate ones, so each generator mixes
//! uniform samples with samples placed on purpose near the kernel's singular or switching
//! points. Everything is seeded: a failing row of a report reproduces.

use nalgebra::SVector;

/// A small deterministic random number generator (SplitMix64) for sample inputs.
#[derive(Clone, Debug)]
pub struct SampleRng {
    state: u64,
}

impl SampleRng {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[low, high)`.
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }

    /// $10^u$ with $u$ uniform in `[low_exponent, high_exponent)`: spreads samples over decades.
    pub fn log_uniform(&mut self, low_exponent: f64, high_exponent: f64) -> f64 {
        10f64.powf(self.uniform(low_exponent, high_exponent))
    }
}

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
