//! The envelope lines a gear's own fault explains, so that a bearing finding is not made of
//! them.
//!
//! ## Physical basis
//! A local fault on a member of a planetary stage meets its mates at multiples of the
//! member's rate relative to the carrier, f_rel (N·(fs − fc) for a sun tooth and N planets),
//! and a sensor fixed on the ring sees those impacts through the planet-pass window: lines
//! a·f_rel + b·fc on the record (|b| ≤ 2 measured, [`super::fault_lattice`]), beside the
//! healthy mesh lines l·fm + k·fc (|k| ≤ N + [`RING_WINDOW_REACH`]; fm = Z·f_rel). The
//! envelope of a band holds the differences of the lines in it, so the fault's envelope
//! lines lie on
//!
//! ```text
//! m·f + j·fc,   f ∈ {f_rel, f_fault},   m ≥ 0,   |j| ≤ J = MAX_B + N + RING_WINDOW_REACH = N + 5
//! ```
//!
//! (fault − mesh: |j| ≤ 2 + N + 3; fault − fault: |j| ≤ 4). f_fault is the member's fault
//! rate in the fixed frame ([`GearMember::fault_order`]): the cracked sun tooth also passes
//! the sensor once per absolute turn, which gives the sidebands fm ± n·fs the paper reports
//! (DIGEST §1; fs = f_rel + fc, so in the f_rel form these lines need |j| up to n). Both
//! forms are masked. A parallel stage's member gives multiples of its shaft rate (J = 0),
//! which the bearing analysis masks anyway.
//!
//! Measured (before this rule): the xiao2020 sun crack of the paper (1.8 mm, 60°) at 30 dB,
//! 3 s, at each of 700…2100 r/min was labelled cracked/sun **and** given an inner-race
//! finding on the sun's bearing, p 10⁻⁶…10⁻³¹⁴, found 0.5–0.8 % above BPFI. The simulator
//! has no bearing defect (nor a bearing in its dynamics). At 1000 r/min (fs = 16.667,
//! fc = 4.714 Hz, f_rel = 11.953 Hz) the family's strongest line, found at 107.58 Hz for
//! BPFI + fs = 106.67 Hz, is 9·f_rel = 107.58 Hz, the third harmonic of the crack's impact
//! rate 3·f_rel; its fundamental, at 90.667 Hz for BPFI = 90.000 Hz, is
//! 6·f_rel + 4·fc = 6·fs − 2·fc = 90.57 Hz. With only the f_rel form masked, a noise-free 3 s record at
//! 1500 r/min kept an inner-race finding (p 2.6e-4) made of lines such as 356.57 Hz
//! = 12·fs + 8·fc, which the f_rel form reaches only with j = 20.
//!
//! ## Rule
//! When the gear analysis labels a member faulty (cracked or worn), the bins within 2 bins
//! of every point of its lattice — the Hann main lobe, as for the shaft harmonics
//! ([`crate::envelope::line_mask`]) — are left out of the bearing families'
//! search windows and floors ([`crate::envelope::fault_evidence_masked`]). No relative
//! widening with frequency, as the shaft mask has for speed errors: the speed is checked
//! against the record's gear lines to half a bin at the highest line used
//! ([`super::check_speed`]). A bearing line off the lattice is judged as before. The cost:
//! a bearing defect whose lines fall on the lattice of a found gear fault is not seen. The lattice has (2J + 1)·fc·(1/f_rel + 1/f_fault)
//! points per fc (xiao2020's sun: 11.5), so its 2-bin mask covers most of a short record's
//! envelope spectrum: of 50–400 Hz at 1000 r/min, 99 % for a 3 s record (Δf = 1/3 Hz),
//! 75 % for 10 s, 15 % for 60 s (counted in a test against a brute-force mask). The
//! diagnosis says in
//! a note when this removed a finding, with the share covered.

use super::fault_lattice::MAX_B;
use super::members::GearMember;
use super::ring_lattice::RING_WINDOW_REACH;
use crate::spectral::Spectrum;

/// The envelope lattice m·f + j·`modulation_hz` (f in `rates_hz`, m ≥ 0, |j| ≤ `reach`) of
/// a gear member's fault (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GearEnvelopeLattice {
    /// The member's label (`sun`, `stage2.pinion`, …).
    pub member: String,
    /// Its rates, Hz, with their names: relative to the carrier (`f_rel`, its averaging
    /// period's rate) and, when not a multiple of it, in the fixed frame (`f_fault`).
    pub rates_hz: Vec<(String, f64)>,
    /// The carrier rate that modulates it, Hz (0 for a parallel stage).
    pub modulation_hz: f64,
    /// Largest |j|.
    pub reach: i64,
}

impl GearEnvelopeLattice {
    /// The lattice of `member` (one of `members`, which give the stage's planet count through
    /// its ring: N = ring fault rate / ring rate) at an input rate of `input_hz`. `None` for a
    /// non-positive rate.
    ///
    /// ```
    /// use gearscope::diagnose::{gear_members, GearEnvelopeLattice};
    /// use gearscope::gearbox::preset;
    /// let m = gear_members(&preset("xiao2020").unwrap()).unwrap();
    /// let sun = m.iter().find(|m| m.member == "sun").unwrap();
    /// let l = GearEnvelopeLattice::of(sun, &m, 1000.0 / 60.0, "sun").unwrap();
    /// // fs = 16.667 Hz, fc = 28/99 of it, f_rel = fs − fc, f_fault = fs, N = 3: J = 3 + 5.
    /// assert!((l.rates_hz[0].1 - 11.9529).abs() < 1e-3 && (l.rates_hz[1].1 - 16.6667).abs() < 1e-3);
    /// assert!((l.modulation_hz - 4.7138).abs() < 1e-3);
    /// assert_eq!(l.reach, 8);
    /// ```
    pub fn of(
        member: &GearMember,
        members: &[GearMember],
        input_hz: f64,
        label: &str,
    ) -> Option<Self> {
        let rate_hz = member.period_order * input_hz;
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return None;
        }
        let mut rates_hz = vec![("f_rel".to_string(), rate_hz)];
        let fault_hz = member.fault_order * input_hz;
        let ratio = fault_hz / rate_hz;
        if fault_hz.is_finite() && fault_hz > 0.0 && (ratio - ratio.round()).abs() > 1e-9 {
            rates_hz.push(("f_fault".to_string(), fault_hz));
        }
        let (modulation_hz, reach) = match member.modulation_order {
            Some(fc) if fc > 0.0 => {
                let planets = members
                    .iter()
                    .find(|m| m.stage == member.stage && m.member == "ring")
                    .map_or(0, |r| (r.fault_order / r.period_order).round() as i64);
                (fc * input_hz, MAX_B + planets + RING_WINDOW_REACH)
            }
            _ => (0.0, 0),
        };
        Some(Self {
            member: label.to_string(),
            rates_hz,
            modulation_hz,
            reach,
        })
    }

    /// The lattice point nearest to `hz` (> 0), with its rate's index in `rates_hz` and
    /// its (m, j); of two descriptions of one point the one with the smaller |j|.
    ///
    /// ```
    /// use gearscope::diagnose::GearEnvelopeLattice;
    /// let l = GearEnvelopeLattice {
    ///     member: "sun".into(),
    ///     rates_hz: vec![("f_rel".into(), 10.0), ("f_fault".into(), 13.5)],
    ///     modulation_hz: 3.0,
    ///     reach: 2,
    /// };
    /// // 38.6 Hz: 3·13.5 − 3 = 37.5 is nearer than 40 = 4·10 or 37 = 4·10 − 3.
    /// let (p, k, m, j) = l.nearest(38.6).unwrap();
    /// assert_eq!((k, m, j), (1, 3, -1));
    /// assert!((p - 37.5).abs() < 1e-12);
    /// assert_eq!(l.nearest(20.2).unwrap().1, 0); // 2·10
    /// ```
    pub fn nearest(&self, hz: f64) -> Option<(f64, usize, i64, i64)> {
        let mut best: Option<(f64, usize, i64, i64)> = None;
        for (k, &(_, rate)) in self.rates_hz.iter().enumerate() {
            for j in -self.reach..=self.reach {
                let offset = j as f64 * self.modulation_hz;
                let m0 = ((hz - offset) / rate).round().max(0.0);
                for m in [m0 - 1.0, m0, m0 + 1.0] {
                    let p = m * rate + offset;
                    if m < 0.0 || p <= 0.0 {
                        continue;
                    }
                    // Nearest; of two descriptions of one point, the one with the smaller |j|.
                    let better = best.is_none_or(|(b, _, _, bj)| {
                        let (d, bd) = ((p - hz).abs(), (b - hz).abs());
                        d < bd - 1e-9 || (d <= bd + 1e-9 && j.abs() < bj.abs())
                    });
                    if better {
                        best = Some((p, k, m as i64, j));
                    }
                }
            }
        }
        best
    }

    /// Per-bin mask of `spectrum`: true within 2 bins (the Hann main lobe) of every lattice
    /// point (module docs).
    ///
    /// ```
    /// use gearscope::diagnose::GearEnvelopeLattice;
    /// use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
    /// let s = amplitude_spectrum(&vec![0.0; 1000], 1000.0, Window::Hann, AmplitudeScaling::Peak)
    ///     .unwrap(); // 1 Hz bins
    /// let l = GearEnvelopeLattice {
    ///     member: "sun".into(),
    ///     rates_hz: vec![("f_rel".into(), 100.0)],
    ///     modulation_hz: 7.0,
    ///     reach: 1,
    /// };
    /// let m = l.mask(&s);
    /// // 93, 100, 107, 193, 200, 207, … ± 2 bins; 150 is off the lattice.
    /// assert!(m[91] && m[95] && m[100] && m[109] && m[205] && !m[90] && !m[150] && !m[110]);
    /// ```
    pub fn mask(&self, spectrum: &Spectrum) -> Vec<bool> {
        let mut mask = vec![false; spectrum.len()];
        let fmax = spectrum.frequencies.last().copied().unwrap_or(0.0) + 2.0 * spectrum.resolution;
        for &(_, rate) in &self.rates_hz {
            let mut m = 0.0;
            while m * rate - self.reach as f64 * self.modulation_hz <= fmax {
                for j in -self.reach..=self.reach {
                    let p = m * rate + j as f64 * self.modulation_hz;
                    if p <= 0.0 || p > fmax {
                        continue;
                    }
                    let w = 2.0 * spectrum.resolution;
                    let (a, b) = spectrum.band_indices(p - w, p + w);
                    mask[a..b].iter_mut().for_each(|x| *x = true);
                }
                m += 1.0;
            }
        }
        mask
    }

    /// `hz` written as its lattice point, e.g. `6·f_rel + 4·fc = 90.57 Hz`.
    pub fn describe(&self, hz: f64) -> String {
        match self.nearest(hz) {
            Some((p, k, m, j)) if j != 0 => format!(
                "{m}·{} {} {}·fc = {p:.2} Hz",
                self.rates_hz[k].0,
                if j < 0 { '−' } else { '+' },
                j.abs()
            ),
            Some((p, k, m, _)) => format!("{m}·{} = {p:.2} Hz", self.rates_hz[k].0),
            None => format!("{hz:.2} Hz"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// xiao2020's sun at `rpm`: f_rel = fs·71/99, f_fault = fs, fc = fs·28/99, J = 8.
    fn xiao_sun(rpm: f64) -> GearEnvelopeLattice {
        let fs = rpm / 60.0;
        GearEnvelopeLattice {
            member: "sun".into(),
            rates_hz: vec![("f_rel".into(), fs * 71.0 / 99.0), ("f_fault".into(), fs)],
            modulation_hz: fs * 28.0 / 99.0,
            reach: 8,
        }
    }

    /// Every point m·f + j·fc, m < 80, |j| ≤ 8, f either rate (brute force).
    fn points(l: &GearEnvelopeLattice) -> Vec<f64> {
        l.rates_hz
            .iter()
            .flat_map(|&(_, f)| (0..80).flat_map(move |m| (-8..=8).map(move |j| (m, j, f))))
            .map(|(m, j, f)| m as f64 * f + j as f64 * l.modulation_hz)
            .filter(|p| *p > 0.0)
            .collect()
    }

    #[test]
    fn nearest_matches_a_brute_force_search() {
        let l = xiao_sun(1000.0);
        let all = points(&l);
        for i in 0..2000 {
            let hz = 0.37 + i as f64 * 0.1731;
            let brute = all
                .iter()
                .map(|p| (p - hz).abs())
                .fold(f64::INFINITY, f64::min);
            let (p, ..) = l.nearest(hz).unwrap();
            assert!(
                ((p - hz).abs() - brute).abs() < 1e-9,
                "{hz}: {p} vs {brute}"
            );
        }
    }

    #[test]
    fn the_measured_lines_are_lattice_points() {
        // The lines the inner-race findings were made of (module docs). At 1000 r/min:
        // 107.583 Hz (found for BPFI + fs = 106.667 Hz) is 9·f_rel = 107.576 Hz, 90.667 Hz
        // (found for BPFI = 90.000 Hz) is 6·f_rel + 4·fc = 90.572 Hz. At 1500 r/min:
        // 356.667 Hz (for 3·BPFI − 2·fs = 355 Hz) is 12·fs + 8·fc = 356.57 Hz.
        let l = xiao_sun(1000.0);
        assert!(l.describe(107.583).starts_with("9·f_rel = 107.58"));
        // 6·f_rel + 4·fc = 6·fs − 2·fc: the smaller |j| names it.
        assert!(l.describe(90.667).starts_with("6·f_fault − 2·fc = 90.57"));
        assert!(xiao_sun(1500.0)
            .describe(356.667)
            .starts_with("12·f_fault + 8·fc = 356.57"));
        // The mask against a brute-force one, and the share of 50–400 Hz it covers (module
        // docs).
        let all = points(&l);
        for (seconds, share) in [(3.0, 0.990), (10.0, 0.754), (60.0, 0.146)] {
            let n = (seconds * 1000.0) as usize;
            let s = crate::spectral::amplitude_spectrum(
                &vec![0.0; n],
                1000.0,
                crate::spectral::Window::Hann,
                crate::spectral::AmplitudeScaling::Peak,
            )
            .unwrap();
            let m = l.mask(&s);
            for (k, f) in s
                .frequencies
                .iter()
                .enumerate()
                .filter(|(_, f)| **f < 900.0)
            {
                let d = all
                    .iter()
                    .map(|p| (p - f).abs())
                    .fold(f64::INFINITY, f64::min);
                if (d - 2.0 * s.resolution).abs() > 1e-9 {
                    // (a bin exactly 2 bins from a point is on the edge either way)
                    assert_eq!(m[k], d < 2.0 * s.resolution, "{seconds} s, {f} Hz");
                }
            }
            let (a, b) = s.band_indices(50.0, 400.0);
            let covered = m[a..b].iter().filter(|x| **x).count() as f64 / (b - a) as f64;
            assert!((covered - share).abs() < 0.01, "{seconds} s: {covered}");
        }
    }
}
