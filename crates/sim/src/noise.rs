//! Seeded measurement noise held piecewise constant (Sec 2.5.4: uniform in [−a, a], held 10 ms).
//!
//! The value on hold interval k of channel c is a pure function of (seed, k, c) — a counter-based
//! generator (the SplitMix64 finaliser) rather than a sequential stream — so the noise does not
//! depend on the integrator's step sizes, on rejected steps, or on the thread count.

/// Uniform noise in [−amplitude, amplitude], constant on [k·hold, (k+1)·hold).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldNoise {
    /// Half-width of the uniform distribution.
    pub amplitude: f64,
    /// Hold interval (s), > 0.
    pub hold_s: f64,
    /// Seed.
    pub seed: u64,
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl HeldNoise {
    /// The hold interval index containing t (t ≥ 0).
    pub fn interval(&self, t: f64) -> u64 {
        (t.max(0.0) / self.hold_s).floor() as u64
    }

    /// The noise of channel `channel` at time t.
    pub fn sample(&self, t: f64, channel: usize) -> f64 {
        let k = self.interval(t);
        let h = splitmix64(
            self.seed ^ splitmix64(k.wrapping_mul(0xD1B5_4A32_D192_ED03) ^ channel as u64),
        );
        // 53 random bits → [0, 1)
        let unit = (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        self.amplitude * (2.0 * unit - 1.0)
    }

    /// The hold boundaries k·hold in (t0, t_end), for the integrator's breakpoints.
    pub fn breakpoints(&self, t0: f64, t_end: f64) -> Vec<f64> {
        let first = (t0 / self.hold_s).floor() as u64 + 1;
        (first..)
            .map(|k| k as f64 * self.hold_s)
            .take_while(|&t| t < t_end)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_constant_within_interval_and_bounded() {
        let n = HeldNoise {
            amplitude: 0.15,
            hold_s: 0.01,
            seed: 7,
        };
        assert_eq!(n.sample(0.0231, 1), n.sample(0.0299, 1));
        assert_ne!(n.sample(0.0231, 1), n.sample(0.0301, 1));
        assert_ne!(n.sample(0.0231, 0), n.sample(0.0231, 1));
        let mut mean = 0.0;
        for k in 0..20_000 {
            let v = n.sample(k as f64 * 0.01 + 0.005, 0);
            assert!(v.abs() <= 0.15);
            mean += v;
        }
        mean /= 20_000.0;
        // standard error of the mean of U(−0.15, 0.15) over 20 000 samples ≈ 6e-4
        assert!(mean.abs() < 3e-3, "mean {mean}");
    }

    #[test]
    fn seeds_differ_and_breakpoints_are_hold_multiples() {
        let a = HeldNoise {
            amplitude: 1.0,
            hold_s: 0.01,
            seed: 1,
        };
        let b = HeldNoise {
            seed: 2,
            ..a.clone()
        };
        assert_ne!(a.sample(0.5, 0), b.sample(0.5, 0));
        let bp = a.breakpoints(0.0, 0.05);
        assert_eq!(bp.len(), 4);
        assert!((bp[3] - 0.04).abs() < 1e-15);
    }
}
