//! [`sosfilt`], [`sosfilt_with_zi`], [`sosfilt_zi`]: causal filtering by a cascade of
//! second-order sections (transposed direct form II).

use super::sos::Sos;
use crate::{Error, Result};

/// Causal filtering of `x` by `sos` from rest (zero initial state), as
/// `scipy.signal.sosfilt(sos, x)`.
///
/// Per section, transposed direct form II (scipy's `_sosfilt`):
///
/// ```text
/// y[n]  = b0 x[n] + z0[n−1]
/// z0[n] = b1 x[n] − a1 y[n] + z1[n−1]
/// z1[n] = b2 x[n] − a2 y[n]
/// ```
///
/// and the output of each section feeds the next.
///
/// # Example
/// ```
/// use gearscope::filter::{sosfilt, Sos};
/// // y[n] = x[n] + 0.5 y[n−1]: impulse response 0.5^n.
/// let s = Sos::new(vec![[1.0, 0.0, 0.0, 1.0, -0.5, 0.0]]).unwrap();
/// let y = sosfilt(&s, &[1.0, 0.0, 0.0, 0.0]);
/// assert!(y.iter().zip([1.0, 0.5, 0.25, 0.125]).all(|(a, b)| (a - b).abs() < 1e-15));
/// ```
pub fn sosfilt(sos: &Sos, x: &[f64]) -> Vec<f64> {
    let mut y = x.to_vec();
    let mut zi = vec![[0.0; 2]; sos.n_sections()];
    cascade_forward(sos.sections(), &mut y, &mut zi);
    y
}

/// [`sosfilt`] from initial state `zi` (one `[z0, z1]` per section); returns the output and
/// the final state, as `scipy.signal.sosfilt(sos, x, zi=zi)`.
///
/// # Errors
/// [`Error::LengthMismatch`] unless `zi` has one entry per section.
///
/// # Example
/// ```
/// use gearscope::filter::{butter, sosfilt_with_zi, sosfilt_zi, BType};
/// // Starting from sosfilt_zi scaled by the first sample, a constant input is the steady
/// // state: the output equals the input from the first sample on (DC gain 1).
/// let sos = butter(3, &[10.0], BType::Lowpass, 100.0).unwrap();
/// let zi: Vec<[f64; 2]> = sosfilt_zi(&sos).iter().map(|z| [2.0 * z[0], 2.0 * z[1]]).collect();
/// let (y, _) = sosfilt_with_zi(&sos, &[2.0; 20], &zi).unwrap();
/// assert!(y.iter().all(|v| (v - 2.0).abs() < 1e-12));
/// ```
pub fn sosfilt_with_zi(sos: &Sos, x: &[f64], zi: &[[f64; 2]]) -> Result<(Vec<f64>, Vec<[f64; 2]>)> {
    if zi.len() != sos.n_sections() {
        return Err(Error::LengthMismatch {
            what: "sosfilt zi (one [z0, z1] per section)".into(),
            expected: sos.n_sections(),
            got: zi.len(),
        });
    }
    let mut y = x.to_vec();
    let mut z = zi.to_vec();
    cascade_forward(sos.sections(), &mut y, &mut z);
    Ok((y, z))
}

/// Initial conditions for the steady state of the step response, as
/// `scipy.signal.sosfilt_zi(sos)`: filtering a constant `c` from state `c · zi` gives
/// `c · H(1)` from the first sample on.
///
/// ```text
/// section s:  zi_s = g_s · [z0, z1],  g_s = Π_{r<s} H_r(1)
///   z0 = (b1 − a1 b0 + b2 − a2 b0) / (1 + a1 + a2),   z1 = b2 − a2 b0 − a2 z0
/// ```
/// (the solution of `(I − Aᵀ) z = b[1:] − a[1:] b0`, scipy `lfilter_zi`).
///
/// # Example
/// ```
/// use gearscope::filter::{sosfilt_zi, Sos};
/// let s = Sos::new(vec![[1.0, 0.0, 0.0, 1.0, -0.5, 0.0]]).unwrap();
/// // y = x + 0.5 y⁻: steady state for x = 1 is y = 2, so z0 = 0.5·2 = 1.
/// assert!((sosfilt_zi(&s)[0][0] - 1.0).abs() < 1e-15);
/// ```
pub fn sosfilt_zi(sos: &Sos) -> Vec<[f64; 2]> {
    let mut scale = 1.0;
    sos.sections()
        .iter()
        .map(|s| {
            let (b0, b1, b2, a1, a2) = (s[0], s[1], s[2], s[4], s[5]);
            let r0 = b1 - a1 * b0;
            let r1 = b2 - a2 * b0;
            let z0 = (r0 + r1) / (1.0 + a1 + a2);
            let z1 = r1 - a2 * z0;
            let zi = [scale * z0, scale * z1];
            scale *= (b0 + b1 + b2) / (1.0 + a1 + a2);
            zi
        })
        .collect()
}

/// Filters `buf` in place, forward in time, by every section (state `z` updated).
pub(crate) fn cascade_forward(sections: &[[f64; 6]], buf: &mut [f64], z: &mut [[f64; 2]]) {
    cascade_parts(sections, &mut [buf], z, false)
}

/// Filters `buf` in place, backward in time (from the last sample to the first).
#[cfg(test)]
pub(crate) fn cascade_backward(sections: &[[f64; 6]], buf: &mut [f64], z: &mut [[f64; 2]]) {
    cascade_parts(sections, &mut [buf], z, true)
}

/// Filters the concatenation of `parts` in place (forward: `parts[0]` first; backward: the
/// last sample of the last part first), without concatenating them.
pub(crate) fn cascade_parts(
    sections: &[[f64; 6]],
    parts: &mut [&mut [f64]],
    z: &mut [[f64; 2]],
    reverse: bool,
) {
    // Up to four sections per pass over the buffer: their recursions overlap in the CPU.
    let mut s = 0;
    while s < sections.len() {
        let k = (sections.len() - s).min(4);
        let (sec, st) = (&sections[s..s + k], &mut z[s..s + k]);
        #[cfg(target_arch = "x86_64")]
        if k >= 2 && crate::cpu::has_avx2_fma() {
            wavefront::run(sec, parts, st, reverse);
            s += k;
            continue;
        }
        for_each_part(parts, reverse, |buf| match k {
            4 => fused::<4>(sec, buf, st, reverse),
            3 => fused::<3>(sec, buf, st, reverse),
            2 => fused::<2>(sec, buf, st, reverse),
            _ => fused::<1>(sec, buf, st, reverse),
        });
        s += k;
    }
}

fn for_each_part(parts: &mut [&mut [f64]], reverse: bool, mut f: impl FnMut(&mut [f64])) {
    if reverse {
        parts.iter_mut().rev().for_each(|p| f(p));
    } else {
        parts.iter_mut().for_each(|p| f(p));
    }
}

/// Section coefficients `[b0, b1 − a1·b0, b2 − a2·b0, a1, a2]` (see [`step`]).
fn folded(s: &[f64; 6]) -> [f64; 5] {
    [s[0], s[1] - s[4] * s[0], s[2] - s[5] * s[0], s[4], s[5]]
}

/// Four sections as the four lanes of one AVX2 vector, skewed in time (a wavefront): at step
/// `t` section `j` filters sample `t − j`, whose input is section `j − 1`'s output of the
/// step before. The four recursions then advance together with one vector multiply–add
/// chain per sample (the cascade is latency-bound: scalar, each sample waits for four
/// dependent section updates). Groups of two or three sections are padded with identity
/// sections (`b0 = 1`, all else 0: `y = v` exactly). Same arithmetic as [`step`] with fused
/// multiply–adds (one rounding instead of two per product–sum).
#[cfg(target_arch = "x86_64")]
mod wavefront {
    use super::folded;
    use std::arch::x86_64::*;

    const ID: [f64; 5] = [1.0, 0.0, 0.0, 0.0, 0.0];

    /// Lane state: `z0`, `z1` per section and each section's output of the last step.
    struct Lanes {
        c: [[f64; 5]; 4],
        z0: [f64; 4],
        z1: [f64; 4],
        y: [f64; 4],
    }

    impl Lanes {
        /// One step with only the lanes `j` in `active` updated (pipeline fill and drain).
        fn masked_step(&mut self, x: f64, active: impl Fn(usize) -> bool) {
            let v = [x, self.y[0], self.y[1], self.y[2]];
            for (j, &v) in v.iter().enumerate() {
                if active(j) {
                    let [b0, c1, c2, a1, a2] = self.c[j];
                    let z0 = self.z0[j];
                    self.y[j] = b0.mul_add(v, z0);
                    self.z0[j] = (-a1).mul_add(z0, c1.mul_add(v, self.z1[j]));
                    self.z1[j] = (-a2).mul_add(z0, c2 * v);
                }
            }
        }
    }

    pub(super) fn run(
        sections: &[[f64; 6]],
        parts: &mut [&mut [f64]],
        z: &mut [[f64; 2]],
        reverse: bool,
    ) {
        let k = sections.len();
        let mut l = Lanes {
            c: std::array::from_fn(|j| if j < k { folded(&sections[j]) } else { ID }),
            z0: std::array::from_fn(|j| if j < k { z[j][0] } else { 0.0 }),
            z1: std::array::from_fn(|j| if j < k { z[j][1] } else { 0.0 }),
            y: [0.0; 4],
        };
        // Sample positions as (part, index) in processing order.
        let total: usize = parts.iter().map(|p| p.len()).sum();
        if total == 0 {
            return;
        }
        let order: Vec<usize> = if reverse {
            (0..parts.len()).rev().collect()
        } else {
            (0..parts.len()).collect()
        };
        // Flat processing-order index → (part, offset).
        let locate = |parts: &[&mut [f64]], mut t: usize| -> (usize, usize) {
            for &p in &order {
                let n = parts[p].len();
                if t < n {
                    return (p, if reverse { n - 1 - t } else { t });
                }
                t -= n;
            }
            unreachable!("sample index within the total length")
        };
        let get = |parts: &[&mut [f64]], t: usize| {
            let (p, i) = locate(parts, t);
            parts[p][i]
        };
        // Fill: steps 0, 1, 2 (lane j active once t ≥ j, and while t − j < total).
        for t in 0..3usize {
            let x = if t < total { get(parts, t) } else { 0.0 };
            l.masked_step(x, |j| t >= j && t - j < total);
        }
        // Steady state, part by part: step t reads sample t and writes sample t − 3, which
        // may lie in the previous part (at most 3 samples back).
        let mut t = 3usize;
        let mut base = 0usize; // processing-order index of the current part's first sample
        for &p in &order {
            let n = parts[p].len();
            let end = base + n; // steps t < end read from part p
                                // Steps whose output t − 3 is in an earlier part: one at a time (masked = all).
            while t < end && t - 3 < base {
                let x = get(parts, t);
                l.masked_step(x, |_| true);
                let (q, i) = locate(parts, t - 3);
                parts[q][i] = l.y[3];
                t += 1;
            }
            if t < end {
                // SAFETY: avx2 and fma were detected by the caller.
                unsafe { steady(&mut l, parts[p], t - base, end - base, reverse) };
                t = end;
            }
            base = end;
        }
        // Drain: steps total … total + 2 (lane j active while t − j < total).
        while t < total + 3 {
            l.masked_step(0.0, |j| t >= j && t - j < total);
            if t >= 3 && t - 3 < total {
                let (q, i) = locate(parts, t - 3);
                parts[q][i] = l.y[3];
            }
            t += 1;
        }
        for (j, z) in z.iter_mut().enumerate().take(k) {
            *z = [l.z0[j], l.z1[j]];
        }
    }

    /// Steps `t0 … t1 − 1` (indices within `buf`, in processing order) with all lanes
    /// active: reads `buf[t]`, writes `buf[t − 3]`; `t0 ≥ 3`.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn steady(l: &mut Lanes, buf: &mut [f64], t0: usize, t1: usize, reverse: bool) {
        let n = buf.len();
        debug_assert!(t0 >= 3 && t1 <= n);
        let ld = |i: usize| _mm256_set_pd(l.c[3][i], l.c[2][i], l.c[1][i], l.c[0][i]);
        let (b0, c1, c2, a1, a2) = (ld(0), ld(1), ld(2), ld(3), ld(4));
        let mut z0 = _mm256_loadu_pd(l.z0.as_ptr());
        let mut z1 = _mm256_loadu_pd(l.z1.as_ptr());
        let mut y = _mm256_loadu_pd(l.y.as_ptr());
        let ptr = buf.as_mut_ptr();
        for t in t0..t1 {
            let (xi, oi) = if reverse {
                (n - 1 - t, n + 2 - t)
            } else {
                (t, t - 3)
            };
            // SAFETY: xi, oi < n (t < t1 ≤ n, t ≥ 3).
            let x = *ptr.add(xi);
            // v = [x, y0, y1, y2]: each section's input is the previous section's output.
            let v = _mm256_blend_pd(
                _mm256_permute4x64_pd(y, 0b10_01_00_00),
                _mm256_set1_pd(x),
                0b0001,
            );
            y = _mm256_fmadd_pd(b0, v, z0);
            let z0n = _mm256_fnmadd_pd(a1, z0, _mm256_fmadd_pd(c1, v, z1));
            z1 = _mm256_fnmadd_pd(a2, z0, _mm256_mul_pd(c2, v));
            z0 = z0n;
            let hi = _mm256_extractf128_pd(y, 1);
            *ptr.add(oi) = _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi));
        }
        _mm256_storeu_pd(l.z0.as_mut_ptr(), z0);
        _mm256_storeu_pd(l.z1.as_mut_ptr(), z1);
        _mm256_storeu_pd(l.y.as_mut_ptr(), y);
    }
}

/// One sample through `K` sections. Coefficients are `[b0, b1 − a1·b0, b2 − a2·b0, a1, a2]`:
/// substituting `y = b0 v + z0` into the state update,
///
/// ```text
/// z0' = (b1 − a1 b0) v + z1 − a1 z0,    z1' = (b2 − a2 b0) v − a2 z0,    y = b0 v + z0
/// ```
///
/// which is the same transposed direct form II (equal to scipy's to rounding) with a
/// loop-carried dependency of one multiply–add instead of two.
#[inline(always)]
fn step<const K: usize>(c: &[[f64; 5]; K], st: &mut [[f64; 2]; K], x: f64) -> f64 {
    let mut v = x;
    for j in 0..K {
        let [b0, c1, c2, a1, a2] = c[j];
        let z0 = st[j][0];
        let y = b0 * v + z0;
        st[j][0] = c1 * v + st[j][1] - a1 * z0;
        st[j][1] = c2 * v - a2 * z0;
        v = y;
    }
    v
}

fn fused<const K: usize>(
    sections: &[[f64; 6]],
    buf: &mut [f64],
    z: &mut [[f64; 2]],
    reverse: bool,
) {
    let c: [[f64; 5]; K] = std::array::from_fn(|j| folded(&sections[j]));
    let mut st: [[f64; 2]; K] = std::array::from_fn(|j| z[j]);
    if reverse {
        for v in buf.iter_mut().rev() {
            *v = step(&c, &mut st, *v);
        }
    } else {
        for v in buf.iter_mut() {
            *v = step(&c, &mut st, *v);
        }
    }
    z.copy_from_slice(&st);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Naive oracle: direct form I difference equation per section, section by section.
    fn direct_form_1(sos: &Sos, x: &[f64]) -> Vec<f64> {
        let mut v = x.to_vec();
        for s in sos.sections() {
            let mut y = vec![0.0; v.len()];
            for n in 0..v.len() {
                let xm = |k: usize| if n >= k { v[n - k] } else { 0.0 };
                let ym = |y: &[f64], k: usize| if n >= k { y[n - k] } else { 0.0 };
                y[n] = s[0] * xm(0) + s[1] * xm(1) + s[2] * xm(2)
                    - s[4] * ym(&y, 1)
                    - s[5] * ym(&y, 2);
            }
            v = y;
        }
        v
    }

    #[test]
    fn fused_cascade_matches_direct_form_for_every_section_count() {
        let x: Vec<f64> = (0..300)
            .map(|i| ((i * 7919 % 113) as f64 - 56.0) / 30.0)
            .collect();
        for n in 1..=11 {
            let secs: Vec<[f64; 6]> = (0..n)
                .map(|i| {
                    let r = 0.5 + 0.04 * i as f64;
                    let th = 0.3 + 0.2 * i as f64;
                    [0.3, -0.1 * i as f64, 0.05, 1.0, -2.0 * r * th.cos(), r * r]
                })
                .collect();
            let sos = Sos::new(secs).unwrap();
            let want = direct_form_1(&sos, &x);
            let got = sosfilt(&sos, &x);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-12 * (1.0 + w.abs()), "{n} sections");
            }
            // Backward equals reverse → forward → reverse.
            let mut b = x.clone();
            let mut z = vec![[0.0; 2]; n];
            cascade_backward(sos.sections(), &mut b, &mut z);
            let mut r: Vec<f64> = x.iter().rev().copied().collect();
            r = sosfilt(&sos, &r);
            r.reverse();
            assert_eq!(b, r);
            // Short records (pipeline fill and drain overlap) and records split into parts
            // (as sosfiltfilt's pads): the same as the direct form on the whole.
            for len in [1usize, 2, 3, 4, 5, 6, 7, 11] {
                let got = sosfilt(&sos, &x[..len]);
                let want = direct_form_1(&sos, &x[..len]);
                for (g, w) in got.iter().zip(&want) {
                    assert!(
                        (g - w).abs() < 1e-12 * (1.0 + w.abs()),
                        "{n} sections, {len}"
                    );
                }
            }
            for cuts in [(0, 0), (1, 2), (2, 298), (5, 150), (27, 273), (300, 300)] {
                let (mut a, mut m, mut c) = (
                    x[..cuts.0].to_vec(),
                    x[cuts.0..cuts.1].to_vec(),
                    x[cuts.1..].to_vec(),
                );
                for reverse in [false, true] {
                    let mut z = vec![[0.0; 2]; n];
                    cascade_parts(
                        sos.sections(),
                        &mut [&mut a, &mut m, &mut c],
                        &mut z,
                        reverse,
                    );
                }
                let mut whole = x.clone();
                let mut z = vec![[0.0; 2]; n];
                cascade_forward(sos.sections(), &mut whole, &mut z);
                let mut z = vec![[0.0; 2]; n];
                cascade_backward(sos.sections(), &mut whole, &mut z);
                let joined: Vec<f64> = a.iter().chain(&m).chain(&c).copied().collect();
                assert_eq!(joined, whole, "{n} sections, cuts {cuts:?}");
            }
        }
    }

    #[test]
    fn zi_is_the_step_steady_state() {
        let s = Sos::new(vec![
            [0.2, 0.3, 0.1, 1.0, -0.6, 0.2],
            [1.0, -0.4, 0.0, 1.0, 0.3, 0.0],
            [0.5, 0.5, 0.5, 1.0, -0.1, 0.05],
        ])
        .unwrap();
        let (y, zf) = sosfilt_with_zi(&s, &[1.0; 50], &sosfilt_zi(&s)).unwrap();
        let dc = s.frequency_response(0.0, 1.0).re;
        assert!(y.iter().all(|v| (v - dc).abs() < 1e-12));
        let zi = sosfilt_zi(&s);
        for (a, b) in zf.iter().zip(&zi) {
            assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
        }
        assert!(sosfilt_with_zi(&s, &[1.0], &zi[..2]).is_err());
    }
}
