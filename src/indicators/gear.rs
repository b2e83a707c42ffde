//! Indicators that need the gear's meshing structure: [`fm0`], [`energy_ratio`], and the
//! NB4 envelope [`nb4_envelope`].

use realfft::num_complex::Complex;

use super::moments::rms;
use crate::signal::check_finite;
use crate::spectral::Planner;
use crate::tsa::order_domain::{analytic, coefficients};
use crate::tsa::{check_gear, GearSignalParams};
use crate::{Error, Result};

/// FM0: peak-to-peak of the TSA over the sum of the mesh-harmonic amplitudes (Stewart 1977).
///
/// ```text
/// FM0 = (max_j a[j] − min_j a[j]) / Σ_{l=1}^{H} A_l
/// ```
///
/// `A_l` = peak amplitude of mesh harmonic l ([`GearSignals::mesh_amplitudes`](crate::tsa::GearSignals)).
/// Large when a major fault raises the peak-to-peak without raising the mesh harmonics.
///
/// Reference: Zakrajsek, Townsend & Decker (1993), NASA TM-105950; Lebold et al. (2000).
///
/// # Errors
/// [`Error::TooShort`] for an empty TSA or no mesh harmonic; [`Error::Numerical`] when the
/// mesh amplitudes sum to zero; [`Error::NonFinite`] for a NaN/Inf value.
///
/// ```
/// use gearscope::indicators::fm0;
/// // TSA = [2, −1, 0, 1]: peak-to-peak 3; two harmonics of amplitudes 1 and 0.5.
/// assert!((fm0(&[2.0, -1.0, 0.0, 1.0], &[1.0, 0.5]).unwrap() - 2.0).abs() < 1e-15);
/// ```
pub fn fm0(tsa: &[f64], mesh_amplitudes: &[f64]) -> Result<f64> {
    for (what, v) in [
        ("FM0 (TSA)", tsa),
        ("FM0 (mesh harmonics)", mesh_amplitudes),
    ] {
        if v.is_empty() {
            return Err(Error::TooShort {
                analysis: what.into(),
                needed: 1,
                got: 0,
            });
        }
    }
    check_finite("tsa", tsa)?;
    check_finite("mesh_amplitudes", mesh_amplitudes)?;
    let max = tsa.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = tsa.iter().cloned().fold(f64::INFINITY, f64::min);
    let sum: f64 = mesh_amplitudes.iter().sum();
    if sum <= 0.0 {
        return Err(Error::Numerical {
            what: "FM0".into(),
            reason: "the mesh harmonics have zero amplitude".into(),
        });
    }
    Ok((max - min) / sum)
}

/// Energy ratio: RMS of the difference signal over RMS of the regular signal (Swansson 1980).
///
/// ```text
/// ER = RMS(d) / RMS(y)          d = difference signal, y = regular signal
/// ```
///
/// Grows when heavy, distributed wear moves energy from the mesh harmonics into the rest of the
/// spectrum. Reference: Lebold et al. (2000).
///
/// # Errors
/// [`Error::TooShort`] for empty inputs; [`Error::Numerical`] when the regular signal is zero.
///
/// ```
/// use gearscope::indicators::energy_ratio;
/// assert!((energy_ratio(&[1.0, -1.0], &[2.0, -2.0]).unwrap() - 0.5).abs() < 1e-15);
/// ```
pub fn energy_ratio(difference: &[f64], regular: &[f64]) -> Result<f64> {
    let d = rms(difference)?;
    let y = rms(regular)?;
    if y == 0.0 {
        return Err(Error::Numerical {
            what: "energy ratio".into(),
            reason: "the regular signal is zero".into(),
        });
    }
    Ok(d / y)
}

/// The default NB4 band half-width for a gear of `mesh_teeth` teeth: ⌊Z/2⌋ orders (every
/// sideband up to halfway to the neighbouring harmonics).
pub fn default_nb4_half_width(mesh_teeth: u32) -> usize {
    (mesh_teeth as usize / 2).max(1)
}

/// Envelope of the TSA band-passed about the mesh fundamental, the signal of NB4.
///
/// ```text
/// band     = { k : |k − Z| ≤ B, 1 ≤ k < M/2 }           (orders of the averaged shaft)
/// z[j]     = 2 Σ_{k ∈ band} c_k e^{+j2πkj/M}              (analytic band-passed signal)
/// s[j]     = |z[j]|                                       (Hilbert envelope)
/// ```
///
/// The band-pass is ideal (FFT-domain mask on the periodic TSA) and the Hilbert transform is the
/// one-sided spectrum, both exact for a periodic TSA. `B = half_width` orders.
///
/// Reference: Zakrajsek, Townsend & Decker (1993), NASA TM-105950 (NB4).
///
/// # Errors
/// As [`gear_signals`](crate::tsa::gear_signals); [`Error::InvalidParameter`] naming
/// `half_width` when it is 0.
///
/// ```
/// use gearscope::indicators::nb4_envelope;
/// use gearscope::tsa::GearSignalParams;
/// use std::f64::consts::PI;
/// // AM mesh tone (1 + 0.5 cos 2πt)·cos 2π·20t: the envelope is 1 + 0.5 cos 2πt.
/// let m = 128;
/// let a: Vec<f64> = (0..m).map(|j| { let t = j as f64 / m as f64;
///     (1.0 + 0.5 * (2.0 * PI * t).cos()) * (2.0 * PI * 20.0 * t).cos() }).collect();
/// let s = nb4_envelope(&a, &GearSignalParams::new(20), 3).unwrap();
/// for j in 0..m {
///     assert!((s[j] - (1.0 + 0.5 * (2.0 * PI * j as f64 / m as f64).cos())).abs() < 1e-12);
/// }
/// ```
pub fn nb4_envelope(tsa: &[f64], params: &GearSignalParams, half_width: usize) -> Result<Vec<f64>> {
    nb4_envelope_with(&mut Planner::new(), tsa, params, half_width)
}

/// [`nb4_envelope`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`nb4_envelope`].
pub fn nb4_envelope_with(
    planner: &mut Planner,
    tsa: &[f64],
    params: &GearSignalParams,
    half_width: usize,
) -> Result<Vec<f64>> {
    let m = tsa.len();
    check_gear(m, params)?;
    if half_width == 0 {
        return Err(Error::invalid(
            "half_width",
            "NB4 band half-width must be ≥ 1 order",
        ));
    }
    check_finite("tsa", tsa)?;
    let mut c = coefficients(planner, tsa)?;
    let z = params.mesh_teeth as usize;
    for (k, v) in c.iter_mut().enumerate() {
        let inside = k.abs_diff(z) <= half_width && k >= 1 && 2 * k < m;
        if !inside {
            *v = Complex::new(0.0, 0.0);
        }
    }
    Ok(analytic(planner, &c, m).iter().map(|z| z.norm()).collect())
}
