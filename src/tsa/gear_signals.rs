//! Regular, residual and difference signals of a gear's TSA, by masking orders of its FFT.

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::order_domain::{coefficients, synthesize};
use crate::signal::check_finite;
use crate::spectral::Planner;
use crate::{Error, Result};

/// Which orders of a gear's TSA are "regular" meshing components.
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `mesh_teeth` | — | teeth Z of the gear on the averaged shaft: mesh harmonics at orders Z·l | 1 ≤ Z < M/2 |
/// | `shaft_orders` | 1 | shaft orders 1 … K removed (once-per-rev and low harmonics) | ≥ 0 |
/// | `sidebands` | 1 | sidebands Z·l ± 1 … ± S removed for the difference signal | ≥ 0 |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct GearSignalParams {
    /// Teeth Z of the gear on the averaged shaft.
    pub mesh_teeth: u32,
    /// Shaft orders 1 … K treated as regular.
    pub shaft_orders: usize,
    /// Sidebands ±1 … ±S of every mesh harmonic removed from the residual to give the
    /// difference signal.
    pub sidebands: usize,
}

impl GearSignalParams {
    /// Defaults for a gear of `mesh_teeth` teeth: K = 1, S = 1 (Zakrajsek 1993).
    pub fn new(mesh_teeth: u32) -> Self {
        GearSignalParams {
            mesh_teeth,
            shaft_orders: 1,
            sidebands: 1,
        }
    }
}

/// The TSA split into its regular meshing part and what is left.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearSignals {
    /// Mean of the TSA (order 0), in the TSA's unit.
    pub mean: f64,
    /// Regular signal: shaft orders 1 … K and mesh harmonics Z·l only.
    pub regular: Vec<f64>,
    /// Residual signal: TSA − mean − regular.
    pub residual: Vec<f64>,
    /// Difference signal: residual without the sidebands Z·l ± 1 … ± S.
    pub difference: Vec<f64>,
    /// Peak amplitudes of the mesh harmonics l = 1, 2, … (orders Z·l ≤ M/2), in the TSA's
    /// unit: `2|c_{Zl}|` (`|c_{Zl}|` at the Nyquist order).
    pub mesh_amplitudes: Vec<f64>,
}

/// Splits a gear's TSA (one revolution, M samples) into regular, residual and difference
/// signals in the order domain.
///
/// ```text
/// c_k = (1/M) Σ_j a[j] e^{−j2πkj/M}                        order k of the averaged shaft
/// shaft   = {1 … K}           mesh = {Z·l : l ≥ 1, Z·l ≤ M/2}
/// sidebands = {Z·l ± s : s = 1 … S, 1 ≤ Z·l ± s ≤ M/2} ∖ (shaft ∪ mesh)
/// regular    = synth(c on shaft ∪ mesh)
/// residual   = a − c_0 − regular                              (= synth(c off {0} ∪ shaft ∪ mesh))
/// difference = residual − synth(c on sidebands)
/// ```
///
/// Definitions as in Zakrajsek, Townsend & Decker (1993) and Lebold et al. (2000): the residual
/// signal is the TSA with the shaft and mesh harmonics removed; the difference signal further
/// removes the first-order (here: up to S-th) sidebands of the mesh harmonics; the regular
/// signal is what was removed from the TSA to form the residual (shaft + mesh harmonics; the
/// DC is in none of the three). Note: Lebold et al. include the first-order sidebands in the
/// "regular" signal used for the energy ratio; here they are not, so that
/// `a = mean + regular + residual` exactly.
///
/// References: J. J. Zakrajsek, D. P. Townsend, H. J. Decker, "An analysis of gear fault
/// detection methods as applied to pitting fatigue failure data", NASA TM-105950 (1993);
/// M. Lebold, K. McClintic, R. Campbell, C. Byington, K. Maynard, "Review of vibration
/// analysis methods for gearbox diagnostics and prognostics", Proc. 54th MFPT (2000).
///
/// # Errors
/// [`Error::TooShort`] for fewer than 4 samples; [`Error::InvalidParameter`] naming
/// `mesh_teeth` when Z = 0 or Z ≥ M/2 (no mesh fundamental below the Nyquist order);
/// [`Error::NonFinite`] for a NaN/Inf sample.
///
/// # Example
/// ```
/// use gearscope::tsa::{gear_signals, GearSignalParams};
/// use std::f64::consts::PI;
/// let m = 128;
/// let a: Vec<f64> = (0..m)
///     .map(|j| {
///         let t = j as f64 / m as f64;
///         1.0 + 0.2 * (2.0 * PI * t).cos()          // shaft order 1
///             + (2.0 * PI * 20.0 * t).cos()          // mesh, Z = 20
///             + 0.1 * (2.0 * PI * 21.0 * t).sin()    // sideband
///             + 0.05 * (2.0 * PI * 33.0 * t).cos()   // something else
///     })
///     .collect();
/// let g = gear_signals(&a, &GearSignalParams::new(20)).unwrap();
/// assert!((g.mean - 1.0).abs() < 1e-12);
/// assert!((g.mesh_amplitudes[0] - 1.0).abs() < 1e-12);
/// for j in 0..m {
///     let t = j as f64 / m as f64;
///     let diff = 0.05 * (2.0 * PI * 33.0 * t).cos();
///     assert!((g.difference[j] - diff).abs() < 1e-12);
///     assert!((g.residual[j] - diff - 0.1 * (2.0 * PI * 21.0 * t).sin()).abs() < 1e-12);
/// }
/// ```
pub fn gear_signals(tsa: &[f64], params: &GearSignalParams) -> Result<GearSignals> {
    gear_signals_with(&mut Planner::new(), tsa, params)
}

/// Order classes of one period of length M (internal, shared with the indicators).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OrderClass {
    Mean,
    Shaft,
    Mesh,
    Sideband,
    Other,
}

fn classify(m: usize, p: &GearSignalParams) -> Vec<OrderClass> {
    let half = m / 2;
    let z = p.mesh_teeth as usize;
    let mut class = vec![OrderClass::Other; half + 1];
    class[0] = OrderClass::Mean;
    for l in 1..=half / z {
        // (orders beyond `half` are off the spectrum: `--sidebands 10¹²` looped without end)
        for s in 1..=p.sidebands.min(half) {
            for k in [z * l + s, (z * l).wrapping_sub(s)] {
                if (1..=half).contains(&k) {
                    class[k] = OrderClass::Sideband;
                }
            }
        }
    }
    for c in class.iter_mut().take(p.shaft_orders.min(half) + 1).skip(1) {
        *c = OrderClass::Shaft;
    }
    for l in 1..=half / z {
        class[z * l] = OrderClass::Mesh;
    }
    class
}

pub(crate) fn check_gear(m: usize, p: &GearSignalParams) -> Result<()> {
    if m < 4 {
        return Err(Error::TooShort {
            analysis: "gear signals".into(),
            needed: 4,
            got: m,
        });
    }
    if p.mesh_teeth == 0 || 2 * p.mesh_teeth as usize >= m {
        return Err(Error::invalid(
            "mesh_teeth",
            format!(
                "mesh order Z = {} must be ≥ 1 and below the Nyquist order {} of a {m}-sample TSA",
                p.mesh_teeth,
                m / 2
            ),
        ));
    }
    Ok(())
}

/// [`gear_signals`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`gear_signals`].
pub fn gear_signals_with(
    planner: &mut Planner,
    tsa: &[f64],
    params: &GearSignalParams,
) -> Result<GearSignals> {
    let m = tsa.len();
    check_gear(m, params)?;
    check_finite("tsa", tsa)?;
    let c = coefficients(planner, tsa)?;
    let class = classify(m, params);
    let zero = Complex::new(0.0, 0.0);
    let pick = |keep: &dyn Fn(OrderClass) -> bool| -> Vec<Complex<f64>> {
        c.iter()
            .zip(&class)
            .map(|(z, k)| if keep(*k) { *z } else { zero })
            .collect()
    };
    let regular = synthesize(
        planner,
        &pick(&|k| matches!(k, OrderClass::Shaft | OrderClass::Mesh)),
        m,
    );
    let residual = synthesize(
        planner,
        &pick(&|k| matches!(k, OrderClass::Sideband | OrderClass::Other)),
        m,
    );
    let difference = synthesize(planner, &pick(&|k| k == OrderClass::Other), m);
    let z = params.mesh_teeth as usize;
    let mesh_amplitudes = (1..=(m / 2) / z)
        .map(|l| {
            let k = z * l;
            let a = c[k].norm();
            if 2 * k == m {
                a
            } else {
                2.0 * a
            }
        })
        .collect();
    Ok(GearSignals {
        mean: c[0].re,
        regular,
        residual,
        difference,
        mesh_amplitudes,
    })
}
