//! Distributed flank wear (oracle C5: Archard; Flodin & Andersson 1997).
//!
//! Archard's law gives a wear increment ∝ p·s with s the sliding distance. The sliding
//! velocity is proportional to the distance of the contact point from the pitch point along
//! the line of action, so the profile used here is Archard-shaped in the sliding distance
//! (the Hertz pressure variation along the profile is neglected):
//!
//! ```text
//! h_w(ρ) = D · |ρ − ρ_P| / max(|ρ_min − ρ_P|, |ρ_max − ρ_P|)   for ρ_min ≤ ρ ≤ ρ_max
//!        = 0                                                  outside the active profile
//! ρ      = roll distance of the profile point on this gear (m from its base tangent point)
//! ρ_P    = r_b tan α_w (operating pitch point), [ρ_min, ρ_max] = active profile
//! D      = the user's wear depth (maximum depth, m; seed range 0.1–0.3 mm, DIGEST §2)
//! ```
//!
//! The depth vanishes at the pitch point and grows linearly towards tip and root. In the
//! potential-energy integrals the worn (loaded) flank loses `h_w` of section thickness:
//! thickness `2h_x → 2h_x − h_w(x)` (the oracle's `h_x → h_x − h_w` on the worn side; the
//! normal depth is used as the transverse loss and the centroid shift is neglected). The
//! no-load separation of a pair is `h_w1 + h_w2` along the line of action, and the backlash
//! grows by `Δj_n = h_w1 + h_w2`, `Δj_t = (h_w1 + h_w2)/cos α_wt` (C5).

use super::geometry::{GearKind, GearPair, Side};
use crate::{Error, Result};

/// Archard-shaped wear depth along one gear's flank (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearProfile {
    /// Maximum wear depth D, m.
    pub depth_m: f64,
    /// Pitch-point roll distance ρ_P, m.
    pub pitch_roll_m: f64,
    /// Lower end of the active profile ρ_min, m.
    pub roll_min_m: f64,
    /// Upper end of the active profile ρ_max, m.
    pub roll_max_m: f64,
}

impl WearProfile {
    /// The profile of gear `side` of `pair` with maximum depth `depth_m` (m).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] (`wear depth`) if the depth is negative, not finite or
    /// larger than a module (an implausible "wear" that would remove the tooth).
    pub fn archard(pair: &GearPair, side: Side, depth_m: f64) -> Result<WearProfile> {
        let m = pair.gear1.module_m;
        if !(depth_m.is_finite() && depth_m >= 0.0 && depth_m < m) {
            return Err(Error::invalid(
                "wear depth",
                format!(
                    "must be in [0, m = {} mm), got {} mm",
                    m * 1e3,
                    depth_m * 1e3
                ),
            ));
        }
        let l = pair.line_of_action();
        let t = l.tangent_length;
        let (lo, hi, p) = match (side, pair.gear2.kind) {
            (Side::Gear1, _) => (l.start, l.end, l.pitch_point),
            (Side::Gear2, GearKind::External) => (t - l.end, t - l.start, t - l.pitch_point),
            (Side::Gear2, GearKind::Internal) => (l.start + t, l.end + t, l.pitch_point + t),
        };
        Ok(WearProfile {
            depth_m,
            pitch_roll_m: p,
            roll_min_m: lo,
            roll_max_m: hi,
        })
    }

    /// Wear depth h_w at roll distance `roll_m` on this gear's flank, m.
    pub fn depth_at(&self, roll_m: f64) -> f64 {
        if roll_m < self.roll_min_m - 1e-12 || roll_m > self.roll_max_m + 1e-12 {
            return 0.0;
        }
        let span = (self.roll_min_m - self.pitch_roll_m)
            .abs()
            .max((self.roll_max_m - self.pitch_roll_m).abs());
        if span == 0.0 {
            return 0.0;
        }
        self.depth_m * (roll_m - self.pitch_roll_m).abs() / span
    }

    /// Roll distances where the profile has a kink or jump (pitch point, active-profile ends).
    pub(crate) fn breakpoints(&self) -> [f64; 3] {
        [self.pitch_roll_m, self.roll_min_m, self.roll_max_m]
    }
}

/// Transverse (circumferential) backlash increase from flank wear, m (oracle C5):
///
/// ```text
/// Δj_t = (h_w1 + h_w2) / cos α_wt
/// ```
///
/// `h_w1`, `h_w2` are the normal wear depths (m) of the two flanks in contact and `alpha_wt`
/// the working transverse pressure angle (rad).
pub fn backlash_increase(h_w1: f64, h_w2: f64, alpha_wt: f64) -> f64 {
    (h_w1 + h_w2) / alpha_wt.cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::stiffness::geometry::Gear;

    #[test]
    fn vanishes_at_pitch_point_and_peaks_at_an_end() {
        let a = 20f64.to_radians();
        let p = GearPair::new(
            Gear::external("p", 19, 3.2e-3, a),
            Gear::external("g", 48, 3.2e-3, a),
            0.016,
        )
        .unwrap();
        for side in [Side::Gear1, Side::Gear2] {
            let w = WearProfile::archard(&p, side, 0.2e-3).unwrap();
            assert_eq!(w.depth_at(w.pitch_roll_m), 0.0);
            let m = w.depth_at(w.roll_min_m).max(w.depth_at(w.roll_max_m));
            assert!((m - 0.2e-3).abs() < 1e-15);
            assert_eq!(w.depth_at(w.roll_min_m - 1e-4), 0.0);
        }
        assert!((backlash_increase(1e-4, 1e-4, 0.0) - 2e-4).abs() < 1e-18);
        assert!(WearProfile::archard(&p, Side::Gear1, -1e-4).is_err());
    }
}
