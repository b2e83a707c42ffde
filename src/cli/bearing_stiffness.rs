//! `gearscope bearing-stiffness`: Hertz radial stiffness of one gearbox bearing vs cage angle.
//!
//! Thin shell over [`gearscope::sim::bearing`]: loads the gearbox, builds the bearing from its
//! `[[bearing]]` entry, solves the load distribution over one ball-pass period and prints a
//! summary (text or JSON) and optionally the table as CSV.

use super::common::{emit_json, hz, rpm_to_hz, write_columns};
use anyhow::Context;
use gearscope::gearbox::Kinematics;
use gearscope::sim::bearing::{bearing_stiffness, BallBearing, LoadCase};
use std::path::PathBuf;

/// Arguments of `gearscope bearing-stiffness`.
#[derive(Debug, clap::Args)]
pub struct BearingStiffnessArgs {
    /// Gearbox: a preset name (e.g. xiao2020) or a TOML file.
    #[arg(long)]
    pub gearbox: String,
    /// Bearing number, 1-based, in the description's order.
    #[arg(long, default_value_t = 1)]
    pub bearing: usize,
    /// Radial load on the inner ring, N.
    #[arg(long, value_name = "N")]
    pub load: f64,
    /// Input-shaft speed, r/min (sets the bearing's shaft speed: centrifugal force and the
    /// ball-pass frequency). Omit for a static bearing.
    #[arg(long, value_name = "R")]
    pub rpm: Option<f64>,
    /// Include the ball weight (g = 9.81 m/s², along the load line).
    #[arg(long)]
    pub gravity: bool,
    /// Cage angles per ball-pass period.
    #[arg(long, default_value_t = 64, value_name = "N")]
    pub samples: usize,
    /// Write the table (cage angle, k_xx, k_xy, k_yy, δ_r, Q_max) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Runs `gearscope bearing-stiffness`.
pub fn run(
    a: BearingStiffnessArgs,
    format: super::Format,
    out: &mut dyn std::io::Write,
) -> anyhow::Result<()> {
    let gb = gearscope::gearbox::load(&a.gearbox)
        .with_context(|| format!("loading gearbox `{}`", a.gearbox))?;
    if a.bearing == 0 || a.bearing > gb.bearings.len() {
        return Err(gearscope::Error::invalid(
            "--bearing",
            format!(
                "gearbox `{}` has {} bearing(s); got {}",
                gb.name,
                gb.bearings.len(),
                a.bearing
            ),
        )
        .into());
    }
    let b = BallBearing::from_gearbox(&gb, a.bearing - 1)?;
    let shaft_hz = match a.rpm {
        Some(r) => {
            Kinematics::compute(&gb, rpm_to_hz(r)?)?.bearings[a.bearing - 1]
                .frequencies
                .shaft_hz
        }
        None => 0.0,
    };
    let mut load = LoadCase::radial(a.load).with_speed(shaft_hz);
    if a.gravity {
        load = load.with_gravity(9.81, 0.0);
    }
    let s = bearing_stiffness(&b, &load, a.samples)?;
    if let Some(path) = &a.out {
        let deg: Vec<f64> = s.cage_angles_rad.iter().map(|t| t.to_degrees()).collect();
        write_columns(
            path,
            &[
                "cage_angle_deg",
                "k_xx_n_per_m",
                "k_xy_n_per_m",
                "k_yy_n_per_m",
                "deflection_m",
                "q_max_n",
            ],
            &[&deg, &s.k_xx, &s.k_xy, &s.k_yy, &s.deflection_m, &s.q_max_n],
        )
        .with_context(|| format!("writing {}", path.display()))?;
    }
    let k_n = b.contact_stiffness()?;
    let f_vc = s.variation_hz(shaft_hz);
    match format {
        super::Format::Json => {
            let v = serde_json::json!({
                "gearbox": gb.name,
                "bearing": a.bearing,
                "balls": b.balls,
                "ball_diameter_m": b.ball_diameter_m,
                "pitch_diameter_m": b.pitch_diameter_m,
                "inner_groove_curvature": b.inner_groove_curvature,
                "outer_groove_curvature": b.outer_groove_curvature,
                "radial_clearance_m": b.radial_clearance_m,
                "contact_constant_n_per_m15": k_n,
                "radial_load_n": a.load,
                "shaft_hz": shaft_hz,
                "gravity": a.gravity,
                "variation_hz": f_vc,
                "k_mean_n_per_m": s.mean,
                "k_min_n_per_m": s.min,
                "k_max_n_per_m": s.max,
                "samples": a.samples,
                "out": a.out.as_ref().map(|p| p.display().to_string()),
            });
            emit_json(out, &v)?;
        }
        super::Format::Text => {
            writeln!(
                out,
                "{} bearing {}: {} balls of {} mm on {} mm, f_i/f_o {}/{}, clearance {} µm",
                gb.name,
                a.bearing,
                b.balls,
                b.ball_diameter_m * 1e3,
                b.pitch_diameter_m * 1e3,
                b.inner_groove_curvature,
                b.outer_groove_curvature,
                b.radial_clearance_m * 1e6
            )?;
            writeln!(out, "contact constant K_n = {k_n:.4e} N/m^1.5")?;
            writeln!(
                out,
                "load {} N, shaft {} Hz{}: k_r {:.4e} .. {:.4e} N/m (mean {:.4e}, p-p {:.2} %)",
                a.load,
                hz(shaft_hz),
                if a.gravity { ", ball weight" } else { "" },
                s.min,
                s.max,
                s.mean,
                100.0 * s.relative_variation()
            )?;
            if shaft_hz > 0.0 {
                writeln!(out, "varies at f_vc = BPFO = {} Hz", hz(f_vc))?;
            }
        }
    }
    Ok(())
}
