//! SplitMix64, a small deterministic generator: every run checks the same states, so a
//! failure reproduces.

pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [low, high).
    pub fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }
}

/// `count` states (q, q̇) of `n` coordinates, q in [−3, 3] and q̇ in [−2, 2], from `seed`.
pub fn states(n: usize, count: usize, seed: u64) -> Vec<[Vec<f64>; 2]> {
    let mut random = Random::new(seed);
    (0..count)
        .map(|_| {
            let q = (0..n).map(|_| random.between(-3.0, 3.0)).collect();
            let qd = (0..n).map(|_| random.between(-2.0, 2.0)).collect();
            [q, qd]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_draws_are_uniform_and_reproducible() {
        let mut random = Random::new(42);
        let draws: Vec<f64> = (0..10_000).map(|_| random.uniform()).collect();
        assert!(draws.iter().all(|d| (0.0..1.0).contains(d)));
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        // The mean of 10,000 uniform draws is 1/2 within 4 standard errors (0.0029 each).
        assert!((mean - 0.5).abs() < 0.012, "mean {mean}");
        let again: Vec<f64> = {
            let mut random = Random::new(42);
            (0..10_000).map(|_| random.uniform()).collect()
        };
        assert_eq!(draws, again);
    }
}
