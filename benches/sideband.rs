//! Sideband-family benchmark (criterion), the issue-5 workload: 3 000 000 samples at
//! 51.2 kHz of a `xiao2020` planetary stage at 1000 r/min (mesh 334.680 Hz amplitude-modulated
//! at the carrier rate, plus a sun-fault modulation, plus pseudo-noise); Hann peak-amplitude
//! spectrum of the whole record, then [`sideband_families`] over 3 mesh harmonics, every family
//! of [`families_for_stage`] and n = 1…6 each side (the defaults). Input generation and the
//! kinematics happen outside `iter`; the planner is warmed once (plans and window cached).
//!
//! "families only" is the search on a precomputed spectrum (the acceptance's "sideband search
//! on a 3 M-sample spectrum"); the scipy script times it apart too. The raw rfft timings give
//! each transform a fresh copy of the input (realfft uses its input as scratch).
//!
//! ```text
//! cargo bench --bench sideband -- --sample-size 10
//! python3 tools/bench_scipy_sideband.py      # the same work in numpy/scipy, for the ratio
//! ```
//!
//! Figures (2 shared cores, load average ≈ 5; scipy 1.17.1, numpy 2.4.6; the scipy script run
//! right before and right after `cargo bench --bench sideband -- --sample-size 10 "families
//! only"`, 2026-12-13): "families only" 385 µs [364, 423] with scipy's search-only best
//! 5.60 / 5.23 ms; 337 µs [311, 383] with 5.37 / 5.30 ms (medians 10.1 / 5.6 ms). Ratio to
//! scipy's best: 12–16× (≥ 12× taking criterion's upper bound), against the 5× target.
//! Before the exact Hann refinement (closed-form least squares instead of grid + golden
//! section) and the direct local-maximum test: 1.67 ms vs scipy's best 5.2 / 5.1 ms (≈ 3×).

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gearscope::gearbox::{preset, Kinematics};
use gearscope::sideband::{families_for_stage, sideband_families, SidebandParams};
use gearscope::spectral::{amplitude_spectrum_with, AmplitudeScaling, Planner, Window};

const N: usize = 3_000_000;
const FS: f64 = 51_200.0;

/// Deterministic test signal: (1 + 0.3 cos 2π fc t + 0.1 cos 2π f_sf t) · cos 2π fm t
/// + 0.5 cos 2π·2fm t + uniform pseudo-noise in [−0.5, 0.5) (xorshift64*, fixed seed).
fn signal(fm: f64, fc: f64, fsf: f64) -> Vec<f64> {
    let mut s = 0x5eedu64;
    (0..N)
        .map(|i| {
            let t = i as f64 / FS;
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            let r = (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
            (1.0 + 0.3 * (2.0 * PI * fc * t).cos() + 0.1 * (2.0 * PI * fsf * t).cos())
                * (2.0 * PI * fm * t).cos()
                + 0.5 * (2.0 * PI * 2.0 * fm * t).cos()
                + (r - 0.5)
        })
        .collect()
}

fn bench_sideband(c: &mut Criterion) {
    let k = Kinematics::compute(&preset("xiao2020").unwrap(), 1000.0 / 60.0).unwrap();
    let (fm, fams, model) = families_for_stage(&k, 0).unwrap();
    let fc = fams
        .iter()
        .find(|f| f.name == "carrier")
        .unwrap()
        .spacing_hz;
    let fsf = fams
        .iter()
        .find(|f| f.name == "sun-fault")
        .unwrap()
        .spacing_hz;
    let x = signal(fm, fc, fsf);
    let params = SidebandParams::default();
    let mut planner = Planner::new();
    let s = amplitude_spectrum_with(&mut planner, &x, FS, Window::Hann, AmplitudeScaling::Peak)
        .unwrap();
    let mut g = c.benchmark_group("sideband");
    g.sample_size(10);
    g.bench_function(
        "spectrum + families 3e6 (xiao2020, 3 harmonics, n=6)",
        |b| {
            b.iter(|| {
                let s = amplitude_spectrum_with(
                    &mut planner,
                    black_box(&x),
                    FS,
                    Window::Hann,
                    AmplitudeScaling::Peak,
                )
                .unwrap();
                sideband_families(&s, fm, &fams, model.as_ref(), &params).unwrap()
            })
        },
    );
    g.bench_function("amplitude spectrum 3e6 hann", |b| {
        b.iter(|| {
            amplitude_spectrum_with(
                &mut planner,
                black_box(&x),
                FS,
                Window::Hann,
                AmplitudeScaling::Peak,
            )
            .unwrap()
        })
    });
    g.bench_function("families only (3 harmonics, n=6)", |b| {
        b.iter(|| sideband_families(black_box(&s), fm, &fams, model.as_ref(), &params).unwrap())
    });
    // realfft uses its input as scratch: each timed transform gets a fresh copy (made in the
    // untimed setup), or it would time transforms of garbage.
    for n in [N, 3 << 20] {
        let fft = planner.forward(n);
        let mut input = x[..n.min(N)].to_vec();
        input.resize(n, 0.0);
        let mut out = fft.make_output_vec();
        let mut scratch = fft.make_scratch_vec();
        g.bench_function(format!("rfft {n} (fresh input)"), |b| {
            b.iter_batched_ref(
                || input.clone(),
                |inp| {
                    fft.process_with_scratch(inp, &mut out, &mut scratch)
                        .unwrap()
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench_sideband);
criterion_main!(benches);
