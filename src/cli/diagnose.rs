//! `gearscope diagnose FILE…`: label each recording healthy / cracked / worn with evidence.
//! Files are processed in parallel ([`gearscope::diagnose::parallel_map`]); a bad file reports its error and the rest go on; the exit
//! status is 2 when any file failed.

use super::common::{emit_json, Format, ReadArgs};
use anyhow::Context;
use clap::Args;
use gearscope::diagnose::{
    baseline_matches, baseline_reference, calibration, diagnose_with, parallel_map,
    self_description, setup, Diagnosis, Reference, Setup, Speed,
};
use gearscope::gearbox::{load, Gearbox};
use gearscope::io::{has_number_rows, ChannelSelector, FileFormat};
use gearscope::spectral::Planner;
use gearscope::{Error, Signal};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `gearscope diagnose`.
#[derive(Debug, Args)]
pub struct DiagnoseArgs {
    /// Recordings (WAV, CSV/TSV, .mat) or directories of them.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Gearbox preset or TOML file (default: the file's sidecar; none: blind mode).
    #[arg(long)]
    pub gearbox: Option<String>,
    /// Constant input-shaft speed, r/min (default: the sidecar or file metadata).
    #[arg(long, conflicts_with = "tach_channel")]
    pub rpm: Option<f64>,
    /// Channel of the input-shaft tach (index or name).
    #[arg(long)]
    pub tach_channel: Option<String>,
    /// Tach pulses per revolution.
    #[arg(long, default_value_t = 1)]
    pub ppr: usize,
    /// Vibration channel (index or name).
    #[arg(long, short = 'c', default_value = "0")]
    pub channel: String,
    /// Healthy recordings of the same machine: thresholds from their statistics.
    #[arg(long, num_args = 1..)]
    pub baseline: Vec<PathBuf>,
    /// Segments each baseline recording is split into (reference sample size).
    #[arg(long, default_value_t = 4)]
    pub segments: usize,
    /// Worker threads (default: available cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// One file's result.
#[derive(Debug, Serialize)]
struct FileReport {
    file: String,
    #[serde(flatten)]
    diagnosis: Option<Diagnosis>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// The recordings among `files`: each file as given, and a directory's files of a known
/// format, except `.txt` files without rows of numbers (notes such as a `README.txt`; each
/// skip is said on stderr).
fn expand(files: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for f in files {
        if f.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(f)
                .with_context(|| format!("reading directory {}", f.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| FileFormat::from_path(p).is_some() && !is_note(p))
                .collect();
            v.sort();
            out.extend(v);
        } else {
            out.push(f.clone());
        }
    }
    Ok(out)
}

/// A `.txt` file whose first MiB holds no rows of numbers ([`has_number_rows`]), said on
/// stderr; an unreadable one is not a note (reading it reports the error).
fn is_note(p: &Path) -> bool {
    use std::io::Read;
    let txt = p
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("txt"));
    if !txt {
        return false;
    }
    let mut head = Vec::new();
    let read = std::fs::File::open(p).and_then(|f| f.take(1 << 20).read_to_end(&mut head));
    let note = read.is_ok() && !head.is_empty() && !has_number_rows(&head);
    if note {
        eprintln!(
            "gearscope: skipped {}: no rows of numbers (not a recording)",
            p.display()
        );
    }
    note
}

struct Ctx<'a> {
    args: &'a DiagnoseArgs,
    gearbox: Option<Gearbox>,
}

impl Ctx<'_> {
    /// Reads `path`: the vibration signal, and the setup (gearbox/speed from args, else the
    /// file's own description, else blind mode).
    fn prepare(
        &self,
        planner: &mut Planner,
        path: &Path,
        blind_teeth: Option<u32>,
    ) -> anyhow::Result<(Signal, Setup)> {
        let rec = self.args.read.read(path)?;
        let desc = self_description(path, &rec);
        let problems = desc.problems.clone();
        let (sig, mut st) = self
            .prepare_described(planner, rec, desc, blind_teeth)
            .map_err(|e| {
                // An unusable sidecar is the likely cause of a refusal (no speed, blind mode
                // on a simulated record): it leads the one-line cause.
                if problems.is_empty() {
                    e
                } else {
                    e.context(problems.join("; "))
                }
            })?;
        st.notes.extend(problems);
        Ok((sig, st))
    }

    /// [`Self::prepare`] once the recording and its own description are read.
    fn prepare_described(
        &self,
        planner: &mut Planner,
        mut rec: gearscope::io::Recording,
        desc: gearscope::diagnose::SelfDescription,
        blind_teeth: Option<u32>,
    ) -> anyhow::Result<(Signal, Setup)> {
        let gearbox = self.gearbox.clone().or(desc.gearbox.clone());
        if desc.channels.len() == rec.channels.len() {
            // The sidecar names the WAV's channels (`--tach-channel tach` works).
            for (c, n) in rec.channels.iter_mut().zip(&desc.channels) {
                c.name = n.clone();
            }
        }
        if rec.fs.is_none() && gearbox.is_none() {
            // Blind mode works in cycles per sample when no rate is known.
            rec.fs = Some(1.0);
        }
        let mut sels: Vec<ChannelSelector> = vec![self.args.channel.parse()?];
        if let Some(ch) = &self.args.tach_channel {
            sels.push(ch.parse()?);
        }
        let fs_source = rec.fs_source();
        let preamble_lines = rec.preamble.len();
        // The channels' samples are moved, not copied (25 MB each for 60 s at 51.2 kHz).
        let mut signals = rec.into_signals(&sels)?.into_iter();
        let sig = signals.next().context("no accelerometer channel")?;
        let speed = match (signals.next(), self.args.rpm.or(desc.rpm)) {
            (Some(tach), _) => Some(Speed::Tach {
                signal: tach,
                pulses_per_rev: self.args.ppr,
            }),
            (None, Some(r)) => Some(Speed::Rpm(r)),
            (None, None) => None,
        };
        let mut st = setup(planner, &sig, gearbox.as_ref(), speed.as_ref(), blind_teeth)?;
        if sig.fs() == 1.0 && gearbox.is_none() {
            st.notes
                .push("sample rate unknown: frequencies in cycles per sample".into());
        }
        if let (Some(t), None) = (fs_source, self.args.read.fs) {
            st.notes.push(format!(
                "sample rate {} Hz from {t}",
                gearscope::text::decimal(sig.fs())
            ));
        }
        if preamble_lines > 0 {
            st.notes.push(format!(
                "{} preamble line{} before the table skipped",
                preamble_lines,
                if preamble_lines == 1 { "" } else { "s" }
            ));
        }
        // Only what was used: the command line's gearbox and speed come before the file's.
        let speed_given = self.args.rpm.is_some() || self.args.tach_channel.is_some();
        st.notes
            .extend(desc.gearbox_note.filter(|_| self.gearbox.is_none()));
        st.notes.extend(desc.rpm_note.filter(|_| !speed_given));
        Ok((sig, st))
    }
}

/// Runs `gearscope diagnose`.
pub fn run(a: DiagnoseArgs, format: Format, out: &mut dyn Write) -> anyhow::Result<()> {
    let gearbox = a.gearbox.as_deref().map(load).transpose()?;
    if let Some(r) = a.rpm {
        super::common::rpm_to_hz(r)?;
    }
    let files = expand(&a.files)?;
    if files.is_empty() {
        return Err(Error::invalid("FILE", "no recording found").into());
    }
    let ctx = Ctx { args: &a, gearbox };
    // Reference: the baseline's statistics, else the simulator calibration.
    let mut planner = Planner::new();
    let mut base = Vec::new();
    let (reference, segment, blind_teeth) = if a.baseline.is_empty() {
        (calibration()?, None, None)
    } else {
        let mut teeth = None;
        for b in &a.baseline {
            let (s, st) = ctx
                .prepare(&mut planner, b, teeth)
                .with_context(|| format!("baseline {}", b.display()))?;
            teeth = teeth.or(st.blind_teeth);
            base.push((b.display().to_string(), s, st));
        }
        let (r, seg) = baseline_reference(&mut planner, &base, a.segments)?;
        (r, Some(seg), teeth)
    };
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, files.len());
    let reports: Vec<FileReport> = parallel_map(files.len(), jobs, Planner::new, |planner, i| {
        let path = &files[i];
        let r = ctx
            .prepare(planner, path, blind_teeth)
            .and_then(|(sig, mut st)| {
                // A baseline judges only records of its machine near its speed.
                if !base.is_empty() {
                    st.notes.extend(baseline_matches(&base, &st)?);
                }
                Ok(diagnose_with(planner, &sig, &st, &reference, segment)?)
            });
        let (diagnosis, error) = match r {
            Ok(d) => (Some(d), None),
            Err(e) => (None, Some(super::one_line(&e))),
        };
        FileReport {
            file: path.display().to_string(),
            diagnosis,
            error,
        }
    });
    let failed = reports.iter().filter(|r| r.error.is_some()).count();
    match format {
        Format::Json => emit_json(out, &reports)?,
        Format::Text => write_text(&reports, &reference, out)?,
    }
    if failed > 0 {
        return Err(Error::invalid(
            "FILE",
            format!(
                "{failed} of {} recordings could not be diagnosed",
                reports.len()
            ),
        )
        .into());
    }
    Ok(())
}

fn write_text(
    reports: &[FileReport],
    reference: &Reference,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    writeln!(out, "reference: {}", reference.source)?;
    for r in reports {
        let Some(d) = &r.diagnosis else {
            writeln!(
                out,
                "\n{}: ERROR {}",
                r.file,
                r.error.as_deref().unwrap_or("")
            )?;
            continue;
        };
        writeln!(
            out,
            "\n{}: {}  confidence {:.3}  member {}{}",
            r.file,
            d.label.to_uppercase(),
            d.confidence,
            if d.member.is_empty() { "-" } else { &d.member },
            match d.findings.len() {
                0 => String::new(),
                n => format!(
                    "  (+{n} finding{} beyond the gear label)",
                    if n > 1 { "s" } else { "" }
                ),
            }
        )?;
        for n in &d.notes {
            writeln!(out, "  note: {n}")?;
        }
        writeln!(
            out,
            "  local-fault p {:.2e}, wear p {:.2e} (Bonferroni; flagged below {})",
            d.local_p,
            d.wear_p,
            gearscope::diagnose::ALPHA
        )?;
        if !d.evidence.is_empty() {
            writeln!(
                out,
                "  {:<16} {:<15} {:>10} {:>10} {:>10} {:>9}  points to",
                "owner", "feature", "value", "reference", "threshold", "p"
            )?;
            for e in d.evidence.iter().take(6) {
                writeln!(
                    out,
                    "  {:<16} {:<15} {:>10.4} {:>10.4} {:>10.4} {:>9.2e}  {}",
                    e.owner, e.feature, e.value, e.reference, e.threshold, e.p_value, e.points_to
                )?;
            }
        }
        for f in &d.findings {
            writeln!(
                out,
                "  finding: {} — {}: expected {:.3} {}, found {}, p {:.2e}",
                f.kind,
                f.what,
                f.expected,
                f.unit,
                f.found.map_or("-".into(), |x| format!("{x:.3}")),
                f.p_value
            )?;
        }
    }
    Ok(())
}
