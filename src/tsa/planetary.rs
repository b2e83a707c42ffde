//! Planetary vibration separation (McFadden 1991/1994): sun and per-planet averages from one
//! sensor fixed on the ring.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::interp::CubicSpline;
use super::order_domain::decimate_periodic;
use crate::gearbox::{Member, PlanetaryStage};
use crate::order::AngleSignal;
use crate::signal::check_finite;
use crate::spectral::Planner;
use crate::{Error, Result};

/// Geometry of a planetary stage with the ring held and a sensor fixed on the ring.
///
/// Angles in radians, measured in the direction of carrier rotation from one fixed origin:
/// planet n's centre is at absolute angle `2π θ_c + planet_angles[n]` when the carrier has
/// turned θ_c revolutions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanetaryLayout {
    /// Sun teeth Zs.
    pub sun_teeth: u32,
    /// Planet teeth Zp.
    pub planet_teeth: u32,
    /// Ring teeth Zr.
    pub ring_teeth: u32,
    /// Planet position angles ψn, radians (equal spacing: 2πn/N).
    pub planet_angles: Vec<f64>,
    /// Angle of the sensor on the ring, radians.
    pub sensor_angle: f64,
}

impl PlanetaryLayout {
    /// The layout of a gearbox stage, with the sensor at `sensor_angle` (radians).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `fixed` unless the ring is the fixed member (the
    /// separation assumes a sensor on a stationary ring).
    pub fn from_stage(stage: &PlanetaryStage, sensor_angle: f64) -> Result<Self> {
        if stage.fixed != Member::Ring {
            return Err(Error::invalid(
                "fixed",
                format!(
                    "vibration separation needs a fixed ring carrying the sensor, this stage holds the {}",
                    stage.fixed.as_str()
                ),
            ));
        }
        let n = stage.planets as usize;
        let planet_angles = match &stage.planet_angles_deg {
            Some(a) => a.iter().map(|d| d.to_radians()).collect(),
            None => (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect(),
        };
        Ok(PlanetaryLayout {
            sun_teeth: stage.sun,
            planet_teeth: stage.planet,
            ring_teeth: stage.ring,
            planet_angles,
            sensor_angle,
        })
    }

    fn validate(&self) -> Result<()> {
        for (name, z) in [
            ("sun_teeth", self.sun_teeth),
            ("planet_teeth", self.planet_teeth),
            ("ring_teeth", self.ring_teeth),
        ] {
            if z == 0 {
                return Err(Error::invalid(name, "must be ≥ 1"));
            }
        }
        if self.planet_angles.is_empty() {
            return Err(Error::invalid("planet_angles", "need at least one planet"));
        }
        if let Some(a) = self.planet_angles.iter().find(|a| !a.is_finite()) {
            return Err(Error::invalid("planet_angles", format!("not finite: {a}")));
        }
        if !self.sensor_angle.is_finite() {
            return Err(Error::invalid("sensor_angle", "must be finite"));
        }
        Ok(())
    }
}

/// Shape of the window that selects a planet while it passes the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PlanetWindow {
    /// 1 inside the width, 0 outside (McFadden 1991's original segments).
    Rectangular,
    /// `sin²(πu)`, u ∈ [0, 1] across the width (McFadden 1994).
    #[default]
    Hann,
    /// Tukey (tapered cosine) with taper fraction `alpha` ∈ [0, 1] (0 = rectangular, 1 = Hann).
    Tukey {
        /// Fraction of the width in the two cosine tapers.
        alpha: f64,
    },
}

/// Parameters of [`separate_planetary`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `window` | `Hann` | window on the planet passing the sensor | [`PlanetWindow`] |
/// | `window_width` | `4π/N` | window width in carrier angle, radians | (0, 2π] |
/// | `sun_samples_per_rev` | 256 | samples per revolution of the sun average | ≥ 4 |
/// | `planet_samples_per_rev` | 256 | samples per revolution of each planet average | ≥ 4 |
///
/// A Hann window of width 4π/N (two planet spacings) sums to 1 over N equally spaced planets,
/// so every stretch of signal is used with total weight 1 (McFadden 1994).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeparationParams {
    /// Window shape.
    pub window: PlanetWindow,
    /// Window width in carrier angle, radians; `None` = 4π/N.
    pub window_width: Option<f64>,
    /// Samples per sun revolution of the sun average.
    pub sun_samples_per_rev: usize,
    /// Samples per planet revolution of each planet average.
    pub planet_samples_per_rev: usize,
}

impl Default for SeparationParams {
    fn default() -> Self {
        SeparationParams {
            window: PlanetWindow::Hann,
            window_width: None,
            sun_samples_per_rev: 256,
            planet_samples_per_rev: 256,
        }
    }
}

/// Sun and per-planet averages from [`separate_planetary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanetarySeparation {
    /// Sun average, `sun_samples_per_rev` samples over one revolution of the sun relative to
    /// the carrier, at sun-body angles `j / sun_samples_per_rev` revolutions.
    pub sun: Vec<f64>,
    /// Average of each planet (in `planet_angles` order) over one planet revolution, at
    /// planet-body angles `j / planet_samples_per_rev`.
    pub planets: Vec<Vec<f64>>,
    /// Samples per revolution of `sun`.
    pub sun_samples_per_rev: usize,
    /// Samples per revolution of each of `planets`.
    pub planet_samples_per_rev: usize,
    /// Carrier revolutions covered by the record.
    pub carrier_revolutions: f64,
    /// Smallest total window weight that any sun angle received (≈ number of times it was
    /// seen through a window of peak 1).
    pub sun_min_weight: f64,
}

fn window_weight(w: PlanetWindow, u: f64) -> f64 {
    // u ∈ [0, 1) across the window.
    match w {
        PlanetWindow::Rectangular => 1.0,
        PlanetWindow::Hann => (PI * u).sin().powi(2),
        PlanetWindow::Tukey { alpha } => {
            if alpha <= 0.0 {
                return 1.0;
            }
            let a = alpha / 2.0;
            if u < a {
                0.5 * (1.0 - (PI * u / a).cos())
            } else if u > 1.0 - a {
                0.5 * (1.0 - (PI * (1.0 - u) / a).cos())
            } else {
                1.0
            }
        }
    }
}

/// Separates the vibration of the sun and of each planet from a signal sampled uniformly in
/// carrier angle, by windowing each planet as it passes the sensor and averaging on the tooth
/// positions of the sun (or planet) that mesh at that moment.
///
/// ```text
/// ring held: sun turns g = Zr/Zs, planet turns −h = −Zr/Zp revolutions per carrier revolution,
/// relative to the carrier (Willis).
/// planet n's distance from the sensor   d_n(θ_c) = wrap(θ_c + ψ_n/2π − θ_sensor/2π) ∈ [−½, ½)
/// window                                 w_n = W(d_n / width + ½)   (0 outside the width)
/// sun angle meshing with planet n        σ_n(θ_c) = ψ_n/2π − g θ_c            (mod 1, sun revs)
/// planet n angle meshing with the ring   π_n(θ_c) = h θ_c                      (mod 1, planet revs)
/// sun[σ]      = Σ_n Σ_{θ_c: σ_n(θ_c) = σ} w_n x(θ_c) / Σ w_n                 (all planets)
/// planet_n[π] = Σ_{θ_c: π_n(θ_c) = π} w_n x(θ_c) / Σ w_n                     (planet n only)
/// ```
///
/// The θ_c that map onto each output angle are evaluated exactly (cubic B-spline
/// interpolation of the input, as in [`time_synchronous_average`](super::time_synchronous_average)),
/// on a grid at least as dense as the input, then decimated to the requested samples per
/// revolution. The sun average spans one revolution of the sun relative to the carrier
/// (Zs teeth, so its mesh order is Zs); planet-body angle 0 is the tooth facing the ring at
/// θ_c = 0, sun-body angle 0 the sun point at absolute angle 0 at θ_c = 0.
///
/// Reference: P. D. McFadden, "A technique for calculating the time domain averages of the
/// vibration of the individual planet gears and the sun gear in an epicyclic gearbox",
/// J. Sound Vib. 144(1):163–172, 1991; P. D. McFadden, "Window functions for the calculation
/// of the time domain averages of the vibration of the individual planet gears and sun gear in
/// an epicyclic gearbox", J. Vib. Acoust. 116(2):179–187, 1994.
///
/// # Errors
/// [`Error::InvalidParameter`] naming the bad layout field, `window_width`, `alpha`,
/// `sun_samples_per_rev` / `planet_samples_per_rev` (< 4), `samples_per_rev` or `start_rev`
/// of `x`; [`Error::NonFinite`] for a NaN/Inf sample; [`Error::TooShort`] when the record is
/// too short for every sun and planet angle to be seen through a window.
///
/// # Example
/// A sun-tooth impulse is found at its sun angle (see `tests/tsa.rs` for the full model).
/// ```
/// use gearscope::order::AngleSignal;
/// use gearscope::tsa::{separate_planetary, PlanetaryLayout, SeparationParams};
/// use gearscope::Unit;
/// use std::f64::consts::PI;
/// let lay = PlanetaryLayout { sun_teeth: 28, planet_teeth: 20, ring_teeth: 71,
///     planet_angles: vec![0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0], sensor_angle: 0.0 };
/// let (spr, g, sigma_f) = (1024usize, 71.0 / 28.0, 0.3);
/// let mut x = vec![0.0; spr * 100];
/// for n in 0..3 {
///     for k in 0..260 {
///         let th = (n as f64 / 3.0 - sigma_f + k as f64) / g; // sun tooth meets planet n
///         let i = (th * spr as f64).round() as usize;
///         // transfer path: strong only while planet n is near the sensor (angle 0)
///         let path = (0.5 + 0.5 * (2.0 * PI * (th + n as f64 / 3.0)).cos()).powi(2);
///         if i < x.len() { x[i] += path; }
///     }
/// }
/// let sig = AngleSignal { samples: x, samples_per_rev: spr, start_rev: 0.0, unit: Unit::G };
/// let p = SeparationParams { sun_samples_per_rev: 128, ..Default::default() };
/// let s = separate_planetary(&sig, &lay, &p).unwrap();
/// let peak = (0..128).max_by(|&a, &b| s.sun[a].total_cmp(&s.sun[b])).unwrap();
/// assert!((peak as f64 - sigma_f * 128.0).abs() <= 1.0);
/// ```
pub fn separate_planetary(
    x: &AngleSignal,
    layout: &PlanetaryLayout,
    params: &SeparationParams,
) -> Result<PlanetarySeparation> {
    separate_planetary_with(&mut Planner::new(), x, layout, params)
}

/// [`separate_planetary`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`separate_planetary`].
pub fn separate_planetary_with(
    planner: &mut Planner,
    x: &AngleSignal,
    layout: &PlanetaryLayout,
    params: &SeparationParams,
) -> Result<PlanetarySeparation> {
    layout.validate()?;
    let np = layout.planet_angles.len();
    let width_rad = params.window_width.unwrap_or(4.0 * PI / np as f64);
    if !(width_rad.is_finite() && width_rad > 0.0 && width_rad <= 2.0 * PI + 1e-12) {
        return Err(Error::invalid(
            "window_width",
            format!("must be in (0, 2π] radians, got {width_rad}"),
        ));
    }
    if let PlanetWindow::Tukey { alpha } = params.window {
        if !(0.0..=1.0).contains(&alpha) {
            return Err(Error::invalid(
                "alpha",
                format!("Tukey taper must be in [0, 1], got {alpha}"),
            ));
        }
    }
    for (name, m) in [
        ("sun_samples_per_rev", params.sun_samples_per_rev),
        ("planet_samples_per_rev", params.planet_samples_per_rev),
    ] {
        if m < 4 {
            return Err(Error::invalid(name, format!("must be ≥ 4, got {m}")));
        }
    }
    if x.samples_per_rev == 0 {
        return Err(Error::invalid(
            "samples_per_rev",
            "input has 0 samples per revolution",
        ));
    }
    if !x.start_rev.is_finite() {
        return Err(Error::invalid("start_rev", "must be finite"));
    }
    check_finite("x", &x.samples)?;
    let n = x.samples.len();
    let spr = x.samples_per_rev as f64;
    if n < 4 {
        return Err(Error::TooShort {
            analysis: "planetary separation".into(),
            needed: 4,
            got: n,
        });
    }
    let width = width_rad / (2.0 * PI);
    let theta0 = x.start_rev;
    let theta1 = x.start_rev + (n - 1) as f64 / spr;
    let spline = CubicSpline::new(&x.samples);
    let zr = layout.ring_teeth as f64;
    let g = zr / layout.sun_teeth as f64;
    let h = zr / layout.planet_teeth as f64;
    let sensor = layout.sensor_angle / (2.0 * PI);
    let psi: Vec<f64> = layout
        .planet_angles
        .iter()
        .map(|a| a / (2.0 * PI))
        .collect();

    let weight = |th: f64, psi_n: f64| -> f64 {
        let d = th + psi_n - sensor;
        let d = d - (d + 0.5).floor(); // wrap to [−½, ½)
        let u = d / width + 0.5;
        if (0.0..1.0).contains(&u) {
            window_weight(params.window, u)
        } else {
            0.0
        }
    };
    let sample = |th: f64| spline.eval(((th - theta0) * spr).clamp(0.0, (n - 1) as f64));

    // Accumulates Σ w x and Σ w on a grid of `mi` angles of a body turning `rate` body revs per
    // carrier rev (sign included), whose angle meshing with planet n is offset + rate·θ_c.
    let accumulate = |acc: &mut [f64], wsum: &mut [f64], rate: f64, offset: f64, psi_n: f64| {
        let mi = acc.len() as f64;
        // body angle β = offset + rate θ_c = q / mi  ⇒  θ_c = (q/mi − offset)/rate.
        let b0 = offset + rate * theta0;
        let b1 = offset + rate * theta1;
        let (lo, hi) = if b0 <= b1 { (b0, b1) } else { (b1, b0) };
        let q0 = (lo * mi).ceil() as i64;
        let q1 = (hi * mi).floor() as i64;
        for q in q0..=q1 {
            let th = (q as f64 / mi - offset) / rate;
            let w = weight(th, psi_n);
            if w > 0.0 {
                let j = q.rem_euclid(mi as i64) as usize;
                acc[j] += w * sample(th);
                wsum[j] += w;
            }
        }
    };
    let dense = |m_out: usize, body_rate: f64| -> usize {
        let density = spr / body_rate; // input samples per body revolution
        m_out * ((density / m_out as f64) - 1e-9).ceil().max(1.0) as usize
    };

    let too_short = |what: &str| Error::TooShort {
        analysis: format!("planetary separation ({what} angles all seen through a window)"),
        needed: ((spr * 2.0 / (width * g.min(h))).ceil() as usize).max(n + 1),
        got: n,
    };

    // Sun: all planets.
    let ms = dense(params.sun_samples_per_rev, g);
    let mut acc = vec![0.0; ms];
    let mut wsum = vec![0.0; ms];
    for &p in &psi {
        accumulate(&mut acc, &mut wsum, -g, p, p);
    }
    let sun_min_weight = wsum.iter().cloned().fold(f64::INFINITY, f64::min);
    if sun_min_weight <= 0.0 {
        return Err(too_short("sun"));
    }
    let sun_dense: Vec<f64> = acc.iter().zip(&wsum).map(|(a, w)| a / w).collect();
    let sun = decimate_periodic(planner, &sun_dense, params.sun_samples_per_rev)?;

    // Planets: each its own window.
    let mp = dense(params.planet_samples_per_rev, h);
    let mut planets = Vec::with_capacity(np);
    for &p in &psi {
        let mut acc = vec![0.0; mp];
        let mut wsum = vec![0.0; mp];
        accumulate(&mut acc, &mut wsum, h, 0.0, p);
        if wsum.iter().any(|w| *w <= 0.0) {
            return Err(too_short("planet"));
        }
        let d: Vec<f64> = acc.iter().zip(&wsum).map(|(a, w)| a / w).collect();
        planets.push(decimate_periodic(
            planner,
            &d,
            params.planet_samples_per_rev,
        )?);
    }
    Ok(PlanetarySeparation {
        sun,
        planets,
        sun_samples_per_rev: params.sun_samples_per_rev,
        planet_samples_per_rev: params.planet_samples_per_rev,
        carrier_revolutions: theta1 - theta0,
        sun_min_weight,
    })
}
