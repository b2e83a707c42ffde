//! Adaptive Gauss–Legendre quadrature used by the potential-energy integrals.
//!
//! Each panel is integrated with the 8-point Gauss–Legendre rule and compared with the sum over
//! its two halves; a panel is accepted when the two agree to `rtol` relative to the panel value
//! (or `1e-300` absolute). Smooth integrands (the healthy compliance integrands are analytic on
//! the closed interval) converge in one or two levels; discontinuities must be split by the
//! caller (the crack boundary is).

const X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

fn gl8<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64) -> f64 {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut s = 0.0;
    for i in 0..4 {
        s += W[i] * (f(c - h * X[i]) + f(c + h * X[i]));
    }
    s * h
}

fn adapt<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, whole: f64, rtol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let left = gl8(f, a, m);
    let right = gl8(f, m, b);
    let two = left + right;
    if depth == 0 || (two - whole).abs() <= rtol * two.abs().max(1e-300) {
        two
    } else {
        adapt(f, a, m, left, rtol, depth - 1) + adapt(f, m, b, right, rtol, depth - 1)
    }
}

/// ∫ₐᵇ f with relative accuracy ≈ `rtol` (adaptive 8-point Gauss–Legendre, depth ≤ 30).
/// Returns 0 for an empty interval and a signed value when `b < a`.
pub(crate) fn integrate<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, rtol: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let whole = gl8(&f, a, b);
    adapt(&f, a, b, whole, rtol, 30)
}

#[cfg(test)]
mod tests {
    use super::integrate;

    #[test]
    fn polynomials_and_transcendentals() {
        // 8-point GL is exact for degree 15.
        let p = integrate(|x| x.powi(15) + 3.0 * x * x, 0.0, 2.0, 1e-12);
        assert!((p - (2f64.powi(16) / 16.0 + 8.0)).abs() < 1e-9);
        let s = integrate(f64::sin, 0.0, std::f64::consts::PI, 1e-12);
        assert!((s - 2.0).abs() < 1e-12);
        let r = integrate(|x: f64| 1.0 / (1e-2 + x).powi(3), 0.0, 1.0, 1e-12);
        let exact = 0.5 * (1e-2f64.powi(-2) - 1.01f64.powi(-2));
        assert!((r / exact - 1.0).abs() < 1e-10);
    }
}
