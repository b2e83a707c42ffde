//! The diagnosis of one recording: set up the members and the shaft angle, compute features
//! (whole record, or segments matched to a baseline), compare with the reference, add bearing
//! findings.

use super::bearing::bearing_findings;
use super::blind::{discover, mesh_line};
use super::decide::{decide, Diagnosis};
use super::dither::dither_to;
use super::features::{
    compute_features_with, fastest_input_hz, Features, MemberFeatures, StageFeatures,
};
use super::gear_envelope::GearEnvelopeLattice;
use super::members::{bearing_orders, gear_members, GearMember};
use super::quality::{
    band_note, clipping, clipping_note, few_periods_note, mesh_band_note, mesh_harmonics,
    require_vibration, MESH_NORMALISED, MIN_MESH_HARMONICS, TSA_INDICATORS,
};
use super::reference::Reference;
use super::speed::{check_speed, healthy_comb, order_comb_lines, MIN_LINES, WIDE_MIN_LINES};
use crate::gearbox::{Gearbox, Kinematics};
use crate::order::{process_tach, ShaftAngle, TachParams};
use crate::spectral::Planner;
use crate::text::decimal;
use crate::{Error, Result, Signal};

/// How the input-shaft speed is known.
#[derive(Debug, Clone)]
pub enum Speed {
    /// Constant input speed, r/min.
    Rpm(f64),
    /// A tach signal of the input shaft with `pulses_per_rev` pulses per turn.
    Tach {
        /// The tach channel (same time base as the vibration).
        signal: Signal,
        /// Pulses per revolution.
        pulses_per_rev: usize,
    },
}

/// What is analysed: the members, the input-shaft angle, the kinematics (for bearings).
#[derive(Debug, Clone)]
pub struct Setup {
    /// Toothed members.
    pub members: Vec<GearMember>,
    /// Input-shaft angle over the record.
    pub angle: ShaftAngle,
    /// Kinematics at the mean speed (`None` in blind mode).
    pub kinematics: Option<Kinematics>,
    /// Teeth of the blind-mode member (to match a baseline's structure).
    pub blind_teeth: Option<u32>,
    /// Whether the record fails to show the gearbox's healthy lines at the speed used: a
    /// nominal speed [`SpeedCheck::unconfirmed`](super::SpeedCheck::unconfirmed), or a tach
    /// whose rate fewer than [`MIN_LINES`](super::MIN_LINES) comb lines confirm, in Hz or in
    /// orders ([`super::order_comb_lines`]). A healthy label then rests on tests that could
    /// not have seen a fault either, a fault label on features of something else, and
    /// [`diagnose_with`] gives either confidence 0.
    pub lines_unconfirmed: bool,
    /// How the setup was obtained.
    pub notes: Vec<String>,
}

/// Builds the [`Setup`] of `signal`.
///
/// * gearbox known: its members; speed from `speed` (required);
/// * gearbox unknown: blind mode ([`super::blind::discover`]); with `blind_teeth` given (a
///   baseline's structure), the shaft is taken as the mesh line / that tooth count.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `speed` when a gearbox is given without a speed or
/// the speed puts every stage's mesh above fs/2, or
/// `gearbox` for a gearbox without toothed members and without bearings; naming the signal
/// when it is constant ([`require_vibration`]); errors of tach processing and blind
/// discovery.
pub fn setup(
    planner: &mut Planner,
    signal: &Signal,
    gearbox: Option<&Gearbox>,
    speed: Option<&Speed>,
    blind_teeth: Option<u32>,
) -> Result<Setup> {
    require_vibration(signal)?;
    let duration = signal.duration();
    match gearbox {
        Some(g) => {
            let members = gear_members(g)?;
            let (angle, note, lines_unconfirmed) =
                match speed {
                    Some(Speed::Rpm(rpm)) => {
                        if !(rpm.is_finite() && *rpm > 0.0) {
                            return Err(Error::invalid("rpm", format!("must be > 0, got {rpm}")));
                        }
                        // A nominal speed checked against the record's healthy lines.
                        let comb = stage_combs(&members);
                        let c = check_speed(planner, signal, rpm / 60.0, &comb)?;
                        (
                            ShaftAngle::constant(c.hz, duration)?,
                            format!("speed: constant {rpm:.1} r/min given; {}", c.note),
                            c.unconfirmed,
                        )
                    }
                    Some(Speed::Tach {
                        signal: tach,
                        pulses_per_rev,
                    }) => {
                        let params = TachParams {
                            pulses_per_rev: *pulses_per_rev,
                            ..TachParams::default()
                        };
                        let a = process_tach(tach, &params)?.angle()?;
                        let (t0, t1) = a.span();
                        let mean = (a.revolutions_at(t1) - a.revolutions_at(t0)) / (t1 - t0);
                        let seen = check_tach_against_comb(
                            planner,
                            signal,
                            &a,
                            &stage_combs(&members),
                            *pulses_per_rev,
                        )?;
                        let mut note = format!("speed: tach, mean {:.1} r/min", mean * 60.0);
                        if !seen {
                            note.push_str(&format!(
                                "; NOT CONFIRMED by the record: fewer than {MIN_LINES} of the \
                                 gearbox's healthy lines stand 20 dB over their floor at the \
                                 tach's rate, in its spectrum or its order spectrum"
                            ));
                        }
                        (a, note, !seen)
                    }
                    None => return Err(Error::invalid(
                        "speed",
                        "a gearbox needs the input speed (--rpm, --tach-channel or the sidecar)",
                    )),
                };
            let (t0, t1) = angle.span();
            let mean_hz = (angle.revolutions_at(t1) - angle.revolutions_at(t0)) / (t1 - t0);
            let kin = Kinematics::compute(g, mean_hz)?;
            require_a_mesh_in_band(&members, mean_hz, signal.fs())?;
            if members.is_empty() && kin.bearings.is_empty() {
                return Err(Error::invalid(
                    "gearbox",
                    format!("`{}` has neither gears nor bearings to diagnose", g.name),
                ));
            }
            Ok(Setup {
                members,
                angle,
                kinematics: Some(kin),
                blind_teeth: None,
                lines_unconfirmed,
                notes: vec![format!("gearbox: {}", g.name), note],
            })
        }
        None => {
            let (member, shaft, notes) = match blind_teeth {
                None => {
                    let b = discover(planner, signal)?;
                    (b.member, b.shaft_hz, b.notes)
                }
                Some(z) => {
                    let (fm, _) = mesh_line(planner, signal)?;
                    let b = GearMember {
                        stage: 0,
                        member: "gear".into(),
                        teeth: z,
                        period_order: 1.0,
                        fault_order: 1.0,
                        mesh_order: z as f64,
                        modulation_order: None,
                    };
                    (
                        b,
                        fm / z as f64,
                        vec![format!(
                            "blind mode, baseline structure: mesh line {fm:.6}, shaft = mesh / {z}"
                        )],
                    )
                }
            };
            let teeth = member.teeth;
            Ok(Setup {
                members: vec![member],
                angle: ShaftAngle::constant(shaft, duration)?,
                kinematics: None,
                blind_teeth: Some(teeth),
                lines_unconfirmed: false,
                notes,
            })
        }
    }
}

/// Features of `signal` over consecutive segments of `segment_samples` (the whole record
/// when `None` or longer than the record). Each segment gets its own [`Setup`] speed
/// (constant-speed and blind setups are re-derived on the segment; a tach angle is shared).
///
/// # Errors
/// Those of [`super::compute_features`].
pub fn segment_features(
    planner: &mut Planner,
    signal: &Signal,
    setup: &Setup,
    segment_samples: Option<usize>,
) -> Result<Vec<Features>> {
    let n = signal.len();
    let seg = segment_samples.unwrap_or(n).clamp(1, n);
    let count = (n / seg).max(1);
    if count == 1 {
        // The whole record: no copy, and the setup's own angle.
        return Ok(vec![compute_features_with(
            planner,
            signal,
            &setup.angle,
            &setup.members,
            &side_orders(setup),
        )?]);
    }
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let (a, b) = (i * seg, if i + 1 == count { n } else { (i + 1) * seg });
        let part = Signal::named(
            signal.name(),
            signal.samples()[a..b].to_vec(),
            signal.fs(),
            signal.unit(),
        )?;
        let t0 = a as f64 / signal.fs();
        let angle = shifted(&setup.angle, t0, part.duration())?;
        out.push(compute_features_with(
            planner,
            &part,
            &angle,
            &setup.members,
            &side_orders(setup),
        )?);
    }
    Ok(out)
}

/// The bearing rates of the setup's gearbox ([`bearing_orders`]); none in blind mode.
fn side_orders(setup: &Setup) -> Vec<f64> {
    setup
        .kinematics
        .as_ref()
        .map(bearing_orders)
        .unwrap_or_default()
}

/// The angle of a segment starting at `t0` (s), re-based to start at time 0: a constant
/// speed restarts at angle 0 (as for the whole record), any other angle is shifted exactly.
fn shifted(a: &ShaftAngle, t0: f64, duration: f64) -> Result<ShaftAngle> {
    let (s0, s1) = a.span();
    let (h0, h1) = (a.min_hz(s0, s1), a.max_hz(s0, s1));
    if (h1 - h0).abs() <= 1e-12 * h0.abs() {
        return ShaftAngle::constant(a.hz_at(t0), duration);
    }
    Ok(a.shifted(t0))
}

/// Median of the finite values of `v` (mean of the middle two for an even count), NaN when
/// none are finite.
pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len();
    if m % 2 == 1 {
        v[m / 2]
    } else {
        0.5 * (v[m / 2 - 1] + v[m / 2])
    }
}

/// Feature-wise median of several segments' features (same members and stages).
pub fn median_features(parts: &[Features]) -> Features {
    let first = &parts[0];
    let med = |f: &dyn Fn(&Features) -> f64| median(parts.iter().map(f).collect());
    let members = (0..first.members.len())
        .map(|i| {
            let g = |f: &dyn Fn(&MemberFeatures) -> f64| med(&|p: &Features| f(&p.members[i]));
            MemberFeatures {
                member: first.members[i].member.clone(),
                stage: first.members[i].stage,
                teeth: first.members[i].teeth,
                fault_order: first.members[i].fault_order,
                revolutions: first.members[i].revolutions,
                fm4: g(&|m| m.fm4),
                m6a: g(&|m| m.m6a),
                na4: g(&|m| m.na4),
                fm0: g(&|m| m.fm0),
                energy_ratio: g(&|m| m.energy_ratio),
                sideband_log10_p: g(&|m| m.sideband_log10_p),
                regular_sideband_log10_p: g(&|m| m.regular_sideband_log10_p),
                regular_dominance: g(&|m| m.regular_dominance),
                sideband_lines: first.members[i].sideband_lines,
                sync_excess: g(&|m| m.sync_excess),
                fault_lines_log10_p: g(&|m| m.fault_lines_log10_p),
                fm4_hann: g(&|m| m.fm4_hann),
                tsa_samples: first.members[i].tsa_samples,
            }
        })
        .collect();
    let stages = (0..first.stages.len())
        .map(|i| {
            let g = |f: &dyn Fn(&StageFeatures) -> f64| med(&|p: &Features| f(&p.stages[i]));
            StageFeatures {
                stage: first.stages[i].stage,
                mesh_order: first.stages[i].mesh_order,
                mesh_amplitude: g(&|s| s.mesh_amplitude),
                harmonic_ratio: g(&|s| s.harmonic_ratio),
                floor_ratio: g(&|s| s.floor_ratio),
                subharmonic_ratio: g(&|s| s.subharmonic_ratio),
                nonsync_log10_p: g(&|s| s.nonsync_log10_p),
                nonsync_ratio: g(&|s| s.nonsync_ratio),
                nonsync_order: g(&|s| s.nonsync_order),
                floor_colour: g(&|s| s.floor_colour),
            }
        })
        .collect();
    Features {
        revolutions: med(&|p: &Features| p.revolutions),
        members,
        stages,
        snr_db: med(&|p: &Features| p.snr_db),
    }
}

/// Features not judged in blind mode without a baseline (see [`diagnose_with`]).
pub const BLIND_UNJUDGED: [&str; 8] = [
    "sideband",
    "regular_sideband",
    "fault_lines",
    "harmonic_ratio",
    "floor_ratio",
    "subharmonic",
    "floor_colour",
    "nonsync",
];

/// Diagnoses `signal` with `setup` against `reference`. In blind mode without a baseline
/// (`segment_samples` = `None`) the `BLIND_UNJUDGED` features are not judged. With `segment_samples` (a baseline
/// reference built from segments of that length), the record is analysed in segments of the
/// same length and the feature-wise median is compared, so that record and reference average
/// the same number of revolutions. A clipped record ([`super::clipping`]) gets a note, and so
/// does one whose lattice band ends below a stage's 5th mesh harmonic ([`super::band_note`]).
/// Against the calibration (no `segment_samples`), a stage with fewer than
/// [`super::MIN_MESH_HARMONICS`] mesh harmonics below fs/2 has its
/// [`super::MESH_NORMALISED`] features left unjudged, with a note.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the signal when it is constant
/// ([`require_vibration`]), or naming `baseline` when the reference is a machine baseline
/// ([`Reference::sample_rate`]) recorded at another sample rate; those of
/// [`segment_features`] and of the bearing analysis.
pub fn diagnose_with(
    planner: &mut Planner,
    signal: &Signal,
    setup: &Setup,
    reference: &Reference,
    segment_samples: Option<usize>,
) -> Result<Diagnosis> {
    require_vibration(signal)?;
    if let Some(fs) = reference
        .sample_rate
        .filter(|&fs| !same_rate(fs, signal.fs()))
    {
        // Measured: the README healthy fixture decimated to 10.24 kHz, against a baseline of
        // itself at 20.48 kHz, reads as worn (ring synchronous excess 130 against 40).
        return Err(Error::invalid(
            "baseline",
            format!(
                "recorded at {} Hz, this record at {} Hz: every feature depends on the analysed \
                 band, so a record is judged only against a baseline at its own rate (resample \
                 one of them, or give a baseline recorded at {} Hz)",
                decimal(fs),
                decimal(signal.fs()),
                decimal(signal.fs())
            ),
        ));
    }
    // Against the calibration, a record cleaner than its cleanest records is brought down to
    // their SNR (`dither`); a machine baseline shares the record's noise.
    let dithered = match reference.snr_db_max {
        Some(top) => dither_to(planner, signal, top)?,
        None => None,
    };
    let dither_note = dithered.as_ref().map(|(_, n)| n.clone());
    let (original, signal) = (signal, dithered.as_ref().map_or(signal, |(s, _)| s));
    let mut d = if setup.members.is_empty() {
        Diagnosis {
            label: "healthy".into(),
            confidence: 1.0,
            member: String::new(),
            local_p: 1.0,
            wear_p: 1.0,
            evidence: Vec::new(),
            findings: Vec::new(),
            notes: vec!["no toothed member: bearing analysis only".into()],
        }
    } else {
        gear_diagnosis(planner, signal, setup, reference, segment_samples)?
    };
    let mut notes = setup.notes.clone();
    notes.extend(dither_note);
    notes.extend(clipping(original.samples()).map(|c| clipping_note(&c)));
    if setup.blind_teeth.is_none() && !setup.members.is_empty() {
        let max_hz = fastest_input_hz(signal, &setup.angle);
        notes.extend(band_note(
            signal.fs(),
            max_hz,
            &stage_mesh_orders(&setup.members),
        ));
    }
    notes.append(&mut d.notes);
    d.notes = notes;
    if let Some(k) = &setup.kinematics {
        // A gear fault's own envelope lines are no bearing evidence (`gear_envelope`).
        let gear = (d.label != "healthy")
            .then(|| faulty_member_lattice(&setup.members, &d.member, k.input_hz))
            .flatten();
        let (findings, notes) = bearing_findings(planner, signal, k, gear.as_ref())?;
        d.findings.extend(findings);
        d.notes.extend(notes);
    }
    // Nothing of the gearbox seen, nothing of a fault either: healthy says no more than
    // that, and a fault label rests on features of what the record holds instead.
    if setup.lines_unconfirmed {
        d.confidence = 0.0;
        d.notes.push(
            if d.label == "healthy" {
                UNSEEN_NOTE
            } else {
                UNSEEN_FAULT_NOTE
            }
            .to_string(),
        );
    }
    // A healthy label names the member of the first finding beyond it, if any.
    if d.label == "healthy" {
        if let Some(f) = d.findings.first() {
            d.member = f.member.clone();
        }
    }
    Ok(d)
}

/// The note of a healthy label given confidence 0 because the record does not show the
/// gearbox's healthy lines at the speed used ([`Setup::lines_unconfirmed`]). A local
/// fault's lines and impulses are weaker than the healthy mesh lines they modulate, so a
/// record in which no four of those stand 20 dB over their floor would not show a fault
/// either. Measured before this rule: 3 s of white noise diagnosed as xiao2020 at 1500 r/min
/// was healthy at confidence 1.000 with `--rpm` (beside a NOT CONFIRMED speed note) and with
/// a right tach (with no note at all) — how a disconnected accelerometer reads.
pub const UNSEEN_NOTE: &str = "healthy at confidence 0: the record does not show this \
    gearbox's healthy lines at the speed used, so it could not show a fault either; check the \
    sensor (connected, on this machine, over its noise), the channel and the speed";

/// The note of a cracked or worn label given confidence 0 for the reason of [`UNSEEN_NOTE`]:
/// its features (mesh harmonics, TSAs, lattices) were measured where this gearbox's lines
/// should be and are not. Measured before this rule: 4 s of Gaussian noise band-limited to
/// 2–4 kHz, diagnosed as xiao2020 at 1500 r/min, was worn at confidence 1.000 (harmonic
/// ratio 77 058 against 4.0: a "mesh line" of noise).
pub const UNSEEN_FAULT_NOTE: &str = "confidence 0: the record does not show this gearbox's \
    healthy lines at the speed used, so this label rests on features measured where its lines \
    should be and are not; check the sensor (connected, on this machine, over its noise), the \
    channel and the speed";

/// The envelope lattice of the member labelled `label` (as the diagnosis names it).
fn faulty_member_lattice(
    members: &[GearMember],
    label: &str,
    input_hz: f64,
) -> Option<GearEnvelopeLattice> {
    GearEnvelopeLattice::of(member_by_label(members, label)?, members, input_hz, label)
}

/// The member of `members` whose display label ([`GearMember::label`]) is `label`.
fn member_by_label<'a>(members: &'a [GearMember], label: &str) -> Option<&'a GearMember> {
    let stages = members.iter().map(|m| m.stage).max().unwrap_or(0) + 1;
    members.iter().find(|m| m.label(stages) == label)
}

/// The healthy comb of every stage of `members` ([`healthy_comb`]: a planetary stage's
/// carrier multiples about its mesh harmonics, else its mesh harmonics), orders of the input.
fn stage_combs(members: &[GearMember]) -> Vec<f64> {
    members
        .iter()
        .enumerate()
        .filter(|(i, m)| !members[..*i].iter().any(|o| o.stage == m.stage))
        .flat_map(|(_, m)| {
            let fc = members
                .iter()
                .filter(|o| o.stage == m.stage)
                .find_map(|o| o.modulation_order);
            healthy_comb(m.mesh_order, fc)
        })
        .collect()
}

/// Refuses a tach whose speed is a simple fraction of the record's: when the healthy comb
/// ([`check_speed`]) does not confirm the tach's mean rate over the record's first 2¹⁸
/// samples but confirms 2, 3 or 4 times it (with at least [`WIDE_MIN_LINES`] lines), the
/// pulses per revolution given are too many (measured before this check: the healthy
/// xiao2020 fixture, its once-per-turn tach read with `--ppr 2` or `3`, was labelled cracked
/// at confidence 1).
/// A tach the comb neither confirms nor contradicts is used as it is: only its integer
/// ratios are tried, each only after the tach's own rate failed. Then the comb is read in
/// the order spectrum ([`order_comb_lines`]), where a run-up's lines stay lines.
///
/// Returns whether the record shows the gearbox at the tach's rate: `false` when fewer than
/// [`MIN_LINES`] comb lines stand out both in Hz and in orders (white noise on the vibration
/// channel, a sensor off the machine), `true` when they do or when the record is too short
/// to tell.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `ppr`; those of the spectrum and the order tracking.
fn check_tach_against_comb(
    planner: &mut Planner,
    signal: &Signal,
    angle: &ShaftAngle,
    comb: &[f64],
    ppr: usize,
) -> Result<bool> {
    let n = signal.len().min(1 << 18);
    let head = Signal::named(
        signal.name(),
        signal.samples()[..n].to_vec(),
        signal.fs(),
        signal.unit(),
    )?;
    let (s0, s1) = angle.span();
    let (t0, t1) = (s0.max(0.0), s1.min(head.duration()));
    if t1 <= t0 {
        return Ok(true);
    }
    let hz = (angle.revolutions_at(t1) - angle.revolutions_at(t0)) / (t1 - t0);
    let own = check_speed(planner, &head, hz, comb)?;
    if !own.unconfirmed {
        return Ok(true);
    }
    // Only a tach too slow (pulses per revolution given too high) is recognised: a comb at
    // a fraction of the true rate holds the true comb, and a cracked planet of even tooth
    // count puts lines on half carrier orders besides (measured: a 1 s xiao2020 record, its
    // tach right, had half its rate "confirmed" by 13 lines), so a tach too fast cannot be
    // told from a right one by the comb.
    for k in [2.0, 3.0, 4.0] {
        let c = check_speed(planner, &head, hz * k, comb)?;
        // The ratio must be confirmed by the wide search's count: a few lines can agree with
        // a wrong rate by coincidence in a noisy multistage record (measured: a 1 s dds
        // record at −5 dB, its tach right, had half its rate "held" by a handful).
        if c.measured_hz.is_some() && !c.refined && c.lines >= WIDE_MIN_LINES {
            return Err(Error::invalid(
                "ppr",
                format!(
                    "the tach gives {:.1} r/min, but the record's healthy lines confirm {:.1} \
                     r/min ({} × the tach's) and not the tach's own rate: the tach's pulses per \
                     revolution are likely {} (given {ppr})",
                    60.0 * hz,
                    60.0 * hz * k,
                    crate::text::decimal(k),
                    crate::text::decimal(ppr as f64 / k)
                ),
            ));
        }
    }
    // A run-up smears the lines in Hz: read the comb in orders before calling it unseen.
    Ok(order_comb_lines(planner, &head, angle, comb)?.is_none_or(|n| n >= MIN_LINES))
}

/// Refuses a setup in which every stage's mesh frequency, at the mean input rate `mean_hz`
/// (Hz), lies at or above fs/2: such a record holds none of the gearbox's meshes, so its
/// members' features would describe noise and aliases (measured before this check: the
/// xiao2020 healthy fixture with `--rpm 100000`, mesh 33.5 kHz against fs/2 = 10.24 kHz, was
/// labelled cracked at confidence 1; with the accelerometer given as the tach, a "mean
/// 4 959 960 r/min", healthy with a finding). A stage below fs/2 beside one above is
/// analysed (the mesh-band note says which features its harmonics support).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `speed`.
fn require_a_mesh_in_band(members: &[GearMember], mean_hz: f64, fs: f64) -> Result<()> {
    let meshes: Vec<f64> = stage_mesh_orders(members)
        .iter()
        .map(|o| o * mean_hz)
        .collect();
    if members.is_empty() || meshes.iter().any(|&fm| fm < fs / 2.0) {
        return Ok(());
    }
    let lowest = meshes.iter().copied().fold(f64::INFINITY, f64::min);
    Err(Error::invalid(
        "speed",
        format!(
            "at the mean input speed {} r/min every stage's mesh is above fs/2 = {} Hz \
             (the lowest at {} Hz): the record holds no mesh of this gearbox; the \
             speed (or the tach channel, or the sample rate) is wrong, or the record is \
             sampled too slowly for it",
            crate::text::decimal((600.0 * mean_hz).round() / 10.0),
            crate::text::decimal(fs / 2.0),
            crate::text::decimal(lowest.round()),
        ),
    ))
}

/// Per stage (in stage order), its mesh order: members of one stage share it.
fn stage_mesh_orders(members: &[GearMember]) -> Vec<f64> {
    let stages = members.iter().map(|m| m.stage).max().unwrap_or(0) + 1;
    (0..stages)
        .map(|k| {
            members
                .iter()
                .find(|m| m.stage == k)
                .map_or(0.0, |m| m.mesh_order)
        })
        .collect()
}

/// `reference` without the [`MESH_NORMALISED`] features of the members of each stage whose
/// mesh has fewer than [`MIN_MESH_HARMONICS`] harmonics below fs/2 at the record's fastest
/// speed, and without the [`TSA_INDICATORS`] of each member of `f` whose TSA holds fewer
/// whole periods than any record of its role behind the reference
/// ([`Reference::min_revolutions_for`]); `None` when nothing is left out, with a note per
/// stage or member left out. For the simulator calibration only: its records all hold more;
/// a machine baseline recorded at the same rate holds as many harmonics as the record, and
/// its segments as many periods.
fn calibration_for_record(
    signal: &Signal,
    setup: &Setup,
    reference: &Reference,
    f: &Features,
) -> (Option<Reference>, Vec<String>) {
    let max_hz = fastest_input_hz(signal, &setup.angle);
    let stages = stage_mesh_orders(&setup.members);
    // Blind mode without a sample rate works at fs = 1 (cycles per sample).
    let fs_known = !(setup.blind_teeth.is_some() && signal.fs() == 1.0);
    let mut r: Option<Reference> = None;
    let mut notes = Vec::new();
    for (k, h) in mesh_harmonics(signal.fs(), max_hz, &stages)
        .into_iter()
        .enumerate()
    {
        if h >= MIN_MESH_HARMONICS {
            continue;
        }
        for m in setup.members.iter().filter(|m| m.stage == k) {
            let base = r.as_ref().unwrap_or(reference);
            r = Some(base.without_for(&m.label(stages.len()), &MESH_NORMALISED));
        }
        notes.push(mesh_band_note(k, h, stages[k] * max_hz, fs_known));
    }
    let input_hz = f.revolutions / signal.duration();
    let mut few = Vec::new();
    for m in &f.members {
        let Some(needed) = reference.min_revolutions_for(&m.member) else {
            continue;
        };
        if m.revolutions >= needed {
            continue;
        }
        let base = r.as_ref().unwrap_or(reference);
        r = Some(base.without_for(&m.member, &TSA_INDICATORS));
        let period_order =
            member_by_label(&setup.members, &m.member).map_or(f64::NAN, |g| g.period_order);
        few.push((
            m.member.clone(),
            m.revolutions,
            needed,
            needed as f64 / (period_order * input_hz),
        ));
    }
    if !few.is_empty() {
        notes.push(few_periods_note(&few));
    }
    (r, notes)
}

/// The toothed members' part of [`diagnose_with`] (no bearing findings, no setup notes):
/// features of the record (or the median over its segments) decided against `reference`.
/// `setup` must have at least one member.
///
/// # Errors
/// Those of [`segment_features`].
pub(super) fn gear_diagnosis(
    planner: &mut Planner,
    signal: &Signal,
    setup: &Setup,
    reference: &Reference,
    segment_samples: Option<usize>,
) -> Result<Diagnosis> {
    let parts = segment_features(planner, signal, setup, segment_samples)?;
    let f = if parts.len() == 1 {
        parts.into_iter().next().expect("one part")
    } else {
        median_features(&parts)
    };
    // Against the calibration (no segments: no machine baseline), a stage with fewer mesh
    // harmonics in the band than the calibration's records has its mesh-normalised features
    // left unjudged (quality::MIN_MESH_HARMONICS), and a member with fewer averaged periods
    // its TSA indicators (quality::TSA_INDICATORS).
    let (narrowed, band_notes) = match segment_samples {
        None => calibration_for_record(signal, setup, reference, &f),
        Some(_) => (None, Vec::new()),
    };
    let reference = narrowed.as_ref().unwrap_or(reference);
    let mut d = if setup.blind_teeth.is_some() && segment_samples.is_none() {
        // Blind mode against the simulator calibration: the line families of a found
        // shaft (its harmonics, its sidebands) exist on every real machine and the mesh
        // structure depends on its transfer path, so only the self-normalised TSA
        // indicators are judged; the rest needs a baseline of the machine (a real
        // machine's other shafts put lines off a found shaft's lattice, so the
        // non-synchronous excess is not judged either, nor the floor colour: a real
        // floor is shaped by the structure even when healthy).
        let r = reference.without(&BLIND_UNJUDGED);
        decide(&f, &r)
    } else {
        decide(&f, reference)
    };
    d.notes.extend(band_notes);
    if let Some(seg) = segment_samples.filter(|&seg| signal.len() / seg.max(1) >= 2) {
        // A baseline built from short records judges a long record in their short segments:
        // every lattice test sees the segment's resolution, not the record's.
        // Blind mode without a sample rate works in samples (fs = 1).
        let length = |n: usize| {
            if setup.blind_teeth.is_some() && signal.fs() == 1.0 {
                format!("{n} samples")
            } else {
                format!("{} s", decimal(n as f64 / signal.fs()))
            }
        };
        d.notes.push(format!(
            "judged as the median of {} segments of {}, the baseline's segment length (its \
             shortest record over the segment count): baseline records as many times longer \
             than this {} record as they are cut into segments would judge it whole, at a \
             {}× finer resolution",
            signal.len() / seg,
            length(seg),
            length(signal.len()),
            signal.len() / seg
        ));
    }
    Ok(d)
}

/// A machine baseline from healthy recordings, each split into `segments` parts; returns the
/// reference and the segment length used (samples, the shortest baseline's part).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `baseline` for an empty list, for recordings at
/// different sample rates, or `segments` = 0; errors of the feature computation.
pub fn baseline_reference(
    planner: &mut Planner,
    baselines: &[(String, Signal, Setup)],
    segments: usize,
) -> Result<(Reference, usize)> {
    if baselines.is_empty() {
        return Err(Error::invalid("baseline", "no baseline recording"));
    }
    if segments == 0 {
        return Err(Error::invalid("segments", "must be ≥ 1"));
    }
    let seg = baselines
        .iter()
        .map(|(_, s, _)| s.len() / segments)
        .min()
        .unwrap_or(0);
    let mut all = Vec::new();
    for (_, s, st) in baselines {
        all.extend(segment_features(planner, s, st, Some(seg))?);
    }
    let fs = baselines[0].1.fs();
    if let Some((n, s, _)) = baselines.iter().find(|(_, s, _)| !same_rate(s.fs(), fs)) {
        return Err(Error::invalid(
            "baseline",
            format!(
                "{n} is sampled at {} Hz, {} at {} Hz: a baseline's records share one rate",
                decimal(s.fs()),
                baselines[0].0,
                decimal(fs)
            ),
        ));
    }
    let names: Vec<&str> = baselines.iter().map(|(n, _, _)| n.as_str()).collect();
    let mut r = Reference::from_baseline(
        format!(
            "baseline {} ({} segments of {seg} samples)",
            names.join(", "),
            all.len()
        ),
        &all,
    );
    r.sample_rate = Some(fs);
    Ok((r, seg))
}

/// Largest relative difference between a record's mean input speed and the nearest of its
/// baseline records' for the baseline to judge it ([`baseline_matches`]): ±10 %, the
/// half-power band 2ζ of a structural resonance with ζ = 5 % (the upper range of a gearbox
/// housing's damping). A speed change larger than that can carry a mesh harmonic from the
/// peak of a resonance out of its band, and every level, ratio and floor feature of the
/// baseline with it.
pub const BASELINE_SPEED_TOLERANCE: f64 = 0.10;

/// Checks that `record` (its setup, from [`setup`]) is of the machine and the operating
/// point its `baselines` describe: the same toothed members (names, stages, teeth and
/// orders: one gearbox, or one blind-mode structure), and a mean input speed within
/// [`BASELINE_SPEED_TOLERANCE`] of the nearest baseline record's. Returns a note when the
/// speed differs from every baseline record's by more than 2 % (within tolerance).
///
/// Measured before this check (`simulate -g xiao2020 … --snr 30`, 3 s): a healthy record at
/// 1500 r/min judged against a healthy baseline at 1000 r/min was labelled worn, against a
/// healthy helicopter baseline cracked.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `baseline` when the members differ or the speed is out
/// of tolerance.
pub fn baseline_matches(
    baselines: &[(String, Signal, Setup)],
    record: &Setup,
) -> Result<Option<String>> {
    let mean_hz = |st: &Setup| {
        let (t0, t1) = st.angle.span();
        (st.angle.revolutions_at(t1) - st.angle.revolutions_at(t0)) / (t1 - t0)
    };
    let describe = |st: &Setup| {
        let stages = st.members.iter().map(|m| m.stage).max().unwrap_or(0) + 1;
        st.members
            .iter()
            .map(|m| format!("{} ({} teeth)", m.label(stages), m.teeth))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let name = |st: &Setup| st.kinematics.as_ref().map(|k| k.gearbox.clone());
    let hz = mean_hz(record);
    let mut nearest: Option<(f64, &str, f64)> = None;
    for (n, _, b) in baselines {
        if b.members != record.members || name(b) != name(record) {
            return Err(Error::invalid(
                "baseline",
                format!(
                    "{n} is of another machine: its members are {} ({}), this record's {} ({}); \
                     a baseline judges only records of its own machine",
                    describe(b),
                    name(b).unwrap_or_else(|| "blind mode".into()),
                    describe(record),
                    name(record).unwrap_or_else(|| "blind mode".into()),
                ),
            ));
        }
        let rel = hz / mean_hz(b) - 1.0;
        if nearest.is_none_or(|(r, _, _)| rel.abs() < r.abs()) {
            nearest = Some((rel, n.as_str(), mean_hz(b)));
        }
    }
    let Some((rel, n, base_hz)) = nearest else {
        return Ok(None);
    };
    let unit = if record.kinematics.is_some() {
        "r/min"
    } else {
        "shaft turns/min"
    };
    let said = format!(
        "the record's mean input speed {:.1} {unit} differs by {:+.1} % from that of the nearest \
         baseline record ({n}, {:.1} {unit})",
        60.0 * hz,
        100.0 * rel,
        60.0 * base_hz
    );
    if rel.abs() > BASELINE_SPEED_TOLERANCE {
        return Err(Error::invalid(
            "baseline",
            format!(
                "{said}, more than the ±{:.0} % over which a baseline describes the machine (a \
                 mesh harmonic can leave a structural resonance's band): give a baseline \
                 recorded near this speed",
                100.0 * BASELINE_SPEED_TOLERANCE
            ),
        ));
    }
    Ok((rel.abs() > 0.02).then(|| format!("baseline: {said}")))
}

/// Whether two sample rates are the same (to 1 ppm: a WAV header rounds to whole hertz, a
/// time column to its printed digits).
fn same_rate(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
}
