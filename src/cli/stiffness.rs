//! `gearscope stiffness`: time-varying mesh stiffness of one mesh of a gearbox stage.
//!
//! Thin shell over [`gearscope::sim::stiffness`]: loads the gearbox, builds the pair, computes
//! the faulty and the healthy curve over one revolution of the faulted gear, and prints a
//! summary (text or JSON) and optionally the curve as CSV.

use anyhow::Context;
use gearscope::sim::stiffness::{
    mesh_stiffness, GearPair, MeshKind, StiffnessReduction, ToothFault,
};
use std::path::PathBuf;

/// Arguments of `gearscope stiffness`.
#[derive(Debug, clap::Args)]
pub struct StiffnessArgs {
    /// Gearbox: a preset name (e.g. xiao2020) or a TOML file.
    #[arg(long)]
    pub gearbox: String,
    /// Stage number, 1-based.
    #[arg(long, default_value_t = 1)]
    pub stage: usize,
    /// Mesh: sun-planet, planet-ring or pair.
    #[arg(long, default_value = "sun-planet")]
    pub mesh: MeshKind,
    /// Fault, repeatable: `crack:member=sun,depth=1.8mm,angle=60deg,tooth=0` or
    /// `wear:member=planet,depth=0.2mm`.
    #[arg(long = "fault", value_name = "SPEC")]
    pub faults: Vec<ToothFault>,
    /// Samples per mesh cycle.
    #[arg(long, default_value_t = 100, value_name = "N")]
    pub samples_per_mesh: usize,
    /// Face width (mm) used when the gearbox description gives none.
    #[arg(long, default_value_t = 20.0, value_name = "MM")]
    pub face_width_mm: f64,
    /// Leave out the Sainsot fillet-foundation compliance.
    #[arg(long)]
    pub no_fillet: bool,
    /// Write the curve to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Runs `gearscope stiffness`.
pub fn run(
    a: StiffnessArgs,
    format: super::Format,
    out: &mut dyn std::io::Write,
) -> anyhow::Result<()> {
    let gb = gearscope::gearbox::load(&a.gearbox)
        .with_context(|| format!("loading gearbox `{}`", a.gearbox))?;
    let mut pair = GearPair::from_gearbox(&gb, a.stage, a.mesh, a.face_width_mm * 1e-3)?;
    pair.fillet_foundation = !a.no_fillet;
    let k = mesh_stiffness(&pair, &a.faults, a.samples_per_mesh)?;
    let healthy = mesh_stiffness(&pair, &[], a.samples_per_mesh)?;
    let red = StiffnessReduction::between(&healthy, &k)?;
    let k_healthy: Vec<f64> = k
        .angle_mesh_cycles
        .iter()
        .map(|&x| healthy.k_at(x))
        .collect();

    if let Some(path) = &a.out {
        let pairs: Vec<f64> = k.pairs_in_contact.iter().map(|&n| n as f64).collect();
        let cracked: Vec<f64> = k
            .cracked_in_contact
            .iter()
            .map(|&c| f64::from(u8::from(c)))
            .collect();
        gearscope::io::write_csv(
            path.as_path(),
            &[
                "angle_mesh_cycles",
                "k_n_per_m",
                "k_healthy_n_per_m",
                "pairs_in_contact",
                "cracked_in_contact",
                "wear_separation_m",
            ],
            &[
                &k.angle_mesh_cycles,
                &k.k,
                &k_healthy,
                &pairs,
                &cracked,
                &k.wear_separation_m,
            ],
        )
        .with_context(|| format!("writing {}", path.display()))?;
    }

    let faults: Vec<String> = a.faults.iter().map(ToString::to_string).collect();
    match format {
        super::Format::Json => {
            let v = serde_json::json!({
                "gearbox": gb.name,
                "stage": a.stage,
                "gear1": { "name": pair.gear1.name, "teeth": pair.gear1.teeth },
                "gear2": { "name": pair.gear2.name, "teeth": pair.gear2.teeth },
                "face_width_m": pair.face_width_m,
                "fillet_foundation": pair.fillet_foundation,
                "faults": faults,
                "contact_ratio": k.contact_ratio,
                "span_mesh_cycles": k.span_mesh_cycles,
                "samples_per_mesh": k.samples_per_mesh,
                "k_mean_n_per_m": k.mean,
                "k_min_n_per_m": k.min,
                "k_max_n_per_m": k.max,
                "k_healthy_mean_n_per_m": healthy.mean,
                "reduction_max_pct": red.max_pct,
                "reduction_mean_pct": red.mean_pct,
                "reduction_engaged_mean_pct": red.engaged_mean_pct,
                "backlash_increase_mean_m": k.mean_backlash_increase(),
                "out": a.out.as_ref().map(|p| p.display().to_string()),
            });
            super::common::emit_json(out, &v)?;
        }
        super::Format::Text => {
            writeln!(
                out,
                "{} stage {}: {} ({} teeth) – {} ({} teeth), face width {} mm{}",
                gb.name,
                a.stage,
                pair.gear1.name,
                pair.gear1.teeth,
                pair.gear2.name,
                pair.gear2.teeth,
                pair.face_width_m * 1e3,
                if pair.fillet_foundation {
                    ""
                } else {
                    ", no fillet term"
                }
            )?;
            writeln!(out, "contact ratio      {:.4}", k.contact_ratio)?;
            writeln!(
                out,
                "span               {} mesh cycles × {} samples",
                k.span_mesh_cycles, k.samples_per_mesh
            )?;
            writeln!(
                out,
                "k mean / min / max {:.4e} / {:.4e} / {:.4e} N/m",
                k.mean, k.min, k.max
            )?;
            if !faults.is_empty() {
                writeln!(out, "faults             {}", faults.join("; "))?;
                writeln!(out, "healthy mean       {:.4e} N/m", healthy.mean)?;
                writeln!(
                    out,
                    "reduction          max {:.2} %, mean {:.3} %, over the engagement {:.2} %",
                    red.max_pct, red.mean_pct, red.engaged_mean_pct
                )?;
                let bl = k.mean_backlash_increase();
                if bl > 0.0 {
                    writeln!(
                        out,
                        "backlash increase  {:.4} mm (mean, transverse)",
                        bl * 1e3
                    )?;
                }
            }
            if let Some(p) = &a.out {
                writeln!(out, "wrote              {}", p.display())?;
            }
        }
    }
    Ok(())
}
