//! Single-segment spectra: [`amplitude_spectrum`] (tone amplitudes) and [`periodogram`]
//! (scipy.signal.periodogram).

use serde::{Deserialize, Serialize};

use super::detrend::Detrend;
use super::plan::Planner;
use super::spectrum::{Spectrum, SpectrumKind};
use super::welch::{one_sided_factor, welch_with, Average, Scaling, WelchParams};
use super::window::Window;
use crate::signal::{check_finite, check_fs};
use crate::{Error, Result};

/// Amplitude scaling of [`amplitude_spectrum`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AmplitudeScaling {
    /// A sine of amplitude A on a bin reads A.
    #[default]
    Peak,
    /// A sine of amplitude A on a bin reads A/√2.
    Rms,
}

/// One-sided amplitude spectrum of the whole of `x`, corrected for the window's coherent gain.
///
/// ```text
/// X[k] = Σ_n w[n] x[n] e^{−j2πkn/N},        N = len(x), k = 0 … N/2,   f[k] = k·fs/N (Hz)
/// Peak: A[k] = c_k |X[k]| / Σw               c_k = 1 at DC and (even N) Nyquist, else 2
/// Rms:  A[k] = c_k |X[k]| / Σw / √2 at interior bins;  |X[k]| / Σw at DC and Nyquist
/// ```
///
/// A sine `A sin(2πft)` with `f` on a bin reads `A` (Peak) or `A/√2` (Rms) in the signal's
/// unit; between bins it reads `A·|K(δ)|` (scallop loss, see [`Window::kernel`]), which
/// [`find_peaks`](super::find_peaks) corrects. No detrending. `enbw_hz = ENBW_bins · fs / N`.
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad `fs`; [`Error::TooShort`] for empty `x`;
/// [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// ```
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// let (fs, n) = (1024.0, 1024);
/// let x: Vec<f64> = (0..n)
///     .map(|i| 0.5 + 3.0 * (2.0 * std::f64::consts::PI * 100.0 * i as f64 / fs).cos())
///     .collect();
/// let s = amplitude_spectrum(&x, fs, Window::FlatTop, AmplitudeScaling::Rms).unwrap();
/// assert!((s.values[100] - 3.0 / 2f64.sqrt()).abs() < 1e-9);
/// assert!((s.values[0] - 0.5).abs() < 1e-9);
/// ```
pub fn amplitude_spectrum(
    x: &[f64],
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    amplitude_spectrum_with(&mut Planner::new(), x, fs, window, scaling)
}

/// [`amplitude_spectrum`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`amplitude_spectrum`].
pub fn amplitude_spectrum_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    check_fs(fs)?;
    let n = x.len();
    if n == 0 {
        return Err(Error::TooShort {
            analysis: "amplitude spectrum".into(),
            needed: 1,
            got: 0,
        });
    }
    check_finite("x", x)?;
    let w = planner.window(window, n);
    let fft = planner.forward(n);
    // One pass: windowed copy, Σw and Σw² (for the coherent gain and the ENBW).
    let mut input = planner.real_buffer(n);
    let (mut sum_w, mut sum_w2) = (0.0, 0.0);
    for ((d, v), w) in input.iter_mut().zip(x).zip(w.iter()) {
        *d = v * w;
        sum_w += w;
        sum_w2 += w * w;
    }
    let mut out = planner.complex_buffer(n / 2 + 1);
    let mut scratch = planner.complex_buffer(fft.get_scratch_len());
    let done = fft.process_with_scratch(&mut input, &mut out, &mut scratch);
    planner.recycle_real(input);
    planner.recycle_complex(scratch);
    done.map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
    let values = out
        .iter()
        .enumerate()
        .map(|(k, z)| {
            let c = one_sided_factor(k, n);
            // √(re² + im²) rather than `norm` (libm hypot, several times slower); the square
            // overflows only for bins above ~1e154, i.e. samples far beyond any sensor range.
            let a = c * (z.re * z.re + z.im * z.im).sqrt() / sum_w;
            match scaling {
                AmplitudeScaling::Rms if c == 2.0 => a / std::f64::consts::SQRT_2,
                _ => a,
            }
        })
        .collect::<Vec<_>>();
    planner.recycle_complex(out);
    Ok(Spectrum {
        frequencies: (0..values.len())
            .map(|k| k as f64 * fs / n as f64)
            .collect(),
        values,
        kind: match scaling {
            AmplitudeScaling::Peak => SpectrumKind::AmplitudePeak,
            AmplitudeScaling::Rms => SpectrumKind::AmplitudeRms,
        },
        window,
        resolution: fs / n as f64,
        enbw_hz: fs * sum_w2 / (sum_w * sum_w),
        fs,
        nperseg: n,
    })
}

/// Parameters of [`periodogram`] (scipy keywords).
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `window` | `Rectangular` (scipy `'boxcar'`) | window over the whole signal | any [`Window`] |
/// | `nfft` | `None` = len(x) | FFT length; shorter than `x` truncates `x`, longer zero-pads | ≥ 1 |
/// | `detrend` | `Constant` | trend removal | [`Detrend`] |
/// | `scaling` | `Density` | PSD or power spectrum | [`Scaling`] |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PeriodogramParams {
    /// Window over the (possibly truncated) signal.
    pub window: Window,
    /// FFT length; `None` means `len(x)`.
    pub nfft: Option<usize>,
    /// Trend removed before windowing.
    pub detrend: Detrend,
    /// Density or spectrum scaling.
    pub scaling: Scaling,
}

impl Default for PeriodogramParams {
    fn default() -> Self {
        PeriodogramParams {
            window: Window::Rectangular,
            nfft: None,
            detrend: Detrend::Constant,
            scaling: Scaling::Density,
        }
    }
}

/// Periodogram (single-segment PSD or power spectrum), as `scipy.signal.periodogram`.
///
/// ```text
/// nfft = None:        nperseg = len(x)
/// nfft ≥ len(x):      nperseg = len(x), zero-padded to nfft
/// nfft < len(x):      x truncated to its first nfft samples, nperseg = nfft
/// P[k] = c_k |Σ_n w[n] detrend(x)[n] e^{−j2πkn/nfft}|² · S
///   S = 1/(fs Σw²) (Density, unit²/Hz) or 1/(Σw)² (Spectrum, unit²);  c_k as in welch
/// ```
///
/// Reference: scipy.signal.periodogram (scipy 1.17); tested against fixtures at rtol 1e-9.
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad `fs` or `nfft == 0`; [`Error::TooShort`] for empty
/// `x`; [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// Parseval: with no window, no detrend and no padding, Σ P · Δf equals mean(x²).
/// ```
/// use gearscope::spectral::{periodogram, Detrend, PeriodogramParams};
/// let x: Vec<f64> = (0..1000).map(|i| ((i * 31 % 17) as f64).sqrt()).collect();
/// let p = PeriodogramParams { detrend: Detrend::None, ..Default::default() };
/// let s = periodogram(&x, 50.0, &p).unwrap();
/// let power: f64 = s.values.iter().sum::<f64>() * s.resolution;
/// let ms = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
/// assert!((power - ms).abs() < 1e-9 * ms);
/// ```
pub fn periodogram(x: &[f64], fs: f64, params: &PeriodogramParams) -> Result<Spectrum> {
    periodogram_with(&mut Planner::new(), x, fs, params)
}

/// [`periodogram`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`periodogram`].
pub fn periodogram_with(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    params: &PeriodogramParams,
) -> Result<Spectrum> {
    check_fs(fs)?;
    if x.is_empty() {
        return Err(Error::TooShort {
            analysis: "periodogram".into(),
            needed: 1,
            got: 0,
        });
    }
    let (x, nfft) = match params.nfft {
        Some(0) => return Err(Error::invalid("nfft", "must be ≥ 1")),
        None => (x, x.len()),
        Some(n) if n >= x.len() => (x, n),
        Some(n) => (&x[..n], n),
    };
    let wp = WelchParams {
        window: params.window,
        nperseg: x.len(),
        noverlap: Some(0),
        nfft: Some(nfft),
        detrend: params.detrend,
        scaling: params.scaling,
        average: Average::Mean,
    };
    welch_with(planner, x, fs, &wp)
}
