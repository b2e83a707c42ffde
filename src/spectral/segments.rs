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

/// Segments per partial sum for the mean. Partial sums are added in block order, so the
/// result does not depend on the number of threads.
const MEAN_BLOCK: usize = 16;

/// Work (samples through the FFT) below which everything runs on the calling thread.
const PARALLEL_MIN_WORK: usize = 1 << 18;

/// Runs `f(engine, spectrum_buffer, segment, block_out)` for every segment, where blocks of
/// `segs_per_block` consecutive segments share one `block_len` slice of `out`. Blocks are
/// spread over up to `planner.threads()` scoped threads, each with its own buffers (allocated
/// once per call and thread, never per segment).
#[allow(clippy::too_many_arguments)]
fn for_each_block<F>(
    planner: &mut Planner,
    layout: SegmentLayout,
    window: Window,
    detrend: Detrend,
    out: &mut [f64],
    block_len: usize,
    segs_per_block: usize,
    f: F,
) where
    F: Fn(&mut SegmentFft, &mut [Complex<f64>], usize, &mut [f64]) + Sync,
{
    let n = layout.n_segments;
    let n_blocks = n.div_ceil(segs_per_block);
    let work = layout.nfft * n;
    let threads = if work < PARALLEL_MIN_WORK {
        1
    } else {
        planner.threads().min(n_blocks).max(1)
    };
    let nb = layout.n_bins();
    let run_blocks = |eng: &mut SegmentFft, first_block: usize, chunk: &mut [f64]| {
        let mut spec = vec![Complex::new(0.0, 0.0); 2 * nb];
        for (i, block) in chunk.chunks_mut(block_len).enumerate() {
            let b = first_block + i;
            for s in b * segs_per_block..((b + 1) * segs_per_block).min(n) {
                f(eng, &mut spec, s, block);
            }
        }
    };
    let mut engines: Vec<SegmentFft> = (0..threads)
        .map(|_| SegmentFft::new(planner, layout, window, detrend))
        .collect();
    if threads == 1 {
        run_blocks(&mut engines[0], 0, out);
        return;
    }
    let per_thread = n_blocks.div_ceil(threads);
    std::thread::scope(|scope| {
        for (t, (chunk, mut eng)) in out
            .chunks_mut(per_thread * block_len)
            .zip(engines.drain(..))
            .enumerate()
        {
            let run_blocks = &run_blocks;
            scope.spawn(move || run_blocks(&mut eng, t * per_thread, chunk));
        }
    });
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
    let n = layout.n_segments;
    let accumulate =
        |eng: &mut SegmentFft, spec: &mut [Complex<f64>], s: usize, out: &mut [f64]| {
            let spec = &mut spec[..nb];
            eng.run(x, s, spec);
            for (a, z) in out.iter_mut().zip(spec.iter()) {
                *a += z.norm_sqr();
            }
        };
    match combine {
        Combine::Mean => {
            let blocks = n.div_ceil(MEAN_BLOCK);
            let mut partial = vec![0.0; blocks * nb];
            for_each_block(
                planner,
                layout,
                window,
                detrend,
                &mut partial,
                nb,
                MEAN_BLOCK,
                accumulate,
            );
            let mut acc = vec![0.0; nb];
            for block in partial.chunks(nb) {
                acc.iter_mut().zip(block).for_each(|(a, b)| *a += b);
            }
            let inv = 1.0 / n as f64;
            acc.iter_mut().for_each(|a| *a *= inv);
            acc
        }
        Combine::Median => {
            let mut all = vec![0.0; nb * n];
            for_each_block(
                planner, layout, window, detrend, &mut all, nb, 1, accumulate,
            );
            column_medians(&all, nb, 0, nb, n)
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
    let n = layout.n_segments;
    // Each block holds nb real parts followed by nb imaginary parts.
    let accumulate =
        |eng: &mut SegmentFft, spec: &mut [Complex<f64>], s: usize, out: &mut [f64]| {
            let (sx, sy) = spec.split_at_mut(nb);
            eng.run(x, s, sx);
            eng.run(y, s, sy);
            let (re, im) = out.split_at_mut(nb);
            for k in 0..nb {
                let p = sx[k].conj() * sy[k];
                re[k] += p.re;
                im[k] += p.im;
            }
        };
    match combine {
        Combine::Mean => {
            let blocks = n.div_ceil(MEAN_BLOCK);
            let mut partial = vec![0.0; blocks * 2 * nb];
            for_each_block(
                planner,
                layout,
                window,
                detrend,
                &mut partial,
                2 * nb,
                MEAN_BLOCK,
                accumulate,
            );
            let mut acc = vec![0.0; 2 * nb];
            for block in partial.chunks(2 * nb) {
                acc.iter_mut().zip(block).for_each(|(a, b)| *a += b);
            }
            let inv = 1.0 / n as f64;
            (0..nb)
                .map(|k| Complex::new(acc[k] * inv, acc[nb + k] * inv))
                .collect()
        }
        Combine::Median => {
            let mut all = vec![0.0; 2 * nb * n];
            for_each_block(
                planner,
                layout,
                window,
                detrend,
                &mut all,
                2 * nb,
                1,
                accumulate,
            );
            let mr = column_medians(&all, 2 * nb, 0, nb, n);
            let mi = column_medians(&all, 2 * nb, nb, nb, n);
            mr.into_iter()
                .zip(mi)
                .map(|(r, i)| Complex::new(r, i))
                .collect()
        }
    }
}

/// Median of columns `offset .. offset + nb` of a row-major matrix with `rows` rows of
/// `stride` values (numpy: the mean of the two middle values for an even count).
fn column_medians(all: &[f64], stride: usize, offset: usize, nb: usize, rows: usize) -> Vec<f64> {
    let mut col = vec![0.0; rows];
    (offset..offset + nb)
        .map(|k| {
            for (r, c) in col.iter_mut().enumerate() {
                *c = all[r * stride + k];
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
        assert_eq!(column_medians(&m, 2, 0, 2, 4), vec![2.5, 25.0]);
        assert_eq!(column_medians(&m, 2, 1, 1, 4), vec![25.0]);
        assert_eq!(column_medians(&m[..6], 2, 0, 2, 3), vec![2.0, 20.0]);
    }
}
