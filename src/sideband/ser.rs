//! Sideband energy ratio (SER), an open definition with a noise-floor correction.

use serde::Serialize;

use super::families::measure_line;
use crate::spectral::Spectrum;
use crate::{Error, Result};

/// Significance level below which the mesh line counts as present in [`sideband_energy_ratio`].
const MESH_ALPHA: f64 = 0.01;

/// A sideband energy ratio and its parts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ser {
    /// Noise-corrected SER (see [`sideband_energy_ratio`]).
    pub ratio: f64,
    /// The same ratio without the noise-floor correction.
    pub uncorrected: f64,
    /// Corrected mesh amplitude A₀ (spectrum units).
    pub mesh_amplitude: f64,
    /// Corrected sideband amplitudes `(n, A_n)`, n = −N…−1, 1…N.
    pub sidebands: Vec<(i32, f64)>,
    /// The line the ratio is normalised by: 0 for the mesh line, else the sideband order n of
    /// the strongest sideband when the mesh line is absent (see [`sideband_energy_ratio`]).
    pub reference_n: i32,
}

/// Sideband energy ratio of the mesh line at `fm` with sidebands every `spacing`:
///
/// ```text
/// SER = Σ_{n=1..N} (Â_{+n} + Â_{−n}) / Â₀,    N = n_sidebands (default 6)
/// A_n   = window-corrected peak amplitude (find_peaks) within ±1 bin of fm + n·spacing
///         (the bin value itself when there is no local maximum)
/// Â_n   = √max(A_n² − σ_n², 0),  σ_n = m_n/√ln2 = RMS noise amplitude of a bin, from the
///         median m_n of the 100 bins each side (Rayleigh noise: median = σ√ln2, E|X|² = σ²)
/// ```
///
/// The noise correction removes the expected noise power of each bin in quadrature (an
/// unbiased power estimate for a sine in Gaussian noise); `uncorrected` uses `A_n`. Peak
/// and RMS amplitude spectra give the same ratio. Lines beyond the spectrum count as 0.
///
/// **Absent mesh line.** A healthy planetary stage seen by a fixed sensor often has no line
/// at fm itself (N ∤ Zr, oracles.md B3: e.g. `xiao2020` shows 72·fc and 69·fc around
/// fm = 71·fc); dividing by the noise in the mesh bin would give a meaningless, huge ratio.
/// The mesh line counts as absent when it is not significant at 1 % under the noise model
/// of [`line_evidence`](crate::envelope::line_evidence) (p ≥ 0.01, searched within ±1 bin)
/// or Â₀ = 0; the ratio is then normalised by the strongest corrected sideband
/// r = argmax_n Â_n, which is left out of the sum:
///
/// ```text
/// SER = Σ_{n ≠ r} Â_n / Â_r,    reference_n = r   (reference_n = 0 when the mesh line is used)
/// ```
///
/// so that SER stays the energy of the other sidebands relative to the dominant line of the
/// group; `uncorrected` follows the same rule with the `A_n`.
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `fm`, `spacing` or `n_sidebands`;
/// [`Error::Numerical`](crate::Error) when the mesh line and every sideband are zero after
/// correction.
///
/// ```
/// use gearscope::sideband::sideband_energy_ratio;
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// use std::f64::consts::PI;
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..10_000).map(|i| {
///     let t = i as f64 / fs;
///     (1.0 + 0.4 * (2.0 * PI * 10.0 * t).cos()) * (2.0 * PI * 200.0 * t).cos()
/// }).collect();
/// let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let ser = sideband_energy_ratio(&s, 200.0, 10.0, 6).unwrap();
/// assert!((ser.ratio - 0.4).abs() < 0.004);
/// assert_eq!(ser.reference_n, 0);
/// ```
pub fn sideband_energy_ratio(
    spectrum: &Spectrum,
    fm: f64,
    spacing: f64,
    n_sidebands: usize,
) -> Result<Ser> {
    if !(fm.is_finite() && fm > 0.0) {
        return Err(Error::invalid("fm", format!("must be > 0, got {fm}")));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(Error::invalid(
            "spacing",
            format!("must be > 0, got {spacing}"),
        ));
    }
    if n_sidebands == 0 || n_sidebands > 1000 {
        return Err(Error::invalid(
            "n_sidebands",
            format!("must be in 1..=1000, got {n_sidebands}"),
        ));
    }
    let tol = spectrum.resolution;
    // (raw A, corrected Â, ln p) of the line near f.
    let measure = |f: f64| -> (f64, f64, f64) {
        match measure_line(spectrum, f, tol, 100) {
            Some(m) => {
                let sigma2 = m.floor * m.floor / std::f64::consts::LN_2;
                let c = (m.amplitude.powi(2) - sigma2).max(0.0).sqrt();
                (m.amplitude, c, m.ln_p)
            }
            None => (0.0, 0.0, 0.0),
        }
    };
    let corr = |f: f64| -> (f64, f64) {
        let (r, c, _) = measure(f);
        (r, c)
    };
    let (a0_raw, a0, ln_p0) = measure(fm);
    let mesh_present = a0.is_finite() && a0 > 0.0 && ln_p0 < MESH_ALPHA.ln();
    // (n, raw A_n, corrected Â_n), n = −N…−1, 1…N.
    let mut lines: Vec<(i32, f64, f64)> = (1..=n_sidebands as i32)
        .flat_map(|n| [-n, n])
        .map(|n| {
            let f = fm + n as f64 * spacing;
            let (r, c) = if f > 0.0 { corr(f) } else { (0.0, 0.0) };
            (n, r, c)
        })
        .collect();
    lines.sort_by_key(|s| s.0);
    let (reference_n, ref_raw, ref_c) = if mesh_present {
        (0, a0_raw, a0)
    } else {
        lines
            .iter()
            .copied()
            .filter(|l| l.2.is_finite() && l.2 > 0.0)
            .max_by(|p, q| p.2.total_cmp(&q.2))
            .ok_or_else(|| Error::Numerical {
                what: "sideband_energy_ratio".into(),
                reason: format!(
                    "no mesh line or sideband above the noise floor at {fm} ± n·{spacing}"
                ),
            })?
    };
    let others = lines.iter().filter(|l| l.0 != reference_n);
    let raw: f64 = others.clone().map(|l| l.1).sum();
    let sum: f64 = others.map(|l| l.2).sum();
    Ok(Ser {
        ratio: sum / ref_c,
        uncorrected: raw / ref_raw,
        mesh_amplitude: a0,
        sidebands: lines.iter().map(|l| (l.0, l.2)).collect(),
        reference_n,
    })
}
