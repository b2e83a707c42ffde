//! Speed and computed order tracking: tach processing, speed without a tach, shaft angle,
//! resampling to uniform angle, order spectrum and RPM–order map.
//!
//! ## Pipeline
//! ```text
//! tach channel ──process_tach──▶ PulseTrain ──.angle()──▶ ShaftAngle ─┐
//! vibration ──estimate_speed (known order)──▶ TachlessEstimate ──.angle()─┤
//!                                                                       ▼
//! vibration ───────────────────────────────resample_to_angle──▶ AngleSignal
//!                                            order_spectrum / rpm_order_map ◀┘
//! ```
//!
//! ## Conventions
//! * Time is seconds from the first sample of the signal; angles are in **revolutions** of
//!   the reference shaft (the shaft the tach is on, or the shaft whose order was tracked);
//!   another shaft's angle is [`ShaftAngle::scaled`] by its speed ratio from
//!   [`crate::gearbox::Kinematics`].
//! * Speeds are Hz (rev/s) in the library; [`SpeedProfile::rpm`] and the CLI give r/min.
//! * Order spectra are [`crate::spectral::Spectrum`]s whose `frequencies` are orders
//!   (cycles/rev) and whose `fs` is samples per revolution.
//!
//! ## For MATLAB / scipy users
//!
//! | MATLAB | gearscope | difference |
//! |---|---|---|
//! | `statelevels` | [`state_levels`] | histogram mode method only |
//! | `tachorpm` | [`process_tach`] | repairs missing/extra pulses, flags revolutions; local quadratic smoothing instead of a spline fit |
//! | `orderwaveform`/`ordertrack` | [`resample_to_angle`] + [`order_spectrum`] | computed order tracking (angle-domain resampling) |
//! | `rpmordermap` | [`rpm_order_map`] | windows of whole revolutions |
//! | `tfridge` | [`estimate_speed`] | harmonic-sum ridge, Viterbi continuity, phase refinement |
//!
//! scipy has no order-tracking functions; the usual scipy recipe (`np.interp` or
//! `interp1d(kind='linear')` at the times of uniform angle) is what
//! [`Interpolation::Linear`] reproduces, for comparison only.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `angle.rs` | [`ShaftAngle`]: θ(t) from pulses (PCHIP), a speed profile or a constant speed |
//! | `tach.rs` | [`state_levels`], [`process_tach`], [`repair_pulses`], [`PulseTrain`], [`SpeedProfile`] |
//! | `tachless.rs` | [`estimate_speed`], [`TachlessParams`], [`TachlessEstimate`] |
//! | `resample.rs` | [`AngleSignal`], [`resample_to_angle`], [`ResampleOptions`], [`Interpolation`] |
//! | `spectrum.rs` | [`order_spectrum`], [`rpm_order_map`], [`RpmOrderMap`] |

mod angle;
mod resample;
mod spectrum;
mod tach;
mod tachless;

pub use angle::ShaftAngle;
pub(crate) use resample::next_fast_len;
pub use resample::{
    resample_to_angle, resample_to_angle_with, AngleSignal, Interpolation, ResampleOptions,
};
pub(crate) use spectrum::{order_fft_len, order_spectrum_owned};
pub use spectrum::{
    order_spectrum, order_spectrum_with, rpm_order_map, OrderMapParams, RpmOrderMap,
};
pub use tach::{
    process_tach, repair_pulses, state_levels, Polarity, PulseTrain, RepairReason, Revolution,
    SpeedProfile, StateLevels, TachParams, MAX_INSERTED_FRACTION,
};
pub use tachless::{estimate_speed, TachlessEstimate, TachlessParams};

/// Slowest and fastest shaft speeds a tach may give, r/min: one revolution in 17 hours, and
/// 10⁶ r/min, beyond any gearbox shaft (turbochargers reach 3·10⁵). Outside, the tach's
/// pulses were read at a wrong sample rate or pulses-per-revolution, or the channel is not a
/// tach (measured before this bound: the xiao2020 fixture, 51.2 kHz, read with `fs` = 10⁻³,
/// gave a "mean 0.0 r/min" tach and was labelled healthy). The CLI's `--rpm` has the same
/// range.
pub const SHAFT_RPM_RANGE: (f64, f64) = (1e-3, 1e6);

/// Whether `rpm` (r/min) is a finite speed inside [`SHAFT_RPM_RANGE`].
///
/// ```
/// use gearscope::order::is_shaft_rpm;
/// assert!(is_shaft_rpm(1500.0) && is_shaft_rpm(1e-3) && is_shaft_rpm(1e6));
/// assert!(!is_shaft_rpm(2.9e-5) && !is_shaft_rpm(f64::NAN) && !is_shaft_rpm(f64::INFINITY));
/// ```
pub fn is_shaft_rpm(rpm: f64) -> bool {
    let (lo, hi) = SHAFT_RPM_RANGE;
    rpm.is_finite() && (lo..=hi).contains(&rpm)
}
