//! [`hilbert`]: the analytic signal (scipy.signal.hilbert), and [`envelope`].

use realfft::num_complex::Complex;

use crate::spectral::Planner;
use crate::{Error, Result};

/// The analytic signal `x + j·H{x}` of a real signal, as `scipy.signal.hilbert(x)`.
///
/// ```text
/// X = FFT(x),  N = len(x)
/// h[0] = 1;  h[k] = 2 for 1 ≤ k < N/2;  h[N/2] = 1 (even N);  h[k] = 0 for k > N/2
/// z = IFFT(X · h)
/// ```
///
/// Computed with real FFTs from the [`Planner`]: `Re z = x` exactly (scipy's real part equals
/// `x` up to rounding) and `Im z = IRFFT(−j·sign(k)·X)` with the DC and Nyquist bins zeroed,
/// which is the same `z` at half the cost of a complex inverse FFT. The ends are affected by
/// the implied periodic extension, as in scipy.
///
/// Reference: scipy.signal.hilbert (scipy 1.17); Marple, IEEE Trans. Signal Process. 47
/// (1999) 2600–2603. Tested against scipy 1.17.1 at 1e-12 (fixtures/scipy/hilbert_*.csv).
///
/// # Errors
/// [`Error::TooShort`] for empty `x`; [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// ```
/// use gearscope::envelope::hilbert;
/// use std::f64::consts::PI;
/// // The analytic signal of cos is e^{jωt} (on a whole number of periods).
/// let x: Vec<f64> = (0..64).map(|i| (2.0 * PI * 5.0 * i as f64 / 64.0).cos()).collect();
/// let z = hilbert(&x).unwrap();
/// for (i, v) in z.iter().enumerate() {
///     let ph = 2.0 * PI * 5.0 * i as f64 / 64.0;
///     assert!((v.re - ph.cos()).abs() < 1e-12 && (v.im - ph.sin()).abs() < 1e-12);
/// }
/// ```
pub fn hilbert(x: &[f64]) -> Result<Vec<Complex<f64>>> {
    hilbert_with(&mut Planner::new(), x)
}

/// [`hilbert`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`hilbert`].
pub fn hilbert_with(planner: &mut Planner, x: &[f64]) -> Result<Vec<Complex<f64>>> {
    let im = quadrature(planner, x)?;
    Ok(x.iter()
        .zip(im)
        .map(|(&re, im)| Complex::new(re, im))
        .collect())
}

/// The Hilbert transform `Im z` of [`hilbert`], in a buffer from the planner's pool (give it
/// back with `recycle_real` when done to spare the next call fresh pages).
pub(crate) fn quadrature(planner: &mut Planner, x: &[f64]) -> Result<Vec<f64>> {
    let n = x.len();
    if n == 0 {
        return Err(Error::TooShort {
            analysis: "hilbert".into(),
            needed: 1,
            got: 0,
        });
    }
    crate::signal::check_finite("x", x)?;
    let fwd = planner.forward(n);
    let inv = planner.inverse(n);
    // Work buffers from the planner's pool, none zeroed (each is overwritten whole).
    let mut buf = planner.real_copy(x);
    let mut spec = planner.complex_work(n / 2 + 1);
    let mut scratch = planner.complex_work(fwd.get_scratch_len().max(inv.get_scratch_len()));
    if let Err(e) = fwd.process_with_scratch(&mut buf, &mut spec, &mut scratch) {
        planner.recycle_complex(spec);
        planner.recycle_complex(scratch);
        return Err(Error::Internal(format!("real FFT: {e}")));
    }
    // Im z = IFFT(h·X) − x has spectrum (h[k] − 1)·X[k] / j over the full circle, i.e.
    // −j·X[k] for 0 < k < N/2 (and its conjugate image), 0 at DC and Nyquist.
    let scale = 1.0 / n as f64;
    spec.iter_mut()
        .for_each(|c| *c = Complex::new(c.im * scale, -c.re * scale));
    spec[0] = Complex::new(0.0, 0.0);
    if n.is_multiple_of(2) {
        let last = spec.len() - 1;
        spec[last] = Complex::new(0.0, 0.0);
    }
    let done = inv.process_with_scratch(&mut spec, &mut buf, &mut scratch);
    planner.recycle_complex(spec);
    planner.recycle_complex(scratch);
    if let Err(e) = done {
        planner.recycle_real(buf);
        return Err(Error::Internal(format!("inverse real FFT: {e}")));
    }
    Ok(buf)
}

/// The envelope `|x + j·H{x}|` of a real signal with its mean removed.
///
/// ```text
/// a[n] = |hilbert(x)[n]| = √(x[n]² + H{x}[n]²),   envelope[n] = a[n] − mean(a)
/// ```
///
/// Removing the mean (the DC of the envelope) keeps the envelope spectrum's DC bin from
/// leaking over the low-frequency fault lines.
///
/// # Errors
/// As [`hilbert`].
///
/// # Example
/// ```
/// use gearscope::envelope::envelope;
/// use std::f64::consts::PI;
/// // AM tone (1 + 0.5 cos 2π·4t)·cos 2π·64t on 256 samples: envelope 0.5 cos 2π·4t.
/// let x: Vec<f64> = (0..256)
///     .map(|i| {
///         let t = i as f64 / 256.0;
///         (1.0 + 0.5 * (2.0 * PI * 4.0 * t).cos()) * (2.0 * PI * 64.0 * t).cos()
///     })
///     .collect();
/// let e = envelope(&x).unwrap();
/// for (i, v) in e.iter().enumerate() {
///     assert!((v - 0.5 * (2.0 * PI * 4.0 * i as f64 / 256.0).cos()).abs() < 1e-12);
/// }
/// ```
pub fn envelope(x: &[f64]) -> Result<Vec<f64>> {
    envelope_with(&mut Planner::new(), x)
}

/// [`envelope`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`hilbert`].
pub fn envelope_with(planner: &mut Planner, x: &[f64]) -> Result<Vec<f64>> {
    let (mut a, mean) = magnitude_and_mean(planner, x)?;
    a.iter_mut().for_each(|v| *v -= mean);
    Ok(a)
}

/// `(|hilbert(x)|, mean |hilbert(x)|)`: [`envelope_with`] before the mean is subtracted, in a
/// buffer from the planner's pool (for callers that fuse the subtraction into a later pass).
pub(crate) fn magnitude_and_mean(planner: &mut Planner, x: &[f64]) -> Result<(Vec<f64>, f64)> {
    let mut a = quadrature(planner, x)?;
    let mut sum = 0.0;
    for (q, &re) in a.iter_mut().zip(x) {
        *q = (re * re + *q * *q).sqrt();
        sum += *q;
    }
    let mean = sum / a.len() as f64;
    Ok((a, mean))
}
