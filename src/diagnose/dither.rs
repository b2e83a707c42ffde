//! Records cleaner than the reference: the record's SNR, estimated from its spectral floor,
//! and the dither that brings a cleaner record down to the calibration's highest SNR.
//!
//! ## Why
//! Every line statistic of the diagnosis is a significance against the record's own floor.
//! A healthy gearbox has small deterministic lines besides its mesh harmonics: the
//! simulator's contact loss and bearing compliance put lines 40–100 dB below the mesh on
//! the fault lattices, as manufacturing errors do on a real machine (Randall, *Vibration-based
//! Condition Monitoring*, 2nd ed. 2021, §2.2: a measured spectrum's dynamic range). Their
//! significance grows without bound as the noise falls, while the healthy statistics of the
//! calibration come from records at SNR −5…40 dB ([`super::Reference::snr_db_max`]). Measured
//! before this rule (`simulate` without `--snr`, 3 s at 25.6 kHz, then `diagnose`): every
//! noise-free healthy record of xiao2020, dds and helicopter at three loads was labelled
//! cracked or worn, with misalignment and bearing findings beside.
//!
//! ## Rule
//! Against the calibration, a record whose estimated SNR exceeds the calibration's highest,
//! S_max, is judged with white Gaussian noise added to bring it to S_max:
//! ```text
//! σ_d² = P_s · 10^(−S_max/10) − P_n          (only when positive)
//! ```
//! (P_s, P_n the estimated signal and noise powers), drawn from the fixed seed
//! [`DITHER_SEED`], so the same record gives the same diagnosis. A record at or below S_max,
//! and any record judged against a machine baseline (whose records share its noise), is
//! analysed as it is.
//!
//! ## SNR estimate
//! Welch density PSD (Hann, `nperseg` = the largest power of two ≤ min(N/8, 4096), half
//! overlap, mean over segments); the noise density is the median over the bins strictly
//! between 0 and fs/2, taken as a running median over ±[`FLOOR_HALF_WIDTH`] bins, as the
//! lines of a gearbox occupy far fewer than half the bins of any such window; P_n is that
//! floor integrated over the band (Σ floor_k · Δf) and P_s = mean(x²) − P_n (at least
//! 1e-300 of it). For white noise of variance σ² (one-sided density 2σ²/fs) this is σ²; a
//! coloured noise is counted where it is. The median of averaged χ² bins is biased low by
//! under 2 % for the ≥ 15 segments of N ≥ 8·nperseg: under 0.1 dB. (The floor used to be one
//! median over the whole band times fs/2, which takes any noise for white: Gaussian noise
//! band-limited to 2–4 kHz at the RMS of a healthy xiao2020 record, 0 dB, read as 20 dB, and
//! the record was judged against the calibration's 20 dB statistics — worn at 1.000.)

use crate::random::Rng;
use crate::sim::sensor::add_white_noise;
use crate::spectral::{welch_with, Planner, WelchParams};
use crate::{Error, Result, Signal};

/// Seed of the dither's noise (the bytes of "gearscop").
pub const DITHER_SEED: u64 = 0x6765_6172_7363_6f70;

/// A record's estimated signal and noise powers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnrEstimate {
    /// Signal power P_s = mean(x²) − P_n, (signal unit)².
    pub signal_power: f64,
    /// White-noise power P_n from the median floor of the Welch PSD, (signal unit)².
    pub noise_power: f64,
}

impl SnrEstimate {
    /// 10 log₁₀(P_s / P_n), dB (+∞ for a noise floor of exactly zero).
    pub fn snr_db(&self) -> f64 {
        10.0 * (self.signal_power / self.noise_power).log10()
    }
}

/// Longest excerpt the estimate uses, samples (2¹⁸, ≈ 5 s at 51.2 kHz: the noise of a record
/// is stationary, and 2¹⁸ samples hold 127 segments of 4096).
pub const SNR_MAX_SAMPLES: usize = 1 << 18;

/// Estimates the SNR of `x` (sampled at `fs`, Hz; its first [`SNR_MAX_SAMPLES`]) from the median
/// of its Welch PSD (module docs).
///
/// # Errors
/// [`Error::TooShort`] when `x` has fewer than 2048 samples (8 segments of 256), and those of
/// [`welch_with`] (NaN samples, a bad `fs`).
///
/// ```
/// use gearscope::diagnose::estimate_snr;
/// use gearscope::random::Rng;
/// use gearscope::spectral::Planner;
/// // Two tones of total power 1 in white noise of power 10⁻³: SNR 30 dB.
/// let fs = 10_000.0;
/// let mut rng = Rng::new(4);
/// let x: Vec<f64> = (0..40_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (2.0 * std::f64::consts::PI * 501.0 * t).sin()
///             + (2.0 * std::f64::consts::PI * 1502.0 * t).cos()
///             + 1e-3f64.sqrt() * rng.normal()
///     })
///     .collect();
/// let e = estimate_snr(&mut Planner::new(), &x, fs).unwrap();
/// assert!((e.snr_db() - 30.0).abs() < 0.5, "{}", e.snr_db());
/// ```
pub fn estimate_snr(planner: &mut Planner, x: &[f64], fs: f64) -> Result<SnrEstimate> {
    if x.len() < 2048 {
        return Err(Error::TooShort {
            analysis: "the SNR estimate (8 segments of 256)".into(),
            needed: 2048,
            got: x.len(),
        });
    }
    let x = &x[..x.len().min(SNR_MAX_SAMPLES)];
    let nperseg = prev_power_of_two((x.len() / 8).min(4096));
    let psd = welch_with(planner, x, fs, &WelchParams::new(nperseg))?;
    let inner = &psd.values[1..psd.values.len() - 1];
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let total = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
    let noise_power = local_floor_sum(inner, FLOOR_HALF_WIDTH) * psd.resolution;
    Ok(SnrEstimate {
        signal_power: (total - noise_power).max(1e-300 * total),
        noise_power,
    })
}

/// Half-width, bins, of the running median of [`estimate_snr`]'s noise floor: 64 bins of a
/// 4096-point Welch PSD are 1/32 of the band, narrow enough to follow a resonance's hump and
/// wide enough that the lines of a gearbox (a mesh harmonic with ±6 carrier sidebands) hold
/// fewer than half of its 129 bins.
pub const FLOOR_HALF_WIDTH: usize = 64;

/// Σ_k median(v[k − h … k + h]) (the window clipped at the ends): the noise power of a
/// density whose floor is coloured, in bins × density. A flat floor gives n · its median.
fn local_floor_sum(v: &[f64], h: usize) -> f64 {
    let n = v.len();
    let mut buf = Vec::with_capacity(2 * h + 1);
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(h), (k + h + 1).min(n));
            buf.clear();
            buf.extend_from_slice(&v[a..b]);
            let mid = buf.len() / 2;
            *buf.select_nth_unstable_by(mid, |x, y| x.total_cmp(y)).1
        })
        .sum()
}

fn prev_power_of_two(n: usize) -> usize {
    1 << (usize::BITS - 1 - n.max(1).leading_zeros())
}

/// `signal` with dither bringing it to `snr_db_max` (module docs), and the note saying so;
/// `None` when its estimated SNR is not above `snr_db_max`.
///
/// # Errors
/// Those of [`estimate_snr`].
pub fn dither_to(
    planner: &mut Planner,
    signal: &Signal,
    snr_db_max: f64,
) -> Result<Option<(Signal, String)>> {
    let est = estimate_snr(planner, signal.samples(), signal.fs())?;
    let snr = est.snr_db();
    if snr <= snr_db_max {
        return Ok(None);
    }
    let variance = est.signal_power * 10f64.powf(-snr_db_max / 10.0) - est.noise_power;
    let mut x = signal.samples().to_vec();
    add_white_noise(&mut x, variance.max(0.0).sqrt(), &mut Rng::new(DITHER_SEED));
    let note = format!(
        "SNR: the record's is {} dB (median floor of its spectrum), above the {snr_db_max} dB \
         of the calibration's cleanest records; it is judged with white noise added to \
         {snr_db_max} dB (seed {DITHER_SEED:#x}), as lines far below the mesh are evidence \
         only at an SNR the calibration has seen (a machine baseline judges it as it is)",
        if snr.is_finite() {
            format!("{snr:.0}")
        } else {
            "∞".into()
        }
    );
    Ok(Some((
        Signal::named(signal.name(), x, signal.fs(), signal.unit())?,
        note,
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Tones of known total power in white noise of known power: the estimate recovers the
    /// constructed SNR over the calibration's range and beyond, for a record of lines that
    /// fill few bins (mesh harmonics with carrier sidebands).
    #[test]
    fn the_estimate_recovers_the_constructed_snr() {
        let fs = 25_600.0;
        let n = 76_800;
        let mut planner = Planner::new();
        for snr in [-5.0, 10.0, 25.0, 40.0, 60.0] {
            let mut rng = Rng::new(11);
            // 5 mesh harmonics of 512 Hz, each with ±1, ±2 sidebands of 3.7 Hz.
            let mut x = vec![0.0; n];
            for h in 1..=5 {
                for b in -2i32..=2 {
                    let f = 512.0 * h as f64 + 3.7 * b as f64;
                    let a = 1.0 / (h as f64 * (1 + b.abs()) as f64);
                    let ph = rng.uniform() * 2.0 * PI;
                    for (i, v) in x.iter_mut().enumerate() {
                        *v += a * (2.0 * PI * f * i as f64 / fs + ph).sin();
                    }
                }
            }
            let p = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
            let sigma = (p / 10f64.powf(snr / 10.0)).sqrt();
            add_white_noise(&mut x, sigma, &mut rng);
            let e = estimate_snr(&mut planner, &x, fs).unwrap();
            assert!((e.snr_db() - snr).abs() < 0.5, "{snr} dB: {}", e.snr_db());
        }
    }

    #[test]
    fn a_record_at_or_below_the_top_is_not_dithered_and_one_above_is_brought_to_it() {
        let fs = 10_000.0;
        let mut rng = Rng::new(5);
        let tone: Vec<f64> = (0..40_000)
            .map(|i| (2.0 * PI * 437.0 * i as f64 / fs).sin())
            .collect();
        let mut noisy = tone.clone();
        add_white_noise(&mut noisy, (0.5f64 / 1e3).sqrt(), &mut rng); // 30 dB
        let mut planner = Planner::new();
        let s = Signal::named("a", noisy, fs, crate::Unit::Unknown).unwrap();
        assert!(dither_to(&mut planner, &s, 40.0).unwrap().is_none());
        let mut clean = tone;
        add_white_noise(&mut clean, (0.5f64 / 1e8).sqrt(), &mut rng); // 80 dB
        let s = Signal::named("a", clean, fs, crate::Unit::Unknown).unwrap();
        let (d, note) = dither_to(&mut planner, &s, 40.0).unwrap().unwrap();
        let snr = estimate_snr(&mut planner, d.samples(), fs)
            .unwrap()
            .snr_db();
        assert!((snr - 40.0).abs() < 0.5, "{snr}");
        assert!(note.contains("80 dB") && note.contains("40 dB"), "{note}");
        // Deterministic: the same record gives the same samples.
        let (again, _) = dither_to(&mut planner, &s, 40.0).unwrap().unwrap();
        assert_eq!(d.samples(), again.samples());
        assert!(estimate_snr(&mut planner, &[0.0; 100], fs).is_err());
    }
}
