//! Integration tests of `gearscope::io`: WAV/CSV/MAT readers, writers, committed fixtures
//! (fixtures/io, from tools/gen_io_fixtures.py) and the third-party data in ../shared/data.

use gearscope::io::{
    read, write_atomic, write_csv, write_wav, ChannelSelector, FileFormat, HeaderMode, ReadOptions,
    Recording, WavSampleFormat,
};
use gearscope::Error;
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

mod util;
use util::shared_data;

// ---------------------------------------------------------------------------------------
// helpers

/// A fresh, empty directory unique to this process and call.
fn temp_dir() -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "gearscope-io-tests-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `content` to `name` in a fresh temp dir and reads it with `opts`.
fn read_str(name: &str, content: &[u8], opts: &ReadOptions) -> gearscope::Result<Recording> {
    let p = temp_dir().join(name);
    std::fs::write(&p, content).unwrap();
    read(&p, opts)
}

fn csv(content: &str) -> gearscope::Result<Recording> {
    read_str("t.csv", content.as_bytes(), &ReadOptions::default())
}

fn fixture(name: &str) -> PathBuf {
    util::fixture(&format!("io/{name}"))
}

fn idx(i: usize) -> ChannelSelector {
    ChannelSelector::Index(i)
}

fn name(n: &str) -> ChannelSelector {
    ChannelSelector::Name(n.into())
}

/// `Format` error text, or panic.
fn format_reason(r: gearscope::Result<Recording>) -> String {
    match r {
        Err(Error::Format { reason, .. }) => reason,
        other => panic!("expected a Format error, got {other:?}"),
    }
}

/// A 64-bit IEEE-float WAV built by hand (hound cannot write one): plain
/// `WAVE_FORMAT_IEEE_FLOAT` with an 18-byte fmt chunk, or `WAVE_FORMAT_EXTENSIBLE`.
fn wav_f64(channels: &[&[f64]], fs: u32, extensible: bool) -> Vec<u8> {
    let n = channels.len() as u16;
    let frames = channels[0].len();
    let mut fmt = Vec::new();
    fmt.extend_from_slice(&(if extensible { 0xFFFEu16 } else { 3 }).to_le_bytes());
    fmt.extend_from_slice(&n.to_le_bytes());
    fmt.extend_from_slice(&fs.to_le_bytes());
    fmt.extend_from_slice(&(fs * 8 * u32::from(n)).to_le_bytes());
    fmt.extend_from_slice(&(8 * n).to_le_bytes());
    fmt.extend_from_slice(&64u16.to_le_bytes());
    if extensible {
        fmt.extend_from_slice(&22u16.to_le_bytes()); // cbSize
        fmt.extend_from_slice(&64u16.to_le_bytes()); // valid bits
        fmt.extend_from_slice(&0u32.to_le_bytes()); // channel mask
                                                    // KSDATAFORMAT_SUBTYPE_IEEE_FLOAT
        fmt.extend_from_slice(&[
            3, 0, 0, 0, 0, 0, 0x10, 0, 0x80, 0, 0, 0xAA, 0, 0x38, 0x9B, 0x71,
        ]);
    } else {
        fmt.extend_from_slice(&0u16.to_le_bytes());
    }
    let mut data = Vec::new();
    for k in 0..frames {
        for c in channels {
            data.extend_from_slice(&c[k].to_le_bytes());
        }
    }
    let mut b = Vec::new();
    b.extend_from_slice(b"RIFF");
    b.extend_from_slice(&((4 + 8 + fmt.len() + 8 + data.len()) as u32).to_le_bytes());
    b.extend_from_slice(b"WAVE");
    b.extend_from_slice(b"fmt ");
    b.extend_from_slice(&(fmt.len() as u32).to_le_bytes());
    b.extend_from_slice(&fmt);
    b.extend_from_slice(b"data");
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend_from_slice(&data);
    b
}

/// Writes integer samples (interleaved by channel) with hound at `bits`.
fn hound_int_wav(path: &Path, bits: u16, channels: &[Vec<i32>], fs: u32) {
    let spec = hound::WavSpec {
        channels: channels.len() as u16,
        sample_rate: fs,
        bits_per_sample: bits,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for k in 0..channels[0].len() {
        for c in channels {
            w.write_sample(c[k]).unwrap();
        }
    }
    w.finalize().unwrap();
}

// ---------------------------------------------------------------------------------------
// WAV

#[test]
fn wav_integer_pcm_every_bit_depth_scales_by_2_pow_bits_minus_1() {
    for bits in [8u16, 16, 24, 32] {
        let full = 1i64 << (bits - 1);
        let (min, max) = (-full, full - 1);
        let ch0: Vec<i32> = [min, -1, 0, 1, max, full / 2]
            .iter()
            .map(|&v| v as i32)
            .collect();
        let ch1: Vec<i32> = ch0.iter().rev().copied().collect();
        let p = temp_dir().join(format!("int{bits}.wav"));
        hound_int_wav(&p, bits, &[ch0.clone(), ch1.clone()], 44_100);
        let rec = read(&p, &ReadOptions::default()).unwrap();
        assert_eq!(rec.format, FileFormat::Wav);
        assert_eq!(rec.fs(), Some(44_100.0));
        assert_eq!(rec.channel_names(), ["ch0", "ch1"], "{bits} bits");
        for (ch, ints) in rec.channels.iter().zip([&ch0, &ch1]) {
            let want: Vec<f64> = ints.iter().map(|&v| v as f64 / full as f64).collect();
            assert_eq!(ch.samples, want, "{bits} bits");
        }
        assert_eq!(rec.channels[0].samples[0], -1.0);
        assert!(rec.channels[0].samples[4] < 1.0);
    }
}

#[test]
fn wav_float32_and_float64_plain_and_extensible() {
    let a = [0.0, 0.5, -0.25, 1.5, -3.0e-5];
    let b = [1.0, -1.0, 0.125, 2.0, 1.0e-3];
    // float32 via hound (which writes WAVE_FORMAT_EXTENSIBLE for 32 bits).
    let p = temp_dir().join("f32.wav");
    let spec = hound::WavSpec {
        channels: 2,
        sample_rate: 12_000,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    for k in 0..a.len() {
        w.write_sample(a[k] as f32).unwrap();
        w.write_sample(b[k] as f32).unwrap();
    }
    w.finalize().unwrap();
    let rec = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!(rec.fs(), Some(12_000.0));
    let want: Vec<f64> = a.iter().map(|&x| f64::from(x as f32)).collect();
    assert_eq!(rec.channels[0].samples, want);

    // float64, both header layouts: bit-exact.
    for ext in [false, true] {
        let rec = read_str(
            "f64.wav",
            &wav_f64(&[&a, &b], 48_000, ext),
            &Default::default(),
        )
        .unwrap();
        assert_eq!(rec.fs(), Some(48_000.0));
        assert_eq!(rec.channels[0].samples, a, "extensible={ext}");
        assert_eq!(rec.channels[1].samples, b, "extensible={ext}");
    }
}

#[test]
fn wav_many_channels() {
    let chans: Vec<Vec<i32>> = (0..5)
        .map(|c| (0..10).map(|k| 100 * c + k).collect())
        .collect();
    let p = temp_dir().join("five.wav");
    hound_int_wav(&p, 16, &chans, 1000);
    let rec = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!(rec.channels.len(), 5);
    assert_eq!(
        rec.channel(&name("ch4")).unwrap().samples[9],
        409.0 / 32768.0
    );
    let s = rec.signal(&idx(3)).unwrap();
    assert_eq!((s.len(), s.fs(), s.name()), (10, 1000.0, "ch3"));
}

#[test]
fn wav_truncated_and_corrupt_are_format_errors_with_the_path() {
    let p = fixture("truncated.wav");
    match read(&p, &ReadOptions::default()) {
        Err(Error::Format { path, reason }) => {
            assert_eq!(path, p);
            assert_eq!(
                reason,
                "truncated: the data chunk declares 200 bytes but only 80 follow"
            );
        }
        other => panic!("{other:?}"),
    }
    let r = read_str("junk.wav", b"RIFF\x10\0\0\0WAVEjunk", &Default::default());
    assert!(matches!(r, Err(Error::Format { .. })), "{r:?}");
    let r = read_str("text.wav", b"hello, world", &Default::default());
    assert!(matches!(r, Err(Error::Format { .. })), "{r:?}");
    let r = read_str("empty.wav", b"", &Default::default());
    assert!(matches!(r, Err(Error::Format { .. })), "{r:?}");
}

#[test]
fn wav_nan_sample_is_non_finite() {
    let r = read_str(
        "nan.wav",
        &wav_f64(&[&[0.0, 1.0], &[0.0, f64::NAN]], 100, false),
        &Default::default(),
    );
    match r {
        Err(Error::NonFinite { channel, index, .. }) => {
            assert_eq!((channel.as_str(), index), ("ch1", 1))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn write_wav_round_trips() {
    let d = temp_dir();
    let a: Vec<f64> = (0..300).map(|k| (k as f64 * 0.1).sin() * 0.9).collect();
    let b: Vec<f64> = a.iter().map(|x| -x / 3.0).collect();
    let p = d.join("float.wav");
    write_wav(&p, &[&a, &b, &a], 25_600.0, WavSampleFormat::Float32).unwrap();
    let rec = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!((rec.channels.len(), rec.fs()), (3, Some(25_600.0)));
    for (got, want) in rec.channels[1].samples.iter().zip(&b) {
        assert_eq!(*got, f64::from(*want as f32));
    }
    let p = d.join("int16.wav");
    write_wav(&p, &[&a, &b], 8000.0, WavSampleFormat::Int16).unwrap();
    let rec = read(&p, &ReadOptions::default()).unwrap();
    for (got, want) in rec.channels[0].samples.iter().zip(&a) {
        // Int16: round(x * 32768) / 32768, so |error| <= 1/65536.
        assert!((got - want).abs() <= 1.0 / 65536.0, "{got} vs {want}");
    }
    assert!(write_wav(
        &d.join("bad.wav"),
        &[&a, &a[1..]],
        8000.0,
        WavSampleFormat::Int16
    )
    .is_err());
    assert!(write_wav(
        &d.join("bad.wav"),
        &[&[2.0]],
        8000.0,
        WavSampleFormat::Int16
    )
    .is_err());
    assert!(write_wav(
        &d.join("bad.wav"),
        &[&[f64::NAN]],
        8000.0,
        WavSampleFormat::Float32
    )
    .is_err());
    assert!(!d.join("bad.wav").exists());
}

#[test]
fn fixture_stereo16_wav() {
    let rec = read(&fixture("stereo16.wav"), &ReadOptions::default()).unwrap();
    assert_eq!(rec.fs(), Some(8000.0));
    assert_eq!(rec.channel_names(), ["ch0", "ch1"]);
    assert_eq!(rec.channels[0].samples.len(), 64);
    // ch0 = round(16384 sin(2 pi k / 8)) / 32768; ch1 = -/+ 0.25 alternating.
    for (k, v) in rec.channels[0].samples.iter().enumerate() {
        let want =
            (16384.0 * (2.0 * std::f64::consts::PI * k as f64 / 8.0).sin()).round() / 32768.0;
        assert_eq!(*v, want, "k={k}");
    }
    assert_eq!(rec.channels[1].samples[..3], [-0.25, 0.25, -0.25]);
}

// ---------------------------------------------------------------------------------------
// CSV

#[test]
fn csv_delimiters_are_detected() {
    for (sep, file) in [
        (",", "t.csv"),
        ("\t", "t.tsv"),
        (";", "t.txt"),
        ("   ", "t.txt"),
    ] {
        let text = format!("x{sep}y\n1{sep}2\n3.5{sep}-4e-3\n");
        let rec = read_str(file, text.as_bytes(), &ReadOptions::default()).unwrap();
        assert_eq!(rec.channel_names(), ["x", "y"], "sep {sep:?}");
        assert_eq!(rec.channels[1].samples, [2.0, -4e-3], "sep {sep:?}");
    }
    // An explicit delimiter is used as given (sniffing knows only tab, `;`, `,` and blanks).
    let opts = ReadOptions {
        delimiter: Some(b'|'),
        ..Default::default()
    };
    let rec = read_str("t.csv", b"a|b\n1|2\n", &opts).unwrap();
    assert_eq!(rec.channel_names(), ["a", "b"]);
}

#[test]
fn csv_header_detection_and_modes() {
    let rec = csv("1,2\n3,4\n").unwrap();
    assert_eq!(rec.channel_names(), ["col0", "col1"]);
    assert_eq!(rec.channels[0].samples, [1.0, 3.0]);
    let present = ReadOptions {
        header: HeaderMode::Present,
        ..Default::default()
    };
    let rec = read_str("t.csv", b"1,2\n3,4\n", &present).unwrap();
    assert_eq!(rec.channel_names(), ["1", "2"]);
    assert_eq!(rec.channels[0].samples, [3.0]);
    let absent = ReadOptions {
        header: HeaderMode::Absent,
        ..Default::default()
    };
    let reason = format_reason(read_str("t.csv", b"a,b\n1,2\n", &absent));
    assert!(reason.contains("line 1, column 1 (`col0`)"), "{reason}");
    // Quoted header, CRLF, BOM and blank lines.
    let rec = csv("\u{feff}\"a 1\",b\r\n\r\n1,2\r\n3,4\r\n").unwrap();
    assert_eq!(rec.channel_names(), ["a 1", "b"]);
    assert_eq!(rec.channels[1].samples, [2.0, 4.0]);
}

#[test]
fn csv_columns_by_name_and_index_and_unknown() {
    let rec = csv("a1,a2,a3\n1,2,3\n4,5,6\n").unwrap();
    assert_eq!(rec.channel(&name("a2")).unwrap().samples, [2.0, 5.0]);
    assert_eq!(rec.channel(&idx(2)).unwrap().samples, [3.0, 6.0]);
    assert_eq!(rec.channel(&"a3".parse().unwrap()).unwrap().name, "a3");
    for sel in [idx(3), name("a4")] {
        match rec.channel(&sel) {
            Err(Error::Unknown { kind, name, known }) => {
                assert_eq!(kind, "channel");
                assert_eq!(name, sel.to_string());
                assert_eq!(known, "0:a1, 1:a2, 2:a3");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn csv_missing_fs_and_override() {
    let p = temp_dir().join("nofs.csv");
    std::fs::write(&p, "a\n1\n2\n").unwrap();
    let rec = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!(rec.fs(), None);
    match rec.signal(&idx(0)) {
        Err(Error::MissingSampleRate { path }) => assert_eq!(path, p),
        other => panic!("{other:?}"),
    }
    // The moving form gives the same errors: an unknown channel before the missing rate.
    match rec.clone().into_signals(&[idx(0)]) {
        Err(Error::MissingSampleRate { path }) => assert_eq!(path, p),
        other => panic!("{other:?}"),
    }
    match rec.clone().into_signals(&[idx(0), name("b")]) {
        Err(Error::Unknown { kind, name, known }) => {
            assert_eq!(
                (kind.as_str(), name.as_str(), known.as_str()),
                ("channel", "b", "0:a")
            )
        }
        other => panic!("{other:?}"),
    }
    let rec = read(
        &p,
        &ReadOptions {
            fs: Some(20e3),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rec.signal(&idx(0)).unwrap().fs(), 20e3);
    let bad = read(
        &p,
        &ReadOptions {
            fs: Some(0.0),
            ..Default::default()
        },
    );
    assert!(
        matches!(bad, Err(Error::InvalidParameter { .. })),
        "{bad:?}"
    );
}

#[test]
fn csv_time_column_gives_fs_and_is_removed() {
    let time = ReadOptions {
        time_column: Some(name("t")),
        ..Default::default()
    };
    let rec = read(&fixture("time_column.csv"), &time).unwrap();
    assert_eq!(rec.channel_names(), ["x", "y"]);
    assert!((rec.fs().unwrap() - 1000.0).abs() < 1e-6, "{:?}", rec.fs());
    let y = rec.signal(&name("y")).unwrap();
    assert_eq!(y.len(), 100);
    assert_eq!(y.samples()[99], 99.0);
    // By index, and the --fs override wins over the time column.
    let opts = ReadOptions {
        time_column: Some(idx(0)),
        fs: Some(5.0),
        ..Default::default()
    };
    let rec = read(&fixture("time_column.csv"), &opts).unwrap();
    assert_eq!((rec.fs(), rec.channels.len()), (Some(5.0), 2));
    // Non-uniform spacing: row with t=0.31 (line 5) breaks the 0.1 s step.
    let reason = format_reason(read_str(
        "t.csv",
        b"t,x\n0,1\n0.1,1\n0.2,1\n0.31,1\n0.41,1\n",
        &time,
    ));
    assert!(
        reason.contains("line 5") && reason.contains("not uniformly sampled"),
        "{reason}"
    );
    // Jitter within 1e-3 relative is accepted.
    let rec = read_str("t.csv", b"t,x\n0,1\n0.10005,1\n0.2,1\n0.3,1\n", &time).unwrap();
    assert!((rec.fs().unwrap() - 10.0).abs() < 1e-2);
    let reason = format_reason(read_str("t.csv", b"t,x\n3,1\n2,1\n1,1\n", &time));
    assert!(reason.contains("do not increase"), "{reason}");
    let unknown = read_str("t.csv", b"a,x\n0,1\n1,1\n", &time);
    assert!(matches!(unknown, Err(Error::Unknown { .. })), "{unknown:?}");
    let reason = format_reason(read_str("t.csv", b"t\n0\n1\n", &time));
    assert!(reason.contains("no data columns"), "{reason}");
    let wav_time = read(&fixture("stereo16.wav"), &time);
    assert!(
        matches!(wav_time, Err(Error::InvalidParameter { .. })),
        "{wav_time:?}"
    );
}

/// A header column named as time is the time column without being asked for: the
/// common `time,accel` layout gives its rate, and its ramp is not read as vibration. The
/// rates are worked from the steps written here (0.05 ms → 20 kHz, 250 µs → 4 kHz).
#[test]
fn csv_time_column_detected_by_name() {
    let d = ReadOptions::default();
    let rec = read_str(
        "d.csv",
        b"time,accel
0,1
0.001,2
0.002,3
",
        &d,
    )
    .unwrap();
    assert_eq!(rec.channel_names(), ["accel"]);
    assert_eq!(rec.time_column.as_deref(), Some("time"));
    assert!((rec.fs().unwrap() - 1000.0).abs() < 1e-6, "{:?}", rec.fs());
    // The unit in the name scales the steps; position and case do not matter.
    for (text, fs) in [
        (
            &b"a;Time (ms)
1;0
2;0.05
3;0.1
"[..],
            20_000.0,
        ),
        (
            b"a,t[s]
1,0
2,0.5
3,1
",
            2.0,
        ),
        (
            b"a,T_us
1,0
2,250
3,500
",
            4000.0,
        ),
        (
            b"a,time/sec
1,0
2,0.1
3,0.2
",
            10.0,
        ),
    ] {
        let rec = read_str("d.csv", text, &d).unwrap();
        assert_eq!(
            rec.channel_names(),
            ["a"],
            "{}",
            String::from_utf8_lossy(text)
        );
        assert!(
            (rec.fs().unwrap() / fs - 1.0).abs() < 1e-9,
            "{:?} vs {fs}",
            rec.fs()
        );
    }
    // Names that are not time stay channels; so does a lone column, a header-less file,
    // and any column when detection is off.
    for text in [
        &b"temp,x
0,1
1,2
"[..],
        b"tach,x
0,1
1,2
",
        b"t1,x
0,1
1,2
",
        b"time_of_day,x
0,1
1,2
",
        b"time (min),x
0,1
1,2
",
        b"time
0
1
",
        b"0,1
1,2
",
    ] {
        let rec = read_str("d.csv", text, &d).unwrap();
        assert_eq!(rec.fs(), None, "{}", String::from_utf8_lossy(text));
        assert_eq!(rec.time_column, None);
    }
    let off = ReadOptions {
        detect_time_column: false,
        ..Default::default()
    };
    let rec = read_str(
        "d.csv",
        b"time,accel
0,1
0.001,2
",
        &off,
    )
    .unwrap();
    assert_eq!(
        (rec.channel_names(), rec.fs()),
        (vec!["time", "accel"], None)
    );
    // A detected column that is not a uniform time base is an error saying why it was
    // taken as time and how not to.
    let reason = format_reason(read_str(
        "d.csv",
        b"time,x
0,1
1,1
5,1
6,1
",
        &d,
    ));
    assert!(
        reason.contains("taken as time from its name") && reason.contains("not uniformly"),
        "{reason}"
    );
}

/// A European spreadsheet export: `;` between cells and a decimal comma. The values and the
/// rate (from the `Time (s)` steps of 0,0005 s: 2000 Hz) are those written. A comma file
/// keeps its commas as delimiters, and a cell with both a comma and a point is no number.
#[test]
fn csv_decimal_comma_with_semicolons_or_tabs() {
    let d = ReadOptions::default();
    for text in [
        &b"Time (s);a1;a2
0;1,25;-0,5
0,0005;2,5e-3;7
0,001;-3;1,0
"[..],
        b"Time (s)\ta1\ta2
0\t1,25\t-0,5
0,0005\t2,5e-3\t7
0,001\t-3\t1,0
",
    ] {
        let rec = read_str("eu.csv", text, &d).unwrap();
        assert_eq!(rec.channel_names(), ["a1", "a2"]);
        assert_eq!(rec.channels[0].samples, [1.25, 2.5e-3, -3.0]);
        assert_eq!(rec.channels[1].samples, [-0.5, 7.0, 1.0]);
        assert!((rec.fs().unwrap() - 2000.0).abs() < 1e-9, "{:?}", rec.fs());
    }
    let rec = read_str("us.csv", b"a,b\n1,5\n2,6\n", &d).unwrap();
    assert_eq!(rec.channels[1].samples, [5.0, 6.0]);
    let reason = format_reason(read_str("mixed.csv", b"a;b\n1,5;2\n1.000,5;3\n", &d));
    assert!(reason.contains("`1.000,5` is not a number"), "{reason}");
}

/// Reading `content` (as `t.csv`, default options) fails with a reason that holds every
/// one of `needles`.
fn fails_with(content: &[u8], needles: &[&str]) {
    let reason = format_reason(read_str("t.csv", content, &ReadOptions::default()));
    for n in needles {
        assert!(reason.contains(n), "{n} not in: {reason}");
    }
}

/// DAQ exports put a preamble before the table: title, comments, `key: value` lines (and
/// LabVIEW's `.lvm` two header blocks). The
/// table (header and rows) is found below it; a sample rate stated there is the record's
/// (the values here are those written); the preamble is kept; a bad cell further down is
/// reported at its line in the file; a time column that disagrees with the stated rate is
/// an error naming both.
#[test]
fn csv_preamble_of_a_daq_export() {
    let d = ReadOptions::default();
    let rec = read_str(
        "daq.csv",
        b"# Test rig 2, run 14
Sampling Rate (Hz): 25600
Channels: 2

a1,a2
1,2
3,4
5,6
",
        &d,
    )
    .unwrap();
    assert_eq!(rec.channel_names(), ["a1", "a2"]);
    assert_eq!(rec.channels[1].samples, [2.0, 4.0, 6.0]);
    assert_eq!(rec.fs(), Some(25600.0));
    assert_eq!(rec.preamble.len(), 3);
    assert_eq!(
        rec.fs_source().as_deref(),
        Some("the preamble line `Sampling Rate (Hz): 25600`")
    );
    // German spreadsheet export: `;`, decimal comma, `Abtastrate`; no header line.
    let rec = read_str(
        "de.csv",
        "Messung;Prüfstand 3\nAbtastrate [Hz];12,8 kHz\n1,5;2\n2,5;3\n3,5;4\n".as_bytes(),
        &d,
    )
    .unwrap();
    assert_eq!(rec.channels[0].samples, [1.5, 2.5, 3.5]);
    assert_eq!(rec.fs(), Some(12_800.0));
    fails_with(
        b"title\nfs = 100\na,b\n1,2\n3,4\n5,6\n7,x\n",
        &["line 7", "`x` is not a number"],
    );
    fails_with(
        b"fs: 1000\ntime,a\n0,1\n0.002,2\n0.004,3\n",
        &["500 Hz", "`fs: 1000` 1000 Hz"],
    );
    // LabVIEW `.lvm` (abridged): two header blocks, `Delta_X` per channel, an `X_Value`
    // time column and a `Comment` column the rows leave out.
    let lvm =
        "LabVIEW Measurement\t\nWriter_Version\t2\nSeparator\tTab\n***End_of_Header***\t\n\t\n\
               Channels\t2\t\nSamples\t3\t3\t\nX0\t0.0E+0\t0.0E+0\t\n\
               Delta_X\t2.500000E-5\t2.500000E-5\t\n***End_of_Header***\t\t\t\n\
               X_Value\tUntitled\tUntitled 1\tComment\n0.000000\t0.123\t0.456\n\
               2.500000E-5\t0.124\t0.457\n5.000000E-5\t0.125\t0.458\n";
    let rec = read_str("t.lvm", lvm.as_bytes(), &d).unwrap();
    assert_eq!(rec.channel_names(), ["Untitled", "Untitled 1"]);
    assert_eq!(rec.channels[1].samples, [0.456, 0.457, 0.458]);
    assert_eq!(rec.time_column.as_deref(), Some("X_Value"));
    assert!(
        (rec.fs().unwrap() - 40_000.0).abs() < 1e-6,
        "{:?}",
        rec.fs()
    );
    // A file that starts with its table has no preamble; a broken row near the top stays
    // an error (it is not a preamble above the rows after it).
    assert!(csv("a,b\n1,2\n").unwrap().preamble.is_empty());
    fails_with(
        b"a,b\n1,2\n3\n4,5\n6,7\n8,9\n",
        &["line 3: 1 fields, expected 2"],
    );
}

#[test]
fn csv_bad_files() {
    for f in ["empty.csv", "header_only.csv", "ragged.csv", "nan_cell.csv"] {
        let p = fixture(f);
        let r = read(&p, &ReadOptions::default());
        match (f, r) {
            ("empty.csv", Err(Error::Format { path, reason })) => {
                assert_eq!(path, p);
                assert_eq!(reason, "empty file: no rows");
            }
            ("header_only.csv", Err(Error::Format { reason, .. })) => {
                assert_eq!(reason, "header only (line 1): no data rows")
            }
            ("ragged.csv", Err(Error::Format { reason, .. })) => {
                assert_eq!(reason, "line 4: 2 fields, expected 3 (as on line 1)")
            }
            (
                "nan_cell.csv",
                Err(Error::NonFinite {
                    channel,
                    index,
                    value,
                }),
            ) => {
                assert_eq!((channel.as_str(), index), ("b", 2));
                assert!(value.is_nan());
            }
            (f, other) => panic!("{f}: {other:?}"),
        }
    }
    assert!(matches!(csv("   \n\n"), Err(Error::Format { .. })));
    match csv("a,b\n1,inf\n") {
        Err(Error::NonFinite {
            channel,
            index,
            value,
        }) => {
            assert_eq!((channel.as_str(), index, value), ("b", 0, f64::INFINITY))
        }
        other => panic!("{other:?}"),
    }
    let reason = format_reason(csv("a,b\n1,2\n3,x7\n"));
    assert!(
        reason.contains("line 3, column 2 (`b`): `x7` is not a number"),
        "{reason}"
    );
    let reason = format_reason(csv("a,b\n1,2\n3,\n"));
    assert!(reason.contains("line 3, column 2"), "{reason}");
    let reason = format_reason(read_str("t.dat", b"1\n", &ReadOptions::default()));
    assert!(reason.contains("unknown file type"), "{reason}");
    let missing = read(Path::new("/nonexistent/x.csv"), &ReadOptions::default());
    assert!(matches!(missing, Err(Error::Io { .. })), "{missing:?}");
}

#[test]
fn fixture_no_header_tsv() {
    let rec = read(&fixture("no_header.tsv"), &ReadOptions::default()).unwrap();
    assert_eq!(rec.channel_names(), ["col0", "col1", "col2"]);
    assert_eq!(rec.channels[0].samples.len(), 50);
    assert_eq!(rec.channels[1].samples[7], 0.7);
    assert_eq!(rec.channels[2].samples[49], -2401.0);
}

#[test]
fn write_csv_is_bit_exact_and_validates() {
    let d = temp_dir();
    let x = [
        0.1,
        1.0 / 3.0,
        -2.5e-300,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        -0.0,
        123456789.0,
    ];
    let y: Vec<f64> = x.iter().map(|v| v * 0.7).collect();
    let p = d.join("out.csv");
    write_csv(&p, &["x", "y,with comma"], &[&x, &y]).unwrap();
    let rec = read(&p, &ReadOptions::default()).unwrap();
    assert_eq!(rec.channel_names(), ["x", "y,with comma"]);
    for (got, want) in rec.channels[0].samples.iter().zip(&x) {
        assert_eq!(got.to_bits(), want.to_bits());
    }
    assert_eq!(rec.channels[1].samples, y);
    assert!(matches!(
        write_csv(&p, &["a"], &[&x, &y]),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        write_csv(&p, &["a", "b"], &[&x, &y[1..]]),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        write_csv(&p, &["a"], &[&[f64::NAN]]),
        Err(Error::NonFinite { .. })
    ));
    // The failed writes left the earlier file intact, and no temp files.
    assert_eq!(
        read(&p, &ReadOptions::default()).unwrap().channels[0]
            .samples
            .len(),
        x.len()
    );
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
}

#[test]
fn write_atomic_leaves_nothing_on_error() {
    let d = temp_dir();
    let p = d.join("f.bin");
    let r = write_atomic(&p, |w| {
        w.write_all(b"half")?;
        Err(std::io::Error::other("stop"))
    });
    assert!(matches!(r, Err(Error::Io { .. })));
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
}

// ---------------------------------------------------------------------------------------
// MAT

#[test]
fn fixture_small_mat() {
    let rec = read(&fixture("small.mat"), &ReadOptions::default()).unwrap();
    assert_eq!(rec.format, FileFormat::Mat);
    assert_eq!(rec.fs(), None);
    let names = rec.channel_names();
    assert_eq!(names.len(), 6, "{names:?}");
    for n in ["sig", "cols[0]", "cols[1]", "cols[2]", "z.re", "z.im"] {
        assert!(names.contains(&n), "{names:?}");
    }
    // sig = sin(2 pi k / 20), 1x100 double.
    let sig = &rec.channel(&name("sig")).unwrap().samples;
    assert_eq!(sig.len(), 100);
    assert!((sig[5] - 1.0).abs() < 1e-15);
    // cols[r, c] = 10 r + c (int16 -> f64).
    let c2 = &rec.channel(&name("cols[2]")).unwrap().samples;
    assert_eq!(
        c2,
        &(0..10).map(|r| (10 * r + 2) as f64).collect::<Vec<_>>()
    );
    assert_eq!(rec.metadata, [("rpm".to_string(), 1797.0)]);
    assert!(matches!(
        rec.signal(&name("sig")),
        Err(Error::MissingSampleRate { .. })
    ));
    let rec = read(
        &fixture("small.mat"),
        &ReadOptions {
            fs: Some(12e3),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rec.signal(&name("sig")).unwrap().fs(), 12e3);
}

// ---------------------------------------------------------------------------------------
// robustness: random and mutated input never panics

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_bytes_are_errors_not_panics(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let d = temp_dir();
        for (f, format) in [("r.wav", FileFormat::Wav), ("r.csv", FileFormat::Csv), ("r.mat", FileFormat::Mat)] {
            let p = d.join(f);
            std::fs::write(&p, &bytes).unwrap();
            let _ = read(&p, &ReadOptions { format: Some(format), ..Default::default() });
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn mutated_fixtures_never_panic(which in 0usize..3, pos in any::<usize>(), val in any::<u8>(), cut in any::<bool>()) {
        let f = ["stereo16.wav", "small.mat", "time_column.csv"][which];
        let mut b = std::fs::read(fixture(f)).unwrap();
        let p = pos % b.len();
        if cut { b.truncate(p) } else { b[p] = val }
        let opts = ReadOptions { time_column: (which == 2).then(|| idx(0)), ..Default::default() };
        let _ = read_str(f, &b, &opts);
    }
}

// ---------------------------------------------------------------------------------------
// real third-party data (../shared/data, see its README.md)

#[test]
fn spectraquest_all_files_four_channels_and_row_counts() {
    let Some(d) = shared_data() else { return };
    // Rows = `wc -l` - 1 (one header line; every file ends with a newline).
    let files = [
        ("BrokenTooth/b30hz0.csv", 88_320),
        ("BrokenTooth/b30hz20.csv", 114_432),
        ("BrokenTooth/b30hz40.csv", 94_464),
        ("BrokenTooth/b30hz60.csv", 95_488),
        ("BrokenTooth/b30hz80.csv", 110_335),
        ("Healthy/h30hz0.csv", 88_832),
        ("Healthy/h30hz20.csv", 108_544),
        ("Healthy/h30hz40.csv", 100_608),
        ("Healthy/h30hz60.csv", 99_840),
        ("Healthy/h30hz80.csv", 99_840),
    ];
    for (f, rows) in files {
        let t0 = Instant::now();
        let rec = read(&d.join("spectraquest").join(f), &ReadOptions::default()).unwrap();
        let dt = t0.elapsed();
        println!("{f}: {rows} rows in {:.1} ms", dt.as_secs_f64() * 1e3);
        assert_eq!(rec.channel_names(), ["a1", "a2", "a3", "a4"], "{f}");
        for ch in &rec.channels {
            assert_eq!(ch.samples.len(), rows, "{f} {}", ch.name);
        }
        assert_eq!(rec.fs(), None);
    }
    // First data line of h30hz0.csv: 4.63671,0.516978,-3.20594,1.82241.
    let rec = read(
        &d.join("spectraquest/Healthy/h30hz0.csv"),
        &ReadOptions::default(),
    )
    .unwrap();
    let first: Vec<f64> = rec.channels.iter().map(|c| c.samples[0]).collect();
    assert_eq!(first, [4.63671, 0.516978, -3.20594, 1.82241]);
}

#[test]
fn cwru_lengths_and_rpm() {
    let Some(d) = shared_data() else { return };
    // Expected shapes, first samples and RPM from an independent read with scipy 1.17.1:
    //   scipy.io.loadmat(f) -> {k: v.shape} ; every *_time is n x 1 float64, *RPM 1x1 uint16.
    #[allow(clippy::type_complexity)]
    let files: [(&str, &str, usize, bool, f64, f64); 4] = [
        (
            "B007_0.mat",
            "X118",
            122_571,
            true,
            1796.0,
            -0.0027613972055888225,
        ),
        (
            "IR007_0.mat",
            "X105",
            121_265,
            true,
            1797.0,
            -0.08300435129740519,
        ),
        (
            "OR007@6_0.mat",
            "X130",
            121_991,
            true,
            1796.0,
            0.008527844311377245,
        ),
        (
            "normal_0.mat",
            "X097",
            243_938,
            false,
            1796.0,
            0.05319692307692307,
        ),
    ];
    for (f, x, len, has_ba, rpm, de0) in files {
        let t0 = Instant::now();
        let rec = read(&d.join("cwru").join(f), &ReadOptions::default()).unwrap();
        println!("{f}: read in {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
        let de = rec.channel(&name(&format!("{x}_DE_time"))).unwrap();
        let fe = rec.channel(&name(&format!("{x}_FE_time"))).unwrap();
        assert_eq!((de.samples.len(), fe.samples.len()), (len, len), "{f}");
        assert_eq!(de.samples[0], de0, "{f}");
        assert_eq!(
            rec.channel(&name(&format!("{x}_BA_time"))).is_ok(),
            has_ba,
            "{f}"
        );
        assert_eq!(
            rec.channels.len(),
            2 + usize::from(has_ba),
            "{f}: {:?}",
            rec.channel_names()
        );
        assert_eq!(rec.metadata, [(format!("{x}RPM"), rpm)], "{f}");
        assert_eq!(rec.fs(), None);
    }
}
