//! Acceptance tests of issue 4 items 1–3 (tach, tach-less speed, computed order tracking),
//! against analytic truth: every test signal is generated here from a known speed profile.
//!
//! Run: `cargo test --release --test order -- --nocapture` (prints the measured figures).

use gearscope::order::{
    estimate_speed, order_spectrum, process_tach, resample_to_angle, rpm_order_map, Interpolation,
    OrderMapParams, ResampleOptions, ShaftAngle, TachParams, TachlessParams,
};
use gearscope::random::Rng;
use gearscope::spectral::{amplitude_spectrum, find_peaks, AmplitudeScaling, Window};
use gearscope::{Signal, Unit};
use std::f64::consts::PI;

/// Linear speed ramp f(t) = f0 + a t (Hz), θ(t) = f0 t + a t²/2 (rev).
#[derive(Clone, Copy)]
struct Ramp {
    f0: f64,
    a: f64,
}

impl Ramp {
    fn hz(&self, t: f64) -> f64 {
        self.f0 + self.a * t
    }
    fn rev(&self, t: f64) -> f64 {
        self.f0 * t + 0.5 * self.a * t * t
    }
    fn time_of(&self, rev: f64) -> f64 {
        if self.a == 0.0 {
            rev / self.f0
        } else {
            (-self.f0 + (self.f0 * self.f0 + 2.0 * self.a * rev).sqrt()) / self.a
        }
    }
}

/// A simulated once-per-rev (or `ppr`) tach: pulses of `width_rev` revolutions whose edges
/// are linear ramps of `rise` seconds centred on the true edge times, a fraction of the
/// pulses removed, spurious narrow pulses added in the low state, white noise at `snr_db`
/// relative to the clean tach's variance. Returns (signal, true pulse times, indices of the
/// removed pulses, times of the spurious pulses).
struct TachSim {
    x: Vec<f64>,
    truth: Vec<f64>,
    removed: Vec<usize>,
    spurious: Vec<f64>,
}

#[allow(clippy::too_many_arguments)]
fn simulate_tach(
    ramp: Ramp,
    fs: f64,
    duration: f64,
    ppr: usize,
    missing: f64,
    extra: f64,
    snr_db: f64,
    seed: u64,
) -> TachSim {
    let mut rng = Rng::new(seed);
    let n = (duration * fs) as usize;
    let width_rev = 0.05;
    let rise = 2.0 / fs;
    let n_p = (ramp.rev(duration - 0.05) * ppr as f64).floor() as usize;
    // pulse k at θ = (k + 0.3)/ppr: the first edge is clear of the record's start
    let truth: Vec<f64> = (0..n_p)
        .map(|k| ramp.time_of((k as f64 + 0.3) / ppr as f64))
        .collect();
    let n_missing = (missing * truth.len() as f64).round() as usize;
    let mut removed: Vec<usize> = Vec::new();
    while removed.len() < n_missing {
        // never the first or the last pulse (they cannot be told from the record's ends)
        let k = 1 + (rng.uniform() * (truth.len() - 2) as f64) as usize;
        if !removed.contains(&k) {
            removed.push(k);
        }
    }
    removed.sort_unstable();
    let n_extra = (extra * truth.len() as f64).round() as usize;
    let mut spurious = Vec::new();
    while spurious.len() < n_extra {
        let t = truth[0] + rng.uniform() * (truth[truth.len() - 1] - truth[0]);
        // in the low state, clear of every true pulse by 10 % of a pulse period
        let apart = spurious.iter().all(|&s: &f64| (s - t).abs() > 1e-3);
        let clear = apart
            && truth.iter().all(|&tk| {
                let per = 1.0 / (ramp.hz(tk) * ppr as f64);
                t < tk - 0.1 * per || t > tk + width_rev / ramp.hz(tk) + 0.1 * per
            });
        if clear {
            spurious.push(t);
        }
    }
    spurious.sort_by(f64::total_cmp);
    let mut x = vec![0.0; n];
    let mut add_pulse = |t0: f64, w: f64| {
        let i0 = ((t0 - rise) * fs).floor().max(0.0) as usize;
        let i1 = (((t0 + w + rise) * fs).ceil() as usize).min(n);
        for (i, v) in x.iter_mut().enumerate().take(i1).skip(i0) {
            let t = i as f64 / fs;
            let up = ((t - t0) / rise + 0.5).clamp(0.0, 1.0);
            let down = ((t0 + w - t) / rise + 0.5).clamp(0.0, 1.0);
            *v += up.min(down);
        }
    };
    for (k, &tk) in truth.iter().enumerate() {
        if removed.binary_search(&k).is_err() {
            add_pulse(tk, width_rev / ramp.hz(tk));
        }
    }
    for &t in &spurious {
        add_pulse(t, 2e-4);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
    let sigma = (var / 10f64.powf(snr_db / 10.0)).sqrt();
    for v in &mut x {
        *v += sigma * rng.normal();
    }
    TachSim {
        x,
        truth,
        removed,
        spurious,
    }
}

#[test]
fn tach_with_missing_and_spurious_pulses_gives_speed_within_0_2_percent() {
    let ramp = Ramp { f0: 10.0, a: 1.0 }; // 10 → 40 Hz in 30 s
    let fs = 25_600.0;
    for (ppr, seed) in [(1usize, 11u64), (4, 12)] {
        let sim = simulate_tach(ramp, fs, 30.0, ppr, 0.05, 0.05, 10.0, seed);
        let sig = Signal::new(sim.x.clone(), fs, Unit::Volt).unwrap();
        let params = TachParams {
            pulses_per_rev: ppr,
            ..TachParams::default()
        };
        let p = process_tach(&sig, &params).unwrap();
        // repaired train = the true pulses (first true pulse is kept)
        if p.times_s.len() != sim.truth.len() {
            eprintln!(
                "first {:?} {:?} last {:?} {:?} removed {:?} spurious {:?} rejected {:?}",
                &p.times_s[..3],
                &sim.truth[..3],
                &p.times_s[p.times_s.len() - 2..],
                &sim.truth[sim.truth.len() - 2..],
                &sim.removed,
                &sim.spurious,
                &p.removed_s
            );
        }
        assert_eq!(p.times_s.len(), sim.truth.len(), "ppr {ppr}");
        let max_dt = p
            .times_s
            .iter()
            .zip(&sim.truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let worst = p
            .speed
            .t_s
            .iter()
            .zip(&p.speed.hz)
            .map(|(t, f)| (f / ramp.hz(*t) - 1.0).abs())
            .fold(0.0, f64::max);
        let worst_raw = p
            .speed
            .t_s
            .iter()
            .zip(&p.speed.raw_hz)
            .map(|(t, f)| (f / ramp.hz(*t) - 1.0).abs())
            .fold(0.0, f64::max);
        // every revolution touched by a removed or spurious pulse must be flagged
        let mut must = vec![false; p.revolutions.len()];
        for (r, m) in must.iter_mut().enumerate() {
            let (a, b) = (r * ppr, (r + 1) * ppr);
            let (ta, tb) = (sim.truth[a], sim.truth[b]);
            *m = sim.removed.iter().any(|&k| k >= a && k <= b)
                || sim.spurious.iter().any(|&t| t > ta && t < tb);
        }
        let missed = p
            .revolutions
            .iter()
            .zip(&must)
            .filter(|(r, m)| **m && !r.repaired)
            .count();
        let false_flags = p
            .revolutions
            .iter()
            .zip(&must)
            .filter(|(r, m)| !**m && r.repaired)
            .count();
        eprintln!(
            "tach ppr {ppr}: {} true pulses, {} removed, {} spurious; detected {}, inserted {}, \
             rejected {}; max pulse-time error {:.2e} s ({:.3} samples); speed error max {:.4} % \
             (unsmoothed {:.4} %); revolutions {} needing repair {} flagged {} missed {} false {}",
            sim.truth.len(),
            sim.removed.len(),
            sim.spurious.len(),
            p.raw_times_s.len(),
            p.inserted.len(),
            p.removed_s.len(),
            max_dt,
            max_dt * fs,
            100.0 * worst,
            100.0 * worst_raw,
            p.revolutions.len(),
            must.iter().filter(|m| **m).count(),
            p.repaired_revolutions(),
            missed,
            false_flags
        );
        assert!(worst < 0.002, "ppr {ppr}: speed error {worst}");
        assert_eq!(missed, 0, "ppr {ppr}: repaired revolutions not flagged");
        assert_eq!(p.inserted.len(), sim.removed.len());
        assert_eq!(p.removed_s.len(), sim.spurious.len());
    }
}

#[test]
fn tach_polarity_is_detected_and_forced() {
    let ramp = Ramp { f0: 20.0, a: 0.0 };
    let fs = 10_000.0;
    let sim = simulate_tach(ramp, fs, 2.0, 1, 0.0, 0.0, 30.0, 3);
    let inverted: Vec<f64> = sim.x.iter().map(|v| 5.0 - 5.0 * v).collect();
    let sig = Signal::new(inverted, fs, Unit::Volt).unwrap();
    let p = process_tach(&sig, &TachParams::default()).unwrap();
    assert_eq!(p.polarity, gearscope::order::Polarity::Falling);
    // falling edges of the inverted signal are the rising edges of the pulses
    for (a, b) in p.times_s.iter().zip(&sim.truth) {
        assert!((a - b).abs() < 0.2 / fs, "{a} {b}");
    }
    let forced = TachParams {
        polarity: gearscope::order::Polarity::Rising,
        ..TachParams::default()
    };
    let q = process_tach(&sig, &forced).unwrap();
    // rising edges of the inverted signal: pulse ends, 0.05 rev later
    let lag = q.times_s[0] - sim.truth[0];
    assert!((lag - 0.05 / 20.0).abs() < 0.2 / fs, "{lag}");
}

/// White noise is no tach: its threshold crossings come microseconds apart at random, so
/// anchoring on four of them and "repairing" the rest inserts nearly every pulse of the
/// train. Refused naming `tach` (before: 6 million revolutions at 88 million r/min out of
/// 3 s, after minutes of quadratic bookkeeping); a real tach with a tenth of its pulses
/// missing is repaired as before.
#[test]
fn white_noise_read_as_a_tach_is_refused() {
    let mut rng = Rng::new(2);
    let x: Vec<f64> = (0..76_800).map(|_| rng.normal()).collect();
    let sig = Signal::new(x, 25_600.0, Unit::Volt).unwrap();
    match process_tach(&sig, &TachParams::default()) {
        Err(gearscope::Error::InvalidParameter { name, reason }) => {
            assert_eq!(name, "tach");
            assert!(reason.contains("inserted"), "{reason}");
        }
        other => panic!("white noise must be refused as a tach: {other:?}"),
    }
    // 10 Hz, one pulse per turn, every 10th pulse missing: 9 inserted of 90, kept.
    let t: Vec<f64> = (0..90)
        .filter(|k| k % 10 != 5)
        .map(|k| k as f64 * 0.1)
        .collect();
    let p = gearscope::order::repair_pulses(&t, &TachParams::default()).unwrap();
    assert_eq!(p.times_s.len(), 90);
}

/// Mesh-like test signal: orders 29, 58, 87 (amplitudes 1, 0.5, 0.3), shaft order 1 (0.3),
/// white noise σ.
fn mesh_signal(ramp: Ramp, fs: f64, duration: f64, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    (0..(duration * fs) as usize)
        .map(|i| {
            let th = ramp.rev(i as f64 / fs);
            (2.0 * PI * 29.0 * th).cos()
                + 0.5 * (2.0 * PI * 58.0 * th + 0.4).cos()
                + 0.3 * (2.0 * PI * 87.0 * th + 1.1).cos()
                + 0.3 * (2.0 * PI * th).sin()
                + sigma * rng.normal()
        })
        .collect()
}

#[test]
fn tachless_speed_within_0_5_percent_over_95_percent_of_a_10_to_40_hz_sweep() {
    let ramp = Ramp { f0: 10.0, a: 1.5 }; // 10 → 40 Hz in 20 s
    let fs = 8192.0;
    let x = mesh_signal(ramp, fs, 20.0, 1.0, 21);
    let sig = Signal::new(x, fs, Unit::G).unwrap();
    // hint: 1200 r/min; searched 8–50 Hz
    let est = estimate_speed(&sig, &TachlessParams::new(29.0, 20.0)).unwrap();
    let errs: Vec<f64> = est
        .t_s
        .iter()
        .zip(&est.hz)
        .map(|(t, f)| (f / ramp.hz(*t) - 1.0).abs())
        .collect();
    let good = errs.iter().filter(|e| **e < 0.005).count() as f64 / errs.len() as f64;
    let mut sorted = errs.clone();
    sorted.sort_by(f64::total_cmp);
    let ridge_bad = est
        .ridge_t_s
        .iter()
        .zip(&est.ridge_hz)
        .filter(|(t, f)| (*f / ramp.hz(**t) - 1.0).abs() > 0.05)
        .count();
    eprintln!(
        "tach-less: {} points, {:.2} % within 0.5 %, median error {:.4} %, 95th pct {:.4} %; \
         ridge frames off by > 5 %: {} of {}; confidence {:.3}; phase residual {:.3} rad",
        errs.len(),
        100.0 * good,
        100.0 * sorted[sorted.len() / 2],
        100.0 * sorted[sorted.len() * 95 / 100],
        ridge_bad,
        est.ridge_hz.len(),
        est.confidence,
        est.phase_residual_rad
    );
    assert!(good >= 0.95, "only {good} of the run within 0.5 %");
}

/// Angle error (rev) of the resampled signal: resample cos and sin of 2π·O·θ(t) and compare
/// the phase atan2(sin, cos) at each angle sample with 2π·O·θ_j. Also the amplitude error.
fn angle_errors(
    ramp: Ramp,
    fs: f64,
    duration: f64,
    order: f64,
    spr: usize,
    angle: &ShaftAngle,
    interpolation: Interpolation,
) -> (f64, f64, f64) {
    let n = (duration * fs) as usize;
    let c: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * order * ramp.rev(i as f64 / fs)).cos())
        .collect();
    let s: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * order * ramp.rev(i as f64 / fs)).sin())
        .collect();
    let opts = ResampleOptions {
        interpolation,
        ..ResampleOptions::default()
    };
    let ac = resample_to_angle(&Signal::new(c, fs, Unit::G).unwrap(), angle, spr, &opts).unwrap();
    let as_ = resample_to_angle(&Signal::new(s, fs, Unit::G).unwrap(), angle, spr, &opts).unwrap();
    let (mut worst, mut worst_amp) = (0.0f64, 0.0f64);
    for j in 0..ac.samples.len() {
        let th = ac.angle_of(j);
        let ph = as_.samples[j].atan2(ac.samples[j]);
        let want = 2.0 * PI * order * th;
        let d = (ph - want + PI).rem_euclid(2.0 * PI) - PI;
        worst = worst.max((d / (2.0 * PI * order)).abs());
        worst_amp = worst_amp.max((ac.samples[j].hypot(as_.samples[j]) - 1.0).abs());
    }
    (worst, worst_amp, ac.revolutions())
}

#[test]
fn resampled_chirp_angle_within_1e_3_rev_and_linear_interpolation_is_worse() {
    let ramp = Ramp { f0: 10.0, a: 1.5 }; // 10 → 40 Hz, 4:1, in 20 s
    let (fs, dur, order, spr) = (10_000.0, 20.0, 20.0, 256);
    // (a) exact angle (linear speed integrated exactly)
    let t: Vec<f64> = (0..=200).map(|k| k as f64 * 0.1).collect();
    let f: Vec<f64> = t.iter().map(|t| ramp.hz(*t)).collect();
    let exact = ShaftAngle::from_speed_profile(&t, &f).unwrap();
    // (b) angle from once-per-rev pulses (PCHIP)
    let n_rev = ramp.rev(dur).floor() as usize;
    let pulses: Vec<f64> = (0..=n_rev).map(|k| ramp.time_of(k as f64)).collect();
    let from_pulses = ShaftAngle::from_pulses(&pulses, 1.0).unwrap();
    let mut pchip_err = 0.0f64;
    for i in 0..20_000 {
        let tt = pulses[0] + (pulses[n_rev] - pulses[0]) * i as f64 / 20_000.0;
        pchip_err = pchip_err.max((from_pulses.revolutions_at(tt) - ramp.rev(tt)).abs());
    }
    let (e_cubic, a_cubic, revs) = angle_errors(
        ramp,
        fs,
        dur,
        order,
        spr,
        &exact,
        Interpolation::CubicSpline,
    );
    let (e_lin, a_lin, _) = angle_errors(ramp, fs, dur, order, spr, &exact, Interpolation::Linear);
    let (e_pulse, _, _) = angle_errors(
        ramp,
        fs,
        dur,
        order,
        spr,
        &from_pulses,
        Interpolation::CubicSpline,
    );
    eprintln!(
        "order tracking: chirp order {order}, 10→40 Hz, fs {fs}, {spr} samples/rev, {revs} rev: \
         cubic angle error {e_cubic:.2e} rev (amplitude {a_cubic:.2e}); linear {e_lin:.2e} rev \
         ({:.2} samples) (amplitude {a_lin:.2e}); with the angle from 1/rev pulses (PCHIP, \
         θ error {pchip_err:.2e} rev): {e_pulse:.2e} rev",
        e_lin * spr as f64
    );
    // at 51.2 kHz the half-band stages (×2, ×2) run before the FFT low-pass
    let (e_hb, a_hb, _) = angle_errors(
        ramp,
        51_200.0,
        dur,
        order,
        spr,
        &exact,
        Interpolation::CubicSpline,
    );
    eprintln!(
        "order tracking at fs 51200 (half-band stages): angle {e_hb:.2e} rev, amplitude {a_hb:.2e}"
    );
    assert!(e_hb < 1e-3 && a_hb < 2e-3, "{e_hb} {a_hb}");
    assert!(e_cubic < 1e-3, "{e_cubic}");
    assert!(e_pulse < 1e-3, "{e_pulse}");
    assert!(e_lin > e_cubic && a_lin > 10.0 * a_cubic);
}

#[test]
fn order_line_stays_in_one_bin_through_a_4_to_1_sweep() {
    let ramp = Ramp { f0: 10.0, a: 1.5 };
    let (fs, dur, order, spr) = (8192.0, 20.0, 12.0, 128);
    let x: Vec<f64> = (0..(dur * fs) as usize)
        .map(|i| 0.7 * (2.0 * PI * order * ramp.rev(i as f64 / fs)).cos())
        .collect();
    let sig = Signal::new(x.clone(), fs, Unit::G).unwrap();
    let t: Vec<f64> = vec![0.0, dur];
    let angle = ShaftAngle::from_speed_profile(&t, &[ramp.hz(0.0), ramp.hz(dur)]).unwrap();
    let a = resample_to_angle(&sig, &angle, spr, &ResampleOptions::default()).unwrap();
    let m = rpm_order_map(&a, &angle, &OrderMapParams::default()).unwrap();
    let want = m
        .orders
        .iter()
        .position(|&o| (o - order).abs() < 1e-9)
        .unwrap();
    let mut bins = std::collections::BTreeSet::new();
    for row in &m.values {
        let k = (0..row.len())
            .max_by(|&i, &j| row[i].total_cmp(&row[j]))
            .unwrap();
        bins.insert(k);
    }
    let spec = order_spectrum(&a, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let p = find_peaks(&spec, 1, None)[0];
    // the same signal in time: smeared over 120–480 Hz
    let ts = amplitude_spectrum(&x, fs, Window::Hann, AmplitudeScaling::Peak).unwrap();
    let tp = find_peaks(&ts, 1, None)[0];
    eprintln!(
        "order line: {} map rows from {:.0} to {:.0} r/min, peak bins {:?} (order {}); order \
         spectrum peak at order {:.4}, amplitude {:.4} (true 0.7); time spectrum peak {:.4}",
        m.rpm.len(),
        m.rpm[0],
        m.rpm[m.rpm.len() - 1],
        bins,
        m.orders[want],
        p.frequency,
        p.amplitude,
        tp.amplitude
    );
    assert!(m.rpm[m.rpm.len() - 1] / m.rpm[0] > 3.5);
    assert_eq!(bins.into_iter().collect::<Vec<_>>(), vec![want]);
    assert!((p.frequency - order).abs() < 1e-3);
    assert!((p.amplitude - 0.7).abs() < 0.7 * 1e-3);
    assert!(tp.amplitude < 0.2);
}

#[test]
fn order_spectrum_of_a_prime_revolution_count_is_padded_and_still_calibrated() {
    // 31 revolutions × 64 = 2^6·31: zero-padded to 32 revolutions (a fast length)
    let spr = 64;
    let samples: Vec<f64> = (0..spr * 31)
        .map(|j| 0.5 * (2.0 * PI * 9.0 * j as f64 / spr as f64).sin() + 0.2)
        .collect();
    let a = gearscope::order::AngleSignal {
        samples,
        samples_per_rev: spr,
        start_rev: 0.0,
        unit: Unit::G,
    };
    let s = order_spectrum(&a, Window::FlatTop, AmplitudeScaling::Peak).unwrap();
    assert!((s.resolution - 1.0 / 32.0).abs() < 1e-12);
    // flat-top: scallop loss < 0.02 dB wherever the line falls
    assert!((s.value_at(9.0).unwrap() - 0.5).abs() < 0.5 * 3e-3);
    assert!((s.values[0] - 0.2).abs() < 0.2 * 3e-3);
    let r = order_spectrum(&a, Window::FlatTop, AmplitudeScaling::Rms).unwrap();
    assert!((r.value_at(9.0).unwrap() - 0.5 / 2f64.sqrt()).abs() < 0.5 * 3e-3);
}

#[test]
fn cli_order_and_speed_on_the_demo_fixture_match_the_oracle_lines() {
    // fixtures/README.md (demo): sun shaft at 1000 r/min (16.667 Hz); lines at 72·fc =
    // 339.394 Hz (0.75), 69·fc = 325.253 Hz (0.1875), 141·fc = 664.646 Hz (0.3), i.e. orders
    // 20.364, 19.515, 39.879 of the sun shaft.
    let demo = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/demo/xiao2020_healthy.wav"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args([
            "--format",
            "json",
            "order",
            demo,
            "--channel",
            "0",
            "--tach-channel",
            "1",
        ])
        .args(["--samples-per-rev", "512", "--peaks", "3"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let peaks = v["peaks"].as_array().unwrap();
    let fsun = 1000.0 / 60.0;
    for (p, (hz, amp)) in peaks
        .iter()
        .zip([(339.394, 0.75), (664.646, 0.3), (325.253, 0.1875)])
    {
        let o = p["frequency"].as_f64().unwrap();
        let a = p["amplitude"].as_f64().unwrap();
        assert!((o - hz / fsun).abs() < 0.01, "{o} vs {}", hz / fsun);
        assert!((a / amp - 1.0).abs() < 0.03, "{a} vs {amp}");
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["--format", "json", "speed", demo, "--tach-channel", "1"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["rpm_mean"].as_f64().unwrap() - 1000.0).abs() < 1.0);
    assert_eq!(v["repaired_revolutions"].as_u64(), Some(0));
    // neither a tach nor a gearbox: exit 2 with the parameter named
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearscope"))
        .args(["order", demo, "--channel", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tach-channel"));
}
