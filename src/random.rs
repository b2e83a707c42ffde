//! A tiny deterministic pseudo-random generator for tests, simulations and examples.
//!
//! xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators", ACM
//! TOMS 2021) seeded by SplitMix64, with Box–Muller normals. Not cryptographic. Every random
//! draw in gearscope comes from a user-given seed, so results are reproducible; a crate
//! dependency (rand) would add a build cost and version churn for twenty lines of code.

/// xoshiro256** generator seeded by SplitMix64.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Rng {
    /// A generator whose whole stream is determined by `seed`.
    ///
    /// # Example
    /// ```
    /// use gearscope::random::Rng;
    /// let (mut a, mut b) = (Rng::new(7), Rng::new(7));
    /// assert_eq!(a.next_u64(), b.next_u64());
    /// let u = a.uniform();
    /// assert!((0.0..1.0).contains(&u));
    /// ```
    pub fn new(seed: u64) -> Self {
        let mut z = seed;
        let mut s = [0u64; 4];
        for v in &mut s {
            // SplitMix64 (Steele, Lea & Flood 2014).
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            *v = x ^ (x >> 31);
        }
        Rng { s, spare: None }
    }

    /// The next 64 uniformly distributed bits (xoshiro256**).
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

    /// Uniform on [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal N(0, 1) by the Box–Muller transform.
    ///
    /// ```text
    /// r = √(−2 ln(1 − u₁)),  z₁ = r cos 2πu₂,  z₂ = r sin 2πu₂
    /// ```
    ///
    /// # Example
    /// ```
    /// use gearscope::random::Rng;
    /// let mut rng = Rng::new(1);
    /// let x: Vec<f64> = (0..20000).map(|_| rng.normal()).collect();
    /// let mean = x.iter().sum::<f64>() / 2e4;
    /// let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2e4;
    /// assert!(mean.abs() < 0.03 && (var - 1.0).abs() < 0.04);
    /// ```
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * (1.0 - self.uniform()).ln()).sqrt();
        let phi = std::f64::consts::TAU * self.uniform();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro_reference_stream() {
        // Reference: xoshiro256** with state [1, 2, 3, 4] (Vigna's C code) gives 11520, 0,
        // 1509978240, 1215971899390074240.
        let mut r = Rng {
            s: [1, 2, 3, 4],
            spare: None,
        };
        let got: Vec<u64> = (0..4).map(|_| r.next_u64()).collect();
        assert_eq!(got, vec![11520, 0, 1509978240, 1215971899390074240]);
    }
}
