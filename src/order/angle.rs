//! [`ShaftAngle`]: the monotone shaft angle θ(t), in revolutions, of the shaft a tach (or a
//! tach-less estimate) refers to.

use crate::{Error, Result};

/// Monotone shaft angle θ(t) in revolutions, a piecewise cubic Hermite function of time.
///
/// Stored as knots `(t_k, θ_k, dθ/dt_k)` (s, rev, rev/s = Hz). Between knots θ is the cubic
/// Hermite interpolant; outside [`span`](Self::span) it is extended linearly with the end
/// slope (analyses should stay inside the span).
///
/// ```text
/// from_pulses:         θ(t_k) = k / ppr,  slopes by Fritsch–Carlson (PCHIP, as
///                      scipy.interpolate.PchipInterpolator): monotone and C¹
/// from_speed_profile:  θ(t_0) = 0,  θ_{k+1} = θ_k + (t_{k+1} − t_k)(f_k + f_{k+1})/2,
///                      slopes f_k: θ(t) is exactly ∫ f dt for f linear between knots
/// constant:            θ(t) = f · t on [0, duration]
/// Hermite on [t_k, t_{k+1}], h = t_{k+1} − t_k, τ = (t − t_k)/h:
///   θ = (2τ³−3τ²+1)θ_k + (τ³−2τ²+τ)h d_k + (−2τ³+3τ²)θ_{k+1} + (τ³−τ²)h d_{k+1}
/// ```
///
/// Reference: F. N. Fritsch & R. E. Carlson, "Monotone piecewise cubic interpolation",
/// SIAM J. Numer. Anal. 17 (1980); the end slopes follow scipy's `PchipInterpolator`.
///
/// # Example
/// ```
/// use gearscope::order::ShaftAngle;
/// // Pulses of a shaft accelerating uniformly: θ(t) = f0 t + a t²/2 with f0 = 10 Hz, a = 2 Hz/s.
/// let (f0, a) = (10.0, 2.0);
/// let t_of = |th: f64| (-f0 + (f0 * f0 + 2.0 * a * th).sqrt()) / a;
/// let pulses: Vec<f64> = (0..=50).map(|k| t_of(k as f64)).collect();
/// let sa = ShaftAngle::from_pulses(&pulses, 1.0).unwrap();
/// let t = 2.345;
/// assert!((sa.revolutions_at(t) - (f0 * t + a * t * t / 2.0)).abs() < 1e-4);
/// assert!((sa.time_at(sa.revolutions_at(t)) - t).abs() < 1e-12);
/// assert!((sa.scaled(0.5).revolutions_at(t) - 0.5 * sa.revolutions_at(t)).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftAngle {
    t: Vec<f64>,
    theta: Vec<f64>,
    d: Vec<f64>,
}

fn check_times(name: &str, t: &[f64]) -> Result<()> {
    if let Some(i) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid(
            name,
            format!("value {i} is not finite ({})", t[i]),
        ));
    }
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::invalid(
            name,
            format!(
                "times must increase strictly: value {} ({}) ≤ value {i} ({})",
                i + 1,
                t[i + 1],
                t[i]
            ),
        ));
    }
    Ok(())
}

/// Fritsch–Carlson slopes of the points (x, y), as scipy's `PchipInterpolator` (x strictly
/// increasing, n ≥ 2).
fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let m: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![m[0], m[0]];
    }
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (m0, m1) = (m[k - 1], m[k]);
        if m0 * m1 <= 0.0 {
            d[k] = 0.0;
        } else {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / m0 + w2 / m1);
        }
    }
    let end = |h0: f64, h1: f64, m0: f64, m1: f64| {
        let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
        if d.signum() != m0.signum() || d == 0.0 {
            0.0
        } else if m0.signum() != m1.signum() && d.abs() > 3.0 * m0.abs() {
            3.0 * m0
        } else {
            d
        }
    };
    d[0] = end(h[0], h[1], m[0], m[1]);
    d[n - 1] = end(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
    d
}

impl ShaftAngle {
    /// The angle from tach pulse times (s): pulse `k` is at `k / pulses_per_rev` revolutions,
    /// monotone C¹ cubic (PCHIP) in between. Pulse times are on the signal's time base
    /// (seconds from its first sample).
    ///
    /// # Errors
    /// [`Error::TooShort`] with fewer than 2 pulses; [`Error::InvalidParameter`] naming
    /// `pulse_times_s` (not finite or not strictly increasing) or `pulses_per_rev` (not finite
    /// and > 0).
    pub fn from_pulses(pulse_times_s: &[f64], pulses_per_rev: f64) -> Result<ShaftAngle> {
        if !(pulses_per_rev.is_finite() && pulses_per_rev > 0.0) {
            return Err(Error::invalid(
                "pulses_per_rev",
                format!("must be finite and > 0, got {pulses_per_rev}"),
            ));
        }
        if pulse_times_s.len() < 2 {
            return Err(Error::TooShort {
                analysis: "shaft angle from pulses".into(),
                needed: 2,
                got: pulse_times_s.len(),
            });
        }
        check_times("pulse_times_s", pulse_times_s)?;
        let theta: Vec<f64> = (0..pulse_times_s.len())
            .map(|k| k as f64 / pulses_per_rev)
            .collect();
        let d = pchip_slopes(pulse_times_s, &theta);
        Ok(ShaftAngle {
            t: pulse_times_s.to_vec(),
            theta,
            d,
        })
    }

    /// The angle from a speed profile `hz(t)` (rev/s at times `t_s`), `θ(t_s[0]) = 0` and
    /// θ = ∫ f dt by the trapezoid rule (exact for f linear between samples).
    ///
    /// # Errors
    /// [`Error::TooShort`] with fewer than 2 points; [`Error::LengthMismatch`];
    /// [`Error::InvalidParameter`] naming `t_s` (not finite / not increasing) or `hz` (not
    /// finite and > 0).
    pub fn from_speed_profile(t_s: &[f64], hz: &[f64]) -> Result<ShaftAngle> {
        if t_s.len() != hz.len() {
            return Err(Error::LengthMismatch {
                what: "speed profile (t_s, hz)".into(),
                expected: t_s.len(),
                got: hz.len(),
            });
        }
        if t_s.len() < 2 {
            return Err(Error::TooShort {
                analysis: "shaft angle from a speed profile".into(),
                needed: 2,
                got: t_s.len(),
            });
        }
        check_times("t_s", t_s)?;
        if let Some(i) = hz.iter().position(|f| !(f.is_finite() && *f > 0.0)) {
            return Err(Error::invalid(
                "hz",
                format!("speed {i} must be finite and > 0 Hz, got {}", hz[i]),
            ));
        }
        let mut theta = Vec::with_capacity(t_s.len());
        theta.push(0.0);
        for k in 1..t_s.len() {
            let prev = theta[k - 1];
            theta.push(prev + (t_s[k] - t_s[k - 1]) * 0.5 * (hz[k] + hz[k - 1]));
        }
        Ok(ShaftAngle {
            t: t_s.to_vec(),
            theta,
            d: hz.to_vec(),
        })
    }

    /// A shaft at constant speed `hz` from t = 0 to `duration_s`: θ = hz · t.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `hz` or `duration_s` unless finite and > 0.
    pub fn constant(hz: f64, duration_s: f64) -> Result<ShaftAngle> {
        if !(hz.is_finite() && hz > 0.0) {
            return Err(Error::invalid(
                "hz",
                format!("must be finite and > 0, got {hz}"),
            ));
        }
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(Error::invalid(
                "duration_s",
                format!("must be finite and > 0, got {duration_s}"),
            ));
        }
        Ok(ShaftAngle {
            t: vec![0.0, duration_s],
            theta: vec![0.0, hz * duration_s],
            d: vec![hz, hz],
        })
    }

    /// Segment index k with t_k ≤ t < t_{k+1} (clamped to the valid range).
    fn segment_of_time(&self, t: f64) -> usize {
        let n = self.t.len();
        self.t.partition_point(|&v| v <= t).clamp(1, n - 1) - 1
    }

    fn eval(&self, k: usize, t: f64) -> f64 {
        let h = self.t[k + 1] - self.t[k];
        let s = (t - self.t[k]) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * self.theta[k]
            + (s3 - 2.0 * s2 + s) * h * self.d[k]
            + (-2.0 * s3 + 3.0 * s2) * self.theta[k + 1]
            + (s3 - s2) * h * self.d[k + 1]
    }

    fn eval_slope(&self, k: usize, t: f64) -> f64 {
        let h = self.t[k + 1] - self.t[k];
        let s = (t - self.t[k]) / h;
        let s2 = s * s;
        ((6.0 * s2 - 6.0 * s) * (self.theta[k] - self.theta[k + 1])) / h
            + (3.0 * s2 - 4.0 * s + 1.0) * self.d[k]
            + (3.0 * s2 - 2.0 * s) * self.d[k + 1]
    }

    /// θ(t), revolutions. Outside [`span`](Self::span): linear with the end slope.
    pub fn revolutions_at(&self, t_s: f64) -> f64 {
        let n = self.t.len();
        if t_s < self.t[0] {
            self.theta[0] + (t_s - self.t[0]) * self.d[0]
        } else if t_s > self.t[n - 1] {
            self.theta[n - 1] + (t_s - self.t[n - 1]) * self.d[n - 1]
        } else {
            self.eval(self.segment_of_time(t_s), t_s)
        }
    }

    /// Shaft speed dθ/dt at `t_s`, Hz (rev/s); the end slopes outside the span.
    pub fn hz_at(&self, t_s: f64) -> f64 {
        let n = self.t.len();
        if t_s < self.t[0] {
            self.d[0]
        } else if t_s > self.t[n - 1] {
            self.d[n - 1]
        } else {
            self.eval_slope(self.segment_of_time(t_s), t_s)
        }
    }

    /// The time at which the shaft reaches `revolutions` (inverse of
    /// [`revolutions_at`](Self::revolutions_at); monotone). Outside the span: linear with the
    /// end slope.
    pub fn time_at(&self, revolutions: f64) -> f64 {
        let n = self.t.len();
        if revolutions <= self.theta[0] {
            let s = self.d[0].max(f64::MIN_POSITIVE);
            return self.t[0] + (revolutions - self.theta[0]) / s;
        }
        if revolutions >= self.theta[n - 1] {
            let s = self.d[n - 1].max(f64::MIN_POSITIVE);
            return self.t[n - 1] + (revolutions - self.theta[n - 1]) / s;
        }
        let k = self
            .theta
            .partition_point(|&v| v <= revolutions)
            .clamp(1, n - 1)
            - 1;
        SegmentPoly::new(self, k).solve(revolutions)
    }

    /// The times of the increasing angles `start + j · step`, j = 0 … n−1 (one sequential
    /// walk through the segments, for resampling). Angles must lie inside the span.
    #[cfg(test)]
    pub(crate) fn times_of_uniform(&self, start: f64, step: f64, n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n];
        UniformTimes::new(self, start, step).fill(0, &mut out);
        out
    }

    /// The same angle on a time axis that starts `t0_s` later: θ'(t) = θ(t + t0_s) (for a
    /// segment of a record that begins at `t0_s`). Exact: the knots move, nothing is refitted.
    ///
    /// ```
    /// use gearscope::order::ShaftAngle;
    /// let a = ShaftAngle::from_speed_profile(&[0.0, 1.0, 2.0], &[10.0, 20.0, 30.0]).unwrap();
    /// let b = a.shifted(0.5);
    /// assert!((b.revolutions_at(0.25) - a.revolutions_at(0.75)).abs() < 1e-12);
    /// assert!((b.hz_at(1.0) - a.hz_at(1.5)).abs() < 1e-12);
    /// ```
    pub fn shifted(&self, t0_s: f64) -> ShaftAngle {
        ShaftAngle {
            t: self.t.iter().map(|v| v - t0_s).collect(),
            theta: self.theta.clone(),
            d: self.d.clone(),
        }
    }

    /// The angle of another shaft, `|ratio| · θ` (ratio = that shaft's speed over this one's,
    /// from the kinematics).
    pub fn scaled(&self, ratio: f64) -> ShaftAngle {
        let r = ratio.abs();
        ShaftAngle {
            t: self.t.clone(),
            theta: self.theta.iter().map(|v| v * r).collect(),
            d: self.d.iter().map(|v| v * r).collect(),
        }
    }

    /// Valid time range (first knot, last knot), s.
    pub fn span(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }

    /// Lowest speed on [t0, t1] (Hz): the minimum of the knot slopes and of the segment
    /// mean speeds there, a lower bound for the Hermite speed in practice.
    pub fn min_hz(&self, t0: f64, t1: f64) -> f64 {
        let n = self.t.len();
        let a = self.segment_of_time(t0);
        let b = self.segment_of_time(t1).min(n - 2);
        let mut m = f64::INFINITY;
        for k in a..=b {
            let mean = (self.theta[k + 1] - self.theta[k]) / (self.t[k + 1] - self.t[k]);
            m = m.min(mean).min(self.d[k]).min(self.d[k + 1]);
        }
        m
    }

    /// Highest speed on [t0, t1] (Hz), as [`min_hz`](Self::min_hz).
    pub fn max_hz(&self, t0: f64, t1: f64) -> f64 {
        let n = self.t.len();
        let a = self.segment_of_time(t0);
        let b = self.segment_of_time(t1).min(n - 2);
        let mut m = 0.0f64;
        for k in a..=b {
            let mean = (self.theta[k + 1] - self.theta[k]) / (self.t[k + 1] - self.t[k]);
            m = m.max(mean).max(self.d[k]).max(self.d[k + 1]);
        }
        m
    }
}

/// One segment of a [`ShaftAngle`] as polynomials in τ = t − t_k (s):
///
/// ```text
/// θ(τ) = θ_k + a1 τ + a2 τ² + a3 τ³        (the Hermite cubic, expanded)
///   a1 = d_k,  a2 = (3Δ/h − 2 d_k − d_{k+1})/h,  a3 = (d_k + d_{k+1} − 2Δ/h)/h²,  Δ = θ_{k+1} − θ_k
/// τ(u) ≈ b1 u + b2 u² + b3 u³,  u = θ − θ_k  (Hermite cubic of the inverse: end values 0, h;
///   end slopes 1/d_k, 1/d_{k+1}) — the Newton start
/// ```
#[derive(Debug, Clone, Copy)]
struct SegmentPoly {
    t0: f64,
    h: f64,
    th0: f64,
    th1: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    b1: f64,
    b2: f64,
    b3: f64,
    tol: f64,
}

impl SegmentPoly {
    fn new(sa: &ShaftAngle, k: usize) -> SegmentPoly {
        let (t0, t1) = (sa.t[k], sa.t[k + 1]);
        let (th0, th1) = (sa.theta[k], sa.theta[k + 1]);
        let (d0, d1) = (sa.d[k], sa.d[k + 1]);
        let h = t1 - t0;
        let delta = th1 - th0;
        let m = delta / h;
        let a2 = (3.0 * m - 2.0 * d0 - d1) / h;
        let a3 = (d0 + d1 - 2.0 * m) / (h * h);
        let (b1, b2, b3) =
            if d0 > 0.0 && d1 > 0.0 && delta > 0.0 && d0.is_finite() && d1.is_finite() {
                let (e0, e1) = (1.0 / d0, 1.0 / d1);
                let r = h / delta;
                (
                    e0,
                    (3.0 * r - 2.0 * e0 - e1) / delta,
                    (e0 + e1 - 2.0 * r) / (delta * delta),
                )
            } else if delta > 0.0 {
                (h / delta, 0.0, 0.0)
            } else {
                (0.0, 0.0, 0.0)
            };
        SegmentPoly {
            t0,
            h,
            th0,
            th1,
            a1: d0,
            a2,
            a3,
            b1,
            b2,
            b3,
            tol: 1e-13 * (1.0 + t1.abs()),
        }
    }

    /// Solves θ(t) = `rev` (θ_k ≤ rev ≤ θ_{k+1}): Newton from the inverse-Hermite start,
    /// safeguarded by bisection on [0, h]. Stops when the step is ≤ tol or when the Newton
    /// error estimate |θ''| δ² / (2 θ') of the new iterate is ≤ tol (quadratic convergence).
    #[inline]
    fn solve(&self, rev: f64) -> f64 {
        if self.th1 <= self.th0 {
            return self.t0;
        }
        let h = self.h;
        let u = rev - self.th0;
        let mut tau = (u * (self.b1 + u * (self.b2 + u * self.b3))).clamp(0.0, h);
        let c = self.th0 - rev;
        let tol = self.tol;
        // Fast path (the usual case): one Newton step from the start lands inside the
        // segment and its error estimate is below tol — no data-dependent branches.
        let f = c + tau * (self.a1 + tau * (self.a2 + tau * self.a3));
        let s = self.a1 + tau * (2.0 * self.a2 + 3.0 * self.a3 * tau);
        if s > 0.0 {
            let dd = -f / s;
            let next = tau + dd;
            let curv = 2.0 * self.a2 + 6.0 * self.a3 * tau;
            if (0.0..=h).contains(&next) && curv.abs() * dd * dd <= 2.0 * tol * s {
                return self.t0 + next;
            }
        }
        let (mut lo, mut hi) = (0.0, h);
        for _ in 0..60 {
            let f = c + tau * (self.a1 + tau * (self.a2 + tau * self.a3));
            if f == 0.0 {
                return self.t0 + tau;
            }
            if f < 0.0 {
                lo = tau;
            } else {
                hi = tau;
            }
            let s = self.a1 + tau * (2.0 * self.a2 + 3.0 * self.a3 * tau);
            let mut next = if s > 0.0 { tau - f / s } else { f64::NAN };
            if next > lo && next < hi {
                let dd = next - tau;
                let curv = 2.0 * self.a2 + 6.0 * self.a3 * tau;
                if dd.abs() <= tol || curv.abs() * dd * dd <= 2.0 * tol * s {
                    return self.t0 + next;
                }
            } else {
                next = 0.5 * (lo + hi);
                if hi - lo <= tol {
                    return self.t0 + next;
                }
            }
            tau = next;
        }
        self.t0 + tau
    }
}

/// Sequential walker for [`ShaftAngle::times_of_uniform`]: the times of `start + j · step`
/// for increasing `j`, filled chunk by chunk (so that a resampler need not hold all times).
#[derive(Debug, Clone)]
pub(crate) struct UniformTimes<'a> {
    sa: &'a ShaftAngle,
    start: f64,
    step: f64,
    k: usize,
    seg: SegmentPoly,
}

impl<'a> UniformTimes<'a> {
    pub(crate) fn new(sa: &'a ShaftAngle, start: f64, step: f64) -> UniformTimes<'a> {
        let last = sa.t.len() - 1;
        let k = sa.theta.partition_point(|&v| v <= start).clamp(1, last) - 1;
        UniformTimes {
            sa,
            start,
            step,
            k,
            seg: SegmentPoly::new(sa, k),
        }
    }

    /// `out[i]` = time of angle `start + (j0 + i) · step`; successive calls must not go back
    /// in `j0` (the segment walk only moves forward).
    pub(crate) fn fill(&mut self, j0: usize, out: &mut [f64]) {
        let sa = self.sa;
        let last = sa.t.len() - 1;
        let (first_th, last_th) = (sa.theta[0], sa.theta[last]);
        let rev_of = |i: usize| self.start + (j0 + i) as f64 * self.step;
        let mut i = 0;
        while i < out.len() {
            let rev = rev_of(i);
            if rev < first_th || rev > last_th {
                out[i] = sa.time_at(rev);
                i += 1;
                continue;
            }
            if rev > self.seg.th1 && self.k + 1 < last {
                while self.k + 1 < last && sa.theta[self.k + 1] < rev {
                    self.k += 1;
                }
                self.seg = SegmentPoly::new(sa, self.k);
            }
            // the run of angles inside this segment
            let th_end = self.seg.th1;
            let mut e = i + 1;
            while e < out.len() && rev_of(e) <= th_end {
                e += 1;
            }
            self.seg.solve_run(rev_of(0), self.step, i, &mut out[i..e]);
            i = e;
        }
    }
}

impl SegmentPoly {
    /// [`solve`](Self::solve) for the angles `rev0 + (i0 + i) · step` → `out[i]`: one
    /// branch-free Newton step for all of them (a loop the compiler can pipeline), then
    /// [`solve`](Self::solve) for those whose step was not certified.
    fn solve_run(&self, rev0: f64, step: f64, i0: usize, out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::has_avx2() {
            // SAFETY: the CPU has the features the function is compiled for (checked above).
            return unsafe { self.solve_run_avx2(rev0, step, i0, out) };
        }
        self.solve_run_body(rev0, step, i0, out)
    }

    /// [`solve_run`](Self::solve_run) compiled for AVX2 ([`crate::cpu`]): the same
    /// operations, bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn solve_run_avx2(&self, rev0: f64, step: f64, i0: usize, out: &mut [f64]) {
        self.solve_run_body(rev0, step, i0, out)
    }

    #[inline(always)]
    fn solve_run_body(&self, rev0: f64, step: f64, i0: usize, out: &mut [f64]) {
        if self.th1 <= self.th0 {
            out.fill(self.t0);
            return;
        }
        let h = self.h;
        let two_tol = 2.0 * self.tol;
        for (i, o) in out.iter_mut().enumerate() {
            let rev = rev0 + (i0 + i) as f64 * step;
            let u = rev - self.th0;
            let tau = (u * (self.b1 + u * (self.b2 + u * self.b3))).clamp(0.0, h);
            let f = (self.th0 - rev) + tau * (self.a1 + tau * (self.a2 + tau * self.a3));
            let s = self.a1 + tau * (2.0 * self.a2 + 3.0 * self.a3 * tau);
            let dd = -f / s;
            let next = tau + dd;
            let curv = 2.0 * self.a2 + 6.0 * self.a3 * tau;
            let ok = s > 0.0 && next >= 0.0 && next <= h && curv.abs() * dd * dd <= two_tol * s;
            *o = if ok { self.t0 + next } else { f64::NAN };
        }
        for (i, o) in out.iter_mut().enumerate() {
            if o.is_nan() {
                *o = self.solve(rev0 + (i0 + i) as f64 * step);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run solver gives the same bits whichever compiled version runs (`crate::cpu`),
    /// and the same as solving each angle alone: pulses of a shaft speeding up and slowing
    /// down (15–25 Hz), uniform angles across every segment.
    #[test]
    fn run_solver_versions_agree_bit_for_bit() {
        let mut t = 0.0;
        let pulses: Vec<f64> = (0..200)
            .map(|k| {
                let hz = 20.0 + 5.0 * (k as f64 * 0.07).sin();
                t += 1.0 / hz;
                t
            })
            .collect();
        let sa = ShaftAngle::from_pulses(&pulses, 1.0).unwrap();
        let (start, step, n) = (0.37, 1.0 / 997.0, 150_000);
        let mut walked = vec![0.0; n];
        UniformTimes::new(&sa, start, step).fill(0, &mut walked);
        for (j, w) in walked.iter().enumerate().step_by(37) {
            let alone = sa.time_at(start + j as f64 * step);
            assert_eq!(w.to_bits(), alone.to_bits(), "j {j}");
        }
        for k in [3usize, 50, 120] {
            let seg = SegmentPoly::new(&sa, k);
            let (rev0, i0) = (seg.th0, 0usize);
            let m = ((seg.th1 - seg.th0) / step) as usize;
            let (mut a, mut b) = (vec![0.0; m], vec![0.0; m]);
            seg.solve_run(rev0, step, i0, &mut a);
            seg.solve_run_body(rev0, step, i0, &mut b);
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "segment {k}"
            );
        }
    }

    #[test]
    fn pchip_slopes_match_scipy_closed_form() {
        // scipy.interpolate.PchipInterpolator([0,1,3,4],[0,1,2,4]).derivative()(x) — by hand:
        // h = [1,2,1], m = [1, 0.5, 2]; d1 = (w1+w2)/(w1/m0 + w2/m1), w1 = 2·2+1 = 5, w2 = 2+2 = 4
        // → 9/(5 + 8) = 9/13; d2: w1 = 2+2 = 4, w2 = 1+4 = 5 → 9/(8 + 2.5) = 9/10.5;
        // d0 = ((2·1+2)·1 − 1·0.5)/3 = 3.5/3; d3 = ((2+2)·2 − 1·0.5)/3 = 7.5/3.
        let d = pchip_slopes(&[0.0, 1.0, 3.0, 4.0], &[0.0, 1.0, 2.0, 4.0]);
        let want = [3.5 / 3.0, 9.0 / 13.0, 9.0 / 10.5, 7.5 / 3.0];
        for (a, b) in d.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{d:?}");
        }
    }

    #[test]
    fn speed_profile_integrates_linear_speed_exactly() {
        let t: Vec<f64> = (0..11).map(|k| k as f64 * 0.3).collect();
        let f: Vec<f64> = t.iter().map(|t| 5.0 + 2.0 * t).collect();
        let sa = ShaftAngle::from_speed_profile(&t, &f).unwrap();
        for &x in &[0.1, 0.77, 1.5, 2.99] {
            assert!((sa.revolutions_at(x) - (5.0 * x + x * x)).abs() < 1e-12);
            assert!((sa.hz_at(x) - (5.0 + 2.0 * x)).abs() < 1e-12);
        }
        let ts = sa.times_of_uniform(0.5, 0.01, 1000);
        for (j, &tj) in ts.iter().enumerate() {
            let want = 0.5 + j as f64 * 0.01;
            assert!((sa.revolutions_at(tj) - want).abs() < 1e-11);
        }
    }

    #[test]
    fn bad_inputs_are_named_errors() {
        assert!(ShaftAngle::from_pulses(&[0.0], 1.0).is_err());
        let e = ShaftAngle::from_pulses(&[0.0, 1.0, 1.0], 1.0).unwrap_err();
        assert!(e.to_string().contains("pulse_times_s"), "{e}");
        let e = ShaftAngle::from_pulses(&[0.0, 1.0], 0.0).unwrap_err();
        assert!(e.to_string().contains("pulses_per_rev"), "{e}");
        let e = ShaftAngle::from_speed_profile(&[0.0, 1.0], &[1.0, -1.0]).unwrap_err();
        assert!(e.to_string().contains("hz"), "{e}");
        assert!(ShaftAngle::constant(f64::NAN, 1.0).is_err());
        assert!(ShaftAngle::constant(1.0, 0.0).is_err());
    }
}
