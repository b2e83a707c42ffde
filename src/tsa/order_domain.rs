//! Order-domain helpers on one period of a periodic sequence (internal): forward real FFT to
//! normalised Fourier coefficients, synthesis back, analytic signal. All FFTs come from
//! [`Planner`].
//!
//! ```text
//! c_k = (1/M) Σ_j x[j] e^{−j2πkj/M},  k = 0 … ⌊M/2⌋          (so x[j] = Σ_{k=−M/2}^{M/2} c_k e^{+j2πkj/M})
//! ```

use realfft::num_complex::Complex;

use crate::spectral::Planner;
use crate::{Error, Result};

/// Normalised one-sided Fourier coefficients `c_0 … c_⌊M/2⌋` of one period `x` (len M ≥ 1).
pub(crate) fn coefficients(planner: &mut Planner, x: &[f64]) -> Result<Vec<Complex<f64>>> {
    let m = x.len();
    let fft = planner.forward(m);
    let mut input = x.to_vec();
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out)
        .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
    let s = 1.0 / m as f64;
    out.iter_mut().for_each(|z| *z *= s);
    Ok(out)
}

/// The real period of length `m` whose one-sided coefficients are `c` (`c.len() ≤ m/2 + 1`;
/// missing bins are zero). For even `m` the Nyquist coefficient's real part is used.
pub(crate) fn synthesize(planner: &mut Planner, c: &[Complex<f64>], m: usize) -> Vec<f64> {
    let mut full = vec![Complex::new(0.0, 0.0); m];
    let half = m / 2;
    for (k, z) in c.iter().enumerate().take(half + 1) {
        if k == 0 {
            full[0] = Complex::new(z.re, 0.0);
        } else if 2 * k == m {
            full[k] = Complex::new(z.re, 0.0);
        } else {
            full[k] = *z;
            full[m - k] = z.conj();
        }
    }
    planner.complex_inverse(m).process(&mut full);
    full.into_iter().map(|z| z.re).collect()
}

/// The analytic signal `Σ_{k ≥ 0} a_k c_k e^{+j2πkj/M}` with `a_0 = 1`, `a_k = 2` for
/// `0 < k < M/2`, `a_{M/2} = 1` (even M): its real part is the synthesised period and its
/// modulus the Hilbert envelope.
pub(crate) fn analytic(planner: &mut Planner, c: &[Complex<f64>], m: usize) -> Vec<Complex<f64>> {
    let mut full = vec![Complex::new(0.0, 0.0); m];
    for (k, z) in c.iter().enumerate().take(m / 2 + 1) {
        let a = if k == 0 || 2 * k == m { 1.0 } else { 2.0 };
        full[k] = *z * a;
    }
    planner.complex_inverse(m).process(&mut full);
    full
}

/// Band-limited periodic resampling of one period `x` (len `m_in`) to `m_out ≤ m_in` samples:
/// keeps orders `0 … ⌊m_out/2⌋`; for even `m_out` the order `m_out/2` is folded as sampling
/// does (`2·Re c`), so the result equals sampling the truncated Fourier series.
pub(crate) fn decimate_periodic(
    planner: &mut Planner,
    x: &[f64],
    m_out: usize,
) -> Result<Vec<f64>> {
    let m_in = x.len();
    if m_out == m_in {
        return Ok(x.to_vec());
    }
    let mut c = coefficients(planner, x)?;
    c.truncate(m_out / 2 + 1);
    if m_out.is_multiple_of(2) && m_out < m_in {
        let k = m_out / 2;
        c[k] = Complex::new(2.0 * c[k].re, 0.0);
    }
    Ok(synthesize(planner, &c, m_out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn round_trip_and_decimation_match_the_fourier_series() {
        let mut p = Planner::new();
        let m = 48;
        // Orders 0, 3, 7 (kept at 16 samples) and 11 (removed at 16 samples), 8 (Nyquist of 16).
        let f = |t: f64, with_high: bool| {
            0.5 + (2.0 * PI * 3.0 * t).cos()
                + 0.25 * (2.0 * PI * 7.0 * t + 0.4).sin()
                + 0.3 * (2.0 * PI * 8.0 * t + 0.7).cos()
                + if with_high {
                    0.2 * (2.0 * PI * 11.0 * t).cos()
                } else {
                    0.0
                }
        };
        let x: Vec<f64> = (0..m).map(|j| f(j as f64 / m as f64, true)).collect();
        let c = coefficients(&mut p, &x).unwrap();
        assert!((c[0].re - 0.5).abs() < 1e-12);
        assert!((c[3].re - 0.5).abs() < 1e-12 && c[3].im.abs() < 1e-12);
        let back = synthesize(&mut p, &c, m);
        for (a, b) in back.iter().zip(&x) {
            assert!((a - b).abs() < 1e-12);
        }
        let d = decimate_periodic(&mut p, &x, 16).unwrap();
        for (j, v) in d.iter().enumerate() {
            let want = f(j as f64 / 16.0, false);
            assert!((v - want).abs() < 1e-12, "{j}: {v} vs {want}");
        }
        let a = analytic(&mut p, &c, m);
        for (z, v) in a.iter().zip(&x) {
            assert!((z.re - v).abs() < 1e-12);
        }
    }
}
