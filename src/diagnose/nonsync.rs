//! Non-synchronous excess: deterministic power off the lattice of lines a healthy gearbox
//! makes, tested against the noise floor itself (no healthy reference needed).
//!
//! ## Physical basis
//! A healthy gearbox with identical teeth and (for a planetary stage) equally spaced, identical
//! planets is periodic in the angle of each of its shafts and carriers: at a fixed sensor on a
//! planetary ring every healthy line is a multiple of the carrier rate, (l·Zr + k)·fc
//! (McFadden & Smith 1985; oracles.md B3), and a parallel stage's lines are multiples of its
//! shaft rates. Rolling bearings add their own lines and modulate the others at their rates
//! (DIGEST §1: healthy fm ± f_b). Everything else in a healthy spectrum is noise. Damage
//! breaks this: a worn profile that loses contact makes the mesh respond at fractions of the
//! mesh rate and between its harmonics (backlash non-linearity, DIGEST §2: period-3 motion,
//! f/3), a local fault adds lines at its member's own rate. So the power in bins **away from
//! the healthy lattice**, over the noise floor of the same bins, is a fault indicator whose
//! null distribution is fixed by the noise model alone — it needs neither a baseline nor a
//! calibration, and it does not drift with the SNR.
//!
//! In a diagnosis ([`super::compute_features`]) the lines a member's fault-lattice test
//! found ([`super::fault_lattice`]) are masked too: they are explained — local-fault
//! evidence — and counting them again here, in a feature that points to wear, made a cracked
//! member look worn whenever its lines were strong.
//!
//! ## Statistic
//! In a Hann-windowed amplitude spectrum with resolution Δ (orders):
//! 1. **Mask** every lattice line m·q (q ∈ `lattice`, m = 1, 2, …) and, where present, its
//!    side lines m·q ± b·r (r ∈ `side`, b = 1, 2; a side line is masked only if its largest bin
//!    stands ≥ 12 dB over the floor and ≥ 6 dB under its parent line — an amplitude
//!    modulation's sidebands are at most half the carried line). A line of level L dB over the median floor is masked over
//!    ±r(L) bins, r = max(2.5, 2.5·10^((L − 21.5)/60)): the Hann side-lobe envelope falls
//!    from −31.5 dB at 2.5 bins by 18 dB per octave (Harris 1978), so beyond r the leakage is
//!    ≥ 10 dB under the floor.
//! 2. Keep every other unmasked bin (Hann bins one apart are correlated, power correlation
//!    4/9; two apart 1/36), between `lo` and `hi`.
//! 3. In consecutive groups of M = 256 kept bins: R = mean(A²) / (median(A²)/ln 2), the median
//!    taken over the W = 2048 kept bins around the group. Under white (or locally white)
//!    Gaussian noise A² is exponential, so R ≈ 1 and R·k ~ Gamma(k, 1) with k = M/1.25: the
//!    variance factor 1.25 covers the residual bin correlation and the floor estimate (checked
//!    by simulation of windowed white noise: the 1 %, 0.1 % and 0.01 % tails come out at
//!    0.6–0.8× nominal, i.e. conservative).
//!    This energy test finds diffuse excess (many weak lines, a raised floor).
//! 4. For isolated lines, the largest kept bin of each group against the same floor:
//!    X = max(A²)/(median(A²)/ln 2), P = 1 − (1 − e^(−X))^M (exponential bins).
//! 5. p = min(1, 2G · min over groups and both tests), Bonferroni over the G groups and
//!    the two tests; computed in logarithms (no floor at 1e-300).

use crate::spectral::peaks::{is_local_max, peak_at};
use crate::spectral::Spectrum;

/// Kept bins per group.
const GROUP: usize = 256;
/// Kept bins over which the floor's median is taken.
const POOL: usize = 2048;
/// Variance factor of the group ratio (see the module docs).
const VARIANCE_FACTOR: f64 = 1.25;

/// Result of [`nonsync_excess`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonSync {
    /// log₁₀ of the Bonferroni-adjusted p-value (0 when nothing could be tested).
    pub log10_p: f64,
    /// R of the most significant group (mean power over the noise floor; 1 = noise only).
    pub ratio: f64,
    /// Centre of that group, in the spectrum's frequency unit (orders).
    pub at: f64,
    /// Number of groups tested.
    pub groups: usize,
    /// Colour of the off-lattice floor: standard deviation, over the groups, of log₁₀ of each
    /// group's median power (decades). White noise leaves only the median's sampling scatter,
    /// log₁₀e/(√M·ln 2) = 0.039 for M = 256 (tested); a floor shaped by the structure's
    /// resonances — a mesh that loses contact and impacts excites them broadband — is larger.
    pub colour: f64,
}

impl NonSync {
    /// Nothing could be tested.
    pub const NONE: NonSync = NonSync {
        log10_p: 0.0,
        ratio: f64::NAN,
        at: f64::NAN,
        groups: 0,
        colour: f64::NAN,
    };
}

/// The non-synchronous excess of `spectrum` (Hann, amplitude) between `lo` and `hi` (its
/// frequency unit), off the lines of `lattice` rates and of their `side` modulations; see the
/// module docs. Returns [`NonSync::NONE`] when fewer than one group of bins remains.
pub fn nonsync_excess(
    spectrum: &Spectrum,
    lattice: &[f64],
    side: &[f64],
    lo: f64,
    hi: f64,
) -> NonSync {
    let masked = mask_of(
        spectrum,
        &healthy_lines(&Band::new(spectrum, lo, hi), lattice, side),
    );
    nonsync_of_mask(spectrum, &masked, lo, hi)
}

/// [`nonsync_excess`] off the bins `masked` ([`mask_of`]), which may hold lines explained
/// otherwise than by the healthy lattice (a member's fault lines,
/// [`super::fault_lattice`]).
pub(crate) fn nonsync_of_mask(spectrum: &Spectrum, masked: &[bool], lo: f64, hi: f64) -> NonSync {
    use statrs::distribution::Gamma;
    let res = spectrum.resolution;
    let n = spectrum.len();
    if n == 0
        || masked.len() != n
        || res.is_nan()
        || res <= 0.0
        || hi.is_nan()
        || lo.is_nan()
        || hi <= lo
    {
        return NonSync::NONE;
    }
    let a = &spectrum.values;
    let (ilo, ihi) = spectrum.band_indices(lo, hi);
    if ihi <= ilo + 2 * GROUP {
        return NonSync::NONE;
    }
    // Every other unmasked bin (decorrelation), as powers.
    let mut kept: Vec<(usize, f64)> = Vec::new();
    let mut last: Option<usize> = None;
    for (i, &m) in masked.iter().enumerate().take(ihi).skip(ilo) {
        if m || last.is_some_and(|l| i < l + 2) {
            continue;
        }
        kept.push((i, a[i] * a[i]));
        last = Some(i);
    }
    let groups = kept.len() / GROUP;
    if groups == 0 {
        return NonSync::NONE;
    }
    let k = GROUP as f64 / VARIANCE_FACTOR;
    let gamma = Gamma::new(k, k).expect("shape and rate > 0");
    let mut best = (f64::INFINITY, f64::NAN, f64::NAN);
    let mut pool_buf = Vec::with_capacity(POOL);
    let mut group_logs: Vec<f64> = Vec::with_capacity(groups);
    for g in 0..groups {
        let (s, e) = (g * GROUP, (g + 1) * GROUP);
        let centre = (s + e) / 2;
        let ps = centre
            .saturating_sub(POOL / 2)
            .min(kept.len().saturating_sub(POOL));
        let pe = (ps + POOL).min(kept.len());
        pool_buf.clear();
        pool_buf.extend(kept[ps..pe].iter().map(|x| x.1));
        let m = median(&mut pool_buf) / std::f64::consts::LN_2;
        if m.is_nan() || m <= 0.0 {
            continue;
        }
        pool_buf.clear();
        pool_buf.extend(kept[s..e].iter().map(|x| x.1));
        let gm = median(&mut pool_buf);
        if gm > 0.0 {
            group_logs.push(gm.log10());
        }
        let mean = kept[s..e].iter().map(|x| x.1).sum::<f64>() / GROUP as f64;
        let ratio = mean / m;
        let peak = kept[s..e].iter().map(|x| x.1).fold(0.0, f64::max) / m;
        // In logs, so that strong excess does not saturate at the f64 floor.
        let ln_energy = ln_gamma_sf(&gamma, k, ratio);
        // 1 − (1 − e^−X)^M without cancellation; ≈ M e^−X once that underflows.
        let p_line = -(GROUP as f64 * (-(-peak).exp()).ln_1p()).exp_m1();
        let ln_line = if p_line > 1e-280 {
            p_line.ln()
        } else {
            (GROUP as f64).ln() - peak
        };
        let ln_p = ln_energy.min(ln_line);
        if ln_p < best.0 {
            best = (ln_p, ratio, spectrum.frequencies[kept[centre].0]);
        }
    }
    if !best.0.is_finite() {
        return NonSync::NONE;
    }
    let colour = if group_logs.len() >= 2 {
        let n = group_logs.len() as f64;
        let mu = group_logs.iter().sum::<f64>() / n;
        (group_logs.iter().map(|v| (v - mu).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        f64::NAN
    };
    NonSync {
        log10_p: ((2.0 * groups as f64).ln() + best.0).min(0.0) / std::f64::consts::LN_10,
        ratio: best.1,
        at: best.2,
        groups,
        colour,
    }
}

/// A spectrum and the band [`lo`, `hi`] (its frequency unit) its line searches work in
/// ([`healthy_lines`], [`present_lines`], [`lines_at`]), with the band's median floor taken
/// once: a 60 s, 51.2 kHz record's order spectrum has 767 000 bins in that band, and the
/// eight searches of one diagnosis on it each took that median before.
pub(crate) struct Band<'a> {
    /// The spectrum searched.
    pub spectrum: &'a Spectrum,
    /// Lower edge of the band the floor is the median of.
    pub lo: f64,
    /// Upper edge (the searches list lines up to it).
    pub hi: f64,
    /// [`band_floor`] of that band.
    floor: Option<f64>,
}

impl<'a> Band<'a> {
    /// `spectrum` searched in [`lo`, `hi`].
    pub(crate) fn new(spectrum: &'a Spectrum, lo: f64, hi: f64) -> Band<'a> {
        Band {
            spectrum,
            lo,
            hi,
            floor: band_floor(spectrum, lo, hi),
        }
    }
}

/// The median amplitude of the bins in [`lo`, `hi`] (at least the smallest positive value),
/// or `None` for an empty band or a spectrum without a positive resolution.
fn band_floor(spectrum: &Spectrum, lo: f64, hi: f64) -> Option<f64> {
    let res = spectrum.resolution;
    let (ilo, ihi) = spectrum.band_indices(lo, hi);
    if spectrum.is_empty() || ihi <= ilo || res.is_nan() || res <= 0.0 {
        return None;
    }
    let mut v: Vec<f64> = spectrum.values[ilo..ihi].to_vec();
    Some(median(&mut v).max(f64::MIN_POSITIVE))
}

/// One line of the healthy lattice found in a spectrum ([`healthy_lines`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct HealthyLine {
    /// Nominal frequency (the spectrum's unit).
    pub at: f64,
    /// Level of its largest bin (nearest ±1) over the band's median floor, dB.
    pub level_db: f64,
    /// Index into the lattice of the rate it is a multiple of; `None` for a side line.
    pub parent: Option<usize>,
}

/// Level of the largest of the 3 bins nearest `f` over `floor`, dB; `None` off the spectrum.
fn line_level(spectrum: &Spectrum, floor: f64, f: f64) -> Option<f64> {
    let (n, a) = (spectrum.len(), &spectrum.values);
    let c = (f - spectrum.frequencies[0]) / spectrum.resolution;
    if !(c > -3.0 && c < n as f64 + 3.0) {
        return None;
    }
    let i = c.round() as isize;
    let peak = (i - 1..=i + 1)
        .filter(|&j| j >= 0 && (j as usize) < n)
        .map(|j| a[j as usize])
        .fold(0.0, f64::max);
    Some(20.0 * (peak / floor).max(1e-300).log10())
}

/// The lines at the frequencies `at` of `band`'s spectrum, present or not, with their levels
/// over the band's median floor (for lines a lattice explains, such as a
/// member's regular sidebands, [`super::fault_lattice`]), without parent.
pub(crate) fn lines_at(band: &Band, at: &[f64]) -> Vec<HealthyLine> {
    let (spectrum, Some(floor)) = (band.spectrum, band.floor) else {
        return Vec::new();
    };
    at.iter()
        .filter_map(|&f| {
            line_level(spectrum, floor, f).map(|level_db| HealthyLine {
                at: f,
                level_db,
                parent: None,
            })
        })
        .collect()
}

/// The lines of the healthy lattice in `band`'s spectrum: every multiple m·q (q ∈ `lattice`,
/// m = 1, 2, … up to the band's top and a little beyond; always, present or not: a real
/// machine has them), and the bearing side lines m·q ± b·r (r ∈ `side`, b = 1, 2) and lines
/// b·r (b = 1…3) where they stand ≥ 12 dB over the band's median floor. A side line
/// of a lattice line counts only when it is at least 6 dB under its parent: an amplitude
/// modulation of index μ ≤ 1 puts its sidebands μ/2 of the carried line, ≤ −6 dB — a
/// stronger line there is something else (a fault's own line), not the parent's modulation.
pub(crate) fn healthy_lines(band: &Band, lattice: &[f64], side: &[f64]) -> Vec<HealthyLine> {
    let mut out = Vec::new();
    let (spectrum, hi, Some(floor)) = (band.spectrum, band.hi, band.floor) else {
        return out;
    };
    let res = spectrum.resolution;
    let level = |f: f64| line_level(spectrum, floor, f);
    let sides = || side.iter().copied().filter(|r| r.is_finite() && *r > 0.0);
    let top = hi + 2.0 * sides().fold(0.0, f64::max) + 8.0 * res;
    for (qi, &q) in lattice.iter().enumerate() {
        if !(q.is_finite() && q > 0.0) {
            continue;
        }
        let mut m = 1.0;
        while m * q <= top {
            let f = m * q;
            if let Some(lp) = level(f) {
                out.push(HealthyLine {
                    at: f,
                    level_db: lp,
                    parent: Some(qi),
                });
                for r in sides() {
                    for fs in [f + r, f - r, f + 2.0 * r, f - 2.0 * r] {
                        match level(fs) {
                            Some(l) if l >= 12.0 && l <= lp - 6.0 => out.push(HealthyLine {
                                at: fs,
                                level_db: l,
                                parent: None,
                            }),
                            _ => {}
                        }
                    }
                }
            }
            m += 1.0;
        }
    }
    for r in sides() {
        for b in [1.0, 2.0, 3.0] {
            match level(b * r) {
                Some(l) if l >= 12.0 => out.push(HealthyLine {
                    at: b * r,
                    level_db: l,
                    parent: None,
                }),
                _ => {}
            }
        }
    }
    out
}

/// The multiples m·q (q ∈ `rates`, up to the band's top) that stand ≥ 12 dB over the median
/// floor of `band` and sit at m·q to their refined precision (a local maximum
/// whose window-kernel fit is within max(0.15, 1.5/√X) bins), as [`HealthyLine`]s with no
/// parent: lines a healthy machine
/// makes only in some operating states (the sub-harmonic motion of a mesh in its backlash,
/// period 2 or 3 of the mesh, DIGEST §2), masked where present and only there.
pub(crate) fn present_lines(band: &Band, rates: &[f64]) -> Vec<HealthyLine> {
    let (spectrum, hi, Some(floor)) = (band.spectrum, band.hi, band.floor) else {
        return Vec::new();
    };
    let (res, n, a, f0) = (
        spectrum.resolution,
        spectrum.len(),
        &spectrum.values,
        spectrum.frequencies[0],
    );
    let mut out = Vec::new();
    for &q in rates.iter().filter(|q| q.is_finite() && **q > 0.0) {
        let mut m = 1.0;
        while m * q <= hi {
            let f = m * q;
            m += 1.0;
            let c = ((f - f0) / res).round() as isize;
            let Some(k) = (c - 1..=c + 1)
                .filter(|&j| j >= 0 && (j as usize) < n)
                .map(|j| j as usize)
                .max_by(|&i, &j| a[i].total_cmp(&a[j]))
            else {
                continue;
            };
            let level = 20.0 * (a[k] / floor).max(1e-300).log10();
            if level < 12.0 {
                continue;
            }
            // At m·q to the precision its level allows (as a fault line must be at its
            // lattice point, [`super::fault_lattice`]): a stronger line nearby that is not
            // there is not this one.
            let x = 10f64.powf(level / 10.0) * std::f64::consts::LN_2;
            let tol = (1.5 / x.max(1.0).sqrt()).max(0.15) * res;
            // Refined only for lines that stand out (the fit is the costly part).
            if is_local_max(spectrum, k) && (peak_at(spectrum, k).frequency - f).abs() <= tol {
                out.push(HealthyLine {
                    at: f,
                    level_db: level,
                    parent: None,
                });
            }
        }
    }
    out
}

/// The bins of `spectrum` that `lines` occupy, `true` = masked: a line of level L dB over
/// the floor is masked over ±r(L) bins, r = max(2.5, 2.5·10^((L − 21.5)/60)): the Hann
/// side-lobe envelope falls from −31.5 dB at 2.5 bins by 18 dB per octave (Harris 1978), so
/// beyond r the leakage is ≥ 10 dB under the floor. `spectrum` may be another spectrum of
/// the same record than the one the lines were measured on (the levels are then those of
/// the lines before, e.g., a synchronous part was removed).
pub(crate) fn mask_of<'l>(
    spectrum: &Spectrum,
    lines: impl IntoIterator<Item = &'l HealthyLine>,
) -> Vec<bool> {
    let res = spectrum.resolution;
    let n = spectrum.len();
    let mut masked = vec![false; n];
    if n == 0 || (res.is_nan() || res <= 0.0) {
        return masked;
    }
    let f0 = spectrum.frequencies[0];
    for l in lines {
        let c = (l.at - f0) / res;
        if !(c > -3.0 && c < n as f64 + 3.0) {
            continue;
        }
        let r = (2.5 * 10f64.powf((l.level_db - 21.5) / 60.0)).clamp(2.5, 256.0);
        let (s, e) = ((c - r).floor().max(0.0) as usize, (c + r).ceil() as usize);
        for m in masked.iter_mut().take(e.min(n - 1) + 1).skip(s) {
            *m = true;
        }
    }
    masked
}

/// ln P(Gamma(k, rate k) > x): statrs' survival function while it is representable, then the
/// Wilson–Hilferty cube-root normal approximation (Wilson & Hilferty 1931) with the Mills-ratio
/// tail ln Φ(−z) ≈ −z²/2 − ln(z√(2π)) (Abramowitz & Stegun 26.2.12), so that the logarithm
/// keeps falling instead of stopping at ln 1e-300.
pub(crate) fn ln_gamma_sf(gamma: &statrs::distribution::Gamma, k: f64, x: f64) -> f64 {
    use statrs::distribution::ContinuousCDF;
    let p = gamma.sf(x);
    if p > 1e-280 {
        return p.ln();
    }
    let v = 1.0 / (9.0 * k);
    let z = (x.cbrt() - (1.0 - v)) / v.sqrt();
    -0.5 * z * z - (z * (2.0 * std::f64::consts::PI).sqrt()).ln()
}

pub(crate) fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use crate::spectral::{amplitude_spectrum, AmplitudeScaling, Window};

    fn spectrum_of(x: &[f64]) -> Spectrum {
        amplitude_spectrum(x, 1.0, Window::Hann, AmplitudeScaling::Peak).unwrap()
    }

    /// The log-tail past statrs. range continues the exact one: at P ≈ 1e-82…1e-200
    /// (exact, statrs; scipy.stats.gamma.logsf agrees) the Wilson–Hilferty/Mills form is
    /// within 5 % in ln P (2.3 % at x = 3, 4.8 % at x = 4.8).
    #[test]
    fn gamma_log_tail_matches_the_exact_one_where_both_exist() {
        use statrs::distribution::{ContinuousCDF, Gamma};
        let k = GROUP as f64 / VARIANCE_FACTOR;
        let g = Gamma::new(k, k).unwrap();
        for x in [3.0, 4.0, 4.8] {
            let exact = g.sf(x).ln();
            assert!(exact.is_finite() && exact < -180.0, "x {x}: {exact}");
            let v = 1.0 / (9.0 * k);
            let z = (f64::cbrt(x) - (1.0 - v)) / v.sqrt();
            let approx = -0.5 * z * z - (z * (2.0 * std::f64::consts::PI).sqrt()).ln();
            assert!(
                (approx - exact).abs() < 0.05 * exact.abs(),
                "x {x}: {approx} vs {exact}"
            );
        }
        assert!(ln_gamma_sf(&g, k, 6.0) < ln_gamma_sf(&g, k, 4.0));
    }

    /// The level of the test is that of the noise model: on white Gaussian noise with a
    /// lattice masked, P(p < α) ≤ α (Bonferroni and the conservative variance factor make it
    /// smaller; the bound allows the binomial spread of 200 trials: 3 sd above 0.05 is 0.096).
    #[test]
    fn white_noise_false_alarm_rate_is_at_most_the_level() {
        let mut rng = Rng::new(11);
        let (mut hits01, mut hits05) = (0, 0);
        for _ in 0..200 {
            let x: Vec<f64> = (0..1 << 15).map(|_| rng.normal()).collect();
            let s = spectrum_of(&x);
            let r = nonsync_excess(&s, &[0.0137], &[0.0031], 0.01, 0.45);
            assert!(r.groups >= 3, "{r:?}");
            let p = 10f64.powf(r.log10_p);
            hits01 += (p < 0.01) as usize;
            hits05 += (p < 0.05) as usize;
        }
        assert!(hits05 <= 19, "{hits05}/200 below 0.05");
        assert!(hits01 <= 6, "{hits01}/200 below 0.01");
    }

    /// Floor colour of white noise is the sampling scatter of a group median: the median of
    /// M = 256 exponential powers has sd 1/√M about ln 2 (asymptotic variance 1/(4M f(m)²),
    /// f(ln 2) = ½), so sd(log₁₀ median) = log₁₀e/(√M ln 2) = 0.0392. A floor tilted by a
    /// first-order low-pass (x_k = 0.9·x_{k−1} + w_k: power ∝ 1/(1.81 − 1.8 cos ω), 19:1
    /// over the band) is far above it.
    #[test]
    fn floor_colour_is_the_median_scatter_for_white_noise_and_large_for_a_shaped_floor() {
        let expected = std::f64::consts::LOG10_E / (16.0 * std::f64::consts::LN_2);
        let mut rng = Rng::new(17);
        let mut sum = 0.0;
        for _ in 0..20 {
            let x: Vec<f64> = (0..1 << 16).map(|_| rng.normal()).collect();
            let r = nonsync_excess(&spectrum_of(&x), &[0.0137], &[], 0.01, 0.45);
            assert!(r.groups >= 20, "{r:?}");
            sum += r.colour;
        }
        let mean = sum / 20.0;
        assert!((mean / expected - 1.0).abs() < 0.15, "{mean} vs {expected}");
        let mut prev = 0.0;
        let y: Vec<f64> = (0..1 << 16)
            .map(|_| {
                prev = 0.9 * prev + rng.normal();
                prev
            })
            .collect();
        let r = nonsync_excess(&spectrum_of(&y), &[0.0137], &[], 0.01, 0.45);
        assert!(r.colour > 5.0 * expected, "{r:?}");
    }

    /// A strong periodic signal on the lattice (lines 60–100 dB over the floor) is masked
    /// with its leakage; an off-lattice tone is found, at its
    /// frequency (20 dB over the per-bin floor).
    #[test]
    fn lattice_lines_are_masked_and_an_off_lattice_tone_is_found() {
        let n = 1 << 15;
        let q = 0.0125; // lattice spacing, cycles/sample (409.6 bins)
        let mut rng = Rng::new(5);
        let sigma = 1e-3;
        let lattice: Vec<f64> = (0..n)
            .map(|i| {
                (1..30)
                    .map(|m| {
                        let f = m as f64 * q;
                        (1.0 / m as f64) * (2.0 * std::f64::consts::PI * f * i as f64).cos()
                    })
                    .sum::<f64>()
                    + sigma * rng.normal()
            })
            .collect();
        let h = nonsync_excess(&spectrum_of(&lattice), &[q], &[], 0.01, 0.4);
        assert!(h.log10_p > -2.0, "lattice only: {h:?}");
        // Off-lattice tone 20 dB over the per-bin noise power of the peak-scaled Hann
        // spectrum, E[A²] = 4σ²·Σw²/(Σw)² = 6σ²/n: a² = 100·6σ²/n.
        let a = (100.0 * 6.0 * sigma * sigma / n as f64).sqrt();
        let f = 0.2031;
        let x: Vec<f64> = lattice
            .iter()
            .enumerate()
            .map(|(i, v)| v + a * (2.0 * std::f64::consts::PI * f * i as f64).sin())
            .collect();
        let r = nonsync_excess(&spectrum_of(&x), &[q], &[], 0.01, 0.4);
        assert!(r.log10_p < -3.0, "tone: {r:?}");
        assert!((r.at - f).abs() < 600.0 / n as f64, "{r:?}");
    }

    #[test]
    fn side_lines_are_masked_only_under_their_parent_and_present_lines_only_on_their_point() {
        // A line at q = 0.05 (amplitude 1) with a side line at q + r (r = 0.003) of amplitude
        // 0.1 (−20 dB: an amplitude modulation of index 0.2) and another at 2q + r of
        // amplitude 1.2 over a parent 2q of amplitude 1 (+1.6 dB: no modulation makes that);
        // white noise 1e-3. The first side line is a healthy line, the second is not.
        let n = 1 << 14;
        let (q, r) = (0.05, 0.003);
        let mut rng = Rng::new(9);
        let tone = |f: f64, i: usize| (2.0 * std::f64::consts::PI * f * i as f64).cos();
        let x: Vec<f64> = (0..n)
            .map(|i| {
                tone(q, i)
                    + 0.1 * tone(q + r, i)
                    + tone(2.0 * q, i)
                    + 1.2 * tone(2.0 * q + r, i)
                    + 1e-3 * rng.normal()
            })
            .collect();
        let s = spectrum_of(&x);
        let lines = healthy_lines(&Band::new(&s, 0.01, 0.2), &[q], &[r]);
        let has = |f: f64| lines.iter().any(|l| (l.at - f).abs() < 1e-9);
        assert!(has(q) && has(2.0 * q), "parents always");
        assert!(has(q + r), "a side line 20 dB under its parent is healthy");
        assert!(!has(2.0 * q + r), "a side line over its parent is not");
        // present_lines: a line exactly at 3·0.0213 is listed; one 0.5 bin off 5·0.0213, of
        // the same level, is not (its refined frequency is 0.5 bin from the point).
        let p = 0.0213;
        let half_bin = 0.5 / n as f64;
        let y: Vec<f64> = (0..n)
            .map(|i| tone(3.0 * p, i) + tone(5.0 * p + half_bin, i) + 1e-3 * rng.normal())
            .collect();
        let got = present_lines(&Band::new(&spectrum_of(&y), 0.01, 0.2), &[p]);
        let at: Vec<f64> = got.iter().map(|l| l.at / p).collect();
        assert_eq!(at.len(), 1, "{at:?}");
        assert!((at[0] - 3.0).abs() < 1e-9, "{at:?}");
    }
}
