//! Spectral analysis: windows, FFT planner, amplitude spectrum, periodogram, Welch PSD / CSD /
//! coherence, zoom spectrum (chirp-z) and peak finding.
//!
//! ## Conventions
//! * Input is real; every spectrum is **one-sided**, bins `k = 0 … nfft/2` at `k · fs / nfft`
//!   Hz. Power spectra double every bin except DC and (even `nfft`) Nyquist, as scipy.
//! * FFTs are unnormalised (realfft / RustFFT); each function documents its scaling.
//! * Windows are periodic (DFT-even), like `scipy.signal.get_window(…, fftbins=True)`.
//! * scipy names and keywords: [`welch`], [`csd`], [`coherence`], [`periodogram`],
//!   [`detrend`]; `fs`, `nperseg`, `noverlap`, `nfft`, [`Detrend`], [`Scaling`], [`Average`].
//!   Unlike scipy, `nperseg > len(x)` is an error rather than a warning, and `csd` refuses
//!   inputs of different lengths.
//! * Every FFT-using function has a `*_with(&mut Planner, …)` form that reuses plans, windows
//!   and buffers; the plain form makes a temporary [`Planner`]. Large Welch-type averages
//!   spread segments over [`Planner::threads`] scoped threads (results independent of the
//!   thread count); use [`Planner::with_threads`]`(1)` to stay on the calling thread.
//!
//! ## For scipy users
//!
//! | scipy | gearscope | difference |
//! |---|---|---|
//! | `get_window(w, n)` | [`Window::coefficients`] | five cosine-sum windows only |
//! | `welch(x, fs, window, nperseg, …)` | [`welch`]`(x, fs, &WelchParams)` | one-sided only |
//! | `csd(x, y, …)` | [`csd`] | `conj(X)·Y`, same as scipy; equal lengths required |
//! | `coherence(x, y, …)` | [`coherence`] | — |
//! | `periodogram(x, fs, …)` | [`periodogram`] | one-sided only |
//! | `detrend(x, type)` | [`detrend`] | no breakpoints |
//! | `zoom_fft` / `czt` | [`zoom_spectrum`] | windowed, amplitude-scaled |
//! | `find_peaks` | [`find_peaks`] | spectral lines: n strongest, interpolated, scallop-corrected |
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `window.rs` | [`Window`]: coefficients, coherent gain, ENBW, DTFT kernel |
//! | `plan.rs` | [`Planner`]: cached FFT plans and windows |
//! | `fourstep.rs` | [`FourStepReal`]: real FFT of long lengths, planned in `O(√n)` |
//! | `spectrum.rs` | [`Spectrum`], [`SpectrumKind`], [`CrossSpectrum`] |
//! | `detrend.rs` | [`Detrend`], [`detrend`] |
//! | `segments.rs` | segment layout and allocation-free segment averaging (internal) |
//! | `amplitude.rs` | [`amplitude_spectrum`], [`periodogram`] |
//! | `welch.rs` | [`WelchParams`], [`welch`], [`csd`], [`coherence`] |
//! | `zoom.rs` | [`zoom_spectrum`], [`ZoomSpectrum`] |
//! | `peaks.rs` | [`find_peaks`], [`Peak`] |

mod amplitude;
mod detrend;
mod fourstep;
pub(crate) mod peaks;
mod plan;
mod segments;
mod spectrum;
mod welch;
mod window;
mod zoom;

pub use amplitude::{
    amplitude_spectrum, amplitude_spectrum_with, periodogram, periodogram_with, AmplitudeScaling,
    PeriodogramParams,
};
pub(crate) use amplitude::{
    amplitude_spectrum_offset_with, amplitude_spectrum_padded_owned, amplitude_spectrum_padded_with,
};
pub use detrend::{detrend, detrend_in_place, Detrend};
pub use fourstep::{FourStepReal, FOUR_STEP_MIN};
pub use peaks::{find_peaks, Peak};
pub use plan::Planner;
pub use realfft::num_complex::Complex;
pub use spectrum::{CrossSpectrum, Spectrum, SpectrumKind};
pub use welch::{
    coherence, coherence_with, csd, csd_with, welch, welch_with, Average, Scaling, WelchParams,
};
pub use window::Window;
pub use zoom::{zoom_spectrum, zoom_spectrum_with, ZoomSpectrum};

/// Whether `n ≥ 1` has no prime factor above `largest_prime` (`n`'s FFT is then built of
/// RustFFT's butterflies, without Rader or Bluestein stages); `false` for 0.
///
/// ```text
/// is_smooth(3_072_000, 5) = true (2¹⁴·3·5³),  is_smooth(2 · 7, 5) = false
/// ```
pub(crate) fn is_smooth(mut n: usize, largest_prime: usize) -> bool {
    if n == 0 {
        return false;
    }
    for p in 2..=largest_prime {
        while n.is_multiple_of(p) {
            n /= p;
        }
    }
    n == 1
}
