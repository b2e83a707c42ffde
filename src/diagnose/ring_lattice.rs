//! Fault lines of a fixed planetary ring: the planet-pass comb far from the mesh harmonics.
//!
//! ## Physical basis
//! A fixed ring's cracked tooth sits at one place on the housing. Each of the N equally spaced
//! planets meshes with it once per carrier turn, always at the same place, so the fault is an
//! impact train at N·fc seen through one fixed transfer path: its lines are the multiples
//! m·fc with m ≡ 0 (mod N), and because one engagement lasts about one mesh period, they
//! spread over the whole band between the mesh harmonics (McFadden & Smith 1985: the
//! planet-pass modulation; oracles.md B3).
//!
//! A healthy set's lines are multiples of fc too, but only **near** the mesh harmonics: the
//! planets' mesh forces, phased against each other, pass to the sensor through a window that
//! turns with the carrier, and the sum keeps only the sidebands l·fm + b·fc a few carrier
//! orders wide. Measured on the simulator (noise-free, `validate --seed 3 --snr=25:40`
//! cases; `b` the distance in carrier orders to the nearest mesh harmonic):
//! * healthy xiao2020, helicopter and random sets: their strongest lines at
//!   |b| > N + 3 on the N·fc comb stand ≤ 8 dB over a 40 dB noise floor (30 records); the
//!   lines at |b| = N + 1, N + 2 reach −25 dB under the mesh line. The phased planets keep
//!   only the sidebands with l·Zr + b ≡ 0 (mod N), which all lie on the comb, and the
//!   simulator's window ((1 + cos φ)/2)⁸ has harmonics to 8: its 7th, 2·C(16, 1)/C(16, 8)
//!   = −52 dB under the carried line, is the worst healthy comb line of xiao2020 (b = 7,
//!   N = 3: 5 dB over the 40 dB floor). Records cleaner than the calibration are judged at
//!   its top SNR ([`super::dither_to`]), so it stays under the floor there; a machine
//!   baseline judges it as it is;
//! * ring cracks of 0.3–1 module: 90–98 % of the fault's power (cracked − healthy twin) lies
//!   on the comb at |b| > 3; at 40 dB, 39–203 of those lines stand ≥ 12× over the floor beside
//!   them (xiao2020, helicopter, a random 16/32/80 set), against at most 4 in the healthy
//!   records (a helicopter set that rattles in its backlash).
//!
//! So the ring's lattice is the comb m·N·fc with the bands |b| ≤ N + [`RING_WINDOW_REACH`]
//! about every mesh harmonic masked (and about every multiple of fm/2 and fm/3 that the
//! record shows: period-2 and period-3 motion in the backlash, DIGEST §2), as are the other
//! stages' and the shafts' healthy lines (below), and it is tested like any member's
//! ([`super::fault_lattice`]):
//! each line against the floor beside it, the strong ones by their precision on the comb.
//!
//! The lattice test judges each line against the floor beside it, so a comb of many lines
//! each under the noise escapes it. A second test compares the comb with its own interleaved
//! reference: the multiples m·fc with m ≢ 0 (mod N), in the same bands, where neither a
//! healthy set nor an equally spaced planets' ring crack puts a line. Per multiple,
//! Y = the largest A² of its 3 nearest bins; under noise alone the comb's and the reference's
//! Y are exchangeable (the same estimator, interleaved over the same band), so the one-sided
//! Mann–Whitney rank-sum test (Mann & Whitney 1947; normal approximation with continuity
//! correction and tie-corrected variance, as `scipy.stats.mannwhitneyu(…, method=
//! "asymptotic")`) has its nominal level whatever the colour of the noise. Measured on 25 ring
//! cracks of `validate --seed 1 --snr=-5:20` (numpy/scipy prototype): p < 10⁻⁴ for 6 of them
//! (3 found by the lattice test), healthy records ≥ 0.017 (40), worn ≥ 0.14 (40). It is the
//! ring's `sideband` feature (its fault-rate sidebands, the comb about the mesh harmonics,
//! are what it ranks; the l·fm ± n·N·fc family search is not made for a ring, whose low
//! orders are the healthy planet-pass sidebands), the lattice test its `fault_lines`: kept
//! apart, each has its own null — uniform for the rank test, a point mass at p = 1 with a
//! thin tail for the conservative lattice test — and so its own calibration.
//!
//! The masked healthy lines are those of the other stages and of the shafts (the input,
//! which turns the sun): not the multiples of the same stage's sun and planet rates relative
//! to the carrier, where a healthy set has no line in the fixed frame (their lines, like their
//! faults', are modulated: a·P ± b·fc). Masking those too took 60 % of the comb's points
//! (numpy, ring cracks of `validate --seed 1`) and, in one short record, every one.
//!
//! Equal spacing of the planets is assumed (every preset and every random set here has it);
//! with unequal spacing the comb would hold every multiple of fc, and the test as written
//! would see only its m ≡ 0 (mod N) part.

use super::fault_lattice::{fault_lattice, FaultLattice, Lattice, REGULAR_ORDER};
use super::members::GearMember;
use super::nonsync::{healthy_lines, lines_at, mask_of, present_lines, Band};
use crate::spectral::Spectrum;

/// Carrier orders beyond N about each mesh harmonic that belong to the healthy planet-pass
/// sidebands (module docs: measured to N + 2).
pub const RING_WINDOW_REACH: i64 = 3;

/// The two tests of a fixed ring's comb (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RingComb {
    /// The fault-lattice test of the comb ([`super::fault_lattice`]).
    pub lattice: FaultLattice,
    /// log₁₀ p of the rank-sum test of the comb against the other multiples of fc (0 when it
    /// cannot be made).
    pub rank_log10_p: f64,
}

/// The comb tests of a fixed planetary ring `m` on the record's order spectrum (input
/// orders) in `band`; `others` are the healthy rates whose multiples are masked
/// (with their bearing side lines `side`). Nothing is tested (p = 1) for a member whose
/// fault rate is not a whole multiple of its period (not a fixed ring of equally spaced
/// planets).
pub(crate) fn ring_comb(band: &Band, m: &GearMember, others: &[f64], side: &[f64]) -> RingComb {
    let (spectrum, lo, hi) = (band.spectrum, band.lo, band.hi);
    let fc = m.period_order;
    let fm = m.mesh_order;
    let n = (m.fault_order / fc).round();
    if !(fc > 0.0 && fm > fc && n >= 1.0 && (m.fault_order - n * fc).abs() <= 1e-9 * fc) {
        return RingComb {
            lattice: FaultLattice::NONE,
            rank_log10_p: 0.0,
        };
    }
    let reach = n as i64 + RING_WINDOW_REACH;
    let mut lines = healthy_lines(band, others, side);
    // Centres of the healthy sidebands: the mesh harmonics, and the multiples of fm/2 and
    // fm/3 the record has.
    let mut centres: Vec<f64> = (1..)
        .map(|a| a as f64 * fm)
        .take_while(|&c| c - reach as f64 * fc <= hi)
        .collect();
    centres.extend(
        present_lines(band, &[fm / 2.0, fm / 3.0])
            .iter()
            .map(|l| l.at),
    );
    let near: Vec<f64> = centres
        .iter()
        .flat_map(|&c| (-reach..=reach).map(move |b| c + b as f64 * fc))
        .filter(|&f| f > 0.0)
        .collect();
    lines.extend(lines_at(band, &near));
    let mask = mask_of(spectrum, &lines);
    let lattice = Lattice {
        base: n * fc,
        modulation: None,
        notch: None,
        teeth: None,
        regular_order: REGULAR_ORDER,
    };
    RingComb {
        lattice: fault_lattice(spectrum, &mask, &lattice, lo, hi),
        rank_log10_p: comb_rank_test(spectrum, &mask, fc, n as u64, lo, hi)
            .map_or(0.0, |ln_p| ln_p / std::f64::consts::LN_10),
    }
}

/// Fewest multiples on each side of the rank test.
const MIN_RANKED: usize = 8;

/// ln p of the one-sided rank-sum test (module docs) of the comb m·fc, m ≡ 0 (mod `n`),
/// against the other multiples of `fc`, each off the `masked` bins, between `lo` and `hi`.
/// `None` when fc is under 3 bins (neighbouring multiples would share bins), for one
/// planet, or with fewer than [`MIN_RANKED`] multiples on either side.
fn comb_rank_test(
    spectrum: &Spectrum,
    masked: &[bool],
    fc: f64,
    n: u64,
    lo: f64,
    hi: f64,
) -> Option<f64> {
    let (res, len) = (spectrum.resolution, spectrum.len());
    if n < 2 || fc.is_nan() || fc < 3.0 * res || masked.len() != len {
        return None;
    }
    let f0 = spectrum.frequencies[0];
    let v = &spectrum.values;
    let (mut comb, mut other) = (Vec::new(), Vec::new());
    let mut m = (lo / fc).ceil().max(1.0) as u64;
    while m as f64 * fc <= hi {
        let c = ((m as f64 * fc - f0) / res).round();
        if c >= 1.0 && c + 1.0 < len as f64 {
            let c = c as usize;
            if !masked[c - 1..=c + 1].iter().any(|&b| b) {
                let y = v[c - 1..=c + 1].iter().map(|a| a * a).fold(0.0, f64::max);
                if m.is_multiple_of(n) {
                    comb.push(y);
                } else {
                    other.push(y);
                }
            }
        }
        m += 1;
    }
    if comb.len() < MIN_RANKED || other.len() < MIN_RANKED {
        return None;
    }
    Some(ln_rank_sum_greater(&comb, &other))
}

/// ln p of the one-sided Mann–Whitney test that `x` tends to exceed `y`: U = Σ ranks of x
/// − n₁(n₁ + 1)/2 (average ranks for ties), z = (U − n₁n₂/2 − ½)/σ with
/// σ² = n₁n₂/12 · (n₁ + n₂ + 1 − Σ(t³ − t)/((n₁ + n₂)(n₁ + n₂ − 1))), p = Φ(−z); past
/// statrs' range, the Mills-ratio tail ln Φ(−z) ≈ −z²/2 − ln(z√(2π)) (Abramowitz & Stegun
/// 26.2.12).
fn ln_rank_sum_greater(x: &[f64], y: &[f64]) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    let (n1, n2) = (x.len() as f64, y.len() as f64);
    let mut all: Vec<(f64, bool)> = x.iter().map(|&v| (v, true)).collect();
    all.extend(y.iter().map(|&v| (v, false)));
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut rank_sum, mut ties) = (0.0, 0.0);
    let mut i = 0;
    while i < all.len() {
        let mut j = i;
        while j + 1 < all.len() && all[j + 1].0 == all[i].0 {
            j += 1;
        }
        // Ranks i + 1 … j + 1 share their mean.
        let r = (i + j) as f64 / 2.0 + 1.0;
        rank_sum += r * all[i..=j].iter().filter(|e| e.1).count() as f64;
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        i = j + 1;
    }
    let u = rank_sum - n1 * (n1 + 1.0) / 2.0;
    let nn = n1 + n2;
    let var = n1 * n2 / 12.0 * (nn + 1.0 - ties / (nn * (nn - 1.0)));
    if var.is_nan() || var <= 0.0 {
        return 0.0;
    }
    let z = (u - n1 * n2 / 2.0 - 0.5) / var.sqrt();
    let p = Normal::new(0.0, 1.0).map_or(f64::NAN, |d| d.sf(z));
    if p > 1e-280 {
        p.ln()
    } else {
        -0.5 * z * z - (z * (2.0 * std::f64::consts::PI).sqrt()).ln()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use crate::spectral::{amplitude_spectrum, AmplitudeScaling, Window};

    // Frequencies in cycles per sample: carrier fc (45.9 bins of 2¹⁶ samples), a fixed ring
    // of 71 teeth (fm = 71·fc), N = 3 planets.
    const FC: f64 = 0.0007;
    const ZR: f64 = 71.0;
    const N: f64 = 3.0;
    const LEN: usize = 1 << 16;

    fn ring() -> GearMember {
        GearMember {
            stage: 0,
            member: "ring".into(),
            teeth: 71,
            period_order: FC,
            fault_order: N * FC,
            mesh_order: ZR * FC,
            modulation_order: None,
        }
    }

    /// White noise (σ = 1) with the healthy planet-pass sidebands a·fm + b·fc, |b| ≤ N + 2
    /// (amplitude 1, the mesh line 3), and, if `comb`, the crack comb m·N·fc at |b| > N + 3
    /// (amplitude 0.04: ≈ 12 dB over one bin of the noise, (0.04 / 0.0096)²).
    fn record(comb: bool, seed: u64) -> Spectrum {
        let fm = ZR * FC;
        let mut lines: Vec<(f64, f64)> = Vec::new();
        for m in 1..(0.2 / FC) as i64 {
            let f = m as f64 * FC;
            let a = (m as f64 / ZR).round();
            let b = (m as f64 - a * ZR).abs();
            if a >= 1.0 && b <= N + 2.0 {
                lines.push((f, if b == 0.0 { 3.0 } else { 1.0 }));
            } else if comb && b > N + 3.0 && m % N as i64 == 0 {
                lines.push((f, 0.04));
            }
        }
        assert!(lines.iter().any(|&(f, _)| (f - 2.0 * fm).abs() < 1e-12));
        noisy(&lines, seed)
    }

    /// Hann amplitude spectrum of white noise (σ = 1, `seed`) plus cosines (frequency,
    /// amplitude).
    fn noisy(lines: &[(f64, f64)], seed: u64) -> Spectrum {
        let mut rng = Rng::new(seed);
        let x: Vec<f64> = (0..LEN)
            .map(|i| {
                let t = i as f64;
                rng.normal()
                    + lines
                        .iter()
                        .map(|&(f, a)| a * (std::f64::consts::TAU * f * t).cos())
                        .sum::<f64>()
            })
            .collect();
        amplitude_spectrum(&x, 1.0, Window::Hann, AmplitudeScaling::Peak).unwrap()
    }

    #[test]
    fn the_comb_between_the_mesh_harmonics_is_found_and_the_healthy_sidebands_are_not() {
        let (lo, hi) = (2.0 * FC, 0.2);
        for seed in [1, 2, 3] {
            let healthy =
                ring_comb(&Band::new(&record(false, seed), lo, hi), &ring(), &[], &[]).lattice;
            assert!(healthy.log10_p > -2.0, "healthy, seed {seed}: {healthy:?}");
            let cracked =
                ring_comb(&Band::new(&record(true, seed), lo, hi), &ring(), &[], &[]).lattice;
            // ≈ 70 comb lines tested (95 multiples of N·fc below hi, less the masked bands):
            // most are strong and on their points (chance 0.1 each), p ≤ 2·0.1²⁰ at least.
            assert!(cracked.lines > 50, "{cracked:?}");
            assert!(cracked.log10_p < -20.0, "cracked, seed {seed}: {cracked:?}");
        }
        // The healthy sidebands on the N·fc comb (b = 0, ±3 about each harmonic) are what the
        // bands keep out: the same comb tested without them is a "finding".
        let s = record(false, 1);
        let plain = Lattice {
            base: N * FC,
            modulation: None,
            notch: None,
            teeth: None,
            regular_order: REGULAR_ORDER,
        };
        let unmasked = fault_lattice(&s, &vec![false; s.len()], &plain, 2.0 * FC, 0.2);
        assert!(unmasked.log10_p < -5.0, "{unmasked:?}");
    }

    #[test]
    fn the_rank_sum_test_matches_scipy_and_a_pair_count() {
        // scipy 1.17.1: mannwhitneyu(x, y, alternative="greater", method="asymptotic",
        // use_continuity=True) → U = 131, p = 0.024066198109790972.
        let x = [3.1, 0.4, 2.2, 5.0, 1.7, 0.9, 4.4, 2.8, 3.3, 0.2, 6.1, 1.1];
        let y = [
            0.5, 1.2, 0.3, 2.0, 0.8, 1.9, 0.1, 0.7, 2.5, 1.4, 0.6, 3.0, 0.05, 1.0, 2.3,
        ];
        // U by brute force: the pairs with x above y.
        let pairs = x
            .iter()
            .map(|a| y.iter().filter(|&b| a > b).count())
            .sum::<usize>();
        assert_eq!(pairs, 131);
        let p = ln_rank_sum_greater(&x, &y).exp();
        // statrs' normal tail and scipy's agree to ~1e-10 relative here.
        assert!((p / 0.024066198109790972 - 1.0).abs() < 1e-9, "{p}");
        // Ties share their mean rank (scipy, same call: [1, 2, 2, 3] against [2, 2, 0, 1]
        // → p = 0.17644835073844467).
        let p = ln_rank_sum_greater(&[1.0, 2.0, 2.0, 3.0], &[2.0, 2.0, 0.0, 1.0]).exp();
        assert!((p / 0.17644835073844467 - 1.0).abs() < 1e-9, "{p}");
    }

    #[test]
    fn a_comb_under_the_noise_is_found_by_rank_and_noise_alone_keeps_the_level() {
        let ring = ring();
        let fm = ZR * FC;
        // The healthy sidebands' bands masked, as `ring_fault_lattice` does.
        let mask_for = |s: &Spectrum| {
            let near: Vec<f64> = (1..10)
                .flat_map(|a| (-6..=6).map(move |b| a as f64 * fm + b as f64 * FC))
                .collect();
            mask_of(s, &lines_at(&Band::new(s, 0.0, 0.5), &near))
        };
        let (lo, hi) = (2.0 * FC, 0.45);
        // White noise only: 100 seeds, P(p < 0.05) ≤ 0.05 up to 3 sd of the binomial.
        let mut hits = 0;
        for seed in 0..100 {
            let s = noisy(&[], 100 + seed);
            let ln_p = comb_rank_test(&s, &mask_for(&s), FC, 3, lo, hi).unwrap();
            hits += usize::from(ln_p < 0.05f64.ln());
        }
        assert!(hits <= 5 + 7, "{hits} of 100 below 0.05");
        // A comb of amplitude 0.009, each line under the power of one bin of the noise
        // ((0.009 / 0.0096)² = 0.88): ≈ 200 such lines below 0.45 raise the comb's ranks.
        let comb: Vec<(f64, f64)> = (1..(0.45 / (N * FC)) as i64)
            .map(|k| (k as f64 * N * FC, 0.009))
            .collect();
        let s = noisy(&comb, 8);
        let mask = mask_for(&s);
        let ln_p = comb_rank_test(&s, &mask, FC, 3, lo, hi).unwrap();
        assert!(ln_p < 1e-5f64.ln(), "rank p {}", ln_p.exp());
        // The lattice test alone, on the same spectrum and mask, does not see it.
        let plain = Lattice {
            base: N * FC,
            modulation: None,
            notch: None,
            teeth: None,
            regular_order: REGULAR_ORDER,
        };
        let r = fault_lattice(&s, &mask, &plain, lo, hi);
        assert!(r.log10_p > -2.0, "{r:?}");
        assert!(ring_comb(&Band::new(&s, lo, hi), &ring, &[], &[]).rank_log10_p < -5.0);
    }

    #[test]
    fn a_member_that_is_not_a_fixed_ring_is_not_tested() {
        let mut m = ring();
        m.fault_order = 2.5 * FC;
        let r = ring_comb(&Band::new(&record(false, 1), 2.0 * FC, 0.2), &m, &[], &[]);
        assert_eq!(
            (r.lattice.log10_p, r.lattice.lines, r.rank_log10_p),
            (0.0, 0, 0.0)
        );
    }
}
