//! Physical units of a signal and accelerometer sensitivity conversion.
//!
//! A [`Unit`] names what the samples of a [`crate::Signal`] measure. Conversion between
//! acceleration units uses standard gravity g₀ = 9.80665 m/s² (CGPM 1901, exact by
//! definition). A [`Sensitivity`] such as `100.2mV/g` (the DDS rig's accelerometer,
//! DIGEST §2) turns a voltage record into acceleration.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Standard gravity in m/s² (exact, CGPM 1901).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The physical unit of a signal's samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Unit {
    /// Acceleration, m/s².
    MetrePerSecondSquared,
    /// Acceleration in multiples of standard gravity (1 g = 9.80665 m/s²).
    G,
    /// Velocity, m/s.
    MetrePerSecond,
    /// Velocity, mm/s (the usual unit of ISO 10816 / 20816 severity).
    MillimetrePerSecond,
    /// Displacement, µm.
    Micrometre,
    /// Voltage, V (a raw sensor output).
    Volt,
    /// Voltage, mV.
    Millivolt,
    /// Force, N.
    Newton,
    /// Not stated by the source (e.g. a CSV without metadata).
    Unknown,
}

impl Unit {
    /// The symbol used in output and accepted by [`Unit::from_str`].
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::MetrePerSecondSquared => "m/s^2",
            Unit::G => "g",
            Unit::MetrePerSecond => "m/s",
            Unit::MillimetrePerSecond => "mm/s",
            Unit::Micrometre => "um",
            Unit::Volt => "V",
            Unit::Millivolt => "mV",
            Unit::Newton => "N",
            Unit::Unknown => "unknown",
        }
    }

    /// The factor that converts a value in `self` to the SI base of its quantity
    /// (m/s² for acceleration, m/s for velocity, m for displacement, V for voltage, N for
    /// force). `None` for [`Unit::Unknown`].
    ///
    /// ```
    /// use gearscope::Unit;
    /// assert!((Unit::G.to_si_factor().unwrap() - 9.80665).abs() < 1e-12);
    /// ```
    pub fn to_si_factor(self) -> Option<f64> {
        Some(match self {
            Unit::MetrePerSecondSquared | Unit::MetrePerSecond | Unit::Volt | Unit::Newton => 1.0,
            Unit::G => STANDARD_GRAVITY,
            Unit::MillimetrePerSecond => 1e-3,
            Unit::Micrometre => 1e-6,
            Unit::Millivolt => 1e-3,
            Unit::Unknown => return None,
        })
    }

    /// The quantity measured, used to refuse conversions between different quantities.
    fn quantity(self) -> Option<&'static str> {
        Some(match self {
            Unit::MetrePerSecondSquared | Unit::G => "acceleration",
            Unit::MetrePerSecond | Unit::MillimetrePerSecond => "velocity",
            Unit::Micrometre => "displacement",
            Unit::Volt | Unit::Millivolt => "voltage",
            Unit::Newton => "force",
            Unit::Unknown => return None,
        })
    }

    /// Factor `f` such that `value_in_self * f = value_in_target`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when the units measure different quantities or either is
    /// unknown.
    pub fn factor_to(self, target: Unit) -> Result<f64> {
        match (self.quantity(), target.quantity()) {
            (Some(a), Some(b)) if a == b => {
                Ok(self.to_si_factor().unwrap_or(1.0) / target.to_si_factor().unwrap_or(1.0))
            }
            _ => Err(Error::invalid(
                "unit",
                format!("cannot convert {} to {}", self.symbol(), target.symbol()),
            )),
        }
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

impl FromStr for Unit {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim();
        Ok(match t {
            "m/s^2" | "m/s2" | "m/s²" | "m s^-2" | "ms-2" => Unit::MetrePerSecondSquared,
            "g" | "G" => Unit::G,
            "m/s" => Unit::MetrePerSecond,
            "mm/s" => Unit::MillimetrePerSecond,
            "um" | "µm" | "μm" | "micron" => Unit::Micrometre,
            "V" | "v" => Unit::Volt,
            "mV" | "mv" => Unit::Millivolt,
            "N" => Unit::Newton,
            "unknown" | "" | "1" => Unit::Unknown,
            _ => {
                return Err(Error::Unknown {
                    kind: "unit".into(),
                    name: t.into(),
                    known: "m/s^2, g, m/s, mm/s, um, V, mV, N, unknown".into(),
                })
            }
        })
    }
}

/// An accelerometer's sensitivity: output voltage per unit of acceleration.
///
/// Parsed from strings like `100.2mV/g`, `10.2 mV/(m/s^2)` or `0.1V/g`. Applying it to a
/// voltage signal gives acceleration in m/s²:
///
/// ```text
/// a [m/s²] = v [V] / S [V/(m/s²)],   S [V/(m/s²)] = S [V/g] / 9.80665
/// ```
///
/// ```
/// use gearscope::Sensitivity;
/// let s: Sensitivity = "100.2mV/g".parse().unwrap();
/// // 100.2 mV read from the sensor is exactly 1 g:
/// assert!((s.volts_to_si(0.1002) - 9.80665).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivity {
    volts_per_si: f64,
    measured: Unit,
}

impl Sensitivity {
    /// A sensitivity of `volts_per_unit` volts per one `unit` (e.g. 0.1002 V per [`Unit::G`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `volts_per_unit` is finite and > 0 and `unit` is a
    /// known non-voltage unit.
    pub fn new(volts_per_unit: f64, unit: Unit) -> Result<Self> {
        if !(volts_per_unit.is_finite() && volts_per_unit > 0.0) {
            return Err(Error::invalid(
                "sensitivity",
                format!("must be finite and > 0, got {volts_per_unit}"),
            ));
        }
        let f = match (unit.to_si_factor(), unit.quantity()) {
            (Some(f), Some(q)) if q != "voltage" => f,
            _ => {
                return Err(Error::invalid(
                    "sensitivity",
                    format!("the denominator must be a physical unit, not {unit}"),
                ))
            }
        };
        Ok(Sensitivity {
            volts_per_si: volts_per_unit / f,
            measured: unit,
        })
    }

    /// The SI unit of the converted signal (m/s² for an accelerometer).
    pub fn output_unit(&self) -> Unit {
        match self.measured.quantity() {
            Some("acceleration") => Unit::MetrePerSecondSquared,
            Some("velocity") => Unit::MetrePerSecond,
            Some("force") => Unit::Newton,
            _ => self.measured,
        }
    }

    /// Converts one voltage sample (V) to the SI unit of [`Sensitivity::output_unit`].
    pub fn volts_to_si(&self, v: f64) -> f64 {
        v / self.volts_per_si
    }
}

impl FromStr for Sensitivity {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let bad =
            |why: &str| Error::invalid("sensitivity", format!("`{s}`: {why} (e.g. 100.2mV/g)"));
        let (num, den) = s
            .split_once('/')
            .ok_or_else(|| bad("expected VALUE[mV|V]/UNIT"))?;
        let num = num.trim();
        let (value, scale) = if let Some(v) = num.strip_suffix("mV") {
            (v, 1e-3)
        } else if let Some(v) = num.strip_suffix('V') {
            (v, 1.0)
        } else {
            return Err(bad("the numerator needs a unit, mV or V"));
        };
        let value: f64 = value.trim().parse().map_err(|_| bad("not a number"))?;
        let den = den.trim().trim_start_matches('(').trim_end_matches(')');
        let unit: Unit = den.parse().map_err(|_| bad("unknown denominator unit"))?;
        Sensitivity::new(value * scale, unit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_to_si_is_standard_gravity() {
        assert_eq!(
            Unit::G.factor_to(Unit::MetrePerSecondSquared).unwrap(),
            9.80665
        );
        assert_eq!(
            Unit::MillimetrePerSecond
                .factor_to(Unit::MetrePerSecond)
                .unwrap(),
            1e-3
        );
        assert!(Unit::G.factor_to(Unit::Volt).is_err());
    }

    #[test]
    fn sensitivity_parses_variants() {
        let a: Sensitivity = "100.2mV/g".parse().unwrap();
        let b: Sensitivity = "0.1002 V/g".parse().unwrap();
        assert!((a.volts_to_si(1.0) - b.volts_to_si(1.0)).abs() < 1e-12);
        // 10.2 mV/(m/s²): 1 V is 98.039… m/s².
        let c: Sensitivity = "10.2mV/(m/s^2)".parse().unwrap();
        assert!((c.volts_to_si(1.0) - 1.0 / 0.0102).abs() < 1e-9);
        assert_eq!(c.output_unit(), Unit::MetrePerSecondSquared);
        for bad in [
            "",
            "100",
            "100mV",
            "abcmV/g",
            "-1mV/g",
            "1mV/V",
            "1mV/furlong",
        ] {
            assert!(bad.parse::<Sensitivity>().is_err(), "{bad}");
        }
    }
}
