//! The segment-averaging engine behind `welch`, `csd` and `periodogram`: segment layout
//! (described first, testable on its own) and allocation-free per-segment FFTs.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::RealToComplex;

use super::detrend::{trend, Detrend};
use super::plan::Planner;
use super::window::Window;

/// How a signal is cut into segments: scipy's layout, full segments only, starting at 0.
///
/// ```text
/// step = nperseg − noverlap
/// n_segments = (len − noverlap) / step        (integer division; = (len − nperseg)/step + 1)
/// segment s covers x[s·step .. s·step + nperseg]
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SegmentLayout {
    pub nperseg: usize,
    pub step: usize,
    pub nfft: usize,
    pub n_segments: usize,
}

impl SegmentLayout {
    /// Layout for a signal of `len` samples. Callers validate `1 ≤ nperseg ≤ len`,
    /// `noverlap < nperseg` and `nfft ≥ nperseg` first.
    pub fn new(len: usize, nperseg: usize, noverlap: usize, nfft: usize) -> Self {
        let step = nperseg - noverlap;
        SegmentLayout {
            nperseg,
            step,
            nfft,
            n_segments: (len - noverlap) / step,
        }
    }

    /// Number of one-sided bins, `nfft/2 + 1`.
    pub fn n_bins(&self) -> usize {
        self.nfft / 2 + 1
    }
}

/// Per-segment detrend → window → zero-pad → real FFT, with every buffer allocated once.
struct SegmentFft {
    fft: Arc<dyn RealToComplex<f64>>,
    window: Arc<[f64]>,
    detrend: Detrend,
    layout: SegmentLayout,
    input: Vec<f64>,
    scratch: Vec<Complex<f64>>,
}

impl SegmentFft {
    fn new(planner: &mut Planner, layout: SegmentLayout, window: Window, detrend: Detrend) -> Self {
        let fft = planner.forward(layout.nfft);
        let scratch = fft.make_scratch_vec();
        SegmentFft {
            window: planner.window(window, layout.nperseg),
            detrend,
            layout,
            input: vec![0.0; layout.nfft],
            scratch,
            fft,
        }
    }

    /// FFT of segment `s` of `x` into `out` (`n_bins` values).
    fn run(&mut self, x: &[f64], s: usize, out: &mut [Complex<f64>]) {
        let l = &self.layout;
        let seg = &x[s * l.step..s * l.step + l.nperseg];
        let (a, b) = trend(seg, self.detrend);
        let (head, tail) = self.input.split_at_mut(l.nperseg);
        if b == 0.0 {
            for ((d, v), w) in head.iter_mut().zip(seg).zip(self.window.iter()) {
                *d = (v - a) * w;
            }
        } else {
            let c = (l.nperseg - 1) as f64 / 2.0;
            for (i, ((d, v), w)) in head.iter_mut().zip(seg).zip(self.window.iter()).enumerate() {
                *d = (v - a - b * (i as f64 - c)) * w;
            }
        }
        // realfft uses its input as scratch, so the zero padding is restored every time.
        tail.fill(0.0);
        self.fft
            .process_with_scratch(&mut self.input, out, &mut self.scratch)
            .expect("buffer lengths come from the plan");
    }
}

/// Whether segment results are combined by their mean or their median.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Combine {
    Mean,
    /// Median without bias correction (the caller divides by `median_bias`).
    Median,
}

/// Mean or median over segments of `|X_s[k]|²` (unscaled).
pub(crate) fn power(
    planner: &mut Planner,
    x: &[f64],
    layout: SegmentLayout,
    window: Window,
    detrend: Detrend,
    combine: Combine,
) -> Vec<f64> {
    let nb = layout.n_bins();
    let mut eng = SegmentFft::new(planner, layout, window, detrend);
    let mut spec = vec![Complex::new(0.0, 0.0); nb];
    match combine {
        Combine::Mean => {
            let mut acc = vec![0.0; nb];
            for s in 0..layout.n_segments {
                eng.run(x, s, &mut spec);
                for (a, z) in acc.iter_mut().zip(&spec) {
                    *a += z.norm_sqr();
                }
            }
            let inv = 1.0 / layout.n_segments as f64;
            acc.iter_mut().for_each(|a| *a *= inv);
            acc
        }
        Combine::Median => {
            let mut all = vec![0.0; nb * layout.n_segments];
            for s in 0..layout.n_segments {
                eng.run(x, s, &mut spec);
                for (a, z) in all[s * nb..(s + 1) * nb].iter_mut().zip(&spec) {
                    *a = z.norm_sqr();
                }
            }
            column_medians(&all, nb, layout.n_segments)
        }
    }
}

/// Mean or median over segments of `conj(X_s[k]) · Y_s[k]` (unscaled); the median is taken
/// of real and imaginary parts separately, as scipy.
pub(crate) fn cross(
    planner: &mut Planner,
    x: &[f64],
    y: &[f64],
    layout: SegmentLayout,
    window: Window,
    detrend: Detrend,
    combine: Combine,
) -> Vec<Complex<f64>> {
    let nb = layout.n_bins();
    let mut eng = SegmentFft::new(planner, layout, window, detrend);
    let mut sx = vec![Complex::new(0.0, 0.0); nb];
    let mut sy = sx.clone();
    let n = layout.n_segments;
    let (mut re, mut im) = match combine {
        Combine::Mean => (vec![0.0; nb], vec![0.0; nb]),
        Combine::Median => (vec![0.0; nb * n], vec![0.0; nb * n]),
    };
    for s in 0..n {
        eng.run(x, s, &mut sx);
        eng.run(y, s, &mut sy);
        let off = if combine == Combine::Mean { 0 } else { s * nb };
        for k in 0..nb {
            let p = sx[k].conj() * sy[k];
            re[off + k] += p.re;
            im[off + k] += p.im;
        }
    }
    match combine {
        Combine::Mean => {
            let inv = 1.0 / n as f64;
            re.iter()
                .zip(&im)
                .map(|(r, i)| Complex::new(r * inv, i * inv))
                .collect()
        }
        Combine::Median => {
            let mr = column_medians(&re, nb, n);
            let mi = column_medians(&im, nb, n);
            mr.into_iter()
                .zip(mi)
                .map(|(r, i)| Complex::new(r, i))
                .collect()
        }
    }
}

/// Median of each column of a row-major `rows × nb` matrix (numpy: the mean of the two middle
/// values for an even count).
fn column_medians(all: &[f64], nb: usize, rows: usize) -> Vec<f64> {
    let mut col = vec![0.0; rows];
    (0..nb)
        .map(|k| {
            for (r, c) in col.iter_mut().enumerate() {
                *c = all[r * nb + k];
            }
            col.sort_unstable_by(f64::total_cmp);
            if rows % 2 == 1 {
                col[rows / 2]
            } else {
                0.5 * (col[rows / 2 - 1] + col[rows / 2])
            }
        })
        .collect()
}

/// Bias of the median of `n` χ²₂ periodograms relative to their mean (scipy `_median_bias`;
/// Allen et al., FINDCHIRP, Phys. Rev. D 85 (2012), appendix B).
///
/// ```text
/// bias(n) = 1 + Σ_{i=1}^{(n−1)/2} [ 1/(2i + 1) − 1/(2i) ]
/// ```
pub(crate) fn median_bias(n: usize) -> f64 {
    1.0 + (1..=(n.saturating_sub(1)) / 2)
        .map(|i| {
            let ii = 2.0 * i as f64;
            1.0 / (ii + 1.0) - 1.0 / ii
        })
        .sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_matches_scipy_segment_count() {
        // scipy: (n - noverlap) // (nperseg - noverlap); e.g. 3 072 000 / 65 536 / 50 % → 92.
        let l = SegmentLayout::new(3_072_000, 65_536, 32_768, 65_536);
        assert_eq!((l.step, l.n_segments, l.n_bins()), (32_768, 92, 32_769));
        let l = SegmentLayout::new(5000, 256, 128, 256);
        assert_eq!(l.n_segments, 38);
        let l = SegmentLayout::new(256, 256, 0, 301);
        assert_eq!((l.n_segments, l.n_bins()), (1, 151));
        // Last segment ends inside the signal, next would not fit.
        let (len, l) = (1000, SegmentLayout::new(1000, 300, 100, 300));
        assert_eq!(l.n_segments, 4);
        let end = |s: usize| s * l.step + l.nperseg;
        assert!(end(l.n_segments - 1) <= len && end(l.n_segments) > len);
    }

    #[test]
    fn median_bias_known_values() {
        assert_eq!(median_bias(1), 1.0);
        assert_eq!(median_bias(2), 1.0);
        assert!((median_bias(3) - (1.0 + 1.0 / 3.0 - 0.5)).abs() < 1e-15);
        // tends to ln 2
        assert!((median_bias(100_001) - std::f64::consts::LN_2).abs() < 1e-5);
    }

    #[test]
    fn column_medians_even_and_odd() {
        let m = [3.0, 10.0, 1.0, 20.0, 2.0, 30.0, 4.0, 40.0];
        assert_eq!(column_medians(&m, 2, 4), vec![2.5, 25.0]);
        assert_eq!(column_medians(&m[..6], 2, 3), vec![2.0, 20.0]);
    }
}
