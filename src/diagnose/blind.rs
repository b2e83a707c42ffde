//! Blind mode: when the gearbox is not known, find the structure the signal itself shows — the
//! dominant mesh-like line, the shaft it belongs to, its tooth count — and describe it as one
//! gear member so the usual features apply.
//!
//! Rule (physical basis: a gear mesh produces a line at fm = Z·f_shaft with harmonics, and a
//! local fault on that gear repeats once per shaft turn, giving lines at multiples of f_shaft in
//! the envelope and sidebands fm ± k·f_shaft; McFadden & Smith 1985, Randall 1982):
//!
//! 1. fm: of the 8 largest spectrum peaks above 50 bins whose 2nd and 3rd harmonics both stand
//!    ≥ 3× above their local median floor (a mesh has harmonics; a resonance or an electrical
//!    line usually not), the one whose series A(f) + A(2f) + A(3f) + A(4f) is largest (a
//!    harmonic of the mesh has a poorer series). If none is mesh-like the record is refused:
//!    white noise makes one of the 8 peaks mesh-like with probability ≈ 8·(5·e^(−9 ln 2))²
//!    < 10⁻³ (a Hann bin's A² is exponential, its median ln 2 times its mean, and a 3×
//!    amplitude ratio is 9× in power, over ≤ 5 bins), so the largest peak of a record
//!    without one is not a mesh, and a label built on it would rest on nothing.
//! 2. f_shaft: candidates are the 12 largest peaks of the envelope spectrum (whole band) and of
//!    the spectrum below fm/6, and the spacings of the 6 largest peaks within ±fm/6 of fm; a
//!    candidate c is kept when fm/c is within 0.5 % of an integer Z with 8 ≤ Z ≤ 400. Among
//!    those with ≥ 20 periods in the record, the **longest period** whose harmonics k·c,
//!    k = 1…10, are well present in the envelope spectrum (≥ 7 of 10 above 3× their floor) wins:
//!    the TSA then averages over a true common period of the mesh and of the other lines (a
//!    false sub-multiple has only every other harmonic present); if none reaches 7, the best
//!    score, provided it is at least [`MIN_SHAFT_HARMONICS`]; else the record is refused (no
//!    shaft modulates the mesh, so no period to average over is evidenced).
//! 3. f_shaft := fm / Z (exact tooth relation), member `gear` with Z teeth averaged over one
//!    shaft turn.
//! 4. The mate, reported in the notes: a mesh has two shafts, and fm is a multiple of both.
//!    Of the other candidates c' = fm / Z' (Z' integer as in step 2, Z' ≠ Z), faster than
//!    f_shaft and not a harmonic of it (c'/f_shaft not an integer: a harmonic's own
//!    harmonics are the shaft's), with ≥ 7 of their 10 harmonics in the envelope, the longest
//!    period. It is not analysed as a member: on the SpectraQuest records (their 80-tooth
//!    gear's mate has 32 teeth), a second member made the gear's fault lines — integer
//!    orders, once the mate's multiples were masked — swing with load beyond a one-load
//!    baseline, and the healthy 40 %-load record was labelled cracked (issue-7 notes).
//!
//! Without a sample rate, frequencies are in cycles per sample (fs = 1) and say so.

use super::features::line;
use super::members::GearMember;
use crate::envelope::envelope_spectrum_with;
use crate::envelope::EnvelopeParams;
use crate::spectral::Spectrum;
use crate::spectral::{amplitude_spectrum_with, find_peaks, AmplitudeScaling, Planner, Window};
use crate::{Error, Result, Signal};

/// Fewest of a candidate shaft's 10 envelope harmonics that must stand ≥ 3× over their
/// local floor for the shaft to count as found. Under white noise each does so with
/// probability ≈ 5·e^(−9 ln 2) ≈ 0.01 (module docs, step 1), so 3 of 10 by chance has
/// probability ≈ C(10, 3)·10⁻⁶ ≈ 1.2·10⁻⁴ per candidate, < 0.5 % over the ≤ 31 candidates.
pub const MIN_SHAFT_HARMONICS: usize = 3;

/// The structure found in a signal.
#[derive(Debug, Clone, PartialEq)]
pub struct BlindStructure {
    /// Mesh-like line, Hz (cycles/sample when fs was unknown).
    pub mesh_hz: f64,
    /// Shaft rate, Hz, = mesh_hz / teeth.
    pub shaft_hz: f64,
    /// Teeth.
    pub teeth: u32,
    /// Teeth of the mate (step 4 of the rule), when found.
    pub mate_teeth: Option<u32>,
    /// The member to analyse (orders of the found shaft).
    pub member: GearMember,
    /// What was found, for the evidence notes.
    pub notes: Vec<String>,
}

fn local_ratio(s: &Spectrum, f: f64) -> f64 {
    let res = s.resolution;
    let (lo, hi) = s.band_indices(f - 2.0 * res, f + 2.0 * res);
    if hi <= lo {
        return 0.0;
    }
    let peak = s.values[lo..hi].iter().copied().fold(0.0, f64::max);
    let (flo, _) = s.band_indices(f - 60.0 * res, f);
    let (_, fhi) = s.band_indices(f, f + 60.0 * res);
    let mut fl: Vec<f64> = s.values[flo..fhi].to_vec();
    if fl.len() < 10 {
        return 0.0;
    }
    fl.sort_by(f64::total_cmp);
    peak / fl[fl.len() / 2].max(f64::MIN_POSITIVE)
}

/// Step 1 of the rule: the dominant mesh-like line, and the spectrum it was found in.
///
/// # Errors
/// As [`discover`].
pub fn mesh_line(planner: &mut Planner, signal: &Signal) -> Result<(f64, Spectrum)> {
    signal.require_len(4096, "blind structure discovery")?;
    let spec = amplitude_spectrum_with(
        planner,
        signal.samples(),
        signal.fs(),
        Window::Hann,
        AmplitudeScaling::Peak,
    )?;
    let res = spec.resolution;
    let peaks = find_peaks(&spec, 8, Some((50.0 * res, signal.fs() / 6.0)));
    // Mesh-like: 2nd and 3rd harmonics both ≥ 3× their local floor. Of those, the one whose
    // harmonic series k·f, k = 1…4, carries the most amplitude (a harmonic 2f of the mesh has
    // a poorer series: 3f, 5f… are missing from it).
    let mesh_like =
        |f: f64| local_ratio(&spec, 2.0 * f) >= 3.0 && local_ratio(&spec, 3.0 * f) >= 3.0;
    let series = |f: f64| -> f64 {
        (1..=4)
            .map(|k| line(&spec, k as f64 * f, 2.0 * spec.resolution))
            .sum()
    };
    let fm = peaks
        .iter()
        .filter(|p| mesh_like(p.frequency))
        .max_by(|a, b| series(a.frequency).total_cmp(&series(b.frequency)))
        .map(|p| p.frequency)
        .ok_or_else(|| {
            Error::invalid(
                "signal",
                format!(
                    "no mesh-like line: none of the {} largest spectral peaks has both its 2nd \
                     and 3rd harmonics 3× over their floor, so blind mode finds no gear mesh to \
                     analyse (give --gearbox if the machine is known)",
                    peaks.len()
                ),
            )
        })?;
    Ok((fm, spec))
}

/// Finds the mesh line, the shaft and its tooth count in `signal` (rules in the module docs).
///
/// # Errors
/// [`Error::TooShort`] below 4096 samples; [`Error::InvalidParameter`] naming `signal` when
/// no mesh-like line is found, or no shaft whose multiple it is with at least
/// [`MIN_SHAFT_HARMONICS`] harmonics in the envelope.
pub fn discover(planner: &mut Planner, signal: &Signal) -> Result<BlindStructure> {
    let (fm, spec) = mesh_line(planner, signal)?;
    let (x, fs, res) = (signal.samples(), signal.fs(), spec.resolution);
    let env = envelope_spectrum_with(planner, x, fs, &EnvelopeParams::default())?;
    let mut cands: Vec<f64> = find_peaks(&env, 12, Some((10.0 * env.resolution, fm / 6.0)))
        .iter()
        .map(|p| p.frequency)
        .collect();
    cands.extend(
        find_peaks(&spec, 12, Some((10.0 * res, fm / 6.0)))
            .iter()
            .map(|p| p.frequency),
    );
    cands.extend(
        find_peaks(&spec, 7, Some((fm * 5.0 / 6.0, fm * 7.0 / 6.0)))
            .iter()
            .map(|p| (p.frequency - fm).abs())
            .filter(|d| *d > 3.0 * res),
    );
    // Candidate shafts of the mesh: (harmonics present of 10, rate, teeth).
    let shafts: Vec<(usize, f64, u32)> = cands
        .iter()
        .filter_map(|&c| {
            let z = fm / c;
            let zr = z.round();
            if !(8.0..=400.0).contains(&zr) || (z - zr).abs() > 0.005 * zr {
                return None;
            }
            let shaft = fm / zr;
            if shaft * x.len() as f64 / fs < 20.0 {
                return None; // fewer than 20 periods in the record: too few to average
            }
            let score = (1..=10)
                .filter(|&k| local_ratio(&env, k as f64 * shaft) > 3.0)
                .count();
            Some((score, shaft, zr as u32))
        })
        .collect();
    let mut best: Option<(usize, f64, u32)> = None;
    for &(score, shaft, z) in &shafts {
        // The longest period whose harmonics are well present (≥ 7 of 10); else the best.
        let better = match best {
            None => true,
            Some((s, f, _)) => (score >= 7 && (s < 7 || shaft < f / 1.001)) || (s < 7 && score > s),
        };
        if better {
            best = Some((score, shaft, z));
        }
    }
    let (score, shaft, teeth) = best.filter(|b| b.0 >= MIN_SHAFT_HARMONICS).ok_or_else(|| {
        Error::invalid(
            "signal",
            format!(
                "no shaft rate found whose multiple is the mesh-like line at {fm:.6} and \
                     whose harmonics stand in the envelope ({} of 10 at best, \
                     {MIN_SHAFT_HARMONICS} needed); give --gearbox if the machine is known",
                best.map_or(0, |b| b.0)
            ),
        )
    })?;
    // Step 4: the mate, the longest other period of the mesh that is not a harmonic.
    let mate = shafts
        .iter()
        .filter(|&&(sc, c, _)| {
            // Faster than the shaft (so not the shaft itself) and not one of its harmonics.
            let r = c / shaft;
            sc >= 7 && r > 1.001 && (r - r.round()).abs() > 1e-3 * r
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .copied();
    let unit = if fs == 1.0 { "cycles/sample" } else { "Hz" };
    let mut notes = vec![
        format!(
            "blind mode (no gearbox given): dominant mesh-like line {fm:.6} {unit} (harmonics 2, 3 present)"
        ),
        format!(
            "shaft {shaft:.7} {unit} = mesh / {teeth} teeth ({score} of 10 shaft harmonics in the envelope); one member `gear` averaged per shaft turn"
        ),
    ];
    if let Some((sc, c, z)) = mate {
        notes.push(format!(
            "its mate {c:.7} {unit} = mesh / {z} teeth ({sc} of 10 harmonics in the envelope); not analysed"
        ));
    }
    Ok(BlindStructure {
        mesh_hz: fm,
        shaft_hz: shaft,
        teeth,
        mate_teeth: mate.map(|m| m.2),
        member: GearMember {
            stage: 0,
            member: "gear".into(),
            teeth,
            period_order: 1.0,
            fault_order: 1.0,
            mesh_order: teeth as f64,
            modulation_order: None,
        },
        notes,
    })
}
