//! [`envelope_spectrum_to`]: the envelope spectrum up to a maximum frequency, by complex
//! demodulation of the analytic signal to baseband (a short inverse FFT instead of a full one).

use super::spectrum::{band_limit, envelope_spectrum_with, EnvelopeParams};
use crate::order::next_fast_len;
use crate::signal::check_fs;
use crate::spectral::{amplitude_spectrum_with, AmplitudeScaling, Planner, Spectrum};
use crate::{Error, Result};

/// The envelope spectrum of [`envelope_spectrum`](super::envelope_spectrum) restricted to
/// `0 ≤ f ≤ max_hz`, computed from a decimated baseband analytic signal.
///
/// ```text
/// y = band_limit(x) (N samples),  Y = RFFT(y),  Δf = fs/N
/// Z[k] = h[k]·Y[k]  (h as in hilbert: 1 at DC/Nyquist, 2 between)
/// kept bins  k_a … k_b = ⌊(lo − f_max)/Δf⌋ … ⌈(hi + f_max)/Δf⌉   (clipped to 0 … N/2)
/// M = next fast length ≥ (k_b − k_a + 1) + ⌈f_max/Δf⌉,   fs_d = fs·M/N
/// z_d[t] = (1/N) Σ_{i=0}^{k_b−k_a} Z[k_a + i] e^{+j2π i t/M}   (one inverse FFT of length M)
/// e_d = |z_d| − mean |z_d|,   E = amplitude_spectrum(e_d, fs_d, window, Peak) for f ≤ f_max
/// ```
///
/// `|z_d[t]|` is the envelope of the kept band at `t·N/M` samples: the frequency shift by
/// `k_a` bins does not change the magnitude. Bins are at `k·fs/N`, as in the full-rate
/// spectrum. Two approximations, both second order in the out-of-band content: analytic-signal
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
    let mut y = band_limit(x, fs, params)?;
    let fwd = planner.forward(n);
    let mut spec = planner.complex_buffer(half + 1);
    let mut scratch = planner.complex_buffer(fwd.get_scratch_len());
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
    let mut scratch = planner.complex_buffer(inv.get_inplace_scratch_len());
    inv.process_with_scratch(&mut zd, &mut scratch);
    planner.recycle_complex(scratch);
    let scale = 1.0 / n as f64;
    let mut env = planner.real_buffer(m);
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
