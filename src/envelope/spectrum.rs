//! [`envelope_spectrum`]: band-pass → Hilbert envelope → amplitude spectrum.

use serde::{Deserialize, Serialize};

use super::baseband::BandFilter;
use super::hilbert::envelope_with;
use crate::filter::{butter, sosfiltfilt, sosfiltfilt_into, BType, PadType, PowerGain, Sos};
use crate::signal::{check_finite, check_fs};
use crate::spectral::{
    amplitude_spectrum_offset_with, amplitude_spectrum_with, check_finite_fast, AmplitudeScaling,
    Complex, Planner, Spectrum, Window,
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
    check_finite_fast("x", x)?;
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
    let e = envelope_with(planner, y.as_deref().unwrap_or(x));
    if let Some(y) = y {
        planner.recycle_real(y);
    }
    let e = e?;
    let s = amplitude_spectrum_with(planner, &e, fs, params.window, AmplitudeScaling::Peak);
    planner.recycle_real(e);
    s
}

/// [`envelope_spectrum_with`] with the zero-phase band-pass applied where `filter` says:
/// [`BandFilter::Time`] is exactly [`envelope_spectrum_with`] (scipy's `sosfiltfilt` with
/// odd-padded edges); [`BandFilter::Frequency`] multiplies the record's DFT bins by the
/// forward–backward response `|H(f_k)|²` (zero phase, circular edges) inside the Hilbert
/// transform, with no time-domain filter:
///
/// ```text
/// X = RFFT(x),  a = IFFT(c_k·|H(k·fs/N)|²·X[k] for 0 ≤ k ≤ N/2, 0 above)   (c_k = 2, 1 at DC/Nyquist)
/// e = |a| − mean |a|,   E = amplitude_spectrum(e, fs, window, Peak)        (full band, N/2 + 1 bins)
/// ```
///
/// `a` is the analytic signal of the circularly band-passed record, so the two modes differ
/// only where the filter's edge transients live (a few hundred samples at each end for a
/// 4th-order band-pass; see [`envelope_spectrum_to_using`](super::envelope_spectrum_to_using)):
/// with a Hann window the envelope spectra agree to ~1e-6 of their peak above bin 1 (edge
/// samples carry a weight ≈ (πn/N)²), and the DC and first bin move by the change in the
/// envelope mean (tests/envelope.rs). The Frequency
/// mode costs three transforms of `N` (a real forward, a complex inverse, the spectrum's real
/// forward) and no IIR pass; single-threaded.
///
/// # Errors
/// As [`envelope_spectrum`]; [`Error::TooShort`] for empty `x` (the Frequency mode needs
/// only one sample).
///
/// # Example
/// ```
/// use gearscope::envelope::{envelope_spectrum_using, BandFilter, EnvelopeParams};
/// use gearscope::spectral::Planner;
/// use std::f64::consts::PI;
/// // 2 kHz carrier, 40 % AM at 50 Hz: both modes read 0.4 at 50 Hz (theory).
/// let fs = 10_000.0;
/// let x: Vec<f64> = (0..10_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1.0 + 0.4 * (2.0 * PI * 50.0 * t).cos()) * (2.0 * PI * 2000.0 * t).cos()
///     })
///     .collect();
/// let p = EnvelopeParams { band: Some((1500.0, 2500.0)), ..Default::default() };
/// let mut planner = Planner::new();
/// for f in [BandFilter::Frequency, BandFilter::Time] {
///     let s = envelope_spectrum_using(&mut planner, &x, fs, &p, f).unwrap();
///     assert!((s.value_at(50.0).unwrap() - 0.4).abs() < 1e-3);
/// }
/// ```
pub fn envelope_spectrum_using(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &EnvelopeParams,
    filter: BandFilter,
) -> Result<Spectrum> {
    check_fs(fs)?;
    let sos = design(fs, params)?;
    let (Some(sos), BandFilter::Frequency) = (sos, filter) else {
        return envelope_spectrum_with(planner, x, fs, params);
    };
    check_finite_fast("x", x)?;
    let n = x.len();
    if n == 0 {
        return Err(Error::TooShort {
            analysis: "envelope spectrum".into(),
            needed: 1,
            got: 0,
        });
    }
    let fwd = planner.forward(n);
    let inv = planner.complex_inverse(n);
    let h = n / 2;
    // Analytic spectrum of the band-passed record with the inverse FFT's 1/N, written by the
    // real FFT straight into the first N/2 + 1 bins of the complex buffer: 2|H|²X/N inside,
    // |H|²X/N at DC and (even N) Nyquist, 0 on the negative frequencies.
    let mut buf = planner.real_copy(x);
    let mut a = planner.complex_work(n);
    let mut scratch =
        planner.complex_work(fwd.get_scratch_len().max(inv.get_outofplace_scratch_len()));
    let done = fwd.process_with_scratch(&mut buf, &mut a[..=h], &mut scratch);
    if let Err(e) = done {
        planner.recycle_real(buf);
        planner.recycle_complex(a);
        planner.recycle_complex(scratch);
        return Err(Error::Internal(format!("real FFT: {e}")));
    }
    let two_n = 2.0 / n as f64;
    a[..=h].iter_mut().for_each(|v| *v *= two_n);
    PowerGain::new(&sos).apply_on_bins(&mut a[..=h], 0, n);
    a[0] *= 0.5;
    if n.is_multiple_of(2) {
        a[h] *= 0.5;
    }
    a[h + 1..].fill(Complex::new(0.0, 0.0));
    let mut z = planner.complex_work(n);
    inv.process_outofplace_with_scratch(&mut a, &mut z, &mut scratch);
    planner.recycle_complex(a);
    planner.recycle_complex(scratch);
    // e = |z| − mean |z| (8 lanes: the sum vectorises), in the real buffer.
    let mut lanes = [0.0f64; 8];
    {
        let mut es = buf.chunks_exact_mut(8);
        let mut zs = z.chunks_exact(8);
        for (e, z) in (&mut es).zip(&mut zs) {
            for j in 0..8 {
                e[j] = (z[j].re * z[j].re + z[j].im * z[j].im).sqrt();
                lanes[j] += e[j];
            }
        }
        for (e, z) in es.into_remainder().iter_mut().zip(zs.remainder()) {
            *e = (z.re * z.re + z.im * z.im).sqrt();
            lanes[0] += *e;
        }
    }
    planner.recycle_complex(z);
    let mean = lanes.iter().sum::<f64>() / n as f64;
    let s = amplitude_spectrum_offset_with(
        planner,
        &buf,
        mean,
        fs,
        params.window,
        AmplitudeScaling::Peak,
    );
    planner.recycle_real(buf);
    s
}
