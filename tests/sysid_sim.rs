//! Issue 6, "with the simulator": identify the transfer path from the simulated mesh contact
//! forces to the simulated housing acceleration with a MISO ARX model, convert it to
//! continuous time by the inverse Tustin transform, and find the structural resonance of the
//! simulator's sensor path (src/sim/sensor.rs: H_res, f_r = 3000 Hz, ζ = 0.05).
//!
//! Outside truth: the expected resonance is the simulator's *input* parameter
//! `SensorSpec::resonance_hz` (and its damping), and the bilinear-transform frequency warping
//! (theory), never a previous identification.
//!
//! ## What is simulated, which forces are inputs (our choices, documented)
//! The housing signal before H_res is (sensor.rs module docs)
//! ```text
//! a_direct = Σn w(θc + ψn − θs)·(F_rn − F̄_rn)/m_h  +  n·R(θc)[ring acceleration]
//!          + n·R(θc)[k_s q_s + k_c q_c]/m_h         (+ parallel-stage bearing forces/m_h)
//! ```
//! * **Planetary stage of `dds` only** (the preset with its two parallel stages removed; the
//!   simulator couples stages only through the nominal speed and torque). With the parallel
//!   stages the inputs' paths include the pairs' bearing resonances (≈ 2.05 and 2.76 kHz for
//!   the dds gears on 5e8 N/m bearings, next to f_r), which the sampled mesh-force → bearing
//!   force relation carries only approximately; there the identified pole moved between
//!   2971 and 3043 Hz with the order (na = nb = 4…16), so it is not a robust acceptance.
//! * **Window exponent p = 0** (w ≡ 1). The planet-pass window makes each ring-mesh path
//!   periodically time varying at fc, which no LTI model represents; with w ≡ 1 every
//!   ring-mesh force reaches the sensor through the same LTI path H_res/m_h.
//! * **Summed inputs.** `dds` meshes in phase (Zr/N = 25, oracles.md B1/G2) and its planets are
//!   equally spaced, so by symmetry the four sun-mesh forces are identical, and so are the four
//!   ring-mesh forces (checked below): a fit on the eight channels is rank deficient and only
//!   their sums are identifiable. With w ≡ 1 the ring forces share one path, so Σ F_rn is the
//!   true input; Σ F_sn (which reaches the housing only through the sun and carrier bearing
//!   terms) is the second input of the MISO model.
//! * The ring-motion and bearing terms are seen in the rotating carrier frame (not LTI), but
//!   they are orders of magnitude below the force term here.
//! * The simulator records at 2·fs and decimates through a linear-phase anti-alias FIR
//!   (src/sim/decimate.rs), the same for forces and acceleration, so the path at fs is the
//!   2·fs sensor biquad seen through decimation: second order only below ≈ 0.45 fs. The
//!   one-step fit is therefore 98.8 % (it was 99.9999 % with point sampling); > 98 % is
//!   required.
//!
//! ## Expected values
//! The simulator discretises H_res by the bilinear transform prewarped at f_r. The plain
//! inverse Tustin maps every continuous frequency by the constant factor 2fs/c (c the
//! prewarped constant), so the identified pole must be at f′ = (fs/π)·tan(π f_r/fs) =
//! 3034.4 Hz at fs = 51 200 Hz (+1.15 %; ζ unchanged) and the |H| peak of the transmissibility
//! at f′·√(√(1 + 8ζ²) − 1)/(2ζ) = 0.9975 f′; the acceptance (issue 6) is f_r within 2 % for
//! both. Inverse Tustin prewarped at f_r must put the pole at f_r itself.

use gearscope::gearbox::preset;
use gearscope::sim::{simulate, SimulationConfig};
use gearscope::spectral::{Complex, Detrend};
use gearscope::sysid::{d2c, fit, fit_percent, freqs, ArxParams};
use std::f64::consts::PI;

const FS: f64 = 51_200.0;
const F_R: f64 = 3000.0;
const ZETA: f64 = 0.05;

/// The dds planetary stage (see the module docs): mesh-force channels and housing_accel.
fn simulated() -> (Vec<Vec<f64>>, Vec<f64>, Vec<String>) {
    let mut g = preset("dds").unwrap();
    g.stages
        .retain(|s| matches!(s, gearscope::gearbox::Stage::Planetary(_)));
    let mut cfg = SimulationConfig::new(g);
    cfg.rpm = 2400.0;
    cfg.torque_nm = 5.0;
    cfg.duration_s = 1.0;
    cfg.fs = FS;
    cfg.outputs = vec!["mesh".into()];
    cfg.sensor.window_exponent = 0.0;
    cfg.sensor.resonance_hz = F_R;
    cfg.sensor.resonance_damping = ZETA;
    let sim = simulate(&cfg, &mut |_| {}).unwrap();
    let names = &sim.truth.channels;
    let pick = |prefix: &str| -> (Vec<Vec<f64>>, Vec<String>) {
        names
            .iter()
            .zip(&sim.channels)
            .filter(|(n, _)| n.starts_with(prefix))
            .map(|(n, c)| (c.clone(), n.clone()))
            .unzip()
    };
    let (forces, mesh_names) = pick("mesh.");
    assert_eq!(sim.truth.units[names.len() - 2], "N");
    (forces, sim.channels[0].clone(), mesh_names)
}

/// The complex pole (rad/s, upper half plane) whose natural frequency is nearest `f_hz`.
fn nearest_pole_hz(poles: &[Complex<f64>], f_hz: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for p in poles.iter().filter(|p| p.im > 0.0) {
        let fn_hz = p.norm() / std::f64::consts::TAU;
        let d = (fn_hz - f_hz).abs();
        if d < best.0 {
            best = (d, fn_hz, -p.re / p.norm());
        }
    }
    (best.1, best.2)
}

#[test]
fn arx_from_simulated_mesh_forces_finds_the_sensor_path_resonance() {
    let (forces, y, names) = simulated();
    assert_eq!(
        names,
        [
            "mesh.sun1",
            "mesh.sun2",
            "mesh.sun3",
            "mesh.sun4",
            "mesh.ring1",
            "mesh.ring2",
            "mesh.ring3",
            "mesh.ring4"
        ]
    );
    assert_eq!(forces[0].len(), y.len());
    // In-phase, equally spaced planets: identical mesh forces per kind (symmetry).
    for group in [0..4, 4..8] {
        let first = &forces[group.start];
        let scale = first.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in group {
            let d = forces[k]
                .iter()
                .zip(first)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(d <= 1e-6 * scale, "{}: differs by {d:e} N", names[k]);
        }
    }
    // Mean ring-mesh force T_sun/(N r_bs) > 0: the channel is the contact force itself.
    assert!(forces[4].iter().sum::<f64>() / y.len() as f64 > 0.0);
    let sum = |r: std::ops::Range<usize>| -> Vec<f64> {
        (0..y.len())
            .map(|t| r.clone().map(|k| forces[k][t]).sum())
            .collect()
    };
    let (sun, ring) = (sum(0..4), sum(4..8));
    let u: Vec<&[f64]> = vec![&sun, &ring];
    let mut p = ArxParams::uniform(4, 4, 0, 2);
    p.detrend = Detrend::Constant;
    let model = fit(&p, &u, &y).unwrap();
    let pred = model.predict(&u, &y).unwrap();
    let yy = model.preprocessed_output(&y).unwrap();
    let fit_pct = fit_percent(&yy[yy.len() - pred.len()..], &pred).unwrap();
    assert!(fit_pct > 98.0, "one-step fit {fit_pct} %");

    let tf = model.path(1, FS).unwrap(); // Σ F_rn → housing_accel
    let c = d2c(&tf, None).unwrap();
    let (f_pole, zeta) = nearest_pole_hz(&c.poles().unwrap(), F_R);
    let grid: Vec<f64> = (0..=2000).map(|k| 2000.0 + k as f64).collect();
    let h = freqs(&c, &grid).unwrap();
    let k_peak = (0..grid.len())
        .max_by(|&a, &b| h.values[a].norm().total_cmp(&h.values[b].norm()))
        .unwrap();
    let f_peak = grid[k_peak];
    let (f_pw, zeta_pw) = nearest_pole_hz(&d2c(&tf, Some(F_R)).unwrap().poles().unwrap(), F_R);
    let warped = FS / PI * (PI * F_R / FS).tan();
    println!(
        "fit {fit_pct:.4} %; Σ ring path: pole {f_pole:.2} Hz (ζ {zeta:.5}), |H| peak \
         {f_peak:.0} Hz; prewarped at f_r: pole {f_pw:.3} Hz (ζ {zeta_pw:.5}); theory f′ = \
         {warped:.2} Hz"
    );
    // Acceptance: the configured resonance within 2 %, from the pole and from the peak.
    assert!((f_pole / F_R - 1.0).abs() < 0.02, "pole at {f_pole} Hz");
    assert!((f_peak / F_R - 1.0).abs() < 0.02, "|H| peak at {f_peak} Hz");
    // Tighter, from theory: the warped pole, the damping, and the exact prewarped inverse.
    assert!(
        (f_pole / warped - 1.0).abs() < 1e-3,
        "pole {f_pole} vs f′ {warped}"
    );
    assert!((zeta / ZETA - 1.0).abs() < 0.02, "ζ = {zeta}");
    assert!((f_pw / F_R - 1.0).abs() < 1e-3, "prewarped pole {f_pw}");
    assert!(
        (zeta_pw / ZETA - 1.0).abs() < 0.02,
        "prewarped ζ = {zeta_pw}"
    );
}
