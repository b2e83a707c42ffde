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
//!   lines at |b| = N + 1, N + 2 reach −25 dB under the mesh line;
//! * ring cracks of 0.3–1 module: 90–98 % of the fault's power (cracked − healthy twin) lies
//!   on the comb at |b| > 3; at 40 dB, 39–203 of those lines stand ≥ 12× over the floor beside
//!   them (xiao2020, helicopter, a random 16/32/80 set), against at most 4 in the healthy
//!   records (a helicopter set that rattles in its backlash).
//!
//! So the ring's lattice is the comb m·N·fc with the bands |b| ≤ N + [`RING_WINDOW_REACH`]
//! about every mesh harmonic masked (and about every multiple of fm/2 and fm/3 that the
//! record shows: period-2 and period-3 motion in the backlash, DIGEST §2), as are the other
//! members' healthy lines, and it is tested like any member's ([`super::fault_lattice`]):
//! each line against the floor beside it, the strong ones by their precision on the comb.
//!
//! Equal spacing of the planets is assumed (every preset and every random set here has it);
//! with unequal spacing the comb would hold every multiple of fc, and the test as written
//! would see only its m ≡ 0 (mod N) part.

use super::fault_lattice::{fault_lattice, FaultLattice, Lattice};
use super::members::GearMember;
use super::nonsync::{healthy_lines, lines_at, mask_of, present_lines};
use crate::spectral::Spectrum;

/// Carrier orders beyond N about each mesh harmonic that belong to the healthy planet-pass
/// sidebands (module docs: measured to N + 2).
pub const RING_WINDOW_REACH: i64 = 3;

/// The fault-lattice test of a fixed planetary ring `m` on the record's order `spectrum`
/// (input orders), between `lo` and `hi`; `others` are the healthy rates of the other
/// members (their multiples are masked, with their bearing side lines `side`). Returns
/// [`FaultLattice::NONE`] for a member whose fault rate is not a whole multiple of its
/// period (not a fixed ring of equally spaced planets).
pub(crate) fn ring_fault_lattice(
    spectrum: &Spectrum,
    m: &GearMember,
    others: &[f64],
    side: &[f64],
    lo: f64,
    hi: f64,
) -> FaultLattice {
    let fc = m.period_order;
    let fm = m.mesh_order;
    let n = (m.fault_order / fc).round();
    if !(fc > 0.0 && fm > fc && n >= 1.0 && (m.fault_order - n * fc).abs() <= 1e-9 * fc) {
        return FaultLattice::NONE;
    }
    let reach = n as i64 + RING_WINDOW_REACH;
    let mut lines = healthy_lines(spectrum, others, side, lo, hi);
    // Centres of the healthy sidebands: the mesh harmonics, and the multiples of fm/2 and
    // fm/3 the record has.
    let mut centres: Vec<f64> = (1..)
        .map(|a| a as f64 * fm)
        .take_while(|&c| c - reach as f64 * fc <= hi)
        .collect();
    centres.extend(
        present_lines(spectrum, &[fm / 2.0, fm / 3.0], lo, hi)
            .iter()
            .map(|l| l.at),
    );
    let near: Vec<f64> = centres
        .iter()
        .flat_map(|&c| (-reach..=reach).map(move |b| c + b as f64 * fc))
        .filter(|&f| f > 0.0)
        .collect();
    lines.extend(lines_at(spectrum, &near, lo, hi));
    let mask = mask_of(spectrum, &lines);
    let lattice = Lattice {
        base: n * fc,
        modulation: None,
        notch: None,
        teeth: None,
    };
    fault_lattice(spectrum, &mask, &lattice, lo, hi)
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
            let healthy = ring_fault_lattice(&record(false, seed), &ring(), &[], &[], lo, hi);
            assert!(healthy.log10_p > -2.0, "healthy, seed {seed}: {healthy:?}");
            let cracked = ring_fault_lattice(&record(true, seed), &ring(), &[], &[], lo, hi);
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
        };
        let unmasked = fault_lattice(&s, &vec![false; s.len()], &plain, 2.0 * FC, 0.2);
        assert!(unmasked.log10_p < -5.0, "{unmasked:?}");
    }

    #[test]
    fn a_member_that_is_not_a_fixed_ring_is_not_tested() {
        let mut m = ring();
        m.fault_order = 2.5 * FC;
        let r = ring_fault_lattice(&record(false, 1), &m, &[], &[], 2.0 * FC, 0.2);
        assert_eq!((r.log10_p, r.lines), (0.0, 0), "{r:?}");
    }
}
