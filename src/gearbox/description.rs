//! Gearbox descriptions: the TOML format, its Rust types and their validation.
//!
//! A gearbox is a chain of stages in power-flow order from the input shaft, plus optional
//! rolling bearings. Shaft 0 is the input shaft; every stage adds one shaft, its output.
//!
//! ```toml
//! name = "dds"
//! source = "free text: where the numbers come from"       # optional
//! [[stage]]
//! kind = "parallel"        # a fixed-axis spur pair
//! driver = 29              # teeth on the input side
//! driven = 100
//! module_mm = 2.0          # optional geometry (simulator)
//! pressure_angle_deg = 20.0
//! face_width_mm = 20.0
//! [[stage]]
//! kind = "planetary"       # sun, N planets, ring, carrier
//! sun = 28
//! planet = 36
//! ring = 100
//! planets = 4
//! fixed = "ring"           # ring | carrier | sun            (default ring)
//! input = "sun"            # the member driven by the previous shaft (default sun)
//! planet_angles_deg = [0, 90, 180, 270]   # optional; default equal spacing
//! [[stage]]
//! kind = "double-planetary" # sun -> inner planet -> outer planet -> ring (two planet rows)
//! sun = 30
//! planet_inner = 17
//! planet_outer = 19
//! ring = 90
//! planets = 3              # planet pairs
//! fixed = "carrier"
//! [[bearing]]              # optional rolling bearings
//! shaft = 0                # shaft index (0 = input shaft)
//! balls = 9
//! ball_diameter_mm = 12.0
//! pitch_diameter_mm = 60.0
//! contact_angle_deg = 0.0  # default 0
//! name = "input DE"        # optional
//! # optional keys of the Hertz stiffness model (crate::sim::bearing), defaults shown:
//! inner_groove_curvature = 0.52   # f_i = groove radius / ball diameter, in (0.5, 1)
//! outer_groove_curvature = 0.52   # f_o
//! radial_clearance_mm = 0.0       # radial internal clearance P_d (total radial play), >= 0
//! youngs_modulus_pa = 2.068e11    # balls and rings
//! poisson_ratio = 0.3             # in [0, 0.5)
//! ball_density_kg_m3 = 7850.0     # ball weight and centrifugal force
//! ```
//!
//! A planetary stage may carry an optional `[stage.lumped]` table with the lumped parameters
//! of the dynamic model (`crate::sim::planetary::PlanetaryParams::from_gearbox`); every key is
//! optional and a missing one gets a documented geometric default there. Rotations are in
//! translational units u = r·θ (r = base radius; carrier: planet-centre radius a).
//!
//! | key | unit | meaning | range |
//! |---|---|---|---|
//! | `sun_mass_kg`, `planet_mass_kg`, `ring_mass_kg`, `carrier_mass_kg` | kg | mass (planet: each) | > 0 |
//! | `sun_inertia_kg`, `planet_inertia_kg`, `ring_inertia_kg`, `carrier_inertia_kg` | kg | I/r² | > 0 |
//! | `sun_base_diameter_mm`, `planet_base_diameter_mm`, `ring_base_diameter_mm` | mm | base-circle diameter | > 0 |
//! | `carrier_diameter_mm` | mm | planet-centre circle diameter 2a | > 0 |
//! | `sun_bearing_n_per_m`, `ring_bearing_n_per_m`, `carrier_bearing_n_per_m` | N/m | translational support, k_x = k_y | ≥ 0 |
//! | `planet_bearing_n_per_m` | N/m | planet bearing k_p (radial = tangential) | ≥ 0 |
//! | `sun_torsional_n_per_m`, `ring_torsional_n_per_m`, `carrier_torsional_n_per_m` | N/m | torsional k_u (u = rθ); 0 = free | ≥ 0 |
//! | `sun_mesh_n_per_m`, `ring_mesh_n_per_m` | N/m | mean mesh stiffness k_sp, k_rp | > 0 |
//!
//! ```toml
//! [[stage]]
//! kind = "planetary"
//! sun = 26
//! planet = 34
//! ring = 94
//! planets = 3
//! [stage.lumped]          # belongs to the [[stage]] above
//! sun_mass_kg = 0.4
//! sun_inertia_kg = 0.39
//! sun_mesh_n_per_m = 5e8
//! ```
//!
//! Unknown keys are rejected (a typo must not silently become a default).
//!
//! Validation ([`Gearbox::validate`], run by every constructor) rejects what cannot be built:
//! tooth counts < 3, no planets, a fixed member that is also the input, a ring smaller than
//! the sun, equal planet spacing that the tooth counts do not allow (oracles.md B1:
//! (Zs + Zr)/N integer; (Zr − Zs)/N for a double-planet set), bearings whose ball is not
//! smaller than the pitch diameter or whose shaft does not exist. Conditions that only hold
//! for unshifted gears (Zr = Zs + 2·Zp) are reported by [`Gearbox::warnings`] instead, since
//! profile-shifted sets (like xiao2020's) are legitimate.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A planetary member.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Member {
    /// The sun gear.
    Sun,
    /// The planet carrier.
    Carrier,
    /// The ring (annulus) gear.
    Ring,
}

impl Member {
    /// Lower-case name, as in the TOML.
    pub fn as_str(self) -> &'static str {
        match self {
            Member::Sun => "sun",
            Member::Carrier => "carrier",
            Member::Ring => "ring",
        }
    }
}

fn default_ring() -> Member {
    Member::Ring
}

fn default_sun() -> Member {
    Member::Sun
}

/// A fixed-axis spur pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParallelStage {
    /// Teeth of the gear on the input side of the stage.
    pub driver: u32,
    /// Teeth of the gear on the output side.
    pub driven: u32,
    /// Module, mm (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<f64>,
    /// Pressure angle, degrees (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
    /// Face width, mm (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<f64>,
}

/// A simple planetary stage: sun, `planets` identical planets on a carrier, ring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanetaryStage {
    /// Sun teeth Zs.
    pub sun: u32,
    /// Planet teeth Zp.
    pub planet: u32,
    /// Ring teeth Zr.
    pub ring: u32,
    /// Number of planets N.
    pub planets: u32,
    /// The member held stationary.
    #[serde(default = "default_ring")]
    pub fixed: Member,
    /// The member driven by the previous shaft.
    #[serde(default = "default_sun")]
    pub input: Member,
    /// Planet position angles ψn, degrees, in the carrier; default equal spacing 360°·n/N.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_angles_deg: Option<Vec<f64>>,
    /// Module, mm (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<f64>,
    /// Pressure angle, degrees (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
    /// Face width, mm (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub face_width_mm: Option<f64>,
    /// Lumped-parameter values for the dynamic model (`[stage.lumped]`, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lumped: Option<Box<Lumped>>,
}

/// The optional `[stage.lumped]` table of a planetary stage: lumped-parameter values for the
/// translational–torsional model (`crate::sim::planetary`). Every key is optional; a missing
/// one gets the geometric default documented at `PlanetaryParams::from_gearbox`. Rotations
/// are in translational units u = r·θ (r = base radius; carrier: planet-centre radius), so
/// inertias are I/r² in kg and torsional stiffnesses are in N/m. See the module docs for the
/// list of keys.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lumped {
    /// Sun mass, kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_mass_kg: Option<f64>,
    /// Planet mass (each), kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_mass_kg: Option<f64>,
    /// Ring mass, kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_mass_kg: Option<f64>,
    /// Carrier mass, kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier_mass_kg: Option<f64>,
    /// Sun I/r_b², kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_inertia_kg: Option<f64>,
    /// Planet I/r_b², kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_inertia_kg: Option<f64>,
    /// Ring I/r_b², kg (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_inertia_kg: Option<f64>,
    /// Carrier I/a², kg (> 0; a = planet-centre radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier_inertia_kg: Option<f64>,
    /// Sun base-circle diameter, mm (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_base_diameter_mm: Option<f64>,
    /// Planet base-circle diameter, mm (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_base_diameter_mm: Option<f64>,
    /// Ring base-circle diameter, mm (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_base_diameter_mm: Option<f64>,
    /// Carrier planet-centre circle diameter 2a, mm (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier_diameter_mm: Option<f64>,
    /// Sun bearing stiffness, x = y, N/m (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_bearing_n_per_m: Option<f64>,
    /// Ring support stiffness, x = y, N/m (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_bearing_n_per_m: Option<f64>,
    /// Carrier bearing stiffness, x = y, N/m (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier_bearing_n_per_m: Option<f64>,
    /// Planet bearing stiffness k_p, radial = tangential, N/m (≥ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_bearing_n_per_m: Option<f64>,
    /// Sun torsional stiffness k_su (u = rθ), N/m (≥ 0; 0 = free).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_torsional_n_per_m: Option<f64>,
    /// Ring torsional stiffness k_ru (u = rθ), N/m (≥ 0; 0 = free).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_torsional_n_per_m: Option<f64>,
    /// Carrier torsional stiffness k_cu (u = aθ), N/m (≥ 0; 0 = free).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier_torsional_n_per_m: Option<f64>,
    /// Mean sun–planet mesh stiffness k_sp, N/m (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun_mesh_n_per_m: Option<f64>,
    /// Mean ring–planet mesh stiffness k_rp, N/m (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_mesh_n_per_m: Option<f64>,
}

impl Lumped {
    /// `(key, value, zero allowed)` for every key that is set.
    fn entries(&self) -> Vec<(&'static str, f64, bool)> {
        let all = [
            ("sun_mass_kg", self.sun_mass_kg, false),
            ("planet_mass_kg", self.planet_mass_kg, false),
            ("ring_mass_kg", self.ring_mass_kg, false),
            ("carrier_mass_kg", self.carrier_mass_kg, false),
            ("sun_inertia_kg", self.sun_inertia_kg, false),
            ("planet_inertia_kg", self.planet_inertia_kg, false),
            ("ring_inertia_kg", self.ring_inertia_kg, false),
            ("carrier_inertia_kg", self.carrier_inertia_kg, false),
            ("sun_base_diameter_mm", self.sun_base_diameter_mm, false),
            (
                "planet_base_diameter_mm",
                self.planet_base_diameter_mm,
                false,
            ),
            ("ring_base_diameter_mm", self.ring_base_diameter_mm, false),
            ("carrier_diameter_mm", self.carrier_diameter_mm, false),
            ("sun_bearing_n_per_m", self.sun_bearing_n_per_m, true),
            ("ring_bearing_n_per_m", self.ring_bearing_n_per_m, true),
            (
                "carrier_bearing_n_per_m",
                self.carrier_bearing_n_per_m,
                true,
            ),
            ("planet_bearing_n_per_m", self.planet_bearing_n_per_m, true),
            ("sun_torsional_n_per_m", self.sun_torsional_n_per_m, true),
            ("ring_torsional_n_per_m", self.ring_torsional_n_per_m, true),
            (
                "carrier_torsional_n_per_m",
                self.carrier_torsional_n_per_m,
                true,
            ),
            ("sun_mesh_n_per_m", self.sun_mesh_n_per_m, false),
            ("ring_mesh_n_per_m", self.ring_mesh_n_per_m, false),
        ];
        all.into_iter()
            .filter_map(|(k, v, z)| v.map(|v| (k, v, z)))
            .collect()
    }
}

/// A double-planet stage: sun → inner planet → outer planet → ring, `planets` pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoublePlanetaryStage {
    /// Sun teeth.
    pub sun: u32,
    /// Teeth of the planets meshing with the sun.
    pub planet_inner: u32,
    /// Teeth of the planets meshing with the ring.
    pub planet_outer: u32,
    /// Ring teeth.
    pub ring: u32,
    /// Number of planet pairs.
    pub planets: u32,
    /// The member held stationary.
    #[serde(default = "default_ring")]
    pub fixed: Member,
    /// The member driven by the previous shaft.
    #[serde(default = "default_sun")]
    pub input: Member,
    /// Planet-pair position angles, degrees; default equal spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_angles_deg: Option<Vec<f64>>,
    /// Module, mm (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub module_mm: Option<f64>,
    /// Pressure angle, degrees (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_angle_deg: Option<f64>,
}

/// One stage of a gearbox.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Stage {
    /// A fixed-axis spur pair.
    Parallel(ParallelStage),
    /// A simple planetary set.
    Planetary(PlanetaryStage),
    /// A double-planet set.
    DoublePlanetary(DoublePlanetaryStage),
}

/// A rolling-element bearing on one shaft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Shaft index (0 = input shaft; stage k's output is shaft k+1).
    pub shaft: usize,
    /// Number of rolling elements n.
    pub balls: u32,
    /// Rolling-element diameter d, mm.
    pub ball_diameter_mm: f64,
    /// Pitch diameter D, mm.
    pub pitch_diameter_mm: f64,
    /// Contact angle φ, degrees.
    #[serde(default)]
    pub contact_angle_deg: f64,
    /// Optional label (e.g. "drive end").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Inner-raceway groove curvature factor f_i = r_i/d (Hertz model; default 0.52).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_groove_curvature: Option<f64>,
    /// Outer-raceway groove curvature factor f_o = r_o/d (Hertz model; default 0.52).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_groove_curvature: Option<f64>,
    /// Radial internal clearance P_d (catalogue sense: total radial play, = Harris's
    /// diametral clearance), mm (Hertz model; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radial_clearance_mm: Option<f64>,
    /// Young's modulus of balls and rings, Pa (Hertz model; default 2.068e11, steel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    /// Poisson's ratio of balls and rings (Hertz model; default 0.3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    /// Ball density, kg/m³ (ball mass for weight and centrifugal force; default 7850).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball_density_kg_m3: Option<f64>,
}

/// A validated gearbox description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gearbox {
    /// Name.
    pub name: String,
    /// Where the numbers come from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Stages in power-flow order.
    #[serde(default, rename = "stage")]
    pub stages: Vec<Stage>,
    /// Rolling bearings.
    #[serde(default, rename = "bearing")]
    pub bearings: Vec<BearingSpec>,
}

fn need(cond: bool, name: String, reason: impl Into<String>) -> Result<()> {
    if cond {
        Ok(())
    } else {
        Err(Error::invalid(name, reason))
    }
}

fn check_teeth(stage: usize, what: &str, z: u32) -> Result<()> {
    need(
        z >= 3,
        format!("stage {stage} `{what}`"),
        format!("a gear needs at least 3 teeth, got {z}"),
    )
}

fn check_members(stage: usize, fixed: Member, input: Member) -> Result<()> {
    need(
        fixed != input,
        format!("stage {stage} `fixed`"),
        format!(
            "the fixed member cannot also be the input ({})",
            input.as_str()
        ),
    )
}

fn check_angles(stage: usize, planets: u32, angles: &Option<Vec<f64>>) -> Result<()> {
    if let Some(a) = angles {
        need(
            a.len() == planets as usize,
            format!("stage {stage} `planet_angles_deg`"),
            format!("{} angles given for {planets} planets", a.len()),
        )?;
        for &v in a {
            need(
                v.is_finite() && (0.0..360.0).contains(&v),
                format!("stage {stage} `planet_angles_deg`"),
                format!("angle {v} outside [0, 360)"),
            )?;
        }
    }
    Ok(())
}

fn check_positive(stage: usize, what: &str, v: Option<f64>) -> Result<()> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(Error::invalid(
            format!("stage {stage} `{what}`"),
            format!("must be finite and > 0, got {x}"),
        )),
        _ => Ok(()),
    }
}

fn check_pressure_angle(stage: usize, v: Option<f64>) -> Result<()> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0 && x < 45.0) => Err(Error::invalid(
            format!("stage {stage} `pressure_angle_deg`"),
            format!("must be in (0, 45) degrees, got {x}"),
        )),
        _ => Ok(()),
    }
}

/// Checks shared by simple and double-planet sets: sun/ring teeth, planet count, ring > sun,
/// fixed ≠ input, planet angles, and the equal-spacing condition `spacing.0 / N` integer
/// (oracles.md B1; `spacing.1` names the quotient, `spacing.2` the planets in messages).
fn check_set(
    s: usize,
    (sun, ring, planets): (u32, u32, u32),
    (fixed, input): (Member, Member),
    angles: &Option<Vec<f64>>,
    spacing: (u32, &str, &str),
) -> Result<()> {
    check_teeth(s, "sun", sun)?;
    check_teeth(s, "ring", ring)?;
    need(
        planets >= 1,
        format!("stage {s} `planets`"),
        format!("needs at least 1 of the {}", spacing.2),
    )?;
    need(
        ring > sun,
        format!("stage {s} `ring`"),
        format!("ring ({ring}) must have more teeth than the sun ({sun})"),
    )?;
    check_members(s, fixed, input)?;
    check_angles(s, planets, angles)?;
    if angles.is_none() {
        need(
            spacing.0.is_multiple_of(planets),
            format!("stage {s} `planets`"),
            format!(
                "{planets} {} cannot be equally spaced: {} = {}/{planets} is not an integer \
                 (oracles.md B1); give planet_angles_deg for unequal spacing",
                spacing.2, spacing.1, spacing.0
            ),
        )?;
    }
    Ok(())
}

impl Gearbox {
    /// Parses and validates a TOML description.
    ///
    /// # Errors
    /// [`Error::Format`] (with `origin` as the path) for TOML syntax or unknown keys;
    /// [`Error::InvalidParameter`] naming the stage and key for an impossible gearbox.
    ///
    /// ```
    /// let g = gearscope::gearbox::Gearbox::from_toml_str(
    ///     "name = \"pair\"\n[[stage]]\nkind = \"parallel\"\ndriver = 20\ndriven = 40\n",
    ///     "inline",
    /// ).unwrap();
    /// assert_eq!(g.shaft_count(), 2);
    /// ```
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self> {
        let g: Gearbox = toml::from_str(text)
            .map_err(|e| Error::format(origin, format!("gearbox description: {}", e.message())))?;
        g.validate()?;
        Ok(g)
    }

    /// Reads and validates a TOML file.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; otherwise as [`Gearbox::from_toml_str`].
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Serialises to TOML (the format [`Gearbox::from_toml_str`] reads).
    ///
    /// # Errors
    /// [`Error::Internal`] if serialisation fails (it should not).
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Internal(format!("gearbox to TOML: {e}")))
    }

    /// Number of shafts: the input shaft plus one output shaft per stage.
    pub fn shaft_count(&self) -> usize {
        self.stages.len() + 1
    }

    /// Checks every rule listed in the module docs.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first offending key.
    pub fn validate(&self) -> Result<()> {
        need(
            !self.name.trim().is_empty(),
            "name".into(),
            "must not be empty",
        )?;
        for (i, st) in self.stages.iter().enumerate() {
            let s = i + 1;
            match st {
                Stage::Parallel(p) => {
                    check_teeth(s, "driver", p.driver)?;
                    check_teeth(s, "driven", p.driven)?;
                    check_positive(s, "module_mm", p.module_mm)?;
                    check_positive(s, "face_width_mm", p.face_width_mm)?;
                    check_pressure_angle(s, p.pressure_angle_deg)?;
                }
                Stage::Planetary(p) => {
                    check_teeth(s, "planet", p.planet)?;
                    check_set(
                        s,
                        (p.sun, p.ring, p.planets),
                        (p.fixed, p.input),
                        &p.planet_angles_deg,
                        (p.sun + p.ring, "(sun + ring)/N", "planets"),
                    )?;
                    check_positive(s, "module_mm", p.module_mm)?;
                    check_positive(s, "face_width_mm", p.face_width_mm)?;
                    check_pressure_angle(s, p.pressure_angle_deg)?;
                    if let Some(l) = &p.lumped {
                        for (key, v, zero_ok) in l.entries() {
                            let ok = v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0));
                            need(
                                ok,
                                format!("stage {s} lumped `{key}`"),
                                format!(
                                    "must be finite and {} 0, got {v}",
                                    if zero_ok { ">=" } else { ">" }
                                ),
                            )?;
                        }
                    }
                }
                Stage::DoublePlanetary(p) => {
                    check_teeth(s, "planet_inner", p.planet_inner)?;
                    check_teeth(s, "planet_outer", p.planet_outer)?;
                    check_set(
                        s,
                        (p.sun, p.ring, p.planets),
                        (p.fixed, p.input),
                        &p.planet_angles_deg,
                        (
                            p.ring.saturating_sub(p.sun),
                            "(ring - sun)/N",
                            "planet pairs",
                        ),
                    )?;
                    check_positive(s, "module_mm", p.module_mm)?;
                    check_pressure_angle(s, p.pressure_angle_deg)?;
                }
            }
        }
        for (j, b) in self.bearings.iter().enumerate() {
            let name = |k: &str| format!("bearing {} `{k}`", j + 1);
            need(
                b.shaft < self.shaft_count(),
                name("shaft"),
                format!(
                    "shaft {} does not exist (this gearbox has shafts 0..{})",
                    b.shaft,
                    self.shaft_count() - 1
                ),
            )?;
            need(
                b.balls >= 3,
                name("balls"),
                format!("needs at least 3 rolling elements, got {}", b.balls),
            )?;
            need(
                b.ball_diameter_mm.is_finite() && b.ball_diameter_mm > 0.0,
                name("ball_diameter_mm"),
                format!("must be > 0, got {}", b.ball_diameter_mm),
            )?;
            need(
                b.pitch_diameter_mm.is_finite() && b.pitch_diameter_mm > b.ball_diameter_mm,
                name("pitch_diameter_mm"),
                format!(
                    "must exceed the ball diameter ({} mm), got {}",
                    b.ball_diameter_mm, b.pitch_diameter_mm
                ),
            )?;
            need(
                b.contact_angle_deg.is_finite() && (0.0..90.0).contains(&b.contact_angle_deg),
                name("contact_angle_deg"),
                format!("must be in [0, 90) degrees, got {}", b.contact_angle_deg),
            )?;
            for (key, v) in [
                ("inner_groove_curvature", b.inner_groove_curvature),
                ("outer_groove_curvature", b.outer_groove_curvature),
            ] {
                if let Some(f) = v {
                    need(
                        f.is_finite() && f > 0.5 && f < 1.0,
                        name(key),
                        format!("groove radius / ball diameter must be in (0.5, 1), got {f}"),
                    )?;
                }
            }
            if let Some(c) = b.radial_clearance_mm {
                need(
                    c.is_finite() && c >= 0.0 && c < b.ball_diameter_mm,
                    name("radial_clearance_mm"),
                    format!("must be >= 0 and below the ball diameter, got {c}"),
                )?;
            }
            for (key, v) in [
                ("youngs_modulus_pa", b.youngs_modulus_pa),
                ("ball_density_kg_m3", b.ball_density_kg_m3),
            ] {
                if let Some(x) = v {
                    need(
                        x.is_finite() && x > 0.0,
                        name(key),
                        format!("must be finite and > 0, got {x}"),
                    )?;
                }
            }
            if let Some(nu) = b.poisson_ratio {
                need(
                    nu.is_finite() && (0.0..0.5).contains(&nu),
                    name("poisson_ratio"),
                    format!("must be in [0, 0.5), got {nu}"),
                )?;
            }
        }
        Ok(())
    }

    /// Non-fatal remarks: conditions that hold for standard (unshifted) gears but not here.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        for (i, st) in self.stages.iter().enumerate() {
            if let Stage::Planetary(p) = st {
                if p.ring != p.sun + 2 * p.planet {
                    w.push(format!(
                        "stage {}: ring {} != sun {} + 2 x planet {}: the set must be profile-shifted \
                         (kinematics need only the tooth counts)",
                        i + 1,
                        p.ring,
                        p.sun,
                        p.planet
                    ));
                }
            }
        }
        w
    }

    /// The same gearbox with the planet count of every planetary stage set to `n` (equal
    /// spacing), as `gearscope modes --planets N` needs.
    ///
    /// # Errors
    /// As [`Gearbox::validate`] (e.g. when `n` planets cannot be equally spaced).
    pub fn with_planets(&self, n: u32) -> Result<Gearbox> {
        let mut g = self.clone();
        for st in &mut g.stages {
            match st {
                Stage::Planetary(p) => {
                    p.planets = n;
                    p.planet_angles_deg = None;
                }
                Stage::DoublePlanetary(p) => {
                    p.planets = n;
                    p.planet_angles_deg = None;
                }
                Stage::Parallel(_) => {}
            }
        }
        g.validate()?;
        Ok(g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Gearbox> {
        Gearbox::from_toml_str(s, "test")
    }

    #[test]
    fn rejects_impossible_gearboxes_naming_the_key() {
        let cases = [
            ("name = \"x\"\n[[stage]]\nkind = \"parallel\"\ndriver = 2\ndriven = 40\n", "driver"),
            (
                "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 20\nring = 71\nplanets = 4\n",
                "planets",
            ),
            (
                "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 36\nring = 100\nplanets = 4\nfixed = \"sun\"\n",
                "fixed",
            ),
            ("name = \"x\"\n[[bearing]]\nshaft = 1\nballs = 9\nball_diameter_mm = 7\npitch_diameter_mm = 39\n", "shaft"),
            ("name = \"x\"\n[[bearing]]\nshaft = 0\nballs = 9\nball_diameter_mm = 40\npitch_diameter_mm = 39\n", "pitch"),
        ];
        for (text, key) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(key), "`{e}` should name {key}");
        }
    }

    #[test]
    fn unknown_keys_are_format_errors() {
        let e = parse("name = \"x\"\n[[stage]]\nkind = \"parallel\"\ndriver = 20\ndriven = 40\nmodul_mm = 2\n")
            .unwrap_err();
        assert!(matches!(e, Error::Format { .. }), "{e}");
        assert!(e.to_string().contains("modul_mm"), "{e}");
        assert!(parse("name = \"x\"\n[[stage]]\nkind = \"helical\"\n").is_err());
    }

    #[test]
    fn toml_round_trip() {
        let text = "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 36\nring = 100\nplanets = 4\n\
                    [[bearing]]\nshaft = 1\nballs = 9\nball_diameter_mm = 7.94\npitch_diameter_mm = 39.04\n";
        let g = parse(text).unwrap();
        let again = parse(&g.to_toml().unwrap()).unwrap();
        assert_eq!(g, again);
    }

    #[test]
    fn unequal_spacing_is_allowed_when_angles_are_given() {
        let g = parse(
            "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 20\nring = 71\nplanets = 4\n\
             planet_angles_deg = [0, 85, 180, 275]\n",
        );
        assert!(g.is_ok(), "{g:?}");
    }
}
