//! [`AngleSignal`]: samples uniformly spaced in the angle of a (tach) shaft.

use crate::units::Unit;

/// A signal sampled uniformly in the angle of the tach shaft.
///
/// Sample `i` is taken at shaft angle
///
/// ```text
/// θ_i = start_rev + i / samples_per_rev          (revolutions of the tach shaft)
/// ```
///
/// Produced by order tracking (resampling a time signal at uniform shaft angle); consumed by
/// the time-synchronous average ([`crate::tsa`]). Fields are public; consumers validate them
/// (`samples_per_rev ≥ 1`, finite `start_rev` and samples).
///
/// ```
/// use gearscope::order::AngleSignal;
/// use gearscope::Unit;
/// let x = AngleSignal { samples: vec![0.0; 512], samples_per_rev: 256, start_rev: 0.25, unit: Unit::G };
/// let last_rev = x.start_rev + (x.samples.len() - 1) as f64 / x.samples_per_rev as f64;
/// assert!((last_rev - 2.246_093_75).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSignal {
    /// The samples, in `unit`.
    pub samples: Vec<f64>,
    /// Samples per revolution of the tach shaft.
    pub samples_per_rev: usize,
    /// Tach-shaft angle of the first sample, revolutions.
    pub start_rev: f64,
    /// Physical unit of the samples.
    pub unit: Unit,
}
