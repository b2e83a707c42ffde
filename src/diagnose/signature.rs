//! Fault signature of a simulated case: how much the fault changes the record, against how
//! much an unknown operating point changes a healthy one.
//!
//! For a case configuration, three noise-free runs of the simulator with the case's seed,
//! geometry and speed: the case's faults (x_f), none (x_h, the healthy twin), none at
//! (1 + [`LOAD_STEP`]) × its load (x_l). Then, over the housing channel,
//!
//! ```text
//! fault_db = 10·log₁₀( Σ (x_f − x_h)² / Σ x_h² )
//! load_db  = 10·log₁₀( Σ (x_l − x_h)² / Σ x_h² )
//! ```
//!
//! A gearbox whose response is linear in its load (no contact loss, linear bearings) gives
//! load_db = 20·log₁₀ 0.05 = −26.0 dB exactly; the Hertzian bearings and the mesh's
//! load-dependent contact make it differ a little (tested on xiao2020).
//!
//! What it says: a fault with fault_db < load_db changes the record less than a 5 % change
//! of load does, so against a reference that does not know the operating point within 5 %
//! (the simulator calibration spans 0.3–1.5 × nominal load) its overall change is no
//! evidence; only structure a load change does not make (lines at the member's fault rates)
//! can show it. fault_db + SNR is the signature's power over the noise's (whole band).
//! `gearscope validate --signature` reports it per case.

use serde::Serialize;

use super::calibration::housing_accel as housing;
use crate::sim::SimulationConfig;
use crate::Result;

/// Relative load step of the comparison run.
pub const LOAD_STEP: f64 = 0.05;

/// Result of [`fault_signature`] (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Signature {
    /// Power of the fault's change of the record over the healthy twin's power, dB
    /// (−∞ without a fault).
    pub fault_db: f64,
    /// Power of a [`LOAD_STEP`] load change over the healthy twin's power, dB.
    pub load_db: f64,
}

fn relative_db(x: &[f64], reference: &[f64]) -> f64 {
    let n = x.len().min(reference.len());
    let d: f64 = x[..n]
        .iter()
        .zip(&reference[..n])
        .map(|(a, b)| (a - b).powi(2))
        .sum();
    let r: f64 = reference[..n].iter().map(|v| v * v).sum();
    10.0 * (d / r).log10()
}

/// The fault signature of case `cfg` (module docs): three noise-free simulations.
///
/// # Errors
/// Errors of the simulator for `cfg` (or its load-stepped twin).
///
/// ```
/// use gearscope::diagnose::fault_signature;
/// use gearscope::gearbox::preset;
/// use gearscope::sim::SimulationConfig;
/// let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
/// cfg.rpm = 1200.0;
/// cfg.duration_s = 0.25;
/// cfg.fs = 25_600.0;
/// let s = fault_signature(&cfg).unwrap();
/// assert_eq!(s.fault_db, f64::NEG_INFINITY); // no fault: the twin is the record
/// assert!((s.load_db + 26.0).abs() < 1.5); // ≈ linear in load: 20·log₁₀ 0.05
/// ```
pub fn fault_signature(cfg: &SimulationConfig) -> Result<Signature> {
    let mut faulty = cfg.clone();
    faulty.snr_db = None;
    let mut healthy = faulty.clone();
    healthy.faults.clear();
    let mut loaded = healthy.clone();
    loaded.torque_nm *= 1.0 + LOAD_STEP;
    let xh = housing(&healthy)?;
    let fault_db = if faulty.faults.is_empty() {
        f64::NEG_INFINITY
    } else {
        relative_db(&housing(&faulty)?, &xh)
    };
    Ok(Signature {
        fault_db,
        load_db: relative_db(&housing(&loaded)?, &xh),
    })
}
