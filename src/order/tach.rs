//! Tach processing: state levels, hysteresis pulse detection, repair of missing and extra
//! pulses, per-revolution confidence, smooth speed profile ([`process_tach`]).

use serde::{Deserialize, Serialize};

use super::angle::ShaftAngle;
use crate::{Error, Result, Signal};

/// Which edge of the tach signal marks a pulse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Polarity {
    /// Low → high transitions.
    Rising,
    /// High → low transitions.
    Falling,
    /// Pulses are taken to be the short state: if the signal is below the mid level more than
    /// half the time the pulses go high (rising edges), else low (falling edges).
    #[default]
    Auto,
}

/// The two levels of a bilevel signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateLevels {
    /// Low state level, signal unit.
    pub low: f64,
    /// High state level, signal unit.
    pub high: f64,
}

/// State levels by the histogram mode method (as MATLAB `statelevels`, default 100 bins).
///
/// ```text
/// histogram of x on [min, max] in `bins` equal bins
/// low  = centre of the fullest bin in the lower half of the bins
/// high = centre of the fullest bin in the upper half
/// ```
///
/// Precision: ±half a bin, (max − min)/(2·bins). Reference: IEEE Std 181-2011 §5.2
/// (histogram mode), MATLAB Signal Processing Toolbox `statelevels`.
///
/// # Errors
/// [`Error::TooShort`] for fewer than 2 samples; [`Error::InvalidParameter`] naming `bins`
/// (< 2) or `x` (constant or not finite).
///
/// # Example
/// ```
/// use gearscope::order::state_levels;
/// let x: Vec<f64> = (0..1000).map(|i| if i % 10 == 0 { 5.0 } else { 0.2 }).collect();
/// let s = state_levels(&x, 100).unwrap();
/// assert!((s.low - 0.2).abs() <= 4.8 / 200.0 + 1e-12);
/// assert!((s.high - 5.0).abs() <= 4.8 / 200.0 + 1e-12);
/// ```
pub fn state_levels(x: &[f64], bins: usize) -> Result<StateLevels> {
    if x.len() < 2 {
        return Err(Error::TooShort {
            analysis: "state levels".into(),
            needed: 2,
            got: x.len(),
        });
    }
    if bins < 2 {
        return Err(Error::invalid("bins", format!("must be ≥ 2, got {bins}")));
    }
    // min, max and finiteness in one branch-free pass over 4 lanes (v · 0 is NaN exactly
    // when v is ±inf or NaN, so `bad` stays 0 only for finite input)
    let mut lo4 = [f64::INFINITY; 4];
    let mut hi4 = [f64::NEG_INFINITY; 4];
    let mut bad4 = [0.0f64; 4];
    let mut chunks = x.chunks_exact(4);
    for c in &mut chunks {
        for l in 0..4 {
            let v = c[l];
            lo4[l] = if v < lo4[l] { v } else { lo4[l] };
            hi4[l] = if v > hi4[l] { v } else { hi4[l] };
            bad4[l] += v * 0.0;
        }
    }
    for &v in chunks.remainder() {
        lo4[0] = if v < lo4[0] { v } else { lo4[0] };
        hi4[0] = if v > hi4[0] { v } else { hi4[0] };
        bad4[0] += v * 0.0;
    }
    if bad4.iter().sum::<f64>() != 0.0 {
        return Err(Error::invalid("x", "tach samples must be finite"));
    }
    let lo = lo4.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = hi4.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        return Err(Error::invalid(
            "x",
            format!("the tach signal is constant ({lo}): no pulses"),
        ));
    }
    let w = (hi - lo) / bins as f64;
    // Runs of equal samples (a tach sits in one state, often at exactly one value) are
    // counted in a register and binned once; other samples are binned one by one.
    let bin = |v: f64| (((v - lo) / w) as usize).min(bins - 1);
    let mut h = vec![0usize; bins];
    let mut run_v = x[0];
    let mut run = 0usize;
    for &v in x {
        if v == run_v {
            run += 1;
        } else {
            h[bin(run_v)] += run;
            run_v = v;
            run = 1;
        }
    }
    h[bin(run_v)] += run;
    let half = bins / 2;
    let argmax = |r: std::ops::Range<usize>| {
        r.max_by(|&a, &b| h[a].cmp(&h[b]).then(b.cmp(&a)))
            .unwrap_or(0)
    };
    let kl = argmax(0..half);
    let kh = argmax(half..bins);
    Ok(StateLevels {
        low: lo + (kl as f64 + 0.5) * w,
        high: lo + (kh as f64 + 0.5) * w,
    })
}

/// Parameters of [`process_tach`].
///
/// | Name | Default | Purpose | Range |
/// |---|---|---|---|
/// | `pulses_per_rev` | 1 | equally spaced pulses per revolution | ≥ 1 |
/// | `polarity` | `Auto` | edge that marks a pulse | [`Polarity`] |
/// | `hysteresis` | 0.2 | width of the hysteresis band as a fraction of `high − low`, centred on the mid level | (0, 0.9] |
/// | `tolerance` | 0.1 | a pulse is accepted within ± `tolerance` × the predicted interval of its predicted time | (0, 0.45] |
/// | `smoothing` | 2 | half-width (revolutions, i.e. `smoothing · pulses_per_rev` intervals) of the local quadratic smoothing of the speed; 0 = none | ≥ 0 |
/// | `levels` | `None` = [`state_levels`] with 100 bins | state levels | low < high |
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TachParams {
    /// Pulses per revolution.
    pub pulses_per_rev: usize,
    /// Edge that marks a pulse.
    pub polarity: Polarity,
    /// Hysteresis band, fraction of the level difference.
    pub hysteresis: f64,
    /// Repair tolerance, fraction of the predicted interval.
    pub tolerance: f64,
    /// Speed smoothing half-width, revolutions.
    pub smoothing: usize,
    /// State levels; `None` estimates them.
    pub levels: Option<StateLevels>,
}

impl Default for TachParams {
    fn default() -> Self {
        TachParams {
            pulses_per_rev: 1,
            polarity: Polarity::Auto,
            hysteresis: 0.2,
            tolerance: 0.1,
            smoothing: 2,
            levels: None,
        }
    }
}

impl TachParams {
    fn validate(&self) -> Result<()> {
        if self.pulses_per_rev == 0 {
            return Err(Error::invalid("pulses_per_rev", "must be ≥ 1"));
        }
        if !(self.hysteresis > 0.0 && self.hysteresis <= 0.9) {
            return Err(Error::invalid(
                "hysteresis",
                format!("must be in (0, 0.9], got {}", self.hysteresis),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 0.45) {
            return Err(Error::invalid(
                "tolerance",
                format!("must be in (0, 0.45], got {}", self.tolerance),
            ));
        }
        if let Some(l) = self.levels {
            if !(l.low.is_finite() && l.high.is_finite() && l.low < l.high) {
                return Err(Error::invalid(
                    "levels",
                    format!("need finite low < high, got {} / {}", l.low, l.high),
                ));
            }
        }
        Ok(())
    }
}

/// Why a revolution was repaired.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RepairReason {
    /// A pulse bounding or inside the revolution was missing and was interpolated.
    MissingPulse,
    /// A spurious pulse inside the revolution was removed.
    ExtraPulse,
    /// Both.
    MissingAndExtraPulse,
    /// No pulse fell within tolerance of its prediction (abrupt speed change or long gap):
    /// the pulse count across the gap was guessed from the interval.
    IrregularInterval,
}

/// One revolution between pulses `index·ppr` and `(index+1)·ppr` of the repaired train.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Revolution {
    /// Revolution number (0 = from the first accepted pulse).
    pub index: usize,
    /// Start time, s.
    pub start_s: f64,
    /// End time, s.
    pub end_s: f64,
    /// Mean speed over the revolution, r/min: 60 / (end − start).
    pub rpm: f64,
    /// True when a pulse of this revolution was inserted or a spurious one removed.
    pub repaired: bool,
    /// Why, when repaired.
    pub reason: Option<RepairReason>,
}

/// A speed profile: speed vs time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    /// Times, s (interval mid-times for a tach).
    pub t_s: Vec<f64>,
    /// Smoothed speed, Hz (rev/s).
    pub hz: Vec<f64>,
    /// Unsmoothed speed, Hz.
    pub raw_hz: Vec<f64>,
}

impl SpeedProfile {
    /// The smoothed speed in r/min.
    pub fn rpm(&self) -> Vec<f64> {
        self.hz.iter().map(|f| 60.0 * f).collect()
    }

    /// The shaft angle θ = ∫ f dt of this profile ([`ShaftAngle::from_speed_profile`]).
    ///
    /// # Errors
    /// As [`ShaftAngle::from_speed_profile`].
    pub fn angle(&self) -> Result<ShaftAngle> {
        ShaftAngle::from_speed_profile(&self.t_s, &self.hz)
    }
}

/// Result of [`process_tach`] / [`repair_pulses`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PulseTrain {
    /// State levels used.
    pub levels: Option<StateLevels>,
    /// Edge used (never `Auto`).
    pub polarity: Polarity,
    /// Detected pulse times, s, before repair.
    pub raw_times_s: Vec<f64>,
    /// Repaired pulse times, s: pulse k is at k / ppr revolutions.
    pub times_s: Vec<f64>,
    /// Indices into `times_s` of the inserted (interpolated) pulses.
    pub inserted: Vec<usize>,
    /// Times of the detected pulses that were rejected as spurious, s.
    pub removed_s: Vec<f64>,
    /// Pulses per revolution.
    pub pulses_per_rev: usize,
    /// Every whole revolution, with its confidence flag.
    pub revolutions: Vec<Revolution>,
    /// Smoothed speed profile.
    pub speed: SpeedProfile,
}

impl PulseTrain {
    /// The shaft angle through the repaired pulses ([`ShaftAngle::from_pulses`]).
    ///
    /// # Errors
    /// As [`ShaftAngle::from_pulses`].
    pub fn angle(&self) -> Result<ShaftAngle> {
        ShaftAngle::from_pulses(&self.times_s, self.pulses_per_rev as f64)
    }

    /// Number of revolutions flagged as repaired.
    pub fn repaired_revolutions(&self) -> usize {
        self.revolutions.iter().filter(|r| r.repaired).count()
    }
}

/// Pulse times (s) of `x` sampled at `fs`, by hysteresis thresholds around the mid level.
///
/// ```text
/// mid = (low + high)/2,  thresholds mid ± hysteresis·(high − low)/2
/// an edge is declared when x leaves the band on the far side; its time is the last
/// crossing of `mid` before that sample, interpolated linearly between the two samples
/// ```
///
/// Returns (rising-edge times, falling-edge times, fraction of samples above mid).
fn detect_edges(x: &[f64], fs: f64, lv: StateLevels, hysteresis: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let span = lv.high - lv.low;
    let mid = lv.low + 0.5 * span;
    let up = mid + 0.5 * hysteresis * span;
    let down = mid - 0.5 * hysteresis * span;
    let mut high = x[0] > mid;
    let (mut rising, mut falling) = (Vec::new(), Vec::new());
    let mut above = 0usize;
    let mut last_event = 0usize;
    const BLOCK: usize = 64;
    let mut b0 = 0;
    while b0 < x.len() {
        let block = &x[b0..(b0 + BLOCK).min(x.len())];
        // Fast path: no sample of the block leaves the band on the far side, so no event —
        // only the count above mid changes (branch-free, vectorisable).
        let mut cnt = 0usize;
        let mut leaves = false;
        for &v in block {
            cnt += (v > mid) as usize;
            leaves |= if high { v < down } else { v > up };
        }
        if !leaves {
            above += cnt;
            b0 += block.len();
            continue;
        }
        for (i, &v) in block.iter().enumerate().map(|(k, v)| (b0 + k, v)) {
            if v > mid {
                above += 1;
            }
            let event = if !high && v > up {
                Some(true)
            } else if high && v < down {
                Some(false)
            } else {
                None
            };
            if let Some(rise) = event {
                // last mid crossing before i
                let mut j = i;
                while j > last_event && ((x[j - 1] > mid) == rise) {
                    j -= 1;
                }
                let t = if j == 0 || (x[j - 1] > mid) == rise {
                    j as f64 / fs
                } else {
                    let (a, b) = (x[j - 1], x[j]);
                    let frac = if b != a { (mid - a) / (b - a) } else { 0.5 };
                    ((j - 1) as f64 + frac.clamp(0.0, 1.0)) / fs
                };
                if rise {
                    rising.push(t);
                } else {
                    falling.push(t);
                }
                high = rise;
                last_event = i;
            }
        }
        b0 += block.len();
    }
    (rising, falling, above as f64 / x.len() as f64)
}

/// Quadratic (or lower) Lagrange extrapolation of t(k) through the last ≤ 3 points.
fn predict(pts: &[(i64, f64)], k: i64) -> f64 {
    let n = pts.len();
    let p = &pts[n.saturating_sub(3)..];
    let x = k as f64;
    let mut s = 0.0;
    for (i, &(ki, ti)) in p.iter().enumerate() {
        let mut l = 1.0;
        for (j, &(kj, _)) in p.iter().enumerate() {
            if i != j {
                l *= (x - kj as f64) / (ki as f64 - kj as f64);
            }
        }
        s += l * ti;
    }
    s
}

struct Walk {
    accepted: Vec<(i64, f64)>,
    removed: Vec<usize>,
    irregular: Vec<i64>,
}

/// Walks forward from three consistent pulses `t[0..3]`, assigning pulse numbers.
fn walk(t: &[f64], tol: f64) -> Walk {
    const MAX_GAP: i64 = 8;
    let mut w = Walk {
        accepted: vec![(0, t[0]), (1, t[1]), (2, t[2])],
        removed: Vec::new(),
        irregular: Vec::new(),
    };
    let mut j = 3;
    while j < t.len() {
        let &(kl, tl) = w.accepted.last().unwrap_or(&(0, t[0]));
        let mut r = predict(&w.accepted, kl + 1) - tl;
        if r.is_nan() || r <= 0.0 {
            let (kp, tp) = w.accepted[w.accepted.len() - 2];
            r = (tl - tp) / (kl - kp) as f64;
        }
        let mut found: Option<(usize, i64)> = None;
        'm: for m in 1..=MAX_GAP {
            let p = predict(&w.accepted, kl + m);
            let win = tol * r;
            let mut best: Option<(usize, f64)> = None;
            for (q, &tq) in t.iter().enumerate().skip(j) {
                if tq > p + win {
                    break;
                }
                if (tq - p).abs() <= win && best.is_none_or(|(_, e)| (tq - p).abs() < e) {
                    best = Some((q, (tq - p).abs()));
                }
            }
            if let Some((q, _)) = best {
                found = Some((q, m));
                break 'm;
            }
        }
        match found {
            Some((q, m)) => {
                w.removed.extend(j..q);
                w.accepted.push((kl + m, t[q]));
                j = q + 1;
            }
            None => {
                // No pulse near any prediction: take the next plausible one.
                let Some(q) = (j..t.len()).find(|&q| t[q] - tl >= (1.0 - tol) * r) else {
                    w.removed.extend(j..t.len());
                    break;
                };
                let m = (((t[q] - tl) / r).round() as i64).max(1);
                w.removed.extend(j..q);
                w.accepted.push((kl + m, t[q]));
                w.irregular.push(kl + m);
                j = q + 1;
            }
        }
    }
    w
}

/// Largest share of a repaired pulse train that may be inserted pulses ([`repair_pulses`]):
/// a tach misses a pulse now and then (a dirty tape, a dropout), not a quarter of them.
/// White noise read as a tach anchored on four noise crossings microseconds apart and
/// "repaired" 6 million pulses into 3 s (88 million r/min) before this bound.
pub const MAX_INSERTED_FRACTION: f64 = 0.25;

/// Repairs a train of pulse times (s) that should be equally spaced in angle: removes
/// spurious pulses, inserts missing ones, flags every affected revolution and computes the
/// speed profile.
///
/// ```text
/// anchor: the first 4 pulses whose 3 intervals agree within `tolerance`
/// walk (forward from the anchor, then backward): predict the time of pulse k+m by
///   quadratic extrapolation of t(k) through the last 3 accepted pulses; accept, for the
///   smallest m = 1, 2, …, 8 with a candidate, the detected pulse closest to the prediction
///   within ± tolerance·(predicted interval); pulses skipped over are spurious (an extra
///   pulse splits one interval into two that sum to ≈ 1×); m > 1 means m − 1 missing
///   pulses (interval ≈ m×)
/// missing pulse times: cubic Lagrange interpolation of t(k) through the 2 nearest accepted
///   pulses on each side
/// speed: f_i = 1 / (ppr · (t_{i+1} − t_i)) at the mid-time (exact mean speed of the
///   interval; equal to the speed at mid-time for a linear ramp), then a local quadratic
///   least-squares fit over ± smoothing · ppr intervals (exact for quadratic speed profiles)
/// ```
///
/// # Errors
/// [`Error::TooShort`] with fewer than 5 pulses; [`Error::Numerical`] when no 4 consecutive
/// pulses have consistent intervals; [`Error::InvalidParameter`] as [`TachParams`], and
/// naming `tach` when more than [`MAX_INSERTED_FRACTION`] of the repaired train would be
/// inserted pulses.
///
/// # Example
/// ```
/// use gearscope::order::{repair_pulses, TachParams};
/// // 10 Hz, one pulse per revolution; pulse 5 missing, a spurious pulse at 0.73 s.
/// let mut t: Vec<f64> = (0..20).filter(|&k| k != 5).map(|k| k as f64 * 0.1).collect();
/// t.push(0.73);
/// t.sort_by(f64::total_cmp);
/// let p = repair_pulses(&t, &TachParams::default()).unwrap();
/// assert_eq!(p.times_s.len(), 20);
/// assert!((p.times_s[5] - 0.5).abs() < 1e-12);
/// assert_eq!(p.removed_s, vec![0.73]);
/// let flagged: Vec<usize> = p.revolutions.iter().filter(|r| r.repaired).map(|r| r.index).collect();
/// assert_eq!(flagged, vec![4, 5, 7]);
/// assert!(p.speed.hz.iter().all(|f| (f - 10.0).abs() < 1e-9));
/// ```
pub fn repair_pulses(raw_times_s: &[f64], params: &TachParams) -> Result<PulseTrain> {
    params.validate()?;
    let t = raw_times_s;
    if t.len() < 5 {
        return Err(Error::TooShort {
            analysis: "tach pulse repair (pulses)".into(),
            needed: 5,
            got: t.len(),
        });
    }
    if let Some(i) = t.windows(2).position(|w| w[1].is_nan() || w[1] <= w[0]) {
        return Err(Error::invalid(
            "pulse times",
            format!("must be finite and increasing (at pulse {})", i + 1),
        ));
    }
    let tol = params.tolerance;
    let consistent = |a: f64, b: f64| (b / a - 1.0).abs() < tol;
    let Some(s) = (0..t.len() - 3).find(|&i| {
        let d: Vec<f64> = (0..3).map(|k| t[i + k + 1] - t[i + k]).collect();
        consistent(d[0], d[1]) && consistent(d[1], d[2])
    }) else {
        return Err(Error::Numerical {
            what: "tach pulse repair".into(),
            reason: "no 4 consecutive pulses with consistent intervals".into(),
        });
    };
    let fwd = walk(&t[s..], tol);
    // backward: mirror time, start from pulses s+2, s+1, s
    let back_t: Vec<f64> = t[..s + 3].iter().rev().map(|v| -v).collect();
    let bwd = walk(&back_t, tol);
    let mut pts: Vec<(i64, f64)> = Vec::new();
    let mut removed: Vec<usize> = fwd.removed.iter().map(|q| q + s).collect();
    let mut irregular: Vec<i64> = fwd.irregular.clone();
    for &(k, v) in bwd.accepted.iter().skip(3).rev() {
        pts.push((2 - k, -v));
    }
    pts.extend(fwd.accepted.iter().copied());
    removed.extend(bwd.removed.iter().map(|q| s + 2 - q));
    irregular.extend(bwd.irregular.iter().map(|k| 2 - k));
    removed.sort_unstable();
    removed.dedup();
    let k0 = pts[0].0;
    let kmax = pts[pts.len() - 1].0 - k0;
    let mut times = vec![f64::NAN; kmax as usize + 1];
    for &(k, v) in &pts {
        times[(k - k0) as usize] = v;
    }
    let known: Vec<usize> = (0..times.len()).filter(|&k| !times[k].is_nan()).collect();
    // Refused before the missing pulses are interpolated.
    let missing = times.len() - known.len();
    if missing as f64 > MAX_INSERTED_FRACTION * times.len() as f64 {
        return Err(Error::invalid(
            "tach",
            format!(
                "not the pulse train of a shaft: {} of its {} pulses would have to be \
                 inserted (more than {:.0} %), {} detected ones removed; is this channel \
                 the tach, and its pulses per revolution right?",
                missing,
                times.len(),
                100.0 * MAX_INSERTED_FRACTION,
                removed.len()
            ),
        ));
    }
    let mut inserted = Vec::new();
    for k in 0..times.len() {
        if times[k].is_nan() {
            let pos = known.partition_point(|&q| q < k);
            let lo = pos.saturating_sub(2);
            let hi = (pos + 2).min(known.len());
            let sel: Vec<(i64, f64)> = known[lo..hi]
                .iter()
                .map(|&q| (q as i64, times[q]))
                .collect();
            times[k] = lagrange(&sel, k as f64);
            inserted.push(k);
        }
    }
    let mut irregular: Vec<usize> = irregular.iter().map(|k| (k - k0) as usize).collect();
    irregular.sort_unstable();
    // `inserted` is ascending (filled in k order), `removed_s` too (`removed` is sorted and
    // the raw times increase): each revolution's membership tests are binary searches, so a
    // tach channel of noise (thousands of repairs over thousands of turns) is not quadratic
    // (measured before: `speed --tach-channel` on 3 s of white noise ran for minutes).
    let removed_s: Vec<f64> = removed.iter().map(|&q| t[q]).collect();
    let ppr = params.pulses_per_rev;
    let n_rev = (times.len() - 1) / ppr;
    let revolutions = (0..n_rev)
        .map(|r| {
            let (a, b) = (r * ppr, (r + 1) * ppr);
            let (ts, te) = (times[a], times[b]);
            let miss = inserted
                .get(inserted.partition_point(|&k| k < a))
                .is_some_and(|&k| k <= b);
            let extra = removed_s
                .get(removed_s.partition_point(|&v| v <= ts))
                .is_some_and(|&v| v < te);
            let irr = irregular
                .get(irregular.partition_point(|&k| k <= a))
                .is_some_and(|&k| k <= b);
            let reason = match (miss, extra, irr) {
                (_, _, true) => Some(RepairReason::IrregularInterval),
                (true, true, _) => Some(RepairReason::MissingAndExtraPulse),
                (true, false, _) => Some(RepairReason::MissingPulse),
                (false, true, _) => Some(RepairReason::ExtraPulse),
                _ => None,
            };
            Revolution {
                index: r,
                start_s: ts,
                end_s: te,
                rpm: 60.0 / (te - ts),
                repaired: reason.is_some(),
                reason,
            }
        })
        .collect();
    let speed = speed_from_pulses(&times, ppr, params.smoothing * ppr);
    Ok(PulseTrain {
        levels: None,
        polarity: params.polarity,
        raw_times_s: t.to_vec(),
        times_s: times,
        inserted,
        removed_s,
        pulses_per_rev: ppr,
        revolutions,
        speed,
    })
}

fn lagrange(p: &[(i64, f64)], x: f64) -> f64 {
    let mut s = 0.0;
    for (i, &(ki, ti)) in p.iter().enumerate() {
        let mut l = 1.0;
        for (j, &(kj, _)) in p.iter().enumerate() {
            if i != j {
                l *= (x - kj as f64) / (ki as f64 - kj as f64);
            }
        }
        s += l * ti;
    }
    s
}

/// Speed from the intervals of a repaired pulse train, smoothed by a local quadratic fit.
fn speed_from_pulses(times: &[f64], ppr: usize, half: usize) -> SpeedProfile {
    let n = times.len() - 1;
    let t_s: Vec<f64> = (0..n).map(|i| 0.5 * (times[i] + times[i + 1])).collect();
    let raw: Vec<f64> = (0..n)
        .map(|i| 1.0 / (ppr as f64 * (times[i + 1] - times[i])))
        .collect();
    let hz = local_quadratic(&t_s, &raw, half);
    SpeedProfile {
        t_s,
        hz,
        raw_hz: raw,
    }
}

/// Local quadratic least-squares smoothing over windows of 2·half + 1 points (shifted
/// inside at the ends), evaluated at each point.
pub(crate) fn local_quadratic(t: &[f64], y: &[f64], half: usize) -> Vec<f64> {
    let n = t.len();
    let width = (2 * half + 1).min(n);
    if half == 0 || width < 4 {
        return y.to_vec();
    }
    (0..n)
        .map(|i| {
            let a = i.saturating_sub(half).min(n - width);
            let (mut s, mut b) = ([0.0f64; 5], [0.0f64; 3]);
            let scale = (t[a + width - 1] - t[a]).max(f64::MIN_POSITIVE);
            for q in a..a + width {
                let x = (t[q] - t[i]) / scale;
                let mut p = 1.0;
                for sk in s.iter_mut() {
                    *sk += p;
                    p *= x;
                }
                b[0] += y[q];
                b[1] += y[q] * x;
                b[2] += y[q] * x * x;
            }
            // Solve [[s0 s1 s2][s1 s2 s3][s2 s3 s4]] c = b for c0 (Cramer).
            let m = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
            let det = det3(&m);
            if det.abs() < 1e-300 {
                return y[i];
            }
            let m0 = [[b[0], s[1], s[2]], [b[1], s[2], s[3]], [b[2], s[3], s[4]]];
            det3(&m0) / det
        })
        .collect()
}

fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Detects, repairs and converts the pulses of a tach channel into a speed profile.
///
/// Steps: state levels ([`state_levels`], 100 bins, unless given), hysteresis detection
/// (band `mid ± hysteresis·(high − low)/2`; the pulse time is the linearly interpolated
/// crossing of the mid level just before the signal leaves the band), polarity (given, or
/// `Auto`: the short state is the pulse), then [`repair_pulses`]. Times are seconds from
/// the first sample.
///
/// # Errors
/// As [`state_levels`] and [`repair_pulses`]; [`Error::TooShort`] for fewer than 5 pulses;
/// [`Error::InvalidParameter`] naming `tach` when the mean speed lies outside
/// [`super::SHAFT_RPM_RANGE`] (a wrong `fs` or pulses per revolution, or not a tach).
///
/// # Example
/// ```
/// use gearscope::order::{process_tach, TachParams, Polarity};
/// use gearscope::{Signal, Unit};
/// let fs = 10_000.0;
/// // 20 Hz, 1 ms negative-going pulses on a 5 V line
/// let x: Vec<f64> = (0..20_000)
///     .map(|i| if (i as f64 / fs * 20.0).fract() < 0.02 { 0.0 } else { 5.0 })
///     .collect();
/// let p = process_tach(&Signal::new(x, fs, Unit::Volt).unwrap(), &TachParams::default()).unwrap();
/// assert_eq!(p.polarity, Polarity::Falling);
/// assert!(p.speed.rpm().iter().all(|r| (r - 1200.0).abs() < 1e-6));
/// ```
pub fn process_tach(tach: &Signal, params: &TachParams) -> Result<PulseTrain> {
    params.validate()?;
    tach.require_len(2, "tach processing")?;
    let levels = match params.levels {
        Some(l) => l,
        None => state_levels(tach.samples(), 100)?,
    };
    let (rising, falling, frac_above) =
        detect_edges(tach.samples(), tach.fs(), levels, params.hysteresis);
    let polarity = match params.polarity {
        Polarity::Auto if frac_above < 0.5 => Polarity::Rising,
        Polarity::Auto => Polarity::Falling,
        p => p,
    };
    let edges = if polarity == Polarity::Rising {
        rising
    } else {
        falling
    };
    let mut train = repair_pulses(&edges, params)?;
    require_shaft_speed(&train.times_s, params.pulses_per_rev, tach.fs())?;
    train.levels = Some(levels);
    train.polarity = polarity;
    Ok(train)
}

/// Refuses repaired pulse times `t` (s) whose mean speed, at `ppr` pulses per revolution,
/// lies outside [`super::SHAFT_RPM_RANGE`]; `fs` (Hz) is only quoted in the message.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `tach`.
fn require_shaft_speed(t: &[f64], ppr: usize, fs: f64) -> Result<()> {
    let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
        return Ok(());
    };
    let revs = (t.len() - 1) as f64 / ppr as f64;
    let rpm = 60.0 * revs / (last - first);
    if super::is_shaft_rpm(rpm) {
        return Ok(());
    }
    let (lo, hi) = super::SHAFT_RPM_RANGE;
    let d = crate::text::decimal;
    Err(Error::invalid(
        "tach",
        format!(
            "its {} pulses ({ppr} per revolution) over {} s at fs = {} Hz give a mean speed \
             of {} r/min, outside {lo}…{hi} r/min: the sample rate, the pulses per \
             revolution or the channel is wrong",
            t.len(),
            d(last - first),
            d(fs),
            d(rpm),
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Unit;

    #[test]
    fn edge_time_is_the_interpolated_mid_crossing() {
        // ramp edge 0 → 1 over samples 10..14: x = 0, 0.25, 0.5, 0.75, 1 → mid 0.5 at sample 12
        let mut x = vec![0.0; 10];
        x.extend([0.25, 0.45, 0.65, 0.85]);
        x.extend(vec![1.0; 20]);
        x.extend([0.6, 0.2]);
        x.extend(vec![0.0; 10]);
        let lv = StateLevels {
            low: 0.0,
            high: 1.0,
        };
        let (r, f, _) = detect_edges(&x, 1.0, lv, 0.2);
        // crossing of 0.5 between 0.45 (sample 11) and 0.65 (12): 11 + 0.05/0.2 = 11.25
        assert_eq!(r.len(), 1);
        assert!((r[0] - 11.25).abs() < 1e-12, "{r:?}");
        // falling: 1.0 (33) → 0.6 (34) → 0.2 (35): crossing at 34 + 0.1/0.4 = 34.25
        assert_eq!(f.len(), 1);
        assert!((f[0] - 34.25).abs() < 1e-12, "{f:?}");
    }

    /// A 1200 r/min tach (20 Hz pulses at 10 kHz) read at a sample rate 10⁷ times too low
    /// is 1.2·10⁻⁴ r/min, 10⁴ times too high 1.2·10⁷ r/min: both outside 10⁻³…10⁶ r/min and
    /// refused naming the tach; read right it is accepted.
    #[test]
    fn a_tach_read_at_an_absurd_sample_rate_is_refused() {
        let fs = 10_000.0;
        let x: Vec<f64> = (0..20_000)
            .map(|i| {
                if (i as f64 / fs * 20.0).fract() < 0.02 {
                    0.0
                } else {
                    5.0
                }
            })
            .collect();
        let read = |fs: f64| {
            process_tach(
                &Signal::new(x.clone(), fs, Unit::Volt).unwrap(),
                &TachParams::default(),
            )
        };
        assert!(read(fs).is_ok());
        for (wrong, rpm) in [(1e-3, "0.00012"), (1e8, "12000000")] {
            let e = read(wrong).unwrap_err().to_string();
            assert!(e.starts_with("invalid tach:") && e.contains(rpm), "{e}");
        }
    }

    #[test]
    fn local_quadratic_is_exact_for_quadratics() {
        let t: Vec<f64> = (0..30).map(|i| (i as f64).powf(1.1)).collect();
        let y: Vec<f64> = t.iter().map(|t| 1.0 + 0.5 * t - 0.02 * t * t).collect();
        let s = local_quadratic(&t, &y, 3);
        for (a, b) in s.iter().zip(&y) {
            assert!((a - b).abs() < 1e-9);
        }
    }
}
