//! Anti-aliased output of the simulator: the model is integrated and recorded at twice the
//! requested rate, then low-pass filtered and decimated by 2.
//!
//! ## Why
//! The mesh force k(t)·δ(t) is a product of two signals that each reach 0.45 fs (the
//! stiffness tables are band-limited there): the product reaches 0.9 fs. Point sampling at
//! fs folds that content back into the band as lines at fs − f, which sit a constant offset
//! (fs mod fc) away from every healthy carrier-lattice line — measured before this stage
//! existed: in a healthy random planetary set at 25.6 kHz, lines at lattice ± 0.230·fc
//! (25 600/fc = 3695.23) up to −8 dB re RMS near the 3 kHz sensor resonance, which no real
//! accelerometer with an anti-alias filter would record.
//!
//! ## Filter
//! A linear-phase FIR, Kaiser-windowed sinc (Kaiser 1974; Oppenheim & Schafer, *Discrete-Time
//! Signal Processing*, §7.5): `TAPS` = 2·`HALF` + 1 = 145 taps, cut-off 0.25 of the internal
//! rate (the output Nyquist), β = 10.06 (A = 100 dB). Passband to 0.45 of the output rate
//! (0.225 internal) within 1e-4, stopband from 0.55 of the output rate (0.275 internal) below
//! 1e-5 (unit test by direct DTFT). Content between 0.45 and 0.55 of the output rate folds
//! onto 0.45–0.5: the top tenth of the band is not clean, as with any real anti-alias filter.

/// Half-length of the FIR (taps on each side of the centre).
pub const HALF: usize = 72;
/// Taps of the FIR.
pub const TAPS: usize = 2 * HALF + 1;

/// The decimation filter's taps (sum 1).
pub fn taps() -> Vec<f64> {
    let beta = 10.06;
    let i0b = bessel_i0(beta);
    let mut h: Vec<f64> = (0..TAPS)
        .map(|k| {
            let m = k as f64 - HALF as f64;
            let x = m / HALF as f64;
            let w = bessel_i0(beta * (1.0 - x * x).max(0.0).sqrt()) / i0b;
            // ideal low-pass at 0.25 of the internal rate: 2·0.25·sinc(2·0.25·m), zero at
            // every even m ≠ 0 (a half-band filter; set exactly, where sin(π·m/2) rounds to
            // ~1e-16·m instead of 0)
            let s = if m == 0.0 {
                0.5
            } else if (k + HALF).is_multiple_of(2) {
                0.0
            } else {
                (std::f64::consts::PI * 0.5 * m).sin() / (std::f64::consts::PI * m)
            };
            s * w
        })
        .collect();
    let sum: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= sum);
    h
}

/// Output sample j = Σ_m h_m·x[2j + m], j = 0 … n_out − 1 (output j is centred on
/// x[2j + HALF] for the [`taps`] of length `TAPS`). x must hold 2(n_out − 1) + h.len()
/// samples; with fewer, only the outputs x supports are returned.
///
/// Zero taps are skipped: the [`taps`] are a half-band design (every tap at an even offset
/// from the centre but the centre is exactly 0), so 73 of the 145 taps multiply a sample.
pub fn decimate_by_2(x: &[f64], h: &[f64], n_out: usize) -> Vec<f64> {
    let nonzero: Vec<(usize, f64)> = h
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(m, v)| (m, *v))
        .collect();
    let n = if x.len() < h.len() {
        0
    } else {
        n_out.min((x.len() - h.len()) / 2 + 1)
    };
    (0..n)
        .map(|j| {
            let s = &x[2 * j..2 * j + h.len()];
            nonzero.iter().map(|&(m, v)| s[m] * v).sum()
        })
        .collect()
}

/// Modified Bessel function of the first kind, order 0, by its power series
/// Σ ((x/2)^k / k!)² (Abramowitz & Stegun 9.6.12), to relative 1e-16.
fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let (mut term, mut sum, mut k) = (1.0, 1.0, 1.0);
    while term > 1e-17 * sum {
        term *= q / (k * k);
        sum += term;
        k += 1.0;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |H(f)| by direct DTFT of the taps (independent of the design formula).
    fn gain(h: &[f64], f: f64) -> f64 {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in h.iter().enumerate() {
            let p = 2.0 * std::f64::consts::PI * f * (k as f64 - HALF as f64);
            re += v * p.cos();
            im += v * p.sin();
        }
        (re * re + im * im).sqrt()
    }

    #[test]
    fn passband_flat_and_stopband_below_minus_100_db() {
        let h = taps();
        for i in 0..=450 {
            let f = 0.225 * i as f64 / 450.0;
            assert!(
                (gain(&h, f) - 1.0).abs() < 1e-4,
                "passband {f}: {}",
                gain(&h, f)
            );
        }
        for i in 0..=450 {
            let f = 0.275 + 0.225 * i as f64 / 450.0;
            assert!(gain(&h, f) < 1e-5, "stopband {f}: {}", gain(&h, f));
        }
        // Half-band: every tap at an even offset from the centre but the centre is 0.
        for (k, v) in h.iter().enumerate() {
            if k != HALF && (k + HALF).is_multiple_of(2) {
                assert_eq!(*v, 0.0, "tap {k}");
            } else {
                assert!(*v != 0.0, "tap {k}");
            }
        }
        // I0 against tables: I0(1) = 1.266065877752008, I0(10) = 2815.716628466254.
        assert!((bessel_i0(1.0) - 1.266065877752008).abs() < 1e-14);
        assert!((bessel_i0(10.0) / 2815.716628466254 - 1.0).abs() < 1e-14);
    }

    #[test]
    fn decimation_keeps_an_in_band_tone_and_removes_an_alias() {
        // Internal rate 2: a tone at 0.1 (in band) and one at 0.8 of the internal rate,
        // which point sampling at 1 would fold onto 0.2 (= 1 − 0.8) of the output rate.
        let n_out = 2000;
        let x: Vec<f64> = (0..2 * (n_out - 1) + TAPS)
            .map(|i| {
                let t = i as f64;
                (2.0 * std::f64::consts::PI * 0.05 * t).cos()
                    + (2.0 * std::f64::consts::PI * 0.4 * t).cos()
            })
            .collect();
        let y = decimate_by_2(&x, &taps(), n_out);
        // y_j should be cos(2π·0.05·(2j + HALF)) within the passband error.
        let err = y
            .iter()
            .enumerate()
            .map(|(j, v)| {
                let t = (2 * j + HALF) as f64;
                (v - (2.0 * std::f64::consts::PI * 0.05 * t).cos()).abs()
            })
            .fold(0.0, f64::max);
        assert!(err < 2e-4, "{err}");
    }
}
