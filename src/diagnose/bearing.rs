//! Bearing findings: envelope analysis of the band chosen by the fast kurtogram, with the
//! bearing fault families of the gearbox's `[[bearing]]` entries.
//!
//! Rule (Randall & Antoni, "Rolling element bearing diagnostics — a tutorial", MSSP 25, 2011,
//! §3–5; Smith & Randall 2015 on the CWRU data): cepstrum pre-whitening
//! ([`crate::envelope::cepstral_prewhitening`]) → fast kurtogram (Antoni 2007) with
//! nlevel = min(log₂ N − 7, 7) → its best band among those that can carry the fault
//! modulation → 4th-order Butterworth band-pass → envelope spectrum (Hann) →
//! [`crate::envelope::fault_evidence`] with its defaults (±1 % search, median floor of up to
//! 100 bins each side, shaft harmonics masked, α = 0.01 Bonferroni over the families). The
//! strongest flagged family of each bearing is the finding on that race.
//!
//! * **Pre-whitening.** A gearbox record is full of discrete lines (meshes, shafts, mains,
//!   other machines); the envelope of a band holding several of them holds their difference
//!   frequencies, which a bearing family can pick up. Whitening the spectrum (phase kept)
//!   takes their dominance away and keeps an impact train's impulsiveness.
//! * **Bands that can carry the modulation.** A band is used only when it is at least
//!   [`MIN_BAND_FUNDAMENTALS`] times as wide as the highest fault fundamental f_top searched
//!   (the envelope of a band of width B holds modulation frequencies below B only) and lies
//!   above f_top (a band holding the fault lines themselves demodulates nothing), or is the
//!   whole band 0–fs/2 (the envelope of the whole whitened record, Borghesani et al. 2013).
//!   After whitening the kurtogram's maximum is often a band at the bottom of the spectrum
//!   (CWRU IR007: 0–125 Hz, kurtosis 15.6), where the whitening lifted what the sensor's
//!   roll-off had left.
//!
//! Measured before these two rules: a healthy simulated xiao2020 record with a tone comb at
//! 37.3 Hz added at 30 % of its RMS had a rolling-element finding (band 133–267 Hz), with a
//! mains comb at 100 % an inner-race one (267–533 Hz). With them the CWRU findings are the
//! same (IR007 inner race, OR007@6 outer race, B007 outer race, normal_0 none), and 200
//! white-noise records give 2 findings (α = 0.01 per record).
//!
//! When the gear analysis has found a faulty member, the bins of its fault's envelope
//! lattice are masked too ([`super::gear_envelope`]); a finding that only the unmasked
//! analysis makes is not reported, and a note says why. The kurtogram's best band may then
//! be the gear fault's own impacts (measured: the paper's sun crack at 30 dB puts it at
//! 0–200 Hz), so the best band disjoint from it is searched as well, each at α/2
//! ([`crate::envelope::Kurtogram::best_band_outside`]): an inner-race impact train 28 dB
//! under that record, ringing at 6 kHz, was missed in 0–200 Hz and is found in
//! 5867–6400 Hz. At 34 dB under, the second band is a near-tie (kurtosis 3.06 at 6 kHz
//! against 3.05 for a band of the crack's at 2.1 kHz) and the defect is found or not with
//! the draw of its slip.

use super::decide::Finding;
use super::gear_envelope::GearEnvelopeLattice;
use crate::envelope::{
    bearing_fault_families, cepstral_prewhitening_with, envelope_spectrum_with, fast_kurtogram,
    fault_evidence_masked, line_mask, shaft_rates, strongest_first, EnvelopeParams, EvidenceParams,
    FaultEvidence,
};
use crate::gearbox::Kinematics;
use crate::spectral::{Planner, Spectrum};
use crate::{Result, Signal};

/// Narrowest kurtogram band the envelope analysis uses, in units of the highest fault
/// fundamental searched (BPFI, BPFO, 2·BSF or FTF of any bearing): the envelope of a band
/// of width B holds modulation frequencies below B only, so a narrower band cannot carry
/// the fundamental with its first harmonic, and what its envelope spectrum shows there is
/// the difference frequencies of the lines inside it.
pub const MIN_BAND_FUNDAMENTALS: f64 = 2.0;

/// Longest excerpt the bearing analysis uses, samples (2¹⁸).
pub const MAX_SAMPLES: usize = 1 << 18;

/// Bearing findings of `signal` for the bearings of `kin` (none when it has no bearings or
/// the record is too short for a 1-level kurtogram, N < 2⁸), from its first
/// `MAX_SAMPLES` (2¹⁸) samples. With `gear` (the envelope lattice of a member the gear
/// analysis found faulty) its bins are masked as well, and the notes name each finding that
/// this removed (module docs).
///
/// # Errors
/// Errors of the envelope and evidence functions (e.g. NaN samples).
pub fn bearing_findings(
    planner: &mut Planner,
    signal: &Signal,
    kin: &Kinematics,
    gear: Option<&GearEnvelopeLattice>,
) -> Result<(Vec<Finding>, Vec<String>)> {
    let families = bearing_fault_families(kin);
    if families.is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    // A bearing defect is stationary over a record: the analysis uses at most the first
    // MAX_SAMPLES samples (≈ 5 s at 51.2 kHz: envelope bins of 0.2 Hz, so the ±1 % search at
    // BPFO ≥ 20 Hz still spans ≥ 2 bins) — the kurtogram of a 60 s record would cost more
    // than the whole gear analysis.
    let all = signal.samples();
    let fs = signal.fs();
    // Pre-whitened (module docs): the gear's lines and any other tones lose their dominance,
    // an impact train keeps its impulsiveness.
    let x = &cepstral_prewhitening_with(planner, &all[..all.len().min(MAX_SAMPLES)])?;
    let max_level = ((x.len().max(2) as f64).log2().floor() as usize).saturating_sub(7);
    if max_level < 1 {
        return Ok((Vec::new(), Vec::new()));
    }
    let kg = fast_kurtogram(x, fs, max_level.min(7))?;
    // Only bands wide enough to carry the modulation searched (module docs).
    let f_top = families
        .iter()
        .map(|f| f.fundamental_hz)
        .fold(0.0, f64::max);
    let nyq = fs / 2.0;
    let wide = |a: f64, z: f64| {
        z - a >= MIN_BAND_FUNDAMENTALS * f_top && (a >= f_top || (a <= 0.0 && z >= nyq))
    };
    let best = match kg.best_band() {
        (a, z) if wide(a, z) => (a, z),
        _ => match kg.best_band_where(wide) {
            Some((a, z, _)) => (a, z),
            None => return Ok((Vec::new(), Vec::new())),
        },
    };
    let params = EvidenceParams::default();
    let shafts = shaft_rates(kin);
    let spec = envelope_of(planner, x, fs, best)?;
    let shaft_mask = line_mask(&spec, &shafts, params.mask_rel);
    let unmasked = fault_evidence_masked(&spec, &families, &shaft_mask, &params)?;
    let Some(gear) = gear else {
        return Ok((strongest_per_bearing(tagged(unmasked, best)), Vec::new()));
    };
    // Beside a gear fault the kurtogram's best band may hold the gear's own impacts, and a
    // bearing's resonance another band: the best band disjoint from it is searched too, each
    // at α/2 (Bonferroni over the two), both with the gear's envelope lattice masked.
    let mut bands = vec![(best, spec, shaft_mask)];
    if let Some((lo, hi, _)) = kg.best_band_where(|a, z| wide(a, z) && !(z > best.0 && a < best.1))
    {
        let s = envelope_of(planner, x, fs, (lo, hi))?;
        let m = line_mask(&s, &shafts, params.mask_rel);
        bands.push(((lo, hi), s, m));
    }
    let split = EvidenceParams {
        alpha: params.alpha / bands.len() as f64,
        ..params
    };
    let mut ev = Vec::new();
    let mut covered = 0.0;
    for (band, s, shaft_mask) in &bands {
        let gear_mask = gear.mask(s);
        if *band == best {
            covered =
                gear_mask.iter().filter(|m| **m).count() as f64 / gear_mask.len().max(1) as f64;
        }
        let mask: Vec<bool> = shaft_mask
            .iter()
            .zip(&gear_mask)
            .map(|(a, b)| *a || *b)
            .collect();
        ev.extend(tagged(
            fault_evidence_masked(s, &families, &mask, &split)?,
            *band,
        ));
    }
    ev.sort_by(|(a, _), (b, _)| strongest_first(a, b));
    let findings = strongest_per_bearing(ev);
    // Say what the gear's lattice took away: each finding of the best band alone, unmasked,
    // that is not made now.
    let race_of = |f: &Finding| f.what.split(';').next().unwrap_or_default().to_string();
    let notes = strongest_per_bearing(tagged(unmasked, best))
        .into_iter()
        .filter(|f| !findings.iter().any(|g| race_of(g) == race_of(f)))
        .map(|f| {
            format!(
                "bearing: {} (p {:.2e}) is not reported: the envelope lines it rests on{} lie on \
                 the {}'s fault lattice m·f + j·fc (f = {}; |j| ≤ {}), the gear fault's own \
                 modulation; that lattice covers {:.0} % of the envelope spectrum",
                f.what,
                f.p_value,
                f.found
                    .map(|hz| format!(" (found {hz:.3} Hz = {})", gear.describe(hz)))
                    .unwrap_or_default(),
                gear.member,
                gear.rates_hz
                    .iter()
                    .map(|(n, hz)| format!("{n} {hz:.3} Hz"))
                    .collect::<Vec<_>>()
                    .join(" or "),
                gear.reach,
                100.0 * covered
            )
        })
        .collect();
    Ok((findings, notes))
}

/// The envelope spectrum of `x` (rate `fs`) demodulated in `band` (Hz).
fn envelope_of(planner: &mut Planner, x: &[f64], fs: f64, band: (f64, f64)) -> Result<Spectrum> {
    let params = EnvelopeParams {
        band: Some(band),
        ..EnvelopeParams::default()
    };
    envelope_spectrum_with(planner, x, fs, &params)
}

/// Each evidence of `ev` with the band it was found in.
fn tagged(ev: Vec<FaultEvidence>, band: (f64, f64)) -> Vec<(FaultEvidence, (f64, f64))> {
    ev.into_iter().map(|e| (e, band)).collect()
}

/// One finding per bearing: its strongest flagged family (`ev` ordered by evidence, best
/// first). One localised defect gives one family; an impulsive signal lifts the others too,
/// and they are not reported as separate faults.
fn strongest_per_bearing(ev: Vec<(FaultEvidence, (f64, f64))>) -> Vec<Finding> {
    let mut seen: Vec<String> = Vec::new();
    ev.into_iter()
        .filter(|(e, _)| {
            let first = e.flagged && !seen.contains(&e.bearing);
            if e.flagged {
                seen.push(e.bearing.clone());
            }
            first
        })
        .map(|(e, (lo, hi))| Finding {
            kind: "bearing".into(),
            member: "bearing".into(),
            unit: "Hz".into(),
            what: format!(
                "{} ({}) on `{}`; envelope band {:.0}–{:.0} Hz (kurtogram)",
                race(e.kind.name()),
                e.kind.name(),
                e.bearing,
                lo,
                hi
            ),
            expected: e.expected_hz,
            found: e.found_hz,
            p_value: e.p_value,
        })
        .collect()
}

fn race(kind: &str) -> &'static str {
    match kind {
        "BPFO" => "outer race",
        "BPFI" => "inner race",
        "BSF" => "rolling element",
        _ => "cage",
    }
}
