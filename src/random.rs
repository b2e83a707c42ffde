//! [`Rng`]: a tiny deterministic pseudo-random generator for simulations and tests.
//!
//! xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators", ACM
//! TOMS 47, 2021) seeded through SplitMix64, with Box–Muller normals. Not cryptographic; the
//! point is that every random draw in gearscope comes from a user-given seed and is
//! reproducible on every platform. A dependency (`rand`) would add nothing we need.

/// xoshiro256** seeded by SplitMix64.
///
/// ```text
/// uniform() = (next_u64() >> 11) · 2⁻⁵³                       ∈ [0, 1)
/// normal()  = √(−2 ln(1 − u₁)) · cos(2π u₂)                    (Box–Muller, one draw per call)
/// ```
///
/// # Example
/// ```
/// use gearscope::random::Rng;
/// let mut a = Rng::new(42);
/// let mut b = Rng::new(42);
/// assert_eq!(a.next_u64(), b.next_u64());
/// let n = 20_000;
/// let mean = (0..n).map(|_| a.normal()).sum::<f64>() / n as f64;
/// assert!(mean.abs() < 4.0 / (n as f64).sqrt()); // 4 σ of the sample mean
/// let u = a.uniform();
/// assert!((0.0..1.0).contains(&u));
/// ```
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    /// A generator whose whole sequence is fixed by `seed`.
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Rng {
            s: [next(), next(), next(), next()],
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform draw in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal draw (mean 0, variance 1), Box–Muller.
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_variance_and_uniform_is_flat() {
        let mut r = Rng::new(7);
        let n = 200_000;
        let v: Vec<f64> = (0..n).map(|_| r.normal()).collect();
        let var = v.iter().map(|x| x * x).sum::<f64>() / n as f64;
        // standard error of the variance of N(0,1): √(2/n) ≈ 0.0032
        assert!((var - 1.0).abs() < 0.016, "{var}");
        let mut bins = [0usize; 10];
        for _ in 0..n {
            bins[(r.uniform() * 10.0) as usize] += 1;
        }
        for b in bins {
            // binomial σ = √(n·0.1·0.9) ≈ 134
            assert!((b as f64 - 20_000.0).abs() < 700.0, "{bins:?}");
        }
    }
}
