//! Arguments and helpers shared by several subcommands: reading one channel of a recording,
//! `lo:hi` ranges, output formats and atomic `--out` files.

use anyhow::Context;
use clap::{Args, ValueEnum};
use gearscope::io::{self, ChannelSelector, HeaderMode, ReadOptions, Recording};
use gearscope::{Error, Sensitivity, Signal};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Output format of every command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable tables.
    Text,
    /// One JSON document on stdout.
    Json,
}

/// The sample rates `--fs` accepts, Hz: from one sample in 11.6 days to 1 GHz, beyond any
/// vibration or acoustic-emission acquisition (`--fs 1` is the cycles-per-sample convention).
/// Outside, a rate is a typing error whose derived times and speeds overflow (measured:
/// `order --fs 1e300` made an angle span of `inf` samples, `arx --fs 1e300` a non-finite
/// Tustin polynomial).
pub const FS_RANGE: (f64, f64) = (1e-6, 1e9);

/// How to read a recording (shared by `info`, `spectrum`, …).
#[derive(Debug, Args)]
pub struct ReadArgs {
    /// Sample rate in Hz, when the file does not carry one (CSV without time column, .mat).
    #[arg(long)]
    pub fs: Option<f64>,
    /// CSV/TSV delimiter (default: detected from the first line). Use `\t` for tab.
    #[arg(long)]
    pub delimiter: Option<String>,
    /// CSV/TSV: the first row is a header (default: detected).
    #[arg(long, conflicts_with = "no_header")]
    pub header: bool,
    /// CSV/TSV: there is no header row (default: detected).
    #[arg(long)]
    pub no_header: bool,
    /// CSV/TSV: a time column (name or index) from which the sample rate is derived
    /// (default: the first header column named as time: `t`, `time`, `Time (s)`, `time_ms`, …).
    #[arg(long, value_name = "COLUMN", conflicts_with = "no_time_column")]
    pub time_column: Option<String>,
    /// CSV/TSV: no time column; a column named as time is read as a channel.
    #[arg(long)]
    pub no_time_column: bool,
}

impl ReadArgs {
    /// The library's read options.
    pub fn options(&self) -> anyhow::Result<ReadOptions> {
        let delimiter = match self.delimiter.as_deref() {
            None => None,
            Some("\\t") | Some("tab") => Some(b'\t'),
            Some(d) if d.len() == 1 => Some(d.as_bytes()[0]),
            Some(d) => {
                return Err(Error::invalid(
                    "--delimiter",
                    format!("must be one character or \\t, got `{d}`"),
                )
                .into())
            }
        };
        if let Some(fs) = self.fs {
            let (lo, hi) = FS_RANGE;
            if !(fs.is_finite() && (lo..=hi).contains(&fs)) {
                return Err(Error::invalid(
                    "--fs",
                    format!(
                        "must be between {lo} and {hi} Hz, got {}",
                        gearscope::text::decimal(fs)
                    ),
                )
                .into());
            }
        }
        Ok(ReadOptions {
            delimiter,
            header: if self.header {
                HeaderMode::Present
            } else if self.no_header {
                HeaderMode::Absent
            } else {
                HeaderMode::Auto
            },
            time_column: self.time_column.as_deref().map(|s| s.parse()).transpose()?,
            detect_time_column: !self.no_time_column,
            fs: self.fs,
            ..ReadOptions::default()
        })
    }

    /// Reads the whole recording.
    pub fn read(&self, path: &Path) -> anyhow::Result<Recording> {
        match io::read(path, &self.options()?) {
            Ok(r) => Ok(r),
            // Errors that do not carry the path get it as context (the cause stays one line).
            Err(e @ Error::NonFinite { .. }) | Err(e @ Error::InvalidParameter { .. }) => {
                Err(anyhow::Error::new(e).context(path.display().to_string()))
            }
            Err(e) => Err(e.into()),
        }
    }
}

/// One channel of a recording, optionally through a sensor sensitivity.
#[derive(Debug, Args)]
pub struct ChannelArgs {
    /// The recording (WAV, CSV/TSV or MATLAB v5 .mat).
    pub file: PathBuf,
    /// Channel by index (0-based) or name.
    #[arg(long, short = 'c', default_value = "0")]
    pub channel: String,
    /// Sensor sensitivity applied to a voltage channel, e.g. `100.2mV/g` (gives m/s²).
    #[arg(long)]
    pub sensitivity: Option<String>,
    #[command(flatten)]
    pub read: ReadArgs,
}

impl ChannelArgs {
    /// Reads the chosen channel as a [`Signal`].
    pub fn signal(&self) -> anyhow::Result<Signal> {
        let rec = self.read.read(&self.file)?;
        let sel: ChannelSelector = self.channel.parse()?;
        let sig = rec
            .into_signals(std::slice::from_ref(&sel))?
            .pop()
            .context("no channel read")?;
        match &self.sensitivity {
            None => Ok(sig),
            Some(s) => {
                let s: Sensitivity = s.parse()?;
                Ok(sig.apply_sensitivity(&s)?)
            }
        }
    }
}

/// Parses `lo:hi` into two finite numbers accepted by `ok`; `want` describes the rule.
fn parse_pair(
    name: &str,
    s: &str,
    want: &str,
    ok: impl Fn(f64, f64) -> bool,
) -> anyhow::Result<(f64, f64)> {
    let bad = || Error::invalid(name.to_string(), format!("expected {want}, got `{s}`"));
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && ok(lo, hi)) {
        return Err(bad().into());
    }
    Ok((lo, hi))
}

/// Parses `lo:hi` (Hz) into a range with 0 ≤ lo < hi.
pub fn parse_band(name: &str, s: &str) -> anyhow::Result<(f64, f64)> {
    parse_pair(name, s, "LO:HI in Hz with 0 <= LO < HI", |lo, hi| {
        lo >= 0.0 && lo < hi
    })
}

/// Parses `lo:hi` (any finite numbers, lo ≤ hi), e.g. an SNR range in dB.
pub fn parse_range(name: &str, s: &str) -> anyhow::Result<(f64, f64)> {
    parse_pair(name, s, "LO:HI with LO <= HI", |lo, hi| lo <= hi)
}

/// `e` with an [`Error::InvalidParameter`] named `from` (a library parameter) renamed `to`
/// (the command-line flag that set it), so the one-line cause names what the user typed.
pub fn flag_named(e: Error, from: &str, to: &str) -> Error {
    match e {
        Error::InvalidParameter { name, reason } if name == from => Error::InvalidParameter {
            name: to.into(),
            reason,
        },
        other => other,
    }
}

/// Slowest and fastest input speeds `--rpm` accepts, r/min: the library's
/// [`gearscope::order::SHAFT_RPM_RANGE`], which a tach's speed must also lie in. Outside, a
/// speed is a typing error, and the analyses derived from it either loop over ~10³⁰⁰
/// harmonics or find every line at DC (measured: `envelope --rpm 1e-300` ran without end).
pub const RPM_RANGE: (f64, f64) = gearscope::order::SHAFT_RPM_RANGE;

/// Parses `--rpm` into the input-shaft frequency in Hz.
pub fn rpm_to_hz(rpm: f64) -> anyhow::Result<f64> {
    let (lo, hi) = RPM_RANGE;
    if gearscope::order::is_shaft_rpm(rpm) {
        Ok(rpm / 60.0)
    } else {
        Err(Error::invalid(
            "--rpm",
            format!(
                "must be between {lo} and {hi} r/min, got {}",
                gearscope::text::decimal(rpm)
            ),
        )
        .into())
    }
}

/// Writes one JSON document (pretty) to `out`.
pub fn emit_json(out: &mut dyn Write, value: &impl serde::Serialize) -> anyhow::Result<()> {
    serde_json::to_writer_pretty(&mut *out, value).context("writing JSON")?;
    writeln!(out)?;
    Ok(())
}

/// Writes `header` + `columns` as CSV to `path` atomically.
pub fn write_columns(path: &Path, header: &[&str], columns: &[&[f64]]) -> anyhow::Result<()> {
    io::write_csv(path, header, columns)?;
    Ok(())
}

/// Formats a frequency for tables: enough digits to compare with the oracles.
pub fn hz(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 100.0 {
        format!("{v:.3}")
    } else if v.abs() >= 1.0 {
        format!("{v:.4}")
    } else {
        format!("{v:.6}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_parse_and_reject() {
        assert_eq!(parse_band("--band", "10:200").unwrap(), (10.0, 200.0));
        for bad in ["", "10", "200:10", "a:b", "-1:5", "5:5", "nan:5"] {
            assert!(parse_band("--band", bad).is_err(), "{bad}");
        }
    }
}
