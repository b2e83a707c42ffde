//! [`envelope_spectrum_to`]: the envelope spectrum up to a maximum frequency, by complex
//! demodulation of the analytic signal to baseband (a short inverse FFT instead of a full one),
//! with the zero-phase band-pass applied in the frequency domain ([`BandFilter`]).
//!
//! ## Frequency-domain band-pass
//! [`sosfiltfilt`](crate::filter::sosfiltfilt) has magnitude response `|H(f)|²` and zero
//! phase. On the DFT bins of the whole record the same response is a multiplication,
//! `Y[k] = |H(f_k)|²·X[k]` with `|H|²` evaluated exactly per bin ([`Sos::power_gain`]'s
//! cosine form), which is a *circular* zero-phase filter: the record is treated as one period
//! instead of being extended by odd reflection (scipy's `padtype='odd'`). The two differ only
//! within a few filter time constants of the ends (the impulse response of `|H|²` decays like
//! the slowest pole, `r^t`; for a 4th-order 2–6 kHz band-pass at 48 kHz `r ≈ 0.8`, below 1e-10
//! after ~100 samples), i.e. in a fraction ~(decay length)/N of the envelope. In exchange the
//! band-limited pipeline needs one real FFT of the record and two short transforms, instead of
//! two IIR passes plus that FFT. [`BandFilter::Time`] keeps the time-domain (scipy) filter.

use super::spectrum::{band_limit, design, envelope_spectrum_with, EnvelopeParams};
use crate::filter::{PowerGain, Sos};
use crate::order::next_fast_len;
use crate::signal::check_fs;
use crate::spectral::{amplitude_spectrum_with, AmplitudeScaling, Complex, Planner, Spectrum};
use crate::{Error, Result};

/// Where the zero-phase band-pass of [`envelope_spectrum_to_using`] is applied.
///
/// Both have the magnitude response `|H(f)|²` of the Butterworth sections and zero phase;
/// they differ only near the record's ends (see the module notes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BandFilter {
    /// `|H(f_k)|²` multiplied onto the DFT bins of the record (circular edges). One real FFT
    /// of the record; the default.
    #[default]
    Frequency,
    /// [`sosfiltfilt`](crate::filter::sosfiltfilt) in time (odd-reflected edges, as scipy),
    /// then the FFT.
    Time,
}

/// The envelope spectrum of [`envelope_spectrum`](super::envelope_spectrum) restricted to
/// `0 ≤ f ≤ max_hz`, computed from a decimated baseband analytic signal, with the band-pass
/// applied in the frequency domain ([`BandFilter::Frequency`]; see
/// [`envelope_spectrum_to_using`] for the time-domain filter).
///
/// ```text
/// X = RFFT(x) (N samples),  Δf = fs/N,  Y[k] = |H(kΔf)|²·X[k]   (zero-phase band-pass)
/// Z[k] = h[k]·Y[k]  (h as in hilbert: 1 at DC/Nyquist, 2 between)
/// kept bins  k_a … k_b = ⌊(lo − f_max)/Δf⌋ … ⌈(hi + f_max)/Δf⌉   (clipped to 0 … N/2)
/// M = next fast length ≥ (k_b − k_a + 1) + ⌈f_max/Δf⌉,   fs_d = fs·M/N
/// z_d[t] = (1/N) Σ_{i=0}^{k_b−k_a} Z[k_a + i] e^{+j2π i t/M}   (one inverse FFT of length M)
/// e_d = |z_d| − mean |z_d|,   E = amplitude_spectrum(e_d, fs_d, window, Peak) for f ≤ f_max
/// ```
///
/// `|z_d[t]|` is the envelope of the kept band at `t·N/M` samples: the frequency shift by
/// `k_a` bins does not change the magnitude. Bins are at `k·fs/N`, as in the full-rate
/// spectrum. Besides the circular edges of the frequency-domain filter, two approximations, both second order in the out-of-band content: analytic-signal
/// components outside the kept band (the filter's skirts beyond `f_max` of the band edges) are
/// dropped — they can only beat with in-band lines at separations above `f_max`; and envelope
/// content above `fs_d/2` aliases, which `fs_d ≥ W + f_max` (kept width W) keeps out of
/// `[0, f_max]` for the dominant `|z|²` part. Tested against the full-rate spectrum
/// (`tests/envelope.rs`). When the kept band is not at least 2× narrower than the signal
/// band, or `band` is `None`, the full-rate spectrum is computed and truncated instead.
///
/// The returned [`Spectrum`] has `fs = fs_d` and `nperseg = M` (its window spans the same
/// time as the record), so peak interpolation works unchanged.
///
/// # Errors
/// As [`envelope_spectrum`](super::envelope_spectrum); [`Error::InvalidParameter`] naming
/// `max_hz` unless `0 < max_hz` (finite).
///
/// # Example
/// ```
/// use gearscope::envelope::{envelope_spectrum_to, EnvelopeParams};
/// use std::f64::consts::PI;
/// // 4 kHz carrier, 30 % AM at 87 Hz: the envelope line reads 0.3 (theory).
/// let fs = 48_000.0;
/// let x: Vec<f64> = (0..96_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1.0 + 0.3 * (2.0 * PI * 87.0 * t).cos()) * (2.0 * PI * 4000.0 * t).cos()
///     })
///     .collect();
/// let p = EnvelopeParams { band: Some((3000.0, 5000.0)), ..Default::default() };
/// let s = envelope_spectrum_to(&x, fs, &p, 500.0).unwrap();
/// assert!(*s.frequencies.last().unwrap() <= 500.0);
/// assert!((s.value_at(87.0).unwrap() - 0.3).abs() < 1e-3);
/// ```
pub fn envelope_spectrum_to(
    x: &[f64],
    fs: f64,
    params: &EnvelopeParams,
    max_hz: f64,
) -> Result<Spectrum> {
    envelope_spectrum_to_with(&mut Planner::new(), x, fs, params, max_hz)
}

/// [`envelope_spectrum_to`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`envelope_spectrum_to`].
pub fn envelope_spectrum_to_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &EnvelopeParams,
    max_hz: f64,
) -> Result<Spectrum> {
    envelope_spectrum_to_using(planner, x, fs, params, max_hz, BandFilter::Frequency)
}

/// [`envelope_spectrum_to`] with the band-pass applied where `filter` says:
/// [`BandFilter::Frequency`] (as [`envelope_spectrum_to_with`]) or [`BandFilter::Time`]
/// (`sosfiltfilt` first, scipy's odd-padded edges; twice the arithmetic).
///
/// # Errors
/// As [`envelope_spectrum_to`].
///
/// # Example
/// ```
/// use gearscope::envelope::{envelope_spectrum_to_using, BandFilter, EnvelopeParams};
/// use gearscope::spectral::Planner;
/// use std::f64::consts::PI;
/// // 30 % AM at 50 Hz of a 4 kHz carrier: both filters read 0.3 (theory).
/// let fs = 48_000.0;
/// let x: Vec<f64> = (0..48_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1.0 + 0.3 * (2.0 * PI * 50.0 * t).cos()) * (2.0 * PI * 4000.0 * t).cos()
///     })
///     .collect();
/// let p = EnvelopeParams { band: Some((3000.0, 5000.0)), ..Default::default() };
/// let mut planner = Planner::new();
/// for f in [BandFilter::Frequency, BandFilter::Time] {
///     let s = envelope_spectrum_to_using(&mut planner, &x, fs, &p, 200.0, f).unwrap();
///     assert!((s.value_at(50.0).unwrap() - 0.3).abs() < 1e-3);
/// }
/// ```
pub fn envelope_spectrum_to_using(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &EnvelopeParams,
    max_hz: f64,
    filter: BandFilter,
) -> Result<Spectrum> {
    check_fs(fs)?;
    if !(max_hz.is_finite() && max_hz > 0.0) {
        return Err(Error::invalid(
            "max_hz",
            format!("must be finite and > 0, got {max_hz}"),
        ));
    }
    let truncate = |mut s: Spectrum| {
        let keep = s.frequencies.partition_point(|&f| f <= max_hz).max(1);
        s.frequencies.truncate(keep);
        s.values.truncate(keep);
        s
    };
    let Some((lo, hi)) = params.band else {
        return envelope_spectrum_with(planner, x, fs, params).map(truncate);
    };
    let n = x.len();
    let df = fs / n.max(1) as f64;
    let half = n / 2;
    let ka = ((lo - max_hz) / df).floor().max(0.0) as usize;
    let kb = (((hi + max_hz) / df).ceil().max(0.0) as usize).min(half);
    let width = kb.saturating_sub(ka) + 1;
    let m = next_fast_len(width + (max_hz / df).ceil() as usize);
    if n < 4 || m.saturating_mul(2) > n {
        return envelope_spectrum_with(planner, x, fs, params).map(truncate);
    }
    // The record's spectrum, band-passed (time-domain filter, or gain applied below).
    let (mut y, gain) = match filter {
        BandFilter::Time => (band_limit(x, fs, params)?, None),
        BandFilter::Frequency => {
            let sos = design(fs, params)?;
            crate::signal::check_finite("x", x)?;
            (planner.real_copy(x), sos.as_ref().map(PowerGain::new))
        }
    };
    let fwd = planner.forward(n);
    let mut spec = planner.complex_work(half + 1);
    let mut scratch = planner.complex_work(fwd.get_scratch_len());
    let done = fwd.process_with_scratch(&mut y, &mut spec, &mut scratch);
    planner.recycle_complex(scratch);
    planner.recycle_real(y);
    if let Err(e) = done {
        planner.recycle_complex(spec);
        return Err(Error::Internal(format!("real FFT: {e}")));
    }
    let inv = planner.complex_inverse(m);
    let mut zd = planner.complex_buffer(m);
    for (i, k) in (ka..=kb).enumerate() {
        let h = if k == 0 || (n.is_multiple_of(2) && k == half) {
            1.0
        } else {
            2.0
        };
        zd[i] = spec[k] * h;
    }
    planner.recycle_complex(spec);
    if let Some(g) = &gain {
        g.apply_on_bins(&mut zd[..width], ka, n);
    }
    let mut scratch = planner.complex_work(inv.get_inplace_scratch_len());
    inv.process_with_scratch(&mut zd, &mut scratch);
    planner.recycle_complex(scratch);
    let scale = 1.0 / n as f64;
    let mut env = planner.real_work(m);
    let mut sum = 0.0;
    for (e, z) in env.iter_mut().zip(&zd) {
        *e = (z.re * z.re + z.im * z.im).sqrt() * scale;
        sum += *e;
    }
    planner.recycle_complex(zd);
    let mean = sum / m as f64;
    env.iter_mut().for_each(|v| *v -= mean);
    let fs_d = fs * m as f64 / n as f64;
    let s = amplitude_spectrum_with(planner, &env, fs_d, params.window, AmplitudeScaling::Peak);
    planner.recycle_real(env);
    s.map(truncate)
}

/// The zero-phase band-limited signal of [`band_limit`](super::band_limit) computed in the
/// frequency domain: `y = IRFFT(|H(f_k)|²·RFFT(x))`, the circular counterpart of
/// `sosfiltfilt` (equal to it away from the ends; see the module notes). `x` itself when
/// `band` is `None` or covers `[0, fs/2]`.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `fs`, `order` or `band`; [`Error::TooShort`] for empty
/// `x`; [`Error::NonFinite`].
///
/// # Example
/// ```
/// use gearscope::envelope::{band_limit_circular, EnvelopeParams};
/// use std::f64::consts::PI;
/// // A tone on a bin inside the pass band passes with gain |H|² (≈ 1 mid-band); one far
/// // below it is removed.
/// let (fs, n) = (48_000.0, 4800);
/// let x: Vec<f64> = (0..n)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (2.0 * PI * 4000.0 * t).cos() + (2.0 * PI * 100.0 * t).cos()
///     })
///     .collect();
/// let p = EnvelopeParams { band: Some((3000.0, 5000.0)), ..Default::default() };
/// let y = band_limit_circular(&x, fs, &p).unwrap();
/// for (i, v) in y.iter().enumerate() {
///     let want = (2.0 * PI * 4000.0 * i as f64 / fs).cos();
///     assert!((v - want).abs() < 1e-2);
/// }
/// ```
pub fn band_limit_circular(x: &[f64], fs: f64, params: &EnvelopeParams) -> Result<Vec<f64>> {
    check_fs(fs)?;
    let sos: Option<Sos> = design(fs, params)?;
    let n = x.len();
    if n == 0 {
        return Err(Error::TooShort {
            analysis: "band_limit_circular".into(),
            needed: 1,
            got: 0,
        });
    }
    crate::signal::check_finite("x", x)?;
    let Some(sos) = sos else {
        return Ok(x.to_vec());
    };
    let mut planner = Planner::new();
    let fwd = planner.forward(n);
    let inv = planner.inverse(n);
    let mut y = x.to_vec();
    let mut spec = fwd.make_output_vec();
    let mut scratch =
        vec![Complex::new(0.0, 0.0); fwd.get_scratch_len().max(inv.get_scratch_len())];
    fwd.process_with_scratch(&mut y, &mut spec, &mut scratch)
        .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
    PowerGain::new(&sos).apply_on_bins(&mut spec, 0, n);
    let scale = 1.0 / n as f64;
    spec.iter_mut().for_each(|c| *c *= scale);
    // The inverse real FFT needs real DC and (even n) Nyquist bins: |H|² is real, so they are.
    spec[0].im = 0.0;
    if n.is_multiple_of(2) {
        spec[n / 2].im = 0.0;
    }
    inv.process_with_scratch(&mut spec, &mut y, &mut scratch)
        .map_err(|e| Error::Internal(format!("inverse real FFT: {e}")))?;
    Ok(y)
}
