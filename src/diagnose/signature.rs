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
//!
//! The share of the fault's change along the load change's direction,
//!
//! ```text
//! load_share = (s·l)² / (‖s‖²·‖l‖²),   s = x_f − x_h,  l = x_l − x_h
//! ```
//!
//! says how much of the fault looks like a change of load. A detector that does not know the
//! load sees, to first order, only the part of s orthogonal to l (the matched-subspace
//! detector with l as interference: Scharf & Friedlander, IEEE Trans. Signal Processing
//! 42(8), 1994), so its deflection is at most d·√(1 − load_share)
//! ([`Signature::deflection_beyond_load`]).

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
    /// Power of the faulty record over the healthy twin's, dB (0 without a fault): the
    /// simulator sets its noise against the faulty record's power.
    pub record_db: f64,
    /// Samples of the housing channel.
    pub samples: usize,
    /// Share of the fault's change power along the load change's direction (module docs),
    /// in [0, 1]; 0 without a fault.
    pub load_share: f64,
}

impl Signature {
    /// The deflection d = ‖x_f − x_h‖/σ of the fault in the case's sensor noise at
    /// `snr_db` (σ² = mean(x_f²)/10^(snr/10), [`crate::sim::sensor::noise_sigma`]):
    ///
    /// ```text
    /// d² = N · 10^((fault_db − record_db + snr_db)/10)
    /// ```
    ///
    /// The matched filter's output SNR, from which [`super::ideal_bound`] bounds any
    /// detector. 0 without a fault.
    ///
    /// ```
    /// use gearscope::diagnose::Signature;
    /// // A change of −40 dB re a record of 10⁶ samples at 10 dB SNR: d² = 10⁶·10⁻³ = 1000.
    /// let s = Signature { fault_db: -40.0, load_db: -26.0, record_db: 0.0, samples: 1_000_000, load_share: 0.0 };
    /// assert!((s.deflection(10.0) - 1000f64.sqrt()).abs() < 1e-9);
    /// ```
    pub fn deflection(&self, snr_db: f64) -> f64 {
        let ratio_db = self.fault_db - self.record_db + snr_db;
        super::deflection(self.samples as f64 * 10f64.powf(ratio_db / 10.0), 1.0)
    }

    /// The deflection of the part of the fault's change that no load change explains:
    /// [`Signature::deflection`]·√(1 − `load_share`) (module docs). The bound of a detector
    /// that knows the machine and its speed but not its load.
    ///
    /// ```
    /// use gearscope::diagnose::Signature;
    /// let s = Signature { fault_db: -40.0, load_db: -26.0, record_db: 0.0, samples: 1_000_000, load_share: 0.75 };
    /// assert!((s.deflection_beyond_load(10.0) - 0.5 * 1000f64.sqrt()).abs() < 1e-9);
    /// ```
    pub fn deflection_beyond_load(&self, snr_db: f64) -> f64 {
        self.deflection(snr_db) * (1.0 - self.load_share.clamp(0.0, 1.0)).sqrt()
    }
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

/// (s·l)²/(‖s‖²‖l‖²) for s = a − r, l = b − r (0 when either is zero).
fn share_along(a: &[f64], b: &[f64], r: &[f64]) -> f64 {
    let n = a.len().min(b.len()).min(r.len());
    let (mut sl, mut ss, mut ll) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (s, l) = (a[i] - r[i], b[i] - r[i]);
        sl += s * l;
        ss += s * s;
        ll += l * l;
    }
    if ss > 0.0 && ll > 0.0 {
        (sl * sl / (ss * ll)).min(1.0)
    } else {
        0.0
    }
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
    let xl = housing(&loaded)?;
    let (fault_db, record_db, load_share) = if faulty.faults.is_empty() {
        (f64::NEG_INFINITY, 0.0, 0.0)
    } else {
        let xf = housing(&faulty)?;
        let power = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        (
            relative_db(&xf, &xh),
            10.0 * (power(&xf) / power(&xh)).log10(),
            share_along(&xf, &xl, &xh),
        )
    };
    Ok(Signature {
        fault_db,
        load_db: relative_db(&xl, &xh),
        record_db,
        samples: xh.len(),
        load_share,
    })
}

#[cfg(test)]
mod tests {
    use super::share_along;

    /// The share along the load direction is cos² of the angle between the two changes.
    #[test]
    fn share_along_is_the_squared_cosine() {
        let r = [1.0, -2.0, 0.5, 3.0];
        let l = [1.0, 0.0, 1.0, 0.0];
        let o = [0.0, 1.0, 0.0, -1.0];
        let at = |c: [f64; 4]| -> Vec<f64> { r.iter().zip(c).map(|(a, b)| a + b).collect() };
        let b = at(l);
        // parallel (any scale), orthogonal, and at 60°: cos² = 1/4
        let par = at([-3.0, 0.0, -3.0, 0.0]);
        assert!((share_along(&par, &b, &r) - 1.0).abs() < 1e-12);
        assert!(share_along(&at(o), &b, &r).abs() < 1e-12);
        // s = l/|l| cos60 + o/|o| sin60 (|l| = |o| = √2)
        let (c, s) = (0.5, 3f64.sqrt() / 2.0);
        let sixty = at([c, s, c, -s]);
        assert!((share_along(&sixty, &b, &r) - 0.25).abs() < 1e-12);
        assert_eq!(share_along(&r, &b, &r), 0.0); // no change
    }
}
