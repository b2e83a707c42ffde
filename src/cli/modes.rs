//! `gearscope modes`: natural frequencies and mode types of a planetary stage.
//!
//! ```text
//! gearscope modes --gearbox lin-parker-1999 --planets 4
//! gearscope modes --gearbox my.toml --stage 2 --carrier-rpm 1200 --format json
//! ```
//!
//! Builds the translational–torsional model of the stage
//! (`gearscope::sim::planetary::PlanetaryParams::from_gearbox`: the stage's `[stage.lumped]`
//! table, else geometric defaults), prints every group of equal frequencies at Ωc = 0 with its
//! type (rotational / translational / planet / mixed) and multiplicity, and with
//! `--carrier-rpm` also the frequencies including the gyroscopic and centripetal terms.

use anyhow::{bail, Context};
use gearscope::gearbox::{self, Stage};
use gearscope::sim::planetary::{
    gyroscopic_frequencies, modal_analysis, ModeGroup, PlanetaryParams,
};
use serde::Serialize;

/// Flags of `gearscope modes`.
#[derive(clap::Args, Debug, Clone)]
pub struct ModesArgs {
    /// Gearbox: a preset name (see `gearscope gearbox list`) or a TOML file.
    #[arg(long, value_name = "G")]
    pub gearbox: String,
    /// Number of (equally spaced) planets, overriding the description.
    #[arg(long, value_name = "N")]
    pub planets: Option<u32>,
    /// Stage number, 1-based as in the description's error messages (default: the first
    /// planetary stage).
    #[arg(long, value_name = "K")]
    pub stage: Option<usize>,
    /// Carrier speed, r/min: also report the frequencies with gyroscopic and centripetal terms.
    #[arg(long, value_name = "RPM", allow_negative_numbers = true)]
    pub carrier_rpm: Option<f64>,
}

#[derive(Serialize)]
struct Report {
    gearbox: String,
    stage: usize,
    planets: usize,
    dof: usize,
    groups: Vec<ModeGroup>,
    #[serde(skip_serializing_if = "Option::is_none")]
    carrier_rpm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    frequencies_at_speed_hz: Option<Vec<f64>>,
}

/// Runs `gearscope modes`, writing a table (`Text`) or JSON to `out`.
///
/// # Errors
/// Bad gearbox, stage, planet count or carrier speed; a failed eigenproblem; write errors.
pub fn run(
    a: ModesArgs,
    format: super::Format,
    out: &mut dyn std::io::Write,
) -> anyhow::Result<()> {
    let mut g = gearbox::load(&a.gearbox)?;
    if let Some(n) = a.planets {
        g = g.with_planets(n)?;
    }
    let index = match a.stage {
        Some(0) => bail!("invalid --stage: stages are numbered from 1"),
        Some(k) => {
            if k > g.stages.len() {
                bail!(
                    "invalid --stage: {k} (gearbox `{}` has {} stages)",
                    g.name,
                    g.stages.len()
                );
            }
            if !matches!(g.stages[k - 1], Stage::Planetary(_)) {
                bail!("invalid --stage: stage {k} is not a simple planetary stage");
            }
            k - 1
        }
        None => g
            .stages
            .iter()
            .position(|s| matches!(s, Stage::Planetary(_)))
            .with_context(|| format!("gearbox `{}` has no simple planetary stage", g.name))?,
    };
    let mut params = PlanetaryParams::from_gearbox(&g, index)?;
    let modes = modal_analysis(&params)?;
    let at_speed = match a.carrier_rpm {
        Some(rpm) => {
            if !rpm.is_finite() {
                bail!("invalid --carrier-rpm: must be finite, got {rpm}");
            }
            params.carrier_speed = rpm * 2.0 * std::f64::consts::PI / 60.0;
            Some(gyroscopic_frequencies(&params)?)
        }
        None => None,
    };
    let report = Report {
        gearbox: g.name.clone(),
        stage: index + 1,
        planets: params.planets(),
        dof: params.dof(),
        groups: modes.groups,
        carrier_rpm: a.carrier_rpm,
        frequencies_at_speed_hz: at_speed,
    };
    match format {
        super::Format::Json => super::common::emit_json(out, &report),
        super::Format::Text => {
            writeln!(
                out,
                "{} stage {}: {} planets, {} DOF, carrier at rest",
                report.gearbox, report.stage, report.planets, report.dof
            )?;
            writeln!(
                out,
                "{:>12}  {:<14} {:>12}",
                "frequency_hz", "type", "multiplicity"
            )?;
            for gr in &report.groups {
                writeln!(
                    out,
                    "{:>12.1}  {:<14} {:>12}",
                    gr.frequency_hz,
                    gr.kind.as_str(),
                    gr.multiplicity
                )?;
            }
            if let (Some(rpm), Some(f)) = (report.carrier_rpm, &report.frequencies_at_speed_hz) {
                writeln!(
                    out,
                    "\nwith gyroscopic and centripetal terms, carrier at {rpm} r/min:"
                )?;
                writeln!(out, "{:>12}", "frequency_hz")?;
                for x in f {
                    writeln!(out, "{x:>12.1}")?;
                }
            }
            Ok(())
        }
    }
}
