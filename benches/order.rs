//! Order-tracking benchmark (criterion): the issue-4 reference workload.
//!
//! 60 s at 51.2 kHz, shaft speed ramp 10 → 40 Hz, once-per-rev tach, 256 samples/rev:
//! pulse detection + repair, anti-aliased cubic resampling to angle, order spectrum and the
//! TSA of the tach shaft (whole revolutions at 256 samples/rev).
//! Input generation happens outside `iter`; the planner is warmed once (plans cached).
//!
//! ```text
//! cargo bench --bench order -- --sample-size 10
//! python3 tools/bench_scipy_order.py          # the same workload in scipy, for the ratio
//! ```
//!
//! To extend the chain (e.g. TSA), add a stage to [`chain`] and a line to `bench_stages`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::order::{
    order_spectrum_with, process_tach, resample_to_angle_with, AngleSignal, PulseTrain,
    ResampleOptions, ShaftAngle, TachParams,
};
use gearscope::spectral::{AmplitudeScaling, Planner, Spectrum, Window};
use gearscope::tsa::{time_synchronous_average_with, Tsa};
use gearscope::{Signal, Unit};
use std::f64::consts::PI;

const FS: f64 = 51_200.0;
const DURATION: f64 = 60.0;
const SPR: usize = 256;

/// The reference workload: vibration (orders 1, 29, 58 + pseudo-noise) and a tach (1 ms
/// pulses at θ = k + 0.3) for f(t) = 10 + 0.5 t Hz.
pub struct Workload {
    pub vib: Signal,
    pub tach: Signal,
}

pub fn workload() -> Workload {
    let n = (DURATION * FS) as usize;
    let rev = |t: f64| 10.0 * t + 0.25 * t * t;
    let mut s = 0x5eedu64;
    let vib: Vec<f64> = (0..n)
        .map(|i| {
            let th = rev(i as f64 / FS);
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            let r = (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64;
            (2.0 * PI * th).sin()
                + (2.0 * PI * 29.0 * th).cos()
                + 0.4 * (2.0 * PI * 58.0 * th).cos()
                + 0.5 * (r - 1.0)
        })
        .collect();
    let tach: Vec<f64> = (0..n)
        .map(|i| {
            let th = rev(i as f64 / FS) - 0.3;
            if th >= 0.0 && th.fract() < 0.05 {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    Workload {
        vib: Signal::new(vib, FS, Unit::G).unwrap(),
        tach: Signal::new(tach, FS, Unit::Volt).unwrap(),
    }
}

pub fn pulses(w: &Workload) -> PulseTrain {
    process_tach(&w.tach, &TachParams::default()).unwrap()
}

pub fn resample(p: &mut Planner, w: &Workload, angle: &ShaftAngle) -> AngleSignal {
    resample_to_angle_with(p, &w.vib, angle, SPR, &ResampleOptions::default()).unwrap()
}

pub fn spectrum(p: &mut Planner, a: &AngleSignal) -> Spectrum {
    order_spectrum_with(p, a, Window::Hann, AmplitudeScaling::Peak).unwrap()
}

/// TSA of the tach shaft (ratio 1) at the resampling density.
pub fn tsa(p: &mut Planner, a: &AngleSignal) -> Tsa {
    time_synchronous_average_with(p, a, 1.0, SPR).unwrap()
}

/// The whole chain: tach → angle → resample → order spectrum and TSA.
pub fn chain(p: &mut Planner, w: &Workload) -> (Spectrum, Tsa) {
    let train = pulses(w);
    let angle = train.angle().unwrap();
    let a = resample(p, w, &angle);
    (spectrum(p, &a), tsa(p, &a))
}

fn bench_stages(c: &mut Criterion) {
    let w = workload();
    let mut planner = Planner::with_threads(1);
    let (spec, avg) = chain(&mut planner, &w); // warm the plans
    assert!((spec.value_at(29.0).unwrap() - 1.0).abs() < 0.01);
    // order 1 (sin 2πθ, below the anti-alias pass edge at every speed) survives the average
    // with amplitude 1: 2 |Σ_j a_j e^{−2πij/256}| / 256
    let (re, im) = avg
        .average
        .iter()
        .enumerate()
        .fold((0.0, 0.0), |(re, im), (j, v)| {
            let w = 2.0 * PI * j as f64 / SPR as f64;
            (re + v * w.cos(), im - v * w.sin())
        });
    let a1 = 2.0 * (re * re + im * im).sqrt() / SPR as f64;
    assert!((a1 - 1.0).abs() < 0.01, "{a1}");
    let train = pulses(&w);
    let angle = train.angle().unwrap();
    let a = resample(&mut planner, &w, &angle);
    c.bench_function("order: tach pulses + repair (3.07 M samples)", |b| {
        b.iter(|| pulses(black_box(&w)))
    });
    c.bench_function("order: anti-alias + cubic resampling to 256/rev", |b| {
        b.iter(|| resample(&mut planner, black_box(&w), &angle))
    });
    c.bench_function("order: order spectrum", |b| {
        b.iter(|| spectrum(&mut planner, black_box(&a)))
    });
    c.bench_function("order: TSA of the tach shaft (256/rev)", |b| {
        b.iter(|| tsa(&mut planner, black_box(&a)))
    });
    c.bench_function("order: whole chain (tach → order spectrum + TSA)", |b| {
        b.iter(|| chain(&mut planner, black_box(&w)))
    });
}

criterion_group!(benches, bench_stages);
criterion_main!(benches);
