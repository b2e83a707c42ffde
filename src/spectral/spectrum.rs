//! Result types: [`Spectrum`] (real, one-sided) and [`CrossSpectrum`] (complex).

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::window::Window;

/// What the values of a [`Spectrum`] mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    /// Peak amplitude, signal unit: a sine `A sin(2πft)` on a bin reads `A`.
    AmplitudePeak,
    /// RMS amplitude, signal unit: a sine of amplitude `A` on a bin reads `A/√2`.
    AmplitudeRms,
    /// One-sided power spectral density, unit²/Hz (scipy `scaling='density'`).
    Psd,
    /// One-sided power spectrum, unit² (scipy `scaling='spectrum'`): a sine of amplitude `A`
    /// on a bin reads `A²/2`.
    PowerSpectrum,
    /// Magnitude-squared coherence, dimensionless, in [0, 1].
    Coherence,
}

/// A one-sided real spectrum on a uniform frequency axis.
///
/// `frequencies[k] = f0 + k · resolution` (Hz); `f0 = 0` for FFT spectra. `enbw_hz` is the
/// equivalent noise bandwidth of one bin, `ENBW_bins · fs / nperseg`: multiply a PSD by it to
/// get power per bin, divide a power spectrum by it to get a density.
///
/// ```
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..1000)
///     .map(|i| 2.0 * (2.0 * std::f64::consts::PI * 50.0 * i as f64 / fs).sin())
///     .collect();
/// let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// assert!((s.value_at(50.2).unwrap() - 2.0).abs() < 1e-9);
/// let (f, v) = s.band(40.0, 60.0);
/// assert_eq!((f.len(), v.len()), (21, 21));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Bin frequencies, Hz, increasing.
    pub frequencies: Vec<f64>,
    /// Bin values, in the unit given by `kind`.
    pub values: Vec<f64>,
    /// What `values` mean.
    pub kind: SpectrumKind,
    /// The window applied to each segment.
    pub window: Window,
    /// Bin spacing, Hz.
    pub resolution: f64,
    /// Equivalent noise bandwidth of one bin, Hz.
    pub enbw_hz: f64,
    /// Sample rate of the analysed signal, Hz.
    pub fs: f64,
    /// Window (segment) length in samples; `fs / nperseg` is the window's bin width.
    pub nperseg: usize,
}

impl Spectrum {
    /// Number of bins.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// True when there are no bins.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The bins with `lo ≤ f ≤ hi` (Hz), as `(frequencies, values)` slices. Empty when the band
    /// holds no bin.
    pub fn band(&self, lo: f64, hi: f64) -> (&[f64], &[f64]) {
        let (a, b) = self.band_indices(lo, hi);
        (&self.frequencies[a..b], &self.values[a..b])
    }

    /// Index range `a..b` of the bins with `lo ≤ f ≤ hi`.
    pub fn band_indices(&self, lo: f64, hi: f64) -> (usize, usize) {
        // Same result as a binary search over all bins (`partition_point`), started at the
        // bin the uniform grid predicts and widened only when the guess is off.
        let a = self.partition_near(|f| f < lo, lo);
        let b = self.partition_near(|f| f <= hi, hi).max(a);
        (a, b)
    }

    /// `frequencies.partition_point(pred)` for a predicate true below `x` on the (ascending)
    /// axis: looks first within a few bins of the grid's guess `(x − f₀)/Δf`.
    fn partition_near(&self, pred: impl Fn(f64) -> bool, x: f64) -> usize {
        const NEAR: usize = 8;
        let f = &self.frequencies;
        let n = f.len();
        let guess = match f.first() {
            Some(&f0) if self.resolution > 0.0 => ((x - f0) / self.resolution).ceil(),
            _ => f64::NAN,
        };
        if !guess.is_finite() {
            return f.partition_point(|&v| pred(v));
        }
        let g = guess.clamp(0.0, n as f64) as usize;
        if g < n && pred(f[g]) {
            // The partition point is after g.
            let end = (g + 1 + NEAR).min(n);
            let p = g + 1 + f[g + 1..end].partition_point(|&v| pred(v));
            if p < end || end == n {
                p
            } else {
                end + f[end..].partition_point(|&v| pred(v))
            }
        } else {
            // The partition point is at or before g.
            let start = g.saturating_sub(NEAR);
            if start == 0 || pred(f[start - 1]) {
                start + f[start..g].partition_point(|&v| pred(v))
            } else {
                f[..start].partition_point(|&v| pred(v))
            }
        }
    }

    /// Index of the bin nearest to `f` (Hz); `None` for an empty spectrum or non-finite `f`.
    pub fn nearest_bin(&self, f: f64) -> Option<usize> {
        if self.is_empty() || !f.is_finite() {
            return None;
        }
        let f0 = self.frequencies[0];
        let k = ((f - f0) / self.resolution).round();
        Some(k.clamp(0.0, (self.len() - 1) as f64) as usize)
    }

    /// The value of the bin nearest to `f` (Hz); `None` for an empty spectrum.
    pub fn value_at(&self, f: f64) -> Option<f64> {
        self.nearest_bin(f).map(|k| self.values[k])
    }
}

/// A one-sided complex cross spectral density or cross power spectrum, scipy.signal.csd
/// conventions: `Pxy = conj(X) · Y`, so the phase is that of `y` relative to `x`.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSpectrum {
    /// Bin frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// Complex values: unit_x·unit_y/Hz ([`SpectrumKind::Psd`]) or unit_x·unit_y
    /// ([`SpectrumKind::PowerSpectrum`]).
    pub values: Vec<Complex<f64>>,
    /// [`SpectrumKind::Psd`] or [`SpectrumKind::PowerSpectrum`].
    pub kind: SpectrumKind,
    /// The window applied to each segment.
    pub window: Window,
    /// Bin spacing, Hz.
    pub resolution: f64,
    /// Equivalent noise bandwidth of one bin, Hz.
    pub enbw_hz: f64,
    /// Sample rate, Hz.
    pub fs: f64,
    /// Segment length, samples.
    pub nperseg: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(frequencies: Vec<f64>, resolution: f64) -> Spectrum {
        Spectrum {
            values: vec![0.0; frequencies.len()],
            frequencies,
            kind: SpectrumKind::AmplitudePeak,
            window: Window::Hann,
            resolution,
            enbw_hz: 1.5,
            fs: 1.0,
            nperseg: 1,
        }
    }

    #[test]
    fn band_indices_equal_full_binary_search() {
        // Brute force: the plain partition_point over all bins, on a uniform grid, on grids
        // the stated resolution mispredicts (stretched, non-uniform, offset), and empty.
        let uniform: Vec<f64> = (0..500).map(|k| k as f64 * 0.1).collect();
        let stretched: Vec<f64> = (0..500).map(|k| k as f64 * 0.37).collect();
        let warped: Vec<f64> = (0..500)
            .map(|k| 3.0 + (k as f64).powf(1.3) * 0.05)
            .collect();
        let cases = [
            spectrum(uniform.clone(), 0.1),
            spectrum(stretched, 0.1),
            spectrum(warped, 0.1),
            spectrum(uniform, 0.0),
            spectrum(vec![2.0, 2.0, 2.0, 5.0], 1.0),
            spectrum(Vec::new(), 0.1),
        ];
        let probes: Vec<f64> = (-40..2200)
            .map(|i| i as f64 * 0.0913)
            .chain([
                0.1 * 17.0,
                0.1 * 250.0,
                2.0,
                5.0,
                f64::NAN,
                f64::INFINITY,
                -f64::INFINITY,
            ])
            .collect();
        for s in &cases {
            for &lo in probes.iter().step_by(7) {
                for &hi in probes.iter().step_by(5) {
                    let a = s.frequencies.partition_point(|&f| f < lo);
                    let b = s.frequencies.partition_point(|&f| f <= hi).max(a);
                    assert_eq!(s.band_indices(lo, hi), (a, b), "lo {lo} hi {hi}");
                }
            }
        }
    }
}
