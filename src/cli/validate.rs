//! `gearscope validate`: the simulated-case validation harness; `gearscope calibrate`: the
//! simulator calibration file.

use super::common::{emit_json, parse_range, Format};
use clap::Args;
use gearscope::diagnose::{calibrate, calibration, validate, CaseReference, GeometryPool, LABELS};
use gearscope::gearbox::load;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `gearscope validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Number of cases (labels cycle healthy, cracked, worn).
    #[arg(long, default_value_t = 30)]
    pub cases: usize,
    /// Seed of the run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// SNR range LO:HI, dB (may be negative).
    #[arg(long, default_value = "-5:20", allow_hyphen_values = true)]
    pub snr: String,
    /// Only this gearbox (default: presets and random planetary sets).
    #[arg(long)]
    pub gearbox: Option<String>,
    /// Worker threads (default: available cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Print every case (text format).
    #[arg(long)]
    pub verbose: bool,
    /// Also measure each fault's signature against a 5 % load change (three more noise-free
    /// simulations per fault case): how many faults are physically detectable at all, and the
    /// ideal-detector bound — the best accuracy and ROC AUC a matched filter that knew each
    /// case's healthy twin could reach, per run and per SNR band.
    #[arg(long)]
    pub signature: bool,
    /// Judge each case against a simulated healthy baseline of its own machine (two records
    /// of 4× the case's length, each at a load within ±5 % and a speed within ±1 % of the
    /// case's, the same sensor noise), as `diagnose --baseline` does, instead of the
    /// simulator calibration.
    #[arg(long)]
    pub baseline: bool,
}

/// Runs `gearscope validate`.
pub fn run(a: ValidateArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let snr = parse_range("--snr", &a.snr)?;
    let pool = match &a.gearbox {
        Some(g) => GeometryPool::Fixed(load(g)?),
        None => GeometryPool::Mixed,
    };
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let cal = calibration()?;
    let r = validate(
        a.cases,
        a.seed,
        snr,
        &pool,
        if a.baseline {
            CaseReference::Baseline
        } else {
            CaseReference::Fixed(&cal)
        },
        jobs,
        a.signature,
    )?;
    if format == Format::Json {
        return emit_json(out, &r);
    }
    writeln!(
        out,
        "{} cases, seed {}, SNR {}…{} dB; reference: {}",
        a.cases, a.seed, snr.0, snr.1, r.reference
    )?;
    writeln!(out, "\nconfusion (rows truth, columns predicted)")?;
    writeln!(
        out,
        "  {:<9} {:>8} {:>8} {:>8}",
        "", LABELS[0], LABELS[1], LABELS[2]
    )?;
    for (i, row) in r.confusion.iter().enumerate() {
        writeln!(
            out,
            "  {:<9} {:>8} {:>8} {:>8}",
            LABELS[i], row[0], row[1], row[2]
        )?;
    }
    writeln!(
        out,
        "\naccuracy {:.3}; ROC AUC crack {:.3} (vs healthy only {:.3}), wear {:.3} (vs healthy); \
         errors {}; healthy cases with a finding beyond the label {} of {}",
        r.accuracy,
        r.auc_crack,
        r.auc_crack_vs_healthy,
        r.auc_wear,
        r.errors,
        r.healthy_findings.0,
        r.healthy_findings.1
    )?;
    writeln!(out, "\naccuracy by SNR")?;
    for b in &r.by_snr {
        writeln!(
            out,
            "  {:>5.1}…{:>5.1} dB  {:>4} cases  {:.3}",
            b.lo_db, b.hi_db, b.cases, b.accuracy
        )?;
    }
    if let Some(s) = &r.signature {
        writeln!(
            out,
            "\nfault signature (noise-free fault − healthy twin, against a {:.0} % load change)",
            100.0 * s.load_step
        )?;
        writeln!(
            out,
            "  {} fault cases; median signature cracked {:.1} dB, worn {:.1} dB re the record",
            s.fault_cases, s.median_fault_db[0], s.median_fault_db[1]
        )?;
        writeln!(
            out,
            "  larger than the load change: {} ({} labelled right); smaller: {} ({} labelled right)",
            s.above_load_step,
            s.correct_above,
            s.fault_cases - s.above_load_step,
            s.correct_below
        )?;
        writeln!(
            out,
            "  signature power above the noise power: {}",
            s.above_noise
        )?;
        writeln!(
            out,
            "  median deflection (matched-filter SNR, amplitude) cracked {:.2}, worn {:.2}",
            s.median_deflection[0], s.median_deflection[1]
        )?;
        writeln!(
            out,
            "  found by the ideal detector with probability ≥ 0.95 at 5 % false alarms (d ≥ {:.2}): {} ({} labelled right)",
            gearscope::diagnose::DETECTABLE_D, s.detectable.0, s.detectable.1
        )?;
        writeln!(
            out,
            "\nideal-detector bound (a matched filter that knows each healthy twin): accuracy {:.3}, ROC AUC crack {:.3}, wear {:.3}",
            s.ideal.accuracy, s.ideal.auc_crack, s.ideal.auc_wear
        )?;
        writeln!(
            out,
            "  load unknown (the part of each fault off a load change's direction; median share on it cracked {:.4}, worn {:.4}): accuracy {:.3}, ROC AUC crack {:.3}, wear {:.3}",
            s.median_load_share[0],
            s.median_load_share[1],
            s.ideal_load_unknown.accuracy,
            s.ideal_load_unknown.auc_crack,
            s.ideal_load_unknown.auc_wear
        )?;
        for b in &r.by_snr {
            if let Some(a) = b.ideal_accuracy {
                writeln!(
                    out,
                    "  {:>5.1}…{:>5.1} dB  {:>4} cases  accuracy at most {:.3} (got {:.3})",
                    b.lo_db, b.hi_db, b.cases, a, b.accuracy
                )?;
            }
        }
    }
    if a.verbose {
        writeln!(out, "\ncases")?;
        for c in &r.cases {
            // With `--signature`, the fault's deflection d (matched-filter SNR): the ideal
            // detector finds it at 5 % false alarms with probability Q(1.645 − d).
            let d = c
                .signature
                .map(|s| format!(" d {:.1}", s.deflection(c.truth.snr_db)))
                .unwrap_or_default();
            writeln!(
                out,
                "  {:>4} {:<24} {:>6.0} r/min {:>6.1} dB  truth {:<8} {:<7} → {:<8} {:<7} local {:>6.2} wear {:>6.2}{d} {}",
                c.truth.index, c.truth.gearbox, c.truth.rpm, c.truth.snr_db, c.truth.label, c.truth.member,
                c.label, c.member, c.local_score, c.wear_score, c.error.as_deref().unwrap_or("")
            )?;
        }
    }
    Ok(())
}

/// Arguments of `gearscope calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Number of simulated healthy cases.
    #[arg(long, default_value_t = 60)]
    pub cases: usize,
    /// Seed.
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
    /// SNR range LO:HI, dB. The default reaches 40 dB because a healthy record cleaner than
    /// the calibration shows healthy structure the calibration never saw (measured with a
    /// −5…20 dB calibration: 26 of 100 healthy cases over −5…40 dB flagged; with −5…40 dB, 4).
    #[arg(long, default_value = "-5:40", allow_hyphen_values = true)]
    pub snr: String,
    /// Output JSON file (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `gearscope calibrate`.
pub fn run_calibrate(a: CalibrateArgs, _format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let snr = parse_range("--snr", &a.snr)?;
    let r = calibrate(a.cases, a.seed, snr)?;
    let text = serde_json::to_string_pretty(&r)? + "\n";
    gearscope::io::write_atomic(&a.out, |w| w.write_all(text.as_bytes()))?;
    writeln!(out, "wrote {} ({})", a.out.display(), r.source)?;
    Ok(())
}
