//! `gearscope gearbox list|show NAME`.

use super::common::emit_json;
use super::Format;
use clap::{Args, Subcommand};
use gearscope::gearbox::{load, preset, preset_names, preset_toml};
use std::io::Write;

/// Arguments of `gearscope gearbox`.
#[derive(Debug, Args)]
pub struct GearboxArgs {
    #[command(subcommand)]
    action: Action,
}

#[derive(Debug, Subcommand)]
enum Action {
    /// List the built-in presets with their sources.
    List,
    /// Print a preset (or a TOML file, validated) as TOML, ready to copy and edit.
    Show {
        /// Preset name or path to a TOML file.
        name: String,
    },
}

/// Runs `gearscope gearbox`.
pub fn run(a: GearboxArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    match a.action {
        Action::List => {
            let mut rows = Vec::new();
            for n in preset_names() {
                let g = preset(n)?;
                rows.push(serde_json::json!({"name": n, "stages": g.stages.len(), "bearings": g.bearings.len(), "source": g.source}));
            }
            match format {
                Format::Json => emit_json(out, &rows)?,
                Format::Text => {
                    writeln!(
                        out,
                        "{:<16} {:>6} {:>8}  source",
                        "preset", "stages", "bearings"
                    )?;
                    for r in &rows {
                        writeln!(
                            out,
                            "{:<16} {:>6} {:>8}  {}",
                            r["name"].as_str().unwrap_or(""),
                            r["stages"],
                            r["bearings"],
                            r["source"].as_str().unwrap_or("")
                        )?;
                    }
                }
            }
        }
        Action::Show { name } => {
            // A preset prints its own text (with source comments); a file prints normalised TOML.
            let g = load(&name)?;
            let text = match preset_toml(&name) {
                Ok(t) => t.to_string(),
                Err(_) => g.to_toml()?,
            };
            match format {
                Format::Json => emit_json(out, &g)?,
                Format::Text => {
                    write!(out, "{text}")?;
                    for w in g.warnings() {
                        eprintln!("gearscope: note: {w}");
                    }
                }
            }
        }
    }
    Ok(())
}
