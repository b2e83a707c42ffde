//! End-to-end tests of the `gearscope` binary: exit statuses, one-line causes, JSON output,
//! and atomic `--out` files. Expected numbers come from oracles.md, never from the binary.

use std::process::{Command, Output};

mod util;
use util::{fixture, shared_data};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A bad-input case must exit 2 with a single-line cause that mentions `needle`.
fn assert_bad_input(args: &[&str], needle: &str) {
    let o = run(args);
    let e = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "args {args:?}: status {:?}, stderr: {e}",
        o.status
    );
    assert!(
        e.contains(needle),
        "args {args:?}: stderr `{e}` should mention `{needle}`"
    );
    assert_eq!(
        e.trim_end().lines().count(),
        1,
        "one-line cause expected, got: {e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn kinematics_json_reproduces_g2() {
    let o = run(&[
        "kinematics",
        "--gearbox",
        "dds",
        "--rpm",
        "2400",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["stages"][2];
    assert_eq!(p["kind"], "planetary");
    let close = |x: &serde_json::Value, want: f64| (x.as_f64().unwrap() / want - 1.0).abs() < 1e-4;
    assert!(close(&p["mesh_hz"], 101.5), "{p}");
    assert!(close(&p["carrier_hz"], 1.015), "{p}");
    assert!(close(&p["sun_fault_hz"], 14.5), "{p}");
    assert!(close(&v["stages"][0]["mesh_hz"], 1160.0));
}

#[test]
fn kinematics_text_lists_bearing_frequencies() {
    let o = run(&["kinematics", "--gearbox", "6205", "--rpm", "1797"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    // oracles.md D1, to the printed precision.
    for want in ["107.364", "162.186", "11.929", "70.58"] {
        assert!(s.contains(want), "missing {want} in\n{s}");
    }
}

#[test]
fn gearbox_show_round_trips_through_a_file() {
    let o = run(&["gearbox", "show", "xiao2020"]);
    assert!(o.status.success());
    let dir = std::env::temp_dir().join(format!("gearscope-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("xiao.toml");
    std::fs::write(&f, &o.stdout).unwrap();
    let o2 = run(&[
        "kinematics",
        "--gearbox",
        f.to_str().unwrap(),
        "--rpm",
        "1000",
        "--format",
        "json",
    ]);
    assert!(o2.status.success(), "{}", stderr(&o2));
    let v: serde_json::Value = serde_json::from_slice(&o2.stdout).unwrap();
    assert!((v["stages"][0]["mesh_hz"].as_f64().unwrap() / 334.68 - 1.0).abs() < 1e-4);
    let list = stdout(&run(&["gearbox", "list"]));
    for p in [
        "xiao2020",
        "dds",
        "helicopter",
        "two-speed",
        "lin-parker-1999",
        "6205",
    ] {
        assert!(list.contains(p), "{list}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unknown_preset_exits_2() {
    assert_bad_input(
        &["kinematics", "--gearbox", "nonesuch", "--rpm", "1000"],
        "nonesuch",
    );
}

#[test]
fn bad_rpm_exits_2() {
    assert_bad_input(&["kinematics", "--gearbox", "dds", "--rpm", "0"], "rpm");
}

#[test]
fn usage_error_exits_2() {
    let o = run(&["kinematics", "--rpm", "1000"]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["no-such-command"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn empty_file_exits_2() {
    assert_bad_input(
        &["info", fixture("io/empty.csv").to_str().unwrap()],
        "empty.csv",
    );
}

#[test]
fn header_only_csv_exits_2() {
    assert_bad_input(
        &["info", fixture("io/header_only.csv").to_str().unwrap()],
        "header_only.csv",
    );
}

#[test]
fn truncated_wav_exits_2() {
    assert_bad_input(
        &["info", fixture("io/truncated.wav").to_str().unwrap()],
        "truncated.wav",
    );
}

#[test]
fn nan_cell_exits_2_naming_the_sample() {
    assert_bad_input(
        &["info", fixture("io/nan_cell.csv").to_str().unwrap()],
        "not finite",
    );
}

#[test]
fn ragged_rows_exit_2() {
    assert_bad_input(
        &["info", fixture("io/ragged.csv").to_str().unwrap()],
        "ragged.csv",
    );
}

#[test]
fn missing_fs_exits_2() {
    assert_bad_input(
        &["spectrum", fixture("io/no_header.tsv").to_str().unwrap()],
        "--fs",
    );
}

#[test]
fn channel_out_of_range_exits_2() {
    assert_bad_input(
        &[
            "spectrum",
            fixture("demo/xiao2020_healthy.wav").to_str().unwrap(),
            "--channel",
            "7",
        ],
        "channel",
    );
}

#[test]
fn missing_file_exits_2() {
    assert_bad_input(&["info", "/nonexistent/recording.wav"], "recording.wav");
    // The OS cause once, not once per layer of the error chain.
    let e = stderr(&run(&["info", "/nonexistent/recording.wav"]));
    assert_eq!(e.matches("os error 2").count(), 1, "{e}");
}

/// The demo fixture's lines (fixtures/README.md, from the McFadden–Smith model): the spectrum
/// pipeline (WAV → Hann amplitude spectrum → kernel-fitted peaks) must find 339.394 Hz with
/// amplitude 0.75 and no line at fm = 334.680 Hz.
#[test]
fn demo_spectrum_shows_the_planetary_line_pattern() {
    let f = fixture("demo/xiao2020_healthy.wav");
    let o = run(&[
        "spectrum",
        f.to_str().unwrap(),
        "--gearbox",
        "xiao2020",
        "--rpm",
        "1000",
        "--cursors",
        "--band",
        "300:380",
        "--peaks",
        "2",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p0 = &v["peaks"][0];
    let p1 = &v["peaks"][1];
    let fc = 1000.0 / 60.0 * 28.0 / 99.0;
    assert!(
        (p0["frequency"].as_f64().unwrap() - 72.0 * fc).abs() < 0.01,
        "{p0}"
    );
    assert!(
        (p0["amplitude"].as_f64().unwrap() / 0.75 - 1.0).abs() < 0.02,
        "{p0}"
    );
    assert!(
        (p1["frequency"].as_f64().unwrap() - 69.0 * fc).abs() < 0.01,
        "{p1}"
    );
    assert!(
        (p1["amplitude"].as_f64().unwrap() / 0.1875 - 1.0).abs() < 0.03,
        "{p1}"
    );
    // The fm cursor finds no line of comparable size: fm is suppressed.
    let fm = v["cursors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["label"] == "fm1")
        .expect("fm1 cursor");
    let a = fm["amplitude"].as_f64().unwrap_or(0.0);
    assert!(a < 0.02, "fm must be absent, found {fm}");
}

/// Issue 2 acceptance: the CWRU inner-race file reads from .mat and its spectrum shows the
/// shaft line at 1797 r/min = 29.95 Hz (the file's own RPM variable).
#[test]
fn cwru_spectrum_shows_the_shaft_line() {
    let Some(data) = shared_data() else { return };
    let f = data.join("cwru/IR007_0.mat");
    let o = run(&[
        "spectrum",
        f.to_str().unwrap(),
        "--channel",
        "X105_DE_time",
        "--fs",
        "12000",
        "--gearbox",
        "6205",
        "--rpm",
        "1797",
        "--cursors",
        "--band",
        "0:200",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let shaft = v["cursors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["label"] == "shaft0")
        .expect("shaft cursor");
    let found = shaft["found_hz"]
        .as_f64()
        .expect("a line near the shaft frequency");
    // Within the resolution of the 10.1 s record (0.099 Hz bins) plus slip of a few r/min.
    assert!((found - 29.95).abs() < 0.1, "{shaft}");
    assert!(shaft["snr_db"].as_f64().unwrap() > 20.0, "{shaft}");
}

/// `gearscope sidebands` on the healthy `xiao2020` demo (fixtures/README.md: McFadden–Smith
/// lines 0.75 at 72·fc and 0.1875 at 69·fc, fm = 71·fc absent; sun input at 1000 r/min with a
/// once-per-rev tach on ch1). With `--tach-channel 1` the analysis runs in orders: the mesh
/// order is Zr·Zs/(Zs + Zr) = 71·28/99 (theory), the carrier sideband n = +1 is the 72·fc
/// line, classified expected (oracles.md B3); with `--rpm 1000` the same line in Hz.
#[test]
fn sidebands_from_tach_channel_in_orders_and_from_rpm_in_hz() {
    let wav = fixture("demo/xiao2020_healthy.wav");
    let wav = wav.to_str().unwrap();
    let plus_one = |v: &serde_json::Value| -> (f64, f64, bool) {
        let carrier = v[0]["report"]["harmonics"][0]["families"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["name"] == "carrier")
            .unwrap()
            .clone();
        let l = carrier["lines"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["n"] == 1)
            .unwrap()
            .clone();
        (
            l["found_hz"].as_f64().unwrap(),
            l["amplitude"].as_f64().unwrap(),
            l["expected"].as_bool().unwrap(),
        )
    };
    let fc_orders = 28.0 / 99.0;
    let o = run(&[
        "sidebands",
        wav,
        "-g",
        "xiao2020",
        "--tach-channel",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v[0]["axis"], "orders");
    assert!((v[0]["mesh_hz"].as_f64().unwrap() - 71.0 * fc_orders).abs() < 1e-9);
    assert!((v[0]["input_rpm"].as_f64().unwrap() / 1000.0 - 1.0).abs() < 5e-3);
    let (f, a, expected) = plus_one(&v);
    assert!((f - 72.0 * fc_orders).abs() < 0.01, "{f}");
    assert!((a / 0.75 - 1.0).abs() < 0.03, "{a}");
    assert!(expected);
    let o = run(&[
        "sidebands",
        wav,
        "-g",
        "xiao2020",
        "--rpm",
        "1000",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v[0]["axis"], "Hz");
    let (f, a, expected) = plus_one(&v);
    assert!((f - 339.394).abs() < 0.1, "{f}");
    assert!((a / 0.75 - 1.0).abs() < 0.03, "{a}");
    assert!(expected);
    assert_bad_input(&["sidebands", wav, "-g", "xiao2020"], "--rpm");
}

/// A count that would size an array beyond 2²⁸ elements, or a loop beyond reason, is refused
/// naming the flag (exit 2, one line). Each of these aborted on a failed allocation, was
/// killed for memory, or ran without end before (`order --max-order 1e12` asked for 844 TB).
#[test]
fn absurd_counts_are_refused_naming_the_flag() {
    let dir = std::env::temp_dir().join(format!("gearscope-cli-counts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let wav = dir.join("s.wav");
    let w = wav.to_str().unwrap();
    let o = run(&[
        "simulate",
        "--gearbox",
        "xiao2020",
        "--rpm",
        "1500",
        "--duration",
        "0.5",
        "--seed",
        "1",
        "--out",
        w,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // (the temporary path has no spaces: each case is split at whitespace)
    let cases = [
        (
            "order {w} -c 0 --tach-channel 1 --max-order 1e12",
            "--max-order",
        ),
        (
            "order {w} -c 0 --tach-channel 1 --samples-per-rev 1000000000",
            "--samples-per-rev",
        ),
        (
            "tsa {w} -c 0 --tach-channel 1 --samples-per-rev 1000000000",
            "--samples-per-rev",
        ),
        (
            "tsa {w} -c 0 --tach-channel 1 --resample-per-rev 1000000000",
            "--resample-per-rev",
        ),
        (
            "indicators {w} -c 0 --tach-channel 1 --teeth 28 --records 1000000000",
            "--records",
        ),
        (
            "arx --input {w}:1 --output {w}:0 --orders 2,2,1 --points 1000000000000",
            "--points",
        ),
        (
            "arx --input {w}:1 --output {w}:0 --orders 2,2,1 --decimate 1000000000",
            "--decimate",
        ),
        (
            "stiffness --gearbox xiao2020 --samples-per-mesh 1000000000000",
            "samples per mesh",
        ),
        (
            "bearing-stiffness --gearbox 6205 --load 100 --rpm 1500 --samples 1000000000000",
            "samples",
        ),
        (
            "spectrum {w} -c 0 --zoom 1:2 --points 1000000000000",
            "--points",
        ),
        (
            "spectrum {w} -c 0 --scaling psd --nperseg 256 --nfft 1000000000000",
            "nfft",
        ),
        (
            "simulate -g xiao2020 --rpm 1500 --duration 0.1 --max-omega-h 1e-12 --out {w}",
            "max_omega_h",
        ),
        // A speed that puts the mesh at DC (or beyond the spectrum): every family of the
        // 0 Hz "mesh" was significant at p 0 before.
        ("sidebands {w} -c 0 -g xiao2020 --rpm 1e-300", "--rpm"),
        ("sidebands {w} -c 0 -g xiao2020 --rpm 1e300", "--rpm"),
        // Outside 10⁻³…10⁶ r/min (`envelope --rpm 1e-300` ran without end).
        (
            "envelope {w} -c 0 --kurtogram -g 6205 --rpm 1e-300",
            "--rpm",
        ),
        ("kinematics -g xiao2020 --rpm 1e308", "--rpm"),
        // A sample rate outside 10⁻⁶…10⁹ Hz (`order --fs 1e300` overflowed its angle span,
        // `arx --fs 1e300` its Tustin polynomial, named `p`).
        ("order {w} -c 0 --tach-channel 1 --fs 1e300", "--fs"),
        (
            "arx --input {w}:1 --output {w}:0 --orders 2,2,1 --fs 1e-300",
            "--fs",
        ),
    ];
    let args = |c: &str| -> Vec<String> {
        c.replace("{w}", w)
            .split_whitespace()
            .map(String::from)
            .collect()
    };
    for (c, needle) in cases {
        let a = args(c);
        assert_bad_input(&a.iter().map(String::as_str).collect::<Vec<_>>(), needle);
    }
    // Counts that only bound a loop or a list are taken as "all there are": 10¹² peaks, or
    // sidebands, mean every one (each of these aborted or looped without end before).
    for c in [
        "spectrum {w} -c 0 --peaks 1000000000000",
        "order {w} -c 0 --tach-channel 1 --peaks 1000000000000",
        "tsa {w} -c 0 --tach-channel 1 --teeth 28 --sidebands 1000000000000",
    ] {
        let o = bin().args(args(c)).output().expect("binary runs");
        assert!(o.status.success(), "{c}: {}", stderr(&o));
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `tsa`/`indicators --weights hann` end to end: a healthy 30-tooth gear turning at 10 Hz
/// with a line 0.3 orders beside each of its first two mesh harmonics (a planet-pass
/// sideband beside a planetary sun's mesh harmonics is such a line) and white noise. The
/// uniform average leaks those lines into an impulse at the revolution's seam (FM4 ≫ 3); the
/// Hann-weighted one leaves the noise, whose kurtosis is 3 (±0.6: the sampling std of the
/// kurtosis of 1024 Gaussian values is √(24/1024) = 0.15).
#[test]
fn tsa_weights_hann_removes_the_seam_impulse_end_to_end() {
    use std::f64::consts::PI;
    let dir = std::env::temp_dir().join(format!("gearscope-cli-weights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("gear.csv");
    let (fs, hz) = (10_240.0, 10.0);
    let mut rng = gearscope::random::Rng::new(2026);
    let mut text = String::from("time,accel\n");
    for i in 0..(25.2 * fs / hz) as usize {
        let t = i as f64 / fs;
        let phi = hz * t;
        let c = |q: f64, a: f64, ph: f64| a * (2.0 * PI * q * phi + ph).cos();
        let v = c(30.0, 1.0, 0.0)
            + c(60.0, 0.5, 0.4)
            + c(30.3, 0.5, 1.0)
            + c(59.7, 0.5, -0.7)
            + 0.002 * rng.normal();
        text.push_str(&format!("{t:.9},{v:.9}\n"));
    }
    std::fs::write(&csv, text).unwrap();
    let f = csv.to_str().unwrap();
    let fm4 = |w: &str| -> f64 {
        let o = run(&[
            "indicators",
            f,
            "--rpm",
            "600",
            "--teeth",
            "30",
            "--samples-per-rev",
            "1024",
            "--resample-per-rev",
            "1024",
            "--weights",
            w,
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v[0]["fm4"].as_f64().unwrap()
    };
    let (u, h) = (fm4("uniform"), fm4("hann"));
    assert!(u > 6.0, "uniform FM4 {u}");
    assert!((h - 3.0).abs() < 0.6, "Hann FM4 {h}");
    // The average says how it was weighted; a misspelt weighting is refused (exit 2).
    let o = run(&[
        "tsa",
        f,
        "--rpm",
        "600",
        "--samples-per-rev",
        "1024",
        "--resample-per-rev",
        "1024",
        "--weights",
        "hann",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["tsa"]["weights"], "hann");
    assert_eq!(v["tsa"]["revolutions"], 25);
    let o = run(&["tsa", f, "--rpm", "600", "--weights", "hamm"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("uniform, hann"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}
