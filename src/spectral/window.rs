//! Spectral windows: [`Window`], its coefficients, coherent gain, ENBW and DTFT kernel.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::Error;

/// A spectral window of the generalised-cosine family.
///
/// Every window here is a sum of cosines with coefficients `a_k` (scipy's `general_cosine`):
///
/// ```text
/// periodic  (DFT-even, default):  w[n] = Σ_k (−1)^k a_k cos(2π k n / N),      n = 0 … N−1
/// symmetric:                      w[n] = Σ_k (−1)^k a_k cos(2π k n / (N−1)),  n = 0 … N−1
///
/// Rectangular     a = [1]
/// Hann            a = [0.5, 0.5]
/// Hamming         a = [0.54, 0.46]
/// FlatTop         a = [0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368]
/// BlackmanHarris  a = [0.35875, 0.48829, 0.14128, 0.01168]          (4-term, −92 dB)
/// ```
///
/// The periodic form equals `scipy.signal.get_window(name, N, fftbins=True)` and is what every
/// spectrum function in this module uses. A window of length 1 is `[1.0]` (as scipy).
///
/// Names ([`FromStr`], [`fmt::Display`], serde): `rectangular` (alias `boxcar`), `hann`,
/// `hamming`, `flattop` (alias `flat-top`), `blackmanharris` (alias `blackman-harris`).
///
/// Reference: scipy.signal.windows (`boxcar`, `hann`, `hamming`, `flattop`, `blackmanharris`);
/// F. J. Harris, "On the use of windows for harmonic analysis with the DFT", Proc. IEEE 66 (1978).
///
/// ```
/// use gearscope::spectral::Window;
/// let w: Window = "flat-top".parse().unwrap();
/// assert_eq!(w, Window::FlatTop);
/// assert_eq!(w.to_string(), "flattop");
/// let hann = Window::Hann.coefficients(4);
/// let want = [0.0, 0.5, 1.0, 0.5];
/// assert!(hann.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// All ones (scipy `boxcar`). CG 1, ENBW 1 bin, worst-case scallop loss 3.92 dB.
    #[serde(alias = "boxcar")]
    Rectangular,
    /// Hann. CG 0.5, ENBW 1.5 bins, worst-case scallop loss 1.42 dB (15.1 %).
    #[default]
    Hann,
    /// Hamming. CG 0.54, ENBW 1.363 bins, worst-case scallop loss 1.75 dB.
    Hamming,
    /// scipy's 5-term flat-top. CG 0.2156, ENBW 3.770 bins, scallop loss < 0.02 dB.
    #[serde(alias = "flat-top")]
    FlatTop,
    /// 4-term Blackman–Harris (−92 dB). CG 0.35875, ENBW 2.004 bins, scallop loss 0.83 dB.
    #[serde(alias = "blackman-harris")]
    BlackmanHarris,
}

/// Length from which periodic coefficients are computed by angle addition
/// ([`Window::cosine_sum_periodic_fast`]) rather than one `cos` per sample and term.
const FAST_PERIODIC_MIN: usize = 1 << 16;

const RECT: [f64; 1] = [1.0];
const HANN: [f64; 2] = [0.5, 0.5];
const HAMMING: [f64; 2] = [0.54, 0.46];
const FLATTOP: [f64; 5] = [
    0.21557895,
    0.41663158,
    0.277263158,
    0.083578947,
    0.006947368,
];
const BLACKMAN_HARRIS: [f64; 4] = [0.35875, 0.48829, 0.14128, 0.01168];

impl Window {
    /// Every window, in declaration order.
    pub const ALL: [Window; 5] = [
        Window::Rectangular,
        Window::Hann,
        Window::Hamming,
        Window::FlatTop,
        Window::BlackmanHarris,
    ];

    /// The generalised-cosine coefficients `a_k` (all positive; the signs alternate in the
    /// window formula).
    pub fn cosine_terms(&self) -> &'static [f64] {
        match self {
            Window::Rectangular => &RECT,
            Window::Hann => &HANN,
            Window::Hamming => &HAMMING,
            Window::FlatTop => &FLATTOP,
            Window::BlackmanHarris => &BLACKMAN_HARRIS,
        }
    }

    /// The canonical name (`hann`, `flattop`, …), as accepted by [`FromStr`].
    pub fn name(&self) -> &'static str {
        match self {
            Window::Rectangular => "rectangular",
            Window::Hann => "hann",
            Window::Hamming => "hamming",
            Window::FlatTop => "flattop",
            Window::BlackmanHarris => "blackmanharris",
        }
    }

    /// Periodic (DFT-even) coefficients of length `n`, as
    /// `scipy.signal.get_window(name, n, fftbins=True)`.
    ///
    /// ```text
    /// w[n] = Σ_k (−1)^k a_k cos(2π k n / N)
    /// ```
    ///
    /// ```
    /// use gearscope::spectral::Window;
    /// let w = Window::Hamming.coefficients(8);
    /// assert!((w[0] - 0.08).abs() < 1e-15 && (w[4] - 1.0).abs() < 1e-15);
    /// ```
    pub fn coefficients(&self, n: usize) -> Vec<f64> {
        if n <= 1 {
            return vec![1.0; n];
        }
        if n >= FAST_PERIODIC_MIN {
            return self.cosine_sum_periodic_fast(n);
        }
        self.cosine_sum(n, n as f64)
    }

    /// Symmetric coefficients of length `n` (filter design), as
    /// `scipy.signal.get_window(name, n, fftbins=False)`.
    ///
    /// ```text
    /// w[n] = Σ_k (−1)^k a_k cos(2π k n / (N − 1))
    /// ```
    ///
    /// ```
    /// use gearscope::spectral::Window;
    /// let w = Window::Hann.coefficients_symmetric(5);
    /// let want = [0.0, 0.5, 1.0, 0.5, 0.0];
    /// assert!(w.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15));
    /// ```
    pub fn coefficients_symmetric(&self, n: usize) -> Vec<f64> {
        if n <= 1 {
            return vec![1.0; n];
        }
        self.cosine_sum(n, (n - 1) as f64)
    }

    /// The periodic window by angle addition instead of a `cos` per sample and term:
    ///
    /// ```text
    /// θ = 2π (b + j) / N,  b = multiple of B, 0 ≤ j < B
    /// cos θ = cos θ_b cos θ_j − sin θ_b sin θ_j,   sin θ = sin θ_b cos θ_j + cos θ_b sin θ_j
    /// (cos kθ, sin kθ) = (cos θ + i sin θ)^k  for the terms k ≥ 2
    /// ```
    ///
    /// with `cos θ_j, sin θ_j` from a table of B entries and `cos θ_b, sin θ_b` computed
    /// directly once per block: each factor is correctly rounded to ≈ 1 ulp, so every
    /// coefficient is within a few 10⁻¹⁶ of the direct formula with no error build-up along
    /// the window (tested against it below).
    fn cosine_sum_periodic_fast(&self, n: usize) -> Vec<f64> {
        self.cosine_sum_periodic_fast_iter(n).collect()
    }

    /// [`Window::cosine_sum_periodic_fast`] as an exact-size iterator over `0..n` (a
    /// `map` of a range): collected into an `Arc<[f64]>` it is written in place, without
    /// the intermediate `Vec` and its copy ([`Window::coefficients_shared`]). Coefficient
    /// `b + j` uses the same factors `cos θ_b, sin θ_b` (one `sin_cos` per block, tabled)
    /// and `cos θ_j, sin θ_j` in the same order of operations, so the values are identical.
    fn cosine_sum_periodic_fast_iter(&self, n: usize) -> impl Iterator<Item = f64> + use<> {
        const BLOCK: usize = 2048;
        let a = self.cosine_terms();
        let nf = n as f64;
        let table: Vec<(f64, f64)> = (0..BLOCK.min(n))
            .map(|j| (2.0 * PI * j as f64 / nf).sin_cos())
            .map(|(s, c)| (c, s))
            .collect();
        let blocks: Vec<(f64, f64)> = (0..n.div_ceil(BLOCK))
            .map(|k| (2.0 * PI * (k * BLOCK) as f64 / nf).sin_cos())
            .collect();
        (0..n).map(move |i| {
            let (sb, cb) = blocks[i / BLOCK];
            let (cj, sj) = table[i % BLOCK];
            let c = cb * cj - sb * sj;
            let s = sb * cj + cb * sj;
            let mut w = a[0];
            let (mut ck, mut sk) = (c, s);
            for (k, ak) in a.iter().enumerate().skip(1) {
                if k > 1 {
                    (ck, sk) = (ck * c - sk * s, sk * c + ck * s);
                }
                w += if k % 2 == 0 { ak * ck } else { -ak * ck };
            }
            w
        })
    }

    /// The values of [`Window::coefficients`]`(n)`, one by one, for `n` ≥
    /// `FAST_PERIODIC_MIN` (2¹⁶; `None` below): a long window applied as it is computed,
    /// never stored.
    pub(crate) fn periodic_iter(&self, n: usize) -> Option<impl Iterator<Item = f64> + use<>> {
        (n >= FAST_PERIODIC_MIN).then(|| self.cosine_sum_periodic_fast_iter(n))
    }

    /// [`Window::coefficients`] as a shared slice (what [`super::Planner::window`] caches).
    /// For long windows the coefficients are written straight into the `Arc`'s allocation:
    /// converting a `Vec` would allocate and copy the whole window once more (24 MB and a
    /// few ms of page faults for a 60 s order spectrum).
    pub(crate) fn coefficients_shared(&self, n: usize) -> std::sync::Arc<[f64]> {
        if n >= FAST_PERIODIC_MIN {
            return self.cosine_sum_periodic_fast_iter(n).collect();
        }
        self.coefficients(n).into()
    }

    fn cosine_sum(&self, n: usize, period: f64) -> Vec<f64> {
        let a = self.cosine_terms();
        (0..n)
            .map(|i| {
                let theta = 2.0 * PI * i as f64 / period;
                a.iter()
                    .enumerate()
                    .map(|(k, ak)| {
                        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                        sign * ak * (k as f64 * theta).cos()
                    })
                    .sum()
            })
            .collect()
    }

    /// Coherent gain of the periodic window of length `n` (dimensionless): the factor by which
    /// the window scales a tone's DFT peak.
    ///
    /// ```text
    /// CG = Σ w[n] / N          (= a_0 exactly for periodic windows with N > 2·(terms − 1))
    /// ```
    ///
    /// Values: rectangular 1, Hann 0.5, Hamming 0.54, flat-top 0.21557895,
    /// Blackman–Harris 0.35875. Returns 0 for `n == 0`.
    ///
    /// ```
    /// use gearscope::spectral::Window;
    /// assert!((Window::Hann.coherent_gain(1024) - 0.5).abs() < 1e-12);
    /// ```
    pub fn coherent_gain(&self, n: usize) -> f64 {
        if n == 0 {
            return 0.0;
        }
        self.coefficients(n).iter().sum::<f64>() / n as f64
    }

    /// Equivalent noise bandwidth of the periodic window of length `n`, in bins (multiply by
    /// `fs / n` for Hz).
    ///
    /// ```text
    /// ENBW = N · Σ w[n]² / (Σ w[n])²      (= (a_0² + ½ Σ_{k≥1} a_k²) / a_0² for periodic windows)
    /// ```
    ///
    /// Values: rectangular 1, Hann 1.5, Hamming 1.3628, flat-top 3.7702, Blackman–Harris
    /// 2.0044 (Harris 1978, Table 1). Returns NaN for `n == 0`.
    ///
    /// ```
    /// use gearscope::spectral::Window;
    /// assert!((Window::Hann.enbw_bins(1024) - 1.5).abs() < 1e-12);
    /// assert!((Window::FlatTop.enbw_bins(1024) - 3.7702).abs() < 1e-4);
    /// ```
    pub fn enbw_bins(&self, n: usize) -> f64 {
        let w = self.coefficients(n);
        let s1: f64 = w.iter().sum();
        let s2: f64 = w.iter().map(|v| v * v).sum();
        n as f64 * s2 / (s1 * s1)
    }

    /// Half-width of the main lobe in bins (first null of the DTFT kernel): 1 rectangular,
    /// 2 Hann/Hamming, 4 Blackman–Harris, 5 flat-top.
    pub fn main_lobe_half_width(&self) -> usize {
        self.cosine_terms().len()
    }

    /// The window's normalised amplitude kernel: the DTFT of the window at `nu` bins from a
    /// tone, divided by its value at 0, in the large-N limit.
    ///
    /// ```text
    /// K(ν) = [a_0 sinc ν + Σ_{k≥1} a_k (sinc(ν−k) + sinc(ν+k)) / 2] / a_0,   sinc x = sin(πx)/(πx)
    /// ```
    ///
    /// A tone of amplitude A at bin `k0 + δ` gives a corrected amplitude spectrum
    /// `A·|K(j − δ)|` at bin `k0 + j`. The finite-N (Dirichlet) kernel differs by a relative
    /// `O((πν/N)²)`, below 1e-5 for N ≥ 4096 inside the main lobe. Signed (sidelobes may be
    /// negative).
    ///
    /// ```
    /// use gearscope::spectral::Window;
    /// // Hann scallop loss at half a bin: 8/(3π) ≈ 0.8488 (−1.42 dB)
    /// assert!((Window::Hann.kernel(0.5) - 8.0 / (3.0 * std::f64::consts::PI)).abs() < 1e-12);
    /// ```
    pub fn kernel(&self, nu: f64) -> f64 {
        let a = self.cosine_terms();
        // One sine for all terms: with m = round(ν) and r = ν − m (exact), sin π(ν ∓ k) =
        // (−1)^(m∓k) sin πr, so sinc(ν ∓ k) = (−1)^(m+k) sin(πr) / (π(ν ∓ k)). Arguments within
        // 1e-8 of zero use the series of [`sinc`].
        if !nu.is_finite() {
            return f64::NAN;
        }
        let m = nu.round();
        let sr = (PI * (nu - m)).sin();
        let sm = if (m as i64).rem_euclid(2) == 0 {
            sr
        } else {
            -sr
        };
        // sm = sin πν, so each term is `shifted_sinc` (ν + (−k) is ν − k exactly).
        let mut s = a[0] * shifted_sinc(nu, 0, sm);
        for (k, ak) in a.iter().enumerate().skip(1) {
            let k = k as i64;
            s += ak * 0.5 * (shifted_sinc(nu, -k, sm) + shifted_sinc(nu, k, sm));
        }
        s / a[0]
    }
}

impl Window {
    /// `[kernel(−1 − d), kernel(−d), kernel(1 − d)]` (the three bins around a line at offset
    /// `d` bins, `|d| ≤ 1/2`) with one sine for all of them: every sinc argument is
    /// `−d + j` for an integer `j`, and `sin π(−d + j) = (−1)^j sin(−πd)`. Same formula as
    /// [`Window::kernel`] (which reduces each argument by its own rounding instead).
    pub(crate) fn kernel_triplet(&self, d: f64) -> [f64; 3] {
        let a = self.cosine_terms();
        let nu0 = -d;
        let s0 = (PI * nu0).sin();
        // sinc(ν0 + j) for an integer j, by the shared sine.
        let term = |j: i64| shifted_sinc(nu0, j, s0);
        std::array::from_fn(|i| {
            let j = i as i64 - 1;
            let mut s = a[0] * term(j);
            for (k, ak) in a.iter().enumerate().skip(1) {
                let k = k as i64;
                s += ak * 0.5 * (term(j - k) + term(j + k));
            }
            s / a[0]
        })
    }
}

/// The three kernel values about a line in a zero-padded spectrum, `|K((j − d)/s)|` for
/// `j = −1, 0, 1`, with one `sin_cos` for all three (the peak fit's inner loop evaluates
/// them about 130 times per line). With `θ = πd/s` and `φ = π/s`,
/// `sin π(j − d)/s = sin(jφ − θ)` is `−sin θ` and `±sin φ cos θ − cos φ sin θ` (angle
/// addition, `φ`'s sine and cosine computed once), and each cosine term's
/// `sin π(ν ∓ k) = (−1)^k sin πν`, as in [`Window::kernel`]; the values agree with
/// `kernel` to 1e-14 (tested).
pub(crate) struct ScaledTriplet {
    a: &'static [f64],
    inv_scale: f64,
    sin_phi: f64,
    cos_phi: f64,
}

impl ScaledTriplet {
    /// The triplet of `window` in a spectrum of `scale` bins per window bin.
    pub(crate) fn new(window: Window, scale: f64) -> Self {
        let (sin_phi, cos_phi) = (PI / scale).sin_cos();
        ScaledTriplet {
            a: window.cosine_terms(),
            inv_scale: 1.0 / scale,
            sin_phi,
            cos_phi,
        }
    }

    /// `[K((−1 − d)/s), K(−d/s), K((1 − d)/s)]`.
    pub(crate) fn at(&self, d: f64) -> [f64; 3] {
        let (st, ct) = (PI * d * self.inv_scale).sin_cos();
        let (sp, cp) = (self.sin_phi * ct, self.cos_phi * st);
        let sines = [-(sp + cp), -st, sp - cp];
        let a = self.a;
        std::array::from_fn(|i| {
            let nu = (i as f64 - 1.0 - d) * self.inv_scale;
            let sn = sines[i];
            let term = |k: i64| shifted_sinc(nu, k, sn);
            let mut s = a[0] * term(0);
            for (k, ak) in a.iter().enumerate().skip(1) {
                let k = k as i64;
                s += ak * 0.5 * (term(-k) + term(k));
            }
            s / a[0]
        })
    }
}

/// `sinc(ν + k)` for an integer `k`, from `sin_nu = sin πν` shared by every `k`:
/// `sin π(ν + k) = (−1)^k sin πν`; arguments within 1e-8 of zero use the series of [`sinc`].
fn shifted_sinc(nu: f64, k: i64, sin_nu: f64) -> f64 {
    let x = nu + k as f64;
    if x.abs() < 1e-8 {
        sinc(x)
    } else {
        let s = if k.rem_euclid(2) == 0 {
            sin_nu
        } else {
            -sin_nu
        };
        s / (PI * x)
    }
}

/// Normalised sinc, `sin(πx)/(πx)`, with `sinc(0) = 1`.
pub(crate) fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - (PI * x).powi(2) / 6.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Window {
    type Err = Error;

    /// Parses a window name, case-insensitively.
    ///
    /// # Errors
    /// [`Error::Unknown`] listing the known names.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim().to_ascii_lowercase().as_str() {
            "rectangular" | "boxcar" | "rect" => Ok(Window::Rectangular),
            "hann" | "hanning" => Ok(Window::Hann),
            "hamming" => Ok(Window::Hamming),
            "flattop" | "flat-top" => Ok(Window::FlatTop),
            "blackmanharris" | "blackman-harris" => Ok(Window::BlackmanHarris),
            _ => Err(Error::Unknown {
                kind: "window".into(),
                name: s.to_string(),
                known: "rectangular, hann, hamming, flattop, blackmanharris".into(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_triplet_equals_three_kernels() {
        // Independent evaluation: each kernel from its own argument (Window::kernel, which
        // is tested against the direct DTFT sum below and against closed forms).
        for w in [
            Window::Rectangular,
            Window::Hann,
            Window::Hamming,
            Window::FlatTop,
            Window::BlackmanHarris,
        ] {
            for d in [-0.5, -0.37, -1e-9, 0.0, 3e-9, 0.123, 0.25, 0.5] {
                let t = w.kernel_triplet(d);
                for (i, v) in t.iter().enumerate() {
                    let want = w.kernel(i as f64 - 1.0 - d);
                    assert!(
                        (v - want).abs() < 1e-14,
                        "{w:?} d {d} bin {i}: {v} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn scaled_triplet_equals_three_kernels() {
        // Each value against Window::kernel at its own argument (j − d)/s, for the scales of
        // zero-padded spectra (1.0 < s ≤ 2) and the offsets where a sinc argument nears zero.
        for w in Window::ALL {
            for s in [1.02, 1.0625, 4.0 / 3.0, 2.0] {
                let t = ScaledTriplet::new(w, s);
                for d in [-0.5, -0.37, -1e-9, 0.0, 3e-9, 0.123, 0.25, 0.5] {
                    for (i, v) in t.at(d).iter().enumerate() {
                        let want = w.kernel((i as f64 - 1.0 - d) / s);
                        assert!(
                            (v - want).abs() < 1e-14,
                            "{w:?} s {s} d {d} bin {i}: {v} vs {want}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn long_periodic_windows_equal_the_direct_cosine_formula() {
        // The angle-addition path against w[n] = Σ (−1)^k a_k cos(2π k n / N) evaluated
        // directly, at lengths that are not multiples of the block (prime, odd, 3 M samples).
        for n in [FAST_PERIODIC_MIN, 65_537, 1_000_003, 3_000_017] {
            for w in Window::ALL {
                let fast = w.coefficients(n);
                let direct = w.cosine_sum(n, n as f64);
                assert_eq!(fast.len(), n);
                let worst = fast
                    .iter()
                    .zip(&direct)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(worst < 2e-15, "{w:?} n {n}: max |Δ| {worst:e}");
            }
        }
        // Exact landmarks of the periodic Hann window: 0 at n = 0, 1 at N/2, ½ at N/4.
        let n = 1 << 20;
        let h = Window::Hann.coefficients(n);
        assert_eq!(h[0], 0.0);
        assert!((h[n / 2] - 1.0).abs() < 1e-16 && (h[n / 4] - 0.5).abs() < 1e-16);
    }

    /// Closed forms for periodic cosine-sum windows (sums of cos over a full period vanish).
    fn closed_form(w: Window) -> (f64, f64) {
        let a = w.cosine_terms();
        let p = a[0] * a[0] + 0.5 * a[1..].iter().map(|v| v * v).sum::<f64>();
        (a[0], p / (a[0] * a[0]))
    }

    #[test]
    fn gains_match_closed_forms_and_harris_table() {
        // Harris (1978) Table 1 ENBW values, to the printed precision.
        let harris = [1.00, 1.50, 1.36, 3.77, 2.00];
        for (w, h) in Window::ALL.iter().zip(harris) {
            let (cg, enbw) = closed_form(*w);
            for n in [64, 1000, 4097] {
                assert!((w.coherent_gain(n) - cg).abs() < 1e-12, "{w} CG");
                assert!((w.enbw_bins(n) - enbw).abs() < 1e-12, "{w} ENBW");
            }
            assert!((enbw - h).abs() < 0.006, "{w}: {enbw} vs Harris {h}");
        }
    }

    #[test]
    fn periodic_is_symmetric_of_n_plus_one_truncated() {
        for w in Window::ALL {
            let p = w.coefficients(9);
            let s = w.coefficients_symmetric(10);
            for (a, b) in p.iter().zip(&s) {
                assert!((a - b).abs() < 1e-15);
            }
        }
        assert_eq!(Window::Hann.coefficients(1), vec![1.0]);
        assert!(Window::Hann.coefficients(0).is_empty());
    }

    #[test]
    fn kernel_matches_the_direct_sum_of_sincs() {
        // Independent computation: the defining formula, one sine per sinc term.
        let direct = |w: &Window, nu: f64| {
            let a = w.cosine_terms();
            let mut s = a[0] * sinc(nu);
            for (k, ak) in a.iter().enumerate().skip(1) {
                s += ak * 0.5 * (sinc(nu - k as f64) + sinc(nu + k as f64));
            }
            s / a[0]
        };
        for w in Window::ALL {
            for i in -2000..=2000 {
                let nu = i as f64 * 0.00731 + 1e-9 * (i % 3) as f64;
                let (got, want) = (w.kernel(nu), direct(&w, nu));
                assert!((got - want).abs() < 1e-13, "{w} at {nu}: {got} vs {want}");
            }
            for nu in [0.0, 1.0, -2.0, 3.0 + 1e-9, 4.5, -0.5, 1e-12] {
                assert!((w.kernel(nu) - direct(&w, nu)).abs() < 1e-13, "{w} at {nu}");
            }
            assert!(w.kernel(f64::NAN).is_nan());
        }
    }

    #[test]
    fn kernel_is_one_at_zero_and_zero_at_integer_bins_outside_lobe() {
        for w in Window::ALL {
            assert!((w.kernel(0.0) - 1.0).abs() < 1e-12);
            let hw = w.main_lobe_half_width();
            for j in hw..hw + 5 {
                assert!(w.kernel(j as f64).abs() < 1e-12, "{w} at {j}");
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for w in Window::ALL {
            assert_eq!(w.to_string().parse::<Window>().unwrap(), w);
            let json = serde_json::to_string(&w).unwrap();
            assert_eq!(json, format!("\"{w}\""));
            assert_eq!(serde_json::from_str::<Window>(&json).unwrap(), w);
        }
        assert_eq!("boxcar".parse::<Window>().unwrap(), Window::Rectangular);
        assert_eq!(
            serde_json::from_str::<Window>("\"blackman-harris\"").unwrap(),
            Window::BlackmanHarris
        );
        assert!(matches!(
            "kaiser".parse::<Window>(),
            Err(Error::Unknown { .. })
        ));
    }
}
