//! Simulator benchmark (issue 3): the 18-DOF xiao2020 planetary model, 1 s of physical time
//! at 51.2 kHz output, including the mesh-stiffness tables and the sensor model.
//!
//! * `default_step`: the step chosen by the simulator (ω_max·h ≤ 2, here h = 1/51 200 s);
//! * `step_1_204800`: h = 1/204 800 s, the step of the numpy fixed-step RK4 reference
//!   `tools/bench_numpy_rk4.py` (same DOF count, same step, same 1 s).
//!
//! Real-time factor = 1 s / measured time.
use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::gearbox::preset;
use gearscope::sim::{simulate, SimulationConfig};
use std::hint::black_box;

fn config(max_omega_h: f64) -> SimulationConfig {
    let mut cfg = SimulationConfig::new(preset("xiao2020").unwrap());
    cfg.rpm = 1000.0;
    cfg.torque_nm = 30.0;
    cfg.duration_s = 1.0;
    cfg.warmup_s = 0.0;
    cfg.fs = 51_200.0;
    cfg.max_omega_h = max_omega_h;
    cfg
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate_xiao2020_1s_51k2");
    g.sample_size(10);
    let fast = config(2.0);
    g.bench_function("default_step", |b| {
        b.iter(|| simulate(black_box(&fast), &mut |_| {}).unwrap())
    });
    // ω_max·h ≤ 0.5 gives 4 steps per output sample here: h = 1/204 800 s.
    let fine = config(0.5);
    let sim = simulate(&fine, &mut |_| {}).unwrap();
    assert!(
        (sim.truth.step_s * 204_800.0 - 1.0).abs() < 1e-9,
        "step {}",
        sim.truth.step_s
    );
    g.bench_function("step_1_204800", |b| {
        b.iter(|| simulate(black_box(&fine), &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
