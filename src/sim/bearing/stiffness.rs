//! Time-varying radial stiffness of a ball bearing as the cage turns (oracle D2).
//!
//! The load distribution of [`super::load`] is solved at `n` cage angles over one ball-pass
//! period 2π/Z, θ_cage,i = (2π/Z)·i/n; rotating the cage by 2π/Z only relabels the balls, so
//! the table is exactly periodic and a trace over one cage revolution shows Z identical
//! periods. In time, with the inner ring at f_r and the outer ring fixed,
//!
//! ```text
//! θ_cage(t) = 2π·FTF·t,   FTF = f_r/2·(1 − d cos α/d_m)
//! f_vc = Z·FTF = BPFO       (Sunnersjö 1978: the varying-compliance frequency)
//! ```
//!
//! Between table points the stiffness is interpolated linearly (the exact curve has kinks
//! where balls enter and leave the load zone, so a smooth interpolant would not be more
//! accurate). Axes: x along the load line, y across it.

use super::load::{LoadCase, Model};
use super::BallBearing;
use crate::{Error, Result};
use std::f64::consts::PI;

/// The stiffness of one bearing under one load case over one ball-pass period.
#[derive(Debug, Clone, PartialEq)]
pub struct BearingStiffness {
    /// Number of balls Z.
    pub balls: usize,
    /// Ball-pass period of the cage angle 2π/Z, rad.
    pub period_rad: f64,
    /// FTF/f_r = (1 − γ)/2: cage turns per shaft turn.
    pub cage_ratio: f64,
    /// Cage angles of the table, rad, in [0, 2π/Z).
    pub cage_angles_rad: Vec<f64>,
    /// Radial stiffness along the load line k_r = K_xx, N/m.
    pub k_xx: Vec<f64>,
    /// Cross stiffness K_xy = K_yx, N/m.
    pub k_xy: Vec<f64>,
    /// Transverse stiffness K_yy, N/m.
    pub k_yy: Vec<f64>,
    /// Load-line displacement δ_r of the inner ring, m.
    pub deflection_m: Vec<f64>,
    /// Largest ball load at each cage angle, N.
    pub q_max_n: Vec<f64>,
    /// Mean of `k_xx`, N/m.
    pub mean: f64,
    /// Minimum of `k_xx`, N/m.
    pub min: f64,
    /// Maximum of `k_xx`, N/m.
    pub max: f64,
    /// The load case.
    pub load: LoadCase,
}

fn interp(table: &[f64], period: f64, theta: f64) -> f64 {
    let n = table.len();
    let p = (theta / period).rem_euclid(1.0) * n as f64;
    let i = (p.floor() as usize).min(n - 1);
    let f = p - i as f64;
    table[i] * (1.0 - f) + table[(i + 1) % n] * f
}

impl BearingStiffness {
    /// Radial stiffness k_r at cage angle `theta_rad` (any real; periodic in 2π/Z), N/m.
    ///
    /// ```
    /// use gearscope::sim::bearing::{bearing_stiffness, BallBearing, LoadCase};
    /// let b = BallBearing::new(9, 0.012, 0.060, 0.0).unwrap();
    /// let s = bearing_stiffness(&b, &LoadCase::radial(2000.0), 64).unwrap();
    /// let p = 2.0 * std::f64::consts::PI / 9.0;
    /// assert!((s.k_at_cage_angle(0.3) - s.k_at_cage_angle(0.3 + 5.0 * p)).abs() < 1e-6 * s.mean);
    /// ```
    pub fn k_at_cage_angle(&self, theta_rad: f64) -> f64 {
        interp(&self.k_xx, self.period_rad, theta_rad)
    }

    /// The 2×2 stiffness matrix [[K_xx, K_xy], [K_xy, K_yy]] at cage angle `theta_rad`, N/m.
    pub fn matrix_at_cage_angle(&self, theta_rad: f64) -> [[f64; 2]; 2] {
        let xy = interp(&self.k_xy, self.period_rad, theta_rad);
        [
            [interp(&self.k_xx, self.period_rad, theta_rad), xy],
            [xy, interp(&self.k_yy, self.period_rad, theta_rad)],
        ]
    }

    /// Cage angle at time `t` s for inner-ring frequency `shaft_hz` (cage at 0 for t = 0):
    /// `2π·FTF·t`, rad.
    pub fn cage_angle_at_time(&self, t: f64, shaft_hz: f64) -> f64 {
        2.0 * PI * self.cage_ratio * shaft_hz.abs() * t
    }

    /// Radial stiffness at time `t` s for inner-ring frequency `shaft_hz` Hz, N/m. (The table
    /// holds the centrifugal force of `load.shaft_hz`; `shaft_hz` here only sets the timing.)
    ///
    /// ```
    /// use gearscope::sim::bearing::{bearing_stiffness, BallBearing, LoadCase};
    /// let b = BallBearing::new(9, 0.012, 0.060, 0.0).unwrap();
    /// let s = bearing_stiffness(&b, &LoadCase::radial(2000.0), 64).unwrap();
    /// let f_vc = s.variation_hz(25.0); // = BPFO
    /// let (k0, k1) = (s.k_at_time(0.0123, 25.0), s.k_at_time(0.0123 + 1.0 / f_vc, 25.0));
    /// assert!((k0 - k1).abs() < 1e-6 * s.mean);
    /// ```
    pub fn k_at_time(&self, t: f64, shaft_hz: f64) -> f64 {
        self.k_at_cage_angle(self.cage_angle_at_time(t, shaft_hz))
    }

    /// Frequency of the stiffness variation f_vc = Z·FTF = BPFO for inner-ring frequency
    /// `shaft_hz`, Hz (oracle D2).
    pub fn variation_hz(&self, shaft_hz: f64) -> f64 {
        self.balls as f64 * self.cage_ratio * shaft_hz.abs()
    }

    /// Peak-to-peak variation of k_r relative to its mean, (max − min)/mean.
    pub fn relative_variation(&self) -> f64 {
        (self.max - self.min) / self.mean
    }
}

/// Radial stiffness of `bearing` under `load` at `samples` cage angles over one ball-pass
/// period (module docs).
///
/// # Errors
/// [`Error::InvalidParameter`] (`samples`) if `samples < 2` or the six curves together would
/// hold more than [`crate::error::MAX_ELEMENTS`] values; otherwise as
/// [`super::load_distribution`].
///
/// ```
/// use gearscope::sim::bearing::{bearing_stiffness, BallBearing, LoadCase};
/// let b = BallBearing::new(9, 0.012, 0.060, 0.0).unwrap();
/// let s = bearing_stiffness(&b, &LoadCase::radial(2000.0), 64).unwrap();
/// // zero clearance, Z = 9: ~1.5e8 N/m, varying by well under 1 % (Σcos^2.5 θ_j varies 0.6 %)
/// assert!(s.mean > 1.4e8 && s.mean < 1.7e8);
/// assert!(s.relative_variation() > 1e-3 && s.relative_variation() < 1e-2);
/// ```
pub fn bearing_stiffness(
    bearing: &BallBearing,
    load: &LoadCase,
    samples: usize,
) -> Result<BearingStiffness> {
    if samples < 2 {
        return Err(Error::invalid(
            "samples",
            format!("need at least 2 cage angles per ball-pass period, got {samples}"),
        ));
    }
    crate::error::check_elements("samples", 6.0 * samples as f64, "the six curves")?;
    let model = Model::new(bearing)?;
    let z = bearing.balls;
    let period = 2.0 * PI / z as f64;
    let mut s = BearingStiffness {
        balls: z,
        period_rad: period,
        cage_ratio: bearing.cage_hz(1.0),
        cage_angles_rad: Vec::with_capacity(samples),
        k_xx: Vec::with_capacity(samples),
        k_xy: Vec::with_capacity(samples),
        k_yy: Vec::with_capacity(samples),
        deflection_m: Vec::with_capacity(samples),
        q_max_n: Vec::with_capacity(samples),
        mean: 0.0,
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        load: *load,
    };
    for i in 0..samples {
        let theta = period * i as f64 / samples as f64;
        let d = model.solve(load, theta)?;
        let k = d.stiffness_n_per_m;
        s.cage_angles_rad.push(theta);
        s.k_xx.push(k[0][0]);
        s.k_xy.push(k[0][1]);
        s.k_yy.push(k[1][1]);
        s.deflection_m.push(d.displacement_m[0]);
        s.q_max_n.push(d.q_max());
        s.min = s.min.min(k[0][0]);
        s.max = s.max.max(k[0][0]);
    }
    s.mean = s.k_xx.iter().sum::<f64>() / samples as f64;
    Ok(s)
}
