//! Integration tests of `gearscope::envelope`: theory (AM envelope, χ² false-alarm rate on
//! Gaussian noise), synthetic bearing faults, the fast kurtogram on a band-limited impulsive
//! component, scipy 1.17.1 FIR prototypes, and the CWRU bearing data (../shared/data/cwru).

use std::f64::consts::PI;
use std::path::PathBuf;

use gearscope::envelope::*;
use gearscope::gearbox::{preset, Kinematics};
use gearscope::io::{read, ChannelSelector, ReadOptions};
use gearscope::random::Rng;
use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};

/// Periodic decaying 3 kHz ringing (one impulse every `period` samples) in white noise.
fn impulsive(n: usize, fs: f64, period: usize, fres: f64, amp: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|i| {
            let t = (i % period) as f64 / fs;
            amp * (-t * 800.0).exp() * (2.0 * PI * fres * t).sin() + rng.normal()
        })
        .collect()
}

#[test]
fn kurtogram_finds_a_3_khz_resonance() {
    // Impulses every 10 ms exciting a 3 kHz resonance (decay 800 1/s) in unit white noise at
    // fs = 20 kHz: the kurtogram's best band must contain 3 kHz (Antoni 2007, §4).
    let fs = 20_000.0;
    for seed in [1u64, 2, 3] {
        let x = impulsive(1 << 16, fs, 200, 3000.0, 2.0, seed);
        let k = fast_kurtogram(&x, fs, 6).unwrap();
        let (lo, hi) = k.best_band();
        assert!(lo <= 3000.0 && 3000.0 <= hi, "seed {seed}: {lo}–{hi} Hz");
        assert!(k.best_kurtosis > 0.5, "seed {seed}: {}", k.best_kurtosis); // noise alone: < 0.3
        assert!(
            k.bandwidth <= fs / 4.0,
            "a narrow band beats the whole spectrum"
        );
        assert_eq!(k.levels.len(), 12);
        assert!(k.kurtosis.iter().all(|r| r.len() == 3 << 6));
    }
    // White noise alone: no band is impulsive (spectral kurtosis ≈ 0 everywhere).
    let mut rng = Rng::new(9);
    let w: Vec<f64> = (0..1 << 16).map(|_| rng.normal()).collect();
    let k = fast_kurtogram(&w, fs, 6).unwrap();
    assert!(k.best_kurtosis < 0.3, "{}", k.best_kurtosis);
    assert!(fast_kurtogram(&w[..1000], fs, 6).is_err()); // nlevel > log2(1000) − 7
}

#[test]
fn envelope_of_am_signal_and_spectrum_line() {
    // (1 + m cos 2πf_m t) cos 2πf_c t: envelope line at f_m of amplitude m (theory).
    let fs = 12_000.0;
    let x: Vec<f64> = (0..24_000)
        .map(|i| {
            let t = i as f64 / fs;
            (1.0 + 0.3 * (2.0 * PI * 107.0 * t).cos()) * (2.0 * PI * 3000.0 * t).cos()
        })
        .collect();
    let p = EnvelopeParams {
        band: Some((2500.0, 3500.0)),
        ..Default::default()
    };
    let s = envelope_spectrum(&x, fs, &p).unwrap();
    assert!((s.value_at(107.0).unwrap() - 0.3).abs() < 1e-3);
    assert!(envelope_spectrum(
        &x,
        fs,
        &EnvelopeParams {
            band: Some((0.0, 7000.0)),
            ..p
        }
    )
    .is_err());
}

#[test]
fn false_flag_rate_on_gaussian_noise_is_within_alpha() {
    // Under H0 (envelope spectrum of Gaussian noise) each family's p-value is ≈ uniform and
    // conservative, so over many seeds the fraction of recordings with any flag must not
    // exceed alpha (Bonferroni) by more than the binomial spread. 200 seeds, alpha = 0.05:
    // expected ≤ 10 flagged; 3σ bound 10 + 3·√(200·0.05·0.95) ≈ 19.
    let k = Kinematics::compute(&preset("6205").unwrap(), 1797.0 / 60.0).unwrap();
    let fams = bearing_fault_families(&k);
    let params = EvidenceParams {
        alpha: 0.05,
        ..Default::default()
    };
    let (fs, n) = (2000.0, 20_000);
    let (mut any, mut small_p, mut total) = (0, 0, 0);
    for seed in 0..200u64 {
        let mut rng = Rng::new(1000 + seed);
        let e: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let s = amplitude_spectrum(&e, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
        let ev = fault_evidence(&s, &fams, &shaft_rates(&k), &params).unwrap();
        if ev.iter().any(|f| f.flagged) {
            any += 1;
        }
        for f in &ev {
            total += 1;
            if f.p_value < 0.1 {
                small_p += 1;
            }
        }
    }
    assert!(any <= 19, "{any} of 200 noise records flagged");
    // Conservative but not useless: P(p < 0.1) is at most 0.1 (+3σ) and not vanishing.
    let frac = small_p as f64 / total as f64;
    assert!(frac < 0.1 + 3.0 * (0.09f64 / total as f64).sqrt(), "{frac}");
    assert!(frac > 0.005, "{frac}");
}

/// A synthetic bearing fault: impacts at `rate` Hz ringing at 3 kHz, amplitude modulated by
/// `1 + depth·cos 2π f_r t`, in white noise; fs 12 kHz, 10 s.
fn bearing_signal(rate: f64, fr: f64, depth: f64, seed: u64) -> Vec<f64> {
    let fs = 12_000.0;
    let n = 120_000;
    let mut rng = Rng::new(seed);
    let mut x: Vec<f64> = (0..n).map(|_| 0.5 * rng.normal()).collect();
    let mut t0 = 0.0;
    while t0 < n as f64 / fs {
        let a = 1.0 + depth * (2.0 * PI * fr * t0).cos();
        let i0 = (t0 * fs).ceil() as usize;
        for (i, v) in x.iter_mut().enumerate().skip(i0).take(120) {
            let t = i as f64 / fs - t0;
            *v += a * (-t * 1500.0).exp() * (2.0 * PI * 3000.0 * t).sin();
        }
        t0 += 1.0 / rate;
    }
    x
}

#[test]
fn synthetic_outer_and_inner_race_faults_are_ranked_first() {
    let fr = 1797.0 / 60.0;
    let k = Kinematics::compute(&preset("6205").unwrap(), fr).unwrap();
    let f = k.bearings[0].frequencies;
    let fams = bearing_fault_families(&k);
    let p = EnvelopeParams {
        band: Some((2000.0, 4000.0)),
        ..Default::default()
    };
    for (rate, depth, want) in [
        (f.bpfo, 0.0, FaultKind::Bpfo),
        (f.bpfi, 0.8, FaultKind::Bpfi),
    ] {
        let x = bearing_signal(rate, fr, depth, 5);
        let s = envelope_spectrum(&x, 12_000.0, &p).unwrap();
        let ev = fault_evidence(&s, &fams, &shaft_rates(&k), &EvidenceParams::default()).unwrap();
        assert_eq!(ev[0].kind, want);
        assert!(ev[0].flagged);
        let found = ev[0].found_hz.unwrap();
        assert!(
            (found / rate - 1.0).abs() < 0.002,
            "{want:?}: {found} vs {rate}"
        );
    }
}

// ------------------------------------------------------------------ CWRU (third-party data)

fn cwru() -> Option<PathBuf> {
    let d = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/cwru"));
    if d.is_dir() {
        return Some(d);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "CI=true but the CWRU data directory {} is missing",
            d.display()
        );
    }
    println!("skipping: ../shared/data/cwru not found");
    None
}

/// The one rule for every CWRU file: fast kurtogram (nlevel = min(log2 N − 7, 7)) → 4th-order
/// Butterworth band-pass of its best band → envelope spectrum (Hann) → fault evidence with
/// the default parameters (±1 % search, median floor of 100 bins each side, shaft harmonics
/// masked, alpha 0.01 Bonferroni over the 4 families) at the file's own RPM.
fn analyse(file: &str, var: &str, fs: f64) -> (Kurtogram, Vec<FaultEvidence>, f64) {
    let dir = cwru().unwrap();
    let rec = read(
        &dir.join(file),
        &ReadOptions {
            fs: Some(fs),
            ..Default::default()
        },
    )
    .unwrap();
    let rpm_key = format!("{}RPM", &var[..4]);
    let rpm = rec
        .metadata
        .iter()
        .find(|(k, _)| *k == rpm_key)
        .map(|(_, v)| *v)
        .unwrap_or_else(|| panic!("{file}: no {rpm_key}"));
    let sig = rec
        .signal(&var.parse::<ChannelSelector>().unwrap())
        .unwrap();
    let x = sig.samples();
    let nlevel = ((x.len() as f64).log2().floor() as usize - 7).min(7);
    let kg = fast_kurtogram(x, fs, nlevel).unwrap();
    let p = EnvelopeParams {
        band: Some(kg.best_band()),
        ..Default::default()
    };
    let s = envelope_spectrum(x, fs, &p).unwrap();
    let k = Kinematics::compute(&preset("6205").unwrap(), rpm / 60.0).unwrap();
    let ev = fault_evidence(
        &s,
        &bearing_fault_families(&k),
        &shaft_rates(&k),
        &EvidenceParams::default(),
    )
    .unwrap();
    for f in &ev {
        println!(
            "{file}: {:?} expected {:.3} found {:?} score {:.2} p {:.3e} flagged {}",
            f.kind, f.expected_hz, f.found_hz, f.score, f.p_value, f.flagged
        );
    }
    println!(
        "{file}: rpm {rpm}, kurtogram level {:.2} band {:?} K {:.2}",
        kg.best_level,
        kg.best_band(),
        kg.best_kurtosis
    );
    (kg, ev, rpm)
}

#[test]
fn cwru_inner_race_bpfi_is_top_evidence() {
    if cwru().is_none() {
        return;
    }
    let (_, ev, rpm) = analyse("IR007_0.mat", "X105_DE_time", 12_000.0);
    assert_eq!(rpm, 1797.0);
    assert_eq!(ev[0].kind, FaultKind::Bpfi);
    assert!(ev[0].flagged);
    let f = ev[0].found_hz.unwrap();
    assert!((f / 162.19 - 1.0).abs() < 0.01, "{f}");
}

#[test]
fn cwru_outer_race_bpfo_is_top_evidence() {
    if cwru().is_none() {
        return;
    }
    let (_, ev, _) = analyse("OR007@6_0.mat", "X130_DE_time", 12_000.0);
    assert_eq!(ev[0].kind, FaultKind::Bpfo);
    assert!(ev[0].flagged);
    let f = ev[0].found_hz.unwrap();
    assert!((f / 107.36 - 1.0).abs() < 0.01, "{f}");
}

#[test]
fn cwru_normal_flags_no_bearing_fault() {
    if cwru().is_none() {
        return;
    }
    // normal_0 is 48 kHz; analysed at its own rate (no decimation).
    let (_, ev, _) = analyse("normal_0.mat", "X097_DE_time", 48_000.0);
    assert!(ev.iter().all(|f| !f.flagged), "{ev:?}");
}

#[test]
fn cwru_ball_fault_reported() {
    if cwru().is_none() {
        return;
    }
    // Reported, not asserted: ball faults are often not diagnosable on this data (Smith &
    // Randall 2015). Only the pipeline's sanity is checked.
    let (_, ev, _) = analyse("B007_0.mat", "X118_DE_time", 12_000.0);
    assert_eq!(ev.len(), 4);
}

#[test]
fn baseband_envelope_spectrum_matches_theory_and_the_full_rate_spectrum() {
    // Bearing-like: 4 kHz carrier AM at 87 Hz (depth 0.3) and 2·87 Hz (0.1), plus white noise
    // and a strong out-of-band 300 Hz tone, 2^18 samples at 48 kHz, band 3–5 kHz.
    let (fs, n) = (48_000.0, 1usize << 18);
    let mut rng = Rng::new(77);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1.0 + 0.3 * (2.0 * PI * 87.0 * t).cos() + 0.1 * (2.0 * PI * 174.0 * t).cos())
                * (2.0 * PI * 4000.0 * t).cos()
                + 5.0 * (2.0 * PI * 300.0 * t).sin()
                + 0.2 * rng.normal()
        })
        .collect();
    let p = EnvelopeParams {
        band: Some((3000.0, 5000.0)),
        ..Default::default()
    };
    let full = envelope_spectrum(&x, fs, &p).unwrap();
    let max_hz = 1000.0;
    let d = envelope_spectrum_to(&x, fs, &p, max_hz).unwrap();
    assert!(d.nperseg < n / 4, "decimated: M = {}", d.nperseg);
    assert!((d.resolution - fs / n as f64).abs() < 1e-12);
    let last = *d.frequencies.last().unwrap();
    assert!(last <= max_hz && last > max_hz - 2.0 * d.resolution);
    // Theory: the AM lines read their depths (noise adds a few 1e-3 at this SNR).
    assert!((d.value_at(87.0).unwrap() - 0.3).abs() < 5e-3);
    assert!((d.value_at(174.0).unwrap() - 0.1).abs() < 5e-3);
    // Bin for bin against the full-rate pipeline (scipy-validated): same frequencies, values
    // within 1 % of the largest line.
    for (k, (&f, &v)) in d.frequencies.iter().zip(&d.values).enumerate() {
        assert!((f - full.frequencies[k]).abs() < 1e-6);
        assert!(
            (v - full.values[k]).abs() < 3e-3,
            "bin {k} ({f} Hz): {v} vs {}",
            full.values[k]
        );
    }
    // Bad input: typed errors naming the parameter.
    for bad in [0.0, -1.0, f64::NAN] {
        let e = envelope_spectrum_to(&x, fs, &p, bad).unwrap_err();
        assert!(e.to_string().contains("max_hz"), "{e}");
    }
    // No band (or a wide one): the full-rate spectrum truncated, exactly.
    let q = EnvelopeParams { band: None, ..p };
    let t = envelope_spectrum_to(&x[..4096], fs, &q, 500.0).unwrap();
    let f = envelope_spectrum(&x[..4096], fs, &q).unwrap();
    assert_eq!(t.values[..], f.values[..t.len()]);
}

#[test]
fn frequency_domain_band_pass_equals_sosfiltfilt_away_from_the_ends() {
    // |H(f_k)|² on the DFT bins is sosfiltfilt's magnitude with zero phase; only the edge
    // handling differs (circular vs scipy's odd reflection). The time-domain filter is
    // scipy-validated (tests/filter.rs), so it is the oracle for the interior. The slowest
    // pole of these filters has |p| < 0.9, so 1000 samples from either end the two agree
    // to rounding (0.9^1000 ≈ 1e-46).
    let (fs, n) = (48_000.0, 1usize << 16);
    let mut rng = Rng::new(2024);
    let x: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    for band in [
        (2000.0, 6000.0),
        (0.0, 5000.0),
        (3000.0, 24_000.0),
        (500.0, 900.0),
    ] {
        let p = EnvelopeParams {
            band: Some(band),
            ..Default::default()
        };
        let t = band_limit(&x, fs, &p).unwrap();
        let f = band_limit_circular(&x, fs, &p).unwrap();
        let rms = (t.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        let skip = if band.0 == 500.0 { 8000 } else { 1000 };
        let worst = t[skip..n - skip]
            .iter()
            .zip(&f[skip..n - skip])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9 * rms, "band {band:?}: {worst:e} vs rms {rms}");
    }
    // No band: x itself. Bad input: typed errors naming the parameter.
    let q = EnvelopeParams::default();
    assert_eq!(band_limit_circular(&x[..100], fs, &q).unwrap(), x[..100]);
    let bad = EnvelopeParams {
        band: Some((6000.0, 2000.0)),
        ..Default::default()
    };
    assert!(band_limit_circular(&x, fs, &bad)
        .unwrap_err()
        .to_string()
        .contains("band"));
    let mut y = x[..100].to_vec();
    y[7] = f64::NAN;
    assert!(band_limit_circular(
        &y,
        fs,
        &EnvelopeParams {
            band: Some((1.0, 2.0)),
            ..q
        }
    )
    .is_err());
}

#[test]
fn frequency_domain_envelope_spectrum_matches_time_domain_and_am_theory() {
    // Analytic AM: (1 + 0.3 cos 2πf_m t + 0.1 cos 4πf_m t)·cos 2πf_c t, everything on a bin
    // (N = 2^18 at 48 kHz, f_m = 475 Δf ≈ 86.98 Hz, f_c = 21845 Δf ≈ 3999.9 Hz), plus white
    // noise (σ 0.05) and a strong out-of-band 300 Hz tone. The envelope is exactly
    // 1 + 0.3 cos + 0.1 cos (positive), so its Hann peak spectrum reads 0.3 and 0.1 at f_m,
    // 2 f_m (|H|² = 1 − O(1e-6) over f_c ± 2 f_m for the 3–5 kHz band).
    let (fs, n) = (48_000.0, 1usize << 18);
    let df = fs / n as f64;
    let (fm, fc) = (475.0 * df, 21_845.0 * df);
    let mut rng = Rng::new(99);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1.0 + 0.3 * (2.0 * PI * fm * t).cos() + 0.1 * (4.0 * PI * fm * t).cos())
                * (2.0 * PI * fc * t).cos()
                + 5.0 * (2.0 * PI * 300.0 * t).sin()
                + 0.05 * rng.normal()
        })
        .collect();
    let p = EnvelopeParams {
        band: Some((3000.0, 5000.0)),
        ..Default::default()
    };
    let mut planner = gearscope::spectral::Planner::new();
    let fd = envelope_spectrum_to(&x, fs, &p, 1000.0).unwrap();
    let td =
        envelope_spectrum_to_using(&mut planner, &x, fs, &p, 1000.0, BandFilter::Time).unwrap();
    // Theory, within 1 % of each modulation depth.
    assert!((fd.frequencies[475] - fm).abs() < 1e-9);
    assert!((fd.values[475] - 0.3).abs() < 0.003, "{}", fd.values[475]);
    assert!((fd.values[950] - 0.1).abs() < 0.001, "{}", fd.values[950]);
    // Against the time-domain (sosfiltfilt) path, bin for bin. The two envelopes differ only
    // within ~200 samples of the ends (|Δe| ≤ 5, the out-of-band tone's amplitude), where the
    // Hann window is below (π·200/N)² ≈ 6e-6: bins k ≥ 2 can differ by at most
    // 2·(2·200·6e-6·5)/(N/2) ≈ 2e-7. Bins 0 and 1 also see the shift δ = ΣΔe/N of the
    // removed envelope mean (the Hann DC response covers bins 0, 1); |δ| is bounded only
    // loosely (2·200·5/N ≈ 8e-3), 3e-5 here, so they get 1e-4.
    assert_eq!(fd.len(), td.len());
    for (k, (a, b)) in fd.values.iter().zip(&td.values).enumerate() {
        let tol = if k < 2 { 1e-4 } else { 2e-7 };
        assert!((a - b).abs() < tol, "bin {k}: {a} vs {b}");
    }
    // Bad input is refused the same way by both.
    let mut y = x.clone();
    y[1000] = f64::INFINITY;
    for f in [BandFilter::Frequency, BandFilter::Time] {
        let e = envelope_spectrum_to_using(&mut planner, &y, fs, &p, 1000.0, f).unwrap_err();
        assert!(e.to_string().contains('x'), "{e}");
    }
}

#[test]
fn envelope_spectrum_is_the_spectrum_of_the_mean_removed_envelope_bit_for_bit() {
    // The mean subtraction is fused into the spectrum's windowing pass: same operations,
    // same rounding as the three documented steps done one after another.
    let fs = 48_000.0;
    let mut rng = Rng::new(11);
    let x: Vec<f64> = (0..30_001).map(|_| rng.normal()).collect();
    let p = EnvelopeParams {
        band: Some((2000.0, 6000.0)),
        ..Default::default()
    };
    let y = band_limit(&x, fs, &p).unwrap();
    let e = envelope(&y).unwrap();
    let want = amplitude_spectrum(&e, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let got = envelope_spectrum(&x, fs, &p).unwrap();
    let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&got.values), bits(&want.values));
}

/// A strong line just outside the search window leaks into it (Hann main lobe ±2 bins,
/// side lobes from −31.5 dB): its flank is not evidence of a line at the expected frequency.
/// Noise σ = 1 (per-bin floor ≈ 0.035 in peak amplitude), a tone of amplitude 20 at
/// 100.12 Hz (≈ 55 dB over the floor, 0.48 bin off the grid so that it leaks), the window
/// 98.65…99.55 Hz (bins 98.75…99.5 Hz, the last 2.5 bins below the tone, ≈ 20 dB over the
/// floor by leakage): the evidence is the strongest local maximum inside the window (noise,
/// not significant), where the raw strongest bin would be significant.
/// A weaker tone (amplitude 2) at 98.8 Hz inside the same window is still found, at its
/// frequency.
#[test]
fn the_flank_of_a_line_outside_the_window_is_not_evidence() {
    let (fs, n) = (1000.0, 4000); // resolution 0.25 Hz
    let mut rng = Rng::new(7);
    let noise: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let tone = |f: f64, a: f64, i: usize| a * (2.0 * PI * f * i as f64 / fs).sin();
    let x: Vec<f64> = (0..n).map(|i| noise[i] + tone(100.12, 20.0, i)).collect();
    let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let e = line_evidence(&s, "near", 99.1, 0.45, 100, None).unwrap();
    let raw = s
        .frequencies
        .iter()
        .zip(&s.values)
        .filter(|(f, _)| (**f - 99.1).abs() <= 0.45)
        .map(|(_, v)| *v)
        .fold(0.0, f64::max);
    assert!(raw > 4.0 * e.floor, "the flank is strong: {raw} vs {e:?}");
    assert!(e.amplitude < raw && e.ln_p > 0.01f64.ln(), "{e:?}");
    let y: Vec<f64> = (0..n).map(|i| x[i] + tone(98.8, 2.0, i)).collect();
    let s = amplitude_spectrum(&y, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let e = line_evidence(&s, "inside", 99.1, 0.45, 100, None).unwrap();
    assert!((e.found_hz - 98.8).abs() < 0.1, "{e:?}");
    assert!(e.ln_p < (1e-6f64).ln(), "{e:?}");
}

/// `line_mask` of a line closer than 4 bins masks what the union of its harmonics' windows
/// masks (a brute-force loop over every harmonic, each ±max(2 bins, rel·h·f)), and a line of
/// 10⁻³⁰² Hz (a mistyped speed) masks every bin at once instead of looping over 10³⁰⁵
/// harmonics.
#[test]
fn line_mask_of_a_line_under_four_bins_is_its_harmonics_union() {
    let s = amplitude_spectrum(
        &vec![0.0; 2000],
        1000.0,
        Window::Hann,
        AmplitudeScaling::Peak,
    )
    .unwrap();
    let (res, fmax) = (s.resolution, *s.frequencies.last().unwrap());
    for (f, rel) in [(1.3, 0.0), (0.7, 0.01), (1.9, 0.002)] {
        assert!(f < 4.0 * res);
        let mut want = vec![false; s.len()];
        let mut h = 1.0;
        while h * f <= fmax + 2.0 * res {
            let w = (2.0 * res).max(rel * h * f);
            for (k, m) in want.iter_mut().enumerate() {
                let fk = s.frequencies[k];
                if fk >= h * f - w && fk <= h * f + w {
                    *m = true;
                }
            }
            h += 1.0;
        }
        assert_eq!(line_mask(&s, &[f], rel), want, "f {f} rel {rel}");
    }
    assert!(line_mask(&s, &[1e-302], 0.0).iter().all(|&m| m));
}
