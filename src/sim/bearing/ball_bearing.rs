//! The ball-bearing description the Hertz stiffness model needs: geometry, groove
//! curvatures, clearance, material and ball mass.
//!
//! Raceway curvature sums of one ball (Harris & Kotzalas 2007 §6; ball diameter d, pitch
//! diameter d_m, contact angle α, groove curvature factors f = groove radius / d):
//!
//! ```text
//! γ = d cos α / d_m
//! inner:  1/R_x = (2/d)/(1 − γ),   1/R_y = (2 − 1/f_i)/d
//! outer:  1/R_x = (2/d)/(1 + γ),   1/R_y = (2 − 1/f_o)/d
//! ball mass m_b = ρ_b π d³/6
//! ```

use super::hertz::{series_stiffness, HertzContact};
use crate::gearbox::{BearingSpec, Gearbox};
use crate::sim::stiffness::Material;
use crate::{Error, Result};

/// Default groove curvature factor f = r/d for both raceways: 0.52, the value of Harris's
/// worked 209 deep-groove example (typical deep-groove range 0.515–0.53).
pub const DEFAULT_GROOVE_CURVATURE: f64 = 0.52;

/// Default ball density, kg/m³ (bearing steel).
pub const DEFAULT_BALL_DENSITY: f64 = 7850.0;

/// A radial ball bearing for the Hertz stiffness model, SI units. Inner ring on the shaft,
/// outer ring fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct BallBearing {
    /// Number of balls Z (≥ 3).
    pub balls: usize,
    /// Ball diameter d, m.
    pub ball_diameter_m: f64,
    /// Pitch diameter d_m, m (> d).
    pub pitch_diameter_m: f64,
    /// Nominal contact angle α, rad, in [0, π/2).
    pub contact_angle_rad: f64,
    /// Inner groove curvature factor f_i = r_i/d, in (0.5, 1).
    pub inner_groove_curvature: f64,
    /// Outer groove curvature factor f_o = r_o/d, in (0.5, 1).
    pub outer_groove_curvature: f64,
    /// Radial internal clearance P_d (total radial play; a ball on the load line closes it
    /// after δ_r = P_d/2 … see [`super::load`]), m, ≥ 0.
    pub radial_clearance_m: f64,
    /// Material of balls and rings.
    pub material: Material,
    /// Ball density, kg/m³.
    pub ball_density_kg_m3: f64,
}

impl BallBearing {
    /// A steel bearing with default groove curvatures (0.52/0.52), zero clearance and the
    /// crate's steel ([`Material::default`]: E = 206.8 GPa, ν = 0.3), ball density 7850 kg/m³.
    ///
    /// # Errors
    /// As [`BallBearing::validate`].
    ///
    /// ```
    /// use gearscope::sim::bearing::BallBearing;
    /// let b = BallBearing::new(9, 0.012, 0.060, 0.0).unwrap();
    /// // 12 mm steel ball: 7850·π/6·(0.012)³ = 7.10 g
    /// assert!((b.ball_mass_kg() - 7.1026e-3).abs() < 1e-6);
    /// ```
    pub fn new(
        balls: usize,
        ball_diameter_m: f64,
        pitch_diameter_m: f64,
        contact_angle_rad: f64,
    ) -> Result<BallBearing> {
        let b = BallBearing {
            balls,
            ball_diameter_m,
            pitch_diameter_m,
            contact_angle_rad,
            inner_groove_curvature: DEFAULT_GROOVE_CURVATURE,
            outer_groove_curvature: DEFAULT_GROOVE_CURVATURE,
            radial_clearance_m: 0.0,
            material: Material::default(),
            ball_density_kg_m3: DEFAULT_BALL_DENSITY,
        };
        b.validate()?;
        Ok(b)
    }

    /// From a gearbox description's `[[bearing]]` entry; its optional Hertz keys
    /// (`inner_groove_curvature`, `outer_groove_curvature`, `radial_clearance_mm`,
    /// `youngs_modulus_pa`, `poisson_ratio`, `ball_density_kg_m3`) override the defaults of
    /// [`BallBearing::new`].
    ///
    /// # Errors
    /// As [`BallBearing::validate`].
    ///
    /// ```
    /// let g = gearscope::gearbox::preset("xiao2020").unwrap();
    /// let b = gearscope::sim::bearing::BallBearing::from_spec(&g.bearings[0]).unwrap();
    /// assert_eq!(b.balls, 9);
    /// assert!((b.pitch_diameter_m - 0.060).abs() < 1e-12);
    /// ```
    pub fn from_spec(spec: &BearingSpec) -> Result<BallBearing> {
        let d = Material::default();
        let b = BallBearing {
            balls: spec.balls as usize,
            ball_diameter_m: spec.ball_diameter_mm * 1e-3,
            pitch_diameter_m: spec.pitch_diameter_mm * 1e-3,
            contact_angle_rad: spec.contact_angle_deg.to_radians(),
            inner_groove_curvature: spec
                .inner_groove_curvature
                .unwrap_or(DEFAULT_GROOVE_CURVATURE),
            outer_groove_curvature: spec
                .outer_groove_curvature
                .unwrap_or(DEFAULT_GROOVE_CURVATURE),
            radial_clearance_m: spec.radial_clearance_mm.unwrap_or(0.0) * 1e-3,
            material: Material {
                youngs_modulus_pa: spec.youngs_modulus_pa.unwrap_or(d.youngs_modulus_pa),
                poisson_ratio: spec.poisson_ratio.unwrap_or(d.poisson_ratio),
            },
            ball_density_kg_m3: spec.ball_density_kg_m3.unwrap_or(DEFAULT_BALL_DENSITY),
        };
        b.validate()?;
        Ok(b)
    }

    /// Bearing `index` (0-based) of a gearbox.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`bearing`) if the gearbox has no such bearing; otherwise
    /// as [`BallBearing::from_spec`].
    pub fn from_gearbox(gearbox: &Gearbox, index: usize) -> Result<BallBearing> {
        let spec = gearbox.bearings.get(index).ok_or_else(|| {
            Error::invalid(
                "bearing",
                format!(
                    "gearbox `{}` has {} bearing(s); index {} (0-based) does not exist",
                    gearbox.name,
                    gearbox.bearings.len(),
                    index
                ),
            )
        })?;
        Self::from_spec(spec)
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<()> {
        let need = |ok: bool, name: &str, reason: String| {
            if ok {
                Ok(())
            } else {
                Err(Error::invalid(name, reason))
            }
        };
        need(
            self.balls >= 3,
            "balls",
            format!("needs at least 3 balls, got {}", self.balls),
        )?;
        let d = self.ball_diameter_m;
        need(
            d.is_finite() && d > 0.0,
            "ball_diameter_m",
            format!("must be finite and > 0, got {d}"),
        )?;
        need(
            self.pitch_diameter_m.is_finite() && self.pitch_diameter_m > d,
            "pitch_diameter_m",
            format!(
                "must exceed the ball diameter {d} m, got {}",
                self.pitch_diameter_m
            ),
        )?;
        need(
            self.contact_angle_rad.is_finite()
                && (0.0..std::f64::consts::FRAC_PI_2).contains(&self.contact_angle_rad),
            "contact_angle_rad",
            format!("must be in [0, π/2), got {}", self.contact_angle_rad),
        )?;
        for (name, f) in [
            ("inner_groove_curvature", self.inner_groove_curvature),
            ("outer_groove_curvature", self.outer_groove_curvature),
        ] {
            need(
                f.is_finite() && f > 0.5 && f < 1.0,
                name,
                format!("groove radius / ball diameter must be in (0.5, 1), got {f}"),
            )?;
        }
        need(
            self.radial_clearance_m.is_finite()
                && self.radial_clearance_m >= 0.0
                && self.radial_clearance_m < d,
            "radial_clearance_m",
            format!(
                "must be >= 0 and below the ball diameter, got {}",
                self.radial_clearance_m
            ),
        )?;
        let m = self.material;
        need(
            m.youngs_modulus_pa.is_finite() && m.youngs_modulus_pa > 0.0,
            "youngs_modulus_pa",
            format!("must be finite and > 0, got {}", m.youngs_modulus_pa),
        )?;
        need(
            m.poisson_ratio.is_finite() && (0.0..0.5).contains(&m.poisson_ratio),
            "poisson_ratio",
            format!("must be in [0, 0.5), got {}", m.poisson_ratio),
        )?;
        need(
            self.ball_density_kg_m3.is_finite() && self.ball_density_kg_m3 > 0.0,
            "ball_density_kg_m3",
            format!("must be finite and > 0, got {}", self.ball_density_kg_m3),
        )
    }

    /// γ = d cos α / d_m.
    pub fn gamma(&self) -> f64 {
        self.ball_diameter_m * self.contact_angle_rad.cos() / self.pitch_diameter_m
    }

    /// E′ = E/(1 − ν²), Pa (equal materials).
    pub fn effective_modulus_pa(&self) -> f64 {
        self.material.youngs_modulus_pa / (1.0 - self.material.poisson_ratio.powi(2))
    }

    /// The ball–inner-raceway contact (curvatures in the module docs).
    ///
    /// # Errors
    /// As [`HertzContact::from_curvatures`] (cannot fail for a validated bearing).
    pub fn inner_contact(&self) -> Result<HertzContact> {
        let d = self.ball_diameter_m;
        HertzContact::from_curvatures(
            2.0 / d / (1.0 - self.gamma()),
            (2.0 - 1.0 / self.inner_groove_curvature) / d,
            self.effective_modulus_pa(),
        )
    }

    /// The ball–outer-raceway contact.
    ///
    /// # Errors
    /// As [`HertzContact::from_curvatures`] (cannot fail for a validated bearing).
    pub fn outer_contact(&self) -> Result<HertzContact> {
        let d = self.ball_diameter_m;
        HertzContact::from_curvatures(
            2.0 / d / (1.0 + self.gamma()),
            (2.0 - 1.0 / self.outer_groove_curvature) / d,
            self.effective_modulus_pa(),
        )
    }

    /// The ball's series stiffness constant K_n (N/m^1.5) of `Q = K_n δ^{3/2}`, δ the total
    /// (inner + outer) approach, for equal loads on both contacts (oracles.md D3):
    ///
    /// ```text
    /// K_n = [K_i^{−2/3} + K_o^{−2/3}]^{−3/2}
    /// ```
    ///
    /// # Errors
    /// As [`BallBearing::inner_contact`].
    ///
    /// ```
    /// use gearscope::sim::bearing::BallBearing;
    /// use gearscope::sim::stiffness::Material;
    /// // oracles.md D3: D_w = 11.1 mm, D_pw = 43.5 mm, f_i = 0.52, f_o = 0.53, E = 206 GPa
    /// let mut b = BallBearing::new(9, 0.0111, 0.0435, 0.0).unwrap();
    /// b.outer_groove_curvature = 0.53;
    /// b.material = Material { youngs_modulus_pa: 206e9, poisson_ratio: 0.3 };
    /// let k = b.contact_stiffness().unwrap();
    /// assert!((k / 1.016e10 - 1.0).abs() < 0.01);
    /// ```
    pub fn contact_stiffness(&self) -> Result<f64> {
        Ok(series_stiffness(
            self.inner_contact()?.k,
            self.outer_contact()?.k,
        ))
    }

    /// Ball mass m_b = ρ_b π d³/6, kg.
    pub fn ball_mass_kg(&self) -> f64 {
        self.ball_density_kg_m3 * std::f64::consts::PI / 6.0 * self.ball_diameter_m.powi(3)
    }

    /// Cage (ball-orbit) frequency for inner-ring frequency `shaft_hz` (oracles.md D1):
    ///
    /// ```text
    /// FTF = f_r/2 · (1 − γ),  ω_c = 2π·FTF  (xiao2020 eq. 7: ω_c = π(1 − (D_b/D_p) cos β) n_s/60)
    /// ```
    pub fn cage_hz(&self, shaft_hz: f64) -> f64 {
        shaft_hz.abs() / 2.0 * (1.0 - self.gamma())
    }

    /// Ball-pass frequency of the outer race Z·FTF, Hz: the rate at which the radial
    /// stiffness varies (oracles.md D2, f_vc = BPFO).
    pub fn ball_pass_hz(&self, shaft_hz: f64) -> f64 {
        self.balls as f64 * self.cage_hz(shaft_hz)
    }
}
