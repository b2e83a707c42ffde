//! [`find_peaks`]: the strongest spectral lines, with interpolated frequency and
//! scallop-corrected amplitude.

use serde::{Deserialize, Serialize};

use super::spectrum::{Spectrum, SpectrumKind};
use super::window::{sinc, ScaledTriplet, Window};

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
/// For Hann without zero padding the fit is solved exactly (no search; see `refine_hann`:
/// the stationary points are the roots of a quartic) and reproduces the closed form
/// `δ = (2α − 1)/(α + 1)`, `α = m[k+1]/m[k]`, for a single tone; other windows and padded
/// spectra use a 64-point grid and golden-section search.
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
    let mut accepted: Vec<usize> = Vec::with_capacity(n.min(maxima.len()));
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
        .map(|k| refined_peak(spectrum, k, scale))
        .collect();
    // Report strongest first by the corrected amplitude (selection above uses raw bins).
    peaks.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
    peaks
}

/// Whether bin `k` of `spectrum` is a local maximum in the sense of [`find_peaks`]
/// (`m[k−1] < m[k] ≥ m[k+1]`, a missing neighbour at either end counting as lower).
/// Power kinds compare the bin values themselves (√ is monotone). `k` must be in range.
pub(crate) fn is_local_max(spectrum: &Spectrum, k: usize) -> bool {
    let v = &spectrum.values;
    let mag = |k: usize| -> f64 {
        if matches!(
            spectrum.kind,
            SpectrumKind::Psd | SpectrumKind::PowerSpectrum
        ) {
            v[k].max(0.0)
        } else {
            v[k]
        }
    };
    (k == 0 || mag(k) > mag(k - 1)) && (k + 1 == v.len() || mag(k) >= mag(k + 1))
}

/// The [`Peak`] of bin `k` (in range) refined as in [`find_peaks`]: the one code path
/// behind every peak it reports, for callers that have already chosen the bin.
pub(crate) fn peak_at(spectrum: &Spectrum, k: usize) -> Peak {
    refined_peak(spectrum, k, bins_per_window_bin(spectrum))
}

fn refined_peak(spectrum: &Spectrum, k: usize, scale: f64) -> Peak {
    let len = spectrum.len();
    let power = matches!(
        spectrum.kind,
        SpectrumKind::Psd | SpectrumKind::PowerSpectrum
    );
    let mag = |k: usize| -> f64 {
        if power {
            spectrum.values[k].max(0.0).sqrt()
        } else {
            spectrum.values[k]
        }
    };
    let (delta, amp) = if spectrum.kind == SpectrumKind::Coherence || k == 0 || k + 1 == len {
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
    if w == Window::Hann && (scale - 1.0).abs() < 1e-12 {
        return refine_hann(m);
    }
    let scaled = ((scale - 1.0).abs() >= 1e-12).then(|| ScaledTriplet::new(w, scale));
    let fit = |d: f64| -> (f64, f64) {
        let k: [f64; 3] = match &scaled {
            None => w.kernel_triplet(d).map(f64::abs),
            Some(t) => t.at(d).map(f64::abs),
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

/// The same least-squares fit as [`refine`], solved exactly for the Hann window without
/// zero padding (no search); returns `(δ, A)`.
///
/// ```text
/// Hann kernel  K(ν) = sinc ν / (1 − ν²), so for a line at offset d (|d| ≤ ½) the three bins are
///   |K(j − d)| = g(d) v_j(d),  g = sinc d / ((1 − d²)(4 − d²)),
///   v(d) = [(1 − d)(2 − d), 4 − d², (1 + d)(2 + d)]        (quadratics in d, all > 0)
/// LS:  A = m·v / (g v·v),  δ = argmax_d (m·v)² / v·v,   v·v = 3(d² + 2)(d² + 4)
/// stationary points: Q(d) = 8M₁ + (16M₂ − 6M₀) d + (6M₂ − 2M₀) d³ − M₁ d⁴ = 0,
///   m·v = M₀ + M₁ d + M₂ d²,  M₀ = 2m₋ + 4m₀ + 2m₊,  M₁ = 3(m₊ − m₋),  M₂ = m₋ − m₀ + m₊
/// ```
///
/// The maximum over [−½, ½] is at an end or at a root of the quartic Q; the roots are
/// bracketed exactly (Q is monotone between the roots of Q′, and Q′ between those of
/// Q″ = 6d(6M₂ − 2M₀ − 2M₁d)) and polished by safeguarded Newton. For a single tone m ∝ v(δ)
/// and the fit returns δ = (2α − 1)/(α + 1), A = m₀ π δ (1 − δ²)/sin πδ exactly.
fn refine_hann(m: [f64; 3]) -> (f64, f64) {
    let [ml, mc, mr] = m;
    let m0 = 2.0 * ml + 4.0 * mc + 2.0 * mr;
    let m1 = 3.0 * (mr - ml);
    let m2 = ml - mc + mr;
    let (c3, c1) = (6.0 * m2 - 2.0 * m0, 16.0 * m2 - 6.0 * m0);
    let q = |d: f64| 8.0 * m1 + d * (c1 + d * d * (c3 - m1 * d));
    let dq = |d: f64| c1 + d * d * (3.0 * c3 - 4.0 * m1 * d);
    let ddq = |d: f64| d * (6.0 * c3 - 12.0 * m1 * d);
    let objective = |d: f64| {
        let p = m0 + d * (m1 + d * m2);
        p * p / ((d * d + 2.0) * (d * d + 4.0))
    };
    // Breakpoints where Q″ vanishes, then where Q′ vanishes: Q is monotone between the latter.
    let mut b2 = [-0.5, 0.0, 0.5, 0.5];
    if m1 != 0.0 {
        let r = c3 / (2.0 * m1);
        if r > -0.5 && r < 0.5 {
            b2[3] = r;
        }
    }
    b2.sort_by(f64::total_cmp);
    let mut b1 = [0.5f64; 5];
    b1[0] = -0.5;
    let mut nb1 = 1;
    for w in b2.windows(2) {
        if let Some(r) = monotone_root(&dq, &ddq, w[0], w[1]) {
            b1[nb1] = r;
            nb1 += 1;
        }
    }
    b1[..nb1].sort_by(f64::total_cmp);
    let (mut best, mut best_obj) = (0.0, f64::NEG_INFINITY);
    let mut consider = |d: f64| {
        let o = objective(d);
        // Strictly better only: ties keep the earlier candidate (−½ first, then left to right).
        if o > best_obj {
            best = d;
            best_obj = o;
        }
    };
    consider(-0.5);
    for i in 0..nb1 {
        let hi = if i + 1 < nb1 { b1[i + 1] } else { 0.5 };
        if let Some(r) = monotone_root(&q, &dq, b1[i], hi) {
            consider(r);
        }
    }
    consider(0.5);
    if !best_obj.is_finite() {
        // Non-finite input: no fit.
        return (0.0, mc);
    }
    let d = best;
    let p = m0 + d * (m1 + d * m2);
    let g = sinc(d) / ((1.0 - d * d) * (4.0 - d * d));
    let vv = 3.0 * (d * d + 2.0) * (d * d + 4.0);
    (d, p / (g * vv))
}

/// The root of `f` in `[lo, hi]` when `f` is monotone there and changes sign (a zero at an end
/// counts), by Newton steps kept inside a shrinking bracket (bisection when a step leaves it).
fn monotone_root(
    f: &impl Fn(f64) -> f64,
    df: &impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
) -> Option<f64> {
    if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let (flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if fhi == 0.0 {
        return Some(hi);
    }
    if !(flo.is_finite() && fhi.is_finite()) || (flo > 0.0) == (fhi > 0.0) {
        return None;
    }
    // Orient so that f(a) < 0 < f(b).
    let (mut a, mut b) = if flo < 0.0 { (lo, hi) } else { (hi, lo) };
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let fx = f(x);
        if fx == 0.0 {
            return Some(x);
        }
        if fx < 0.0 {
            a = x;
        } else {
            b = x;
        }
        let newton = x - fx / df(x);
        let (l, h) = if a < b { (a, b) } else { (b, a) };
        let next = if newton > l && newton < h {
            newton
        } else {
            0.5 * (a + b)
        };
        if (next - x).abs() <= 1e-15 * (1.0 + x.abs()) || next == a || next == b {
            return Some(next);
        }
        x = next;
    }
    Some(x)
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

    #[test]
    fn hann_closed_form_recovers_analytic_tone_amplitude() {
        // A real tone of known amplitude through the real pipeline (Hann periodogram of N
        // samples, not the large-N kernel): A within O((π/N)²) and the image's leakage.
        use crate::spectral::{amplitude_spectrum, AmplitudeScaling};
        let (fs, n) = (1024.0, 4096usize);
        for delta in [-0.5, -0.41, -0.25, -0.1, 0.0, 0.07, 0.2, 0.33, 0.45, 0.5] {
            let f0 = (300.0 + delta) * fs / n as f64;
            let amp = 1.7;
            let x: Vec<f64> = (0..n)
                .map(|i| amp * (2.0 * std::f64::consts::PI * f0 * i as f64 / fs + 0.3).cos())
                .collect();
            let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
            let p = find_peaks(&s, 1, None)[0];
            assert!(
                (p.amplitude - amp).abs() < 1e-5 * amp,
                "δ {delta}: A {} vs {amp}",
                p.amplitude
            );
            assert!(
                (p.frequency - f0).abs() < 1e-5 * s.resolution,
                "δ {delta}: f {} vs {f0}",
                p.frequency
            );
            // The brief's closed form, from the peak bin and its larger neighbour.
            let k = p.bin;
            let (side, nb) = if s.values[k + 1] >= s.values[k - 1] {
                (1.0, s.values[k + 1])
            } else {
                (-1.0, s.values[k - 1])
            };
            let a = nb / s.values[k];
            let d = (2.0 * a - 1.0) / (a + 1.0);
            let pi_d = std::f64::consts::PI * d;
            let closed = if d == 0.0 {
                s.values[k]
            } else {
                s.values[k] * pi_d * (1.0 - d * d) / pi_d.sin()
            };
            assert!((closed - amp).abs() < 1e-5 * amp, "closed form {closed}");
            assert!((side * d - p.offset).abs() < 1e-6, "offset {}", p.offset);
        }
    }

    #[test]
    fn hann_exact_fit_matches_brute_force_least_squares() {
        // Arbitrary triplets (noise-like, two interfering lines, flat, edge cases): the exact
        // solution must reach the minimum residual found by a dense scan of δ with the
        // independent kernel evaluation Window::kernel.
        let mut state = 0x1234_5678_9abc_def1u64;
        let mut uni = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cases: Vec<[f64; 3]> = vec![
            [0.5, 1.0, 0.5],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.9, 1.0, 0.2],
        ];
        for _ in 0..300 {
            let c = 0.5 + uni();
            cases.push([uni() * c, c, uni() * c]);
        }
        let residual = |m: [f64; 3], d: f64| -> (f64, f64) {
            let k: Vec<f64> = (0..3)
                .map(|j| Window::Hann.kernel(j as f64 - 1.0 - d).abs())
                .collect();
            let kk: f64 = k.iter().map(|v| v * v).sum();
            let a = m.iter().zip(&k).map(|(m, k)| m * k).sum::<f64>() / kk;
            let r = m.iter().zip(&k).map(|(m, k)| (m - a * k).powi(2)).sum();
            (r, a)
        };
        for m in cases {
            let (d, a) = refine_hann(m);
            assert!((-0.5..=0.5).contains(&d), "{m:?}: δ {d}");
            let (r, a_ls) = residual(m, d);
            assert!(
                (a - a_ls).abs() <= 1e-12 * (1.0 + a_ls.abs()),
                "{m:?}: A {a} vs {a_ls}"
            );
            let brute = (0..=20_000)
                .map(|i| residual(m, -0.5 + i as f64 / 20_000.0).0)
                .fold(f64::INFINITY, f64::min);
            assert!(
                r <= brute + 1e-12,
                "{m:?}: residual {r} > brute force {brute}"
            );
        }
    }
}
