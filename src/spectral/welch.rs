//! Welch's averaged periodogram: [`welch`], [`csd`] and [`coherence`], matching
//! scipy.signal.welch / csd / coherence (one-sided, real input).

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::detrend::Detrend;
use super::plan::Planner;
use super::segments::{self, Combine, SegmentLayout};
use super::spectrum::{CrossSpectrum, Spectrum, SpectrumKind};
use super::window::Window;
use crate::signal::{check_finite, check_fs};
use crate::{Error, Result};

/// Output scaling of a power estimate (scipy `scaling=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Scaling {
    /// Power spectral density, unit²/Hz: `|X|² / (fs Σw²)`.
    #[default]
    Density,
    /// Power spectrum, unit²: `|X|² / (Σw)²`; a sine of amplitude A on a bin reads A²/2.
    Spectrum,
}

/// How segment periodograms are combined (scipy `average=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Average {
    /// Arithmetic mean.
    #[default]
    Mean,
    /// Median divided by scipy's `_median_bias(n_segments)`; robust to transients.
    Median,
}

/// Parameters of [`welch`], [`csd`] and [`coherence`] (scipy keywords).
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `window` | `Hann` (periodic) | segment window | any [`Window`] |
/// | `nperseg` | 256 | segment length, samples | 1 ≤ nperseg ≤ len(x) |
/// | `noverlap` | `None` = nperseg/2 | overlap between segments, samples | < nperseg |
/// | `nfft` | `None` = nperseg | FFT length (zero padding) | ≥ nperseg |
/// | `detrend` | `Constant` | per-segment trend removal | [`Detrend`] |
/// | `scaling` | `Density` | PSD or power spectrum | [`Scaling`] |
/// | `average` | `Mean` | segment combination | [`Average`] |
///
/// Unlike scipy, an `nperseg` longer than the signal is an error, not a warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct WelchParams {
    /// Segment window.
    pub window: Window,
    /// Segment length, samples.
    pub nperseg: usize,
    /// Overlap, samples; `None` means `nperseg / 2`.
    pub noverlap: Option<usize>,
    /// FFT length; `None` means `nperseg`.
    pub nfft: Option<usize>,
    /// Trend removed from each segment before windowing.
    pub detrend: Detrend,
    /// Density or spectrum scaling.
    pub scaling: Scaling,
    /// Mean or median over segments.
    pub average: Average,
}

impl Default for WelchParams {
    fn default() -> Self {
        Self::new(256)
    }
}

impl WelchParams {
    /// scipy defaults with the given segment length.
    pub fn new(nperseg: usize) -> Self {
        WelchParams {
            window: Window::Hann,
            nperseg,
            noverlap: None,
            nfft: None,
            detrend: Detrend::Constant,
            scaling: Scaling::Density,
            average: Average::Mean,
        }
    }

    /// Checks the parameters against a signal of `len` samples and returns the segment layout.
    pub(crate) fn layout(&self, len: usize) -> Result<SegmentLayout> {
        if self.nperseg == 0 {
            return Err(Error::invalid("nperseg", "segment length must be ≥ 1"));
        }
        if len < self.nperseg {
            return Err(Error::TooShort {
                analysis: format!("welch with nperseg = {}", self.nperseg),
                needed: self.nperseg,
                got: len,
            });
        }
        let noverlap = self.noverlap.unwrap_or(self.nperseg / 2);
        if noverlap >= self.nperseg {
            return Err(Error::invalid(
                "noverlap",
                format!("must be < nperseg = {}, got {noverlap}", self.nperseg),
            ));
        }
        let nfft = self.nfft.unwrap_or(self.nperseg);
        if nfft < self.nperseg {
            return Err(Error::invalid(
                "nfft",
                format!("must be ≥ nperseg = {}, got {nfft}", self.nperseg),
            ));
        }
        crate::error::check_elements("nfft", nfft as f64, "each segment's spectrum")?;
        Ok(SegmentLayout::new(len, self.nperseg, noverlap, nfft))
    }
}

/// Scale factor and kind for `scaling` with window `w`.
fn scale(scaling: Scaling, w: &[f64], fs: f64) -> (f64, SpectrumKind) {
    match scaling {
        Scaling::Density => (
            1.0 / (fs * w.iter().map(|v| v * v).sum::<f64>()),
            SpectrumKind::Psd,
        ),
        Scaling::Spectrum => (
            1.0 / w.iter().sum::<f64>().powi(2),
            SpectrumKind::PowerSpectrum,
        ),
    }
}

/// One-sided factor of bin `k`: 1 at DC and (even `nfft`) Nyquist, else 2.
pub(crate) fn one_sided_factor(k: usize, nfft: usize) -> f64 {
    if k == 0 || (nfft.is_multiple_of(2) && k == nfft / 2) {
        1.0
    } else {
        2.0
    }
}

fn frequencies(nbins: usize, nfft: usize, fs: f64) -> Vec<f64> {
    (0..nbins).map(|k| k as f64 * fs / nfft as f64).collect()
}

fn check_input(x: &[f64], fs: f64, name: &str) -> Result<()> {
    check_fs(fs)?;
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: "welch".into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite(name, x)
}

/// Welch power spectral density (or power spectrum) estimate, as `scipy.signal.welch`.
///
/// ```text
/// x_s[n]  = detrend(x[s·step + n]) · w[n],          step = nperseg − noverlap, full segments only
/// X_s[k]  = Σ_n x_s[n] e^{−j2πkn/nfft},             k = 0 … nfft/2
/// P[k]    = c_k · avg_s |X_s[k]|² · S
///   S     = 1 / (fs Σw²)   (Density, unit²/Hz)   or   1 / (Σw)²   (Spectrum, unit²)
///   c_k   = 1 at DC and, for even nfft, at Nyquist; 2 otherwise
///   avg   = mean, or median / median_bias(n_segments)
/// f[k]    = k · fs / nfft                                                             (Hz)
/// ```
///
/// `fs` in Hz. Reference: scipy.signal.welch (scipy 1.17); agreement to rtol 1e-9 is tested
/// against fixtures in `fixtures/scipy/`.
///
/// # Errors
/// [`Error::InvalidParameter`] for `fs` ≤ 0 or non-finite, `nperseg == 0`,
/// `noverlap ≥ nperseg` or `nfft < nperseg`; [`Error::TooShort`] when `x` is empty or shorter
/// than `nperseg`; [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// The PSD integrates to the signal's mean power (Parseval, up to window/segment effects):
/// ```
/// use gearscope::spectral::{welch, WelchParams};
/// let fs = 100.0;
/// let x: Vec<f64> = (0..4096).map(|i| if (i * 7919) % 13 < 6 { 1.0 } else { -1.0 }).collect();
/// let p = welch(&x, fs, &WelchParams::new(256)).unwrap();
/// assert_eq!(p.len(), 129);
/// let power: f64 = p.values.iter().sum::<f64>() * p.resolution;
/// let var = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
/// assert!((power / var - 1.0).abs() < 0.1);
/// ```
pub fn welch(x: &[f64], fs: f64, params: &WelchParams) -> Result<Spectrum> {
    welch_with(&mut Planner::new(), x, fs, params)
}

/// [`welch`] with a caller-owned [`Planner`] (plans and windows reused across calls).
///
/// # Errors
/// As [`welch`].
pub fn welch_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &WelchParams,
) -> Result<Spectrum> {
    check_input(x, fs, "x")?;
    let layout = params.layout(x.len())?;
    let combine = match params.average {
        Average::Mean => Combine::Mean,
        Average::Median => Combine::Median,
    };
    let mut p = segments::power(planner, x, layout, params.window, params.detrend, combine);
    let w = planner.window(params.window, layout.nperseg);
    let (s, kind) = scale(params.scaling, &w, fs);
    let bias = match params.average {
        Average::Median if layout.n_segments > 1 => segments::median_bias(layout.n_segments),
        _ => 1.0,
    };
    for (k, v) in p.iter_mut().enumerate() {
        *v *= s * one_sided_factor(k, layout.nfft) / bias;
    }
    Ok(spectrum(p, kind, params.window, fs, layout, &w))
}

fn spectrum(
    values: Vec<f64>,
    kind: SpectrumKind,
    window: Window,
    fs: f64,
    layout: SegmentLayout,
    w: &[f64],
) -> Spectrum {
    Spectrum {
        frequencies: frequencies(values.len(), layout.nfft, fs),
        values,
        kind,
        window,
        resolution: fs / layout.nfft as f64,
        enbw_hz: enbw_hz(w, fs),
        fs,
        nperseg: layout.nperseg,
    }
}

pub(crate) fn enbw_hz(w: &[f64], fs: f64) -> f64 {
    let s1: f64 = w.iter().sum();
    let s2: f64 = w.iter().map(|v| v * v).sum();
    fs * s2 / (s1 * s1)
}

/// Cross spectral density (or cross power spectrum) by Welch's method, as `scipy.signal.csd`.
///
/// ```text
/// Pxy[k] = c_k · avg_s conj(X_s[k]) · Y_s[k] · S          (S, c_k, avg as in welch)
/// ```
///
/// The median average takes the median of real and imaginary parts separately (scipy).
/// Units: unit_x·unit_y/Hz (Density) or unit_x·unit_y (Spectrum). `csd(x, x)` equals
/// [`welch`]`(x)`. For an H1 estimate of the system `x → y`: `H1 = Pxy / Pxx`.
///
/// # Errors
/// As [`welch`]; also [`Error::LengthMismatch`] when `x` and `y` differ in length (scipy
/// zero-pads the shorter one; we refuse).
///
/// # Example
/// ```
/// use gearscope::spectral::{csd, welch, WelchParams};
/// let x: Vec<f64> = (0..2048).map(|i| ((i * i) % 17) as f64 - 8.0).collect();
/// let y: Vec<f64> = x.iter().map(|v| -3.0 * v).collect();
/// let p = WelchParams::new(128);
/// let pxy = csd(&x, &y, 1.0, &p).unwrap();
/// let pxx = welch(&x, 1.0, &p).unwrap();
/// for (c, a) in pxy.values.iter().zip(&pxx.values) {
///     assert!((c.re + 3.0 * a).abs() <= 1e-9 * a.abs().max(1e-12) && c.im.abs() < 1e-9 * a.abs().max(1.0));
/// }
/// ```
pub fn csd(x: &[f64], y: &[f64], fs: f64, params: &WelchParams) -> Result<CrossSpectrum> {
    csd_with(&mut Planner::new(), x, y, fs, params)
}

/// [`csd`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`csd`].
pub fn csd_with(
    planner: &mut Planner,
    x: &[f64],
    y: &[f64],
    fs: f64,
    params: &WelchParams,
) -> Result<CrossSpectrum> {
    check_input(x, fs, "x")?;
    check_input(y, fs, "y")?;
    if x.len() != y.len() {
        return Err(Error::LengthMismatch {
            what: "csd: y versus x".into(),
            expected: x.len(),
            got: y.len(),
        });
    }
    let layout = params.layout(x.len())?;
    let combine = match params.average {
        Average::Mean => Combine::Mean,
        Average::Median => Combine::Median,
    };
    let mut p = segments::cross(
        planner,
        x,
        y,
        layout,
        params.window,
        params.detrend,
        combine,
    );
    let w = planner.window(params.window, layout.nperseg);
    let (s, kind) = scale(params.scaling, &w, fs);
    let bias = match params.average {
        Average::Median if layout.n_segments > 1 => segments::median_bias(layout.n_segments),
        _ => 1.0,
    };
    for (k, v) in p.iter_mut().enumerate() {
        *v *= s * one_sided_factor(k, layout.nfft) / bias;
    }
    Ok(CrossSpectrum {
        frequencies: frequencies(p.len(), layout.nfft, fs),
        values: p,
        kind,
        window: params.window,
        resolution: fs / layout.nfft as f64,
        enbw_hz: enbw_hz(&w, fs),
        fs,
        nperseg: layout.nperseg,
    })
}

/// Magnitude-squared coherence, as `scipy.signal.coherence`.
///
/// ```text
/// Cxy[k] = |Pxy[k]|² / (Pxx[k] · Pyy[k])        (dimensionless, 0 … 1)
/// ```
///
/// `Pxx`, `Pyy`, `Pxy` are Welch estimates with the given parameters; like scipy, the
/// average is always the mean (`params.average` is ignored) and `scaling` cancels.
/// With a single segment the coherence is identically 1.
///
/// # Errors
/// As [`csd`].
///
/// # Example
/// ```
/// use gearscope::spectral::{coherence, WelchParams};
/// let x: Vec<f64> = (0..4096).map(|i| ((i * 7919) % 101) as f64 - 50.0).collect();
/// let y: Vec<f64> = x.iter().map(|v| 2.0 * v).collect();
/// let c = coherence(&x, &y, 1000.0, &WelchParams::new(256)).unwrap();
/// assert!(c.values.iter().skip(1).all(|v| (v - 1.0).abs() < 1e-9));
/// ```
pub fn coherence(x: &[f64], y: &[f64], fs: f64, params: &WelchParams) -> Result<Spectrum> {
    coherence_with(&mut Planner::new(), x, y, fs, params)
}

/// [`coherence`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`csd`].
pub fn coherence_with(
    planner: &mut Planner,
    x: &[f64],
    y: &[f64],
    fs: f64,
    params: &WelchParams,
) -> Result<Spectrum> {
    let p = WelchParams {
        average: Average::Mean,
        ..*params
    };
    let pxy = csd_with(planner, x, y, fs, &p)?;
    let pxx = welch_with(planner, x, fs, &p)?;
    let pyy = welch_with(planner, y, fs, &p)?;
    let values: Vec<f64> = pxy
        .values
        .iter()
        .zip(pxx.values.iter().zip(&pyy.values))
        .map(|(c, (a, b)): (&Complex<f64>, _)| c.norm_sqr() / a / b)
        .collect();
    Ok(Spectrum {
        values,
        kind: SpectrumKind::Coherence,
        ..pxx
    })
}
