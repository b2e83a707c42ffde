//! WAV (RIFF/WAVE) reading and writing.
//!
//! Reading uses hound for integer PCM (8/16/24/32-bit, 24-bit also in 4-byte containers) and
//! 32-bit IEEE float, plain or `WAVE_FORMAT_EXTENSIBLE`. hound 3.5 refuses 64-bit IEEE float
//! ("bits per sample is not 32"), so [`scan_chunks`] walks the RIFF chunks itself and
//! [`decode_direct`] decodes that case. The same scan checks that the data chunk fits in the
//! file, so a truncated file is reported before any sample is decoded.
//!
//! [`decode_direct`] also decodes the two commonest layouts, 32-bit float (what
//! `gearscope simulate` writes) and plain 16-bit PCM, straight from the bytes: hound's
//! per-sample iterator took 8 % of `diagnose` on a 60 s, 51.2 kHz two-channel record (perf),
//! and the values are the same (f32 → f64 is exact; i16 · 2⁻¹⁵ as hound's `i32` path gives).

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
struct Layout<'a> {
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
    /// The data chunk's bytes (checked to lie inside the file).
    data: &'a [u8],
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
/// odd-length chunk is followed by a pad byte). Returns the fmt fields and the data bytes.
///
/// # Errors
/// A reason string for a missing RIFF/WAVE tag, a short or missing fmt chunk, a missing data
/// chunk, or a data chunk longer than the rest of the file (truncation).
fn scan_chunks(b: &[u8]) -> std::result::Result<Layout<'_>, String> {
    if b.len() < 12 || &b[0..4] != b"RIFF" || &b[8..12] != b"WAVE" {
        return Err("not a WAV file (no RIFF/WAVE header)".into());
    }
    let mut fmt: Option<(u16, u16, u16, u32, u16, u16)> = None;
    let mut at = 12usize;
    loop {
        if at + 8 > b.len() {
            return Err(match fmt {
                None => "truncated: no fmt chunk".into(),
                Some(_) => "truncated: no data chunk".into(),
            });
        }
        let id = &b[at..at + 4];
        let len = le32(b, at + 4) as usize;
        let body = at + 8;
        let rest = b.len() - body;
        if id == b"data" {
            let Some((format, valid_bits, channels, sample_rate, block_align, bits)) = fmt else {
                return Err("data chunk before fmt chunk".into());
            };
            if len > rest {
                return Err(format!(
                    "truncated: the data chunk declares {len} bytes but only {rest} follow"
                ));
            }
            return Ok(Layout {
                format,
                valid_bits,
                channels,
                sample_rate,
                block_align,
                bits,
                data: &b[body..body + len],
            });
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
            let c = &b[body..body + len];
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

/// Decodes the layouts read straight from the bytes (module docs): interleaved
/// little-endian 64-bit and 32-bit IEEE float, and plain 16-bit PCM scaled by 2⁻¹⁵, into one
/// vector per channel; `None` for every other layout (hound reads those, and 16-bit
/// containers with fewer valid bits).
fn decode_direct(l: &Layout<'_>) -> Option<std::result::Result<Vec<Vec<f64>>, String>> {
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
    Some(Ok(match bytes {
        8 => demux(l.data, n, 8, |v| {
            f64::from_le_bytes(v.try_into().expect("8 bytes"))
        }),
        4 => demux(l.data, n, 4, |v| {
            f64::from(f32::from_le_bytes(v.try_into().expect("4 bytes")))
        }),
        _ => demux(l.data, n, 2, |v| {
            f64::from(i16::from_le_bytes([v[0], v[1]])) * (1.0 / 32768.0)
        }),
    }))
}

/// Splits interleaved frames of `n` samples of `bytes` bytes each into one vector per
/// channel, each sample converted by `value` (one loop per layout, no per-sample dispatch).
fn demux(data: &[u8], n: usize, bytes: usize, value: impl Fn(&[u8]) -> f64) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::with_capacity(data.len() / (bytes * n)); n];
    for frame in data.chunks_exact(bytes * n) {
        for (ch, v) in out.iter_mut().zip(frame.chunks_exact(bytes)) {
            ch.push(value(v));
        }
    }
    out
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

/// Parses the bytes of a WAV file (see [`super::read`]).
pub(crate) fn parse_wav(path: &Path, bytes: &[u8]) -> Result<Recording> {
    let layout = scan_chunks(bytes).map_err(|r| Error::format(path, r))?;
    let (rate, data) = if let Some(d) = decode_direct(&layout) {
        (layout.sample_rate, d)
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
            let layout = scan_chunks(&b).unwrap();
            let direct = decode_direct(&layout).expect("a direct layout").unwrap();
            let (_, hound) = decode_hound(&b).unwrap();
            prop_assert_eq!(direct.len(), channels);
            for (d, h) in direct.iter().zip(&hound) {
                prop_assert_eq!(d.len(), frames.len());
                prop_assert!(d.iter().zip(h).all(|(a, b)| a.to_bits() == b.to_bits()));
            }
        }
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
