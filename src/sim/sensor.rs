//! What a fixed accelerometer on the housing sees (oracles.md B3–B4; McFadden & Smith 1985).
//!
//! ## Signal model (our choice, documented)
//! For a sensor at fixed angle θ_sens on the ring/housing, radial direction n = (cos θ_sens,
//! sin θ_sens), at every output sample:
//! ```text
//! a_direct(t) = Σ_n w(θc(t) + ψn − θ_sens) · (F_rn(t) − F̄_rn) / m_h          planet-pass path
//!             + g_d · n · R(θc) [q̈_r + 2Ωc J q̇_r − Ωc² q_r]                  ring motion, fixed frame
//!             + g_d · n · R(θc) [k_s q_s + k_c q_c]_xy / m_h                    sun/carrier bearing forces
//! w(φ)        = ((1 + cos φ)/2)^p                 transfer-path window, peaks as a planet passes (p = 2)
//! a_sensor    = H_res ∗ a_direct,  H_res(s) = (2ζω_r s + ω_r²)/(s² + 2ζω_r s + ω_r²)
//! ```
//! F_rn are the ring-mesh contact forces, θc = 2π fc t the carrier angle, R(θ) the rotation
//! from the carrier frame to the housing frame, J the 90° rotation, m_h the effective housing
//! mass (default: the ring mass). H_res is a base-excitation transmissibility (gain 1 at low
//! frequency, 1/(2ζ) at the structural resonance f_r), discretised by the bilinear transform
//! with prewarping at f_r. g_d (`direct_path_gain`, default 1) weighs the un-windowed paths:
//! g_d = 0 is the sensor McFadden's vibration separation assumes (McFadden 1991: on the ring
//! where the planets pass, its signal dominated by the nearest planet's ring mesh). Additive white Gaussian noise sets the requested SNR:
//! σ² = mean(a_sensor²)/10^(SNR/10).

use crate::random::Rng;
use std::f64::consts::PI;

/// Parameters of the fixed sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSpec {
    /// Sensor angle on the housing, rad (0 = the x axis of the carrier frame at t = 0).
    pub angle_rad: f64,
    /// Window exponent p of w(φ) = ((1 + cos φ)/2)^p.
    pub window_exponent: f64,
    /// Structural resonance of the path, Hz.
    pub resonance_hz: f64,
    /// Damping ratio of the structural resonance.
    pub resonance_damping: f64,
    /// Effective housing mass m_h, kg.
    pub housing_mass_kg: f64,
    /// Gain g_d of the un-windowed paths (ring motion, sun/carrier bearing forces); 1 by
    /// default, 0 for a sensor that sees only the planet-pass path (see the module docs).
    pub direct_path_gain: f64,
}

impl SensorSpec {
    /// The transfer-path window w(φ).
    pub fn window(&self, phi: f64) -> f64 {
        self.window_cos(phi.cos())
    }

    /// The transfer-path window from cos φ: ((1 + cos φ)/2)^p (as [`SensorSpec::window`],
    /// for callers that already have cos φ).
    pub fn window_cos(&self, cos_phi: f64) -> f64 {
        let w = 0.5 * (1.0 + cos_phi);
        let p = self.window_exponent;
        if p.fract() == 0.0 && p.abs() < 64.0 {
            w.powi(p as i32)
        } else {
            w.powf(p)
        }
    }
}

/// A biquad section (direct form II transposed), unit-gain numerator normalised by a0.
#[derive(Debug, Clone, Copy)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// The base-excitation transmissibility H(s) = (2ζω s + ω²)/(s² + 2ζω s + ω²) at `f_hz`,
    /// bilinear transform with prewarping at `f_hz` (s = c(1 − z⁻¹)/(1 + z⁻¹),
    /// c = ω/tan(ωT/2)), so the discrete resonance sits exactly at `f_hz`.
    pub fn transmissibility(f_hz: f64, zeta: f64, fs: f64) -> Biquad {
        let w = 2.0 * PI * f_hz;
        let c = w / (w / (2.0 * fs)).tan();
        let (c2, w2, d) = (c * c, w * w, 2.0 * zeta * w);
        let a0 = c2 + d * c + w2;
        let b = [(d * c + w2) / a0, (2.0 * w2) / a0, (w2 - d * c) / a0];
        let a = [(2.0 * w2 - 2.0 * c2) / a0, (c2 - d * c + w2) / a0];
        Biquad { b, a }
    }

    /// Filters `x` in place from zero initial state.
    pub fn filter(&self, x: &mut [f64]) {
        let (mut z1, mut z2) = (0.0, 0.0);
        for v in x.iter_mut() {
            let xin = *v;
            let y = self.b[0] * xin + z1;
            z1 = self.b[1] * xin - self.a[0] * y + z2;
            z2 = self.b[2] * xin - self.a[1] * y;
            *v = y;
        }
    }

    /// |H(e^{j2πf/fs})|.
    pub fn gain(&self, f: f64, fs: f64) -> f64 {
        let w = 2.0 * PI * f / fs;
        let z1 = (w.cos(), -w.sin());
        let z2 = ((2.0 * w).cos(), -(2.0 * w).sin());
        let num = (
            self.b[0] + self.b[1] * z1.0 + self.b[2] * z2.0,
            self.b[1] * z1.1 + self.b[2] * z2.1,
        );
        let den = (
            1.0 + self.a[0] * z1.0 + self.a[1] * z2.0,
            self.a[0] * z1.1 + self.a[1] * z2.1,
        );
        (num.0.hypot(num.1)) / (den.0.hypot(den.1))
    }
}

/// Adds white Gaussian noise to `x` for the given SNR (dB, relative to mean(x²)); returns σ.
pub fn add_noise(x: &mut [f64], snr_db: f64, rng: &mut Rng) -> f64 {
    let sigma = noise_sigma(x, snr_db);
    add_white_noise(x, sigma, rng);
    sigma
}

/// The σ of white noise at `snr_db` dB below mean(x²): σ = √(mean(x²) / 10^(snr/10)).
///
/// ```
/// use gearscope::sim::sensor::noise_sigma;
/// // mean(x²) = 4; 20 dB below: σ² = 0.04.
/// assert!((noise_sigma(&[2.0, -2.0], 20.0) - 0.2).abs() < 1e-12);
/// ```
pub fn noise_sigma(x: &[f64], snr_db: f64) -> f64 {
    let p = x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64;
    (p / 10f64.powf(snr_db / 10.0)).sqrt()
}

/// Adds white Gaussian noise of standard deviation `sigma` to `x` (one `rng.normal()` per
/// sample, in order: [`add_noise`] is this with [`noise_sigma`]).
pub fn add_white_noise(x: &mut [f64], sigma: f64, rng: &mut Rng) {
    for v in x.iter_mut() {
        *v += sigma * rng.normal();
    }
}

/// A once-per-revolution tach sampled at t_i = t0 + i/fs: `amplitude_v` while the shaft
/// angle's fraction of a revolution (zero at t = 0) is below `duty`, else 0. `shaft_hz` constant.
pub fn tach(n: usize, fs: f64, t0: f64, shaft_hz: f64, duty: f64, amplitude_v: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let frac = (shaft_hz * (t0 + i as f64 / fs)).fract();
            if frac < duty {
                amplitude_v
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transmissibility_has_unit_dc_gain_and_peaks_at_resonance() {
        let fs = 51200.0;
        let h = Biquad::transmissibility(3000.0, 0.05, fs);
        assert!((h.gain(1.0, fs) - 1.0).abs() < 1e-6);
        // Continuous |H(jω_r)| = √(1 + 4ζ²)/(2ζ); prewarping puts it exactly at f_r.
        let want = (1.0f64 + 4.0 * 0.0025).sqrt() / 0.1;
        assert!(
            (h.gain(3000.0, fs) / want - 1.0).abs() < 1e-9,
            "{}",
            h.gain(3000.0, fs)
        );
    }

    #[test]
    fn noise_meets_the_snr() {
        let mut x: Vec<f64> = (0..200_000).map(|i| (i as f64 * 0.01).sin()).collect();
        let clean = x.clone();
        let s = add_noise(&mut x, 10.0, &mut Rng::new(3));
        let pn = x
            .iter()
            .zip(&clean)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / x.len() as f64;
        assert!((pn / (s * s) - 1.0).abs() < 0.02);
        assert!((10.0 * (0.5 / pn).log10() - 10.0).abs() < 0.1);
    }
}
