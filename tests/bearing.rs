//! Bearing-stiffness oracles D2–D4 (`shared/reference/oracles.md`), scipy references
//! (`tools/gen_bearing_fixtures.py` → `fixtures/bearing/`) and physical sanity checks.

mod util;

use gearscope::gearbox::{preset, Gearbox};
use gearscope::sim::bearing::hertz::{ellipticity_hamrock_brewe, series_stiffness};
use gearscope::sim::bearing::*;
use gearscope::sim::stiffness::Material;
use std::collections::HashMap;
use std::f64::consts::PI;

/// Rows of a fixture CSV keyed by the first column.
fn fixture_rows(name: &str) -> HashMap<String, HashMap<String, f64>> {
    let text = std::fs::read_to_string(util::fixture(name)).expect("fixture");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let row = header[1..]
                .iter()
                .zip(&f[1..])
                .map(|(h, v)| (h.to_string(), v.parse::<f64>().unwrap()))
                .collect();
            (f[0].to_string(), row)
        })
        .collect()
}

fn xiao() -> BallBearing {
    BallBearing::from_spec(&preset("xiao2020").unwrap().bearings[0]).unwrap()
}

fn d3_bearing() -> BallBearing {
    let mut b = BallBearing::new(9, 0.0111, 0.0435, 0.0).unwrap();
    b.outer_groove_curvature = 0.53;
    b.material = Material {
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
    };
    b
}

#[test]
fn d3_contact_constant_matches_iso_16281_example() {
    // [H] c_p = 3.214e5 N/mm^1.5 = 1.016e10 N/m^1.5: regression tolerance 1 %.
    let k = d3_bearing().contact_stiffness().unwrap();
    println!(
        "D3: K_n = {k:.5e} N/m^1.5 = {:.5e} N/mm^1.5",
        k / 1e3f64.powf(1.5)
    );
    assert!((k / 1e3f64.powf(1.5) / 3.214e5 - 1.0).abs() < 0.01, "{k}");
}

#[test]
fn d3_iso_16281_form_is_the_same_formula() {
    // c_p = 1.48·E′·[Σ_{i,e} 𝒦 (Σρ/(κ²ℰ))^{1/3}]^{−1.5} (ISO/TS 16281 as in oracle D3),
    // evaluated here from the contacts' ellipticities: must equal the series K_n.
    let b = d3_bearing();
    let e = b.effective_modulus_pa();
    let sum: f64 = [b.inner_contact().unwrap(), b.outer_contact().unwrap()]
        .iter()
        .map(|c| {
            let el = c.ellipticity;
            el.ellipk * (c.sum_rho / (el.kappa * el.kappa * el.ellipe)).cbrt()
        })
        .sum();
    let iso = PI * (2.0f64 / 9.0).sqrt() * e * sum.powf(-1.5);
    let k = b.contact_stiffness().unwrap();
    assert!((iso / k - 1.0).abs() < 1e-12);
}

#[test]
fn hertz_matches_scipy_exact_solve() {
    let rows = fixture_rows("bearing/hertz.csv");
    // (case, D mm, d_m mm, α deg, f_i, f_o, E Pa, ν)
    type Case = (&'static str, f64, f64, f64, f64, f64, f64, f64);
    let spec: [Case; 4] = [
        ("d3_oracle", 11.1, 43.5, 0.0, 0.52, 0.53, 206e9, 0.3),
        ("xiao2020_052", 12.0, 60.0, 0.0, 0.52, 0.52, 2.068e11, 0.3),
        (
            "xiao2020_0515_0525",
            12.0,
            60.0,
            0.0,
            0.515,
            0.525,
            2.068e11,
            0.3,
        ),
        ("angular_25deg", 7.94, 39.04, 25.0, 0.51, 0.54, 2.0e11, 0.29),
    ];
    for (name, d, dm, a, fi, fo, e, nu) in spec {
        let mut b = BallBearing::new(9, d * 1e-3, dm * 1e-3, a.to_radians()).unwrap();
        b.inner_groove_curvature = fi;
        b.outer_groove_curvature = fo;
        b.material = Material {
            youngs_modulus_pa: e,
            poisson_ratio: nu,
        };
        let r = &rows[name];
        let (ci, co) = (b.inner_contact().unwrap(), b.outer_contact().unwrap());
        for (got, key) in [
            (ci.ellipticity.kappa, "kappa_i"),
            (ci.ellipticity.ellipk, "ellipk_i"),
            (ci.ellipticity.ellipe, "ellipe_i"),
            (ci.k, "k_i"),
            (co.ellipticity.kappa, "kappa_o"),
            (co.ellipticity.ellipk, "ellipk_o"),
            (co.ellipticity.ellipe, "ellipe_o"),
            (co.k, "k_o"),
            (b.contact_stiffness().unwrap(), "k_n"),
        ] {
            assert!(
                (got / r[key] - 1.0).abs() < 1e-10,
                "{name} {key}: {got} vs scipy {}",
                r[key]
            );
        }
        // Hamrock–Brewe cross-check of the exact ellipticity: a few per cent, 4 % at the very
        // conformal f_i = 0.51 (R_y/R_x ≈ 62)
        for c in [ci, co] {
            let hb = ellipticity_hamrock_brewe(1.0 / c.inv_r_x, 1.0 / c.inv_r_y).unwrap();
            let rel = hb.kappa / c.ellipticity.kappa - 1.0;
            assert!(rel.abs() < 0.05, "{name}: Hamrock–Brewe κ off by {rel}");
        }
    }
}

#[test]
fn d4_stribeck_max_ball_load() {
    // zero clearance, one ball on the load line: Q_max·Z/F_r, tolerance 1e-3 (oracle D4)
    for (z, want) in [(9, 4.3852), (12, 4.3645), (20, 4.3692), (100, 4.3701)] {
        let dm = 0.060;
        let d = (PI * dm / z as f64 * 0.6).min(0.012);
        let b = BallBearing::new(z, d, dm, 0.0).unwrap();
        let dist = load_distribution(&b, &LoadCase::radial(5000.0), 0.0).unwrap();
        let got = dist.q_max() * z as f64 / 5000.0;
        println!("D4: Z = {z}: Q_max·Z/F_r = {got:.5}");
        assert!((got - want).abs() < 1e-3, "Z = {z}: {got} vs {want}");
        assert!(dist.displacement_m[1].abs() < 1e-15, "symmetric: y = 0");
        // K_r = 1.5 F_r/δ_r for the power law
        let kr = dist.radial_stiffness();
        assert!((kr / dist.power_law_stiffness() - 1.0).abs() < 1e-9);
    }
}

#[test]
fn load_distribution_matches_scipy_brentq() {
    let rows = fixture_rows("bearing/load.csv");
    for (name, r) in rows {
        let mut b = xiao();
        b.radial_clearance_m = r["clearance_m"];
        let load = LoadCase::radial(r["radial_load_n"])
            .with_speed(r["shaft_hz"])
            .with_gravity(r["gravity_m_s2"], 0.0);
        let d = load_distribution(&b, &load, 0.0).unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(
            rel(d.displacement_m[0], r["delta_r_m"]) < 1e-9,
            "{name}: δ_r"
        );
        assert!(rel(d.q_max(), r["q_max_n"]) < 1e-9, "{name}: Q_max");
        // scipy: central difference with step 1e-6·δ_r
        assert!(
            rel(d.radial_stiffness(), r["k_r_n_per_m"]) < 1e-6,
            "{name}: k_r {} vs {}",
            d.radial_stiffness(),
            r["k_r_n_per_m"]
        );
    }
}

#[test]
fn analytic_stiffness_matrix_equals_central_difference_of_the_force() {
    // k = ∂F/∂(x, y) at the equilibrium, by a naive central difference of the force sum
    let mut b = xiao();
    b.radial_clearance_m = 10e-6;
    let load = LoadCase::radial(1500.0)
        .with_speed(3000.0 / 60.0)
        .with_gravity(9.81, 0.4);
    let d = load_distribution(&b, &load, 0.17).unwrap();
    let (ki, ko) = (b.inner_contact().unwrap().k, b.outer_contact().unwrap().k);
    // force on the ring for displacement (x, y): the per-ball relation solved by bisection
    let force = |x: f64, y: f64| -> [f64; 2] {
        let mut f = [0.0; 2];
        for (&t, &fb) in d.ball_angles_rad.iter().zip(&d.body_force_n) {
            let u = x * t.cos() + y * t.sin() - 5e-6;
            let q = if u
                <= (fb.max(0.0) / ko).powf(2.0 / 3.0) + ((-fb).max(0.0) / ki).powf(2.0 / 3.0)
            {
                (-fb).max(0.0)
            } else {
                let (mut lo, mut hi) = ((-fb).max(0.0), 1e7);
                for _ in 0..300 {
                    let m = 0.5 * (lo + hi);
                    if (m / ki).powf(2.0 / 3.0) + ((m + fb) / ko).powf(2.0 / 3.0) < u {
                        lo = m
                    } else {
                        hi = m
                    }
                }
                0.5 * (lo + hi)
            };
            f[0] += q * t.cos();
            f[1] += q * t.sin();
        }
        f
    };
    let [x, y] = d.displacement_m;
    let f0 = force(x, y);
    assert!(
        (f0[0] - 1500.0).abs() < 1e-6 && f0[1].abs() < 1e-6,
        "{f0:?}"
    );
    let h = 1e-4 * x;
    let (fxp, fxm) = (force(x + h, y), force(x - h, y));
    let (fyp, fym) = (force(x, y + h), force(x, y - h));
    let k = d.stiffness_n_per_m;
    let num = [
        [(fxp[0] - fxm[0]) / (2.0 * h), (fyp[0] - fym[0]) / (2.0 * h)],
        [(fxp[1] - fxm[1]) / (2.0 * h), (fyp[1] - fym[1]) / (2.0 * h)],
    ];
    for i in 0..2 {
        for j in 0..2 {
            assert!(
                (k[i][j] - num[i][j]).abs() < 1e-5 * k[0][0],
                "K[{i}][{j}] = {} vs {}",
                k[i][j],
                num[i][j]
            );
        }
    }
    assert!(
        d.displacement_m[1].abs() > 0.0,
        "asymmetric case has a y shift"
    );
}

#[test]
fn d2_one_cage_revolution_has_z_identical_periods_symmetric_about_the_load_line() {
    let mut b = xiao();
    b.radial_clearance_m = 15e-6;
    let load = LoadCase::radial(2000.0)
        .with_speed(1000.0 / 60.0)
        .with_gravity(9.81, 0.0);
    let z = b.balls;
    let n = 720; // samples per cage revolution (80 per ball pass)
    let trace: Vec<f64> = (0..n)
        .map(|i| {
            load_distribution(&b, &load, 2.0 * PI * i as f64 / n as f64)
                .unwrap()
                .radial_stiffness()
        })
        .collect();
    let per = n / z;
    let mean = trace.iter().sum::<f64>() / n as f64;
    for i in 0..n {
        assert!(
            (trace[i] - trace[(i + per) % n]).abs() < 1e-9 * mean,
            "periodic in 2π/Z at sample {i}"
        );
        // symmetric about the load line: k(θ) = k(−θ)
        assert!(
            (trace[i] - trace[(n - i) % n]).abs() < 1e-9 * mean,
            "symmetric at sample {i}"
        );
    }
    let (mn, mx) = trace
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &k| (a.min(k), b.max(k)));
    assert!((mx - mn) / mean > 1e-3, "it does vary");
    // exactly Z periods: the spectrum of the trace over one revolution has its first
    // non-zero line at harmonic Z (cycles per revolution)
    // (fs = n samples per revolution: bin k = k cycles per revolution; boxcar, no leakage)
    use gearscope::spectral::{amplitude_spectrum, AmplitudeScaling, Window};
    let spec = amplitude_spectrum(
        &trace,
        n as f64,
        Window::Rectangular,
        AmplitudeScaling::Peak,
    )
    .unwrap();
    let a = &spec.values;
    let peak = (1..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap();
    assert_eq!(spec.frequencies[peak].round() as usize, z);
    for (k, &v) in a.iter().enumerate().skip(1) {
        if k % z != 0 {
            assert!(
                v < 1e-9 * a[z],
                "line {k} cycles/rev is not a multiple of Z"
            );
        }
    }
}

#[test]
fn table_interpolation_and_timing_follow_the_cage() {
    let b = xiao();
    let s = bearing_stiffness(&b, &LoadCase::radial(2000.0), 90).unwrap();
    let shaft_hz = 1000.0 / 60.0;
    // f_vc = BPFO of oracle D1
    let bpfo = preset("xiao2020").unwrap().bearings[0]
        .frequencies(shaft_hz)
        .bpfo;
    assert!((s.variation_hz(shaft_hz) / bpfo - 1.0).abs() < 1e-12);
    // table nodes are exact solutions; between nodes linear interpolation stays close
    for &theta in &[0.0, 0.05, 0.2, 0.6] {
        let exact = load_distribution(&b, &s.load, theta)
            .unwrap()
            .radial_stiffness();
        assert!(
            (s.k_at_cage_angle(theta) / exact - 1.0).abs() < 1e-5,
            "θ = {theta}"
        );
        assert!((s.k_at_cage_angle(theta + 3.0 * 2.0 * PI) / exact - 1.0).abs() < 1e-5);
    }
    let t = 0.0137;
    let theta = 2.0 * PI * bpfo / 9.0 * t;
    assert!((s.k_at_time(t, shaft_hz) - s.k_at_cage_angle(theta)).abs() < 1e-9 * s.mean);
    let m = s.matrix_at_cage_angle(0.1);
    assert!(m[0][0] > 0.0 && m[1][1] > 0.0 && m[0][0] * m[1][1] > m[0][1] * m[0][1]);
    assert!(bearing_stiffness(&b, &s.load, 1).is_err());
}

#[test]
fn stiffness_rises_as_the_cube_root_of_load_for_zero_clearance() {
    let b = xiao();
    let k = |f: f64| {
        load_distribution(&b, &LoadCase::radial(f), 0.0)
            .unwrap()
            .radial_stiffness()
    };
    for f in [10.0, 300.0, 2000.0] {
        assert!(
            (k(8.0 * f) / k(f) - 2.0).abs() < 1e-9,
            "8× load → 2× stiffness"
        );
    }
    // with clearance it still rises, faster than F^{1/3} (the load zone grows)
    let mut c = xiao();
    c.radial_clearance_m = 20e-6;
    let kc = |f: f64| {
        load_distribution(&c, &LoadCase::radial(f), 0.0)
            .unwrap()
            .radial_stiffness()
    };
    assert!(kc(1600.0) / kc(200.0) > 2.0);
}

#[test]
fn centrifugal_force_loads_the_outer_race_and_raises_k_r_at_fixed_load() {
    let b = xiao();
    let m = b.ball_mass_kg();
    let fr = 200.0;
    let fast = 20000.0 / 60.0;
    let d0 = load_distribution(&b, &LoadCase::radial(fr), 0.0).unwrap();
    let d1 = load_distribution(&b, &LoadCase::radial(fr).with_speed(fast), 0.0).unwrap();
    // eq. 7 with g = 0: Q_o − Q_i = m R_p ω_c² for every ball touching both races
    let wc = 2.0 * PI * b.cage_hz(fast);
    let fc = m * 0.030 * wc * wc;
    for j in 0..9 {
        if d1.ball_stiffness_n_per_m[j] > 0.0 {
            assert!((d1.outer_load_n[j] - d1.inner_load_n[j] - fc).abs() < 1e-9 * fr);
        } else {
            // unloaded balls are held on the outer race by F_c alone
            assert_eq!(d1.inner_load_n[j], 0.0);
            assert!((d1.outer_load_n[j] - fc).abs() < 1e-12);
        }
    }
    // the sign (module docs of `load`): the load zone narrows, Q_max rises, and k_r rises
    assert!(d1.loaded_balls() <= d0.loaded_balls());
    assert!(d1.q_max() > d0.q_max());
    assert!(d1.radial_stiffness() > d0.radial_stiffness());
    println!(
        "200 N: k_r static {:.4e}, at 20000 r/min {:.4e} N/m (F_c = {fc:.2} N)",
        d0.radial_stiffness(),
        d1.radial_stiffness()
    );
    // ball weight: with gravity along the load line balls at the bottom carry more, and
    // the upper balls rest on the inner ring: Q_o − Q_i = m g cos θ_j (eq. 7, α = 0)
    let g = load_distribution(&b, &LoadCase::radial(fr).with_gravity(9.81, 0.0), 0.0).unwrap();
    for j in 0..9 {
        let fb = m * 9.81 * g.ball_angles_rad[j].cos();
        assert!((g.body_force_n[j] - fb).abs() < 1e-15);
        if g.ball_stiffness_n_per_m[j] > 0.0 {
            assert!((g.outer_load_n[j] - g.inner_load_n[j] - fb).abs() < 1e-9 * fr);
        }
    }
}

#[test]
fn series_constant_is_what_equal_loads_see() {
    // δ_i + δ_o = (Q/K_n)^{2/3} for the same load through both contacts
    let b = xiao();
    let (ki, ko) = (b.inner_contact().unwrap().k, b.outer_contact().unwrap().k);
    let q = 700.0;
    let d = (q / ki).powf(2.0 / 3.0) + (q / ko).powf(2.0 / 3.0);
    assert!((series_stiffness(ki, ko) * d.powf(1.5) / q - 1.0).abs() < 1e-12);
}

#[test]
fn xiao2020_bearing_versus_the_papers_fig_3() {
    let b = xiao();
    let shaft_hz = 1000.0 / 60.0;
    println!(
        "xiao2020 bearing: K_i {:.4e}, K_o {:.4e}, K_n {:.4e} N/m^1.5, ball mass {:.3} g",
        b.inner_contact().unwrap().k,
        b.outer_contact().unwrap().k,
        b.contact_stiffness().unwrap(),
        b.ball_mass_kg() * 1e3
    );
    let sun_weight = 0.8 * 9.81;
    for (label, f) in [("sun weight 0.8 kg", sun_weight), ("2 kN", 2000.0)] {
        let load = LoadCase::radial(f)
            .with_speed(shaft_hz)
            .with_gravity(9.81, 0.0);
        let s = bearing_stiffness(&b, &load, 80).unwrap();
        println!(
            "{label} ({f:.2} N) at 1000 r/min: k_r {:.4e} .. {:.4e} N/m (mean {:.4e}, ±{:.2} %)",
            s.min,
            s.max,
            s.mean,
            50.0 * s.relative_variation()
        );
        assert!(s.min > 0.0 && s.max > s.min);
    }
    // the load that gives the paper's mean 3.47e8 N/m at zero clearance (k ∝ F^{1/3})
    let s2 = bearing_stiffness(&b, &LoadCase::radial(2000.0), 80).unwrap();
    let f_paper = 2000.0 * (3.47e8 / s2.mean).powi(3);
    let s = bearing_stiffness(&b, &LoadCase::radial(f_paper), 80).unwrap();
    println!(
        "paper mean needs F_r = {:.0} N at zero clearance: {:.4e} .. {:.4e} N/m (±{:.2} %)",
        f_paper,
        s.min,
        s.max,
        50.0 * s.relative_variation()
    );
    assert!((s.mean / 3.47e8 - 1.0).abs() < 1e-3);
    assert!(f_paper > 1e4, "not reproducible with a plausible load");
    // the paper's ripple (3.43–3.51: ±1.15 %) exceeds the zero-clearance ripple
    assert!(50.0 * s.relative_variation() < 1.15);
    // Mean and ripple together need a clearance. At the symmetric cage angles (0 and π/Z,
    // y = 0) a plain numpy/brentq loop (1-D, no body forces; run once by hand) gives, for
    // F_r = 24 096 N and P_d = 150 µm, k_r = 3.49872e8 and 3.47716e8 N/m.
    let mut c = xiao();
    c.radial_clearance_m = 150e-6;
    for (theta, want) in [(0.0, 3.49872e8), (PI / 9.0, 3.47716e8)] {
        let k = load_distribution(&c, &LoadCase::radial(24096.0), theta)
            .unwrap()
            .radial_stiffness();
        assert!((k / want - 1.0).abs() < 1e-5, "θ = {theta}: {k}");
    }
    // With the full (x, y) equilibrium between those angles, P_d = 160 µm and
    // F_r = 24.2 kN reproduce both the mean and the 2.3 % ripple of Fig. 3.
    c.radial_clearance_m = 160e-6;
    let s = bearing_stiffness(&c, &LoadCase::radial(24214.0), 80).unwrap();
    println!(
        "F_r = 24214 N, P_d = 160 µm: {:.4e} .. {:.4e} N/m (mean {:.4e}, p-p {:.2} %)",
        s.min,
        s.max,
        s.mean,
        100.0 * s.relative_variation()
    );
    assert!((s.mean / 3.47e8 - 1.0).abs() < 2e-3);
    assert!((100.0 * s.relative_variation() - 2.3).abs() < 0.1);
}

#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let b = xiao();
    let cases: [(LoadCase, &str); 4] = [
        (LoadCase::radial(0.0), "radial_load_n"),
        (LoadCase::radial(f64::NAN), "radial_load_n"),
        (LoadCase::radial(1.0).with_speed(f64::INFINITY), "shaft_hz"),
        (
            LoadCase::radial(1.0).with_gravity(-9.81, 0.0),
            "gravity_m_s2",
        ),
    ];
    for (l, key) in cases {
        let e = load_distribution(&b, &l, 0.0).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
    assert!(load_distribution(&b, &LoadCase::radial(1.0), f64::NAN)
        .unwrap_err()
        .to_string()
        .contains("cage_angle"));
    let mut bad = b.clone();
    bad.inner_groove_curvature = 0.5;
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("inner_groove"));
    let mut bad = b.clone();
    bad.balls = 2;
    assert!(bad.contact_stiffness().is_ok()); // geometry alone is fine …
    assert!(load_distribution(&bad, &LoadCase::radial(1.0), 0.0)
        .unwrap_err()
        .to_string()
        .contains("balls")); // … the load model validates
    assert!(BallBearing::from_gearbox(&preset("dds").unwrap(), 5).is_err());
}

#[test]
fn description_hertz_keys_parse_validate_and_round_trip() {
    let base = "name = \"b\"\n[[bearing]]\nshaft = 0\nballs = 9\nball_diameter_mm = 12\npitch_diameter_mm = 60\n";
    let g = Gearbox::from_toml_str(
        &format!("{base}inner_groove_curvature = 0.515\nouter_groove_curvature = 0.525\nradial_clearance_mm = 0.02\nyoungs_modulus_pa = 2.1e11\npoisson_ratio = 0.29\nball_density_kg_m3 = 7800\n"),
        "t",
    )
    .unwrap();
    let b = BallBearing::from_gearbox(&g, 0).unwrap();
    assert_eq!(b.inner_groove_curvature, 0.515);
    assert_eq!(b.outer_groove_curvature, 0.525);
    assert!((b.radial_clearance_m - 2e-5).abs() < 1e-15);
    assert_eq!(b.material.youngs_modulus_pa, 2.1e11);
    assert_eq!(b.material.poisson_ratio, 0.29);
    assert_eq!(b.ball_density_kg_m3, 7800.0);
    let back = Gearbox::from_toml_str(&g.to_toml().unwrap(), "rt").unwrap();
    assert_eq!(back, g);
    for (extra, key) in [
        ("inner_groove_curvature = 0.4\n", "inner_groove_curvature"),
        ("outer_groove_curvature = 1.2\n", "outer_groove_curvature"),
        ("radial_clearance_mm = -0.01\n", "radial_clearance_mm"),
        ("poisson_ratio = 0.5\n", "poisson_ratio"),
        ("ball_density_kg_m3 = 0\n", "ball_density_kg_m3"),
        ("youngs_modulus_pa = -1\n", "youngs_modulus_pa"),
    ] {
        let e = Gearbox::from_toml_str(&format!("{base}{extra}"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{e}");
    }
    // deny_unknown_fields still holds
    assert!(Gearbox::from_toml_str(&format!("{base}groove_curvature = 0.52\n"), "t").is_err());
}

#[test]
fn cli_bearing_stiffness_reports_bpfo_and_writes_the_table() {
    let dir = std::env::temp_dir().join(format!("gearscope-bearing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("k.csv");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "--format",
            "json",
            "bearing-stiffness",
            "--gearbox",
            "xiao2020",
        ])
        .args([
            "--load",
            "2000",
            "--rpm",
            "1000",
            "--samples",
            "40",
            "--out",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // BPFO of oracle D1 for 9 × 12 mm on 60 mm at 1000/60 Hz: 9/2·(1 − 0.2)·16.667 = 60 Hz
    assert!((v["variation_hz"].as_f64().unwrap() - 60.0).abs() < 1e-9);
    let kmean = v["k_mean_n_per_m"].as_f64().unwrap();
    assert!(kmean > 1.5e8 && kmean < 1.6e8, "{kmean}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 41);
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["bearing-stiffness", "--gearbox", "xiao2020", "--load", "0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("radial_load_n"));
    std::fs::remove_dir_all(&dir).ok();
}
