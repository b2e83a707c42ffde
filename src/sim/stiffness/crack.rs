//! Root crack on one tooth (oracle C3: Wu, Zuo & Parey 2008; Chen & Shao 2011).
//!
//! A straight crack starts at the root of the loaded flank with depth `q` and angle `υ`
//! to the tooth centreline's normal. It reduces the effective half-thickness at the root:
//!
//! ```text
//! h_q = h_r − q sin υ           (h_r = r_b sin α2 for the involute tooth from the base circle;
//!                                h_r = rack half-thickness at the root circle for a ring tooth)
//! section thickness  = h_x + h_q   where h_x > h_q   (Wu et al. assumption)
//!                    = 2 h_x       elsewhere
//! ```
//!
//! Only the bending and shear compliances use the cracked section; Hertz, axial compression
//! and the fillet foundation stay healthy (C3, following Shen 2023 as stated in the
//! Cononln planetary-gearbox-dynamic-model notes).

use crate::{Error, Result};

/// A root crack: depth and angle.
///
/// | field | unit | range |
/// |---|---|---|
/// | `depth_m` | m | q ≥ 0, q sin υ < h_r |
/// | `angle_rad` | rad | 0 < υ < π/2 |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootCrack {
    /// Crack depth q, m.
    pub depth_m: f64,
    /// Crack angle υ, rad.
    pub angle_rad: f64,
}

impl RootCrack {
    /// Radial penetration `q sin υ`, m.
    pub fn penetration(&self) -> f64 {
        self.depth_m * self.angle_rad.sin()
    }

    /// Effective root half-thickness `h_q = h_r − q sin υ`, m, after checking that the crack
    /// stays on the loaded side of the centreline.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`crack depth`) if q < 0 or not finite, (`crack angle`) if
    /// υ ∉ (0, π/2), or (`crack depth`) if `q sin υ ≥ h_r` (crack past the centreline: out of
    /// this model's validity).
    pub fn effective_root_half_thickness(&self, h_r: f64) -> Result<f64> {
        if !(self.depth_m.is_finite() && self.depth_m >= 0.0) {
            return Err(Error::invalid(
                "crack depth",
                format!("must be ≥ 0 m, got {}", self.depth_m),
            ));
        }
        if !(self.angle_rad.is_finite()
            && self.angle_rad > 0.0
            && self.angle_rad < 0.5 * std::f64::consts::PI)
        {
            return Err(Error::invalid(
                "crack angle",
                format!(
                    "must be in (0°, 90°), got {:.3}°",
                    self.angle_rad.to_degrees()
                ),
            ));
        }
        let p = self.penetration();
        if p >= h_r {
            return Err(Error::invalid(
                "crack depth",
                format!(
                    "q sin υ = {:.4} mm reaches the tooth centreline (h_r = {:.4} mm): a crack \
                     past the centreline is outside the model",
                    p * 1e3,
                    h_r * 1e3
                ),
            ));
        }
        Ok(h_r - p)
    }
}

/// Bending/shear section thickness of a cracked tooth at half-thickness `h` (m):
/// `h + h_q` where `h > h_q`, else `2h`.
pub fn cracked_thickness(h: f64, h_q: f64) -> f64 {
    if h > h_q {
        h + h_q
    } else {
        2.0 * h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits() {
        let c = RootCrack {
            depth_m: 1e-3,
            angle_rad: 30f64.to_radians(),
        };
        assert!((c.effective_root_half_thickness(2e-3).unwrap() - 1.5e-3).abs() < 1e-15);
        let e = c
            .effective_root_half_thickness(0.4e-3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("crack depth") && e.contains("centreline"), "{e}");
        let z = RootCrack {
            depth_m: 0.0,
            angle_rad: 1.0,
        };
        assert_eq!(z.effective_root_half_thickness(2e-3).unwrap(), 2e-3);
        assert_eq!(cracked_thickness(1.0, 2.0), 2.0);
        assert_eq!(cracked_thickness(2.0, 2.0), 4.0);
        assert_eq!(cracked_thickness(3.0, 2.0), 5.0);
    }
}
