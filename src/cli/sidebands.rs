//! `gearscope sidebands FILE --gearbox G --rpm R`: sideband families around the mesh
//! harmonics of every stage, classified against the planetary line model, with SER.

use super::common::{emit_json, rpm_to_hz, ChannelArgs};
use super::Format;
use clap::Args;
use gearscope::gearbox::{load, Kinematics};
use gearscope::sideband::{
    families_for_stage, sideband_energy_ratio, sideband_families, SidebandParams, SidebandReport,
};
use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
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
    /// Input-shaft speed, r/min.
    #[arg(long)]
    pub rpm: f64,
    /// Mesh harmonics l = 1…L.
    #[arg(long, default_value_t = 3)]
    pub harmonics: u32,
    /// Per-line significance level.
    #[arg(long, default_value_t = 0.01)]
    pub alpha: f64,
}

#[derive(Serialize)]
struct StageReport {
    stage: usize,
    mesh_hz: f64,
    ser_carrier: Option<f64>,
    report: SidebandReport,
}

/// Runs `gearscope sidebands`.
pub fn run(args: SidebandsArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let input_hz = rpm_to_hz(args.rpm)?;
    let gb = load(&args.gearbox)?;
    let k = Kinematics::compute(&gb, input_hz)?;
    let sig = args.input.signal()?;
    let x = sig.samples();
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let s = amplitude_spectrum(&x, sig.fs(), Window::Hann, AmplitudeScaling::Peak)?;
    let params = SidebandParams {
        harmonics: args.harmonics,
        alpha: args.alpha,
        ..Default::default()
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
            stage: i + 1,
            mesh_hz: fm,
            ser_carrier,
            report,
        });
    }
    match format {
        Format::Json => emit_json(out, &stages),
        Format::Text => {
            for st in &stages {
                writeln!(
                    out,
                    "stage {}: fm = {:.4} Hz, SER(first family) = {}",
                    st.stage,
                    st.mesh_hz,
                    st.ser_carrier.map_or("-".into(), |v| format!("{v:.4}"))
                )?;
                for h in &st.report.harmonics {
                    writeln!(
                        out,
                        "  {}·fm: {:.4} Hz, amplitude {:.4e}, p {:.2e}",
                        h.l, h.refined_hz, h.amplitude, h.p_value
                    )?;
                    for f in &h.families {
                        writeln!(
                            out,
                            "    {:<14} {:>10.4} Hz  significant {:>2}  unexpected {:>2}  Fisher p {:.2e}  asym {:.3}",
                            f.name, f.spacing_hz, f.n_significant, f.n_unexpected, f.fisher_p, f.asymmetry
                        )?;
                    }
                }
            }
            Ok(())
        }
    }
}
