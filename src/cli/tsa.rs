//! `gearscope tsa FILE`: time-synchronous average of one shaft, with its regular / residual /
//! difference signals.

use super::common::{emit_json, rpm_to_hz, write_columns, ChannelArgs};
use super::Format;
use clap::Args;
use gearscope::gearbox::{load, Kinematics};
use gearscope::io::ChannelSelector;
use gearscope::order::{
    process_tach, resample_to_angle, AngleSignal, ResampleOptions, ShaftAngle, TachParams,
};
use gearscope::tsa::{
    gear_signals, time_synchronous_average_weighted, GearSignalParams, RevolutionWeights, Tsa,
};
use gearscope::Error;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// How the shaft angle is obtained and which shaft is averaged (shared with `indicators`).
#[derive(Debug, Args)]
pub struct AngleArgs {
    /// Channel of the once-per-revolution (or `--ppr`) tach of the gearbox input shaft.
    #[arg(long, conflicts_with = "rpm")]
    pub tach_channel: Option<String>,
    /// Tach pulses per revolution.
    #[arg(long, default_value_t = 1)]
    pub ppr: usize,
    /// Constant input-shaft speed, r/min, when there is no tach.
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Gearbox preset or TOML file (for the shaft ratio).
    #[arg(long, short = 'g')]
    pub gearbox: Option<String>,
    /// Index of the averaged shaft in `gearscope kinematics` (0 = input).
    #[arg(long, default_value_t = 0)]
    pub shaft: usize,
    /// Samples per input-shaft revolution of the order-tracked signal.
    #[arg(long, default_value_t = 256)]
    pub resample_per_rev: usize,
}

impl AngleArgs {
    /// Order-tracks `input` and returns the angle signal and the target/tach speed ratio.
    pub fn angle_signal(&self, input: &ChannelArgs) -> anyhow::Result<(AngleSignal, f64)> {
        let sig = input.signal()?;
        let angle = match (&self.tach_channel, self.rpm) {
            (Some(ch), _) => {
                let rec = input.read.read(&input.file)?;
                let sel: ChannelSelector = ch.parse()?;
                let tach = rec.signal(&sel)?;
                let params = TachParams {
                    pulses_per_rev: self.ppr,
                    ..TachParams::default()
                };
                process_tach(&tach, &params)?.angle()?
            }
            (None, Some(rpm)) => ShaftAngle::constant(rpm_to_hz(rpm)?, sig.duration())?,
            (None, None) => {
                return Err(Error::invalid("--tach-channel", "give a tach channel or --rpm").into())
            }
        };
        let ratio = match &self.gearbox {
            None if self.shaft == 0 => 1.0,
            None => {
                return Err(
                    Error::invalid("--shaft", "a shaft other than 0 needs --gearbox").into(),
                )
            }
            Some(g) => {
                let kin = Kinematics::compute(&load(g)?, 1.0)?;
                let s = kin.shafts.get(self.shaft).ok_or_else(|| {
                    Error::invalid(
                        "--shaft",
                        format!("gearbox has {} shafts", kin.shafts.len()),
                    )
                })?;
                s.hz / kin.input_hz
            }
        };
        let x = resample_to_angle(
            &sig,
            &angle,
            self.resample_per_rev,
            &ResampleOptions::default(),
        )
        .map_err(|e| super::common::flag_named(e, "samples_per_rev", "--resample-per-rev"))?;
        Ok((x, ratio))
    }
}

/// Arguments of `gearscope tsa`.
#[derive(Debug, Args)]
pub struct TsaArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    #[command(flatten)]
    pub angle: AngleArgs,
    /// Samples per revolution of the average.
    #[arg(long, default_value_t = 256)]
    pub samples_per_rev: usize,
    /// Weights of the averaged revolutions: `uniform` (the textbook TSA) or `hann`: lines
    /// more than 2/R orders off the shaft's orders (R revolutions averaged; a planetary
    /// sun's or planet's planet-pass sidebands) leak far less into a false impulse at angle 0
    /// (61× less at 0.3 orders over 25 revolutions), nearer ones more; √1.5 more noise.
    #[arg(long, default_value_t = RevolutionWeights::Uniform)]
    pub weights: RevolutionWeights,
    /// Teeth of the gear on the averaged shaft (gives regular / residual / difference).
    #[arg(long)]
    pub teeth: Option<u32>,
    /// Shaft orders 1..K treated as regular.
    #[arg(long, default_value_t = 1)]
    pub shaft_orders: usize,
    /// Sidebands ±1..±S of each mesh harmonic removed for the difference signal.
    #[arg(long, default_value_t = 1)]
    pub sidebands: usize,
    /// Write angle, average (and regular, residual, difference) as CSV (atomically).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Report<'a> {
    ratio: f64,
    tsa: &'a Tsa,
}

/// Runs `gearscope tsa`.
pub fn run(a: TsaArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let (x, ratio) = a.angle.angle_signal(&a.input)?;
    let t = time_synchronous_average_weighted(&x, ratio, a.samples_per_rev, a.weights)
        .map_err(|e| super::common::flag_named(e, "samples_per_rev", "--samples-per-rev"))?;
    let g = a
        .teeth
        .map(|z| {
            gear_signals(
                &t.average,
                &GearSignalParams {
                    mesh_teeth: z,
                    shaft_orders: a.shaft_orders,
                    sidebands: a.sidebands,
                },
            )
        })
        .transpose()?;
    if let Some(path) = &a.out {
        let angle: Vec<f64> = (0..t.samples_per_rev)
            .map(|j| 360.0 * j as f64 / t.samples_per_rev as f64)
            .collect();
        match &g {
            Some(g) => write_columns(
                path,
                &["angle_deg", "average", "regular", "residual", "difference"],
                &[&angle, &t.average, &g.regular, &g.residual, &g.difference],
            )?,
            None => write_columns(path, &["angle_deg", "average"], &[&angle, &t.average])?,
        }
    }
    match format {
        Format::Json => emit_json(out, &Report { ratio, tsa: &t }),
        Format::Text => {
            writeln!(out, "shaft ratio {ratio:.6} to the tach shaft")?;
            writeln!(
                out,
                "revolutions averaged {} (from {}), {} weights",
                t.revolutions, t.first_rev, t.weights
            )?;
            writeln!(
                out,
                "samples per rev {} (interpolated at {})",
                t.samples_per_rev, t.interp_samples_per_rev
            )?;
            if let Some(n) = t.noise_rms {
                writeln!(out, "residual noise (RMS) {n:.4e} {}", t.unit)?;
            }
            if let Some(g) = &g {
                writeln!(out, "mesh harmonic amplitudes {:.4?}", g.mesh_amplitudes)?;
            }
            Ok(())
        }
    }
}
