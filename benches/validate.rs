//! The full validation run of issue 7 as a bench (the test suite runs 30 cases with a floor,
//! `tests/diagnose.rs`): 300 simulated cases over SNR −5…20 dB, against the simulator
//! calibration and against a simulated baseline of each case's machine, printing the confusion
//! matrix, accuracy, ROC AUC and wall time of each. One run, not a timing distribution: the
//! figures that matter are the accuracies; the time says what a run costs.
//!
//! ```text
//! cargo bench --bench validate                      # 300 cases, seed 1, both references
//! GEARSCOPE_VALIDATE_CASES=60 cargo bench --bench validate
//! ```
//!
//! Figures, 2026-12-13 (2 vCPU, both used; the same as `gearscope validate --cases 300
//! --seed 1 [--baseline]`):
//!
//! | reference | confusion [[h],[c],[w]] | accuracy | AUC crack / wear | wall |
//! |---|---|---|---|---|
//! | calibration | [[99,0,1],[95,5,0],[76,5,19]] | 0.410 | 0.481 / 0.733 | 58 s |
//! | machine baseline | [[96,0,4],[93,3,4],[29,3,68]] | 0.557 | 0.346 / 0.898 | 6 min 19 s |
//!
//! With the fault-lattice test (`src/diagnose/fault_lattice.rs`), same day:
//!
//! | reference | confusion [[h],[c],[w]] | accuracy | AUC crack / wear | wall |
//! |---|---|---|---|---|
//! | calibration | [[99,0,1],[96,4,0],[76,1,23]] | 0.420 | 0.517 / 0.725 | 54 s |
//! | machine baseline | [[96,0,4],[90,5,5],[29,3,68]] | 0.563 | 0.369 / 0.899 | see below |
//!
//! (The baseline run's wall time, 17 min 40 s, was taken with the test suite running beside
//! it on the same two cores; not a figure for the code.)

use std::time::Instant;

use gearscope::diagnose::{calibration, validate, CaseReference, GeometryPool};

fn main() {
    // `cargo bench` passes `--bench`; a filter argument is accepted and ignored.
    let cases = std::env::var("GEARSCOPE_VALIDATE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cal = calibration().expect("the committed calibration parses");
    for (name, reference) in [
        ("calibration", CaseReference::Fixed(&cal)),
        ("machine baseline", CaseReference::Baseline),
    ] {
        let t0 = Instant::now();
        let r = validate(
            cases,
            1,
            (-5.0, 20.0),
            &GeometryPool::Mixed,
            reference,
            jobs,
            false,
        )
        .expect("a valid SNR range");
        println!(
            "validate {cases} cases, seed 1, SNR -5…20 dB, {name}: confusion {:?}, accuracy \
             {:.3}, AUC crack {:.3} / wear {:.3}, errors {}, {:.1} s on {jobs} threads",
            r.confusion,
            r.accuracy,
            r.auc_crack,
            r.auc_wear,
            r.errors,
            t0.elapsed().as_secs_f64()
        );
    }
}
