//! Diagnosis benchmark (criterion), issue 7: `diagnose` on 60 s of a 51.2 kHz recording with a
//! tach — a simulated xiao2020 run at 1500 r/min (SNR 20 dB, once-per-turn tach), everything
//! included: tach processing, order tracking, the TSAs of sun, planet and ring, the order
//! spectrum, sideband and fault-line families, the decision against the calibration. Target:
//! ≤ 0.5 s on one core. Peak memory is measured on the CLI:
//!
//! ```text
//! cargo bench --bench diagnose -- --sample-size 10
//! gearscope simulate --gearbox xiao2020 --rpm 1500 --duration 60 --snr 20 --out /tmp/d60.wav
//! /usr/bin/time -v gearscope diagnose /tmp/d60.wav --tach-channel tach --jobs 1
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::diagnose::{calibration, diagnose_with, setup, Speed};
use gearscope::gearbox::preset;
use gearscope::sim::{simulate, SimulationConfig};
use gearscope::spectral::Planner;
use gearscope::{Signal, Unit};

fn bench_diagnose(c: &mut Criterion) {
    let g = preset("xiao2020").unwrap();
    let mut cfg = SimulationConfig::new(g.clone());
    cfg.rpm = 1500.0;
    cfg.duration_s = 60.0;
    cfg.snr_db = Some(20.0);
    let sim = simulate(&cfg, &mut |_| {}).unwrap();
    let fs = cfg.fs;
    let mut ch = sim.channels.into_iter();
    let accel = Signal::new(ch.next().unwrap(), fs, Unit::MetrePerSecondSquared).unwrap();
    let tach = Signal::new(ch.last().unwrap(), fs, Unit::Volt).unwrap();
    let reference = calibration().unwrap();
    let mut group = c.benchmark_group("diagnose");
    group.sample_size(10);
    group.bench_function("xiao2020_60s_51k2_tach", |b| {
        b.iter(|| {
            let mut planner = Planner::with_threads(1);
            let speed = Speed::Tach {
                signal: tach.clone(),
                pulses_per_rev: 1,
            };
            let st = setup(&mut planner, &accel, Some(&g), Some(&speed), None).unwrap();
            black_box(diagnose_with(&mut planner, &accel, &st, &reference, None).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, bench_diagnose);
criterion_main!(benches);
