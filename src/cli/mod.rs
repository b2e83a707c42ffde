//! Command-line interface: clap definitions (one file per subcommand) and the dispatcher.
//!
//! Conventions shared by every command: `--format text|json` (json: one JSON document on
//! stdout), `--out PATH` written atomically, exit status 0 / 2 (bad input, usage) / 1
//! (internal error), never a panic.

mod arx;
mod bearing_stiffness;
mod common;
mod diagnose;
mod envelope;
mod gearbox;
mod indicators;
mod info;
mod kinematics;
mod modes;
mod order;
mod sidebands;
mod simulate;
mod spectrum;
mod speed;
mod stiffness;
mod tsa;
mod validate;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

pub use common::Format;

const EXAMPLES: &str = "\
Examples:
  gearscope info fixtures/io/two_channel.wav
  gearscope gearbox list
  gearscope gearbox show dds > my_gearbox.toml
  gearscope kinematics --gearbox dds --rpm 2400
  gearscope spectrum ../shared/data/cwru/IR007_0.mat --channel X105_DE_time --fs 12000 \\
      --gearbox 6205 --rpm 1797 --cursors --band 0:200 --peaks 5";

/// gearscope: gearbox fault diagnosis — simulation, signal processing, diagnosis.
#[derive(Debug, Parser)]
#[command(name = "gearscope", version, about, after_help = EXAMPLES)]
pub struct Cli {
    /// Output format: `text` for people, `json` for programs (one document on stdout).
    #[arg(long, global = true, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Channels, names, sample rate, duration, units and min/max/RMS of a recording.
    Info(info::InfoArgs),
    /// List the built-in gearbox presets or print one as TOML.
    Gearbox(gearbox::GearboxArgs),
    /// Shaft, mesh, planetary and bearing frequencies at a given input speed.
    Kinematics(kinematics::KinematicsArgs),
    /// Natural frequencies and mode types of a planetary stage (Lin & Parker model).
    Modes(modes::ModesArgs),
    /// Time-varying mesh stiffness of one mesh (healthy, cracked, worn) vs mesh angle.
    Stiffness(stiffness::StiffnessArgs),
    /// Simulate a recording of a (healthy or faulty) planetary gearbox, with ground truth.
    Simulate(Box<simulate::SimulateArgs>),
    /// Hertz radial stiffness of a ball bearing vs cage angle (ball weight, centrifugal force).
    BearingStiffness(bearing_stiffness::BearingStiffnessArgs),
    /// Amplitude spectrum, PSD, Welch or zoom spectrum of one channel, with peaks and cursors.
    Spectrum(Box<spectrum::SpectrumArgs>),
    /// Envelope spectrum (band-pass or fast kurtogram, Hilbert) and bearing fault evidence.
    Envelope(Box<envelope::EnvelopeArgs>),
    /// Transfer paths inputs → output: MISO ARX, validation, Tustin d2c, path responses.
    Arx(Box<arx::ArxArgs>),
    /// Tach pulses (repaired), speed profile and per-revolution confidence.
    Speed(speed::SpeedArgs),
    /// Computed order tracking: order spectrum peaks and RPM–order map (tach or tach-less).
    Order(Box<order::OrderArgs>),
    /// Time-synchronous average of one shaft (regular / residual / difference signals).
    Tsa(Box<tsa::TsaArgs>),
    /// Gear condition indicators (RMS, crest, kurtosis, FM0, FM4, M6A, M8A, NA4, NB4, ER).
    Indicators(Box<indicators::IndicatorsArgs>),
    /// Sideband families around the mesh harmonics, planetary line model, SER.
    Sidebands(Box<sidebands::SidebandsArgs>),
    /// Label recordings healthy / cracked / worn, with the evidence (batch, parallel).
    Diagnose(Box<diagnose::DiagnoseArgs>),
    /// Validation harness: simulated healthy / cracked / worn cases, confusion matrix, ROC AUC.
    Validate(validate::ValidateArgs),
    /// Generate the simulator calibration file (healthy-feature statistics).
    Calibrate(validate::CalibrateArgs),
}

/// Runs a parsed command, writing its report to `out`.
fn run(cli: Cli, out: &mut dyn Write) -> anyhow::Result<()> {
    match cli.command {
        Command::Info(a) => info::run(a, cli.format, out),
        Command::Gearbox(a) => gearbox::run(a, cli.format, out),
        Command::Kinematics(a) => kinematics::run(a, cli.format, out),
        Command::Modes(a) => modes::run(a, cli.format, out),
        Command::Stiffness(a) => stiffness::run(a, cli.format, out),
        Command::Simulate(a) => simulate::run(*a, cli.format, out),
        Command::Spectrum(a) => spectrum::run(*a, cli.format, out),
        Command::BearingStiffness(a) => bearing_stiffness::run(a, cli.format, out),
        Command::Envelope(a) => envelope::run(*a, cli.format, out),
        Command::Arx(a) => arx::run(*a, cli.format, out),
        Command::Speed(a) => speed::run(a, cli.format, out),
        Command::Order(a) => order::run(*a, cli.format, out),
        Command::Tsa(a) => tsa::run(*a, cli.format, out),
        Command::Indicators(a) => indicators::run(*a, cli.format, out),
        Command::Sidebands(a) => sidebands::run(*a, cli.format, out),
        Command::Diagnose(a) => diagnose::run(*a, cli.format, out),
        Command::Validate(a) => validate::run(a, cli.format, out),
        Command::Calibrate(a) => validate::run_calibrate(a, cli.format, out),
    }
}

/// Exit status for an error: 2 for bad input (any library error but `Internal`), else 1.
fn exit_code(e: &anyhow::Error) -> u8 {
    match e.downcast_ref::<gearscope::Error>() {
        Some(g) if !g.is_user_error() => 1,
        Some(_) => 2,
        None => match e.downcast_ref::<std::io::Error>() {
            Some(_) => 1,
            None => 2,
        },
    }
}

/// Entry point used by `main`.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(cli, &mut lock)));
    match result {
        Ok(Ok(())) => match lock.flush() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("gearscope: error: {e}");
                ExitCode::from(1)
            }
        },
        Ok(Err(e)) => {
            if let Some(io) = e.downcast_ref::<std::io::Error>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            eprintln!("gearscope: error: {}", one_line(&e));
            ExitCode::from(exit_code(&e))
        }
        Err(_) => {
            eprintln!("gearscope: internal error (a bug): please report it with the command line");
            ExitCode::from(1)
        }
    }
}

/// The error and its causes on one line, `a: b: c`, leaving out a cause whose text the line
/// already holds (a library error that prints its own source, as [`gearscope::Error::Io`]
/// does, would otherwise repeat it).
pub(crate) fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}
