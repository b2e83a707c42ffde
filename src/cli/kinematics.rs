//! `gearscope kinematics --gearbox G --rpm R`.

use super::common::{emit_json, hz, rpm_to_hz};
use super::Format;
use clap::Args;
use gearscope::gearbox::{load, Kinematics, StageKinematics};
use std::io::Write;

/// Arguments of `gearscope kinematics`.
#[derive(Debug, Args)]
pub struct KinematicsArgs {
    /// Preset name or path to a gearbox TOML file.
    #[arg(long, short = 'g')]
    pub gearbox: String,
    /// Input-shaft speed, r/min.
    #[arg(long)]
    pub rpm: f64,
}

/// Runs `gearscope kinematics`.
pub fn run(a: KinematicsArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let g = load(&a.gearbox)?;
    let k = Kinematics::compute(&g, rpm_to_hz(a.rpm)?)?;
    match format {
        Format::Json => emit_json(out, &k),
        Format::Text => write_text(&k, out),
    }
}

fn write_text(k: &Kinematics, out: &mut dyn Write) -> anyhow::Result<()> {
    writeln!(
        out,
        "gearbox {}  input {} Hz ({} r/min)",
        k.gearbox,
        hz(k.input_hz),
        k.input_hz * 60.0
    )?;
    writeln!(out, "\nshafts (signed: + = input sense)")?;
    for s in &k.shafts {
        writeln!(
            out,
            "  {:>2}  {:<28} {:>12} Hz {:>12.3} r/min",
            s.index,
            s.name,
            hz(s.hz),
            s.hz * 60.0
        )?;
    }
    for st in &k.stages {
        match st {
            StageKinematics::Parallel(p) => {
                writeln!(out, "\nstage {} parallel", p.stage)?;
                writeln!(out, "  mesh frequency           {:>12} Hz", hz(p.mesh_hz))?;
                writeln!(
                    out,
                    "  hunting-tooth frequency  {:>12} Hz",
                    hz(p.hunting_tooth_hz)
                )?;
            }
            StageKinematics::Planetary(p) => {
                writeln!(
                    out,
                    "\nstage {} planetary, {} planets, meshes {:?}",
                    p.stage, p.planets, p.phasing
                )?;
                writeln!(out, "  sun                      {:>12} Hz", hz(p.sun_hz))?;
                writeln!(
                    out,
                    "  carrier                  {:>12} Hz ({:.3} r/min)",
                    hz(p.carrier_hz),
                    p.carrier_hz * 60.0
                )?;
                writeln!(out, "  ring                     {:>12} Hz", hz(p.ring_hz))?;
                writeln!(out, "  mesh frequency           {:>12} Hz", hz(p.mesh_hz))?;
                writeln!(
                    out,
                    "  planet pass              {:>12} Hz",
                    hz(p.planet_pass_hz)
                )?;
                writeln!(
                    out,
                    "  sun fault (N fm/Zs)      {:>12} Hz",
                    hz(p.sun_fault_hz)
                )?;
                writeln!(
                    out,
                    "  ring fault (N fm/Zr)     {:>12} Hz",
                    hz(p.ring_fault_hz)
                )?;
                for (i, r) in p.planet_rows.iter().enumerate() {
                    writeln!(
                        out,
                        "  planet row {} ({} teeth): spin {} Hz abs, {} Hz rel. carrier; fault {} Hz (one flank), {} Hz (both)",
                        i + 1,
                        r.teeth,
                        hz(r.absolute_hz),
                        hz(r.relative_hz),
                        hz(r.fault_one_flank_hz),
                        hz(r.fault_both_flanks_hz)
                    )?;
                }
                let ht: Vec<String> = p.hunting_tooth_hz.iter().map(|v| hz(*v)).collect();
                writeln!(out, "  hunting-tooth (per mesh) {} Hz", ht.join(", "))?;
            }
        }
    }
    if !k.bearings.is_empty() {
        writeln!(out, "\nbearings")?;
        writeln!(
            out,
            "  {:<12} {:>5} {:>10} {:>10} {:>10} {:>10}",
            "bearing", "shaft", "FTF", "BPFO", "BPFI", "BSF"
        )?;
        for b in &k.bearings {
            let f = &b.frequencies;
            writeln!(
                out,
                "  {:<12} {:>5} {:>10} {:>10} {:>10} {:>10}",
                b.name,
                b.shaft,
                hz(f.ftf),
                hz(f.bpfo),
                hz(f.bpfi),
                hz(f.bsf)
            )?;
        }
    }
    Ok(())
}
