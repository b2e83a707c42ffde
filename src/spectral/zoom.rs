//! [`zoom_spectrum`]: the windowed DTFT on an arbitrary frequency grid by the chirp-z
//! transform (Bluestein's algorithm).

use std::f64::consts::PI;

use realfft::num_complex::Complex;

use super::plan::Planner;
use super::spectrum::{Spectrum, SpectrumKind};
use super::welch::enbw_hz;
use super::window::Window;
use crate::signal::{check_finite, check_fs};
use crate::{Error, Result};

/// The result of [`zoom_spectrum`]: the windowed DTFT at `n_points` equally spaced
/// frequencies.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoomSpectrum {
    /// Evaluation frequencies, Hz: `lo + m · resolution`.
    pub frequencies: Vec<f64>,
    /// The raw windowed DTFT `X(f_m) = Σ w[n] x[n] e^{−j2π f_m n / fs}` (unnormalised,
    /// signal unit × samples).
    pub values: Vec<Complex<f64>>,
    /// Peak amplitude, signal unit, scaled as [`amplitude_spectrum`](super::amplitude_spectrum)
    /// with `AmplitudeScaling::Peak`: `2|X|/Σw` (`|X|/Σw` exactly at 0 and fs/2).
    pub amplitude: Vec<f64>,
    /// The window applied to the whole signal.
    pub window: Window,
    /// Spacing of the evaluation frequencies, Hz (0 for a single point).
    pub resolution: f64,
    /// Sample rate, Hz.
    pub fs: f64,
    /// Signal (window) length, samples.
    pub nperseg: usize,
}

impl ZoomSpectrum {
    /// The peak amplitudes as a [`Spectrum`] of kind [`SpectrumKind::AmplitudePeak`], e.g. for
    /// [`find_peaks`](super::find_peaks).
    pub fn to_spectrum(&self) -> Spectrum {
        let w = self.window.coefficients(self.nperseg);
        Spectrum {
            frequencies: self.frequencies.clone(),
            values: self.amplitude.clone(),
            kind: SpectrumKind::AmplitudePeak,
            window: self.window,
            resolution: self.resolution,
            enbw_hz: enbw_hz(&w, self.fs),
            fs: self.fs,
            nperseg: self.nperseg,
        }
    }
}

/// `e^{jπ·t}` for `t = r·q` computed without losing the phase for large `q`: the product is
/// split exactly (`fma`) and reduced modulo 2 before the multiplication by π.
fn cis_pi(r: f64, q: f64) -> Complex<f64> {
    let p = r * q;
    let e = r.mul_add(q, -p);
    let t = (p - 2.0 * (p / 2.0).round()) + e;
    let (s, c) = (PI * t).sin_cos();
    Complex::new(c, s)
}

/// Windowed DTFT of `x` at `n_points` frequencies equally spaced over `[lo, hi]` Hz,
/// by the chirp-z transform (Bluestein) — a zoom FFT without zero padding the full signal.
///
/// ```text
/// f_m  = lo + m·Δf,  Δf = (hi − lo)/(M − 1),  m = 0 … M−1
/// X(f) = Σ_{n=0}^{N−1} w[n] x[n] e^{−j2π f n / fs}
/// CZT:  with r = Δf/fs,  m·n = (m² + n² − (m−n)²)/2:
///       X_m = e^{−jπ r m²} Σ_n [w[n] x[n] e^{−j2π lo n/fs} e^{−jπ r n²}] · e^{+jπ r (m−n)²}
///       the sum is a linear convolution, done with complex FFTs of length
///       L = next_pow2(N + M − 1)                                  (cost O(L log L))
/// amplitude_m = 2|X_m| / Σw                                       (peak, signal unit)
/// ```
///
/// The resolution is still set by the window length (`ENBW · fs/N`); the zoom only samples the
/// DTFT more densely. Chirp phases are reduced exactly, so the result matches a direct DFT at
/// the same frequencies to ~1e-12 of `max |X|` (tested at 1e-9).
///
/// Reference: L. R. Rabiner, R. W. Schafer, C. M. Rader, "The chirp z-transform algorithm",
/// IEEE Trans. Audio Electroacoust. 17 (1969); scipy.signal.czt / zoom_fft.
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad `fs`, non-finite `lo`/`hi`, `hi < lo`, `hi == lo`
/// with more than one point, or `n_points == 0`; [`Error::TooShort`] for empty `x`;
/// [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// ```
/// use gearscope::spectral::{zoom_spectrum, Window};
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..1000)
///     .map(|i| 1.5 * (2.0 * std::f64::consts::PI * 123.4 * i as f64 / fs).sin())
///     .collect();
/// let z = zoom_spectrum(&x, fs, 123.0, 124.0, 11, Window::Hann).unwrap();
/// // 123.4 Hz lies on the zoom grid: the peak amplitude is exact up to the image's leakage.
/// assert!((z.amplitude[4] - 1.5).abs() < 1e-4);
/// assert!((z.frequencies[4] - 123.4).abs() < 1e-9);
/// ```
pub fn zoom_spectrum(
    x: &[f64],
    fs: f64,
    lo: f64,
    hi: f64,
    n_points: usize,
    window: Window,
) -> Result<ZoomSpectrum> {
    zoom_spectrum_with(&mut Planner::new(), x, fs, lo, hi, n_points, window)
}

/// [`zoom_spectrum`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`zoom_spectrum`].
pub fn zoom_spectrum_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    lo: f64,
    hi: f64,
    n_points: usize,
    window: Window,
) -> Result<ZoomSpectrum> {
    check_fs(fs)?;
    if !lo.is_finite() || !hi.is_finite() {
        return Err(Error::invalid(
            "lo/hi",
            format!("must be finite, got {lo}, {hi}"),
        ));
    }
    if n_points == 0 {
        return Err(Error::invalid("n_points", "must be ≥ 1"));
    }
    if hi < lo || (hi == lo && n_points > 1) {
        return Err(Error::invalid(
            "hi",
            format!("must be > lo = {lo} Hz, got {hi} Hz"),
        ));
    }
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: "zoom spectrum".into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite("x", x)?;

    let n = x.len();
    let m = n_points;
    let df = if m > 1 {
        (hi - lo) / (m - 1) as f64
    } else {
        0.0
    };
    let r = df / fs;
    let r0 = lo / fs;
    crate::error::check_elements(
        "n_points",
        2.0 * (n as f64 + m as f64),
        "the chirp-z transform",
    )?;
    let l = (n + m - 1).next_power_of_two();
    let w = planner.window(window, n);

    let zero = Complex::new(0.0, 0.0);
    let mut a = vec![zero; l];
    for (i, ((ai, xv), wv)) in a.iter_mut().zip(x).zip(w.iter()).enumerate() {
        let q = i as f64;
        // e^{−j2π r0 n} · e^{−jπ r n²}
        *ai = (xv * wv) * (cis_pi(2.0 * r0, q) * cis_pi(r, q * q)).conj();
    }
    let mut h = vec![zero; l];
    for (k, hk) in h.iter_mut().enumerate().take(m) {
        let q = k as f64;
        *hk = cis_pi(r, q * q);
    }
    for k in 1..n {
        let q = k as f64;
        h[l - k] = cis_pi(r, q * q);
    }

    let fwd = planner.complex_forward(l);
    let inv = planner.complex_inverse(l);
    let mut scratch = vec![
        zero;
        fwd.get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len())
    ];
    fwd.process_with_scratch(&mut a, &mut scratch);
    fwd.process_with_scratch(&mut h, &mut scratch);
    for (ai, hi) in a.iter_mut().zip(&h) {
        *ai *= hi;
    }
    inv.process_with_scratch(&mut a, &mut scratch);

    let inv_l = 1.0 / l as f64;
    let sum_w: f64 = w.iter().sum();
    let frequencies: Vec<f64> = (0..m).map(|k| lo + k as f64 * df).collect();
    let values: Vec<Complex<f64>> = a[..m]
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let q = k as f64;
            c * inv_l * cis_pi(r, q * q).conj()
        })
        .collect();
    let amplitude = values
        .iter()
        .zip(&frequencies)
        .map(|(v, f)| {
            let c = if *f == 0.0 || *f == fs / 2.0 {
                1.0
            } else {
                2.0
            };
            c * v.norm() / sum_w
        })
        .collect();
    Ok(ZoomSpectrum {
        frequencies,
        values,
        amplitude,
        window,
        resolution: df,
        fs,
        nperseg: n,
    })
}
