//! Checks of the record itself, before any diagnosis: a constant record carries no vibration
//! (an error); a clipped one has its peaks cut at the acquisition's rails (a note); one
//! sampled too slowly for its mesh leaves the crack lines out of the analysed band (a note,
//! [`band_note`]), and with fewer mesh harmonics than the calibration's records it cannot
//! have its mesh-normalised features judged against the calibration ([`MIN_MESH_HARMONICS`]).
//!
//! ## Clipping
//! An amplifier or converter driven past its range holds every sample beyond it at the rail,
//! so the record's extreme value repeats: the samples *pile up* at the maximum (or minimum)
//! instead of thinning out as the tail of an unclipped distribution does. Clipping turns
//! peaks into flat tops, which adds odd harmonics and broadband energy, and caps the very
//! impacts a local fault makes, so harmonic ratios, the floor and kurtosis no longer measure
//! the machine (Randall, *Vibration-based Condition Monitoring*, 2nd ed. 2021, §3.1: keep the
//! signal inside the converter's range). A side counts as clipped when
//! * at least [`MIN_RAIL_SAMPLES`] samples equal its extreme value, and
//! * they outnumber, by [`PILE_UP`] times, the samples per level just inside it: the
//!   samples within w = max(2 % of the range, 2 q) of the extreme, divided by the w / q
//!   levels there, q the gap from the extreme to the nearest other value (one quantisation
//!   step of integer data; for continuous data a tiny gap, so many levels of ≈ 0 each).
//!
//! An unclipped continuous record reaches its maximum once. An unclipped integer record
//! reaches its extreme level about as often as the levels next to it, at most: a pure sine,
//! whose arcsine density is highest at its peaks, puts 1.3–1.6 × the neighbours' share on
//! its extreme level. Both pass.

use crate::{Error, Result, Signal};

/// Fewest samples at a rail for that side to count as clipped.
pub const MIN_RAIL_SAMPLES: usize = 10;

/// How many times the samples at a rail must outnumber those per level just inside it.
pub const PILE_UP: f64 = 2.0;

/// Checks that `signal` varies at all. A record whose every sample is the same value (a
/// disconnected sensor, an empty channel, a dead acquisition) carries no vibration: every
/// spectrum line and its floor are zero, and ratios of zero to zero would read as evidence.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the signal (its channel name, else `signal`).
///
/// ```
/// use gearscope::diagnose::require_vibration;
/// use gearscope::{Signal, Unit};
/// let dead = Signal::named("accel", vec![0.25; 1000], 1000.0, Unit::Unknown).unwrap();
/// let e = require_vibration(&dead).unwrap_err().to_string();
/// assert!(e.contains("accel") && e.contains("constant"), "{e}");
/// let live = Signal::named("accel", vec![0.25, 0.5, 0.25], 1000.0, Unit::Unknown).unwrap();
/// assert!(require_vibration(&live).is_ok());
/// ```
pub fn require_vibration(signal: &Signal) -> Result<()> {
    let x = signal.samples();
    match x.first() {
        Some(&v) if x.iter().all(|&s| s == v) => Err(Error::invalid(
            if signal.name().is_empty() {
                "signal"
            } else {
                signal.name()
            },
            format!(
                "every one of its {} samples is {v}: a constant record has no vibration \
                 (sensor disconnected or channel empty?)",
                x.len()
            ),
        )),
        _ => Ok(()),
    }
}

/// A clipped record: how many samples sit at its rails ([`clipping`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clipping {
    /// Fraction of all samples that sit at a clipped rail.
    pub fraction: f64,
    /// The clipped rails: `(minimum, maximum)`, `None` for a side that is not clipped.
    pub rails: (Option<f64>, Option<f64>),
}

/// Whether `x` is clipped (module docs: samples pile up at an extreme value), `None` when
/// neither side is, or for fewer than 2 distinct values.
///
/// ```
/// use gearscope::diagnose::clipping;
/// use gearscope::random::Rng;
/// let mut rng = Rng::new(7);
/// let x: Vec<f64> = (0..100_000).map(|_| rng.normal()).collect();
/// assert_eq!(clipping(&x), None);
/// // Clipped at ±2.326, the 1st and 99th percentiles of N(0, 1): 2 % of samples on a rail.
/// let y: Vec<f64> = x.iter().map(|v| v.clamp(-2.326, 2.326)).collect();
/// let c = clipping(&y).unwrap();
/// assert!((c.fraction - 0.02).abs() < 0.002, "{c:?}");
/// assert_eq!(c.rails, (Some(-2.326), Some(2.326)));
/// ```
pub fn clipping(x: &[f64]) -> Option<Clipping> {
    // Eight lanes, so the loop vectorises (min/max of finite values is order-free).
    let (mut los, mut his) = ([f64::INFINITY; 8], [f64::NEG_INFINITY; 8]);
    let chunks = x.chunks_exact(8);
    for &v in chunks.remainder() {
        los[0] = los[0].min(v);
        his[0] = his[0].max(v);
    }
    for c in chunks {
        for j in 0..8 {
            los[j] = los[j].min(c[j]);
            his[j] = his[j].max(c[j]);
        }
    }
    let lo = los.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = his.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // Finite samples (a `Signal`'s are): hi ≤ lo only for fewer than 2 distinct values.
    if hi <= lo {
        return None;
    }
    // The common case, an unclipped record, ends here after two vectorisable passes.
    let (n_lo, n_hi) = x.iter().fold((0usize, 0usize), |(a, b), &v| {
        (a + usize::from(v == lo), b + usize::from(v == hi))
    });
    if n_lo < MIN_RAIL_SAMPLES && n_hi < MIN_RAIL_SAMPLES {
        return None;
    }
    // The nearest other values to each extreme (one quantisation step for integer data).
    let (mut above_lo, mut below_hi) = (hi, lo);
    for &v in x {
        if v > lo && v < above_lo {
            above_lo = v;
        }
        if v < hi && v > below_hi {
            below_hi = v;
        }
    }
    let range = hi - lo;
    let w_lo = (0.02 * range).max(2.0 * (above_lo - lo));
    let w_hi = (0.02 * range).max(2.0 * (hi - below_hi));
    // The samples just inside each rail (those at the rails were counted above).
    let (at_lo, at_hi) = (n_lo, n_hi);
    let (mut near_lo, mut near_hi) = (0usize, 0usize);
    for &v in x {
        if v > lo && v <= lo + w_lo {
            near_lo += 1;
        }
        if v < hi && v >= hi - w_hi {
            near_hi += 1;
        }
    }
    // Samples per level inside the window: w / q levels of the gap q.
    let clipped = |at: usize, near: usize, w: f64, q: f64| {
        at >= MIN_RAIL_SAMPLES && at as f64 > PILE_UP * near as f64 * q / w
    };
    let (c_lo, c_hi) = (
        clipped(at_lo, near_lo, w_lo, above_lo - lo),
        clipped(at_hi, near_hi, w_hi, hi - below_hi),
    );
    if !(c_lo || c_hi) {
        return None;
    }
    let count = if c_lo { at_lo } else { 0 } + if c_hi { at_hi } else { 0 };
    Some(Clipping {
        fraction: count as f64 / x.len() as f64,
        rails: (c_lo.then_some(lo), c_hi.then_some(hi)),
    })
}

/// Highest mesh harmonic that must lie inside the lattice band ([`super::BAND_TOP`] · fs):
/// simulated crack lines concentrate near the 3rd–5th mesh harmonics (`fault_lattice.rs`,
/// measured on six sun and planet cracks), so a band ending below the 5th leaves part of
/// them out.
pub const CRACK_HARMONIC: f64 = 5.0;

/// A note when a stage's [`CRACK_HARMONIC`]-th mesh harmonic, at the record's fastest input
/// speed `max_input_hz`, lies above the lattice band's top `BAND_TOP · fs`; `None` otherwise.
/// `mesh_orders` are the stages' mesh frequencies in orders of the input shaft, in stage
/// order (stage k+1 is the (k+1)-th entry).
///
/// Measured (README "Sample rate"): a 4 s xiao2020 sun crack at 1500 r/min (fm = 502 Hz)
/// is found at 12.8 kHz (band 3.2 kHz, 6.4 fm) and missed at 6.4 kHz (band 1.6 kHz, 3.2 fm).
///
/// ```
/// use gearscope::diagnose::band_note;
/// // fm = 20.08 orders at 25 Hz = 502 Hz: 6.4 kHz puts the band's top at 1.6 kHz < 5·fm.
/// let n = band_note(6400.0, 25.0, &[20.08]).unwrap();
/// assert!(n.contains("1600 Hz") && n.contains("stage 1"), "{n}");
/// assert_eq!(band_note(12_800.0, 25.0, &[20.08]), None);
/// ```
pub fn band_note(fs: f64, max_input_hz: f64, mesh_orders: &[f64]) -> Option<String> {
    let top = super::BAND_TOP * fs;
    let short: Vec<String> = mesh_orders
        .iter()
        .enumerate()
        .filter(|(_, &o)| CRACK_HARMONIC * o * max_input_hz > top)
        .map(|(k, &o)| format!("stage {} (mesh {:.1} Hz)", k + 1, o * max_input_hz))
        .collect();
    if short.is_empty() || !top.is_finite() {
        return None;
    }
    let need = mesh_orders.iter().fold(0.0f64, |a, &o| a.max(o)) * max_input_hz;
    Some(format!(
        "band: the lattice tests end at fs/4 = {top:.0} Hz, below the {CRACK_HARMONIC:.0}th mesh \
         harmonic of {}; simulated crack lines sit near the 3rd–5th, so a crack there may go \
         unseen (a sample rate ≥ {:.0} Hz covers it)",
        short.join(", "),
        4.0 * CRACK_HARMONIC * need
    ))
}

/// Fewest mesh harmonics below the Nyquist frequency, fs/2, for a stage's
/// mesh-normalised features ([`MESH_NORMALISED`]) to be judged against the simulator
/// calibration. The calibration's records hold 8.9 to 30 harmonics of their fastest mesh
/// (fs = 25.6 kHz; `tests/diagnose.rs` checks every calibration case against this bound), so
/// a record with fewer lies outside what it saw.
///
/// Measured on the README's healthy xiao2020 fixture (fm = 502 Hz, 20.4 harmonics below
/// fs/2), decimated with `scipy.signal.resample_poly`: the ring's FM0 is 17 at 20.48 and
/// 10.24 kHz, 583 at 5.12 kHz (5.1 harmonics) and 1309 at 2.56 kHz, against the
/// calibration's 24; at 2.56 kHz the record was labelled worn. The simulated mesh puts most
/// of its power in harmonics above the 5th (the transfer path's resonances), so a narrow band
/// drops most of FM0's and the energy ratio's denominator while their numerators keep the
/// low-order content.
pub const MIN_MESH_HARMONICS: f64 = 8.0;

/// The member features computed from its time-synchronous average (the rest, `sideband`
/// and `fault_lines`, from the record's spectrum). With R averaged periods the average keeps
/// what is not synchronous with the member at about 1/√R (noise) to 1/R (other stages'
/// lines at fractional orders) of its level, and a line at a fractional order, cut at the
/// period's ends, leaves a step that the difference signal shows as an impulse: the
/// indicators' healthy values depend on R. Measured on a healthy dds at 1800 r/min, 40 dB:
/// the stage-3 planet's FM4 is 3.62 with a 3 s record (6 periods) and 2.43 with 6 s (12),
/// against the calibration's 1.87 (threshold 3.13) from records with 13–21 periods; the
/// 3 s record was labelled cracked/planet. So against the calibration a member whose TSA
/// holds fewer periods than any calibration record of its role
/// ([`super::Reference::min_revolutions_for`]) has these left unjudged.
pub const TSA_INDICATORS: [&str; 6] = ["fm4", "na4", "m6a", "energy_ratio", "fm0", "sync_excess"];

/// The note for the members whose TSA holds fewer whole periods than any calibration record
/// of their role: `(member, got, needed, seconds)`, `seconds` the record length that holds
/// `needed` at this speed.
///
/// ```
/// use gearscope::diagnose::few_periods_note;
/// let n = few_periods_note(&[("stage3.planet".into(), 6, 13, 6.15), ("stage3.ring".into(), 2, 4, 5.3)]);
/// assert!(n.contains("stage3.planet 6 of 13, stage3.ring 2 of 4") && n.contains("6.2 s"), "{n}");
/// ```
pub fn few_periods_note(members: &[(String, usize, usize, f64)]) -> String {
    let list: Vec<String> = members
        .iter()
        .map(|(m, got, needed, _)| format!("{m} {got} of {needed}"))
        .collect();
    let seconds = members.iter().map(|m| m.3).fold(0.0, f64::max);
    format!(
        "TSA: {} whole periods, fewer than any calibration record of the role holds, so their \
         TSA indicators ({}) are not judged; at this speed a record of {seconds:.1} s holds \
         enough",
        list.join(", "),
        TSA_INDICATORS.join(", "),
    )
}

/// Features whose denominator is the stage's regular meshing components (Stewart 1977: FM0
/// = peak-to-peak of the TSA over the sum of the mesh harmonic amplitudes; Swansson 1980:
/// energy ratio = RMS(difference)/RMS(regular)): they depend on how many mesh harmonics the
/// band holds ([`MIN_MESH_HARMONICS`]).
pub const MESH_NORMALISED: [&str; 2] = ["fm0", "energy_ratio"];

/// How many harmonics of each stage's mesh lie below fs/2 at the record's fastest input
/// speed `max_input_hz`: (fs/2) / (mesh order · `max_input_hz`), one entry per entry of
/// `mesh_orders` (orders of the input shaft, in stage order). In blind mode without a
/// sample rate, fs = 1 and the speed is in cycles per sample: the same ratio.
///
/// ```
/// use gearscope::diagnose::mesh_harmonics;
/// // fm = 20.08 orders at 25 Hz = 502 Hz: fs/2 = 2560 Hz holds 2560 / 502 = 5.10 harmonics.
/// let h = mesh_harmonics(5120.0, 25.0, &[20.08]);
/// assert!((h[0] - 2560.0 / 502.0).abs() < 1e-9);
/// ```
pub fn mesh_harmonics(fs: f64, max_input_hz: f64, mesh_orders: &[f64]) -> Vec<f64> {
    mesh_orders
        .iter()
        .map(|&o| fs / 2.0 / (o * max_input_hz))
        .collect()
}

/// The note `diagnose` prints for a stage with fewer than [`MIN_MESH_HARMONICS`] mesh
/// harmonics below fs/2, whose [`MESH_NORMALISED`] features are therefore not judged
/// against the calibration (`stage` 0-based; `harmonics` from [`mesh_harmonics`]; `fm` the
/// mesh at the fastest speed, Hz, or cycles/sample when the sample rate is unknown, `fs_known`
/// false, and no rate can be suggested).
pub(crate) fn mesh_band_note(stage: usize, harmonics: f64, fm: f64, fs_known: bool) -> String {
    let (mesh, remedy) = if fs_known {
        (
            format!("{fm:.0} Hz"),
            format!(
                ", as does a sample rate ≥ {:.0} Hz",
                2.0 * MIN_MESH_HARMONICS * fm
            ),
        )
    } else {
        (format!("{fm:.6} cycles/sample"), String::new())
    };
    format!(
        "mesh band: fs/2 holds {harmonics:.1} harmonics of stage {}'s mesh ({mesh}), fewer \
         than the {MIN_MESH_HARMONICS:.0} every calibration record exceeds; FM0 and the energy \
         ratio, whose denominators are the mesh harmonics, are not judged for its members \
         against the calibration (a baseline of this machine at this sample rate judges \
         them{remedy})",
        stage + 1
    )
}

/// The note `diagnose` prints for a clipped record.
pub(crate) fn clipping_note(c: &Clipping) -> String {
    let rails: Vec<String> = [c.rails.0, c.rails.1]
        .iter()
        .flatten()
        .map(|&r| crate::text::decimal(r))
        .collect();
    format!(
        "clipped: {:.3} % of samples sit at the rail{} {} (a pile-up, not a tail): flat \
         tops add harmonics and floor and cap impacts, so the label is less certain than \
         its p-values say",
        100.0 * c.fraction,
        if rails.len() > 1 { "s" } else { "" },
        rails.join(" and ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 16-bit integer data (levels k/32768): a sine of 10 steps' amplitude reaches its
    /// extreme levels less often than the levels next to them (not clipped); the same sine
    /// cut at ±8 steps piles up there (clipped on both sides).
    #[test]
    fn quantised_tails_are_not_clipping_and_quantised_rails_are() {
        let q = 1.0 / 32768.0;
        let sine: Vec<f64> = (0..50_000)
            .map(|i| (10.0 * (i as f64 * 0.0123).sin()).round() * q)
            .collect();
        assert_eq!(clipping(&sine), None);
        let cut: Vec<f64> = sine.iter().map(|v| v.clamp(-8.0 * q, 8.0 * q)).collect();
        let c = clipping(&cut).unwrap();
        assert_eq!(c.rails, (Some(-8.0 * q), Some(8.0 * q)));
        // Fraction of a sine's phase with |10 sin| ≥ 7.5 (rounds to ≥ 8): 1 − (2/π)·asin(0.75).
        let expected = 1.0 - 2.0 / std::f64::consts::PI * 0.75f64.asin();
        assert!((c.fraction - expected).abs() < 0.01, "{c:?} vs {expected}");
    }

    #[test]
    fn the_band_note_names_the_stages_it_leaves_short() {
        // Two stages at 25 Hz input: meshes 100 Hz and 1000 Hz. fs = 10 kHz: band 2.5 kHz,
        // 5·100 = 500 Hz inside, 5·1000 = 5 kHz outside → only stage 2, and 20 kHz asked.
        let n = band_note(10_000.0, 25.0, &[4.0, 40.0]).unwrap();
        assert!(
            n.contains("stage 2 (mesh 1000.0 Hz)") && !n.contains("stage 1"),
            "{n}"
        );
        assert!(n.contains("≥ 20000 Hz"), "{n}");
        assert_eq!(band_note(20_000.0, 25.0, &[4.0, 40.0]), None);
    }

    #[test]
    fn one_sided_clipping_names_one_rail() {
        let x: Vec<f64> = (0..20_000)
            .map(|i| (i as f64 * 0.01).sin().min(0.9))
            .collect();
        let c = clipping(&x).unwrap();
        assert_eq!(c.rails, (None, Some(0.9)));
        assert!(
            clipping_note(&c).contains("rail 0.9 "),
            "{}",
            clipping_note(&c)
        );
    }
}
