//! Envelope-pipeline benchmarks (criterion): 4th-order Butterworth band-pass (designed
//! outside the timing), zero-phase sosfiltfilt, Hilbert envelope, Hann envelope spectrum on
//! 2^22 samples; the same up to 1 kHz only by baseband demodulation
//! ([`envelope_spectrum_to_with`]); and the stages alone.
//!
//! ```text
//! cargo bench --bench envelope -- --sample-size 10
//! python3 tools/bench_scipy_envelope.py      # the same pipeline in scipy, for the ratio
//! ```

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::envelope::{
    envelope_spectrum_to_using, envelope_spectrum_to_with, envelope_spectrum_with, envelope_with,
    BandFilter, EnvelopeParams,
};
use gearscope::filter::{butter, sosfiltfilt, BType};
use gearscope::random::Rng;
use gearscope::spectral::{amplitude_spectrum_with, AmplitudeScaling, Planner, Window};

const N: usize = 1 << 22;
const FS: f64 = 48_000.0;

fn bench_envelope(c: &mut Criterion) {
    let mut rng = Rng::new(12345);
    let x: Vec<f64> = (0..N).map(|_| rng.normal()).collect();
    let params = EnvelopeParams {
        band: Some((2000.0, 6000.0)),
        order: 4,
        window: Window::Hann,
    };
    let mut planner = Planner::new();
    envelope_spectrum_with(&mut planner, &x, FS, &params).unwrap(); // plans + window cached
    let mut g = c.benchmark_group("envelope");
    g.sample_size(10);
    g.bench_function(
        "pipeline 2^22 (bandpass 4, sosfiltfilt, hilbert, spectrum)",
        |b| b.iter(|| envelope_spectrum_with(&mut planner, black_box(&x), FS, &params).unwrap()),
    );
    envelope_spectrum_to_with(&mut planner, &x, FS, &params, 1000.0).unwrap();
    g.bench_function(
        "pipeline to 1 kHz 2^22 (bandpass 4 as |H|^2 on bins, baseband hilbert, spectrum)",
        |b| {
            b.iter(|| {
                envelope_spectrum_to_with(&mut planner, black_box(&x), FS, &params, 1000.0).unwrap()
            })
        },
    );
    g.bench_function(
        "pipeline to 1 kHz 2^22 (bandpass 4, sosfiltfilt, baseband hilbert, spectrum)",
        |b| {
            b.iter(|| {
                envelope_spectrum_to_using(
                    &mut planner,
                    black_box(&x),
                    FS,
                    &params,
                    1000.0,
                    BandFilter::Time,
                )
                .unwrap()
            })
        },
    );
    let sos = butter(4, &[2000.0, 6000.0], BType::Bandpass, FS).unwrap();
    g.bench_function("sosfiltfilt 2^22, 4 sections", |b| {
        b.iter(|| sosfiltfilt(&sos, black_box(&x)).unwrap())
    });
    g.bench_function("envelope (hilbert) 2^22", |b| {
        b.iter(|| envelope_with(&mut planner, black_box(&x)).unwrap())
    });
    g.bench_function("amplitude spectrum 2^22 hann", |b| {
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
    g.finish();
}

criterion_group!(benches, bench_envelope);
criterion_main!(benches);
