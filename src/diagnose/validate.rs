//! The validation harness: simulated healthy / cracked / worn cases, diagnosed without being
//! told their label, scored as a confusion matrix, accuracy per SNR band and ROC AUC.

use serde::Serialize;

use super::baseline_case::{
    diagnose_against_baseline, BASELINE_LOAD, BASELINE_RECORDS, BASELINE_SEGMENTS, BASELINE_SPEED,
};
use super::calibration::simulate_features;
use super::cases::{draw_case, CaseTruth, GeometryPool};
use super::decide::{decide, Diagnosis};
use super::ideal_detector::{ideal_bound, IdealBound};
use super::parallel::parallel_map;
use super::pipeline::median;
use super::reference::Reference;
use super::signature::{fault_signature, Signature, LOAD_STEP};
use crate::spectral::Planner;
use crate::Result;

/// The labels, in confusion-matrix order.
pub const LABELS: [&str; 3] = ["healthy", "cracked", "worn"];

/// What each case of [`validate`] is judged against.
#[derive(Debug, Clone, Copy)]
pub enum CaseReference<'a> {
    /// One reference for every case: the simulator calibration ([`super::calibration`]), as
    /// `diagnose` without `--baseline`.
    Fixed(&'a Reference),
    /// Per case, a simulated healthy baseline of the same machine near the same operating
    /// point, with the same sensor noise ([`super::diagnose_against_baseline`]), as
    /// `diagnose --baseline`.
    Baseline,
}

impl CaseReference<'_> {
    /// What the report says the reference was.
    pub fn describe(&self) -> String {
        match self {
            CaseReference::Fixed(r) => r.source.clone(),
            CaseReference::Baseline => format!(
                "per case, a simulated healthy baseline of the same machine: \
                 {BASELINE_RECORDS} records of {BASELINE_SEGMENTS} × the case's length, \
                 {BASELINE_SEGMENTS} segments each, each at a load within ±{:.0} % and a \
                 speed within ±{:.0} % of the case's; the same sensor noise on all \
                 (the case's SNR is the healthy machine's)",
                100.0 * BASELINE_LOAD,
                100.0 * BASELINE_SPEED
            ),
        }
    }
}

/// One case's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// Truth.
    pub truth: CaseTruth,
    /// Predicted label (empty on error).
    pub label: String,
    /// Predicted member.
    pub member: String,
    /// Confidence.
    pub confidence: f64,
    /// Local-fault score −log₁₀(min p) over local evidence (ROC score for `cracked`).
    pub local_score: f64,
    /// Wear score −log₁₀(min p) over wear evidence (ROC score for `worn`).
    pub wear_score: f64,
    /// Bonferroni-adjusted local-fault p-value of the decision ([`Diagnosis::local_p`]).
    pub local_p: f64,
    /// Bonferroni-adjusted wear p-value of the decision ([`Diagnosis::wear_p`]).
    pub wear_p: f64,
    /// Kinds of the findings beyond the label (`misalignment`; the simulated cases have no
    /// bearings), one per finding.
    pub findings: Vec<String>,
    /// Error text when the case could not be simulated or diagnosed.
    pub error: Option<String>,
    /// The fault's signature ([`fault_signature`]), when asked for and the case has a fault.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signature: Option<Signature>,
}

/// How detectable the run's faults were ([`validate`] with `signature`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SignatureSummary {
    /// Relative load step the fault is compared with ([`LOAD_STEP`]).
    pub load_step: f64,
    /// Fault cases with a signature.
    pub fault_cases: usize,
    /// Of those, cases whose fault changes the record more than the load step does.
    pub above_load_step: usize,
    /// Fault cases above the load step labelled correctly.
    pub correct_above: usize,
    /// Fault cases below the load step labelled correctly.
    pub correct_below: usize,
    /// Fault cases whose signature power exceeds the noise power (fault_db + SNR > 0).
    pub above_noise: usize,
    /// Median `fault_db` of the cracked and of the worn cases, dB.
    pub median_fault_db: [f64; 2],
    /// Median deflection ([`Signature::deflection`] at the case's SNR) of the cracked and of
    /// the worn cases.
    pub median_deflection: [f64; 2],
    /// The best any detector could do on the run's cases ([`ideal_bound`]): a matched filter
    /// that knows each case's healthy twin and fault waveform.
    pub ideal: IdealBound,
    /// The same bound for a detector that does not know the load: each fault's deflection
    /// beyond the load change's direction ([`Signature::deflection_beyond_load`]).
    pub ideal_load_unknown: IdealBound,
    /// Median share of the fault's change along the load change ([`Signature::load_share`])
    /// of the cracked and of the worn cases.
    pub median_load_share: [f64; 2],
    /// Fault cases the ideal detector finds with probability ≥ 0.95 at a 5 % false-alarm
    /// rate (deflection ≥ [`DETECTABLE_D`]), and of those, the ones labelled correctly.
    pub detectable: (usize, usize),
}

/// Deflection at which the ideal detector finds a fault with probability 0.95 at a 5 %
/// false-alarm rate: Q(Q⁻¹(0.05) − d) = 0.95 ⇔ d = 2·Φ⁻¹(0.95) = 3.290.
///
/// ```
/// use gearscope::diagnose::{ideal_roc, roc_at, DETECTABLE_D};
/// use statrs::distribution::{ContinuousCDF, Normal};
/// assert!((DETECTABLE_D - 2.0 * Normal::standard().inverse_cdf(0.95)).abs() < 1e-12);
/// // On the ideal detector's ROC of one such case, P_D at α = 0.05 is 0.95.
/// assert!((roc_at(&ideal_roc(&[DETECTABLE_D]), 0.05) - 0.95).abs() < 2e-3);
/// ```
pub const DETECTABLE_D: f64 = 3.289_707_253_902_945;

/// Accuracy in one SNR band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnrBand {
    /// Lower edge, dB.
    pub lo_db: f64,
    /// Upper edge, dB.
    pub hi_db: f64,
    /// Cases in the band.
    pub cases: usize,
    /// Fraction labelled correctly.
    pub accuracy: f64,
    /// Upper bound of the accuracy in the band ([`ideal_bound`]; with `signature`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ideal_accuracy: Option<f64>,
}

/// The harness report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationReport {
    /// Seed of the run.
    pub seed: u64,
    /// Reference used.
    pub reference: String,
    /// Confusion matrix, rows = truth, columns = prediction, in [`LABELS`] order.
    pub confusion: [[usize; 3]; 3],
    /// Overall accuracy.
    pub accuracy: f64,
    /// Accuracy per 5 dB SNR band.
    pub by_snr: Vec<SnrBand>,
    /// ROC AUC of `local_score` for cracked vs the rest (healthy and worn): a crack must
    /// score above wear as well as above health.
    pub auc_crack: f64,
    /// ROC AUC of `local_score` for cracked vs healthy only: detection, as `auc_wear` is.
    pub auc_crack_vs_healthy: f64,
    /// ROC AUC of `wear_score` for worn vs healthy.
    pub auc_wear: f64,
    /// Cases that failed to simulate or diagnose.
    pub errors: usize,
    /// Healthy cases with a finding beyond the label (none is true: a simulated healthy
    /// case has no misalignment), and the healthy cases scored.
    pub healthy_findings: (usize, usize),
    /// How detectable the faults were (with `signature`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signature: Option<SignatureSummary>,
    /// Every case.
    pub cases: Vec<CaseResult>,
}

/// ROC AUC by the Mann–Whitney statistic: P(score₊ > score₋) + ½ P(tie) (Hanley & McNeil,
/// Radiology 143, 1982). NaN when a class is empty.
///
/// ```
/// use gearscope::diagnose::roc_auc;
/// assert_eq!(roc_auc(&[3.0, 4.0], &[1.0, 2.0]), 1.0);
/// assert_eq!(roc_auc(&[1.0], &[1.0]), 0.5);
/// assert!((roc_auc(&[2.0, 0.5], &[1.0, 3.0]) - 0.25).abs() < 1e-12);
/// ```
pub fn roc_auc(positives: &[f64], negatives: &[f64]) -> f64 {
    if positives.is_empty() || negatives.is_empty() {
        return f64::NAN;
    }
    let mut s = 0.0;
    for &p in positives {
        for &n in negatives {
            s += if p > n {
                1.0
            } else if p == n {
                0.5
            } else {
                0.0
            };
        }
    }
    s / (positives.len() * negatives.len()) as f64
}

fn score(d: &Diagnosis, to: &str) -> f64 {
    d.evidence
        .iter()
        .filter(|e| e.points_to == to)
        .map(|e| -e.p_value.max(1e-300).log10())
        .fold(0.0, f64::max)
}

fn run_case(
    planner: &mut Planner,
    seed: u64,
    index: usize,
    snr: (f64, f64),
    pool: &GeometryPool,
    reference: CaseReference<'_>,
    signature: bool,
) -> CaseResult {
    let mut truth = None;
    let mut sig = None;
    let r: Result<Diagnosis> = (|| {
        let (cfg, t) = draw_case(seed, index, snr, pool)?;
        truth = Some(t);
        if signature && !cfg.faults.is_empty() {
            sig = Some(fault_signature(&cfg)?);
        }
        match reference {
            CaseReference::Fixed(r) => Ok(decide(&simulate_features(planner, &cfg)?.1, r)),
            CaseReference::Baseline => diagnose_against_baseline(planner, &cfg),
        }
    })();
    let truth = truth.unwrap_or(CaseTruth {
        index,
        seed,
        gearbox: String::new(),
        label: String::new(),
        member: String::new(),
        fault: String::new(),
        rpm: f64::NAN,
        torque_nm: f64::NAN,
        snr_db: f64::NAN,
    });
    match r {
        Ok(d) => CaseResult {
            truth,
            label: d.label.clone(),
            member: d.member.clone(),
            confidence: d.confidence,
            local_score: score(&d, "local fault"),
            wear_score: score(&d, "wear"),
            local_p: d.local_p,
            wear_p: d.wear_p,
            findings: d.findings.iter().map(|f| f.kind.clone()).collect(),
            error: None,
            signature: sig,
        },
        Err(e) => CaseResult {
            truth,
            label: String::new(),
            member: String::new(),
            confidence: 0.0,
            local_score: 0.0,
            wear_score: 0.0,
            local_p: 1.0,
            wear_p: 1.0,
            findings: Vec::new(),
            error: Some(e.to_string()),
            signature: None,
        },
    }
}

/// Runs `cases` simulated cases of run `seed` (SNR uniform in `snr_db`, geometry from
/// `pool`), diagnosed against `reference` (the calibration, or per case a simulated machine
/// baseline), on `jobs` threads. The result does not depend
/// on `jobs`. With `signature`, also each fault case's [`fault_signature`] (three more
/// noise-free simulations per fault case) and their [`SignatureSummary`]: how many faults
/// change the record more than a [`LOAD_STEP`] load change, how many of those and of
/// the others were labelled correctly, and the ideal-detector bound of the run and of each
/// SNR band ([`ideal_bound`]: the best accuracy and AUC any detector could reach).
///
/// # Errors
/// [`crate::Error::InvalidParameter`] naming `snr` for a bad range (checked on case 0).
pub fn validate(
    cases: usize,
    seed: u64,
    snr_db: (f64, f64),
    pool: &GeometryPool,
    reference: CaseReference<'_>,
    jobs: usize,
    signature: bool,
) -> Result<ValidationReport> {
    draw_case(seed, 0, snr_db, pool)?;
    let results: Vec<CaseResult> = parallel_map(cases, jobs, Planner::new, |planner, i| {
        run_case(planner, seed, i, snr_db, pool, reference, signature)
    });
    let idx = |l: &str| LABELS.iter().position(|x| *x == l);
    let mut confusion = [[0usize; 3]; 3];
    let mut correct = 0;
    let mut errors = 0;
    for r in &results {
        match (idx(&r.truth.label), idx(&r.label)) {
            (Some(t), Some(p)) => {
                confusion[t][p] += 1;
                correct += usize::from(t == p);
            }
            _ => errors += 1,
        }
    }
    let scored = results.len() - errors;
    let mut by_snr = Vec::new();
    let mut lo = (snr_db.0 / 5.0).floor() * 5.0;
    while lo < snr_db.1 || (lo == snr_db.0 && lo == snr_db.1) {
        let hi = lo + 5.0;
        let inb: Vec<&CaseResult> = results
            .iter()
            .filter(|r| r.error.is_none() && r.truth.snr_db >= lo && r.truth.snr_db < hi)
            .collect();
        if !inb.is_empty() {
            by_snr.push(SnrBand {
                lo_db: lo,
                hi_db: hi,
                cases: inb.len(),
                accuracy: inb.iter().filter(|r| r.label == r.truth.label).count() as f64
                    / inb.len() as f64,
                ideal_accuracy: signature.then(|| run_bound(&inb, false).accuracy),
            });
        }
        lo = hi;
    }
    let ok: Vec<&CaseResult> = results.iter().filter(|r| r.error.is_none()).collect();
    let pick = |cond: &dyn Fn(&CaseResult) -> bool, s: &dyn Fn(&CaseResult) -> f64| -> Vec<f64> {
        ok.iter().filter(|r| cond(r)).map(|r| s(r)).collect()
    };
    let auc_crack = roc_auc(
        &pick(&|r| r.truth.label == "cracked", &|r| r.local_score),
        &pick(&|r| r.truth.label != "cracked", &|r| r.local_score),
    );
    let auc_crack_vs_healthy = roc_auc(
        &pick(&|r| r.truth.label == "cracked", &|r| r.local_score),
        &pick(&|r| r.truth.label == "healthy", &|r| r.local_score),
    );
    let auc_wear = roc_auc(
        &pick(&|r| r.truth.label == "worn", &|r| r.wear_score),
        &pick(&|r| r.truth.label == "healthy", &|r| r.wear_score),
    );
    let signature = signature.then(|| signature_summary(&ok));
    let healthy: Vec<&&CaseResult> = ok.iter().filter(|r| r.truth.label == "healthy").collect();
    let healthy_findings = (
        healthy.iter().filter(|r| !r.findings.is_empty()).count(),
        healthy.len(),
    );
    Ok(ValidationReport {
        seed,
        reference: reference.describe(),
        confusion,
        accuracy: if scored > 0 {
            correct as f64 / scored as f64
        } else {
            f64::NAN
        },
        by_snr,
        auc_crack,
        auc_crack_vs_healthy,
        auc_wear,
        errors,
        healthy_findings,
        signature,
        cases: results,
    })
}

/// [`ideal_bound`] of `cases` (fault cases without a signature are left out), with the load
/// known or not (`load_unknown`: [`Signature::deflection_beyond_load`]).
fn run_bound(cases: &[&CaseResult], load_unknown: bool) -> IdealBound {
    let of = |label: &str| -> Vec<f64> {
        cases
            .iter()
            .filter(|r| r.truth.label == label)
            .filter_map(|r| {
                r.signature.map(|s| match load_unknown {
                    false => s.deflection(r.truth.snr_db),
                    true => s.deflection_beyond_load(r.truth.snr_db),
                })
            })
            .collect()
    };
    let healthy = cases.iter().filter(|r| r.truth.label == "healthy").count();
    ideal_bound(healthy, &of("cracked"), &of("worn"))
}

fn signature_summary(ok: &[&CaseResult]) -> SignatureSummary {
    let with: Vec<(&CaseResult, Signature)> = ok
        .iter()
        .filter_map(|r| r.signature.map(|s| (*r, s)))
        .collect();
    let above = |s: &Signature| s.fault_db >= s.load_db;
    let detectable = |r: &CaseResult, s: &Signature| s.deflection(r.truth.snr_db) >= DETECTABLE_D;
    let correct = |r: &CaseResult| r.label == r.truth.label;
    // [cracked, worn] medians of a per-case figure
    let medians = |f: &dyn Fn(&CaseResult, &Signature) -> f64| {
        ["cracked", "worn"].map(|label| {
            median(
                with.iter()
                    .filter(|(r, _)| r.truth.label == label)
                    .map(|(r, s)| f(r, s))
                    .collect(),
            )
        })
    };
    SignatureSummary {
        load_step: LOAD_STEP,
        fault_cases: with.len(),
        above_load_step: with.iter().filter(|(_, s)| above(s)).count(),
        correct_above: with.iter().filter(|(r, s)| above(s) && correct(r)).count(),
        correct_below: with.iter().filter(|(r, s)| !above(s) && correct(r)).count(),
        above_noise: with
            .iter()
            .filter(|(r, s)| s.fault_db + r.truth.snr_db > 0.0)
            .count(),
        median_fault_db: medians(&|_, s| s.fault_db),
        median_deflection: medians(&|r, s| s.deflection(r.truth.snr_db)),
        ideal: run_bound(ok, false),
        ideal_load_unknown: run_bound(ok, true),
        median_load_share: medians(&|_, s| s.load_share),
        detectable: (
            with.iter().filter(|(r, s)| detectable(r, s)).count(),
            with.iter()
                .filter(|(r, s)| detectable(r, s) && correct(r))
                .count(),
        ),
    }
}
