//! Cepstrum pre-whitening: every spectral component set to unit magnitude, its phase kept
//! ([`cepstral_prewhitening`]).
//!
//! ```text
//! X[k] = DFT(x − x̄)[k],    y = IDFT( X[k] / |X[k]| )     (bins with |X[k]| = 0 stay 0)
//! ```
//!
//! Equivalent to zeroing the whole real cepstrum but its zero quefrency, hence the name
//! (Sawalhi & Randall 2011; Randall, Sawalhi & Coats, *Int. J. Condition Monitoring* 1, 2011;
//! Borghesani et al., *MSSP* 36, 2013). Discrete components — gear mesh lines, shaft
//! harmonics, electrical or neighbouring-machine tones — lose the dominance their power gave
//! them, while a bearing's impact train keeps its impulsiveness, which lives in the phase.
//! Without it, the envelope of a band holding several tones holds every difference of their
//! frequencies, which a bearing family can pick up: measured, a healthy simulated xiao2020
//! record with a tone comb at 37.3 Hz and harmonics added at 30 % of its RMS had a
//! rolling-element (2·BSF = 120 Hz) finding at p 10⁻⁶⁵. The same benchmark of the CWRU data
//! (Smith & Randall, *MSSP* 64–65, 2015) runs its envelope analysis on pre-whitened records.
//!
//! Not in scipy.signal; the unit-magnitude spectrum is computed with realfft.

use crate::spectral::Planner;
use crate::{Error, Result};

/// `x` pre-whitened (module docs): the mean removed, every DFT bin but DC scaled to unit
/// magnitude, back to the time domain; same length as `x`, dimensionless. Its spectrum is
/// flat (|Y(k)| = 1 for every nonzero bin), so by Parseval its RMS is √(n − 1)/n ≈ 1/√n.
///
/// # Errors
/// [`Error::TooShort`] for fewer than 2 samples; [`Error::NonFinite`] (channel `x`) for a
/// NaN or infinite sample.
///
/// # Example
/// ```
/// use gearscope::envelope::cepstral_prewhitening;
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// // A strong 50 Hz tone over weak white noise: after pre-whitening the tone's bin is no
/// // stronger than the noise bins around it (all have unit magnitude).
/// let mut rng = gearscope::random::Rng::new(1);
/// let x: Vec<f64> = (0..4096)
///     .map(|i| 100.0 * (std::f64::consts::TAU * 50.0 * i as f64 / 1024.0).sin() + rng.normal())
///     .collect();
/// let y = cepstral_prewhitening(&x).unwrap();
/// let s = amplitude_spectrum(&y, 1024.0, Window::Rectangular, AmplitudeScaling::Peak).unwrap();
/// let tone = s.values[200];
/// let beside = s.values[190];
/// assert!((tone / beside - 1.0).abs() < 1e-9, "{tone} {beside}");
/// ```
pub fn cepstral_prewhitening(x: &[f64]) -> Result<Vec<f64>> {
    cepstral_prewhitening_with(&mut Planner::new(), x)
}

/// [`cepstral_prewhitening`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`cepstral_prewhitening`].
pub fn cepstral_prewhitening_with(planner: &mut Planner, x: &[f64]) -> Result<Vec<f64>> {
    let n = x.len();
    if n < 2 {
        return Err(Error::TooShort {
            analysis: "cepstrum pre-whitening".into(),
            needed: 2,
            got: n,
        });
    }
    crate::signal::check_finite("x", x)?;
    let mean = x.iter().sum::<f64>() / n as f64;
    let mut input = planner.real_work(n);
    for (d, v) in input.iter_mut().zip(x) {
        *d = v - mean;
    }
    let fwd = planner.forward(n);
    let inv = planner.inverse(n);
    let mut spec = planner.complex_work(n / 2 + 1);
    let mut scratch = planner.complex_work(fwd.get_scratch_len().max(inv.get_scratch_len()));
    let done = fwd.process_with_scratch(&mut input, &mut spec, &mut scratch);
    if let Err(e) = done {
        planner.recycle_real(input);
        return Err(Error::Internal(format!("real FFT: {e}")));
    }
    for c in spec.iter_mut() {
        let m = (c.re * c.re + c.im * c.im).sqrt();
        *c = if m > 0.0 { *c / m } else { Default::default() };
    }
    // DC is the removed mean (only rounding is left there, which the scaling would blow up
    // to unit size): 0. The inverse needs a real Nyquist bin, which an even length's is up
    // to rounding.
    spec[0] = Default::default();
    if n.is_multiple_of(2) {
        spec[n / 2].im = 0.0;
    }
    let mut out = vec![0.0; n];
    let done = inv.process_with_scratch(&mut spec, &mut out, &mut scratch);
    planner.recycle_real(input);
    planner.recycle_complex(spec);
    planner.recycle_complex(scratch);
    done.map_err(|e| Error::Internal(format!("inverse real FFT: {e}")))?;
    // realfft's inverse is unnormalised: divide by n.
    let inv_n = 1.0 / n as f64;
    for v in &mut out {
        *v *= inv_n;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a naive DFT: the output's DFT has unit magnitude and the input's phase in
    /// every bin, for odd and even lengths.
    #[test]
    fn unit_magnitude_and_the_input_phase_by_naive_dft() {
        let dft = |x: &[f64], k: usize| {
            let n = x.len() as f64;
            x.iter().enumerate().fold((0.0, 0.0), |(re, im), (i, v)| {
                let a = -std::f64::consts::TAU * (k * i) as f64 / n;
                (re + v * a.cos(), im + v * a.sin())
            })
        };
        for n in [63usize, 64] {
            let mut rng = crate::random::Rng::new(n as u64);
            let x: Vec<f64> = (0..n).map(|_| 3.0 + rng.normal()).collect();
            let y = cepstral_prewhitening(&x).unwrap();
            for k in 1..=n / 2 {
                let (xr, xi) = dft(&x, k);
                let (yr, yi) = dft(&y, k);
                assert!(((yr * yr + yi * yi).sqrt() - 1.0).abs() < 1e-9, "{n} {k}");
                if 2 * k != n {
                    let dphi = (yi.atan2(yr) - xi.atan2(xr)).rem_euclid(std::f64::consts::TAU);
                    assert!(dphi.min(std::f64::consts::TAU - dphi) < 1e-9, "{n} {k}");
                }
            }
            assert!(dft(&y, 0).0.abs() < 1e-9);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            cepstral_prewhitening(&[1.0]),
            Err(Error::TooShort { .. })
        ));
        assert!(matches!(
            cepstral_prewhitening(&[1.0, f64::NAN, 2.0]),
            Err(Error::NonFinite { index: 1, .. })
        ));
    }
}
