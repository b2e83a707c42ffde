//! [`time_synchronous_average`]: the average over whole revolutions of any shaft.

use serde::{Deserialize, Serialize};

use super::interp::CubicSpline;
use super::order_domain::decimate_periodic;
use super::weights::RevolutionWeights;
use crate::order::AngleSignal;
use crate::signal::check_finite;
use crate::spectral::Planner;
use crate::units::Unit;
use crate::{Error, Result};

/// A time-synchronous average: one revolution of the target shaft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tsa {
    /// The average, `samples_per_rev` samples at target-shaft angles `j / samples_per_rev`
    /// revolutions (`j = 0 …`), angle 0 being where the target shaft's angle
    /// `ratio · θ_tach` is an integer.
    pub average: Vec<f64>,
    /// Number of whole target-shaft revolutions averaged, R.
    pub revolutions: usize,
    /// Samples per target-shaft revolution of `average`.
    pub samples_per_rev: usize,
    /// Samples per target revolution at which the revolutions were interpolated and averaged
    /// (`≥ samples_per_rev`; larger when the input is denser, then `average` is the
    /// band-limited decimation of that average).
    pub interp_samples_per_rev: usize,
    /// Index of the first averaged target revolution (target angle of its start, revolutions).
    pub first_rev: i64,
    /// Revolution-to-revolution scatter: RMS over angle of the per-angle standard deviation
    /// across revolutions, in the band of `average` (`None` when R = 1), in `unit`.
    pub scatter_rms: Option<f64>,
    /// Estimated noise left in the average, `scatter_rms · √(Σw²)/Σw` — `scatter_rms / √R`
    /// for uniform weights (`None` when R = 1).
    pub noise_rms: Option<f64>,
    /// Unit of the samples.
    pub unit: Unit,
    /// How the revolutions were weighted ([`RevolutionWeights`]; `uniform` when absent).
    #[serde(default)]
    pub weights: RevolutionWeights,
}

/// Time-synchronous average over whole revolutions of a target shaft, from a signal sampled
/// uniformly in the tach shaft's angle.
///
/// ```text
/// target angle       φ = ratio · θ_tach                (revolutions; ratio = f_target / f_tach)
/// revolutions        r = r₀ … r₀+R−1, all whole revolutions [r, r+1) inside the record
/// interpolation      y_r[j] = S(p),  p = ((r + j/M′)/ratio − start_rev) · samples_per_rev_in
///                    S = interpolating cubic B-spline through the input samples
/// average            a′[j] = (1/R) Σ_r y_r[j],            j = 0 … M′−1
/// output             a = a′ when M′ = M, else the orders 0 … M/2 of a′ resampled to M points
/// M′ = M · ⌈(samples_per_rev_in / ratio) / M⌉  when the input is denser than M per target rev, else M
/// scatter            s = √( (1/M) Σ_j (1/(R−1)) Σ_r (ŷ_r[j] − a[j])² ),   noise = s / √R
///                    ŷ_r = y_r band-limited to the orders of a (by Parseval on its FFT)
/// ```
///
/// Why interpolate in the angle domain rather than comb-filter in the order domain: when the
/// target shaft is not the tach shaft (ratio ≠ 1) its revolutions span a non-integer number of
/// input samples, so a DFT of the record has no bins on the target orders; evaluating the
/// orders directly costs O(M·n) and a chirp-z O(n log n), while interpolation costs O(n) with
/// 4 taps. The spline's pass band is flat to 1 − 10⁻³ up to 0.1 cycles/sample and the average
/// is formed at a grid at least as dense as the input, so no order aliases; the decimation to
/// `samples_per_rev_out` is exact (periodic, band-limited). A periodic component of the
/// target shaft is kept; everything else, including components periodic in other shafts,
/// falls by the comb's rejection ~1/R, and white noise by 1/√R in RMS.
///
/// Reference: P. D. McFadden, "A revised model for the extraction of periodic waveforms by time
/// domain averaging", Mech. Syst. Signal Process. 1(1):83–95, 1987; S. Braun, "The synchronous
/// (time domain) average revisited", MSSP 25(4):1087–1102, 2011.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `ratio` (not finite and > 0), `samples_per_rev`
/// (< 4), `x.samples_per_rev` (0) or `x.start_rev` (not finite); [`Error::NonFinite`] for a
/// NaN/Inf sample; [`Error::TooShort`] when the record holds no whole target revolution.
///
/// # Example
/// A target shaft turning 0.75 times per tach revolution, signal = its 3rd order plus the
/// tach's 1st order; the average keeps only the former.
/// ```
/// use gearscope::order::AngleSignal;
/// use gearscope::tsa::time_synchronous_average;
/// use gearscope::Unit;
/// use std::f64::consts::PI;
/// let spr = 64;
/// let samples: Vec<f64> = (0..spr * 400)
///     .map(|i| {
///         let th = i as f64 / spr as f64; // tach revolutions
///         (2.0 * PI * 3.0 * 0.75 * th).cos() + 0.5 * (2.0 * PI * th).sin()
///     })
///     .collect();
/// let x = AngleSignal { samples, samples_per_rev: spr, start_rev: 0.0, unit: Unit::G };
/// let t = time_synchronous_average(&x, 0.75, 32).unwrap();
/// assert_eq!(t.revolutions, 299);
/// for (j, a) in t.average.iter().enumerate() {
///     let want = (2.0 * PI * 3.0 * j as f64 / 32.0).cos();
///     assert!((a - want).abs() < 5e-3);
/// }
/// ```
pub fn time_synchronous_average(
    x: &AngleSignal,
    ratio: f64,
    samples_per_rev_out: usize,
) -> Result<Tsa> {
    time_synchronous_average_with(&mut Planner::new(), x, ratio, samples_per_rev_out)
}

/// The whole target revolutions `(first, count)` inside a record, and the validated input
/// density; shared by the TSA and its tests.
pub(crate) fn whole_revolutions(x: &AngleSignal, ratio: f64) -> Result<(i64, usize)> {
    if !(ratio.is_finite() && ratio > 0.0) {
        return Err(Error::invalid(
            "ratio",
            format!("target/tach speed ratio must be finite and > 0, got {ratio}"),
        ));
    }
    if x.samples_per_rev == 0 {
        return Err(Error::invalid(
            "samples_per_rev",
            "input has 0 samples per revolution",
        ));
    }
    if !x.start_rev.is_finite() {
        return Err(Error::invalid(
            "start_rev",
            format!("must be finite, got {}", x.start_rev),
        ));
    }
    let spr = x.samples_per_rev as f64;
    let n = x.samples.len();
    let needed = (spr / ratio).ceil() as usize + 2;
    let too_short = || Error::TooShort {
        analysis: "time-synchronous average (one whole target revolution)".into(),
        needed,
        got: n,
    };
    if n < 2 {
        return Err(too_short());
    }
    let eps = 1e-9;
    let start = ratio * x.start_rev;
    let end = ratio * (x.start_rev + (n - 1) as f64 / spr);
    let first = (start - eps).ceil();
    let last = (end + eps).floor();
    if last - first < 1.0 {
        return Err(too_short());
    }
    Ok((first as i64, (last - first) as usize))
}

/// [`time_synchronous_average`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`time_synchronous_average`].
pub fn time_synchronous_average_with(
    planner: &mut Planner,
    x: &AngleSignal,
    ratio: f64,
    samples_per_rev_out: usize,
) -> Result<Tsa> {
    time_synchronous_average_cached(
        planner,
        &mut SplineCache::new(x),
        ratio,
        samples_per_rev_out,
    )
}

/// [`time_synchronous_average`] with revolution r of the R averaged weighted by
/// `weights.weight(r, R)` ([`RevolutionWeights`]):
///
/// ```text
/// a′[j] = Σ_r w_r y_r[j] / Σ_r w_r          noise = s · √(Σ_r w_r²) / Σ_r w_r
/// ```
///
/// (the scatter `s` is the plain one about the unweighted mean, as in
/// [`time_synchronous_average`]). With [`RevolutionWeights::Uniform`] the result is
/// [`time_synchronous_average`]'s, bit for bit. [`RevolutionWeights::Hann`] leaks far less of
/// the lines that are not synchronous with the target — the planet-pass sidebands beside a
/// planetary sun's or planet's mesh harmonics — into a jump at the revolution's seam, which
/// FM4 and NA4 would read as a local fault.
///
/// # Errors
/// As [`time_synchronous_average`].
///
/// # Example
/// A tone 0.3 orders off the 40th order of the target, over 25 revolutions: the uniform
/// average keeps |sin(25·0.3π) / (25 sin 0.3π)| = 0.049 of it, the Hann-weighted one
/// |Σ_r w_r e^{i2π·0.3r}| / Σ_r w_r (brute-force sum below) ≈ 0.0008, 61× less.
/// ```
/// use gearscope::order::AngleSignal;
/// use gearscope::tsa::{time_synchronous_average_weighted, RevolutionWeights};
/// use gearscope::Unit;
/// use std::f64::consts::PI;
/// let (spr, revs, q) = (256usize, 25usize, 40.3);
/// let samples: Vec<f64> = (0..spr * revs + 1)
///     .map(|i| (2.0 * PI * q * i as f64 / spr as f64).cos())
///     .collect();
/// let x = AngleSignal { samples, samples_per_rev: spr, start_rev: 0.0, unit: Unit::G };
/// let amp = |w| {
///     let t = time_synchronous_average_weighted(&x, 1.0, spr, w).unwrap();
///     assert_eq!(t.revolutions, revs);
///     let rms = (t.average.iter().map(|v| v * v).sum::<f64>() / spr as f64).sqrt();
///     rms * 2f64.sqrt()
/// };
/// let want_uniform = ((revs as f64 * 0.3 * PI).sin() / (revs as f64 * (0.3 * PI).sin())).abs();
/// assert!((amp(RevolutionWeights::Uniform) / want_uniform - 1.0).abs() < 0.02);
/// let w = |r: usize| RevolutionWeights::Hann.weight(r, revs);
/// let (re, im, sw) = (0..revs).fold((0.0, 0.0, 0.0), |(re, im, sw), r| {
///     let ph = 2.0 * PI * 0.3 * r as f64;
///     (re + w(r) * ph.cos(), im + w(r) * ph.sin(), sw + w(r))
/// });
/// let want_hann = (re * re + im * im).sqrt() / sw;
/// assert!(want_hann < want_uniform / 30.0);
/// assert!((amp(RevolutionWeights::Hann) / want_hann - 1.0).abs() < 0.02);
/// ```
pub fn time_synchronous_average_weighted(
    x: &AngleSignal,
    ratio: f64,
    samples_per_rev_out: usize,
    weights: RevolutionWeights,
) -> Result<Tsa> {
    time_synchronous_average_weighted_with(
        &mut Planner::new(),
        x,
        ratio,
        samples_per_rev_out,
        weights,
    )
}

/// [`time_synchronous_average_weighted`] with a caller-owned [`Planner`].
///
/// # Errors
/// As [`time_synchronous_average`].
pub fn time_synchronous_average_weighted_with(
    planner: &mut Planner,
    x: &AngleSignal,
    ratio: f64,
    samples_per_rev_out: usize,
    weights: RevolutionWeights,
) -> Result<Tsa> {
    Ok(tsa_pass(
        planner,
        &mut SplineCache::new(x),
        ratio,
        samples_per_rev_out,
        false,
        weights,
        None,
    )?
    .0)
}

/// An angle signal with its NaN check and cubic-spline prefilter done at most once, shared
/// by several TSAs of the same record (one per gear member): both depend only on the
/// samples, not on the target shaft.
#[derive(Debug)]
pub(crate) struct SplineCache<'a> {
    x: &'a AngleSignal,
    finite: bool,
    spline: Option<CubicSpline>,
}

impl<'a> SplineCache<'a> {
    /// A cache over `x`; nothing is computed until a TSA needs it.
    pub(crate) fn new(x: &'a AngleSignal) -> Self {
        SplineCache {
            x,
            finite: false,
            spline: None,
        }
    }

    fn check_finite(&mut self) -> Result<()> {
        if !self.finite {
            check_finite("x", &self.x.samples)?;
            self.finite = true;
        }
        Ok(())
    }

    /// The spline, built on first use in a work buffer of `planner` (in a diagnosis, the
    /// order spectrum's FFT input of the same record length: no fresh allocation).
    fn spline(&mut self, planner: &mut Planner) -> &CubicSpline {
        let x = self.x;
        self.spline.get_or_insert_with(|| {
            CubicSpline::new_in(planner.real_empty(x.samples.len()), &x.samples)
        })
    }
}

/// The record of `cache` resampled to whole revolutions of a target shaft turning `ratio`
/// times as fast as the reference (⌈spr/ratio⌉ samples per target revolution: no
/// information lost; raised to a 5-smooth count), with its synchronous average subtracted from every revolution:
/// r_k(θ) = y_k(θ) − ȳ(θ). Every line at a multiple of the target's rate is removed exactly,
/// however close to it other lines lie — which no window of a spectrum of the same length
/// can do (a carrier's harmonics 10 bins apart leak 45 dB over a noise floor at 4.5 bins
/// in Hann). The result is in target revolutions (`samples_per_rev` per target
/// revolution, `start_rev` the first whole one).
///
/// # Errors
/// As [`time_synchronous_average`]; [`Error::TooShort`] with fewer than 2 whole target
/// revolutions.
pub(crate) fn synchronous_residual_cached(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    ratio: f64,
) -> Result<AngleSignal> {
    let x = cache.x;
    let (first, revs) = whole_revolutions(x, ratio)?;
    if revs < 2 {
        return Err(Error::TooShort {
            analysis: "synchronous residual (whole target revolutions)".into(),
            needed: 2,
            got: revs,
        });
    }
    cache.check_finite()?;
    let spr_in = x.samples_per_rev as f64;
    // A 5-smooth density, so the residual's order spectrum has a fast whole-revolution length.
    let mi = whole_density(x.samples_per_rev, ratio);
    let step = spr_in / (ratio * mi as f64);
    let spline = cache.spline(planner);
    // Capacity for the residual's order-spectrum padding, which `order_spectrum_owned` adds
    // in place; zeroed by the allocator (no fill pass: every row is overwritten below).
    let mut y = vec![0.0; crate::order::order_fft_len(revs, mi)];
    y.truncate(revs * mi);
    for (k, row) in y.chunks_exact_mut(mi).enumerate() {
        let p0 = ((first + k as i64) as f64 / ratio - x.start_rev) * spr_in;
        spline.eval_uniform_into(p0, step, row);
    }
    let mut mean = vec![0.0; mi];
    for row in y.chunks_exact(mi) {
        for (m, v) in mean.iter_mut().zip(row) {
            *m += v;
        }
    }
    let inv = 1.0 / revs as f64;
    for m in &mut mean {
        *m *= inv;
    }
    Ok(residual_of_rows(y, &mean, first, x.unit))
}

/// A running weighted sum of a TSA's rows: Σ_r w_r y_r[j] and Σ_r w_r.
struct WeightedRows {
    weights: RevolutionWeights,
    sum: Vec<f64>,
    total: f64,
}

impl WeightedRows {
    fn new(weights: RevolutionWeights, len: usize) -> Self {
        WeightedRows {
            weights,
            sum: vec![0.0; len],
            total: 0.0,
        }
    }

    /// Adds row `k` of `revs`.
    fn add(&mut self, k: usize, revs: usize, row: &[f64]) {
        let w = self.weights.weight(k, revs);
        for (a, v) in self.sum.iter_mut().zip(row) {
            *a += w * v;
        }
        self.total += w;
    }

    /// The weighted average, decimated to `m` samples per revolution.
    fn average(mut self, planner: &mut Planner, m: usize) -> Result<Vec<f64>> {
        let inv = 1.0 / self.total;
        self.sum.iter_mut().for_each(|a| *a *= inv);
        decimate_periodic(planner, &self.sum, m)
    }
}

/// The Welford update of the per-angle mean and sum of squared deviations by one more row
/// (`inv` = 1 / rows so far): `d = v − μ; μ += d·inv; s² += d·(v − μ)`.
fn welford(mean: &mut [f64], m2: &mut [f64], row: &[f64], inv: f64) {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::has_avx2() {
        // SAFETY: the CPU has the features the function is compiled for (checked above).
        return unsafe { welford_avx2(mean, m2, row, inv) };
    }
    welford_body(mean, m2, row, inv)
}

/// [`welford`] compiled for AVX2 ([`crate::cpu`]): the same operations, bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn welford_avx2(mean: &mut [f64], m2: &mut [f64], row: &[f64], inv: f64) {
    welford_body(mean, m2, row, inv)
}

#[inline(always)]
fn welford_body(mean: &mut [f64], m2: &mut [f64], row: &[f64], inv: f64) {
    for ((mu, s2), v) in mean.iter_mut().zip(m2.iter_mut()).zip(row) {
        let d = v - *mu;
        *mu += d * inv;
        *s2 += d * (v - *mu);
    }
}

/// Every row of `y` (one target revolution each, `mean.len()` samples) less `mean`: the
/// synchronous residual, in target revolutions from `first`.
fn residual_of_rows(mut y: Vec<f64>, mean: &[f64], first: i64, unit: crate::Unit) -> AngleSignal {
    let mi = mean.len();
    for row in y.chunks_exact_mut(mi) {
        for (v, m) in row.iter_mut().zip(mean) {
            *v -= m;
        }
    }
    AngleSignal {
        samples: y,
        samples_per_rev: mi,
        start_rev: first as f64,
        unit,
    }
}

/// The 5-smooth sample count per target revolution at or above the record's density
/// `spr / ratio` (no information lost; fast FFT lengths): the grid of
/// [`synchronous_residual_cached`], and the TSA grid on which
/// [`time_synchronous_average_with_residual_cached`] can return the residual too.
pub(crate) fn whole_density(samples_per_rev: usize, ratio: f64) -> usize {
    crate::order::next_fast_len(((samples_per_rev as f64 / ratio) - 1e-9).ceil().max(4.0) as usize)
}

/// [`time_synchronous_average_with`] of the signal of `cache`, reusing (or building once)
/// its finite check and spline prefilter. Same result as the uncached function.
pub(crate) fn time_synchronous_average_cached(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    ratio: f64,
    samples_per_rev_out: usize,
) -> Result<Tsa> {
    Ok(tsa_pass(
        planner,
        cache,
        ratio,
        samples_per_rev_out,
        false,
        RevolutionWeights::Uniform,
        None,
    )?
    .0)
}

/// [`time_synchronous_average_cached`] and, from the same pass, the average with
/// Hann-weighted revolutions ([`RevolutionWeights::Hann`]): `(tsa, hann_average)`. The extra
/// average costs one multiply–add per interpolated sample.
///
/// # Errors
/// As [`time_synchronous_average`].
pub(crate) fn time_synchronous_average_and_hann_cached(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    ratio: f64,
    samples_per_rev_out: usize,
) -> Result<(Tsa, Vec<f64>)> {
    let (tsa, _, hann) = tsa_pass(
        planner,
        cache,
        ratio,
        samples_per_rev_out,
        false,
        RevolutionWeights::Uniform,
        Some(RevolutionWeights::Hann),
    )?;
    let hann = hann.ok_or_else(|| Error::Internal("TSA pass without its Hann average".into()))?;
    Ok((tsa, hann))
}

/// [`time_synchronous_average_cached`] and, from the same pass over the record, its
/// synchronous residual ([`synchronous_residual_cached`], mean from the same rows). The
/// residual is `None` when the average is decimated (`samples_per_rev_out` below the
/// record's density): its grid is then not the average's.
pub(crate) fn time_synchronous_average_with_residual_cached(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    ratio: f64,
    samples_per_rev_out: usize,
) -> Result<(Tsa, Option<AngleSignal>)> {
    let (tsa, residual, _) = tsa_pass(
        planner,
        cache,
        ratio,
        samples_per_rev_out,
        true,
        RevolutionWeights::Uniform,
        None,
    )?;
    Ok((tsa, residual))
}

/// One pass of the TSA over the record, its revolutions weighted by `weights`; with `keep`,
/// its rows too, less their (plain) mean; with `also`, a second average weighted by it.
fn tsa_pass(
    planner: &mut Planner,
    cache: &mut SplineCache<'_>,
    ratio: f64,
    samples_per_rev_out: usize,
    keep: bool,
    weights: RevolutionWeights,
    also: Option<RevolutionWeights>,
) -> Result<(Tsa, Option<AngleSignal>, Option<Vec<f64>>)> {
    let x = cache.x;
    if samples_per_rev_out < 4 {
        return Err(Error::invalid(
            "samples_per_rev",
            format!("need at least 4 output samples per revolution, got {samples_per_rev_out}"),
        ));
    }
    crate::error::check_elements(
        "samples_per_rev",
        samples_per_rev_out as f64,
        "the averaged revolution",
    )?;
    let (first, revs) = whole_revolutions(x, ratio)?;
    cache.check_finite()?;
    let spr_in = x.samples_per_rev as f64;
    let density = spr_in / ratio;
    let m = samples_per_rev_out;
    let factor = ((density / m as f64) - 1e-9).ceil().max(1.0) as usize;
    if keep {
        // The residual keeps every revolution's row.
        crate::error::check_elements(
            "samples_per_rev",
            revs as f64 * (m * factor) as f64,
            "the synchronous residual",
        )?;
    }
    let mi = m * factor;
    let step = spr_in / (ratio * mi as f64);
    // On-grid fast path: when the target grid falls on input samples (step 1, integer offset),
    // the interpolant equals the samples there, so no spline is needed.
    let offset = x.start_rev * spr_in;
    let on_grid = (step - 1.0).abs() < 1e-12 && (offset - offset.round()).abs() < 1e-9;
    let spline = if on_grid {
        None
    } else {
        Some(cache.spline(planner))
    };
    let mut mean = vec![0.0; mi];
    let mut m2 = vec![0.0; mi];
    let mut row = vec![0.0; mi];
    // Not uniform: the weighted sum of the rows (uniform weights use the Welford mean,
    // unchanged); and the second average's.
    let weighted = weights != RevolutionWeights::Uniform;
    let mut primary = weighted.then(|| WeightedRows::new(weights, mi));
    let mut second = also.map(|w| WeightedRows::new(w, mi));
    // When the average is decimated, the scatter is measured in the output band: the mean
    // square of each revolution's band-limited (decimated) version, by Parseval on its FFT.
    let decimating = mi != m;
    // (a pooled buffer: the caller may recycle the residual's samples after use; its capacity
    // holds the residual's order-spectrum padding, which `order_spectrum_owned` adds in place)
    let mut rows = (keep && !decimating && revs >= 2)
        .then(|| planner.real_empty(crate::order::order_fft_len(revs, mi)));
    let fft = planner.forward(mi);
    let mut fft_in = fft.make_input_vec();
    let mut fft_out = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let band_energy = |c: &[realfft::num_complex::Complex<f64>]| -> f64 {
        let s = 1.0 / mi as f64;
        let mut e = (c[0].re * s).powi(2);
        for z in c.iter().take(m.div_ceil(2)).skip(1) {
            e += 2.0 * z.norm_sqr() * s * s;
        }
        if m.is_multiple_of(2) {
            e += (2.0 * c[m / 2].re * s).powi(2);
        }
        e
    };
    let mut sum_energy = 0.0;
    for (k, r) in (first..first + revs as i64).enumerate() {
        let p0 = (r as f64 / ratio - x.start_rev) * spr_in;
        let inv = 1.0 / (k + 1) as f64;
        match spline {
            None => {
                let i0 = p0.round().max(0.0) as usize;
                row.copy_from_slice(&x.samples[i0..i0 + mi]);
            }
            // interpolation, then the Welford pass over the row (a separate loop over three
            // arrays that the compiler vectorises; the per-value arithmetic is unchanged)
            Some(spline) => spline.eval_uniform_into(p0, step, &mut row),
        }
        if decimating {
            fft_in.copy_from_slice(&row);
            fft.process_with_scratch(&mut fft_in, &mut fft_out, &mut scratch)
                .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
            sum_energy += band_energy(&fft_out);
        }
        welford(&mut mean, &mut m2, &row, inv);
        for acc in primary.iter_mut().chain(second.iter_mut()) {
            acc.add(k, revs, &row);
        }
        if let Some(rows) = &mut rows {
            rows.extend_from_slice(&row);
        }
    }
    let (scatter_rms, noise_rms) = if revs >= 2 {
        let ss = if decimating {
            fft_in.copy_from_slice(&mean);
            fft.process_with_scratch(&mut fft_in, &mut fft_out, &mut scratch)
                .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
            // Σ_r Q(y_r) − R·Q(ȳ) = Σ_r Q(y_r − ȳ) for the quadratic form Q = band energy.
            (sum_energy - revs as f64 * band_energy(&fft_out)).max(0.0)
        } else {
            m2.iter().sum::<f64>() / mi as f64
        };
        let s = (ss / (revs - 1) as f64).sqrt();
        let noise = if weighted {
            s * weights.noise_gain(revs)
        } else {
            s / (revs as f64).sqrt()
        };
        (Some(s), Some(noise))
    } else {
        (None, None)
    };
    let residual = rows.map(|rows| residual_of_rows(rows, &mean, first, x.unit));
    let average = match primary {
        Some(acc) => acc.average(planner, m)?,
        None => decimate_periodic(planner, &mean, m)?,
    };
    let second = second.map(|acc| acc.average(planner, m)).transpose()?;
    let tsa = Tsa {
        average,
        revolutions: revs,
        samples_per_rev: m,
        interp_samples_per_rev: mi,
        first_rev: first,
        scatter_rms,
        noise_rms,
        unit: x.unit,
        weights,
    };
    Ok((tsa, residual, second))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// The second average of a pass (`time_synchronous_average_and_hann_cached`, as the
    /// diagnosis takes it) is the public Hann-weighted TSA, bit for bit, and the first the
    /// plain one.
    #[test]
    fn the_hann_average_of_a_pass_is_the_weighted_tsa() {
        let (ratio, y) = (28.0 / 99.0, record(0.01));
        let mut p = Planner::new();
        let (plain, hann) =
            time_synchronous_average_and_hann_cached(&mut p, &mut SplineCache::new(&y), ratio, 512)
                .unwrap();
        let w = time_synchronous_average_weighted(&y, ratio, 512, RevolutionWeights::Hann).unwrap();
        assert_eq!(hann, w.average);
        assert_eq!(plain, time_synchronous_average(&y, ratio, 512).unwrap());
    }

    /// The Welford pass gives the same bits whichever compiled version runs (`crate::cpu`),
    /// and its mean and variance are the two-pass ones to rounding.
    #[test]
    fn welford_versions_agree_bit_for_bit() {
        let mut rng = crate::random::Rng::new(4);
        let rows: Vec<Vec<f64>> = (0..7)
            .map(|_| (0..333).map(|_| 5.0 + rng.normal()).collect())
            .collect();
        let (mut m1, mut s1, mut m2, mut s2) = (
            vec![0.0; 333],
            vec![0.0; 333],
            vec![0.0; 333],
            vec![0.0; 333],
        );
        for (k, r) in rows.iter().enumerate() {
            let inv = 1.0 / (k + 1) as f64;
            welford(&mut m1, &mut s1, r, inv);
            welford_body(&mut m2, &mut s2, r, inv);
        }
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same(&m1, &m2) && same(&s1, &s2));
        for j in [0usize, 100, 332] {
            let mean = rows.iter().map(|r| r[j]).sum::<f64>() / 7.0;
            let ss = rows.iter().map(|r| (r[j] - mean).powi(2)).sum::<f64>();
            assert!((m1[j] - mean).abs() < 1e-13 && (s1[j] - ss).abs() < 1e-12 * ss.max(1.0));
        }
    }

    /// A record sampled in input-shaft angle (1024 per revolution, 35.3 revolutions) of a
    /// part periodic in the carrier (rate 28/99 of the input: carrier orders 1, 80 and 83,
    /// amplitude 1) and, optionally, a tone at 240.444 carrier orders (not periodic in it).
    fn record(tone: f64) -> AngleSignal {
        let (spr, ratio) = (1024usize, 28.0 / 99.0);
        let n = (35.3 * spr as f64) as usize;
        let samples = (0..n)
            .map(|j| {
                let phi = ratio * j as f64 / spr as f64 + 0.013;
                (TAU * phi).cos()
                    + 0.8 * (TAU * 80.0 * phi + 0.4).sin()
                    + 0.5 * (TAU * 83.0 * phi - 1.0).cos()
                    + tone * (TAU * 240.444 * phi).cos()
            })
            .collect();
        AngleSignal {
            samples,
            samples_per_rev: spr,
            start_rev: 0.0,
            unit: Unit::Volt,
        }
    }

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    #[test]
    fn synchronous_residual_removes_the_periodic_part_and_keeps_the_rest() {
        let ratio = 28.0 / 99.0;
        let x = record(0.0);
        let r = synchronous_residual_cached(&mut Planner::new(), &mut SplineCache::new(&x), ratio)
            .unwrap();
        // 35.3 input revolutions hold 9 whole carrier revolutions (the first starts at
        // carrier angle 1 − 0.013); ⌈1024·99/28⌉ = 3621 → 3750, the next even 5-smooth count.
        assert_eq!(
            (r.samples.len() / r.samples_per_rev, r.samples_per_rev),
            (9, 3750)
        );
        // The periodic part (rms 0.98) is gone to the spline's interpolation error.
        assert!(rms(&r.samples) < 1e-4, "{}", rms(&r.samples));
        // A tone at 240.444 carrier orders stays: over 9 revolutions its mean removes
        // |Σ_k e^{i2π·0.444k}|/9 ≤ 1/(9 sin(0.444π)) = 0.11 of it, so its rms is within 15 %
        // of 0.01/√2.
        let y = record(0.01);
        let r = synchronous_residual_cached(&mut Planner::new(), &mut SplineCache::new(&y), ratio)
            .unwrap();
        let want = 0.01 / 2f64.sqrt();
        assert!(
            (rms(&r.samples) / want - 1.0).abs() < 0.15,
            "{}",
            rms(&r.samples)
        );
    }

    /// The one-pass TSA and residual equal the two separate computations (the residual's
    /// mean comes from a Welford update instead of a sum: equal to rounding), and a
    /// decimated average gives no residual.
    #[test]
    fn tsa_with_residual_equals_the_separate_passes() {
        let ratio = 28.0 / 99.0;
        let y = record(0.01);
        let mi = whole_density(1024, ratio);
        assert_eq!(mi, 3750);
        let mut p = Planner::new();
        let (tsa, res) = time_synchronous_average_with_residual_cached(
            &mut p,
            &mut SplineCache::new(&y),
            ratio,
            mi,
        )
        .unwrap();
        let plain =
            time_synchronous_average_cached(&mut p, &mut SplineCache::new(&y), ratio, mi).unwrap();
        assert_eq!(tsa.average, plain.average);
        assert_eq!(tsa.scatter_rms, plain.scatter_rms);
        let res = res.expect("not decimated");
        let sep = synchronous_residual_cached(&mut p, &mut SplineCache::new(&y), ratio).unwrap();
        assert_eq!(
            (res.samples_per_rev, res.samples.len(), res.start_rev),
            (sep.samples_per_rev, sep.samples.len(), sep.start_rev)
        );
        let worst = res
            .samples
            .iter()
            .zip(&sep.samples)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-14, "{worst}");
        let (_, none) = time_synchronous_average_with_residual_cached(
            &mut p,
            &mut SplineCache::new(&y),
            ratio,
            1024,
        )
        .unwrap();
        assert!(none.is_none());
    }
}
