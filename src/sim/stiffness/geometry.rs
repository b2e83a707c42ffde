//! Involute spur-gear geometry: radii, working pressure angle, line of action, contact ratio.
//!
//! Standard full-depth basic rack: addendum `1·m`, dedendum `1.25·m`, profile shift `x`
//! (default 0). Internal (ring) gears follow the ISO 21771 sign convention with the tooth
//! count taken positive:
//!
//! ```text
//! external:  r = m z/2,  r_b = r cos α0,  r_a = r + m(1 + x),  r_f = r − m(1.25 − x)
//! internal:  r = m z/2,  r_b = r cos α0,  r_a = r − m(1 + x),  r_f = r + m(1.25 − x)
//! inv α_w = inv α0 + 2 tan α0 (x1 + x2)/(z1 ± z2)      (+ external pair, − internal pair)
//! a_w     = m (z2 ± z1) cos α0 / (2 cos α_w)
//! ```
//!
//! Tip shortening for shifted pairs is not modelled. The line of action runs from the
//! tangent point T1 on gear 1's base circle; positions `s` along it are in metres from T1.

use crate::gearbox::{Gearbox, Stage};
use crate::{Error, Result};
use std::f64::consts::PI;
use std::str::FromStr;

/// Involute function `inv x = tan x − x` (x in rad).
pub fn inv(x: f64) -> f64 {
    x.tan() - x
}

/// Inverse of [`inv`] on (0, π/2) by Newton iteration (|error| < 1e-14 rad).
pub fn inv_inverse(y: f64) -> f64 {
    // Good start: cube-root approximation inv x ≈ x³/3.
    let mut x = (3.0 * y).cbrt().min(1.4);
    for _ in 0..50 {
        let f = inv(x) - y;
        let d = x.tan().powi(2); // d(inv x)/dx = tan² x
        let step = f / d.max(1e-300);
        x -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    x
}

/// External or internal (ring) teeth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GearKind {
    /// Teeth on the outside of the blank.
    External,
    /// Teeth on the inside of an annulus (a ring gear).
    Internal,
}

/// One involute spur gear.
///
/// | field | unit | purpose |
/// |---|---|---|
/// | `name` | – | member name used by fault specs (`sun`, `planet`, `ring`, `driver`, …) |
/// | `teeth` | – | tooth count z (≥ 3) |
/// | `module_m` | m | module m |
/// | `pressure_angle_rad` | rad | reference pressure angle α0 |
/// | `profile_shift` | – | profile shift coefficient x (default 0) |
/// | `kind` | – | external or internal |
/// | `bore_radius_m` | m | rim/bore radius r_int for the fillet-foundation term (default r_f/2) |
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// Member name.
    pub name: String,
    /// Tooth count.
    pub teeth: u32,
    /// Module, m.
    pub module_m: f64,
    /// Reference pressure angle α0, rad.
    pub pressure_angle_rad: f64,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// External or internal teeth.
    pub kind: GearKind,
    /// Rim or bore radius r_int, m (fillet foundation); `None` = r_f/2 (solid-blank
    /// approximation).
    pub bore_radius_m: Option<f64>,
}

impl Gear {
    /// An unshifted external gear.
    pub fn external(name: &str, teeth: u32, module_m: f64, pressure_angle_rad: f64) -> Gear {
        Gear {
            name: name.to_string(),
            teeth,
            module_m,
            pressure_angle_rad,
            profile_shift: 0.0,
            kind: GearKind::External,
            bore_radius_m: None,
        }
    }

    /// An unshifted internal (ring) gear.
    pub fn internal(name: &str, teeth: u32, module_m: f64, pressure_angle_rad: f64) -> Gear {
        Gear {
            kind: GearKind::Internal,
            ..Gear::external(name, teeth, module_m, pressure_angle_rad)
        }
    }

    /// The same gear with profile shift coefficient `x`.
    pub fn with_profile_shift(mut self, x: f64) -> Gear {
        self.profile_shift = x;
        self
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: fewer than 3 teeth, non-positive module,
    /// pressure angle outside (0, 45°), |x| > 1, base circle above the tip circle (internal),
    /// or a bore radius not in (0, r_f).
    pub fn validate(&self) -> Result<()> {
        let n = &self.name;
        if self.teeth < 3 {
            return Err(Error::invalid(
                format!("{n} teeth"),
                format!("need at least 3, got {}", self.teeth),
            ));
        }
        if !(self.module_m.is_finite() && self.module_m > 0.0) {
            return Err(Error::invalid(
                format!("{n} module"),
                format!("must be > 0 m, got {}", self.module_m),
            ));
        }
        let a = self.pressure_angle_rad;
        if !(a.is_finite() && a > 0.0 && a < PI / 4.0) {
            return Err(Error::invalid(
                format!("{n} pressure angle"),
                format!("must be in (0, 45°), got {} rad", a),
            ));
        }
        if !(self.profile_shift.is_finite() && self.profile_shift.abs() <= 1.0) {
            return Err(Error::invalid(
                format!("{n} profile shift"),
                format!("must be in [−1, 1], got {}", self.profile_shift),
            ));
        }
        if self.tip_radius() <= self.base_radius() {
            return Err(Error::invalid(
                format!("{n} geometry"),
                "tip circle inside the base circle: no involute to mesh on",
            ));
        }
        if let Some(r) = self.bore_radius_m {
            if !(r.is_finite() && r > 0.0 && r < self.root_radius()) {
                return Err(Error::invalid(
                    format!("{n} bore radius"),
                    format!("must be in (0, r_f = {} m), got {r}", self.root_radius()),
                ));
            }
        }
        Ok(())
    }

    /// Reference (pitch) radius `r = m z/2`, m.
    pub fn pitch_radius(&self) -> f64 {
        self.module_m * self.teeth as f64 / 2.0
    }

    /// Base radius `r_b = r cos α0`, m.
    pub fn base_radius(&self) -> f64 {
        self.pitch_radius() * self.pressure_angle_rad.cos()
    }

    /// Tip (addendum) radius, m: `r + m(1 + x)` external, `r − m(1 + x)` internal.
    pub fn tip_radius(&self) -> f64 {
        let h = self.module_m * (1.0 + self.profile_shift);
        match self.kind {
            GearKind::External => self.pitch_radius() + h,
            GearKind::Internal => self.pitch_radius() - h,
        }
    }

    /// Root (dedendum) radius, m: `r − m(1.25 − x)` external, `r + m(1.25 − x)` internal.
    pub fn root_radius(&self) -> f64 {
        let h = self.module_m * (1.25 - self.profile_shift);
        match self.kind {
            GearKind::External => self.pitch_radius() - h,
            GearKind::Internal => self.pitch_radius() + h,
        }
    }

    /// Half tooth angle on the base circle (external teeth), rad (oracle C1 α2):
    ///
    /// ```text
    /// α2 = π/(2z) + 2 x tan α0 / z + inv α0
    /// ```
    pub fn half_base_angle(&self) -> f64 {
        let z = self.teeth as f64;
        PI / (2.0 * z)
            + 2.0 * self.profile_shift * self.pressure_angle_rad.tan() / z
            + inv(self.pressure_angle_rad)
    }

    /// Half tooth thickness on the reference circle, m: `m(π/4 + x tan α0)`.
    pub fn half_pitch_thickness(&self) -> f64 {
        self.module_m * (PI / 4.0 + self.profile_shift * self.pressure_angle_rad.tan())
    }

    /// Radius at which the fillet-foundation term is anchored (`r_int`), m.
    pub fn fillet_inner_radius(&self) -> f64 {
        self.bore_radius_m.unwrap_or(0.5 * self.root_radius())
    }
}

/// Isotropic elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
}

impl Default for Material {
    /// Steel of oracle C1: E = 2.068×10¹¹ Pa, ν = 0.3.
    fn default() -> Self {
        Material {
            youngs_modulus_pa: 2.068e11,
            poisson_ratio: 0.3,
        }
    }
}

/// Default face width when the gearbox description gives none: 20 mm (a stated assumption;
/// xiao2020 does not give one).
pub const DEFAULT_FACE_WIDTH_M: f64 = 0.020;

/// The contact path of a pair on its line of action, m from T1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineOfAction {
    /// Distance T1T2 between the base-circle tangent points, `a_w sin α_w`, m.
    pub tangent_length: f64,
    /// Start of active contact (gear 1 root side), m from T1.
    pub start: f64,
    /// End of active contact (gear 1 tip), m from T1.
    pub end: f64,
    /// Base pitch `p_b = π m cos α0`, m.
    pub base_pitch: f64,
    /// Pitch point, m from T1: `r_b1 tan α_w`.
    pub pitch_point: f64,
}

/// One of the two gears of a [`GearPair`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Gear 1 (external: driver, sun, or the planet of a planet–ring mesh).
    Gear1,
    /// Gear 2 (external or ring).
    Gear2,
}

/// Which mesh of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshKind {
    /// Sun–planet (sun is gear 1).
    SunPlanet,
    /// Planet–ring (planet is gear 1, ring gear 2).
    PlanetRing,
    /// A fixed-axis pair (driver is gear 1).
    Pair,
}

impl FromStr for MeshKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "sun-planet" | "sp" => Ok(MeshKind::SunPlanet),
            "planet-ring" | "pr" | "ring-planet" => Ok(MeshKind::PlanetRing),
            "pair" | "parallel" => Ok(MeshKind::Pair),
            _ => Err(Error::Unknown {
                kind: "mesh".into(),
                name: s.into(),
                known: "sun-planet, planet-ring, pair".into(),
            }),
        }
    }
}

/// A meshing pair: gear 1 (external, the driver/sun/planet) and gear 2 (external or ring).
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    /// Gear 1 (external).
    pub gear1: Gear,
    /// Gear 2 (external or internal).
    pub gear2: Gear,
    /// Face width L, m.
    pub face_width_m: f64,
    /// Material of both gears.
    pub material: Material,
    /// Include the Sainsot fillet-foundation compliance (external gears only); default true.
    pub fillet_foundation: bool,
}

impl GearPair {
    /// A pair of steel gears with the fillet-foundation term on.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`]: either gear invalid, gear 1 internal, modules or pressure
    /// angles differ, face width not > 0, an internal gear with no more teeth than gear 1,
    /// contact starting below a base circle (involute interference) or contact ratio < 1.
    pub fn new(gear1: Gear, gear2: Gear, face_width_m: f64) -> Result<GearPair> {
        let p = GearPair {
            gear1,
            gear2,
            face_width_m,
            material: Material::default(),
            fillet_foundation: true,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the pair (see [`GearPair::new`]).
    ///
    /// # Errors
    /// As [`GearPair::new`].
    pub fn validate(&self) -> Result<()> {
        self.gear1.validate()?;
        self.gear2.validate()?;
        if self.gear1.kind == GearKind::Internal {
            return Err(Error::invalid(
                "gear 1",
                "must be external (put the ring second)",
            ));
        }
        if (self.gear1.module_m - self.gear2.module_m).abs() > 1e-12 {
            return Err(Error::invalid("module", "the two gears' modules differ"));
        }
        if (self.gear1.pressure_angle_rad - self.gear2.pressure_angle_rad).abs() > 1e-12 {
            return Err(Error::invalid(
                "pressure angle",
                "the two gears' pressure angles differ",
            ));
        }
        if !(self.face_width_m.is_finite() && self.face_width_m > 0.0) {
            return Err(Error::invalid(
                "face width",
                format!("must be > 0 m, got {}", self.face_width_m),
            ));
        }
        let m = &self.material;
        if !(m.youngs_modulus_pa > 0.0 && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(Error::invalid("material", "need E > 0 and −1 < ν < 0.5"));
        }
        if self.gear2.kind == GearKind::Internal && self.gear2.teeth <= self.gear1.teeth + 4 {
            return Err(Error::invalid(
                "ring teeth",
                "an internal gear needs more teeth than its pinion (by more than 4)",
            ));
        }
        let l = self.line_of_action();
        if l.start < 0.0 {
            return Err(Error::invalid(
                "geometry",
                format!(
                    "{}'s tip reaches below {}'s base circle (involute interference)",
                    self.gear2.name, self.gear1.name
                ),
            ));
        }
        if self.gear2.kind == GearKind::External && l.end > l.tangent_length {
            return Err(Error::invalid(
                "geometry",
                format!(
                    "{}'s tip reaches below {}'s base circle (involute interference)",
                    self.gear1.name, self.gear2.name
                ),
            ));
        }
        let eps = self.contact_ratio();
        if eps < 1.0 {
            return Err(Error::invalid(
                "contact ratio",
                format!("{eps:.4} < 1: the pair cannot transmit motion continuously"),
            ));
        }
        Ok(())
    }

    /// The gear on `side`.
    pub fn gear(&self, side: Side) -> &Gear {
        match side {
            Side::Gear1 => &self.gear1,
            Side::Gear2 => &self.gear2,
        }
    }

    fn internal(&self) -> bool {
        self.gear2.kind == GearKind::Internal
    }

    /// Working (operating) transverse pressure angle α_w, rad (module docs formula).
    pub fn working_pressure_angle(&self) -> f64 {
        let a0 = self.gear1.pressure_angle_rad;
        let (z1, z2) = (self.gear1.teeth as f64, self.gear2.teeth as f64);
        let xs = self.gear1.profile_shift + self.gear2.profile_shift;
        if xs == 0.0 {
            return a0;
        }
        let zs = if self.internal() { z1 - z2 } else { z1 + z2 };
        inv_inverse(inv(a0) + 2.0 * a0.tan() * xs / zs)
    }

    /// Working centre distance a_w, m.
    pub fn centre_distance(&self) -> f64 {
        let a0 = self.gear1.pressure_angle_rad;
        let (z1, z2) = (self.gear1.teeth as f64, self.gear2.teeth as f64);
        let zs = if self.internal() { z2 - z1 } else { z1 + z2 };
        self.gear1.module_m * zs * a0.cos() / (2.0 * self.working_pressure_angle().cos())
    }

    /// Contact path on the line of action.
    ///
    /// ```text
    /// T1T2 = a_w sin α_w
    /// external: start = T1T2 − √(r_a2² − r_b2²),  end = √(r_a1² − r_b1²)
    /// internal: start = √(r_a2² − r_b2²) − T1T2,  end = √(r_a1² − r_b1²)
    /// ```
    pub fn line_of_action(&self) -> LineOfAction {
        let aw = self.working_pressure_angle();
        let t = self.centre_distance() * aw.sin();
        let g1 = &self.gear1;
        let g2 = &self.gear2;
        let e1 = (g1.tip_radius().powi(2) - g1.base_radius().powi(2)).sqrt();
        let e2 = (g2.tip_radius().powi(2) - g2.base_radius().powi(2)).sqrt();
        let start = if self.internal() { e2 - t } else { t - e2 };
        LineOfAction {
            tangent_length: t,
            start,
            end: e1,
            base_pitch: PI * g1.module_m * g1.pressure_angle_rad.cos(),
            pitch_point: g1.base_radius() * aw.tan(),
        }
    }

    /// Transverse contact ratio εα (oracle C1 identity, generalised to shifted and internal
    /// pairs):
    ///
    /// ```text
    /// external: εα = [√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_w] / (π m cos α0)
    /// internal: εα = [√(r_a1² − r_b1²) − √(r_a2² − r_b2²) + a_w sin α_w] / (π m cos α0)
    /// ```
    pub fn contact_ratio(&self) -> f64 {
        let l = self.line_of_action();
        (l.end - l.start) / l.base_pitch
    }

    /// Roll distance of the contact point on gear 2's profile (from its own base tangent
    /// point), m, for a contact `s` m from T1: `T1T2 − s` (external) or `s + T1T2` (internal).
    pub fn gear2_roll(&self, s: f64) -> f64 {
        let t = self.line_of_action().tangent_length;
        if self.internal() {
            s + t
        } else {
            t - s
        }
    }

    /// The pair swapped (gear 2 first); only for two external gears.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if gear 2 is internal.
    pub fn swapped(&self) -> Result<GearPair> {
        if self.internal() {
            return Err(Error::invalid(
                "gear 2",
                "a ring gear cannot be swapped to gear 1",
            ));
        }
        Ok(GearPair {
            gear1: self.gear2.clone(),
            gear2: self.gear1.clone(),
            ..self.clone()
        })
    }

    /// The pair of one mesh of a gearbox stage (`stage` is 1-based).
    ///
    /// Module comes from the stage (required); pressure angle defaults to 20°; face width to
    /// `default_face_width_m` when the stage gives none. Profile shifts are 0 and each mesh sits
    /// at its own standard centre distance (the descriptions give no shifts). Member names:
    /// `sun`, `planet`, `ring` (double-planet stages: `sun`, `planet-inner`, `planet-outer`,
    /// `ring`), `driver`, `driven` for parallel pairs.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a stage index out of range, a missing module, or a mesh
    /// kind the stage does not have; any error of [`GearPair::new`].
    pub fn from_gearbox(
        gearbox: &Gearbox,
        stage: usize,
        mesh: MeshKind,
        default_face_width_m: f64,
    ) -> Result<GearPair> {
        let n = gearbox.stages.len();
        let st = stage
            .checked_sub(1)
            .and_then(|i| gearbox.stages.get(i))
            .ok_or_else(|| {
                Error::invalid(
                    "stage",
                    format!("{stage} is not in 1..={n} ({})", gearbox.name),
                )
            })?;
        let need_module = |m: Option<f64>| {
            m.map(|v| v * 1e-3).ok_or_else(|| {
                Error::invalid(
                    format!("stage {stage} `module_mm`"),
                    "not given; the mesh stiffness needs the module",
                )
            })
        };
        let deg = |a: Option<f64>| a.unwrap_or(20.0).to_radians();
        let wrong = |what: &str| {
            Error::invalid(
                "mesh",
                format!("stage {stage} is {what}; mesh {mesh:?} does not exist there"),
            )
        };
        let (g1, g2, fw) = match (st, mesh) {
            (Stage::Parallel(p), MeshKind::Pair) => {
                let m = need_module(p.module_mm)?;
                let a = deg(p.pressure_angle_deg);
                (
                    Gear::external("driver", p.driver, m, a),
                    Gear::external("driven", p.driven, m, a),
                    p.face_width_mm,
                )
            }
            (Stage::Parallel(_), _) => return Err(wrong("a parallel pair")),
            (Stage::Planetary(p), MeshKind::SunPlanet) => {
                let m = need_module(p.module_mm)?;
                let a = deg(p.pressure_angle_deg);
                (
                    Gear::external("sun", p.sun, m, a),
                    Gear::external("planet", p.planet, m, a),
                    p.face_width_mm,
                )
            }
            (Stage::Planetary(p), MeshKind::PlanetRing) => {
                let m = need_module(p.module_mm)?;
                let a = deg(p.pressure_angle_deg);
                (
                    Gear::external("planet", p.planet, m, a),
                    Gear::internal("ring", p.ring, m, a),
                    p.face_width_mm,
                )
            }
            (Stage::DoublePlanetary(p), MeshKind::SunPlanet) => {
                let m = need_module(p.module_mm)?;
                let a = deg(p.pressure_angle_deg);
                (
                    Gear::external("sun", p.sun, m, a),
                    Gear::external("planet-inner", p.planet_inner, m, a),
                    None,
                )
            }
            (Stage::DoublePlanetary(p), MeshKind::PlanetRing) => {
                let m = need_module(p.module_mm)?;
                let a = deg(p.pressure_angle_deg);
                (
                    Gear::external("planet-outer", p.planet_outer, m, a),
                    Gear::internal("ring", p.ring, m, a),
                    None,
                )
            }
            (_, MeshKind::Pair) => return Err(wrong("planetary")),
        };
        let fw = fw.map(|v| v * 1e-3).unwrap_or(default_face_width_m);
        GearPair::new(g1, g2, fw)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c1() -> GearPair {
        let a = 20f64.to_radians();
        GearPair::new(
            Gear::external("pinion", 19, 3.2e-3, a),
            Gear::external("gear", 48, 3.2e-3, a),
            0.016,
        )
        .unwrap()
    }

    #[test]
    fn inv_roundtrip() {
        for &x in &[0.1, 0.3, 0.349, 0.6, 1.0] {
            assert!((inv_inverse(inv(x)) - x).abs() < 1e-12);
        }
    }

    #[test]
    fn c1_contact_ratio_identity() {
        // Oracle C1 identity and [H] εα = 1.6456.
        let p = c1();
        let (g1, g2) = (&p.gear1, &p.gear2);
        let a0 = g1.pressure_angle_rad;
        let a = g1.pitch_radius() + g2.pitch_radius();
        let e = ((g1.tip_radius().powi(2) - g1.base_radius().powi(2)).sqrt()
            + (g2.tip_radius().powi(2) - g2.base_radius().powi(2)).sqrt()
            - a * a0.sin())
            / (PI * 3.2e-3 * a0.cos());
        assert!((p.contact_ratio() - e).abs() < 1e-12);
        assert!((p.contact_ratio() - 1.6456).abs() < 5e-4);
        assert!((p.centre_distance() - a).abs() < 1e-15);
    }

    #[test]
    fn shifted_pair_widens_centre_distance() {
        let a = 20f64.to_radians();
        let p = GearPair::new(
            Gear::external("a", 19, 3.2e-3, a).with_profile_shift(0.3),
            Gear::external("b", 48, 3.2e-3, a).with_profile_shift(0.2),
            0.016,
        )
        .unwrap();
        assert!(p.working_pressure_angle() > a);
        assert!(p.centre_distance() > 0.5 * 3.2e-3 * 67.0);
    }

    #[test]
    fn mesh_kind_parses_and_names_bad_value() {
        assert_eq!(
            "planet-ring".parse::<MeshKind>().unwrap(),
            MeshKind::PlanetRing
        );
        let e = "sun-ring".parse::<MeshKind>().unwrap_err().to_string();
        assert!(e.contains("sun-ring"), "{e}");
    }
}
