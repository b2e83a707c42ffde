//! Bearing findings: envelope analysis of the band chosen by the fast kurtogram, with the
//! bearing fault families of the gearbox's `[[bearing]]` entries.
//!
//! Rule (Randall & Antoni, "Rolling element bearing diagnostics — a tutorial", MSSP 25, 2011,
//! §4–5; Smith & Randall 2015 on the CWRU data): fast kurtogram (Antoni 2007) with
//! nlevel = min(log₂ N − 7, 7) → 4th-order Butterworth band-pass of its best band → envelope
//! spectrum (Hann) → [`crate::envelope::fault_evidence`] with its defaults (±1 % search,
//! median floor of 100 bins each side, shaft harmonics masked, α = 0.01 Bonferroni over the
//! families). The strongest flagged family of each bearing is the finding on that race.
//!
//! When the gear analysis has found a faulty member, the bins of its fault's envelope
//! lattice are masked too ([`super::gear_envelope`]); a finding that only the unmasked
//! analysis makes is not reported, and a note says why.

use super::decide::Finding;
use super::gear_envelope::GearEnvelopeLattice;
use crate::envelope::{
    bearing_fault_families, envelope_spectrum_with, fast_kurtogram, fault_evidence_masked,
    line_mask, shaft_rates, EnvelopeParams, EvidenceParams, FaultEvidence,
};
use crate::gearbox::Kinematics;
use crate::spectral::Planner;
use crate::{Result, Signal};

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
    let x = &all[..all.len().min(MAX_SAMPLES)];
    let fs = signal.fs();
    let max_level = ((x.len().max(2) as f64).log2().floor() as usize).saturating_sub(7);
    if max_level < 1 {
        return Ok((Vec::new(), Vec::new()));
    }
    let kg = fast_kurtogram(x, fs, max_level.min(7))?;
    let params = EnvelopeParams {
        band: Some(kg.best_band()),
        ..EnvelopeParams::default()
    };
    let spec = envelope_spectrum_with(planner, x, fs, &params)?;
    let params = EvidenceParams::default();
    let shaft_mask = line_mask(&spec, &shaft_rates(kin), params.mask_rel);
    let (lo, hi) = kg.best_band();
    let judged = |mask: &[bool]| -> Result<Vec<Finding>> {
        let ev = fault_evidence_masked(&spec, &families, mask, &params)?;
        Ok(strongest_per_bearing(ev, lo, hi))
    };
    let Some(gear) = gear else {
        return Ok((judged(&shaft_mask)?, Vec::new()));
    };
    let gear_mask = gear.mask(&spec, 0.0);
    let mask: Vec<bool> = shaft_mask
        .iter()
        .zip(&gear_mask)
        .map(|(a, b)| *a || *b)
        .collect();
    let findings = judged(&mask)?;
    let covered = gear_mask.iter().filter(|m| **m).count() as f64 / gear_mask.len().max(1) as f64;
    // Say what the gear's lattice took away: each finding it removed.
    let notes = judged(&shaft_mask)?
        .into_iter()
        .filter(|f| !findings.iter().any(|g| g.what == f.what))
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

/// One finding per bearing: its strongest flagged family (`fault_evidence` orders by
/// evidence, best first). One localised defect gives one family; an impulsive signal lifts
/// the others too, and they are not reported as separate faults.
fn strongest_per_bearing(ev: Vec<FaultEvidence>, lo: f64, hi: f64) -> Vec<Finding> {
    let mut seen: Vec<String> = Vec::new();
    ev.into_iter()
        .filter(|e| {
            let first = e.flagged && !seen.contains(&e.bearing);
            if e.flagged {
                seen.push(e.bearing.clone());
            }
            first
        })
        .map(|e| Finding {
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
