//! System-identification benchmark (criterion): the issue-6 workload — 200 000 samples,
//! 4 inputs, ARX(na = 20, nb = 20, nk = 1): regressor/normal equations + least squares,
//! 4 path frequency responses (1024 frequencies) and 4 d2c (Tustin).
//!
//! ```text
//! cargo bench --bench sysid -- --sample-size 10
//! python3 tools/bench_numpy_arx.py        # numpy/scipy reference, for the ratio
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::random::Rng;
use gearscope::sysid::{d2c, fit, freqz, ArxParams};

const N: usize = 200_000;
const FS: f64 = 10_000.0;

/// Four white inputs and an output through a stable 4th-order ARX system plus noise.
fn data() -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut rng = Rng::new(0x5eed);
    let u: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..N).map(|_| rng.normal()).collect())
        .collect();
    let a = [1.0, -1.6, 1.2, -0.5, 0.1];
    let mut y = vec![0.0; N];
    for t in 0..N {
        let mut v = 0.1 * rng.normal();
        for k in 1..5 {
            if t >= k {
                v -= a[k] * y[t - k];
            }
        }
        for (i, ui) in u.iter().enumerate() {
            for j in 0..3 {
                if t > j {
                    v += (0.5 - 0.2 * i as f64 + 0.1 * j as f64) * ui[t - 1 - j];
                }
            }
        }
        y[t] = v;
    }
    (u, y)
}

fn bench_arx(c: &mut Criterion) {
    let (u, y) = data();
    let ur: Vec<&[f64]> = u.iter().map(|v| v.as_slice()).collect();
    let params = ArxParams::uniform(20, 20, 1, 4);
    let freqs: Vec<f64> = (0..1024).map(|k| k as f64 * FS / 2048.0).collect();
    let m = fit(&params, &ur, &y).unwrap();
    println!("method {:?}, rcond {:.2e}", m.method, m.rcond);
    c.bench_function("arx fit 200000x4 na=nb=20", |b| {
        b.iter(|| fit(&params, black_box(&ur), black_box(&y)).unwrap())
    });
    c.bench_function("arx 4 paths: freqz 1024 + d2c", |b| {
        b.iter(|| {
            for i in 0..4 {
                let p = m.path(i, FS).unwrap();
                black_box(freqz(&p, &freqs).unwrap());
                black_box(d2c(&p, None).unwrap());
            }
        })
    });
    c.bench_function("arx full: fit + 4 x (freqz 1024 + d2c)", |b| {
        b.iter(|| {
            let m = fit(&params, black_box(&ur), black_box(&y)).unwrap();
            for i in 0..4 {
                let p = m.path(i, FS).unwrap();
                black_box(freqz(&p, &freqs).unwrap());
                black_box(d2c(&p, None).unwrap());
            }
        })
    });
}

criterion_group!(benches, bench_arx);
criterion_main!(benches);
