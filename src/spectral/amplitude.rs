//! Single-segment spectra: [`amplitude_spectrum`] (tone amplitudes) and [`periodogram`]
//! (scipy.signal.periodogram).

use serde::{Deserialize, Serialize};

use super::detrend::Detrend;
use super::plan::Planner;
use super::spectrum::{Spectrum, SpectrumKind};
use super::welch::{welch_with, Average, Scaling, WelchParams};
use super::window::Window;
use crate::signal::check_fs;
use crate::{Error, Result};
use realfft::num_complex::Complex;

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
    amplitude_spectrum_padded_with(planner, x, x.len(), fs, window, scaling, 0.0)
}

/// [`amplitude_spectrum_with`] of `x − offset`, the subtraction fused into the windowing
/// pass (for `offset = 0` the values are those of [`amplitude_spectrum_with`] bit for bit).
pub(crate) fn amplitude_spectrum_offset_with(
    planner: &mut Planner,
    x: &[f64],
    offset: f64,
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    amplitude_spectrum_padded_with(planner, x, x.len(), fs, window, scaling, offset)
}

/// [`amplitude_spectrum_with`] of `x` zero-padded to `nfft ≥ len(x)` samples (window over
/// the data, correction by its Σw): bins `k · fs / nfft`, `nperseg = len(x)`, the amplitude
/// form of `periodogram(x, nfft, Spectrum scaling)`. `nfft` below `len(x)` is raised to it.
/// `offset` is subtracted from every sample before windowing (`(x − offset)·w`).
pub(crate) fn amplitude_spectrum_padded_with(
    planner: &mut Planner,
    x: &[f64],
    nfft: usize,
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
    offset: f64,
) -> Result<Spectrum> {
    check_fs(fs)?;
    let n = x.len();
    let nfft = nfft.max(n);
    if n == 0 {
        return Err(Error::TooShort {
            analysis: "amplitude spectrum".into(),
            needed: 1,
            got: 0,
        });
    }
    // A work buffer from the planner's pool (no page faults, no zeroing: every element is
    // written before it is read; only the padding is zeroed). realfft uses its input as
    // scratch, hence the copy.
    let mut input = planner.real_work(nfft);
    input[n..].fill(0.0);
    // Windowed copy and finite check in one pass; the error's index comes from a rescan.
    let streamed = (n >= STREAMED_WINDOW_MIN)
        .then(|| window.periodic_iter(n))
        .flatten();
    let (finite, sum_w, sum_w2) = match streamed {
        Some(w) => windowed_streamed(input[..n].iter_mut().zip(x.iter().copied()), w, offset),
        None => {
            let w = planner.window(window, n);
            let (sum_w, sum_w2) = planner.window_sums(window, n);
            (windowed_copy(&mut input[..n], x, &w, offset), sum_w, sum_w2)
        }
    };
    if !finite {
        planner.recycle_real(input);
        return Err(crate::signal::check_finite("x", x)
            .err()
            .unwrap_or_else(|| Error::Internal("non-finite sample not found".into())));
    }
    spectrum_of_windowed(planner, input, n, fs, window, scaling, (sum_w, sum_w2))
}

/// [`amplitude_spectrum_padded_with`] of the first `n` values of `buf` (`n ≤ buf.len()`,
/// offset 0), windowed in place and zero-padded in place to `nfft`: for a caller whose
/// samples are not needed afterwards (the buffer goes to the planner's pool), no copy of
/// the record. The same values, bit for bit (the same products, the same FFT length); with
/// `buf`'s capacity ≥ `nfft` the padding needs no reallocation.
///
/// # Errors
/// As [`amplitude_spectrum_padded_with`].
pub(crate) fn amplitude_spectrum_padded_owned(
    planner: &mut Planner,
    mut buf: Vec<f64>,
    n: usize,
    nfft: usize,
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
) -> Result<Spectrum> {
    check_fs(fs)?;
    let n = n.min(buf.len());
    let nfft = nfft.max(n);
    if n == 0 {
        planner.recycle_real(buf);
        return Err(Error::TooShort {
            analysis: "amplitude spectrum".into(),
            needed: 1,
            got: 0,
        });
    }
    // The window in place, with the finite check and the window's sums on the way (the sums
    // in index order: those of `Planner::window_sums`, bit for bit).
    let pairs = buf[..n].iter_mut().map(|d| {
        let v = *d;
        (d, v)
    });
    let streamed = (n >= STREAMED_WINDOW_MIN)
        .then(|| window.periodic_iter(n))
        .flatten();
    let (finite, sum_w, sum_w2) = match streamed {
        Some(w) => windowed_streamed(pairs, w, 0.0),
        None => windowed_streamed(pairs, planner.window(window, n).iter().copied(), 0.0),
    };
    if !finite {
        // A finite sample times a window coefficient stays finite and a non-finite one does
        // not, so the first non-finite windowed value is at the record's first bad index.
        let e = crate::signal::check_finite("x", &buf[..n])
            .err()
            .unwrap_or_else(|| Error::Internal("non-finite sample not found".into()));
        planner.recycle_real(buf);
        return Err(e);
    }
    let sums = (sum_w, sum_w2);
    buf.truncate(n);
    buf.resize(nfft, 0.0);
    spectrum_of_windowed(planner, buf, n, fs, window, scaling, sums)
}

/// The amplitude spectrum from `input` (`nfft` values: the windowed record, `n` long, then
/// zeros; recycled into the planner's pool) with the window sums `(Σw, Σw²)`: the FFT, the
/// magnitudes scaled by `c_k / Σw`, and the [`Spectrum`] fields.
fn spectrum_of_windowed(
    planner: &mut Planner,
    mut input: Vec<f64>,
    n: usize,
    fs: f64,
    window: Window,
    scaling: AmplitudeScaling,
    (sum_w, sum_w2): (f64, f64),
) -> Result<Spectrum> {
    let nfft = input.len();
    let fft = planner.forward(nfft);
    let mut out = planner.complex_work(nfft / 2 + 1);
    let mut scratch = planner.complex_work(fft.get_scratch_len());
    let done = fft.process_with_scratch(&mut input, &mut out, &mut scratch);
    planner.recycle_real(input);
    planner.recycle_complex(scratch);
    if let Err(e) = done {
        planner.recycle_complex(out);
        return Err(Error::Internal(format!("real FFT: {e}")));
    }
    // c_k |X[k]| / Σw with c_k = 2 inside, 1 at DC and (even n) Nyquist; Rms divides the
    // interior by √2. √(re² + im²) rather than `norm` (libm hypot, several times slower); the
    // square overflows only for bins above ~1e154, far beyond any sensor range.
    let interior = match scaling {
        AmplitudeScaling::Peak => 2.0 / sum_w,
        AmplitudeScaling::Rms => std::f64::consts::SQRT_2 / sum_w,
    };
    let mut values = magnitudes(&out, interior);
    let edge = 1.0 / sum_w;
    values[0] = (out[0].re * out[0].re + out[0].im * out[0].im).sqrt() * edge;
    if nfft.is_multiple_of(2) && nfft > 1 {
        let z = out[nfft / 2];
        values[nfft / 2] = (z.re * z.re + z.im * z.im).sqrt() * edge;
    }
    planner.recycle_complex(out);
    Ok(Spectrum {
        frequencies: bin_frequencies(values.len(), fs, nfft),
        values,
        kind: match scaling {
            AmplitudeScaling::Peak => SpectrumKind::AmplitudePeak,
            AmplitudeScaling::Rms => SpectrumKind::AmplitudeRms,
        },
        window,
        resolution: fs / nfft as f64,
        enbw_hz: fs * sum_w2 / (sum_w * sum_w),
        fs,
        nperseg: n,
    })
}

/// `√(re² + im²) · scale` of every bin.
fn magnitudes(bins: &[Complex<f64>], scale: f64) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::has_avx2() {
        // SAFETY: the CPU has the features the function is compiled for (checked above).
        return unsafe { magnitudes_avx2(bins, scale) };
    }
    magnitudes_body(bins, scale)
}

/// [`magnitudes`] compiled for AVX2 ([`crate::cpu`]): the same operations, bit for
/// bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn magnitudes_avx2(bins: &[Complex<f64>], scale: f64) -> Vec<f64> {
    magnitudes_body(bins, scale)
}

#[inline(always)]
fn magnitudes_body(bins: &[Complex<f64>], scale: f64) -> Vec<f64> {
    bins.iter()
        .map(|z| (z.re * z.re + z.im * z.im).sqrt() * scale)
        .collect()
}

/// `k · fs / n` for `k = 0 … len − 1` (Hz), with an exact floating-point counter instead of
/// an integer-to-float conversion per bin (same values; integers are exact below 2^53).
pub(crate) fn bin_frequencies(len: usize, fs: f64, n: usize) -> Vec<f64> {
    let nf = n as f64;
    let mut k = -1.0;
    (0..len)
        .map(|_| {
            k += 1.0;
            k * fs / nf
        })
        .collect()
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

/// Windows at least this long are computed while the record is copied
/// ([`windowed_copy_streamed`]) instead of cached by the [`Planner`]: a cached 60 s,
/// 51.2 kHz window is 25 MB that must be written and page-faulted once and then held, while
/// computing it again costs a few multiplications per sample. Shorter windows (Welch
/// segments, used many times) stay cached.
const STREAMED_WINDOW_MIN: usize = 1 << 20;

/// `d[i] = (x[i] − offset)·w[i]`; `false` when `x` holds a NaN or infinity. The finite check
/// rides along (`v − v` is 0 for finite v, else NaN; 8 independent lanes so the loop
/// vectorises).
#[allow(clippy::eq_op)] // `v − v`: 0 for finite v, NaN for NaN/Inf (the finite check)
fn windowed_copy(d: &mut [f64], x: &[f64], w: &[f64], offset: f64) -> bool {
    let mut acc = [0.0f64; 8];
    let mut tail = 0.0;
    let mut dc = d.chunks_exact_mut(8);
    let mut xs = x.chunks_exact(8);
    let mut ws = w.chunks_exact(8);
    for ((d, xs), ws) in (&mut dc).zip(&mut xs).zip(&mut ws) {
        for j in 0..8 {
            acc[j] += xs[j] - xs[j];
            d[j] = (xs[j] - offset) * ws[j];
        }
    }
    let (d, xs, ws) = (dc.into_remainder(), xs.remainder(), ws.remainder());
    for ((d, &v), &w) in d.iter_mut().zip(xs).zip(ws) {
        tail += v - v;
        *d = (v - offset) * w;
    }
    tail == 0.0 && acc.iter().all(|&a| a == 0.0)
}

/// [`windowed_copy`] with the window's coefficients `w` computed on the way (the values
/// [`Planner::window`] would cache), returning also `(Σw, Σw²)` summed in index order as
/// [`Planner::window_sums`] does: the same numbers, bit for bit. `pairs` gives each
/// destination with its sample: a copy (`d.iter_mut().zip(x)`) or in place.
#[allow(clippy::eq_op)] // as in `windowed_copy`
fn windowed_streamed<'a>(
    pairs: impl Iterator<Item = (&'a mut f64, f64)>,
    w: impl Iterator<Item = f64>,
    offset: f64,
) -> (bool, f64, f64) {
    let mut finite = 0.0;
    let (mut sum_w, mut sum_w2) = (0.0, 0.0);
    for ((d, v), w) in pairs.zip(w) {
        finite += v - v;
        sum_w += w;
        sum_w2 += w * w;
        *d = (v - offset) * w;
    }
    (finite == 0.0, sum_w, sum_w2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The magnitudes are the same bits whichever compiled version runs (`crate::cpu`), and
    /// equal `|z|·scale` from `num_complex`'s `norm` to rounding.
    #[test]
    fn magnitude_versions_agree_bit_for_bit() {
        let mut rng = crate::random::Rng::new(9);
        let z: Vec<Complex<f64>> = (0..1001)
            .map(|_| Complex::new(rng.normal() * 1e3, rng.normal() * 1e-3))
            .collect();
        let (a, b) = (magnitudes(&z, 0.37), magnitudes_body(&z, 0.37));
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
        for (m, z) in a.iter().zip(&z) {
            assert!((m / (z.norm() * 0.37) - 1.0).abs() < 1e-15);
        }
    }

    fn record(n: usize) -> Vec<f64> {
        let mut r = crate::random::Rng::new(n as u64);
        (0..n).map(|_| r.normal()).collect()
    }

    /// The in-place path gives the copying path's spectrum bit for bit, with a cached window
    /// (short) and a streamed one (≥ 2²⁰ samples), padded or not.
    #[test]
    fn owned_spectrum_equals_the_borrowed_one_bit_for_bit() {
        let mut planner = Planner::new();
        for (n, nfft, window) in [
            (1000, 1000, Window::Hann),
            (1000, 1200, Window::FlatTop),
            (
                STREAMED_WINDOW_MIN + 6,
                STREAMED_WINDOW_MIN + 6,
                Window::Hann,
            ),
            (STREAMED_WINDOW_MIN + 6, 1_080_000, Window::Hann),
        ] {
            let x = record(n);
            let want = amplitude_spectrum_padded_with(
                &mut planner,
                &x,
                nfft,
                2.0,
                window,
                AmplitudeScaling::Peak,
                0.0,
            )
            .unwrap();
            let got = amplitude_spectrum_padded_owned(
                &mut planner,
                x,
                n,
                nfft,
                2.0,
                window,
                AmplitudeScaling::Peak,
            )
            .unwrap();
            assert_eq!(got.values.len(), want.values.len());
            assert!(
                got.values
                    .iter()
                    .zip(&want.values)
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "n {n}, nfft {nfft}"
            );
            assert_eq!(got.enbw_hz.to_bits(), want.enbw_hz.to_bits());
            assert_eq!(
                (got.nperseg, got.resolution),
                (want.nperseg, want.resolution)
            );
        }
    }

    /// A non-finite sample is refused with its own index, though the window has overwritten
    /// the samples by then (a Hann window's first coefficient is 0: ∞·0 is still NaN).
    #[test]
    fn owned_spectrum_names_the_first_non_finite_sample() {
        let mut planner = Planner::new();
        for (n, bad, v) in [(4096, 0, f64::INFINITY), (4096, 777, f64::NAN)] {
            let mut x = record(n);
            x[bad] = v;
            x[bad + 1000] = f64::NAN;
            let e = amplitude_spectrum_padded_owned(
                &mut planner,
                x,
                n,
                n,
                1.0,
                Window::Hann,
                AmplitudeScaling::Peak,
            );
            match e {
                Err(Error::NonFinite { index, .. }) => assert_eq!(index, bad),
                other => panic!("{other:?}"),
            }
        }
    }
}
