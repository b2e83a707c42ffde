//! `gearscope order FILE --channel C (--tach-channel K | --gearbox G --rpm R)`: computed
//! order tracking, order spectrum peaks and (with `--map`) the RPM–order map.

use super::common::{emit_json, rpm_to_hz, write_columns, ChannelArgs};
use super::speed::TachArgs;
use super::Format;
use clap::Args;
use gearscope::gearbox::{load, Kinematics};
use gearscope::io::ChannelSelector;
use gearscope::order::{
    estimate_speed, order_spectrum_with, process_tach, resample_to_angle_with, rpm_order_map,
    OrderMapParams, ResampleOptions, ShaftAngle, TachlessParams,
};
use gearscope::spectral::{detrend, find_peaks, AmplitudeScaling, Detrend, Peak, Planner, Window};
use gearscope::Error;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gearscope order`.
#[derive(Debug, Args)]
pub struct OrderArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    /// Tach channel (index or name) giving the reference shaft's angle.
    #[arg(long, conflicts_with_all = ["gearbox", "rpm"])]
    pub tach_channel: Option<String>,
    #[command(flatten)]
    pub tach: TachArgs,
    /// Without a tach: gearbox preset or TOML whose input-shaft speed is estimated.
    #[arg(long, short = 'g', requires = "rpm")]
    pub gearbox: Option<String>,
    /// Without a tach: nominal input speed, r/min (search hint).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Without a tach: order (relative to the input shaft) to track; default the first
    /// stage's mesh order.
    #[arg(long)]
    pub order: Option<f64>,
    /// Samples per revolution of the angle-domain signal.
    #[arg(long, conflicts_with = "max_order")]
    pub samples_per_rev: Option<usize>,
    /// Highest order of interest: samples/rev = the next power of two ≥ 2·max_order/0.8.
    #[arg(long)]
    pub max_order: Option<f64>,
    /// Window of the order spectrum: hann, hamming, flattop, blackmanharris, rectangular.
    #[arg(long, default_value = "hann")]
    pub window: String,
    /// Number of peaks to list.
    #[arg(long, default_value_t = 10)]
    pub peaks: usize,
    /// Write the RPM–order map instead of the order spectrum to `--out` (rows: windows).
    #[arg(long, requires = "out")]
    pub map: bool,
    /// Revolutions per RPM–order map window.
    #[arg(long, default_value_t = 16)]
    pub map_revs: usize,
    /// Write the order spectrum (order, amplitude) as CSV, or with `--map` the map
    /// (time_s, rpm, then one column per order).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Report {
    file: String,
    channel: String,
    reference: String,
    samples_per_rev: usize,
    revolutions: f64,
    rpm_min: f64,
    rpm_max: f64,
    order_resolution: f64,
    peaks: Vec<Peak>,
}

/// Runs `gearscope order`.
pub fn run(a: OrderArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let window: Window = a.window.parse()?;
    let spr = match (a.samples_per_rev, a.max_order) {
        (Some(n), _) => n,
        (None, Some(o)) if o.is_finite() && o > 0.0 => {
            ((2.0 * o / 0.8).ceil() as usize).next_power_of_two().max(4)
        }
        (None, Some(o)) => {
            return Err(Error::invalid("--max-order", format!("must be > 0, got {o}")).into())
        }
        (None, None) => 256,
    };
    let rec = a.input.read.read(&a.input.file)?;
    let sel: ChannelSelector = a.input.channel.parse()?;
    let mut sig = rec.signal(&sel)?;
    if let Some(s) = &a.input.sensitivity {
        sig = sig.apply_sensitivity(&s.parse()?)?;
    }
    let (angle, reference): (ShaftAngle, String) = match (&a.tach_channel, &a.gearbox, a.rpm) {
        (Some(k), _, _) => {
            let tsel: ChannelSelector = k.parse()?;
            let tach = rec.signal(&tsel)?;
            let train = process_tach(&tach, &a.tach.params()?)?;
            (train.angle()?, format!("tach channel {}", tach.name()))
        }
        (None, Some(g), Some(rpm)) => {
            let hz = rpm_to_hz(rpm)?;
            let gb = load(g)?;
            let order = match a.order {
                Some(o) if o.is_finite() && o > 0.0 => o,
                Some(o) => {
                    return Err(Error::invalid("--order", format!("must be > 0, got {o}")).into())
                }
                None => {
                    let k = Kinematics::compute(&gb, hz)?;
                    k.lines()
                        .iter()
                        .find(|l| l.label == "fm1")
                        .map(|l| l.hz / hz)
                        .ok_or_else(|| Error::invalid("--gearbox", "has no mesh"))?
                }
            };
            let est = estimate_speed(&sig, &TachlessParams::new(order, hz))?;
            (
                est.angle()?,
                format!(
                    "tach-less: order {order} of the input shaft of {}, confidence {:.2}",
                    gb.name, est.confidence
                ),
            )
        }
        _ => {
            return Err(Error::invalid(
                "--tach-channel",
                "give --tach-channel K, or --gearbox G with --rpm R",
            )
            .into())
        }
    };
    let mut planner = Planner::new();
    let flag = match a.max_order {
        Some(_) => "--max-order",
        None => "--samples-per-rev",
    };
    let asig = resample_to_angle_with(&mut planner, &sig, &angle, spr, &ResampleOptions::default())
        .map_err(|e| super::common::flag_named(e, "samples_per_rev", flag))?;
    let (t0, t1) = angle.span();
    let mut centred = asig.clone();
    centred.samples = detrend(&asig.samples, Detrend::Constant);
    let spec = order_spectrum_with(&mut planner, &centred, window, AmplitudeScaling::Peak)?;
    let peaks = find_peaks(&spec, a.peaks, Some((0.0, spr as f64 / 2.0)));
    if let Some(path) = &a.out {
        if a.map {
            let m = rpm_order_map(
                &centred,
                &angle,
                &OrderMapParams {
                    revs_per_window: a.map_revs,
                    window,
                    ..OrderMapParams::default()
                },
            )?;
            let names: Vec<String> = m.orders.iter().map(|o| format!("order_{o}")).collect();
            let mut header: Vec<&str> = vec!["time_s", "rpm"];
            header.extend(names.iter().map(|s| s.as_str()));
            let cols: Vec<Vec<f64>> = (0..m.orders.len())
                .map(|k| m.values.iter().map(|row| row[k]).collect())
                .collect();
            let mut refs: Vec<&[f64]> = vec![&m.times_s, &m.rpm];
            refs.extend(cols.iter().map(|c| c.as_slice()));
            write_columns(path, &header, &refs)?;
        } else {
            write_columns(
                path,
                &["order", "amplitude"],
                &[&spec.frequencies, &spec.values],
            )?;
        }
    }
    let report = Report {
        file: a.input.file.display().to_string(),
        channel: sig.name().to_string(),
        reference,
        samples_per_rev: spr,
        revolutions: asig.revolutions(),
        rpm_min: 60.0 * angle.min_hz(t0.max(0.0), t1),
        rpm_max: 60.0 * angle.max_hz(t0.max(0.0), t1),
        order_resolution: spec.resolution,
        peaks,
    };
    match format {
        Format::Json => emit_json(out, &report),
        Format::Text => {
            writeln!(
                out,
                "{}  channel {}  reference: {}",
                report.file, report.channel, report.reference
            )?;
            writeln!(
                out,
                "{} samples/rev, {:.1} revolutions, {:.1}–{:.1} r/min, order resolution {:.5}",
                spr, report.revolutions, report.rpm_min, report.rpm_max, report.order_resolution
            )?;
            writeln!(
                out,
                "\norder spectrum peaks ({window} window, peak amplitude)"
            )?;
            writeln!(out, "  {:>3}  {:>10}  {:>13}", "#", "order", "amplitude")?;
            for (i, p) in report.peaks.iter().enumerate() {
                writeln!(
                    out,
                    "  {:>3}  {:>10.4}  {:>13.6e}",
                    i + 1,
                    p.frequency,
                    p.amplitude
                )?;
            }
            Ok(())
        }
    }
}
