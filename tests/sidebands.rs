//! Sideband diagnostics (issue 5 items 1–3) against outside truth: an analytic AM signal,
//! the χ²₂ false-alarm rate on seeded white noise, oracles.md B3/G1–G3 line sets, and the
//! simulator (healthy and sun-cracked xiao2020).

use gearscope::gearbox::{preset, Kinematics, PlanetaryKinematics, StageKinematics};
use gearscope::random::Rng;
use gearscope::sideband::{
    dominant_sidebands, expected_lines, families_for_stage, sideband_energy_ratio,
    sideband_families, Family, SidebandParams,
};
use gearscope::sim::{simulate, Fault, SimulationConfig};
use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Spectrum, Window};
use std::f64::consts::PI;

fn spectrum(x: &[f64], fs: f64) -> Spectrum {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap()
}

/// x = (1 + Σ m_n cos(2π n f_s t))·cos(2π fm t): sidebands of amplitude m_n/2 at fm ± n·f_s,
/// SER = Σ m_n (analytic). Off-bin fm so the window correction is exercised.
#[test]
fn am_signal_sidebands_and_ser() {
    let fs = 4096.0;
    let n = 32_768;
    let (fm, fsb) = (1000.06, 10.0);
    let m = [0.4, 0.3, 0.2, 0.1, 0.06, 0.04];
    let mut rng = Rng::new(7);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let am: f64 = m
                .iter()
                .enumerate()
                .map(|(j, mj)| mj * (2.0 * PI * (j + 1) as f64 * fsb * t).cos())
                .sum();
            (1.0 + am) * (2.0 * PI * fm * t).cos() + 1e-4 * rng.normal()
        })
        .collect();
    let s = spectrum(&x, fs);
    let fam = [Family {
        name: "shaft".into(),
        spacing_hz: fsb,
    }];
    let p = SidebandParams {
        harmonics: 1,
        ..Default::default()
    };
    let r = sideband_families(&s, fm, &fam, None, &p).unwrap();
    let f = &r.harmonics[0].families[0];
    assert_eq!(f.lines.len(), 12);
    for line in &f.lines {
        let want = m[line.n.unsigned_abs() as usize - 1] / 2.0;
        let err = (line.amplitude - want).abs() / want;
        println!(
            "n = {:+}: {:.5} vs {want:.5} ({:.3} %)",
            line.n,
            line.amplitude,
            100.0 * err
        );
        assert!(line.significant, "n = {}", line.n);
        assert!(err < 0.02, "n = {}: {} vs {want}", line.n, line.amplitude);
    }
    assert!((f.asymmetry - 1.0).abs() < 0.02);
    let ser = sideband_energy_ratio(&s, fm, fsb, 6).unwrap();
    let want: f64 = m.iter().sum();
    println!(
        "SER {:.5} (uncorrected {:.5}) vs {want}",
        ser.ratio, ser.uncorrected
    );
    assert!((ser.ratio - want).abs() < 0.01 * want);
}

/// White Gaussian noise, single-bin windows: each line's p-value is P(Rayleigh > A) with the
/// floor from a 200-bin median, so the per-line false-detection rate is α up to the finite
/// floor (sample median ≈ ±5 %, which inflates the rate by ≈ 12 % at α = 0.01). Tolerance:
/// |rate − α| ≤ 0.3·α + 3·√(α(1−α)/n_tests).
#[test]
fn white_noise_false_detection_rate_matches_alpha() {
    let fs = 1000.0;
    let alpha = 0.01;
    let p = SidebandParams {
        harmonics: 3,
        n_sidebands: 6,
        speed_tol_rel: 0.0,
        tolerance_bins: 0.0,
        floor_bins: 100,
        alpha,
    };
    let fam = [Family {
        name: "f".into(),
        spacing_hz: 7.3,
    }];
    let (mut tests, mut hits) = (0usize, 0usize);
    for seed in 0..300u64 {
        let mut rng = Rng::new(1000 + seed);
        let x: Vec<f64> = (0..8192).map(|_| rng.normal()).collect();
        let s = spectrum(&x, fs);
        let r = sideband_families(&s, 100.0, &fam, None, &p).unwrap();
        for h in &r.harmonics {
            for l in &h.families[0].lines {
                tests += 1;
                hits += l.significant as usize;
            }
        }
    }
    let rate = hits as f64 / tests as f64;
    let tol = 0.3 * alpha + 3.0 * (alpha * (1.0 - alpha) / tests as f64).sqrt();
    println!("false detections {hits}/{tests} = {rate:.4} (α = {alpha}, tol ±{tol:.4})");
    assert_eq!(tests, 300 * 36);
    assert!((rate - alpha).abs() <= tol, "rate {rate} vs α {alpha}");
}

fn planetary(name: &str, input_hz: f64) -> PlanetaryKinematics {
    let k = Kinematics::compute(&preset(name).unwrap(), input_hz).unwrap();
    k.stages
        .iter()
        .find_map(|s| match s {
            StageKinematics::Planetary(p) => Some(p.clone()),
            _ => None,
        })
        .unwrap()
}

fn expected_ks(p: &PlanetaryKinematics, zr: u32, n: u32, l: u32) -> Vec<i32> {
    expected_lines(p, zr, n, true, l, 6)
        .unwrap()
        .into_iter()
        .filter(|x| x.l == l && x.expected)
        .map(|x| x.k)
        .collect()
}

/// oracles.md G1: fm absent, dominant 72·fc = 339.394 Hz, next 69·fc = 325.253 Hz.
#[test]
fn xiao2020_line_set() {
    let p = planetary("xiao2020", 1000.0 / 60.0);
    let fc = 1000.0 / 60.0 * 28.0 / 99.0;
    assert_eq!(expected_ks(&p, 71, 3, 1), vec![-5, -2, 1, 4]);
    let (k, partner) = dominant_sidebands(71, 3, 1).unwrap();
    assert_eq!((k, partner), (1, -2));
    let lines = expected_lines(&p, 71, 3, true, 1, 6).unwrap();
    let at = |k: i32| lines.iter().find(|x| x.k == k).unwrap();
    assert!(!at(0).expected);
    assert!((at(1).hz - 339.394).abs() < 1e-3 && (at(1).hz - 72.0 * fc).abs() < 1e-9);
    assert!((at(-2).hz - 325.253).abs() < 1e-3);
    // Unequal spacing: every k expected.
    assert!(expected_lines(&p, 71, 3, false, 2, 6)
        .unwrap()
        .iter()
        .all(|x| x.expected));
}

/// oracles.md G2: fm = 101.5 Hz present, sidebands at 101.5 ± 4.06·j Hz.
#[test]
fn dds_line_set() {
    let p = planetary("dds", 40.0);
    assert_eq!(expected_ks(&p, 100, 4, 1), vec![-4, 0, 4]);
    assert_eq!(dominant_sidebands(100, 4, 1).unwrap(), (0, -4));
    let lines = expected_lines(&p, 100, 4, true, 1, 6).unwrap();
    let hz: Vec<f64> = lines.iter().filter(|x| x.expected).map(|x| x.hz).collect();
    for (h, want) in hz.iter().zip([101.5 - 4.06, 101.5, 101.5 + 4.06]) {
        assert!((h - want).abs() < 1e-3, "{h} vs {want}");
    }
}

/// oracles.md G3: fm absent; dominant 230·fc = 989.59 Hz, next 225·fc = 968.08 Hz; at 2fm
/// dominant 455·fc = 1957.68 Hz.
#[test]
fn helicopter_line_set() {
    let p = planetary("helicopter", 1207.5 / 60.0);
    assert_eq!(expected_ks(&p, 228, 5, 1), vec![-3, 2]);
    assert_eq!(dominant_sidebands(228, 5, 1).unwrap(), (2, -3));
    assert_eq!(dominant_sidebands(228, 5, 2).unwrap(), (-1, 4));
    let lines = expected_lines(&p, 228, 5, true, 2, 6).unwrap();
    let at = |l: u32, k: i32| lines.iter().find(|x| x.l == l && x.k == k).unwrap();
    assert!(!at(1, 0).expected && !at(2, 0).expected);
    assert!((at(1, 2).hz - 989.59).abs() < 0.01);
    assert!((at(1, -3).hz - 968.08).abs() < 0.01);
    assert!((at(2, -1).hz - 1957.68).abs() < 0.01 && at(2, -1).expected);
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = planetary("xiao2020", 10.0);
    assert!(expected_lines(&p, 0, 3, true, 1, 1)
        .unwrap_err()
        .to_string()
        .contains("zr"));
    assert!(expected_lines(&p, 71, 0, true, 1, 1)
        .unwrap_err()
        .to_string()
        .contains('n'));
    let s = spectrum(&vec![1.0; 1024], 1000.0);
    let fam = [Family {
        name: "x".into(),
        spacing_hz: -1.0,
    }];
    let e = sideband_families(&s, 100.0, &fam, None, &SidebandParams::default()).unwrap_err();
    assert!(e.to_string().contains("families"));
    let e = sideband_energy_ratio(&s, f64::NAN, 1.0, 6).unwrap_err();
    assert!(e.to_string().contains("fm"));
}

fn sim_report(faults: &[&str]) -> gearscope::sideband::SidebandReport {
    let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
    cfg.rpm = 1000.0;
    cfg.torque_nm = 30.0;
    cfg.duration_s = 4.0;
    cfg.fs = 20_480.0;
    cfg.snr_db = Some(30.0);
    cfg.seed = 3;
    cfg.faults = faults.iter().map(|f| f.parse::<Fault>().unwrap()).collect();
    let sim = simulate(&cfg, &mut |_| {}).unwrap();
    let s = spectrum(&sim.channels[0], cfg.fs);
    let k = Kinematics::compute(&cfg.gearbox, 1000.0 / 60.0).unwrap();
    let (fm, fams, model) = families_for_stage(&k, 0).unwrap();
    sideband_families(&s, fm, &fams, model.as_ref(), &SidebandParams::default()).unwrap()
}

fn family<'a>(
    r: &'a gearscope::sideband::SidebandReport,
    l: u32,
    name: &str,
) -> &'a gearscope::sideband::FamilyResult {
    r.harmonics[l as usize - 1]
        .families
        .iter()
        .find(|f| f.name == name)
        .unwrap()
}

/// Healthy xiao2020: every significant carrier sideband is one the B3 model expects (and
/// the model's dominant line 72·fc is among them). The 1.8 mm sun-crack acceptance is not
/// met yet at 30 dB SNR (see the issue note) and is not asserted here.
#[test]
fn simulated_healthy_carrier_sidebands_are_expected() {
    let healthy = sim_report(&[]);
    for h in &healthy.harmonics {
        let f = family(&healthy, h.l, "carrier");
        for line in &f.lines {
            if line.significant {
                assert_eq!(
                    line.expected,
                    Some(true),
                    "l = {} n = {} {line:?}",
                    h.l,
                    line.n
                );
            }
        }
        println!(
            "healthy l={} carrier sig {} unexpected {}; sun-fault sig {} Fisher p {:.2e}",
            h.l,
            f.n_significant,
            f.n_unexpected,
            family(&healthy, h.l, "sun-fault").n_significant,
            family(&healthy, h.l, "sun-fault").fisher_p
        );
    }
    let c1 = family(&healthy, 1, "carrier");
    assert!(c1
        .lines
        .iter()
        .any(|l| l.n == 1 && l.significant && l.expected == Some(true)));
}

/// A planetary group with no mesh line (oracles.md B3, `xiao2020`: fm = 71·fc absent; lines
/// at 72·fc and 69·fc with the McFadden–Smith amplitudes 0.75 and 0.1875 of
/// fixtures/README.md, plus 0.05 at 75·fc): SER is normalised by the strongest sideband
/// (n = +1) and leaves it out of the sum, SER = (0.1875 + 0.05)/0.75 (analytic).
#[test]
fn ser_without_a_mesh_line_uses_the_strongest_sideband() {
    let fs = 8192.0;
    let n = 65_536;
    let fc = (1000.0 / 60.0) * 28.0 / 99.0;
    let fm = 71.0 * fc;
    let lines = [(72.0, 0.75), (69.0, 0.1875), (75.0, 0.05)];
    let mut rng = Rng::new(11);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            lines
                .iter()
                .map(|(k, a)| a * (2.0 * PI * k * fc * t).cos())
                .sum::<f64>()
                + 1e-4 * rng.normal()
        })
        .collect();
    let s = spectrum(&x, fs);
    let ser = sideband_energy_ratio(&s, fm, fc, 6).unwrap();
    let want = (0.1875 + 0.05) / 0.75;
    println!(
        "SER {:.5} vs {want:.5}, reference n {}",
        ser.ratio, ser.reference_n
    );
    assert_eq!(ser.reference_n, 1);
    assert!(ser.mesh_amplitude < 1e-4 * 0.75, "{}", ser.mesh_amplitude); // noise only
    assert!((ser.ratio - want).abs() < 0.01 * want);
    // No line at all (a silent record): a typed error, not a panic or NaN.
    let e = sideband_energy_ratio(&spectrum(&vec![0.0; n], fs), fm, fc, 6);
    assert!(
        matches!(e, Err(gearscope::Error::Numerical { .. })),
        "{e:?}"
    );
}

/// A mesh within 4 bins of DC cannot carry a family told apart from it (the Hann main lobe is
/// ±2 bins): nothing is reported, where before every family of a 0 Hz "mesh" was significant
/// at p 0. At 4 bins and above the harmonic is measured.
#[test]
fn a_mesh_within_four_bins_of_dc_reports_no_harmonic() {
    use gearscope::sideband::{sideband_families, Family, SidebandParams};
    use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
    let fs = 1000.0;
    let x: Vec<f64> = (0..1000)
        .map(|i| (0.3 * i as f64).sin() + (2.0 * std::f64::consts::PI * 0.004 * i as f64).cos())
        .collect();
    let s = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let fam = [Family {
        name: "carrier".into(),
        spacing_hz: 0.5,
    }];
    let p = SidebandParams {
        harmonics: 3,
        ..Default::default()
    };
    for mesh in [1e-300, 0.5, 3.9] {
        let r = sideband_families(&s, mesh, &fam, None, &p).unwrap();
        assert!(
            r.harmonics.is_empty(),
            "mesh {mesh} Hz: {:?}",
            r.harmonics.len()
        );
    }
    let r = sideband_families(&s, 4.0, &fam, None, &p).unwrap();
    assert_eq!(r.harmonics.len(), 3);
}
