//! End-to-end tests of `gearscope arx`: a noise-free known system written to CSV is identified
//! exactly; the path responses in `--out` match the analytic transfer function; bad input exits
//! 2 with a one-line cause.

use gearscope::random::Rng;
use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("gearscope-cli-arx-{}-{name}", std::process::id()))
}

/// y(t) = 1.2 y(t−1) − 0.72 y(t−2) + 0.5 u₁(t−1) + 0.2 u₁(t−2) − 0.4 u₂(t−1) + 0.1 u₂(t−2) + σe(t).
fn write_data(noise: f64, tag: &str) -> (PathBuf, PathBuf) {
    let n = 3000;
    let mut rng = Rng::new(99);
    let u1: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let u2: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] = 1.2 * y[t - 1] - 0.72 * y[t - 2] + 0.5 * u1[t - 1] + 0.2 * u1[t - 2]
            - 0.4 * u2[t - 1]
            + 0.1 * u2[t - 2]
            + noise * rng.normal();
    }
    let (fi, fo) = (
        tmp(&format!("{tag}-in.csv")),
        tmp(&format!("{tag}-out.csv")),
    );
    gearscope::io::write_csv(&fi, &["force1", "force2"], &[&u1, &u2]).unwrap();
    gearscope::io::write_csv(&fo, &["acc"], &[&y]).unwrap();
    (fi, fo)
}

fn arx(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .arg("arx")
        .args(args)
        .output()
        .expect("binary runs")
}

#[test]
fn arx_json_identifies_a_known_two_input_system_and_writes_responses() {
    let (fi, fo) = write_data(0.0, "json");
    let resp = tmp("resp.csv");
    let i1 = format!("{}:force1", fi.display());
    let i2 = format!("{}:force2", fi.display());
    let o = format!("{}:acc", fo.display());
    let out = arx(&[
        "--input",
        &i1,
        "--input",
        &i2,
        "--output",
        &o,
        "--fs",
        "1000",
        "--orders",
        "2,2,1",
        "--detrend",
        "none",
        "--format",
        "json",
        "--out",
        resp.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let want = [-1.2, 0.72, 0.5, 0.2, -0.4, 0.1];
    for (p, w) in v["parameters"].as_array().unwrap().iter().zip(want) {
        let g = p["value"].as_f64().unwrap();
        assert!((g - w).abs() < 1e-9, "{p} vs {w}");
    }
    assert!(v["fit_prediction_percent"].as_f64().unwrap() > 99.999);
    assert_eq!(v["paths"].as_array().unwrap().len(), 2);
    assert_eq!(v["paths"][0]["stable_continuous"], true);
    // Response CSV: path 0 at f: |0.5 z⁻¹ + 0.2 z⁻²| / |1 − 1.2 z⁻¹ + 0.72 z⁻²|.
    let rec = gearscope::io::read(&resp, &Default::default()).unwrap();
    let f = &rec.channels[0].samples;
    let mag = &rec.channels[1].samples;
    assert_eq!(rec.channels[1].name, "path0_mag_db");
    for k in [0usize, 37, 200, 511] {
        let w = std::f64::consts::TAU * f[k] / 1000.0;
        let z1 = gearscope::spectral::Complex::from_polar(1.0, -w);
        let h = (z1 * 0.5 + z1 * z1 * 0.2) / (-z1 * 1.2 + z1 * z1 * 0.72 + 1.0);
        assert!((mag[k] - 20.0 * h.norm().log10()).abs() < 1e-8, "bin {k}");
    }
    for p in [fi, fo, resp] {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn arx_select_text_and_bad_input_exit_codes() {
    // With equation noise (σ = 0.1) BIC has something to trade off (noise-free, every model
    // containing the true one has loss at round-off level).
    let (fi, fo) = write_data(0.1, "select");
    let i1 = format!("{}:force1", fi.display());
    let i2 = format!("{}:force2", fi.display());
    let o = format!("{}:acc", fo.display());
    let out = arx(&[
        "--input",
        &i1,
        "--input",
        &i2,
        "--output",
        &o,
        "--fs",
        "1000",
        "--select",
        "--grid",
        "1:3,1:3,0:2",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("ARX(na=2, nb=2, nk=1)"), "{text}");
    assert!(text.contains("resonances"));
    for (args, needle) in [
        (
            vec![
                "--input", &i1, "--output", &o, "--fs", "1000", "--orders", "2,x,1",
            ],
            "--orders",
        ),
        (
            vec![
                "--input",
                &i1,
                "--output",
                &o,
                "--fs",
                "1000",
                "--orders",
                "2,2,1",
                "--prewarp",
                "900",
            ],
            "prewarp",
        ),
        (
            vec![
                "--input", "nocolon", "--output", &o, "--fs", "1000", "--orders", "2,2,1",
            ],
            "FILE:COLUMN",
        ),
        (
            vec![
                "--input",
                &i1,
                "--output",
                &o,
                "--fs",
                "1000",
                "--orders",
                "2,2,1",
                "--validation-fraction",
                "2",
            ],
            "--validation-fraction",
        ),
        (
            vec![
                "--input", &i1, "--output", &o, "--fs", "1000", "--orders", "2000,2,1",
            ],
            "ARX fit",
        ),
    ] {
        let out = arx(&args);
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains(needle) && e.trim_end().lines().count() == 1,
            "{args:?}: {e}"
        );
    }
    for p in [fi, fo] {
        let _ = std::fs::remove_file(p);
    }
}
