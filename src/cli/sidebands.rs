//! `gearscope sidebands FILE --gearbox G (--rpm R | --tach-channel K)`: sideband families
//! around the mesh harmonics of every stage, classified against the planetary line model,
//! with SER. With `--rpm` the spectrum is in Hz; with `--tach-channel` the signal is
//! order-tracked from the tach (src/order) and the analysis runs on the order spectrum, every
//! frequency in orders of the input shaft.

use super::common::{emit_json, rpm_to_hz, ChannelArgs};
use super::Format;
use clap::Args;
use gearscope::gearbox::{load, Kinematics};
use gearscope::io::ChannelSelector;
use gearscope::order::{
    order_spectrum, process_tach, resample_to_angle, ResampleOptions, TachParams,
};
use gearscope::sideband::{
    families_for_stage, sideband_energy_ratio, sideband_families, SidebandParams, SidebandReport,
};
use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
use gearscope::{Error, Signal};
use serde::Serialize;
use std::io::Write;

/// Arguments of `gearscope sidebands`.
#[derive(Debug, Args)]
pub struct SidebandsArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    /// Gearbox preset or TOML file.
    #[arg(long, short = 'g')]
    pub gearbox: String,
    /// Input-shaft speed, r/min (time spectrum, Hz).
    #[arg(long, conflicts_with = "tach_channel")]
    pub rpm: Option<f64>,
    /// Channel of the input-shaft tach: order-track and analyse the order spectrum (lines
    /// searched within ±1 order bin, the speed being known).
    #[arg(long)]
    pub tach_channel: Option<String>,
    /// Tach pulses per revolution.
    #[arg(long, default_value_t = 1)]
    pub ppr: usize,
    /// Samples per input-shaft revolution of the order-tracked signal (default: a power of
    /// two ≥ 2.56 × the highest order analysed).
    #[arg(long)]
    pub resample_per_rev: Option<usize>,
    /// Mesh harmonics l = 1…L.
    #[arg(long, default_value_t = 3)]
    pub harmonics: u32,
    /// Per-line significance level.
    #[arg(long, default_value_t = 0.01)]
    pub alpha: f64,
}

#[derive(Serialize)]
struct StageReport {
    /// `Hz` (time spectrum, `--rpm`) or `orders` (order spectrum, `--tach-channel`): the unit
    /// of every frequency below.
    axis: &'static str,
    /// Input-shaft speed, r/min (the tach's mean when order-tracked).
    input_rpm: f64,
    stage: usize,
    mesh_hz: f64,
    ser_carrier: Option<f64>,
    report: SidebandReport,
}

/// Runs `gearscope sidebands`.
pub fn run(args: SidebandsArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let gb = load(&args.gearbox)?;
    let sig = args.input.signal()?;
    let x = sig.samples();
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    // Order tracking removes the speed uncertainty: lines sit at known orders, so the search
    // is ±1 bin (speed_tol_rel = 0) on the order spectrum.
    let params = SidebandParams {
        harmonics: args.harmonics,
        alpha: args.alpha,
        speed_tol_rel: if args.tach_channel.is_some() {
            0.0
        } else {
            SidebandParams::default().speed_tol_rel
        },
        ..Default::default()
    };
    let (k, s, axis, input_rpm) = match (&args.tach_channel, args.rpm) {
        (None, Some(rpm)) => {
            let k = Kinematics::compute(&gb, rpm_to_hz(rpm)?)?;
            let s = amplitude_spectrum(&x, sig.fs(), Window::Hann, AmplitudeScaling::Peak)?;
            (k, s, "Hz", rpm)
        }
        (Some(ch), _) => {
            // Kinematics at 1 Hz input: every rate is in orders of the input shaft.
            let k = Kinematics::compute(&gb, 1.0)?;
            let rec = args.input.read.read(&args.input.file)?;
            let sel: ChannelSelector = ch.parse()?;
            let tach = rec.signal(&sel)?;
            let tp = TachParams {
                pulses_per_rev: args.ppr,
                ..TachParams::default()
            };
            let angle = process_tach(&tach, &tp)?.angle()?;
            let spr = match args.resample_per_rev {
                Some(n) => n,
                None => default_samples_per_rev(&k, &params)?,
            };
            let demeaned = Signal::new(x, sig.fs(), sig.unit())?;
            let a = resample_to_angle(&demeaned, &angle, spr, &ResampleOptions::default())
                .map_err(|e| {
                    super::common::flag_named(e, "samples_per_rev", "--resample-per-rev")
                })?;
            let s = order_spectrum(&a, Window::Hann, AmplitudeScaling::Peak)?;
            let (t0, t1) = angle.span();
            let rpm = 60.0 * (angle.revolutions_at(t1) - angle.revolutions_at(t0)) / (t1 - t0);
            (k, s, "orders", rpm)
        }
        (None, None) => {
            return Err(Error::invalid("--rpm", "give --rpm or --tach-channel").into());
        }
    };
    let mut stages = Vec::new();
    for i in 0..k.stages.len() {
        let (fm, fams, model) = families_for_stage(&k, i)?;
        let report = sideband_families(&s, fm, &fams, model.as_ref(), &params)?;
        let ser_carrier = fams
            .first()
            .and_then(|f| sideband_energy_ratio(&s, fm, f.spacing_hz, 6).ok())
            .map(|r| r.ratio);
        stages.push(StageReport {
            axis,
            input_rpm,
            stage: i + 1,
            mesh_hz: fm,
            ser_carrier,
            report,
        });
    }
    // No stage with a mesh harmonic in the spectrum (`sideband_families` leaves out a mesh
    // within 4 bins of DC and harmonics above the top): the speed cannot be this record's
    // (measured before: `--rpm 1e-300` reported every family of a 0 Hz "mesh" significant).
    if stages.iter().all(|st| st.report.harmonics.is_empty()) {
        let flag = if args.tach_channel.is_some() {
            "--tach-channel"
        } else {
            "--rpm"
        };
        let list = |v: &mut dyn Iterator<Item = f64>| {
            v.map(gearscope::text::decimal)
                .collect::<Vec<_>>()
                .join(", ")
        };
        return Err(Error::invalid(
            flag,
            format!(
                "no stage's mesh ({} {axis}) lies between 4 bins ({} {axis}) and the \
                 spectrum's top ({} {axis}): the speed is wrong for this gearbox or record",
                list(&mut stages.iter().map(|st| st.mesh_hz)),
                gearscope::text::decimal(4.0 * s.resolution),
                gearscope::text::decimal(s.frequencies.last().copied().unwrap_or(0.0))
            ),
        )
        .into());
    }
    let unit = axis;
    match format {
        Format::Json => emit_json(out, &stages),
        Format::Text => {
            for st in &stages {
                writeln!(
                    out,
                    "stage {}: fm = {:.4} {unit}, SER(first family) = {}",
                    st.stage,
                    st.mesh_hz,
                    st.ser_carrier.map_or("-".into(), |v| format!("{v:.4}"))
                )?;
                for h in &st.report.harmonics {
                    writeln!(
                        out,
                        "  {}·fm: {:.4} {unit}, amplitude {:.4e}, p {:.2e}",
                        h.l, h.refined_hz, h.amplitude, h.p_value
                    )?;
                    for f in &h.families {
                        writeln!(
                            out,
                            "    {:<14} {:>10.4} {unit}  significant {:>2}  unexpected {:>2}  Fisher p {:.2e}  asym {:.3}",
                            f.name, f.spacing_hz, f.n_significant, f.n_unexpected, f.fisher_p, f.asymmetry
                        )?;
                    }
                }
            }
            Ok(())
        }
    }
}

/// Samples per revolution for the order spectrum: the next power of two ≥ 2.56 × the highest
/// order analysed (L·fm plus six of the widest family spacing, over every stage), at least 64.
fn default_samples_per_rev(k: &Kinematics, p: &SidebandParams) -> anyhow::Result<usize> {
    let mut top: f64 = 0.0;
    for i in 0..k.stages.len() {
        let (fm, fams, _) = families_for_stage(k, i)?;
        let widest = fams.iter().map(|f| f.spacing_hz).fold(0.0, f64::max);
        top = top.max(p.harmonics as f64 * fm + p.n_sidebands as f64 * widest);
    }
    let need = (2.56 * top / k.input_hz).ceil();
    if !(need.is_finite() && need < (1u64 << 20) as f64) {
        return Err(Error::invalid(
            "--resample-per-rev",
            format!("the highest order analysed ({top}) needs too many samples per revolution"),
        )
        .into());
    }
    Ok((need as usize).next_power_of_two().max(64))
}
