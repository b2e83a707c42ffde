//! `gearscope spectrum FILE`: amplitude spectrum, PSD, Welch or zoom spectrum of one channel,
//! its strongest peaks, and cursors at the kinematic frequencies of a gearbox.

use super::common::{emit_json, hz, parse_band, rpm_to_hz, write_columns, ChannelArgs};
use super::Format;
use clap::{Args, ValueEnum};
use gearscope::gearbox::{load, Kinematics, Line};
use gearscope::spectral::{
    amplitude_spectrum_with, find_peaks, welch_with, zoom_spectrum_with, Average, Detrend, Peak,
    Planner, Scaling, Spectrum, SpectrumKind, WelchParams, Window,
};
use gearscope::Error;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// What the spectrum values mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScalingArg {
    /// Peak amplitude (a sine of amplitude A reads A), signal unit.
    Peak,
    /// RMS amplitude (A/√2), signal unit.
    Rms,
    /// Power spectral density, unit²/Hz (Welch).
    Psd,
    /// Power spectrum, unit² (Welch; a sine reads A²/2).
    Power,
}

/// Arguments of `gearscope spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    #[command(flatten)]
    pub input: ChannelArgs,
    /// Window: hann, hamming, flattop, blackmanharris, rectangular.
    #[arg(long, default_value = "hann")]
    pub window: String,
    /// Scaling of the values.
    #[arg(long, value_enum, default_value_t = ScalingArg::Peak)]
    pub scaling: ScalingArg,
    /// Welch segment length (samples). Default: the whole signal for peak/rms; for psd/power
    /// the largest power of two ≤ min(len, 65536).
    #[arg(long)]
    pub nperseg: Option<usize>,
    /// Welch overlap (samples), default nperseg/2.
    #[arg(long)]
    pub noverlap: Option<usize>,
    /// FFT length ≥ nperseg (zero padding), default nperseg.
    #[arg(long)]
    pub nfft: Option<usize>,
    /// Welch average of the segments: mean or median.
    #[arg(long, default_value = "mean")]
    pub average: String,
    /// Trend removed before the FFT (per segment for Welch): constant, linear or none.
    #[arg(long, default_value = "constant")]
    pub detrend: String,
    /// Only report (and write) the band LO:HI, Hz.
    #[arg(long, value_name = "LO:HI")]
    pub band: Option<String>,
    /// Zoom spectrum (chirp-z) of the band LO:HI at `--points` frequencies.
    #[arg(long, value_name = "LO:HI", conflicts_with_all = ["nperseg", "band"])]
    pub zoom: Option<String>,
    /// Number of zoom frequencies.
    #[arg(long, default_value_t = 2001)]
    pub points: usize,
    /// Number of peaks to list.
    #[arg(long, default_value_t = 10)]
    pub peaks: usize,
    /// Mark the kinematic frequencies of `--gearbox` at `--rpm` and report the line found at each.
    #[arg(long, requires_all = ["gearbox", "rpm"])]
    pub cursors: bool,
    /// Gearbox preset or TOML file (for `--cursors`).
    #[arg(long, short = 'g')]
    pub gearbox: Option<String>,
    /// Input-shaft speed, r/min (for `--cursors`).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Write the spectrum (frequency, value) as CSV to this path (atomically).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A kinematic line and what the spectrum shows there.
#[derive(Debug, Serialize)]
struct Cursor {
    label: String,
    expected_hz: f64,
    /// The strongest local maximum within the search tolerance, if any.
    found_hz: Option<f64>,
    amplitude: Option<f64>,
    /// Peak over the local median floor (±50 bins), dB.
    snr_db: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Report<'a> {
    file: String,
    channel: &'a str,
    unit: String,
    fs: f64,
    samples: usize,
    kind: SpectrumKind,
    window: Window,
    nperseg: usize,
    resolution_hz: f64,
    enbw_hz: f64,
    band: (f64, f64),
    peaks: Vec<Peak>,
    cursors: Vec<Cursor>,
}

fn unknown(kind: &str, name: &str, known: &str) -> anyhow::Error {
    Error::Unknown {
        kind: kind.into(),
        name: name.into(),
        known: known.into(),
    }
    .into()
}

/// Runs `gearscope spectrum`.
pub fn run(a: SpectrumArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let window: Window = a.window.parse()?;
    let average = match a.average.as_str() {
        "mean" => Average::Mean,
        "median" => Average::Median,
        s => return Err(unknown("--average", s, "mean, median")),
    };
    let detrend = match a.detrend.as_str() {
        "constant" => Detrend::Constant,
        "linear" => Detrend::Linear,
        "none" | "false" => Detrend::None,
        s => return Err(unknown("--detrend", s, "constant, linear, none")),
    };
    // Validate cheap arguments before reading a large file.
    let band = a
        .band
        .as_deref()
        .map(|b| parse_band("--band", b))
        .transpose()?;
    let zoom = a
        .zoom
        .as_deref()
        .map(|b| parse_band("--zoom", b))
        .transpose()?;
    let lines: Vec<Line> = match (&a.gearbox, a.rpm) {
        (Some(g), Some(rpm)) => Kinematics::compute(&load(g)?, rpm_to_hz(rpm)?)?.lines(),
        (Some(_), None) | (None, Some(_)) if a.cursors => {
            return Err(Error::invalid("--cursors", "needs both --gearbox and --rpm").into())
        }
        _ => Vec::new(),
    };

    let sig = a.input.signal()?;
    let (x, fs) = (sig.samples(), sig.fs());
    let mut planner = Planner::new();
    let spec: Spectrum = if let Some((lo, hi)) = zoom {
        if hi > fs / 2.0 {
            return Err(Error::invalid(
                "--zoom",
                format!("upper edge {hi} Hz is above fs/2 = {} Hz", fs / 2.0),
            )
            .into());
        }
        zoom_spectrum_with(&mut planner, x, fs, lo, hi, a.points, window)
            .map_err(|e| super::common::flag_named(e, "n_points", "--points"))?
            .to_spectrum()
    } else {
        match (a.scaling, a.nperseg) {
            (ScalingArg::Peak | ScalingArg::Rms, None) => {
                let s = if a.scaling == ScalingArg::Peak {
                    gearscope::spectral::AmplitudeScaling::Peak
                } else {
                    gearscope::spectral::AmplitudeScaling::Rms
                };
                // As scipy.signal.periodogram: the trend (default: the mean) is removed first.
                let xd = gearscope::spectral::detrend(x, detrend);
                amplitude_spectrum_with(&mut planner, &xd, fs, window, s)?
            }
            (scaling, nperseg) => {
                let nperseg = nperseg.unwrap_or_else(|| {
                    let m = x.len().clamp(1, 65536);
                    1usize << (usize::BITS - 1 - m.leading_zeros())
                });
                let params = WelchParams {
                    window,
                    nperseg,
                    noverlap: a.noverlap,
                    nfft: a.nfft,
                    detrend,
                    scaling: if scaling == ScalingArg::Psd {
                        Scaling::Density
                    } else {
                        Scaling::Spectrum
                    },
                    average,
                };
                let mut s = welch_with(&mut planner, x, fs, &params)?;
                // Welch power spectrum → amplitude: a sine of amplitude A reads A²/2 on its bin.
                match scaling {
                    ScalingArg::Peak => {
                        s.values.iter_mut().for_each(|v| *v = (2.0 * *v).sqrt());
                        s.kind = SpectrumKind::AmplitudePeak;
                    }
                    ScalingArg::Rms => {
                        s.values.iter_mut().for_each(|v| *v = v.sqrt());
                        s.kind = SpectrumKind::AmplitudeRms;
                    }
                    _ => {}
                }
                s
            }
        }
    };
    let (lo, hi) = zoom.or(band).unwrap_or((0.0, fs / 2.0));
    let peaks = find_peaks(&spec, a.peaks, Some((lo, hi)));
    let cursors = if a.cursors {
        cursors(&spec, &lines, lo, hi)
    } else {
        Vec::new()
    };

    if let Some(path) = &a.out {
        let (f, v) = spec.band(lo, hi);
        write_columns(path, &["frequency_hz", "value"], &[f, v])?;
    }
    let report = Report {
        file: a.input.file.display().to_string(),
        channel: sig.name(),
        unit: sig.unit().to_string(),
        fs,
        samples: x.len(),
        kind: spec.kind,
        window,
        nperseg: spec.nperseg,
        resolution_hz: spec.resolution,
        enbw_hz: spec.enbw_hz,
        band: (lo, hi),
        peaks,
        cursors,
    };
    match format {
        Format::Json => emit_json(out, &report),
        Format::Text => write_text(&report, out),
    }
}

/// For each kinematic line (and its harmonics) inside [lo, hi], the strongest local maximum
/// within ±max(2 window bins, 0.5 % of the frequency).
fn cursors(spec: &Spectrum, lines: &[Line], lo: f64, hi: f64) -> Vec<Cursor> {
    let bin_w = spec.fs / spec.nperseg as f64;
    let mut v = Vec::new();
    for l in lines {
        if l.hz < lo || l.hz > hi {
            continue;
        }
        let tol = (2.0 * bin_w).max(0.005 * l.hz);
        let found = find_peaks(spec, 1, Some((l.hz - tol, l.hz + tol)))
            .into_iter()
            .next();
        let snr_db = found.map(|p| {
            let k0 = p.bin.saturating_sub(50);
            let k1 = (p.bin + 51).min(spec.values.len());
            let mut local: Vec<f64> = spec.values[k0..k1].to_vec();
            local.sort_by(|a, b| a.total_cmp(b));
            let floor = local[local.len() / 2].max(f64::MIN_POSITIVE);
            let power = matches!(spec.kind, SpectrumKind::Psd | SpectrumKind::PowerSpectrum);
            let ratio = p.raw / floor;
            if power {
                10.0 * ratio.log10()
            } else {
                20.0 * ratio.log10()
            }
        });
        v.push(Cursor {
            label: l.label.clone(),
            expected_hz: l.hz,
            found_hz: found.map(|p| p.frequency),
            amplitude: found.map(|p| p.amplitude),
            snr_db,
        });
    }
    v
}

fn write_text(r: &Report, out: &mut dyn Write) -> anyhow::Result<()> {
    writeln!(
        out,
        "{}  channel {}  fs {} Hz  {} samples ({:.3} s)  unit {}",
        r.file,
        r.channel,
        r.fs,
        r.samples,
        r.samples as f64 / r.fs,
        r.unit
    )?;
    writeln!(
        out,
        "{:?} spectrum, {} window, nperseg {}, bin {} Hz, ENBW {} Hz, band {}–{} Hz",
        r.kind,
        r.window,
        r.nperseg,
        hz(r.resolution_hz),
        hz(r.enbw_hz),
        hz(r.band.0),
        hz(r.band.1)
    )?;
    writeln!(
        out,
        "\npeaks (interpolated frequency, window-corrected amplitude)"
    )?;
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
    if !r.cursors.is_empty() {
        writeln!(
            out,
            "\ncursors (kinematic frequency → strongest line within tolerance)"
        )?;
        writeln!(
            out,
            "  {:<16} {:>12} {:>12} {:>13} {:>8}",
            "line", "expected Hz", "found Hz", "amplitude", "SNR dB"
        )?;
        for c in &r.cursors {
            match (c.found_hz, c.amplitude, c.snr_db) {
                (Some(f), Some(a), Some(s)) => writeln!(
                    out,
                    "  {:<16} {:>12} {:>12} {:>13.6e} {:>8.1}",
                    c.label,
                    hz(c.expected_hz),
                    hz(f),
                    a,
                    s
                )?,
                _ => writeln!(
                    out,
                    "  {:<16} {:>12} {:>12}",
                    c.label,
                    hz(c.expected_hz),
                    "none"
                )?,
            }
        }
    }
    Ok(())
}
