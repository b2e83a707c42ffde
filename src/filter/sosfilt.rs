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
    cascade(sections, buf, z, false)
}

/// Filters `buf` in place, backward in time (from the last sample to the first).
pub(crate) fn cascade_backward(sections: &[[f64; 6]], buf: &mut [f64], z: &mut [[f64; 2]]) {
    cascade(sections, buf, z, true)
}

fn cascade(sections: &[[f64; 6]], buf: &mut [f64], z: &mut [[f64; 2]], reverse: bool) {
    // Up to four sections per pass over the buffer: their recursions overlap in the CPU.
    let mut s = 0;
    while s < sections.len() {
        let k = (sections.len() - s).min(4);
        let (sec, st) = (&sections[s..s + k], &mut z[s..s + k]);
        match k {
            4 => fused::<4>(sec, buf, st, reverse),
            3 => fused::<3>(sec, buf, st, reverse),
            2 => fused::<2>(sec, buf, st, reverse),
            _ => fused::<1>(sec, buf, st, reverse),
        }
        s += k;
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
    let c: [[f64; 5]; K] = std::array::from_fn(|j| {
        let s = sections[j];
        [s[0], s[1] - s[4] * s[0], s[2] - s[5] * s[0], s[4], s[5]]
    });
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
