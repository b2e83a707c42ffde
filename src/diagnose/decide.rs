//! From features and a healthy reference to a label, a confidence, a member and the evidence.

use serde::Serialize;

use super::features::Features;
use super::reference::{
    member_points_to, member_value, stage_value, Reference, MEMBER_FEATURES,
    MEMBER_FINDING_FEATURES, MEMBER_WEAR_FEATURES, SELF_REFERENCED, STAGE_FEATURES,
};

/// One piece of evidence: a feature of a member or stage against its healthy reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evidence {
    /// Member label or `stage<k>`.
    pub owner: String,
    /// Feature name (see [`super::reference::MEMBER_FEATURES`]).
    pub feature: String,
    /// Value on the feature's natural scale (moment, ratio, or −log₁₀ p for the sideband and
    /// fault-line families).
    pub value: f64,
    /// Healthy reference mean on the natural scale.
    pub reference: f64,
    /// The value at which this single feature would be flagged (natural scale), i.e. the
    /// reference quantile at the Bonferroni-corrected level.
    pub threshold: f64,
    /// One-sided p-value against the reference.
    pub p_value: f64,
    /// What the feature points to: `local fault` or `wear`.
    pub points_to: String,
}

/// A finding beyond the three labels (a bearing race fault, a misalignment).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// `bearing` or `misalignment`.
    pub kind: String,
    /// The member concerned: `bearing`, or the gear member whose shaft is misaligned.
    pub member: String,
    /// What was found, e.g. `inner race (BPFI) on bearing 6205`.
    pub what: String,
    /// Expected frequency, in `unit`: a bearing's fault frequency (Hz); for a misalignment,
    /// the member's fault rate, the spacing of its sidebands (orders of the input shaft).
    pub expected: f64,
    /// Unit of `expected` and `found`: `Hz` or `orders`.
    pub unit: String,
    /// Found frequency.
    pub found: Option<f64>,
    /// p-value of the evidence.
    pub p_value: f64,
}

/// The diagnosis of one recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// `healthy`, `cracked` (any local tooth fault: crack, broken or chipped tooth) or `worn`.
    pub label: String,
    /// Confidence in the label, 0…1 (see [`decide`]).
    pub confidence: f64,
    /// Most likely affected member (`sun`, `planet`, `ring`, `pinion`, `gear`, `bearing`), or
    /// empty when healthy without findings.
    pub member: String,
    /// Bonferroni-adjusted p-value of the strongest local-fault evidence.
    pub local_p: f64,
    /// Bonferroni-adjusted p-value of the strongest wear evidence.
    pub wear_p: f64,
    /// Evidence, strongest first (every feature compared, flagged or not).
    pub evidence: Vec<Evidence>,
    /// Findings beyond the labels.
    pub findings: Vec<Finding>,
    /// How the analysis was set up (speed source, reference, blind-mode structure).
    pub notes: Vec<String>,
}

/// `points_to` of evidence that is shown but does not enter the decision.
pub const NOT_JUDGED: &str = "wear (noise model only; judged against a baseline)";

/// The note a `cracked` or `worn` label judged against the simulator's calibration (not a
/// machine baseline) carries. The calibration's gears are ideal; a measured gearbox's
/// manufacturing errors put lines and levels on it that no calibration record has, and the
/// line tests judge significance, not size. Measured: the five healthy SpectraQuest
/// records (channel a1), given a 32/80 parallel pair at an assumed 20 kHz (`--fs 20000
/// --rpm 2783.74`: the mesh line 0.074233 cycles/sample on the 32-tooth input), are all
/// labelled cracked at confidence 1.000 from their strongest fault-line or sideband family
/// (−log₁₀ p 115–300), as are the five broken-tooth ones. Simulated records (the
/// calibration's own kind) carry the note too: the label cannot tell them apart.
pub const CALIBRATION_CAUTION: &str = "caution: judged against the simulator's calibration, \
    whose gears are ideal (no run-out, tooth-spacing or profile errors); a measured gearbox's \
    own errors add lines and levels no calibration record has, so confirm this label against \
    a baseline of the machine";

/// Family-wise significance level of the decision.
pub const ALPHA: f64 = 0.01;

fn natural(feature: &str, transformed: f64) -> f64 {
    match feature {
        "sideband" | "fault_lines" | "regular_sideband" => {
            super::reference::neg_log10_p_of_probit(transformed)
        }
        "nonsync" => transformed.exp() - 1.0,
        _ => transformed.exp(),
    }
}

/// Applies the rules (module docs of [`crate::diagnose`]) to `features` against `reference`.
///
/// Every feature gets a one-sided p-value against its healthy reference
/// ([`super::reference::Stat::p_upper`]). Local-fault features (`fm4`, `na4`, `m6a`,
/// `sideband` — except a member's with a misalignment finding, [`NARROW_FAMILY`] —,
/// `fault_lines`) are Bonferroni-combined over members × features into `local_p`;
/// wear features (per member `energy_ratio`, `fm0`, `sync_excess`; per stage
/// `harmonic_ratio`, `floor_ratio`, `subharmonic`, `floor_colour`, and `nonsync` where a
/// baseline judges it) over members × 3 + stages × features into `wear_p`. Then, at
/// family-wise level [`ALPHA`]:
///
/// * `local_p < α` and `local_p ≤ wear_p` → `cracked`, member = owner of the strongest local
///   evidence, confidence 1 − local_p;
/// * else `wear_p < α` → `worn` (also when both groups are significant and the wear group
///   more so: a worn profile that loses contact impacts and raises the local features too);
///   member = the owner of the strongest wear evidence, or for a stage feature the stage's
///   member whose FM4 is lowest relative to its reference (wear smooths, it does not add
///   impulses) — reported, with low certainty; confidence 1 − wear_p;
/// * else `healthy`, confidence = min(local_p, wear_p) · coverage clipped to [0, 1]: how
///   unremarkable the strongest evidence is, times the share of the tests counted above that
///   were made (feature measured, reference present; features the reference does not judge
///   at all are not counted): 1 for a full record; 0.30 for a 0.1 s record, too short for
///   any TSA; about a half in blind mode without a baseline.
pub fn decide(features: &Features, reference: &Reference) -> Diagnosis {
    let mut ev: Vec<Evidence> = Vec::new();
    let n_members = features.members.len();
    let n_local = (n_members * (MEMBER_FEATURES.len() - MEMBER_WEAR_FEATURES.len())).max(1) as f64;
    // Self-referenced features count only where a baseline judges them.
    let judged_self = SELF_REFERENCED
        .iter()
        .filter(|n| {
            features
                .stages
                .first()
                .is_some_and(|s| reference.get(&format!("stage{}", s.stage + 1), n).is_some())
        })
        .count();
    // Stage features the reference does not judge at all (the calibration's path-dependent
    // ones) are no tests.
    let judged_stage = STAGE_FEATURES
        .iter()
        .filter(|n| reference.judges(n))
        .count();
    let n_wear = (features.stages.len() * (judged_stage + judged_self)
        + n_members * MEMBER_WEAR_FEATURES.len())
    .max(1) as f64;
    let push = |ev: &mut Vec<Evidence>, owner: &str, name: &str, x: f64, m: f64, to: &str| {
        ev.extend(judge(reference, features.snr_db, owner, name, x, m, to));
    };
    for f in &features.members {
        for name in MEMBER_FEATURES {
            let to = member_points_to(name);
            let m = if to == "wear" { n_wear } else { n_local };
            push(&mut ev, &f.member, name, member_value(f, name), m, to);
        }
    }
    for s in &features.stages {
        let owner = format!("stage{}", s.stage + 1);
        for name in STAGE_FEATURES {
            push(&mut ev, &owner, name, stage_value(s, name), n_wear, "wear");
        }
        for name in SELF_REFERENCED {
            if reference.get(&owner, name).is_some() {
                push(&mut ev, &owner, name, stage_value(s, name), n_wear, "wear");
            } else if reference.judges(name) {
                // Without a machine baseline: shown against its own null distribution (the
                // noise model; value and threshold in −log₁₀ p, reference 0 = p of 1) but not
                // judged: a healthy planetary set run near a mesh resonance loses contact in
                // its backlash and rattles off the lattice (measured: the helicopter preset at
                // 980 r/min, dynamic sun-mesh force −158…12 504 N about a 4 968 N mean), so
                // on its own it flags 3 of 50 healthy validation cases (6 %, against 1 %
                // nominal); against a baseline of the same machine at the same speed it is
                // judged like any other feature.
                ev.push(Evidence {
                    owner: owner.clone(),
                    feature: name.to_string(),
                    value: -s.nonsync_log10_p,
                    reference: 0.0,
                    threshold: -(ALPHA / n_wear).log10(),
                    p_value: 10f64.powf(s.nonsync_log10_p),
                    points_to: NOT_JUDGED.to_string(),
                });
            }
        }
    }
    let (owners, findings): (Vec<String>, Vec<Finding>) =
        misalignment_findings(features, reference, &mut ev)
            .into_iter()
            .unzip();
    // A member with a misalignment finding has a narrow sideband family: its orders 3–6
    // carry a tenth or less of the power per line of orders 1–2. Those orders are the
    // smooth once- or twice-per-turn modulation's own harmonics (and a misaligned shaft's
    // contact-loss impacts), not the wide, flat family of a local fault (Randall 1982), so
    // its `sideband` evidence is shown but not judged. Measured before this rule: a
    // synthetic healthy 25/67 pair with 5 %, 1 % and 0.5 % amplitude modulation at 1×, 2×
    // and 3× the pinion's rate (ordinary run-out), 20 dB, 20 s, was labelled cracked at
    // confidence 1.000 from its 3rd-order sidebands (p 2e-15; dominance 169), judged against
    // the simulator's calibration, whose gears have no run-out at all.
    for e in &mut ev {
        if e.feature == "sideband" && e.points_to == "local fault" && owners.contains(&e.owner) {
            e.points_to = NARROW_FAMILY.to_string();
        }
    }
    ev.sort_by(|a, b| a.p_value.total_cmp(&b.p_value));
    let best = |to: &str, m: f64| {
        ev.iter()
            .find(|e| e.points_to == to)
            .map(|e| ((e.p_value * m).min(1.0), e.owner.clone()))
            .unwrap_or((1.0, String::new()))
    };
    let (local_p, local_owner) = best("local fault", n_local);
    let (wear_p, wear_owner) = best("wear", n_wear);
    // Both groups significant: the more significant names the fault (ties: local). A
    // profile worn deep enough to lose contact impacts and puts lines off the healthy
    // lattice, which raises the impulsiveness and fault-line features too; a severe local
    // fault changes the meshing pattern enough to raise FM0 and the energy ratio (Stewart
    // 1977). Neither group alone says which happened.
    let (label, confidence, member) = if local_p < ALPHA && local_p <= wear_p {
        ("cracked", 1.0 - local_p, short_member(&local_owner))
    } else if wear_p < ALPHA {
        // A member's own wear feature names it; a stage feature names the stage's member
        // whose FM4 is lowest relative to its reference (wear smooths, it adds no impulses).
        let member = match wear_owner.strip_prefix("stage").map(str::parse::<usize>) {
            Some(Ok(k)) => features
                .members
                .iter()
                .filter(|m| m.stage + 1 == k)
                .min_by(|a, b| {
                    let t = |m: &super::MemberFeatures| {
                        reference
                            .get(&m.member, "fm4")
                            .map(|s| s.t(member_value(m, "fm4")))
                            .unwrap_or(0.0)
                    };
                    t(a).total_cmp(&t(b))
                })
                .map(|m| short_member(&m.member))
                .unwrap_or_default(),
            _ => short_member(&wear_owner),
        };
        ("worn", 1.0 - wear_p, member)
    } else {
        // How much could be looked at: the share of the tests counted above whose feature
        // was measured (a record too short for a member's TSA, or for its floor bands, has
        // those features NaN: p 1, nothing seen, nothing shown either way).
        let measured = ev
            .iter()
            .filter(|e| e.points_to == "local fault" || e.points_to == "wear")
            .filter(|e| e.value.is_finite())
            .count() as f64;
        let coverage = (measured / (n_local + n_wear)).min(1.0);
        (
            "healthy",
            (local_p.min(wear_p) * coverage).clamp(0.0, 1.0),
            String::new(),
        )
    };
    let mut notes = vec![format!("reference: {}", reference.source)];
    let group = match label {
        "cracked" => Some("local fault"),
        "worn" => Some("wear"),
        _ => None,
    };
    notes.extend(group.and_then(|g| unresolved_member_note(&ev, g, &member)));
    if label == "cracked" {
        notes.extend(seam_note(&ev, features));
    }
    if group.is_some() && reference.sample_rate.is_none() {
        notes.push(CALIBRATION_CAUTION.to_string());
    }
    Diagnosis {
        label: label.into(),
        confidence,
        member,
        local_p,
        wear_p,
        evidence: ev,
        findings,
        notes,
    }
}

/// Standard deviations of a Gaussian's sample kurtosis (√(24/M) over M samples) within
/// which a Hann-weighted FM4 counts as a Gaussian's: a `cracked` label led by a sun's or
/// planet's FM4, NA4 or M6A whose Hann FM4 lies in that band carries a note that its impulse
/// may be seam leakage ([`crate::tsa::RevolutionWeights`]).
pub const SEAM_GAUSSIAN_SD: f64 = 4.0;

/// A note when the strongest local-fault evidence (`ev` sorted, strongest first) is a TSA
/// impulsiveness indicator (FM4, NA4, M6A) of a member whose Hann-weighted TSA has the FM4 of
/// a Gaussian (within [`SEAM_GAUSSIAN_SD`] × √(24/M) of 3): lines not synchronous with the
/// member leak into a uniform TSA as a tone that jumps at its seam, which the difference
/// signal shows as an impulse at angle 0; the Hann taper keeps them out
/// ([`crate::tsa::RevolutionWeights`]), while a tooth's impact, the same in every period,
/// passes either way. Measured (scratch): healthy sun and planet TSAs of 9 simulated
/// planetary records at 32–48 dB, FM4 4.8–15.8, Hann 2.3–3.3; of 11 cracked suns and
/// planets, 8 keep a Hann FM4 of 3.7–38. The label stands (the calibration judged it);
/// the note says what a baseline or `gearscope tsa --weights hann` would settle.
fn seam_note(ev: &[Evidence], features: &Features) -> Option<String> {
    let e = ev.iter().find(|e| e.points_to == "local fault")?;
    if !matches!(e.feature.as_str(), "fm4" | "na4" | "m6a") {
        return None;
    }
    let m = features.members.iter().find(|m| m.member == e.owner)?;
    if !(m.fm4_hann.is_finite() && m.tsa_samples > 0) {
        return None;
    }
    let band = SEAM_GAUSSIAN_SD * (24.0 / m.tsa_samples as f64).sqrt();
    ((m.fm4_hann - 3.0).abs() <= band).then(|| {
        format!(
            "caution: the {} {} that leads the evidence may be leakage, not a tooth: with \
             Hann-weighted periods its TSA's FM4 is {:.2}, a Gaussian's (3 ± {:.2}); lines not \
             synchronous with the {} (a planetary set's planet-pass sidebands) leak into an \
             unweighted TSA as an impulse at its seam, a tooth's impact would stay; confirm \
             against a baseline of the machine",
            e.owner, e.feature, m.fm4_hann, band, e.owner
        )
    })
}

/// How much stronger (ratio of p-values) the named member's evidence must be than any other
/// member's for the member to count as resolved: one decade.
pub const MEMBER_RESOLUTION: f64 = 10.0;

/// A note when another member's strongest evidence of `group` (`ev` sorted, strongest
/// first) is within [`MEMBER_RESOLUTION`] of the named `member`'s: the label stands, but
/// which member carries the fault is not resolved. Measured: a worn xiao2020 planet
/// (0.225 mm, 1500 r/min, 3 s, noise-free) raises the synchronous excess of sun and planet
/// alike (p 4.4e-9 and 4.1e-8: a profile that loses contact rattles the whole stage), and
/// the sun, whose reference is the narrower, is named; so are a worn ring and a worn sun.
fn unresolved_member_note(ev: &[Evidence], group: &str, member: &str) -> Option<String> {
    let members = ev
        .iter()
        .filter(|e| e.points_to == group && !is_stage(&e.owner));
    let named = members.clone().find(|e| short_member(&e.owner) == member)?;
    let other = members.clone().find(|e| e.owner != named.owner)?;
    (other.p_value <= MEMBER_RESOLUTION * named.p_value).then(|| {
        format!(
            "member: {} ({} p {:.1e}) and {} ({} p {:.1e}) are within {MEMBER_RESOLUTION}× of \
             each other, so which member carries the fault is not resolved",
            named.owner, named.feature, named.p_value, other.owner, other.feature, other.p_value
        )
    })
}

/// Feature `name` of `owner` at transformed value `x` against `reference` (none without
/// statistics): its one-sided p-value, and the value that a Bonferroni level α/`m` flags
/// (normal approximation of the prediction t).
fn judge(
    reference: &Reference,
    snr_db: f64,
    owner: &str,
    name: &str,
    x: f64,
    m: f64,
    to: &str,
) -> Option<Evidence> {
    let s = reference.get(owner, name)?.at(snr_db).floored_for(name);
    let z = normal_quantile_upper(ALPHA / m);
    let thr =
        s.mean + z * s.sd.max(super::reference::MIN_SD) * (1.0 + 1.0 / s.n.max(1) as f64).sqrt();
    Some(Evidence {
        owner: owner.to_string(),
        feature: name.to_string(),
        value: natural(name, x),
        reference: natural(name, s.mean),
        threshold: natural(name, thr),
        p_value: s.p_upper(x),
        points_to: to.to_string(),
    })
}

/// Least [`super::MemberFeatures::regular_dominance`] of a misalignment finding: the regular
/// sidebands carry ≥ 10 × the power per line of orders 3–6. Eccentricity and misalignment
/// give a narrow group of low-order sidebands, a local fault a wide, flat one (Randall 1982,
/// "A new method of modeling gear faults", J. Mech. Des. 104). Measured: healthy simulated
/// xiao2020 and helicopter records 1.0–2.5, a sun crack 1.6–2.4; a sun offset of 0.1–0.3 mm
/// or a 0.3° tilt 20–510.
pub const DOMINANCE: f64 = 10.0;

/// What a misalignment finding's evidence points to (not a label).
pub const MISALIGNMENT: &str = "misalignment (finding)";

/// `points_to` of a member's `sideband` evidence when the member has a misalignment finding:
/// its family is narrow ([`DOMINANCE`]), so the orders beyond the regular ones are the
/// misalignment's, not a local fault's, and are not judged.
pub const NARROW_FAMILY: &str = "misalignment (narrow family; not judged)";

/// Misalignment findings: a member whose regular sidebands (orders 1 and 2 of its fault
/// rate about the mesh harmonics, [`super::MemberFeatures::regular_sideband_log10_p`]) stand
/// above its healthy reference, Bonferroni over the members at [`ALPHA`], and dominate the
/// higher orders ([`DOMINANCE`]). An eccentric or
/// misaligned shaft modulates every mesh of its member once (offset) or twice (tilt) per
/// turn, which puts its power in those orders (DIGEST §3: a shaft offset gives strong 1× and
/// 2× components); the local-fault sideband and lattice features leave them out
/// ([`super::REGULAR_ORDER`]), so a misalignment is not read as a crack. The evidence is
/// added to `ev` (pointing to [`MISALIGNMENT`], outside the label's groups), unsorted:
/// [`decide`] sorts all of it once.
fn misalignment_findings(
    features: &Features,
    reference: &Reference,
    ev: &mut Vec<Evidence>,
) -> Vec<(String, Finding)> {
    let name = MEMBER_FINDING_FEATURES[0];
    let m = features.members.len().max(1) as f64;
    let mut out = Vec::new();
    for f in &features.members {
        let x = member_value(f, name);
        let Some(e) = judge(
            reference,
            features.snr_db,
            &f.member,
            name,
            x,
            m,
            MISALIGNMENT,
        ) else {
            continue;
        };
        let p_adj = (e.p_value * m).min(1.0);
        if p_adj < ALPHA && f.regular_dominance >= DOMINANCE {
            out.push((
                f.member.clone(),
                Finding {
                    kind: "misalignment".into(),
                    member: short_member(&f.member),
                    unit: "orders".into(),
                    what: format!(
                        "{}: 1st- and 2nd-order sidebands of its rate about the mesh harmonics, \
                     {:.0} × the power of orders 3–6 (an eccentric or misaligned shaft; \
                     −log₁₀ p {:.1} against the reference's {:.1})",
                        f.member, f.regular_dominance, e.value, e.reference
                    ),
                    expected: f.fault_order,
                    found: None,
                    p_value: p_adj,
                },
            ));
        }
        ev.push(e);
    }
    out
}

/// `stage2.pinion` → `pinion`.
/// Whether an evidence owner is a stage (`stage<k>`) rather than a member (`stage<k>.gear`).
fn is_stage(owner: &str) -> bool {
    owner
        .strip_prefix("stage")
        .is_some_and(|k| k.parse::<usize>().is_ok())
}

fn short_member(label: &str) -> String {
    label.rsplit('.').next().unwrap_or(label).to_string()
}

/// Upper-tail standard normal quantile z with P(Z > z) = p (statrs' inverse CDF).
fn normal_quantile_upper(p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::new(0.0, 1.0)
        .map(|n| n.inverse_cdf(1.0 - p.clamp(1e-300, 0.5)))
        .unwrap_or(3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(owner: &str, p: f64, to: &str) -> Evidence {
        Evidence {
            owner: owner.into(),
            feature: "sync_excess".into(),
            value: 0.0,
            reference: 0.0,
            threshold: 0.0,
            p_value: p,
            points_to: to.into(),
        }
    }

    #[test]
    fn a_member_is_unresolved_only_within_a_decade_of_another() {
        // Sorted strongest first, as `decide` has them; stage features name no member.
        let near = [
            ev("stage1", 1e-12, "wear"),
            ev("sun", 1e-9, "wear"),
            ev("planet", 9e-9, "wear"),
        ];
        let n = unresolved_member_note(&near, "wear", "sun").unwrap();
        assert!(n.contains("sun (sync_excess p 1.0e-9) and planet"), "{n}");
        let far = [ev("sun", 1e-9, "wear"), ev("planet", 1.1e-8, "wear")];
        assert!(unresolved_member_note(&far, "wear", "sun").is_none());
        // Another group's evidence does not count.
        let other = [ev("sun", 1e-9, "wear"), ev("planet", 2e-9, "local fault")];
        assert!(unresolved_member_note(&other, "wear", "sun").is_none());
        // Two stages' members of one kind are two members.
        let two = [
            ev("stage1.gear", 1e-9, "wear"),
            ev("stage2.gear", 2e-9, "wear"),
        ];
        assert!(unresolved_member_note(&two, "wear", "gear").is_some());
    }
}
