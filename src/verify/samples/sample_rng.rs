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

    /// Uniform in `0..count` (`count` > 0).
    pub fn index(&mut self, count: usize) -> usize {
        ((self.unit() * count as f64) as usize).min(count - 1)
    }

    /// -1 or 1 with equal probability.
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { -1.0 } else { 1.0 }
    }

    /// A vector with coordinates uniform in `[-1, 1)`.
    pub fn vector<const DIM: usize>(&mut self) -> nalgebra::SVector<f64, DIM> {
        nalgebra::SVector::from_fn(|_, _| self.uniform(-1.0, 1.0))
    }
}
