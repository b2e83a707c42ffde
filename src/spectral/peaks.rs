//! [`find_peaks`]: the strongest spectral lines, with interpolated frequency and
//! scallop-corrected amplitude.

use serde::{Deserialize, Serialize};

use super::spectrum::{Spectrum, SpectrumKind};

/// One spectral line found by [`find_peaks`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Interpolated frequency, Hz: `f[bin] + offset · resolution`.
    pub frequency: f64,
    /// Scallop-corrected amplitude. Unit by spectrum kind: `AmplitudePeak`/`AmplitudeRms` →
    /// the tone's peak/RMS amplitude (signal unit); `PowerSpectrum` → the tone's power A²/2
    /// (unit²); `Psd` → the tone's power, corrected density × ENBW (unit²); `Coherence` →
    /// the raw bin value (no correction).
    pub amplitude: f64,
    /// Index of the local-maximum bin.
    pub bin: usize,
    /// Interpolated offset from `bin`, in bins of the spectrum, in [−0.5, 0.5].
    pub offset: f64,
    /// The uncorrected value of the spectrum at `bin` (spectrum units).
    pub raw: f64,
}

/// The `n` strongest local maxima of `spectrum` (within `band = (lo, hi)` Hz if given),
/// strongest first, each refined by fitting the window's amplitude kernel.
///
/// ```text
/// local maximum:  m[k−1] < m[k] ≥ m[k+1]        m = values (amplitude kinds) or √values (power)
/// distinct:       a maximum within the main-lobe half-width (Window::main_lobe_half_width,
///                 in window bins) of a stronger accepted peak is dropped
/// refinement:     (A, δ) = argmin Σ_{j=−1..1} (m[k+j] − A |K((j − δ)/s)|)²,   δ ∈ [−½, ½]
///                 K = Window::kernel, s = spectrum bins per window bin = fs / (nperseg · Δf)
/// frequency:      f[k] + δ Δf
/// ```
///
/// For a single tone the model is exact up to the kernel's large-N approximation (relative
/// O((πν/N)²)) and the leakage of the tone's negative-frequency image, so the amplitude and
/// frequency are recovered for any offset between bins: tested to 0.1 % / 0.01 bin for the
/// flat-top and 0.5 % for Hann over offsets 0…1 bin (Hann's uncorrected worst case is −15 %).
/// For Hann the fit reproduces the closed form `δ = (2α − 1)/(α + 1)`, `α = m[k+1]/m[k]`.
/// Bins at the ends of the spectrum are reported uncorrected. Close tones (within a main lobe)
/// bias each other; noise biases the fit by roughly its share of the bin.
///
/// Reference: windows and scallop loss as in Harris (1978); the kernel fit generalises
/// Grandke's interpolated-FFT method (IEEE Trans. Instrum. Meas. 32, 1983).
///
/// # Example
/// ```
/// use gearscope::spectral::{amplitude_spectrum, find_peaks, AmplitudeScaling, Window};
/// let (fs, n) = (1000.0, 4096);
/// let f0 = 200.0 + 0.37 * fs / n as f64; // 0.37 bin off the grid
/// let x: Vec<f64> = (0..n)
///     .map(|i| 2.0 * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs).sin())
///     .collect();
/// let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let p = find_peaks(&s, 1, None);
/// assert!((p[0].amplitude - 2.0).abs() < 2.0 * 1e-3);
/// assert!((p[0].frequency - f0).abs() < 0.01 * s.resolution);
/// assert!(p[0].raw < 1.9); // scallop loss before correction
/// ```
pub fn find_peaks(spectrum: &Spectrum, n: usize, band: Option<(f64, f64)>) -> Vec<Peak> {
    let len = spectrum.len();
    if n == 0 || len == 0 {
        return Vec::new();
    }
    let power = matches!(
        spectrum.kind,
        SpectrumKind::Psd | SpectrumKind::PowerSpectrum
    );
    // Magnitudes are read on demand: a narrow band of a long spectrum touches only its bins.
    let values = &spectrum.values;
    let mag = |k: usize| -> f64 {
        if power {
            values[k].max(0.0).sqrt()
        } else {
            values[k]
        }
    };
    let (a, b) = match band {
        Some((lo, hi)) => spectrum.band_indices(lo, hi),
        None => (0, len),
    };
    let mut maxima: Vec<usize> = (a..b)
        .filter(|&k| (k == 0 || mag(k) > mag(k - 1)) && (k + 1 == len || mag(k) >= mag(k + 1)))
        .collect();
    maxima.sort_by(|&i, &j| mag(j).total_cmp(&mag(i)).then(i.cmp(&j)));

    let scale = bins_per_window_bin(spectrum);
    let exclusion = spectrum.window.main_lobe_half_width() as f64 * scale;
    let mut accepted: Vec<usize> = Vec::with_capacity(n);
    for k in maxima {
        if accepted.len() == n {
            break;
        }
        if accepted
            .iter()
            .all(|&q| (q as f64 - k as f64).abs() >= exclusion)
        {
            accepted.push(k);
        }
    }

    let mut peaks: Vec<Peak> = accepted
        .into_iter()
        .map(|k| {
            let (delta, amp) = if spectrum.kind == SpectrumKind::Coherence || k == 0 || k + 1 == len
            {
                (0.0, mag(k))
            } else {
                refine(spectrum, [mag(k - 1), mag(k), mag(k + 1)], scale)
            };
            let amplitude = match spectrum.kind {
                SpectrumKind::PowerSpectrum => amp * amp,
                SpectrumKind::Psd => amp * amp * spectrum.enbw_hz,
                _ => amp,
            };
            Peak {
                frequency: spectrum.frequencies[k] + delta * spectrum.resolution,
                amplitude,
                bin: k,
                offset: delta,
                raw: spectrum.values[k],
            }
        })
        .collect();
    // Report strongest first by the corrected amplitude (selection above uses raw bins).
    peaks.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    peaks
}

/// Spectrum bins per window bin (`nfft / nperseg` for a zero-padded FFT, 1 without padding).
fn bins_per_window_bin(s: &Spectrum) -> f64 {
    if s.nperseg == 0 || s.resolution.is_nan() || s.resolution <= 0.0 {
        return 1.0;
    }
    s.fs / (s.nperseg as f64 * s.resolution)
}

/// Least-squares fit of `A |K((j − δ)/s)|` to three magnitudes; returns `(δ, A)`.
fn refine(spectrum: &Spectrum, m: [f64; 3], scale: f64) -> (f64, f64) {
    let w = spectrum.window;
    let fit = |d: f64| -> (f64, f64) {
        let k: [f64; 3] = if (scale - 1.0).abs() < 1e-12 {
            w.kernel_triplet(d).map(f64::abs)
        } else {
            std::array::from_fn(|i| w.kernel((i as f64 - 1.0 - d) / scale).abs())
        };
        let kk: f64 = k.iter().map(|v| v * v).sum();
        let a = if kk > 0.0 {
            m.iter().zip(&k).map(|(m, k)| m * k).sum::<f64>() / kk
        } else {
            0.0
        };
        let r = m.iter().zip(&k).map(|(m, k)| (m - a * k).powi(2)).sum();
        (r, a)
    };
    // Coarse grid, then golden-section search in the bracket around the best grid point.
    const GRID: usize = 64;
    let step = 1.0 / GRID as f64;
    // One fit per grid point (a comparator calling `fit` would evaluate each point twice).
    let best = (0..=GRID)
        .map(|i| {
            let d = -0.5 + i as f64 * step;
            (fit(d).0, d)
        })
        .min_by(|p, q| p.0.total_cmp(&q.0))
        .map_or(0.0, |p| p.1);
    let (mut lo, mut hi) = ((best - step).max(-0.5), (best + step).min(0.5));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = hi - g * (hi - lo);
    let mut d = lo + g * (hi - lo);
    let (mut fc, mut fd) = (fit(c).0, fit(d).0);
    // 60 steps shrink the 2/64-wide bracket by 0.618^60 ≈ 3e-13, to ~1e-14 bin.
    for _ in 0..60 {
        if fc < fd {
            hi = d;
            d = c;
            fd = fc;
            c = hi - g * (hi - lo);
            fc = fit(c).0;
        } else {
            lo = c;
            c = d;
            fc = fd;
            d = lo + g * (hi - lo);
            fd = fit(d).0;
        }
    }
    let delta = 0.5 * (lo + hi);
    (delta, fit(delta).1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::Window;

    fn synthetic(window: Window, delta: f64, amp: f64) -> Spectrum {
        // Exact single-tone model spectrum (large-N kernel) at bins 0..40, tone at 20 + δ.
        let values = (0..40)
            .map(|k| amp * window.kernel(k as f64 - 20.0 - delta).abs())
            .collect();
        Spectrum {
            frequencies: (0..40).map(|k| k as f64).collect(),
            values,
            kind: SpectrumKind::AmplitudePeak,
            window,
            resolution: 1.0,
            enbw_hz: window.enbw_bins(1000),
            fs: 1000.0,
            nperseg: 1000,
        }
    }

    #[test]
    fn hann_fit_reproduces_closed_form_ratio() {
        for delta in [-0.45, -0.2, 0.0, 0.13, 0.31, 0.49] {
            let s = synthetic(Window::Hann, delta, 1.0);
            let p = find_peaks(&s, 1, None)[0];
            let k = p.bin;
            // Closed form (Hann, continuous kernel): δ = (2α − 1)/(α + 1) towards the larger
            // neighbour, α = m[k±1]/m[k].
            let (side, nb) = if s.values[k + 1] >= s.values[k - 1] {
                (1.0, s.values[k + 1])
            } else {
                (-1.0, s.values[k - 1])
            };
            let alpha = nb / s.values[k];
            let closed = side * (2.0 * alpha - 1.0) / (alpha + 1.0);
            let want = 20.0 + delta - k as f64;
            assert!(
                (closed - want).abs() < 1e-12,
                "closed form {closed} vs {want}"
            );
            assert!((p.offset - want).abs() < 1e-7, "fit {} vs {want}", p.offset);
            assert!((p.amplitude - 1.0).abs() < 1e-7);
        }
    }

    #[test]
    fn distinct_peaks_one_per_lobe_strongest_first() {
        let mut s = synthetic(Window::BlackmanHarris, 0.3, 1.0);
        for (k, v) in s.values.iter_mut().enumerate() {
            *v += 0.5 * Window::BlackmanHarris.kernel(k as f64 - 8.0).abs();
        }
        let p = find_peaks(&s, 5, None);
        assert_eq!((p[0].bin, p[1].bin), (20, 8));
        // Anything else is a sidelobe (Blackman–Harris: below −92 dB), not a main-lobe bin.
        assert!(p[2..].iter().all(|q| q.raw < 3e-5));
        let q = find_peaks(&s, 5, Some((0.0, 12.0)));
        assert_eq!(q[0].bin, 8);
        assert!(q[1..].iter().all(|q| q.raw < 3e-5));
        assert!(find_peaks(&s, 0, None).is_empty());
    }
}
