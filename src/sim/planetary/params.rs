//! Lumped parameters of the translational–torsional planetary model (Lin & Parker 1999).
//!
//! Every body has two translations and one rotation in translational units u = r·θ (r the
//! base radius for gears, the planet-centre radius for the carrier), so inertias enter as
//! I/r² in kg and torsional stiffnesses as k_u in N/m. References: oracles.md A1 (Lin &
//! Parker 1999 Table 1), A5 (Cooley & Parker 2012 Table 1), DIGEST §1 (Xiao et al. 2020).
//!
//! | field | unit | range |
//! |---|---|---|
//! | `mass_kg` | kg | > 0 |
//! | `inertia_kg` (I/r²) | kg | > 0 |
//! | `k_x`, `k_y` (bearing) | N/m | ≥ 0 |
//! | `k_u` (torsional, u = rθ) | N/m | ≥ 0 (0 = free) |
//! | `k_p` (planet bearing, radial = tangential) | N/m | ≥ 0 |
//! | `k_sp`, `k_rp` (mean mesh) | N/m | > 0 |
//! | `alpha_s`, `alpha_r` | rad | (0, π/4) |
//! | `planet_angles` ψn | rad | finite, ≥ 1 planet |
//! | `carrier_speed` Ωc | rad/s | finite |

use crate::gearbox::{Gearbox, Member, Stage};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// A central member (carrier, ring or sun): mass, inertia and supports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CentralBody {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// I/r², kg (r = base radius; for the carrier, the planet-centre radius).
    pub inertia_kg: f64,
    /// Bearing stiffness along x, N/m.
    pub k_x: f64,
    /// Bearing stiffness along y, N/m.
    pub k_y: f64,
    /// Torsional stiffness in translational units (u = rθ), N/m; 0 = free to rotate.
    pub k_u: f64,
}

/// The (identical) planets: mass, inertia and bearing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanetBody {
    /// Mass m_p, kg.
    pub mass_kg: f64,
    /// I_p/r_p², kg (r_p = planet base radius).
    pub inertia_kg: f64,
    /// Planet-bearing stiffness k_p, N/m, the same radially (ζ) and tangentially (η).
    /// Planet bearings carry no torque.
    pub k_p: f64,
}

/// Parameters of the 3(N + 3)-DOF planetary model; see the module docs for units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanetaryParams {
    /// The carrier.
    pub carrier: CentralBody,
    /// The ring.
    pub ring: CentralBody,
    /// The sun.
    pub sun: CentralBody,
    /// The planets (identical).
    pub planet: PlanetBody,
    /// Mean sun–planet mesh stiffness k_sp, N/m.
    pub k_sp: f64,
    /// Mean ring–planet mesh stiffness k_rp, N/m.
    pub k_rp: f64,
    /// Sun–planet pressure angle αs, rad.
    pub alpha_s: f64,
    /// Ring–planet pressure angle αr, rad.
    pub alpha_r: f64,
    /// Planet position angles ψn, rad, in the carrier frame (any count, equal or unequal).
    pub planet_angles: Vec<f64>,
    /// Carrier speed Ωc, rad/s (gyroscopic and centripetal terms; 0 for the classic problem).
    pub carrier_speed: f64,
}

/// Equally spaced planet angles ψn = 2π(n − 1)/N, rad.
pub fn equal_spacing(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 2.0 * std::f64::consts::PI * i as f64 / n as f64)
        .collect()
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!("must be finite and > 0, got {v}"),
        ))
    }
}

fn non_negative(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            name,
            format!("must be finite and >= 0, got {v}"),
        ))
    }
}

/// Steel density used by the geometric defaults, kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;
/// Default mesh stiffness per unit face width, N/m per m (ISO 6336-1 c_γ ≈ 20 N/(mm·µm),
/// oracles.md C4).
pub const DEFAULT_MESH_STIFFNESS_PER_WIDTH: f64 = 2.0e10;
/// Default translational bearing stiffness (central members and planets), N/m (LP99 order).
pub const DEFAULT_BEARING_STIFFNESS: f64 = 1.0e8;
/// Default torsional stiffness of the held member (u = rθ), N/m (LP99's ring, 1e9 N/m).
pub const DEFAULT_HELD_TORSIONAL_STIFFNESS: f64 = 1.0e9;

impl PlanetaryParams {
    /// Lin & Parker (1999) Table 1 example system with `n` equally spaced planets
    /// (oracles.md A1): k_sp = k_rp = 5e8 N/m, all bearings 1e8 N/m, ring held torsionally
    /// (k_ru = 1e9 N/m), sun and carrier free (one rigid-body mode), αs = αr = 24.6°, Ωc = 0.
    pub fn lin_parker_1999(n: usize) -> Self {
        let kb = 1e8;
        let body = |m, i, ku| CentralBody {
            mass_kg: m,
            inertia_kg: i,
            k_x: kb,
            k_y: kb,
            k_u: ku,
        };
        let alpha = 24.6f64.to_radians();
        PlanetaryParams {
            carrier: body(5.43, 6.29, 0.0),
            ring: body(2.35, 3.00, 1e9),
            sun: body(0.4, 0.39, 0.0),
            planet: PlanetBody {
                mass_kg: 0.66,
                inertia_kg: 0.61,
                k_p: kb,
            },
            k_sp: 5e8,
            k_rp: 5e8,
            alpha_s: alpha,
            alpha_r: alpha,
            planet_angles: equal_spacing(n),
            carrier_speed: 0.0,
        }
    }

    /// Cooley & Parker (2012) Table 1 system with `n` equally spaced planets (oracles.md A5):
    /// masses s, r, c, p = 3.0, 7.64, 12.0, 1.86 kg; I/r² = 1.75, 8.09, 6.80, 1.25 kg;
    /// k_sp = k_rp = 100 MN/m; bearings k_s, k_r, k_c, k_p = 20, 100, 50, 10 MN/m; torsional
    /// k_su, k_ru, k_cu = 20, 100, 100 MN/m; α = 20°; Ωc = 0.
    pub fn cooley_parker_2012(n: usize) -> Self {
        let body = |m, i, kb, ku| CentralBody {
            mass_kg: m,
            inertia_kg: i,
            k_x: kb,
            k_y: kb,
            k_u: ku,
        };
        let alpha = 20f64.to_radians();
        PlanetaryParams {
            carrier: body(12.0, 6.80, 50e6, 100e6),
            ring: body(7.64, 8.09, 100e6, 100e6),
            sun: body(3.0, 1.75, 20e6, 20e6),
            planet: PlanetBody {
                mass_kg: 1.86,
                inertia_kg: 1.25,
                k_p: 10e6,
            },
            k_sp: 100e6,
            k_rp: 100e6,
            alpha_s: alpha,
            alpha_r: alpha,
            planet_angles: equal_spacing(n),
            carrier_speed: 0.0,
        }
    }

    /// Number of planets N.
    pub fn planets(&self) -> usize {
        self.planet_angles.len()
    }

    /// Number of degrees of freedom, 3(N + 3).
    pub fn dof(&self) -> usize {
        3 * (self.planets() + 3)
    }

    /// Checks every parameter (see the module docs for the ranges).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field, e.g. `sun.mass_kg`, `k_sp`,
    /// `planet_angles[2]`.
    pub fn validate(&self) -> Result<()> {
        for (name, b) in [
            ("carrier", &self.carrier),
            ("ring", &self.ring),
            ("sun", &self.sun),
        ] {
            positive(&format!("{name}.mass_kg"), b.mass_kg)?;
            positive(&format!("{name}.inertia_kg"), b.inertia_kg)?;
            non_negative(&format!("{name}.k_x"), b.k_x)?;
            non_negative(&format!("{name}.k_y"), b.k_y)?;
            non_negative(&format!("{name}.k_u"), b.k_u)?;
        }
        positive("planet.mass_kg", self.planet.mass_kg)?;
        positive("planet.inertia_kg", self.planet.inertia_kg)?;
        non_negative("planet.k_p", self.planet.k_p)?;
        positive("k_sp", self.k_sp)?;
        positive("k_rp", self.k_rp)?;
        for (name, a) in [("alpha_s", self.alpha_s), ("alpha_r", self.alpha_r)] {
            if !(a.is_finite() && a > 0.0 && a < std::f64::consts::FRAC_PI_4) {
                return Err(Error::invalid(
                    name,
                    format!("pressure angle must be in (0, pi/4) rad, got {a}"),
                ));
            }
        }
        if self.planet_angles.is_empty() {
            return Err(Error::invalid("planet_angles", "needs at least 1 planet"));
        }
        for (i, &a) in self.planet_angles.iter().enumerate() {
            if !a.is_finite() {
                return Err(Error::invalid(
                    format!("planet_angles[{i}]"),
                    format!("must be finite, got {a}"),
                ));
            }
        }
        if !self.carrier_speed.is_finite() {
            return Err(Error::invalid(
                "carrier_speed",
                format!("must be finite, got {}", self.carrier_speed),
            ));
        }
        Ok(())
    }

    /// Parameters of planetary stage `stage_index` (0-based index into `gearbox.stages`).
    ///
    /// Every value of the stage's optional `[stage.lumped]` table is used as given (keys and
    /// units in [`crate::gearbox::description`]); each missing value gets a geometric default.
    /// Defaults (m = module, z = teeth, b = face width, α = pressure angle, ρ = 7850 kg/m³):
    ///
    /// ```text
    /// b      = face_width_mm, else 10·m                       (typical b/m)
    /// α      = pressure_angle_deg, else 20°
    /// r_j    = m·z_j/2 (pitch), r_bj = r_j cos α (base)    sun, planet, ring
    /// a      = carrier_diameter_mm/2, else (r_s + r_p + r_r − r_p)/2   (planet-centre radius)
    /// sun, planet: solid steel discs of radius r_j, width b
    ///          m_j = ρ π r_j² b,       I/r_b² = m_j r_j² / (2 r_bj²)
    /// ring:    steel annulus r_r … r_r + 4m (teeth + rim), width b
    ///          m_r = ρ π (r_o² − r_r²) b,  I/r_b² = m_r (r_o² + r_r²) / (2 r_br²)
    /// carrier: solid steel disc of radius a + r_p/2, width b (two plates of b/2)
    ///          m_c = ρ π R² b,  I/a² = m_c R² / (2 a²)
    /// mass given but I/r² not: the same shape factor applied to the given mass
    /// k_sp = k_rp = 2×10¹⁰ N/m² · b    (ISO 6336 c_γ ≈ 20 N/(mm·µm), oracles.md C4)
    /// bearings (all central members and planets, x = y) = 1×10⁸ N/m  (LP99 order)
    /// torsional: held member (`fixed`) 1×10⁹ N/m, the others 0 (free)
    /// ```
    ///
    /// When base diameters are given in `[stage.lumped]` they replace r_bj (and, divided by
    /// cos α, r_j). Planet angles come from `planet_angles_deg` (else equal spacing);
    /// Ωc = 0.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `stage_index` is out of range or not a simple planetary
    /// stage, if a geometric default is needed but `module_mm` (or a base diameter) is
    /// missing, or if the resulting parameters fail [`PlanetaryParams::validate`].
    pub fn from_gearbox(gearbox: &Gearbox, stage_index: usize) -> Result<Self> {
        let stage = gearbox.stages.get(stage_index).ok_or_else(|| {
            Error::invalid(
                "stage",
                format!(
                    "index {stage_index} out of range ({} stages)",
                    gearbox.stages.len()
                ),
            )
        })?;
        let Stage::Planetary(p) = stage else {
            return Err(Error::invalid(
                "stage",
                format!("stage {} is not a simple planetary stage", stage_index + 1),
            ));
        };
        let s = stage_index + 1;
        let lumped = p.lumped.as_deref().cloned().unwrap_or_default();
        let alpha = p.pressure_angle_deg.unwrap_or(20.0).to_radians();
        let need_module = |what: &str| -> Result<f64> {
            p.module_mm.map(|m| m * 1e-3).ok_or_else(|| {
                Error::invalid(
                    format!("stage {s} `module_mm`"),
                    format!(
                        "needed to derive {what}; give module_mm or the value in [stage.lumped]"
                    ),
                )
            })
        };
        // Pitch radius: from a given base diameter, else from module and teeth.
        let pitch = |base_mm: Option<f64>, z: u32, what: &str| -> Result<f64> {
            match base_mm {
                Some(d) => Ok(d * 1e-3 / 2.0 / alpha.cos()),
                None => Ok(need_module(what)? * z as f64 / 2.0),
            }
        };
        let width = |what: &str| -> Result<f64> {
            match p.face_width_mm {
                Some(b) => Ok(b * 1e-3),
                None => Ok(10.0 * need_module(what)?),
            }
        };
        let cos2 = alpha.cos().powi(2);
        let rho = STEEL_DENSITY;
        let pi = std::f64::consts::PI;

        // A disc-shaped gear (sun or planet): (mass, I/r_b²).
        let gear = |mass: Option<f64>,
                    inertia: Option<f64>,
                    base: Option<f64>,
                    z: u32,
                    what: &str|
         -> Result<(f64, f64)> {
            let m = match mass {
                Some(m) => m,
                None => {
                    let r = pitch(base, z, &format!("the {what} mass"))?;
                    rho * pi * r * r * width(&format!("the {what} mass"))?
                }
            };
            let i = inertia.unwrap_or(m / (2.0 * cos2));
            Ok((m, i))
        };
        let (m_s, i_s) = gear(
            lumped.sun_mass_kg,
            lumped.sun_inertia_kg,
            lumped.sun_base_diameter_mm,
            p.sun,
            "sun",
        )?;
        let (m_p, i_p) = gear(
            lumped.planet_mass_kg,
            lumped.planet_inertia_kg,
            lumped.planet_base_diameter_mm,
            p.planet,
            "planet",
        )?;
        // Ring: annulus r_r … r_r + 4m.
        let (m_r, i_r) = if let (Some(m), Some(i)) = (lumped.ring_mass_kg, lumped.ring_inertia_kg) {
            (m, i)
        } else {
            let r = pitch(lumped.ring_base_diameter_mm, p.ring, "the ring inertia")?;
            let ro = r + 4.0 * need_module("the ring rim")?;
            let m = match lumped.ring_mass_kg {
                Some(m) => m,
                None => rho * pi * (ro * ro - r * r) * width("the ring mass")?,
            };
            let i = lumped
                .ring_inertia_kg
                .unwrap_or(m * (ro * ro + r * r) / (2.0 * r * r * cos2));
            (m, i)
        };
        // Carrier: disc of radius a + r_p/2.
        let (m_c, i_c) =
            if let (Some(m), Some(i)) = (lumped.carrier_mass_kg, lumped.carrier_inertia_kg) {
                (m, i)
            } else {
                let rp = pitch(lumped.planet_base_diameter_mm, p.planet, "the carrier size")?;
                let a = match lumped.carrier_diameter_mm {
                    Some(d) => d * 1e-3 / 2.0,
                    None => {
                        let rs = pitch(lumped.sun_base_diameter_mm, p.sun, "the carrier size")?;
                        let rr = pitch(lumped.ring_base_diameter_mm, p.ring, "the carrier size")?;
                        // Mean of the sun-side and ring-side centre distances (profile shift).
                        ((rs + rp) + (rr - rp)) / 2.0
                    }
                };
                let big_r = a + rp / 2.0;
                let m = match lumped.carrier_mass_kg {
                    Some(m) => m,
                    None => rho * pi * big_r * big_r * width("the carrier mass")?,
                };
                let i = lumped
                    .carrier_inertia_kg
                    .unwrap_or(m * big_r * big_r / (2.0 * a * a));
                (m, i)
            };
        let k_mesh_default = || -> Result<f64> {
            Ok(DEFAULT_MESH_STIFFNESS_PER_WIDTH * width("the mesh stiffness")?)
        };
        let k_sp = match lumped.sun_mesh_n_per_m {
            Some(k) => k,
            None => k_mesh_default()?,
        };
        let k_rp = match lumped.ring_mesh_n_per_m {
            Some(k) => k,
            None => k_mesh_default()?,
        };
        let held = |member: Member| {
            if p.fixed == member {
                DEFAULT_HELD_TORSIONAL_STIFFNESS
            } else {
                0.0
            }
        };
        let body = |m, i, kb: Option<f64>, ku: Option<f64>, member| {
            let kb = kb.unwrap_or(DEFAULT_BEARING_STIFFNESS);
            CentralBody {
                mass_kg: m,
                inertia_kg: i,
                k_x: kb,
                k_y: kb,
                k_u: ku.unwrap_or_else(|| held(member)),
            }
        };
        let angles = match &p.planet_angles_deg {
            Some(a) => a.iter().map(|d| d.to_radians()).collect(),
            None => equal_spacing(p.planets as usize),
        };
        let out = PlanetaryParams {
            carrier: body(
                m_c,
                i_c,
                lumped.carrier_bearing_n_per_m,
                lumped.carrier_torsional_n_per_m,
                Member::Carrier,
            ),
            ring: body(
                m_r,
                i_r,
                lumped.ring_bearing_n_per_m,
                lumped.ring_torsional_n_per_m,
                Member::Ring,
            ),
            sun: body(
                m_s,
                i_s,
                lumped.sun_bearing_n_per_m,
                lumped.sun_torsional_n_per_m,
                Member::Sun,
            ),
            planet: PlanetBody {
                mass_kg: m_p,
                inertia_kg: i_p,
                k_p: lumped
                    .planet_bearing_n_per_m
                    .unwrap_or(DEFAULT_BEARING_STIFFNESS),
            },
            k_sp,
            k_rp,
            alpha_s: alpha,
            alpha_r: alpha,
            planet_angles: angles,
            carrier_speed: 0.0,
        };
        out.validate()
            .map_err(|e| Error::invalid(format!("stage {s} lumped parameters"), e.to_string()))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_field() {
        let mut p = PlanetaryParams::lin_parker_1999(3);
        p.validate().unwrap();
        p.sun.mass_kg = 0.0;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("sun.mass_kg"));
        let mut p = PlanetaryParams::lin_parker_1999(3);
        p.planet_angles[2] = f64::NAN;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("planet_angles[2]"));
        let mut p = PlanetaryParams::cooley_parker_2012(4);
        p.k_rp = -1.0;
        assert!(p.validate().unwrap_err().to_string().contains("k_rp"));
        p.k_rp = 1e8;
        p.alpha_s = 1.0;
        assert!(p.validate().unwrap_err().to_string().contains("alpha_s"));
    }

    #[test]
    fn lin_parker_preset_reproduces_table_1() {
        let g = crate::gearbox::preset("lin-parker-1999").unwrap();
        let p = PlanetaryParams::from_gearbox(&g, 0).unwrap();
        let want = PlanetaryParams::lin_parker_1999(3);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(close(p.alpha_s, want.alpha_s));
        for (a, b) in [
            (p.sun, want.sun),
            (p.ring, want.ring),
            (p.carrier, want.carrier),
        ] {
            assert_eq!(a, b);
        }
        assert_eq!(p.planet, want.planet);
        assert_eq!((p.k_sp, p.k_rp), (want.k_sp, want.k_rp));
    }

    #[test]
    fn geometric_defaults_are_plausible_steel_discs() {
        let g = crate::gearbox::Gearbox::from_toml_str(
            "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 36\nring = 100\n\
             planets = 4\nmodule_mm = 2.0\n",
            "test",
        )
        .unwrap();
        let p = PlanetaryParams::from_gearbox(&g, 0).unwrap();
        // Sun: disc r = 28 mm, b = 20 mm -> 7850·π·0.028²·0.02 = 0.3867 kg.
        assert!((p.sun.mass_kg - 0.38668).abs() < 1e-4, "{}", p.sun.mass_kg);
        assert!((p.k_sp - 4e8).abs() < 1.0);
        assert_eq!(p.ring.k_u, DEFAULT_HELD_TORSIONAL_STIFFNESS);
        assert_eq!(p.sun.k_u, 0.0);
        assert_eq!(p.planets(), 4);
        // No module and no lumped masses: the error names module_mm.
        let g = crate::gearbox::Gearbox::from_toml_str(
            "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 28\nplanet = 36\nring = 100\nplanets = 4\n",
            "test",
        )
        .unwrap();
        let e = PlanetaryParams::from_gearbox(&g, 0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("module_mm"), "{e}");
        assert!(PlanetaryParams::from_gearbox(&g, 3).is_err());
    }
}
