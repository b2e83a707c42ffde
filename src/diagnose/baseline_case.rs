//! A simulated machine baseline for a validation case: what `gearscope diagnose --baseline`
//! does on a real machine, done on the simulator so that `gearscope validate --baseline` can
//! measure it.
//!
//! A condition-monitoring engineer records the machine healthy, then compares later records
//! with that baseline. The baseline is of the **same machine** (geometry, sensor) at **nearly
//! the same operating point**, and the **same sensor noise** lies on both records (the noise
//! floor belongs to the sensor chain, not to the gears). For a case configuration `cfg`:
//!
//! * **baseline records**: [`BASELINE_RECORDS`] runs of `cfg` without faults, each
//!   [`BASELINE_SEGMENTS`] × its duration, at load × (1 + u·[`BASELINE_LOAD`]) and speed
//!   × (1 + v·[`BASELINE_SPEED`]), u and v uniform in [−1, 1] and drawn afresh per record from
//!   the case seed. A baseline recorded on two occasions spans a little of the machine's
//!   operating range, and the case's own operating point is never exactly one of them. Each
//!   record is split into [`BASELINE_SEGMENTS`] segments of the case's length
//!   ([`baseline_reference`]); the spread of their features is the reference.
//! * **noise**: white Gaussian of σ = √(P_b / 10^(SNR/10)), P_b the mean square of the
//!   first noise-free baseline record (the case's SNR is the healthy machine's at the
//!   sensor), on every baseline record (its own draw) and on the case record (the case
//!   seed's draw). A fault that makes the machine louder therefore raises the record over
//!   the same noise, as it does on a real sensor; [`super::simulate_features`] instead sets
//!   each record's noise from its own power.
//!
//! Measured with it (`gearscope validate --cases 300 --seed 1 --baseline`, SNR −5…20 dB):
//! 96 of 100 healthy cases right, every worn case outside dds flagged (71 of 71), 3 of 100
//! cracks; see the README.
//!
//! The case is then judged by [`gear_diagnosis`] against that reference, with segments of
//! the baseline's length, exactly as `diagnose --baseline` judges a file.

use super::calibration::housing_accel;
use super::decide::Diagnosis;
use super::pipeline::{baseline_reference, gear_diagnosis, setup, Speed};
use crate::random::Rng;
use crate::sim::sensor::{add_white_noise, noise_sigma};
use crate::sim::SimulationConfig;
use crate::spectral::Planner;
use crate::{Error, Result, Signal, Unit};

/// Baseline records per case.
pub const BASELINE_RECORDS: usize = 2;
/// Duration of each baseline record in case durations, and its number of segments.
pub const BASELINE_SEGMENTS: usize = 4;
/// Largest relative load difference between baseline and case.
pub const BASELINE_LOAD: f64 = 0.05;
/// Largest relative speed difference between baseline and case.
pub const BASELINE_SPEED: f64 = 0.01;

/// The noise-free baseline configurations of case `cfg` (module docs), in order.
///
/// ```
/// use gearscope::diagnose::{baseline_configs, BASELINE_LOAD, BASELINE_SEGMENTS};
/// use gearscope::gearbox::preset;
/// use gearscope::sim::SimulationConfig;
/// let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
/// cfg.torque_nm = 30.0;
/// cfg.duration_s = 2.0;
/// for b in baseline_configs(&cfg) {
///     assert!(b.faults.is_empty() && b.snr_db.is_none());
///     assert!((b.duration_s - 2.0 * BASELINE_SEGMENTS as f64).abs() < 1e-12);
///     assert!((b.torque_nm / 30.0 - 1.0).abs() <= BASELINE_LOAD); // within ±5 %
/// }
/// ```
pub fn baseline_configs(cfg: &SimulationConfig) -> Vec<SimulationConfig> {
    let mut rng = Rng::new(cfg.seed ^ 0x00B4_5E11_E50F_CA5E);
    (0..BASELINE_RECORDS)
        .map(|_| {
            let mut b = cfg.clone();
            b.faults.clear();
            b.snr_db = None;
            b.torque_nm *= 1.0 + BASELINE_LOAD * (2.0 * rng.uniform() - 1.0);
            b.rpm *= 1.0 + BASELINE_SPEED * (2.0 * rng.uniform() - 1.0);
            b.duration_s *= BASELINE_SEGMENTS as f64;
            b.seed = rng.next_u64();
            b
        })
        .collect()
}

/// Diagnoses case `cfg` against its simulated baseline (module docs): noise-free simulations
/// of the case and of its [`BASELINE_RECORDS`] baseline records ([`BASELINE_SEGMENTS`] × longer
/// each), then the same sensor noise on all of them.
///
/// `cfg.snr_db = None` leaves every record noise-free. Tested in `tests/diagnose.rs` (a worn
/// xiao2020 sun is flagged with its wear group significant, the healthy machine is healthy);
/// a run costs the case's simulation plus [`BASELINE_RECORDS`] × [`BASELINE_SEGMENTS`] times
/// as much again.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `snr` when `cfg.snr_db` is not finite; errors of the
/// simulator and of the feature computation.
pub fn diagnose_against_baseline(
    planner: &mut Planner,
    cfg: &SimulationConfig,
) -> Result<Diagnosis> {
    let snr = match cfg.snr_db {
        Some(s) if s.is_finite() => Some(s),
        None => None,
        Some(s) => return Err(Error::invalid("snr", format!("must be finite, got {s}"))),
    };
    let mut clean = cfg.clone();
    clean.snr_db = None;
    let mut x = housing_accel(&clean)?;
    let mut sigma = None;
    let mut baselines = Vec::with_capacity(BASELINE_RECORDS);
    for (k, bcfg) in baseline_configs(cfg).into_iter().enumerate() {
        let mut xb = housing_accel(&bcfg)?;
        if let Some(s) = snr {
            let sg = *sigma.get_or_insert_with(|| noise_sigma(&xb, s));
            add_white_noise(&mut xb, sg, &mut Rng::new(bcfg.seed));
        }
        let (b, st) = record(planner, "baseline", xb, &bcfg)?;
        baselines.push((format!("simulated baseline {}", k + 1), b, st));
    }
    if let Some(sg) = sigma {
        add_white_noise(&mut x, sg, &mut Rng::new(cfg.seed));
    }
    let (reference, seg) = baseline_reference(planner, &baselines, BASELINE_SEGMENTS)?;
    let (x, csetup) = record(planner, "housing_accel", x, cfg)?;
    gear_diagnosis(planner, &x, &csetup, &reference, Some(seg))
}

/// The housing record `x` of a run of `cfg` as a [`Signal`], with its setup (true gearbox,
/// constant speed).
fn record(
    planner: &mut Planner,
    name: &str,
    x: Vec<f64>,
    cfg: &SimulationConfig,
) -> Result<(Signal, super::pipeline::Setup)> {
    let s = Signal::named(name, x, cfg.fs, Unit::MetrePerSecondSquared)?;
    let st = setup(
        planner,
        &s,
        Some(&cfg.gearbox),
        Some(&Speed::Rpm(cfg.rpm)),
        None,
    )?;
    Ok((s, st))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearbox::preset;
    use crate::sim::Fault;

    #[test]
    fn the_baseline_is_the_healthy_machine_near_the_case_operating_point() {
        let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
        cfg.rpm = 1500.0;
        cfg.torque_nm = 30.0;
        cfg.duration_s = 1.5;
        cfg.snr_db = Some(10.0);
        cfg.faults = vec![Fault::Wear {
            member: "sun".into(),
            depth_m: 2e-4,
        }];
        let mut loads = Vec::new();
        for seed in 0..200u64 {
            cfg.seed = seed;
            let bs = baseline_configs(&cfg);
            assert_eq!(bs.len(), BASELINE_RECORDS);
            assert_ne!(bs[0].torque_nm, bs[1].torque_nm, "each record its own draw");
            let b = &bs[0];
            assert!(b.faults.is_empty() && b.snr_db.is_none());
            assert_eq!(b.gearbox, cfg.gearbox);
            assert!((b.duration_s - BASELINE_SEGMENTS as f64 * 1.5).abs() < 1e-12);
            assert!((b.torque_nm / 30.0 - 1.0).abs() <= BASELINE_LOAD);
            assert!((b.rpm / 1500.0 - 1.0).abs() <= BASELINE_SPEED);
            assert_ne!(b.seed, cfg.seed);
            let again = &baseline_configs(&cfg)[0];
            assert_eq!(
                (again.torque_nm, again.rpm, again.seed),
                (b.torque_nm, b.rpm, b.seed),
                "deterministic"
            );
            loads.push(b.torque_nm / 30.0 - 1.0);
        }
        // u uniform in [−1, 1]: the load offsets fill the ±5 % band (mean ≈ 0, extremes near
        // the edges), they are not one fixed offset.
        let mean = loads.iter().sum::<f64>() / loads.len() as f64;
        let max = loads.iter().copied().fold(f64::MIN, f64::max);
        let min = loads.iter().copied().fold(f64::MAX, f64::min);
        assert!(mean.abs() < 0.01, "{mean}");
        assert!(max > 0.045 && min < -0.045, "{min} … {max}");
    }
}
