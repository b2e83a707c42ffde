//! A simulated recording: gearbox + operating point + faults → housing acceleration, tach and
//! component velocities, with the ground truth.
//!
//! The planetary stage of the gearbox is integrated with [`PlanetaryModel`]; the fixed sensor
//! is [`super::sensor`]. Fault specifications (`--fault`):
//! ```text
//! crack:member=sun|ring|planet|planetK,depth=1.8mm,angle=60deg[,tooth=0]   root crack (C3)
//! wear:member=sun|ring|planet|planetK,depth=0.2mm                          distributed wear (C5)
//! misalign:tilt=0.3deg,offset=0.3mm                                        sun-shaft misalignment
//! ```
//! `planet` means every planet, `planetK` planet K (1-based).
//!
//! ## Misalignment mapping (DIGEST §3; the paper derives k′(t) by finite elements, so this
//! mapping is ours)
//! The sun shaft is tilted by γ and offset by e, both turning with the sun. Seen from planet n
//! the misalignment direction is at β(t) − ψn, β = 2π(fs − fc)t:
//! * tilt: face mismatch F_βy(t) = b·γ·|cos(β − ψn)| (b the face width) raises the ISO
//!   6336-1 face load factor K_Hβ = 1 + F_βy/(2δ̄) (≤ 2), else √(2F_βy/δ̄), δ̄ the mean mesh
//!   deflection; the sun-mesh stiffness becomes k/K_Hβ — a modulation at 2(fs − fc) and its
//!   harmonics, i.e. sidebands around fm;
//! * offset: the sun centre moves by e along β, a transmission error e·sin(β − ψn + αs) at
//!   1× (fs − fc) on each sun mesh, and the centre-distance change e·cos(β − ψn) changes the
//!   stiffness by the factor 1 − (e/m)·cos(β − ψn); their product adds 2× content.

use super::dynamics::{
    MeshModulation, OdeSystem, PlanetaryModel, PlanetaryModelSpec, Rk4, StiffnessCurve,
};
use super::planetary::{Body, PlanetaryParams};
use super::sensor::{add_noise, tach, Biquad, SensorSpec};
use super::stiffness::{mesh_stiffness, GearPair, MeshKind, RootCrack, ToothFault};
use crate::gearbox::{Gearbox, Kinematics, Stage, StageKinematics};
use crate::random::Rng;
use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// A fault to simulate.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Fault {
    /// Root crack on one tooth.
    Crack {
        /// `sun`, `ring`, `planet` (all) or `planetK` (1-based).
        member: String,
        /// Crack depth q, m.
        depth_m: f64,
        /// Crack angle υ, rad.
        angle_rad: f64,
        /// Tooth index (0-based).
        tooth: u32,
    },
    /// Distributed wear.
    Wear {
        /// `sun`, `ring`, `planet` (all) or `planetK`.
        member: String,
        /// Maximum wear depth, m.
        depth_m: f64,
    },
    /// Sun-shaft misalignment.
    Misalign {
        /// Tilt γ, rad.
        tilt_rad: f64,
        /// Offset e, m.
        offset_m: f64,
    },
}

impl Fault {
    /// The planets (0-based) a member name designates, or `None` for sun/ring.
    fn planets(member: &str, n: usize) -> Result<Option<Vec<usize>>> {
        match member {
            "sun" | "ring" => Ok(None),
            "planet" => Ok(Some((0..n).collect())),
            m => match m
                .strip_prefix("planet")
                .and_then(|k| k.parse::<usize>().ok())
            {
                Some(k) if (1..=n).contains(&k) => Ok(Some(vec![k - 1])),
                _ => Err(Error::invalid(
                    "fault `member`",
                    format!("`{m}`: expected sun, ring, planet or planet1..planet{n}"),
                )),
            },
        }
    }
}

fn parse_quantity(key: &str, v: &str, units: &[(&str, f64)]) -> Result<f64> {
    let v = v.trim();
    for (u, scale) in units {
        if let Some(num) = v.strip_suffix(u) {
            if let Ok(x) = num.trim().parse::<f64>() {
                if x.is_finite() && x >= 0.0 {
                    return Ok(x * scale);
                }
            }
        }
    }
    let names: Vec<&str> = units.iter().map(|(u, _)| *u).collect();
    Err(Error::invalid(
        format!("fault `{key}`"),
        format!(
            "`{v}`: expected a non-negative number with a unit ({})",
            names.join(", ")
        ),
    ))
}

const LENGTH: &[(&str, f64)] = &[("mm", 1e-3), ("um", 1e-6), ("m", 1.0)];
const ANGLE: &[(&str, f64)] = &[("deg", PI / 180.0), ("rad", 1.0)];

impl FromStr for Fault {
    type Err = Error;

    /// Parses `crack:…`, `wear:…` or `misalign:…` (see the module docs).
    fn from_str(s: &str) -> Result<Fault> {
        let (kind, rest) = s.split_once(':').unwrap_or((s, ""));
        let mut kv = Vec::new();
        for part in rest.split(',').filter(|p| !p.trim().is_empty()) {
            let (k, v) = part.split_once('=').ok_or_else(|| {
                Error::invalid("fault", format!("`{part}` is not KEY=VALUE in `{s}`"))
            })?;
            kv.push((k.trim(), v.trim()));
        }
        let get = |k: &str| kv.iter().find(|(key, _)| *key == k).map(|(_, v)| *v);
        let allowed = |keys: &[&str]| -> Result<()> {
            for (k, _) in &kv {
                if !keys.contains(k) {
                    return Err(Error::invalid(
                        "fault",
                        format!("unknown key `{k}` for {kind} (known: {})", keys.join(", ")),
                    ));
                }
            }
            Ok(())
        };
        let need = |k: &str| {
            get(k).ok_or_else(|| Error::invalid("fault", format!("{kind} needs `{k}=` in `{s}`")))
        };
        match kind.trim() {
            "crack" => {
                allowed(&["member", "depth", "angle", "tooth"])?;
                Ok(Fault::Crack {
                    member: need("member")?.to_string(),
                    depth_m: parse_quantity("depth", need("depth")?, LENGTH)?,
                    angle_rad: match get("angle") {
                        Some(a) => parse_quantity("angle", a, ANGLE)?,
                        None => 45f64.to_radians(),
                    },
                    tooth: match get("tooth") {
                        Some(t) => t.parse().map_err(|_| {
                            Error::invalid("fault `tooth`", format!("`{t}` is not a tooth index"))
                        })?,
                        None => 0,
                    },
                })
            }
            "wear" => {
                allowed(&["member", "depth"])?;
                Ok(Fault::Wear {
                    member: need("member")?.to_string(),
                    depth_m: parse_quantity("depth", need("depth")?, LENGTH)?,
                })
            }
            "misalign" => {
                allowed(&["tilt", "offset"])?;
                Ok(Fault::Misalign {
                    tilt_rad: get("tilt")
                        .map(|v| parse_quantity("tilt", v, ANGLE))
                        .transpose()?
                        .unwrap_or(0.0),
                    offset_m: get("offset")
                        .map(|v| parse_quantity("offset", v, LENGTH))
                        .transpose()?
                        .unwrap_or(0.0),
                })
            }
            other => Err(Error::Unknown {
                kind: "fault kind".into(),
                name: other.into(),
                known: "crack, wear, misalign".into(),
            }),
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::Crack {
                member,
                depth_m,
                angle_rad,
                tooth,
            } => write!(
                f,
                "crack:member={member},depth={}mm,angle={}deg,tooth={tooth}",
                depth_m * 1e3,
                angle_rad.to_degrees()
            ),
            Fault::Wear { member, depth_m } => {
                write!(f, "wear:member={member},depth={}mm", depth_m * 1e3)
            }
            Fault::Misalign { tilt_rad, offset_m } => {
                write!(
                    f,
                    "misalign:tilt={}deg,offset={}mm",
                    tilt_rad.to_degrees(),
                    offset_m * 1e3
                )
            }
        }
    }
}

/// What to simulate.
#[derive(Debug, Clone)]
pub struct SimulationConfig {
    /// The gearbox (its first planetary stage is simulated).
    pub gearbox: Gearbox,
    /// Input-shaft speed, r/min.
    pub rpm: f64,
    /// Input-shaft torque, N·m.
    pub torque_nm: f64,
    /// Recorded duration, s (after the warm-up).
    pub duration_s: f64,
    /// Output sample rate, Hz.
    pub fs: f64,
    /// Faults.
    pub faults: Vec<Fault>,
    /// Additive-noise SNR, dB (`None`: no noise).
    pub snr_db: Option<f64>,
    /// Seed of every random draw.
    pub seed: u64,
    /// Component outputs: `sun`, `ring`, `carrier`, `planetK` (velocities, carrier frame,
    /// channels `NAME.vx`, `.vy`, `.vu` in m/s), and `mesh`: the contact force of every mesh
    /// (N, compression positive, including its mean), channels `mesh.sun1..N` and
    /// `mesh.ring1..N` of the planetary stage, then `mesh.stageK` for every simulated
    /// parallel stage K (1-based), on the sample grid of `housing_accel`. Mesh channels
    /// follow the component channels, before the tach.
    pub outputs: Vec<String>,
    /// Discarded start-up time, s (default: 0.1 s or 30 carrier-frame transients, see docs).
    pub warmup_s: f64,
    /// Fixed sensor.
    pub sensor: SensorSpec,
    /// Mesh stiffness samples per mesh cycle of the potential-energy tables.
    pub samples_per_mesh: usize,
    /// Step bound ω_max·h of the RK4 integration (see [`PlanetaryModel::stable_step`]).
    pub max_omega_h: f64,
}

impl SimulationConfig {
    /// Defaults: 1000 r/min, 30 N·m, 1 s at 51 200 Hz, no faults, no noise, seed 0, 0.1 s
    /// warm-up, sensor at 0 rad with window exponent 8 (harmonics up to 8 of the carrier, so
    /// planet-pass sidebands ±N·fc exist for N ≤ 8; oracles.md B3), a 3 kHz structural resonance
    /// (ζ = 0.05) and the ring mass as housing mass. The 30 N·m is xiao2020's operating
    /// point; `gearscope simulate` without `--torque` uses each preset's own
    /// ([`super::nominal_torque_nm`]: dds 7.61, helicopter 18 737 N·m).
    pub fn new(gearbox: Gearbox) -> SimulationConfig {
        SimulationConfig {
            gearbox,
            rpm: 1000.0,
            torque_nm: 30.0,
            duration_s: 1.0,
            fs: 51_200.0,
            faults: Vec::new(),
            snr_db: None,
            seed: 0,
            outputs: Vec::new(),
            warmup_s: 0.1,
            sensor: SensorSpec {
                angle_rad: 0.0,
                window_exponent: 8.0,
                resonance_hz: 3000.0,
                resonance_damping: 0.05,
                housing_mass_kg: 0.0,
                direct_path_gain: 1.0,
            },
            samples_per_mesh: 64,
            max_omega_h: 2.0,
        }
    }
}

/// The ground truth written beside a simulated recording.
#[derive(Debug, Clone, Serialize)]
pub struct GroundTruth {
    /// Gearbox name.
    pub gearbox: String,
    /// The gearbox description itself.
    pub gearbox_description: Gearbox,
    /// Input speed, r/min.
    pub rpm: f64,
    /// Input torque, N·m.
    pub torque_nm: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Sample rate, Hz.
    pub fs: f64,
    /// Faults (empty = healthy).
    pub faults: Vec<Fault>,
    /// Fault specifications as given.
    pub fault_specs: Vec<String>,
    /// Label implied by the faults: healthy, cracked, worn (misalignment alone: healthy).
    pub label: String,
    /// SNR, dB.
    pub snr_db: Option<f64>,
    /// Seed.
    pub seed: u64,
    /// Channel names.
    pub channels: Vec<String>,
    /// Channel units.
    pub units: Vec<String>,
    /// Kinematics at the simulated speed.
    pub kinematics: Kinematics,
    /// Integration step, s.
    pub step_s: f64,
    /// Mean contact force of every sun mesh then ring mesh over the record, N.
    pub mean_mesh_force_n: Vec<f64>,
    /// Stages (1-based) whose dynamics were simulated: the planetary stage and every parallel
    /// stage that gives `module_mm` (a parallel stage without a module is left out).
    pub simulated_stages: Vec<usize>,
    /// gearscope version.
    pub version: String,
}

/// A simulated recording.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// Channels: housing acceleration (m/s²), component velocities (m/s), mesh forces (N, with
    /// `mesh` in the outputs), tach (V); names in `truth.channels`.
    pub channels: Vec<Vec<f64>>,
    /// Ground truth and metadata.
    pub truth: GroundTruth,
}

fn cracked(member: &str, depth_m: f64, angle_rad: f64, tooth: u32) -> ToothFault {
    ToothFault::Crack {
        member: member.into(),
        tooth,
        crack: RootCrack { depth_m, angle_rad },
    }
}

/// Largest |SNR| (dB) [`simulate`] accepts: 300 dB is an amplitude ratio of 10¹⁵, past
/// f64's 16 significant digits.
pub const SNR_LIMIT_DB: f64 = 300.0;

/// Most internal samples (at 2·fs, warm-up included) per channel [`simulate`] runs: 2²⁶, half
/// a gigabyte per channel of f64 (≈ 11 min at 51.2 kHz). Before this bound `--duration 3600`
/// aborted on a failed 2.9 GB allocation instead of an error.
pub const MAX_INTERNAL_SAMPLES: usize = 1 << 26;

/// Most RK4 sub-steps per recorded interval (2¹²): the default `max_omega_h` = 2 needs 1–2;
/// a bound of 10⁻¹² asked for 10¹² per interval and ran without end.
pub const MAX_SUBSTEPS: usize = 1 << 12;

/// `Ok` when `sub` sub-steps per interval are within [`MAX_SUBSTEPS`].
fn check_substeps(sub: usize, max_omega_h: f64) -> Result<()> {
    if sub <= MAX_SUBSTEPS {
        return Ok(());
    }
    Err(Error::invalid(
        "max_omega_h",
        format!(
            "{max_omega_h} needs {sub} RK4 sub-steps per sample interval, more than \
             {MAX_SUBSTEPS}: raise it (2 is stable and the default)"
        ),
    ))
}

/// Runs a simulation. `progress` is called with the completed fraction (0…1).
///
/// The model is recorded at 2·fs, then every channel but the tach is low-pass filtered and
/// decimated to fs ([`super::decimate`]). It is integrated with RK4 steps h = 1/(sub·fs),
/// sub the fewest with ω_max·h ≤ `max_omega_h` (sub = 1 for xiao2020 at 51.2 kHz and the
/// default bound 2); the in-between sample comes from the dense output of the steps
/// ([`Rk4::interval_with_midpoint`]). Point sampling at fs would fold the
/// mesh-force products above fs/2 back into the band (measured: lines at every carrier-lattice
/// line ± (fs mod fc), up to −8 dB re RMS in a healthy set). Noise is added after decimation;
/// the tach is generated at fs.
///
/// # Errors
/// [`Error::InvalidParameter`] for a gearbox without a planetary stage (or not ring-fixed,
/// sun-input), a bad operating point, output name or fault, an SNR outside ±[`SNR_LIMIT_DB`]
/// (naming `snr`), or a record longer than [`MAX_INTERNAL_SAMPLES`] (naming `duration`);
/// errors of the stiffness and model construction.
pub fn simulate(cfg: &SimulationConfig, progress: &mut dyn FnMut(f64)) -> Result<Simulation> {
    use super::decimate::{decimate_by_2, taps, HALF};
    for (name, v) in [("fs", cfg.fs), ("duration", cfg.duration_s)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                name,
                format!("must be finite and > 0, got {v}"),
            ));
        }
    }
    if let Some(snr) = cfg.snr_db {
        // Checked before the run, not after it. Beyond ±SNR_LIMIT_DB the noise (or the
        // signal) is more than 10¹⁵ times the other in amplitude: the 32-bit WAV cannot hold
        // the record (`--snr=-1000` failed after the run on "outside the f32 range").
        if !(snr.is_finite() && snr.abs() <= SNR_LIMIT_DB) {
            return Err(Error::invalid(
                "snr",
                format!("must be finite and within ±{SNR_LIMIT_DB} dB, got {snr}"),
            ));
        }
    }
    if !(cfg.warmup_s.is_finite() && cfg.warmup_s >= 0.0) {
        return Err(Error::invalid(
            "warmup",
            format!("must be finite and ≥ 0 s, got {}", cfg.warmup_s),
        ));
    }
    let n_warm = (cfg.warmup_s * cfg.fs).round() as usize;
    let n_out = (cfg.duration_s * cfg.fs).round() as usize;
    if n_out < 2 {
        return Err(Error::invalid("duration", "fewer than 2 output samples"));
    }
    // Internal run at 2·fs (see super::decimate): internal sample HALF + 2j falls on output
    // sample j's instant (n_warm + 1 + j)/fs; a warm-up shorter than the filter's half-length
    // is padded with the first sample.
    let mut inner = cfg.clone();
    inner.fs = 2.0 * cfg.fs;
    inner.snr_db = None;
    inner.sensor.resonance_hz = cfg.sensor.resonance_hz.min(0.4 * cfg.fs);
    let start = 2 * n_warm + 1;
    let (n_warm_i, pad) = if start >= HALF {
        (start - HALF, 0)
    } else {
        (0, HALF - start)
    };
    let n_i = 2 * (n_out - 1) + 2 * HALF + 1 - pad;
    if n_warm_i + n_i > MAX_INTERNAL_SAMPLES {
        return Err(Error::invalid(
            "duration",
            format!(
                "{} s of warm-up and record at fs = {} Hz is {} internal samples per channel \
                 (at 2·fs), over the {MAX_INTERNAL_SAMPLES} this simulator holds in memory \
                 (≈ {:.0} min at 51.2 kHz); shorten the duration or lower fs",
                crate::text::decimal(cfg.warmup_s + cfg.duration_s),
                crate::text::decimal(cfg.fs),
                n_warm_i + n_i,
                MAX_INTERNAL_SAMPLES as f64 / 102_400.0 / 60.0
            ),
        ));
    }
    let raw = simulate_sampled(&inner, n_warm_i, n_i, progress)?;
    let h = taps();
    let last = raw.channels.len() - 1; // the tach, regenerated at fs below
    let mut channels: Vec<Vec<f64>> = raw.channels[..last]
        .iter()
        .map(|c| {
            let mut x = Vec::with_capacity(c.len() + pad);
            x.resize(pad, c[0]);
            x.extend_from_slice(c);
            decimate_by_2(&x, &h, n_out)
        })
        .collect();
    let mut rng = Rng::new(cfg.seed);
    if let Some(snr) = cfg.snr_db {
        add_noise(&mut channels[0], snr, &mut rng);
    }
    let kin = &raw.truth.kinematics;
    channels.push(tach(
        n_out,
        cfg.fs,
        (n_warm + 1) as f64 / cfg.fs,
        kin.input_hz,
        0.05,
        5.0,
    ));
    let mut truth = raw.truth;
    truth.fs = cfg.fs;
    truth.duration_s = n_out as f64 / cfg.fs;
    truth.snr_db = cfg.snr_db;
    Ok(Simulation { channels, truth })
}

/// The model integrated and point-sampled at `cfg.fs`: `n_warm` samples of warm-up, then
/// `n_out` recorded samples (no noise; [`simulate`] adds it after decimation).
fn simulate_sampled(
    cfg: &SimulationConfig,
    n_warm: usize,
    n_out: usize,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation> {
    for (name, v) in [
        ("rpm", cfg.rpm),
        ("duration", cfg.duration_s),
        ("fs", cfg.fs),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                name,
                format!("must be finite and > 0, got {v}"),
            ));
        }
    }
    if !(cfg.torque_nm.is_finite() && cfg.torque_nm > 0.0) {
        return Err(Error::invalid(
            "torque",
            format!("must be finite and > 0 N·m, got {}", cfg.torque_nm),
        ));
    }
    if !(cfg.max_omega_h.is_finite() && cfg.max_omega_h > 0.0 && cfg.max_omega_h < 2.78) {
        return Err(Error::invalid(
            "max_omega_h",
            format!(
                "must be in (0, 2.78), RK4's stability limit; got {}",
                cfg.max_omega_h
            ),
        ));
    }
    if !(cfg.warmup_s.is_finite() && cfg.warmup_s >= 0.0) {
        return Err(Error::invalid(
            "warmup",
            format!("must be finite and ≥ 0 s, got {}", cfg.warmup_s),
        ));
    }
    let g = &cfg.gearbox;
    let stage_index = g
        .stages
        .iter()
        .position(|s| matches!(s, Stage::Planetary(_)))
        .ok_or_else(|| {
            Error::invalid(
                "gearbox",
                format!("`{}` has no planetary stage to simulate", g.name),
            )
        })?;
    let Stage::Planetary(st) = &g.stages[stage_index] else {
        unreachable!()
    };
    if st.fixed != crate::gearbox::Member::Ring || st.input != crate::gearbox::Member::Sun {
        return Err(Error::invalid(
            format!("stage {} `fixed`", stage_index + 1),
            "the simulator supports ring-fixed, sun-input stages only",
        ));
    }
    let kin = Kinematics::compute(g, cfg.rpm / 60.0)?;
    let StageKinematics::Planetary(pk) = &kin.stages[stage_index] else {
        unreachable!()
    };
    let n = st.planets as usize;
    let (zs, zp, zr) = (st.sun as f64, st.planet as f64, st.ring as f64);
    let sun_hz = pk.sun_hz.abs();
    let fc = pk.carrier_hz.abs();
    let fm = pk.mesh_hz;
    // Lossless power flow: T_sun·f_sun = T_in·f_in.
    let sun_torque = cfg.torque_nm * kin.input_hz / sun_hz;

    let mut params = PlanetaryParams::from_gearbox(g, stage_index)?;
    params.carrier_speed = 2.0 * PI * fc;
    let module_m = st.module_mm.map(|m| m * 1e-3).ok_or_else(|| {
        Error::invalid(
            format!("stage {} `module_mm`", stage_index + 1),
            "the simulator needs the module",
        )
    })?;
    let alpha = st.pressure_angle_deg.unwrap_or(20.0).to_radians();
    let face_width = st
        .face_width_mm
        .map(|b| b * 1e-3)
        .unwrap_or(10.0 * module_m);
    let sun_base_radius = match st.lumped.as_ref().and_then(|l| l.sun_base_diameter_mm) {
        Some(d) => d * 1e-3 / 2.0,
        None => module_m * zs / 2.0 * alpha.cos(),
    };

    // Faults per mesh.
    let mut sun_faults: Vec<Vec<ToothFault>> = vec![Vec::new(); n];
    let mut ring_faults: Vec<Vec<ToothFault>> = vec![Vec::new(); n];
    let mut misalign = (0.0, 0.0);
    for f in &cfg.faults {
        match f {
            Fault::Crack {
                member,
                depth_m,
                angle_rad,
                tooth,
            } => match Fault::planets(member, n)? {
                None if member == "sun" => sun_faults
                    .iter_mut()
                    .for_each(|v| v.push(cracked("sun", *depth_m, *angle_rad, *tooth))),
                None => ring_faults
                    .iter_mut()
                    .for_each(|v| v.push(cracked("ring", *depth_m, *angle_rad, *tooth))),
                Some(ps) => {
                    for p in ps {
                        sun_faults[p].push(cracked("planet", *depth_m, *angle_rad, *tooth));
                        ring_faults[p].push(cracked("planet", *depth_m, *angle_rad, *tooth));
                    }
                }
            },
            Fault::Wear { member, depth_m } => {
                let w = |m: &str| ToothFault::Wear {
                    member: m.into(),
                    depth_m: *depth_m,
                };
                match Fault::planets(member, n)? {
                    None if member == "sun" => sun_faults.iter_mut().for_each(|v| v.push(w("sun"))),
                    None => ring_faults.iter_mut().for_each(|v| v.push(w("ring"))),
                    Some(ps) => {
                        for p in ps {
                            sun_faults[p].push(w("planet"));
                            ring_faults[p].push(w("planet"));
                        }
                    }
                }
            }
            Fault::Misalign { tilt_rad, offset_m } => misalign = (*tilt_rad, *offset_m),
        }
    }
    let sun_pair = GearPair::from_gearbox(g, stage_index + 1, MeshKind::SunPlanet, face_width)?;
    let ring_pair = GearPair::from_gearbox(g, stage_index + 1, MeshKind::PlanetRing, face_width)?;
    // One table per distinct fault set (healthy planets share one).
    let mut cache: Vec<(MeshKind, String, Arc<super::stiffness::MeshStiffness>)> = Vec::new();
    let mut table = |kind: MeshKind, faults: &[ToothFault]| -> Result<StiffnessCurve> {
        let key: String = faults.iter().map(|f| format!("{f:?}")).collect();
        if let Some((_, _, t)) = cache.iter().find(|(k, s, _)| *k == kind && *s == key) {
            return Ok(StiffnessCurve::Table(t.clone()));
        }
        let pair = if kind == MeshKind::SunPlanet {
            &sun_pair
        } else {
            &ring_pair
        };
        // Anti-aliasing at the source: no stiffness content above 0.45·fs (see band_limited).
        // A curve without a crack repeats every mesh cycle: its one-cycle table is the same
        // function, with small FFTs and a cache-resident table (see shortest_period).
        let t = Arc::new(
            mesh_stiffness(pair, faults, cfg.samples_per_mesh)?
                .shortest_period()
                .band_limited(0.45 * cfg.fs / fm, 8192),
        );
        cache.push((kind, key, t.clone()));
        Ok(StiffnessCurve::Table(t))
    };
    let sun_curves = sun_faults
        .iter()
        .map(|f| table(MeshKind::SunPlanet, f))
        .collect::<Result<Vec<_>>>()?;
    let ring_curves = ring_faults
        .iter()
        .map(|f| table(MeshKind::PlanetRing, f))
        .collect::<Result<Vec<_>>>()?;
    let psi = params.planet_angles.clone();
    let sun_phase0: Vec<f64> = psi.iter().map(|p| -zs * p / (2.0 * PI)).collect();
    let ring_phase0: Vec<f64> = psi.iter().map(|p| zr * p / (2.0 * PI) + zp / 2.0).collect();
    // Mean mesh deflection (tilt mapping): F̄ = T/(N r_bs) over the mean sun-mesh stiffness.
    let f_mean = sun_torque / (n as f64 * sun_base_radius);
    let f_rel = sun_hz - fc;
    let sun_modulation: Vec<MeshModulation> = (0..n)
        .map(|k| MeshModulation {
            tilt_mismatch_m: face_width * misalign.0,
            eccentricity_m: misalign.1,
            module_m,
            offset_angle: alpha,
            frequency_hz: f_rel,
            phase: -psi[k],
            mean_deflection_m: f_mean / sun_curves[k].mean(),
        })
        .collect();
    let spec = PlanetaryModelSpec {
        params: params.clone(),
        sun_base_radius_m: sun_base_radius,
        input_torque_nm: sun_torque,
        load_torsional_n_per_m: 1e8,
        sun_curves,
        ring_curves,
        sun_phase0,
        ring_phase0,
        mesh_hz: fm,
        backlash_m: 0.04 * module_m,
        mesh_damping_ratio: 0.05,
        bearing_damping_ratio: 0.02,
        sun_modulation,
    };
    let mut model = PlanetaryModel::new(&spec)?;

    // Output channel plan.
    let mut names = vec!["housing_accel".to_string()];
    let mut units = vec!["m/s^2".to_string()];
    let mut comps: Vec<usize> = Vec::new();
    // Parallel stages whose dynamics are simulated (those that give a module).
    let parallel: Vec<usize> = g
        .stages
        .iter()
        .enumerate()
        .filter(|(_, s)| matches!(s, Stage::Parallel(p) if p.module_mm.is_some()))
        .map(|(i, _)| i)
        .collect();
    let want_mesh = cfg.outputs.iter().any(|o| o == "mesh");
    let mut mesh_names = Vec::new();
    if want_mesh {
        for side in ["sun", "ring"] {
            for k in 1..=n {
                mesh_names.push(format!("mesh.{side}{k}"));
            }
        }
        for &i in &parallel {
            mesh_names.push(format!("mesh.stage{}", i + 1));
        }
    }
    for o in cfg.outputs.iter().filter(|o| *o != "mesh") {
        let body = match o.as_str() {
            "sun" => Body::Sun,
            "ring" => Body::Ring,
            "carrier" => Body::Carrier,
            p => match p
                .strip_prefix("planet")
                .and_then(|k| k.parse::<usize>().ok())
            {
                Some(k) if (1..=n).contains(&k) => Body::Planet(k - 1),
                _ => {
                    return Err(Error::invalid(
                        "--outputs",
                        format!("`{o}`: expected sun, ring, carrier, planet1..planet{n} or mesh"),
                    ))
                }
            },
        };
        for (axis, off) in [("vx", 0), ("vy", 1), ("vu", 2)] {
            names.push(format!("{o}.{axis}"));
            units.push("m/s".into());
            comps.push(body.offset() + off);
        }
    }
    for m in &mesh_names {
        names.push(m.clone());
        units.push("N".into());
    }
    names.push("tach".into());
    units.push("V".into());

    // Integration: one RK4 interval H = 2/fs per pair of recorded samples, recorded sample i
    // at t = (i + 1)/fs. Sample 2p is the midpoint of interval p (dense output, see
    // Rk4::interval_with_midpoint), sample 2p + 1 its end. The simulator records at twice the
    // output rate (see `simulate`), so H is the output period: stepping per recorded sample
    // would double the rhs calls (8 per output sample instead of 5) for no accuracy the
    // decimated output can show (the dense output is O(h⁴), as RK4 itself).
    let dt_out = 1.0 / cfg.fs;
    let (h, sub) = model.stable_step(2.0 * dt_out, cfg.max_omega_h);
    check_substeps(sub, cfg.max_omega_h)?;
    let dof = model.dof();
    let mut y = model.static_equilibrium()?;
    let mut rk = Rk4::new(2 * dof);
    let mut dy = vec![0.0; 2 * dof];
    // Contact force of every mesh (sun meshes, then ring meshes) at the recorded samples.
    let mut mesh_force: Vec<Vec<f64>> = vec![vec![0.0; n_out]; 2 * n];
    let mut direct = vec![0.0; n_out];
    let mut comp_data: Vec<Vec<f64>> = vec![vec![0.0; n_out]; comps.len()];
    let (r, s, c) = (
        Body::Ring.offset(),
        Body::Sun.offset(),
        Body::Carrier.offset(),
    );
    let (ks, kc) = (params.sun.k_x, params.carrier.k_x);
    let g_d = cfg.sensor.direct_path_gain;
    if !g_d.is_finite() {
        return Err(Error::invalid(
            "sensor.direct_path_gain",
            format!("must be finite, got {g_d}"),
        ));
    }
    let m_h = if cfg.sensor.housing_mass_kg > 0.0 {
        cfg.sensor.housing_mass_kg
    } else {
        params.ring.mass_kg
    };
    let omega_c = params.carrier_speed;
    let (nx, ny) = (cfg.sensor.angle_rad.cos(), cfg.sensor.angle_rad.sin());
    // Ring acceleration plus bearing forces over the housing mass in the carrier frame (x, y),
    // m/s², at every recorded sample; rotated into the housing frame after the integration.
    let mut carrier_frame: Vec<(f64, f64)> = vec![(0.0, 0.0); n_out];
    let total = n_warm + n_out;
    // Records sample i (state y, derivative f, mesh forces at that state).
    let mut record = |i: usize, y: &[f64], f: &[f64], forces: &[f64]| {
        if i < n_warm || i >= total {
            return;
        }
        let j = i - n_warm;
        let (q, qd) = y.split_at(dof);
        let qdd = &f[dof..];
        for (rec, f) in mesh_force.iter_mut().zip(forces) {
            rec[j] = *f;
        }
        // Ring motion (carrier frame, with the Coriolis and centripetal terms) and bearing forces.
        let ax = qdd[r] - 2.0 * omega_c * qd[r + 1] - omega_c * omega_c * q[r];
        let ay = qdd[r + 1] + 2.0 * omega_c * qd[r] - omega_c * omega_c * q[r + 1];
        let bx = (ks * q[s] + kc * q[c]) / m_h;
        let by = (ks * q[s + 1] + kc * q[c + 1]) / m_h;
        carrier_frame[j] = (ax + bx, ay + by);
        for (d, &k) in comp_data.iter_mut().zip(&comps) {
            d[j] = qd[k];
        }
    };
    model.rhs(0.0, &y, &mut dy);
    let intervals = total.div_ceil(2);
    for p in 0..intervals {
        rk.interval_with_midpoint(
            &mut model,
            2.0 * p as f64 * dt_out,
            h,
            sub,
            &mut y,
            &mut dy,
            |m, k, y, f| record(2 * p + k, y, f, m.last_mesh_forces()),
        );
        if p.is_multiple_of(2048) {
            progress(p as f64 / intervals as f64);
        }
    }
    progress(1.0);
    let recorded = n_out;
    // cos θc and sin θc at t_j = (n_warm + j + 1)/fs (reused by the window below), by angle
    // addition θ + Ωc/fs from an exact value every 64 samples (rounding stays below 1e-14),
    // and the carrier-frame vector rotated into the housing frame along the sensor direction.
    let (sd, cd) = (omega_c * dt_out).sin_cos();
    let mut carrier_cs: Vec<(f64, f64)> = Vec::with_capacity(n_out);
    let (mut cs, mut sn) = (1.0, 0.0);
    for (j, (d, &(px, py))) in direct.iter_mut().zip(&carrier_frame).enumerate() {
        (cs, sn) = if j.is_multiple_of(64) {
            let (s, c) = (omega_c * (n_warm + j + 1) as f64 * dt_out).sin_cos();
            (c, s)
        } else {
            (cs * cd - sn * sd, sn * cd + cs * sd)
        };
        carrier_cs.push((cs, sn));
        let (gx, gy) = (cs * px - sn * py, sn * px + cs * py);
        *d = g_d * (gx * nx + gy * ny);
    }
    let force_sum: Vec<f64> = mesh_force.iter().map(|v| v.iter().sum()).collect();
    let mean_mesh_force_n: Vec<f64> = force_sum.iter().map(|f| f / recorded as f64).collect();
    // Planet-pass path: windowed dynamic ring-mesh forces.
    // w(θc + ψk − θs) with cos(θc + a) = cos θc cos a − sin θc sin a, a = ψk − θs.
    for k in 0..n {
        let mean = mean_mesh_force_n[n + k];
        let (sa, ca) = (psi[k] - cfg.sensor.angle_rad).sin_cos();
        for ((d, f), &(cs, sn)) in direct.iter_mut().zip(&mesh_force[n + k]).zip(&carrier_cs) {
            *d += cfg.sensor.window_cos(cs * ca - sn * sa) * (f - mean) / m_h;
        }
    }
    // Parallel stages: each pair integrated on its own (stages are coupled only through the
    // nominal speed and torque; documented simplification), its bearing forces to the housing.
    let mut parallel_stages = Vec::new();
    for &i in &parallel {
        let (Stage::Parallel(p), StageKinematics::Parallel(k)) = (&g.stages[i], &kin.stages[i])
        else {
            continue;
        };
        let Some(module_mm) = p.module_mm else {
            continue;
        };
        let torque = cfg.torque_nm * kin.input_hz / k.driver_hz.abs();
        let (contribution, force) = simulate_pair(
            cfg,
            g,
            i + 1,
            p,
            module_mm * 1e-3,
            k.mesh_hz,
            torque,
            n_warm,
            recorded,
            m_h,
            want_mesh,
        )?;
        for (d, c) in direct.iter_mut().zip(&contribution) {
            *d += c;
        }
        if want_mesh {
            mesh_force.push(force);
        }
        parallel_stages.push(i + 1);
    }
    let res_hz = cfg.sensor.resonance_hz.min(0.4 * cfg.fs);
    Biquad::transmissibility(res_hz, cfg.sensor.resonance_damping, cfg.fs).filter(&mut direct);
    // Tach on the input shaft, on the recorded time axis t_j = (n_warm + j + 1)/fs.
    let tach_ch = tach(
        recorded,
        cfg.fs,
        (n_warm + 1) as f64 / cfg.fs,
        kin.input_hz,
        0.05,
        5.0,
    );
    let mut channels = vec![direct];
    channels.extend(comp_data);
    if want_mesh {
        channels.extend(mesh_force);
    }
    channels.push(tach_ch);

    let label = if cfg.faults.iter().any(|f| matches!(f, Fault::Crack { .. })) {
        "cracked"
    } else if cfg.faults.iter().any(|f| matches!(f, Fault::Wear { .. })) {
        "worn"
    } else {
        "healthy"
    };
    let truth = GroundTruth {
        gearbox: g.name.clone(),
        gearbox_description: g.clone(),
        rpm: cfg.rpm,
        torque_nm: cfg.torque_nm,
        duration_s: recorded as f64 / cfg.fs,
        fs: cfg.fs,
        faults: cfg.faults.clone(),
        fault_specs: cfg.faults.iter().map(|f| f.to_string()).collect(),
        label: label.into(),
        snr_db: cfg.snr_db,
        seed: cfg.seed,
        channels: names,
        units,
        kinematics: kin,
        step_s: h,
        mean_mesh_force_n,
        simulated_stages: {
            let mut v = parallel_stages;
            v.push(stage_index + 1);
            v.sort_unstable();
            v
        },
        version: env!("CARGO_PKG_VERSION").into(),
    };
    Ok(Simulation { channels, truth })
}

/// Integrates one parallel pair over the run and returns its housing acceleration at the
/// recorded samples, m/s² (bearing forces along the line of action over the housing mass),
/// and, if `record_mesh`, its mesh contact force at the same samples, N (else empty).
#[allow(clippy::too_many_arguments)]
fn simulate_pair(
    cfg: &SimulationConfig,
    g: &Gearbox,
    stage: usize,
    p: &crate::gearbox::ParallelStage,
    module_m: f64,
    mesh_hz: f64,
    pinion_torque: f64,
    n_warm: usize,
    recorded: usize,
    housing_mass: f64,
    record_mesh: bool,
) -> Result<(Vec<f64>, Vec<f64>)> {
    use super::dynamics::{ParallelModel, ParallelSpec};
    let alpha = p.pressure_angle_deg.unwrap_or(20.0).to_radians();
    let width = p.face_width_mm.map(|b| b * 1e-3).unwrap_or(10.0 * module_m);
    let pair = GearPair::from_gearbox(g, stage, MeshKind::Pair, width)?;
    let table = mesh_stiffness(&pair, &[], cfg.samples_per_mesh)?
        .shortest_period()
        .band_limited(0.45 * cfg.fs / mesh_hz, 8192);
    // Steel discs of the pitch diameter: m = ρπr²b, I/r_b² = m/(2cos²α).
    let disc = |z: u32| {
        let r = module_m * z as f64 / 2.0;
        let m = 7850.0 * PI * r * r * width;
        (m, m / (2.0 * alpha.cos().powi(2)))
    };
    let r_bp = module_m * p.driver as f64 / 2.0 * alpha.cos();
    let mut model = ParallelModel::new(&ParallelSpec {
        pinion: disc(p.driver),
        gear: disc(p.driven),
        bearing_n_per_m: 5e8,
        load_n_per_m: 1e8,
        mesh_force_n: pinion_torque / r_bp,
        curve: StiffnessCurve::Table(Arc::new(table)),
        mesh_hz,
        backlash_m: 0.04 * module_m,
        mesh_damping_ratio: 0.05,
        bearing_damping_ratio: 0.02,
    })?;
    // As the planetary stage: one RK4 interval H = 2/fs per pair of recorded samples (the
    // midpoint by dense output), H/sub ≤ max_omega_h/ω_max.
    let dt_out = 1.0 / cfg.fs;
    let big_h = 2.0 * dt_out;
    let sub = ((big_h * model.omega_max() / cfg.max_omega_h).ceil() as usize).max(1);
    check_substeps(sub, cfg.max_omega_h)?;
    let h = big_h / sub as f64;
    let mut y = model.static_equilibrium();
    let mut rk = Rk4::new(8);
    let mut out = vec![0.0; recorded];
    let mut force = vec![0.0; if record_mesh { recorded } else { 0 }];
    let mut dy = [0.0; 8];
    let total = n_warm + recorded;
    model.rhs(0.0, &y, &mut dy);
    for p in 0..total.div_ceil(2) {
        rk.interval_with_midpoint(
            &mut model,
            p as f64 * big_h,
            h,
            sub,
            &mut y,
            &mut dy,
            |m, k, y, _| {
                let i = 2 * p + k;
                if i < n_warm || i >= total {
                    return;
                }
                out[i - n_warm] = m.housing_force(y) / housing_mass;
                if record_mesh {
                    // The rhs was just evaluated at this state.
                    force[i - n_warm] = m.last_mesh_force();
                }
            },
        );
    }
    // Only the dynamic part reaches the accelerometer.
    let mean = out.iter().sum::<f64>() / out.len().max(1) as f64;
    out.iter_mut().for_each(|v| *v -= mean);
    Ok((out, force))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An SNR beyond ±300 dB is refused before the run, naming `snr`.
    #[test]
    fn an_snr_beyond_the_limit_is_refused_before_the_run() {
        let mut cfg = SimulationConfig::new(crate::gearbox::preset("xiao2020").unwrap());
        cfg.rpm = 1000.0;
        for snr in [-1000.0, 301.0, f64::NAN] {
            cfg.snr_db = Some(snr);
            let mut calls = 0;
            match simulate(&cfg, &mut |_| calls += 1) {
                Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "snr"),
                other => panic!("{snr}: {:?}", other.map(|s| s.channels.len())),
            }
            assert_eq!(calls, 0, "refused before any step");
        }
    }
}
