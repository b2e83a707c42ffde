//! Preprocessing before identification: trend removal and decimation with an anti-alias FIR.
//!
//! The crate has no filter module yet, so [`decimate`] carries its own anti-alias filter: the
//! one `scipy.signal.decimate(x, q, ftype='fir')` uses (a Hamming-windowed sinc of length
//! 20q + 1, cut-off at the new Nyquist frequency, unit DC gain), applied zero-phase (centred,
//! zeros outside the record) and sampled every q-th sample — bit-for-bit the same definition,
//! checked against scipy 1.17.1 in `tests/sysid.rs`. A linear-phase FIR is simple and correct:
//! it delays nothing, so input–output delays `nk` survive decimation.

use crate::spectral::{detrend, Detrend, Window};
use crate::{Error, Result};

/// Anti-alias FIR of [`decimate`]: `scipy.signal.firwin(20q + 1, 1/q, window='hamming')`.
///
/// ```text
/// m = j − 10q,  h̃[j] = w_hamming[j] · sinc(m/q) / q,   h = h̃ / Σ h̃      (j = 0 … 20q)
/// ```
fn antialias_fir(q: usize) -> Vec<f64> {
    let half = 10 * q;
    let w = Window::Hamming.coefficients_symmetric(2 * half + 1);
    let c = 1.0 / q as f64;
    let mut h: Vec<f64> = w
        .iter()
        .enumerate()
        .map(|(j, wj)| {
            let m = j as f64 - half as f64;
            let x = std::f64::consts::PI * c * m;
            let sinc = if m == 0.0 { 1.0 } else { x.sin() / x };
            wj * c * sinc
        })
        .collect();
    let s: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v /= s);
    h
}

/// Decimates `x` by the integer factor `q` after a zero-phase anti-alias FIR, as
/// `scipy.signal.decimate(x, q, ftype='fir')` (default `n`, `zero_phase=True`).
///
/// ```text
/// y[k] = Σ_{j=0}^{20q} h[j] · x[kq + 10q − j]      (x = 0 outside 0 … N−1),  k = 0 … ⌈N/q⌉ − 1
/// ```
///
/// with `h` the Hamming-windowed sinc above (pass band to ≈ 0.8·fs/(2q), stop band from
/// fs/(2q), ≈ 53 dB attenuation). `q = 1` returns a copy.
///
/// # Errors
/// [`Error::InvalidParameter`] (`decimation`) if `q = 0` or `q` leaves fewer than 2 samples
/// (q > N/2); [`Error::NonFinite`] for NaN/∞.
///
/// # Example
/// ```
/// use gearscope::sysid::decimate;
/// // A slow sine survives decimation by 4 unchanged (in the middle of the record).
/// let x: Vec<f64> = (0..400).map(|i| (0.01 * i as f64).sin()).collect();
/// let y = decimate(&x, 4).unwrap();
/// assert_eq!(y.len(), 100);
/// assert!((y[50] - (0.01 * 200.0f64).sin()).abs() < 1e-3);
/// ```
pub fn decimate(x: &[f64], q: usize) -> Result<Vec<f64>> {
    if q == 0 {
        return Err(Error::invalid("decimation", "factor must be ≥ 1"));
    }
    crate::signal::check_finite("x", x)?;
    if q == 1 || x.is_empty() {
        return Ok(x.to_vec());
    }
    if q > x.len() / 2 {
        // (its anti-alias filter has 20q + 1 taps: q = 10⁹ asked for 160 GB)
        return Err(Error::invalid(
            "decimation",
            format!(
                "factor {q} leaves fewer than 2 of the record's {} samples",
                x.len()
            ),
        ));
    }
    let h = antialias_fir(q);
    let half = 10 * q;
    let n = x.len();
    let n_out = n.div_ceil(q);
    let out = (0..n_out)
        .map(|k| {
            let c = k * q + half; // y[k] = Σ_j h[j] x[c − j]
            let j_lo = c.saturating_sub(n - 1);
            let j_hi = (2 * half).min(c);
            (j_lo..=j_hi).map(|j| h[j] * x[c - j]).sum()
        })
        .collect();
    Ok(out)
}

/// Trend removal then decimation, as applied by [`super::fit`] to every input and the output.
///
/// # Errors
/// As [`decimate`].
pub(crate) fn preprocess(x: &[f64], trend: Detrend, q: usize) -> Result<Vec<f64>> {
    let d = if trend == Detrend::None {
        x.to_vec()
    } else {
        detrend(x, trend)
    };
    decimate(&d, q)
}
