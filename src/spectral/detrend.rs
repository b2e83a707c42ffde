//! [`Detrend`] and [`detrend`]: remove a constant or least-squares line, as
//! scipy.signal.detrend.

use serde::{Deserialize, Serialize};

/// Trend removed from each segment before windowing (scipy `detrend=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Detrend {
    /// Nothing removed (scipy `detrend=False`).
    None,
    /// The mean is removed (scipy `'constant'`, the default of `welch`).
    #[default]
    Constant,
    /// The least-squares straight line is removed (scipy `'linear'`).
    Linear,
}

/// The trend of `x` as `(a, b)` with `trend[i] = a + b·(i − (n−1)/2)`.
///
/// ```text
/// Constant: a = mean(x), b = 0
/// Linear:   a = mean(x), b = Σ (i − c) x_i / Σ (i − c)²,  c = (n − 1)/2   (least squares)
/// ```
pub(crate) fn trend(x: &[f64], kind: Detrend) -> (f64, f64) {
    let n = x.len();
    if n == 0 || kind == Detrend::None {
        return (0.0, 0.0);
    }
    let mean = sum(x) / n as f64;
    if kind == Detrend::Constant || n < 2 {
        return (mean, 0.0);
    }
    let c = (n - 1) as f64 / 2.0;
    // Σ (i − c) x_i = Σ i·x_i − c·Σ x_i
    let num = weighted_index_sum(x) - c * mean * n as f64;
    // Σ (i − c)² = n (n² − 1) / 12
    let nf = n as f64;
    let den = nf * (nf * nf - 1.0) / 12.0;
    (mean, num / den)
}

/// Σ x with eight independent accumulators (vectorisable; a single accumulator is bound by
/// the latency of the floating-point add).
pub(crate) fn sum(x: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let chunks = x.chunks_exact(8);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v;
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// Σ i·x_i, vectorisable like [`sum`].
fn weighted_index_sum(x: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let chunks = x.chunks_exact(8);
    let base = x.len() - chunks.remainder().len();
    let rest: f64 = chunks
        .remainder()
        .iter()
        .enumerate()
        .map(|(i, v)| (base + i) as f64 * v)
        .sum();
    for (j, c) in chunks.enumerate() {
        let i0 = (8 * j) as f64;
        for (l, (a, v)) in acc.iter_mut().zip(c).enumerate() {
            *a += (i0 + l as f64) * v;
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// Removes the trend of `x` in place (see [`detrend`]).
pub fn detrend_in_place(x: &mut [f64], kind: Detrend) {
    let (a, b) = trend(x, kind);
    if kind == Detrend::None {
        return;
    }
    let c = (x.len().max(1) - 1) as f64 / 2.0;
    for (i, v) in x.iter_mut().enumerate() {
        *v -= a + b * (i as f64 - c);
    }
}

/// `x` minus its constant or least-squares linear trend, as `scipy.signal.detrend(x, type=…)`
/// (without breakpoints).
///
/// ```text
/// Constant: y_i = x_i − mean(x)
/// Linear:   y_i = x_i − (a + b·i),  (a, b) = argmin Σ (x_i − a − b·i)²
/// ```
///
/// Units: those of `x`. Reference: scipy.signal.detrend.
///
/// ```
/// use gearscope::spectral::{detrend, Detrend};
/// let x: Vec<f64> = (0..10).map(|i| 3.0 + 0.5 * i as f64).collect();
/// let y = detrend(&x, Detrend::Linear);
/// assert!(y.iter().all(|v| v.abs() < 1e-12));
/// let y = detrend(&[1.0, 2.0, 6.0], Detrend::Constant);
/// assert!((y[0] + 2.0).abs() < 1e-12 && (y[2] - 3.0).abs() < 1e-12);
/// ```
pub fn detrend(x: &[f64], kind: Detrend) -> Vec<f64> {
    let mut y = x.to_vec();
    detrend_in_place(&mut y, kind);
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_residual_is_orthogonal_to_one_and_i() {
        // Least-squares normal equations: residual ⟂ [1, i].
        let x: Vec<f64> = (0..101)
            .map(|i| ((i * 37 % 101) as f64).sin() + 0.01 * i as f64)
            .collect();
        let y = detrend(&x, Detrend::Linear);
        let s0: f64 = y.iter().sum();
        let s1: f64 = y.iter().enumerate().map(|(i, v)| i as f64 * v).sum();
        assert!(s0.abs() < 1e-10 && s1.abs() < 1e-8, "{s0} {s1}");
        assert_eq!(detrend(&x, Detrend::None), x);
        assert!(detrend(&[], Detrend::Linear).is_empty());
        assert_eq!(detrend(&[5.0], Detrend::Linear), vec![0.0]);
    }
}
