//! `gearscope simulate`: a labelled synthetic recording from the planetary model.

use super::common::emit_json;
use super::Format;
use clap::Args;
use gearscope::gearbox::load;
use gearscope::io::{write_atomic, write_csv, write_wav, WavSampleFormat};
use gearscope::sim::{simulate, Fault, SimulationConfig};
use gearscope::Error;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

/// Arguments of `gearscope simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Gearbox preset or TOML file (its first planetary stage is simulated).
    #[arg(long, short = 'g')]
    pub gearbox: String,
    /// Input-shaft speed, r/min.
    #[arg(long)]
    pub rpm: f64,
    /// Input-shaft torque, N·m [default: the gearbox's nominal input torque — xiao2020 30,
    /// dds 7.61, helicopter 18 737 N·m (the papers' operating points), else 30 N·m scaled
    /// with the module² from 2.25 mm].
    #[arg(long)]
    pub torque: Option<f64>,
    /// Recorded duration, s.
    #[arg(long, default_value_t = 1.0)]
    pub duration: f64,
    /// Output sample rate, Hz.
    #[arg(long, default_value_t = 51200.0)]
    pub fs: f64,
    /// Fault, repeatable: `crack:member=sun,depth=1.8mm,angle=60deg`, `wear:member=planet1,depth=0.2mm`,
    /// `misalign:tilt=0.3deg,offset=0.3mm`.
    #[arg(long = "fault", value_name = "SPEC")]
    pub faults: Vec<String>,
    /// Additive white-noise SNR, dB (default: no noise).
    #[arg(long)]
    pub snr: Option<f64>,
    /// Seed of every random draw (same seed, same bytes).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Extra channels: component velocities, e.g. `sun,planet1,ring` (vx, vy, vu each, m/s);
    /// `mesh` adds every mesh contact force (N): `mesh.sun1..N`, `mesh.ring1..N`, `mesh.stageK`.
    #[arg(long, value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// Discarded start-up time, s.
    #[arg(long, default_value_t = 0.1)]
    pub warmup: f64,
    /// Integration step bound ω_max·h (RK4; smaller is more accurate and slower).
    #[arg(long, default_value_t = 2.0)]
    pub max_omega_h: f64,
    /// Output file: `.wav` (float32) or `.csv`; a JSON sidecar `FILE.json` holds the ground truth.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `gearscope simulate`.
pub fn run(a: SimulateArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let ext = a
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let wav = match ext.as_deref() {
        Some("wav") => true,
        Some("csv") => false,
        _ => {
            return Err(Error::invalid(
                "--out",
                format!("`{}`: expected a .wav or .csv file", a.out.display()),
            )
            .into())
        }
    };
    let mut cfg = SimulationConfig::new(load(&a.gearbox)?);
    cfg.rpm = a.rpm;
    cfg.torque_nm = a
        .torque
        .unwrap_or_else(|| gearscope::sim::nominal_torque_nm(&cfg.gearbox));
    cfg.duration_s = a.duration;
    cfg.fs = a.fs;
    cfg.faults = a
        .faults
        .iter()
        .map(|f| f.parse::<Fault>())
        .collect::<Result<_, _>>()?;
    cfg.snr_db = a.snr;
    cfg.seed = a.seed;
    cfg.outputs = a.outputs.clone();
    cfg.warmup_s = a.warmup;
    cfg.max_omega_h = a.max_omega_h;
    let tty = std::io::stderr().is_terminal();
    let mut last = -1i64;
    let mut progress = |f: f64| {
        let pct = (f * 100.0) as i64;
        if tty && pct != last {
            last = pct;
            eprint!("\rsimulating {pct:3}%");
            if pct >= 100 {
                eprintln!();
            }
        }
    };
    let sim = simulate(&cfg, &mut progress)?;
    let cols: Vec<&[f64]> = sim.channels.iter().map(|c| c.as_slice()).collect();
    if wav {
        write_wav(&a.out, &cols, cfg.fs, WavSampleFormat::Float32)?;
    } else {
        let names: Vec<&str> = sim.truth.channels.iter().map(|s| s.as_str()).collect();
        write_csv(&a.out, &names, &cols)?;
    }
    let sidecar = sidecar_path(&a.out);
    let json = serde_json::to_vec_pretty(&sim.truth)?;
    write_atomic(&sidecar, |w| w.write_all(&json))?;
    let summary = serde_json::json!({
        "out": a.out.display().to_string(),
        "sidecar": sidecar.display().to_string(),
        "samples": sim.channels[0].len(),
        "channels": sim.truth.channels,
        "label": sim.truth.label,
        "step_s": sim.truth.step_s,
        "mean_mesh_force_n": sim.truth.mean_mesh_force_n,
    });
    match format {
        Format::Json => emit_json(out, &summary),
        Format::Text => {
            writeln!(
                out,
                "wrote {} ({} samples × {} channels: {}) and {}",
                a.out.display(),
                sim.channels[0].len(),
                sim.channels.len(),
                sim.truth.channels.join(", "),
                sidecar.display()
            )?;
            writeln!(
                out,
                "label {}  step {:.3e} s",
                sim.truth.label, sim.truth.step_s
            )?;
            Ok(())
        }
    }
}

/// `rec.wav` → `rec.json`.
pub fn sidecar_path(p: &Path) -> PathBuf {
    p.with_extension("json")
}
