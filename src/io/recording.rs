//! [`Recording`]: the multi-channel contents of one file, how channels are selected from it,
//! and [`read`], which dispatches to the format readers.

use crate::signal::check_fs;
use crate::units::Unit;
use crate::{Error, Result, Signal};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// One channel of a [`Recording`]: a named column of samples in one unit.
///
/// Samples are finite (every reader checks this); they are not yet tied to a sample rate —
/// see [`Recording::signal`].
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Channel name: the CSV header field, the MATLAB variable name, or `ch0`, `ch1`, … for
    /// WAV (and `col0`, `col1`, … — the file column — for a CSV without header).
    pub name: String,
    /// The samples, in `unit`.
    pub samples: Vec<f64>,
    /// Physical unit; [`Unit::Unknown`] for every format read today (none of them states it).
    pub unit: Unit,
}

/// A file format gearscope can read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FileFormat {
    /// RIFF/WAVE: integer PCM 8/16/24/32-bit, IEEE float 32/64-bit, incl. `WAVE_FORMAT_EXTENSIBLE`.
    Wav,
    /// Delimited text: comma-, tab-, semicolon- or whitespace-separated numbers (`.csv`,
    /// `.tsv`, `.txt`, and LabVIEW `.lvm`, whose header is a preamble above the table).
    Csv,
    /// MATLAB level-5 MAT-file (v5/v6/v7, not the HDF5-based v7.3).
    Mat,
}

impl FileFormat {
    /// The format implied by a path's extension (case-insensitive): `.wav`; `.csv`, `.tsv`,
    /// `.txt`; `.mat`. `None` for anything else.
    ///
    /// ```
    /// use gearscope::io::FileFormat;
    /// use std::path::Path;
    /// assert_eq!(FileFormat::from_path(Path::new("a/B.TSV")), Some(FileFormat::Csv));
    /// assert_eq!(FileFormat::from_path(Path::new("x.flac")), None);
    /// ```
    pub fn from_path(path: &Path) -> Option<FileFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "wav" | "wave" => Some(FileFormat::Wav),
            "csv" | "tsv" | "txt" | "lvm" => Some(FileFormat::Csv),
            "mat" => Some(FileFormat::Mat),
            _ => None,
        }
    }
}

impl fmt::Display for FileFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileFormat::Wav => "wav",
            FileFormat::Csv => "csv",
            FileFormat::Mat => "mat",
        })
    }
}

impl FromStr for FileFormat {
    type Err = Error;

    /// Parses `wav`, `csv` (also `tsv`, `txt`, `lvm`) or `mat`, case-insensitive.
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "wav" | "wave" => Ok(FileFormat::Wav),
            "csv" | "tsv" | "txt" | "lvm" => Ok(FileFormat::Csv),
            "mat" => Ok(FileFormat::Mat),
            _ => Err(Error::Unknown {
                kind: "file format".into(),
                name: s.into(),
                known: "wav, csv, mat".into(),
            }),
        }
    }
}

/// Picks a channel of a [`Recording`]: by zero-based position or by name.
///
/// Parsed from a string the way `--channel` gives it: all ASCII digits → [`Index`], anything
/// else → [`Name`].
///
/// ```
/// use gearscope::io::ChannelSelector;
/// assert_eq!("2".parse::<ChannelSelector>().unwrap(), ChannelSelector::Index(2));
/// assert_eq!("a1".parse::<ChannelSelector>().unwrap(), ChannelSelector::Name("a1".into()));
/// assert_eq!(ChannelSelector::Index(2).to_string(), "2");
/// assert!("".parse::<ChannelSelector>().is_err());
/// ```
///
/// [`Index`]: ChannelSelector::Index
/// [`Name`]: ChannelSelector::Name
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ChannelSelector {
    /// Zero-based position in [`Recording::channels`].
    Index(usize),
    /// Exact (case-sensitive) channel name.
    Name(String),
}

impl FromStr for ChannelSelector {
    type Err = Error;

    /// # Errors
    /// [`Error::InvalidParameter`] (`channel`) for an empty string or an index that does not
    /// fit in `usize`.
    fn from_str(s: &str) -> Result<Self> {
        if s.is_empty() {
            return Err(Error::invalid("channel", "empty channel name or index"));
        }
        if s.bytes().all(|b| b.is_ascii_digit()) {
            s.parse()
                .map(ChannelSelector::Index)
                .map_err(|_| Error::invalid("channel", format!("index `{s}` is too large")))
        } else {
            Ok(ChannelSelector::Name(s.to_string()))
        }
    }
}

impl fmt::Display for ChannelSelector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChannelSelector::Index(i) => write!(f, "{i}"),
            ChannelSelector::Name(n) => f.write_str(n),
        }
    }
}

/// Whether the first row of a CSV file is a header.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HeaderMode {
    /// A header when any field of the first row does not parse as a number.
    #[default]
    Auto,
    /// The first row is a header.
    Present,
    /// Every row is data; columns are named `col0`, `col1`, …
    Absent,
}

/// Options for [`read`]. `ReadOptions::default()` detects everything.
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `delimiter` | `None` (sniff) | CSV field separator; `b' '` means "runs of whitespace" | any ASCII byte |
/// | `header` | [`HeaderMode::Auto`] | CSV header row | — |
/// | `time_column` | `None` | CSV column holding time (seconds, or the unit its name gives); gives `fs`, removed from the channels | — |
/// | `detect_time_column` | `true` | without `time_column`, take the first header column named as time (`t`, `time`, `Time (s)`, `time_ms`, …) as the time column | — |
/// | `fs` | `None` | sample rate override, Hz; wins over the file's | finite, > 0 |
/// | `format` | `None` (extension) | file format override | — |
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// CSV delimiter; `None` sniffs the first non-empty line (see [`read`]).
    pub delimiter: Option<u8>,
    /// CSV header handling.
    pub header: HeaderMode,
    /// CSV time column. `fs = 1 / median(Δt)`; every Δt must be within a relative 10⁻³ of
    /// the median. In seconds, unless its name gives `ms` or `us` (as for detection). Only
    /// valid for CSV.
    pub time_column: Option<ChannelSelector>,
    /// Without [`ReadOptions::time_column`], whether a CSV header column whose name reads as
    /// time — `t` or `time`, alone or with a unit (`s`, `ms`, `us`) after a blank, `_`, `/`,
    /// `-` or in brackets — is taken as the time column (the first such; only when the file
    /// has a header and at least two columns). Default `true`: the common `time,accel`
    /// layout gives its rate, and its time is not read as a vibration channel.
    pub detect_time_column: bool,
    /// Sample-rate override in Hz (e.g. `--fs`); replaces any rate the file gives.
    pub fs: Option<f64>,
    /// Format override; `None` uses the extension.
    pub format: Option<FileFormat>,
}

impl Default for ReadOptions {
    /// Detect everything: delimiter, header, time column (by name), format (by extension).
    fn default() -> Self {
        ReadOptions {
            delimiter: None,
            header: HeaderMode::default(),
            time_column: None,
            detect_time_column: true,
            fs: None,
            format: None,
        }
    }
}

/// The contents of one recording file: its channels and, when known, the sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The file read (used in error messages).
    pub path: PathBuf,
    /// The format it was read as.
    pub format: FileFormat,
    /// The channels, in file order (a CSV time column is not among them).
    pub channels: Vec<Channel>,
    /// Sample rate in Hz: [`ReadOptions::fs`] if given, else from the WAV header or the CSV
    /// time column; `None` when nothing states it (plain CSV, MAT).
    pub fs: Option<f64>,
    /// Scalar (1×1) variables of a MAT-file, e.g. CWRU's `("X105RPM", 1797.0)`; empty for
    /// other formats.
    pub metadata: Vec<(String, f64)>,
    /// The CSV column the sample rate came from (given or detected by name), removed from
    /// [`Recording::channels`]; `None` otherwise.
    pub time_column: Option<String>,
    /// The non-blank lines before a CSV's table (a DAQ export's preamble: title, channel
    /// notes, `Sample rate: 25600`), trimmed; empty when the table starts the file.
    pub preamble: Vec<String>,
}

impl Recording {
    /// Where a CSV's sample rate came from, for notes: ``the time column `t` `` or ``the
    /// preamble line `Sample rate: 25600` `` ([`super::preamble_sample_rate`]); `None` when
    /// the file states none this way (a WAV header's rate, or none). A rate given in
    /// [`ReadOptions::fs`] replaces it; the caller knows whether it gave one.
    pub fn fs_source(&self) -> Option<String> {
        if let Some(t) = &self.time_column {
            return Some(format!("the time column `{t}`"));
        }
        self.fs?;
        super::preamble_sample_rate(&self.preamble)
            .map(|(_, i)| format!("the preamble line `{}`", self.preamble[i]))
    }

    /// The channel `sel` picks.
    ///
    /// # Errors
    /// [`Error::Unknown`] (kind `channel`) when the index is out of range or no channel has
    /// that name; `known` lists `0:name0, 1:name1, …`.
    ///
    /// ```
    /// use gearscope::io::{Channel, ChannelSelector, FileFormat, Recording};
    /// use gearscope::Unit;
    /// let ch = |n: &str| Channel { name: n.into(), samples: vec![0.0; 3], unit: Unit::Unknown };
    /// let rec = Recording {
    ///     path: "x.csv".into(), format: FileFormat::Csv,
    ///     channels: vec![ch("a1"), ch("a2")], fs: Some(10.0), metadata: vec![],
    ///     time_column: None, preamble: vec![],
    /// };
    /// assert_eq!(rec.channel(&"a2".parse().unwrap()).unwrap().name, "a2");
    /// let e = rec.channel(&ChannelSelector::Index(5)).unwrap_err().to_string();
    /// assert!(e.contains("0:a1, 1:a2"), "{e}");
    /// assert_eq!(rec.signal(&ChannelSelector::Index(0)).unwrap().fs(), 10.0);
    /// ```
    pub fn channel(&self, sel: &ChannelSelector) -> Result<&Channel> {
        self.channel_index(sel).map(|i| &self.channels[i])
    }

    /// The index in [`Recording::channels`] of the channel `sel` picks (errors as
    /// [`Recording::channel`]).
    fn channel_index(&self, sel: &ChannelSelector) -> Result<usize> {
        let found = match sel {
            ChannelSelector::Index(i) => Some(*i).filter(|&i| i < self.channels.len()),
            ChannelSelector::Name(n) => self.channels.iter().position(|c| &c.name == n),
        };
        found.ok_or_else(|| Error::Unknown {
            kind: "channel".into(),
            name: sel.to_string(),
            known: known_list(self.channels.iter().map(|c| c.name.as_str())),
        })
    }

    /// The channel `sel` picks, as a [`Signal`] at the recording's sample rate.
    ///
    /// # Errors
    /// As [`Recording::channel`]; [`Error::MissingSampleRate`] with the path when
    /// [`Recording::fs`] is `None`; [`Error::InvalidParameter`] / [`Error::NonFinite`] from
    /// [`Signal::named`] if `fs` or a sample was set invalid after reading.
    pub fn signal(&self, sel: &ChannelSelector) -> Result<Signal> {
        let ch = self.channel(sel)?;
        let fs = self.fs.ok_or_else(|| Error::MissingSampleRate {
            path: self.path.clone(),
        })?;
        Signal::named(ch.name.clone(), ch.samples.clone(), fs, ch.unit)
    }

    /// The channels `sels` pick, as [`Signal`]s in the order given, consuming the recording:
    /// each channel's samples are moved into the first signal that names it, not copied (a
    /// 60 s, 51.2 kHz channel is 25 MB); a channel named twice is copied for the second.
    ///
    /// # Errors
    /// As [`Recording::signal`]: [`Error::Unknown`] for the first selector that names no
    /// channel, then [`Error::MissingSampleRate`].
    ///
    /// ```
    /// use gearscope::io::{Channel, FileFormat, Recording};
    /// use gearscope::Unit;
    /// let ch = |n: &str, v: f64| Channel { name: n.into(), samples: vec![v; 3], unit: Unit::Unknown };
    /// let rec = Recording {
    ///     path: "x.csv".into(), format: FileFormat::Csv,
    ///     channels: vec![ch("a1", 1.0), ch("a2", 2.0)], fs: Some(10.0), metadata: vec![],
    ///     time_column: None, preamble: vec![],
    /// };
    /// let sels = ["a2".parse().unwrap(), "0".parse().unwrap(), "a2".parse().unwrap()];
    /// let s = rec.into_signals(&sels).unwrap();
    /// assert_eq!((s[0].samples()[0], s[1].samples()[0], s[2].samples()[0]), (2.0, 1.0, 2.0));
    /// ```
    pub fn into_signals(mut self, sels: &[ChannelSelector]) -> Result<Vec<Signal>> {
        let index = sels
            .iter()
            .map(|sel| self.channel_index(sel))
            .collect::<Result<Vec<usize>>>()?;
        let fs = match (self.fs, index.is_empty()) {
            (Some(fs), _) => fs,
            (None, true) => return Ok(Vec::new()),
            (None, false) => {
                return Err(Error::MissingSampleRate {
                    path: self.path.clone(),
                })
            }
        };
        let mut out = Vec::with_capacity(sels.len());
        for (k, &i) in index.iter().enumerate() {
            let again = index[k + 1..].contains(&i);
            let ch = &mut self.channels[i];
            let samples = if again {
                ch.samples.clone()
            } else {
                std::mem::take(&mut ch.samples)
            };
            out.push(Signal::named(ch.name.clone(), samples, fs, ch.unit)?);
        }
        Ok(out)
    }

    /// Sample rate in Hz, when known.
    pub fn fs(&self) -> Option<f64> {
        self.fs
    }

    /// The channel names, in order.
    pub fn channel_names(&self) -> Vec<&str> {
        self.channels.iter().map(|c| c.name.as_str()).collect()
    }
}

/// `0:a, 1:b, …` — the `known` list of an [`Error::Unknown`] for channels.
pub(crate) fn known_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let list: Vec<String> = names.enumerate().map(|(i, n)| format!("{i}:{n}")).collect();
    if list.is_empty() {
        "none".into()
    } else {
        list.join(", ")
    }
}

/// Reads a recording file.
///
/// The format is [`ReadOptions::format`], else the extension (see [`FileFormat::from_path`]).
/// The whole file is read into memory, then parsed:
///
/// * **WAV** ([`FileFormat::Wav`]): channels `ch0`, `ch1`, …; `fs` from the header. Integer
///   PCM of `b` bits is scaled by 2^(b−1), so samples lie in [−1, 1) (e.g. 16-bit: i/32768);
///   float samples are taken as stored. Unit [`Unit::Unknown`].
/// * **CSV/TSV/TXT** ([`FileFormat::Csv`]): the delimiter is [`ReadOptions::delimiter`] or
///   sniffed from the first non-empty line — the first of tab, `;`, `,` that occurs there,
///   else runs of whitespace if the line has inner blanks, else `,` (one column). Fields are
///   trimmed; blank lines are skipped; a UTF-8 BOM is ignored. Numbers parse as Rust `f64`.
///   With a time column, `fs = 1/median(Δt)` and any Δt deviating from the median by a
///   relative 10⁻³ or more is an error naming its line.
/// * **MAT** ([`FileFormat::Mat`]): every numeric variable with more than one element is a
///   channel named after the variable (an n×m matrix with n, m > 1 gives `name[0]`, …,
///   `name[m-1]`, one per column; complex arrays give `name.re` and `name.im`); 1×1 scalars
///   go to [`Recording::metadata`]; empty and non-numeric variables are ignored. Every
///   numeric class is converted to `f64`. No `fs`.
///
/// [`ReadOptions::fs`], if given, replaces the file's sample rate.
///
/// # Errors
/// * [`Error::Io`] when the file cannot be read;
/// * [`Error::Format`] with the path (and line/column, sample or variable where it applies)
///   for an unknown extension, a truncated or corrupt file, an empty CSV, a header-only CSV,
///   a ragged row, a non-numeric cell, a non-uniform or non-increasing time column, or a file
///   with no channels;
/// * [`Error::NonFinite`] with channel name and sample index for a NaN/Inf sample (CSV cells
///   `nan`, `inf`, … included);
/// * [`Error::InvalidParameter`] for an invalid `opts.fs` or a time column on a non-CSV file;
/// * [`Error::Unknown`] for a time column that does not exist.
///
/// # Example
/// ```
/// use gearscope::io::{read, ChannelSelector, ReadOptions};
/// let path = std::env::temp_dir().join(format!("gearscope-doc-read-{}.csv", std::process::id()));
/// std::fs::write(&path, "t;x\n0;1.5\n0.001;-2\n0.002;0.25\n").unwrap();
/// let opts = ReadOptions { time_column: Some("t".parse().unwrap()), ..Default::default() };
/// let rec = read(&path, &opts).unwrap();
/// assert_eq!(rec.channel_names(), ["x"]);
/// assert!((rec.fs().unwrap() - 1000.0).abs() < 1e-9);
/// let x = rec.signal(&ChannelSelector::Index(0)).unwrap();
/// assert_eq!(x.samples(), [1.5, -2.0, 0.25]);
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn read(path: &Path, opts: &ReadOptions) -> Result<Recording> {
    if let Some(fs) = opts.fs {
        check_fs(fs)?;
    }
    let format = match opts.format.or_else(|| FileFormat::from_path(path)) {
        Some(f) => f,
        None => return Err(Error::format(
            path,
            "unknown file type; expected .wav, .csv, .tsv, .txt, .lvm or .mat (or give the format)",
        )),
    };
    if opts.time_column.is_some() && format != FileFormat::Csv {
        return Err(Error::invalid(
            "time column",
            format!("only CSV files have a time column, not {format} files"),
        ));
    }
    let bytes = || std::fs::read(path).map_err(|e| Error::io(path, e));
    let mut rec = match format {
        FileFormat::Wav => super::wav::read_wav(path)?,
        FileFormat::Csv => super::csv::parse_csv(path, &bytes()?, opts)?,
        FileFormat::Mat => super::mat::parse_mat(path, &bytes()?)?,
    };
    if opts.fs.is_some() {
        rec.fs = opts.fs;
    }
    Ok(rec)
}
