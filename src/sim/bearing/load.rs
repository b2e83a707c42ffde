//! Static load distribution of a radial ball bearing, with ball weight and centrifugal force.
//!
//! The inner ring (on the shaft) carries the radial load F_r along the load line x (angle
//! θ = 0); the outer ring is fixed. Ball j sits at θ_j = 2π j/Z + θ_cage (one ball on the load
//! line for θ_cage = 0). For an inner-ring displacement (x, y) its total elastic approach is
//!
//! ```text
//! u_j = (x cos θ_j + y sin θ_j)·cos α − P_d/2                 (P_d: radial internal clearance)
//! ```
//!
//! **Ball equilibrium (xiao2020 eq. 7, our reading).** The paper's extraction reads
//! `Qo Q minus mg sinφk + mRpω2c`, i.e. `Q_o = Q − m g sin φ_k + m R_p ω_c²`: the outer-race
//! load Q_o is the inner-race load Q plus the ball's net outward body force, with gravity along
//! −y (the paper measures φ_k from x) and ω_c the cage angular speed (D1). We write the body
//! force for gravity in any direction θ_g from the load line, projected on the contact normal:
//!
//! ```text
//! F_b,j = cos α·(m_b R_p ω_c² + m_b g cos(θ_j − θ_g)),   R_p = d_m/2,  ω_c = 2π·FTF
//! Q_o,j = Q_i,j + F_b,j                                 (both contacts closed)
//! u_j   = (Q_i,j/K_i)^{2/3} + (Q_o,j/K_o)^{2/3}          (xiao2020 eq. 8, Q = K δ^{3/2}, per contact)
//! ```
//!
//! (θ_g = −π/2 recovers the paper's −m g sin φ_k when x is its horizontal axis.) While u_j is
//! below the approach u_{0,j} that the body force alone produces, the ball touches one race
//! only: Q_i,j = max(0, −F_b,j) (a ball resting on the inner ring by its weight), Q_o,j =
//! max(0, F_b,j) (a ball flung onto the outer race). Without body forces this is Stribeck's
//! `Q_j = K_n [u_j]₊^{3/2}` with the series constant K_n of D3.
//!
//! **Ring equilibrium (eq. 9).** `Σ_j Q_i,j cos α (cos θ_j, sin θ_j) = (F_r, 0)`, solved for
//! (x, y): first x with y = 0 by a bracketed Newton iteration (the x-force is
//! non-decreasing in x, so bisection backs up every step), then a damped Newton iteration in (x, y) whose Jacobian is the stiffness matrix below. For a cage
//! angle symmetric about the load line y = 0 exactly; otherwise the small transverse shift is
//! part of the solution.
//!
//! **Stiffness (eq. 10).** With the tangent stiffness of ball j's two contacts in series
//! (exact derivative of the per-ball relation above)
//!
//! ```text
//! k_j = [1/(1.5 K_i δ_i^{1/2}) + 1/(1.5 K_o δ_o^{1/2})]^{−1}      (0 for a ball touching one race)
//! K   = Σ_j k_j cos²α [cos²θ_j, cosθ_j sinθ_j; cosθ_j sinθ_j, sin²θ_j]
//! ```
//!
//! and the radial stiffness along the load line is k_r = K_xx = dF_x/dx (the paper's
//! k_b = Σ K_k cos² φ_k). Power-law check (D4): with zero clearance and no body forces
//! k_r = 1.5 F_r/δ_r.
//!
//! Sign of the centrifugal effect (documented, tested): at a fixed F_r the centrifugal force
//! pre-loads every outer contact (Q_o − Q_i = m_b R_p ω_c² for α = 0, g = 0), which opens the
//! inner contacts at the edge of the load zone (an effective clearance u₀ = (F_c/K_o)^{2/3}):
//! the load zone narrows and Q_max rises, while the pre-loaded outer contacts are stiffer; for
//! the xiao2020 bearing the net effect is a *rise* of k_r with speed at a fixed load.

use super::BallBearing;
use crate::{Error, Result};

/// Operating conditions for the load distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadCase {
    /// Radial load F_r on the inner ring along the load line (θ = 0), N, > 0.
    pub radial_load_n: f64,
    /// Inner-ring (shaft) frequency, Hz; 0 = static (no centrifugal force). Sign ignored.
    pub shaft_hz: f64,
    /// Gravitational acceleration acting on the balls, m/s²; 0 = no ball weight.
    pub gravity_m_s2: f64,
    /// Direction of gravity measured from the load line, rad (0: the load is the weight of
    /// the shaft, pointing the same way as gravity).
    pub gravity_angle_rad: f64,
}

impl LoadCase {
    /// A static radial load without body forces (Stribeck's case, oracle D4).
    ///
    /// ```
    /// let l = gearscope::sim::bearing::LoadCase::radial(2000.0);
    /// assert_eq!((l.shaft_hz, l.gravity_m_s2), (0.0, 0.0));
    /// ```
    pub fn radial(radial_load_n: f64) -> LoadCase {
        LoadCase {
            radial_load_n,
            shaft_hz: 0.0,
            gravity_m_s2: 0.0,
            gravity_angle_rad: 0.0,
        }
    }

    /// The same load at inner-ring frequency `shaft_hz` (Hz): adds the centrifugal force.
    pub fn with_speed(mut self, shaft_hz: f64) -> LoadCase {
        self.shaft_hz = shaft_hz;
        self
    }

    /// The same load with ball weight: gravity `g` (m/s²) in direction `angle_rad` from the
    /// load line (0 = along it).
    pub fn with_gravity(mut self, g: f64, angle_rad: f64) -> LoadCase {
        self.gravity_m_s2 = g;
        self.gravity_angle_rad = angle_rad;
        self
    }

    /// Checks the fields.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `radial_load_n` (must be finite and > 0: an unloaded
    /// Hertz bearing has zero stiffness), `shaft_hz`, `gravity_m_s2` (finite, ≥ 0) or
    /// `gravity_angle_rad` (finite).
    pub fn validate(&self) -> Result<()> {
        if !(self.radial_load_n.is_finite() && self.radial_load_n > 0.0) {
            return Err(Error::invalid(
                "radial_load_n",
                format!(
                    "must be finite and > 0 (an unloaded Hertz contact has zero stiffness), got {}",
                    self.radial_load_n
                ),
            ));
        }
        if !self.shaft_hz.is_finite() {
            return Err(Error::invalid(
                "shaft_hz",
                format!("must be finite, got {}", self.shaft_hz),
            ));
        }
        if !(self.gravity_m_s2.is_finite() && self.gravity_m_s2 >= 0.0) {
            return Err(Error::invalid(
                "gravity_m_s2",
                format!("must be finite and >= 0, got {}", self.gravity_m_s2),
            ));
        }
        if !self.gravity_angle_rad.is_finite() {
            return Err(Error::invalid(
                "gravity_angle_rad",
                format!("must be finite, got {}", self.gravity_angle_rad),
            ));
        }
        Ok(())
    }
}

/// The solved static state of the bearing at one cage angle.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadDistribution {
    /// Cage angle θ_cage, rad.
    pub cage_angle_rad: f64,
    /// Inner-ring displacement (x along the load line, y across it), m.
    pub displacement_m: [f64; 2],
    /// Ball angles θ_j from the load line, rad.
    pub ball_angles_rad: Vec<f64>,
    /// Total elastic approach u_j (negative: gap), m.
    pub approach_m: Vec<f64>,
    /// Net outward body force on the contact normal F_b,j, N.
    pub body_force_n: Vec<f64>,
    /// Inner-race contact loads Q_i,j, N.
    pub inner_load_n: Vec<f64>,
    /// Outer-race contact loads Q_o,j, N.
    pub outer_load_n: Vec<f64>,
    /// Tangent stiffness of each ball's two contacts in series, dQ_i/du, N/m.
    pub ball_stiffness_n_per_m: Vec<f64>,
    /// Stiffness matrix [[K_xx, K_xy], [K_yx, K_yy]] = ∂F/∂(x, y), N/m.
    pub stiffness_n_per_m: [[f64; 2]; 2],
    /// Remaining force imbalance (x, y) at the solution, N.
    pub residual_n: [f64; 2],
    /// The load that was applied, N.
    pub radial_load_n: f64,
}

impl LoadDistribution {
    /// Largest inner-race ball load, N.
    pub fn q_max(&self) -> f64 {
        self.inner_load_n.iter().copied().fold(0.0, f64::max)
    }

    /// Radial stiffness along the load line k_r = K_xx, N/m.
    pub fn radial_stiffness(&self) -> f64 {
        self.stiffness_n_per_m[0][0]
    }

    /// The power-law secant form 1.5·F_r/δ_r (oracle D4), N/m; equals
    /// [`LoadDistribution::radial_stiffness`] only for zero clearance without body forces.
    pub fn power_law_stiffness(&self) -> f64 {
        1.5 * self.radial_load_n / self.displacement_m[0]
    }

    /// Number of balls in contact with both races (carrying load between the rings).
    pub fn loaded_balls(&self) -> usize {
        self.ball_stiffness_n_per_m
            .iter()
            .filter(|&&k| k > 0.0)
            .count()
    }
}

/// Per-bearing constants of the solver.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Model {
    pub(crate) k_i: f64,
    pub(crate) k_o: f64,
    pub(crate) k_n: f64,
    cos_alpha: f64,
    half_clearance: f64,
    ball_mass: f64,
    pitch_radius: f64,
    balls: usize,
    gamma: f64,
}

impl Model {
    pub(crate) fn new(b: &BallBearing) -> Result<Model> {
        b.validate()?;
        let k_i = b.inner_contact()?.k;
        let k_o = b.outer_contact()?.k;
        Ok(Model {
            k_i,
            k_o,
            k_n: super::hertz::series_stiffness(k_i, k_o),
            cos_alpha: b.contact_angle_rad.cos(),
            half_clearance: 0.5 * b.radial_clearance_m,
            ball_mass: b.ball_mass_kg(),
            pitch_radius: 0.5 * b.pitch_diameter_m,
            balls: b.balls,
            gamma: b.gamma(),
        })
    }

    /// (Q_i, Q_o, dQ_i/du) of one ball for approach `u` and body force `fb`.
    fn ball(&self, u: f64, fb: f64) -> (f64, f64, f64) {
        let (ki, ko) = (self.k_i, self.k_o);
        if fb == 0.0 {
            if u <= 0.0 {
                return (0.0, 0.0, 0.0);
            }
            let q = self.k_n * u.powf(1.5);
            return (q, q, 1.5 * self.k_n * u.sqrt());
        }
        let u0 = ((-fb).max(0.0) / ki).powf(2.0 / 3.0) + (fb.max(0.0) / ko).powf(2.0 / 3.0);
        if u <= u0 {
            return ((-fb).max(0.0), fb.max(0.0), 0.0);
        }
        // g(s) = K_i s^1.5 + F_b − K_o (u − s)^1.5, s = inner approach ∈ (0, u), increasing.
        let g = |s: f64| ki * s.powf(1.5) + fb - ko * (u - s).powf(1.5);
        let (mut lo, mut hi) = (0.0_f64, u);
        let wi = ki.powf(-2.0 / 3.0);
        let mut s = u * wi / (wi + ko.powf(-2.0 / 3.0));
        for _ in 0..100 {
            let gs = g(s);
            let dg = 1.5 * (ki * s.sqrt() + ko * (u - s).sqrt());
            let newton = gs / dg;
            if gs == 0.0 || newton.abs() <= 1e-15 * u {
                break; // converged (a smaller Newton step is below rounding)
            }
            if gs < 0.0 {
                lo = s;
            } else {
                hi = s;
            }
            let next = s - newton;
            s = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-15 * u {
                break;
            }
        }
        let (a, b) = (1.5 * ki * s.sqrt(), 1.5 * ko * (u - s).sqrt());
        let qi = ki * s.powf(1.5);
        let k = if a > 0.0 && b > 0.0 {
            a * b / (a + b)
        } else {
            0.0
        };
        (qi, (qi + fb).max(0.0), k)
    }

    fn body_forces(&self, load: &LoadCase, angles: &[f64]) -> Vec<f64> {
        let wc = 2.0 * std::f64::consts::PI * load.shaft_hz.abs() / 2.0 * (1.0 - self.gamma);
        let fc = self.ball_mass * self.pitch_radius * wc * wc;
        angles
            .iter()
            .map(|&t| {
                self.cos_alpha
                    * (fc + self.ball_mass * load.gravity_m_s2 * (t - load.gravity_angle_rad).cos())
            })
            .collect()
    }

    /// Net force Σ Q_i cos α e_r − (F_r, 0) and stiffness matrix at (x, y).
    fn residual(
        &self,
        angles: &[f64],
        fb: &[f64],
        fr: f64,
        x: f64,
        y: f64,
    ) -> ([f64; 2], [[f64; 2]; 2]) {
        let mut r = [-fr, 0.0];
        let mut k = [[0.0; 2]; 2];
        let ca = self.cos_alpha;
        for (&t, &b) in angles.iter().zip(fb) {
            let (s, c) = t.sin_cos();
            let u = (x * c + y * s) * ca - self.half_clearance;
            let (q, _, kj) = self.ball(u, b);
            r[0] += q * ca * c;
            r[1] += q * ca * s;
            let kk = kj * ca * ca;
            k[0][0] += kk * c * c;
            k[0][1] += kk * c * s;
            k[1][1] += kk * s * s;
        }
        k[1][0] = k[0][1];
        (r, k)
    }

    pub(crate) fn solve(&self, load: &LoadCase, cage_angle: f64) -> Result<LoadDistribution> {
        load.validate()?;
        if !cage_angle.is_finite() {
            return Err(Error::invalid(
                "cage_angle_rad",
                format!("must be finite, got {cage_angle}"),
            ));
        }
        let z = self.balls;
        let angles: Vec<f64> = (0..z)
            .map(|j| 2.0 * std::f64::consts::PI * j as f64 / z as f64 + cage_angle)
            .collect();
        let fb = self.body_forces(load, &angles);
        let fr = load.radial_load_n;
        let fx = |x: f64| self.residual(&angles, &fb, fr, x, 0.0).0[0];
        let numerical = |reason: String| Error::Numerical {
            what: "bearing load distribution".into(),
            reason,
        };
        // Bracket and bisect the x-equilibrium with y = 0.
        let scale =
            self.half_clearance / self.cos_alpha + (fr / self.k_n).powf(2.0 / 3.0) / self.cos_alpha;
        let mut hi = scale;
        let mut n = 0;
        while fx(hi) < 0.0 {
            hi *= 2.0;
            n += 1;
            if n > 200 {
                return Err(numerical("no displacement carries the load".into()));
            }
        }
        let mut lo = 0.0;
        let mut step = scale;
        while fx(lo) > 0.0 {
            lo -= step;
            step *= 2.0;
            n += 1;
            if n > 400 {
                return Err(numerical("cannot bracket the equilibrium".into()));
            }
        }
        // safeguarded Newton on the bracket (slope K_xx; bisection when a step leaves it)
        let mut x = 0.5 * (lo + hi);
        for _ in 0..200 {
            let (r, k) = self.residual(&angles, &fb, fr, x, 0.0);
            if r[0] < 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let next = if k[0][0] > 0.0 {
                x - r[0] / k[0][0]
            } else {
                f64::NAN
            };
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            let step = (next - x).abs();
            x = next;
            if r[0] == 0.0 || step <= 1e-13 * x.abs().max(scale) || hi - lo <= 1e-13 * scale {
                break;
            }
        }
        let mut y = 0.0;
        // Damped Newton in (x, y).
        let (mut r, mut k) = self.residual(&angles, &fb, fr, x, y);
        let tol = 1e-11 * fr;
        let norm = |r: [f64; 2]| r[0].hypot(r[1]);
        for _ in 0..100 {
            if norm(r) <= tol {
                break;
            }
            let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
            let tr = k[0][0] + k[1][1];
            let (dx, dy) = if tr > 0.0 && det > 1e-12 * tr * tr {
                (
                    -(k[1][1] * r[0] - k[0][1] * r[1]) / det,
                    -(k[0][0] * r[1] - k[1][0] * r[0]) / det,
                )
            } else if k[0][0] > 0.0 {
                (-r[0] / k[0][0], 0.0)
            } else {
                break;
            };
            let mut t = 1.0;
            let mut improved = false;
            for _ in 0..12 {
                let (r2, k2) = self.residual(&angles, &fb, fr, x + t * dx, y + t * dy);
                if norm(r2) < norm(r) {
                    x += t * dx;
                    y += t * dy;
                    r = r2;
                    k = k2;
                    improved = true;
                    break;
                }
                t *= 0.5;
            }
            if !improved {
                break;
            }
        }
        let converged = r[0].abs() <= 1e-8 * fr;
        if !converged || !x.is_finite() || !y.is_finite() {
            return Err(numerical(format!(
                "equilibrium not reached: force residual ({:.3e}, {:.3e}) N for F_r = {fr} N",
                r[0], r[1]
            )));
        }
        let ca = self.cos_alpha;
        let mut approach = Vec::with_capacity(z);
        let mut qi = Vec::with_capacity(z);
        let mut qo = Vec::with_capacity(z);
        let mut kb = Vec::with_capacity(z);
        for (&t, &b) in angles.iter().zip(&fb) {
            let (s, c) = t.sin_cos();
            let u = (x * c + y * s) * ca - self.half_clearance;
            let (q1, q2, kj) = self.ball(u, b);
            approach.push(u);
            qi.push(q1);
            qo.push(q2);
            kb.push(kj);
        }
        Ok(LoadDistribution {
            cage_angle_rad: cage_angle,
            displacement_m: [x, y],
            ball_angles_rad: angles,
            approach_m: approach,
            body_force_n: fb,
            inner_load_n: qi,
            outer_load_n: qo,
            ball_stiffness_n_per_m: kb,
            stiffness_n_per_m: k,
            residual_n: r,
            radial_load_n: fr,
        })
    }
}

/// Solves the static load distribution of `bearing` under `load` at cage angle `cage_angle_rad`
/// (module docs for the model and the solver).
///
/// # Errors
/// [`Error::InvalidParameter`] from [`BallBearing::validate`], [`LoadCase::validate`] or a
/// non-finite `cage_angle_rad`; [`Error::Numerical`] if the equilibrium cannot be reached.
///
/// ```
/// use gearscope::sim::bearing::{load_distribution, BallBearing, LoadCase};
/// let b = BallBearing::new(9, 0.012, 0.060, 0.0).unwrap();
/// let d = load_distribution(&b, &LoadCase::radial(2000.0), 0.0).unwrap();
/// // Stribeck, one ball on the load line (oracle D4): Q_max·Z/F_r = 4.3852 for Z = 9
/// assert!((d.q_max() * 9.0 / 2000.0 - 4.3852).abs() < 1e-3);
/// assert!((d.radial_stiffness() / d.power_law_stiffness() - 1.0).abs() < 1e-9);
/// ```
pub fn load_distribution(
    bearing: &BallBearing,
    load: &LoadCase,
    cage_angle_rad: f64,
) -> Result<LoadDistribution> {
    Model::new(bearing)?.solve(load, cage_angle_rad)
}
