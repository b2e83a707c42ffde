//! [`butter`]: digital Butterworth filters as second-order sections.

use std::f64::consts::PI;

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::sos::Sos;
use super::zpk::{zpk2sos, Zpk};
use crate::signal::check_fs;
use crate::{Error, Result};

/// Filter type (scipy `btype`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BType {
    /// Pass below `Wn[0]`.
    Lowpass,
    /// Pass above `Wn[0]`.
    Highpass,
    /// Pass between `Wn[0]` and `Wn[1]`.
    Bandpass,
    /// Stop between `Wn[0]` and `Wn[1]`.
    Bandstop,
}

/// Digital Butterworth filter of order `order` as second-order sections, as
/// `scipy.signal.butter(order, wn, btype, fs=fs, output='sos')`.
///
/// `wn` holds one edge (lowpass, highpass) or two (bandpass, bandstop), in Hz, each strictly
/// inside `(0, fs/2)`; band edges increasing. Band filters have order `2·order`
/// (`order` sections). Steps, as scipy 1.17 `iirfilter`:
///
/// ```text
/// analog prototype (buttap):  p_m = −exp(jπ m/(2N)),  m = −N+1, −N+3, …, N−1;  no zeros; k = 1
/// prewarp:                    ω = 4 tan(π Wn / fs)            (bilinear with fs_design = 2)
/// lowpass  → p·ω                         highpass → ω/p (+ N zeros at 0)
/// bandpass → ω0 = √(ω1ω2), B = ω2 − ω1:  s = (p B/2) ± √((p B/2)² − ω0²)
/// bandstop → s = (B/2)/p ± √(((B/2)/p)² − ω0²), zeros at ±jω0
/// bilinear:                   z = (4 + s)/(4 − s),  excess zeros at −1
/// sections:                   zpk2sos(pairing='nearest'): the pole closest to the unit
///                             circle goes last, each pole pair takes its nearest zeros
/// ```
///
/// The magnitude response is `1/√(1 + (tan(πf/fs)/tan(πWn/fs))^{2N})` for the lowpass
/// (−3.01 dB at each edge for every type).
///
/// Reference: scipy.signal.butter (scipy 1.17); tested against scipy 1.17.1 coefficients at
/// 1e-9 (fixtures/scipy/butter_*.csv).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `order` (0 or above 64), `Wn` (wrong count, outside
/// `(0, fs/2)`, not increasing) or `fs`.
///
/// # Example
/// ```
/// use gearscope::filter::{butter, BType};
/// let fs = 1000.0;
/// let sos = butter(4, &[100.0], BType::Lowpass, fs).unwrap();
/// assert_eq!(sos.n_sections(), 2);
/// let g = |f: f64| sos.frequency_response(f, fs).norm();
/// assert!((g(0.0) - 1.0).abs() < 1e-12);
/// assert!((g(100.0) - 0.5f64.sqrt()).abs() < 1e-12);
/// let bp = butter(2, &[50.0, 150.0], BType::Bandpass, fs).unwrap();
/// assert_eq!(bp.n_sections(), 2);
/// assert!((bp.frequency_response(150.0, fs).norm() - 0.5f64.sqrt()).abs() < 1e-12);
/// assert!(butter(4, &[600.0], BType::Lowpass, fs).is_err());
/// ```
pub fn butter(order: usize, wn: &[f64], btype: BType, fs: f64) -> Result<Sos> {
    check_fs(fs)?;
    if order == 0 || order > 64 {
        return Err(Error::invalid(
            "order",
            format!("must be between 1 and 64, got {order}"),
        ));
    }
    let band = matches!(btype, BType::Bandpass | BType::Bandstop);
    let want = if band { 2 } else { 1 };
    if wn.len() != want {
        return Err(Error::invalid(
            "Wn",
            format!(
                "{btype:?} needs {want} critical frequenc{}, got {}",
                if want == 1 { "y" } else { "ies" },
                wn.len()
            ),
        ));
    }
    let nyq = fs / 2.0;
    for &w in wn {
        if !(w.is_finite() && w > 0.0 && w < nyq) {
            return Err(Error::invalid(
                "Wn",
                format!("critical frequencies must satisfy 0 < Wn < fs/2 = {nyq} Hz, got {w} Hz"),
            ));
        }
    }
    if band && wn[0] >= wn[1] {
        return Err(Error::invalid(
            "Wn",
            format!(
                "band edges must be increasing, got {} ≥ {} Hz",
                wn[0], wn[1]
            ),
        ));
    }
    // scipy: Wn = 2·Wn/fs, fs_design = 2, warped = 2·fs_design·tan(π Wn / fs_design).
    let warped: Vec<f64> = wn
        .iter()
        .map(|&w| 4.0 * (PI * (2.0 * w / fs) / 2.0).tan())
        .collect();
    let n = order as i64;
    let proto = Zpk {
        z: Vec::new(),
        p: (0..order as i64)
            .map(|i| {
                let m = (-n + 1 + 2 * i) as f64;
                -Complex::new(0.0, PI * m / (2.0 * n as f64)).exp()
            })
            .collect(),
        k: 1.0,
    };
    let analog = match btype {
        BType::Lowpass => proto.lp2lp(warped[0]),
        BType::Highpass => proto.lp2hp(warped[0]),
        BType::Bandpass => proto.lp2bp((warped[0] * warped[1]).sqrt(), warped[1] - warped[0]),
        BType::Bandstop => proto.lp2bs((warped[0] * warped[1]).sqrt(), warped[1] - warped[0]),
    };
    let digital = analog.bilinear(2.0);
    let sections = zpk2sos(&digital).ok_or_else(|| Error::Numerical {
        what: "butter".into(),
        reason: "zeros/poles do not form conjugate pairs".into(),
    })?;
    Sos::new(sections)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn magnitude_matches_closed_form_lowpass() {
        // |H| = 1/√(1 + (tan(πf/fs)/tan(πWn/fs))^{2N}) for the bilinear Butterworth lowpass.
        let (fs, wn) = (2000.0, 300.0);
        for order in 1..=9 {
            let s = butter(order, &[wn], BType::Lowpass, fs).unwrap();
            assert_eq!(s.n_sections(), order.div_ceil(2));
            for f in [0.0, 50.0, 299.0, 300.0, 420.0, 900.0] {
                let r = ((PI * f / fs).tan() / (PI * wn / fs).tan()).powi(2 * order as i32);
                let want = 1.0 / (1.0 + r).sqrt();
                let got = s.frequency_response(f, fs).norm();
                assert!(
                    (got - want).abs() < 1e-10,
                    "N={order} f={f}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        let e = |r: Result<Sos>| match r {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(e(butter(0, &[10.0], BType::Lowpass, 100.0)), "order");
        assert_eq!(e(butter(2, &[50.0], BType::Lowpass, 100.0)), "Wn");
        assert_eq!(e(butter(2, &[0.0], BType::Highpass, 100.0)), "Wn");
        assert_eq!(e(butter(2, &[10.0], BType::Bandpass, 100.0)), "Wn");
        assert_eq!(e(butter(2, &[20.0, 10.0], BType::Bandstop, 100.0)), "Wn");
        assert_eq!(e(butter(2, &[f64::NAN], BType::Lowpass, 100.0)), "Wn");
        assert_eq!(e(butter(2, &[10.0], BType::Lowpass, -1.0)), "fs");
    }
}
