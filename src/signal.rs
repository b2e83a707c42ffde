//! [`Signal`]: uniformly sampled data with its sample rate and physical unit — the shared
//! vocabulary of every analysis in gearscope.

use crate::units::{Sensitivity, Unit};
use crate::{Error, Result};

/// A uniformly sampled, single-channel, finite-valued signal.
///
/// Invariants, checked by every constructor: `fs` is finite and > 0 (Hz) and every sample is
/// finite. A `Signal` may be empty; analyses that need a minimum length call
/// [`Signal::require_len`].
///
/// ```
/// use gearscope::{Signal, Unit};
/// let s = Signal::new(vec![0.0, 1.0, 0.0, -1.0], 4.0, Unit::G).unwrap();
/// assert_eq!(s.len(), 4);
/// assert!((s.duration() - 1.0).abs() < 1e-12);
/// let si = s.to_unit(Unit::MetrePerSecondSquared).unwrap();
/// assert!((si.samples()[1] - 9.80665).abs() < 1e-12);
/// assert!(Signal::new(vec![f64::NAN], 1.0, Unit::G).is_err());
/// assert!(Signal::new(vec![1.0], 0.0, Unit::G).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    samples: Vec<f64>,
    fs: f64,
    unit: Unit,
    name: String,
}

/// Checks that a sample rate is finite and strictly positive.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `fs`.
pub fn check_fs(fs: f64) -> Result<()> {
    if fs.is_finite() && fs > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "fs",
            format!("sample rate must be finite and > 0 Hz, got {fs}"),
        ))
    }
}

/// Checks that every sample is finite.
///
/// A branch-free, vectorisable scan first (`v − v` is 0 for every finite `v` and NaN
/// otherwise, summed in 8 independent lanes); the scan for the index runs only when a
/// non-finite sample exists.
///
/// # Errors
/// [`Error::NonFinite`] with the index of the first NaN or infinite sample.
#[allow(clippy::eq_op)] // `v − v` is the point: 0 for finite v, NaN for NaN/Inf
pub fn check_finite(channel: &str, samples: &[f64]) -> Result<()> {
    let mut acc = [0.0f64; 8];
    let chunks = samples.chunks_exact(8);
    let tail = chunks.remainder();
    for c in chunks {
        for (a, &v) in acc.iter_mut().zip(c) {
            *a += v - v;
        }
    }
    let t = tail.iter().fold(0.0, |t, &v| t + (v - v));
    if t == 0.0 && acc.iter().all(|&a| a == 0.0) {
        return Ok(());
    }
    match samples.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            channel: channel.to_string(),
            index,
            value: samples[index],
        }),
    }
}

impl Signal {
    /// A signal named `"signal"`. `fs` in Hz.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad `fs`; [`Error::NonFinite`] for a NaN/Inf sample.
    pub fn new(samples: Vec<f64>, fs: f64, unit: Unit) -> Result<Self> {
        Self::named("signal", samples, fs, unit)
    }

    /// A signal with a channel name (used in error messages and output).
    ///
    /// # Errors
    /// As [`Signal::new`].
    pub fn named(name: impl Into<String>, samples: Vec<f64>, fs: f64, unit: Unit) -> Result<Self> {
        let name = name.into();
        check_fs(fs)?;
        check_finite(&name, &samples)?;
        Ok(Signal {
            samples,
            fs,
            unit,
            name,
        })
    }

    /// The samples.
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// Consumes the signal, returning its samples.
    pub fn into_samples(self) -> Vec<f64> {
        self.samples
    }

    /// Sample rate, Hz.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// Physical unit of the samples.
    pub fn unit(&self) -> Unit {
        self.unit
    }

    /// Channel name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Duration `len / fs`, seconds.
    pub fn duration(&self) -> f64 {
        self.samples.len() as f64 / self.fs
    }

    /// Returns `Ok(())` when the signal has at least `needed` samples.
    ///
    /// # Errors
    /// [`Error::TooShort`] naming `analysis`.
    pub fn require_len(&self, needed: usize, analysis: &str) -> Result<()> {
        if self.samples.len() >= needed {
            Ok(())
        } else {
            Err(Error::TooShort {
                analysis: analysis.to_string(),
                needed,
                got: self.samples.len(),
            })
        }
    }

    /// The same signal expressed in `target` (e.g. g → m/s²).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the units measure different quantities.
    pub fn to_unit(&self, target: Unit) -> Result<Signal> {
        let f = self.unit.factor_to(target)?;
        Ok(Signal {
            samples: self.samples.iter().map(|v| v * f).collect(),
            fs: self.fs,
            unit: target,
            name: self.name.clone(),
        })
    }

    /// Applies a sensor sensitivity to a voltage signal, giving SI units (m/s² for an
    /// accelerometer). A signal of [`Unit::Unknown`] is taken to be in volts.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the signal is in a non-voltage unit.
    pub fn apply_sensitivity(&self, s: &Sensitivity) -> Result<Signal> {
        let to_volts = match self.unit {
            Unit::Volt | Unit::Unknown => 1.0,
            Unit::Millivolt => 1e-3,
            u => {
                return Err(Error::invalid(
                    "sensitivity",
                    format!("channel `{}` is already in {u}, not volts", self.name),
                ))
            }
        };
        Ok(Signal {
            samples: self
                .samples
                .iter()
                .map(|v| s.volts_to_si(v * to_volts))
                .collect(),
            fs: self.fs,
            unit: s.output_unit(),
            name: self.name.clone(),
        })
    }

    /// Root-mean-square value, in the signal's unit. 0 for an empty signal.
    pub fn rms(&self) -> f64 {
        if self.samples.is_empty() {
            return 0.0;
        }
        (self.samples.iter().map(|v| v * v).sum::<f64>() / self.samples.len() as f64).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_fs_and_reports_nan_index() {
        for fs in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                Signal::new(vec![], fs, Unit::G),
                Err(Error::InvalidParameter { .. })
            ));
        }
        match Signal::new(vec![0.0, 1.0, f64::INFINITY], 1.0, Unit::G) {
            Err(Error::NonFinite { index, .. }) => assert_eq!(index, 2),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn sensitivity_turns_volts_into_acceleration() {
        let s: Sensitivity = "100.2mV/g".parse().unwrap();
        let v = Signal::new(vec![0.1002, -0.2004], 10.0, Unit::Volt).unwrap();
        let a = v.apply_sensitivity(&s).unwrap();
        assert_eq!(a.unit(), Unit::MetrePerSecondSquared);
        assert!((a.samples()[0] - 9.80665).abs() < 1e-12);
        assert!((a.samples()[1] + 2.0 * 9.80665).abs() < 1e-12);
        let g = Signal::new(vec![1.0], 10.0, Unit::G).unwrap();
        assert!(g.apply_sensitivity(&s).is_err());
    }

    #[test]
    fn too_short_names_the_analysis() {
        let s = Signal::new(vec![0.0; 10], 1.0, Unit::G).unwrap();
        assert!(s.require_len(10, "welch").is_ok());
        let e = s.require_len(11, "welch").unwrap_err().to_string();
        assert!(
            e.contains("welch") && e.contains("11") && e.contains("10"),
            "{e}"
        );
    }
}
