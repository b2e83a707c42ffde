//! `gearscope indicators FILE`: condition indicators of one gear (RMS … NA4, NB4, ER), over a
//! run ensemble of consecutive records.

use super::common::{emit_json, ChannelArgs};
use super::tsa::AngleArgs;
use super::Format;
use clap::Args;
use gearscope::indicators::{IndicatorParams, Indicators, RunEnsemble};
use gearscope::order::AngleSignal;
use gearscope::tsa::{time_synchronous_average_weighted, GearSignalParams, RevolutionWeights};
use gearscope::Error;
use std::io::Write;

/// Arguments of `gearscope indicators`.
#[derive(Debug, Args)]
pub struct IndicatorsArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    #[command(flatten)]
    pub angle: AngleArgs,
    /// Teeth of the gear on the averaged shaft.
    #[arg(long)]
    pub teeth: u32,
    /// Samples per revolution of the TSA.
    #[arg(long, default_value_t = 256)]
    pub samples_per_rev: usize,
    /// Weights of the averaged revolutions: `uniform` (the textbook TSA) or `hann` (no false
    /// impulse at angle 0 from lines not synchronous with the shaft; see `gearscope tsa`).
    #[arg(long, default_value_t = RevolutionWeights::Uniform)]
    pub weights: RevolutionWeights,
    /// Split the record into this many consecutive records (one TSA each), forming the NA4/NB4
    /// run ensemble.
    #[arg(long, default_value_t = 1)]
    pub records: usize,
    /// Shaft orders 1..K treated as regular.
    #[arg(long, default_value_t = 1)]
    pub shaft_orders: usize,
    /// Sidebands ±1..±S removed for the difference signal.
    #[arg(long, default_value_t = 1)]
    pub sidebands: usize,
}

/// Runs `gearscope indicators`.
pub fn run(a: IndicatorsArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    if a.records == 0 {
        return Err(Error::invalid("--records", "must be ≥ 1").into());
    }
    let (x, ratio) = a.angle.angle_signal(&a.input)?;
    let p = IndicatorParams {
        gear: GearSignalParams {
            mesh_teeth: a.teeth,
            shaft_orders: a.shaft_orders,
            sidebands: a.sidebands,
        },
        nb4_half_width: None,
    };
    // Each record needs two whole revolutions of the shaft for its TSA (`--records 10⁹`
    // reserved 88 GB before this check).
    let most = (x.revolutions() * ratio / 2.0).floor().max(0.0) as usize;
    // (one record too short for a TSA is the TSA's error, naming the record)
    if a.records > most.max(1) {
        return Err(Error::invalid(
            "--records",
            format!(
                "{} records of {:.1} shaft revolutions leave fewer than the 2 each TSA needs: \
                 at most {most}",
                a.records,
                x.revolutions() * ratio
            ),
        )
        .into());
    }
    let per = x.samples.len() / a.records;
    let mut run = RunEnsemble::new();
    let mut rows: Vec<Indicators> = Vec::with_capacity(a.records);
    for k in 0..a.records {
        let part = AngleSignal {
            samples: x.samples[k * per..(k + 1) * per].to_vec(),
            samples_per_rev: x.samples_per_rev,
            start_rev: x.start_rev + (k * per) as f64 / x.samples_per_rev as f64,
            unit: x.unit,
        };
        let t = time_synchronous_average_weighted(&part, ratio, a.samples_per_rev, a.weights)
            .map_err(|e| super::common::flag_named(e, "samples_per_rev", "--samples-per-rev"))?;
        rows.push(run.record(&t.average, &p)?);
    }
    match format {
        Format::Json => emit_json(out, &rows),
        Format::Text => {
            writeln!(out, "record      rms     peak      CF  kurt    FM0    FM4    M6A     M8A    NA4    NB4     ER")?;
            for (k, i) in rows.iter().enumerate() {
                writeln!(
                    out,
                    "{k:>6} {:>8.3e} {:>8.3e} {:>7.3} {:>5.2} {:>6.3} {:>6.3} {:>6.2} {:>7.1} {:>6.3} {:>6.3} {:>6.3}",
                    i.rms, i.peak, i.crest_factor, i.kurtosis, i.fm0, i.fm4, i.m6a, i.m8a, i.na4, i.nb4, i.energy_ratio
                )?;
            }
            Ok(())
        }
    }
}
