//! Four-step (Bailey) FFTs of long records, split over scoped threads (internal).
//!
//! ```text
//! N = N1·N2 (N1 ≤ N2, N1 the largest divisor ≤ √N),  input index j = N2·j1 + j2,
//! output index k = k1 + N1·k2,  W = e^{s·2πi/N}  (s = −1 forward, +1 inverse)
//! 1. transpose: column j2 of the N1×N2 input becomes row j2
//! 2. N2 FFTs of length N1 over j1 (rows), then × W^{j2·k1}
//! 3. transpose: row k1 holds Y[·][k1];  N1 FFTs of length N2 over j2
//! 4. transpose: out[k1 + N1·k2]
//! ```
//!
//! Each output element is computed by the same arithmetic whatever the thread count (rows and
//! transposed tiles are only distributed, never split), so results are bit-identical for 1
//! or many threads. The sub-FFTs are rustfft plans from the [`Planner`]; the twiddles
//! `W^m = T_hi[m >> b]·T_lo[m & (2^b − 1)]` come from two tables of `sin_cos` values of exact
//! angles (error a few ulp). The first transpose reads its input through a closure and the
//! last one writes through a map, so packing, masking and envelope passes fuse into them.

use std::sync::Arc;

use realfft::num_complex::Complex;
use rustfft::Fft;

use super::plan::Planner;

type C = Complex<f64>;

/// Length from which the envelope pipeline's transforms use the four-step FFT.
pub(crate) const FOUR_STEP_MIN: usize = 1 << 18;

/// Transposition tile (elements per side).
const TILE: usize = 32;

/// `(N1, N2)` with `N1·N2 = n`, `N1` the largest divisor of `n` with `N1 ≤ √n`; `None` when
/// that is 1 (a prime `n`: no split).
pub(crate) fn split(n: usize) -> Option<(usize, usize)> {
    let mut d = (n as f64).sqrt() as usize;
    while d > 1 {
        if n.is_multiple_of(d) {
            return Some((d, n / d));
        }
        d -= 1;
    }
    None
}

/// `W^m = e^{s·2πi·m/n}` for `0 ≤ m < n` by two table look-ups and one complex product.
pub(crate) struct Twiddles {
    hi: Vec<C>,
    lo: Vec<C>,
    bits: u32,
}

impl Twiddles {
    /// Tables for `e^{sign·2πi·m/n}`.
    pub(crate) fn new(n: usize, sign: f64) -> Self {
        let bits = (usize::BITS - n.max(1).leading_zeros()).div_ceil(2);
        let b = 1usize << bits;
        let w = sign * 2.0 * std::f64::consts::PI / n as f64;
        let at = |m: usize| {
            let (s, c) = (w * m as f64).sin_cos();
            C::new(c, s)
        };
        Twiddles {
            hi: (0..n / b + 1).map(|h| at(h * b)).collect(),
            lo: (0..b).map(at).collect(),
            bits,
        }
    }

    /// `e^{sign·2πi·m/n}` (`m < n`).
    #[inline]
    pub(crate) fn get(&self, m: usize) -> C {
        self.hi[m >> self.bits] * self.lo[m & ((1 << self.bits) - 1)]
    }
}

/// Runs `f(first_row, rows)` over `buf` cut into rows of `row_len` (the last may be short),
/// the rows dealt out in contiguous blocks to at most `threads` scoped threads.
pub(crate) fn par_rows<T: Send>(
    buf: &mut [T],
    row_len: usize,
    threads: usize,
    f: impl Fn(usize, &mut [T]) + Sync,
) {
    let rows = buf.len().div_ceil(row_len);
    let per = rows.div_ceil(threads.clamp(1, rows.max(1)));
    if per >= rows {
        f(0, buf);
        return;
    }
    std::thread::scope(|s| {
        for (b, chunk) in buf.chunks_mut(per * row_len).enumerate() {
            let f = &f;
            s.spawn(move || f(b * per, chunk));
        }
    });
}

/// `dst[j·r + i] = map(get(i·c + j))`: the transpose of the `r × c` matrix read by `get`,
/// split over threads by destination rows. Each `TILE × TILE` block is read along source
/// rows into a local tile and written along destination rows, so both sides stream whole
/// cache lines (a direct strided copy at a power-of-two stride thrashes the cache sets).
fn transpose<T: Send + Copy>(
    r: usize,
    c: usize,
    get: &(impl Fn(usize) -> C + Sync),
    map: &(impl Fn(C) -> T + Sync),
    dst: &mut [T],
    threads: usize,
) {
    par_rows(dst, r, threads, |j_first, rows| {
        let nrows = rows.len() / r;
        let mut tile = [C::new(0.0, 0.0); TILE * TILE];
        for jt in (0..nrows).step_by(TILE) {
            let jn = TILE.min(nrows - jt);
            for it in (0..r).step_by(TILE) {
                let iend = (it + TILE).min(r);
                for i in it..iend {
                    let base = i * c + j_first + jt;
                    for dj in 0..jn {
                        tile[dj * TILE + (i - it)] = get(base + dj);
                    }
                }
                for dj in 0..jn {
                    let row = &mut rows[(jt + dj) * r + it..(jt + dj) * r + iend];
                    for (o, &v) in row.iter_mut().zip(&tile[dj * TILE..]) {
                        *o = map(v);
                    }
                }
            }
        }
    });
}

/// The plans and twiddles of one four-step transform of length `n1·n2`.
pub(crate) struct FourStep {
    n1: usize,
    n2: usize,
    f1: Arc<dyn Fft<f64>>,
    f2: Arc<dyn Fft<f64>>,
    tw: Twiddles,
}

impl FourStep {
    /// The forward (`inverse = false`, `e^{−2πi…}`) or inverse (unnormalised, `e^{+2πi…}`)
    /// transform of length `n`, `None` when `n` does not split (prime).
    pub(crate) fn new(planner: &mut Planner, n: usize, inverse: bool) -> Option<Self> {
        let (n1, n2) = split(n)?;
        let plan = |p: &mut Planner, m| {
            if inverse {
                p.complex_inverse(m)
            } else {
                p.complex_forward(m)
            }
        };
        Some(FourStep {
            n1,
            n2,
            f1: plan(planner, n1),
            f2: plan(planner, n2),
            tw: Twiddles::new(n, if inverse { 1.0 } else { -1.0 }),
        })
    }

    /// Length.
    pub(crate) fn len(&self) -> usize {
        self.n1 * self.n2
    }

    /// `out[k] = map(Σ_j input(j)·W^{jk})` for `k < n`; `work` and `work2` (length `n`
    /// each) are scratch.
    pub(crate) fn run<T: Send + Copy>(
        &self,
        input: impl Fn(usize) -> C + Sync,
        map: impl Fn(C) -> T + Sync,
        (work, work2): (&mut [C], &mut [C]),
        out: &mut [T],
        threads: usize,
    ) {
        let (n1, n2) = (self.n1, self.n2);
        let n = n1 * n2;
        debug_assert!(work.len() == n && work2.len() == n && out.len() == n);
        let id = |z: C| z;
        // 1. row j2 of `work` = column j2 of the input (n1 × n2)
        transpose(n1, n2, &input, &id, work, threads);
        // 2. length-n1 FFTs of the rows, × W^{j2·k1}
        let tw = &self.tw;
        par_rows(work, n1, threads, |first, rows| {
            let mut scratch = vec![C::new(0.0, 0.0); self.f1.get_inplace_scratch_len()];
            for (r, row) in rows.chunks_exact_mut(n1).enumerate() {
                self.f1.process_with_scratch(row, &mut scratch);
                let j2 = first + r;
                let mut m = 0usize;
                for v in row.iter_mut().skip(1) {
                    m += j2;
                    if m >= n {
                        m -= n;
                    }
                    *v *= tw.get(m);
                }
            }
        });
        // 3. row k1 of `work2` = Y[·][k1]; length-n2 FFTs of the rows
        let src: &[C] = work;
        transpose(n2, n1, &|i| src[i], &id, work2, threads);
        par_rows(work2, n2, threads, |_, rows| {
            let mut scratch = vec![C::new(0.0, 0.0); self.f2.get_inplace_scratch_len()];
            self.f2.process_with_scratch(rows, &mut scratch);
        });
        // 4. out[k1 + n1·k2] = row k1, column k2
        let src: &[C] = work2;
        transpose(n1, n2, &|i| src[i], &map, out, threads);
    }
}

/// The forward real FFT of even length `n = 2h` by the even/odd packing
/// `z[j] = x[2j] + i·x[2j+1]`, a complex four-step FFT `Z` of length `h`, and the split
///
/// ```text
/// X[k] = ½(Z[k] + Z*[h−k]) − ½ i·e^{−2πik/n}·(Z[k] − Z*[h−k]),   k = 0 … h  (Z[h] ≡ Z[0])
/// ```
pub(crate) struct RealFourStep {
    half: FourStep,
    tw: Twiddles,
}

impl RealFourStep {
    /// The plan for length `n`; `None` unless `n` is even and `n/2` splits.
    pub(crate) fn new(planner: &mut Planner, n: usize) -> Option<Self> {
        if !n.is_multiple_of(2) {
            return None;
        }
        Some(RealFourStep {
            half: FourStep::new(planner, n / 2, false)?,
            tw: Twiddles::new(n, -1.0),
        })
    }

    /// `out[k] = emit(X[k], cos 2πk/n)` for `k = 0 … n/2` (`out.len() = n/2 + 1`), where `X`
    /// is the DFT of the real sequence `x(0 … n−1)`. `z`, `work`, `work2` have length `n/2`.
    pub(crate) fn run<T: Send + Copy>(
        &self,
        x: impl Fn(usize) -> f64 + Sync,
        emit: impl Fn(C, f64) -> T + Sync,
        (z, work, work2): (&mut [C], &mut [C], &mut [C]),
        out: &mut [T],
        threads: usize,
    ) {
        let h = self.half.len();
        debug_assert!(out.len() == h + 1 && z.len() == h);
        self.half.run(
            |j| C::new(x(2 * j), x(2 * j + 1)),
            |v| v,
            (work, work2),
            z,
            threads,
        );
        let z: &[C] = z;
        let tw = &self.tw;
        par_rows(out, 4096, threads, |first, chunk| {
            for (i, o) in chunk.iter_mut().enumerate() {
                let k = first * 4096 + i;
                let a = z[if k == h { 0 } else { k }];
                let b = z[if k == 0 { 0 } else { h - k }].conj();
                let w = tw.get(k);
                let d = a - b;
                // −½ i·w·d
                let t = C::new(w.re * d.im + w.im * d.re, -(w.re * d.re - w.im * d.im));
                *o = emit((a + b) * 0.5 + t * 0.5, w.re);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive_dft(x: &[C], sign: f64) -> Vec<C> {
        let n = x.len();
        (0..n)
            .map(|k| {
                x.iter().enumerate().fold(C::new(0.0, 0.0), |a, (j, v)| {
                    let ph = sign * 2.0 * std::f64::consts::PI * ((j * k) % n) as f64 / n as f64;
                    a + v * C::new(ph.cos(), ph.sin())
                })
            })
            .collect()
    }

    fn signal(n: usize) -> Vec<C> {
        (0..n)
            .map(|i| {
                C::new(
                    (0.37 * i as f64).sin() + 0.1,
                    ((i * 7919 % 1009) as f64) / 1009.0,
                )
            })
            .collect()
    }

    fn complex(n: usize, inverse: bool, threads: usize, x: &[C]) -> Vec<C> {
        let mut p = Planner::new();
        let f = FourStep::new(&mut p, n, inverse).unwrap();
        let (mut w1, mut w2, mut out) = (
            vec![C::default(); n],
            vec![C::default(); n],
            vec![C::default(); n],
        );
        f.run(|j| x[j], |v| v, (&mut w1, &mut w2), &mut out, threads);
        out
    }

    fn real(n: usize, threads: usize, x: &[f64]) -> Vec<C> {
        let mut p = Planner::new();
        let f = RealFourStep::new(&mut p, n).unwrap();
        let h = n / 2;
        let mut b = (
            vec![C::default(); h],
            vec![C::default(); h],
            vec![C::default(); h],
        );
        let mut out = vec![C::default(); h + 1];
        f.run(
            |j| x[j],
            |v, _| v,
            (&mut b.0, &mut b.1, &mut b.2),
            &mut out,
            threads,
        );
        out
    }

    fn max_err(a: &[C], b: &[C]) -> f64 {
        let scale = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
        a.iter()
            .zip(b)
            .map(|(u, v)| (u - v).norm())
            .fold(0.0, f64::max)
            / scale
    }

    #[test]
    fn split_is_the_largest_divisor_below_the_root() {
        assert_eq!(split(1 << 22), Some((2048, 2048)));
        assert_eq!(split(1 << 21), Some((1024, 2048)));
        assert_eq!(split(60), Some((6, 10)));
        assert_eq!(split(97), None);
    }

    #[test]
    fn complex_four_step_equals_the_dft_sum() {
        for n in [12usize, 60, 96, 1001, 2048] {
            let x = signal(n);
            for inverse in [false, true] {
                let want = naive_dft(&x, if inverse { 1.0 } else { -1.0 });
                let got = complex(n, inverse, 2, &x);
                assert!(max_err(&got, &want) < 1e-12, "n = {n}, inverse = {inverse}");
            }
        }
    }

    #[test]
    fn real_four_step_equals_the_dft_sum() {
        for n in [24usize, 120, 2002, 4096] {
            let x: Vec<f64> = signal(n).iter().map(|v| v.re + v.im).collect();
            let xc: Vec<C> = x.iter().map(|&v| C::new(v, 0.0)).collect();
            let want = naive_dft(&xc, -1.0);
            let got = real(n, 3, &x);
            assert!(max_err(&got, &want[..n / 2 + 1]) < 1e-12, "n = {n}");
        }
    }

    #[test]
    fn long_four_step_matches_rustfft_and_realfft_bit_equal_for_any_thread_count() {
        let n = 1 << 18;
        let x = signal(n);
        let mut p = Planner::new();
        let mut want = x.clone();
        p.complex_forward(n).process(&mut want);
        let got = complex(n, false, 1, &x);
        assert!(max_err(&got, &want) < 1e-12);
        for t in [2, 3, 5] {
            let other = complex(n, false, t, &x);
            assert!(
                got.iter()
                    .zip(&other)
                    .all(|(a, b)| a.re.to_bits() == b.re.to_bits()
                        && a.im.to_bits() == b.im.to_bits()),
                "threads {t}"
            );
        }
        let xr: Vec<f64> = x.iter().map(|v| v.re).collect();
        let mut input = xr.clone();
        let mut want = vec![C::default(); n / 2 + 1];
        p.forward(n).process(&mut input, &mut want).unwrap();
        let got = real(n, 1, &xr);
        assert!(max_err(&got, &want) < 1e-12);
        let other = real(n, 2, &xr);
        assert!(got
            .iter()
            .zip(&other)
            .all(|(a, b)| a.re.to_bits() == b.re.to_bits() && a.im.to_bits() == b.im.to_bits()));
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use std::time::Instant;

    #[test]
    #[ignore]
    fn time_four_step_against_rustfft() {
        let n = 1 << 22;
        let x: Vec<C> = (0..n).map(|i| C::new((i as f64).sin(), 0.0)).collect();
        let mut p = Planner::new();
        let fft = p.complex_forward(n);
        let mut buf = x.clone();
        let mut scratch = vec![C::default(); fft.get_inplace_scratch_len()];
        let f = FourStep::new(&mut p, n, false).unwrap();
        let (mut w1, mut w2, mut out) = (x.clone(), x.clone(), x.clone());
        for _ in 0..3 {
            let t = Instant::now();
            buf.copy_from_slice(&x);
            fft.process_with_scratch(&mut buf, &mut scratch);
            let a = t.elapsed();
            let mut parts = vec![];
            for th in [1, 2] {
                let t = Instant::now();
                f.run(|j| x[j], |v| v, (&mut w1, &mut w2), &mut out, th);
                parts.push(t.elapsed());
            }
            let t = Instant::now();
            let id = |z: C| z;
            transpose(2048, 2048, &|i| x[i], &id, &mut w1, 1);
            let tr = t.elapsed();
            let t = Instant::now();
            let f1 = p.complex_forward(2048);
            let mut s = vec![C::default(); f1.get_inplace_scratch_len()];
            f1.process_with_scratch(&mut w1, &mut s);
            let rows = t.elapsed();
            let t = Instant::now();
            w2.copy_from_slice(&w1);
            let cp = t.elapsed();
            let t = Instant::now();
            transpose(2048, 2048, &|i| x[i], &id, &mut w1, 2);
            let tr2 = t.elapsed();
            eprintln!("copy {cp:?} transpose 2t {tr2:?}");
            eprintln!(
                "rustfft {a:?}  four-step 1t {:?} 2t {:?}  transpose {tr:?} rows {rows:?}",
                parts[0], parts[1]
            );
        }
    }
}
