//! Delimited-text (CSV, TSV, whitespace-separated) reading and CSV writing.
//!
//! Single-byte delimiters go through the `csv` crate (quoting, CRLF) with [`::csv::ByteRecord`]
//! so no cell allocates; "runs of whitespace" (delimiter `b' '`) is split by hand, since the
//! `csv` crate would turn repeated blanks into empty fields. Cells are trimmed and parsed with
//! `str::parse::<f64>`, which accepts `nan`, `inf` and `infinity` in any case — those cells
//! are reported as [`Error::NonFinite`], not as parse errors. When the delimiter is not a
//! comma, a cell with one comma and no point has a decimal comma (`0,125;-1,5`, the European
//! spreadsheet export).

use super::atomic::write_atomic;
use super::recording::{
    known_list, Channel, ChannelSelector, FileFormat, HeaderMode, ReadOptions, Recording,
};
use crate::units::Unit;
use crate::{Error, Result};
use std::path::Path;

/// Largest relative deviation of one time step from the median step.
const TIME_STEP_RTOL: f64 = 1e-3;

/// The delimiter meaning "one or more ASCII blanks/tabs".
const WHITESPACE: u8 = b' ';

/// Picks the delimiter from the first non-empty line: the first of tab, `;`, `,` present in
/// it, else whitespace when the (trimmed) line has inner blanks, else `,` (a single column).
fn sniff_delimiter(line: &[u8]) -> u8 {
    let line = line.trim_ascii();
    for d in [b'\t', b';', b','] {
        if line.contains(&d) {
            return d;
        }
    }
    if line.contains(&b' ') {
        WHITESPACE
    } else {
        b','
    }
}

/// The cells of one line under delimiter `d` (runs of blanks for [`WHITESPACE`]).
fn split_cells(line: &[u8], d: u8) -> impl Iterator<Item = &[u8]> {
    let blank = d == WHITESPACE;
    line.split(move |&b| {
        if blank {
            b.is_ascii_whitespace()
        } else {
            b == d
        }
    })
    .filter(move |c| !(blank && c.is_empty()))
}

/// The field count of `line` when every cell is a number under delimiter `d` (sniffed from
/// the line when `None`); `None` otherwise.
fn number_row(line: &[u8], d: Option<u8>) -> Option<usize> {
    let d = d.unwrap_or_else(|| sniff_delimiter(line));
    let mut k = 0;
    for c in split_cells(line, d) {
        parse_cell(c, d != b',')?;
        k += 1;
    }
    Some(k)
}

/// Parses a trimmed cell as `f64`; `None` if it is not a number.
/// With `decimal_comma` (the delimiter is not a comma), a cell with one comma and no point
/// reads the comma as the decimal separator (`1,25` = 1.25, as spreadsheets and DAQ exports
/// in much of Europe write numbers, with `;` or tab between cells).
fn parse_cell(cell: &[u8], decimal_comma: bool) -> Option<f64> {
    let s = std::str::from_utf8(cell.trim_ascii()).ok()?;
    if let Ok(v) = s.parse() {
        return Some(v);
    }
    let comma = s.bytes().position(|b| b == b',')?;
    if !decimal_comma || s.len() > 64 || s.bytes().filter(|&b| b == b',' || b == b'.').count() != 1
    {
        return None;
    }
    let mut buf = [0u8; 64];
    buf[..s.len()].copy_from_slice(s.as_bytes());
    buf[comma] = b'.';
    std::str::from_utf8(&buf[..s.len()]).ok()?.parse().ok()
}

/// Calls `f(line, n_fields, fields)` for each non-blank row, with 1-based line numbers.
/// `skipped` lines precede `bytes` in the file (a preamble): they are added to the numbers.
fn for_each_row(
    path: &Path,
    bytes: &[u8],
    delimiter: u8,
    skipped: u64,
    mut f: impl FnMut(u64, usize, &mut dyn Iterator<Item = &[u8]>) -> Result<()>,
) -> Result<()> {
    if delimiter == WHITESPACE {
        for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
            let fields = || split_cells(line, WHITESPACE);
            let n = fields().count();
            if n > 0 {
                f(skipped + i as u64 + 1, n, &mut fields())?;
            }
        }
        return Ok(());
    }
    let mut reader = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .delimiter(delimiter)
        .from_reader(bytes);
    let mut rec = ::csv::ByteRecord::new();
    loop {
        match reader.read_byte_record(&mut rec) {
            Ok(false) => return Ok(()),
            Ok(true) => {
                if rec.len() == 1 && rec[0].trim_ascii().is_empty() {
                    continue; // a line of blanks
                }
                let line = rec.position().map_or(0, |p| p.line());
                f(skipped + line, rec.len(), &mut rec.iter())?;
            }
            Err(e) => return Err(Error::format(path, format!("invalid CSV: {e}"))),
        }
    }
}

/// Parses the bytes of a delimited-text file (see [`super::read`]). A file whose first lines
/// do not start a table is read again from the first place where one starts
/// ([`find_table`]): the lines before it are its preamble ([`Recording::preamble`]), and a
/// sample rate stated there ([`preamble_sample_rate`]) is the record's, unless a time column
/// gives one.
pub(crate) fn parse_csv(path: &Path, bytes: &[u8], opts: &ReadOptions) -> Result<Recording> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let first = parse_table(path, bytes, opts, 0);
    let Err(e @ Error::Format { .. }) = first else {
        return first;
    };
    let Some((offset, skipped)) = find_table(bytes, opts).filter(|t| t.0 > 0) else {
        return Err(e);
    };
    // A table found below the first lines: its own errors are the relevant ones.
    let mut rec = parse_table(path, &bytes[offset..], opts, skipped)?;
    rec.preamble = String::from_utf8_lossy(&bytes[..offset])
        .lines()
        .map(|l| l.trim().to_string())
        .filter(|l| !l.is_empty())
        .collect();
    // (A rate given with `--fs` replaces both, see `super::read`.)
    if let Some((stated, i)) = preamble_sample_rate(&rec.preamble).filter(|_| opts.fs.is_none()) {
        match (rec.fs, &rec.time_column) {
            (Some(t), Some(col)) if (t - stated).abs() > 1e-3 * stated => {
                return Err(Error::format(
                    path,
                    format!(
                        "the time column `{col}` gives {} Hz, the preamble line `{}` {} Hz: \
                         give the rate with --fs",
                        crate::text::decimal(t),
                        rec.preamble[i],
                        crate::text::decimal(stated)
                    ),
                ))
            }
            (Some(_), _) => {}
            (None, _) => rec.fs = Some(stated),
        }
    }
    Ok(rec)
}

/// Whether a header cell is LabVIEW's trailing `Comment` column, which data rows leave out.
fn is_comment(name: &str) -> bool {
    name.trim().eq_ignore_ascii_case("comment")
}

/// Whether `text` holds at least 3 lines that are all numbers (each under the
/// delimiter sniffed from it): every delimited-text recording does, prose (a `README.txt`
/// beside the recordings) does not. For skipping such files when a directory is expanded.
///
/// ```
/// use gearscope::io::has_number_rows;
/// assert!(has_number_rows(b"a,b\n1,2\n3,4\n5,6\n"));
/// assert!(!has_number_rows(b"Recordings of rig 2, 2026.\nSee the log for loads.\n"));
/// ```
pub fn has_number_rows(text: &[u8]) -> bool {
    text.split(|&b| b == b'\n')
        .map(<[u8]>::trim_ascii)
        .filter(|l| !l.is_empty() && number_row(l, None).is_some())
        .nth(TABLE_ROWS - 1)
        .is_some()
}

/// Fewest rows of numbers, with one field count, that make a table (below the preamble).
const TABLE_ROWS: usize = 3;

/// Where a table starts in a file whose first lines are not one: the first line from which
/// [`TABLE_ROWS`] non-blank lines (or all that remain, at least 2) are numbers with one field
/// count, under the delimiter sniffed from that line (or the one given); a header is the
/// non-blank line just before it when it has that many fields and states no sample rate.
/// Returns the byte offset of
/// the table's first line (header or data) and the lines before it; `None` if no table
/// starts anywhere, or if a line above it is all numbers (broken data, not a preamble).
fn find_table(bytes: &[u8], opts: &ReadOptions) -> Option<(usize, u64)> {
    // (byte offset, 0-based line number, trimmed content) of the non-blank lines.
    let mut lines: Vec<(usize, u64, &[u8])> = Vec::new();
    let mut at = 0usize;
    for (i, l) in bytes.split(|&b| b == b'\n').enumerate() {
        if !l.trim_ascii().is_empty() {
            lines.push((at, i as u64, l.trim_ascii()));
        }
        at += l.len() + 1;
    }
    for i in 0..lines.len() {
        let d = opts
            .delimiter
            .unwrap_or_else(|| sniff_delimiter(lines[i].2));
        let numbers = |l: &[u8]| number_row(l, Some(d));
        let Some(k) = numbers(lines[i].2) else {
            continue;
        };
        let run = TABLE_ROWS.min(lines.len() - i);
        if run < 2 || !lines[i..i + run].iter().all(|l| numbers(l.2) == Some(k)) {
            continue;
        }
        // The line before is the header when it has as many fields and does not state a
        // sample rate (`Abtastrate;25600` has two fields too).
        let header = |h: usize| {
            let l = lines[h].2;
            let n = split_cells(l, d).count();
            let names_k = n == k
                || (n == k + 1
                    && split_cells(l, d)
                        .nth(k)
                        .is_some_and(|c| is_comment(&String::from_utf8_lossy(c))));
            names_k && stated_rate(&String::from_utf8_lossy(l)).is_none()
        };
        let start = match i.checked_sub(1) {
            Some(h) if header(h) => h,
            _ => i,
        };
        // A row of numbers above the table is broken data, not a preamble (a ragged or
        // garbled row must stay an error, not silently drop the rows before it).
        if lines[..start]
            .iter()
            .any(|l| number_row(l.2, opts.delimiter).is_some())
        {
            return None;
        }
        return Some((lines[start].0, lines[start].1));
    }
    None
}

/// A sample rate stated in a preamble line `key: value` (or `key = value`, `key,value`,
/// `key<TAB>value`, …; a leading `#`, `%` or `//` is ignored), case-insensitive:
/// * a **rate**: `fs`, `sample rate`, `sampling rate`, `sampling frequency`, `sample
///   frequency`, German `Abtastrate`, `Abtastfrequenz` (blanks, `_` or `-` between the words,
///   or none), in `Hz` (default), `kHz`, `S/s` or `Sa/s`;
/// * an **interval**: `dt`, `delta t`, `Delta_X` (LabVIEW), `sample interval`, `sampling
///   interval`, `time step`, in `s` (default), `ms` or `us`; the rate is its inverse.
///
/// The unit follows the number or the key, in brackets (`Sampling Rate (Hz): 25600`). The
/// number may have a decimal comma, unless it reads as a thousands separator (`25,600` is no
/// rate: not guessed). More numbers after it (one per channel, as LabVIEW writes) must all be
/// the same. Returns the rate in Hz and the index of its line, the first that states one.
///
/// ```
/// use gearscope::io::preamble_sample_rate;
/// let p = ["# DAQ export".to_string(), "Sampling Rate (Hz): 25600".into()];
/// assert_eq!(preamble_sample_rate(&p), Some((25600.0, 1)));
/// assert_eq!(preamble_sample_rate(&["fs = 51.2 kHz".into()]), Some((51200.0, 0)));
/// assert_eq!(preamble_sample_rate(&["Delta_X\t2.5E-5\t2.5E-5".into()]), Some((40000.0, 0)));
/// assert_eq!(preamble_sample_rate(&["dt [ms]: 0,05".into()]), Some((20000.0, 0)));
/// assert_eq!(preamble_sample_rate(&["Sample rate: 25,600".into()]), None);
/// assert_eq!(preamble_sample_rate(&["Samples: 4096".into()]), None);
/// ```
pub fn preamble_sample_rate(lines: &[String]) -> Option<(f64, usize)> {
    lines
        .iter()
        .enumerate()
        .find_map(|(i, l)| stated_rate(l).map(|fs| (fs, i)))
}

/// The rate one preamble line states ([`preamble_sample_rate`]).
fn stated_rate(line: &str) -> Option<f64> {
    let l = line
        .trim_start_matches(['#', '%', '/', ' ', '\t'])
        .to_lowercase();
    let cut = l.find([':', '=', ',', ';', '\t'])?;
    // The key, and a unit in brackets after it.
    let raw = l[..cut].trim();
    let (key, bracket) = match raw.find(['(', '[']) {
        Some(o) => (
            &raw[..o],
            Some(raw[o + 1..].trim_end_matches([')', ']']).trim()),
        ),
        None => (raw, None),
    };
    let key: String = key.chars().filter(|c| c.is_ascii_alphanumeric()).collect();
    const RATE: [&str; 7] = [
        "fs",
        "samplerate",
        "samplingrate",
        "samplingfrequency",
        "samplefrequency",
        "abtastrate",
        "abtastfrequenz",
    ];
    const INTERVAL: [&str; 7] = [
        "dt",
        "deltat",
        "deltax",
        "sampleinterval",
        "samplinginterval",
        "timestep",
        "abtastintervall",
    ];
    let rate = RATE.contains(&key.as_str());
    if !rate && !INTERVAL.contains(&key.as_str()) {
        return None;
    }
    let number = |t: &str| -> Option<f64> {
        // A decimal comma, unless it may be a thousands separator.
        match t.split_once(',') {
            Some((_, frac)) if frac.len() == 3 && frac.bytes().all(|b| b.is_ascii_digit()) => None,
            _ => t.replacen(',', ".", 1).parse().ok(),
        }
    };
    let mut tokens = l[cut + 1..]
        .split(|c: char| c.is_whitespace() || c == ';')
        .filter(|t| !t.is_empty());
    let x = number(tokens.next()?)?;
    let mut unit = bracket.unwrap_or("");
    for t in tokens {
        match number(t) {
            Some(y) if y == x => {}
            Some(_) => return None,
            None if t.bytes().any(|b| b.is_ascii_digit()) => return None,
            None => unit = t,
        }
    }
    let fs = match (rate, unit) {
        (true, "" | "hz" | "s/s" | "sa/s") => x,
        (true, "khz") => x * 1e3,
        (false, "" | "s" | "sec") => 1.0 / x,
        (false, "ms") => 1e3 / x,
        (false, "us" | "µs") => 1e6 / x,
        _ => return None,
    };
    (fs.is_finite() && fs > 0.0).then_some(fs)
}

/// Parses a table (header optional, then rows) of `bytes`, after `skipped` preamble lines.
fn parse_table(path: &Path, bytes: &[u8], opts: &ReadOptions, skipped: u64) -> Result<Recording> {
    let Some(first_line) = bytes
        .split(|&b| b == b'\n')
        .find(|l| !l.trim_ascii().is_empty())
    else {
        return Err(Error::format(path, "empty file: no rows"));
    };
    let delimiter = opts
        .delimiter
        .unwrap_or_else(|| sniff_delimiter(first_line));
    let decimal_comma = delimiter != b',';

    let mut names: Vec<String> = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut header_line = None;
    let mut first_data_line = 0u64;
    let mut data_lines: Vec<u64> = Vec::new();
    // Data-row line numbers, for a time column's error messages (decided at the header).
    let mut keep_lines = opts.time_column.is_some();
    let mut rows = 0usize;
    let capacity = bytes.len() / first_line.len().max(1) + 1;

    for_each_row(path, bytes, delimiter, skipped, |line, n, fields| {
        if names.is_empty() {
            // First row: header or data?
            let cells: Vec<&[u8]> = fields.collect();
            let is_header = match opts.header {
                HeaderMode::Present => true,
                HeaderMode::Absent => false,
                HeaderMode::Auto => cells.iter().any(|c| parse_cell(c, decimal_comma).is_none()),
            };
            columns = (0..n).map(|_| Vec::with_capacity(capacity)).collect();
            if is_header {
                names = cells
                    .iter()
                    .map(|c| String::from_utf8_lossy(c.trim_ascii()).into_owned())
                    .collect();
                header_line = Some(line);
                keep_lines |=
                    opts.detect_time_column && names.iter().any(|c| time_scale(c).is_some());
                return Ok(());
            }
            names = (0..n).map(|j| format!("col{j}")).collect();
            return push_row(
                path,
                line,
                rows,
                &names,
                &mut columns,
                &mut cells.into_iter(),
                decimal_comma,
            )
            .map(|()| {
                first_data_line = line;
                if keep_lines {
                    data_lines.push(line);
                }
                rows += 1;
            });
        }
        // LabVIEW's `.lvm` names a last `Comment` column that its data rows leave out.
        if rows == 0 && header_line.is_some() && n + 1 == names.len() && is_comment(&names[n]) {
            names.pop();
            columns.pop();
        }
        if n != names.len() {
            let first = header_line.unwrap_or(first_data_line);
            return Err(Error::format(
                path,
                format!(
                    "line {line}: {n} fields, expected {} (as on line {first})",
                    names.len()
                ),
            ));
        }
        push_row(
            path,
            line,
            rows,
            &names,
            &mut columns,
            fields,
            decimal_comma,
        )?;
        if keep_lines {
            data_lines.push(line);
        }
        rows += 1;
        Ok(())
    })?;

    if rows == 0 {
        return Err(Error::format(
            path,
            format!(
                "header only (line {}): no data rows",
                header_line.unwrap_or(1)
            ),
        ));
    }

    // The time column: the one asked for, else (with a header of two or more columns) the
    // first whose name reads as time ([`time_scale`]).
    let time_index = match &opts.time_column {
        Some(sel) => Some(
            match sel {
                ChannelSelector::Index(i) if *i < names.len() => Some(*i),
                ChannelSelector::Index(_) => None,
                ChannelSelector::Name(n) => names.iter().position(|c| c == n),
            }
            .ok_or_else(|| Error::Unknown {
                kind: "time column".into(),
                name: sel.to_string(),
                known: known_list(names.iter().map(String::as_str)),
            })?,
        ),
        None if opts.detect_time_column && header_line.is_some() && names.len() >= 2 => {
            names.iter().position(|c| time_scale(c).is_some())
        }
        None => None,
    };
    let mut fs = None;
    let mut time_column = None;
    if let Some(t) = time_index {
        let detected = opts.time_column.is_none();
        let mut time = columns.remove(t);
        let tname = names.remove(t);
        let scale = time_scale(&tname).unwrap_or(1.0);
        if scale != 1.0 {
            time.iter_mut().for_each(|v| *v *= scale);
        }
        fs = Some(fs_from_time(&time).map_err(|(row, reason)| {
            let at = row
                .map(|r| format!("line {}: ", data_lines[r]))
                .unwrap_or_default();
            let how = if detected {
                " (taken as time from its name; --no-time-column reads it as a channel)"
            } else {
                ""
            };
            Error::format(path, format!("{at}time column `{tname}`{how}: {reason}"))
        })?);
        if columns.is_empty() {
            return Err(Error::format(
                path,
                "no data columns besides the time column",
            ));
        }
        time_column = Some(tname);
    }

    let channels = names
        .into_iter()
        .zip(columns)
        .map(|(name, samples)| Channel {
            name,
            samples,
            unit: Unit::Unknown,
        })
        .collect();
    Ok(Recording {
        path: path.to_path_buf(),
        format: FileFormat::Csv,
        channels,
        fs,
        metadata: Vec::new(),
        time_column,
        preamble: Vec::new(),
    })
}

/// Seconds per unit of a column whose header names time, `None` for any other name.
///
/// Case-insensitive: `t`, `time` or `zeit` (German), alone or followed by a unit after a
/// blank, `_`, `/`, `-` or in brackets: none, `s`, `sec`, `secs`, `second`, `seconds` → 1;
/// `ms`, `msec` → 10⁻³; `us`, `µs`, `usec` → 10⁻⁶; and LabVIEW's `X_Value` (seconds). So
/// `time`, `Time (s)`, `t[s]`, `time_ms` and `T/us` are time; `temp`, `tach`, `t1` and
/// `time_of_day` are not.
pub(crate) fn time_scale(name: &str) -> Option<f64> {
    let lower = name.trim().to_lowercase();
    let split = lower
        .find([' ', '_', '/', '-', '(', '['])
        .unwrap_or(lower.len());
    let (base, rest) = lower.split_at(split);
    if lower == "x_value" {
        return Some(1.0); // LabVIEW `.lvm`: the X column, time in seconds by default
    }
    if !matches!(base, "t" | "time" | "zeit") {
        return None;
    }
    let unit = rest.trim_matches(|c: char| {
        c.is_whitespace() || matches!(c, '_' | '/' | '-' | '(' | ')' | '[' | ']')
    });
    match unit {
        "" | "s" | "sec" | "secs" | "second" | "seconds" => Some(1.0),
        "ms" | "msec" => Some(1e-3),
        "us" | "µs" | "usec" => Some(1e-6),
        _ => None,
    }
}

/// Parses one data row into the columns.
fn push_row(
    path: &Path,
    line: u64,
    row: usize,
    names: &[String],
    columns: &mut [Vec<f64>],
    fields: &mut dyn Iterator<Item = &[u8]>,
    decimal_comma: bool,
) -> Result<()> {
    for (j, cell) in fields.enumerate() {
        let Some(v) = parse_cell(cell, decimal_comma) else {
            return Err(Error::format(
                path,
                format!(
                    "line {line}, column {} (`{}`): `{}` is not a number",
                    j + 1,
                    names[j],
                    String::from_utf8_lossy(cell.trim_ascii())
                ),
            ));
        };
        if !v.is_finite() {
            return Err(Error::NonFinite {
                channel: names[j].clone(),
                index: row,
                value: v,
            });
        }
        columns[j].push(v);
    }
    Ok(())
}

/// Sample rate from a time column in seconds: `1 / median(Δt)`.
///
/// # Errors
/// `(row, reason)` — the data row whose step is off (if any) and why: fewer than two rows, a
/// non-increasing median step, or a step deviating from the median by a relative more than
/// [`TIME_STEP_RTOL`].
fn fs_from_time(t: &[f64]) -> std::result::Result<f64, (Option<usize>, String)> {
    if t.len() < 2 {
        return Err((
            None,
            format!(
                "needs at least 2 rows to give a sample rate, has {}",
                t.len()
            ),
        ));
    }
    let dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = dt.clone();
    let mid = sorted.len() / 2;
    sorted.select_nth_unstable_by(mid, f64::total_cmp);
    let median = if sorted.len() % 2 == 1 {
        sorted[mid]
    } else {
        let lower = sorted[..mid]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lower + sorted[mid])
    };
    if !(median > 0.0 && median.is_finite()) {
        return Err((
            None,
            format!("times do not increase (median step {median} s)"),
        ));
    }
    for (i, d) in dt.iter().enumerate() {
        let rel = (d - median).abs() / median;
        if rel > TIME_STEP_RTOL {
            return Err((
                Some(i + 1),
                format!(
                    "not uniformly sampled: step {d} s deviates from the median step {median} s \
                     by a relative {rel:.3e} (limit {TIME_STEP_RTOL:e})"
                ),
            ));
        }
    }
    Ok(1.0 / median)
}

/// Writes columns of equal length as a comma-separated file with one header line,
/// atomically (see [`write_atomic`](super::write_atomic)).
///
/// Values are written with Rust's shortest round-trip `f64` formatting (`{}`), so reading
/// the file back gives bit-identical numbers. Header names are written as given (quoted by
/// the `csv` crate when they contain a comma, quote or newline).
///
/// # Errors
/// * [`Error::LengthMismatch`]: `header.len() != columns.len()` or columns of different
///   lengths;
/// * [`Error::NonFinite`]: a NaN or infinite value (named by its header);
/// * [`Error::InvalidParameter`]: no columns;
/// * [`Error::Io`]: writing failed.
///
/// # Example
/// ```
/// use gearscope::io::{read, write_csv, ReadOptions};
/// let path = std::env::temp_dir().join(format!("gearscope-doc-csv-{}.csv", std::process::id()));
/// let x = [0.1, 1.0 / 3.0, -2.5e-300];
/// write_csv(&path, &["f", "x"], &[&[0.0, 1.0, 2.0], &x]).unwrap();
/// let rec = read(&path, &ReadOptions::default()).unwrap();
/// assert_eq!(rec.channels[1].samples, x); // bit-exact
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_csv(path: &Path, header: &[&str], columns: &[&[f64]]) -> Result<()> {
    if columns.is_empty() {
        return Err(Error::invalid("columns", "no columns to write"));
    }
    if header.len() != columns.len() {
        return Err(Error::LengthMismatch {
            what: "CSV header and columns".into(),
            expected: columns.len(),
            got: header.len(),
        });
    }
    let len = columns[0].len();
    for (name, c) in header.iter().zip(columns) {
        if c.len() != len {
            return Err(Error::LengthMismatch {
                what: format!("CSV column `{name}`"),
                expected: len,
                got: c.len(),
            });
        }
        crate::signal::check_finite(name, c)?;
    }
    write_atomic(path, |w| {
        let mut hw = ::csv::Writer::from_writer(&mut *w);
        hw.write_record(header).map_err(std::io::Error::other)?;
        hw.flush()?;
        drop(hw);
        let mut line = String::with_capacity(24 * columns.len());
        for k in 0..len {
            line.clear();
            for (j, c) in columns.iter().enumerate() {
                if j > 0 {
                    line.push(',');
                }
                use std::fmt::Write as _;
                let _ = write!(line, "{}", c[k]);
            }
            line.push('\n');
            w.write_all(line.as_bytes())?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn sniffing() {
        assert_eq!(sniff_delimiter(b"a1,a2"), b',');
        assert_eq!(sniff_delimiter(b"1\t2"), b'\t');
        assert_eq!(sniff_delimiter(b"1,5;2,5"), b';');
        assert_eq!(sniff_delimiter(b"  1   2 \r"), WHITESPACE);
        assert_eq!(sniff_delimiter(b"x"), b',');
    }

    #[test]
    fn median_and_uniformity() {
        assert!((fs_from_time(&[0.0, 0.5, 1.0, 1.5]).unwrap() - 2.0).abs() < 1e-12);
        let (row, _) = fs_from_time(&[0.0, 1.0, 2.0, 3.1, 4.1]).unwrap_err();
        assert_eq!(row, Some(3));
        assert!(fs_from_time(&[3.0, 2.0, 1.0]).is_err());
        assert!(fs_from_time(&[0.0]).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        #[test]
        fn random_bytes_never_panic(b in proptest::collection::vec(any::<u8>(), 0..200)) {
            let _ = parse_csv(Path::new("r.csv"), &b, &ReadOptions::default());
            let opts = ReadOptions { time_column: Some(ChannelSelector::Index(0)), ..Default::default() };
            let _ = parse_csv(Path::new("r.csv"), &b, &opts);
        }

        #[test]
        fn random_text_never_panics(s in "[0-9a-z,;\t .\n\"-]{0,80}") {
            let opts = ReadOptions { time_column: Some(ChannelSelector::Index(0)), ..Default::default() };
            let _ = parse_csv(Path::new("r.csv"), s.as_bytes(), &opts);
            let _ = parse_csv(Path::new("r.csv"), s.as_bytes(), &ReadOptions::default());
        }
    }
}
