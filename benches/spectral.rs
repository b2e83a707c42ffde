//! Spectral benchmarks (criterion). Planning and input generation happen outside `iter`;
//! only execution is timed.
//!
//! ```text
//! cargo bench --bench spectral -- --sample-size 10
//! python3 tools/bench_scipy_welch.py      # the same welch in scipy, for the ratio
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::spectral::{welch_with, Complex, FourStepReal, Planner, WelchParams, Window};
use realfft::{RealFftPlanner, RealToComplex};

/// Deterministic pseudo-noise in [−1, 1) (xorshift64*, fixed seed).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            let r = s.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

fn bench_welch(c: &mut Criterion) {
    // 60 s at 51.2 kHz, nperseg 65 536, Hann, 50 % overlap → 92 segments.
    let x = noise(3_072_000, 0x5eed);
    let params = WelchParams {
        window: Window::Hann,
        ..WelchParams::new(65_536)
    };
    for threads in [1, 2] {
        let mut planner = Planner::with_threads(threads);
        welch_with(&mut planner, &x, 51_200.0, &params).unwrap(); // plan + window cached
        let name = format!("welch 3072000 nperseg 65536 hann 50% threads {threads}");
        c.bench_function(&name, |b| {
            b.iter(|| welch_with(&mut planner, black_box(&x), 51_200.0, &params).unwrap())
        });
    }
}

fn bench_rfft(c: &mut Criterion) {
    let mut planner = Planner::new();
    for n in [1usize << 16, 1 << 20, 1_000_000] {
        let fft = planner.forward(n);
        let x = noise(n, 7);
        let mut input = x.clone();
        let mut out = vec![Complex::new(0.0, 0.0); n / 2 + 1];
        let mut scratch = fft.make_scratch_vec();
        c.bench_function(&format!("rfft {n}"), |b| {
            b.iter(|| {
                input.copy_from_slice(&x);
                fft.process_with_scratch(&mut input, &mut out, &mut scratch)
                    .unwrap();
                black_box(&out);
            })
        });
    }
}

/// A long, once-used real FFT (the order spectrum of 60 s at 51.2 kHz: 1500 revolutions of
/// 2048 samples): planning and running, realfft's plan against the four-step one
/// (`spectral::FourStepReal`), and each run alone.
fn bench_long_rfft(c: &mut Criterion) {
    let n = 3_072_000;
    let x = noise(n, 9);
    let mut input = x.clone();
    let mut out = vec![Complex::new(0.0, 0.0); n / 2 + 1];
    // One transform of `x` (the input is work space, so it is refilled first).
    let run = |fft: &dyn RealToComplex<f64>,
               input: &mut Vec<f64>,
               out: &mut Vec<Complex<f64>>,
               scratch: &mut Vec<Complex<f64>>| {
        input.copy_from_slice(&x);
        fft.process_with_scratch(input, out, scratch).unwrap();
    };
    // Plan + run: the plan and its scratch made inside the timed loop, as a one-off use.
    c.bench_function(&format!("rfft {n} realfft plan+run"), |b| {
        b.iter(|| {
            let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
            run(
                fft.as_ref(),
                &mut input,
                &mut out,
                &mut fft.make_scratch_vec(),
            );
            black_box(&out);
        })
    });
    c.bench_function(&format!("rfft {n} four-step plan+run"), |b| {
        b.iter(|| {
            let fft = FourStepReal::new(n).unwrap();
            run(&fft, &mut input, &mut out, &mut fft.make_scratch_vec());
            black_box(&out);
        })
    });
    // Run alone: plan and scratch made once, outside.
    let realfft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut scratch = realfft.make_scratch_vec();
    c.bench_function(&format!("rfft {n} realfft run"), |b| {
        b.iter(|| run(realfft.as_ref(), &mut input, &mut out, &mut scratch))
    });
    let four = FourStepReal::new(n).unwrap();
    let mut scratch = four.make_scratch_vec();
    c.bench_function(&format!("rfft {n} four-step run"), |b| {
        b.iter(|| run(&four, &mut input, &mut out, &mut scratch))
    });
}

criterion_group!(benches, bench_welch, bench_rfft, bench_long_rfft);
criterion_main!(benches);
