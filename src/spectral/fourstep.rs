//! A real-to-complex FFT of a long, once-used length, by the four-step decomposition.
//!
//! **Why not realfft alone.** A realfft/RustFFT plan of length `n` computes about `1.25 n`
//! twiddle factors, each by a libm `sin_cos`, and stores them (`n/2` complex values per
//! level). For the multi-million-point spectra of a long record (60 s at 51.2 kHz: an order
//! spectrum of 3 072 000 points) planning costs more than the transform, and a one-file
//! diagnosis plans each such length once. Measured on the development VM, one core
//! (`cargo bench --bench spectral -- "rfft 3072000"`): realfft plan + run 47.8 ms, run
//! alone 21.3 ms; four-step plan + run 32.3 ms. In a cold process (a 60 s diagnosis, its
//! first plan of that length, twiddle tables page-faulted) the realfft plan took 70–76 ms.
//! The four-step form plans two short complex FFTs of lengths `a` and `b` (`a·b = n/2`, both
//! near `√(n/2)`) and builds its twiddles as products of two tables of `a` and `b` entries,
//! so planning is `O(√n)` (0.1–0.4 ms); the short transforms are RustFFT's. Its run is
//! slower than realfft's (its strided passes), so it pays only for lengths used a few times.
//!
//! **The algorithm** (Bailey 1990, "FFTs in external or hierarchical memory", the four-step
//! FFT; the real-input split of Brigham 1988, *The FFT and its applications*, §9-4).
//! With `z[j] = x[2j] + i·x[2j+1]`, `m = n/2 = a·b` and `W_N = e^{−2πi/N}`:
//!
//! ```text
//! Z[k₁ + a·k₂] = Σ_{n₂<b} W_b^{n₂k₂} · W_m^{n₂k₁} · Σ_{n₁<a} z[b·n₁ + n₂] · W_a^{n₁k₁}
//! X[k]   = Fe[k] + W_n^k · Fo[k],   X[m−k] = conj(Fe[k] − W_n^k · Fo[k]),   0 ≤ k ≤ m/2,
//! Fe[k]  = ½(Z[k] + conj Z[m−k]),   Fo[k] = −½i·(Z[k] − conj Z[m−k]),      Z[m] ≡ Z[0].
//! ```
//!
//! Steps: (1) sixteen columns of `z` (an `a × b` matrix) at a time, gathered as rows, their
//! length-`a` FFTs and the twiddle `W_m^{n₂k₁}`, scattered to an `a × b` work array (the
//! output buffer); (2) the `a` FFTs of length `b` of its rows, in place; (3) the real split,
//! reading `Z` transposed and writing `X` in natural order into the input buffer (free after
//! step 1), then copied to the output. The scratch is `16·a` values plus the short FFTs':
//! no array of the transform's length besides the input and output. Each twiddle is the
//! product of two table entries computed by `sin_cos`
//! (`W_m^{e} = W_b^{⌊e/a⌋} · W_m^{e mod a}`), so its error is a few ulp, as a directly
//! computed one. The outputs equal realfft's to rounding (≈ 1e-15 of the largest bin,
//! tested against a naive DFT and against realfft), not bit for bit.

use realfft::num_complex::Complex;
use realfft::{FftError, RealToComplex};
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

use super::is_smooth;

type C = Complex<f64>;

/// Transforms of fewer points are left to realfft: their plans cost a few milliseconds
/// (2¹⁸ points: 2–7 ms cold), and their data stay in cache, where realfft's run is the
/// faster one.
pub const FOUR_STEP_MIN: usize = 1 << 20;

/// Largest prime factor allowed in `a` and `b` (RustFFT has fast butterflies up to here).
const MAX_PRIME: usize = 7;

/// A four-step real-to-complex FFT plan of an even length `n ≥` [`FOUR_STEP_MIN`]: the
/// same transform as realfft's `RealToComplex` (unnormalised, `X[k] = Σ x[j]·e^{−2πijk/n}`,
/// `n/2 + 1` outputs), planned in `O(√n)` instead of `O(n)` sin/cos evaluations.
/// [`Planner::forward`](super::Planner::forward) returns one for every length it can
/// factor. Why and how: the `spectral::fourstep` module source (Bailey 1990; Brigham 1988
/// §9-4).
///
/// ```
/// use gearscope::spectral::{FourStepReal, FOUR_STEP_MIN};
/// use realfft::RealToComplex;
/// let n = FOUR_STEP_MIN; // 2²⁰
/// let plan = FourStepReal::new(n).expect("2^20 factors as 2^9 · 2^10");
/// // A cosine of 3 cycles per record: X[3] = n/2, every other bin ≈ 0.
/// let mut x: Vec<f64> = (0..n)
///     .map(|j| (std::f64::consts::TAU * 3.0 * j as f64 / n as f64).cos())
///     .collect();
/// let mut out = plan.make_output_vec();
/// plan.process(&mut x, &mut out).unwrap();
/// assert!((out[3].re - n as f64 / 2.0).abs() < 1e-6 && out[3].im.abs() < 1e-6);
/// assert!(out[4].norm() < 1e-6);
/// ```
pub struct FourStepReal {
    n: usize,
    a: usize,
    b: usize,
    fft_a: Arc<dyn Fft<f64>>,
    fft_b: Arc<dyn Fft<f64>>,
    /// `W_m^{lo}`, `lo < a` (`m = n/2`).
    tw_lo: Vec<C>,
    /// `W_b^{hi} = W_m^{a·hi}`, `hi < b`.
    tw_hi: Vec<C>,
    /// `W_n^{lo}`, `lo < a`.
    split_lo: Vec<C>,
    /// `W_n^{a·hi} = W_{2b}^{hi}`, `hi < b`.
    split_hi: Vec<C>,
    inner_scratch: usize,
}

/// `e^{−2πi·j/N}`.
fn twiddle(j: usize, big_n: usize) -> C {
    let (s, c) = (-2.0 * PI * j as f64 / big_n as f64).sin_cos();
    C::new(c, s)
}

impl FourStepReal {
    /// The plan for length `n`, or `None` when `n` is odd, below [`FOUR_STEP_MIN`], or `n/2`
    /// has no factor pair `a ≤ b` of 7-smooth numbers with `a ≥ √(n/2)/8` (then use
    /// realfft, as [`Planner::forward`](super::Planner::forward) does).
    pub fn new(n: usize) -> Option<Self> {
        if n < FOUR_STEP_MIN || !n.is_multiple_of(2) {
            return None;
        }
        let m = n / 2;
        let root = (m as f64).sqrt() as usize;
        let a = (root / 8..=root).rev().find(|&a| {
            a > 1 && m.is_multiple_of(a) && is_smooth(a, MAX_PRIME) && is_smooth(m / a, MAX_PRIME)
        })?;
        let b = m / a;
        let mut planner = FftPlanner::new();
        let fft_a = planner.plan_fft_forward(a);
        let fft_b = planner.plan_fft_forward(b);
        let inner_scratch = fft_a
            .get_inplace_scratch_len()
            .max(fft_b.get_inplace_scratch_len());
        Some(FourStepReal {
            n,
            a,
            b,
            tw_lo: (0..a).map(|j| twiddle(j, m)).collect(),
            tw_hi: (0..b).map(|j| twiddle(j, b)).collect(),
            split_lo: (0..a).map(|j| twiddle(j, n)).collect(),
            split_hi: (0..b).map(|j| twiddle(j, 2 * b)).collect(),
            fft_a,
            fft_b,
            inner_scratch,
        })
    }

    /// The factor pair `(a, b)`, `a·b = n/2`.
    #[cfg(test)]
    pub(crate) fn factors(&self) -> (usize, usize) {
        (self.a, self.b)
    }

    /// The transform of `x` into `out`; `x` is overwritten (it holds `X` as pairs before
    /// the last copy), `out[..m]` is the work array of passes 1–2.
    fn run(&self, x: &mut [f64], out: &mut [C], scratch: &mut [C]) {
        let (a, b, m) = (self.a, self.b, self.n / 2);
        let (group, inner) = scratch.split_at_mut(GROUP * a);
        let inner = &mut inner[..self.inner_scratch];
        let work = &mut out[..m];
        // Pass 1, GROUP columns n₂ of z (an a × b matrix) at a time: gather them as rows
        // (group[j·a + n₁] = z[b·n₁ + n₂]), their length-a FFTs, the twiddle W_m^{n₂k₁}
        // (exponent n₂k₁ mod m = hi·a + lo, carried along k₁), and scatter to
        // work[k₁·b + n₂].
        for c0 in (0..b).step_by(GROUP) {
            let g = GROUP.min(b - c0);
            let group = &mut group[..g * a];
            for n1 in 0..a {
                let row = &x[2 * (b * n1 + c0)..2 * (b * n1 + c0 + g)];
                for (j, p) in row.chunks_exact(2).enumerate() {
                    group[j * a + n1] = C::new(p[0], p[1]);
                }
            }
            self.fft_a.process_with_scratch(group, inner);
            for (j, row) in group.chunks_exact_mut(a).enumerate() {
                let n2 = c0 + j;
                let (sh, sl) = (n2 / a, n2 % a);
                let (mut hi, mut lo) = (0usize, 0usize);
                for v in row.iter_mut() {
                    *v *= self.tw_hi[hi] * self.tw_lo[lo];
                    lo += sl;
                    hi += sh;
                    if lo >= a {
                        lo -= a;
                        hi += 1;
                    }
                    if hi >= b {
                        hi -= b;
                    }
                }
            }
            for k1 in 0..a {
                let dst = &mut work[k1 * b + c0..k1 * b + c0 + g];
                for (j, d) in dst.iter_mut().enumerate() {
                    *d = group[j * a + k1];
                }
            }
        }
        // Pass 2: the length-b FFTs of work's rows: work[k₁·b + k₂] = Z[k₁ + a·k₂].
        self.fft_b.process_with_scratch(work, inner);
        // Pass 3: the real split, written in natural order as (re, im) pairs into x (free
        // since pass 1), then copied to `out`: no m-long scratch array.
        let mut last = C::new(0.0, 0.0);
        self.split(work, |k, v| {
            if k == m {
                last = v;
            } else {
                x[2 * k] = v.re;
                x[2 * k + 1] = v.im;
            }
        });
        for (o, p) in out[..m].iter_mut().zip(x.chunks_exact(2)) {
            *o = C::new(p[0], p[1]);
        }
        out[0].im = 0.0;
        out[m] = C::new(last.re, 0.0);
    }

    /// `X[0 … m]`, each `X[k]` given to `put(k, X[k])`, from `Z` held transposed in `work` (`work[k₁·b + k₂] =
    /// Z[k₁ + a·k₂]`): for each `k ≤ m/2` with its mirror `j = m − k`, `X[k] = Fe + W_n^k·Fo`
    /// and `X[j] = conj(Fe − W_n^k·Fo)`, `Z[m] ≡ Z[0]`. With `k = k₁ + a·k₂` (`k₁ ≥ 1`),
    /// `j = (a − k₁) + a·(b − 1 − k₂)`: rows k₁ and a − k₁ of `work` are read once each,
    /// along k₂ forwards and backwards.
    fn split(&self, work: &[C], mut put: impl FnMut(usize, C)) {
        let (a, b, m) = (self.a, self.b, self.n / 2);
        let parts = |zk: C, zj: C| {
            let zj = zj.conj();
            let d = zk - zj;
            ((zk + zj) * 0.5, C::new(0.5 * d.im, -0.5 * d.re))
        };
        // k₁ = 0: k = a·k₂, j = a·(b − k₂); k₂ = 0 pairs DC with Nyquist (Z[m] ≡ Z[0]).
        let row0 = &work[..b];
        for k2 in 0..=b / 2 {
            let zj = if k2 == 0 { row0[0] } else { row0[b - k2] };
            let (fe, fo) = parts(row0[k2], zj);
            let t = self.split_hi[k2] * fo;
            put(a * k2, fe + t);
            put(m - a * k2, (fe - t).conj());
        }
        // k₁ ≥ 1 with its mirror row a − k₁ (k₁ ≤ a/2; the middle row, k₁ = a/2, pairs with
        // itself and is done in full: each of its pairs is computed from both ends, equal up to
        // rounding, and the later one is kept). Row by row: two sequential reads, k₂ forwards
        // in row k₁ and backwards in row a − k₁ (blocking rows to fill the writes' cache
        // lines measured slower: 50–53 against 45 ms per transform, `benches/spectral.rs`).
        for k1 in 1..=a / 2 {
            let (r, q) = (
                &work[k1 * b..(k1 + 1) * b],
                &work[(a - k1) * b..(a - k1 + 1) * b],
            );
            let w1 = self.split_lo[k1];
            for (k2, (&zk, &zj)) in r.iter().zip(q.iter().rev()).enumerate() {
                let j2 = b - 1 - k2;
                // k = k₁ + a·k₂ from row k₁, its mirror from row a − k₁ at column j2;
                // W_n^k = W_{2b}^{k₂} · W_n^{k₁}.
                let (fe, fo) = parts(zk, zj);
                let t = self.split_hi[k2] * w1 * fo;
                put(k1 + a * k2, fe + t);
                put((a - k1) + a * j2, (fe - t).conj());
            }
        }
    }
}

/// Columns taken together in the first pass (their rows of `a` values stay in L2).
const GROUP: usize = 16;

impl RealToComplex<f64> for FourStepReal {
    fn process(&self, input: &mut [f64], output: &mut [C]) -> Result<(), FftError> {
        let mut scratch = self.make_scratch_vec();
        self.process_with_scratch(input, output, &mut scratch)
    }

    /// As realfft's: `input` of `n` values (used as work space: its contents are
    /// destroyed), `output` of `n/2 + 1`, `scratch` of at least
    /// [`RealToComplex::get_scratch_len`] (`16·a` plus the short FFTs' scratch).
    fn process_with_scratch(
        &self,
        input: &mut [f64],
        output: &mut [C],
        scratch: &mut [C],
    ) -> Result<(), FftError> {
        if input.len() != self.n {
            return Err(FftError::InputBuffer(self.n, input.len()));
        }
        if output.len() != self.n / 2 + 1 {
            return Err(FftError::OutputBuffer(self.n / 2 + 1, output.len()));
        }
        if scratch.len() < self.get_scratch_len() {
            return Err(FftError::ScratchBuffer(
                self.get_scratch_len(),
                scratch.len(),
            ));
        }
        self.run(input, output, scratch);
        Ok(())
    }

    fn get_scratch_len(&self) -> usize {
        GROUP * self.a + self.inner_scratch
    }

    fn len(&self) -> usize {
        self.n
    }

    fn make_input_vec(&self) -> Vec<f64> {
        vec![0.0; self.n]
    }

    fn make_output_vec(&self) -> Vec<C> {
        vec![C::new(0.0, 0.0); self.n / 2 + 1]
    }

    fn make_scratch_vec(&self) -> Vec<C> {
        vec![C::new(0.0, 0.0); self.get_scratch_len()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use realfft::RealFftPlanner;

    /// Uniform noise in [−1, 1) from the crate's seeded generator.
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut r = crate::random::Rng::new(seed);
        (0..n).map(|_| 2.0 * r.uniform() - 1.0).collect()
    }

    #[test]
    fn refuses_short_odd_and_rough_lengths() {
        assert!(FourStepReal::new(FOUR_STEP_MIN / 2).is_none());
        assert!(FourStepReal::new(FOUR_STEP_MIN + 1).is_none());
        // n/2 = 2·524 309 (prime): no factor pair near √(n/2).
        assert!(FourStepReal::new(4 * 524_309).is_none());
        let p = FourStepReal::new(3_072_000).unwrap();
        let (a, b) = p.factors();
        assert_eq!(a * b, 1_536_000);
        assert!(a <= b && a * 8 >= (1_536_000f64).sqrt() as usize);
    }

    /// Bins of a long transform against a naive DFT in extended precision (each bin summed
    /// directly, angles reduced exactly by integer arithmetic).
    #[test]
    fn bins_match_a_naive_dft() {
        let n = 1_049_760; // 2⁵·3⁸·5, n/2 = 524 880
        let x = noise(n, 11);
        let p = FourStepReal::new(n).unwrap();
        let mut input = x.clone();
        let mut out = p.make_output_vec();
        p.process(&mut input, &mut out).unwrap();
        let rms = (n as f64 / 3.0).sqrt(); // |X[k]| scale for uniform noise of variance 1/3
        for k in [
            0usize, 1, 2, 17, 1000, 262_439, 262_440, 262_441, 524_879, 524_880,
        ] {
            let (mut re, mut im) = (0.0f64, 0.0f64);
            for (j, &v) in x.iter().enumerate() {
                let e = (j as u128 * k as u128 % n as u128) as f64;
                let (s, c) = (-2.0 * PI * e / n as f64).sin_cos();
                re += v * c;
                im += v * s;
            }
            let err = (out[k] - C::new(re, im)).norm();
            assert!(err < 1e-10 * rms, "bin {k}: {:?} vs ({re}, {im})", out[k]);
        }
        assert_eq!(out[0].im, 0.0);
        assert_eq!(out[n / 2].im, 0.0);
    }

    /// Every bin against realfft's plan of the same length.
    #[test]
    fn every_bin_matches_realfft() {
        // n/2 with a near-square factor pair: 1200·1280, 512·1024, 840·896 and (both odd,
        // no self-paired middle row or column) 1125·1215.
        for n in [
            3_072_000usize,
            1_048_576,
            2 * 3 * 5 * 7 * 7 * 1024,
            2 * 1125 * 1215,
        ] {
            let x = noise(n, n as u64);
            let p = FourStepReal::new(n).unwrap();
            let (a, b) = p.factors();
            assert_eq!(2 * a * b, n);
            let r = RealFftPlanner::<f64>::new().plan_fft_forward(n);
            let (mut i1, mut i2) = (x.clone(), x.clone());
            let (mut o1, mut o2) = (p.make_output_vec(), r.make_output_vec());
            p.process(&mut i1, &mut o1).unwrap();
            r.process(&mut i2, &mut o2).unwrap();
            let scale = (n as f64).sqrt();
            let worst = o1
                .iter()
                .zip(&o2)
                .map(|(u, v)| (u - v).norm())
                .fold(0.0, f64::max);
            assert!(worst < 1e-12 * scale, "n {n}: worst {worst}");
        }
    }

    #[test]
    fn wrong_buffers_are_errors() {
        let p = FourStepReal::new(FOUR_STEP_MIN).unwrap();
        let mut out = p.make_output_vec();
        let mut short = vec![0.0; 10];
        assert!(matches!(
            p.process(&mut short, &mut out),
            Err(FftError::InputBuffer(_, 10))
        ));
        let mut input = p.make_input_vec();
        let mut scratch = vec![C::new(0.0, 0.0); 3];
        assert!(matches!(
            p.process_with_scratch(&mut input, &mut out, &mut scratch),
            Err(FftError::ScratchBuffer(_, 3))
        ));
    }
}
