//! Issue 4 acceptance that needs the simulator or the real data: planetary vibration separation
//! of a simulated xiao2020 sun crack (fault angle derived from the simulator's documented phase
//! conventions), FM4/NA4 of the separated sun average, and the order structure of the
//! SpectraQuest recordings in normalised frequency (against the third-party numbers in
//! ../shared/data/README.md).

mod util;

use std::sync::OnceLock;

use gearscope::gearbox::{preset, Stage, StageKinematics};
use gearscope::indicators::{fm4, na4, Na4Baseline};
use gearscope::order::{process_tach, resample_to_angle, ResampleOptions, ShaftAngle, TachParams};
use gearscope::sim::{simulate, Fault, SimulationConfig};
use gearscope::spectral::{amplitude_spectrum, find_peaks, AmplitudeScaling, Spectrum, Window};
use gearscope::tsa::{
    gear_signals, separate_planetary, GearSignalParams, PlanetaryLayout, SeparationParams,
};
use gearscope::{Signal, Unit};

const FS: f64 = 20_480.0;
const DURATION_S: f64 = 8.5; // ≈ 40 carrier revolutions at fc = 4.714 Hz
const SUN_SPR: usize = 256;
const CARRIER_SPR: usize = 2048;
const ZS: usize = 28;

/// Sun average of one simulated xiao2020 run (1000 r/min, 30 N·m), obtained only through the
/// tach channel: tach → sun-shaft angle → carrier angle → separation.
fn sun_average(faults: &[&str]) -> Vec<f64> {
    sun_average_with(faults, 1.0)
}

/// [`sun_average`] with the sensor's un-windowed path gain `direct_gain`
/// (`SensorSpec::direct_path_gain`).
fn sun_average_with(faults: &[&str], direct_gain: f64) -> Vec<f64> {
    let gb = preset("xiao2020").unwrap();
    let mut cfg = SimulationConfig::new(gb.clone());
    cfg.sensor.direct_path_gain = direct_gain;
    cfg.rpm = 1000.0;
    cfg.torque_nm = 30.0;
    cfg.duration_s = DURATION_S;
    cfg.fs = FS;
    cfg.faults = faults.iter().map(|f| f.parse::<Fault>().unwrap()).collect();
    let sim = simulate(&cfg, &mut |_| {}).unwrap();
    let kin = &sim.truth.kinematics;
    let pk = kin
        .stages
        .iter()
        .find_map(|s| match s {
            StageKinematics::Planetary(p) => Some(p.clone()),
            _ => None,
        })
        .unwrap();
    let accel = Signal::new(sim.channels[0].clone(), FS, Unit::MetrePerSecondSquared).unwrap();
    let tach = Signal::new(sim.channels.last().unwrap().clone(), FS, Unit::Volt).unwrap();
    let train = process_tach(&tach, &TachParams::default()).unwrap();
    // ShaftAngle::from_pulses puts revolution 0 at the first detected pulse. The simulator's
    // tach rises when the sun (input) shaft is at angle 0 on the absolute clock t = 0 …, and
    // the record's sample 0 is at t0 = (round(warmup·fs) + 1)/fs, so the first pulse is sun
    // revolution k0 = round(f_in (t0 + t_first)) and the carrier then stands at k0·fc/f_in.
    let t0 = ((cfg.warmup_s * FS).round() + 1.0) / FS;
    let k0 = (kin.input_hz * (t0 + train.times_s[0])).round();
    let sun_angle = ShaftAngle::from_pulses(&train.times_s, 1.0).unwrap();
    let ratio = pk.carrier_hz / pk.sun_hz;
    let carrier = sun_angle.scaled(ratio);
    let mut a =
        resample_to_angle(&accel, &carrier, CARRIER_SPR, &ResampleOptions::default()).unwrap();
    a.start_rev += k0 * ratio;
    let st = match &gb.stages[0] {
        Stage::Planetary(st) => st.clone(),
        _ => panic!("xiao2020 is planetary"),
    };
    let layout = PlanetaryLayout::from_stage(&st, cfg.sensor.angle_rad).unwrap();
    let p = SeparationParams {
        sun_samples_per_rev: SUN_SPR,
        ..Default::default()
    };
    separate_planetary(&a, &layout, &p).unwrap().sun
}

fn healthy() -> &'static Vec<f64> {
    static H: OnceLock<Vec<f64>> = OnceLock::new();
    H.get_or_init(|| sun_average(&[]))
}

fn cracked() -> &'static Vec<f64> {
    static C: OnceLock<Vec<f64>> = OnceLock::new();
    C.get_or_init(|| sun_average(&["crack:member=sun,depth=1.8mm,angle=60deg,tooth=0"]))
}

/// Distance of `x` from the arc [`lo`, `hi`] on a circle of circumference `period` (all
/// reduced modulo `period`; the arc runs upward from `lo` and may wrap); 0 inside.
fn arc_distance(x: f64, lo: f64, hi: f64, period: f64) -> f64 {
    let red = |v: f64| v.rem_euclid(period);
    let (x, l, h) = (red(x), red(lo), red(hi));
    let inside = if l <= h {
        x >= l && x <= h
    } else {
        x >= l || x <= h
    };
    if inside {
        return 0.0;
    }
    let d = |a: f64, b: f64| {
        let t = (a - b).rem_euclid(period);
        t.min(period - t)
    };
    d(x, l).min(d(x, h))
}

fn argmax_abs(x: &[f64]) -> usize {
    (0..x.len())
        .max_by(|&a, &b| x[a].abs().total_cmp(&x[b].abs()))
        .unwrap()
}

/// Where tooth 0 meshes, from the simulator's conventions (src/sim/simulate.rs,
/// src/sim/stiffness/tvms.rs): planet n at carrier angle ψn = 2πn/N, sun mesh phase
/// φ_sn(t) = fm t − Zs ψn/2π (mesh cycles, period Zs), tooth 0 in contact for
/// φ_sn mod Zs ∈ [0, εα), εα = 1.597 for xiao2020's sun–planet pair (the cracked stiffness
/// table differs from the healthy one exactly on [0, 1.594) mesh cycles). With
/// fm/Zs = f_sun − fc = g fc (g = Zr/Zs), φ_sn = Zs (g θc − ψn/2π). The separation's sun angle
/// meshing with planet n is σn = ψn/2π − g θc = −φ_sn/Zs (mod 1), so tooth 0 meshes at
/// σ ∈ (1 − εα/Zs, 1] — samples (241.4, 256] of the 256-sample sun average (9.14 samples per
/// tooth), the same for every planet.
///
/// What the simulated sensor supports: the crack's stiffness drop reaches the housing mainly
/// through the un-windowed bearing path (sun/carrier bearing forces projected on the sensor
/// axis), in which the planet passing the sensor (angle 0) contributes almost nothing and the
/// planets at ±120° contribute with opposite signs (the mesh force is nearly tangential there).
/// The separation therefore attributes each impulse to the planet that is under the sensor
/// while a neighbour meshes tooth 0: the impulses land at σ0 ± 1/N (measured: samples ≈ 156–171
/// and ≈ 66–80, nothing above 0.07 in (241, 256]; a rectangular 1-rad window makes them grow,
/// not move). So the fault's sun angle is recovered modulo the planet spacing 1/N = 85.33
/// samples, which is what this test asserts: the largest |residual| sample, reduced modulo
/// 256/N, lies in the contact interval reduced the same way, within 3 samples (≈ ⅓ tooth).
#[test]
fn separation_finds_the_cracked_sun_tooth_modulo_the_planet_spacing() {
    let params = GearSignalParams::new(ZS as u32);
    let r = gear_signals(cracked(), &params).unwrap().residual;
    let hr = gear_signals(healthy(), &params).unwrap().residual;
    let j = argmax_abs(&r);
    let hj = argmax_abs(&hr);
    println!(
        "cracked sun residual: peak |r| = {:.4e} m/s² at sample {j}/{SUN_SPR}; healthy: {:.4e} at {hj}",
        r[j].abs(),
        hr[hj].abs()
    );
    let m = SUN_SPR as f64;
    let spacing = m / 3.0;
    let (lo, hi) = (m - 1.5974 * m / ZS as f64, m);
    let (jl, l, h) = (j as f64 % spacing, lo % spacing, hi % spacing);
    let dist = arc_distance(j as f64, lo, hi, spacing);
    println!("contact interval ({lo:.1}, {hi}] mod {spacing:.2}: ({l:.1}, {h:.1}]; peak mod = {jl:.1}, distance {dist:.1}");
    assert!(
        dist <= 3.0,
        "peak at {j} is {dist:.1} samples (mod 1/N) off the tooth-0 interval"
    );
    // And the impulse is the crack's: ≥ 5× the largest healthy residual sample.
    assert!(
        r[j].abs() > 5.0 * hr[hj].abs(),
        "{} vs healthy {}",
        r[j],
        hr[hj]
    );
}

/// With the sensor McFadden's separation assumes (McFadden 1991: on the ring where the
/// planets pass, dominated by the nearest planet's ring mesh — `direct_path_gain` 0, only the
/// planet-pass path), the separation puts the crack at its own sun angle, not modulo 1/N: the
/// largest |residual| sample of the separated sun average lies in tooth 0's contact interval
/// (241.4, 256] of the 256-sample average (derivation in the previous test's docs), within 3
/// samples (⅓ tooth) circularly, and it is ≥ 5× the healthy run's largest residual sample.
#[test]
fn separation_puts_the_cracked_sun_tooth_at_its_angle_with_a_planet_pass_sensor() {
    let params = GearSignalParams::new(ZS as u32);
    let fault = ["crack:member=sun,depth=1.8mm,angle=60deg,tooth=0"];
    let r = gear_signals(&sun_average_with(&fault, 0.0), &params)
        .unwrap()
        .residual;
    let hr = gear_signals(&sun_average_with(&[], 0.0), &params)
        .unwrap()
        .residual;
    let (j, hj) = (argmax_abs(&r), argmax_abs(&hr));
    let m = SUN_SPR as f64;
    let (lo, hi) = (m - 1.5974 * m / ZS as f64, m);
    let dist = arc_distance(j as f64, lo, hi, m);
    println!(
        "planet-pass sensor: peak |r| {:.4e} at sample {j} (tooth-0 interval ({lo:.1}, {hi}]), distance {dist:.1}; healthy peak {:.4e} at {hj}",
        r[j].abs(),
        hr[hj].abs()
    );
    assert!(
        dist <= 3.0,
        "peak at {j}, {dist:.1} samples off the tooth-0 interval"
    );
    assert!(
        r[j].abs() > 5.0 * hr[hj].abs(),
        "{} vs healthy {}",
        r[j],
        hr[hj]
    );
}

/// FM4 (kurtosis of the difference signal, Zakrajsek 1993) and NA4 (residual kurtosis over the
/// squared healthy-run variance, Zakrajsek 1994) of the separated sun average. The residual is
/// the right signal: the crack is a once-per-sun-revolution (per planet) local stiffness drop,
/// which the sun average keeps and the removal of the Zs·l mesh harmonics exposes; the raw
/// signal's sun-shaft TSA would mix the three planets' passes (Zr orders per carrier rev) and
/// is dominated by the planet-pass modulation. Margins: Gaussian-like residuals give FM4 ≈ 3;
/// an isolated impulse train in 256 samples raises the 4th moment by far more — we require
/// cracked FM4 ≥ 1.25× healthy (the noise-free healthy difference signal is a deterministic
/// sideband remnant, FM4 ≈ 7.8, not Gaussian; measured ratio 1.47, so 1.25× leaves room for
/// integrator/interpolator changes while staying a clear separation), and NA4 (healthy residual variance as baseline, so a
/// healthy run scores its own kurtosis) ≥ 10× the healthy NA4, because the cracked residual's
/// variance is itself ≫ the baseline's.
#[test]
fn fm4_and_na4_of_the_sun_average_separate_the_crack() {
    let params = GearSignalParams::new(ZS as u32);
    let h = gear_signals(healthy(), &params).unwrap();
    let c = gear_signals(cracked(), &params).unwrap();
    let (fh, fc) = (fm4(&h.difference).unwrap(), fm4(&c.difference).unwrap());
    let mut base = Na4Baseline::new();
    base.add(&h.residual).unwrap();
    let (nh, nc) = (
        na4(&h.residual, &base).unwrap(),
        na4(&c.residual, &base).unwrap(),
    );
    println!("FM4 healthy {fh:.3} cracked {fc:.3}; NA4 healthy {nh:.3} cracked {nc:.3}");
    assert!(fc > 1.25 * fh, "FM4 {fc} vs {fh}");
    assert!(nc > 10.0 * nh, "NA4 {nc} vs {nh}");
}

/// Channel `col` of a SpectraQuest CSV (header `a1,a2,a3,a4`, no time column).
fn read_column(path: &std::path::Path, col: usize) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .nth(col)
                .unwrap()
                .trim()
                .parse::<f64>()
                .unwrap()
        })
        .collect()
}

/// Order structure of one channel in cycles/sample (fs = 1).
struct Structure {
    top: f64,
    f1: f64,
    a1: f64,
    harmonics: Vec<(f64, f64)>,
    sideband_spacing: f64,
    low: f64,
    low_amp: f64,
    shaft: (f64, f64),
    floor: f64,
}

fn strongest(s: &Spectrum, lo: f64, hi: f64) -> (f64, f64) {
    // (NaN, 0) when the band holds no local maximum (e.g. beyond Nyquist)
    find_peaks(s, 1, Some((lo, hi.min(0.5))))
        .first()
        .map_or((f64::NAN, 0.0), |p| (p.frequency, p.amplitude))
}

fn structure(x: &[f64]) -> Structure {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let s = amplitude_spectrum(&x, 1.0, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let mut sorted = s.values.clone();
    sorted.sort_by(f64::total_cmp);
    let floor = sorted[sorted.len() / 2];
    // strongest line above the low-frequency region, and the strongest line of the mesh-like
    // band 0.05–0.10 as the family's fundamental (the spectrum is a dense comb on multiples of
    // ≈ 0.00232, so "fundamental by divisibility" picks sub-harmonics; the band is ±35 % around
    // the README's value, far wider than the 1 % tolerance)
    let (top, _) = strongest(&s, 0.02, 0.5);
    let (f1, a1) = strongest(&s, 0.05, 0.10);
    // harmonics: strongest line within ±2 % of k·f1
    let harmonics = (2..=4)
        .map(|k| strongest(&s, k as f64 * f1 * 0.98, k as f64 * f1 * 1.02))
        .collect();
    // first-order sidebands: strongest line 0.003…0.012 below and above f1
    let (lo_sb, _) = strongest(&s, f1 - 0.012, f1 - 0.003);
    let (hi_sb, _) = strongest(&s, f1 + 0.003, f1 + 0.012);
    let sideband_spacing = 0.5 * (hi_sb - lo_sb);
    // the lower, shaft-like line: strongest in 0.002…0.02 cycles/sample
    let (low, low_amp) = strongest(&s, 0.002, 0.02);
    // the README's separate line at 0.00696: strongest in 0.005…0.009
    let shaft = strongest(&s, 0.005, 0.009);
    Structure {
        top,
        f1,
        a1,
        harmonics,
        sideband_spacing,
        low,
        low_amp,
        shaft,
        floor,
    }
}

/// Real data (../shared/data/spectraquest, fs unknown): the dominant line structure of a1 in
/// cycles/sample for all 10 files, printed as a table; on h30hz0 and b30hz0 the fundamental of
/// the strongest line's harmonic family (0.07419, searched in 0.05–0.10; the strongest line itself must belong to the
/// family — on h30hz0 it is the 4th harmonic, not the fundamental the README calls strongest), its harmonics 2–4 (0.1484, 0.2226, 0.2968), the sideband spacing and the separate
/// separate low line (both 0.00696; searched in 0.005–0.009 — the strongest line below 0.02 is
/// its second harmonic 0.0139 on b30hz0, also printed) must match the third-party measurement in
/// ../shared/data/README.md to 1 %, and every harmonic must stand ≥ 10× above the median
/// spectral level (so the ±2 % search band cannot "find" noise). The search bands are wider
/// than the tolerance, so the frequencies are found, not imposed.
#[test]
fn spectraquest_order_structure_in_normalised_frequency() {
    let Some(dir) = util::shared_data() else {
        return;
    };
    let root = dir.join("spectraquest");
    let mut files: Vec<std::path::PathBuf> = ["Healthy", "BrokenTooth"]
        .iter()
        .flat_map(|d| {
            std::fs::read_dir(root.join(d))
                .unwrap()
                .map(|e| e.unwrap().path())
        })
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    assert_eq!(
        files.len(),
        10,
        "expected 10 SpectraQuest files in {}",
        root.display()
    );
    println!("file      | ch | strongest | f1 (c/s)  | A1     | 2f1      | 3f1      | 4f1      | SB spacing | low line  | A_low  | 0.005–0.009 line | A      | f1/that");
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    for p in &files {
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        for ch in 0..4 {
            let st = structure(&read_column(p, ch));
            println!(
                "{name:9} | a{} | {:.5}   | {:.5}   | {:.3e} | {:.5}  | {:.5}  | {:.5}  | {:.5}    | {:.5}   | {:.3e} | {:.5}          | {:.3e} | {:.3}",
                ch + 1,
                st.top,
                st.f1,
                st.a1,
                st.harmonics[0].0,
                st.harmonics[1].0,
                st.harmonics[2].0,
                st.sideband_spacing,
                st.low,
                st.low_amp,
                st.shaft.0,
                st.shaft.1,
                st.f1 / st.shaft.0
            );
            if ch == 0 && (name == "h30hz0" || name == "b30hz0") {
                assert!(rel(st.f1, 0.07419) < 0.01, "{name}: f1 {}", st.f1);
                let k = (st.top / st.f1).round();
                assert!(
                    rel(st.top, k * st.f1) < 0.01,
                    "{name}: strongest {} not in the family",
                    st.top
                );
                for (k, (&(f, a), want)) in st
                    .harmonics
                    .iter()
                    .zip([0.1484, 0.2226, 0.2968])
                    .enumerate()
                {
                    assert!(rel(f, want) < 0.01, "{name}: harmonic {} at {f}", k + 2);
                    assert!(
                        a > 10.0 * st.floor,
                        "{name}: harmonic {} {a:e} vs floor {:e}",
                        k + 2,
                        st.floor
                    );
                }
                assert!(
                    rel(st.sideband_spacing, 0.00696) < 0.01,
                    "{name}: sidebands {}",
                    st.sideband_spacing
                );
                let (f, a) = st.shaft;
                assert!(rel(f, 0.00696) < 0.01, "{name}: low line {f}");
                assert!(
                    a > 10.0 * st.floor,
                    "{name}: low line {a:e} vs floor {:e}",
                    st.floor
                );
            }
        }
    }
}
