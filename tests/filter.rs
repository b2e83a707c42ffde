//! Integration tests of `gearscope::filter` and `gearscope::envelope::hilbert` against scipy
//! 1.17.1 reference outputs (fixtures/scipy/, from tools/gen_filter_fixtures.py; see
//! fixtures/README.md "scipy filter/envelope fixtures") and against theory.

use std::f64::consts::PI;
use std::path::PathBuf;

use gearscope::envelope::hilbert;
use gearscope::filter::*;
use gearscope::Error;

/// Rows of numbers of a fixture (comment and header lines skipped); empty cells are NaN.
fn fixture(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/scipy")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut comments = Vec::new();
    let mut rows = Vec::new();
    for line in text.lines() {
        if let Some(c) = line.strip_prefix('#') {
            comments.push(c.trim().to_string());
        } else if !line.starts_with(|c: char| c.is_ascii_alphabetic()) {
            rows.push(
                line.split(',')
                    .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                    .collect(),
            );
        }
    }
    (comments, rows)
}

fn column(rows: &[Vec<f64>], j: usize) -> Vec<f64> {
    rows.iter().map(|r| r[j]).collect()
}

fn input() -> Vec<f64> {
    column(&fixture("filter_input.csv").1, 0)
}

#[track_caller]
fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{i}]: got {g}, want {w} (|diff| {:e})",
            (g - w).abs()
        );
    }
}

const DESIGNS: [&str; 8] = ["lp4", "lp5", "hp3", "hp6", "bp4", "bp3", "bs2", "bs5"];

/// The design of a fixture from its `# params:` line.
fn design(name: &str) -> (Sos, f64, Vec<[f64; 6]>) {
    let (comments, rows) = fixture(&format!("butter_{name}.csv"));
    let params = comments
        .iter()
        .find_map(|c| c.strip_prefix("params:"))
        .unwrap();
    let kv: std::collections::HashMap<&str, &str> = params
        .split_whitespace()
        .map(|t| t.split_once('=').unwrap())
        .collect();
    let order: usize = kv["order"].parse().unwrap();
    let wn: Vec<f64> = kv["Wn"].split(':').map(|v| v.parse().unwrap()).collect();
    let fs: f64 = kv["fs"].parse().unwrap();
    let btype = match kv["btype"] {
        "lowpass" => BType::Lowpass,
        "highpass" => BType::Highpass,
        "bandpass" => BType::Bandpass,
        _ => BType::Bandstop,
    };
    let want: Vec<[f64; 6]> = rows.iter().map(|r| std::array::from_fn(|j| r[j])).collect();
    (butter(order, &wn, btype, fs).unwrap(), fs, want)
}

#[test]
fn butter_sections_equal_scipy_1_17() {
    // Expected: scipy.signal.butter(..., output='sos') (fixtures/scipy/butter_*.csv). Same
    // section order as scipy's zpk2sos(pairing='nearest'), coefficients to 1e-9.
    // bp3 (2–4 kHz at fs 12 kHz, centred on fs/4) has two pole pairs at the same distance
    // from the unit circle; scipy's pick between them is decided by a 2-ulp rounding
    // difference (0.20689475412452552 vs …574), so the section order is arbitrary there: its
    // sections are compared as a set here and its response and sosfiltfilt output below.
    for name in DESIGNS {
        let (sos, fs, want) = design(name);
        assert_eq!(sos.n_sections(), want.len(), "{name}: sections");
        if name == "bp3" {
            let scipy = Sos::new(want.clone()).unwrap();
            for i in 0..=600 {
                let f = i as f64 * fs / 1200.0;
                let (g, w) = (
                    sos.frequency_response(f, fs),
                    scipy.frequency_response(f, fs),
                );
                assert!((g - w).norm() < 1e-9, "bp3 response at {f} Hz");
            }
            for w in &want {
                assert!(
                    sos.sections()
                        .iter()
                        .any(|g| g.iter().zip(w).all(|(a, b)| (a - b).abs() < 1e-9)),
                    "bp3: scipy section {w:?} not found"
                );
            }
            continue;
        }
        for (i, (g, w)) in sos.sections().iter().zip(&want).enumerate() {
            for j in 0..6 {
                assert!(
                    (g[j] - w[j]).abs() < 1e-9 * (1.0 + w[j].abs()),
                    "{name} section {i} coef {j}: {} vs {}",
                    g[j],
                    w[j]
                );
            }
        }
    }
}

#[test]
fn sosfiltfilt_and_sosfilt_equal_scipy_1_17() {
    let x = input();
    for name in DESIGNS {
        let (sos, _, _) = design(name);
        let (_, rows) = fixture(&format!("sosfiltfilt_{name}.csv"));
        let y = sosfiltfilt(&sos, &x).unwrap();
        assert_close(&y, &column(&rows, 0), 1e-9, &format!("sosfiltfilt {name}"));
        let yc = sosfilt(&sos, &x);
        assert_close(&yc, &column(&rows, 1), 1e-9, &format!("sosfilt {name}"));
    }
    let (sos, _, _) = design("bp4");
    let (_, rows) = fixture("sosfiltfilt_pads.csv");
    let cases = [
        (PadType::Even, Some(50)),
        (PadType::Constant, Some(10)),
        (PadType::None, None),
    ];
    for (j, (pad, len)) in cases.into_iter().enumerate() {
        let y = sosfiltfilt_with(&sos, &x, pad, len).unwrap();
        assert_close(&y, &column(&rows, j), 1e-9, &format!("{pad:?} {len:?}"));
    }
}

#[test]
fn hilbert_equals_scipy_1_17() {
    let x = input();
    for n in [400usize, 399] {
        let (_, rows) = fixture(&format!("hilbert_{n}.csv"));
        let z = hilbert(&x[..n]).unwrap();
        let re: Vec<f64> = z.iter().map(|c| c.re).collect();
        let im: Vec<f64> = z.iter().map(|c| c.im).collect();
        assert_close(&re, &column(&rows, 0), 1e-12, "hilbert re");
        assert_close(&im, &column(&rows, 1), 1e-12, "hilbert im");
    }
}

#[test]
fn zero_phase_response_is_magnitude_squared() {
    // A tone well inside the record comes out scaled by |H(f)|² with no phase shift (theory).
    let fs = 2000.0;
    let sos = butter(3, &[200.0, 400.0], BType::Bandpass, fs).unwrap();
    for f in [150.0, 250.0, 333.0, 500.0] {
        let x: Vec<f64> = (0..8000)
            .map(|i| (2.0 * PI * f * i as f64 / fs + 0.4).cos())
            .collect();
        let y = sosfiltfilt(&sos, &x).unwrap();
        let g = sos.frequency_response(f, fs).norm_sqr();
        for i in 3000..5000 {
            assert!((y[i] - g * x[i]).abs() < 1e-6, "f={f} i={i}");
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let sos = butter(4, &[50.0, 150.0], BType::Bandpass, 1000.0).unwrap();
    // padlen = 3·(2·4 + 1) = 27 (scipy's rule): needs 28 samples.
    match sosfiltfilt(&sos, &[0.0; 27]) {
        Err(Error::TooShort {
            analysis,
            needed,
            got,
        }) => assert_eq!((analysis.as_str(), needed, got), ("sosfiltfilt", 28, 27)),
        other => panic!("{other:?}"),
    }
    assert!(sosfiltfilt(&sos, &[0.0; 28]).is_ok());
    assert!(matches!(
        sosfiltfilt(&sos, &[0.0, f64::NAN, 0.0].repeat(20)),
        Err(Error::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        hilbert(&[]),
        Err(Error::TooShort { needed: 1, .. })
    ));
    match butter(2, &[600.0], BType::Lowpass, 1000.0) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "Wn"),
        other => panic!("{other:?}"),
    }
}
