//! Diagnosis benchmark (criterion), issue 7: `diagnose` on 60 s of a 51.2 kHz recording with a
//! tach — a simulated xiao2020 run at 1500 r/min (SNR 20 dB, once-per-turn tach), everything
//! included: tach processing, order tracking, the TSAs of sun, planet and ring, the order
//! spectrum, sideband and fault-line families, the decision against the calibration. Target:
//! ≤ 0.5 s on one core. Peak memory is measured on the CLI:
//!
//! ```text
//! cargo bench --bench diagnose -- --sample-size 10
//! gearscope simulate --gearbox xiao2020 --rpm 1500 --duration 60 --snr 20 --out /tmp/d60.wav
//! /usr/bin/time -v gearscope diagnose /tmp/d60.wav --tach-channel tach --jobs 1
//! ```
//!
//! Figures, 2026-12-13 (criterion mean [interval]; old = the bench binary of 895dd90, runs
//! alternated in one sitting; results byte-identical between the two builds):
//!
//! | sitting | before (895dd90) | after (TSA row evaluation, shared window, pooled buffers) |
//! |---|---|---|
//! | helper, quiet (load ≈ 1) | 426, 419, 416 ms | 361, 388, 383 ms |
//! | helper, loaded (load ≈ 3.5) | 479, 454, 523 ms | 458, 350, 400 ms |
//! | 17:53 UTC (load 1.3–1.9) | 571 [541, 599], 580 [563, 599] ms | 454 [436, 472], 489 [476, 502] ms |
//!
//! **After the fault-lattice test** (bed9eab…08a3592: carrier-synchronous residual of the
//! record, per-member lattice masks), 23:01 UTC, otherwise idle: **839 ms [802, 873]**
//! (+71 %): over the 0.5 s target. `perf` on the CLI: page faults 17 % (fresh 25 MB residual,
//! its spectrum, one mask per member), `sincos` 6.8 % and `Window::kernel` 4.1 % (the
//! residual FFT's Hann window; the peak refinement on a padded spectrum takes the searched
//! path), the residual itself 5 %, the TSAs 15 %. Re-timed at 23:33 UTC with f9945f3 (which
//! skips the peak fit for lines that fail the level test): 598 ms [586, 609].
//!
//! **After the speed work** (this session's commits 4554a76…: FFT plans and windows shared
//! process-wide in a bounded least-recently-used list, as scipy.fft keeps its plans; the
//! ring's TSA and the carrier residual from one pass on a 5-smooth grid; TSA densities
//! 5-smooth instead of powers of two), old = f9945f3, runs alternated, criterion means:
//!
//! | sitting (01:00–01:02 UTC) | old | new | ratio |
//! |---|---|---|---|
//! | quieter | 634, 567 ms | 464, 416 ms | 0.73, 0.73 |
//! | slower (the VM's speed varies ±30 % within minutes) | 795, 793 ms | 562, 573 ms | 0.71, 0.72 |
//!
//! At 23:33 UTC, the quietest sitting of the session, old measured 598 ms; at the ratio 0.72
//! that is ≈ 430 ms, inside the 0.5 s target, but the slower sitting above is not. Each
//! iteration makes a fresh `Planner`, so after the first iteration plans and windows come
//! from the shared list: the figure is a batch's per-file cost. A single-file CLI run pays
//! planning once (≈ 70 ms, `perf`): `/usr/bin/time` of the command above, alternated,
//! 1.05–1.09 s new against 1.08–1.18 s old in the slow sitting (it also reads the 2-channel
//! WAV). Same-sitting on-CPU medians of a scratch loop (fresh planner per run, 12 runs):
//! 700/696 → 536/520 ms with the shared plans and the one-pass residual.
//!
//! Peak RSS of the CLI command above: 241 MB before the TSA row work, 194 MB after it,
//! 333 MB with the fault-lattice test (the residual's plan, window and spectrum); the speed
//! work leaves it at 334 MB. Remaining cost (quiet):
//! TSAs ≈ 85 ms, kurtogram ≈ 65 ms, resampling ≈ 55 ms, FFT planning 30–55 ms, order-spectrum
//! FFT ≈ 25 ms.
//!
//! **The lattice band at fs/4** (`BAND_TOP`, 2026-12-14; old = the build before it, runs
//! alternated): at 51.2 kHz the lattice tests now reach 12.8 kHz instead of 6.4 kHz, twice
//! the candidates. With every candidate's peak fit it cost +60–130 ms here
//! (criterion 592/551 → 647/683 ms). Skipping the fit of bins that cannot refine onto the
//! lattice point (same answers, byte-identical validate output) took most of that back:
//!
//! | measure (same sitting, alternated) | old | new |
//! |---|---|---|
//! | scratch loop, on-CPU min / median of 12, fresh planner (slow sitting) | 550–566 / 574–581 ms | 613–622 / 624–629 ms |
//! | the same, quieter sitting (8 runs) | 364–368 / 388 ms | 380–392 / 392–400 ms |
//! | criterion mean (noisy sitting) | 446, 471 ms | 561, 595 ms |
//! | criterion mean (steady sitting, intervals ±4 ms) | 579, 570 ms | 618, 623 ms |
//! | CLI, `/usr/bin/time` user / peak RSS | 0.75–0.78 s / 333.5 MB | 0.81–0.83 s / 333.5 MB |
//!
//! So ≈ +7–10 % (the steady criterion pair: +8 %); the noisy pair, taken while the VM's
//! speed swung by ±30 %, says more. The 0.5 s target holds only in a quiet sitting.
//!
//! **Eleventh session** (mesh-band check, baseline rate check, regular sidebands split off
//! the crack features and the misalignment finding; old = ffec158, runs alternated, quiet
//! sitting 08:26 UTC 2026-12-14): criterion 433 [427, 440], 424 [404, 444] ms old against
//! 423 [405, 434], 444 [422, 462] ms new — no difference beyond the sitting's scatter. CLI
//! on the 60 s record (`simulate -g xiao2020 --rpm 1500 --duration 60 --fs 51200 --snr 30
//! --seed 1`, then `diagnose --tach-channel 1`): 0.50 / 0.49 s user, 333.6 / 333.7 MB peak
//! RSS, old / new.
//!
//! **Fifteenth session** (WAV decoding straight from the bytes; old = 24fe9f3, runs
//! alternated, 16:12 UTC 2026-12-14, load 1.4–1.9), CLI on that 60 s record, `--jobs 1`,
//! `/usr/bin/time` user / sys / wall, five runs each: old 0.46–0.59 / 0.20–0.30 /
//! 0.69–0.90 s (median wall 0.72), new 0.41–0.53 / 0.19–0.30 / 0.63–0.83 s (median wall
//! 0.65); peak RSS 357 MB both. The system time is the page faults of that peak (massif:
//! 69 MB of FFT twiddles and 49 MB of window coefficients cached, ≈ 14 work buffers of
//! 25 MB): earlier figures gave user time only, and the wall time of a single-file run is
//! over the 0.5 s target.
//!
//! **Sixteenth session** (2026-12-14, old = 586df5e; all outputs byte-identical: the 60 s
//! record's JSON, the fixtures, `validate --cases 300 --seed 1`'s matrix and AUCs):
//! the recording's channels moved into their signals instead of copied
//! (`Recording::into_signals`), windows of ≥ 2²⁰ samples computed while the record is copied
//! instead of cached, WAV data read in 1 MiB blocks (no whole-file byte buffer), the speed
//! check's ±1-bin maxima tabled, the record spectrum's lattice-band median taken once
//! instead of eight times (`nonsync::Band`), the kurtogram's demodulation without a
//! `cycle()` iterator. CLI on the 60 s record, `--jobs 1`, 10 runs each alternated:
//!
//! | sitting | old wall median (min) | new wall median (min) | page faults | peak RSS |
//! |---|---|---|---|---|
//! | 19:04 UTC, load 0.1 | 0.730 (0.690) s | 0.625 (0.610) s | 102 427 → 78 756 | 335 → 282 MB |
//! | 18:54 UTC, disk busy | 0.895 (0.710) s | 0.760 (0.630) s | | |
//!
//! (user 0.52 → 0.455 s, sys 0.22 → 0.16 s in the first sitting.) Instructions (callgrind,
//! deterministic): 4.92 G before the last two changes → 4.67 G. Criterion in one sitting,
//! alternated: old 597, 539 ms; new 512, 563 ms — inside the VM's scatter (the bench does
//! not read the WAV, and its windows were already cached across iterations). What is left
//! (perf, callgrind): planning the two ≈ 3·10⁶-point real FFTs (the record's order spectrum
//! and the carrier residual's, 40–50 ms each: one `sin_cos` per twiddle, 73 MB of twiddles)
//! ≈ 15 %; page faults of the ≈ 280 MB the analysis touches ≈ 25 % (the two channels 49 MB,
//! the angle-domain record and its spline coefficients 47 MB, FFT buffers 50 MB, two spectra
//! with their frequency vectors 50 MB, the residual 25 MB); the TSAs' spline evaluation
//! ≈ 15 %; the kurtogram ≈ 8 %. **A single-file run is still over the 0.5 s target** on this
//! machine; a batch of four copies of the record (`--jobs 1`, plans shared), alternated:
//! old 2.07, 2.07 s, new 1.84, 1.91 s — ≈ 0.47 s per file.
//!
//! **Tried and not kept (2026-12-14, 0e01de9):** on one core (`taskset -c 0`) the same run
//! took 0.57–0.59 s wall, 78 760 page faults, 289 MB. Asking for transparent huge pages on
//! blocks ≥ 4 MiB (a global allocator calling `madvise(MADV_HUGEPAGE)`; THP is `madvise` on
//! this kernel) cut the faults to 33 000, and runs started right after another run took
//! 0.49–0.51 s. But a run started after 3 s idle took 0.65–0.76 s (sys 0.24–0.33 s), against
//! 0.57–0.63 s without the advice: the VM hands free 2 MiB blocks back to its host (free
//! page reporting), so a huge page is faulted twice, once in the guest and once in the host.
//! A one-off diagnosis, the usual case, got slower; the allocator was dropped. glibc's own
//! `GLIBC_TUNABLES=glibc.malloc.hugetlb=1` behaves the same. Keeping freed memory in the
//! heap (`mmap_threshold` and `trim_threshold` at their maximum) saved only 6 000 faults
//! (0.58 → 0.55 s): almost every fault is a first touch of the 290 MB peak (massif: FFT work
//! buffers 132 MB, two plans' twiddles 52 MB, the channel 25 MB, two spectra 50 MB, the
//! angle-domain record 25 MB). Planning is 15 % of the run (`sin_cos` for 6·10⁶ twiddles,
//! half of it glibc's rounding-mode save and restore), inside rustfft.
//!
//! **Nineteenth session** (2026-12-15, old = b903b0c): FFTs of ≥ 2²⁰ points by the four-step
//! decomposition (`spectral::FourStepReal`, planned in `O(√n)`), so the two ≈ 3·10⁶-point
//! plans (70–76 ms each, cold) are gone. CLI on a 60 s record (`simulate -g xiao2020 --rpm
//! 1500 --duration 60 --fs 51200 --snr 30 --seed 1 --fault crack:member=sun,depth=1.8mm,angle=60deg`,
//! then `diagnose --tach-channel 1 --jobs 1` under `taskset -c 0`), 15 runs each alternated,
//! 00:50 UTC: wall min / first quartile / median 0.59 / 0.62 / 0.64 s old, 0.51 / 0.56 /
//! 0.58 s new (median user 0.46 → 0.44 s, sys 0.17 → 0.13 s); page faults 78 800 → 60 800;
//! peak RSS 289 → 217 MB (the four-step needs no transform-length scratch and no twiddle
//! tables). The JSON differs from old only in the last digits of a few values. Criterion
//! (plans cached across iterations, so the planning saved does not show; the four-step run
//! is ≈ 12 ms slower than realfft's at this length, twice per record), alternated: old
//! 478, 458 ms, new 476, 478 ms. **A single-file run is still over the 0.5 s target** in
//! this sitting except at its fastest (0.51 s). Also tried: a whole-row interior path for
//! the TSA's spline evaluation (no gain, dropped).
//!
//! Then the carrier residual's order spectrum windowed and padded in place
//! (`order_spectrum_owned`, the residual's buffer reserved for the padding), outputs
//! byte-identical: peak RSS 217 → 193 MB, page faults 60 800 → 54 800. Three builds
//! alternated, 11 runs each, 01:40 UTC (a faster sitting): b903b0c min / median 0.57 /
//! 0.58 s, the four-step alone 0.51 / 0.52 s, both changes 0.50 / 0.51 s (median user 0.42 →
//! 0.39 s, sys 0.16 → 0.11 s). Tried and dropped: pooled work buffers too small for a
//! request replaced by fresh ones instead of grown (faults up by 1 500). Last, the TSA's
//! interior rows evaluated two positions per step (byte-identical; a 1500-revolution TSA
//! 34–35 → 30–34 ms best of 8): at this level inside the scatter (median 0.55 s both,
//! 9 runs alternated, 02:10 UTC).
//!
//! **Twentieth session** (2026-12-15, old = c278c75): the zero-padded residual spectrum's
//! peak fits take their three kernel values from one `sin_cos` (`ScaledTriplet`) instead of
//! three sines; outputs byte-identical (60 s JSON, README fixtures, `validate --cases 30
//! --seed 5`, the calibration). CLI, 11 runs each alternated, 03:35 UTC: old min / median
//! 0.49 / 0.50 s, new 0.48 / 0.48 s (median user 0.39 → 0.36 s); peak RSS 193 MB, page
//! faults 54 800 (unchanged). Criterion: 446 ms [435, 460]. perf (`-e cpu-clock`, dwarf
//! call graphs) of the new build: page faults ≈ 20 % of the run (first touches: the WAV's two
//! channels 22 % of them, the record's order spectrum 11 %, the angle-domain record 9 %, the
//! residual spectrum 9 %; a fault costs ≈ 1.6 µs on this VM, and `MADV_POPULATE_WRITE`
//! saves only ≈ 10 % of that, measured on 200 MB); the four-step transforms 10 %; the
//! TSAs' spline evaluation 7.5 %. Tried and dropped (alternated, no gain beyond the VM's
//! scatter): the four-step split in 16 × 16 tiles (bit-identical), software prefetch 2–32
//! rows ahead in its gather, the spectrum's magnitudes written into the FFT input buffer
//! with pooled frequency vectors (faults up 900), `MALLOC_TRIM_THRESHOLD_` raised (faults
//! −6 000, wall time unchanged).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearscope::diagnose::{calibration, diagnose_with, setup, Speed};
use gearscope::gearbox::preset;
use gearscope::sim::{simulate, SimulationConfig};
use gearscope::spectral::Planner;
use gearscope::{Signal, Unit};

fn bench_diagnose(c: &mut Criterion) {
    let g = preset("xiao2020").unwrap();
    let mut cfg = SimulationConfig::new(g.clone());
    cfg.rpm = 1500.0;
    cfg.duration_s = 60.0;
    cfg.snr_db = Some(20.0);
    let sim = simulate(&cfg, &mut |_| {}).unwrap();
    let fs = cfg.fs;
    let mut ch = sim.channels.into_iter();
    let accel = Signal::new(ch.next().unwrap(), fs, Unit::MetrePerSecondSquared).unwrap();
    let tach = Signal::new(ch.last().unwrap(), fs, Unit::Volt).unwrap();
    let reference = calibration().unwrap();
    let mut group = c.benchmark_group("diagnose");
    group.sample_size(10);
    group.bench_function("xiao2020_60s_51k2_tach", |b| {
        b.iter(|| {
            let mut planner = Planner::with_threads(1);
            let speed = Speed::Tach {
                signal: tach.clone(),
                pulses_per_rev: 1,
            };
            let st = setup(&mut planner, &accel, Some(&g), Some(&speed), None).unwrap();
            black_box(diagnose_with(&mut planner, &accel, &st, &reference, None).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, bench_diagnose);
criterion_main!(benches);
