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
//!
//! Figures, 2026-12-13 (criterion mean [interval]; old = the bench binary of 895dd90, runs
//! alternated in one sitting; results byte-identical between the two builds):
//!
//! | sitting | before (895dd90) | after (TSA row evaluation, shared window, pooled buffers) |
//! |---|---|---|
//! | helper, quiet (load ≈ 1) | 426, 419, 416 ms | 361, 388, 383 ms |
//! | helper, loaded (load ≈ 3.5) | 479, 454, 523 ms | 458, 350, 400 ms |
//! | 17:53 UTC (load 1.3–1.9) | 571 [541, 599], 580 [563, 599] ms | 454 [436, 472], 489 [476, 502] ms |
//!
//! **After the fault-lattice test** (bed9eab…08a3592: carrier-synchronous residual of the
//! record, per-member lattice masks), 23:01 UTC, otherwise idle: **839 ms [802, 873]**
//! (+71 %): over the 0.5 s target. `perf` on the CLI: page faults 17 % (fresh 25 MB residual,
//! its spectrum, one mask per member), `sincos` 6.8 % and `Window::kernel` 4.1 % (the
//! residual FFT's Hann window; the peak refinement on a padded spectrum takes the searched
//! path), the residual itself 5 %, the TSAs 15 %. Not yet optimised (issue-7 note).
//!
//! Peak RSS of the CLI command above: 241 MB before, 194 MB after. Remaining cost (quiet):
//! TSAs ≈ 85 ms, kurtogram ≈ 65 ms, resampling ≈ 55 ms, FFT planning 30–55 ms, order-spectrum
//! FFT ≈ 25 ms.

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
