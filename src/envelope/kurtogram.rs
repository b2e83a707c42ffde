//! [`fast_kurtogram`]: Antoni's fast kurtogram (1/3-binary tree of quasi-analytic filters).

use std::f64::consts::PI;
use std::ops::Mul;

use realfft::num_complex::Complex;
use serde::Serialize;

use crate::signal::{check_finite, check_fs};
use crate::spectral::Window;
use crate::{Error, Result};

type C = Complex<f64>;

/// The result of [`fast_kurtogram`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kurtogram {
    /// Number of binary decomposition levels.
    pub nlevel: usize,
    /// Sample rate, Hz.
    pub fs: f64,
    /// The level of each row: `0, 1, log₂3, 2, 1 + log₂3, …, nlevel` (`2·nlevel` rows). A row
    /// at level `L` splits `[0, fs/2]` into bands of width `fs / 2^(L+1)`.
    pub levels: Vec<f64>,
    /// Spectral kurtosis, `kurtosis[row][column]`, clipped at 0; `3·2^nlevel` columns over
    /// `[0, fs/2]`, each band's value repeated over the columns it covers.
    pub kurtosis: Vec<Vec<f64>>,
    /// Column centre frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// Row of the maximum.
    pub best_row: usize,
    /// Level of the maximum.
    pub best_level: f64,
    /// The maximum kurtosis.
    pub best_kurtosis: f64,
    /// Centre of the best band, Hz.
    pub fc: f64,
    /// Width of the best band, Hz.
    pub bandwidth: f64,
}

impl Kurtogram {
    /// The best band `(fc − bw/2, fc + bw/2)`, Hz, inside `[0, fs/2]` (an edge band's
    /// computed limit can land a rounding step beyond it).
    pub fn best_band(&self) -> (f64, f64) {
        let nyq = self.fs / 2.0;
        (
            (self.fc - self.bandwidth / 2.0).clamp(0.0, nyq),
            (self.fc + self.bandwidth / 2.0).clamp(0.0, nyq),
        )
    }

    /// The band of greatest kurtosis, over every level, that does not overlap `(lo, hi)` Hz:
    /// `(lo, hi, kurtosis)`, or `None` when every band overlaps it. For a second impulsive
    /// source beside the best band's (a bearing's resonance beside a gear fault's impacts).
    ///
    /// ```
    /// use gearscope::envelope::fast_kurtogram;
    /// use gearscope::random::Rng;
    /// use std::f64::consts::PI;
    /// // Two impulse trains ringing at 1 kHz (strong) and 3.5 kHz (weaker) in noise.
    /// let fs = 10_000.0;
    /// let mut rng = Rng::new(5);
    /// let x: Vec<f64> = (0..40_000)
    ///     .map(|i| {
    ///         let ring = |f: f64, period: usize, a: f64| {
    ///             let k = (i % period) as f64 / fs;
    ///             a * (-600.0 * k).exp() * (2.0 * PI * f * k).sin()
    ///         };
    ///         ring(1000.0, 997, 8.0) + ring(3500.0, 613, 3.0) + 0.2 * rng.normal()
    ///     })
    ///     .collect();
    /// let kg = fast_kurtogram(&x, fs, 6).unwrap();
    /// let (lo, hi) = kg.best_band();
    /// assert!(lo <= 1000.0 && hi >= 1000.0, "{lo}–{hi}");
    /// let (lo2, hi2, _) = kg.best_band_outside(lo, hi).unwrap();
    /// assert!(lo2 <= 3500.0 && hi2 >= 3500.0, "{lo2}–{hi2}");
    /// ```
    pub fn best_band_outside(&self, lo: f64, hi: f64) -> Option<(f64, f64, f64)> {
        self.best_band_where(|a, z| !(z > lo && a < hi))
    }

    /// The band of greatest kurtosis, over every level, whose edges `(a, z)` (Hz) satisfy
    /// `keep`: `(a, z, kurtosis)`, or `None` when none does. E.g. bands at least as wide as
    /// a modulation they must carry: the envelope of a band of width B holds modulation
    /// frequencies below B only.
    ///
    /// ```
    /// use gearscope::envelope::fast_kurtogram;
    /// use gearscope::random::Rng;
    /// let mut rng = Rng::new(2);
    /// let x: Vec<f64> = (0..16_384).map(|_| rng.normal()).collect();
    /// let kg = fast_kurtogram(&x, 8192.0, 5).unwrap();
    /// let (a, z, _) = kg.best_band_where(|a, z| z - a >= 1000.0).unwrap();
    /// assert!(z - a >= 1000.0);
    /// assert!(kg.best_band_where(|a, z| z - a > 8192.0).is_none());
    /// ```
    pub fn best_band_where(&self, keep: impl Fn(f64, f64) -> bool) -> Option<(f64, f64, f64)> {
        let nyq = self.fs / 2.0;
        let mut best: Option<(f64, f64, f64)> = None;
        for (row, &level) in self.levels.iter().enumerate() {
            let bands = 2f64.powf(level).round().max(1.0) as usize;
            let width = nyq / bands as f64;
            let per = (self.kurtosis[row].len() / bands).max(1);
            for b in 0..bands {
                let (a, z) = (b as f64 * width, ((b + 1) as f64 * width).min(nyq));
                if !keep(a, z) {
                    continue;
                }
                let k = self.kurtosis[row].get(b * per).copied().unwrap_or(0.0);
                if best.is_none_or(|(.., bk)| k > bk) {
                    best = Some((a, z, k));
                }
            }
        }
        best
    }
}

/// The analysis filters of the tree (Antoni's `Fast_kurtogram.m`).
struct Bank {
    // The complex taps as Antoni writes them: the reference the tests check the
    // modulated forms below against.
    #[cfg_attr(not(test), allow(dead_code))]
    h: Vec<C>,
    #[cfg_attr(not(test), allow(dead_code))]
    g: Vec<C>,
    #[cfg_attr(not(test), allow(dead_code))]
    h3: [Vec<C>; 3],
    /// The same filters as real prototypes with a modulation (what the tree runs).
    h_mod: ModFilter,
    g_mod: ModFilter,
    h3_mod: [ModFilter; 3],
}

/// A filter with taps `gain · e^{jωi} · p[i]`, `p` real, `ω = 2π·m/P` (`rot[m] = e^{jωm}`).
/// Filtering by it equals demodulating, filtering by the real `p`, and remodulating:
///
/// ```text
/// y[n] = Σ_i gain e^{jωi} p[i] x[n−i] = gain · e^{jωn} · Σ_i p[i] u[n−i],   u[m] = e^{−jωm} x[m]
/// ```
///
/// — a real tap times a complex sample is 2 multiplies instead of 4; the demodulation costs
/// one complex multiply per input sample and the remodulation one per (decimated) output.
struct ModFilter {
    p: Vec<f64>,
    rot: Vec<C>,
    /// `gain · rot[m]`.
    out_rot: Vec<C>,
}

impl ModFilter {
    /// `cycles_per_sample = m / period` exactly.
    fn new(p: Vec<f64>, m: usize, period: usize, gain: C) -> ModFilter {
        let rot = (0..period)
            .map(|k| C::from_polar(1.0, 2.0 * PI * ((k * m) % period) as f64 / period as f64))
            .collect::<Vec<C>>();
        let out_rot = rot.iter().map(|r| gain * r).collect();
        ModFilter { p, rot, out_rot }
    }

    /// `filter(taps, 1, x)` sampled at `offset, offset + STEP, …` into `out`, by way of the
    /// demodulated `u` (scratch).
    fn run<X, const STEP: usize>(&self, x: &[X], offset: usize, u: &mut Vec<C>, out: &mut Vec<C>)
    where
        X: Copy,
        C: Mul<X, Output = C>,
    {
        let period = self.rot.len();
        u.clear();
        u.reserve(x.len());
        // One period of the rotation per chunk (a `cycle()` iterator branched per sample:
        // 4.6 % of a 60 s diagnosis's instructions, callgrind); the same products.
        for chunk in x.chunks(period) {
            u.extend(chunk.iter().zip(&self.rot).map(|(&v, r)| r.conj() * v));
        }
        filter_decimate::<f64, C, STEP>(&self.p, u, offset, out);
        let mut k = offset % period;
        for y in out.iter_mut() {
            // (the `C: Mul<X>` bound would otherwise pick the wrong `*`)
            *y = <C as Mul<C>>::mul(self.out_rot[k], *y);
            k = (k + STEP) % period;
        }
    }
}

/// MATLAB `fir1(n, wc)` (Hamming window, unit DC gain) = scipy `firwin(n + 1, wc)`.
pub(crate) fn fir1(n: usize, wc: f64) -> Vec<f64> {
    let w = Window::Hamming.coefficients_symmetric(n + 1);
    let m = n as f64 / 2.0;
    let h: Vec<f64> = (0..=n)
        .map(|i| {
            let t = i as f64 - m;
            let s = if t == 0.0 {
                wc
            } else {
                (PI * wc * t).sin() / (PI * t)
            };
            s * w[i]
        })
        .collect();
    let sum: f64 = h.iter().sum();
    h.into_iter().map(|v| v / sum).collect()
}

fn modulate(h: &[f64], f: f64) -> Vec<C> {
    h.iter()
        .enumerate()
        .map(|(i, &v)| C::from_polar(v, 2.0 * PI * f * i as f64))
        .collect()
}

impl Bank {
    fn new() -> Bank {
        let h = modulate(&fir1(16, 0.4), 0.125);
        // g(i) = −(−1)^i h(15 − i), i = 0 … 15 (MATLAB: g = h(1+mod(1−n,N)).*(−1).^(1−n)).
        let g = (0..16)
            .map(|i| {
                let s = if i % 2 == 0 { -1.0 } else { 1.0 };
                h[15 - i] * s
            })
            .collect();
        let h1 = fir1(24, 2.0 / 3.0 * 0.4);
        let h3 = [
            modulate(&h1, 0.25 / 3.0),
            modulate(&h1, 0.25 / 3.0 + 1.0 / 6.0),
            modulate(&h1, 0.25 / 3.0 + 1.0 / 3.0),
        ];
        // h = fir1(16, 0.4) · e^{j2π n/8}; g[i] = −(−1)^i h[15−i] = −e^{j2π·15/8} · e^{j2π·3i/8}
        // · h0[15−i]; the thirds h1 · e^{j2π(1+2k)i/12}.
        let h0 = fir1(16, 0.4);
        let g0: Vec<f64> = (0..16).map(|i| h0[15 - i]).collect();
        let h_mod = ModFilter::new(h0, 1, 8, C::new(1.0, 0.0));
        let g_mod = ModFilter::new(g0, 3, 8, -C::from_polar(1.0, 2.0 * PI * 15.0 / 8.0));
        let h3_mod = [0, 1, 2].map(|k| ModFilter::new(h1.clone(), 1 + 2 * k, 12, C::new(1.0, 0.0)));
        Bank {
            h,
            g,
            h3,
            h_mod,
            g_mod,
            h3_mod,
        }
    }
}

/// `filter(h, 1, x)` sampled at `offset, offset + STEP, …` (causal, zero initial state), into
/// `out` (cleared first). `x` is complex, or real for the real level-0 signal (a real sample
/// times a tap gives the same product as the complex sample `x + 0i`, so the outputs are
/// equal). Interior outputs are formed four at a time (independent accumulators hide the
/// add latency), each still summed over the taps in index order: the values equal those of
/// the one-output-at-a-time loop.
fn filter_decimate<H, X, const STEP: usize>(h: &[H], x: &[X], offset: usize, out: &mut Vec<C>)
where
    H: Copy + Mul<X, Output = C>,
    X: Copy,
{
    out.clear();
    out.reserve(x.len() / STEP + 1);
    let taps = h.len();
    let one = |n: usize| -> C {
        let mut acc = C::new(0.0, 0.0);
        for (hv, &xv) in h[..taps.min(n + 1)].iter().zip(x[..=n].iter().rev()) {
            acc += *hv * xv;
        }
        acc
    };
    let mut n = offset;
    while n < x.len() && n + 1 < taps {
        out.push(one(n));
        n += STEP;
    }
    while n + 3 * STEP < x.len() {
        let w = &x[n + 1 - taps..n + 3 * STEP + 1];
        let mut acc = [C::new(0.0, 0.0); 4];
        let lanes = h
            .iter()
            .zip(w[..taps].iter().rev())
            .zip(w[STEP..STEP + taps].iter().rev())
            .zip(w[2 * STEP..2 * STEP + taps].iter().rev())
            .zip(w[3 * STEP..3 * STEP + taps].iter().rev());
        for ((((hv, &x0), &x1), &x2), &x3) in lanes {
            acc[0] += *hv * x0;
            acc[1] += *hv * x1;
            acc[2] += *hv * x2;
            acc[3] += *hv * x3;
        }
        out.extend_from_slice(&acc);
        n += 4 * STEP;
    }
    while n < x.len() {
        out.push(one(n));
        n += STEP;
    }
}

/// Antoni's `kurt(x, 'kurt2')` of a real sequence: `E(x − x̄)⁴ / (E(x − x̄)²)² − 3`, computed
/// as [`kurt`] of `x + 0i` (same operations on the real parts, so the same value).
fn kurt_real(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().fold(0.0, |a, v| a + v) / n;
    let (mut e2, mut e4) = (0.0, 0.0);
    for v in x {
        let a = (v - mean) * (v - mean);
        e2 += a;
        e4 += a * a;
    }
    e2 /= n;
    e4 /= n;
    if e2 < f64::EPSILON {
        return 0.0;
    }
    e4 / (e2 * e2) - 3.0
}

/// Antoni's `kurt(x, 'kurt2')`: `E|x − x̄|⁴ / (E|x − x̄|²)² − 2` (complex) or `− 3` (real).
fn kurt(x: &[C], real: bool) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<C>() / n;
    let (mut e2, mut e4) = (0.0, 0.0);
    for v in x {
        let a = (v - mean).norm_sqr();
        e2 += a;
        e4 += a * a;
    }
    e2 /= n;
    e4 /= n;
    if e2 < f64::EPSILON {
        return 0.0;
    }
    e4 / (e2 * e2) - if real { 3.0 } else { 2.0 }
}

/// Samples skipped before the kurtosis of a filtered sequence (Antoni: `a(length(h):end)`).
const WARMUP: usize = 16;

struct Tree<'a> {
    bank: &'a Bank,
    nlevel: usize,
    /// `dbfb[k][j]`: kurtosis of band j of level k (2^k bands).
    dbfb: Vec<Vec<f64>>,
    /// `tbfb[k][j]`: kurtosis of band j of level k + log₂3 (3·2^k bands).
    tbfb: Vec<Vec<f64>>,
    /// `halves[k]`: the two half-band signals of the current band of level k.
    halves: Vec<[Vec<C>; 2]>,
    /// Output of one third-band filter.
    third: Vec<C>,
    /// The demodulated input of the filter being run.
    demod: Vec<C>,
}

impl Tree<'_> {
    /// Kurtosis of the band `(k ≥ 1, j)` with complex signal `z`, then its children.
    fn node(&mut self, z: &[C], k: usize, j: usize) {
        self.dbfb[k][j] = kurt(z.get(WARMUP..).unwrap_or(&[]), false);
        self.children(z, k, j);
    }

    /// The thirds of band `(k, j)` and the recursion into its halves. Work buffers are per
    /// level and reused across the bands of that level (depth-first: the halves of level k+1
    /// are done before the next band of level k needs them again).
    fn children<X>(&mut self, z: &[X], k: usize, j: usize)
    where
        X: Copy,
        C: Mul<X, Output = C>,
    {
        if k + 2 <= self.nlevel {
            for (i, h) in self.bank.h3_mod.iter().enumerate() {
                h.run::<X, 3>(z, 2, &mut self.demod, &mut self.third);
                self.tbfb[k][3 * j + i] = kurt(self.third.get(WARMUP..).unwrap_or(&[]), false);
            }
        }
        if k < self.nlevel {
            let [mut a, mut d] = std::mem::take(&mut self.halves[k]);
            self.bank.h_mod.run::<X, 2>(z, 1, &mut self.demod, &mut a);
            self.bank.g_mod.run::<X, 2>(z, 1, &mut self.demod, &mut d);
            // Shift the high band down to [0, r/4]: d[m] · (−1)^(m+1).
            for v in d.iter_mut().step_by(2) {
                *v = -*v;
            }
            self.node(&a, k + 1, 2 * j);
            self.node(&d, k + 1, 2 * j + 1);
            self.halves[k] = [a, d];
        }
    }
}

/// Fast kurtogram of `x` over `nlevel` binary levels (Antoni 2007): the spectral kurtosis of
/// the complex envelope in every band of a 1/3-binary tree, and the band where it is
/// largest — the band to demodulate for envelope analysis.
///
/// ```text
/// tree:   node (level k, band j of width W = fs/2^(k+1)), complex signal at rate 2W
///         → h (low half) and g (high half), decimate by 2 → level k+1, bands 2j, 2j+1
///         → h1, h2, h3 (thirds),           decimate by 3 → level k + log₂3, bands 3j…3j+2
/// h  = fir1(16, 0.4) · e^{j2π·n/8}                  (quasi-analytic half-band, 17 taps)
/// g[i] = −(−1)^i h[15 − i], i = 0…15               (its mirror image)
/// h1 = fir1(24, 0.4·2/3) · e^{j2π·n/12},  h2 = h1·e^{j2π·n/6},  h3 = h1·e^{j2π·n/3}
/// K(band) = E|c − c̄|⁴ / (E|c − c̄|²)² − 2           (c complex; −3 for the real level-0 x)
///           over the band's decimated output after its first 16 samples; clipped at 0
/// best  = the maximum over the grid (first on ties, as Antoni's max_IJ);
/// fc    = centre of that band, bandwidth = fs / 2^(level+1)
/// ```
///
/// This is a port of Antoni's reference MATLAB `Fast_kurtogram.m` (option `'kurt2'`, the
/// kurtosis of the complex envelope): the same filters (MATLAB `fir1` is a Hamming-windowed
/// sinc scaled to unit DC gain, checked against scipy `firwin`), decimation phases (`2:2:N`,
/// `3:3:N`), the `(−1)^n` shift of the high band, the warm-up skip and the row layout
/// (`Level_w`). The recursion is written per node rather than in Antoni's matrix form; the
/// grid is the same.
///
/// Reference: J. Antoni, "Fast computation of the kurtogram for the detection of transient
/// faults", MSSP 21 (2007) 108–124.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `fs`, or `nlevel` unless `1 ≤ nlevel ≤ log₂(len) − 7`
/// (Antoni's limit); [`Error::TooShort`] below 256 samples; [`Error::NonFinite`].
///
/// # Example
/// ```
/// use gearscope::envelope::fast_kurtogram;
/// use gearscope::random::Rng;
/// use std::f64::consts::PI;
/// // Impulses every 25 ms ringing at 3 kHz (fs 16 kHz) in white noise.
/// let fs = 16_000.0;
/// let mut rng = Rng::new(7);
/// let x: Vec<f64> = (0..1 << 14)
///     .map(|i| {
///         let t = (i % 400) as f64 / fs;
///         3.0 * (-t * 1500.0).exp() * (2.0 * PI * 3000.0 * t).sin() + 0.5 * rng.normal()
///     })
///     .collect();
/// let k = fast_kurtogram(&x, fs, 5).unwrap();
/// let (lo, hi) = k.best_band();
/// assert!(lo <= 3000.0 && 3000.0 <= hi, "{lo}–{hi}");
/// assert_eq!(k.kurtosis.len(), 10);
/// ```
pub fn fast_kurtogram(x: &[f64], fs: f64, nlevel: usize) -> Result<Kurtogram> {
    check_fs(fs)?;
    if x.len() < 256 {
        return Err(Error::TooShort {
            analysis: "fast kurtogram".into(),
            needed: 256,
            got: x.len(),
        });
    }
    check_finite("x", x)?;
    let max_level = (x.len() as f64).log2().floor() as usize - 7;
    if nlevel == 0 || nlevel > max_level {
        return Err(Error::invalid(
            "nlevel",
            format!(
                "must be between 1 and log2(len) − 7 = {max_level} for {} samples, got {nlevel}",
                x.len()
            ),
        ));
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let z: Vec<f64> = x.iter().map(|&v| v - mean).collect();
    let bank = Bank::new();
    let mut tree = Tree {
        bank: &bank,
        nlevel,
        dbfb: (0..=nlevel).map(|k| vec![0.0; 1 << k]).collect(),
        tbfb: (0..nlevel).map(|k| vec![0.0; 3 << k]).collect(),
        halves: (0..nlevel).map(|_| [Vec::new(), Vec::new()]).collect(),
        third: Vec::new(),
        demod: Vec::new(),
    };
    // Level 0 is the real signal itself.
    tree.dbfb[0][0] = kurt_real(&z);
    tree.children(&z, 0, 0);

    let ncol = 3usize << nlevel;
    let log3 = 3f64.log2();
    let mut levels = Vec::with_capacity(2 * nlevel);
    let mut rows: Vec<&[f64]> = Vec::with_capacity(2 * nlevel);
    levels.push(0.0);
    rows.push(&tree.dbfb[0]);
    for i in 1..nlevel {
        levels.push(i as f64);
        rows.push(&tree.dbfb[i]);
        levels.push(i as f64 - 1.0 + log3);
        rows.push(&tree.tbfb[i - 1]);
    }
    levels.push(nlevel as f64);
    rows.push(&tree.dbfb[nlevel]);
    let kurtosis: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            let per = ncol / r.len();
            (0..ncol).map(|c| r[c / per].max(0.0)).collect()
        })
        .collect();
    // First maximum scanning columns, then rows (MATLAB column-major max_IJ).
    let (mut best_row, mut best_col, mut best) = (0, 0, f64::NEG_INFINITY);
    for c in 0..ncol {
        for (r, row) in kurtosis.iter().enumerate() {
            if row[c] > best {
                (best_row, best_col, best) = (r, c, row[c]);
            }
        }
    }
    let level = levels[best_row];
    let bandwidth = fs / 2f64.powf(level + 1.0);
    let nband = rows[best_row].len();
    let band = best_col / (ncol / nband);
    let fc = (band as f64 + 0.5) * bandwidth;
    Ok(Kurtogram {
        nlevel,
        fs,
        levels,
        frequencies: (0..ncol)
            .map(|c| (c as f64 + 0.5) * fs / 2.0 / ncol as f64)
            .collect(),
        kurtosis,
        best_row,
        best_level: level,
        best_kurtosis: best,
        fc,
        bandwidth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_band_of_the_top_edge_band_stays_at_nyquist() {
        // Level log₂3 at fs = 25.6 kHz: bands of fs/6; the top one, band 2, is centred at
        // 2.5·fs/6 and its computed upper edge is 12 800.000000000002 Hz (seen in `diagnose`,
        // where the envelope then refused the band).
        let level = 3f64.log2();
        let fs = 25_600.0;
        let bandwidth = fs / 2f64.powf(level + 1.0);
        let fc = 2.5 * bandwidth;
        assert!(fc + bandwidth / 2.0 > fs / 2.0, "the rounding case itself");
        let k = Kurtogram {
            nlevel: 1,
            fs,
            levels: vec![level],
            kurtosis: vec![vec![1.0]],
            frequencies: vec![fc],
            best_row: 0,
            best_level: level,
            best_kurtosis: 1.0,
            fc,
            bandwidth,
        };
        let (lo, hi) = k.best_band();
        assert_eq!(hi, fs / 2.0);
        assert!((lo - 2.0 * bandwidth).abs() < 1e-9);
    }

    #[test]
    fn quasi_analytic_filters_cover_their_bands() {
        let bank = Bank::new();
        let resp = |h: &[C], f: f64| -> f64 {
            h.iter()
                .enumerate()
                .map(|(i, v)| v * C::from_polar(1.0, -2.0 * PI * f * i as f64))
                .sum::<C>()
                .norm()
        };
        // h passes the lower half (0 … 0.25 cycles/sample), g the upper; both reject the
        // negative frequencies of their band's mirror image.
        assert!((resp(&bank.h, 0.125) - 1.0).abs() < 0.01);
        assert!(resp(&bank.h, -0.25) < 0.01 && resp(&bank.h, 0.5) < 0.01);
        assert!((resp(&bank.g, 0.375) - 1.0).abs() < 0.01);
        assert!(resp(&bank.g, 0.0) < 0.01);
        for (i, h) in bank.h3.iter().enumerate() {
            let centre = (2 * i + 1) as f64 / 12.0;
            assert!((resp(h, centre) - 1.0).abs() < 0.01, "third {i}");
            assert!(resp(h, centre + 0.5) < 0.01);
        }
    }

    #[test]
    fn fir1_equals_scipy_firwin() {
        // fixtures/scipy/kurtogram_fir.csv: scipy 1.17.1 firwin(17, 0.4), firwin(25, 0.4·2/3).
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/scipy/kurtogram_fir.csv"
        ))
        .unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with('h'))
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        let want_h: Vec<f64> = rows
            .iter()
            .map(|r| r[0])
            .filter(|v| v.is_finite())
            .collect();
        let want_h1: Vec<f64> = rows.iter().map(|r| r[1]).collect();
        for (got, want) in [
            (fir1(16, 0.4), want_h),
            (fir1(24, 0.4 * 2.0 / 3.0), want_h1),
        ] {
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-14, "{g} vs {w}");
            }
        }
    }

    #[test]
    fn filter_decimate_equals_the_convolution_sum() {
        // y[n] = Σ_{i ≤ n} h[i] x[n − i] at n = offset, offset + step, … (MATLAB `filter`
        // with zero initial state, then decimation), summed in tap order as written here.
        let bank = Bank::new();
        let direct = |h: &[C], x: &[C], step: usize, offset: usize| -> Vec<C> {
            (offset..x.len())
                .step_by(step)
                .map(|n| {
                    let mut acc = C::new(0.0, 0.0);
                    for i in 0..h.len().min(n + 1) {
                        acc += h[i] * x[n - i];
                    }
                    acc
                })
                .collect()
        };
        let mut rng = crate::random::Rng::new(3);
        let mut out = Vec::new();
        for len in [0, 1, 5, 16, 17, 24, 25, 26, 40, 101, 1000] {
            let xc: Vec<C> = (0..len)
                .map(|_| C::new(rng.normal(), rng.normal()))
                .collect();
            let xr: Vec<f64> = (0..len).map(|_| rng.normal()).collect();
            let xr_c: Vec<C> = xr.iter().map(|&v| C::new(v, 0.0)).collect();
            for h in [&bank.h, &bank.g, &bank.h3[1]] {
                filter_decimate::<C, C, 2>(h, &xc, 1, &mut out);
                assert_eq!(out, direct(h, &xc, 2, 1), "complex, step 2, len {len}");
                filter_decimate::<C, C, 3>(h, &xc, 2, &mut out);
                assert_eq!(out, direct(h, &xc, 3, 2), "complex, step 3, len {len}");
                filter_decimate::<C, f64, 2>(h, &xr, 1, &mut out);
                assert_eq!(out, direct(h, &xr_c, 2, 1), "real, step 2, len {len}");
                filter_decimate::<C, f64, 3>(h, &xr, 2, &mut out);
                assert_eq!(out, direct(h, &xr_c, 3, 2), "real, step 3, len {len}");
            }
        }
        // The demodulate → real prototype → remodulate path the tree runs: the same outputs
        // to rounding (|Δ| ≤ 1e-13 · Σ|h||x|-scale).
        let mut u = Vec::new();
        let pairs = [
            (&bank.h, &bank.h_mod),
            (&bank.g, &bank.g_mod),
            (&bank.h3[0], &bank.h3_mod[0]),
            (&bank.h3[1], &bank.h3_mod[1]),
            (&bank.h3[2], &bank.h3_mod[2]),
        ];
        let xc: Vec<C> = (0..777)
            .map(|_| C::new(rng.normal(), rng.normal()))
            .collect();
        let xr: Vec<f64> = (0..777).map(|_| rng.normal()).collect();
        let xr_c: Vec<C> = xr.iter().map(|&v| C::new(v, 0.0)).collect();
        for (taps, m) in pairs {
            for (step, offset) in [(2, 1), (3, 2)] {
                let want_c = direct(taps, &xc, step, offset);
                let want_r = direct(taps, &xr_c, step, offset);
                let mut got_r = Vec::new();
                if step == 2 {
                    m.run::<C, 2>(&xc, offset, &mut u, &mut out);
                    m.run::<f64, 2>(&xr, offset, &mut u, &mut got_r);
                } else {
                    m.run::<C, 3>(&xc, offset, &mut u, &mut out);
                    m.run::<f64, 3>(&xr, offset, &mut u, &mut got_r);
                }
                for (got, want) in [(&out, &want_c), (&got_r, &want_r)] {
                    assert_eq!(got.len(), want.len());
                    for (a, b) in got.iter().zip(want.iter()) {
                        assert!((a - b).norm() < 1e-13, "{a} vs {b}");
                    }
                }
            }
        }
        let r: Vec<f64> = (0..999).map(|_| rng.normal()).collect();
        let rc: Vec<C> = r.iter().map(|&v| C::new(v, 0.0)).collect();
        assert_eq!(kurt_real(&r), kurt(&rc, true));
    }

    #[test]
    fn kurtosis_of_known_laws() {
        // Complex Gaussian has E|c|⁴/(E|c|²)² = 2; a constant-modulus sequence has 1 → −1.
        let unit: Vec<C> = (0..1000)
            .map(|i| C::from_polar(1.0, 0.37 * i as f64))
            .collect();
        assert!((kurt(&unit, false) + 1.0).abs() < 1e-3);
        // Real ±1 (Bernoulli) has kurtosis 1 → excess −2.
        let pm: Vec<C> = (0..1000)
            .map(|i| C::new(if i % 2 == 0 { 1.0 } else { -1.0 }, 0.0))
            .collect();
        assert!((kurt(&pm, true) + 2.0).abs() < 1e-12);
    }
}
