//! Line evidence against a robust local noise floor, with significance: [`line_evidence`]
//! (one expected line, reusable for any spectral line family), [`fault_evidence`] (bearing
//! fault families, Fisher-combined, Bonferroni-flagged).

use serde::{Deserialize, Serialize};

use super::fault_bands::{FaultFamily, FaultKind};
use crate::gearbox::Kinematics;
use crate::spectral::peaks::{is_local_max, peak_at};
use crate::spectral::{find_peaks, Peak, Spectrum};

thread_local! {
    /// Reused buffer for the floor bins of [`line_evidence_peak`] (one allocation per thread
    /// instead of one per line).
    static FLOOR_SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The rotation frequencies (Hz, positive) of every shaft of `k`: the lines whose harmonics
/// [`fault_evidence`] masks.
pub fn shaft_rates(k: &Kinematics) -> Vec<f64> {
    k.shafts
        .iter()
        .map(|s| s.hz.abs())
        .filter(|f| *f > 0.0)
        .collect()
}
use crate::{Error, Result};

/// Parameters of [`line_evidence`] and [`fault_evidence`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `tolerance_rel` | 0.01 | search half-width as a fraction of the expected frequency (slip, speed error) | ≥ 0 |
/// | `tolerance_bins` | 1 | minimum search half-width, bins | ≥ 0 |
/// | `floor_bins` | 100 | bins each side of the search window for the median noise floor | ≥ 10 |
/// | `alpha` | 0.01 | family-wise significance level (Bonferroni over the families tested) | (0, 1) |
/// | `mask_rel` | 0.002 | half-width of the mask around each known (explained) line, fraction of its frequency; at least 2 bins | ≥ 0 |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EvidenceParams {
    /// Relative search half-width.
    pub tolerance_rel: f64,
    /// Minimum search half-width, bins.
    pub tolerance_bins: f64,
    /// Bins each side for the noise floor.
    pub floor_bins: usize,
    /// Family-wise significance level.
    pub alpha: f64,
    /// Relative half-width of the masks around known lines.
    pub mask_rel: f64,
}

impl Default for EvidenceParams {
    fn default() -> Self {
        EvidenceParams {
            tolerance_rel: 0.01,
            tolerance_bins: 1.0,
            floor_bins: 100,
            alpha: 0.01,
            mask_rel: 0.002,
        }
    }
}

impl EvidenceParams {
    fn validate(&self) -> Result<()> {
        let bad = |n: &str, r: String| Err(Error::invalid(n, r));
        if !(self.tolerance_rel.is_finite() && self.tolerance_rel >= 0.0) {
            return bad(
                "tolerance_rel",
                format!("must be ≥ 0, got {}", self.tolerance_rel),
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
        if !(self.mask_rel.is_finite() && self.mask_rel >= 0.0) {
            return bad("mask_rel", format!("must be ≥ 0, got {}", self.mask_rel));
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return bad("alpha", format!("must be in (0, 1), got {}", self.alpha));
        }
        Ok(())
    }
}

/// What an amplitude spectrum shows near one expected line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineEvidence {
    /// Label of the expected line.
    pub label: String,
    /// Expected frequency, Hz.
    pub expected_hz: f64,
    /// Frequency of the strongest bin in the search window (interpolated when it is a local
    /// maximum), Hz.
    pub found_hz: f64,
    /// Value of that bin (spectrum units, uncorrected).
    pub amplitude: f64,
    /// Median of the bins beside the search window (spectrum units).
    pub floor: f64,
    /// `amplitude / floor`.
    pub ratio: f64,
    /// Number of bins searched.
    pub bins: usize,
    /// Natural log of the p-value of the strongest bin of the window under the noise model.
    pub ln_p: f64,
}

/// ln P(|X|² > t·m²) for one bin X of Gaussian noise against m, the median of `n` floor
/// bins of the same noise: the exact small-sample null of [`line_evidence`].
///
/// ```text
/// |X|² = σ²E₀ and the floor powers σ²E_j, E ~ Exp(1) independent; m² = σ²M with M the k-th
/// smallest of n (k = ⌈n/2⌉ for odd n; n/2 for even n, whose median of two is ≥ it: the
/// p-value is then an upper bound). Rényi: M = Σ_{i=1..k} E'_i/(n − i + 1), so
/// P(E₀ > tM) = E[e^{−tM}] = Π_{c=n−k+1..n} c/(c + t)
///         = Γ(n + 1) Γ(n − k + 1 + t) / (Γ(n − k + 1) Γ(n + 1 + t))
/// ```
///
/// As n → ∞, M → ln 2 and the p-value → 2^{−t}, the large-floor form; for finite n it is
/// larger, as the floor's own noise makes a high ratio likelier (n = 18, t = 20: 3·10⁻⁴
/// against 2^{−20} = 10⁻⁶; n = 200: 2.5·10⁻⁶).
fn ln_p_over_median(t: f64, n: usize) -> f64 {
    use statrs::function::gamma::ln_gamma;
    if t <= 0.0 || n == 0 {
        return 0.0;
    }
    if t.is_infinite() {
        return f64::NEG_INFINITY;
    }
    let lo = n - n.div_ceil(2) + 1;
    if t > 1e8 {
        // Γ(lo + t)/Γ(n + 1 + t) would cancel to nothing in floating point: the k terms.
        return (lo..=n).map(|c| -(t / c as f64).ln_1p()).sum();
    }
    let (n, lo) = (n as f64, lo as f64);
    (ln_gamma(n + 1.0) - ln_gamma(lo) + ln_gamma(lo + t) - ln_gamma(n + 1.0 + t)).min(0.0)
}

/// Natural log of `1 − (1 − p)^n`, accurate for tiny `p`.
fn ln_max_of_n(ln_p1: f64, n: usize) -> f64 {
    let n = n.max(1) as f64;
    let p1 = ln_p1.exp();
    if n * p1 < 1e-8 {
        n.ln() + ln_p1
    } else {
        (-(n * (-p1).ln_1p()).exp_m1()).ln()
    }
}

/// The strongest bin of an amplitude spectrum within `±tol_hz` of `expected_hz`, against the
/// median of the `floor_bins` bins each side of the window (DC excluded), with its p-value
/// under Gaussian noise.
///
/// ```text
/// window W = bins with |f − f_e| ≤ tol;     A = max_W |X|,  m = median(bins beside W)
/// noise model: a bin of Gaussian noise has |X|² ~ σ²·χ²₂/2, so P(|X| > a) = e^{−a²/σ²}
///              and median |X| = σ√ln2; with m the median of n floor bins of that noise
/// p₁ = P(|X|² > A²·m²/m²) = Π_{c=n−k+1..n} c/(c + (A/m)²)   (k = ⌈n/2⌉; → 2^{−(A/m)²})
/// p = 1 − (1 − p₁)^{#W}   (strongest of #W bins, Šidák)
/// ```
///
/// p₁ is exact for a floor of n independent bins (Rényi's representation of their median
/// as a sum of exponentials): the floor's own noise makes a high ratio likelier than the
/// large-floor limit 2^{−(A/m)²} says, a factor 300 at n = 18 and (A/m)² = 20.
///
/// When the strongest window bin is not a local maximum but the flank of a stronger line
/// outside the window (its uphill neighbours lead out of the window), that line's leakage is
/// not evidence here: A is then the strongest local maximum inside the window, and with
/// none, `ln_p` = 0 (p = 1; `amplitude` and `ratio` still describe the flank bin).
///
/// Window bins are treated as independent (conservative for a windowed spectrum, whose
/// neighbouring bins are correlated); the floor is the median of as many bins on each side
/// of the window (up to `floor_bins`), so that a sloping floor biases it neither way. Bins with `mask[k]` true (lines explained by something else, see [`line_mask`])
/// are left out of both the window and the floor. `None` when the window lies outside the
/// spectrum, is wholly masked, or fewer than 10 floor bins exist.
/// For any amplitude spectrum ([`crate::spectral::SpectrumKind::AmplitudePeak`] or `Rms`)
/// of a single segment.
///
/// # Example
/// ```
/// use gearscope::envelope::line_evidence;
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// use gearscope::random::Rng;
/// use std::f64::consts::PI;
/// let fs = 1000.0;
/// let mut rng = Rng::new(1);
/// let x: Vec<f64> = (0..10_000)
///     .map(|i| (2.0 * PI * 100.0 * i as f64 / fs).sin() * 0.2 + rng.normal())
///     .collect();
/// let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let e = line_evidence(&s, "tone", 100.0, 0.5, 100, None).unwrap();
/// assert!((e.found_hz - 100.0).abs() < 0.1);
/// assert!(e.ln_p < (1e-6f64).ln()); // clearly significant
/// ```
pub fn line_evidence(
    spectrum: &Spectrum,
    label: &str,
    expected_hz: f64,
    tol_hz: f64,
    floor_bins: usize,
    mask: Option<&[bool]>,
) -> Option<LineEvidence> {
    line_evidence_peak(spectrum, label, expected_hz, tol_hz, floor_bins, mask).map(|(e, _)| e)
}

/// [`line_evidence`] and the refined [`Peak`] of its strongest bin when that bin is a local
/// maximum (the peak behind `found_hz`), so callers need not refit it.
pub(crate) fn line_evidence_peak(
    spectrum: &Spectrum,
    label: &str,
    expected_hz: f64,
    tol_hz: f64,
    floor_bins: usize,
    mask: Option<&[bool]>,
) -> Option<(LineEvidence, Option<Peak>)> {
    let free = |k: usize| mask.is_none_or(|m| !m.get(k).copied().unwrap_or(false));
    let len = spectrum.len();
    if len < 3 || !(expected_hz.is_finite() && tol_hz >= 0.0) {
        return None;
    }
    // A line outside the spectrum's range (e.g. above fs/2) has no evidence, rather than the
    // evidence of the edge bin nearest to it.
    let (f_first, f_last) = (spectrum.frequencies[0], spectrum.frequencies[len - 1]);
    if expected_hz - tol_hz > f_last || expected_hz + tol_hz < f_first {
        return None;
    }
    let (a, b) = spectrum.band_indices(expected_hz - tol_hz, expected_hz + tol_hz);
    let (a, b) = if a == b {
        let k = spectrum.nearest_bin(expected_hz)?;
        (k, k + 1)
    } else {
        (a, b)
    };
    if a == 0 && b <= 1 || a >= len {
        return None;
    }
    let a = a.max(1);
    // As many floor bins on each side (up to `floor_bins`): a floor that slopes — the
    // envelope spectrum of band-limited noise falls from DC to the band's width, in a 100 Hz
    // band of a 1 s record over the 100 bins beside a 10 Hz line — then biases the median
    // neither way. Measured with one-sided floors: 13 of 24 simulated healthy 1 s xiao2020
    // records (tach, 0–30 dB) had a cage-frequency finding at 10 Hz, the floor beside the
    // 1-bin search window taken from bins 1–9 and 11–111 (its median 0.10 against 0.27 beside
    // the line, numpy).
    let w = floor_bins.min(a - 1).min(len - b.min(len));
    let (lo, hi) = (a - w, b + w);
    let median = FLOOR_SCRATCH.with_borrow_mut(|floor| {
        floor.clear();
        match mask {
            None => {
                floor.extend_from_slice(&spectrum.values[lo..a]);
                floor.extend_from_slice(&spectrum.values[b.min(hi)..hi]);
            }
            Some(_) => floor.extend(
                (lo..a)
                    .chain(b..hi)
                    .filter(|&k| free(k))
                    .map(|k| spectrum.values[k]),
            ),
        }
        if floor.len() < 10 {
            return None;
        }
        // Median by selection (O(m)): the upper middle element, and for even m the largest
        // of the lower half.
        let m = floor.len();
        let (lower, &mut upper, _) = floor.select_nth_unstable_by(m / 2, |x, y| x.total_cmp(y));
        let median = if m % 2 == 1 {
            upper
        } else {
            let below = lower.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            0.5 * (below + upper)
        };
        Some((median, m))
    })?;
    let (median, n_floor) = median;
    let searched = (a..b).filter(|&k| free(k)).count();
    if searched == 0 {
        return None;
    }
    let strongest = |local_only: bool| {
        (a..b)
            .filter(|&k| free(k) && (!local_only || is_local_max(spectrum, k)))
            .fold((a, f64::NEG_INFINITY), |best, k| {
                let v = spectrum.values[k];
                if v > best.1 {
                    (k, v)
                } else {
                    best
                }
            })
    };
    let (mut kmax, mut amp) = strongest(false);
    // The flank of a line outside the window is that line's leakage, not evidence here: when
    // the strongest bin rises towards a window edge and on past it, the evidence is the
    // strongest local maximum inside the window, or none (p = 1). (Measured: a 1.15 s
    // xiao2020 record put a cage-frequency finding at 13.21 Hz for 12.33 Hz expected, on
    // the flank of the fs − 2fc gear line at 13.44 Hz.)
    let mut flank_only = false;
    if !is_local_max(spectrum, kmax) && uphill_leaves(spectrum, kmax, a, b) {
        let (k, v) = strongest(true);
        if v.is_finite() {
            (kmax, amp) = (k, v);
        } else {
            flank_only = true;
        }
    }
    // The strongest local maximum of the band (find_peaks) is the strongest bin when that bin
    // is a local maximum, and otherwise another bin. Without a mask the strongest bin is
    // `kmax`, so the test is direct; with one, a masked bin may be stronger: ask find_peaks.
    let peak = match mask {
        None => is_local_max(spectrum, kmax).then(|| peak_at(spectrum, kmax)),
        Some(_) => find_peaks(
            spectrum,
            1,
            Some((spectrum.frequencies[a], spectrum.frequencies[b - 1])),
        )
        .first()
        .filter(|p| p.bin == kmax)
        .copied(),
    };
    let found_hz = peak.map_or(spectrum.frequencies[kmax], |p| p.frequency);
    // A zero floor: a line over it is infinitely strong, but nothing over nothing (an
    // all-zero band) is no line at all.
    let ratio = if median > 0.0 {
        amp / median
    } else if amp > 0.0 {
        f64::INFINITY
    } else {
        0.0
    };
    let ln_p1 = ln_p_over_median(ratio * ratio, n_floor);
    let e = LineEvidence {
        label: label.to_string(),
        expected_hz,
        found_hz,
        amplitude: amp,
        floor: median,
        ratio,
        bins: searched,
        ln_p: if flank_only {
            0.0
        } else {
            ln_max_of_n(ln_p1, searched).min(0.0)
        },
    };
    Some((e, peak))
}

/// Whether the uphill walk from bin `k` (to the larger neighbour while one is larger) leaves
/// the window `[a, b)`.
fn uphill_leaves(spectrum: &Spectrum, mut k: usize, a: usize, b: usize) -> bool {
    let v = &spectrum.values;
    let n = v.len();
    loop {
        let left = if k > 0 { v[k - 1] } else { f64::NEG_INFINITY };
        let right = if k + 1 < n {
            v[k + 1]
        } else {
            f64::NEG_INFINITY
        };
        let next = if left > v[k] && left >= right {
            k - 1
        } else if right > v[k] {
            k + 1
        } else {
            return false;
        };
        if next < a || next >= b {
            return true;
        }
        k = next;
    }
}

/// A per-bin mask of `spectrum` around known lines (and their harmonics up to the end of the
/// spectrum): bins within `±max(2·Δf, rel·h·f)` of `h·f`, `h = 1, 2, …`.
///
/// Used by [`fault_evidence`] to set aside the shaft-rate harmonics that every rotating
/// machine's envelope spectrum shows (unbalance, misalignment, run-out modulate the noise),
/// so that a fault line coinciding with one (e.g. 2·(2·BSF) − FTF ≈ 9·f_r on the 6205) does
/// not count as fault evidence. The 2-bin floor is the Hann main-lobe half-width.
///
/// ```
/// use gearscope::envelope::line_mask;
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// let s = amplitude_spectrum(&vec![0.0; 1000], 1000.0, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let m = line_mask(&s, &[100.0], 0.0);
/// assert!(m[98] && m[100] && m[102] && m[200] && m[300] && !m[97] && !m[150]);
/// ```
pub fn line_mask(spectrum: &Spectrum, lines_hz: &[f64], rel: f64) -> Vec<bool> {
    let mut mask = vec![false; spectrum.len()];
    let fmax = spectrum.frequencies.last().copied().unwrap_or(0.0);
    for &f in lines_hz {
        if !(f.is_finite() && f > 0.0) {
            continue;
        }
        if f < 4.0 * spectrum.resolution {
            // Consecutive harmonics' windows (each ≥ ±2 bins) overlap: their union is every
            // bin from the first window on (a 10⁻³⁰² Hz line looped 10³⁰⁵ times before).
            let w = (2.0 * spectrum.resolution).max(rel * f);
            let (a, _) = spectrum.band_indices(f - w, f + w);
            mask[a..].iter_mut().for_each(|m| *m = true);
            continue;
        }
        let mut h = 1.0;
        while h * f <= fmax + 2.0 * spectrum.resolution {
            let c = h * f;
            let w = (2.0 * spectrum.resolution).max(rel * c);
            let (a, b) = spectrum.band_indices(c - w, c + w);
            mask[a..b].iter_mut().for_each(|m| *m = true);
            h += 1.0;
        }
    }
    mask
}

/// The order of [`fault_evidence`]'s output: flagged families first, greater score first
/// among them; then the others, greater evidence first (then greater score).
///
/// Significance decides what is flagged; among flagged families the strength of their lines
/// says which fault it is. A strong defect's harmonics flag the families that share them
/// (3·BPFO = 322.1 Hz lies within 1 % of 2·BPFI = 324.4 Hz), and once several families lie
/// far beyond any noise their p-values only count their lines: against the exact null of a
/// floor of n bins ([`line_evidence`]) a line's −ln p grows as (n/2)·ln(ratio²), not as
/// ratio². Measured on CWRU OR007@6 (outer race): BPFO score 1710 and BPFI 409, both
/// p < 10⁻³⁰⁰, BPFI's more lines (its shaft-rate sidebands) giving it the greater evidence.
pub(crate) fn strongest_first(a: &FaultEvidence, b: &FaultEvidence) -> std::cmp::Ordering {
    b.flagged.cmp(&a.flagged).then_with(|| {
        if a.flagged {
            b.score.total_cmp(&a.score)
        } else {
            b.evidence
                .total_cmp(&a.evidence)
                .then(b.score.total_cmp(&a.score))
        }
    })
}

/// Natural log of the survival function of χ² with `2L` degrees of freedom at `x`:
///
/// ```text
/// P(χ²_{2L} > x) = e^{−x/2} Σ_{i<L} (x/2)^i / i!
/// ```
pub(crate) fn ln_chi2_sf_even(x: f64, l: usize) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let h = x / 2.0;
    let terms: Vec<f64> = (0..l)
        .scan(0.0, |lf, i| {
            if i > 0 {
                *lf += (i as f64).ln();
            }
            Some(i as f64 * h.ln() - *lf)
        })
        .collect();
    let mx = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    -h + mx + terms.iter().map(|t| (t - mx).exp()).sum::<f64>().ln()
}

/// The evidence for one bearing fault.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultEvidence {
    /// Bearing label.
    pub bearing: String,
    /// Fault kind.
    pub kind: FaultKind,
    /// Expected fundamental (BPFO, BPFI, 2·BSF, FTF), Hz.
    pub expected_hz: f64,
    /// Found frequency of the first harmonic, Hz (`None` if outside the spectrum).
    pub found_hz: Option<f64>,
    /// Score: Σ over the harmonics (not the sidebands) of `amplitude / floor`.
    pub score: f64,
    /// Family p-value (Fisher's combination of the line p-values).
    pub p_value: f64,
    /// `−log₁₀ p` (finite even when `p` underflows); the ranking key of families not
    /// flagged ([`fault_evidence`]).
    pub evidence: f64,
    /// `p_value < alpha / families tested` (Bonferroni).
    pub flagged: bool,
    /// Every line searched.
    pub lines: Vec<LineEvidence>,
}

/// Scores every fault family against an envelope amplitude spectrum; flagged families first,
/// strongest first (the order below).
/// `known_hz` are lines explained otherwise — pass the shaft rates (see
/// [`shaft_rates`]); their harmonics are masked ([`line_mask`]).
///
/// ```text
/// per line j:    line_evidence within ±max(tolerance_bins·Δf, tolerance_rel·f_j)  → r_j, p_j
/// score          = Σ_{harmonics} r_j
/// Fisher:        X = −2 Σ_j ln p_j ~ χ²_{2L} under H0 (L lines, independent p_j)
///                p_family = P(χ²_{2L} > X) = e^{−X/2} Σ_{i<L} (X/2)^i / i!
/// flagged        p_family < alpha / M,   M = families with at least one line in the spectrum
/// order          flagged first, by score descending; then by p_family ascending
/// ```
///
/// One rule for every recording: the noise model (χ²₂ bins, median floor) and `alpha` are
/// fixed in advance; nothing is tuned per file. Lines outside the spectrum are skipped.
///
/// Physical basis (Randall & Antoni 2011, §2): an outer-race defect is fixed in the load
/// zone, so its impacts have constant strength and give pure BPFO harmonics; an inner-race
/// defect rotates with the shaft through the load zone, so its impact train is modulated at
/// the shaft rate (BPFI ± k·f_r sidebands); a ball defect strikes both races (2·BSF) and is
/// carried through the load zone at the cage rate (± FTF sidebands) — it is often weak, as
/// the ball also rolls the defect in and out of contact.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the offending field of `params`.
///
/// # Example
/// ```
/// use gearscope::envelope::{
///     bearing_fault_families, fault_evidence, shaft_rates, EvidenceParams, FaultKind,
/// };
/// use gearscope::gearbox::{preset, Kinematics};
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// use gearscope::random::Rng;
/// use std::f64::consts::PI;
/// let k = Kinematics::compute(&preset("6205").unwrap(), 1797.0 / 60.0).unwrap();
/// let fams = bearing_fault_families(&k);
/// let bpfo = k.bearings[0].frequencies.bpfo;
/// // An envelope with BPFO harmonics in noise.
/// let (fs, mut rng) = (2000.0, Rng::new(3));
/// let e: Vec<f64> = (0..20_000)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (1..=3).map(|h| (2.0 * PI * h as f64 * bpfo * t).cos() * 0.3).sum::<f64>()
///             + rng.normal()
///     })
///     .collect();
/// let s = amplitude_spectrum(&e, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
/// let ev = fault_evidence(&s, &fams, &shaft_rates(&k), &EvidenceParams::default()).unwrap();
/// assert_eq!(ev[0].kind, FaultKind::Bpfo);
/// assert!(ev[0].flagged);
/// // Families sharing a line may be flagged too (3·BPFO = 322.1 Hz lies within 1 % of
/// // 2·BPFI = 324.4 Hz); the ranking puts the true one first.
/// assert!(ev[0].evidence > 2.0 * ev[1].evidence);
/// ```
pub fn fault_evidence(
    spectrum: &Spectrum,
    families: &[FaultFamily],
    known_hz: &[f64],
    params: &EvidenceParams,
) -> Result<Vec<FaultEvidence>> {
    let mask = line_mask(spectrum, known_hz, params.mask_rel);
    fault_evidence_masked(spectrum, families, &mask, params)
}

/// [`fault_evidence`] with the explained bins given as a per-bin `mask` (true: left out of
/// every search window and floor) instead of known lines; `fault_evidence` is this with
/// [`line_mask`] of its `known_hz`. For masks that are not harmonic series (e.g. the
/// envelope lattice of a faulty gear, [`crate::diagnose::GearEnvelopeLattice`]).
///
/// # Errors
/// [`Error::InvalidParameter`] naming the offending field of `params`, or `mask` when its
/// length is not the spectrum's.
pub fn fault_evidence_masked(
    spectrum: &Spectrum,
    families: &[FaultFamily],
    mask: &[bool],
    params: &EvidenceParams,
) -> Result<Vec<FaultEvidence>> {
    params.validate()?;
    if mask.len() != spectrum.len() {
        return Err(Error::invalid(
            "mask",
            format!("has {} bins, the spectrum {}", mask.len(), spectrum.len()),
        ));
    }
    let mut out: Vec<FaultEvidence> = Vec::new();
    for fam in families {
        let mut lines = Vec::new();
        let mut found_hz = None;
        for l in &fam.lines {
            let tol =
                (params.tolerance_bins * spectrum.resolution).max(params.tolerance_rel * l.hz);
            if let Some(e) =
                line_evidence(spectrum, &l.label, l.hz, tol, params.floor_bins, Some(mask))
            {
                if l.harmonic == 1 && l.sideband == 0 {
                    found_hz = Some(e.found_hz);
                }
                lines.push((l.sideband, e));
            }
        }
        if lines.is_empty() {
            continue;
        }
        let score = lines
            .iter()
            .filter(|(s, _)| *s == 0)
            .map(|(_, e)| e.ratio)
            .sum();
        let x = -2.0 * lines.iter().map(|(_, e)| e.ln_p).sum::<f64>();
        let ln_p = ln_chi2_sf_even(x, lines.len()).min(0.0);
        out.push(FaultEvidence {
            bearing: fam.bearing.clone(),
            kind: fam.kind,
            expected_hz: fam.fundamental_hz,
            found_hz,
            score,
            p_value: ln_p.exp(),
            evidence: -ln_p / std::f64::consts::LN_10,
            flagged: false,
            lines: lines.into_iter().map(|(_, e)| e).collect(),
        });
    }
    let m = out.len().max(1) as f64;
    let ln_threshold = (params.alpha / m).ln();
    for f in &mut out {
        f.flagged = -f.evidence * std::f64::consts::LN_10 < ln_threshold;
    }
    out.sort_by(strongest_first);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::distribution::{ChiSquared, ContinuousCDF};

    #[test]
    fn nothing_over_a_zero_floor_is_no_line() {
        // An all-zero record: line and floor are both 0, which is no evidence (p = 1); a
        // single nonzero bin over a zero floor is infinitely strong.
        let spectrum = |x: &[f64]| {
            crate::spectral::amplitude_spectrum(
                x,
                1000.0,
                crate::spectral::Window::Rectangular,
                crate::spectral::AmplitudeScaling::Peak,
            )
            .unwrap()
        };
        let zero = spectrum(&[0.0; 1000]);
        let e = line_evidence(&zero, "none", 100.0, 1.0, 100, None).unwrap();
        assert_eq!((e.ratio, e.ln_p), (0.0, 0.0), "{e:?}");
        // 100 Hz exactly on a bin of a 1000-sample rectangular record: every other bin is 0
        // to rounding, so compare with the floor being (near) zero rather than exactly. Its
        // p-value is finite: against a floor of n = 200 bins the exact null is
        // Π_{c=101..200} c/(c + t), with t = ratio² ≈ 3.5·10³⁰ each factor ≈ e^−64.
        let tone: Vec<f64> = (0..1000)
            .map(|i| (2.0 * std::f64::consts::PI * 100.0 * i as f64 / 1000.0).cos())
            .collect();
        let e = line_evidence(&spectrum(&tone), "tone", 100.0, 1.0, 100, None).unwrap();
        assert!(e.ratio > 1e10 && e.ln_p < -5000.0, "{e:?}");
    }

    /// Under the null the p-value is uniform, also on a sloping floor: the envelope spectrum
    /// of white noise band-passed to 4000–4100 Hz (1 s at 25.6 kHz, 1 Hz bins) falls from DC
    /// to the band's 100 Hz width, and the 10 Hz line's one-sided floor (bins 1–9 and
    /// 12–111) put its median at about a third of the level beside the line. Over 300 noise
    /// seeds, p < 0.01 must come about 3 times (binomial: ≤ 9 with probability > 0.999).
    /// Measured: 95 times with the one-sided floor; 8 with the two-sided floor and the
    /// large-floor p-value 2^{−(A/m)²} (its 18 bins' own noise ignored); 1 with both fixes.
    /// The closed form against the product Π c/(c + t) summed term by term, and the
    /// large-floor limit 2^{−t}.
    #[test]
    fn small_floor_p_value_is_the_renyi_product() {
        for n in [10usize, 11, 18, 19, 200, 201] {
            let k = n.div_ceil(2);
            for t in [0.5, 3.0, 20.0, 400.0, 1e7, 1e12, 1e30] {
                let brute: f64 = (n - k + 1..=n).map(|c| -(t / c as f64).ln_1p()).sum();
                let got = ln_p_over_median(t, n);
                assert!((got - brute).abs() < 1e-9 * brute.abs().max(1.0), "{n} {t}");
            }
        }
        let t = 20.0;
        let limit = -t * std::f64::consts::LN_2;
        assert!((ln_p_over_median(t, 1_000_001) - limit).abs() < 1e-3 * limit.abs());
        assert_eq!(ln_p_over_median(0.0, 18), 0.0);
    }

    #[test]
    fn p_values_are_uniform_on_the_sloping_floor_of_a_narrow_band_envelope() {
        use crate::envelope::{envelope_spectrum_with, EnvelopeParams};
        let fs = 25_600.0;
        let params = EnvelopeParams {
            band: Some((4000.0, 4100.0)),
            ..EnvelopeParams::default()
        };
        let mut planner = crate::spectral::Planner::new();
        let mut hits = 0;
        for seed in 0..300 {
            let mut rng = crate::random::Rng::new(seed);
            let x: Vec<f64> = (0..25_600).map(|_| rng.normal()).collect();
            let s = envelope_spectrum_with(&mut planner, &x, fs, &params).unwrap();
            let e = line_evidence(&s, "cage", 10.0, 1.0, 100, None).unwrap();
            hits += usize::from(e.ln_p < 0.01f64.ln());
        }
        assert!(hits <= 9, "{hits} of 300 below p = 0.01");
    }

    #[test]
    fn a_line_beyond_the_spectrum_has_no_evidence() {
        // fs = 1000 Hz: the spectrum ends at 500 Hz; a 900 Hz line is not in it at all.
        let x: Vec<f64> = (0..4096)
            .map(|i| (2.0 * std::f64::consts::PI * 100.0 * i as f64 / 1000.0).sin())
            .collect();
        let s = crate::spectral::amplitude_spectrum(
            &x,
            1000.0,
            crate::spectral::Window::Hann,
            crate::spectral::AmplitudeScaling::Peak,
        )
        .unwrap();
        assert!(line_evidence(&s, "beyond", 900.0, 5.0, 100, None).is_none());
        assert!(line_evidence(&s, "tone", 100.0, 1.0, 100, None).is_some());
    }

    #[test]
    fn chi2_survival_matches_statrs() {
        // Independent oracle: statrs' regularised incomplete gamma.
        for l in [1usize, 2, 3, 5, 15] {
            let d = ChiSquared::new(2.0 * l as f64).unwrap();
            for x in [0.1, 1.0, 5.0, 20.0, 60.0] {
                let want = d.sf(x);
                let got = ln_chi2_sf_even(x, l).exp();
                assert!(
                    (got - want).abs() <= 1e-10 * want.max(1e-300),
                    "L={l} x={x}"
                );
            }
        }
        // Far tail, where sf underflows in double: compare logs with the leading term.
        let got = ln_chi2_sf_even(4000.0, 3);
        let want = -2000.0 + (2000f64.powi(2) / 2.0 + 2000.0 + 1.0).ln();
        assert!((got - want).abs() < 1e-9);
    }

    #[test]
    fn max_of_n_is_sidak() {
        let p: f64 = 0.01;
        let got = ln_max_of_n(p.ln(), 5).exp();
        assert!((got - (1.0 - 0.99f64.powi(5))).abs() < 1e-15);
        let tiny: f64 = 1e-30;
        assert!((ln_max_of_n(tiny.ln(), 7) - (7e-30f64).ln()).abs() < 1e-9);
    }
}
