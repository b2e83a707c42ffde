//! The ideal-detector bound: the best any detector could do on a validation run's cases.
//!
//! A simulated fault case is its healthy twin x_h plus the fault's change s = x_f − x_h
//! (its [`super::Signature`]), in white Gaussian noise of variance σ² per sample (the
//! simulator's sensor noise, [`crate::sim::sensor::noise_sigma`]). A detector that knew
//! x_h and s exactly — the machine, its speed, its load and the fault's waveform — could do
//! no better than the matched filter, the Neyman–Pearson test of "x_h + noise" against
//! "x_h + s + noise" (Kay, *Fundamentals of Statistical Signal Processing* vol. II, 1998,
//! §4.3, eq. 4.14):
//!
//! ```text
//! P_D = Q(Q⁻¹(α) − d),      d² = ‖s‖² / σ²       (the deflection)
//! ```
//!
//! with α its false-alarm probability and Q(z) = 1 − Φ(z). Its ROC is the binormal one,
//! whose area is Φ(d/√2) (Green & Swets, *Signal Detection Theory and Psychophysics*, 1966).
//!
//! **A run of many cases.** The diagnosis applies one rule to every machine; its false-alarm
//! probability on machine m is some f(m). The healthy cases and the fault cases' twins are
//! drawn from the same distribution of geometry, speed, load and SNR
//! ([`super::draw_case`]), so the mean of f over the twins is the healthy cases' false-alarm
//! rate ᾱ. Given ᾱ, the largest possible mean P_D over the fault cases is reached by spending
//! false alarms where they buy most detection: every case at the same ROC slope λ
//! (Lagrange), which for the binormal ROC, slope dP_D/dα = exp(z·d − d²/2), gives
//!
//! ```text
//! z_i = ln λ / d_i + d_i / 2,   α_i = Q(z_i),   P_D,i = Q(z_i − d_i)
//! ```
//!
//! (a case with d = 0 has the diagonal ROC: α = P_D = 1 for λ < 1, 0 for λ > 1). Sweeping λ
//! traces the concave envelope P_D*(ᾱ) ([`ideal_roc`]); no detector's mixture ROC lies above
//! it, so its area bounds the run's ROC AUC, and
//!
//! ```text
//! accuracy ≤ max over ᾱ of [ n_h·(1 − ᾱ) + n_c·P_D,c*(ᾱ) + n_w·P_D,w*(ᾱ) ] / (n_h + n_c + n_w)
//! ```
//!
//! bounds a run's accuracy ([`ideal_bound`]). A crack must also be told from wear, which the
//! bound does not charge: it lets each flagged case take its true fault label, so it is
//! never below the share of fault cases (flag everything) and is loose in the safe
//! direction. The real detector knows
//! neither the load nor the speed within the record's resolution nor the fault's waveform,
//! so its ceiling is lower still.
//!
//! Deflections above [`D_CERTAIN`] are treated as that value: such a case is detected with
//! P_D > 1 − 10⁻⁸⁰ at any α ≥ 10⁻¹⁰⁰, and capping keeps every λ of the sweep finite.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal};

/// Deflection above which a case counts as certainly detected (module docs).
pub const D_CERTAIN: f64 = 40.0;

/// Points of the sweep per distinct deflection (z from −[`Z_SPAN`] to +[`Z_SPAN`]).
const POINTS_PER_CASE: usize = 256;

/// Half-width of the sweep in z per case: Q(8.5) ≈ 9.5·10⁻¹⁸.
const Z_SPAN: f64 = 8.5;

/// The ideal-detector bound of a run (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IdealBound {
    /// Upper bound of the run's accuracy.
    pub accuracy: f64,
    /// Upper bound of the ROC AUC of crack detection (cracked against healthy).
    pub auc_crack: f64,
    /// Upper bound of the ROC AUC of wear detection (worn against healthy).
    pub auc_wear: f64,
}

/// The deflection d = ‖s‖/σ of a change of `energy` = ‖s‖² (any unit²) in white noise of
/// variance `noise_var` per sample (same unit²): the matched filter's output SNR in
/// amplitude (module docs). `NaN` for a negative or non-finite input.
///
/// ```
/// use gearscope::diagnose::deflection;
/// // 100 samples of amplitude 0.3 in unit-variance noise: d = 0.3·√100 = 3.
/// assert!((deflection(100.0 * 0.09, 1.0) - 3.0).abs() < 1e-12);
/// ```
pub fn deflection(energy: f64, noise_var: f64) -> f64 {
    if energy >= 0.0 && noise_var > 0.0 && energy.is_finite() && noise_var.is_finite() {
        (energy / noise_var).sqrt()
    } else {
        f64::NAN
    }
}

fn q(z: f64) -> f64 {
    // Unit normal: statrs' survival function keeps the upper tail's precision.
    Normal::standard().sf(z)
}

/// (α, P_D) of one case of deflection `d` at ROC slope e^`ln_lambda` (module docs).
fn operating_point(d: f64, ln_lambda: f64) -> (f64, f64) {
    if d <= 0.0 {
        let v = if ln_lambda < 0.0 { 1.0 } else { 0.0 };
        return (v, v);
    }
    let z = ln_lambda / d + d / 2.0;
    (q(z), q(z - d))
}

/// The concave envelope P_D*(ᾱ) of the cases of `deflections` (module docs): points
/// (ᾱ, P_D*) sorted by ᾱ, from (0, 0) to (1, 1). NaN deflections are left out; an empty
/// set gives the diagonal.
///
/// ```
/// use gearscope::diagnose::{ideal_roc, roc_at};
/// // One case, d = 2: P_D at α = 0.05 is Q(1.6449 − 2) = Φ(0.3551) = 0.6387.
/// let roc = ideal_roc(&[2.0]);
/// assert!((roc_at(&roc, 0.05) - 0.6387).abs() < 2e-3);
/// ```
pub fn ideal_roc(deflections: &[f64]) -> Vec<(f64, f64)> {
    let ds: Vec<f64> = deflections
        .iter()
        .filter(|d| !d.is_nan())
        .map(|d| d.clamp(0.0, D_CERTAIN))
        .collect();
    if ds.is_empty() {
        return vec![(0.0, 0.0), (1.0, 1.0)];
    }
    let mut distinct = ds.clone();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let mut ln_lambdas = vec![-1e-9, 1e-9];
    for &d in &distinct {
        if d > 0.0 {
            for k in 0..POINTS_PER_CASE {
                let z = -Z_SPAN + 2.0 * Z_SPAN * k as f64 / (POINTS_PER_CASE - 1) as f64;
                // z = ln λ / d + d / 2  ⇒  ln λ = d·(z − d/2)
                ln_lambdas.push(d * (z - d / 2.0));
            }
        }
    }
    ln_lambdas.sort_by(f64::total_cmp);
    ln_lambdas.dedup();
    let n = ds.len() as f64;
    let mut roc: Vec<(f64, f64)> = ln_lambdas
        .iter()
        .map(|&l| {
            let (a, p) = ds.iter().fold((0.0, 0.0), |(sa, sp), &d| {
                let (a, p) = operating_point(d, l);
                (sa + a, sp + p)
            });
            (a / n, p / n)
        })
        .collect();
    roc.push((0.0, 0.0));
    roc.push((1.0, 1.0));
    roc.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    roc
}

/// P_D* at false-alarm rate `alpha` on a curve from [`ideal_roc`], linear between its
/// points (the curve is concave, so the chord lies under it: the safe side of a bound);
/// NaN for an empty curve. Example at [`ideal_roc`].
pub fn roc_at(roc: &[(f64, f64)], alpha: f64) -> f64 {
    if roc.is_empty() {
        return f64::NAN;
    }
    let i = roc.partition_point(|p| p.0 < alpha);
    if i == 0 {
        return roc[0].1;
    }
    if i >= roc.len() {
        return roc[roc.len() - 1].1;
    }
    let ((a0, p0), (a1, p1)) = (roc[i - 1], roc[i]);
    if a1 > a0 {
        p0 + (p1 - p0) * (alpha - a0) / (a1 - a0)
    } else {
        p1
    }
}

/// Area under a curve from [`ideal_roc`] (trapezoids).
fn area(roc: &[(f64, f64)]) -> f64 {
    roc.windows(2)
        .map(|w| (w[1].0 - w[0].0) * (w[0].1 + w[1].1) / 2.0)
        .sum()
}

/// The ideal-detector bound of a run with `healthy` healthy cases and fault cases of
/// deflections `cracked` and `worn` (module docs). The AUC of an empty class is NaN; the
/// accuracy of an empty run is NaN.
///
/// ```
/// use gearscope::diagnose::ideal_bound;
/// // Faults of d = 0 cannot be seen: the AUC is chance, and the accuracy bound is the
/// // share of fault cases (call every case faulty; the bound lets each flagged case take
/// // its true fault label, module docs).
/// let b = ideal_bound(10, &[0.0; 10], &[0.0; 10]);
/// assert!((b.accuracy - 2.0 / 3.0).abs() < 1e-9 && (b.auc_crack - 0.5).abs() < 1e-9);
/// // Certain faults: every case right.
/// let b = ideal_bound(10, &[50.0; 10], &[50.0; 10]);
/// assert!((b.accuracy - 1.0).abs() < 1e-9 && (b.auc_wear - 1.0).abs() < 1e-9);
/// ```
pub fn ideal_bound(healthy: usize, cracked: &[f64], worn: &[f64]) -> IdealBound {
    let curve = |ds: &[f64]| (!ds.is_empty()).then(|| ideal_roc(ds));
    let (rc, rw) = (curve(cracked), curve(worn));
    let auc = |r: &Option<Vec<(f64, f64)>>| r.as_deref().map_or(f64::NAN, area);
    let (nh, nc, nw) = (healthy as f64, cracked.len() as f64, worn.len() as f64);
    let total = nh + nc + nw;
    let accuracy = if total == 0.0 {
        f64::NAN
    } else {
        let mut alphas: Vec<f64> = [&rc, &rw]
            .iter()
            .filter_map(|r| r.as_deref())
            .flat_map(|r| r.iter().map(|p| p.0))
            .collect();
        alphas.extend([0.0, 1.0]);
        let pd = |r: &Option<Vec<(f64, f64)>>, a: f64| r.as_deref().map_or(0.0, |r| roc_at(r, a));
        alphas
            .iter()
            .map(|&a| (nh * (1.0 - a) + nc * pd(&rc, a) + nw * pd(&rw, a)) / total)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    IdealBound {
        accuracy,
        auc_crack: auc(&rc),
        auc_wear: auc(&rw),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;

    fn phi(z: f64) -> f64 {
        Normal::standard().cdf(z)
    }

    /// One case: the envelope is Kay's eq. 4.14, and its area Φ(d/√2).
    #[test]
    fn one_case_is_the_matched_filter_roc() {
        let z_of = |a: f64| Normal::standard().inverse_cdf(1.0 - a);
        for d in [0.3, 1.0, 2.5, 5.0] {
            let roc = ideal_roc(&[d]);
            for a in [0.001, 0.01, 0.05, 0.2, 0.5, 0.9] {
                let want = q(z_of(a) - d);
                assert!((roc_at(&roc, a) - want).abs() < 3e-3, "d {d} α {a}");
            }
            assert!((area(&roc) - phi(d / 2f64.sqrt())).abs() < 1e-4, "d {d}");
        }
    }

    /// A matched filter run on noise: its detection rate at a 5 % false-alarm threshold is
    /// Q(Q⁻¹(0.05) − d) with d = ‖s‖/σ (Monte Carlo, 20 000 trials per hypothesis).
    #[test]
    fn a_simulated_matched_filter_detects_as_the_deflection_says() {
        let mut rng = Rng::new(7);
        let sigma = 0.7;
        let s: Vec<f64> = (0..64)
            .map(|i| 0.04 * (i as f64 * 0.37).sin() + 0.1 * rng.normal())
            .collect();
        let energy: f64 = s.iter().map(|v| v * v).sum();
        let d = deflection(energy, sigma * sigma);
        assert!(d > 1.0 && d < 3.0, "d {d}");
        let trials = 20_000;
        let stat = |rng: &mut Rng, with: bool| -> f64 {
            s.iter()
                .map(|&v| (if with { v } else { 0.0 } + sigma * rng.normal()) * v)
                .sum::<f64>()
        };
        let mut h0: Vec<f64> = (0..trials).map(|_| stat(&mut rng, false)).collect();
        h0.sort_by(f64::total_cmp);
        let threshold = h0[(0.95 * trials as f64) as usize];
        let hits = (0..trials)
            .filter(|_| stat(&mut rng, true) > threshold)
            .count();
        let empirical = hits as f64 / trials as f64;
        let want = roc_at(&ideal_roc(&[d]), 0.05);
        // binomial sd ≈ 0.0035, plus the threshold's sampling error
        assert!((empirical - want).abs() < 0.015, "{empirical} vs {want}");
    }

    /// Two cases: the envelope at ᾱ is the best split α₁ + α₂ = 2ᾱ, found by brute force
    /// over α₁, and beats one common α.
    #[test]
    fn the_envelope_is_the_best_split_of_false_alarms() {
        let z_of = |a: f64| Normal::standard().inverse_cdf(1.0 - a);
        let pd = |a: f64, d: f64| {
            if a <= 0.0 {
                0.0
            } else if a >= 1.0 {
                1.0
            } else {
                q(z_of(a) - d)
            }
        };
        let (d1, d2) = (1.0, 4.0);
        let roc = ideal_roc(&[d1, d2]);
        for abar in [0.02, 0.05, 0.1, 0.3] {
            let best = (0..=20_000)
                .map(|k| 2.0 * abar * k as f64 / 20_000.0)
                .filter(|a1| *a1 <= 1.0 && 2.0 * abar - a1 <= 1.0)
                .map(|a1| (pd(a1, d1) + pd(2.0 * abar - a1, d2)) / 2.0)
                .fold(0.0, f64::max);
            let common = (pd(abar, d1) + pd(abar, d2)) / 2.0;
            let env = roc_at(&roc, abar);
            assert!((env - best).abs() < 2e-3, "ᾱ {abar}: {env} vs {best}");
            assert!(env > common + 0.01, "ᾱ {abar}: {env} vs common {common}");
        }
    }

    /// The accuracy bound against a brute-force sweep of a common threshold when all faults
    /// share one deflection (then the envelope is that case's ROC).
    #[test]
    fn accuracy_bound_of_equal_faults_is_the_best_threshold() {
        let z_of = |a: f64| Normal::standard().inverse_cdf(1.0 - a);
        for d in [0.5, 1.5, 3.0] {
            let b = ideal_bound(20, &[d; 20], &[d; 20]);
            let best = (1..10_000)
                .map(|k| k as f64 / 10_000.0)
                .map(|a| ((1.0 - a) + 2.0 * q(z_of(a) - d)) / 3.0)
                .fold(0.0, f64::max);
            assert!(
                (b.accuracy - best).abs() < 2e-3,
                "d {d}: {} vs {best}",
                b.accuracy
            );
            assert!((b.auc_crack - phi(d / 2f64.sqrt())).abs() < 1e-4);
        }
    }

    #[test]
    fn bad_input_is_nan_not_a_panic() {
        assert!(deflection(-1.0, 1.0).is_nan());
        assert!(deflection(1.0, 0.0).is_nan());
        assert!(deflection(f64::INFINITY, 1.0).is_nan());
        let b = ideal_bound(0, &[], &[]);
        assert!(b.accuracy.is_nan() && b.auc_crack.is_nan() && b.auc_wear.is_nan());
        assert_eq!(ideal_roc(&[f64::NAN]), vec![(0.0, 0.0), (1.0, 1.0)]);
        assert!(roc_at(&[], 0.5).is_nan());
    }
}
