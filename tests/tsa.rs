//! Time-synchronous average, gear signals and planetary separation against outside truth:
//! the statistics of averaging (1/√R), kinematics (Willis), and hand-built Fourier series.

use std::f64::consts::PI;

use gearscope::indicators::fm4;
use gearscope::order::AngleSignal;
use gearscope::random::Rng;
use gearscope::tsa::{
    gear_signals, separate_planetary, time_synchronous_average, time_synchronous_average_weighted,
    GearSignalParams, PlanetWindow, PlanetaryLayout, RevolutionWeights, SeparationParams,
};
use gearscope::{Error, Unit};

/// A band-limited period in target angle φ (revolutions): orders 1, 5, 13, 20.
fn period(phi: f64) -> f64 {
    (2.0 * PI * phi).cos()
        + 0.7 * (2.0 * PI * 5.0 * phi + 0.3).sin()
        + 0.4 * (2.0 * PI * 13.0 * phi + 1.1).cos()
        + 0.25 * (2.0 * PI * 20.0 * phi - 0.4).sin()
}

fn angle_signal(
    spr: usize,
    revs_tach: f64,
    start: f64,
    mut f: impl FnMut(f64) -> f64,
) -> AngleSignal {
    let n = (revs_tach * spr as f64) as usize + 1;
    AngleSignal {
        samples: (0..n).map(|i| f(start + i as f64 / spr as f64)).collect(),
        samples_per_rev: spr,
        start_rev: start,
        unit: Unit::G,
    }
}

/// log-log least-squares slope.
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let lx: Vec<f64> = xs.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = ys.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Runs the convergence experiment with revolutions weighted by `weights`; returns (R,
/// measured error RMS, mean reported noise_rms).
fn convergence(
    ratio: f64,
    spr_in: usize,
    m_out: usize,
    sigma: f64,
    weights: RevolutionWeights,
) -> Vec<(f64, f64, f64)> {
    let seeds = 4;
    [4usize, 16, 64, 256, 1024]
        .iter()
        .map(|&r| {
            let (mut e2, mut reported) = (0.0, 0.0);
            for seed in 0..seeds {
                let mut rng = Rng::new(1000 * r as u64 + seed);
                // start at a fractional tach angle; R target revs = R/ratio tach revs (+ margin).
                // 47/128 tach revs: on an input sample, so at ratio 1 the target grid falls on
                // input samples and the average is a plain mean of iid noise.
                let start = 47.0 / 128.0;
                // whole target revolutions start at ⌈ratio·start⌉; end half-way through the next.
                let first = (ratio * start).ceil();
                let span = (first + r as f64 + 0.5) / ratio - start;
                let x = angle_signal(spr_in, span, start, |th| {
                    period(ratio * th) + sigma * rng.normal()
                });
                let t = time_synchronous_average_weighted(&x, ratio, m_out, weights).unwrap();
                assert_eq!((t.revolutions, t.weights), (r, weights));
                if weights == RevolutionWeights::Uniform {
                    // Equal weights are the textbook TSA, bit for bit.
                    assert_eq!(t, time_synchronous_average(&x, ratio, m_out).unwrap());
                }
                let first = t.first_rev as f64;
                assert!(first >= ratio * start - 1e-9 && first < ratio * start + 1.0);
                e2 += t
                    .average
                    .iter()
                    .enumerate()
                    .map(|(j, a)| (a - period(j as f64 / m_out as f64)).powi(2))
                    .sum::<f64>()
                    / m_out as f64;
                reported += t.noise_rms.unwrap();
            }
            (
                r as f64,
                (e2 / seeds as f64).sqrt(),
                reported / seeds as f64,
            )
        })
        .collect()
}

#[test]
fn tsa_noise_falls_as_one_over_sqrt_revolutions() {
    // Tolerance on the slope: each error RMS is estimated from 4 seeds × 128 angles, so its
    // relative std is ≈ √(2/512)/2 ≈ 3 %; over a log-range of ln 256 that gives a slope std of
    // ≈ 0.01. We allow ±0.05.
    for (ratio, spr_in, m_out) in [(1.0, 128, 128), (0.6, 100, 128), (2.5, 512, 128)] {
        let sigma = 1.0;
        let rows = convergence(ratio, spr_in, m_out, sigma, RevolutionWeights::Uniform);
        let rs: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let es: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let s = slope(&rs, &es);
        println!("ratio {ratio}: slope {s:.4}; rows (R, err, noise_rms) = {rows:.4?}");
        assert!((s + 0.5).abs() < 0.05, "ratio {ratio}: slope {s}");
        for (r, e, reported) in &rows {
            // reported noise (from the scatter) agrees with the measured error: 15 % (R ≥ 16).
            if *r >= 16.0 {
                assert!(
                    (reported / e - 1.0).abs() < 0.15,
                    "R {r}: {reported} vs {e}"
                );
            }
            if ratio == 1.0 {
                // On-sample averaging of iid noise: error RMS = σ/√R (±10 %, 512 values).
                assert!((e * r.sqrt() / sigma - 1.0).abs() < 0.1, "R {r}: {e}");
            }
        }
    }
}

/// Hann-weighted revolutions: the period passes unchanged, and iid noise is left at
/// σ·√(Σw²)/Σw (the variance of a weighted mean; ≈ √1.5 × σ/√R), which `noise_rms` reports.
#[test]
fn hann_weights_leave_noise_at_the_weighted_mean_level_and_keep_the_period() {
    let sigma = 1.0;
    // On input samples (ratio 1): the average is a weighted mean of iid noise, exactly.
    for (r, e, reported) in convergence(1.0, 128, 128, sigma, RevolutionWeights::Hann) {
        let r = r as usize;
        // The weighted mean's noise gain, summed here from the weights' definition.
        let ws: Vec<f64> = (0..r)
            .map(|k| (PI * (k as f64 + 0.5) / r as f64).sin().powi(2))
            .collect();
        let gain = ws.iter().map(|v| v * v).sum::<f64>().sqrt() / ws.iter().sum::<f64>();
        assert!((RevolutionWeights::Hann.noise_gain(r) / gain - 1.0).abs() < 1e-12);
        // 4 seeds × 128 values: the RMS is known to ≈ 3 %; ±10 %.
        assert!(
            (e / (sigma * gain) - 1.0).abs() < 0.1,
            "R {r}: {e} vs {}",
            sigma * gain
        );
        if r >= 16 {
            assert!(
                (reported / e - 1.0).abs() < 0.15,
                "R {r}: {reported} vs {e}"
            );
        }
    }
}

/// A line 0.3 orders beside each mesh harmonic of a 30-tooth gear (a planet-pass sideband is
/// such a line for a planetary sun) leaks into a uniform TSA of 25 revolutions as a tone at a
/// non-integer order, which jumps at the revolution's seam: with the mesh harmonics and their
/// first sidebands removed, the difference signal is an impulse at angle 0 (FM4 ≫ 3) though
/// the gear is healthy. With Hann weights the leak is 61× smaller and the difference signal
/// is the noise: FM4 = 3 (a Gaussian's kurtosis; its sampling std at 1024 values is
/// √(24/1024) = 0.15, so ±0.6).
#[test]
fn hann_weights_remove_the_seam_impulse_of_a_non_synchronous_line() {
    let (spr, revs, z) = (1024usize, 25usize, 30u32);
    let mut rng = Rng::new(2026);
    let x = angle_signal(spr, revs as f64 + 0.2, 0.0, |phi| {
        let c = |q: f64, a: f64, ph: f64| a * (2.0 * PI * q * phi + ph).cos();
        c(30.0, 1.0, 0.0)
            + c(60.0, 0.5, 0.4)
            + c(30.3, 0.5, 1.0)
            + c(59.7, 0.5, -0.7)
            + 0.002 * rng.normal()
    });
    let gp = GearSignalParams::new(z);
    let diff = |w| {
        let t = time_synchronous_average_weighted(&x, 1.0, spr, w).unwrap();
        assert_eq!(t.revolutions, revs);
        gear_signals(&t.average, &gp).unwrap().difference
    };
    let d = diff(RevolutionWeights::Uniform);
    let peak = argmax_abs(&d);
    let seam_distance = circ_dist(peak as f64, 0.0, spr as f64) / spr as f64;
    let f_uniform = fm4(&d).unwrap();
    println!("uniform FM4 {f_uniform:.2} peak {peak}");
    assert!(f_uniform > 6.0, "uniform FM4 {f_uniform}");
    assert!(seam_distance < 0.05, "uniform peak at {peak}");
    let f_hann = fm4(&diff(RevolutionWeights::Hann)).unwrap();
    println!("Hann FM4 {f_hann:.3}");
    assert!((f_hann - 3.0).abs() < 0.6, "Hann FM4 {f_hann}");
}

#[test]
fn single_tooth_impulse_shows_at_its_angle_within_one_sample() {
    let z = 25u32;
    let m = 256;
    for (ratio, spr_in, phi_f) in [
        (1.0, 256, 0.37),
        (28.0 / 71.0, 512, 0.6131),
        (1.7, 512, 0.0849),
    ] {
        let width = 0.3 / m as f64; // target revs
        let mut rng = Rng::new(42);
        let x = angle_signal(spr_in, 200.0 / ratio + 1.0, 0.11, |th| {
            let phi = ratio * th;
            let d = phi - phi_f - (phi - phi_f).round(); // distance to the tooth, wrapped
            (2.0 * PI * z as f64 * phi).cos()
                + 3.0 * (-0.5 * (d / width).powi(2)).exp()
                + 0.3 * rng.normal()
        });
        let t = time_synchronous_average(&x, ratio, m).unwrap();
        let g = gear_signals(&t.average, &GearSignalParams::new(z)).unwrap();
        let jmax = (0..m)
            .max_by(|&a, &b| g.residual[a].abs().total_cmp(&g.residual[b].abs()))
            .unwrap();
        let want = phi_f * m as f64;
        let dist = (jmax as f64 - want)
            .abs()
            .min(m as f64 - (jmax as f64 - want).abs());
        println!("ratio {ratio}: peak at sample {jmax}, true {want:.2}, distance {dist:.2}");
        assert!(dist <= 1.0, "ratio {ratio}: {jmax} vs {want}");
    }
}

#[test]
fn tsa_rejects_bad_input_with_named_parameters() {
    let x = angle_signal(64, 10.0, 0.0, |th| th.sin());
    for (ratio, m, name) in [
        (0.0, 64, "ratio"),
        (f64::NAN, 64, "ratio"),
        (-1.0, 64, "ratio"),
        (1.0, 3, "samples_per_rev"),
    ] {
        match time_synchronous_average(&x, ratio, m) {
            Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        time_synchronous_average(&x, 0.05, 64),
        Err(Error::TooShort { .. })
    ));
    let mut bad = x.clone();
    bad.samples[5] = f64::NAN;
    assert!(matches!(
        time_synchronous_average(&bad, 1.0, 64),
        Err(Error::NonFinite { index: 5, .. })
    ));
    let mut zero = x.clone();
    zero.samples_per_rev = 0;
    assert!(time_synchronous_average(&zero, 1.0, 64).is_err());
    let empty = AngleSignal {
        samples: vec![],
        ..x
    };
    assert!(matches!(
        time_synchronous_average(&empty, 1.0, 64),
        Err(Error::TooShort { .. })
    ));
}

#[test]
fn gear_signals_match_a_hand_built_fourier_series() {
    // Build the TSA from known order amplitudes; the expected signals are sums over the known
    // order sets (no FFT in the oracle).
    let (m, z, k, s) = (200usize, 30u32, 2usize, 2usize);
    let mut rng = Rng::new(9);
    let amps: Vec<(f64, f64)> = (0..=m / 2 - 1)
        .map(|_| (rng.normal(), rng.uniform() * 2.0 * PI))
        .collect();
    let comp = |order: usize, j: usize| {
        let (a, ph) = amps[order];
        a * (2.0 * PI * order as f64 * j as f64 / m as f64 + ph).cos()
    };
    let is_mesh = |o: usize| o.is_multiple_of(z as usize) && o > 0;
    let is_shaft = |o: usize| (1..=k).contains(&o);
    // A sideband: within 1..=S orders of some mesh harmonic Z·l (l ≥ 1, Z·l ≤ M/2).
    let is_sb = |o: usize| {
        !is_mesh(o)
            && !is_shaft(o)
            && (1..=(m / 2) / z as usize).any(|l| {
                let d = o.abs_diff(z as usize * l);
                (1..=s).contains(&d)
            })
    };
    let tsa: Vec<f64> = (0..m)
        .map(|j| 0.5 + (1..m / 2).map(|o| comp(o, j)).sum::<f64>())
        .collect();
    let p = GearSignalParams {
        mesh_teeth: z,
        shaft_orders: k,
        sidebands: s,
    };
    let g = gear_signals(&tsa, &p).unwrap();
    assert!((g.mean - 0.5).abs() < 1e-12);
    for j in 0..m {
        let reg: f64 = (1..m / 2)
            .filter(|&o| is_mesh(o) || is_shaft(o))
            .map(|o| comp(o, j))
            .sum();
        let res: f64 = (1..m / 2)
            .filter(|&o| !is_mesh(o) && !is_shaft(o))
            .map(|o| comp(o, j))
            .sum();
        let dif: f64 = (1..m / 2)
            .filter(|&o| !is_mesh(o) && !is_shaft(o) && !is_sb(o))
            .map(|o| comp(o, j))
            .sum();
        assert!((g.regular[j] - reg).abs() < 1e-10, "regular {j}");
        assert!((g.residual[j] - res).abs() < 1e-10, "residual {j}");
        assert!((g.difference[j] - dif).abs() < 1e-10, "difference {j}");
    }
    // Mesh amplitudes at orders 30, 60, 90.
    assert_eq!(g.mesh_amplitudes.len(), 3);
    for (l, a) in g.mesh_amplitudes.iter().enumerate() {
        assert!((a - amps[30 * (l + 1)].0.abs()).abs() < 1e-10);
    }
    // Z at or above the Nyquist order is refused, naming the parameter.
    match gear_signals(&tsa, &GearSignalParams::new(100)) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "mesh_teeth"),
        other => panic!("{other:?}"),
    }
}

// ---- planetary separation on the McFadden–Smith fixed-sensor model (oracles.md B3/B4) ----

const ZS: u32 = 28;
const ZP: u32 = 20;
const ZR: u32 = 71;
const NP: usize = 3;
const SENSOR: f64 = 0.3; // radians

fn psi(n: usize) -> f64 {
    n as f64 / NP as f64 // revolutions
}

/// Transfer-path window of oracles.md B4: peaks when planet n passes the sensor.
fn path(theta_c: f64, n: usize) -> f64 {
    let d = theta_c + psi(n) - SENSOR / (2.0 * PI);
    (0.5 + 0.5 * (2.0 * PI * d).cos()).powi(2)
}

/// Fixed-sensor signal on the carrier angle θ_c: Σ_n path_n · [ring-mesh tone of planet n (a
/// function of its own carrier angle, B3) + impulses at the fault meetings] + noise.
fn planetary_signal(
    spr: usize,
    revs: f64,
    meetings: &[(usize, f64)],
    width: f64,
    seed: u64,
) -> AngleSignal {
    let n = (revs * spr as f64) as usize;
    let mut rng = Rng::new(seed);
    let mut x: Vec<f64> = (0..n)
        .map(|i| {
            let th = i as f64 / spr as f64;
            (0..NP)
                .map(|p| path(th, p) * (2.0 * PI * ZR as f64 * (th + psi(p))).cos())
                .sum::<f64>()
                + 0.3 * rng.normal()
        })
        .collect();
    for &(p, th_k) in meetings {
        let c = th_k * spr as f64;
        let lo = (c - 8.0 * width * spr as f64).floor().max(0.0) as usize;
        let hi = ((c + 8.0 * width * spr as f64).ceil() as usize).min(n - 1);
        for (i, v) in x.iter_mut().enumerate().take(hi + 1).skip(lo) {
            let th = i as f64 / spr as f64;
            *v += 2.0 * path(th, p) * (-0.5 * ((th - th_k) / width).powi(2)).exp();
        }
    }
    AngleSignal {
        samples: x,
        samples_per_rev: spr,
        start_rev: 0.0,
        unit: Unit::G,
    }
}

fn layout() -> PlanetaryLayout {
    PlanetaryLayout {
        sun_teeth: ZS,
        planet_teeth: ZP,
        ring_teeth: ZR,
        planet_angles: (0..NP).map(|n| 2.0 * PI * psi(n)).collect(),
        sensor_angle: SENSOR,
    }
}

fn circ_dist(a: f64, b: f64, m: f64) -> f64 {
    let d = (a - b).rem_euclid(m);
    d.min(m - d)
}

fn argmax_abs(v: &[f64]) -> usize {
    (0..v.len())
        .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
        .unwrap()
}

#[test]
fn planetary_separation_recovers_a_sun_tooth_fault() {
    let (spr, revs, m) = (2048usize, 200.0, 256usize);
    // Willis, ring held: sun absolute angle θ_s = (1 + Zr/Zs) θ_c. A sun tooth at sun-body
    // angle σ_f is at absolute angle σ_f + θ_s; planet n's centre at θ_c + ψ_n. They meet when
    // the two coincide mod 1.
    let sigma_f = 0.4137;
    let ws = 1.0 + ZR as f64 / ZS as f64;
    let mut meetings = vec![];
    for p in 0..NP {
        // σ_f + ws θ = θ + ψ_p + k  ⇒  θ = (ψ_p − σ_f + k)/(ws − 1)
        for k in -3..((revs * (ws - 1.0)) as i64 + 3) {
            let th = (psi(p) - sigma_f + k as f64) / (ws - 1.0);
            if th > 0.0 && th < revs {
                meetings.push((p, th));
            }
        }
    }
    let width = 0.3 / (m as f64 * (ws - 1.0)); // 0.3 sun samples, in carrier revs
    let x = planetary_signal(spr, revs, &meetings, width, 5);
    for window in [
        PlanetWindow::Hann,
        PlanetWindow::Rectangular,
        PlanetWindow::Tukey { alpha: 0.5 },
    ] {
        let params = SeparationParams {
            window,
            window_width: (window == PlanetWindow::Rectangular).then_some(2.0 * PI / NP as f64),
            sun_samples_per_rev: m,
            planet_samples_per_rev: m,
        };
        let s = separate_planetary(&x, &layout(), &params).unwrap();
        // Remove the sun mesh harmonics (order Zs of the sun average) and look for the peak.
        let g = gear_signals(&s.sun, &GearSignalParams::new(ZS)).unwrap();
        let j = argmax_abs(&g.residual);
        let dist = circ_dist(j as f64, sigma_f * m as f64, m as f64);
        println!(
            "{window:?}: sun peak at {j}, true {:.2}, distance {dist:.2}, min weight {:.1}",
            sigma_f * m as f64,
            s.sun_min_weight
        );
        assert!(dist <= 1.0, "{window:?}: {j}");
        // No planet average carries the sun fault as strongly (it is not periodic in planets).
        let peak_sun = g.residual[j].abs();
        for (n, pl) in s.planets.iter().enumerate() {
            let gp = gear_signals(pl, &GearSignalParams::new(ZP)).unwrap();
            let pk = gp.residual[argmax_abs(&gp.residual)].abs();
            assert!(pk < 0.5 * peak_sun, "planet {n}: {pk} vs sun {peak_sun}");
        }
    }
}

#[test]
fn planetary_separation_recovers_a_planet_tooth_fault_on_the_right_planet() {
    let (spr, revs, m) = (2048usize, 200.0, 256usize);
    // Ring held: planet spins −Zr/Zp revolutions per carrier revolution relative to the
    // carrier. A planet tooth at planet-body angle π_f faces the ring (body angle measured so
    // that 0 faces the ring at θ_c = 0) when π_f − (Zr/Zp) θ_c ≡ 0.
    let (faulty, pi_f) = (1usize, 0.7211);
    let h = ZR as f64 / ZP as f64;
    let meetings: Vec<(usize, f64)> = (0..((revs * h) as i64 + 2))
        .map(|k| (faulty, (pi_f + k as f64) / h))
        .filter(|&(_, th)| th > 0.0 && th < revs)
        .collect();
    let width = 0.3 / (m as f64 * h);
    let x = planetary_signal(spr, revs, &meetings, width, 6);
    let params = SeparationParams {
        sun_samples_per_rev: m,
        planet_samples_per_rev: m,
        ..Default::default()
    };
    let s = separate_planetary(&x, &layout(), &params).unwrap();
    let peaks: Vec<(usize, f64)> = s
        .planets
        .iter()
        .map(|pl| {
            let g = gear_signals(pl, &GearSignalParams::new(ZP)).unwrap();
            let j = argmax_abs(&g.residual);
            (j, g.residual[j].abs())
        })
        .collect();
    println!(
        "planet peaks (sample, |residual|): {peaks:?}, true {:.2}",
        pi_f * m as f64
    );
    assert!(circ_dist(peaks[faulty].0 as f64, pi_f * m as f64, m as f64) <= 1.0);
    for (n, (_, a)) in peaks.iter().enumerate() {
        if n != faulty {
            assert!(*a < 0.5 * peaks[faulty].1, "planet {n}");
        }
    }
}

#[test]
fn planetary_separation_validates_its_input() {
    let x = planetary_signal(256, 3.0, &[], 1e-3, 1);
    let mut lay = layout();
    lay.sun_teeth = 0;
    match separate_planetary(&x, &lay, &SeparationParams::default()) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "sun_teeth"),
        other => panic!("{other:?}"),
    }
    let p = SeparationParams {
        window_width: Some(0.0),
        ..Default::default()
    };
    assert!(matches!(
        separate_planetary(&x, &layout(), &p),
        Err(Error::InvalidParameter { .. })
    ));
    let p = SeparationParams {
        window: PlanetWindow::Tukey { alpha: 2.0 },
        ..Default::default()
    };
    match separate_planetary(&x, &layout(), &p) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "alpha"),
        other => panic!("{other:?}"),
    }
    let short = AngleSignal {
        samples: x.samples[..20].to_vec(),
        ..x.clone()
    };
    assert!(matches!(
        separate_planetary(&short, &layout(), &SeparationParams::default()),
        Err(Error::TooShort { .. })
    ));
    // A stage that holds the carrier is refused by from_stage.
    let gb = gearscope::gearbox::preset("xiao2020").unwrap();
    if let gearscope::gearbox::Stage::Planetary(st) = &gb.stages[0] {
        let l = PlanetaryLayout::from_stage(st, 0.0).unwrap();
        assert_eq!(
            (l.sun_teeth, l.ring_teeth, l.planet_angles.len()),
            (28, 71, 3)
        );
        let mut st2 = st.clone();
        st2.fixed = gearscope::gearbox::Member::Carrier;
        assert!(PlanetaryLayout::from_stage(&st2, 0.0).is_err());
    } else {
        panic!("xiao2020 is planetary");
    }
}
