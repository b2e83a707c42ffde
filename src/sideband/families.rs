//! Sideband families l·fm ± n·f_mod around the mesh harmonics, with significance.

use serde::Serialize;

use super::planetary_lines::PlanetaryLineModel;
use crate::envelope::{line_evidence_peak, ln_chi2_sf_even};
use crate::gearbox::{Kinematics, StageKinematics};
use crate::spectral::{find_peaks, Spectrum};
use crate::{Error, Result};

/// One measured line: window-corrected amplitude, floor and p-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Measured {
    pub found_hz: f64,
    pub amplitude: f64,
    pub floor: f64,
    pub ln_p: f64,
}

/// The strongest bin within `±tol` of `f` ([`line_evidence`](crate::envelope::line_evidence): median floor of `floor_bins`
/// bins each side, Rayleigh p-value), its amplitude corrected for scalloping by
/// [`find_peaks`] when that bin is a local maximum.
pub(crate) fn measure_line(s: &Spectrum, f: f64, tol: f64, floor_bins: usize) -> Option<Measured> {
    let (e, peak) = line_evidence_peak(s, "", f, tol, floor_bins, None)?;
    let r = s.resolution;
    // When the strongest bin is a local maximum, it is the only one within ±1 bin of its
    // refined frequency, so the search below would refit the same peak: reuse it.
    let amplitude = match peak {
        Some(p) => p.amplitude,
        None => find_peaks(s, 1, Some((e.found_hz - r, e.found_hz + r)))
            .first()
            .filter(|p| (p.frequency - e.found_hz).abs() <= r && p.raw >= e.amplitude * 0.999)
            .map_or(e.amplitude, |p| p.amplitude),
    };
    Some(Measured {
        found_hz: e.found_hz,
        amplitude,
        floor: e.floor,
        ln_p: e.ln_p,
    })
}

/// Parameters of [`sideband_families`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `harmonics` | 3 | mesh harmonics l = 1…L | 1…100 |
/// | `n_sidebands` | 6 | sidebands n = 1…N each side | 1…100 |
/// | `speed_tol_rel` | 0.005 | speed uncertainty: search half-width l·fm·tol for the mesh line and n·f_mod·tol for sideband n | ≥ 0 |
/// | `tolerance_bins` | 1 | minimum search half-width, bins | ≥ 0 |
/// | `floor_bins` | 100 | bins each side for the median noise floor | ≥ 10 |
/// | `alpha` | 0.01 | per-line significance level (and per-family level of the Fisher score) | (0, 1) |
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SidebandParams {
    /// Number of mesh harmonics.
    pub harmonics: u32,
    /// Sidebands each side.
    pub n_sidebands: u32,
    /// Relative speed uncertainty.
    pub speed_tol_rel: f64,
    /// Minimum search half-width, bins.
    pub tolerance_bins: f64,
    /// Floor bins each side.
    pub floor_bins: usize,
    /// Significance level.
    pub alpha: f64,
}

impl Default for SidebandParams {
    fn default() -> Self {
        SidebandParams {
            harmonics: 3,
            n_sidebands: 6,
            speed_tol_rel: 0.005,
            tolerance_bins: 1.0,
            floor_bins: 100,
            alpha: 0.01,
        }
    }
}

impl SidebandParams {
    fn validate(&self) -> Result<()> {
        let bad = |n: &str, r: String| Err(Error::invalid(n, r));
        if !(1..=100).contains(&self.harmonics) {
            return bad(
                "harmonics",
                format!("must be in 1..=100, got {}", self.harmonics),
            );
        }
        if !(1..=100).contains(&self.n_sidebands) {
            return bad(
                "n_sidebands",
                format!("must be in 1..=100, got {}", self.n_sidebands),
            );
        }
        if !(self.speed_tol_rel.is_finite() && self.speed_tol_rel >= 0.0) {
            return bad(
                "speed_tol_rel",
                format!("must be ≥ 0, got {}", self.speed_tol_rel),
            );
        }
        if !(self.tolerance_bins.is_finite() && self.tolerance_bins >= 0.0) {
            return bad(
                "tolerance_bins",
                format!("must be ≥ 0, got {}", self.tolerance_bins),
            );
        }
        if self.floor_bins < 10 {
            return bad(
                "floor_bins",
                format!("must be ≥ 10, got {}", self.floor_bins),
            );
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return bad("alpha", format!("must be in (0, 1), got {}", self.alpha));
        }
        Ok(())
    }
}

/// A modulation family: sidebands at l·fm ± n·`spacing_hz`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Family {
    /// Name, e.g. `carrier`, `sun-fault`, `shaft2`.
    pub name: String,
    /// Modulation frequency (spectrum axis units: Hz or orders).
    pub spacing_hz: f64,
}

/// One sideband line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SidebandLine {
    /// Signed sideband order n (negative: lower side).
    pub n: i32,
    /// Nominal frequency l·fm' + n·f_mod (fm' the refined mesh line).
    pub expected_hz: f64,
    /// Frequency found (interpolated peak).
    pub found_hz: f64,
    /// Window-corrected amplitude.
    pub amplitude: f64,
    /// Median noise floor beside the search window.
    pub floor: f64,
    /// Raw bin value / floor.
    pub snr: f64,
    /// p-value under the noise model (see [`sideband_families`]).
    pub p_value: f64,
    /// `p_value < alpha`.
    pub significant: bool,
    /// Carrier-order offset k of the nominal line in the planetary model.
    pub k: Option<i32>,
    /// Whether the planetary model expects the line in a healthy set (`None`: no model).
    pub expected: Option<bool>,
}

/// One family around one mesh harmonic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyResult {
    /// Family name.
    pub name: String,
    /// Modulation frequency.
    pub spacing_hz: f64,
    /// Lines n = −N…−1, 1…N (lines outside the spectrum left out).
    pub lines: Vec<SidebandLine>,
    /// Σ upper amplitudes / Σ lower amplitudes: ∞ when only the upper lines have
    /// amplitude, NaN when neither has (JSON `null`).
    pub asymmetry: f64,
    /// Fisher-combined p-value of the lines.
    pub fisher_p: f64,
    /// Number of significant lines.
    pub n_significant: usize,
    /// Number of significant lines the planetary model does not expect.
    pub n_unexpected: usize,
    /// `fisher_p < alpha`.
    pub significant: bool,
}

/// The families around one mesh harmonic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HarmonicResult {
    /// Harmonic number l.
    pub l: u32,
    /// l·fm, nominal.
    pub nominal_hz: f64,
    /// Refined mesh-line frequency (the nominal one when no significant peak lies within the
    /// speed uncertainty).
    pub refined_hz: f64,
    /// Window-corrected amplitude at the refined line.
    pub amplitude: f64,
    /// p-value of the mesh line.
    pub p_value: f64,
    /// Families.
    pub families: Vec<FamilyResult>,
}

/// Result of [`sideband_families`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SidebandReport {
    /// Significance level.
    pub alpha: f64,
    /// The noise model behind the p-values.
    pub noise_model: String,
    /// One entry per mesh harmonic inside the spectrum.
    pub harmonics: Vec<HarmonicResult>,
}

const NOISE_MODEL: &str = "white Gaussian noise, single periodogram: |X|² ~ σ²χ²₂/2, σ from \
the median of the floor bins; p = 1 − (1 − 2^{−(A/m)²})^{#bins searched}";

/// Sideband families around the mesh harmonics l·fm of an amplitude spectrum.
///
/// ```text
/// mesh line:   strongest bin within l·fm·(1 ± tol) → fm'_l (kept if p < α, else l·fm)
/// sideband n:  strongest bin within fm'_l + n·f_mod ± max(|n|·f_mod·tol, bins·Δf),
///              n = ±1…±N
/// SNR = A_bin / m,  m = median of `floor_bins` bins each side (robust local floor)
/// p   = 1 − (1 − 2^{−SNR²})^{#W}      (χ²₂ per bin under white Gaussian noise, a single
///                                     periodogram; Šidák over the #W bins searched)
/// significant ⇔ p < α (per line);  family score: Fisher X = −2 Σ ln p ~ χ²_{2L},
/// asymmetry = Σ_n A_{+n} / Σ_n A_{−n}
/// ```
///
/// With `model`, each line is classified by its nominal frequency: k = round((f − l·fm)/|fc|),
/// expected iff f lies within half a bin of l·fm + k·|fc| and N | (l·Zr + k)
/// ([`PlanetaryLineModel`]). Works on any amplitude spectrum, time (Hz) or order axis (pass
/// `mesh_hz` and spacings in orders). Harmonics above the spectrum are left out, and all of
/// them for a mesh within 4 bins of DC (unresolvable from it). Noise model and floor:
/// [`line_evidence`](crate::envelope::line_evidence).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `mesh_hz`, `families` (a non-positive
/// spacing) or a field of `params`.
///
/// ```
/// use gearscope::sideband::{sideband_families, Family, SidebandParams};
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// use std::f64::consts::PI;
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..10_000).map(|i| {
///     let t = i as f64 / fs;
///     (1.0 + 0.4 * (2.0 * PI * 10.0 * t).cos()) * (2.0 * PI * 200.0 * t).cos()
/// }).collect();
/// let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let fam = [Family { name: "shaft".into(), spacing_hz: 10.0 }];
/// let p = SidebandParams { harmonics: 1, ..Default::default() };
/// let r = sideband_families(&s, 200.0, &fam, None, &p).unwrap();
/// let f = &r.harmonics[0].families[0];
/// let first = f.lines.iter().find(|l| l.n == 1).unwrap();
/// assert!((first.amplitude - 0.2).abs() < 0.004 && first.significant);
/// ```
pub fn sideband_families(
    spectrum: &Spectrum,
    mesh_hz: f64,
    families: &[Family],
    model: Option<&PlanetaryLineModel>,
    params: &SidebandParams,
) -> Result<SidebandReport> {
    sideband_families_refined_on(spectrum, spectrum, mesh_hz, families, model, params)
}

/// [`sideband_families`] with each mesh line found in `centres` and the sidebands measured in
/// `spectrum` (the same axis, Hz or orders; the search widths follow `spectrum`'s bins): for a spectrum from which the lines the centres
/// sit on were removed, e.g. a planetary record's carrier-synchronous residual, whose mesh
/// harmonics and their planet-pass sidebands are gone while the modulation sidebands about
/// them remain. The reported mesh amplitude and p are those in `centres`.
///
/// # Errors
/// As [`sideband_families`].
pub fn sideband_families_refined_on(
    spectrum: &Spectrum,
    centres: &Spectrum,
    mesh_hz: f64,
    families: &[Family],
    model: Option<&PlanetaryLineModel>,
    params: &SidebandParams,
) -> Result<SidebandReport> {
    params.validate()?;
    if !(mesh_hz.is_finite() && mesh_hz > 0.0) {
        return Err(Error::invalid(
            "mesh_hz",
            format!("must be > 0, got {mesh_hz}"),
        ));
    }
    if let Some(f) = families
        .iter()
        .find(|f| !(f.spacing_hz.is_finite() && f.spacing_hz > 0.0))
    {
        return Err(Error::invalid(
            "families",
            format!(
                "family {} has spacing {} (must be > 0)",
                f.name, f.spacing_hz
            ),
        ));
    }
    let ln_alpha = params.alpha.ln();
    let res = spectrum.resolution;
    let min_tol = params.tolerance_bins * res;
    let fmax = spectrum.frequencies.last().copied().unwrap_or(0.0);
    let mut harmonics = Vec::new();
    // A mesh within 4 bins of DC (the Hann main lobe is ±2 bins) carries no family that
    // could be told apart: no harmonic is reported, as for one above the spectrum (measured
    // before: every family of a 0 Hz "mesh" was significant at p 0).
    let resolvable = mesh_hz >= 4.0 * res;
    for l in (1..=params.harmonics).filter(|_| resolvable) {
        let nominal = l as f64 * mesh_hz;
        if nominal > fmax {
            break;
        }
        let tol = (nominal * params.speed_tol_rel).max(min_tol);
        let mesh = measure_line(centres, nominal, tol, params.floor_bins);
        let (refined, amplitude, ln_p0) = match mesh {
            Some(m) if m.ln_p < ln_alpha => (m.found_hz, m.amplitude, m.ln_p),
            Some(m) => (nominal, m.amplitude, m.ln_p),
            None => (nominal, 0.0, 0.0),
        };
        let scale = refined / nominal;
        let mut fams = Vec::with_capacity(families.len());
        for fam in families {
            let spacing = fam.spacing_hz * scale;
            let mut lines = Vec::new();
            for n in (1..=params.n_sidebands as i32).flat_map(|n| [-n, n]) {
                let f = refined + n as f64 * spacing;
                let tol = (n.unsigned_abs() as f64 * spacing * params.speed_tol_rel).max(min_tol);
                let Some(m) = measure_line(spectrum, f, tol, params.floor_bins) else {
                    continue;
                };
                let nominal_f = nominal + n as f64 * fam.spacing_hz;
                let cls = model.and_then(|md| {
                    let sc = md_scale(md, mesh_hz);
                    md.classify(l, nominal_f * sc, 0.5 * res * sc)
                });
                let snr_raw = spectrum
                    .nearest_bin(m.found_hz)
                    .map_or(0.0, |k| spectrum.values[k]);
                let snr = if m.floor > 0.0 {
                    snr_raw.max(0.0) / m.floor
                } else {
                    f64::INFINITY
                };
                lines.push(SidebandLine {
                    n,
                    expected_hz: f,
                    found_hz: m.found_hz,
                    amplitude: m.amplitude,
                    floor: m.floor,
                    snr,
                    p_value: m.ln_p.exp(),
                    significant: m.ln_p < ln_alpha,
                    k: cls.map(|c| c.0),
                    expected: cls.map(|c| c.1),
                });
            }
            lines.sort_by_key(|x| x.n);
            let up: f64 = lines.iter().filter(|x| x.n > 0).map(|x| x.amplitude).sum();
            let lo: f64 = lines.iter().filter(|x| x.n < 0).map(|x| x.amplitude).sum();
            let x: f64 = lines
                .iter()
                .map(|x| -2.0 * x.p_value.max(f64::MIN_POSITIVE).ln())
                .sum();
            let ln_fisher = if lines.is_empty() {
                0.0
            } else {
                ln_chi2_sf_even(x, lines.len()).min(0.0)
            };
            let n_significant = lines.iter().filter(|x| x.significant).count();
            let n_unexpected = lines
                .iter()
                .filter(|x| x.significant && x.expected == Some(false))
                .count();
            fams.push(FamilyResult {
                name: fam.name.clone(),
                spacing_hz: fam.spacing_hz,
                lines,
                asymmetry: if lo > 0.0 {
                    up / lo
                } else if up > 0.0 {
                    f64::INFINITY
                } else {
                    f64::NAN
                },
                fisher_p: ln_fisher.exp(),
                n_significant,
                n_unexpected,
                significant: ln_fisher < ln_alpha,
            });
        }
        harmonics.push(HarmonicResult {
            l,
            nominal_hz: nominal,
            refined_hz: refined,
            amplitude,
            p_value: ln_p0.exp(),
            families: fams,
        });
    }
    Ok(SidebandReport {
        alpha: params.alpha,
        noise_model: NOISE_MODEL.to_string(),
        harmonics,
    })
}

/// Ratio between the model's mesh frequency and the analysed one (1 on a time axis; the
/// Hz-per-order factor's inverse on an order axis).
fn md_scale(md: &PlanetaryLineModel, mesh: f64) -> f64 {
    if mesh > 0.0 {
        md.mesh_hz / mesh
    } else {
        1.0
    }
}

/// The modulation families and line model of stage `stage` (0-based) of `k`: for a planetary
/// stage `carrier` (|fc|), `planet-pass` (N|fc|), `sun-shaft` (|f_sun|), `sun-fault`
/// (N·fm/Zs), `planet-fault` (fm/Zp), `ring-fault` (N·fm/Zr); for every stage the other
/// shafts `shaft<i>` (|f|, rates already listed left out). Returns (mesh frequency, families,
/// line model); Zr is recovered from the ring-fault frequency as N·fm/f_ring (exact).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `stage` when out of range.
///
/// ```
/// use gearscope::gearbox::{preset, Kinematics};
/// use gearscope::sideband::families_for_stage;
/// let k = Kinematics::compute(&preset("xiao2020").unwrap(), 1000.0 / 60.0).unwrap();
/// let (fm, fams, model) = families_for_stage(&k, 0).unwrap();
/// assert!((fm - 334.680).abs() < 1e-3);
/// let sun = fams.iter().find(|f| f.name == "sun-fault").unwrap();
/// assert!((sun.spacing_hz - 35.8586).abs() < 1e-3);
/// assert_eq!(model.unwrap().ring_teeth, 71);
/// ```
pub fn families_for_stage(
    k: &Kinematics,
    stage: usize,
) -> Result<(f64, Vec<Family>, Option<PlanetaryLineModel>)> {
    let st = k.stages.get(stage).ok_or_else(|| {
        Error::invalid(
            "stage",
            format!(
                "stage {stage} out of range (gearbox has {})",
                k.stages.len()
            ),
        )
    })?;
    let mut fams: Vec<Family> = Vec::new();
    let push = |fams: &mut Vec<Family>, name: String, f: f64| {
        let f = f.abs();
        if f > 0.0 && f.is_finite() && !fams.iter().any(|x| (x.spacing_hz - f).abs() <= 1e-9 * f) {
            fams.push(Family {
                name,
                spacing_hz: f,
            });
        }
    };
    let (mesh, model) = match st {
        StageKinematics::Parallel(p) => {
            push(&mut fams, "driver-shaft".into(), p.driver_hz);
            push(&mut fams, "driven-shaft".into(), p.driven_hz);
            (p.mesh_hz, None)
        }
        StageKinematics::Planetary(p) => {
            push(&mut fams, "carrier".into(), p.carrier_hz);
            push(&mut fams, "planet-pass".into(), p.planet_pass_hz);
            push(&mut fams, "sun-shaft".into(), p.sun_hz);
            push(&mut fams, "sun-fault".into(), p.sun_fault_hz);
            if let Some(row) = p.planet_rows.first() {
                push(&mut fams, "planet-fault".into(), row.fault_one_flank_hz);
            }
            push(&mut fams, "ring-fault".into(), p.ring_fault_hz);
            let model = if p.ring_fault_hz > 0.0 && p.planets > 0 {
                let zr = (p.planets as f64 * p.mesh_hz / p.ring_fault_hz).round() as u32;
                let equal = !matches!(p.phasing, crate::gearbox::Phasing::Unequal);
                PlanetaryLineModel::new(p, zr, p.planets, equal).ok()
            } else {
                None
            };
            (p.mesh_hz, model)
        }
    };
    for (i, s) in k.shafts.iter().enumerate() {
        push(&mut fams, format!("shaft{}", i + 1), s.hz);
    }
    Ok((mesh, fams, model))
}
