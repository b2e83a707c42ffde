//! [`sosfiltfilt`]: zero-phase forward–backward filtering with edge padding, as
//! `scipy.signal.sosfiltfilt`.

use serde::{Deserialize, Serialize};

use super::sos::Sos;
use super::sosfilt::{cascade_parts, sosfilt_zi};
use crate::{Error, Result};

/// Edge extension before forward–backward filtering (scipy `padtype`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PadType {
    /// Point reflection about the end sample: `2 x[0] − x[k]` (scipy default `'odd'`).
    #[default]
    Odd,
    /// Mirror reflection: `x[k]` (`'even'`).
    Even,
    /// Repeat the end sample (`'constant'`).
    Constant,
    /// No padding (`padtype=None`).
    None,
}

/// Zero-phase filtering with scipy's defaults (`padtype='odd'`, `padlen = 3·ntaps`), as
/// `scipy.signal.sosfiltfilt(sos, x)`.
///
/// ```text
/// ntaps  = 2·n_sections + 1 − min(#{b2 = 0}, #{a2 = 0})
/// padlen = 3·ntaps;  needs len(x) > padlen
/// e      = x extended by padlen samples each side (odd: 2x[0] − x[padlen…1], …)
/// zi     = sosfilt_zi(sos)
/// y      = sosfilt(e, zi · e[0]);   y = reverse(sosfilt(reverse(y), zi · y[last]))
/// result = y[padlen … padlen + len(x)]
/// ```
///
/// The magnitude response is `|H(f)|²` and the phase zero. Cost: `2·(len + 2·padlen)` sample
/// steps per section; the padding is kept in two short buffers beside the output (the padded
/// signal is never assembled).
///
/// Reference: scipy.signal.sosfiltfilt (scipy 1.17); Gustafsson-free "pad" method. Tested
/// against scipy 1.17.1 at 1e-9 (fixtures/scipy/sosfiltfilt_*.csv).
///
/// # Errors
/// [`Error::TooShort`] (analysis `sosfiltfilt`) unless `len(x) > padlen`;
/// [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// ```
/// use gearscope::filter::{butter, sosfiltfilt, BType};
/// use std::f64::consts::PI;
/// let fs = 1000.0;
/// let sos = butter(4, &[50.0, 150.0], BType::Bandpass, fs).unwrap();
/// let x: Vec<f64> = (0..2000).map(|i| (2.0 * PI * 100.0 * i as f64 / fs).sin()).collect();
/// let y = sosfiltfilt(&sos, &x).unwrap();
/// // Zero phase and |H(100 Hz)|² ≈ 1: the in-band tone passes unchanged in the middle.
/// let g = sos.frequency_response(100.0, fs).norm_sqr();
/// assert!(y[500..1500].iter().zip(&x[500..1500]).all(|(a, b)| (a - g * b).abs() < 1e-6));
/// assert!(sosfiltfilt(&sos, &x[..20]).is_err()); // shorter than padlen = 27
/// ```
pub fn sosfiltfilt(sos: &Sos, x: &[f64]) -> Result<Vec<f64>> {
    sosfiltfilt_with(sos, x, PadType::Odd, None)
}

/// The default `padlen` of [`sosfiltfilt`] for `sos`: `3 · ntaps`.
pub(crate) fn default_padlen(sos: &Sos) -> usize {
    let s = sos.sections();
    let zb = s.iter().filter(|c| c[2] == 0.0).count();
    let za = s.iter().filter(|c| c[5] == 0.0).count();
    3 * (2 * s.len() + 1 - zb.min(za))
}

/// [`sosfiltfilt`] with an explicit `padtype` and `padlen` (`None` = scipy's default
/// `3·ntaps`; ignored for [`PadType::None`]).
///
/// # Errors
/// As [`sosfiltfilt`]: [`Error::TooShort`] unless `len(x) > padlen` (any `padtype` but
/// `None`, which needs one sample); [`Error::NonFinite`].
pub fn sosfiltfilt_with(
    sos: &Sos,
    x: &[f64],
    padtype: PadType,
    padlen: Option<usize>,
) -> Result<Vec<f64>> {
    sosfiltfilt_into(sos, x, padtype, padlen, Vec::new())
}

/// [`sosfiltfilt_with`] writing into `out` (cleared first; its allocation is reused, so a
/// caller that keeps work buffers avoids mapping fresh pages for every record).
pub(crate) fn sosfiltfilt_into(
    sos: &Sos,
    x: &[f64],
    padtype: PadType,
    padlen: Option<usize>,
    mut out: Vec<f64>,
) -> Result<Vec<f64>> {
    crate::signal::check_finite("x", x)?;
    let edge = match padtype {
        PadType::None => 0,
        _ => padlen.unwrap_or_else(|| default_padlen(sos)),
    };
    let needed = if padtype == PadType::None {
        1
    } else {
        edge + 1
    };
    if x.len() < needed {
        return Err(Error::TooShort {
            analysis: "sosfiltfilt".into(),
            needed,
            got: x.len(),
        });
    }
    let n = x.len();
    // The padded signal as three parts (left pad, x, right pad), filtered without being
    // concatenated: the returned buffer is the middle part itself.
    let (first, last) = (x[0], x[n - 1]);
    let (mut left, mut right): (Vec<f64>, Vec<f64>) = match padtype {
        PadType::Odd => (
            (1..=edge).rev().map(|k| 2.0 * first - x[k]).collect(),
            (1..=edge).map(|k| 2.0 * last - x[n - 1 - k]).collect(),
        ),
        PadType::Even => (
            (1..=edge).rev().map(|k| x[k]).collect(),
            (1..=edge).map(|k| x[n - 1 - k]).collect(),
        ),
        PadType::Constant => (vec![first; edge], vec![last; edge]),
        PadType::None => (Vec::new(), Vec::new()),
    };
    out.clear();
    out.extend_from_slice(x);
    let mut e = out;
    let zi = sosfilt_zi(sos);
    let scaled = |c: f64| -> Vec<[f64; 2]> { zi.iter().map(|z| [z[0] * c, z[1] * c]).collect() };
    let mut z = scaled(left.first().copied().unwrap_or(first));
    cascade_parts(
        sos.sections(),
        &mut [&mut left, &mut e, &mut right],
        &mut z,
        false,
    );
    let mut z = scaled(right.last().copied().unwrap_or(e[n - 1]));
    cascade_parts(
        sos.sections(),
        &mut [&mut left, &mut e, &mut right],
        &mut z,
        true,
    );
    Ok(e)
}
