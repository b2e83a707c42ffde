//! Diagnosis: label a recording `healthy`, `cracked` or `worn`, with the evidence behind the
//! label, plus findings beyond the labels (bearing races, misalignment).
//!
//! ## Pipeline
//! 1. **Setup** ([`setup`]): the toothed members of the gearbox ([`gear_members`]) and the
//!    input-shaft angle (constant `--rpm`, a tach channel, or the file's own sidecar /
//!    metadata). A constant speed is checked against the record's healthy lines
//!    ([`check_speed`]) and replaced by the measured one when it is off by more than half a
//!    bin at the highest line used (every lattice test needs exact orders). Without a gearbox, **blind mode** ([`discover`]) finds the dominant mesh-like
//!    line, a shaft whose multiple it is, and analyses that one gear; without a sample rate it
//!    works in cycles per sample and says so.
//! 2. **Features** ([`compute_features`]), all in the input shaft's angle domain and scale-free
//!    (overall level is never a feature — it depends on sensor, mounting and session):
//!    per member, the TSA over its averaging period (FM4, NA4, M6A of the difference /
//!    residual signals, the synchronous excess of the average over its own noise), the
//!    sideband family l·fm ± n·f_fault and the fault lattice a·P + b·fc over the whole band
//!    ([`fault_lattice`]); per stage,
//!    the mesh-harmonic ratio, the floor about fm, the sub-harmonic lines, and the
//!    non-synchronous excess ([`nonsync_excess`]: power off the lattice of healthy lines —
//!    multiples of carrier and shaft rates, bearing modulations — over the noise floor).
//! 3. **Reference** ([`Reference`]): with `--baseline` (healthy recordings of the same
//!    machine, each split into segments), per-member statistics of the baseline; the record
//!    is then analysed in segments of the same length (same number of averaged revolutions)
//!    and the feature-wise median compared. Without a baseline, the simulator
//!    [`calibration`] (healthy cases across geometries, speeds, loads and SNR), with statistics
//!    per member role (sun, planet, ring, pinion, gear; see [`Reference::pooled`]).
//!    Against the calibration, a record whose estimated SNR exceeds the calibration's
//!    highest ([`Reference::snr_db_max`], 40 dB) is judged with white noise added down to
//!    it ([`dither_to`]): a healthy machine's small deterministic lines are evidence only at
//!    an SNR the calibration has seen.
//! 4. **Decision** ([`decide`]): one-sided prediction-interval p-values against the
//!    reference, Bonferroni within the local-fault and the wear groups, family-wise level
//!    [`ALPHA`] = 0.01.
//! 5. **Findings** beyond the label: misalignment (see the rules below) and bearings
//!    ([`bearing_findings`]): kurtogram band → envelope spectrum → fault
//!    families of the gearbox's `[[bearing]]`s; the strongest flagged family per bearing is a
//!    finding on that race. When a gear member is labelled faulty, the envelope lines its
//!    fault explains (m·f_fault + j·fc, [`GearEnvelopeLattice`]) are set aside first.
//!
//! ## Rules and their physical basis
//! * **Local tooth fault → `cracked`** (crack, broken or chipped tooth). A damaged tooth
//!   changes the mesh once per turn of its gear: angle-periodic impulsiveness in the TSA
//!   residual/difference signal (FM4, NA4, M6A > Gaussian; Stewart 1977, Zakrajsek 1993), a
//!   periodic component the average keeps while noise falls as 1/√R (synchronous excess),
//!   sidebands of the mesh harmonics at the faulty member's rate and direct lines there
//!   (McFadden & Smith 1985). For a fixed sensor on a planetary ring, a sun fault is seen once
//!   per *absolute* sun turn (fm ± n·fs, DIGEST §1), sun and planet fault lines are modulated
//!   by the planet-pass window: they form the lattice a·P ± b·fc (P the member's rate
//!   relative to the carrier) up to where the impacts excite the structure, which is tested
//!   on the record with its carrier-synchronous part subtracted, so no healthy line leaks
//!   into it ([`fault_lattice`]). A fixed ring's cracked tooth is met by each of the N
//!   planets at the same place: its lines are the comb m·N·fc, tested on the record between
//!   the mesh harmonics, where a healthy set has no planet-pass sidebands
//!   ([`RING_WINDOW_REACH`]). The member is the owner of the strongest evidence.
//!   The 1st- and 2nd-order sidebands of the member's rate about each mesh harmonic
//!   ([`REGULAR_ORDER`]) are left out of both tests: they belong to the regular meshing
//!   (Stewart 1977) and are what an eccentric or misaligned shaft raises — once per turn for
//!   an offset, twice for a tilt (DIGEST §3) — whereas a local fault spreads its lines over
//!   every order (Randall 1982). Measured: a helicopter sun offset of 0.3 mm was labelled
//!   cracked (p 1.4e-13) from those sidebands; now it is healthy with a finding.
//! * **Misalignment → a finding** (not a label): a member whose regular sidebands stand
//!   above its healthy reference (Bonferroni over the members at [`ALPHA`]) and carry
//!   ≥ [`DOMINANCE`] × the power per line of its orders 3–6. Such a narrow family is a
//!   smooth once- or twice-per-turn modulation (run-out, eccentricity, misalignment), whose
//!   own harmonics are its orders 3–6: that member's `sideband` evidence is then shown but
//!   not judged ([`NARROW_FAMILY`]), and its fault lattice leaves out the sidebands within
//!   [`NARROW_REGULAR_ORDER`] orders of each mesh harmonic; a local fault's wide, flat
//!   family still shows beyond them and in the TSA indicators (measured: a synthetic 25/67
//!   pair with ordinary run-out, 5 %, 1 %, 0.5 % at 1×, 2×, 3× the pinion's rate, was
//!   cracked at confidence 1.000 before, healthy with the finding now; with one pinion
//!   tooth's mesh dipping by 25 % it stays cracked). A shaft misaligned far beyond the mesh
//!   deflection loses contact once per turn and impacts; those impacts put lines on every
//!   order, so such a record can be labelled `cracked` as well as carry the finding
//!   (measured: xiao2020 at 30 N·m with a 0.1 mm sun offset, and a 0.3° helicopter sun
//!   tilt: sun fault lines on the carrier residual, p 5e-23 and 4e-20).
//! * **Distributed wear → `worn`.** Wear changes every tooth's profile alike: it adds no
//!   once-per-turn impulse (low impulsiveness) but changes the mesh waveform — synchronous
//!   content outside the regular meshing components grows (each member's energy ratio,
//!   Swansson 1980; FM0, Stewart 1977; the TSA's synchronous excess), mesh harmonics change
//!   relative to the fundamental (harmonic ratio), sidebands broaden and the floor about
//!   the mesh harmonics rises, and backlash growth brings sub-harmonics (DIGEST §2: f/3 once
//!   the dimensionless backlash exceeds 0.5). A profile worn deeper than the mesh deflection
//!   loses contact and impacts; the impacts excite the structure's resonances and shape the
//!   floor between the healthy lines (floor colour, [`NonSync::colour`]), where sensor noise
//!   leaves it flat. A worn profile that loses contact responds off
//!   the healthy lattice of carrier/shaft multiples (non-synchronous excess, tested against
//!   the noise floor itself; judged only against a machine baseline, because simulated
//!   healthy sets at light load already carry off-lattice lines — see [`NOT_JUDGED`]). When
//!   both groups are significant, the more significant names the fault (ties: local). A
//!   worn profile that loses contact impacts and puts lines off the lattice, which raises the
//!   local features too — against a simulated machine baseline (`validate --baseline`, 300
//!   cases) 50 of 100 worn cases had a significant local group, and with local-first
//!   precedence they were labelled cracked — while a severe local fault changes the meshing
//!   pattern enough to raise FM0 and the energy ratio (Stewart 1977).
//! * **`healthy`** otherwise; the confidence is then the adjusted p-value of the strongest
//!   evidence (1 = nothing stands out) times the share of the tests whose feature could be
//!   measured (a record too short for the TSAs cannot show a crack's impulsiveness, and is
//!   not called healthy with the confidence of one that could).
//!
//! ## What it does not know
//! Thresholds from the calibration hold for machines like the simulated ones; real machines
//! differ in transfer path and noise. Give a baseline whenever one exists: it is the only
//! reference that knows the machine. See the closing notes of issue 7 for the measured
//! accuracy on simulated and real data.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `members.rs` | [`GearMember`], [`gear_members`]: averaging periods and fault rates per member |
//! | `features.rs` | [`Features`], [`compute_features`] |
//! | `fault_lattice.rs` | [`fault_lattice`]: a member's fault lines a·P + b·fc against the floor beside them |
//! | `nonsync.rs` | [`nonsync_excess`]: deterministic power off the healthy line lattice, against the noise floor |
//! | `blind.rs` | [`discover`], [`mesh_line`]: structure of a signal without a gearbox |
//! | `reference.rs` | [`Reference`], [`Stat`]: healthy statistics and prediction p-values |
//! | `decide.rs` | [`decide`], [`Diagnosis`], [`Evidence`], [`Finding`] |
//! | `bearing.rs` | [`bearing_findings`] |
//! | `gear_envelope.rs` | [`GearEnvelopeLattice`]: the envelope lines a faulty gear member explains, set aside from bearing findings |
//! | `pipeline.rs` | [`setup`], [`diagnose_with`], [`baseline_reference`], segments |
//! | `dither.rs` | [`estimate_snr`], [`estimate_snr_resolved`], [`dither_to`]: a record cleaner than the calibration's records (its floor resolved where line leakage fills it) is judged at their highest SNR |
//! | `quality.rs` | [`require_vibration`], [`clipping`], [`band_note`], [`MIN_MESH_HARMONICS`], [`TSA_INDICATORS`]: checks of the record itself |
//! | `sidecar.rs` | [`self_description`]: gearbox and speed from a file's own metadata, and what in it could not be used |
//! | `calibration.rs` | [`calibration`], [`calibrate`] (`calibration_v1.json`), [`PATH_DEPENDENT`] (held, judged only against a baseline) |
//! | `cases.rs` | [`draw_case`]: random simulated cases |
//! | `baseline_case.rs` | [`diagnose_against_baseline`]: a validation case judged against a simulated baseline of its machine |
//! | `validate.rs` | [`validate`], [`roc_auc`]: the validation harness |
//! | `signature.rs` | [`fault_signature`]: a simulated fault's change of the record against a 5 % load change |
//! | `ideal_detector.rs` | [`ideal_bound`], [`ideal_roc`], [`roc_at`], [`deflection`]: the best any detector could do on a run's cases (the matched filter that knows each healthy twin) |
//! | `parallel.rs` | [`parallel_map`]: the work queue of `validate` and batch `diagnose` |

mod baseline_case;
mod bearing;
mod blind;
mod calibration;
mod cases;
mod decide;
mod dither;
mod fault_lattice;
mod features;
mod gear_envelope;
mod ideal_detector;
mod members;
mod nonsync;
mod parallel;
mod pipeline;
mod quality;
mod reference;
mod ring_lattice;
mod sidecar;
mod signature;
mod speed;
mod validate;

pub use baseline_case::{
    baseline_configs, diagnose_against_baseline, BASELINE_LOAD, BASELINE_RECORDS,
    BASELINE_SEGMENTS, BASELINE_SPEED,
};
pub use bearing::bearing_findings;
pub use blind::{discover, mesh_line, BlindStructure, MIN_SHAFT_HARMONICS};
pub use calibration::{calibrate, calibration, simulate_features, PATH_DEPENDENT};
pub use cases::{draw_case, CaseTruth, GeometryPool};
pub use decide::{
    decide, Diagnosis, Evidence, Finding, ALPHA, CALIBRATION_CAUTION, DOMINANCE, MEMBER_RESOLUTION,
    MISALIGNMENT, NARROW_FAMILY, NOT_JUDGED, SEAM_GAUSSIAN_SD,
};
pub use dither::{
    dither_to, estimate_snr, estimate_snr_resolved, SnrEstimate, DITHER_SEED, LEAKAGE_RISE_DB,
    RESOLVED_NPERSEG, SNR_MAX_SAMPLES,
};
pub use fault_lattice::{
    fault_lattice, FaultLattice, Lattice, NARROW_REGULAR_ORDER, REGULAR_ORDER,
};
pub use features::{
    compute_features, compute_features_with, features_of_angle_signal,
    features_of_angle_signal_with, samples_per_rev, Features, MemberFeatures, StageFeatures,
    BAND_TOP, SUB_FLOOR_BINS,
};
pub use gear_envelope::GearEnvelopeLattice;
pub use ideal_detector::{deflection, ideal_bound, ideal_roc, roc_at, IdealBound, D_CERTAIN};
pub use members::{bearing_orders, gear_members, GearMember};
pub use nonsync::{nonsync_excess, NonSync};
pub use parallel::parallel_map;
pub use pipeline::{
    baseline_matches, baseline_reference, diagnose_with, median_features, segment_features, setup,
    Setup, Speed, BASELINE_SPEED_TOLERANCE, UNSEEN_FAULT_NOTE, UNSEEN_NOTE,
};
pub use quality::{
    band_note, clipping, few_periods_note, mesh_harmonics, require_vibration, Clipping,
    CRACK_HARMONIC, MESH_NORMALISED, MIN_MESH_HARMONICS, MIN_RAIL_SAMPLES, PILE_UP, TSA_INDICATORS,
};
pub use reference::{
    member_points_to, member_value, min_sd, role, stage_value, Reference, SnrTrend, Stat,
    MEMBER_FEATURES, MEMBER_WEAR_FEATURES, MIN_MEAN_PROBIT, MIN_SD, MIN_SD_PROBIT,
    MIN_TREND_RECORDS, SELF_REFERENCED, STAGE_FEATURES,
};
pub use ring_lattice::RING_WINDOW_REACH;
pub use sidecar::{self_description, SelfDescription};
pub use signature::{fault_signature, Signature, LOAD_STEP};
pub use speed::{
    check_speed, healthy_comb, order_comb_lines, SpeedCheck, ALIAS_RATIO, HARMONICS, MIN_LINES,
    PROMINENCE, SEARCH, SEPARATION, SIDEBANDS, WIDE_MIN_LINES, WIDE_SEARCH,
};
pub use validate::{
    roc_auc, validate, CaseReference, CaseResult, SignatureSummary, SnrBand, ValidationReport,
    DETECTABLE_D, LABELS,
};
