//! Simulator acceptance (issue 3): the spectra of simulated recordings against the line rules
//! of oracles.md B2/B3/G, the seed papers' numbers (DIGEST §1, §3) and the documented effect of
//! every fault. Expected values come from the oracles and the kinematics, never from a
//! previous run of the simulator.

use gearscope::gearbox::preset;
use gearscope::sim::{simulate, Fault, Simulation, SimulationConfig};
use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Spectrum, Window};

fn run(
    name: &str,
    rpm: f64,
    torque: f64,
    duration: f64,
    faults: &[&str],
    outputs: &[&str],
) -> Simulation {
    let mut cfg = SimulationConfig::new(preset(name).unwrap());
    cfg.rpm = rpm;
    cfg.torque_nm = torque;
    cfg.duration_s = duration;
    cfg.fs = 20_480.0;
    cfg.faults = faults.iter().map(|f| f.parse::<Fault>().unwrap()).collect();
    cfg.outputs = outputs.iter().map(|s| s.to_string()).collect();
    simulate(&cfg, &mut |_| {}).unwrap()
}

fn spectrum(x: &[f64], fs: f64) -> Spectrum {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap()
}

/// Largest bin within ±`tol` Hz of `f`.
fn line(s: &Spectrum, f: f64, tol: f64) -> f64 {
    let (_, v) = s.band(f - tol, f + tol);
    v.iter().cloned().fold(0.0, f64::max)
}

fn xiao_fc() -> f64 {
    1000.0 / 60.0 * 28.0 / 99.0
}

/// oracles.md B3/G1: xiao2020 (Zr = 71, N = 3, sequential phasing) at 1000 r/min: the line
/// at fm + fc = 339.394 Hz is at least 10× the line at fm = 334.680 Hz; every line near fm is
/// a multiple of N·fc.
#[test]
fn xiao2020_healthy_follows_the_fixed_sensor_rule() {
    let sim = run("xiao2020", 1000.0, 30.0, 4.0, &[], &[]);
    let s = spectrum(&sim.channels[0], 20_480.0);
    let fc = xiao_fc();
    let top = line(&s, 72.0 * fc, 0.3);
    let fm = line(&s, 71.0 * fc, 0.3);
    assert!(top >= 10.0 * fm, "fm+fc {top:e} vs fm {fm:e}");
    // Forbidden lines (71+k)·fc with 3 ∤ (71+k), k = −4…4, are ≥ 100× below the top line.
    for k in -4i32..=4 {
        if (71 + k) % 3 != 0 {
            let a = line(&s, (71 + k) as f64 * fc, 0.3);
            assert!(a < 1e-2 * top, "k = {k}: {a:e} vs {top:e}");
        }
    }
    // Mean mesh force per planet = T/(N r_bs) = 30/(3 × 0.0296) = 337.84 N (static equilibrium).
    let f = sim.truth.mean_mesh_force_n[0];
    assert!((f / (30.0 / (3.0 * 0.0296)) - 1.0).abs() < 0.01, "{f}");
}

/// oracles.md B3/G2: dds (Zr = 100, N = 4, in phase): fm = 101.5 Hz is present with
/// symmetric ±N·fc = ±4.06 Hz sidebands, and ±fc lines are absent.
#[test]
fn dds_in_phase_meshes_keep_fm_with_planet_pass_sidebands() {
    let sim = run("dds", 2400.0, 5.0, 8.0, &[], &[]);
    let s = spectrum(&sim.channels[0], 20_480.0);
    let (fm, fc) = (101.5, 1.015);
    let a0 = line(&s, fm, 0.1);
    let (lo, hi) = (line(&s, fm - 4.0 * fc, 0.1), line(&s, fm + 4.0 * fc, 0.1));
    assert!(
        lo > 1e-2 * a0 && hi > 1e-2 * a0,
        "sidebands {lo:e} {hi:e} vs fm {a0:e}"
    );
    assert!(
        (lo / hi - 1.0).abs() < 0.05,
        "in-phase sidebands are symmetric: {lo:e} {hi:e}"
    );
    for k in [1.0, 2.0, 3.0] {
        let a = line(&s, fm + k * fc, 0.1).max(line(&s, fm - k * fc, 0.1));
        assert!(a < 1e-3 * a0, "±{k}·fc line {a:e} should be absent");
    }
}

/// DIGEST §1 (xiao2020 seed): a 1.8 mm sun root crack at 1000 r/min, 30 N·m raises the sun's
/// peak vibration velocity and brings sidebands at ±n·f_sun-fault (N·fm/Zs = 35.86 Hz) around
/// the dominant mesh line that the healthy run does not have.
#[test]
fn sun_crack_raises_velocity_and_adds_sun_fault_sidebands() {
    let healthy = run("xiao2020", 1000.0, 30.0, 4.0, &[], &["sun"]);
    let cracked = run(
        "xiao2020",
        1000.0,
        30.0,
        4.0,
        &["crack:member=sun,depth=1.8mm,angle=60deg"],
        &["sun"],
    );
    let peak = |s: &Simulation| {
        let (vx, vy) = (&s.channels[1], &s.channels[2]);
        vx.iter()
            .zip(vy)
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max)
    };
    let (vh, vc) = (peak(&healthy), peak(&cracked));
    println!(
        "sun peak translational velocity: healthy {:.3} mm/s, cracked {:.3} mm/s",
        vh * 1e3,
        vc * 1e3
    );
    // The paper reports 5.25 → 8.77 mm/s with its own (unpublished) stiffnesses; the
    // oracle is the direction, with a margin above run-to-run numerical noise (< 0.1 %).
    assert!(vc > 1.05 * vh, "healthy {vh:e} cracked {vc:e}");
    let fc = xiao_fc();
    let f_sun = 3.0 * 334.680 / 28.0;
    let (sh, sc) = (
        spectrum(&healthy.channels[0], 20_480.0),
        spectrum(&cracked.channels[0], 20_480.0),
    );
    let mut rise = Vec::new();
    for n in [1.0, 2.0, 3.0] {
        for f in [72.0 * fc - n * f_sun, 72.0 * fc + n * f_sun] {
            let (h, c) = (line(&sh, f, 0.3), line(&sc, f, 0.3));
            rise.push(c / h.max(1e-300));
            println!("sideband {f:.2} Hz: healthy {h:.3e}, cracked {c:.3e}");
        }
    }
    let fm_line = line(&sc, 72.0 * fc, 0.3);
    assert!(
        line(&sc, 72.0 * fc - f_sun, 0.3) > 1e-3 * fm_line,
        "first sun-fault sideband is visible"
    );
    assert!(
        rise.iter().all(|r| *r > 10.0),
        "every sun-fault sideband rises ≥ 10×: {rise:?}"
    );
}

/// DIGEST §3: helicopter stage, main-rotor torque 87 643.66 N·m on the carrier, i.e.
/// 87 643.66·62/290 N·m on the sun: mean mesh force per planet within 3 % of 16 080 N.
#[test]
fn helicopter_mean_mesh_force() {
    let sun_torque = 87_643.66 * 62.0 / 290.0;
    let sim = run("helicopter", 1207.5, sun_torque, 0.5, &[], &[]);
    for (i, f) in sim.truth.mean_mesh_force_n.iter().enumerate() {
        assert!((f / 16_080.0 - 1.0).abs() < 0.03, "mesh {i}: {f} N");
    }
}

/// Wear on one planet (C5; DIGEST §2): breaks the planets' symmetry, so the line at fm,
/// forbidden by B3 for a symmetric xiao2020 set, appears; and the mesh harmonics grow.
#[test]
fn planet_wear_breaks_the_line_rule_and_raises_mesh_harmonics() {
    let healthy = run("xiao2020", 1000.0, 30.0, 4.0, &[], &[]);
    let worn = run(
        "xiao2020",
        1000.0,
        30.0,
        4.0,
        &["wear:member=planet1,depth=0.2mm"],
        &[],
    );
    let fc = xiao_fc();
    let (sh, sw) = (
        spectrum(&healthy.channels[0], 20_480.0),
        spectrum(&worn.channels[0], 20_480.0),
    );
    let (h, w) = (line(&sh, 71.0 * fc, 0.3), line(&sw, 71.0 * fc, 0.3));
    assert!(w > 10.0 * h, "fm line: healthy {h:e}, worn {w:e}");
    // Energy in ±20 Hz around the mesh harmonics l = 2, 3, 4 rises.
    let band = |s: &Spectrum| -> f64 {
        (2..=4)
            .map(|l| {
                let (_, v) = s.band(l as f64 * 334.68 - 20.0, l as f64 * 334.68 + 20.0);
                v.iter().map(|a| a * a).sum::<f64>()
            })
            .sum()
    };
    assert!(
        band(&sw) > 1.1 * band(&sh),
        "harmonics: healthy {:e}, worn {:e}",
        band(&sh),
        band(&sw)
    );
}

/// Misalignment mapping (module docs of gearscope::sim::simulate): tilt modulates the sun-mesh
/// stiffness at 2(fs − fc), giving sidebands around the mesh line; offset adds 1× and 2×
/// (fs − fc) content to the sun's motion in the carrier frame.
#[test]
fn misalignment_tilt_sidebands_and_offset_shaft_orders() {
    let healthy = run("xiao2020", 1000.0, 30.0, 4.0, &[], &["sun"]);
    let tilt = run(
        "xiao2020",
        1000.0,
        30.0,
        4.0,
        &["misalign:tilt=0.3deg"],
        &[],
    );
    let offset = run(
        "xiao2020",
        1000.0,
        30.0,
        4.0,
        &["misalign:offset=0.3mm"],
        &["sun"],
    );
    let fc = xiao_fc();
    let f_rel = 1000.0 / 60.0 - fc;
    let (sh, st) = (
        spectrum(&healthy.channels[0], 20_480.0),
        spectrum(&tilt.channels[0], 20_480.0),
    );
    for f in [72.0 * fc - 2.0 * f_rel, 72.0 * fc + 2.0 * f_rel] {
        let (h, t) = (line(&sh, f, 0.3), line(&st, f, 0.3));
        assert!(
            t > 10.0 * h,
            "tilt sideband at {f:.2} Hz: healthy {h:e}, tilt {t:e}"
        );
    }
    let (vh, vo) = (
        spectrum(&healthy.channels[1], 20_480.0),
        spectrum(&offset.channels[1], 20_480.0),
    );
    for order in [1.0, 2.0] {
        let (h, o) = (line(&vh, order * f_rel, 0.3), line(&vo, order * f_rel, 0.3));
        assert!(o > 10.0 * h, "offset {order}×: healthy {h:e}, offset {o:e}");
    }
}

/// The same seed gives byte-identical WAV output (and a different seed different noise).
#[test]
fn same_seed_same_bytes() {
    let dir = std::env::temp_dir().join(format!("gearscope-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let mut outs = Vec::new();
    for (i, seed) in ["7", "7", "8"].iter().enumerate() {
        let f = dir.join(format!("r{i}.wav"));
        let o = std::process::Command::new(bin)
            .args([
                "simulate",
                "--gearbox",
                "xiao2020",
                "--rpm",
                "1000",
                "--duration",
                "0.2",
                "--fs",
                "8192",
                "--snr",
                "10",
            ])
            .args(["--seed", seed, "--out", f.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(std::fs::read(&f).unwrap());
        assert!(f.with_extension("json").is_file(), "sidecar written");
    }
    assert_eq!(outs[0], outs[1]);
    assert_ne!(outs[0], outs[2]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_fault_specs_are_rejected_naming_the_key() {
    for (spec, key) in [
        ("crack:member=sun,depth=1.8", "depth"),
        ("crack:member=moon,depth=1mm", "member"),
        ("wear:member=planet9,depth=0.1mm", "member"),
        ("crack:depth=1mm", "member"),
        ("dent:member=sun", "dent"),
        ("misalign:tilt=3", "tilt"),
        ("wear:member=sun,depth=0.1mm,colour=red", "colour"),
    ] {
        let e = match spec.parse::<Fault>() {
            Err(e) => e.to_string(),
            Ok(f) => {
                let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
                cfg.duration_s = 0.05;
                cfg.faults = vec![f];
                simulate(&cfg, &mut |_| {}).unwrap_err().to_string()
            }
        };
        assert!(e.contains(key), "`{spec}`: `{e}` should name `{key}`");
    }
}

/// DIGEST §2 (DDS rig): with the two parallel stages simulated by the fixed-axis pair model,
/// the housing spectrum carries f1 = 29·40 = 1160 Hz, f2 = 417.6 Hz and 2·f2 = 835.2 Hz (the
/// paper's healthy spectra show f1, f2, 2f2 and f3), each well above its local floor.
#[test]
fn dds_parallel_stages_contribute_their_mesh_lines() {
    let sim = run("dds", 2400.0, 5.0, 2.0, &[], &[]);
    assert_eq!(sim.truth.simulated_stages, vec![1, 2, 3]);
    let s = spectrum(&sim.channels[0], 20_480.0);
    for f in [1160.0, 417.6, 835.2, 101.5] {
        let a = line(&s, f, 0.6);
        let (_, v) = s.band(f - 30.0, f + 30.0);
        let mut floor: Vec<f64> = v.to_vec();
        floor.sort_by(|x, y| x.total_cmp(y));
        let median = floor[floor.len() / 2];
        assert!(
            a > 100.0 * median,
            "{f} Hz: line {a:e}, median floor {median:e}"
        );
    }
}

/// `--outputs mesh` (issue 6): every mesh contact force as a channel on the sample grid of
/// `housing_accel`, named in the CSV header and the sidecar, in N. Static force balance gives
/// the means: stage-1 pinion force T/r_bp = 5/(0.75e-3·29·cos 20°) = 244.6 N; ring-mesh force
/// per planet T_sun/(N r_bs) with T_sun = T·f_in/f_sun = 5·40/4.64 N·m and
/// r_bs = 0.75e-3·28·cos 20° m (dds, 2400 r/min, 5 N·m).
#[test]
fn cli_simulate_outputs_mesh_forces() {
    let dir = std::env::temp_dir().join(format!("gearscope-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("m.csv");
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let args = [
        "simulate",
        "--gearbox",
        "dds",
        "--rpm",
        "2400",
        "--torque",
        "5",
        "--duration",
        "0.2",
        "--fs",
        "8192",
    ];
    let o = std::process::Command::new(bin)
        .args(args)
        .args(["--outputs", "sun,mesh", "--out", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&f).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(|s| s.trim()).collect();
    let mut want = vec!["housing_accel", "sun.vx", "sun.vy", "sun.vu"];
    want.extend(["mesh.sun1", "mesh.sun2", "mesh.sun3", "mesh.sun4"]);
    want.extend(["mesh.ring1", "mesh.ring2", "mesh.ring3", "mesh.ring4"]);
    want.extend(["mesh.stage1", "mesh.stage2", "tach"]);
    // The CSV may lead with a time column.
    let off = header.len() - want.len();
    assert_eq!(&header[off..], &want[..], "{header:?}");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), (0.2f64 * 8192.0).round() as usize);
    let mean = |c: usize| rows.iter().map(|r| r[off + c]).sum::<f64>() / rows.len() as f64;
    let cos20 = 20f64.to_radians().cos();
    let stage1 = 5.0 / (0.75e-3 * 29.0 * cos20);
    assert!(
        (mean(12) / stage1 - 1.0).abs() < 0.01,
        "{} vs {stage1}",
        mean(12)
    );
    let ring = 5.0 * 40.0 / (40.0 * 29.0 / 100.0 * 36.0 / 90.0) / (4.0 * 0.75e-3 * 28.0 * cos20);
    for c in 8..12 {
        assert!((mean(c) / ring - 1.0).abs() < 0.01, "{} vs {ring}", mean(c));
    }
    let side: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(f.with_extension("json")).unwrap()).unwrap();
    assert_eq!(side["channels"][4], "mesh.sun1");
    assert_eq!(side["units"][4], "N");
    // A bad output name exits 2 with a one-line cause naming it.
    let o = std::process::Command::new(bin)
        .args(args)
        .args(["--outputs", "meshes", "--out", f.to_str().unwrap()])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("meshes") && e.trim_end().lines().count() == 1,
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The integration scheme against a fine-step reference (xiao2020, 1000 r/min, 1 s at
/// 51.2 kHz, no noise). The simulator takes one RK4 step per output period H = 1/fs when
/// ω_max·H ≤ 2 and gets the in-between internal-rate sample (t + H/2) by dense output
/// ([`gearscope::sim::dynamics::Rk4::interval_with_midpoint`]). Compared with stepping at
/// H/2 (the scheme before dense output: `max_omega_h` = 1 forces 2 steps per H here) and a
/// reference with ≥ 9 steps per H (`max_omega_h` = 1/8), on the housing acceleration: the
/// relative RMS error of the record and of the carrier-lattice lines near 1× and 2× fm.
///
/// Measured (2026-12-13): record 1.37e-2 (H/2 steps: 1.02e-3), below 5 kHz 7.1e-3 (6.4e-4),
/// lattice lines 7.7e-4 (2.0e-4). The error of the step H is ≈ 13× that of H/2 (RK4's
/// global error ∝ h⁴: 16×); the dense output itself adds little (it is O(h⁴) too). The step
/// H is the simulator's step before the anti-aliased 2·fs recording; `max_omega_h` = 1
/// restores H/2 here. The bounds below guard these figures with a margin of ≈ 1.5–2.5.
#[test]
fn dense_output_against_a_fine_step_reference() {
    let fs = 51_200.0;
    let run = |m: f64| {
        let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
        cfg.fs = fs;
        cfg.max_omega_h = m;
        let sim = simulate(&cfg, &mut |_| {}).unwrap();
        (sim.channels[0].clone(), sim.truth.step_s * fs)
    };
    let (new, h_new) = run(2.0);
    let (old, h_old) = run(1.0);
    let (fine, h_fine) = run(0.125);
    assert_eq!(h_new, 1.0, "one step per output period");
    assert!(
        (h_old - 0.5).abs() < 1e-12,
        "two steps per output period: {h_old}"
    );
    assert!(h_fine <= 1.0 / 9.0 + 1e-12, "{h_fine}");
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let rel = |a: &[f64]| {
        let d: Vec<f64> = a.iter().zip(&fine).map(|(x, y)| x - y).collect();
        rms(&d) / rms(&fine)
    };
    let (e_new, e_old) = (rel(&new), rel(&old));
    let fc = xiao_fc();
    let lines = |x: &[f64]| {
        let s = spectrum(x, fs);
        [66, 69, 72, 75, 78, 141, 144, 147]
            .map(|k| line(&s, k as f64 * fc, 1.0))
            .to_vec()
    };
    let lf = lines(&fine);
    let line_err = |x: &[f64]| {
        let l = lines(x);
        let d: Vec<f64> = l.iter().zip(&lf).map(|(a, b)| a - b).collect();
        rms(&d) / rms(&lf)
    };
    let (l_new, l_old) = (line_err(&new), line_err(&old));
    // Where the record error lies: its share below 5 kHz (relative to the reference there).
    let band = |x: &[f64], lo: f64, hi: f64| {
        let s = spectrum(x, fs);
        let (_, v) = s.band(lo, hi);
        v.iter().map(|a| a * a).sum::<f64>().sqrt()
    };
    let low = |a: &[f64]| {
        let d: Vec<f64> = a.iter().zip(&fine).map(|(x, y)| x - y).collect();
        band(&d, 0.0, 5000.0) / band(&fine, 0.0, 5000.0)
    };
    eprintln!(
        "below 5 kHz: new {:.3e}, old {:.3e}; above 5 kHz share of the reference energy {:.3e}",
        low(&new),
        low(&old),
        band(&fine, 5000.0, fs / 2.0) / band(&fine, 0.0, fs / 2.0)
    );
    eprintln!(
        "steps per H: new {h_new}, old {h_old}, fine {h_fine}; relative RMS error of the \
         record: new {e_new:.3e}, old {e_old:.3e}; of the lattice lines: new {l_new:.3e}, \
         old {l_old:.3e}"
    );
    assert!(
        e_new < 2e-2 && l_new < 2e-3,
        "new scheme: {e_new:e}, {l_new:e}"
    );
    assert!(
        e_old < 2e-3 && l_old < 5e-4,
        "H/2 steps: {e_old:e}, {l_old:e}"
    );
    // Theory, not the figures above: RK4's global error is O(h⁴), so halving the step divides
    // the record's error by ≈ 2⁴ = 16; an observed order between 3 and 5 (ratio 8…32) says the
    // scheme, dense output included, keeps fourth order (measured ratio ≈ 13, order ≈ 3.7).
    let order = (e_new / e_old).log2();
    assert!((3.0..5.0).contains(&order), "observed order {order}");
}

/// Without `--torque`, `simulate` runs a preset at its paper's operating point (DIGEST §3 for
/// the helicopter: 87 643.66 N·m on the carrier at 258.155 r/min, i.e. 18 737 N·m on a
/// 1207.5 r/min sun; DIGEST §1 for xiao2020: 30 N·m), and says so in the sidecar; a given
/// torque is used as given.
#[test]
fn cli_simulate_defaults_to_the_presets_nominal_torque() {
    let dir = std::env::temp_dir().join(format!("gearscope-torque-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_gearscope");
    for (g, torque, expected) in [
        ("helicopter", None, 87_643.66 * 258.155 / 1207.5),
        ("xiao2020", None, 30.0),
        ("helicopter", Some("500"), 500.0),
    ] {
        let f = dir.join(format!("{g}.wav"));
        let mut args = vec!["simulate", "--gearbox", g, "--rpm", "1200"];
        args.extend(["--duration", "0.05", "--fs", "8192", "--out"]);
        let mut cmd = std::process::Command::new(bin);
        cmd.args(&args).arg(&f);
        if let Some(t) = torque {
            cmd.args(["--torque", t]);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let side: serde_json::Value =
            serde_json::from_slice(&std::fs::read(f.with_extension("json")).unwrap()).unwrap();
        let t = side["torque_nm"].as_f64().unwrap();
        assert!((t - expected).abs() < 1e-9 * expected, "{g}: {t}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A record longer than the simulator holds (`MAX_INTERNAL_SAMPLES` at 2·fs: an hour at
/// 51.2 kHz is 2 × 51 200 × 3600 ≈ 3.7·10⁸ samples per channel) is refused naming `duration`
/// before any allocation (before: the process aborted on a failed 2.9 GB allocation).
#[test]
fn a_record_longer_than_the_simulator_holds_is_refused() {
    let mut cfg =
        gearscope::sim::SimulationConfig::new(gearscope::gearbox::preset("xiao2020").unwrap());
    cfg.rpm = 1000.0;
    cfg.fs = 51_200.0;
    cfg.duration_s = 3600.0;
    assert!(2.0 * cfg.fs * cfg.duration_s > gearscope::sim::MAX_INTERNAL_SAMPLES as f64);
    match gearscope::sim::simulate(&cfg, &mut |_| {}) {
        Err(gearscope::Error::InvalidParameter { name, .. }) => assert_eq!(name, "duration"),
        other => panic!("{:?}", other.map(|s| s.channels.len())),
    }
}
