//! Simulator benchmark (issue 3): the 18-DOF xiao2020 planetary model, 1 s of physical time
//! at 51.2 kHz output, including the mesh-stiffness tables and the sensor model.
//!
//! * `default_step`: the step chosen by the simulator (ω_max·h ≤ 2, here h = 1/51 200 s, one
//!   step per output sample; the 2·fs sample in between by dense output);
//! * `step_1_204800`: h = 1/204 800 s, the step of the numpy fixed-step RK4 reference
//!   `tools/bench_numpy_rk4.py` (same DOF count, same step, same 1 s).
//!
//! Real-time factor = 1 s / measured time.
//!
//! Measured 2026-12-13 14:55–14:56 UTC, `cargo bench --bench sim -- --sample-size 10`, on a
//! 2-core machine shared with another build (`uptime` load average 4.1–4.9, so absolute
//! figures are ≈ 2–3× a quiet machine's), alternating the binary before dense output (every
//! 2·fs sample an RK4 step end, h = 1/102 400 s) and after (one step per output period,
//! h = 1/51 200 s, the in-between sample by dense output; two-slot stiffness cache;
//! half-band decimation):
//!
//! | run | before | after |
//! |---|---|---|
//! | `default_step`, 1st pair | 209 ms | 130 ms |
//! | `default_step`, 2nd pair | 263 ms | 183 ms |
//! | `step_1_204800`, 1st pair | 370 ms | 442 ms |
//! | `step_1_204800`, 2nd pair | 414 ms | 455 ms |
//!
//! `default_step` after/before ≈ 0.62–0.70 (four earlier pairs the same day: 0.55–0.65);
//! on the quiet machine `default_step` measured ≈ 87 ms before, so ≈ 55 ms after is
//! expected — above the ≤ 50 ms (20× real time) target. The slower `step_1_204800` (same step
//! and rhs count before and after) is not explained yet.
//!
//! After the merge, with the other sessions' builds stopped (load average 0.5–1.3; 15:08–15:24
//! UTC), alternating this build with ce04e24 (the last build before the simulator recorded at
//! 2·fs, which measured 35.97 ms — 27.8× real time — in the previous session), same sitting:
//!
//! | pair | ce04e24 `default_step` | this build | ratio |
//! |---|---|---|---|
//! | 1 | 56.3 ms | 84.0 ms | 1.49 |
//! | 2 | 63.4 ms | 65.4 ms | 1.03 |
//! | 3 | 69.7 ms | 85.3 ms | 1.22 |
//! | 4 | 69.2 ms | 90.7 ms | 1.31 |
//!
//! `step_1_204800`: 214 / 198 ms (ce04e24) against 226 / 195 ms (this build). The machine ran
//! ≈ 1.6–1.9× slower than in the previous session (ce04e24 itself: 56–70 ms against 36 ms), so
//! the absolute real-time factor today is 11–15×; the cost relative to the build that met
//! issue 3's ≥ 20× is ≈ 1.25×, the ratio of rhs evaluations per output sample (5 — four for the
//! step, one at the dense-output midpoint — against 4). Profile (perf, `default_step`): rhs
//! 39 %, stiffness sampling 9.5 %, bearing product 8.8 %, the RK4 interval 7.7 %, memmove 6.8 %.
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
