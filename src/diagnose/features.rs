//! Condition features of one recording: per gear member, the TSA indicators of its averaging
//! period and the sideband family at its fault rate; per stage, the mesh-harmonic structure.
//!
//! Everything is computed in the **angle domain of the input shaft** (computed order
//! tracking), so a recording with a tach, at constant speed, or of unknown sample rate (blind
//! mode: orders of the dominant shaft) is treated alike, and the features are scale-free:
//! kurtosis-type moments, ratios of amplitudes, p-values. Overall level is deliberately not a
//! feature (it depends on sensor, mounting and session; ../shared/data/README.md shows a case
//! where it points the wrong way).

use serde::Serialize;

use super::decide::{ALPHA, DOMINANCE};
use super::fault_lattice::{
    fault_lattice, FaultLattice, Lattice, NARROW_REGULAR_ORDER, REGULAR_ORDER,
};
use super::members::GearMember;
use super::nonsync::{
    healthy_lines, lines_at, mask_of, nonsync_of_mask, present_lines, Band, HealthyLine,
};
use super::ring_lattice::ring_comb;
use crate::envelope::ln_chi2_sf_even;
use crate::indicators::{energy_ratio, fm0, fm4, kurtosis, m6a};
use crate::order::{
    order_spectrum_owned, order_spectrum_with, resample_to_angle_with, AngleSignal,
};
use crate::order::{ResampleOptions, ShaftAngle};
use crate::sideband::{sideband_families_refined_on, Family, SidebandParams};
use crate::spectral::{AmplitudeScaling, Planner, Spectrum, Window};
use crate::tsa::{
    gear_signals_with, synchronous_residual_cached, time_synchronous_average_and_hann_cached,
    time_synchronous_average_cached, time_synchronous_average_with_residual_cached, whole_density,
    GearSignalParams, SplineCache, Tsa,
};
use crate::{Error, Result, Signal};

/// Features of one gear member.
///
/// `fm4`, `m6a` are of the TSA difference signal, `na4` the kurtosis of the residual (NA4 of a
/// one-record ensemble), `fm0` and `energy_ratio` of the TSA (definitions in
/// [`crate::indicators`]). `sideband_log10_p` is log₁₀ of the Fisher-combined p-value of the
/// sidebands l·fm ± n·f_fault, l = 1…3, n = 3…6 ([`crate::sideband::sideband_families`]; n = 1, 2
/// are the regular sidebands, `regular_sideband_log10_p`, see [`super::REGULAR_ORDER`]);
/// 0 when the family could not be searched, and for a planetary ring, whose fault rate is the
/// planet-pass rate of every healthy set: a fixed ring's `sideband_log10_p` is the rank test
/// of its comb m·N·fc between the mesh harmonics, its `fault_lines_log10_p` the comb's
/// lattice test ([`super::RING_WINDOW_REACH`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemberFeatures {
    /// Display name of the member (`sun`, `stage2.pinion`, …).
    pub member: String,
    /// Stage index, 0-based.
    pub stage: usize,
    /// Teeth of the member.
    pub teeth: u32,
    /// Rate of a local fault's impacts in the fixed frame, the spacing of its sideband
    /// family, orders of the input shaft ([`GearMember::fault_order`]).
    pub fault_order: f64,
    /// Whole averaging periods in the TSA.
    pub revolutions: usize,
    /// FM4 (kurtosis of the difference signal; 3 for Gaussian).
    pub fm4: f64,
    /// M6A (6th normalised moment of the difference signal; 15 for Gaussian).
    pub m6a: f64,
    /// Kurtosis of the residual signal (NA4 of a one-record ensemble).
    pub na4: f64,
    /// FM0 of the TSA.
    pub fm0: f64,
    /// Energy ratio RMS(difference)/RMS(regular).
    pub energy_ratio: f64,
    /// log₁₀ of the Fisher p-value of the fault-rate sideband family (≤ 0).
    pub sideband_log10_p: f64,
    /// Significant lines of that family.
    pub sideband_lines: usize,
    /// log₁₀ of the p-value of the member's regular sidebands l·fm ± n·f_fault, l = 1…3,
    /// n = 1, 2 (Fisher per harmonic, the minimum over l with Bonferroni; ≤ 0): an
    /// eccentric or misaligned member raises them (DIGEST §3: 1× and 2× components), a local
    /// fault raises the whole family. A finding, not a label ([`super::decide`]).
    pub regular_sideband_log10_p: f64,
    /// How the member's sideband family falls off: mean line power over the floor of its
    /// regular orders (|n| ≤ 2) over that of the orders 3…6. ≈ 1 for a flat family (a local
    /// fault, or noise), ≫ 1 for the narrow low-order group of eccentricity or misalignment
    /// (Randall 1982); NaN when not measured.
    pub regular_dominance: f64,
    /// Synchronous excess: power of the TSA difference signal over the power that noise alone
    /// leaves there, `mean(d²) / (σ²_avg · f_kept)`, σ_avg the TSA's noise RMS estimated from
    /// the revolution-to-revolution scatter ([`crate::tsa::Tsa::noise_rms`]) and f_kept the
    /// fraction of orders the difference signal keeps. ≈ 1 when the member has no periodic
    /// non-mesh component; a local fault repeating once per period raises it. NaN with fewer
    /// than 2 revolutions.
    pub sync_excess: f64,
    /// log₁₀ of the combined p-value (Fisher and the strongest line) of the member's fault
    /// lattice a·P + b·fc (P its averaging rate; b = −2…2 for a sun or planet, on the
    /// carrier-synchronous residual; 0 otherwise) over the whole analysed band, against the
    /// off-lattice floor beside the lines, off the healthy lattice of the other members and
    /// the input shaft ([`super::fault_lattice`]), ≤ 0.
    pub fault_lines_log10_p: f64,
    /// FM4 of the member's TSA with Hann-weighted revolutions ([`crate::tsa::RevolutionWeights`]),
    /// for a planetary sun or planet (NaN otherwise): not judged, but a flagged FM4, NA4 or
    /// M6A whose Hann value is a Gaussian's is the leak of lines not synchronous with the
    /// member into an impulse at its TSA's seam ([`super::decide`] notes it).
    pub fm4_hann: f64,
    /// Samples per period of the member's TSA (the length FM4 is taken over; 0 without one).
    pub tsa_samples: usize,
}

/// Fewest bins of the local floor a sub-harmonic line is measured against
/// ([`StageFeatures::subharmonic_ratio`]).
pub const SUB_FLOOR_BINS: usize = 5;

/// Features of one stage's mesh.
///
/// `harmonic_ratio` = (A₂ + A₃)/A₁ of the mesh harmonics l·fm in the order spectrum (Hann,
/// peak scaling, scallop-corrected by taking the largest bin within ±1.5 bins);
/// `floor_ratio` = median amplitude of the bins within ±`n_side` sideband spacings of
/// fm (lines of the expected families removed by the median) over A₁;
/// `subharmonic_ratio` = max amplitude near fm/2 and fm/3 over the local median floor of the
/// bins within ±spacing/2 (NaN, not judged, when neither floor holds [`SUB_FLOOR_BINS`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageFeatures {
    /// Stage index, 0-based.
    pub stage: usize,
    /// Mesh order of the stage (orders of the input shaft).
    pub mesh_order: f64,
    /// Mesh fundamental amplitude (signal unit).
    pub mesh_amplitude: f64,
    /// (A₂ + A₃)/A₁.
    pub harmonic_ratio: f64,
    /// Median floor about fm over A₁.
    pub floor_ratio: f64,
    /// Sub-harmonic line over its floor (fm/2, fm/3).
    pub subharmonic_ratio: f64,
    /// log₁₀ p of the non-synchronous excess of the record (the same for every stage:
    /// the lattice holds every stage's rates; [`super::nonsync_excess`]).
    pub nonsync_log10_p: f64,
    /// Power ratio over the floor of the most significant off-lattice group (1 = noise).
    pub nonsync_ratio: f64,
    /// Where that group is, orders of the input shaft.
    pub nonsync_order: f64,
    /// Colour of the off-lattice floor ([`super::NonSync::colour`], decades).
    pub floor_colour: f64,
}

/// All features of a recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Features {
    /// Input-shaft revolutions analysed.
    pub revolutions: f64,
    /// Per member.
    pub members: Vec<MemberFeatures>,
    /// Per stage.
    pub stages: Vec<StageFeatures>,
    /// The record's SNR estimated from its spectral floor, dB ([`super::estimate_snr`]; NaN
    /// when not computed, e.g. from an angle-domain signal): the simulator calibration's
    /// healthy statistics depend on it ([`super::Stat::at`]).
    pub snr_db: f64,
}

/// Samples per input revolution used for order tracking: the power of two at or above
/// fs / f_max (no information lost at the highest speed), at least 64, at most 2¹⁶.
pub fn samples_per_rev(fs: f64, max_hz: f64) -> usize {
    ((fs / max_hz).ceil() as usize)
        .next_power_of_two()
        .clamp(64, 1 << 16)
}

/// Computes [`Features`] of `signal` for `members`, with `angle` the input shaft's angle.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `signal` when no member has 2 whole averaging periods
/// (a member with fewer has NaN TSA indicators, which are never evidence, and its spectral
/// features), or for an empty member list; errors of the order tracking, TSA and sideband
/// search.
pub fn compute_features(
    planner: &mut Planner,
    signal: &Signal,
    angle: &ShaftAngle,
    members: &[GearMember],
) -> Result<Features> {
    compute_features_with(planner, signal, angle, members, &[])
}

/// [`compute_features`] with `side_orders`: rates (orders of the input shaft) that modulate
/// the healthy lines — the gearbox's bearing frequencies — masked with their lattice
/// sidebands in the non-synchronous excess ([`super::nonsync_excess`]).
///
/// # Errors
/// As [`compute_features`].
pub fn compute_features_with(
    planner: &mut Planner,
    signal: &Signal,
    angle: &ShaftAngle,
    members: &[GearMember],
    side_orders: &[f64],
) -> Result<Features> {
    if members.is_empty() {
        return Err(Error::invalid("members", "no toothed member to analyse"));
    }
    let max_hz = fastest_input_hz(signal, angle);
    let spr = samples_per_rev(signal.fs(), max_hz);
    let x = resample_to_angle_with(planner, signal, angle, spr, &ResampleOptions::default())?;
    let mut f = features_band(
        planner,
        &x,
        members,
        side_orders,
        Some(signal.fs() / max_hz),
    )?;
    f.snr_db = super::estimate_snr(planner, signal.samples(), signal.fs())
        .map_or(f64::NAN, |e| e.snr_db());
    Ok(f)
}

/// The input shaft's fastest rate (Hz) over the part of `angle` that `signal` covers.
pub(crate) fn fastest_input_hz(signal: &Signal, angle: &ShaftAngle) -> f64 {
    let (s0, s1) = angle.span();
    let t1 = s1.min((signal.len().saturating_sub(1)) as f64 / signal.fs());
    angle.max_hz(s0.max(0.0), t1.max(s0))
}

/// [`compute_features`] on a signal already sampled in input-shaft angle.
///
/// # Errors
/// As [`compute_features`].
pub fn features_of_angle_signal(
    planner: &mut Planner,
    x: &AngleSignal,
    members: &[GearMember],
) -> Result<Features> {
    features_of_angle_signal_with(planner, x, members, &[])
}

/// [`features_of_angle_signal`] with the bearing `side_orders` of [`compute_features_with`].
/// No time-domain rate is known here, so the lattice tests end at an eighth of
/// `x.samples_per_rev` ([`compute_features_with`] ends them at [`BAND_TOP`] of fs).
///
/// # Errors
/// As [`compute_features`].
pub fn features_of_angle_signal_with(
    planner: &mut Planner,
    x: &AngleSignal,
    members: &[GearMember],
    side_orders: &[f64],
) -> Result<Features> {
    features_band(planner, x, members, side_orders, None)
}

/// Top of the band of the lattice tests (the fault lattices and the non-synchronous excess)
/// as a fraction of the record's sample rate: fs/4 at the fastest speed in the record, in
/// orders `BAND_TOP · fs / f_max`.
///
/// Why fs/4: below every acquisition's anti-alias corner (0.4–0.45 fs), and where the cubic
/// spline of the order tracking errs by ≤ 8 % in amplitude ((2π/p)⁴·5/384 at p = 4 samples
/// per cycle, [`crate::order::Interpolation`]) — equally on a line and on the floor beside
/// it, which is what the tests compare. The band used to be an eighth of the angle-domain
/// rate, whose power-of-two rounding put its top anywhere from fs/8 to fs/4: it halved when
/// the speed crossed a power-of-two boundary, and a record at half the sample rate lost the
/// crack lines near the 3rd–5th mesh harmonics (measured: a 4 s xiao2020 sun crack at
/// 1500 r/min, 20 dB, gave a sun fault-line −log₁₀ p of 165 at 25.6 kHz and 12 after
/// decimation to 12.8 kHz; 165 with this band).
pub const BAND_TOP: f64 = 0.25;

/// [`features_of_angle_signal_with`] with the lattice band ending at `BAND_TOP · time_spr`
/// orders, `time_spr` the record's samples per input revolution at its fastest speed
/// (`None`: an eighth of `x.samples_per_rev`).
fn features_band(
    planner: &mut Planner,
    x: &AngleSignal,
    members: &[GearMember],
    side_orders: &[f64],
    time_spr: Option<f64>,
) -> Result<Features> {
    let spectrum = order_spectrum_with(planner, x, Window::Hann, AmplitudeScaling::Peak)?;
    let stages_n = members.iter().map(|m| m.stage).max().unwrap_or(0) + 1;
    // Lines every healthy gearbox has: harmonics of each member's period and of the input.
    let mut known: Vec<f64> = members.iter().map(|m| m.period_order).collect();
    known.push(1.0);
    // Band of the lattice tests: from twice the slowest healthy rate to `BAND_TOP` of the
    // record's sample rate (at the fastest speed), or without it an eighth of the
    // angle-domain rate.
    let slowest = known.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = match time_spr {
        // t ≤ samples_per_rev unless that was clamped at 2¹⁶ (a very slow shaft at a high
        // rate): then the angle grid, not the record, bounds the band.
        Some(t) => (BAND_TOP * t).min(x.samples_per_rev as f64 * BAND_TOP),
        None => x.samples_per_rev as f64 / 8.0,
    };
    let (lo, hi) = (2.0 * slowest, hi);
    // The record's spectrum in the lattice band, its median floor taken once.
    let band = Band::new(&spectrum, lo, hi);
    let mut out = Vec::with_capacity(members.len());
    // Per planetary stage, the amplitude spectrum of its carrier residual (None: too short).
    let mut residuals: Vec<(usize, Option<Spectrum>)> = Vec::new();
    // Lines found on some member's fault lattice: not counted again as non-synchronous.
    let mut explained: Vec<HealthyLine> = Vec::new();
    // One NaN check and one spline prefilter of the record for every member's TSA.
    let mut cache = SplineCache::new(x);
    // A ring's TSA made together with its stage's carrier residual (one pass: same rate,
    // same grid), by member index.
    let mut made: Vec<(usize, Tsa)> = Vec::new();
    for (i, m) in members.iter().enumerate() {
        let pre = made
            .iter()
            .position(|(j, _)| *j == i)
            .map(|k| made.swap_remove(k).1);
        let mut f = member_features(planner, &mut cache, x, m, stages_n, pre)?;
        // A ring's fault rate (ring fixed: its period is the carrier's) is the planet-pass
        // rate every healthy planetary set has (McFadden & Smith 1985; oracles.md B3): its
        // lattice is tested apart, away from the healthy sidebands (the `else` branch).
        if m.member != "ring" {
            // The healthy lattice without this member's own rates, whose lines are the test.
            let others: Vec<f64> = known
                .iter()
                .copied()
                .filter(|&k| {
                    (k - m.fault_order).abs() > 1e-9 * k && (k - m.period_order).abs() > 1e-9 * k
                })
                .collect();
            let fl = match m.modulation_order {
                // A sun or planet: on the stage's carrier residual (its lattice removed
                // exactly), off the other lattices; the carrier harmonics' own bins are notched
                // by the subtraction and kept out of the floor.
                Some(fc) => {
                    if !residuals.iter().any(|(st, _)| *st == m.stage) {
                        // The stage's ring (fixed: its averaging period is the carrier's), if
                        // its TSA is still to come, gives the residual from its own pass.
                        let ring = members.iter().enumerate().skip(i + 1).find(|(_, r)| {
                            r.stage == m.stage
                                && r.member == "ring"
                                && (r.period_order - fc).abs() <= 1e-12 * fc
                        });
                        let r = match ring {
                            Some((j, r)) => time_synchronous_average_with_residual_cached(
                                planner,
                                &mut cache,
                                fc,
                                tsa_density(x, r),
                            )
                            .and_then(|(tsa, res)| {
                                made.push((j, tsa));
                                match res {
                                    Some(res) => Ok(res),
                                    None => synchronous_residual_cached(planner, &mut cache, fc),
                                }
                            }),
                            None => synchronous_residual_cached(planner, &mut cache, fc),
                        };
                        let r = r
                            .and_then(|r| carrier_residual_spectrum(planner, r, fc))
                            .ok();
                        residuals.push((m.stage, r));
                    }
                    match residuals.iter().find(|(st, _)| *st == m.stage) {
                        Some((_, Some(rs))) => {
                            // The healthy lines as the record has them, less the carrier's
                            // own multiples (the residual has none); their bearing side
                            // lines stay.
                            let lines = healthy_lines(&band, &others, side_orders);
                            let carrier = others.iter().position(|&k| (k - fc).abs() <= 1e-9 * k);
                            // Period-2 and period-3 motion of the mesh in its backlash
                            // (DIGEST §2) puts lines at multiples of fm/2 and fm/3, i.e. of
                            // fc/2 and fc/3 (fm = Zr·fc): masked where the residual has them.
                            let sub = present_lines(&Band::new(rs, lo, hi), &[fc / 2.0, fc / 3.0]);
                            let mask = mask_of(
                                rs,
                                lines
                                    .iter()
                                    .filter(|l| l.parent.is_none() || l.parent != carrier)
                                    .chain(&sub),
                            );
                            let lattice = Lattice {
                                base: m.period_order,
                                modulation: Some(fc),
                                notch: Some(fc),
                                teeth: mesh_multiple(m),
                                regular_order: regular_order(&f),
                            };
                            // The sideband family is measured where the healthy
                            // planet-pass lattice is removed, about the centres the record
                            // has: where the planets' phasing cancels l·fm, its strongest
                            // line is a planet-pass sideband l·fm + k·fc, and the modulation
                            // sidebands sit about that (a 0.3 mm sun offset: 3·fm + fc ± fs).
                            // On the record itself the family met healthy carrier lines
                            // (measured: a healthy helicopter at 35 dB, sun n = 6 about
                            // 3·fm + fc within a bin of 3·fm + 29·fc, p 3e-243).
                            set_family(&mut f, member_family(rs, &spectrum, m, Some(&mask)));
                            fault_lattice(rs, &mask, &lattice, lo, hi)
                        }
                        _ => {
                            // No carrier residual (too short a record): the family on the
                            // record itself.
                            set_family(&mut f, member_family(&spectrum, &spectrum, m, None));
                            FaultLattice::NONE
                        }
                    }
                }
                None => {
                    let lines = healthy_lines(&band, &others, side_orders);
                    let mask = mask_of(&spectrum, &lines);
                    // Off the other members' healthy lines, as the lattice (measured: a
                    // healthy dds at 35.6 dB, stage-1 pinion n = 3 about 2·fm on the
                    // planetary stage's 24·fm₃ + 4·fc, 0.0014 orders away, −log₁₀ p 294).
                    set_family(&mut f, member_family(&spectrum, &spectrum, m, Some(&mask)));
                    let lattice = Lattice {
                        base: m.period_order,
                        modulation: None,
                        notch: None,
                        teeth: mesh_multiple(m),
                        regular_order: regular_order(&f),
                    };
                    fault_lattice(&spectrum, &mask, &lattice, lo, hi)
                }
            };
            f.fault_lines_log10_p = fl.log10_p.max(-300.0);
            explained.extend(fl.found.iter().map(|&(at, level_db)| HealthyLine {
                at,
                level_db,
                parent: None,
            }));
            // The regular sidebands (eccentricity, misalignment) are the member's own
            // lines too, masked with the leakage their level on the record implies.
            explained.extend(lines_at(&band, &fl.regular));
        } else {
            // A fixed ring's fault comb m·N·fc far from the mesh harmonics, where a healthy
            // set has no planet-pass sidebands (`super::ring_lattice`). Its lines are
            // multiples of fc, which the non-synchronous excess counts as healthy already.
            // Masked: the other stages' and the shafts' lines, not the multiples of this
            // stage's rates relative to its carrier (no healthy line sits there).
            let others: Vec<f64> = members
                .iter()
                .filter(|o| o.stage != m.stage)
                .map(|o| o.period_order)
                .chain([1.0])
                .collect();
            let comb = ring_comb(&band, m, &others, side_orders);
            f.fault_lines_log10_p = comb.lattice.log10_p.max(-300.0);
            f.sideband_log10_p = comb.rank_log10_p.max(-300.0);
        }
        out.push(f);
    }
    if out.iter().all(|f| f.revolutions < 2) {
        // Not one member can be averaged: nothing in the record is judged by its TSA.
        let fastest = members.iter().map(|m| m.period_order).fold(0.0, f64::max);
        return Err(Error::invalid(
            "signal",
            format!(
                "too short for a time-synchronous average of any member: the fastest holds {} \
                 whole averaging period(s), 2 are needed ({:.2} input revolutions)",
                (x.revolutions() * fastest).floor().max(0.0),
                2.0 / fastest
            ),
        ));
    }
    let mut stages: Vec<StageFeatures> = Vec::new();
    for m in members {
        if stages.iter().any(|s| s.stage == m.stage) {
            continue;
        }
        let spacing = members
            .iter()
            .filter(|o| o.stage == m.stage)
            .map(|o| o.period_order)
            .fold(f64::INFINITY, f64::min);
        stages.push(stage_features(&spectrum, m.stage, m.mesh_order, spacing));
    }
    // Healthy lattice: every member's averaging period (carrier for a planetary stage,
    // shafts for a parallel one) and the input shaft.
    // Off that lattice and off the fault lines already found: the non-synchronous excess is
    // what neither explains (a crack's lines are local-fault evidence, not rattle).
    let healthy = healthy_lines(&band, &known, side_orders);
    let ns = nonsync_of_mask(
        &spectrum,
        &mask_of(&spectrum, healthy.iter().chain(&explained)),
        lo,
        hi,
    );
    for s in &mut stages {
        s.nonsync_log10_p = ns.log10_p;
        s.nonsync_ratio = ns.ratio;
        s.nonsync_order = ns.at;
        s.floor_colour = ns.colour;
    }
    Ok(Features {
        revolutions: x.revolutions(),
        members: out,
        stages,
        snr_db: f64::NAN,
    })
}

/// The member's teeth when its mesh is exactly that multiple of its averaging rate (the mesh
/// order is Z·P for every member whose period is its rotation: sun and planet relative to
/// the carrier, pinion and gear), for the regular-sideband exclusion of the fault lattice.
fn mesh_multiple(m: &GearMember) -> Option<u32> {
    let z = f64::from(m.teeth);
    ((m.mesh_order / m.period_order - z).abs() <= 1e-6 * z).then_some(m.teeth)
}

/// A member's fault-rate sideband family split at [`REGULAR_ORDER`] ([`family_evidence`]).
struct FamilyEvidence {
    /// log₁₀ p of the orders beyond [`REGULAR_ORDER`] (≤ 0).
    local_log10_p: f64,
    /// Their significant lines.
    local_lines: usize,
    /// log₁₀ p of the regular orders 1…[`REGULAR_ORDER`] (≤ 0).
    regular_log10_p: f64,
    /// Mean line power over the floor, (A/floor)², of the regular orders over that of the
    /// orders beyond (NaN when either is missing).
    dominance: f64,
}

impl FamilyEvidence {
    /// Nothing searched (p = 1): a ring's family, or none could be measured.
    const NONE: FamilyEvidence = FamilyEvidence {
        local_log10_p: 0.0,
        local_lines: 0,
        regular_log10_p: 0.0,
        dominance: f64::NAN,
    };
}

/// The fault-rate family `fam` of member `m` about its mesh harmonics with `params`
/// (orders n = 1…`n_sidebands`), split into the regular orders |n| ≤ [`REGULAR_ORDER`]
/// and those beyond: per part, Fisher's combination of each harmonic's lines (−2 Σ ln pᵢ ~
/// χ²(2K)) and the minimum over harmonics with Bonferroni. The mesh lines are found in
/// `centres`, the sidebands measured in `spectrum` ([`sideband_families_refined_on`]);
/// a local-order sideband found in a `masked` bin (the other members' healthy lines) is left
/// out.
/// Nothing (p = 1) for a ring or when the family cannot be searched.
fn family_evidence(
    spectrum: &Spectrum,
    centres: &Spectrum,
    m: &GearMember,
    fam: &Family,
    params: &SidebandParams,
    masked: Option<&[bool]>,
) -> FamilyEvidence {
    let mut out = FamilyEvidence::NONE;
    // A ring's fault rate N·fc is the planet-pass rate: its sidebands about the mesh
    // harmonics are lines every healthy planetary set has (McFadden & Smith 1985;
    // oracles.md B3), no fault evidence (likewise its fault lines, see
    // `features_of_angle_signal_with`).
    if m.member == "ring" {
        return out;
    }
    let Ok(r) = sideband_families_refined_on(
        spectrum,
        centres,
        m.mesh_order,
        std::slice::from_ref(fam),
        None,
        params,
    ) else {
        return out;
    };
    let harmonics = r.harmonics.len() as f64;
    let log10_p = |x: f64, k: usize| {
        if k == 0 {
            0.0
        } else {
            (ln_chi2_sf_even(x, k).min(0.0) + harmonics.ln()).min(0.0) / std::f64::consts::LN_10
        }
    };
    // (power sum, line count) of the regular orders and of those beyond, over harmonics.
    let (mut reg, mut rest) = ((0.0, 0usize), (0.0, 0usize));
    for f in r.harmonics.iter().filter_map(|h| h.families.first()) {
        // Fisher's −2 Σ ln p and line count per part, this harmonic.
        let (mut x_reg, mut k_reg, mut x_rest, mut k_rest) = (0.0, 0, 0.0, 0);
        for l in &f.lines {
            let x = -2.0 * l.p_value.max(f64::MIN_POSITIVE).ln();
            let power = if l.floor > 0.0 {
                (l.amplitude / l.floor).powi(2)
            } else {
                f64::NAN
            };
            // A local-order line found on another member's healthy line (`masked`, bins of
            // `spectrum`) is that line, not this member's. The regular orders stay: a
            // misaligned shaft's lines sit about the dominant line, inside its leakage.
            let on_healthy = masked.is_some_and(|mk| {
                spectrum
                    .nearest_bin(l.found_hz)
                    .is_some_and(|k| mk.get(k).copied().unwrap_or(false))
            });
            if l.n.unsigned_abs() <= REGULAR_ORDER {
                (x_reg, k_reg) = (x_reg + x, k_reg + 1);
                reg = (reg.0 + power, reg.1 + 1);
            } else if !on_healthy {
                (x_rest, k_rest) = (x_rest + x, k_rest + 1);
                rest = (rest.0 + power, rest.1 + 1);
                out.local_lines += usize::from(l.significant);
            }
        }
        out.regular_log10_p = out.regular_log10_p.min(log10_p(x_reg, k_reg));
        out.local_log10_p = out.local_log10_p.min(log10_p(x_rest, k_rest));
    }
    out.regular_log10_p = out.regular_log10_p.max(-300.0);
    out.local_log10_p = out.local_log10_p.max(-300.0);
    if reg.1 > 0 && rest.1 > 0 {
        out.dominance = (reg.0 / reg.1 as f64) / (rest.0 / rest.1 as f64);
    }
    out
}

/// TSA density of member `m` (samples per averaging period): enough to hold every order of
/// the input (no decimation), at least 8 samples per tooth, a 5-smooth count (fast FFTs of
/// the average, and the carrier residual's grid for a ring), at most 2¹⁶.
fn tsa_density(x: &AngleSignal, m: &GearMember) -> usize {
    whole_density(x.samples_per_rev, m.period_order)
        .max(crate::order::next_fast_len(8 * m.teeth as usize))
        .min(1 << 16)
}

/// Features of member `m` but its sideband family, which `features_band` sets on the
/// spectrum it belongs to; `pre` is its TSA when already made (a ring's, with the carrier
/// residual).
fn member_features(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    x: &AngleSignal,
    m: &GearMember,
    stages: usize,
    pre: Option<Tsa>,
) -> Result<MemberFeatures> {
    // A sun's or planet's TSA also with Hann-weighted revolutions, from the same pass: the
    // planet-pass sidebands beside its mesh harmonics are not synchronous with it.
    let tsa = match (pre, m.modulation_order) {
        (Some(t), _) => Ok((t, None)),
        (None, Some(_)) => time_synchronous_average_and_hann_cached(
            planner,
            cache,
            m.period_order,
            tsa_density(x, m),
        )
        .map(|(t, h)| (t, Some(h))),
        (None, None) => {
            time_synchronous_average_cached(planner, cache, m.period_order, tsa_density(x, m))
                .map(|t| (t, None))
        }
    };
    // Fewer than 2 whole periods (or none): no TSA indicators for this member, NaN (never
    // evidence); its spectral features are still computed by the caller.
    let (tsa, hann) = match tsa {
        Ok((t, h)) if t.revolutions >= 2 => (t, h),
        Ok((t, _)) => return Ok(without_tsa(m, stages, t.revolutions)),
        Err(Error::TooShort { .. }) => return Ok(without_tsa(m, stages, 0)),
        Err(e) => return Err(e),
    };
    let gp = GearSignalParams::new(m.teeth);
    let g = gear_signals_with(planner, &tsa.average, &gp)?;
    let sync_excess = match tsa.noise_rms {
        Some(nr) if nr > 0.0 => {
            let half = tsa.samples_per_rev / 2;
            let harmonics = half / m.teeth as usize;
            let removed = gp.shaft_orders + harmonics * (1 + 2 * gp.sidebands);
            let kept = half.saturating_sub(removed).max(1) as f64 / half as f64;
            let p = g.difference.iter().map(|d| d * d).sum::<f64>() / g.difference.len() as f64;
            p / (nr * nr * kept)
        }
        _ => f64::NAN,
    };
    let safe = |r: Result<f64>| r.unwrap_or(f64::NAN);
    let fm4_hann = match &hann {
        Some(h) => safe(gear_signals_with(planner, h, &gp).and_then(|gh| fm4(&gh.difference))),
        None => f64::NAN,
    };
    // The sideband family is set by `features_band`, on the spectrum it belongs to.
    Ok(MemberFeatures {
        fm4_hann,
        tsa_samples: tsa.samples_per_rev,
        fm4: safe(fm4(&g.difference)),
        m6a: safe(m6a(&g.difference)),
        na4: safe(kurtosis(&g.residual)),
        fm0: safe(fm0(&tsa.average, &g.mesh_amplitudes)),
        energy_ratio: safe(energy_ratio(&g.difference, &g.regular)),
        sync_excess,
        ..without_tsa(m, stages, tsa.revolutions)
    })
}

/// The features of member `m` with `revolutions` whole averaging periods before its TSA
/// indicators are computed: every one NaN (all that a member with fewer than 2 has), the
/// spectral ones not yet set (`features_band` sets them).
fn without_tsa(m: &GearMember, stages: usize, revolutions: usize) -> MemberFeatures {
    let fam_ev = FamilyEvidence::NONE;
    MemberFeatures {
        member: m.label(stages),
        stage: m.stage,
        teeth: m.teeth,
        fault_order: m.fault_order,
        revolutions,
        fm4: f64::NAN,
        m6a: f64::NAN,
        na4: f64::NAN,
        fm0: f64::NAN,
        energy_ratio: f64::NAN,
        fm4_hann: f64::NAN,
        tsa_samples: 0,
        sideband_log10_p: fam_ev.local_log10_p,
        regular_sideband_log10_p: fam_ev.regular_log10_p,
        regular_dominance: fam_ev.dominance,
        sideband_lines: fam_ev.local_lines,
        sync_excess: f64::NAN,
        fault_lines_log10_p: 0.0,
    }
}

/// The fault-rate sideband family of member `m` in `spectrum` about the mesh lines of
/// `centres` ([`family_evidence`]): the family `l·fm' ± n·f_fault` (f_fault = `m.fault_order`,
/// fm' the strongest line within 0.2 % of l·fm), each sideband searched within 0.2 % of its
/// order (at least a bin).
fn member_family(
    spectrum: &Spectrum,
    centres: &Spectrum,
    m: &GearMember,
    masked: Option<&[bool]>,
) -> FamilyEvidence {
    let fam = Family {
        name: format!("{}-fault", m.member),
        spacing_hz: m.fault_order,
    };
    let params = SidebandParams {
        speed_tol_rel: 0.002,
        ..SidebandParams::default()
    };
    family_evidence(spectrum, centres, m, &fam, &params, masked)
}

/// The regular sideband reach of `f`'s fault lattice, once its family is set: orders 1–2
/// ([`REGULAR_ORDER`]), or 1–6 ([`NARROW_REGULAR_ORDER`]) when the family is narrow — its
/// regular orders stand out of the noise (p < [`ALPHA`]) with ≥ [`DOMINANCE`] × the power
/// per line of orders 3–6, the signature of run-out or misalignment, whose own harmonics
/// orders 3–6 then are.
fn regular_order(f: &MemberFeatures) -> u32 {
    let narrow = f.regular_dominance >= DOMINANCE && f.regular_sideband_log10_p < ALPHA.log10();
    if narrow {
        NARROW_REGULAR_ORDER
    } else {
        REGULAR_ORDER
    }
}

/// Sets the sideband fields of `f` from `ev`.
fn set_family(f: &mut MemberFeatures, ev: FamilyEvidence) {
    f.sideband_log10_p = ev.local_log10_p;
    f.regular_sideband_log10_p = ev.regular_log10_p;
    f.regular_dominance = ev.dominance;
    f.sideband_lines = ev.local_lines;
}

/// Hann amplitude spectrum, in orders of the input shaft, of `r`, the record with its
/// carrier-synchronous part removed ([`crate::tsa`]'s synchronous residual at the carrier
/// rate `fc`, orders): every healthy line of a planetary stage with a fixed ring is a multiple
/// of fc (McFadden & Smith 1985; oracles.md B3), so what remains is the stage's
/// non-carrier-periodic content — a sun or planet fault's lines a·P + b·fc among it — with no
/// healthy line leaking into it. `r`'s samples are windowed in place and go to the planner's
/// pool.
fn carrier_residual_spectrum(planner: &mut Planner, r: AngleSignal, fc: f64) -> Result<Spectrum> {
    let mut s = order_spectrum_owned(planner, r, Window::Hann, AmplitudeScaling::Peak)?;
    // Carrier orders → input orders.
    for f in &mut s.frequencies {
        *f *= fc;
    }
    s.resolution *= fc;
    s.enbw_hz *= fc;
    s.fs *= fc;
    Ok(s)
}

/// Largest bin value within ±`half` of `order` (scallop-safe line amplitude).
pub(crate) fn line(spectrum: &Spectrum, order: f64, half: f64) -> f64 {
    let (_, v) = spectrum.band(order - half, order + half);
    v.iter().copied().fold(0.0, f64::max)
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn stage_features(spectrum: &Spectrum, stage: usize, fm: f64, spacing: f64) -> StageFeatures {
    let half = 1.5 * spectrum.resolution;
    let a: Vec<f64> = (1..=3)
        .map(|l| line(spectrum, l as f64 * fm, half))
        .collect();
    let a1 = a[0].max(f64::MIN_POSITIVE);
    let n_side = 6.0;
    let (_, band) = spectrum.band(fm - n_side * spacing, fm + n_side * spacing);
    let floor = median(band.to_vec());
    // A floor of fewer than SUB_FLOOR_BINS bins is no floor: a short record of a slow
    // carrier has no bin at all within ±spacing/2 (measured: a healthy 1 s dds record at
    // 1000 r/min, fc ≈ 0.2 bins, had "subharmonic" 5.6·10²¹⁰, the line over the smallest
    // float, and was labelled worn at p 10⁻²²²); that sub-harmonic is then not measured.
    // Ratios are ≥ 0, so the fold from NaN is their maximum, or NaN when none is measured.
    let sub = [fm / 2.0, fm / 3.0]
        .iter()
        .filter_map(|&f| {
            let (_, b) = spectrum.band(f - 0.5 * spacing, f + 0.5 * spacing);
            (b.len() >= SUB_FLOOR_BINS).then(|| {
                let fl = median(b.to_vec()).max(f64::MIN_POSITIVE);
                line(spectrum, f, half) / fl
            })
        })
        .fold(f64::NAN, f64::max);
    StageFeatures {
        stage,
        mesh_order: fm,
        mesh_amplitude: a[0],
        harmonic_ratio: (a[1] + a[2]) / a1,
        floor_ratio: floor / a1,
        subharmonic_ratio: sub,
        nonsync_log10_p: 0.0,
        nonsync_ratio: f64::NAN,
        nonsync_order: f64::NAN,
        floor_colour: f64::NAN,
    }
}
