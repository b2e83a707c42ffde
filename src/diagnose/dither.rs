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
//!
//! ## A floor of lines, not noise
//! A multistage gearbox has slow shafts: dds at 2000 r/min turns its stage-2 shaft at 3.9 Hz
//! and its carrier at 0.85 Hz, so its shaft and carrier sidebands fall several to a
//! 12.5 Hz bin of the 4096-point PSD above (at 51.2 kHz), and the leakage of those lines
//! *is* that estimate's floor. A noise-free healthy dds record read 38.8 dB there, under
//! the calibration's 40, so it was judged without dither, against its numerical floor:
//! labelled worn (1 s and 2 s) or cracked at confidence 1.000 (8 s; 2500 r/min; 1800 r/min
//! for 12 s), the default `simulate` without `--snr` that a CI pipeline runs. At 40 dB of
//! true noise it read 36.3 dB. So a record whose estimate is at or under S_max is
//! estimated again at up to 4× the resolution ([`estimate_snr_resolved`]: segments of up
//! to 16 384 points, where those lines stand apart; the floor as the median of each of 32
//! blocks of the band). Where that estimate is above
//! S_max **and** at least [`LEAKAGE_RISE_DB`] above the first — the floor fell when the lines
//! were resolved, so it was their leakage — the record is dithered with the resolved powers.
//! A floor of noise does not fall with resolution: the two estimates then agree within
//! their scatter (≤ 0.3 dB, tested), and such records are judged exactly as before.
//!
//! Why [`estimate_snr`] itself is not replaced by the resolved estimate: it is also the SNR
//! axis of the calibration's trend lines (`SnrTrend`), on which its own dds records sit at
//! their leakage-capped values (a dds at 40 dB of true noise at 36 dB). Only the question
//! "is this record cleaner than every calibration record?" needs the true floor; a record's
//! place on the trend must be read with the estimator that placed the calibration's.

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
    welch_floor(planner, x, fs, standard_nperseg, |inner| {
        local_floor_sum(inner, FLOOR_HALF_WIDTH)
    })
}

/// The SNR estimate of `x`'s first [`SNR_MAX_SAMPLES`] from the Welch density PSD with
/// `nperseg(len)`: `floor` sums the noise density over the bins strictly between 0 and fs/2
/// (bins × density), P_n = that sum · Δf, P_s = mean(x²) − P_n (at least 1e-300 of it).
fn welch_floor(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    nperseg: fn(usize) -> usize,
    floor: impl FnOnce(&[f64]) -> f64,
) -> Result<SnrEstimate> {
    if x.len() < 2048 {
        return Err(Error::TooShort {
            analysis: "the SNR estimate (8 segments of 256)".into(),
            needed: 2048,
            got: x.len(),
        });
    }
    let x = &x[..x.len().min(SNR_MAX_SAMPLES)];
    let psd = welch_with(planner, x, fs, &WelchParams::new(nperseg(x.len())))?;
    let inner = &psd.values[1..psd.values.len() - 1];
    let total = variance(x);
    let noise_power = floor(inner) * psd.resolution;
    Ok(SnrEstimate {
        signal_power: (total - noise_power).max(1e-300 * total),
        noise_power,
    })
}

/// Segment length of [`estimate_snr_resolved`] (4× the standard estimate's 4096).
pub const RESOLVED_NPERSEG: usize = 16_384;

/// Least rise, dB, of the resolved estimate over the standard one that marks a floor of
/// line leakage (module docs): a floor of noise gives the same density at every resolution.
pub const LEAKAGE_RISE_DB: f64 = 3.0;

/// Blocks of the band over which [`estimate_snr_resolved`] takes its floor's medians.
const RESOLVED_BLOCKS: usize = 32;

/// [`estimate_snr`] at up to 4× its resolution, for a floor that may be line leakage (module
/// docs): Welch density PSD (Hann, `nperseg` = the largest power of two ≤ min(N/4,
/// [`RESOLVED_NPERSEG`]), half overlap) of the first [`SNR_MAX_SAMPLES`] samples; the band
/// strictly between 0 and fs/2 cut into 32 blocks, P_n = Σ_blocks median(block) · bins ·
/// Δf, P_s = mean(x²) − P_n. For white noise the median of the ≥ 7 averaged segments is
/// biased low by under 5 % (χ²₁₄: 0.2 dB), so a floor of noise reads within 0.3 dB of
/// [`estimate_snr`] (tested).
///
/// # Errors
/// As [`estimate_snr`].
///
/// ```
/// use gearscope::diagnose::{estimate_snr, estimate_snr_resolved};
/// use gearscope::random::Rng;
/// use gearscope::spectral::Planner;
/// use std::f64::consts::PI;
/// // 87 lines 21.875 Hz apart (every 7th bin of a 16 384-point segment at 51.2 kHz; 1.75
/// // bins of a 4096-point one), total power 1, over white noise of power 10⁻⁶: 60 dB.
/// let fs = 51_200.0;
/// let mut rng = Rng::new(2);
/// let lines: Vec<(f64, f64)> = (14..=100)
///     .map(|k| (21.875 * k as f64, 2.0 * PI * rng.uniform()))
///     .collect();
/// let a = (2.0 / 87.0f64).sqrt();
/// let x: Vec<f64> = (0..1 << 18)
///     .map(|i| {
///         let t = i as f64 / fs;
///         let comb: f64 = lines.iter().map(|(f, p)| a * (2.0 * PI * f * t + p).sin()).sum();
///         comb + 1e-3 * rng.normal()
///     })
///     .collect();
/// let mut planner = Planner::new();
/// // The standard estimate's floor is the comb's leakage; the resolved one is the noise.
/// assert!(estimate_snr(&mut planner, &x, fs).unwrap().snr_db() < 40.0);
/// let e = estimate_snr_resolved(&mut planner, &x, fs).unwrap();
/// assert!((e.snr_db() - 60.0).abs() < 1.0, "{}", e.snr_db());
/// ```
pub fn estimate_snr_resolved(planner: &mut Planner, x: &[f64], fs: f64) -> Result<SnrEstimate> {
    welch_floor(planner, x, fs, resolved_nperseg, |inner| {
        let block = inner.len().div_ceil(RESOLVED_BLOCKS).max(1);
        let mut buf = Vec::with_capacity(block);
        inner
            .chunks(block)
            .map(|c| {
                buf.clear();
                buf.extend_from_slice(c);
                let mid = buf.len() / 2;
                *buf.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1 * c.len() as f64
            })
            .sum()
    })
}

/// Segment length of [`estimate_snr`] for `n` samples (of at most [`SNR_MAX_SAMPLES`]).
fn standard_nperseg(n: usize) -> usize {
    prev_power_of_two((n.min(SNR_MAX_SAMPLES) / 8).min(4096))
}

/// Segment length of [`estimate_snr_resolved`] for `n` samples (of at most
/// [`SNR_MAX_SAMPLES`]).
fn resolved_nperseg(n: usize) -> usize {
    prev_power_of_two((n.min(SNR_MAX_SAMPLES) / 4).min(RESOLVED_NPERSEG))
}

/// Mean square about the mean.
fn variance(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64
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
    let mut est = estimate_snr(planner, signal.samples(), signal.fs())?;
    let mut leakage = None;
    let first = est.snr_db();
    if first <= snr_db_max {
        // A floor of line leakage falls when the lines are resolved (module docs).
        let fine = estimate_snr_resolved(planner, signal.samples(), signal.fs())?;
        if fine.snr_db() > snr_db_max && fine.snr_db() >= first + LEAKAGE_RISE_DB {
            leakage = Some(first);
            est = fine;
        }
    }
    let snr = est.snr_db();
    if snr <= snr_db_max {
        return Ok(None);
    }
    let variance = est.signal_power * 10f64.powf(-snr_db_max / 10.0) - est.noise_power;
    let mut x = signal.samples().to_vec();
    add_white_noise(&mut x, variance.max(0.0).sqrt(), &mut Rng::new(DITHER_SEED));
    let how = match leakage {
        None => "median floor of its spectrum".to_string(),
        Some(f) => format!(
            "median floor of its spectrum at {}-point resolution; at {} points the \
             leakage of its lines reads as a floor {f:.0} dB down",
            resolved_nperseg(signal.len()),
            standard_nperseg(signal.len())
        ),
    };
    let note = format!(
        "SNR: the record's is {} dB ({how}), above the {snr_db_max} dB \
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

    /// A comb of 87 lines 21.875 Hz apart (306–2188 Hz) at 51.2 kHz, total power 1, in white
    /// noise at `snr_db`. The lines sit on bin centres of the resolved estimate's
    /// 16 384-point segments (every 7th bin), where a periodic-Hann segment puts each into
    /// exactly 3 bins, leaving 4 of every 7 to the noise; at the standard 4096 points they
    /// are 1.75 bins apart, and every bin of the comb's band is their leakage.
    fn comb_in_noise(snr_db: f64, seed: u64) -> Vec<f64> {
        let fs = 51_200.0;
        let mut rng = Rng::new(seed);
        let lines: Vec<(f64, f64)> = (14..=100)
            .map(|k| (21.875 * k as f64, 2.0 * PI * rng.uniform()))
            .collect();
        let a = (2.0 / lines.len() as f64).sqrt();
        let mut x: Vec<f64> = (0..SNR_MAX_SAMPLES)
            .map(|i| {
                let t = i as f64 / fs;
                lines
                    .iter()
                    .map(|(f, p)| a * (2.0 * PI * f * t + p).sin())
                    .sum()
            })
            .collect();
        add_white_noise(&mut x, 10f64.powf(-snr_db / 20.0), &mut rng);
        x
    }

    /// The leakage of a dense comb caps the standard estimate far under the constructed
    /// 60 dB; the resolved estimate recovers it, and the dither brings the record to the
    /// top SNR with a note that says why.
    #[test]
    fn a_floor_of_line_leakage_is_resolved_and_dithered() {
        let fs = 51_200.0;
        let x = comb_in_noise(60.0, 3);
        let mut planner = Planner::new();
        let first = estimate_snr(&mut planner, &x, fs).unwrap().snr_db();
        assert!(first < 40.0, "standard estimate {first}");
        let fine = estimate_snr_resolved(&mut planner, &x, fs)
            .unwrap()
            .snr_db();
        assert!((fine - 60.0).abs() < 1.0, "resolved estimate {fine}");
        let s = Signal::named("comb", x, fs, crate::Unit::Unknown).unwrap();
        let (d, note) = dither_to(&mut planner, &s, 40.0).unwrap().unwrap();
        assert!(note.contains("leakage of its lines"), "{note}");
        assert!(
            note.contains("16384-point") && note.contains("4096 points"),
            "{note}"
        );
        let after = estimate_snr_resolved(&mut planner, d.samples(), fs)
            .unwrap()
            .snr_db();
        assert!((after - 40.0).abs() < 0.5, "{after}");
    }

    /// A floor of noise does not move with resolution: the two estimates agree within
    /// 0.3 dB on sparse lines in white noise, and a record under the top SNR (10, 25 and
    /// 38 dB, each also estimated at the finer resolution) stays as it is.
    #[test]
    fn a_floor_of_noise_reads_the_same_at_both_resolutions() {
        let fs = 25_600.0;
        let mut planner = Planner::new();
        for (snr, seed) in [(10.0, 1), (25.0, 2), (38.0, 3), (45.0, 4)] {
            let mut rng = Rng::new(seed);
            let mut x: Vec<f64> = (0..1 << 17)
                .map(|i| {
                    let t = i as f64 / fs;
                    (2.0 * PI * 512.0 * t).sin() + 0.5 * (2.0 * PI * 1024.0 * t + 1.0).sin()
                })
                .collect();
            let p = 0.5 + 0.125;
            add_white_noise(&mut x, (p / 10f64.powf(snr / 10.0)).sqrt(), &mut rng);
            let a = estimate_snr(&mut planner, &x, fs).unwrap().snr_db();
            let b = estimate_snr_resolved(&mut planner, &x, fs)
                .unwrap()
                .snr_db();
            assert!(
                (a - snr).abs() < 0.3 && (b - snr).abs() < 0.3,
                "{snr}: {a} {b}"
            );
            if snr < 40.0 {
                let s = Signal::named("x", x, fs, crate::Unit::Unknown).unwrap();
                assert!(
                    dither_to(&mut planner, &s, 40.0).unwrap().is_none(),
                    "{snr}"
                );
            }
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
