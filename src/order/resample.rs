//! Computed order tracking: [`resample_to_angle`] turns a time signal into an
//! [`AngleSignal`], uniformly sampled in shaft angle.

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::angle::{ShaftAngle, UniformTimes};
use crate::spectral::{is_smooth, Planner};
use crate::{Error, Result, Signal, Unit};

/// A signal sampled uniformly in shaft angle: sample `j` is at
/// `start_rev + j / samples_per_rev` revolutions of the reference shaft.
///
/// Fields are public so that angle-domain signals can be built directly (tests, TSA).
///
/// ```
/// use gearscope::order::AngleSignal;
/// use gearscope::Unit;
/// let a = AngleSignal { samples: vec![0.0; 1024], samples_per_rev: 256, start_rev: 3.0, unit: Unit::G };
/// assert_eq!(a.revolutions(), 4.0);
/// assert_eq!(a.angle_of(256), 4.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSignal {
    /// The samples, in `unit`.
    pub samples: Vec<f64>,
    /// Samples per revolution of the reference shaft.
    pub samples_per_rev: usize,
    /// Angle of sample 0, revolutions.
    pub start_rev: f64,
    /// Physical unit of the samples.
    pub unit: Unit,
}

impl AngleSignal {
    /// Length in revolutions, `len / samples_per_rev`.
    pub fn revolutions(&self) -> f64 {
        self.samples.len() as f64 / self.samples_per_rev as f64
    }

    /// Angle of sample `j`, revolutions: `start_rev + j / samples_per_rev`.
    pub fn angle_of(&self, j: usize) -> f64 {
        self.start_rev + j as f64 / self.samples_per_rev as f64
    }
}

/// Interpolator used at the times of uniform angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// Interpolating cubic spline (cubic B-spline with mirror boundaries; Unser 1991). Error
    /// for a sine of `p` samples per cycle ≈ (2π/p)⁴·5/384 relative, e.g. 2·10⁻³ at p = 10.
    #[default]
    CubicSpline,
    /// Straight lines between samples (as `numpy.interp`): error ≈ (2π/p)²/8, e.g. 5 % at
    /// p = 10. Kept only for comparison; do not use it for order tracking.
    Linear,
}

/// Options of [`resample_to_angle`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `anti_alias` | `true` | zero-phase low-pass before resampling | — |
/// | `passband` | 0.8 | pass edge as a fraction of the stop edge `f_stop` | (0, 1) |
/// | `oversample` | 4 | the filtered signal is kept at a rate ≥ `oversample · 2 f_stop` (≤ fs) | ≥ 1 |
/// | `interpolation` | `CubicSpline` | interpolator | [`Interpolation`] |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ResampleOptions {
    /// Low-pass the signal below the angle-domain Nyquist order at the minimum speed.
    pub anti_alias: bool,
    /// Pass-band edge as a fraction of the stop edge.
    pub passband: f64,
    /// Oversampling of the filtered time signal relative to 2·f_stop.
    pub oversample: f64,
    /// Interpolator.
    pub interpolation: Interpolation,
}

impl Default for ResampleOptions {
    fn default() -> Self {
        ResampleOptions {
            anti_alias: true,
            passband: 0.8,
            oversample: 4.0,
            interpolation: Interpolation::CubicSpline,
        }
    }
}

impl ResampleOptions {
    fn validate(&self) -> Result<()> {
        if !(self.passband > 0.0 && self.passband < 1.0) {
            return Err(Error::invalid(
                "passband",
                format!("must be in (0, 1), got {}", self.passband),
            ));
        }
        if !(self.oversample.is_finite() && self.oversample >= 1.0) {
            return Err(Error::invalid(
                "oversample",
                format!("must be finite and ≥ 1, got {}", self.oversample),
            ));
        }
        Ok(())
    }
}

/// Output samples per chunk of the resampling loop (times, then values).
const CHUNK: usize = 4096;

/// Smallest even `m ≥ n` whose prime factors are 2, 3 and 5 (a fast FFT length).
pub(crate) fn next_fast_len(n: usize) -> usize {
    let mut m = n.max(2);
    while !(m.is_multiple_of(2) && is_smooth(m, 5)) {
        m += 1;
    }
    m
}

/// Gain of the raised-cosine low-pass: 1 up to `f_pass`, cosine taper to 0 at `f_stop`.
pub(crate) fn lowpass_gain(f: f64, f_pass: f64, f_stop: f64) -> f64 {
    if f <= f_pass {
        1.0
    } else if f >= f_stop {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * (f - f_pass) / (f_stop - f_pass)).cos())
    }
}

/// Zero-phase FFT-domain low-pass with decimation: returns the filtered signal sampled at
/// `fs_out = fs · K / N_pad ≥ fs_min` (K ≤ N_pad), `fs_out`, and the time of output sample 0
/// (s, on the input's time base; in [0, 1/fs_out)).
///
/// End handling: each end is extended by `P = min(N − 1, ⌈8 fs / f_pass⌉)` samples of its
/// mirror image `x[−k] = x[k]` (continuous in value whatever the content; an odd reflection
/// `2 x[0] − x[k]`, scipy `filtfilt`'s default, pivots on a sample dominated by out-of-band
/// content and leaves a step in the pass band), the extensions are tapered to 0 by half-Hann ramps (so that the
/// circular FFT sees no jump), the whole is zero-padded to a fast length `N_pad`, multiplied
/// by [`lowpass_gain`] and the first `K/2 + 1` bins are inverted at length K (exact
/// band-limited resampling).
pub(crate) fn lowpass_decimate(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    f_pass: f64,
    f_stop: f64,
    fs_min: f64,
) -> Result<(Vec<f64>, f64, f64)> {
    let n = x.len();
    let p = ((8.0 * fs / f_pass).ceil() as usize).min(n - 1);
    let n_ext = n + 2 * p;
    let n_pad = next_fast_len(n_ext);
    let mut buf = vec![0.0; n_pad];
    let taper = |k: usize| {
        // k = 1 … p: distance from the data edge; 1 at the edge, 0 at p + 1
        0.5 * (1.0 + (std::f64::consts::PI * k as f64 / (p + 1) as f64).cos())
    };
    for k in 1..=p {
        buf[p - k] = x[k] * taper(k);
        buf[p + n - 1 + k] = x[n - 1 - k] * taper(k);
    }
    buf[p..p + n].copy_from_slice(x);
    let fwd = planner.forward(n_pad);
    let mut spec = fwd.make_output_vec();
    fwd.process(&mut buf, &mut spec)
        .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
    drop(buf);
    let want = ((n_pad as f64 * fs_min / fs).ceil() as usize).min(n_pad);
    let mut k_len = next_fast_len(want).min(n_pad);
    // The stop band must fit below the output Nyquist.
    while ((k_len / 2) as f64) * fs / (n_pad as f64) < f_stop && k_len < n_pad {
        k_len = next_fast_len(k_len + 1).min(n_pad);
    }
    let bins = k_len / 2 + 1;
    let mut out_spec = vec![Complex::new(0.0, 0.0); bins];
    let df = fs / n_pad as f64;
    let scale = 1.0 / n_pad as f64;
    for (k, o) in out_spec.iter_mut().enumerate() {
        if k < spec.len() {
            let g = lowpass_gain(k as f64 * df, f_pass, f_stop);
            if g > 0.0 {
                *o = spec[k] * (g * scale);
            }
        }
    }
    out_spec[0].im = 0.0;
    out_spec[bins - 1].im = 0.0;
    drop(spec);
    let inv = planner.inverse(k_len);
    let mut y = inv.make_output_vec();
    inv.process(&mut out_spec, &mut y)
        .map_err(|e| Error::Internal(format!("inverse real FFT: {e}")))?;
    let step = n_pad as f64 / k_len as f64; // input samples per output sample
                                            // keep the outputs from data sample 0 (or just after) to data sample n − 1 (or just before)
    let m0 = ((p as f64 / step).ceil() as usize).min(y.len() - 1);
    let m1 = (((p + n - 1) as f64 / step).floor() as usize).min(y.len() - 1);
    let t0 = (m0 as f64 * step - p as f64) / fs;
    Ok((y[m0..=m1].to_vec(), fs * k_len as f64 / n_pad as f64, t0))
}

/// One stage of zero-phase decimation by 2 with the maximally flat (Lagrange) half-band FIR
/// `h = [3, 0, −25, 0, 150, 256, 150, 0, −25, 0, 3] / 512`: `y[m] = Σ h[k] x[2m + k − 5]`
/// (even reflection at the ends), so `y[m]` is at the time of `x[2m]`.
///
/// ```text
/// |H(f)|: 1 − 2.3·10⁻⁶ at f = 0.025 fs, 1 − 6·10⁻⁵ at 0.04 fs;  ≤ 6·10⁻⁵ above 0.46 fs
/// ```
/// Used while the pass edge is ≤ 0.04 of the current rate, so the pass band is flat to
/// < 10⁻⁴ and what folds into it is attenuated by > 80 dB.
pub(crate) fn halfband_decimate(x: &[f64]) -> Vec<f64> {
    const H1: f64 = 150.0 / 512.0;
    const H3: f64 = -25.0 / 512.0;
    const H5: f64 = 3.0 / 512.0;
    let n = x.len() as isize;
    let at = |i: isize| -> f64 {
        let mut i = i;
        if i < 0 {
            i = -i;
        }
        if i >= n {
            i = 2 * (n - 1) - i;
        }
        x[i.clamp(0, n - 1) as usize]
    };
    let m = x.len().div_ceil(2);
    let mut y = Vec::with_capacity(m);
    for j in 0..m {
        let c = 2 * j as isize;
        let v = if c >= 5 && c + 5 < n {
            let c = c as usize;
            0.5 * x[c]
                + H1 * (x[c - 1] + x[c + 1])
                + H3 * (x[c - 3] + x[c + 3])
                + H5 * (x[c - 5] + x[c + 5])
        } else {
            0.5 * at(c)
                + H1 * (at(c - 1) + at(c + 1))
                + H3 * (at(c - 3) + at(c + 3))
                + H5 * (at(c - 5) + at(c + 5))
        };
        y.push(v);
    }
    y
}

/// Cubic B-spline coefficients of `y` (interpolating, mirror boundaries), Unser, Aldroubi &
/// Eden, IEEE Trans. Signal Process. 41 (1993): causal + anti-causal first-order recursions
/// with pole z = √3 − 2. Returned divided by the prefilter gain 6 (saves a pass over the
/// data); [`bspline_eval`] uses the weights multiplied by 6 to match.
#[cfg(test)]
pub(crate) fn bspline_coefficients(y: &[f64]) -> Vec<f64> {
    bspline_coefficients_owned(y.to_vec())
}

/// [`bspline_coefficients`] computed in place in `y` (no copy when the caller owns `y`).
pub(crate) fn bspline_coefficients_owned(mut y: Vec<f64>) -> Vec<f64> {
    let n = y.len();
    if n < 2 {
        return y;
    }
    let z = crate::tsa::interp::POLE;
    // causal initialisation, mirror boundary (truncated sum; z^40 < 1e-22)
    let horizon = n.min(40);
    let mut zk = 1.0;
    let mut s = 0.0;
    for v in y.iter().take(horizon) {
        s += zk * v;
        zk *= z;
    }
    y[0] = s;
    crate::tsa::interp::bspline_recursions(&mut y);
    y
}

/// Value at fractional sample position `x` of the cubic B-spline with coefficients `c` (as
/// returned by [`bspline_coefficients`], i.e. divided by 6).
#[inline]
pub(crate) fn bspline_eval(c: &[f64], x: f64) -> f64 {
    let n = c.len() as isize;
    // truncation is floor for x ≥ 0 (the callers clamp to [0, n − 1]) and, unlike floor,
    // needs no libm call on x86-64 without SSE4.1
    let i = if x >= 0.0 {
        x as isize
    } else {
        x.floor() as isize
    };
    let u = x - i as f64;
    let mirror = |k: isize| -> usize {
        let period = 2 * (n - 1);
        let mut k = k.rem_euclid(period.max(1));
        if k >= n {
            k = period - k;
        }
        k as usize
    };
    let u2 = u * u;
    let u3 = u2 * u;
    // the B-spline weights ((1−u)³, 4 − 6u² + 3u³, 1 + 3u + 3u² − 3u³, u³)/6, times the
    // prefilter gain 6 left out of the coefficients
    let v = 1.0 - u;
    let w0 = v * v * v;
    let w1 = 4.0 - 6.0 * u2 + 3.0 * u3;
    let w2 = 1.0 + 3.0 * u + 3.0 * u2 - 3.0 * u3;
    let w3 = u3;
    if i >= 1 && i + 2 < n {
        let c = &c[i as usize - 1..i as usize + 3];
        w0 * c[0] + w1 * c[1] + w2 * c[2] + w3 * c[3]
    } else {
        w0 * c[mirror(i - 1)] + w1 * c[mirror(i)] + w2 * c[mirror(i + 1)] + w3 * c[mirror(i + 2)]
    }
}

/// Resamples `signal` to uniform shaft angle: `samples_per_rev` samples per revolution of the
/// shaft described by `angle`.
///
/// ```text
/// time base:     sample n of `signal` is at t = n / fs; `angle` uses the same time base
/// angle grid:    θ_j = start_rev + j / samples_per_rev,  start_rev = ⌈θ(t_a)⌉ (a whole
///                revolution), j = 0 … while θ_j ≤ θ(t_b);  [t_a, t_b] = [0, (N−1)/fs] ∩ span,
///                shrunk by the guard g = 2 / (f_stop − f_pass) at each end when filtering
/// anti-alias:    f_stop = (samples_per_rev / 2) · f_min    (the angle-domain Nyquist order at
///                the minimum speed f_min on [t_a, t_b]),  f_pass = passband · f_stop;
///                zero-phase half-band decimation by 2 while f_pass ≤ 0.04 × rate (flat to
///                < 10⁻⁴), then a zero-phase FFT-domain mask, 1 below f_pass, raised-cosine
///                to 0 at f_stop;
///                the filtered signal is kept at fs' ≥ oversample · 2 f_stop (skipped when
///                f_stop ≥ 0.45 fs or anti_alias is false)
/// interpolation: y(θ_j) = spline(t_j · fs'),  t_j = θ⁻¹(θ_j)
/// ```
///
/// The stop edge is fixed in Hz, so at higher speeds orders above `f_stop / f(t)` are removed
/// too (a 4:1 speed sweep keeps orders up to `samples_per_rev / 8 · passband` throughout).
/// The ends are extended by mirror images before filtering; the remaining end transients
/// (a pass-band tone: < 10⁻³ of its amplitude beyond 2 / (f_stop − f_pass) from an end,
/// tested) are dropped with the guard g.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `samples_per_rev` (< 4), `passband`, `oversample`, or
/// `angle` when the angle span and the signal share less than one revolution;
/// [`Error::TooShort`] for a signal of fewer than 4 samples.
///
/// # Example
/// ```
/// use gearscope::order::{resample_to_angle, ResampleOptions, ShaftAngle};
/// use gearscope::{Signal, Unit};
/// let fs = 5000.0;
/// let f = 12.5; // Hz, constant
/// let x: Vec<f64> = (0..20_000)
///     .map(|i| (2.0 * std::f64::consts::PI * 7.0 * f * i as f64 / fs).cos()) // order 7
///     .collect();
/// let sig = Signal::new(x, fs, Unit::G).unwrap();
/// let sa = ShaftAngle::constant(f, 4.0).unwrap();
/// let a = resample_to_angle(&sig, &sa, 64, &ResampleOptions::default()).unwrap();
/// for (j, v) in a.samples.iter().enumerate().skip(64).take(3000) {
///     let want = (2.0 * std::f64::consts::PI * 7.0 * a.angle_of(j)).cos();
///     assert!((v - want).abs() < 1e-3);
/// }
/// ```
pub fn resample_to_angle(
    signal: &Signal,
    angle: &ShaftAngle,
    samples_per_rev: usize,
    opts: &ResampleOptions,
) -> Result<AngleSignal> {
    resample_to_angle_with(&mut Planner::new(), signal, angle, samples_per_rev, opts)
}

/// [`resample_to_angle`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`resample_to_angle`].
pub fn resample_to_angle_with(
    planner: &mut Planner,
    signal: &Signal,
    angle: &ShaftAngle,
    samples_per_rev: usize,
    opts: &ResampleOptions,
) -> Result<AngleSignal> {
    opts.validate()?;
    if samples_per_rev < 4 {
        return Err(Error::invalid(
            "samples_per_rev",
            format!("must be ≥ 4, got {samples_per_rev}"),
        ));
    }
    signal.require_len(4, "resampling to angle")?;
    let fs = signal.fs();
    let spr_f = samples_per_rev as f64;
    let (s0, s1) = angle.span();
    let t_end = (signal.len() - 1) as f64 / fs;
    let f_min = angle
        .min_hz(s0.max(0.0), s1.min(t_end))
        .max(f64::MIN_POSITIVE);
    let f_stop = 0.5 * spr_f * f_min;
    let filter = opts.anti_alias && f_stop < 0.45 * fs;
    // end transients of the low-pass last about 2 / (f_stop − f_pass)
    let guard = if filter {
        2.0 / ((1.0 - opts.passband) * f_stop)
    } else {
        0.0
    };
    let ta = s0.max(0.0) + guard;
    let tb = s1.min((signal.len() - 1) as f64 / fs) - guard;
    let no_overlap = || {
        // (6 decimals, or exponent form for the overflowed spans of an absurd rate)
        let t = |x: f64| match x.abs() < 1e15 {
            true => format!("{x:.6}"),
            false => format!("{x:e}"),
        };
        Error::invalid(
            "angle",
            format!(
                "the angle span {}–{} s and the signal 0–{} s share less than one revolution",
                t(s0),
                t(s1),
                t((signal.len() - 1) as f64 / fs)
            ),
        )
    };
    if tb <= ta {
        return Err(no_overlap());
    }
    let (th_a, th_b) = (angle.revolutions_at(ta), angle.revolutions_at(tb));
    let start_rev = (th_a - 1e-9).ceil();
    let spr = spr_f;
    if th_b - start_rev < 1.0 {
        return Err(no_overlap());
    }
    crate::error::check_elements(
        "samples_per_rev",
        (th_b - start_rev) * spr + 1.0,
        "the angle-domain signal",
    )?;
    let n_out = ((th_b - start_rev) * spr + 1e-9).floor() as usize + 1;

    let (y, fs_y, t0) = if filter {
        // cheap half-band stages first, while the pass band is ≤ 0.04 of the rate and the
        // rate stays ≥ 2 × the target
        let target = (opts.oversample * 2.0 * f_stop).min(fs);
        let mut x = std::borrow::Cow::Borrowed(signal.samples());
        let mut fs_x = fs;
        while opts.passband * f_stop <= 0.04 * fs_x && fs_x / 2.0 >= target && x.len() >= 64 {
            x = std::borrow::Cow::Owned(halfband_decimate(&x));
            fs_x /= 2.0;
        }
        let (y, fs_y, t0) = lowpass_decimate(
            planner,
            &x,
            fs_x,
            opts.passband * f_stop,
            f_stop,
            target.min(fs_x),
        )?;
        (std::borrow::Cow::Owned(y), fs_y, t0)
    } else {
        (std::borrow::Cow::Borrowed(signal.samples()), fs, 0.0)
    };
    // Times of uniform angle in chunks (a monotone walk through the angle's segments),
    // interpolated at once: no n_out-long time vector.
    let mut walker = UniformTimes::new(angle, start_rev, 1.0 / spr);
    let mut times = vec![0.0; CHUNK.min(n_out)];
    let last = (y.len() - 1) as f64;
    let mut samples = vec![0.0; n_out];
    let (c, y): (Vec<f64>, std::borrow::Cow<[f64]>) = match opts.interpolation {
        // a filtered signal is ours: its coefficients are computed in place; an unfiltered
        // one is copied into a work buffer of the planner (returned to it below)
        Interpolation::CubicSpline => (
            bspline_coefficients_owned(match y {
                std::borrow::Cow::Owned(v) => v,
                std::borrow::Cow::Borrowed(s) => planner.real_copy(s),
            }),
            std::borrow::Cow::Borrowed(&[]),
        ),
        Interpolation::Linear => (Vec::new(), y),
    };
    for (ci, out) in samples.chunks_mut(CHUNK).enumerate() {
        let times = &mut times[..out.len()];
        walker.fill(ci * CHUNK, times);
        match opts.interpolation {
            Interpolation::CubicSpline => {
                for (o, t) in out.iter_mut().zip(times.iter()) {
                    *o = bspline_eval(&c, ((t - t0) * fs_y).clamp(0.0, last));
                }
            }
            Interpolation::Linear => {
                for (o, t) in out.iter_mut().zip(times.iter()) {
                    let x = ((t - t0) * fs_y).clamp(0.0, last);
                    let i = (x as usize).min(y.len() - 2);
                    let u = x - i as f64;
                    *o = y[i] + u * (y[i + 1] - y[i]);
                }
            }
        }
    }
    // The coefficients (as long as the record) become the next large work buffer of the
    // caller's analyses — the order spectrum's FFT input in a diagnosis — instead of going
    // back to the allocator and being page-faulted in again.
    planner.recycle_real(c);
    Ok(AngleSignal {
        samples,
        samples_per_rev,
        start_rev,
        unit: signal.unit(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bspline_interpolates_samples_and_cubics() {
        // A cubic spline reproduces its samples exactly and is exact for polynomials of
        // degree ≤ 1 everywhere (mirror boundary: exact for constants and, away from the
        // ends, for lines and cubics up to the boundary transient).
        let y: Vec<f64> = (0..50).map(|i| ((i * 7 % 11) as f64).sin()).collect();
        let c = bspline_coefficients(&y);
        for (i, v) in y.iter().enumerate() {
            assert!((bspline_eval(&c, i as f64) - v).abs() < 1e-12, "{i}");
        }
        let cube: Vec<f64> = (0..200).map(|i| (i as f64 * 0.1).powi(3)).collect();
        let c = bspline_coefficients(&cube);
        for &x in &[80.3, 100.5, 120.77] {
            let want = (x * 0.1f64).powi(3);
            assert!((bspline_eval(&c, x) - want).abs() < 1e-9 * want, "{x}");
        }
    }

    #[test]
    fn halfband_matches_its_closed_form_response() {
        // |H(f)| = |Σ h_k e^{−j2πf(k−5)}|, evaluated independently here
        let h = [
            3.0, 0.0, -25.0, 0.0, 150.0, 256.0, 150.0, 0.0, -25.0, 0.0, 3.0,
        ];
        let resp = |f: f64| {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, v) in h.iter().enumerate() {
                let w = -2.0 * std::f64::consts::PI * f * (k as f64 - 5.0);
                re += v / 512.0 * w.cos();
                im += v / 512.0 * w.sin();
            }
            (re * re + im * im).sqrt()
        };
        for f in [0.025, 0.04, 0.46] {
            let x: Vec<f64> = (0..4000)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64).cos())
                .collect();
            let y = halfband_decimate(&x);
            let g = resp(f);
            for (m, v) in y.iter().enumerate().skip(10).take(1900) {
                let want = g * (2.0 * std::f64::consts::PI * f * (2 * m) as f64).cos();
                assert!((v - want).abs() < 1e-12, "{f} {m}");
            }
        }
        assert!(1.0 - resp(0.04) < 1e-4 && resp(0.46) < 1e-4);
    }

    #[test]
    fn fast_len_is_5_smooth_and_even() {
        assert_eq!(next_fast_len(1), 2);
        assert_eq!(next_fast_len(7), 8);
        assert_eq!(next_fast_len(3_072_000), 3_072_000);
        assert_eq!(next_fast_len(1001), 1024);
        assert_eq!(next_fast_len(97), 100);
    }

    #[test]
    fn lowpass_keeps_passband_and_kills_stopband() {
        let fs = 1000.0;
        let n = 4000;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                (2.0 * std::f64::consts::PI * 20.0 * t).sin()
                    + (2.0 * std::f64::consts::PI * 300.0 * t).sin()
            })
            .collect();
        let mut p = Planner::new();
        let (y, fs_y, t0) = lowpass_decimate(&mut p, &x, fs, 40.0, 50.0, 200.0).unwrap();
        assert!((200.0..260.0).contains(&fs_y), "{fs_y}");
        let mut worst = vec![0.0f64; 8];
        for (m, v) in y.iter().enumerate() {
            let t = t0 + m as f64 / fs_y;
            let want = (2.0 * std::f64::consts::PI * 20.0 * t).sin();
            let edge = m.min(y.len() - 1 - m) as f64 / fs_y; // s from the nearer end
            let b = ((edge / 0.05) as usize).min(7);
            worst[b] = worst[b].max((v - want).abs());
        }
        // end transients last about 2/(f_stop − f_pass) = 0.2 s (4 buckets)
        assert!(worst[4..].iter().all(|w| *w < 1e-3), "{worst:?}");
        assert!(t0 >= 0.0 && t0 < 1.0 / fs_y);
    }
    #[test]
    fn resampled_sum_of_orders_matches_the_analytic_angle_signal() {
        // x(t) = Σ a_k cos(2π o_k θ(t) + φ_k), θ = 10 t + 0.25 t² (speed 10 → 15 Hz, exact
        // from the linear speed profile), fs = 51.2 kHz, 256 samples/rev: resampled with
        // the defaults (two half-band stages, FFT mask, cubic spline) it must equal
        // Σ a_k cos(2π o_k θ_j + φ_k) at θ_j = start_rev + j/256. Error budget (theory):
        // cubic-spline interpolation ≤ (5/384) (2π f/fs')⁴ per unit amplitude (de Boor; the
        // interpolated rate fs' ≥ oversample · 2 f_stop = 8 · 128 · 10 Hz = 10 240 Hz,
        // f ≤ o_k · 15 Hz) plus the half-band droop ≤ 10⁻⁴ per unit amplitude; the mask is 1
        // below f_pass = 1024 Hz, which all tones are (58 · 15 = 870 Hz).
        let fs = 51_200.0;
        let dur = 10.0;
        let orders = [1.0, 7.5, 29.0, 58.0];
        let amps = [1.0, 0.5, 1.0, 0.4];
        let phases = [0.3, -1.1, 2.0, 0.7];
        let two_pi = 2.0 * std::f64::consts::PI;
        let theta = |t: f64| 10.0 * t + 0.25 * t * t;
        let model = |th: f64| -> f64 {
            (0..4)
                .map(|k| amps[k] * (two_pi * orders[k] * th + phases[k]).cos())
                .sum()
        };
        let n = (dur * fs) as usize;
        let x: Vec<f64> = (0..n).map(|i| model(theta(i as f64 / fs))).collect();
        let sig = Signal::new(x, fs, Unit::G).unwrap();
        let angle = ShaftAngle::from_speed_profile(&[0.0, dur], &[10.0, 15.0]).unwrap();
        let a = resample_to_angle(&sig, &angle, 256, &ResampleOptions::default()).unwrap();
        let fs_min = 8.0 * 128.0 * 10.0;
        let bound: f64 = (0..4)
            .map(|k| {
                let r = two_pi * orders[k] * 15.0 / fs_min;
                amps[k] * (5.0 / 384.0 * r.powi(4) + 1e-4)
            })
            .sum();
        let worst = a
            .samples
            .iter()
            .enumerate()
            .map(|(j, v)| (v - model(a.angle_of(j))).abs())
            .fold(0.0, f64::max);
        assert!(a.samples.len() > 256 * 100, "{}", a.samples.len());
        assert!(worst <= bound, "worst {worst:.3e} > bound {bound:.3e}");
    }
}
