//! [`envelope_spectrum`]: band-pass → Hilbert envelope → amplitude spectrum.

use serde::{Deserialize, Serialize};

use super::hilbert::magnitude_and_mean;
use crate::filter::{butter, sosfiltfilt, sosfiltfilt_into, BType, PadType, Sos};
use crate::signal::{check_finite, check_fs};
use crate::spectral::{
    amplitude_spectrum_offset_with, AmplitudeScaling, Planner, Spectrum, Window,
};
use crate::{Error, Result};

/// Parameters of [`envelope_spectrum`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `band` | `None` | demodulation band `(lo, hi)`, Hz; `None` = the raw signal | `0 ≤ lo < hi ≤ fs/2` |
/// | `order` | 4 | Butterworth order (a band-pass has `2·order` poles) | 1 … 32 |
/// | `window` | `Hann` | window of the envelope spectrum | any [`Window`] |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeParams {
    /// Demodulation band, Hz. `lo = 0` gives a low-pass, `hi = fs/2` a high-pass, both no
    /// filter.
    pub band: Option<(f64, f64)>,
    /// Butterworth order.
    pub order: usize,
    /// Window of the envelope spectrum.
    pub window: Window,
}

impl Default for EnvelopeParams {
    fn default() -> Self {
        EnvelopeParams {
            band: None,
            order: 4,
            window: Window::Hann,
        }
    }
}

/// The band-passed, zero-phase-filtered signal of [`envelope_spectrum`] (before the Hilbert
/// step): `x` itself when `band` is `None` or covers `[0, fs/2]`.
///
/// # Errors
/// As [`envelope_spectrum`].
pub fn band_limit(x: &[f64], fs: f64, params: &EnvelopeParams) -> Result<Vec<f64>> {
    check_fs(fs)?;
    check_finite("x", x)?;
    match design(fs, params)? {
        Some(sos) => sosfiltfilt(&sos, x),
        None => Ok(x.to_vec()),
    }
}

/// The Butterworth sections of `params.band` (`None` when there is no band or it covers
/// `[0, fs/2]`), after validating `order` and `band`.
pub(crate) fn design(fs: f64, params: &EnvelopeParams) -> Result<Option<Sos>> {
    if params.order == 0 || params.order > 32 {
        return Err(Error::invalid(
            "order",
            format!("must be between 1 and 32, got {}", params.order),
        ));
    }
    let Some((lo, hi)) = params.band else {
        return Ok(None);
    };
    let nyq = fs / 2.0;
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi && hi <= nyq) {
        return Err(Error::invalid(
            "band",
            format!("needs 0 ≤ lo < hi ≤ fs/2 = {nyq} Hz, got {lo}:{hi} Hz"),
        ));
    }
    Ok(Some(match (lo > 0.0, hi < nyq) {
        (true, true) => butter(params.order, &[lo, hi], BType::Bandpass, fs)?,
        (true, false) => butter(params.order, &[lo], BType::Highpass, fs)?,
        (false, true) => butter(params.order, &[hi], BType::Lowpass, fs)?,
        (false, false) => return Ok(None),
    }))
}

/// Envelope spectrum: the one-sided peak-amplitude spectrum of the mean-removed Hilbert
/// envelope of `x` after zero-phase Butterworth band-pass filtering.
///
/// ```text
/// y  = sosfiltfilt(butter(order, band, fs), x)       (|H|², zero phase)
/// e  = |hilbert(y)| − mean |hilbert(y)|
/// E  = amplitude_spectrum(e, fs, window, Peak)      (a line A cos 2πft in e reads A)
/// ```
///
/// A bearing fault repeating impacts at rate `f_d` that excite a resonance inside `band`
/// shows in `E` at `f_d` and its harmonics (Randall & Antoni, MSSP 25 (2011) 485–520, §3).
/// Bin spacing `fs/len(x)` Hz.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `fs`, `order` or `band` (outside `0 ≤ lo < hi ≤ fs/2`);
/// [`Error::TooShort`] from `sosfiltfilt` when `x` is not longer than its padding
/// (`3·(2·order + 1)` samples for a band-pass); [`Error::NonFinite`].
///
/// # Example
/// ```
/// use gearscope::envelope::{envelope_spectrum, EnvelopeParams};
/// use std::f64::consts::PI;
/// // A 2 kHz carrier amplitude-modulated at 50 Hz (depth 0.4): the envelope line at 50 Hz
/// // reads 0.4 (the band passes the carrier and both sidebands).
/// let fs = 10_000.0;
/// let x: Vec<f64> = (0..10_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1.0 + 0.4 * (2.0 * PI * 50.0 * t).cos()) * (2.0 * PI * 2000.0 * t).cos()
///     })
///     .collect();
/// let p = EnvelopeParams { band: Some((1500.0, 2500.0)), ..Default::default() };
/// let s = envelope_spectrum(&x, fs, &p).unwrap();
/// assert!((s.value_at(50.0).unwrap() - 0.4).abs() < 1e-3);
/// ```
pub fn envelope_spectrum(x: &[f64], fs: f64, params: &EnvelopeParams) -> Result<Spectrum> {
    envelope_spectrum_with(&mut Planner::new(), x, fs, params)
}

/// [`envelope_spectrum`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`envelope_spectrum`].
pub fn envelope_spectrum_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &EnvelopeParams,
) -> Result<Spectrum> {
    check_fs(fs)?;
    let sos = design(fs, params)?;
    crate::signal::check_finite("x", x)?;
    // Every intermediate record lives in the planner's work buffers (no fresh 32 MB
    // mappings per call at 2^22 samples); only the spectrum is allocated.
    let y = match &sos {
        Some(sos) => Some(sosfiltfilt_into(
            sos,
            x,
            PadType::Odd,
            None,
            planner.real_work(x.len()),
        )?),
        None => None,
    };
    // |a| and its mean; `|a| − mean` is formed inside the spectrum's windowing pass (the same
    // subtraction, one pass over the record fewer).
    let e = magnitude_and_mean(planner, y.as_deref().unwrap_or(x));
    if let Some(y) = y {
        planner.recycle_real(y);
    }
    let (a, mean) = e?;
    let s = amplitude_spectrum_offset_with(
        planner,
        &a,
        mean,
        fs,
        params.window,
        AmplitudeScaling::Peak,
    );
    planner.recycle_real(a);
    s
}
