//! Interpolating cubic B-spline on uniformly spaced samples (internal).
//!
//! Why a B-spline and not Keys' cubic convolution: the interpolating cubic spline has a much
//! flatter pass band (its frequency response is 1 − O(f⁴), Keys' is 1 − O(f²)·…, Unser 1999
//! Fig. 5), which matters when a time-synchronous average is built from samples taken between
//! the input samples. Cost: one O(n) recursive prefilter, then 4 taps per evaluation.
//!
//! Reference: M. Unser, "Splines: a perfect fit for signal and image processing", IEEE Signal
//! Processing Magazine 16(6):22–38, 1999; the prefilter as in P. Thévenaz, T. Blu, M. Unser,
//! "Interpolation revisited", IEEE TMI 19(7), 2000 (mirror boundary, z = √3 − 2). Same result
//! as `scipy.ndimage.map_coordinates(x, …, order=3, mode='mirror')`.

/// Cubic B-spline coefficients of a sequence, mirror-symmetric boundary (x[−k] = x[k],
/// x[n−1+k] = x[n−1−k]).
#[derive(Debug, Clone)]
pub(crate) struct CubicSpline {
    c: Vec<f64>,
}

pub(crate) const POLE: f64 = -0.267_949_192_431_122_7; // √3 − 2

impl CubicSpline {
    /// Prefilters `x` (needs `x.len() ≥ 2`; callers check).
    pub(crate) fn new(x: &[f64]) -> Self {
        Self::new_in(Vec::new(), x)
    }

    /// [`CubicSpline::new`] with the coefficients written into `buf` (cleared first), e.g. a
    /// planner work buffer: a long record's spline then needs no fresh allocation.
    pub(crate) fn new_in(mut buf: Vec<f64>, x: &[f64]) -> Self {
        let n = x.len();
        debug_assert!(n >= 2);
        let z = POLE;
        let lambda = (1.0 - z) * (1.0 - 1.0 / z); // = 6
        buf.clear();
        buf.extend(x.iter().map(|v| v * lambda));
        let mut c = buf;
        // Causal initial value for the mirror extension (period 2n − 2).
        let horizon = 40usize; // |z|^40 ≈ 1e-23
        if n > horizon {
            let mut zk = 1.0;
            let mut sum = 0.0;
            for v in c.iter().take(horizon) {
                sum += zk * v;
                zk *= z;
            }
            c[0] = sum;
        } else {
            let zn = z.powi(n as i32 - 1);
            let iz = 1.0 / z;
            let mut z2n = zn * zn * iz;
            let mut sum = c[0] + zn * c[n - 1];
            let mut zk = z;
            for v in c.iter().take(n - 1).skip(1) {
                sum += (zk + z2n) * v;
                zk *= z;
                z2n *= iz;
            }
            c[0] = sum / (1.0 - zn * zn);
        }
        bspline_recursions(&mut c);
        CubicSpline { c }
    }

    /// The spline at fractional sample position `p` (clamped to `[0, n − 1]`).
    #[inline]
    pub(crate) fn eval(&self, p: f64) -> f64 {
        let n = self.c.len();
        let last = (n - 1) as f64;
        let p = p.clamp(0.0, last);
        // p ≥ 0: truncation is floor (and needs no libm call)
        let i = (p as usize).min(n - 2);
        let t = p - i as f64;
        let [w0, w1, w2, w3] = weights(t);
        if i >= 1 && i + 2 < n {
            let c = &self.c[i - 1..i + 3];
            w0 * c[0] + w1 * c[1] + w2 * c[2] + w3 * c[3]
        } else {
            let at = |k: isize| -> f64 {
                let m = (n - 1) as isize;
                let mut k = k;
                if k < 0 {
                    k = -k;
                }
                if k > m {
                    k = 2 * m - k;
                }
                self.c[k.clamp(0, m) as usize]
            };
            let i = i as isize;
            w0 * at(i - 1) + w1 * at(i) + w2 * at(i + 1) + w3 * at(i + 2)
        }
    }

    /// The spline at the positions `p0 + j · step` into `out[j]`, j = 0 … `out.len()` − 1
    /// (each clamped to `[0, n − 1]`): the same values as [`eval`](Self::eval), with the
    /// interior positions (all four taps inside the data) on a branch-light path.
    ///
    /// Why a slice and signed conversions: this is the inner loop of every TSA (≈ 10⁷
    /// evaluations per diagnosis). `usize ↔ f64` conversions have no SSE2 instruction (the
    /// compiler emits a range test and a fix-up for each); `i64 ↔ f64` are single
    /// instructions and give the same values here (0 ≤ j, p < 2⁵³). Writing to a slice
    /// instead of calling a per-value closure lets the caller run its accumulation as a
    /// separate, vectorisable pass.
    ///
    /// A row wholly inside (positions are monotone in j: `j·step` and `p0 + ·` round
    /// monotonically, so the first and last bound them all) is evaluated two positions per
    /// step with no range test: the two evaluations interleave, and the compiler pairs their
    /// weight arithmetic in SIMD registers (3.08 M evaluations in a scratch loop: 14.4 ms
    /// against 18.0 ms one at a time; a TSA of 1500 revolutions of 2048 samples, best of 8:
    /// 30–34 ms against 34–35 ms; a one-at-a-time loop without the range test gained
    /// nothing). Each value is computed by the same operations as below, bit for bit.
    #[inline]
    pub(crate) fn eval_uniform_into(&self, p0: f64, step: f64, out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::has_avx2() {
            // SAFETY: the CPU has the features the function is compiled for (checked above).
            return unsafe { self.eval_uniform_into_avx2(p0, step, out) };
        }
        self.eval_uniform_into_body(p0, step, out)
    }

    /// [`eval_uniform_into`](Self::eval_uniform_into) compiled for AVX2
    /// ([`crate::cpu`]): the same operations, bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn eval_uniform_into_avx2(&self, p0: f64, step: f64, out: &mut [f64]) {
        self.eval_uniform_into_body(p0, step, out)
    }

    #[inline(always)]
    fn eval_uniform_into_body(&self, p0: f64, step: f64, out: &mut [f64]) {
        let n = self.c.len();
        let hi = n as f64 - 2.0; // interior: 1 ≤ p < n − 2, so i − 1 ≥ 0 and i + 2 ≤ n − 1
        let c = &self.c[..];
        // The spline at an interior position p.
        let tap = |p: f64| -> f64 {
            let i = p as i64;
            let t = p - i as f64;
            let [w0, w1, w2, w3] = weights(t);
            let i = i as usize;
            let c = &c[i - 1..i + 3];
            w0 * c[0] + w1 * c[1] + w2 * c[2] + w3 * c[3]
        };
        let last = p0 + out.len().saturating_sub(1) as i64 as f64 * step;
        if p0 >= 1.0 && last < hi && step >= 0.0 {
            let mut pairs = out.chunks_exact_mut(2);
            let mut j = 0i64;
            for o in &mut pairs {
                let (pa, pb) = (p0 + j as f64 * step, p0 + (j + 1) as f64 * step);
                let (ia, ib) = (pa as i64, pb as i64);
                let (wa, wb) = (weights(pa - ia as f64), weights(pb - ib as f64));
                let (ca, cb) = (
                    &c[ia as usize - 1..ia as usize + 3],
                    &c[ib as usize - 1..ib as usize + 3],
                );
                o[0] = wa[0] * ca[0] + wa[1] * ca[1] + wa[2] * ca[2] + wa[3] * ca[3];
                o[1] = wb[0] * cb[0] + wb[1] * cb[1] + wb[2] * cb[2] + wb[3] * cb[3];
                j += 2;
            }
            if let [o] = pairs.into_remainder() {
                *o = tap(p0 + j as f64 * step);
            }
            return;
        }
        for (j, o) in out.iter_mut().enumerate() {
            let p = p0 + j as i64 as f64 * step;
            *o = if p >= 1.0 && p < hi {
                tap(p)
            } else {
                self.eval(p)
            };
        }
    }
}

/// Interleaved chains of the recursions (4 independent dependency chains hide the
/// multiply–add latency).
const LANES: usize = 4;
/// Terms of the truncated sums that start a chain: |z|⁴⁰ ≈ 1.4·10⁻²³.
const HORIZON: usize = 40;

/// The causal and anti-causal recursions of the cubic B-spline prefilter (Unser, Aldroubi &
/// Eden 1993), in place, z = √3 − 2:
///
/// ```text
/// c⁺[k] = c[k] + z c⁺[k−1],  k = 1 … n−1       (c[0] holds the causal initial value c⁺[0])
/// c[n−1] = z/(z² − 1) · (c⁺[n−1] + z c⁺[n−2])   (mirror boundary)
/// c[k]  = z (c[k+1] − c⁺[k]),  k = n−2 … 0
/// ```
///
/// For n ≥ 8·HORIZON the sequence is cut into 4 blocks run as interleaved chains; a block
/// that does not start at an end starts from the closed form of the recursion it continues,
/// truncated after 40 terms: c⁺[s] = Σᵢ zⁱ c[s−i] and c[e] = −Σᵢ z^{i+1} c⁺[e+i] (i < 40,
/// |z|⁴⁰ ≈ 1.4·10⁻²³, as the causal initial value), so the result equals the serial one to
/// rounding.
pub(crate) fn bspline_recursions(c: &mut [f64]) {
    let z = POLE;
    let n = c.len();
    if n < 2 {
        return;
    }
    if n < 8 * HORIZON {
        for k in 1..n {
            c[k] += z * c[k - 1];
        }
        c[n - 1] = (z / (z * z - 1.0)) * (c[n - 1] + z * c[n - 2]);
        for k in (0..n - 1).rev() {
            c[k] = z * (c[k + 1] - c[k]);
        }
        return;
    }
    let l = n / LANES; // block b = [b·l, (b+1)·l), the last block runs to n
                       // causal: chain starts from the (untouched) input
    let mut init = [0.0; LANES];
    for (b, v) in init.iter_mut().enumerate().skip(1) {
        let s = b * l;
        let mut zk = 1.0;
        for i in 0..HORIZON {
            *v += zk * c[s - i];
            zk *= z;
        }
    }
    for (b, v) in init.iter().enumerate().skip(1) {
        c[b * l] = *v;
    }
    for k in 1..l {
        for b in 0..LANES {
            let i = b * l + k;
            c[i] += z * c[i - 1];
        }
    }
    for i in LANES * l..n {
        c[i] += z * c[i - 1];
    }
    // anti-causal: chain starts from the (complete) causal output
    for (b, v) in init.iter_mut().enumerate().take(LANES - 1) {
        let e = (b + 1) * l - 1;
        let mut zk = z;
        *v = 0.0;
        for i in 0..HORIZON {
            *v -= zk * c[e + i];
            zk *= z;
        }
    }
    c[n - 1] = (z / (z * z - 1.0)) * (c[n - 1] + z * c[n - 2]);
    for i in (LANES * l - 1..n - 1).rev() {
        c[i] = z * (c[i + 1] - c[i]);
    }
    for (b, v) in init.iter().enumerate().take(LANES - 1) {
        c[(b + 1) * l - 1] = *v;
    }
    for k in 1..l {
        for b in 0..LANES {
            let i = (b + 1) * l - 1 - k;
            c[i] = z * (c[i + 1] - c[i]);
        }
    }
}

/// Cubic B-spline weights of the taps i − 1 … i + 2 at fraction `t` ∈ [0, 1] (Unser 1999):
/// ((1−t)³, 4 − 6t² + 3t³, 1 + 3t + 3t² − 3t³, t³) / 6 — the 1/6 as one multiplication
/// (`SIXTH`), not four divisions (a division costs ~4× a multiplication; the results differ
/// from the divided form by rounding only, ≤ 2 ulp).
#[inline]
fn weights(t: f64) -> [f64; 4] {
    const SIXTH: f64 = 1.0 / 6.0;
    let t2 = t * t;
    let t3 = t2 * t;
    let u = 1.0 - t;
    [
        u * u * u * SIXTH,
        (4.0 - 6.0 * t2 + 3.0 * t3) * SIXTH,
        (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) * SIXTH,
        t3 * SIXTH,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_the_samples() {
        for n in [2usize, 3, 5, 17, 41, 300] {
            let x: Vec<f64> = (0..n).map(|i| ((i * 7919 % 13) as f64).sin()).collect();
            let s = CubicSpline::new(&x);
            for (i, v) in x.iter().enumerate() {
                assert!((s.eval(i as f64) - v).abs() < 1e-12, "n={n} i={i}");
            }
        }
    }

    /// The uniform-grid evaluation equals the clamped one-position [`CubicSpline::eval`], bit
    /// for bit: rows wholly inside (the two-at-a-time path, even and odd lengths), rows that
    /// start before the interior or run past it, a single position and an empty row.
    #[test]
    fn uniform_rows_equal_single_evaluations_bit_for_bit() {
        let x: Vec<f64> = (0..1000).map(|i| ((i * 7919 % 101) as f64).sin()).collect();
        let s = CubicSpline::new(&x);
        for (p0, step, len) in [
            (1.5, 0.9915, 101),
            (1.5, 0.9915, 100),
            (3.25, 1.7, 1),
            (0.2, 1.3, 50),
            (985.0, 0.7, 30),
            (10.0, 1.0, 0),
        ] {
            let mut out = vec![f64::NAN; len];
            s.eval_uniform_into(p0, step, &mut out);
            // Whichever compiled version ran (`crate::cpu`), the portable body agrees.
            let mut portable = vec![f64::NAN; len];
            s.eval_uniform_into_body(p0, step, &mut portable);
            assert!(out
                .iter()
                .zip(&portable)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
            for (j, v) in out.iter().enumerate() {
                let want = s.eval(p0 + j as i64 as f64 * step);
                assert_eq!(v.to_bits(), want.to_bits(), "p0 {p0}, j {j}");
            }
        }
    }

    #[test]
    fn reproduces_a_cubic_away_from_the_ends() {
        // Cubic B-spline interpolation reproduces polynomials of degree ≤ 3 exactly; the mirror
        // boundary perturbs them by O(|z|^d) at distance d from an end (|z|^40 ≈ 1e-23).
        let f = |t: f64| 0.3 - 1.2 * t + 0.05 * t * t - 0.001 * t * t * t;
        let x: Vec<f64> = (0..200).map(|i| f(i as f64)).collect();
        let s = CubicSpline::new(&x);
        for k in 0..500 {
            let p = 60.0 + k as f64 * 0.161;
            assert!((s.eval(p) - f(p)).abs() < 1e-9 * f(p).abs().max(1.0), "{p}");
        }
    }

    #[test]
    fn band_limited_sine_error_is_small() {
        // A sine at 0.1 cycles/sample: the cubic spline error is ≈ (πf)⁴/… < 1e-3.
        let f = 0.1;
        let x: Vec<f64> = (0..400)
            .map(|i| (2.0 * std::f64::consts::PI * f * i as f64).sin())
            .collect();
        let s = CubicSpline::new(&x);
        let mut worst: f64 = 0.0;
        for k in 0..1000 {
            let p = 50.0 + k as f64 * 0.2999;
            worst = worst.max((s.eval(p) - (2.0 * std::f64::consts::PI * f * p).sin()).abs());
        }
        assert!(worst < 1e-3, "{worst}");
        assert!(worst > 1e-8); // it is an interpolator, not an oracle copy
    }
    #[test]
    fn long_sequences_interpolate_their_samples() {
        // The blocked recursion (n ≥ 320) must keep the interpolation property S(i) = x[i]
        // everywhere, in particular at the block joins, and agree with the serial recursion
        // (computed here by the plain loops) to rounding.
        for n in [320usize, 1001, 20_003] {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7919 % 113) as f64 * 0.37).sin() + 1e-3 * i as f64)
                .collect();
            let s = CubicSpline::new(&x);
            let worst = x
                .iter()
                .enumerate()
                .map(|(i, v)| (s.eval(i as f64) - v).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-12, "n={n}: {worst}");
            // the serial recursions, written out
            let z = POLE;
            let mut c: Vec<f64> = x.iter().map(|v| 6.0 * v).collect();
            let mut zk = 1.0;
            let mut sum = 0.0;
            for v in x.iter().take(40) {
                sum += zk * 6.0 * v;
                zk *= z;
            }
            c[0] = sum;
            for k in 1..n {
                c[k] += z * c[k - 1];
            }
            c[n - 1] = (z / (z * z - 1.0)) * (c[n - 1] + z * c[n - 2]);
            for k in (0..n - 1).rev() {
                c[k] = z * (c[k + 1] - c[k]);
            }
            let dev = c
                .iter()
                .zip(&s.c)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(dev < 1e-12, "n={n}: {dev}");
        }
    }
}
