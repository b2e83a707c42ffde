//! `gearscope info FILE`: what a recording contains.

use super::common::{emit_json, ReadArgs};
use super::Format;
use clap::Args;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gearscope info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The recording (WAV, CSV/TSV or MATLAB v5 .mat).
    pub file: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Serialize)]
struct ChannelInfo<'a> {
    index: usize,
    name: &'a str,
    samples: usize,
    unit: String,
    duration_s: Option<f64>,
    min: f64,
    max: f64,
    rms: f64,
}

#[derive(Serialize)]
struct Info<'a> {
    file: String,
    format: String,
    fs: Option<f64>,
    time_column: Option<&'a str>,
    preamble: &'a [String],
    channels: Vec<ChannelInfo<'a>>,
    metadata: &'a [(String, f64)],
}

/// Runs `gearscope info`.
pub fn run(a: InfoArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let rec = a.read.read(&a.file)?;
    let fs = rec.fs();
    let channels: Vec<ChannelInfo> = rec
        .channels
        .iter()
        .enumerate()
        .map(|(index, c)| {
            let n = c.samples.len();
            let (mut min, mut max, mut ss) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
            for &v in &c.samples {
                min = min.min(v);
                max = max.max(v);
                ss += v * v;
            }
            ChannelInfo {
                index,
                name: &c.name,
                samples: n,
                unit: c.unit.to_string(),
                duration_s: fs.map(|f| n as f64 / f),
                min: if n > 0 { min } else { f64::NAN },
                max: if n > 0 { max } else { f64::NAN },
                rms: if n > 0 {
                    (ss / n as f64).sqrt()
                } else {
                    f64::NAN
                },
            }
        })
        .collect();
    let info = Info {
        file: a.file.display().to_string(),
        format: format!("{:?}", rec.format).to_lowercase(),
        fs,
        time_column: rec.time_column.as_deref(),
        preamble: &rec.preamble,
        channels,
        metadata: &rec.metadata,
    };
    match format {
        Format::Json => emit_json(out, &info),
        Format::Text => {
            writeln!(out, "file     {}", info.file)?;
            writeln!(out, "format   {}", info.format)?;
            match (fs, rec.fs_source().filter(|_| a.read.fs.is_none())) {
                (Some(f), Some(t)) => writeln!(
                    out,
                    "fs       {} Hz (from {t})",
                    gearscope::text::decimal(f)
                )?,
                (Some(f), None) => writeln!(out, "fs       {f} Hz")?,
                (None, _) => writeln!(out, "fs       unknown (give --fs)")?,
            }
            writeln!(
                out,
                "{:>3}  {:<16} {:>10} {:>10} {:>8} {:>13} {:>13} {:>13}",
                "ch", "name", "samples", "duration", "unit", "min", "max", "rms"
            )?;
            for c in &info.channels {
                let dur = c
                    .duration_s
                    .map(|d| format!("{d:.3} s"))
                    .unwrap_or_else(|| "unknown".into());
                writeln!(
                    out,
                    "{:>3}  {:<16} {:>10} {:>10} {:>8} {:>13.6e} {:>13.6e} {:>13.6e}",
                    c.index, c.name, c.samples, dur, c.unit, c.min, c.max, c.rms
                )?;
            }
            for (k, v) in info.metadata {
                writeln!(out, "meta     {k} = {v}")?;
            }
            Ok(())
        }
    }
}
