//! Condition indicators against theory (Gaussian moments) and hand-computed cases.

use std::f64::consts::PI;

use gearscope::indicators::{
    crest_factor, energy_ratio, fm0, fm4, kurtosis, m6a, m8a, na4, nb4, nb4_envelope, peak, rms,
    IndicatorParams, Indicators, Na4Baseline, RunEnsemble,
};
use gearscope::random::Rng;
use gearscope::spectral::Planner;
use gearscope::tsa::{gear_signals, GearSignalParams};
use gearscope::Error;

const M: usize = 4096;
const Z: u32 = 37;

/// A "healthy" TSA: mesh harmonics 1–3, shaft order 1, plus Gaussian noise (the part that
/// survives into the residual and difference signals).
fn healthy_tsa(rng: &mut Rng) -> Vec<f64> {
    (0..M)
        .map(|j| {
            let t = j as f64 / M as f64;
            0.3 * (2.0 * PI * t).cos()
                + (2.0 * PI * Z as f64 * t).cos()
                + 0.5 * (2.0 * PI * 2.0 * Z as f64 * t + 0.4).cos()
                + 0.2 * (2.0 * PI * 3.0 * Z as f64 * t).sin()
                + 0.1 * rng.normal()
        })
        .collect()
}

#[test]
fn fm4_na4_of_gaussian_noise_are_three() {
    // The sampling std of the kurtosis of n Gaussian samples is √(24/n) = 0.0766 for n = 4096.
    // The residual/difference signals are the noise minus a few removed orders (still Gaussian,
    // n ≈ 4096 samples). Each record: |FM4 − 3| < 4σ; mean over 20 records: < 4σ/√20.
    let sd = (24.0 / M as f64).sqrt();
    let sd_na4 = (96.0 / M as f64).sqrt();
    let mut rng = Rng::new(2024);
    let p = IndicatorParams::new(Z);
    let mut run = RunEnsemble::new();
    let (mut sum_fm4, mut sum_na4, mut sum_m6, mut sum_m8) = (0.0, 0.0, 0.0, 0.0);
    let records = 20;
    for _ in 0..records {
        let tsa = healthy_tsa(&mut rng);
        let ind = run.record(&tsa, &p).unwrap();
        assert!((ind.fm4 - 3.0).abs() < 4.0 * sd, "FM4 {}", ind.fm4);
        // NA4 = K·(v_j/v̄)² also carries the spread of the record variance v_j about the
        // ensemble mean (relative std ≤ √(2/n)), so δNA4 ≈ δK + 6·δ(v_j/v̄) and
        // σ_NA4 ≈ √(24/n + 36·2/n) = √(96/n) = 0.153.
        assert!((ind.na4 - 3.0).abs() < 4.0 * sd_na4, "NA4 {}", ind.na4);
        sum_fm4 += ind.fm4;
        sum_na4 += ind.na4;
        sum_m6 += ind.m6a;
        sum_m8 += ind.m8a;
    }
    let n = records as f64;
    let (fm4m, na4m) = (sum_fm4 / n, sum_na4 / n);
    println!(
        "mean over {records} records: FM4 {fm4m:.4}, NA4 {na4m:.4}, M6A {:.3}, M8A {:.2} (σ_K = {sd:.4}, σ_NA4 = {sd_na4:.4})",
        sum_m6 / n,
        sum_m8 / n
    );
    assert!((fm4m - 3.0).abs() < 4.0 * sd / n.sqrt());
    assert!((na4m - 3.0).abs() < 4.0 * sd_na4 / n.sqrt());
    // Gaussian 6th and 8th standardised moments are 15 and 105; their sampling spread is
    // large (std ≈ √(720/n)·… ≈ 1.5 and ≈ 25 per record), so only a loose check on the mean.
    assert!((sum_m6 / n - 15.0).abs() < 2.0);
    assert!((sum_m8 / n - 105.0).abs() < 25.0);
}

#[test]
fn na4_follows_zakrajsek_formula_over_a_run() {
    // Independent evaluation of NA4 = N Σ(r_i − r̄)⁴ / {(1/M) Σ_j Σ_i (r_ij − r̄_j)²}² with
    // equal-length records, computed naively from the residuals.
    let mut rng = Rng::new(7);
    let p = IndicatorParams::new(Z);
    let mut run = RunEnsemble::new();
    let mut residuals: Vec<Vec<f64>> = vec![];
    for rec in 0..5 {
        let mut tsa = healthy_tsa(&mut rng);
        // growing damage: one tooth's impulse
        tsa[1000] += 0.2 * rec as f64;
        let ind = run.record(&tsa, &p).unwrap();
        residuals.push(gear_signals(&tsa, &p.gear).unwrap().residual);
        let nn = M as f64;
        let cur = residuals.last().unwrap();
        let mean = cur.iter().sum::<f64>() / nn;
        let num = nn * cur.iter().map(|v| (v - mean).powi(4)).sum::<f64>();
        let den = residuals
            .iter()
            .map(|r| {
                let m = r.iter().sum::<f64>() / nn;
                r.iter().map(|v| (v - m).powi(2)).sum::<f64>()
            })
            .sum::<f64>()
            / residuals.len() as f64;
        let want = num / (den * den);
        assert!(
            (ind.na4 - want).abs() < 1e-10 * want,
            "record {rec}: {} vs {want}",
            ind.na4
        );
        // FM4 of the difference signal, independently
        let d = gear_signals(&tsa, &p.gear).unwrap().difference;
        let dm = d.iter().sum::<f64>() / nn;
        let s2: f64 = d.iter().map(|v| (v - dm).powi(2)).sum();
        let s4: f64 = d.iter().map(|v| (v - dm).powi(4)).sum();
        assert!((ind.fm4 - nn * s4 / (s2 * s2)).abs() < 1e-10 * ind.fm4);
    }
    // A frozen healthy baseline (NA4*): the last NA4 against it is larger than the run-ensemble one.
    let mut healthy = Na4Baseline::new();
    healthy.add(&residuals[0]).unwrap();
    assert!(na4(&residuals[4], &healthy).unwrap() > 3.0);
}

#[test]
fn moments_match_hand_computed_cases() {
    // x = [1, 2, 3, 4, 10]: mean 4, deviations −3, −2, −1, 0, 6.
    let x = [1.0, 2.0, 3.0, 4.0, 10.0];
    let (s2, s4, s6, s8) = (
        50.0,
        81.0 + 16.0 + 1.0 + 1296.0,
        729.0 + 64.0 + 1.0 + 46656.0,
        6561.0 + 256.0 + 1.0 + 1679616.0,
    );
    let n = 5.0f64;
    assert!((kurtosis(&x).unwrap() - n * s4 / (s2 * s2)).abs() < 1e-12);
    assert!((fm4(&x).unwrap() - n * s4 / (s2 * s2)).abs() < 1e-12);
    assert!((m6a(&x).unwrap() - n * n * s6 / (s2 * s2 * s2)).abs() < 1e-12);
    assert!((m8a(&x).unwrap() - n.powi(3) * s8 / s2.powi(4)).abs() < 1e-9);
    assert!((rms(&x).unwrap() - (130.0f64 / 5.0).sqrt()).abs() < 1e-12);
    assert_eq!(peak(&[-7.0, 3.0]).unwrap(), 7.0);
    assert!((crest_factor(&x).unwrap() - 10.0 / (26.0f64).sqrt()).abs() < 1e-12);
    // A sampled sine over whole periods: kurtosis 3/2, crest factor √2 (sampled at its peak).
    let s: Vec<f64> = (0..64)
        .map(|i| (2.0 * PI * i as f64 / 16.0).sin())
        .collect();
    assert!((kurtosis(&s).unwrap() - 1.5).abs() < 1e-12);
    assert!((crest_factor(&s).unwrap() - 2f64.sqrt()).abs() < 1e-12);
    // Errors name the problem.
    assert!(matches!(kurtosis(&[]), Err(Error::TooShort { .. })));
    assert!(matches!(
        kurtosis(&[2.0, 2.0]),
        Err(Error::Numerical { .. })
    ));
    assert!(matches!(
        rms(&[1.0, f64::NAN]),
        Err(Error::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        crest_factor(&[0.0, 0.0]),
        Err(Error::Numerical { .. })
    ));
    match na4(&x, &Na4Baseline::new()) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "baseline"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn fm0_energy_ratio_nb4_on_constructed_tsas() {
    let m = 512;
    let z = 20u32;
    let t = |j: usize| j as f64 / m as f64;
    // Pure mesh tone of amplitude A plus its 2nd harmonic B: peak-to-peak of A cos x + B cos 2x
    // with A = 1, B = 0.25: max at x = 0 (1.25), min where cos x = −A/(4B) = −1 → −1 + 0.25 = −0.75.
    let a: Vec<f64> = (0..m)
        .map(|j| (2.0 * PI * 20.0 * t(j)).cos() + 0.25 * (2.0 * PI * 40.0 * t(j)).cos())
        .collect();
    let g = gear_signals(&a, &GearSignalParams::new(z)).unwrap();
    assert!(
        (g.mesh_amplitudes[0] - 1.0).abs() < 1e-12 && (g.mesh_amplitudes[1] - 0.25).abs() < 1e-12
    );
    let f = fm0(&a, &g.mesh_amplitudes).unwrap();
    assert!((f - 2.0 / 1.25).abs() < 1e-9, "FM0 {f}");
    // Energy ratio: regular = cos(2π20t) (RMS 1/√2), difference = 0.1 cos(2π·33t) (RMS 0.1/√2).
    let b: Vec<f64> = (0..m)
        .map(|j| (2.0 * PI * 20.0 * t(j)).cos() + 0.1 * (2.0 * PI * 33.0 * t(j)).cos())
        .collect();
    let gb = gear_signals(&b, &GearSignalParams::new(z)).unwrap();
    assert!((energy_ratio(&gb.difference, &gb.regular).unwrap() - 0.1).abs() < 1e-12);
    // NB4 envelope of an AM mesh tone (1 + 0.5 cos 2π·3t)·cos 2π·20t is 1 + 0.5 cos 2π·3t; with a
    // one-record baseline NB4 is that envelope's kurtosis: cos has kurtosis 1.5.
    let c: Vec<f64> = (0..m)
        .map(|j| (1.0 + 0.5 * (2.0 * PI * 3.0 * t(j)).cos()) * (2.0 * PI * 20.0 * t(j)).cos())
        .collect();
    let env = nb4_envelope(&c, &GearSignalParams::new(z), 5).unwrap();
    let mut b1 = Na4Baseline::new();
    b1.add(&env).unwrap();
    assert!((nb4(&env, &b1).unwrap() - 1.5).abs() < 1e-9);
    // A band too narrow to hold the sidebands at ±3 sees a constant envelope (zero variance).
    let flat = nb4_envelope(&c, &GearSignalParams::new(z), 2).unwrap();
    assert!(flat.iter().all(|v| (v - 1.0).abs() < 1e-12));
    // Indicators::compute agrees with the pieces.
    let mut rng = Rng::new(1);
    let d: Vec<f64> = c.iter().map(|v| v + 0.05 * rng.normal()).collect();
    let p = IndicatorParams::new(z);
    let mut run = RunEnsemble::new();
    run.add(&d, &p).unwrap();
    let ind =
        Indicators::compute(&mut Planner::new(), &d, &p, &run.residual, &run.envelope).unwrap();
    let gd = gear_signals(&d, &p.gear).unwrap();
    assert!((ind.fm4 - kurtosis(&gd.difference).unwrap()).abs() < 1e-12);
    assert!((ind.kurtosis - kurtosis(&d).unwrap()).abs() < 1e-12);
    assert!((ind.na4 - kurtosis(&gd.residual).unwrap()).abs() < 1e-9);
}
