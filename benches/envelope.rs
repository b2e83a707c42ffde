//! Envelope-pipeline benchmarks (criterion): 4th-order Butterworth band-pass (designed
//! outside the timing), zero-phase sosfiltfilt, Hilbert envelope, Hann envelope spectrum on
//! 2^22 samples; the same up to 1 kHz only by baseband demodulation
//! ([`envelope_spectrum_to_with`]) with the band-pass as `|H|²` on the DFT bins (the default,
//! [`BandFilter::Frequency`]) and with sosfiltfilt ([`BandFilter::Time`]); and the stages alone.
//!
//! ```text
//! cargo bench --bench envelope -- --sample-size 10
//! python3 tools/bench_scipy_envelope.py      # the same pipeline in scipy, for the ratio
//! ```
//!
//! Figures, 2026-12-13, 2 vCPU shared with other sessions' builds (load 3.5–5 throughout, so
//! absolute times vary ±40 % between runs; a raw 2^22 realfft on fresh input took 42–64 ms in
//! these runs against ≈ 40 ms on a quiet machine). Each row: this bench (criterion mean) and
//! best-of-15 runs of the same calls, and scipy 1.17.1 / numpy 2.4.6
//! (`tools/bench_scipy_envelope.py`, best of 7) run right after, in the same sitting.
//!
//! | what | before (ab5bc38, load ≈ 2.5) | after | scipy, same sittings |
//! |---|---|---|---|
//! | full pipeline 2^22 | 368 ms (scipy 595 ms: 1.6×) | 287–490 ms | 958–1294 ms: **2.6–3.7×** |
//! | to 1 kHz, `|H|²` on bins (default) | — | 95–176 ms | full 958–1294 ms: **7.4–12.6×**; `pipeline_to` 506–633 ms: **3.4–6.7×** |
//! | to 1 kHz, sosfiltfilt | 183 ms (scipy 595 / 328 ms: 3.3× / 1.8×) | 196–295 ms | — |
//! | sosfiltfilt, 4 sections | 107 ms (2.7 raw FFTs) | 62–140 ms (1.2–1.5 raw FFTs) | 186–220 ms |
//! | amplitude spectrum 2^22 | 99 ms (2.5 raw FFTs) | 69–154 ms (1.1–1.9 raw FFTs) | — |
//!
//! The full-rate pipeline needs three 2^22 transforms (Hilbert forward and inverse, spectrum)
//! plus the IIR passes, so it stays near 3× scipy single-threaded; the band-limited one needs
//! one, and is the bearing-diagnosis path.
//!
//! ### 2026-12-13, 14:45–14:56 UTC (env-full): the ≥ 5× target was not reached
//!
//! Load (`uptime`) 3.7–5.7 on the 2 vCPUs throughout (another session building), so every
//! figure is ~1.2–1.5× the quiet-machine one and 2 threads cannot be shown to help. Same
//! commands as above; scipy right after ours in each sitting. All single-threaded.
//!
//! | what | ours | scipy 1.17.1, same sitting | ratio |
//! |---|---|---|---|
//! | full pipeline 2^22 (sosfiltfilt; mean removal fused into the spectrum pass) | 288–334 ms (3 sittings; 317 ms at load 5.7→4.2) | best 1022–1170 ms | **3.2–4.1×** |
//! | to 1 kHz, `|H|²` on bins | 111–118 ms | `pipeline_to` best 518–527 ms | 4.5–4.7× |
//! | sosfiltfilt / hilbert / amplitude spectrum | 76 / 150 / 100 ms | 195 / 922 / 407 ms | — |
//!
//! Evaluated and dropped (commits 6de45a3, d44b97e; measured in these sittings):
//! - full band with the band-pass as `|H|²` on the bins inside the Hilbert transform (rfft,
//!   one complex inverse FFT of 2^22, no IIR): 316 / 356 ms against 288 / 334 ms for the
//!   sosfiltfilt pipeline run in the same sittings. The Time pipeline gets `Re a = y` free and
//!   needs only a real inverse for `Im a`; the Frequency form must also invert `y`, and the
//!   2^22 complex inverse (≈ 2 real ones) costs more than the 4-section IIR pass it replaces.
//! - four-step (Bailey) FFTs split over scoped threads (bit-identical for any thread count,
//!   1e-12 against rustfft and the DFT sum): 2^22 complex in 210–320 ms against rustfft's
//!   112–170 ms, 2 threads no faster under this load; each 64 MB transpose took 40–77 ms against
//!   a 16–21 ms copy. Faster 2-thread figures would need a quiet machine and a transpose near
//!   copy speed; scipy's pipeline is single-threaded, so a ≥ 5× reached that way would be a
//!   2-thread figure.
//!
//! ### 2026-12-13, 18:26–18:30 UTC: quiet machine (load 0.4–0.8), the floor measured
//!
//! | what | ours (criterion mean) | scipy 1.17.1, same sitting (best of 7) | ratio |
//! |---|---|---|---|
//! | full pipeline 2^22 (sosfiltfilt, Hilbert, spectrum) | 220 ms | 631 ms | **2.9×** |
//! | to 1 kHz, `|H|²` on bins | 67 ms | full 631 ms / `pipeline_to` 273 ms | 9.4× / 4.1× |
//! | to 1 kHz, sosfiltfilt | 114 ms | — | — |
//! | sosfiltfilt / hilbert / amplitude spectrum | 53 / 113 / 70 ms | 110 / 363 / 166 ms | — |
//!
//! The floor of the full-rate pipeline with the crates we use: rustfft 6 / realfft 3 on
//! 2^22 f64 here (a scratch timing loop, `RUSTFLAGS` unset, 3 rounds of 5): real forward
//! 34 ms, real inverse 30 ms, complex inverse 73 ms (each net of a 20 ms fresh-buffer
//! copy). Any full-rate route needs a forward transform, an inverse of the analytic signal
//! (one complex or two real) and the envelope's forward transform: ≥ 34 + 64 + 34 = 132 ms
//! before the band-pass, magnitude and window passes, against the 126 ms that 5× of scipy's
//! 631 ms allows. So 5× on the full-rate pipeline is not reachable single-threaded in f64
//! with these FFTs; the band-limited pipeline ([`envelope_spectrum_to_with`], an envelope
//! spectrum up to a chosen fmax) reaches it against scipy's full pipeline, not against the
//! same band-limited computation in numpy (4.1×). `gearscope envelope` and the bearing
//! diagnosis run the full-rate pipeline.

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
