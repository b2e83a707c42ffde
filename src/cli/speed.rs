//! `gearscope speed FILE --tach-channel K`: tach pulses, repair, speed profile and the
//! per-revolution table.

use super::common::{emit_json, write_columns, ReadArgs};
use super::Format;
use clap::{Args, ValueEnum};
use gearscope::io::ChannelSelector;
use gearscope::order::{process_tach, Polarity, PulseTrain, TachParams};
use gearscope::Error;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// `--polarity` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PolarityArg {
    /// Low → high edges mark the pulses.
    Rising,
    /// High → low edges mark the pulses.
    Falling,
    /// The short state is the pulse.
    Auto,
}

impl From<PolarityArg> for Polarity {
    fn from(p: PolarityArg) -> Self {
        match p {
            PolarityArg::Rising => Polarity::Rising,
            PolarityArg::Falling => Polarity::Falling,
            PolarityArg::Auto => Polarity::Auto,
        }
    }
}

/// Tach options shared by `speed` and `order`.
#[derive(Debug, Args)]
pub struct TachArgs {
    /// Pulses per revolution of the tach.
    #[arg(long, default_value_t = 1)]
    pub ppr: usize,
    /// Edge that marks a pulse.
    #[arg(long, value_enum, default_value_t = PolarityArg::Auto)]
    pub polarity: PolarityArg,
}

impl TachArgs {
    /// The library parameters.
    pub fn params(&self) -> anyhow::Result<TachParams> {
        if self.ppr == 0 {
            return Err(Error::invalid("--ppr", "must be ≥ 1").into());
        }
        Ok(TachParams {
            pulses_per_rev: self.ppr,
            polarity: self.polarity.into(),
            ..TachParams::default()
        })
    }
}

/// Arguments of `gearscope speed`.
#[derive(Debug, Args)]
pub struct SpeedArgs {
    /// The recording (WAV, CSV/TSV or MATLAB v5 .mat).
    pub file: PathBuf,
    /// The tach channel, by index (0-based) or name.
    #[arg(long)]
    pub tach_channel: String,
    #[command(flatten)]
    pub tach: TachArgs,
    /// Print every revolution (text format; JSON always has them).
    #[arg(long)]
    pub revolutions: bool,
    /// Write the speed profile (time_s, rpm, rpm_unsmoothed) as CSV to this path.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Serialize)]
struct Report<'a> {
    file: String,
    tach_channel: String,
    fs: f64,
    rpm_min: f64,
    rpm_mean: f64,
    rpm_max: f64,
    repaired_revolutions: usize,
    #[serde(flatten)]
    train: &'a PulseTrain,
}

/// Runs `gearscope speed`.
pub fn run(a: SpeedArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let params = a.tach.params()?;
    let rec = a.read.read(&a.file)?;
    let sel: ChannelSelector = a.tach_channel.parse()?;
    let tach = rec.signal(&sel)?;
    let train = process_tach(&tach, &params)?;
    let rpm = train.speed.rpm();
    let (lo, hi) = rpm
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
    let mean = 60.0 * train.revolutions.len() as f64
        / (train.revolutions.last().map_or(0.0, |r| r.end_s)
            - train.revolutions.first().map_or(0.0, |r| r.start_s))
        .max(f64::MIN_POSITIVE);
    if let Some(path) = &a.out {
        let raw: Vec<f64> = train.speed.raw_hz.iter().map(|f| 60.0 * f).collect();
        write_columns(
            path,
            &["time_s", "rpm", "rpm_unsmoothed"],
            &[&train.speed.t_s, &rpm, &raw],
        )?;
    }
    let report = Report {
        file: a.file.display().to_string(),
        tach_channel: tach.name().to_string(),
        fs: tach.fs(),
        rpm_min: lo,
        rpm_mean: mean,
        rpm_max: hi,
        repaired_revolutions: train.repaired_revolutions(),
        train: &train,
    };
    match format {
        Format::Json => emit_json(out, &report),
        Format::Text => {
            let lv = train.levels.expect("process_tach sets the levels");
            writeln!(
                out,
                "{}  tach channel {}  fs {} Hz  levels {:.4} / {:.4}  polarity {:?}  {} pulse(s)/rev",
                report.file, report.tach_channel, report.fs, lv.low, lv.high, train.polarity, train.pulses_per_rev
            )?;
            writeln!(
                out,
                "pulses: {} detected, {} inserted (missing), {} rejected (spurious); {} revolutions, {} repaired",
                train.raw_times_s.len(),
                train.inserted.len(),
                train.removed_s.len(),
                train.revolutions.len(),
                report.repaired_revolutions
            )?;
            writeln!(
                out,
                "speed: min {lo:.2}  mean {mean:.2}  max {hi:.2} r/min  ({:.3}–{:.3} s)",
                train.times_s.first().copied().unwrap_or(0.0),
                train.times_s.last().copied().unwrap_or(0.0)
            )?;
            let flagged: Vec<_> = train
                .revolutions
                .iter()
                .filter(|r| a.revolutions || r.repaired)
                .collect();
            if !flagged.is_empty() {
                writeln!(
                    out,
                    "\n  {:>6} {:>11} {:>11} {:>10}  repaired",
                    "rev", "start s", "end s", "r/min"
                )?;
                for r in flagged {
                    let why = match r.reason {
                        Some(w) => serde_json::to_string(&w)?.trim_matches('"').to_string(),
                        None => "-".into(),
                    };
                    writeln!(
                        out,
                        "  {:>6} {:>11.6} {:>11.6} {:>10.2}  {}",
                        r.index, r.start_s, r.end_s, r.rpm, why
                    )?;
                }
            }
            Ok(())
        }
    }
}
