//! `gearscope envelope FILE`: band choice (given or by fast kurtogram), envelope spectrum,
//! its peaks, and the bearing fault table of a gearbox at a given speed.

use super::common::{emit_json, hz, parse_band, rpm_to_hz, write_columns, ChannelArgs};
use super::Format;
use clap::Args;
use gearscope::envelope::{
    bearing_fault_families, envelope_spectrum_with, fast_kurtogram, fault_evidence, shaft_rates,
    EnvelopeParams, EvidenceParams, FaultEvidence,
};
use gearscope::gearbox::{load, Kinematics};
use gearscope::spectral::{find_peaks, Peak, Planner};
use gearscope::Error;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gearscope envelope`.
#[derive(Debug, Args)]
pub struct EnvelopeArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    /// Demodulation band LO:HI, Hz (default: the whole signal, or --kurtogram).
    #[arg(long, value_name = "LO:HI", conflicts_with = "kurtogram")]
    pub band: Option<String>,
    /// Choose the band by Antoni's fast kurtogram.
    #[arg(long)]
    pub kurtogram: bool,
    /// Kurtogram levels (default min(log2(len) − 7, 7)).
    #[arg(long, requires = "kurtogram")]
    pub nlevel: Option<usize>,
    /// Butterworth order of the band-pass.
    #[arg(long, default_value_t = 4)]
    pub order: usize,
    /// Gearbox preset or TOML file whose [[bearing]] entries give the fault frequencies.
    #[arg(long, short = 'g', requires = "rpm")]
    pub gearbox: Option<String>,
    /// Input-shaft speed, r/min.
    #[arg(long, requires = "gearbox")]
    pub rpm: Option<f64>,
    /// Family-wise significance level of the fault flags (Bonferroni over the families).
    #[arg(long, default_value_t = 0.01)]
    pub alpha: f64,
    /// Number of envelope-spectrum peaks to list.
    #[arg(long, default_value_t = 10)]
    pub peaks: usize,
    /// Only list peaks (and write) up to this frequency, Hz (default 500 or fs/2).
    #[arg(long)]
    pub fmax: Option<f64>,
    /// Write the envelope spectrum (frequency, amplitude) as CSV (atomically).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct KurtogramSummary {
    nlevel: usize,
    best_level: f64,
    best_kurtosis: f64,
    fc_hz: f64,
    bandwidth_hz: f64,
}

#[derive(Debug, Serialize)]
struct Report<'a> {
    file: String,
    channel: &'a str,
    fs: f64,
    samples: usize,
    band: Option<(f64, f64)>,
    order: usize,
    kurtogram: Option<KurtogramSummary>,
    resolution_hz: f64,
    peaks: Vec<Peak>,
    alpha: f64,
    faults: Vec<FaultEvidence>,
}

/// Runs `gearscope envelope`.
pub fn run(a: EnvelopeArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let band = a
        .band
        .as_deref()
        .map(|b| parse_band("--band", b))
        .transpose()?;
    let mut known = Vec::new();
    let families = match (&a.gearbox, a.rpm) {
        (Some(g), Some(rpm)) => {
            let k = Kinematics::compute(&load(g)?, rpm_to_hz(rpm)?)?;
            if k.bearings.is_empty() {
                return Err(
                    Error::invalid("--gearbox", format!("`{g}` has no [[bearing]]")).into(),
                );
            }
            known = shaft_rates(&k);
            bearing_fault_families(&k)
        }
        _ => Vec::new(),
    };
    let evidence = EvidenceParams {
        alpha: a.alpha,
        ..EvidenceParams::default()
    };
    if !(a.alpha > 0.0 && a.alpha < 1.0) {
        return Err(
            Error::invalid("--alpha", format!("must be in (0, 1), got {}", a.alpha)).into(),
        );
    }
    let sig = a.input.signal()?;
    let (x, fs) = (sig.samples(), sig.fs());
    if let Some((_, hi)) = band {
        if hi > fs / 2.0 {
            return Err(Error::invalid(
                "--band",
                format!("upper edge {hi} Hz is above fs/2 = {} Hz", fs / 2.0),
            )
            .into());
        }
    }
    let (band, kurt) = if a.kurtogram {
        let max = ((x.len().max(2) as f64).log2().floor() as usize).saturating_sub(7);
        let nlevel = a.nlevel.unwrap_or(max.min(7));
        let k = fast_kurtogram(x, fs, nlevel)?;
        (
            Some(k.best_band()),
            Some(KurtogramSummary {
                nlevel,
                best_level: k.best_level,
                best_kurtosis: k.best_kurtosis,
                fc_hz: k.fc,
                bandwidth_hz: k.bandwidth,
            }),
        )
    } else {
        (band, None)
    };
    let params = EnvelopeParams {
        band,
        order: a.order,
        ..EnvelopeParams::default()
    };
    let mut planner = Planner::new();
    let spec = envelope_spectrum_with(&mut planner, x, fs, &params)?;
    let fmax = a.fmax.unwrap_or(500.0).min(fs / 2.0);
    let peaks = find_peaks(&spec, a.peaks, Some((spec.resolution, fmax)));
    let faults = fault_evidence(&spec, &families, &known, &evidence)?;
    if let Some(path) = &a.out {
        let (f, v) = spec.band(0.0, fmax);
        write_columns(path, &["frequency_hz", "envelope_amplitude"], &[f, v])?;
    }
    let report = Report {
        file: a.input.file.display().to_string(),
        channel: sig.name(),
        fs,
        samples: x.len(),
        band,
        order: a.order,
        kurtogram: kurt,
        resolution_hz: spec.resolution,
        peaks,
        alpha: a.alpha,
        faults,
    };
    match format {
        Format::Json => emit_json(out, &report),
        Format::Text => write_text(&report, out),
    }
}

fn write_text(r: &Report, out: &mut dyn Write) -> anyhow::Result<()> {
    writeln!(
        out,
        "{}  channel {}  fs {} Hz  {} samples ({:.3} s)",
        r.file,
        r.channel,
        r.fs,
        r.samples,
        r.samples as f64 / r.fs
    )?;
    if let Some(k) = &r.kurtogram {
        writeln!(
            out,
            "kurtogram ({} levels): best level {:.1}, kurtosis {:.2}, fc {} Hz, bandwidth {} Hz",
            k.nlevel,
            k.best_level,
            k.best_kurtosis,
            hz(k.fc_hz),
            hz(k.bandwidth_hz)
        )?;
    }
    match r.band {
        Some((lo, hi)) => writeln!(
            out,
            "band {}–{} Hz (Butterworth order {}, zero phase); envelope bin {} Hz",
            hz(lo),
            hz(hi),
            r.order,
            hz(r.resolution_hz)
        )?,
        None => writeln!(
            out,
            "no band-pass (whole signal); envelope bin {} Hz",
            hz(r.resolution_hz)
        )?,
    }
    writeln!(out, "\nenvelope spectrum peaks")?;
    writeln!(out, "  {:>3}  {:>12}  {:>13}", "#", "Hz", "amplitude")?;
    for (i, p) in r.peaks.iter().enumerate() {
        writeln!(
            out,
            "  {:>3}  {:>12}  {:>13.6e}",
            i + 1,
            hz(p.frequency),
            p.amplitude
        )?;
    }
    if !r.faults.is_empty() {
        writeln!(
            out,
            "\nbearing faults (flagged first, strongest lines first; flagged: p < {} / {} families)",
            r.alpha,
            r.faults.len()
        )?;
        writeln!(
            out,
            "  {:<12} {:<6} {:>12} {:>12} {:>8} {:>10} {:>8}",
            "bearing", "fault", "expected Hz", "found Hz", "score", "p-value", "flagged"
        )?;
        for f in &r.faults {
            writeln!(
                out,
                "  {:<12} {:<6} {:>12} {:>12} {:>8.2} {:>10.2e} {:>8}",
                f.bearing,
                f.kind.name(),
                hz(f.expected_hz),
                f.found_hz.map_or("-".into(), hz),
                f.score,
                f.p_value,
                if f.flagged { "YES" } else { "no" }
            )?;
        }
    }
    Ok(())
}
