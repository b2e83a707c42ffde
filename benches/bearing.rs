//! Bearing stiffness table: xiao2020 bearing, 2 kN, 1000 r/min with ball weight, 64 cage
//! angles per ball pass (reference: tools/bench_scipy_bearing.py, the same model in
//! numpy/scipy brentq).
use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::sim::bearing::{bearing_stiffness, BallBearing, LoadCase};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let b = BallBearing::from_spec(&g.bearings[0]).unwrap();
    let load = LoadCase::radial(2000.0)
        .with_speed(1000.0 / 60.0)
        .with_gravity(9.81, 0.0);
    c.bench_function(
        "bearing_stiffness xiao2020 64 angles, speed+gravity",
        |bch| bch.iter(|| bearing_stiffness(black_box(&b), black_box(&load), 64).unwrap()),
    );
    let stat = LoadCase::radial(2000.0);
    c.bench_function("bearing_stiffness xiao2020 64 angles, static", |bch| {
        bch.iter(|| bearing_stiffness(black_box(&b), black_box(&stat), 64).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
