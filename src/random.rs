//! A small, seedable, portable pseudo-random generator for simulated noise and test signals.
//!
//! xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
//! ACM TOMS 47(4), 2021) seeded through SplitMix64, so any `u64` seed gives a well-mixed
//! state. Normal deviates by the Box–Muller transform. The sequence depends only on the seed:
//! the same seed gives the same numbers on every platform, which is what makes simulated
//! recordings byte-reproducible. Hand-written (≈40 lines) rather than `rand`, whose stream for
//! a given seed is not guaranteed stable across versions.

/// xoshiro256** generator.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    spare_normal: Option<f64>,
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator whose whole stream is determined by `seed`.
    ///
    /// ```
    /// use gearscope::random::Rng;
    /// let (mut a, mut b) = (Rng::new(7), Rng::new(7));
    /// assert_eq!(a.next_u64(), b.next_u64());
    /// let u = a.uniform();
    /// assert!((0.0..1.0).contains(&u));
    /// ```
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        let s = [
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
        ];
        Rng {
            s,
            spare_normal: None,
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

    /// Uniform in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal N(0, 1) by Box–Muller (the second deviate of each pair is kept).
    ///
    /// ```
    /// use gearscope::random::Rng;
    /// let mut r = Rng::new(1);
    /// let n = 100_000;
    /// let x: Vec<f64> = (0..n).map(|_| r.normal()).collect();
    /// let mean = x.iter().sum::<f64>() / n as f64;
    /// let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
    /// // Sampling tolerances: 5 standard errors (1/√n and √(2/n)).
    /// assert!(mean.abs() < 5.0 / (n as f64).sqrt());
    /// assert!((var - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt());
    /// ```
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * u2).sin_cos();
        self.spare_normal = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values of xoshiro256** from the authors' C code seeded with
    /// s = {1, 2, 3, 4}: the first outputs are 11520, 0, 1509978240, 1215971899390074240.
    #[test]
    fn matches_the_reference_stream() {
        let mut r = Rng {
            s: [1, 2, 3, 4],
            spare_normal: None,
        };
        let got: Vec<u64> = (0..4).map(|_| r.next_u64()).collect();
        assert_eq!(got, vec![11520, 0, 1509978240, 1215971899390074240]);
    }
}
