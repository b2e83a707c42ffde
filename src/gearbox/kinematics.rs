//! Kinematics: every shaft speed, mesh frequency and fault frequency of a gearbox at a
//! given input speed.
//!
//! ## Conventions
//! Speeds are signed (positive = the input shaft's sense of rotation) and in Hz (rev/s). Every
//! external mesh reverses the sense; an internal (ring) mesh keeps it.
//!
//! ## Formulas
//! Parallel stage (driver Z1 on shaft i at f_i, driven Z2):
//! ```text
//! f_{i+1} = −f_i·Z1/Z2,   fm = Z1·|f_i|,   f_hunting = fm·gcd(Z1,Z2)/(Z1·Z2)
//! ```
//! Planetary stage (oracles.md F1, Willis; Modelica `IdealPlanetary`):
//! ```text
//! simple:        Zs·(ωs − ωc) = −Zr·(ωr − ωc)     ⇔ Zs·ωs + Zr·ωr = (Zs + Zr)·ωc
//! double-planet: Zs·(ωs − ωc) = +Zr·(ωr − ωc)     ⇔ Zr·ωr − Zs·ωs = (Zr − Zs)·ωc
//! fm = Zs·|ωs − ωc| = Zr·|ωr − ωc|        (the same for every mesh of the stage)
//! planet spin relative to carrier: ωp − ωc = −(Zs/Zp)(ωs − ωc)      (outer row: +(Zs/Zp2)(ωs − ωc))
//! ```
//! Local-fault frequencies (oracles.md F2, Feng & Zuo 2012), N planets:
//! ```text
//! sun tooth: N·fm/Zs    planet tooth, one flank: fm/Zp, both flanks: 2·fm/Zp    ring tooth: N·fm/Zr
//! planet pass (past a housing-fixed sensor): N·|ωc|
//! ```
//! Meshes are *in phase* when N | Zr (equal spacing), otherwise *sequentially phased*
//! (oracles.md B1). Bearing frequencies: [`super::bearing`].

use super::bearing::BearingFrequencies;
use super::{Gearbox, Member, Stage};
use crate::{Error, Result};
use serde::Serialize;

/// The speed of one shaft.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShaftSpeed {
    /// Shaft index (0 = input).
    pub index: usize,
    /// What the shaft carries (e.g. "input", "stage 1 driven", "stage 3 carrier").
    pub name: String,
    /// Signed rotation frequency, Hz (positive = the input's sense).
    pub hz: f64,
}

/// Phasing of the planet meshes (oracles.md B1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phasing {
    /// All planets mesh in phase (N divides Zr, equal spacing).
    InPhase,
    /// Sequentially phased meshes (equal spacing, N does not divide Zr).
    Sequential,
    /// Unequally spaced planets.
    Unequal,
}

/// One planet row of a planetary stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanetRow {
    /// Planet teeth.
    pub teeth: u32,
    /// Absolute (housing-frame) planet spin, Hz.
    pub absolute_hz: f64,
    /// Planet spin relative to the carrier, Hz.
    pub relative_hz: f64,
    /// Local fault on one flank of one tooth: fm/Zp, Hz.
    pub fault_one_flank_hz: f64,
    /// Local fault on both flanks of one tooth: 2·fm/Zp, Hz.
    pub fault_both_flanks_hz: f64,
}

/// Frequencies of a parallel stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParallelKinematics {
    /// Stage number (1-based).
    pub stage: usize,
    /// Driver shaft frequency (signed), Hz.
    pub driver_hz: f64,
    /// Driven shaft frequency (signed), Hz.
    pub driven_hz: f64,
    /// Mesh frequency, Hz.
    pub mesh_hz: f64,
    /// Hunting-tooth frequency fm·gcd/(Z1·Z2), Hz.
    pub hunting_tooth_hz: f64,
}

/// Frequencies of a planetary (simple or double-planet) stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanetaryKinematics {
    /// Stage number (1-based).
    pub stage: usize,
    /// Sun frequency (signed), Hz.
    pub sun_hz: f64,
    /// Carrier frequency (signed), Hz.
    pub carrier_hz: f64,
    /// Ring frequency (signed), Hz.
    pub ring_hz: f64,
    /// Mesh frequency, Hz.
    pub mesh_hz: f64,
    /// Number of planets (pairs).
    pub planets: u32,
    /// Planet rows (one for a simple set; inner then outer for a double-planet set).
    pub planet_rows: Vec<PlanetRow>,
    /// Sun local fault N·fm/Zs, Hz.
    pub sun_fault_hz: f64,
    /// Ring local fault N·fm/Zr, Hz.
    pub ring_fault_hz: f64,
    /// Planet-pass frequency past a housing-fixed sensor N·|fc|, Hz.
    pub planet_pass_hz: f64,
    /// Hunting-tooth frequency of each mesh (sun–planet, [planet–planet,] planet–ring), Hz.
    pub hunting_tooth_hz: Vec<f64>,
    /// Mesh phasing.
    pub phasing: Phasing,
}

/// Frequencies of one stage.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum StageKinematics {
    /// A parallel stage.
    Parallel(ParallelKinematics),
    /// A planetary stage.
    Planetary(PlanetaryKinematics),
}

/// Bearing frequencies with the bearing's place.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BearingKinematics {
    /// Bearing number (1-based, in description order).
    pub bearing: usize,
    /// Label (name or "bearing k").
    pub name: String,
    /// Shaft index.
    pub shaft: usize,
    /// The frequencies.
    #[serde(flatten)]
    pub frequencies: BearingFrequencies,
}

/// A characteristic line, for spectrum cursors and sideband searches.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Line {
    /// Short label, e.g. `fm3`, `sun fault 3`, `BPFO 1`.
    pub label: String,
    /// Frequency, Hz (positive).
    pub hz: f64,
}

/// All kinematic frequencies of a gearbox at one input speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kinematics {
    /// Gearbox name.
    pub gearbox: String,
    /// Input-shaft frequency, Hz.
    pub input_hz: f64,
    /// Every shaft.
    pub shafts: Vec<ShaftSpeed>,
    /// Every stage.
    pub stages: Vec<StageKinematics>,
    /// Every bearing.
    pub bearings: Vec<BearingKinematics>,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn hunting(fm: f64, z1: u32, z2: u32) -> f64 {
    fm * gcd(z1, z2) as f64 / (z1 as f64 * z2 as f64)
}

/// Solves the stage's Willis relation `a·ωs + b·ωr = c·ωc` for the free member, given the
/// input member's speed and a fixed (zero-speed) member. Returns (ωs, ωc, ωr).
fn willis(a: f64, b: f64, c: f64, fixed: Member, input: Member, w_in: f64) -> (f64, f64, f64) {
    let (mut s, mut cr, mut r) = (f64::NAN, f64::NAN, f64::NAN);
    match input {
        Member::Sun => s = w_in,
        Member::Carrier => cr = w_in,
        Member::Ring => r = w_in,
    }
    match fixed {
        Member::Sun => s = 0.0,
        Member::Carrier => cr = 0.0,
        Member::Ring => r = 0.0,
    }
    if s.is_nan() {
        s = (c * cr - b * r) / a;
    } else if cr.is_nan() {
        cr = (a * s + b * r) / c;
    } else {
        r = (c * cr - a * s) / b;
    }
    (s, cr, r)
}

fn output_member(fixed: Member, input: Member) -> Member {
    [Member::Sun, Member::Carrier, Member::Ring]
        .into_iter()
        .find(|m| *m != fixed && *m != input)
        .unwrap_or(Member::Carrier)
}

/// The tooth data of a simple or double-planet set, in the form the solver needs.
struct PlanetarySet {
    /// Willis coefficients (a, b, c) of `a·ωs + b·ωr = c·ωc`.
    willis: (f64, f64, f64),
    /// Planet rows: (teeth, sign of the spin relative to the carrier per unit (ωs − ωc)·Zs/Zp).
    rows: Vec<(u32, f64)>,
    /// Tooth counts along the mesh chain from sun to ring (for hunting-tooth frequencies).
    chain: Vec<u32>,
    sun: u32,
    ring: u32,
    planets: u32,
    unequal: bool,
    fixed: Member,
    input: Member,
}

impl PlanetarySet {
    /// The set of a planetary or double-planet stage (`None`-free: callers pass only those).
    fn of(st: &Stage) -> PlanetarySet {
        let (willis, rows, chain, sun, ring, planets, angles, fixed, input) = match st {
            Stage::DoublePlanetary(p) => {
                let (zs, zr) = (p.sun as f64, p.ring as f64);
                (
                    (-zs, zr, zr - zs),
                    vec![(p.planet_inner, -1.0), (p.planet_outer, 1.0)],
                    vec![p.sun, p.planet_inner, p.planet_outer, p.ring],
                    p.sun,
                    p.ring,
                    p.planets,
                    &p.planet_angles_deg,
                    p.fixed,
                    p.input,
                )
            }
            Stage::Planetary(p) => {
                let (zs, zr) = (p.sun as f64, p.ring as f64);
                (
                    (zs, zr, zs + zr),
                    vec![(p.planet, -1.0)],
                    vec![p.sun, p.planet, p.ring],
                    p.sun,
                    p.ring,
                    p.planets,
                    &p.planet_angles_deg,
                    p.fixed,
                    p.input,
                )
            }
            Stage::Parallel(_) => {
                unreachable!("PlanetarySet::of is called for planetary stages only")
            }
        };
        PlanetarySet {
            willis,
            rows,
            chain,
            sun,
            ring,
            planets,
            unequal: angles.is_some(),
            fixed,
            input,
        }
    }

    fn solve(&self, stage: usize, w_in: f64) -> (ShaftSpeed, PlanetaryKinematics) {
        let (a, b, c) = self.willis;
        let (s, cr, r) = willis(a, b, c, self.fixed, self.input, w_in);
        let (zs, zr, n) = (self.sun as f64, self.ring as f64, self.planets as f64);
        let rel = s - cr;
        let fm = zs * rel.abs();
        let out = output_member(self.fixed, self.input);
        let shaft = ShaftSpeed {
            index: stage,
            name: format!("stage {stage} {}", out.as_str()),
            hz: match out {
                Member::Sun => s,
                Member::Carrier => cr,
                Member::Ring => r,
            },
        };
        let planet_rows = self
            .rows
            .iter()
            .map(|&(z, sign)| {
                let prel = sign * zs / z as f64 * rel;
                PlanetRow {
                    teeth: z,
                    absolute_hz: cr + prel,
                    relative_hz: prel,
                    fault_one_flank_hz: fm / z as f64,
                    fault_both_flanks_hz: 2.0 * fm / z as f64,
                }
            })
            .collect();
        let phasing = if self.unequal {
            Phasing::Unequal
        } else if self.ring.is_multiple_of(self.planets) {
            Phasing::InPhase
        } else {
            Phasing::Sequential
        };
        let k = PlanetaryKinematics {
            stage,
            sun_hz: s,
            carrier_hz: cr,
            ring_hz: r,
            mesh_hz: fm,
            planets: self.planets,
            planet_rows,
            sun_fault_hz: n * fm / zs,
            ring_fault_hz: n * fm / zr,
            planet_pass_hz: n * cr.abs(),
            hunting_tooth_hz: self
                .chain
                .windows(2)
                .map(|w| hunting(fm, w[0], w[1]))
                .collect(),
            phasing,
        };
        (shaft, k)
    }
}

impl Kinematics {
    /// Computes every frequency at input-shaft frequency `input_hz` (Hz; r/min / 60).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `rpm` unless `input_hz` is finite and > 0.
    ///
    /// ```
    /// use gearscope::gearbox::{preset, Kinematics, StageKinematics};
    /// // oracles.md G1: xiao2020 at 1000 r/min, fm = 334.68 Hz, fc = 4.7138 Hz.
    /// let k = Kinematics::compute(&preset("xiao2020").unwrap(), 1000.0 / 60.0).unwrap();
    /// let StageKinematics::Planetary(p) = &k.stages[0] else { panic!() };
    /// assert!((p.mesh_hz / 334.68 - 1.0).abs() < 1e-4);
    /// assert!((p.carrier_hz / 4.7138 - 1.0).abs() < 1e-4);
    /// ```
    pub fn compute(gearbox: &Gearbox, input_hz: f64) -> Result<Kinematics> {
        if !(input_hz.is_finite() && input_hz > 0.0) {
            return Err(Error::invalid(
                "rpm",
                format!(
                    "input speed must be finite and > 0, got {} r/min",
                    input_hz * 60.0
                ),
            ));
        }
        let mut shafts = vec![ShaftSpeed {
            index: 0,
            name: "input".into(),
            hz: input_hz,
        }];
        let mut stages = Vec::new();
        for (i, st) in gearbox.stages.iter().enumerate() {
            let stage = i + 1;
            let w_in = shafts[i].hz;
            match st {
                Stage::Parallel(p) => {
                    let out = -w_in * p.driver as f64 / p.driven as f64;
                    let fm = p.driver as f64 * w_in.abs();
                    shafts.push(ShaftSpeed {
                        index: stage,
                        name: format!("stage {stage} driven ({} teeth)", p.driven),
                        hz: out,
                    });
                    stages.push(StageKinematics::Parallel(ParallelKinematics {
                        stage,
                        driver_hz: w_in,
                        driven_hz: out,
                        mesh_hz: fm,
                        hunting_tooth_hz: hunting(fm, p.driver, p.driven),
                    }));
                }
                Stage::Planetary(_) | Stage::DoublePlanetary(_) => {
                    let (shaft, k) = PlanetarySet::of(st).solve(stage, w_in);
                    shafts.push(shaft);
                    stages.push(StageKinematics::Planetary(k));
                }
            }
        }
        let bearings = gearbox
            .bearings
            .iter()
            .enumerate()
            .map(|(j, b)| BearingKinematics {
                bearing: j + 1,
                name: b
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("bearing {}", j + 1)),
                shaft: b.shaft,
                frequencies: b.frequencies(shafts[b.shaft].hz),
            })
            .collect();
        Ok(Kinematics {
            gearbox: gearbox.name.clone(),
            input_hz,
            shafts,
            stages,
            bearings,
        })
    }

    /// The characteristic lines (positive frequencies) for cursors: shaft frequencies, mesh
    /// frequencies, planetary carrier / planet-pass / fault frequencies and bearing
    /// frequencies. Labels carry the stage or bearing number.
    pub fn lines(&self) -> Vec<Line> {
        let mut v = Vec::new();
        let mut push = |label: String, hz: f64| {
            if hz.abs() > 0.0 {
                v.push(Line {
                    label,
                    hz: hz.abs(),
                });
            }
        };
        for s in &self.shafts {
            push(format!("shaft{}", s.index), s.hz);
        }
        for st in &self.stages {
            match st {
                StageKinematics::Parallel(p) => push(format!("fm{}", p.stage), p.mesh_hz),
                StageKinematics::Planetary(p) => {
                    push(format!("fm{}", p.stage), p.mesh_hz);
                    push(format!("carrier{}", p.stage), p.carrier_hz);
                    push(format!("planet-pass{}", p.stage), p.planet_pass_hz);
                    push(format!("sun-fault{}", p.stage), p.sun_fault_hz);
                    push(format!("ring-fault{}", p.stage), p.ring_fault_hz);
                    for (k, r) in p.planet_rows.iter().enumerate() {
                        push(
                            format!("planet-fault{}.{}", p.stage, k + 1),
                            r.fault_one_flank_hz,
                        );
                    }
                }
            }
        }
        for b in &self.bearings {
            push(format!("FTF{}", b.bearing), b.frequencies.ftf);
            push(format!("BPFO{}", b.bearing), b.frequencies.bpfo);
            push(format!("BPFI{}", b.bearing), b.frequencies.bpfi);
            push(format!("BSF{}", b.bearing), b.frequencies.bsf);
        }
        v
    }
}
