//! A reused `Planner` must give bit-identical results to a fresh one, whatever it processed
//! before (its pooled work buffers, plan and window caches are implementation details).

use gearscope::diagnose::{draw_case, simulate_features, GeometryPool};
use gearscope::spectral::Planner;

/// Features of validation case `i` (seed 3, SNR 0…20 dB, mixed geometries) as text: Rust's
/// `{:?}` of an `f64` is the shortest string that parses back to the same bits, so equal text
/// means bit-equal numbers.
fn case_features(planner: &mut Planner, i: usize) -> String {
    let (cfg, _) = draw_case(3, i, (0.0, 20.0), &GeometryPool::Mixed).unwrap();
    let (_, f) = simulate_features(planner, &cfg).unwrap();
    format!("{f:?}")
}

#[test]
fn diagnosis_features_do_not_depend_on_what_the_planner_ran_before() {
    let cases = [0usize, 1, 2, 3, 4, 5];
    let fresh: Vec<String> = cases
        .iter()
        .map(|&i| case_features(&mut Planner::new(), i))
        .collect();
    // One planner through the cases forwards, then backwards.
    let mut p = Planner::new();
    for (k, &i) in cases.iter().enumerate() {
        assert_eq!(
            case_features(&mut p, i),
            fresh[k],
            "case {i}, forward order"
        );
    }
    for (k, &i) in cases.iter().enumerate().rev() {
        assert_eq!(
            case_features(&mut p, i),
            fresh[k],
            "case {i}, reverse order"
        );
    }
}

/// A deterministic test signal of length `n` (no two samples alike).
fn signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| ((i * 7919 % 1009) as f64 / 1009.0 - 0.5) + (0.37 * i as f64).sin())
        .collect()
}

/// The lengths that divide `n` (≥ 10, < n), largest first: the sub-FFTs a mixed-radix plan
/// of `n` may be built on.
fn divisors(n: usize) -> Vec<usize> {
    (10..n).rev().filter(|d| n.is_multiple_of(*d)).collect()
}

#[test]
fn fft_plans_do_not_depend_on_the_lengths_planned_before() {
    use realfft::num_complex::Complex;
    // Lengths with many mixed-radix factorisations (the diagnosis uses record, segment and
    // TSA lengths like these).
    for n in [1536usize, 6000, 12_288, 46_080, 65_536] {
        let x = signal(n);
        let real_fft = |p: &mut Planner| {
            let mut input = x.clone();
            let mut out = vec![Complex::new(0.0, 0.0); n / 2 + 1];
            p.forward(n).process(&mut input, &mut out).unwrap();
            out
        };
        let complex_fft = |p: &mut Planner| {
            let mut z: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, -0.5 * v)).collect();
            p.complex_forward(n).process(&mut z);
            z
        };
        let bits = |v: &[Complex<f64>]| -> Vec<(u64, u64)> {
            v.iter().map(|c| (c.re.to_bits(), c.im.to_bits())).collect()
        };
        let (r0, c0) = (
            real_fft(&mut Planner::new()),
            complex_fft(&mut Planner::new()),
        );
        // A planner that has planned (and run) every sub-length first, real and complex.
        let mut used = Planner::new();
        for d in divisors(n).into_iter().chain(divisors(n / 2)) {
            let mut z = vec![Complex::new(1.0, 0.0); d];
            used.complex_forward(d).process(&mut z);
            used.forward(d);
        }
        assert_eq!(bits(&real_fft(&mut used)), bits(&r0), "real FFT, n = {n}");
        assert_eq!(
            bits(&complex_fft(&mut used)),
            bits(&c0),
            "complex FFT, n = {n}"
        );
        // Outside truth: the bins match the DFT sum Σ x[j] e^{−j2πkj/n} (a few bins).
        for k in [0, 1, n / 7, n / 2] {
            let w = -2.0 * std::f64::consts::PI / n as f64;
            let dft = x
                .iter()
                .enumerate()
                .fold(Complex::new(0.0, 0.0), |a, (j, &v)| {
                    let ph = w * ((j * k) % n) as f64;
                    a + Complex::new(v * ph.cos(), v * ph.sin())
                });
            assert!(
                (r0[k] - dft).norm() < 1e-9 * n as f64,
                "n = {n}, k = {k}: {} vs {dft}",
                r0[k]
            );
        }
    }
}
