//! Lines on a member's fault lattice, tested against the off-lattice floor beside them.
//!
//! ## Physical basis
//! A local fault on a tooth (crack, broken tooth) changes the mesh once per averaging period
//! of its member, so it adds lines at every multiple a·P of that member's rate P — a comb
//! that reaches as high as the impacts excite the structure, strongest near the mesh
//! harmonics and resonances (McFadden & Smith 1985; DIGEST §1). For a sun or planet of a
//! planetary stage the fault travels with the carrier, and a sensor fixed on the ring sees it
//! through a transfer path that turns with the carrier (planet-pass window): each comb line
//! is split into a·P + b·fc. Measured on the simulator (noise-free cracked minus healthy
//! twin; 6 sun and planet cracks of `validate --seed 1`): 73–99.5 % of the fault's power lies
//! within ±1.5 bins of a·P ± fc, 94–100 % within |b| ≤ 2, 0.1–3 % at b = 0 — the lumped
//! model's ring translates, so its acceleration along a fixed axis carries each mesh force
//! through cos(θc + φ), which is b = ±1 (the rest comes from the window of planets turning
//! past the sensor direction). A ring fixed in the housing has P = fc: its fault lines are
//! multiples of fc like every healthy line, and are tested apart, away from the healthy
//! sidebands ([`super::ring_lattice`]).
//!
//! The earlier form of this feature tested k·f_fault ± j·fc for k ≤ 8 only, i.e. the lowest
//! few hundred hertz, where the measured crack signatures carry ≤ 1 % of their power.
//!
//! ## Statistic
//! In a Hann amplitude spectrum A with resolution Δ (orders):
//! 1. Candidate lines a·P + b·f_mod, a = 1, 2, …, b = −2…2 (b = 0 only without modulation),
//!    between `lo` and `hi`; each is the 3 bins nearest to it. A candidate is dropped when one
//!    of its bins is masked (the healthy lattice and its leakage,
//!    [`super::nonsync::mask_of`]) or overlaps an earlier candidate's bins.
//! 2. The **floor** bins are those neither masked nor within any candidate's bins: fault
//!    energy on the lattice is compared with what lies beside it, so a raised floor — the
//!    broadband response of a worn mesh that rattles — raises both and is not evidence.
//! 3. Per candidate, X = max over its 3 bins of A² / (median(A²)/ln 2), the median over the
//!    64 floor bins nearest to it. Under locally white Gaussian noise A² is exponential:
//!    P(max > x) = 1 − (1 − e^(−x))³ (conservative for correlated Hann bins). The line counts
//!    only if that bin is a local maximum whose refined frequency (window-kernel fit) is
//!    within max(0.15, 1.5/√X) bins of the lattice point; otherwise p = 1. Healthy simulated
//!    sets near parametric instability carry quasi-periodic lines at l·fm ± f_n (measured:
//!    a random 28/26/80 set at 0.6 × nominal load has lines at 4·fm + 51.8 Hz, 37 dB under
//!    the mesh line, steady after a 1.5 s warm-up) whose offset from the lattice is
//!    arbitrary; on a lattice 3–5 bins apart, one in two such lines falls inside some
//!    candidate's 3 bins, but rarely within its refined precision.
//! 4. Two combinations over the K candidates, Bonferroni over both (p = 2·min):
//!    * Fisher's, −2 Σ ln pᵢ ~ χ²(2K) (R. A. Fisher, Statistical Methods for Research
//!      Workers, 1925, §21.1), for many weak lines, each line's −ln pᵢ capped at that of
//!      X = [`STRONG_X`];
//!    * for the strong lines (a local maximum with X ≥ [`STRONG_X`] in a candidate's
//!      window), the **precision count**: a line of another origin falls anywhere in the
//!      3-bin window, so it lands within ±tol of the lattice point with probability
//!      q = 2·tol/3 bins; with k of the n strong lines on their points,
//!      p = P(S ≥ k), S the Poisson-binomial count of the n trials with those q.
//!
//!    Why not the strongest line alone (Šidák over the K candidates, the earlier form): a
//!    record with many strong lines of other origin — a healthy planetary set that loses
//!    contact and responds quasi-periodically, another machine's shafts — puts a few of them
//!    on lattice points to their precision by chance, and one such line, 30 dB over the
//!    floor, has p ≈ 10⁻¹⁰⁰⁰ by the noise model. Measured: 150 random strong lines in white
//!    noise were a lattice "finding" (p 10⁻⁴⁵…10⁻⁹²) in 11 of 20 draws; a healthy helicopter
//!    record at 35 dB had its sun lattice at p 10⁻⁴⁹. A fault's comb puts its strong lines
//!    on the points: ten of them give p = 10⁻¹⁰ by the count. Both tails are computed in
//!    logarithms.
//!
//! The null distribution is fixed by the noise model: with white noise alone the test is at
//! or under its level (tested below), with no calibration needed.

use crate::spectral::peaks::{is_local_max, peak_at};
use crate::spectral::Spectrum;

/// Bins either side of a candidate's nearest bin.
const HALF: usize = 1;
/// Floor bins per candidate.
const FLOOR_BINS: usize = 64;
/// Largest |b| of the carrier modulation.
pub(super) const MAX_B: i64 = 2;
/// Line strength X = A²/mean floor power from which a line is judged by its precision on
/// the lattice rather than by its height (module docs, step 4): with ≤ 10⁴ candidates, white
/// noise puts such a peak in some window with probability ≤ 10⁴ · 3e^−12 ≈ 0.2.
pub const STRONG_X: f64 = 12.0;

/// Result of [`fault_lattice`].
#[derive(Debug, Clone, PartialEq)]
pub struct FaultLattice {
    /// log₁₀ of the combined p-value (0 when nothing could be tested).
    pub log10_p: f64,
    /// Candidate lines tested.
    pub lines: usize,
    /// Frequency of the strongest line (spectrum unit), NaN when none.
    pub strongest_at: f64,
    /// The lines found on the lattice, each significant on its own (p < 10⁻³ before any
    /// multiplicity correction): `(frequency, level over the floor in dB)`. They are the
    /// member's fault lines, so the non-synchronous excess does not count them again
    /// ([`super::nonsync_excess`] is the power *off* every lattice that explains it).
    pub found: Vec<(f64, f64)>,
    /// The regular sidebands' lattice points, not tested ([`Lattice::teeth`]): the member's
    /// own lines, which the non-synchronous excess does not count either.
    pub regular: Vec<f64>,
}

impl FaultLattice {
    /// Nothing tested.
    pub const NONE: FaultLattice = FaultLattice {
        log10_p: 0.0,
        lines: 0,
        strongest_at: f64::NAN,
        found: Vec::new(),
        regular: Vec::new(),
    };
}

/// Where a member's fault lines are, in the spectrum's frequency unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// The member's rate P (its averaging period's rate).
    pub base: f64,
    /// The carrier rate fc that splits each line into a·P + b·fc (a sun or planet), or none.
    pub modulation: Option<f64>,
    /// A rate whose multiples' nearest bins are kept out of the floor: the notches a
    /// synchronous residual leaves at the rate it removed (`None` on a plain spectrum).
    pub notch: Option<f64>,
    /// The member's teeth Z, when its mesh harmonics are multiples Z·P of its rate: lines
    /// a·P + b·fc with a within [`REGULAR_ORDER`] of a multiple of Z are the mesh's first-
    /// and second-order sidebands, which eccentricity and misalignment raise (module docs),
    /// so they are not tested (nor counted in the floor); `None` tests every a.
    pub teeth: Option<u32>,
    /// How many sideband orders about each mesh harmonic count as regular:
    /// [`REGULAR_ORDER`], or [`NARROW_REGULAR_ORDER`] for a member whose sideband family is
    /// narrow (a run-out or misalignment; see that constant). Used only with `teeth`; a
    /// member with too few teeth for it (Z ≤ 2·order) falls back to [`REGULAR_ORDER`].
    pub regular_order: u32,
}

/// Sideband orders about each mesh harmonic, in the member's rate, that belong to its
/// regular meshing (Stewart 1977: the regular signal is the mesh harmonics and their first
/// sidebands) and to a misaligned shaft: an eccentric member modulates its meshes once per
/// turn (1×), a tilted one through the face-load factor's |cos| (2×), and DIGEST §3 reports
/// "strong 1× and 2× components" for a shaft offset. A local fault spreads its lines over
/// every order.
pub const REGULAR_ORDER: u32 = 2;

/// Sideband orders about each mesh harmonic that count as regular for a member whose
/// sideband family is narrow: orders 1–2 carry ≥ [`super::decide::DOMINANCE`] × the power
/// per line of orders 3–6 and stand out of the noise (p < [`super::decide::ALPHA`] on the
/// family's own noise null). Such a family is a smooth once- or twice-per-turn modulation
/// (run-out, eccentricity, misalignment: a narrow group of low orders), whose own harmonics
/// are its orders 3–6; a local fault's family is wide and flat over every order (Randall
/// 1982), so it still shows beyond them. Measured before this reach: a synthetic healthy
/// 25/67 pair with 5 %, 1 % and 0.5 % amplitude modulation at 1×, 2× and 3× the pinion's
/// rate, 20 dB, 20 s, had its pinion's fault lines flagged (p 5e-4) from the 3rd-order
/// sidebands.
pub const NARROW_REGULAR_ORDER: u32 = 6;

/// Whether a·P is within `order` (else, for too few teeth, [`REGULAR_ORDER`]) of a multiple
/// of `teeth`·P (a mesh harmonic).
fn regular(a: u64, teeth: Option<u32>, order: u32) -> bool {
    teeth.is_some_and(|z| {
        let order = if z > 2 * order { order } else { REGULAR_ORDER };
        let r = a % u64::from(z);
        z > 2 * order && r.min(u64::from(z) - r) <= u64::from(order)
    })
}

/// The fault-lattice test of `spectrum` for `lattice`, between `lo` and `hi`, off the bins
/// `masked` (from `nonsync::mask_of`, crate-private); see the module docs.
///
/// Returns [`FaultLattice::NONE`] for a non-positive base rate, a mask of the wrong length,
/// or when no candidate line has a floor.
///
/// ```
/// use gearscope::diagnose::{fault_lattice, Lattice, REGULAR_ORDER};
/// use gearscope::random::Rng;
/// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
/// // White noise (σ = 1) and six lines a·P ± fc (a = 10, 11, 12) of amplitude 0.25: each
/// // ≈ 30 dB over one bin of the noise for 16 384 samples and on its lattice point to its
/// // precision (chance 0.1 each), so the lattice is found with p ≤ 2·0.1⁶ (count test); the
/// // noise alone is not (p > 0.01 for this seed).
/// let (p, fc, n) = (0.0213, 0.0061, 1 << 14);
/// let mut rng = Rng::new(5);
/// let noise: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
/// let lines = |i: usize| -> f64 {
///     (10..13)
///         .flat_map(|a| [a as f64 * p + fc, a as f64 * p - fc])
///         .map(|f| 0.25 * (std::f64::consts::TAU * f * i as f64).cos())
///         .sum()
/// };
/// let x: Vec<f64> = noise.iter().enumerate().map(|(i, v)| v + lines(i)).collect();
/// let lat = Lattice {
///     base: p,
///     modulation: Some(fc),
///     notch: None,
///     teeth: None,
///     regular_order: REGULAR_ORDER,
/// };
/// for (sig, found) in [(&x, true), (&noise, false)] {
///     let s = amplitude_spectrum(sig, 1.0, Window::Hann, AmplitudeScaling::Peak).unwrap();
///     let r = fault_lattice(&s, &vec![false; s.len()], &lat, 0.01, 0.45);
///     assert_eq!(r.log10_p < -5.5, found, "{r:?}");
///     assert!(found || r.log10_p > -2.0, "{r:?}");
/// }
/// ```
pub fn fault_lattice(
    spectrum: &Spectrum,
    masked: &[bool],
    lattice: &Lattice,
    lo: f64,
    hi: f64,
) -> FaultLattice {
    let (base, modulation) = (lattice.base, lattice.modulation);
    use statrs::distribution::Gamma;
    let n = spectrum.len();
    let res = spectrum.resolution;
    if n < 8
        || masked.len() != n
        || (res.is_nan() || res <= 0.0)
        || (base.is_nan() || base <= 0.0)
        || (hi.is_nan() || lo.is_nan() || hi <= lo)
    {
        return FaultLattice::NONE;
    }
    let f0 = spectrum.frequencies[0];
    let bs: Vec<i64> = match modulation {
        Some(m) if m > 0.0 && m.is_finite() => (-MAX_B..=MAX_B).collect(),
        _ => vec![0],
    };
    let fm = modulation.unwrap_or(0.0);
    // Candidate centre bins with their lattice frequencies, ascending, without overlapping
    // windows.
    // (centre bin, lattice frequency, a regular sideband).
    let mut centres: Vec<(usize, f64, bool)> = Vec::new();
    let mut a = 1u64;
    while a as f64 * base - MAX_B as f64 * fm <= hi {
        let reg = regular(a, lattice.teeth, lattice.regular_order);
        for &b in &bs {
            let f = a as f64 * base + b as f64 * fm;
            if f < lo || f > hi {
                continue;
            }
            let c = ((f - f0) / res).round();
            if c >= HALF as f64 && c + (HALF as f64) < n as f64 {
                centres.push((c as usize, f, reg));
            }
        }
        a += 1;
    }
    centres.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    centres.dedup_by_key(|c| c.0);
    // Bins that are not floor: every candidate's, and the notches.
    let mut on_lattice = vec![false; n];
    for &(c, _, _) in &centres {
        for v in &mut on_lattice[c - HALF..=c + HALF] {
            *v = true;
        }
    }
    let regular_at: Vec<f64> = centres.iter().filter(|c| c.2).map(|c| c.1).collect();
    let mut tested: Vec<(usize, f64)> = Vec::new();
    for &(c, f, reg) in &centres {
        if reg {
            continue;
        }
        let clear = !masked[c - HALF..=c + HALF].iter().any(|&m| m);
        let apart = tested.last().is_none_or(|&(l, _)| c > l + 2 * HALF);
        if clear && apart {
            tested.push((c, f));
        }
    }
    if let Some(q) = lattice.notch.filter(|q| *q > 0.0 && q.is_finite()) {
        let mut k = 1.0;
        while k * q <= spectrum.frequencies[n - 1] + res {
            let c = ((k * q - f0) / res).round();
            if c >= 0.0 && (c as usize) < n {
                on_lattice[c as usize] = true;
            }
            k += 1.0;
        }
    }
    let (ilo, ihi) = spectrum.band_indices(lo, hi);
    let floor: Vec<usize> = (ilo..ihi)
        .filter(|&i| !masked[i] && !on_lattice[i])
        .collect();
    if floor.len() < FLOOR_BINS || tested.is_empty() {
        return FaultLattice {
            regular: regular_at,
            ..FaultLattice::NONE
        };
    }
    let v = &spectrum.values;
    let bins = (2 * HALF + 1) as f64;
    let ln_strong = (-(bins * (-(-STRONG_X).exp()).ln_1p()).exp_m1()).ln();
    let mut ln_sum = 0.0;
    // Strong lines in candidate windows: their chance of landing on the lattice point to
    // its precision (q = 2·tol / 3 bins), and how many did.
    let mut chance: Vec<f64> = Vec::new();
    let mut precise = 0usize;
    let mut found: Vec<(f64, f64)> = Vec::new();
    let mut strongest = (f64::NEG_INFINITY, f64::NAN);
    let mut pool: Vec<f64> = Vec::with_capacity(FLOOR_BINS);
    for &(c, f) in &tested {
        let at = floor.partition_point(|&i| i < c);
        let s = at
            .saturating_sub(FLOOR_BINS / 2)
            .min(floor.len() - FLOOR_BINS);
        pool.clear();
        pool.extend(floor[s..s + FLOOR_BINS].iter().map(|&i| v[i] * v[i]));
        let mean = super::nonsync::median(&mut pool) / std::f64::consts::LN_2;
        if mean.is_nan() || mean <= 0.0 {
            continue;
        }
        let k = (c - HALF..=c + HALF)
            .max_by(|&i, &j| v[i].total_cmp(&v[j]))
            .expect("window of 3 bins");
        let x = v[k] * v[k] / mean;
        // On the lattice means at its frequency, to the precision noise allows: the refined
        // peak (window-kernel fit, `crate::spectral::find_peaks`) within
        // max(0.15, 1.5/√x) bins of a·P + b·fc. A line of another origin that merely falls
        // in the 3-bin window (a parametric or quasi-periodic response at l·fm ± f_n, whose
        // offset from the lattice is arbitrary) is no evidence: p = 1.
        let tol = (1.5 / x.max(1.0).sqrt()).max(0.15) * res;
        // A refined peak lies within half a bin of its bin (`peaks::refine` searches
        // δ ∈ [−½, ½]): a bin farther than tol + ½ bin from the lattice point cannot refine
        // onto it, and its (costly) fit is skipped — the same answer, sooner.
        let reachable = (spectrum.frequencies[k] - f).abs() <= tol + 0.5 * res * (1.0 + 1e-9);
        let peak = is_local_max(spectrum, k);
        let on = reachable && peak && (peak_at(spectrum, k).frequency - f).abs() <= tol;
        if peak && x >= STRONG_X {
            chance.push((2.0 * tol / (3.0 * res)).min(1.0));
            precise += usize::from(on);
        }
        if !on {
            continue;
        }
        if x > strongest.0 {
            strongest = (x, spectrum.frequencies[c]);
        }
        // ln(1 − (1 − e^−x)^bins), ≈ ln(bins) − x once e^−x underflows the sum.
        let p = -(bins * (-(-x).exp()).ln_1p()).exp_m1();
        let ln_pi = if p > 1e-280 { p.ln() } else { bins.ln() - x };
        if ln_pi < 1e-3f64.ln() {
            found.push((f, 10.0 * (x / std::f64::consts::LN_2).log10()));
        }
        // A strong line's part of Fisher's sum is capped at the strong level: beyond it the
        // line is judged by the precision count below, not by its height.
        ln_sum += ln_pi.max(ln_strong);
    }
    let k = tested.len() as f64;
    // −2 Σ ln p ~ χ²(2K), i.e. −Σ ln p ~ Gamma(K, 1) = Gamma(K, rate K) scaled by K.
    let gamma = Gamma::new(k, k).expect("shape and rate > 0");
    let ln_fisher = super::nonsync::ln_gamma_sf(&gamma, k, -ln_sum / k);
    // The strong lines: more of them on the lattice points than chance placement allows.
    let ln_count = ln_at_least(&chance, precise);
    // Bonferroni over the two tests.
    let ln_p = (std::f64::consts::LN_2 + ln_fisher.min(ln_count)).min(0.0);
    FaultLattice {
        log10_p: ln_p / std::f64::consts::LN_10,
        lines: tested.len(),
        strongest_at: strongest.1,
        found,
        regular: regular_at,
    }
}

/// ln P(S ≥ k) for S the number of successes of independent trials with probabilities `q`
/// (Poisson-binomial, by dynamic programming over the trials; 0 for k = 0).
fn ln_at_least(q: &[f64], k: usize) -> f64 {
    if k == 0 {
        return 0.0;
    }
    // dist[j] = P(j successes so far), j < k; the mass reaching k is collected in `tail`.
    let mut dist = vec![0.0; k];
    dist[0] = 1.0;
    let mut tail = 0.0;
    for &p in q {
        tail += dist[k - 1] * p;
        for j in (1..k).rev() {
            dist[j] = dist[j] * (1.0 - p) + dist[j - 1] * p;
        }
        dist[0] *= 1.0 - p;
    }
    tail.max(f64::MIN_POSITIVE).ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use crate::spectral::{amplitude_spectrum, AmplitudeScaling, Window};

    fn spectrum_of(x: &[f64]) -> Spectrum {
        amplitude_spectrum(x, 1.0, Window::Hann, AmplitudeScaling::Peak).unwrap()
    }

    const P: f64 = 0.0213;
    const FC: f64 = 0.0061;
    const LAT: Lattice = Lattice {
        base: P,
        modulation: Some(FC),
        notch: None,
        teeth: None,
        regular_order: REGULAR_ORDER,
    };

    #[test]
    fn white_noise_false_alarm_rate_is_at_most_the_level() {
        // 200 records of white noise, no lines: P(p < 0.05) must be ≤ 0.05 up to the
        // binomial scatter (3 sd of 200 draws at 0.05 is 0.046).
        let mut rng = Rng::new(11);
        let n = 1 << 14;
        let mut hits = 0;
        for _ in 0..200 {
            let x: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let s = spectrum_of(&x);
            let mask = vec![false; s.len()];
            let r = fault_lattice(&s, &mask, &LAT, 0.01, 0.45);
            assert!(r.lines > 50, "{r:?}");
            if r.log10_p < 0.05f64.log10() {
                hits += 1;
            }
        }
        assert!(hits <= 10 + 9, "{hits} of 200 below 0.05");
    }

    #[test]
    fn lines_at_a_p_plus_minus_fc_are_found_and_a_raised_floor_is_not() {
        let mut rng = Rng::new(5);
        let n = 1 << 14;
        let tone =
            |f: f64, amp: f64, i: usize| amp * (2.0 * std::f64::consts::PI * f * i as f64).cos();
        // Ten weak lines a·P ± fc near a = 15 (each 6 dB under the noise's rms per sample,
        // but ≈ 30 dB over one bin of the noise floor for 16 384 samples).
        let lines: Vec<f64> = (10..15)
            .flat_map(|a| [a as f64 * P + FC, a as f64 * P - FC])
            .collect();
        let x: Vec<f64> = (0..n)
            .map(|i| rng.normal() + lines.iter().map(|&f| tone(f, 0.25, i)).sum::<f64>())
            .collect();
        let s = spectrum_of(&x);
        let mask = vec![false; s.len()];
        let r = fault_lattice(&s, &mask, &LAT, 0.01, 0.45);
        // Ten strong lines, each on its lattice point to its precision (chance q = 2·0.15/3
        // = 0.1 per line): the count test alone gives 2·0.1¹⁰ with the Bonferroni factor.
        assert!(r.log10_p <= (2.0f64 * 1e-10).log10() + 1e-9, "{r:?}");
        assert_eq!(r.found.len(), 10, "{r:?}");
        // The same lines half a carrier step off the lattice (a·P ± fc/2, ≈ 50 bins from the
        // nearest lattice line; P ≈ 3.5·fc, so a·P ± 2.5·fc would be back on it) are not
        // evidence.
        let off: Vec<f64> = (10..15)
            .flat_map(|a| [a as f64 * P + 0.5 * FC, a as f64 * P - 0.5 * FC])
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| rng.normal() + off.iter().map(|&f| tone(f, 0.25, i)).sum::<f64>())
            .collect();
        let r = fault_lattice(&spectrum_of(&y), &mask, &LAT, 0.01, 0.45);
        assert!(r.log10_p > -2.0, "{r:?}");
        // A coloured floor (first-order autoregressive noise, 26 dB from DC to Nyquist) is
        // on and off the lattice alike: not evidence.
        let mut prev = 0.0;
        let z: Vec<f64> = (0..n)
            .map(|_| {
                prev = 0.9 * prev + rng.normal();
                prev
            })
            .collect();
        let r = fault_lattice(&spectrum_of(&z), &mask, &LAT, 0.01, 0.45);
        assert!(r.log10_p > -2.0, "{r:?}");
    }

    /// Lines a·P ± fc at the regular orders a = 10 ± 1, 10 ± 2 of a 10-tooth member (its
    /// mesh at 10·P): found as a fault lattice when the mesh is not known, left out (and
    /// reported as regular) when it is; a line at a = 15 is found either way.
    #[test]
    fn regular_sidebands_are_left_to_the_misalignment_finding() {
        let mut rng = Rng::new(7);
        let n = 1 << 14;
        let tone = |a: f64, i: usize| {
            [1.0, -1.0]
                .iter()
                .map(|b| 0.25 * (std::f64::consts::TAU * (a * P + b * FC) * i as f64).cos())
                .sum::<f64>()
        };
        let regular = |i: usize| {
            [8.0, 9.0, 11.0, 12.0]
                .iter()
                .map(|&a| tone(a, i))
                .sum::<f64>()
        };
        let noise: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let x: Vec<f64> = (0..n).map(|i| noise[i] + regular(i)).collect();
        let y: Vec<f64> = (0..n).map(|i| x[i] + tone(15.0, i)).collect();
        let ten = Lattice {
            teeth: Some(10),
            regular_order: REGULAR_ORDER,
            ..LAT
        };
        let mask = vec![false; n / 2 + 1];
        let (sx, sy) = (spectrum_of(&x), spectrum_of(&y));
        // Eight strong precise lines: at most 2·0.1⁸ (count test, as above).
        assert!(fault_lattice(&sx, &mask, &LAT, 0.01, 0.45).log10_p <= (2e-8f64).log10() + 1e-9);
        let r = fault_lattice(&sx, &mask, &ten, 0.01, 0.45);
        assert!(r.log10_p > -2.0, "{r:?}");
        // Each constructed regular line is reported as regular; the a = 15 line is not.
        for a in [8.0, 9.0, 11.0, 12.0] {
            for b in [-1.0, 1.0] {
                let f = a * P + b * FC;
                assert!(r.regular.iter().any(|&g| (g - f).abs() < 1e-12), "{f}");
            }
        }
        assert!(!r
            .regular
            .iter()
            .any(|&g| (g - (15.0 * P + FC)).abs() < 1e-12));
        // The a = 15 pair is tested and found (two strong lines alone: p ≈ 2·0.1² by the
        // count test, a finding only with more of the comb).
        let r = fault_lattice(&sy, &mask, &ten, 0.01, 0.45);
        for f in [15.0 * P - FC, 15.0 * P + FC] {
            assert!(
                r.found.iter().any(|&(g, _)| (g - f).abs() < 1e-12),
                "{f}: {r:?}"
            );
        }
        assert!(r.log10_p < -1.0, "{r:?}");
    }

    /// Strong lines of another origin (a quasi-periodic or chaotic response, another
    /// machine's shafts) at arbitrary frequencies: some fall in candidate windows and a few
    /// on a lattice point to its precision, about as often as chance placement allows — not
    /// evidence. Each line alone is ≈ 30 dB over the floor, p ≈ 10⁻¹⁰⁰⁰ by the noise model,
    /// which the strongest-line test of the earlier statistic turned into a finding.
    #[test]
    fn strong_lines_off_the_lattice_are_not_evidence() {
        let n = 1 << 14;
        let mut flagged = 0;
        for seed in 0..20 {
            let mut rng = Rng::new(100 + seed);
            let freqs: Vec<f64> = (0..150).map(|_| 0.01 + 0.44 * rng.uniform()).collect();
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    rng.normal()
                        + freqs
                            .iter()
                            .map(|&f| 0.25 * (std::f64::consts::TAU * f * i as f64).cos())
                            .sum::<f64>()
                })
                .collect();
            let s = spectrum_of(&x);
            let r = fault_lattice(&s, &vec![false; s.len()], &LAT, 0.01, 0.45);
            flagged += usize::from(r.log10_p < -2.0);
        }
        // At the 1 % level, 20 draws: more than 2 would be 0.1 % likely under the null.
        assert!(flagged <= 2, "{flagged} of 20");
    }

    /// The Poisson-binomial tail against the binomial's closed form (equal q) and a
    /// brute-force sum over the 2⁵ outcomes (unequal q).
    #[test]
    fn at_least_k_of_independent_trials() {
        let q = [0.1; 10];
        for k in 0..=10usize {
            let exact: f64 = (k..=10)
                .map(|j| {
                    let c = (0..j).fold(1.0, |c, i| c * (10 - i) as f64 / (i + 1) as f64);
                    c * 0.1f64.powi(j as i32) * 0.9f64.powi(10 - j as i32)
                })
                .sum();
            assert!((ln_at_least(&q, k) - exact.ln()).abs() < 1e-9, "{k}");
        }
        let q = [0.3, 0.05, 0.7, 0.2, 0.5];
        for k in 0..=5usize {
            let brute: f64 = (0u32..32)
                .filter(|m| m.count_ones() as usize >= k)
                .map(|m| {
                    (0..5)
                        .map(|i| if m >> i & 1 == 1 { q[i] } else { 1.0 - q[i] })
                        .product::<f64>()
                })
                .sum();
            assert!((ln_at_least(&q, k) - brute.ln()).abs() < 1e-9, "{k}");
        }
    }

    #[test]
    fn masked_bins_are_not_tested() {
        let s = spectrum_of(&vec![0.0; 4096]);
        let all = vec![true; s.len()];
        for r in [
            fault_lattice(&s, &all, &LAT, 0.01, 0.45),
            fault_lattice(
                &s,
                &all[1..],
                &Lattice {
                    modulation: None,
                    ..LAT
                },
                0.01,
                0.45,
            ),
        ] {
            assert_eq!((r.lines, r.log10_p), (0, 0.0));
            assert!(r.strongest_at.is_nan() && r.found.is_empty());
        }
    }
}
