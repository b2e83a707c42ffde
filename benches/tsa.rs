//! TSA benchmark (criterion): the TSA stage of the issue-4 reference workload — 60 s at
//! 51.2 kHz with a 10→40 Hz speed ramp is 1500 tach revolutions, i.e. an angle signal of
//! 384 000 samples at 256 samples/rev. Order tracking is not on this branch, so the angle
//! signal is generated directly; only the TSA is timed.
//!
//! ```text
//! cargo bench --bench tsa -- --sample-size 20
//! python3 tools/bench_scipy_tsa.py      # the same averages with numpy/scipy
//! ```

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::order::AngleSignal;
use gearscope::random::Rng;
use gearscope::spectral::Planner;
use gearscope::tsa::time_synchronous_average_with;
use gearscope::Unit;

fn workload() -> AngleSignal {
    let spr = 256;
    let revs = 1500; // ∫ (10 + 30 t/60) dt over 60 s
    let mut rng = Rng::new(0x75a);
    let samples = (0..spr * revs)
        .map(|i| {
            let th = i as f64 / spr as f64;
            (2.0 * PI * 28.0 * th).cos() + 0.3 * (2.0 * PI * th).sin() + 0.5 * rng.normal()
        })
        .collect();
    AngleSignal {
        samples,
        samples_per_rev: spr,
        start_rev: 0.0,
        unit: Unit::G,
    }
}

fn bench_tsa(c: &mut Criterion) {
    let x = workload();
    let mut planner = Planner::new();
    c.bench_function("tsa 384000 samples, 256/rev, ratio 1 (1500 revs)", |b| {
        b.iter(|| time_synchronous_average_with(&mut planner, black_box(&x), 1.0, 256).unwrap())
    });
    // Another shaft: the xiao2020 carrier (ratio Zs/(Zs+Zr) = 28/99), 424 revolutions, each
    // interpolated at exact angles.
    c.bench_function("tsa 384000 samples, ratio 28/99 (424 revs), 256 out", |b| {
        b.iter(|| {
            time_synchronous_average_with(&mut planner, black_box(&x), 28.0 / 99.0, 256).unwrap()
        })
    });
    // A faster shaft (ratio 2.5): 3750 revolutions, input sparser than the output grid.
    c.bench_function("tsa 384000 samples, ratio 2.5 (3750 revs), 256 out", |b| {
        b.iter(|| time_synchronous_average_with(&mut planner, black_box(&x), 2.5, 256).unwrap())
    });
}

criterion_group!(benches, bench_tsa);
criterion_main!(benches);
