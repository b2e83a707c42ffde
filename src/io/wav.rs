//! WAV (RIFF/WAVE) reading and writing.
//!
//! Reading uses hound for integer PCM (8/16/24/32-bit, 24-bit also in 4-byte containers) and
//! 32-bit IEEE float, plain or `WAVE_FORMAT_EXTENSIBLE`. hound 3.5 refuses 64-bit IEEE float
//! ("bits per sample is not 32"), so [`scan_chunks`] walks the RIFF chunks itself and
//! [`decode_direct_into`] decodes that case. The same scan checks that the data chunk fits in
//! the file, so a truncated file is reported before any sample is decoded.
//!
//! [`decode_direct_into`] also decodes the two commonest layouts, 32-bit float (what
//! `gearscope simulate` writes) and plain 16-bit PCM, straight from the bytes: hound's
//! per-sample iterator took 8 % of `diagnose` on a 60 s, 51.2 kHz two-channel record (perf),
//! and the values are the same (f32 → f64 is exact; i16 · 2⁻¹⁵ as hound's `i32` path gives).
//! These layouts are read from the file in blocks ([`read_wav`]), so the file's bytes are
//! never held whole beside the samples.

use super::atomic::write_atomic;
use super::recording::{Channel, FileFormat, Recording};
use crate::signal::{check_finite, check_fs};
use crate::units::Unit;
use crate::{Error, Result};
use std::io::Cursor;
use std::path::Path;

/// Sample format for [`write_wav`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WavSampleFormat {
    /// 32-bit IEEE float (`WAVE_FORMAT_IEEE_FLOAT`), values stored as given (rounded to
    /// `f32`, ≈ 7 significant digits).
    #[default]
    Float32,
    /// 16-bit integer PCM. Full scale: 1.0 ↔ 32768 counts, i.e. a sample `x` is stored as
    /// `round(x · 32768)`, with `+1.0` clipped to 32767; reading scales back by 1/32768, so a
    /// round trip is exact to ±1/65536.
    Int16,
}

/// Format code of integer PCM.
const WAVE_FORMAT_PCM: u16 = 1;
/// Format code of IEEE float.
const WAVE_FORMAT_IEEE_FLOAT: u16 = 3;
/// Format code announcing a `WAVEFORMATEXTENSIBLE` fmt chunk.
const WAVE_FORMAT_EXTENSIBLE: u16 = 0xFFFE;

/// What [`scan_chunks`] learns from the fmt and data chunks.
#[derive(Debug)]
struct Layout {
    /// Effective format code (the `SubFormat` GUID's code for `WAVE_FORMAT_EXTENSIBLE`).
    format: u16,
    /// Valid bits per sample: the container's, or `wValidBitsPerSample` of a
    /// `WAVE_FORMAT_EXTENSIBLE` chunk (fewer bits than the container are left to hound).
    valid_bits: u16,
    /// Number of interleaved channels.
    channels: u16,
    /// Frames per second.
    sample_rate: u32,
    /// Bytes per frame.
    block_align: u16,
    /// Container bits per sample.
    bits: u16,
    /// Where the data chunk's bytes lie in the file (checked to lie inside it).
    data: std::ops::Range<usize>,
}

/// Little-endian u16 at `at`; caller guarantees the bounds.
fn le16(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

/// Little-endian u32 at `at`; caller guarantees the bounds.
fn le32(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// Walks the RIFF chunks of a WAVE file up to the data chunk (chunks are word-aligned: an
/// odd-length chunk is followed by a pad byte). Returns the fmt fields and where the data
/// bytes lie. `b` is the start of a file of `file_len` bytes (all of it, or a prefix:
/// `Ok(None)` when the chunks up to the data chunk's header do not fit in it).
///
/// # Errors
/// A reason string for a missing RIFF/WAVE tag, a short or missing fmt chunk, a missing data
/// chunk, or a data chunk longer than the rest of the file (truncation).
fn scan_chunks(b: &[u8], file_len: usize) -> std::result::Result<Option<Layout>, String> {
    if b.len() < 12 && file_len >= 12 {
        return Ok(None);
    }
    if b.len() < 12 || &b[0..4] != b"RIFF" || &b[8..12] != b"WAVE" {
        return Err("not a WAV file (no RIFF/WAVE header)".into());
    }
    let mut fmt: Option<(u16, u16, u16, u32, u16, u16)> = None;
    let mut at = 12usize;
    loop {
        if at + 8 > file_len {
            return Err(match fmt {
                None => "truncated: no fmt chunk".into(),
                Some(_) => "truncated: no data chunk".into(),
            });
        }
        if at + 8 > b.len() {
            return Ok(None);
        }
        let id = &b[at..at + 4];
        let len = le32(b, at + 4) as usize;
        let body = at + 8;
        let rest = file_len - body;
        if id == b"data" {
            let Some((format, valid_bits, channels, sample_rate, block_align, bits)) = fmt else {
                return Err("data chunk before fmt chunk".into());
            };
            if len > rest {
                return Err(format!(
                    "truncated: the data chunk declares {len} bytes but only {rest} follow"
                ));
            }
            return Ok(Some(Layout {
                format,
                valid_bits,
                channels,
                sample_rate,
                block_align,
                bits,
                data: body..body + len,
            }));
        }
        if len > rest {
            return Err(format!(
                "truncated: chunk `{}` declares {len} bytes but only {rest} follow",
                String::from_utf8_lossy(id)
            ));
        }
        if id == b"fmt " {
            if len < 16 {
                return Err(format!("fmt chunk too short ({len} bytes, need 16)"));
            }
            let Some(c) = b.get(body..body + len) else {
                return Ok(None);
            };
            let mut format = le16(c, 0);
            let mut valid_bits = le16(c, 14);
            if format == WAVE_FORMAT_EXTENSIBLE && len >= 40 {
                // SubFormat GUID at offset 24; its first two bytes are the format code;
                // wValidBitsPerSample at offset 18.
                format = le16(c, 24);
                valid_bits = le16(c, 18);
            }
            fmt = Some((
                format,
                valid_bits,
                le16(c, 2),
                le32(c, 4),
                le16(c, 12),
                le16(c, 14),
            ));
        }
        at = body + len + (len & 1);
    }
}

/// The sample width in bytes of the layouts read straight from the bytes (module docs):
/// interleaved little-endian 64-bit and 32-bit IEEE float, and plain 16-bit PCM; `None` for
/// every other layout (hound reads those, and 16-bit containers with fewer valid bits).
///
/// # Errors
/// Zero channels, a 64-bit float block align other than 8 per channel, a data chunk that is
/// not a whole number of frames.
fn direct_width(l: &Layout) -> Option<std::result::Result<usize, String>> {
    let bytes = match (l.format, l.bits, l.valid_bits) {
        (WAVE_FORMAT_IEEE_FLOAT, 64, _) => 8,
        (WAVE_FORMAT_IEEE_FLOAT, 32, _) => 4,
        (WAVE_FORMAT_PCM, 16, 16) => 2,
        _ => return None,
    };
    let n = l.channels as usize;
    if n == 0 {
        return Some(Err("file contains zero channels".into()));
    }
    if l.block_align as usize != bytes * n {
        if bytes != 8 {
            return None; // an unusual block align: hound's reading applies
        }
        return Some(Err(format!(
            "64-bit float with block align {} (expected {} for {n} channels)",
            l.block_align,
            8 * n
        )));
    }
    if !l.data.len().is_multiple_of(bytes * n) {
        return Some(Err(
            "data chunk length is not a whole number of frames".into()
        ));
    }
    Some(Ok(bytes))
}

/// Appends the whole frames of `data` (interleaved, `out.len()` channels, samples `bytes`
/// wide as [`direct_width`] found) to one vector per channel: f64 as stored, f32 widened
/// (exact), i16 scaled by 2⁻¹⁵.
fn decode_direct_into(out: &mut [Vec<f64>], data: &[u8], bytes: usize) {
    match bytes {
        8 => demux(out, data, 8, |v| {
            f64::from_le_bytes(v.try_into().expect("8 bytes"))
        }),
        4 => demux(out, data, 4, |v| {
            f64::from(f32::from_le_bytes(v.try_into().expect("4 bytes")))
        }),
        _ => demux(out, data, 2, |v| {
            f64::from(i16::from_le_bytes([v[0], v[1]])) * (1.0 / 32768.0)
        }),
    }
}

/// One empty vector per channel of `layout`, each with room for its samples of `width` bytes.
fn empty_channels(layout: &Layout, width: usize) -> Vec<Vec<f64>> {
    let n = layout.channels as usize;
    vec![Vec::with_capacity(layout.data.len() / (width * n)); n]
}

/// Splits interleaved frames of `out.len()` samples of `bytes` bytes each onto one vector per
/// channel, each sample converted by `value` (one loop per layout, no per-sample dispatch).
fn demux(out: &mut [Vec<f64>], data: &[u8], bytes: usize, value: impl Fn(&[u8]) -> f64) {
    for frame in data.chunks_exact(bytes * out.len()) {
        for (ch, v) in out.iter_mut().zip(frame.chunks_exact(bytes)) {
            ch.push(value(v));
        }
    }
}

/// Decodes all samples with hound into one vector per channel, integers scaled by
/// 2^(bits−1) (bits = valid bits for `WAVE_FORMAT_EXTENSIBLE`).
fn decode_hound(bytes: &[u8]) -> std::result::Result<(u32, Vec<Vec<f64>>), String> {
    let reader = hound::WavReader::new(Cursor::new(bytes)).map_err(|e| e.to_string())?;
    let spec = reader.spec();
    let n = spec.channels as usize;
    // `len` comes from the data chunk, which scan_chunks checked against the file size.
    let per_channel = reader.len() as usize / n.max(1);
    let mut out = vec![Vec::with_capacity(per_channel); n];
    let bad = |k: usize, e: hound::Error| format!("sample {} of ch{}: {e}", k / n, k % n);
    match spec.sample_format {
        hound::SampleFormat::Int => {
            let scale = 1.0 / f64::powi(2.0, i32::from(spec.bits_per_sample) - 1);
            for (k, s) in reader.into_samples::<i32>().enumerate() {
                out[k % n].push(f64::from(s.map_err(|e| bad(k, e))?) * scale);
            }
        }
        hound::SampleFormat::Float => {
            for (k, s) in reader.into_samples::<f32>().enumerate() {
                out[k % n].push(f64::from(s.map_err(|e| bad(k, e))?));
            }
        }
    }
    Ok((spec.sample_rate, out))
}

/// Bytes read at a time from a WAV file's data chunk ([`read_wav`]), and the prefix searched
/// for its header first.
const READ_BLOCK: usize = 1 << 20;

/// Reads a WAV file (see [`super::read`]). The layouts [`direct_width`] takes are decoded
/// from the file block by block: the whole file is never held as bytes beside its samples
/// (25 MB for a 60 s, 51.2 kHz two-channel float record). Others are read whole and parsed by
/// [`parse_wav`].
///
/// # Errors
/// As [`parse_wav`]; [`Error::Io`] when the file cannot be read.
pub(crate) fn read_wav(path: &Path) -> Result<Recording> {
    use std::io::{Read, Seek, SeekFrom};
    let io = |e| Error::io(path, e);
    let mut file = std::fs::File::open(path).map_err(io)?;
    let file_len = file.metadata().map_err(io)?.len() as usize;
    let mut head = Vec::with_capacity(READ_BLOCK.min(file_len));
    (&mut file)
        .take(READ_BLOCK as u64)
        .read_to_end(&mut head)
        .map_err(io)?;
    let layout = scan_chunks(&head, file_len).map_err(|r| Error::format(path, r))?;
    let streamed = layout.and_then(|l| direct_width(&l).map(|w| (l, w)));
    let Some((layout, width)) = streamed else {
        // The header beyond the first block, or a layout hound reads: the whole file.
        file.read_to_end(&mut head).map_err(io)?;
        return parse_wav(path, &head);
    };
    let width = width.map_err(|r| Error::format(path, r))?;
    if layout.sample_rate == 0 {
        return Err(Error::format(path, "sample rate is 0 in the WAV header"));
    }
    let frame = width * layout.channels as usize;
    let mut out = empty_channels(&layout, width);
    // Whole frames block by block (the data length is a whole number of frames).
    file.seek(SeekFrom::Start(layout.data.start as u64))
        .map_err(io)?;
    let mut block = vec![0u8; (READ_BLOCK / frame).max(1) * frame];
    let mut left = layout.data.len();
    while left > 0 {
        let want = left.min(block.len());
        file.read_exact(&mut block[..want]).map_err(io)?;
        decode_direct_into(&mut out, &block[..want], width);
        left -= want;
    }
    recording(path, layout.sample_rate, out)
}

/// Parses the bytes of a WAV file (see [`super::read`]).
pub(crate) fn parse_wav(path: &Path, bytes: &[u8]) -> Result<Recording> {
    let layout = scan_chunks(bytes, bytes.len())
        .map_err(|r| Error::format(path, r))?
        .ok_or_else(|| Error::Internal("WAV scan of a whole file asked for more bytes".into()))?;
    let (rate, data) = if let Some(w) = direct_width(&layout) {
        let data = w.map(|w| {
            let mut out = empty_channels(&layout, w);
            decode_direct_into(&mut out, &bytes[layout.data.clone()], w);
            out
        });
        (layout.sample_rate, data)
    } else if layout.format != WAVE_FORMAT_PCM && layout.format != WAVE_FORMAT_IEEE_FLOAT {
        return Err(Error::format(
            path,
            format!(
                "unsupported WAV format code {:#06x} (only PCM and IEEE float)",
                layout.format
            ),
        ));
    } else {
        match decode_hound(bytes) {
            Ok((rate, d)) => (rate, Ok(d)),
            Err(e) => (0, Err(e)),
        }
    };
    let data = data.map_err(|r| Error::format(path, format!("invalid WAV: {r}")))?;
    recording(path, rate, data)
}

/// The [`Recording`] of decoded channels `data` at `rate` frames per second.
///
/// # Errors
/// A rate of 0; a non-finite sample (channel named `ch<i>`).
fn recording(path: &Path, rate: u32, data: Vec<Vec<f64>>) -> Result<Recording> {
    if rate == 0 {
        return Err(Error::format(path, "sample rate is 0 in the WAV header"));
    }
    let mut channels = Vec::with_capacity(data.len());
    for (i, samples) in data.into_iter().enumerate() {
        let name = format!("ch{i}");
        check_finite(&name, &samples)?;
        channels.push(Channel {
            name,
            samples,
            unit: Unit::Unknown,
        });
    }
    Ok(Recording {
        path: path.to_path_buf(),
        format: FileFormat::Wav,
        channels,
        fs: Some(f64::from(rate)),
        metadata: Vec::new(),
        time_column: None,
        preamble: Vec::new(),
    })
}

/// Writes channels of equal length as an interleaved WAV file, atomically (see
/// [`write_atomic`](super::write_atomic)).
///
/// `fs` is the sample rate in Hz; WAV stores it as an integer, so it must be a whole number.
/// See [`WavSampleFormat`] for the sample encoding and full scale.
///
/// # Errors
/// * [`Error::InvalidParameter`]: no channels, more than 65 535 channels, `fs` not a whole
///   number in 1..=2³²−1 Hz, a sample that does not fit (`|x| > 1` for
///   [`WavSampleFormat::Int16`], beyond the `f32` range for [`WavSampleFormat::Float32`]);
/// * [`Error::LengthMismatch`]: channels of different lengths;
/// * [`Error::NonFinite`]: a NaN or infinite sample (channel named `ch<i>`);
/// * [`Error::Io`] / [`Error::Format`]: writing failed (e.g. data over 4 GiB).
///
/// # Example
/// ```
/// use gearscope::io::{read, write_wav, ReadOptions, WavSampleFormat};
/// let path = std::env::temp_dir().join(format!("gearscope-doc-wav-{}.wav", std::process::id()));
/// write_wav(&path, &[&[0.0, 0.5, -1.0], &[0.25, -0.25, 0.0]], 8000.0, WavSampleFormat::Int16)
///     .unwrap();
/// let rec = read(&path, &ReadOptions::default()).unwrap();
/// assert_eq!(rec.fs(), Some(8000.0));
/// assert_eq!(rec.channels[0].samples, [0.0, 0.5, -1.0]); // exact: multiples of 1/32768
/// assert_eq!(rec.channel_names(), ["ch0", "ch1"]);
/// std::fs::remove_file(&path).unwrap();
/// ```
pub fn write_wav(path: &Path, channels: &[&[f64]], fs: f64, format: WavSampleFormat) -> Result<()> {
    let bytes = encode_wav(channels, fs, format).map_err(|e| match e {
        EncodeError::Ours(e) => e,
        EncodeError::Hound(r) => Error::format(path, format!("cannot encode WAV: {r}")),
    })?;
    write_atomic(path, |w| w.write_all(&bytes))
}

/// An error of [`encode_wav`]: ours (already complete) or hound's (needs the path).
enum EncodeError {
    /// A validation error.
    Ours(Error),
    /// hound failed to encode.
    Hound(hound::Error),
}

impl From<Error> for EncodeError {
    fn from(e: Error) -> Self {
        EncodeError::Ours(e)
    }
}

impl From<hound::Error> for EncodeError {
    fn from(e: hound::Error) -> Self {
        EncodeError::Hound(e)
    }
}

/// Validates and encodes a WAV file in memory.
fn encode_wav(
    channels: &[&[f64]],
    fs: f64,
    format: WavSampleFormat,
) -> std::result::Result<Vec<u8>, EncodeError> {
    let Some(first) = channels.first() else {
        return Err(Error::invalid("channels", "no channels to write").into());
    };
    let n_ch = u16::try_from(channels.len()).map_err(|_| {
        Error::invalid(
            "channels",
            format!("{} channels (max 65535)", channels.len()),
        )
    })?;
    check_fs(fs)?;
    if fs.fract() != 0.0 || fs > f64::from(u32::MAX) {
        return Err(Error::invalid(
            "fs",
            format!("WAV stores a whole number of Hz up to 4294967295, got {fs}"),
        )
        .into());
    }
    let len = first.len();
    for (i, c) in channels.iter().enumerate() {
        if c.len() != len {
            return Err(Error::LengthMismatch {
                what: format!("WAV channel ch{i}"),
                expected: len,
                got: c.len(),
            }
            .into());
        }
        check_finite(&format!("ch{i}"), c)?;
    }
    let (bits, sample_format) = match format {
        WavSampleFormat::Float32 => (32, hound::SampleFormat::Float),
        WavSampleFormat::Int16 => (16, hound::SampleFormat::Int),
    };
    let spec = hound::WavSpec {
        channels: n_ch,
        sample_rate: fs as u32,
        bits_per_sample: bits,
        sample_format,
    };
    let out_of_range = |c: usize, k: usize, x: f64, what: &str| {
        Error::invalid(
            "samples",
            format!("sample {k} of ch{c} = {x} is outside {what}"),
        )
    };
    let mut cursor = Cursor::new(Vec::with_capacity(
        44 + len * channels.len() * bits as usize / 8,
    ));
    {
        let mut w = hound::WavWriter::new(&mut cursor, spec)?;
        for k in 0..len {
            for (c, ch) in channels.iter().enumerate() {
                let x = ch[k];
                match format {
                    WavSampleFormat::Float32 => {
                        let y = x as f32;
                        if !y.is_finite() {
                            return Err(out_of_range(c, k, x, "the f32 range").into());
                        }
                        w.write_sample(y)?;
                    }
                    WavSampleFormat::Int16 => {
                        if x.abs() > 1.0 {
                            return Err(out_of_range(c, k, x, "16-bit full scale [-1, 1]").into());
                        }
                        w.write_sample((x * 32768.0).round().min(32767.0) as i16)?;
                    }
                }
            }
        }
        w.finalize()?;
    }
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn encode(ch: &[&[f64]], fmt: WavSampleFormat) -> Vec<u8> {
        match encode_wav(ch, 100.0, fmt) {
            Ok(b) => b,
            Err(_) => panic!("encode failed"),
        }
    }

    proptest! {
        /// The bytes-level decoder agrees exactly with hound's (an independent reader) on
        /// the layouts it takes over: 32-bit float and 16-bit PCM, 1 to 3 channels.
        #[test]
        fn direct_decoding_matches_hound(
            frames in proptest::collection::vec(
                proptest::collection::vec(-1.0f64..1.0, 3), 1..200),
            channels in 1usize..=3,
            int in any::<bool>(),
        ) {
            let cols: Vec<Vec<f64>> = (0..channels)
                .map(|c| frames.iter().map(|f| f[c]).collect())
                .collect();
            let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
            let fmt = if int { WavSampleFormat::Int16 } else { WavSampleFormat::Float32 };
            let b = encode(&refs, fmt);
            let layout = scan_chunks(&b, b.len()).unwrap().unwrap();
            prop_assert!(direct_width(&layout).is_some(), "a direct layout");
            let direct = parse_wav(Path::new("p.wav"), &b).unwrap();
            let (_, hound) = decode_hound(&b).unwrap();
            prop_assert_eq!(direct.channels.len(), channels);
            for (d, h) in direct.channels.iter().zip(&hound) {
                prop_assert_eq!(d.samples.len(), frames.len());
                prop_assert!(d.samples.iter().zip(h).all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
    }

    fn temp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("gearscope-wav-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    /// Read from the file block by block, records of several blocks (frames of 6 and 12
    /// bytes, which do not divide the block) decode as hound decodes the whole file, bit
    /// for bit; a file whose header outgrows the first block (a 1.5 MB chunk before the data)
    /// is read whole, with the same result.
    #[test]
    fn block_reading_matches_hound_across_blocks_and_long_headers() {
        let frames = 200_003; // 2.4 MB of 3-channel f32, 1.2 MB of 3-channel i16
        let cols: Vec<Vec<f64>> = (0..3)
            .map(|c| {
                (0..frames)
                    .map(|k| ((k * (c + 3)) as f64 * 0.001).sin() * 0.9)
                    .collect()
            })
            .collect();
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        for fmt in [WavSampleFormat::Float32, WavSampleFormat::Int16] {
            let b = encode(&refs, fmt);
            // The same file with a 1.5 MB `LIST` chunk between fmt and data.
            let layout = scan_chunks(&b, b.len()).unwrap().unwrap();
            let fmt_end = layout.data.start - 8;
            let mut long = b[..fmt_end].to_vec();
            long.extend_from_slice(b"LIST");
            long.extend_from_slice(&1_500_001u32.to_le_bytes());
            long.extend(std::iter::repeat_n(7u8, 1_500_002)); // odd length + pad byte
            long.extend_from_slice(&b[fmt_end..]);
            let riff = (long.len() - 8) as u32;
            long[4..8].copy_from_slice(&riff.to_le_bytes());
            let (_, hound) = decode_hound(&b).unwrap();
            for (name, bytes) in [("blocks.wav", &b), ("long_header.wav", &long)] {
                let p = temp(name);
                std::fs::write(&p, bytes).unwrap();
                let r = read_wav(&p).unwrap();
                assert_eq!(r.fs, Some(100.0), "{name}");
                for (d, h) in r.channels.iter().zip(&hound) {
                    assert_eq!(d.samples.len(), frames, "{name} {fmt:?}");
                    assert!(
                        d.samples
                            .iter()
                            .zip(h)
                            .all(|(a, b)| a.to_bits() == b.to_bits()),
                        "{name} {fmt:?}"
                    );
                }
            }
        }
    }

    /// A file cut anywhere is a format error naming it, whether read from disk (in blocks)
    /// or parsed from bytes.
    #[test]
    fn every_truncation_of_a_file_on_disk_is_a_format_error() {
        let b = encode(
            &[&[0.1, 0.2, 0.3], &[0.0, -0.5, 0.5]],
            WavSampleFormat::Float32,
        );
        let p = temp("cut.wav");
        for cut in 0..b.len() {
            std::fs::write(&p, &b[..cut]).unwrap();
            match read_wav(&p) {
                Err(Error::Format { path, .. }) => assert_eq!(path, p),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
        std::fs::write(&p, &b).unwrap();
        assert_eq!(read_wav(&p).unwrap().channels[1].samples, [0.0, -0.5, 0.5]);
    }

    #[test]
    fn every_truncation_is_a_format_error() {
        let b = encode(
            &[&[0.1, 0.2, 0.3], &[0.0, -0.5, 0.5]],
            WavSampleFormat::Int16,
        );
        assert!(parse_wav(Path::new("x.wav"), &b).is_ok());
        for cut in 0..b.len() {
            match parse_wav(Path::new("x.wav"), &b[..cut]) {
                Err(Error::Format { path, .. }) => assert_eq!(path, Path::new("x.wav")),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
    }

    #[test]
    fn int16_clips_plus_one_and_rejects_beyond() {
        let b = encode(&[&[1.0, -1.0]], WavSampleFormat::Int16);
        let r = parse_wav(Path::new("x.wav"), &b).unwrap();
        assert_eq!(r.channels[0].samples, [32767.0 / 32768.0, -1.0]);
        assert!(encode_wav(&[&[1.0001]], 100.0, WavSampleFormat::Int16).is_err());
        assert!(encode_wav(&[&[0.0]], 100.5, WavSampleFormat::Int16).is_err());
        assert!(encode_wav(&[&[0.0], &[]], 100.0, WavSampleFormat::Int16).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        #[test]
        fn random_bytes_never_panic(mut b in proptest::collection::vec(any::<u8>(), 0..200), riff in any::<bool>()) {
            if riff && b.len() >= 12 {
                b[0..4].copy_from_slice(b"RIFF");
                b[8..12].copy_from_slice(b"WAVE");
            }
            let _ = parse_wav(Path::new("r.wav"), &b);
        }

        #[test]
        fn mutated_valid_file_never_panics(pos in 0usize..60, val in any::<u8>()) {
            let mut b = encode(&[&[0.1, 0.2, 0.3], &[0.0, -0.5, 0.5]], WavSampleFormat::Float32);
            let p = pos % b.len();
            b[p] = val;
            let _ = parse_wav(Path::new("m.wav"), &b);
        }
    }
}
