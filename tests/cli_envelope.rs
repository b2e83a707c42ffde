//! End-to-end tests of `gearscope envelope`: JSON report of a synthetic AM signal (theory:
//! the envelope line sits at the modulation frequency) and one-line exit-2 errors.

use std::f64::consts::PI;
use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn am_csv(name: &str, n: usize) -> std::path::PathBuf {
    let fs = 10_000.0;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1.0 + 0.5 * (2.0 * PI * 107.0 * t).cos()) * (2.0 * PI * 2500.0 * t).cos()
        })
        .collect();
    let path =
        std::env::temp_dir().join(format!("gearscope-env-{}-{name}.csv", std::process::id()));
    gearscope::io::write_csv(&path, &["a"], &[&x]).unwrap();
    path
}

#[test]
fn envelope_json_finds_the_modulation_line() {
    let p = am_csv("am", 20_000);
    let o = run(&[
        "--format",
        "json",
        "envelope",
        p.to_str().unwrap(),
        "--fs",
        "10000",
        "--band",
        "2000:3000",
        "--gearbox",
        "6205",
        "--rpm",
        "1797",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = v["peaks"][0]["frequency"].as_f64().unwrap();
    let a = v["peaks"][0]["amplitude"].as_f64().unwrap();
    assert!((f - 107.0).abs() < 0.05, "{f}");
    assert!((a - 0.5).abs() < 0.01, "{a}");
    assert_eq!(v["faults"].as_array().unwrap().len(), 4);
    std::fs::remove_file(p).ok();
}

#[test]
fn envelope_bad_input_exits_2_with_one_line() {
    let p = am_csv("short", 20);
    let path = p.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["envelope", path, "--fs", "10000", "--band", "3000:2000"],
            "--band",
        ),
        (
            vec!["envelope", path, "--fs", "10000", "--band", "2000:6000"],
            "fs/2",
        ),
        (
            vec!["envelope", path, "--fs", "10000", "--band", "2000:3000"],
            "sosfiltfilt",
        ),
        (
            vec!["envelope", path, "--fs", "10000", "--kurtogram"],
            "kurtogram",
        ),
    ] {
        let o = run(&args);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    }
    std::fs::remove_file(p).ok();
}
