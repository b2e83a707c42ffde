//! Speed without a tach ([`estimate_speed`]): time–frequency ridge of a known order, then
//! phase demodulation.

use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::angle::ShaftAngle;
use super::resample::{lowpass_gain, next_fast_len};
use crate::spectral::{Planner, Window};
use crate::{Error, Result, Signal};

/// Parameters of [`estimate_speed`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `order` | — | order of the tracked component relative to the shaft whose speed is estimated (e.g. teeth × mesh harmonic) | > 0 |
/// | `nominal_hz` | — | search hint, Hz | > 0 |
/// | `search` | (0.4, 2.5) | speeds searched: `[search.0, search.1] × nominal_hz` | 0 < lo < 1 < hi |
/// | `harmonics` | 3 | harmonics of `order` summed into the ridge score | ≥ 1 |
/// | `nperseg` | `None` = power of two nearest to 2 revolutions at the lowest searched speed | STFT segment, samples | ≥ 16 |
/// | `max_rate` | `None` = `nominal_hz` per second | largest speed change the ridge may follow, Hz/s | > 0 |
/// | `bandwidth` | 0.7 | half-width of the ridge-following band-pass, in shaft orders at the lowest ridge speed (pass edge at half of it) | (0, 1] |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TachlessParams {
    /// Order of the tracked component (cycles per revolution of the estimated shaft).
    pub order: f64,
    /// Nominal speed, Hz.
    pub nominal_hz: f64,
    /// Relative search band around `nominal_hz`.
    pub search: (f64, f64),
    /// Number of harmonics of `order` in the ridge score.
    pub harmonics: usize,
    /// STFT segment length (Hann window, hop nperseg/4).
    pub nperseg: Option<usize>,
    /// Maximum rate of speed change, Hz/s.
    pub max_rate: Option<f64>,
    /// Band-pass half-width, shaft orders.
    pub bandwidth: f64,
}

impl TachlessParams {
    /// Defaults for a component of order `order` and a nominal speed `nominal_hz`.
    pub fn new(order: f64, nominal_hz: f64) -> Self {
        TachlessParams {
            order,
            nominal_hz,
            search: (0.4, 2.5),
            harmonics: 3,
            nperseg: None,
            max_rate: None,
            bandwidth: 0.7,
        }
    }

    fn validate(&self) -> Result<()> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ))
            }
        };
        pos("order", self.order)?;
        pos("nominal_hz", self.nominal_hz)?;
        let (lo, hi) = self.search;
        if !(lo > 0.0 && lo < 1.0 && hi > 1.0 && hi.is_finite()) {
            return Err(Error::invalid(
                "search",
                format!("need 0 < lo < 1 < hi, got ({lo}, {hi})"),
            ));
        }
        if self.harmonics == 0 {
            return Err(Error::invalid("harmonics", "must be ≥ 1"));
        }
        if let Some(n) = self.nperseg {
            if n < 16 {
                return Err(Error::invalid("nperseg", format!("must be ≥ 16, got {n}")));
            }
        }
        if let Some(r) = self.max_rate {
            pos("max_rate", r)?;
        }
        if !(self.bandwidth > 0.0 && self.bandwidth <= 1.0) {
            return Err(Error::invalid(
                "bandwidth",
                format!("must be in (0, 1], got {}", self.bandwidth),
            ));
        }
        Ok(())
    }
}

/// Result of [`estimate_speed`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TachlessEstimate {
    /// Times of the refined estimate, s.
    pub t_s: Vec<f64>,
    /// Refined shaft speed, Hz.
    pub hz: Vec<f64>,
    /// Refined shaft angle at `t_s`, revolutions (0 at the first point).
    pub revolutions: Vec<f64>,
    /// STFT frame centres, s.
    pub ridge_t_s: Vec<f64>,
    /// Coarse speed of the ridge per frame, Hz.
    pub ridge_hz: Vec<f64>,
    /// Ridge score over the frame's median magnitude, dB (per frame).
    pub ridge_to_floor_db: Vec<f64>,
    /// Fraction of frames whose ridge is at least 6 dB above the floor.
    pub confidence: f64,
    /// RMS phase correction of the second demodulation pass, rad of the tracked order: small
    /// (≪ 1) when the first pass locked onto the component.
    pub phase_residual_rad: f64,
}

impl TachlessEstimate {
    /// The estimated shaft angle ([`ShaftAngle::from_speed_profile`] of `t_s`, `hz`).
    ///
    /// # Errors
    /// As [`ShaftAngle::from_speed_profile`].
    pub fn angle(&self) -> Result<ShaftAngle> {
        ShaftAngle::from_speed_profile(&self.t_s, &self.hz)
    }

    /// The refined speed in r/min.
    pub fn rpm(&self) -> Vec<f64> {
        self.hz.iter().map(|f| 60.0 * f).collect()
    }
}

/// Estimates the speed of a shaft from a component of known `order` (no tach).
///
/// ```text
/// 1 STFT |X(t_i, f)|, Hann, nperseg, hop nperseg/4; each frame divided by its median over
///   the searched band (the floor)
/// 2 score(t_i, s) = Σ_{h=1..H'} |X|(t_i, h·order·s) / h (linear interpolation between
///   bins), s on a grid of half a bin / order over [lo, hi]·nominal; H' ≤ harmonics so that
///   every harmonic stays below fs/2. The 1/h weights break the tie between the true speed
///   and its sub-harmonics (at s/2 the tone is only reached by h = 2)
/// 3 ridge = argmax Σ_i score(t_i, s_i) subject to |s_i − s_{i−1}| ≤ max_rate·hop/fs
///   (dynamic programming / Viterbi)
/// 4 refinement, twice: z(t) = x(t)·exp(−jΦ_ref(t)) with Φ_ref the phase of the current
///   estimate (2π·order·∫ s dt), low-pass |f| ≤ B (FFT mask, raised cosine from B/2 to B,
///   B = bandwidth·min s): a band-pass of half-width B that follows the ridge, equivalent
///   to band-pass + Hilbert transform; Φ = Φ_ref + unwrap(arg z)
/// 5 θ = Φ / (2π·order), speed = dθ/dt (central differences on the decimated grid)
/// ```
///
/// The band-pass is a frequency-domain mask with the crate's FFT planner (no IIR filter
/// module exists on this branch); it is zero-phase, so the phase has no group delay.
///
/// # Errors
/// [`Error::InvalidParameter`] as [`TachlessParams`] or when the searched band lies above
/// fs/2; [`Error::TooShort`] when the signal holds fewer than 4 STFT segments.
///
/// # Example
/// ```
/// use gearscope::order::{estimate_speed, TachlessParams};
/// use gearscope::{Signal, Unit};
/// let fs = 4096.0;
/// // shaft at 15 + 0.5 t Hz, order 20
/// let x: Vec<f64> = (0..8 * 4096)
///     .map(|i| {
///         let t = i as f64 / fs;
///         (2.0 * std::f64::consts::PI * 20.0 * (15.0 * t + 0.25 * t * t)).sin()
///     })
///     .collect();
/// let est = estimate_speed(&Signal::new(x, fs, Unit::G).unwrap(), &TachlessParams::new(20.0, 16.0)).unwrap();
/// let mid = est.t_s.len() / 2;
/// let truth = 15.0 + 0.5 * est.t_s[mid];
/// assert!((est.hz[mid] / truth - 1.0).abs() < 1e-3);
/// assert!(est.confidence > 0.9);
/// ```
pub fn estimate_speed(signal: &Signal, params: &TachlessParams) -> Result<TachlessEstimate> {
    params.validate()?;
    let fs = signal.fs();
    let x = signal.samples();
    let order = params.order;
    let s_lo = params.search.0 * params.nominal_hz;
    let s_hi = params.search.1 * params.nominal_hz;
    if order * s_lo >= 0.5 * fs {
        return Err(Error::invalid(
            "order",
            format!(
                "order {order} at the lowest searched speed {} Hz is above fs/2 = {} Hz",
                crate::text::decimal(s_lo),
                crate::text::decimal(0.5 * fs)
            ),
        ));
    }
    let nperseg = params.nperseg.unwrap_or_else(|| {
        let target = (2.0 * fs / s_lo).max(16.0);
        let p = target.log2().round() as u32;
        1usize << p.clamp(4, 24)
    });
    let hop = (nperseg / 4).max(1);
    if x.len() < nperseg + 3 * hop {
        return Err(Error::TooShort {
            analysis: "tach-less speed estimate (4 STFT segments)".into(),
            needed: nperseg + 3 * hop,
            got: x.len(),
        });
    }
    let mut planner = Planner::new();
    let ridge = ridge(&mut planner, x, fs, nperseg, hop, params, s_lo, s_hi)?;

    // Refinement by demodulation, twice.
    let f_min = ridge.hz.iter().copied().fold(f64::INFINITY, f64::min);
    // one shaft order at the lowest speed is f_min Hz in the spectrum
    let b_hz = params.bandwidth * f_min;
    // full-rate reference phase from the ridge
    let n = x.len();
    let mut phase = vec![0.0; n];
    {
        let speed_at = |t: f64| interp(&ridge.t_s, &ridge.hz, t);
        let mut prev = speed_at(0.0);
        for i in 1..n {
            let s = speed_at(i as f64 / fs);
            phase[i] = phase[i - 1] + std::f64::consts::PI * order * (prev + s) / fs;
            prev = s;
        }
    }
    let (t1, ph1) = demodulate(&mut planner, x, fs, &phase, b_hz)?;
    // second pass: reference = first refined phase, linearly interpolated to full rate
    for (i, p) in phase.iter_mut().enumerate() {
        *p = interp(&t1, &ph1, i as f64 / fs);
    }
    let (t2, ph2) = demodulate(&mut planner, x, fs, &phase, 0.5 * b_hz)?;
    let mut sq = 0.0;
    for (t, p) in t2.iter().zip(&ph2) {
        let d = p - interp(&t1, &ph1, *t);
        sq += d * d;
    }
    let phase_residual_rad = (sq / t2.len().max(1) as f64).sqrt();
    let two_pi_o = 2.0 * std::f64::consts::PI * order;
    let revolutions: Vec<f64> = ph2.iter().map(|p| (p - ph2[0]) / two_pi_o).collect();
    let m = t2.len();
    let hz: Vec<f64> = (0..m)
        .map(|i| {
            let (a, c) = (i.saturating_sub(1), (i + 1).min(m - 1));
            (revolutions[c] - revolutions[a]) / (t2[c] - t2[a])
        })
        .collect();
    let strong = ridge.db.iter().filter(|d| **d >= 6.0).count();
    Ok(TachlessEstimate {
        t_s: t2,
        hz,
        revolutions,
        confidence: strong as f64 / ridge.db.len() as f64,
        ridge_t_s: ridge.t_s,
        ridge_hz: ridge.hz,
        ridge_to_floor_db: ridge.db,
        phase_residual_rad,
    })
}

struct Ridge {
    t_s: Vec<f64>,
    hz: Vec<f64>,
    db: Vec<f64>,
}

fn interp(t: &[f64], y: &[f64], x: f64) -> f64 {
    let n = t.len();
    if x <= t[0] {
        return y[0] + (x - t[0]) * (y[1] - y[0]) / (t[1] - t[0]);
    }
    if x >= t[n - 1] {
        return y[n - 1] + (x - t[n - 1]) * (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
    }
    let k = t.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
    let u = (x - t[k]) / (t[k + 1] - t[k]);
    y[k] + u * (y[k + 1] - y[k])
}

#[allow(clippy::too_many_arguments)]
fn ridge(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    nperseg: usize,
    hop: usize,
    params: &TachlessParams,
    s_lo: f64,
    s_hi: f64,
) -> Result<Ridge> {
    let order = params.order;
    let df = fs / nperseg as f64;
    let nyq = 0.5 * fs;
    let h_eff = (params.harmonics as f64)
        .min((nyq / (order * s_hi)).floor())
        .max(1.0) as usize;
    let step = 0.5 * df / order;
    let n_c = (((s_hi - s_lo) / step).ceil() as usize + 1).max(2);
    let cand: Vec<f64> = (0..n_c).map(|c| s_lo + c as f64 * step).collect();
    let frames = (x.len() - nperseg) / hop + 1;
    let w = planner.window(Window::Hann, nperseg);
    let fft = planner.forward(nperseg);
    let mut buf = fft.make_input_vec();
    let mut out = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let band_lo = ((order * s_lo / df).floor() as usize).min(nperseg / 2);
    let band_hi = ((h_eff as f64 * order * s_hi / df).ceil() as usize).min(nperseg / 2);
    let mut score = vec![0.0; frames * n_c];
    let mut mag = vec![0.0; nperseg / 2 + 1];
    let mut tmp = Vec::with_capacity(band_hi - band_lo + 1);
    for i in 0..frames {
        let seg = &x[i * hop..i * hop + nperseg];
        let mean = seg.iter().sum::<f64>() / nperseg as f64;
        for ((b, v), wv) in buf.iter_mut().zip(seg).zip(w.iter()) {
            *b = (v - mean) * wv;
        }
        fft.process_with_scratch(&mut buf, &mut out, &mut scratch)
            .map_err(|e| Error::Internal(format!("real FFT: {e}")))?;
        for (m, z) in mag.iter_mut().zip(&out) {
            *m = z.norm();
        }
        tmp.clear();
        tmp.extend_from_slice(&mag[band_lo..=band_hi]);
        tmp.sort_by(f64::total_cmp);
        let floor = tmp[tmp.len() / 2].max(f64::MIN_POSITIVE);
        let row = &mut score[i * n_c..(i + 1) * n_c];
        for (r, &s) in row.iter_mut().zip(&cand) {
            let mut acc = 0.0;
            for h in 1..=h_eff {
                let b = h as f64 * order * s / df;
                let k = b.floor() as usize;
                if k + 1 >= mag.len() {
                    break;
                }
                let u = b - k as f64;
                acc += (mag[k] * (1.0 - u) + mag[k + 1] * u) / h as f64;
            }
            *r = acc / floor;
        }
    }
    // Viterbi with a hard continuity constraint.
    let max_rate = params.max_rate.unwrap_or(params.nominal_hz);
    let jump = ((max_rate * hop as f64 / fs / step).ceil() as usize).max(1);
    let mut acc = score[..n_c].to_vec();
    let mut back = vec![0u32; frames * n_c];
    let mut next = vec![0.0; n_c];
    for i in 1..frames {
        for c in 0..n_c {
            let a = c.saturating_sub(jump);
            let b = (c + jump).min(n_c - 1);
            let mut best = a;
            for q in a..=b {
                if acc[q] > acc[best] {
                    best = q;
                }
            }
            next[c] = acc[best] + score[i * n_c + c];
            back[i * n_c + c] = best as u32;
        }
        std::mem::swap(&mut acc, &mut next);
    }
    let mut c = (0..n_c)
        .max_by(|&a, &b| acc[a].total_cmp(&acc[b]))
        .unwrap_or(0);
    let mut path = vec![0usize; frames];
    for i in (0..frames).rev() {
        path[i] = c;
        c = back[i * n_c + c] as usize;
    }
    let t_s = (0..frames)
        .map(|i| (i * hop) as f64 / fs + 0.5 * nperseg as f64 / fs)
        .collect();
    let hz = path.iter().map(|&c| cand[c]).collect();
    let weights: f64 = (1..=h_eff).map(|h| 1.0 / h as f64).sum();
    let db = path
        .iter()
        .enumerate()
        .map(|(i, &c)| 20.0 * (score[i * n_c + c] / weights).max(1e-12).log10())
        .collect();
    Ok(Ridge { t_s, hz, db })
}

/// z = x·exp(−j·phase), low-pass |f| ≤ b_hz (raised cosine from b/2), decimated to ≥ 8·b;
/// returns (times, phase + unwrap(arg z)).
fn demodulate(
    planner: &mut Planner,
    x: &[f64],
    fs: f64,
    phase: &[f64],
    b_hz: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = x.len();
    let n_pad = next_fast_len(n);
    let mut z: Vec<Complex<f64>> = x
        .iter()
        .zip(phase)
        .map(|(v, p)| {
            let (s, c) = p.sin_cos();
            Complex::new(v * c, -v * s)
        })
        .collect();
    z.resize(n_pad, Complex::new(0.0, 0.0));
    planner.complex_forward(n_pad).process(&mut z);
    let want = (n_pad as f64 * 8.0 * b_hz / fs).ceil() as usize;
    let k_len = next_fast_len(want.max(16)).min(n_pad);
    let df = fs / n_pad as f64;
    let mut small = vec![Complex::new(0.0, 0.0); k_len];
    let half = k_len / 2;
    for k in 0..half {
        let f = k as f64 * df;
        let g = lowpass_gain(f, 0.5 * b_hz, b_hz);
        if g > 0.0 {
            small[k] = z[k] * g;
            if k > 0 {
                small[k_len - k] = z[n_pad - k] * g;
            }
        }
    }
    drop(z);
    planner.complex_inverse(k_len).process(&mut small);
    let step = n_pad as f64 / k_len as f64;
    let keep = (((n - 1) as f64 / step).floor() as usize + 1).min(k_len);
    let mut t = Vec::with_capacity(keep);
    let mut out = Vec::with_capacity(keep);
    let mut prev = 0.0;
    let mut offset = 0.0;
    for (m, zv) in small.iter().take(keep).enumerate() {
        let a = zv.im.atan2(zv.re);
        if m > 0 {
            let mut d = a - prev;
            while d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
                offset -= 2.0 * std::f64::consts::PI;
            }
            while d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
                offset += 2.0 * std::f64::consts::PI;
            }
        }
        prev = a;
        let tm = m as f64 * step / fs;
        // reference phase at the decimated time (linear between samples)
        let pos = m as f64 * step;
        let i = (pos.floor() as usize).min(n - 2);
        let u = pos - i as f64;
        let pr = phase[i] + u * (phase[i + 1] - phase[i]);
        t.push(tm);
        out.push(pr + a + offset);
    }
    Ok((t, out))
}
