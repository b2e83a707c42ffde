//! Diagnosis (issue 7): blind structure discovery on a synthetic gear of known teeth, the
//! decision rule on features of known distance from their reference, the validation harness
//! arithmetic, bearing findings on the CWRU data (../shared/data/cwru), blind mode on the
//! SpectraQuest data (../shared/data/spectraquest, against the lines the data README measured),
//! and the CLI (batch, bad files, JSON fields, the README fixtures).

mod util;

use gearscope::diagnose::{
    decide, discover, roc_auc, Features, MemberFeatures, Reference, StageFeatures, Stat, ALPHA,
};
use gearscope::random::Rng;
use gearscope::spectral::Planner;
use gearscope::{Signal, Unit};
use std::f64::consts::PI;
use std::process::{Command, Output};

fn gearscope(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(args)
        .output()
        .expect("run gearscope")
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "not JSON ({e}): {}\n{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    })
}

/// A gear of Z = 37 teeth on a 10 Hz shaft (fs = 10 kHz): mesh harmonics 1, 0.5, 0.3 at
/// l·370 Hz, amplitude-modulated once per turn by a short bump (a local fault's signature),
/// plus white noise. Blind discovery must find fm = 370 Hz, Z = 37 and the 10 Hz shaft.
#[test]
fn blind_mode_finds_mesh_teeth_and_shaft_of_a_synthetic_gear() {
    let (fs, f, z) = (10_000.0, 10.0, 37.0);
    let mut rng = Rng::new(5);
    let x: Vec<f64> = (0..200_000)
        .map(|i| {
            let t = i as f64 / fs;
            let ph = (f * t).fract();
            let bump = 1.0 + 0.5 * (-((ph - 0.3) / 0.01).powi(2)).exp();
            let mesh: f64 = [1.0, 0.5, 0.3]
                .iter()
                .enumerate()
                .map(|(l, a)| a * (2.0 * PI * (l + 1) as f64 * z * f * t).cos())
                .sum();
            bump * mesh + 0.05 * rng.normal()
        })
        .collect();
    let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
    let b = discover(&mut Planner::new(), &s).unwrap();
    assert!((b.mesh_hz - 370.0).abs() < 0.05, "{b:?}");
    assert_eq!(b.teeth, 37, "{b:?}");
    assert!((b.shaft_hz - 10.0).abs() < 1e-3, "{b:?}");
    // One shaft modulates the mesh: no mate (its spacings are the shaft's harmonics).
    assert_eq!(b.mate_teeth, None, "{b:?}");
}

/// A gear pair: Z = 37 on a 10 Hz shaft meshing Z' = 15 (24.667 Hz), fs = 10 kHz; the mesh
/// (370 Hz, harmonics 1, 0.5, 0.3) is amplitude-modulated once per turn of each shaft by a
/// short bump. Blind discovery must find the slower shaft (Z = 37, the analysed `gear`) and
/// report its mate's Z' = 15 (the tooth relation fm = Z·f = Z'·f').
#[test]
fn blind_mode_finds_both_shafts_of_a_gear_pair() {
    let (fs, f, z, zp) = (10_000.0, 10.0, 37.0, 15.0);
    let fp = f * z / zp;
    let mut rng = Rng::new(8);
    let bump = |ph: f64| 1.0 + 0.5 * (-((ph - 0.3) / 0.01).powi(2)).exp();
    let x: Vec<f64> = (0..200_000)
        .map(|i| {
            let t = i as f64 / fs;
            let mesh: f64 = [1.0, 0.5, 0.3]
                .iter()
                .enumerate()
                .map(|(l, a)| a * (2.0 * PI * (l + 1) as f64 * z * f * t).cos())
                .sum();
            bump((f * t).fract()) * bump((fp * t).fract()) * mesh + 0.05 * rng.normal()
        })
        .collect();
    let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
    let b = discover(&mut Planner::new(), &s).unwrap();
    assert_eq!(b.teeth, 37, "{b:?}");
    assert_eq!(b.mate_teeth, Some(15), "{b:?}");
    assert!((b.shaft_hz - f).abs() < 1e-3, "{b:?}");
    assert!(
        b.notes.iter().any(|n| n.contains("mesh / 15 teeth")),
        "{:?}",
        b.notes
    );
}

/// White noise has no gear mesh: blind discovery must refuse it, naming `signal`, rather
/// than take its largest peak for one. Theory (`blind` module docs): a peak is mesh-like by
/// chance with probability < 10⁻³ per record, so 20 records of pure noise are all refused.
/// Before, each was analysed as a "dominant mesh-like line (harmonics 2, 3 present)" and
/// labelled healthy at confidence 1.
#[test]
fn blind_mode_refuses_white_noise() {
    for seed in 0..20 {
        let mut rng = Rng::new(seed);
        let x: Vec<f64> = (0..100_000).map(|_| rng.normal()).collect();
        let s = Signal::new(x, 20_000.0, Unit::MetrePerSecondSquared).unwrap();
        match discover(&mut Planner::new(), &s) {
            Err(gearscope::Error::InvalidParameter { name, reason }) => {
                assert_eq!(name, "signal");
                assert!(reason.contains("no mesh-like line"), "{reason}");
            }
            other => panic!("seed {seed}: white noise must be refused, got {other:?}"),
        }
    }
}

/// A mesh that no shaft modulates (370 Hz with harmonics 1, 0.5, 0.3, plus white noise)
/// shows no period to average over: the mesh line is found, and the record is refused at
/// the shaft step ([`gearscope::diagnose::MIN_SHAFT_HARMONICS`]).
#[test]
fn blind_mode_refuses_a_mesh_that_no_shaft_modulates() {
    let fs = 10_000.0;
    let mut rng = Rng::new(3);
    let x: Vec<f64> = (0..200_000)
        .map(|i| {
            let t = i as f64 / fs;
            [1.0, 0.5, 0.3]
                .iter()
                .enumerate()
                .map(|(l, a)| a * (2.0 * PI * (l + 1) as f64 * 370.0 * t).cos())
                .sum::<f64>()
                + 0.05 * rng.normal()
        })
        .collect();
    let s = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
    let (fm, _) = gearscope::diagnose::mesh_line(&mut Planner::new(), &s).unwrap();
    assert!((fm - 370.0).abs() < 0.05, "{fm}");
    match discover(&mut Planner::new(), &s) {
        Err(gearscope::Error::InvalidParameter { name, reason }) => {
            assert_eq!(name, "signal");
            assert!(reason.contains("no shaft rate"), "{reason}");
        }
        other => panic!("an unmodulated mesh must be refused, got {other:?}"),
    }
}

fn member(name: &str, fm4: f64) -> MemberFeatures {
    MemberFeatures {
        member: name.into(),
        stage: 0,
        teeth: 20,
        fault_order: 1.0,
        revolutions: 50,
        fm4,
        m6a: 15.0,
        na4: 3.0,
        fm0: 2.0,
        energy_ratio: 0.5,
        sideband_log10_p: -0.3,
        sideband_lines: 0,
        regular_sideband_log10_p: -0.3,
        regular_dominance: 1.0,
        sync_excess: 1.0,
        fault_lines_log10_p: -0.3,
        fm4_hann: f64::NAN,
        tsa_samples: 0,
    }
}

fn features(fm4_planet: f64, harmonic_ratio: f64) -> Features {
    Features {
        revolutions: 100.0,
        members: vec![member("sun", 3.0), member("planet", fm4_planet)],
        stages: vec![StageFeatures {
            stage: 0,
            mesh_order: 20.0,
            mesh_amplitude: 1.0,
            harmonic_ratio,
            floor_ratio: 0.1,
            subharmonic_ratio: 2.0,
            nonsync_log10_p: 0.0,
            nonsync_ratio: 1.0,
            nonsync_order: 100.0,
            floor_colour: 0.03,
        }],
        snr_db: f64::NAN,
    }
}

fn reference() -> Reference {
    // Healthy: every transformed feature N(μ, 0.1²) from n = 10⁴ values, μ at the values of
    // `member(_, 3.0)` / the stage above, so a feature at its reference has t = 0, p = ½.
    let n = 10_000;
    let mut stats = Vec::new();
    let f = features(3.0, 1.0);
    for name in gearscope::diagnose::MEMBER_FEATURES {
        let mu = gearscope::diagnose::member_value(&f.members[0], name);
        stats.push((
            format!("*/{name}"),
            Stat {
                n,
                mean: mu,
                sd: 0.1,
                trend: None,
            },
        ));
    }
    for name in gearscope::diagnose::STAGE_FEATURES {
        let mu = gearscope::diagnose::stage_value(&f.stages[0], name);
        stats.push((
            format!("*/{name}"),
            Stat {
                n,
                mean: mu,
                sd: 0.1,
                trend: None,
            },
        ));
    }
    Reference {
        source: "test".into(),
        stats,
        ..Default::default()
    }
}

#[test]
fn pooled_calibration_keeps_each_role_apart() {
    // Two healthy records: the sun's FM4 3 and 4, the planet's 6 and 8. Per role, the sun's
    // statistics are those of ln 3, ln 4 only and the planet's of ln 6, ln 8; a role the records
    // lack (a parallel pinion, or the planet of a multi-stage gearbox: `multistage.planet`)
    // falls back to all four values.
    let recs = [features(6.0, 1.0), {
        let mut f = features(8.0, 1.0);
        f.members[0].fm4 = 4.0;
        f
    }];
    let r = Reference::pooled("test", &recs);
    let sd2 = |a: f64, b: f64| ((a - b).powi(2) / 2.0).sqrt();
    let sun = r.get("sun", "fm4").unwrap();
    assert_eq!(sun.n, 2);
    assert!((sun.mean - (3f64.ln() + 4f64.ln()) / 2.0).abs() < 1e-12);
    assert!((sun.sd - sd2(3f64.ln(), 4f64.ln())).abs() < 1e-12);
    let planet = r.get("planet", "fm4").unwrap();
    assert!((planet.mean - (6f64.ln() + 8f64.ln()) / 2.0).abs() < 1e-12);
    let mean4 = [3f64, 4.0, 6.0, 8.0].iter().map(|v| v.ln()).sum::<f64>() / 4.0;
    for other in ["stage2.pinion", "stage1.planet"] {
        let all = r.get(other, "fm4").unwrap();
        assert_eq!(all.n, 4, "{other}");
        assert!((all.mean - mean4).abs() < 1e-12, "{other}");
    }
}

/// A `cracked` label led by a member's FM4 carries the seam caution exactly when that
/// member's Hann-weighted TSA has a Gaussian's FM4: within 4 × √(24/M) of 3 (the sample
/// kurtosis of M Gaussian values has standard deviation √(24/M); M = 1024: ±0.612). The
/// label itself does not change.
#[test]
fn an_fm4_led_crack_whose_hann_tsa_is_gaussian_is_noted_as_possible_leakage() {
    let r = reference();
    let leak = |hann: f64, samples: usize| {
        let mut f = features(3.0 * 0.5f64.exp(), 1.0);
        f.members[1].fm4_hann = hann;
        f.members[1].tsa_samples = samples;
        let d = decide(&f, &r);
        assert_eq!((d.label.as_str(), d.member.as_str()), ("cracked", "planet"));
        d.notes.iter().any(|n| n.contains("may be leakage"))
    };
    assert!(leak(3.0, 1024));
    assert!(leak(3.0 + 0.6, 1024));
    assert!(leak(3.0 - 0.6, 1024));
    assert!(!leak(3.0 + 0.65, 1024));
    // 4096 samples: ±0.306.
    assert!(!leak(3.0 + 0.35, 4096));
    assert!(leak(3.0 + 0.3, 4096));
    // The impulse stays with Hann weights (a tooth), or no Hann TSA: no caution.
    assert!(!leak(4.9, 1024));
    assert!(!leak(f64::NAN, 1024));
    assert!(!leak(3.0, 0));
    // A crack led by a fault-line test carries none, whatever the Hann FM4.
    let mut f = features(3.0, 1.0);
    f.members[1].fault_lines_log10_p = -40.0;
    f.members[1].fm4_hann = 3.0;
    f.members[1].tsa_samples = 1024;
    let d = decide(&f, &r);
    assert_eq!(d.label, "cracked");
    assert!(
        !d.notes.iter().any(|n| n.contains("may be leakage")),
        "{:?}",
        d.notes
    );
}

#[test]
fn decision_rule_flags_only_beyond_the_bonferroni_level() {
    let r = reference();
    // Local tests: 2 members × 5 (fm4, na4, m6a, sideband, fault_lines); wear tests: 2 members
    // × 3 (energy_ratio, fm0, sync_excess) + 1 stage × 4 (harmonic, floor, subharmonic,
    // floor colour).
    let (n_local, n_wear) = (10.0, 10.0);
    // Everything at its reference: healthy; the strongest p is ½, times 10 local tests → 1.
    let d = decide(&features(3.0, 1.0), &r);
    assert_eq!(d.label, "healthy");
    assert!((d.confidence - 1.0).abs() < 1e-12);
    // The TSA features of both members unmeasured (fm4, na4, m6a, energy_ratio, fm0,
    // sync_excess: 12 of the 20 tests): still healthy, but only 8/20 of the evidence was
    // there to see.
    let mut short = features(3.0, 1.0);
    for m in &mut short.members {
        (m.fm4, m.na4, m.m6a) = (f64::NAN, f64::NAN, f64::NAN);
        (m.energy_ratio, m.fm0, m.sync_excess) = (f64::NAN, f64::NAN, f64::NAN);
    }
    let d = decide(&short, &r);
    assert_eq!(d.label, "healthy");
    assert!(
        (d.confidence - 8.0 / 20.0).abs() < 1e-12,
        "{}",
        d.confidence
    );
    // Planet FM4 at ln-distance 0.5 = 5 sd: P(Z > 5) = 2.87e-7 (normal tables; dof 9999);
    // Bonferroni over the local tests: 2.9e-6 < 0.01 → cracked, member planet.
    let d = decide(&features(3.0 * 0.5f64.exp(), 1.0), &r);
    assert_eq!((d.label.as_str(), d.member.as_str()), ("cracked", "planet"));
    assert!(
        (d.local_p / (n_local * 2.87e-7) - 1.0).abs() < 0.05,
        "{}",
        d.local_p
    );
    // 2.5 sd: P = 6.2e-3, × 10 = 0.062 > 0.01 → not flagged.
    assert_eq!(
        decide(&features(3.0 * 0.25f64.exp(), 1.0), &r).label,
        "healthy"
    );
    // Harmonic ratio up by 5 sd with no local evidence → worn.
    let d = decide(&features(3.0, 0.5f64.exp()), &r);
    assert_eq!(d.label, "worn");
    assert!(
        (d.wear_p / (n_wear * 2.87e-7) - 1.0).abs() < 0.05,
        "{}",
        d.wear_p
    );
    // The sun's energy ratio up by 5 sd → worn, and the member is the sun (its own wear
    // feature names it).
    let mut f = features(3.0, 1.0);
    f.members[0].energy_ratio *= 0.5f64.exp();
    let d = decide(&f, &r);
    assert_eq!((d.label.as_str(), d.member.as_str()), ("worn", "sun"));
    assert!(
        (d.wear_p / (n_wear * 2.87e-7) - 1.0).abs() < 0.05,
        "{}",
        d.wear_p
    );
    // ... at 2.5 sd: 6.2e-3 × 10 = 0.062 → healthy.
    let mut f = features(3.0, 1.0);
    f.members[0].energy_ratio *= 0.25f64.exp();
    assert_eq!(decide(&f, &r).label, "healthy");
    // Both groups significant: the more significant names the fault, a tie goes to local.
    // Equal 5 sd (equal test counts, so equal adjusted p) → cracked.
    let d = decide(&features(3.0 * 0.5f64.exp(), 0.5f64.exp()), &r);
    assert_eq!(d.label, "cracked");
    assert!(d.wear_p < ALPHA);
    // Wear 7 sd beside local 5 sd → worn; reversed → cracked/planet. At 7 sd the t tail is
    // no longer the normal one: P(T_9999 > 7/√1.0001) = 1.3654e-12 (scipy.stats.t.sf, 1.17),
    // against P(Z > 7) = 1.28e-12.
    let d = decide(&features(3.0 * 0.5f64.exp(), 0.7f64.exp()), &r);
    assert_eq!(d.label, "worn");
    assert!(d.local_p < ALPHA);
    assert!(
        (d.wear_p / (n_wear * 1.3654e-12) - 1.0).abs() < 1e-3,
        "{}",
        d.wear_p
    );
    let d = decide(&features(3.0 * 0.7f64.exp(), 0.5f64.exp()), &r);
    assert_eq!((d.label.as_str(), d.member.as_str()), ("cracked", "planet"));
}

/// The xiao2020 preset at 1200 r/min for `duration_s`, sampled at 25.6 kHz.
fn xiao2020_at_1200_rpm(duration_s: f64) -> gearscope::sim::SimulationConfig {
    let mut cfg =
        gearscope::sim::SimulationConfig::new(gearscope::gearbox::preset("xiao2020").unwrap());
    cfg.rpm = 1200.0;
    cfg.duration_s = duration_s;
    cfg.fs = 25_600.0;
    cfg
}

/// The load-step reference of the fault signature against theory: a gearbox whose response
/// is linear in its load (xiao2020 at its design load keeps contact; its bearings are nearly
/// linear about their preload) changes by 5 % of itself for a 5 % load step, 20·log₁₀ 0.05 =
/// −26.02 dB; without a fault the twin is the record itself (−∞ dB).
#[test]
fn fault_signature_of_a_load_step_is_the_linear_response() {
    use gearscope::diagnose::fault_signature;
    use gearscope::sim::Fault;
    let mut cfg = xiao2020_at_1200_rpm(0.5);
    cfg.snr_db = Some(0.0); // ignored: signatures are noise-free
    let s = fault_signature(&cfg).unwrap();
    assert_eq!(s.fault_db, f64::NEG_INFINITY);
    assert!((s.load_db - 20.0 * 0.05f64.log10()).abs() < 1.0, "{s:?}");
    cfg.faults = vec![Fault::Crack {
        member: "sun".into(),
        depth_m: 1.5e-3,
        angle_rad: 60f64.to_radians(),
        tooth: 0,
    }];
    let c = fault_signature(&cfg).unwrap();
    assert!(c.fault_db.is_finite() && c.fault_db < 0.0, "{c:?}");
    assert_eq!(c.load_db, s.load_db); // the same healthy runs
}

/// The deflection of a signature against the simulator's own noise: the noisy record minus
/// the noise-free one is the sensor noise actually added, and ‖x_f − x_h‖ over its standard
/// deviation is the matched filter's deflection d (Kay 1998, vol. II, eq. 4.14), which
/// [`gearscope::diagnose::Signature::deflection`] computes from the dB figures alone.
#[test]
fn signature_deflection_is_the_fault_change_over_the_simulated_noise() {
    use gearscope::diagnose::fault_signature;
    use gearscope::sim::{simulate, Fault};
    let crack = Fault::Crack {
        member: "sun".into(),
        depth_m: 1.5e-3,
        angle_rad: 60f64.to_radians(),
        tooth: 0,
    };
    // A worn sun's record is far louder than its twin (record_db ≫ 0): the noise is set
    // against the faulty record, which the formula must carry.
    let wear = Fault::Wear {
        member: "sun".into(),
        depth_m: 2e-4,
    };
    for fault in [crack, wear] {
        let mut cfg = xiao2020_at_1200_rpm(0.5);
        cfg.faults = vec![fault.clone()];
        let snr = 3.0;
        cfg.snr_db = Some(snr);
        let noisy = simulate(&cfg, &mut |_| {}).unwrap().channels.swap_remove(0);
        let mut clean = cfg.clone();
        clean.snr_db = None;
        let xf = simulate(&clean, &mut |_| {})
            .unwrap()
            .channels
            .swap_remove(0);
        let mut twin = clean.clone();
        twin.faults.clear();
        let xh = simulate(&twin, &mut |_| {})
            .unwrap()
            .channels
            .swap_remove(0);
        let noise_var = noisy
            .iter()
            .zip(&xf)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / noisy.len() as f64;
        let change: f64 = xf.iter().zip(&xh).map(|(a, b)| (a - b).powi(2)).sum();
        let want = (change / noise_var).sqrt();
        let s = fault_signature(&cfg).unwrap();
        let got = s.deflection(snr);
        // the noise's sample variance over ~12 800 samples: sd ≈ √(2/N) ≈ 1.3 %, so d
        // within 2 %
        assert!(
            (got / want - 1.0).abs() < 0.02,
            "{fault}: deflection {got} vs {want}, {s:?}"
        );
        assert!(s.load_share >= 0.0 && s.load_share <= 1.0, "{s:?}");
        assert!(s.deflection_beyond_load(snr) <= got);
    }
}

/// `validate --baseline`'s judge ([`gearscope::diagnose::diagnose_against_baseline`]): a
/// clearly worn xiao2020 sun (0.4 mm, near the top of validate's wear range, 0.03–0.2 module)
/// at 20 dB is flagged, with its wear group significant, against a simulated baseline of its
/// own machine (load within ±5 %, speed within ±1 %, the same sensor noise), and the same
/// machine healthy is labelled healthy. The truth is the simulator's fault, not a previous
/// output. (Its label follows the decision rule: this worn sun's contact loss also puts a
/// planet fault-line family far above the baseline, more significant than the wear group,
/// so it is labelled cracked/planet — a limitation the README reports.)
#[test]
fn a_worn_sun_is_flagged_against_its_own_machine_baseline() {
    use gearscope::diagnose::diagnose_against_baseline;
    use gearscope::sim::Fault;
    let mut cfg = xiao2020_at_1200_rpm(1.5);
    cfg.torque_nm = 30.0;
    cfg.snr_db = Some(20.0);
    cfg.seed = 11;
    cfg.faults = vec![Fault::Wear {
        member: "sun".into(),
        depth_m: 4e-4,
    }];
    let mut planner = Planner::new();
    let d = diagnose_against_baseline(&mut planner, &cfg).unwrap();
    assert_ne!(d.label, "healthy", "{:?}", &d.evidence[..4]);
    assert!(d.wear_p < ALPHA, "{:?}", &d.evidence[..4]);
    // Judged against its own machine, the label needs no caution about the calibration.
    let caution = gearscope::diagnose::CALIBRATION_CAUTION;
    assert!(!d.notes.iter().any(|n| n == caution), "{:?}", d.notes);
    cfg.faults.clear();
    let h = diagnose_against_baseline(&mut planner, &cfg).unwrap();
    assert_eq!(h.label, "healthy", "{:?}", &h.evidence[..4]);
}

/// `validate --signature`: every fault case carries its signature, no healthy case does, and
/// the summary counts them.
#[test]
fn validate_signature_reports_each_fault_case() {
    let o = gearscope(&[
        "validate",
        "--cases",
        "6",
        "--seed",
        "4",
        "--signature",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let mut faults = 0;
    for c in v["cases"].as_array().unwrap() {
        let healthy = c["truth"]["label"] == "healthy";
        assert_eq!(c.get("signature").is_none(), healthy, "{c}");
        if !healthy {
            faults += 1;
            assert!(c["signature"]["load_db"].as_f64().unwrap() < 0.0, "{c}");
        }
    }
    let s = &v["signature"];
    assert_eq!(s["fault_cases"].as_u64().unwrap(), faults);
    assert!(s["above_load_step"].as_u64().unwrap() <= faults);
    assert_eq!(s["load_step"].as_f64().unwrap(), 0.05);
    // The ideal-detector bound: no detector beats it, so the run's own figures lie under it
    // (the bound of a detector blind to the load is no higher).
    let (ideal, blind) = (&s["ideal"], &s["ideal_load_unknown"]);
    for (key, got) in [
        ("accuracy", v["accuracy"].as_f64().unwrap()),
        ("auc_wear", v["auc_wear"].as_f64().unwrap()),
    ] {
        let bound = ideal[key].as_f64().unwrap();
        assert!(got <= bound + 1e-12, "{key}: {got} above the bound {bound}");
        assert!(blind[key].as_f64().unwrap() <= bound + 1e-12, "{key}");
    }
    for b in v["by_snr"].as_array().unwrap() {
        assert!(
            b["accuracy"].as_f64().unwrap() <= b["ideal_accuracy"].as_f64().unwrap() + 1e-12,
            "{b}"
        );
    }
    let det = s["detectable"].as_array().unwrap();
    let (found, right) = (det[0].as_u64().unwrap(), det[1].as_u64().unwrap());
    assert!(right <= found && found <= faults, "{det:?}");
}

#[test]
fn roc_auc_matches_a_brute_force_count() {
    // Independent: the fraction of (positive, negative) pairs ordered correctly, ties ½.
    let pos = [0.9, 0.8, 0.8, 0.3];
    let neg = [0.8, 0.1, 0.2];
    // pairs: 0.9>all (3); 0.8: >0.1,>0.2, tie 0.8 (2.5) twice; 0.3: >0.1,>0.2 (2) → 10/12.
    assert!((roc_auc(&pos, &neg) - 10.0 / 12.0).abs() < 1e-12);
}

#[test]
fn readme_fixtures_are_labelled_with_their_evidence() {
    let dir = util::fixture("diagnose");
    let o = gearscope(&["diagnose", dir.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let by = |name: &str| {
        v.as_array()
            .unwrap()
            .iter()
            .find(|r| r["file"].as_str().unwrap().ends_with(name))
            .unwrap_or_else(|| panic!("{name} missing"))
            .clone()
    };
    for r in v.as_array().unwrap() {
        for key in ["file", "label", "confidence", "member", "evidence"] {
            assert!(r.get(key).is_some(), "{key} missing in {r}");
        }
        let c = r["confidence"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&c));
        // None of them is clipped: each reaches its maximum and its minimum once (numpy on
        // the WAVs), so none may say so.
        assert!(!r["notes"].to_string().contains("clipped"), "{r}");
        // 20.48 kHz puts the band's top at 5120 Hz, above 5 × the 502 Hz mesh.
        assert!(!r["notes"].to_string().contains("band:"), "{r}");
    }
    // Truth from the generator (tools/gen_diagnose_fixtures.sh): sun crack / healthy.
    let c = by("xiao2020_sun_crack.wav");
    assert_eq!(
        (c["label"].as_str(), c["member"].as_str()),
        (Some("cracked"), Some("sun"))
    );
    assert_eq!(by("xiao2020_healthy.wav")["label"], "healthy");
    // A fault label judged against the simulator's calibration says to confirm it against
    // a baseline; a healthy label does not.
    let caution = serde_json::json!(gearscope::diagnose::CALIBRATION_CAUTION);
    let has_caution = |r: &serde_json::Value| r["notes"].as_array().unwrap().contains(&caution);
    assert!(has_caution(&c), "{c}");
    assert!(!has_caution(&by("xiao2020_healthy.wav")));
    // CWRU IR007: inner race, BPFI = 5.4152 × 1797/60 = 162.19 Hz (data README).
    let b = by("cwru_ir007_excerpt.wav");
    let f = &b["findings"][0];
    assert!(f["what"].as_str().unwrap().contains("inner race"), "{b}");
    assert!(
        (f["found"].as_f64().unwrap() / 162.19 - 1.0).abs() < 0.01,
        "{f}"
    );
}

/// A nominal speed 1 % low (the fixtures are simulated at exactly 1500 r/min, their
/// sidecars' truth): the record's own healthy lines give the speed back, and both README
/// fixtures keep their labels (before the check, 1485 r/min turned the healthy one cracked).
#[test]
fn a_nominal_speed_one_percent_off_is_measured_from_the_healthy_lines() {
    let dir = util::fixture("diagnose");
    for (file, label) in [
        ("xiao2020_sun_crack.wav", "cracked"),
        ("xiao2020_healthy.wav", "healthy"),
    ] {
        let path = dir.join(file);
        let o = gearscope(&[
            "diagnose",
            path.to_str().unwrap(),
            "--rpm",
            "1485",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r = &json(&o)[0];
        assert_eq!(r["label"], label, "{file}: {r}");
        let notes = r["notes"].to_string();
        assert!(notes.contains("1500.000 r/min"), "{file}: {notes}");
        assert!(
            !notes.contains("rpm from"),
            "the sidecar's speed was not used: {notes}"
        );
    }
    // The same record through the library: the exact speed is kept as given, 1 % off is
    // measured to 1e-5 of the truth; 2.4 % and 8 % off (outside the ±2 % searched first)
    // by the ±10 % search.
    let rec = gearscope::io::read(&dir.join("xiao2020_healthy.wav"), &Default::default()).unwrap();
    let sig = rec
        .signal(&gearscope::io::ChannelSelector::Index(0))
        .unwrap();
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let members = gearscope::diagnose::gear_members(&g).unwrap();
    let fc = members.iter().find_map(|m| m.modulation_order);
    let comb = gearscope::diagnose::healthy_comb(members[0].mesh_order, fc);
    let mut p = Planner::new();
    let check = |p: &mut Planner, hz: f64| gearscope::diagnose::check_speed(p, &sig, hz, &comb);
    let exact = check(&mut p, 25.0).unwrap();
    assert!(!exact.refined && exact.hz == 25.0, "{exact:?}");
    let low = check(&mut p, 24.75).unwrap();
    assert!(low.refined && (low.hz / 25.0 - 1.0).abs() < 1e-5, "{low:?}");
    for off in [24.4, 23.0, 27.0] {
        let wide = check(&mut p, off).unwrap();
        assert!(
            wide.refined && (wide.hz / 25.0 - 1.0).abs() < 1e-5 && !wide.unconfirmed,
            "{off}: {wide:?}"
        );
        assert!(wide.note.contains("±10 % search"), "{}", wide.note);
    }
    // 20 % off, and twice or three times the speed (whose combs land on every second or
    // third of the true comb's lines): not confirmed, the nominal kept as given.
    for off in [20.0, 50.0, 75.0] {
        let far = check(&mut p, off).unwrap();
        assert!(
            !far.refined && far.hz == off && far.measured_hz.is_none() && far.unconfirmed,
            "{off}: {far:?}"
        );
        assert!(far.note.starts_with("NOT CONFIRMED"), "{}", far.note);
    }
}

/// A tach read with the wrong pulses per revolution: the healthy fixture's once-per-turn
/// tach (its sidecar's truth: 1500 r/min) read with `--ppr 2` gives 750 r/min, with `--ppr 3`
/// 500 r/min, and the record's healthy lines confirm 2 and 3 times that: refused naming
/// `ppr`, with the likely count (before: labelled cracked at confidence 1). A tach of two
/// pulses per turn (made here from the true rate, 25 Hz) read as one gives 3000 r/min: a tach
/// too fast is not recognised (a fraction of a rate's comb holds that comb), so it is used,
/// and the library refuses nothing; read right (2 per turn) it is judged as usual.
#[test]
fn a_tach_read_with_the_wrong_pulses_per_revolution_is_refused() {
    let good = util::fixture("diagnose/xiao2020_healthy.wav");
    for (ppr, likely) in [("2", "likely 1 (given 2)"), ("3", "likely 1 (given 3)")] {
        let o = diagnose_json(&[&good], &["--tach-channel", "1", "--ppr", ppr]);
        assert_eq!(o.status.code(), Some(2));
        let e = json(&o)[0]["error"].as_str().unwrap().to_string();
        assert!(e.contains("ppr") && e.contains(likely), "{e}");
    }
    let o = diagnose_json(&[&good], &["--tach-channel", "1", "--ppr", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)[0]["label"], "healthy");
    use gearscope::diagnose::{setup, Speed};
    let rec = gearscope::io::read(&good, &Default::default()).unwrap();
    let sig = rec
        .signal(&gearscope::io::ChannelSelector::Index(0))
        .unwrap();
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let fs = sig.fs();
    // 1 ms pulses twice per turn at 25 Hz.
    let tach = tach_of(|t| 50.0 * t, sig.len(), fs);
    let mut p = Planner::new();
    for ppr in [1, 2] {
        let speed = Speed::Tach {
            signal: tach.clone(),
            pulses_per_rev: ppr,
        };
        let st = setup(&mut p, &sig, Some(&g), Some(&speed), None).unwrap();
        let rpm = if ppr == 1 { "3000.0" } else { "1500.0" };
        assert!(st.notes.iter().any(|n| n.contains(rpm)), "{:?}", st.notes);
    }
}

/// Tach pulses at every whole value of `theta(t)` (5 % of the interval high): once per turn
/// of a shaft at angle `theta(t)` revolutions.
fn tach_of(theta: impl Fn(f64) -> f64, n: usize, fs: f64) -> Signal {
    let x: Vec<f64> = (0..n)
        .map(|i| f64::from(u8::from(theta(i as f64 / fs).fract() < 0.05)))
        .collect();
    Signal::new(x, fs, Unit::Volt).unwrap()
}

/// A record that does not show the gearbox — here 3 s of white noise, how a disconnected or
/// misplaced accelerometer reads — holds none of the xiao2020 set's healthy lines, and so no
/// fault's lines either: its healthy label gets confidence 0 and the note says why, with a
/// nominal speed and with a right tach alike; band-limited noise, whatever its label, gets
/// confidence 0 too. Before, both were healthy at confidence 1.000 (the tach case without
/// any note), and the band-limited noise was worn at 1.000. Theory: a comb line 20 dB over
/// its median floor comes from noise with p = 2^−100 per bin, so no four of them do. The
/// healthy fixture, its comb there, keeps its confidence.
#[test]
fn a_record_that_does_not_show_the_gearbox_is_not_called_healthy_with_confidence() {
    use gearscope::diagnose::{
        calibration, diagnose_with, setup, Speed, UNSEEN_FAULT_NOTE, UNSEEN_NOTE,
    };
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let fs = 25_600.0;
    let n = 3 * 25_600;
    let mut rng = Rng::new(3);
    let noise: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let noise = Signal::new(noise, fs, Unit::MetrePerSecondSquared).unwrap();
    let cal = calibration().unwrap();
    let mut p = Planner::new();
    let tach = Speed::Tach {
        signal: tach_of(|t| 25.0 * t, n, fs),
        pulses_per_rev: 1,
    };
    for speed in [Speed::Rpm(1500.0), tach] {
        let st = setup(&mut p, &noise, Some(&g), Some(&speed), None).unwrap();
        assert!(st.lines_unconfirmed, "{:?}", st.notes);
        let d = diagnose_with(&mut p, &noise, &st, &cal, None).unwrap();
        assert_eq!(
            (d.label.as_str(), d.confidence),
            ("healthy", 0.0),
            "{:?}",
            d.notes
        );
        assert!(d.notes.iter().any(|n| n == UNSEEN_NOTE), "{:?}", d.notes);
    }
    // Noise band-passed to 2–4 kHz (4 s): its "mesh line" is noise, so whatever its features
    // say, the label has confidence 0 (it was worn at 1.000, harmonic ratio 77 058).
    use gearscope::filter::{butter, sosfiltfilt, BType};
    let sos = butter(4, &[2000.0, 4000.0], BType::Bandpass, fs).unwrap();
    let g4: Vec<f64> = (0..4 * 25_600).map(|_| rng.normal()).collect();
    let band = Signal::new(
        sosfiltfilt(&sos, &g4).unwrap(),
        fs,
        Unit::MetrePerSecondSquared,
    )
    .unwrap();
    let st = setup(&mut p, &band, Some(&g), Some(&Speed::Rpm(1500.0)), None).unwrap();
    assert!(st.lines_unconfirmed, "{:?}", st.notes);
    let d = diagnose_with(&mut p, &band, &st, &cal, None).unwrap();
    assert_eq!(d.confidence, 0.0, "{} {:?}", d.label, d.notes);
    let note = if d.label == "healthy" {
        UNSEEN_NOTE
    } else {
        UNSEEN_FAULT_NOTE
    };
    assert!(d.notes.iter().any(|n| n == note), "{:?}", d.notes);
    let good = util::fixture("diagnose/xiao2020_healthy.wav");
    let o = diagnose_json(&[&good], &["--tach-channel", "1"]);
    let r = &json(&o)[0];
    assert_eq!(r["label"], "healthy", "{r}");
    assert!(r["confidence"].as_f64().unwrap() > 0.9, "{r}");
    assert!(!r.to_string().contains("confidence 0:"), "{r}");
}

/// A run-up smears the healthy lines in a spectrum in Hz, not in orders: a tach record of a
/// xiao2020 set running from 20 to 30 r/s over 4 s (its first four mesh harmonics, orders
/// l·28·71/99, plus noise 20 dB under) is not confirmed in Hz at the tach's mean rate, and
/// is in the order spectrum, so the record counts as showing its gearbox.
#[test]
fn a_run_up_with_a_tach_shows_its_gearbox_in_orders() {
    use gearscope::diagnose::{check_speed, healthy_comb, setup, Speed};
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let fs = 25_600.0;
    let n = 4 * 25_600;
    let theta = |t: f64| 20.0 * t + 1.25 * t * t; // 20 → 30 r/s
    let mesh = 28.0 * 71.0 / 99.0;
    let mut rng = Rng::new(5);
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let th = theta(i as f64 / fs);
            (1..=4)
                .map(|l| (2.0 * PI * mesh * l as f64 * th).cos())
                .sum::<f64>()
                + 0.2 * rng.normal()
        })
        .collect();
    let x = Signal::new(x, fs, Unit::MetrePerSecondSquared).unwrap();
    let mut p = Planner::new();
    let fc = 28.0 / 99.0;
    let in_hz = check_speed(&mut p, &x, 25.0, &healthy_comb(mesh, Some(fc))).unwrap();
    assert!(in_hz.unconfirmed, "{in_hz:?}");
    let speed = Speed::Tach {
        signal: tach_of(theta, n, fs),
        pulses_per_rev: 1,
    };
    let st = setup(&mut p, &x, Some(&g), Some(&speed), None).unwrap();
    assert!(!st.lines_unconfirmed, "{:?}", st.notes);
}

/// A healthy gearbox has no bearing finding, also in a short record: 1 s healthy xiao2020
/// records (1500 r/min, 10 dB, 25.6 kHz, the simulator's bearings sound), noise seeds 1–8.
/// The bearing families are judged at α = 0.01 per record, so more than one finding in 8 is
/// unlikely (p < 0.003). Before the two-sided floor, 4 of these 8 had a cage-frequency
/// finding at 10 Hz: the envelope spectrum of the kurtogram's 100 Hz band falls from DC to
/// 100 Hz, and the floor beside a 10 Hz line was taken from bins 1–9 and 11–111.
#[test]
fn a_short_healthy_record_has_no_bearing_finding() {
    let mut with = Vec::new();
    for seed in 1..=8 {
        let mut cfg = xiao2020_at_1200_rpm(1.0);
        cfg.rpm = 1500.0;
        cfg.snr_db = Some(10.0);
        cfg.seed = seed;
        let d = diagnose_simulated(&cfg);
        assert_eq!(d.label, "healthy", "seed {seed}");
        if !d.findings.is_empty() {
            with.push((seed, d.findings));
        }
    }
    assert!(with.len() <= 1, "{with:?}");
}

/// A speed that puts every mesh above fs/2 is refused, not analysed: the healthy fixture
/// (xiao2020, fs 20 480 Hz) given 100 000 r/min has its mesh at 100 000/60 · 28·71/99 =
/// 33 468 Hz (fm = Zr·fc, fc = fs·Zs/(Zs + Zr); oracles.md F1), over fs/2 = 10 240 Hz. Before, it was labelled
/// cracked at confidence 1.
#[test]
fn a_speed_that_puts_every_mesh_above_nyquist_is_refused() {
    let good = util::fixture("diagnose/xiao2020_healthy.wav");
    let o = diagnose_json(&[&good], &["--rpm", "100000"]);
    assert_eq!(o.status.code(), Some(2));
    let r = &json(&o)[0];
    assert!(r.get("label").is_none(), "{r}");
    let e = r["error"].as_str().unwrap();
    assert!(
        e.contains("speed") && e.contains("above fs/2 = 10240 Hz") && e.contains("33468 Hz"),
        "{e}"
    );
}

#[test]
fn a_bad_file_is_reported_and_the_rest_go_on() {
    let good = util::fixture("diagnose/xiao2020_healthy.wav");
    let bad = util::fixture("io/empty.csv");
    let o = diagnose_json(&[&bad, &good], &[]);
    assert_eq!(o.status.code(), Some(2));
    let v = json(&o);
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 2);
    assert!(a[0]["error"].is_string() && a[0].get("label").is_none());
    assert_eq!(a[1]["label"], "healthy");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("1 of 2"), "{err}");
}

/// A baseline judges only records of its own machine near its speed: the healthy fixture
/// (xiao2020 at 1500 r/min) against a healthy xiao2020 baseline simulated at 1000 r/min
/// (1500/1000 − 1 = +50 %, beyond `BASELINE_SPEED_TOLERANCE`) and against a healthy
/// helicopter baseline is refused naming `baseline` (before: labelled worn and cracked);
/// against a baseline at 1560 r/min (−3.8 %, within it) it is judged, with a note.
#[test]
fn a_baseline_of_another_machine_or_speed_is_refused() {
    let dir = std::env::temp_dir().join(format!("gearscope-baseline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let record = util::fixture("diagnose/xiao2020_healthy.wav");
    let fs = "20480";
    let run = |name: &str, g: &str, rpm: &str| {
        let out = dir.join(format!("{name}.wav"));
        let o = gearscope(&[
            "simulate",
            "-g",
            g,
            "--rpm",
            rpm,
            "--duration",
            "3",
            "--fs",
            fs,
            "--snr",
            "30",
            "--seed",
            "9",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let slow = run("slow", "xiao2020", "1000");
    let other = run("other", "helicopter", "1500");
    let near = run("near", "xiao2020", "1560");
    for (b, expect) in [(&slow, "+50.0 %"), (&other, "another machine")] {
        let o = diagnose_json(&[&record], &["--baseline", b.to_str().unwrap()]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stdout)
        );
        let e = json(&o)[0]["error"].as_str().unwrap().to_string();
        assert!(e.contains("baseline") && e.contains(expect), "{e}");
    }
    let o = diagnose_json(&[&record], &["--baseline", near.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let notes = json(&o)[0]["notes"].to_string();
    assert!(notes.contains("differs by -3.8 %"), "{notes}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A directory of recordings often holds notes too. A `README.txt` of prose beside the
/// healthy fixture (and its sidecar) is skipped when the directory is expanded, with a line
/// on stderr: the batch is the one recording, healthy, exit 0. Named as a file, the same
/// README is an error (exit 2), as any file that is not a recording.
#[test]
fn a_readme_in_a_directory_is_skipped_not_failed() {
    let dir = std::env::temp_dir().join(format!("gearscope-readme-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for f in ["xiao2020_healthy.wav", "xiao2020_healthy.json"] {
        std::fs::copy(util::fixture(&format!("diagnose/{f}")), dir.join(f)).unwrap();
    }
    let readme = dir.join("README.txt");
    std::fs::write(
        &readme,
        "Rig 2, healthy run at 1500 r/min.\nLoads are in the log.\n",
    )
    .unwrap();
    let o = diagnose_json(&[&dir], &[]);
    let named = diagnose_json(&[&readme], &[]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v.as_array().unwrap().len(), 1, "{v}");
    assert_eq!(v[0]["label"], "healthy", "{v}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("skipped") && err.contains("README.txt"),
        "{err}"
    );
    assert_eq!(named.status.code(), Some(2));
}

/// `gearscope diagnose FILES EXTRA… --format json`.
fn diagnose_json(files: &[&std::path::Path], extra: &[&str]) -> Output {
    let mut args: Vec<&str> = vec!["diagnose"];
    args.extend(files.iter().map(|f| f.to_str().unwrap()));
    args.extend(extra);
    args.extend(["--format", "json"]);
    gearscope(&args)
}

/// `gearscope diagnose FILES --gearbox xiao2020 --rpm 1500 --format json` (for records
/// without a sidecar).
fn diagnose_as_xiao2020_at_1500(files: &[&std::path::Path]) -> Output {
    diagnose_json(files, &["--gearbox", "xiao2020", "--rpm", "1500"])
}

/// Two inputs engineers bring: a CSV in the common `time,accel` layout (no sidecar, no
/// `--fs`), and a dead channel. The CSV is the healthy README fixture rewritten with a
/// time column, so its truth is the generator's sidecar (healthy, 1500 r/min, fs); its rate
/// must come from the time column and its ramp must not be read as vibration (before, the
/// time column was channel 0 and the file was "worn"). A constant record has no vibration
/// and is an error naming it (before: "cracked", from 0/0 line ratios); the batch goes on.
/// The record written as a DAQ export (a preamble stating its rate above the table) must be
/// healthy too, with its rate from the preamble (before: an error at the preamble's line 2).
#[test]
fn a_time_column_csv_is_read_and_a_dead_channel_is_an_error() {
    use gearscope::io::{read, write_csv, write_wav, ChannelSelector, WavSampleFormat};
    let dir = std::env::temp_dir().join(format!("gearscope-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rec = read(
        &util::fixture("diagnose/xiao2020_healthy.wav"),
        &Default::default(),
    )
    .unwrap();
    let x = rec.signal(&ChannelSelector::Index(0)).unwrap();
    let sidecar: serde_json::Value = serde_json::from_slice(
        &std::fs::read(util::fixture("diagnose/xiao2020_healthy.json")).unwrap(),
    )
    .unwrap();
    let fs = sidecar["fs"].as_f64().unwrap();
    assert_eq!(x.fs(), fs);
    let t: Vec<f64> = (0..x.len()).map(|i| i as f64 / fs).collect();
    let csv = dir.join("healthy_with_time.csv");
    write_csv(&csv, &["time", "accel"], &[&t, x.samples()]).unwrap();
    let dead = dir.join("dead.wav");
    write_wav(&dead, &[&vec![0.0; 20_000]], fs, WavSampleFormat::Float32).unwrap();
    // The same record as a DAQ export: a preamble stating the rate, then the table.
    let daq = dir.join("healthy_daq.csv");
    write_csv(&daq, &["accel"], &[x.samples()]).unwrap();
    let table = std::fs::read(&daq).unwrap();
    let mut export = format!("# rig 2 export\nSample rate: {fs} Hz\nUnits: m/s^2\n\n").into_bytes();
    export.extend(table);
    std::fs::write(&daq, export).unwrap();
    let o = diagnose_as_xiao2020_at_1500(&[&dead, &csv, &daq]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(o.status.code(), Some(2));
    let v = json(&o);
    let a = v.as_array().unwrap();
    let e = a[0]["error"].as_str().unwrap();
    assert!(e.contains("constant") && e.contains("ch0"), "{e}");
    assert!(a[0].get("label").is_none(), "{}", a[0]);
    assert_eq!(a[1]["label"], "healthy", "{}", a[1]);
    let notes = a[1]["notes"].to_string();
    assert!(
        notes.contains(&format!("sample rate {fs} Hz from the time column `time`")),
        "{notes}"
    );
    assert_eq!(a[2]["label"], "healthy", "{}", a[2]);
    let notes = a[2]["notes"].to_string();
    assert!(
        notes.contains(&format!(
            "sample rate {fs} Hz from the preamble line `Sample rate: {fs} Hz`"
        )) && notes.contains("3 preamble lines before the table skipped"),
        "{notes}"
    );
}

/// `v` decimated by 2: a 129-tap Hann-windowed sinc low-pass (cut-off 0.2 × the old rate,
/// i.e. 0.8 × the new Nyquist frequency; unit DC gain), then every other sample.
fn decimate_by_2(v: &[f64]) -> Vec<f64> {
    let (half, m) = (64i64, 129usize);
    let h: Vec<f64> = (0..m as i64)
        .map(|k| {
            let t = (k - half) as f64;
            let sinc = if t == 0.0 {
                0.4
            } else {
                (PI * 0.4 * t).sin() / (PI * t)
            };
            sinc * (0.5 - 0.5 * (2.0 * PI * k as f64 / (m - 1) as f64).cos())
        })
        .collect();
    let gain: f64 = h.iter().sum();
    (0..v.len() / 2)
        .map(|j| {
            let c = 2 * j as i64;
            (0..m as i64)
                .map(|k| {
                    let i = c + k - half;
                    if i < 0 || i >= v.len() as i64 {
                        0.0
                    } else {
                        h[k as usize] * v[i as usize]
                    }
                })
                .sum::<f64>()
                / gain
        })
        .collect()
}

/// The README fixture `name` (channel 0) decimated by 2^k for each k of `halvings`, written
/// as float WAVs to a fresh directory; returns the directory and the files.
fn decimated_fixture(
    name: &str,
    halvings: &[u32],
) -> (std::path::PathBuf, Vec<std::path::PathBuf>) {
    use gearscope::io::{read, write_wav, ChannelSelector, WavSampleFormat};
    let src = util::fixture(&format!("diagnose/{name}.wav"));
    let rec = read(&src, &Default::default()).unwrap();
    let x = rec.signal(&ChannelSelector::Index(0)).unwrap();
    let dir = std::env::temp_dir().join(format!("gearscope-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files = halvings
        .iter()
        .map(|&k| {
            let mut y = x.samples().to_vec();
            for _ in 0..k {
                y = decimate_by_2(&y);
            }
            let out = dir.join(format!("{name}_by{}.wav", 1u32 << k));
            write_wav(
                &out,
                &[&y],
                x.fs() / f64::from(1u32 << k),
                WavSampleFormat::Float32,
            )
            .unwrap();
            out
        })
        .collect();
    (dir, files)
}

/// [`diagnose_as_xiao2020_at_1500`] of the [`decimated_fixture`]s: the JSON document.
fn diagnose_decimated(name: &str, halvings: &[u32]) -> serde_json::Value {
    let (dir, files) = decimated_fixture(name, halvings);
    let refs: Vec<&std::path::Path> = files.iter().map(|f| f.as_path()).collect();
    let o = diagnose_as_xiao2020_at_1500(&refs);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    json(&o)
}

/// The README crack fixture (generator truth: sun crack, xiao2020, 1500 r/min, fs from its
/// sidecar) decimated by 2 ([`decimate_by_2`]). Its crack lines sit near the 3rd–5th mesh
/// harmonics (1.5–2.5 kHz, fault_lattice.rs), inside the decimated record's fs/4, so it must
/// still be labelled a sun crack. With the lattice band ending at an eighth of the
/// power-of-two angle rate it was not (the band ended at 1.6 kHz).
#[test]
fn a_crack_is_found_at_half_the_sample_rate() {
    let v = diagnose_decimated("xiao2020_sun_crack", &[1, 2]);
    let r = &v[0];
    assert_eq!(
        (r["label"].as_str(), r["member"].as_str()),
        (Some("cracked"), Some("sun")),
        "{r}"
    );
    // fm = 20.08 orders × 25 Hz = 502 Hz (xiao2020 at 1500 r/min). At half the rate the band
    // ends at fs/4 = 2560 Hz, above 5·fm = 2510 Hz: no band note. At a quarter it ends at
    // 1280 Hz, and the record must say that a crack may go unseen.
    let band = |r: &serde_json::Value| r["notes"].to_string().contains("band:");
    assert!(!band(r), "{r}");
    assert!(band(&v[1]), "{}", v[1]);
}

/// The README healthy fixture (generator truth: healthy; xiao2020 at 1500 r/min, fm = 20.08
/// orders × 25 Hz = 502 Hz; fs = 20.48 kHz, so fs/2 holds 20.4 mesh harmonics) decimated by
/// 8: fs/2 = 1280 Hz holds 2.55. FM0's and the energy ratio's denominators lose the mesh
/// harmonics above the band, so against the calibration (whose records hold more than
/// `MIN_MESH_HARMONICS`) the record read as worn: ring FM0 1240 against 24, confidence 0.99,
/// measured with the rule disabled in place. It must be labelled healthy, with a note that
/// says those features were not judged; at the full rate there is no such note.
#[test]
fn a_record_with_few_mesh_harmonics_is_not_judged_on_fm0() {
    let v = diagnose_decimated("xiao2020_healthy", &[0, 3]);
    let note = |r: &serde_json::Value| r["notes"].to_string().contains("mesh band:");
    assert_eq!(v[0]["label"], "healthy", "{}", v[0]);
    assert!(!note(&v[0]), "{}", v[0]);
    let r = &v[1];
    assert_eq!(r["label"], "healthy", "{r}");
    assert!(
        note(r) && r["notes"].to_string().contains("holds 2.5 harmonics"),
        "{r}"
    );
    let judged = |f: &str| {
        r["evidence"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["feature"] == f)
    };
    assert!(
        !judged("fm0") && !judged("energy_ratio") && judged("fm4"),
        "{r}"
    );
}

/// A baseline is a reference only at its own sample rate. The README healthy fixture at its
/// rate (20.48 kHz) and decimated by 2, both diagnosed against the full-rate record as
/// baseline: the first is healthy (its own baseline), the second an error that names both
/// rates (before, it was labelled worn: ring synchronous excess 130 against 40), and the
/// batch exits 2. A baseline of records at two rates is itself an error.
#[test]
fn a_baseline_judges_records_at_its_own_sample_rate_only() {
    let (dir, files) = decimated_fixture("xiao2020_healthy", &[0, 1]);
    let (full, half) = (files[0].to_str().unwrap(), files[1].to_str().unwrap());
    let common = ["--gearbox", "xiao2020", "--rpm", "1500", "--format", "json"];
    let mut args = vec!["diagnose", full, half, "--baseline", full];
    args.extend(common);
    let o = gearscope(&args);
    let mut mixed = vec!["diagnose", full, "--baseline", full, half];
    mixed.extend(common);
    let m = gearscope(&mixed);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(o.status.code(), Some(2));
    let v = json(&o);
    assert_eq!(v[0]["label"], "healthy", "{}", v[0]);
    let e = v[1]["error"].as_str().unwrap();
    assert!(
        e.contains("recorded at 20480 Hz, this record at 10240 Hz"),
        "{e}"
    );
    assert_eq!(m.status.code(), Some(2));
    let err = String::from_utf8_lossy(&m.stderr);
    assert!(
        err.contains("sampled at 10240 Hz") && err.contains("at 20480 Hz"),
        "{err}"
    );
}

/// A misaligned sun is not a cracked one. The helicopter preset (the misalignment paper's
/// stage, DIGEST §3) at its design point, simulated with a sun shaft offset of 0.3 mm
/// (generator truth: no tooth fault, the sun misaligned) and as its healthy twin (same seed
/// and noise). An eccentric sun modulates each mesh once per turn, so its power sits in the
/// 1st- and 2nd-order sidebands of the sun rate (DIGEST §3: strong 1× and 2× components):
/// the offset record must be labelled healthy with a misalignment finding on the sun, the
/// twin healthy without one. Before the regular sidebands were set apart, the offset record
/// was labelled cracked/sun (local p 1.4e-13, from those sidebands).
#[test]
fn a_misaligned_sun_is_a_finding_not_a_crack() {
    let dir = std::env::temp_dir().join(format!("gearscope-misalign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (off, twin) = (dir.join("offset.wav"), dir.join("twin.wav"));
    for (out, fault) in [
        (&off, Some("misalign:tilt=0deg,offset=0.3mm")),
        (&twin, None),
    ] {
        let mut args = vec![
            "simulate",
            "-g",
            "helicopter",
            "--rpm",
            "1207.5",
            "--torque",
            "18737",
            "--duration",
            "2",
            "--fs",
            "25600",
            "--snr",
            "20",
            "--seed",
            "3",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(fault.iter().flat_map(|f| ["--fault", f]));
        let o = gearscope(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = diagnose_json(&[&off, &twin], &[]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let (r, t) = (&v[0], &v[1]);
    assert_eq!(
        (r["label"].as_str(), r["member"].as_str()),
        (Some("healthy"), Some("sun")),
        "{r}"
    );
    let f = r["findings"].as_array().unwrap();
    assert!(
        f.iter()
            .any(|f| f["kind"] == "misalignment" && f["member"] == "sun"),
        "{r}"
    );
    assert_eq!(t["label"], "healthy", "{t}");
    assert!(t["findings"].as_array().unwrap().is_empty(), "{t}");
}

/// A parallel 25/67 pair (pinion at 30 Hz, fs 25.6 kHz, 20 s, 20 dB): mesh harmonics
/// 1, 0.45, 0.2, 0.1, 0.05 amplitude-modulated by ordinary run-out — 5 %, 1 % and 0.5 % at
/// 1×, 2× and 3× the pinion's rate, 4 % at the gear's. That is a narrow sideband family, the
/// signature of an eccentric or misaligned shaft (Randall 1982), and no tooth fault: the
/// record must be healthy with a misalignment finding on the pinion, its 3rd-order
/// sidebands shown but not judged. Before the narrow-family rule it was labelled cracked at
/// confidence 1.000 (sideband p 2e-15, fault lines p 5e-4) against the simulator's
/// calibration, whose gears have no run-out. The same record with one pinion tooth's mesh
/// dipping by 25 % for about a tooth's passage (a local fault: a wide, flat family) must
/// still be cracked on the pinion.
#[test]
fn run_out_is_a_finding_and_a_local_fault_beside_it_is_still_a_crack() {
    use gearscope::io::{write_wav, WavSampleFormat};
    let dir = std::env::temp_dir().join(format!("gearscope-runout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("pair.toml");
    std::fs::write(
        &toml,
        "name = \"pair25x67\"\nsource = \"test\"\n[[stage]]\nkind = \"parallel\"\n\
         driver = 25\ndriven = 67\nmodule_mm = 2.0\nface_width_mm = 20.0\n",
    )
    .unwrap();
    let (fs, f1, z1, z2) = (25_600.0, 30.0, 25.0, 67.0);
    let record = |local: bool, seed: u64| -> Vec<f64> {
        let mut rng = Rng::new(seed);
        let x: Vec<f64> = (0..(20.0 * fs) as usize)
            .map(|i| {
                let t = i as f64 / fs;
                let (p1, p2) = (2.0 * PI * f1 * t, 2.0 * PI * f1 * z1 / z2 * t);
                let am = 1.0
                    + 0.05 * (p1 + 0.3).cos()
                    + 0.01 * (2.0 * p1).cos()
                    + 0.005 * (3.0 * p1 + 1.0).cos()
                    + 0.04 * (p2 + 1.1).cos();
                let mesh: f64 = [1.0, 0.45, 0.2, 0.1, 0.05]
                    .iter()
                    .enumerate()
                    .map(|(l, a)| {
                        let k = (l + 1) as f64;
                        a * (k * z1 * p1 + 0.4 * k).cos()
                    })
                    .sum();
                let dip = if local {
                    let ph = (f1 * t).fract();
                    1.0 - 0.25 * (-0.5 * ((ph - 0.5) / (0.6 / z1)).powi(2)).exp()
                } else {
                    1.0
                };
                am * dip * mesh
            })
            .collect();
        let power = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        let sd = (power / 100.0).sqrt();
        x.iter().map(|v| v + sd * rng.normal()).collect()
    };
    let (healthy, local) = (dir.join("runout.wav"), dir.join("runout_tooth.wav"));
    for (path, is_local) in [(&healthy, false), (&local, true)] {
        let x = record(is_local, 11);
        write_wav(path, &[x.as_slice()], fs, WavSampleFormat::Float32).unwrap();
    }
    let o = diagnose_json(
        &[&healthy, &local],
        &["--gearbox", toml.to_str().unwrap(), "--rpm", "1800"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let (h, c) = (&v[0], &v[1]);
    assert_eq!(h["label"], "healthy", "{h}");
    assert!(
        h["findings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["kind"] == "misalignment" && f["member"] == "pinion"),
        "{h}"
    );
    assert!(
        h["evidence"].as_array().unwrap().iter().any(|e| e["owner"]
            .as_str()
            .is_some_and(|o| o.ends_with("pinion"))
            && e["feature"] == "sideband"
            && e["points_to"] == gearscope::diagnose::NARROW_FAMILY),
        "{h}"
    );
    assert_eq!(
        (c["label"].as_str(), c["member"].as_str()),
        (Some("cracked"), Some("pinion")),
        "{c}"
    );
}

/// Noise-free simulations (`simulate` without `--snr`, as a CI pipeline may run it) are
/// cleaner than every calibration record: the healthy ones must be healthy, the cracked one
/// cracked. Before the dither rule (`diagnose::dither_to`) the healthy xiao2020 and dds
/// records were cracked (sun sideband lines 80–94 dB above a float32 floor); the library
/// call without the calibration's `snr_db_max` shows the rule is what labels them.
#[test]
fn noise_free_simulations_are_judged_at_the_calibrations_top_snr() {
    use gearscope::diagnose::{calibration, diagnose_with, setup, Speed};
    let dir = std::env::temp_dir().join(format!("gearscope-noisefree-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("xiao2020", "1500", "10", None, "healthy"),
        ("dds", "2000", "6", None, "healthy"),
        (
            "xiao2020",
            "1500",
            "30",
            Some("crack:member=sun,depth=2.0mm,angle=60deg"),
            "cracked",
        ),
    ];
    let mut files = Vec::new();
    for (i, (g, rpm, torque, fault, _)) in cases.iter().enumerate() {
        let out = dir.join(format!("case{i}.wav"));
        let mut args = vec![
            "simulate",
            "-g",
            g,
            "--rpm",
            rpm,
            "--torque",
            torque,
            "--duration",
            "3",
            "--fs",
            "20480",
            "--seed",
            "22",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(fault.iter().flat_map(|f| ["--fault", f]));
        let o = gearscope(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        files.push(out);
    }
    let refs: Vec<&std::path::Path> = files.iter().map(|f| f.as_path()).collect();
    let o = diagnose_json(&refs, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    for (d, c) in v.as_array().unwrap().iter().zip(&cases) {
        assert_eq!(d["label"], c.4, "{d}");
        let notes = d["notes"].to_string();
        assert!(
            notes.contains("SNR: the record's is") && notes.contains("40 dB"),
            "{d}"
        );
    }
    // The healthy xiao2020 record without the rule.
    let rec = gearscope::io::read(&files[0], &Default::default()).unwrap();
    let sig = rec
        .signal(&gearscope::io::ChannelSelector::Index(0))
        .unwrap();
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let mut p = Planner::new();
    let st = setup(&mut p, &sig, Some(&g), Some(&Speed::Rpm(1500.0)), None).unwrap();
    let mut cal = calibration().unwrap();
    assert_eq!(cal.snr_db_max, Some(40.0));
    cal.snr_db_max = None;
    let raw = diagnose_with(&mut p, &sig, &st, &cal, None).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_ne!(raw.label, "healthy", "{raw:?}");
}

/// A multistage gearbox's slow shafts fill every bin of the SNR estimate's 4096-point PSD
/// with line leakage: noise-free healthy dds records at `simulate`'s defaults (51.2 kHz,
/// nominal load) read 38.8 dB there, were not dithered, and were labelled worn at 0.997–0.999
/// (1 s and 2 s at 2000 r/min) — cracked/sun at 1.000 for 8 s. The resolved floor
/// (`diagnose::estimate_snr_resolved`) sees the leakage for what it is: they are healthy, and
/// the note says why they were dithered.
#[test]
fn a_noise_free_multistage_record_is_dithered_by_its_resolved_floor() {
    let dir = std::env::temp_dir().join(format!("gearscope-leakage-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for dur in ["1", "2"] {
        let out = dir.join(format!("dds{dur}.wav"));
        let o = gearscope(&[
            "simulate",
            "-g",
            "dds",
            "--rpm",
            "2000",
            "--duration",
            dur,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        files.push(out);
    }
    let refs: Vec<&std::path::Path> = files.iter().map(|f| f.as_path()).collect();
    let o = diagnose_json(&refs, &[]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for d in json(&o).as_array().unwrap() {
        assert_eq!(d["label"], "healthy", "{d}");
        let notes = d["notes"].to_string();
        assert!(notes.contains("leakage of its lines"), "{notes}");
    }
}

/// A sidecar that is there but unusable says so: before, it was ignored in silence, and a
/// record whose sidecar was truncated went to blind mode, whose refusal did not name it.
/// The one-line cause now leads with the sidecar's problem; with the machine and speed on
/// the command line the record is diagnosed and the problem is a note.
#[test]
fn an_unusable_sidecar_is_named_not_ignored() {
    let dir = std::env::temp_dir().join(format!("gearscope-sidecar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let wav = util::fixture("diagnose/xiao2020_healthy.wav");
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(wav.with_extension("json")).unwrap()).unwrap();
    let text = side.to_string();
    let mut with_string_rpm = side.clone();
    with_string_rpm["rpm"] = serde_json::json!("1500");
    let mut with_bad_gearbox = side.clone();
    with_bad_gearbox["gearbox_description"]["stage"][0]["sun"] = serde_json::json!(0);
    let cases: [(&str, String, &str); 3] = [
        (
            "truncated",
            text[..text.len() / 2].to_string(),
            "does not parse",
        ),
        (
            "string_rpm",
            with_string_rpm.to_string(),
            "`rpm` is \"1500\"",
        ),
        (
            "bad_gearbox",
            with_bad_gearbox.to_string(),
            "`gearbox_description` is not a valid gearbox",
        ),
    ];
    for (name, json_text, says) in &cases {
        let rec = dir.join(format!("{name}.wav"));
        std::fs::copy(&wav, &rec).unwrap();
        std::fs::write(rec.with_extension("json"), json_text).unwrap();
        let o = gearscope(&["diagnose", rec.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let out = String::from_utf8_lossy(&o.stdout);
        let line = out.lines().find(|l| l.contains("ERROR")).unwrap_or("");
        assert!(
            line.contains(&format!("sidecar {}", rec.with_extension("json").display()))
                && line.contains(says),
            "{name}: {out}"
        );
        // Given on the command line, machine and speed need no sidecar.
        let o = diagnose_as_xiao2020_at_1500(&[&rec]);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let d = &json(&o)[0];
        assert_eq!(d["label"], "healthy", "{name}: {d}");
        let notes = d["notes"].as_array().unwrap();
        assert!(
            notes.iter().any(|n| n.as_str().unwrap().contains(says)),
            "{name}: {d}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The diagnosis of simulation `cfg`'s housing channel against the simulator calibration,
/// at the speed it was simulated at.
fn diagnose_simulated(cfg: &gearscope::sim::SimulationConfig) -> gearscope::diagnose::Diagnosis {
    diagnose_simulated_plus(cfg, |_| {})
}

/// [`diagnose_simulated`] with `add` applied to the housing channel first.
fn diagnose_simulated_plus(
    cfg: &gearscope::sim::SimulationConfig,
    add: impl Fn(&mut [f64]),
) -> gearscope::diagnose::Diagnosis {
    use gearscope::diagnose::{calibration, diagnose_with, setup, Speed};
    let sim = gearscope::sim::simulate(cfg, &mut |_| {}).unwrap();
    let mut x = sim.channels[0].clone();
    add(&mut x);
    let sig = Signal::named("housing_accel", x, cfg.fs, Unit::MetrePerSecondSquared).unwrap();
    let mut p = Planner::new();
    let speed = Speed::Rpm(cfg.rpm);
    let st = setup(&mut p, &sig, Some(&cfg.gearbox), Some(&speed), None).unwrap();
    diagnose_with(&mut p, &sig, &st, &calibration().unwrap(), None).unwrap()
}

/// A healthy dds record at 35.6 dB (`validate --seed 4 --snr=25:40`, case 0): its stage-1
/// pinion's 3rd-order sideband about 2·fm lies 0.0014 orders from the planetary stage's healthy
/// line 24·fm₃ + 4·fc (kinematics of the draw). Read as the pinion's, that line made the record
/// cracked, member pinion (sideband −log₁₀ p 294); a sideband on another member's healthy line
/// is left out, as the fault lattice leaves such bins out, and the record is healthy, as drawn.
#[test]
fn a_sideband_on_another_stages_healthy_line_is_not_a_crack() {
    use gearscope::diagnose::{draw_case, GeometryPool};
    let (cfg, truth) = draw_case(4, 0, (25.0, 40.0), &GeometryPool::Mixed).unwrap();
    assert_eq!(
        (truth.gearbox.as_str(), truth.label.as_str()),
        ("dds", "healthy")
    );
    let d = diagnose_simulated(&cfg);
    assert_eq!(d.label, "healthy", "{d:?}");
}

/// A ring crack shows as the planet-pass comb m·N·fc between the mesh harmonics
/// (`gearscope::diagnose::RING_WINDOW_REACH`): the drawn case `validate --seed 3
/// --snr=25:40` #127 (xiao2020, ring crack 1.75 mm, 31.3 dB) is a ring crack by the
/// generator's truth, and its healthy twin (same seed, no fault) is healthy. Before the comb
/// was tested the crack was labelled healthy (local p 1).
#[test]
fn a_ring_crack_is_found_on_its_comb_and_its_healthy_twin_is_not() {
    use gearscope::diagnose::{draw_case, GeometryPool};
    let (cfg, truth) = draw_case(3, 127, (25.0, 40.0), &GeometryPool::Mixed).unwrap();
    assert_eq!(
        (
            truth.gearbox.as_str(),
            truth.label.as_str(),
            truth.member.as_str()
        ),
        ("xiao2020", "cracked", "ring")
    );
    let mut twin = cfg.clone();
    twin.faults.clear();
    for (c, label, member) in [(&cfg, "cracked", "ring"), (&twin, "healthy", "")] {
        let d = diagnose_simulated(c);
        assert_eq!(
            (d.label.as_str(), d.member.as_str()),
            (label, member),
            "{d:?}"
        );
    }
}

/// The paper's sun crack (xiao2020, 1.8 mm at 60°, 1000 r/min; DIGEST §1) at 30 dB, 3 s.
/// The simulator has no bearing defect, yet the crack's envelope lines (9·f_rel = 107.58 Hz,
/// f_rel = fs − fc, found for BPFI + fs = 106.67 Hz; 6·f_rel + 4·fc = 90.57 Hz for BPFI
/// = 90.00 Hz) made an inner-race finding on the sun's bearing, p 8e-86. With the sun's
/// envelope lattice set aside (`gearscope::diagnose::GearEnvelopeLattice`) there is no
/// bearing finding, and a note says why.
fn paper_sun_crack(duration_s: f64) -> gearscope::sim::SimulationConfig {
    let mut cfg =
        gearscope::sim::SimulationConfig::new(gearscope::gearbox::preset("xiao2020").unwrap());
    cfg.rpm = 1000.0;
    cfg.torque_nm = 30.0;
    cfg.duration_s = duration_s;
    cfg.fs = 25_600.0;
    cfg.snr_db = Some(30.0);
    cfg.seed = 5;
    cfg.faults = vec!["crack:member=sun,depth=1.8mm,angle=60deg".parse().unwrap()];
    cfg
}

#[test]
fn a_sun_cracks_envelope_lines_are_not_a_bearing_finding() {
    let d = diagnose_simulated(&paper_sun_crack(3.0));
    assert_eq!(
        (d.label.as_str(), d.member.as_str()),
        ("cracked", "sun"),
        "{d:?}"
    );
    assert!(
        d.findings.iter().all(|f| f.kind != "bearing"),
        "{:?}",
        d.findings
    );
    assert!(
        d.notes
            .iter()
            .any(|n| n.starts_with("bearing: inner race") && n.contains("sun's fault lattice")),
        "{:?}",
        d.notes
    );
}

/// A real inner-race defect beside the same crack (10 s record) is still found at BPFI: an
/// impulse train at BPFI = 4.5·(1 + 12/60)·fs = 90.000 Hz (xiao2020's bearing, oracles.md
/// bearing frequencies) with 0.5 % random spacing (slip), each impulse a 6 kHz resonance
/// decaying at 800 s⁻¹, amplitude-modulated at the shaft rate (an inner race turning through
/// the load zone), 28 dB under the record. Its lines lie off the sun's lattice (the nearest
/// point to 90.000 Hz, 6·f_rel + 4·fc = 90.57 Hz, is 5.7 bins away), so the mask leaves them;
/// the kurtogram's best band is the crack's (0–200 Hz), and the defect is found in the best
/// band disjoint from it, 5867–6400 Hz (at this amplitude it was missed when only the best
/// band was searched; the same band with jitter seeds 1, 2, 3).
#[test]
fn a_bearing_defect_beside_a_gear_crack_is_still_found() {
    let cfg = paper_sun_crack(10.0);
    let (fs, shaft) = (cfg.fs, cfg.rpm / 60.0);
    let bpfi = 4.5 * (1.0 + 12.0 / 60.0) * shaft;
    let d = diagnose_simulated_plus(&cfg, |x| {
        let mut rng = Rng::new(1);
        let mut t = 0.01;
        while t < x.len() as f64 / fs {
            let k0 = (t * fs) as usize;
            let a = 2.0 * 0.5 * (1.0 + (2.0 * PI * shaft * t).cos());
            for (i, v) in x[k0..].iter_mut().take(400).enumerate() {
                let tt = i as f64 / fs;
                *v += a * (-800.0 * tt).exp() * (2.0 * PI * 6000.0 * tt).sin();
            }
            t += (1.0 + 0.005 * rng.normal()) / bpfi;
        }
    });
    assert_eq!(
        (d.label.as_str(), d.member.as_str()),
        ("cracked", "sun"),
        "{d:?}"
    );
    let f = d
        .findings
        .iter()
        .find(|f| f.kind == "bearing")
        .unwrap_or_else(|| panic!("{:?} {:?}", d.findings, d.notes));
    assert!(f.what.starts_with("inner race (BPFI)"), "{f:?}");
    assert!((f.found.unwrap() - bpfi).abs() < 0.2, "{f:?}");
}

/// A healthy dds record (1800 r/min, seed 21, default load) shorter than the calibration's:
/// at 3 s and 40 dB its stage-3 planet's TSA holds 6 periods, the calibration's dds planets
/// 13–21, and its FM4 was 3.62 against the calibration's 1.87 (2.43 with 6 s): labelled
/// cracked/planet. At 1 s (`simulate`'s default length) the ring has no whole period and the
/// record was refused (TooShort). Both are healthy now, with the TSA indicators of the short
/// members unjudged and a note naming them (`gearscope::diagnose::TSA_INDICATORS`). The
/// counts follow from the kinematics: the planet turns relative to its carrier at
/// 2.819 Hz × 1800/2400 = 2.114 Hz (DIGEST §2), so ⌊3 s × 2.114⌋ = 6 and ⌊1 s × 2.114⌋ = 2;
/// the calibration's slowest dds case (1894 r/min, 6 s) holds ⌊6 × 2.225⌋ = 13.
#[test]
fn a_record_shorter_than_the_calibrations_is_judged_on_what_it_holds() {
    for (seconds, snr, planet) in [
        (3.0, 40.0, "stage3.planet 6 of 13"),
        (1.0, 30.0, "stage3.planet 2 of 13"),
    ] {
        let mut cfg =
            gearscope::sim::SimulationConfig::new(gearscope::gearbox::preset("dds").unwrap());
        cfg.rpm = 1800.0;
        cfg.torque_nm = gearscope::sim::nominal_torque_nm(&cfg.gearbox);
        cfg.duration_s = seconds;
        cfg.fs = 25_600.0;
        cfg.snr_db = Some(snr);
        cfg.seed = 21;
        let d = diagnose_simulated(&cfg);
        assert_eq!(d.label, "healthy", "{seconds} s: {d:?}");
        let note = d
            .notes
            .iter()
            .find(|n| n.starts_with("TSA: "))
            .unwrap_or_else(|| panic!("{:?}", d.notes));
        assert!(note.contains(planet), "{note}");
        // No TSA indicator of a listed member is evidence.
        for e in &d.evidence {
            let listed = note.contains(&format!("{} ", e.owner));
            assert!(
                !(listed && gearscope::diagnose::TSA_INDICATORS.contains(&e.feature.as_str())),
                "{e:?}"
            );
        }
    }
}

/// A healthy 1 s dds record at 1000 r/min (30 dB, seed 5): its planetary stage's carrier
/// turns at 0.4229 Hz (kinematics: 16.667 Hz × 29/100 × 36/90 × 28/128), so the ±fc/2 floor
/// about its sub-harmonics fm/2, fm/3 (fm = 42.29 Hz) spans 0.42 of the record's 1 Hz bins:
/// no floor. Before, the line over an empty floor (the smallest float) made "subharmonic"
/// 5.6·10²¹⁰ and the record worn at p 10⁻²²²; now that feature is not measured and the
/// record is healthy.
#[test]
fn a_subharmonic_without_a_floor_is_not_measured() {
    let mut cfg = gearscope::sim::SimulationConfig::new(gearscope::gearbox::preset("dds").unwrap());
    cfg.rpm = 1000.0;
    cfg.torque_nm = gearscope::sim::nominal_torque_nm(&cfg.gearbox);
    cfg.duration_s = 1.0;
    cfg.fs = 25_600.0;
    cfg.snr_db = Some(30.0);
    cfg.seed = 5;
    let d = diagnose_simulated(&cfg);
    assert_eq!(d.label, "healthy", "{d:?}");
    let sub = d
        .evidence
        .iter()
        .find(|e| e.owner == "stage3" && e.feature == "subharmonic")
        .unwrap_or_else(|| panic!("{:?}", d.evidence));
    assert!(sub.value.is_nan() && sub.p_value == 1.0, "{sub:?}");
}

/// [`MIN_MESH_HARMONICS`] stands for the calibration's coverage: every one of its cases
/// (`calibrate --cases 60 --seed 2026 --snr=-5:40`, as `tools/gen_calibration.sh`; case i is
/// draw 3i) holds more mesh harmonics of each stage below fs/2 than the bound, computed from
/// the drawn gearbox's kinematics (mesh order × input speed) and sample rate.
#[test]
fn every_calibration_record_holds_more_mesh_harmonics_than_the_bound() {
    use gearscope::diagnose::MIN_MESH_HARMONICS;
    use gearscope::diagnose::{draw_case, gear_members, mesh_harmonics, GeometryPool};
    let mut fewest = f64::INFINITY;
    for i in 0..60 {
        let (cfg, truth) = draw_case(2026, 3 * i, (-5.0, 40.0), &GeometryPool::Mixed).unwrap();
        assert_eq!(truth.label, "healthy");
        let meshes: Vec<f64> = gear_members(&cfg.gearbox)
            .unwrap()
            .iter()
            .map(|m| m.mesh_order)
            .collect();
        for h in mesh_harmonics(cfg.fs, cfg.rpm / 60.0, &meshes) {
            fewest = fewest.min(h);
        }
    }
    assert!(fewest > MIN_MESH_HARMONICS, "{fewest}");
}

#[test]
fn bad_arguments_exit_2_naming_the_parameter() {
    let good = util::fixture("diagnose/xiao2020_healthy.wav");
    let g = good.to_str().unwrap();
    for (args, needle) in [
        (vec!["diagnose", g, "--rpm=-5"], "rpm"),
        (vec!["diagnose", g, "--gearbox", "nope"], "nope"),
        (
            vec!["diagnose", g, "--segments", "0", "--baseline", g],
            "segments",
        ),
        (vec!["validate", "--snr", "5:1"], "snr"),
    ] {
        let o = gearscope(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

/// The harness on a few cases: labels cycle healthy / cracked / worn, the confusion matrix
/// accounts for every case, accuracies are fractions, and the run is deterministic.
#[test]
fn validate_accounts_for_every_case_and_is_deterministic() {
    // Against the calibration, and against a simulated baseline of each case's machine.
    for extra in [None, Some("--baseline")] {
        let mut args = vec![
            "validate", "--cases", "6", "--seed", "9", "--snr", "0:20", "--format", "json",
        ];
        args.extend(extra);
        let a = gearscope(&args);
        assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
        let v = json(&a);
        let total: u64 = v["confusion"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_u64().unwrap()))
            .sum();
        assert_eq!(total + v["errors"].as_u64().unwrap(), 6);
        for (i, row) in v["confusion"].as_array().unwrap().iter().enumerate() {
            let n: u64 = row
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .sum();
            assert_eq!(n, 2, "row {i}: two cases of each label");
        }
        // Each label follows the rule from its adjusted p-values (α = 0.01; the stronger
        // group when both are significant).
        for c in v["cases"].as_array().unwrap() {
            let (l, w) = (
                c["local_p"].as_f64().unwrap(),
                c["wear_p"].as_f64().unwrap(),
            );
            let want = if l < ALPHA && l <= w {
                "cracked"
            } else if w < ALPHA {
                "worn"
            } else {
                "healthy"
            };
            assert_eq!(c["label"], want, "{c}");
        }
        let reference = v["reference"].as_str().unwrap();
        assert_eq!(
            reference.contains("simulated healthy baseline of the same machine"),
            extra.is_some(),
            "{reference}"
        );
        // The AUCs over the case list: P(score₊ > score₋) + ½ P(tie).
        let cases = v["cases"].as_array().unwrap();
        let scores = |label: Option<&str>, key: &str, not: bool| -> Vec<f64> {
            cases
                .iter()
                .filter(|c| label.is_none_or(|l| (c["truth"]["label"] == l) != not))
                .map(|c| c[key].as_f64().unwrap())
                .collect()
        };
        // `roc_auc` is checked against a count by hand (`roc_auc_matches_a_brute_force_count`);
        // here what is checked is which cases each AUC is over.
        let crack = scores(Some("cracked"), "local_score", false);
        for (key, negatives) in [
            ("auc_crack", scores(Some("cracked"), "local_score", true)),
            (
                "auc_crack_vs_healthy",
                scores(Some("healthy"), "local_score", false),
            ),
        ] {
            let want = roc_auc(&crack, &negatives);
            assert!((v[key].as_f64().unwrap() - want).abs() < 1e-12, "{key}");
        }
        let worn = scores(Some("worn"), "wear_score", false);
        let healthy = scores(Some("healthy"), "wear_score", false);
        assert!((v["auc_wear"].as_f64().unwrap() - roc_auc(&worn, &healthy)).abs() < 1e-12);
        // The healthy-findings count is over the healthy case list; a simulated healthy
        // case has no misalignment, so there is none.
        let with = cases
            .iter()
            .filter(|c| c["truth"]["label"] == "healthy" && c["findings"] != serde_json::json!([]))
            .count();
        let h = &v["healthy_findings"];
        assert_eq!(
            (h[0].as_u64(), h[1].as_u64()),
            (Some(with as u64), Some(2)),
            "{h}"
        );
        assert_eq!(with, 0);
        let b = gearscope(&args);
        assert_eq!(a.stdout, b.stdout, "same seed, same report");
    }
}

/// Discrete tones are no bearing fault: healthy xiao2020 records (1500 r/min, 4 s, 20 dB,
/// seeds 1–3) with a tone comb added — 37.3 Hz and 6 harmonics (a neighbouring machine) at
/// 30 % of the record's RMS, or 50 Hz and 9 harmonics (mains) at 100 % — have no bearing
/// finding. The envelope of a band holding several tones holds their difference
/// frequencies; before the pre-whitening and the band rule the tone records had a
/// rolling-element finding (2·BSF = 120 Hz expected, 119.45 Hz found, p 4·10⁻¹¹ for seed 1,
/// in the band 133–267 Hz) and the mains records an inner-race one (band 267–533 Hz).
#[test]
fn tones_added_to_a_healthy_record_are_no_bearing_finding() {
    let comb = |f0: f64, harmonics: usize, level: f64| {
        move |x: &mut [f64]| {
            let fs = 25_600.0;
            let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
            let tone: Vec<f64> = (0..x.len())
                .map(|i| {
                    let t = i as f64 / fs;
                    (1..=harmonics)
                        .map(|h| (2.0 * PI * f0 * h as f64 * t + h as f64).sin() / h as f64)
                        .sum()
                })
                .collect();
            let trms = (tone.iter().map(|v| v * v).sum::<f64>() / tone.len() as f64).sqrt();
            for (v, t) in x.iter_mut().zip(&tone) {
                *v += level * rms / trms * t;
            }
        }
    };
    for seed in 1..=3 {
        let mut cfg = xiao2020_at_1200_rpm(4.0);
        cfg.rpm = 1500.0;
        cfg.snr_db = Some(20.0);
        cfg.seed = seed;
        for (what, d) in [
            (
                "37.3 Hz comb",
                diagnose_simulated_plus(&cfg, comb(37.3, 7, 0.3)),
            ),
            (
                "mains comb",
                diagnose_simulated_plus(&cfg, comb(50.0, 10, 1.0)),
            ),
        ] {
            assert!(
                d.findings.is_empty(),
                "seed {seed}, {what}: {:?}",
                d.findings
            );
        }
    }
}

/// A coloured background is not wear: healthy xiao2020 records (1500 r/min, 4 s, 20 dB,
/// seeds 1–3) with Gaussian noise band-pass filtered to 2–4 kHz (4th-order Butterworth,
/// zero phase) added at the record's own RMS — a structural resonance lifting the sensor
/// noise — are healthy against the calibration. Before, each was worn at confidence 0.998:
/// the SNR estimate took the noise for white (one median over the band read 0 dB as 20 dB,
/// so the synchronous excess was judged against 20 dB statistics), and the floor colour,
/// which a sensor path colours on every real machine, was judged against simulations with
/// white noise (`calibration::PATH_DEPENDENT`).
#[test]
fn coloured_background_noise_is_not_wear() {
    use gearscope::filter::{butter, sosfiltfilt, BType};
    let sos = butter(4, &[2000.0, 4000.0], BType::Bandpass, 25_600.0).unwrap();
    for seed in 1..=3 {
        let mut cfg = xiao2020_at_1200_rpm(4.0);
        cfg.rpm = 1500.0;
        cfg.snr_db = Some(20.0);
        cfg.seed = seed;
        let d = diagnose_simulated_plus(&cfg, |x: &mut [f64]| {
            let mut rng = Rng::new(100 + seed);
            let g: Vec<f64> = (0..x.len()).map(|_| rng.normal()).collect();
            let n = sosfiltfilt(&sos, &g).unwrap();
            let rms = |v: &[f64]| (v.iter().map(|a| a * a).sum::<f64>() / v.len() as f64).sqrt();
            let k = rms(x) / rms(&n);
            for (v, e) in x.iter_mut().zip(&n) {
                *v += k * e;
            }
        });
        assert_eq!(d.label, "healthy", "seed {seed}: {:?}", &d.evidence[..3]);
    }
}

/// The bearing analysis's false-finding rate on white noise is its nominal α = 0.01 per
/// record: 200 records of 3 s at 12 kHz, judged for a 6205 bearing at 1797 r/min (CWRU's),
/// may have 2 findings on average and more than 6 with probability < 0.005 (binomial).
/// Measured before the two-sided floor and the exact small-floor p-value: 30 of 200 (and 21
/// of 200 numpy draws through the CLI, all at the cage rate, 11.9 Hz, low in the envelope
/// spectrum of the kurtogram's narrow bands; 2 of those 200 now).
#[test]
fn white_noise_has_bearing_findings_at_the_nominal_rate() {
    use gearscope::diagnose::bearing_findings;
    let g = gearscope::gearbox::preset("6205").unwrap();
    let kin = gearscope::gearbox::Kinematics::compute(&g, 1797.0 / 60.0).unwrap();
    let mut p = Planner::new();
    let mut found = Vec::new();
    for seed in 0..200 {
        let mut rng = Rng::new(1000 + seed);
        let x: Vec<f64> = (0..36_000).map(|_| rng.normal()).collect();
        let s = Signal::new(x, 12_000.0, Unit::MetrePerSecondSquared).unwrap();
        let (f, _) = bearing_findings(&mut p, &s, &kin, None).unwrap();
        if !f.is_empty() {
            found.push((seed, f[0].what.clone()));
        }
    }
    assert!(found.len() <= 6, "{} of 200: {found:?}", found.len());
}

#[test]
fn cwru_bearing_findings_on_the_right_race() {
    let Some(d) = util::shared_data() else { return };
    let cwru = d.join("cwru");
    // (file, channel, fs, expected race). normal_0 is 48 kHz (data README).
    for (file, ch, fs, race) in [
        ("IR007_0.mat", "X105_DE_time", "12000", Some("inner race")),
        ("OR007@6_0.mat", "X130_DE_time", "12000", Some("outer race")),
        ("normal_0.mat", "X097_DE_time", "48000", None),
    ] {
        let p = cwru.join(file);
        let o = gearscope(&[
            "diagnose",
            p.to_str().unwrap(),
            "--gearbox",
            "6205",
            "--channel",
            ch,
            "--fs",
            fs,
            "--format",
            "json",
        ]);
        assert!(
            o.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v = json(&o);
        let r = &v[0];
        assert_eq!(r["label"], "healthy", "{file}: no gears, no gear fault");
        let findings = r["findings"].as_array().unwrap();
        match race {
            Some(race) => {
                assert_eq!(findings.len(), 1, "{file}: {findings:?}");
                assert!(
                    findings[0]["what"].as_str().unwrap().contains(race),
                    "{file}"
                );
                assert_eq!(r["member"], "bearing");
            }
            None => assert!(findings.is_empty(), "{file}: {findings:?}"),
        }
    }
}

/// Blind mode on the SpectraQuest gearbox (no gearbox, no sample rate): the mesh-like line
/// must be the one the data README measured on a1 (0.07419 cycles/sample, within 0.5 %), and
/// the shaft a common period of it whose harmonics the README lists in the envelope
/// (multiples of 0.000929). Without a baseline the labels are reported, not asserted (see the
/// issue notes). Against the healthy 0 %-load baseline every broken-tooth file must be
/// flagged (the files' ground truth: a broken tooth, data README) — the kind of fault and the
/// healthy files at other loads are reported only (the sideband features grow with load).
#[test]
fn spectraquest_blind_structure_matches_the_measured_lines() {
    let Some(d) = util::shared_data() else { return };
    let base = d.join("spectraquest/Healthy/h30hz0.csv");
    let mut files: Vec<String> = Vec::new();
    for sub in ["Healthy", "BrokenTooth"] {
        let mut v: Vec<_> = std::fs::read_dir(d.join("spectraquest").join(sub))
            .unwrap()
            .map(|e| e.unwrap().path().display().to_string())
            .collect();
        v.sort();
        files.extend(v);
    }
    let mut args: Vec<&str> = vec!["diagnose"];
    args.extend(files.iter().map(|s| s.as_str()));
    args.extend(["--format", "json"]);
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    for r in v.as_array().unwrap() {
        let notes: Vec<&str> = r["notes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap())
            .collect();
        let mesh_note = notes.iter().find(|n| n.contains("mesh-like line")).unwrap();
        let fm: f64 = mesh_note
            .split_whitespace()
            .find_map(|w| w.parse::<f64>().ok().filter(|x| *x < 1.0))
            .unwrap();
        assert!((fm / 0.07419 - 1.0).abs() < 0.005, "{}: fm {fm}", r["file"]);
        println!(
            "{} (no baseline): {} {:.3}",
            r["file"], r["label"], r["confidence"]
        );
    }
    let mut args: Vec<&str> = vec!["diagnose"];
    args.extend(files.iter().map(|s| s.as_str()));
    args.extend(["--baseline", base.to_str().unwrap(), "--format", "json"]);
    let o = gearscope(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for r in json(&o).as_array().unwrap() {
        let file = r["file"].as_str().unwrap();
        let label = r["label"].as_str().unwrap();
        println!("{file} (baseline h30hz0): {label} {:.3}", r["confidence"]);
        if file.contains("BrokenTooth") {
            assert_ne!(label, "healthy", "{file}: broken tooth not flagged");
        }
    }
}

/// The committed calibration is what `tools/gen_calibration.sh` produces from this code:
/// regenerated here (every draw is seeded). On the machine that generated it the bytes are
/// identical; across machines a libm may differ in the last ulp, so the statistics are
/// compared to 1e-9 relative and the counts exactly.
#[test]
fn committed_calibration_regenerates_bit_exactly() {
    let out = std::env::temp_dir().join(format!("gearscope_cal_{}.json", std::process::id()));
    let o = gearscope(&[
        "calibrate",
        "--cases",
        "60",
        "--seed",
        "2026",
        "--snr=-5:40",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fresh = std::fs::read(&out).unwrap();
    let _ = std::fs::remove_file(&out);
    let committed = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/diagnose/calibration_v1.json"
    ))
    .unwrap();
    let parse = |b: &[u8]| serde_json::from_slice::<Reference>(b).unwrap();
    let (f, c) = (parse(&fresh), parse(&committed));
    assert_eq!(f.stats.len(), c.stats.len());
    for ((kf, sf), (kc, sc)) in f.stats.iter().zip(&c.stats) {
        assert_eq!(kf, kc);
        assert_eq!(sf.n, sc.n, "{kf}");
        for (a, b) in [(sf.mean, sc.mean), (sf.sd, sc.sd)] {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
                "{kf}: {a} vs {b}: calibration_v1.json is stale, run tools/gen_calibration.sh"
            );
        }
    }
}

/// The harness's floor (issue 7: "the test suite runs a small version with floors"): against
/// a simulated baseline of each case's machine, 30 cases of the default seed separate worn
/// from healthy better than chance at the 1 % level. With 10 worn and 10 healthy cases the
/// exact Mann–Whitney null gives P(AUC ≥ 0.81) = 0.0093 and P(AUC ≥ 0.80) = 0.0116 (exact
/// recursion over C(20, 10) rankings; scipy 1.17.1 `mannwhitneyu(method="exact")` gives
/// 0.0116 at U = 80). Cracks have no floor: their signature is below the noise (README).
#[test]
fn validate_against_machine_baselines_finds_wear_better_than_chance() {
    let o = gearscope(&[
        "validate",
        "--cases",
        "30",
        "--seed",
        "1",
        "--baseline",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let auc = v["auc_wear"].as_f64().unwrap();
    assert!(auc >= 0.81, "wear AUC {auc}: {}", v["confusion"]);
    // And the healthy cases are not bought with false alarms: at most 2 of 10 flagged
    // (P(≥ 3 of 10) = 1.1e-4 at the nominal family-wise 1 % per case, 6e-3 at the 4 of 100
    // measured on the 300-case run).
    assert!(
        v["confusion"][0][0].as_u64().unwrap() >= 8,
        "{}",
        v["confusion"]
    );
}

/// A healthy xiao2020 at 2000 r/min (noise-free, 3 s: 3·fm = 2008 Hz on its 2003.5 Hz
/// translational mode) has been labelled cracked/sun on its sun NA4 for every seed: the
/// planet-pass sidebands the resonance lifts are not synchronous with the sun and leak into
/// its TSA as an impulse at the seam. Truth (the simulator's) is healthy: the record is
/// either labelled so or its `cracked` carries the leakage caution, which the bundled sun
/// crack (a tooth's impact, kept by the Hann taper) does not.
#[test]
fn a_seam_led_false_crack_carries_the_leakage_caution() {
    let dir = std::env::temp_dir().join(format!("gearscope-seam-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("x2000.wav");
    let o = gearscope(&[
        "simulate",
        "-g",
        "xiao2020",
        "--rpm",
        "2000",
        "--duration",
        "3",
        "--seed",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let crack = util::fixture("diagnose/xiao2020_sun_crack.wav");
    let o = diagnose_json(&[out.as_path(), crack.as_path()], &[]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    let caution = |d: &serde_json::Value| d["notes"].to_string().contains("may be leakage");
    let healthy = &v[0];
    assert!(
        healthy["label"] == "healthy" || caution(healthy),
        "{healthy}"
    );
    assert_eq!(v[1]["label"], "cracked");
    assert!(!caution(&v[1]), "{}", v[1]);
}
