//! Reference statistics of healthy features — from baseline recordings of the same machine, or
//! from the simulator calibration — and the p-value of a new value against them.
//!
//! Each feature is compared on a transformed scale where healthy values are roughly normal:
//! natural log for positive moment and amplitude-ratio features, the probit z = −Φ⁻¹(p) for
//! p-value features (standard normal when the feature's own noise model holds). With n reference values of mean μ and standard deviation s, a new healthy value
//! x is a draw from the same population, so
//!
//! ```text
//! t = (x − μ) / (s_eff · √(1 + 1/n)),   s_eff = max(s, s_min),   p = P(T_{n−1} > t)
//! ```
//!
//! (the one-sided prediction-interval test; e.g. Hahn & Meeker, *Statistical Intervals*, 1991,
//! §4.6). `s_min` = 0.05 on the transformed scale (5 % in a log feature) keeps a handful of
//! nearly identical baseline segments from declaring every small change significant; the
//! p-value features use s_min = [`MIN_SD_PROBIT`] = 1 and μ_eff = max(μ, [`MIN_MEAN_PROBIT`])
//! = max(μ, 0), their null's spread and median, so a reference never makes a line test more
//! significant than its own noise model ([`Stat::floored_for`]). For n < 2 no p-value is
//! possible and 1 is returned.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

use super::features::Features;

/// Minimum standard deviation on the transformed scale.
pub const MIN_SD: f64 = 0.05;

/// Minimum standard deviation of the p-value features on their probit scale (`sideband`,
/// `fault_lines`): 1, the standard deviation of z = −Φ⁻¹(p) when p is uniform, i.e. under the
/// feature's own noise model. A family below the noise gives p ≈ 1 in every baseline segment
/// (z clamped at −3.09, spread 0), yet its next record still draws a uniform p: without
/// this floor a healthy record's p = 0.03 would stand 90 floored sds above such a baseline.
pub const MIN_SD_PROBIT: f64 = 1.0;

/// Least mean of the p-value features on their probit scale: 0, the median of z = −Φ⁻¹(p)
/// under the feature's own noise model (p = ½). The line combinations are conservative, so
/// a healthy record gives p = 1 far more often than a uniform p would (z clamped at −3.09):
/// a reference at that mean would make a healthy record's p = 0.02 (z = 2.05) five floored
/// sds out, a finding at 10⁻⁵ (measured: a healthy dds record at 37.7 dB, planet fault lines
/// p 0.04 by the noise model, judged cracked at 1.2e-4). With the mean at least 0 and the sd
/// at least 1, a record's p against the reference is never below its own noise-model p for
/// z ≥ 0: a healthy reference can only weaken the evidence of a line test, not strengthen it.
pub const MIN_MEAN_PROBIT: f64 = 0.0;

/// Whether feature `name` is a p-value on its probit scale.
fn is_probit(name: &str) -> bool {
    matches!(name, "sideband" | "fault_lines" | "regular_sideband")
}

/// The minimum standard deviation of feature `name` on its transformed scale: [`MIN_SD_PROBIT`]
/// for the probit-scaled p-value features, else [`MIN_SD`].
pub fn min_sd(name: &str) -> f64 {
    if is_probit(name) {
        MIN_SD_PROBIT
    } else {
        MIN_SD
    }
}

/// Healthy statistics of one feature on its transformed scale.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Stat {
    /// Reference values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n − 1 denominator).
    pub sd: f64,
    /// The feature's linear dependence on the record's SNR, when the reference records span
    /// a range of SNR (the simulator calibration; [`Stat::of_trend`], [`Stat::at`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trend: Option<SnrTrend>,
}

/// Least-squares line of a healthy feature against the estimated SNR of its records
/// (ordinary least squares: slope b = Σ(sᵢ − s̄)(yᵢ − ȳ) / S_ss, residual sd with n − 2
/// degrees of freedom). Measured on the calibration's 60 records: the sun's and planets'
/// synchronous excess falls with SNR at r = −0.93 (its spread about the line is 0.36 of its
/// spread overall), their energy ratio at r = −0.79, their FM4 rises at r = +0.76 (noise
/// makes a TSA difference signal Gaussian, the healthy mesh's own residue is not): most of
/// the calibration's healthy spread of those features is the SNR's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SnrTrend {
    /// Slope, transformed units per dB.
    pub slope: f64,
    /// Mean SNR of the records, dB.
    pub snr_mean: f64,
    /// Σ (sᵢ − s̄)², dB².
    pub snr_sxx: f64,
    /// Lowest and highest SNR of the records, dB: the line is not extrapolated beyond them.
    pub snr_range: (f64, f64),
    /// Standard deviation about the line (n − 2 denominator).
    pub residual_sd: f64,
}

/// Fewest records for an SNR trend (below it, [`Stat::of_trend`] is [`Stat::of`]).
pub const MIN_TREND_RECORDS: usize = 10;

impl Stat {
    /// [`Stat::of`] with the values' line against `snr_db` (each value's record SNR, dB),
    /// when every finite value has a finite SNR, there are at least [`MIN_TREND_RECORDS`]
    /// of them, and their SNRs differ.
    ///
    /// ```
    /// use gearscope::diagnose::Stat;
    /// // y = 1 + 0.1·s ± 0.5 exactly: slope 0.1, residual sd √(Σ0.25·12/10) = 0.548.
    /// let snr: Vec<f64> = (0..12).map(|i| i as f64 * 3.0).collect();
    /// let y: Vec<f64> = snr.iter().enumerate()
    ///     .map(|(i, s)| 1.0 + 0.1 * s + if i % 2 == 0 { 0.5 } else { -0.5 }).collect();
    /// let t = Stat::of_trend(&y, &snr).trend.unwrap();
    /// assert!((t.slope - 0.1).abs() < 0.02, "{t:?}");
    /// assert!((t.residual_sd - 0.548).abs() < 0.01, "{t:?}");
    /// ```
    pub fn of_trend(values: &[f64], snr_db: &[f64]) -> Stat {
        let mut st = Stat::of(values);
        let pairs: Vec<(f64, f64)> = values
            .iter()
            .zip(snr_db)
            .filter(|(y, s)| y.is_finite() && s.is_finite())
            .map(|(&y, &s)| (s, y))
            .collect();
        let n = pairs.len();
        // Every value needs its SNR: the line then passes through (s̄, the values' mean).
        if n < MIN_TREND_RECORDS || n != st.n {
            return st;
        }
        let sm = pairs.iter().map(|p| p.0).sum::<f64>() / n as f64;
        let ym = pairs.iter().map(|p| p.1).sum::<f64>() / n as f64;
        let sxx: f64 = pairs.iter().map(|p| (p.0 - sm).powi(2)).sum();
        if sxx <= 0.0 {
            return st;
        }
        let slope = pairs.iter().map(|p| (p.0 - sm) * (p.1 - ym)).sum::<f64>() / sxx;
        let rss: f64 = pairs
            .iter()
            .map(|p| (p.1 - ym - slope * (p.0 - sm)).powi(2))
            .sum();
        let lo = pairs.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let hi = pairs.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        st.trend = Some(SnrTrend {
            slope,
            snr_mean: sm,
            snr_sxx: sxx,
            snr_range: (lo, hi),
            residual_sd: (rss / (n - 2) as f64).sqrt(),
        });
        st
    }

    /// The statistic for a record at `snr_db` (dB): with a trend, the line's mean at the
    /// SNR (clamped to the records' range) and the regression prediction spread,
    /// s·√(1 + 1/n + (s₀ − s̄)²/S_ss), with n − 2 degrees of freedom (Hahn & Meeker 1991,
    /// §4.6, for a prediction at s₀); without a trend or a finite SNR, this statistic as it is
    /// (without its trend).
    ///
    /// ```
    /// use gearscope::diagnose::{SnrTrend, Stat};
    /// let trend = SnrTrend { slope: 0.1, snr_mean: 20.0, snr_sxx: 4000.0,
    ///     snr_range: (0.0, 40.0), residual_sd: 0.5 };
    /// let s = Stat { n: 40, mean: 3.0, sd: 1.2, trend: Some(trend) };
    /// let at = s.at(30.0);
    /// assert!((at.mean - 4.0).abs() < 1e-12);
    /// // s·√(1 + 1/40 + 100/4000) / √(1 + 1/39): the t of module docs, n − 1 = 39.
    /// let want = 0.5 * ((1.0f64 + 1.0 / 40.0 + 0.025) / (1.0 + 1.0 / 39.0)).sqrt();
    /// assert!((at.sd - want).abs() < 1e-12 && at.n == 39);
    /// assert_eq!(s.at(90.0).mean, 5.0); // clamped at 40 dB
    /// assert_eq!(s.at(f64::NAN), Stat { trend: None, ..s });
    /// ```
    pub fn at(&self, snr_db: f64) -> Stat {
        match self.trend {
            Some(t) if snr_db.is_finite() && self.n > 2 => {
                let s0 = snr_db.clamp(t.snr_range.0, t.snr_range.1);
                let n = self.n as f64;
                let lever = (s0 - t.snr_mean).powi(2) / t.snr_sxx;
                // `t` scales sd by √(1 + 1/n'), n' = n − 1: so sd' carries the rest.
                let sd = t.residual_sd * ((1.0 + 1.0 / n + lever) / (1.0 + 1.0 / (n - 1.0))).sqrt();
                Stat {
                    n: self.n - 1,
                    mean: self.mean + t.slope * (s0 - t.snr_mean),
                    sd,
                    trend: None,
                }
            }
            _ => Stat {
                trend: None,
                ..*self
            },
        }
    }

    /// Mean and standard deviation of `values` (non-finite values skipped).
    pub fn of(values: &[f64]) -> Stat {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Stat {
                n: 0,
                mean: f64::NAN,
                sd: f64::NAN,
                trend: None,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Stat {
            n,
            mean,
            sd,
            trend: None,
        }
    }

    /// Standardised distance t of `x` (transformed) from the reference (see module docs).
    pub fn t(&self, x: f64) -> f64 {
        if self.n == 0 || !x.is_finite() {
            return 0.0;
        }
        let s = self.sd.max(MIN_SD) * (1.0 + 1.0 / self.n as f64).sqrt();
        (x - self.mean) / s
    }

    /// This statistic with its standard deviation raised to at least `min` (see [`min_sd`]).
    pub fn floored(&self, min: f64) -> Stat {
        Stat {
            sd: self.sd.max(min),
            ..*self
        }
    }

    /// This statistic with the floors of feature `name`: the standard deviation at least
    /// [`min_sd`], and for the p-value features on their probit scale the mean at least
    /// [`MIN_MEAN_PROBIT`].
    ///
    /// ```
    /// use gearscope::diagnose::Stat;
    /// let s = Stat { n: 60, mean: -3.09, sd: 0.2, trend: None };
    /// assert_eq!(s.floored_for("fault_lines"), Stat { n: 60, mean: 0.0, sd: 1.0, trend: None });
    /// assert_eq!(s.floored_for("fm4"), s);
    /// ```
    pub fn floored_for(&self, name: &str) -> Stat {
        let s = self.floored(min_sd(name));
        if is_probit(name) {
            Stat {
                mean: s.mean.max(MIN_MEAN_PROBIT),
                ..s
            }
        } else {
            s
        }
    }

    /// One-sided upper-tail p-value of `x` (transformed); 1 when n < 2.
    pub fn p_upper(&self, x: f64) -> f64 {
        if self.n < 2 || !x.is_finite() {
            return 1.0;
        }
        let t = self.t(x);
        match StudentsT::new(0.0, 1.0, (self.n - 1) as f64) {
            Ok(d) => d.sf(t).clamp(1e-300, 1.0),
            Err(_) => 1.0,
        }
    }
}

/// The features compared against the reference, with their transform.
///
/// | name | from | transform | points to |
/// |---|---|---|---|
/// | `fm4` | member TSA difference signal | ln | local fault (impulsiveness) |
/// | `na4` | member TSA residual kurtosis | ln | local fault |
/// | `m6a` | member TSA difference signal | ln | local fault |
/// | `sideband` | fault-rate sidebands l·fm ± n·f_fault; a fixed ring's comb m·N·fc ranked against the other multiples of fc ([`super::RING_WINDOW_REACH`]) | probit −Φ⁻¹(p) | local fault |
/// | `fault_lines` | fault lattice a·P + b·fc over the band ([`super::fault_lattice`]); a fixed ring's comb m·N·fc between the mesh harmonics, line by line | probit −Φ⁻¹(p) | local fault |
/// | `energy_ratio` | member TSA RMS(difference)/RMS(regular meshing) | ln | wear (profile change) |
/// | `fm0` | member TSA peak-to-peak / Σ mesh-harmonic amplitudes | ln | wear (profile change) |
/// | `sync_excess` | member TSA difference-signal power / noise power left by averaging | ln | wear (profile change) |
/// | `harmonic_ratio` | stage (A₂ + A₃)/A₁ | ln | wear (profile change) |
/// | `floor_ratio` | stage floor about fm / A₁ | ln | wear (broadened sidebands, raised floor) |
/// | `subharmonic` | stage fm/2, fm/3 line / floor | ln | wear (backlash growth, DIGEST §2) |
/// | `floor_colour` | stage off-lattice floor: sd of log₁₀ group medians ([`super::NonSync::colour`]) | ln | wear (contact loss: impacts excite the structure broadband) |
///
/// Why `floor_colour` points to wear: a worn profile deeper than the mesh deflection loses
/// contact and impacts; the impacts are not periodic in any shaft angle, and they excite the
/// structure's resonances, so the floor between the healthy lines takes their shape, while
/// sensor noise leaves it flat (0.039 decades of scatter). Measured on the calibration and
/// validation draws (seeds 2026 and 1, 779 cases): healthy median 0.031–0.044 per geometry
/// family (the helicopter, run parametrically unstable at some loads, up to 0.73); worn
/// median 0.14 (xiao2020), 0.24 (random sets), 0.44 (helicopter), 0.024 (dds: its planetary
/// stage is the slow output stage, its wear barely reaches the housing).
///
/// Why `energy_ratio`, `fm0` and `sync_excess` point to wear: all three grow with
/// synchronous content outside the regular meshing components, which is what a changed
/// profile on every tooth makes (Swansson 1980: the energy ratio as the heavy-uniform-wear
/// indicator; Stewart 1977: FM0 for major changes of the meshing pattern). A local fault adds
/// such content too, but concentrated in angle, so it also raises the impulsiveness features,
/// and when both groups are significant the more significant names the fault
/// ([`super::decide`]). Measured on 300 simulated cases at 40 dB (seed 21): AUC worn sun vs
/// healthy 0.78 (ER), 0.76 (FM0), 0.69 (sync excess);
/// cracked sun vs healthy 0.56, 0.49, 0.52 — they separate wear, not cracks.
pub const MEMBER_FEATURES: [&str; 8] = [
    "fm4",
    "na4",
    "m6a",
    "sideband",
    "fault_lines",
    "energy_ratio",
    "fm0",
    "sync_excess",
];

/// Member features behind findings beyond the labels, not the label itself:
/// `regular_sideband`, the first- and second-order sidebands of the member's rate
/// ([`super::MemberFeatures::regular_sideband_log10_p`]; a misalignment or eccentricity
/// finding in [`super::decide`]). Their statistics are kept like any member feature's.
pub const MEMBER_FINDING_FEATURES: [&str; 1] = ["regular_sideband"];

/// The member features that point to wear (the rest of [`MEMBER_FEATURES`] point to a local
/// fault).
pub const MEMBER_WEAR_FEATURES: [&str; 3] = ["energy_ratio", "fm0", "sync_excess"];

/// What member feature `name` points to: `"wear"` or `"local fault"`.
pub fn member_points_to(name: &str) -> &'static str {
    if MEMBER_WEAR_FEATURES.contains(&name) {
        "wear"
    } else {
        "local fault"
    }
}

/// Stage features (see [`MEMBER_FEATURES`]).
pub const STAGE_FEATURES: [&str; 4] = [
    "harmonic_ratio",
    "floor_ratio",
    "subharmonic",
    "floor_colour",
];

/// Stage features that carry their own null distribution: `nonsync`, the non-synchronous
/// excess ([`super::nonsync_excess`]; transformed as ln(1 − log₁₀ p)). A machine baseline holds their
/// statistics like any other; the pooled simulator calibration does not (the noise model is
/// their reference), so without a baseline [`super::decide`] uses their own p-value.
pub const SELF_REFERENCED: [&str; 1] = ["nonsync"];

/// Transformed value of member feature `name`.
pub fn member_value(f: &super::MemberFeatures, name: &str) -> f64 {
    let ln = |x: f64| if x > 0.0 { x.ln() } else { f64::NAN };
    match name {
        "fm4" => ln(f.fm4),
        "na4" => ln(f.na4),
        "m6a" => ln(f.m6a),
        "sync_excess" => ln(f.sync_excess),
        "energy_ratio" => ln(f.energy_ratio),
        "fm0" => ln(f.fm0),
        "sideband" => probit_of_log10_p(f.sideband_log10_p),
        "fault_lines" => probit_of_log10_p(f.fault_lines_log10_p),
        "regular_sideband" => probit_of_log10_p(f.regular_sideband_log10_p),
        _ => f64::NAN,
    }
}

/// z = −Φ⁻¹(p) for p = 10^`log10_p`: a p-value feature on the scale where its null
/// distribution (p uniform) is standard normal, so the prediction test of the module docs
/// applies (−log₁₀ p itself has an exponential, not normal, null tail).
pub fn probit_of_log10_p(log10_p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    let p = 10f64.powf(log10_p.min(0.0)).clamp(1e-300, 0.999);
    Normal::new(0.0, 1.0).map_or(f64::NAN, |n| -n.inverse_cdf(p))
}

/// Inverse of [`probit_of_log10_p`]: −log₁₀ Φ(−z).
pub fn neg_log10_p_of_probit(z: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::new(0.0, 1.0).map_or(f64::NAN, |n| -n.cdf(-z).max(1e-300).log10())
}

/// Transformed value of stage feature `name`.
pub fn stage_value(f: &super::StageFeatures, name: &str) -> f64 {
    let ln = |x: f64| if x > 0.0 { x.ln() } else { f64::NAN };
    match name {
        "harmonic_ratio" => ln(f.harmonic_ratio),
        "floor_ratio" => ln(f.floor_ratio),
        "subharmonic" => ln(f.subharmonic_ratio),
        "floor_colour" => ln(f.floor_colour),
        // ln(1 + −log₁₀ p): on a real machine every record is far in the tail (its other
        // shafts), so the probit would saturate; the log keeps the ordering.
        "nonsync" => (1.0 - f.nonsync_log10_p.min(0.0)).ln(),
        _ => f64::NAN,
    }
}

/// Healthy reference: per feature (and, for a baseline, per member or stage) statistics.
///
/// `key` is `"<member>/<feature>"` or `"stage<k>/<feature>"` for a machine baseline, and
/// `"<role>/<feature>"` (and `"*/<feature>"` as a fallback) for the geometry-independent
/// simulator calibration ([`role`]); lookups try the specific key first, then the role's, then
/// the generic one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Reference {
    /// Where the statistics come from (`baseline: files…` or `calibration vN`).
    pub source: String,
    /// Statistics by key.
    pub stats: Vec<(String, Stat)>,
    /// Features not judged at all (set by [`Reference::without`]); a
    /// [`SELF_REFERENCED`] feature listed here is not judged on its own p-value either.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unjudged: Vec<String>,
    /// Sample rate of the records behind a machine baseline, Hz (`None` for the simulator
    /// calibration): every feature depends on the analysed band, so a record is judged
    /// against a baseline only at the same rate ([`super::diagnose_with`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate: Option<f64>,
    /// Highest SNR of the simulated records behind the calibration, dB (`None` for a machine
    /// baseline): a cleaner record is judged with dither down to it ([`super::dither_to`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snr_db_max: Option<f64>,
    /// Per member role, the fewest whole averaging periods behind its TSA statistics
    /// (empty for a machine baseline, whose segments are as long as the record's): a
    /// member whose TSA holds fewer is outside what the statistics describe, and its TSA
    /// indicators are not judged ([`super::TSA_INDICATORS`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub min_revolutions: Vec<(String, usize)>,
}

impl Reference {
    /// Statistics of `feature` for `owner` (a member label or `stage<k>`), if any: the
    /// owner's own key, else its role's (`sun`, `planet`, `ring`, `pinion`, `gear`, or
    /// `multistage.<kind>`; see [`role`]), else the generic one.
    pub fn get(&self, owner: &str, feature: &str) -> Option<&Stat> {
        if self
            .unjudged
            .iter()
            .any(|u| u.strip_prefix(owner).and_then(|r| r.strip_prefix('/')) == Some(feature))
        {
            return None;
        }
        let find = |key: String| self.stats.iter().find(|(k, _)| *k == key).map(|(_, s)| s);
        find(format!("{owner}/{feature}"))
            .or_else(|| find(format!("{}/{feature}", role(owner))))
            .or_else(|| find(format!("*/{feature}")))
    }

    /// This reference without the statistics of `features` (those features are then not
    /// judged: [`super::decide`] skips a feature without a reference).
    pub fn without(&self, features: &[&str]) -> Reference {
        Reference {
            source: format!("{} (not judged: {})", self.source, features.join(", ")),
            stats: self
                .stats
                .iter()
                .filter(|(k, _)| !features.iter().any(|f| k.ends_with(&format!("/{f}"))))
                .cloned()
                .collect(),
            unjudged: self
                .unjudged
                .iter()
                .cloned()
                .chain(features.iter().map(|f| f.to_string()))
                .collect(),
            sample_rate: self.sample_rate,
            snr_db_max: self.snr_db_max,
            min_revolutions: self.min_revolutions.clone(),
        }
    }

    /// The fewest whole averaging periods behind the TSA statistics of `member`'s role
    /// ([`role`]), if the reference records it (the simulator calibration does).
    pub fn min_revolutions_for(&self, member: &str) -> Option<usize> {
        let r = role(member);
        self.min_revolutions
            .iter()
            .find(|(k, _)| *k == r)
            .map(|(_, n)| *n)
    }

    /// This reference without the statistics of `features` for `owner` alone (a member label
    /// or `stage<k>`; [`Reference::get`] then has none for it, so [`super::decide`] does not
    /// judge them there), the other owners' unchanged. Recorded in `unjudged` as
    /// `"<owner>/<feature>"`.
    ///
    /// ```
    /// use gearscope::diagnose::{Reference, Stat};
    /// let s = Stat { n: 10, mean: 1.0, sd: 0.1, trend: None };
    /// let r = Reference { stats: vec![("sun/fm0".into(), s.clone())], ..Default::default() };
    /// assert!(r.get("sun", "fm0").is_some());
    /// assert!(r.without_for("sun", &["fm0"]).get("sun", "fm0").is_none());
    /// assert!(r.without_for("sun", &["fm0"]).judges("fm0")); // other owners still judge it
    /// assert!(r.without_for("planet", &["fm0"]).get("sun", "fm0").is_some());
    /// ```
    pub fn without_for(&self, owner: &str, features: &[&str]) -> Reference {
        let mut r = self.clone();
        r.unjudged
            .extend(features.iter().map(|f| format!("{owner}/{f}")));
        r
    }

    /// Whether `feature` is judged at all (see [`Reference::without`]).
    pub fn judges(&self, feature: &str) -> bool {
        !self.unjudged.iter().any(|f| f == feature)
    }

    /// A machine baseline from the features of healthy records (each record, or each segment
    /// of one, is one reference value): per member and per stage statistics.
    pub fn from_baseline(source: impl Into<String>, records: &[Features]) -> Reference {
        let mut stats = Vec::new();
        if let Some(first) = records.first() {
            for (i, m) in first.members.iter().enumerate() {
                for name in MEMBER_FEATURES.iter().chain(&MEMBER_FINDING_FEATURES) {
                    let v: Vec<f64> = records
                        .iter()
                        .filter_map(|r| r.members.get(i))
                        .map(|f| member_value(f, name))
                        .collect();
                    stats.push((format!("{}/{name}", m.member), Stat::of(&v)));
                }
            }
            for (i, s) in first.stages.iter().enumerate() {
                for name in STAGE_FEATURES.iter().chain(&SELF_REFERENCED) {
                    let v: Vec<f64> = records
                        .iter()
                        .filter_map(|r| r.stages.get(i))
                        .map(|f| stage_value(f, name))
                        .collect();
                    stats.push((format!("stage{}/{name}", s.stage + 1), Stat::of(&v)));
                }
            }
        }
        Reference {
            source: source.into(),
            stats,
            ..Default::default()
        }
    }

    /// A geometry-independent reference pooling the features of healthy records (the
    /// simulator calibration): per member **role** (`sun/fm4`, `ring/sideband`, …; [`role`])
    /// and, as a fallback for a role the records do not hold, over every member (`*/fm4`);
    /// stage features over every stage.
    ///
    /// Why per role: the members of a planetary stage are averaged over very different
    /// periods and see different healthy structure — the ring's averaging period is the
    /// carrier's, so its TSA keeps the planet-pass modulation that every healthy set has,
    /// while the sun's and planets' averages smear it into the revolution-to-revolution
    /// scatter. Pooled together, their healthy spreads add and hide a fault in either.
    pub fn pooled(source: impl Into<String>, records: &[Features]) -> Reference {
        let mut stats = Vec::new();
        let mut roles: Vec<String> = records
            .iter()
            .flat_map(|r| r.members.iter().map(|m| role(&m.member)))
            .collect();
        roles.sort_unstable();
        roles.dedup();
        for name in MEMBER_FEATURES.iter().chain(&MEMBER_FINDING_FEATURES) {
            for rl in &roles {
                let pairs = records.iter().flat_map(|r| {
                    r.members
                        .iter()
                        .filter(move |m| role(&m.member) == *rl)
                        .map(move |f| (member_value(f, name), r.snr_db))
                });
                stats.push((format!("{rl}/{name}"), trend_of(pairs)));
            }
        }
        for name in MEMBER_FEATURES.iter().chain(&MEMBER_FINDING_FEATURES) {
            let pairs = records.iter().flat_map(|r| {
                r.members
                    .iter()
                    .map(move |f| (member_value(f, name), r.snr_db))
            });
            stats.push((format!("*/{name}"), trend_of(pairs)));
        }
        for name in STAGE_FEATURES {
            let pairs = records.iter().flat_map(|r| {
                r.stages
                    .iter()
                    .map(move |f| (stage_value(f, name), r.snr_db))
            });
            stats.push((format!("*/{name}"), trend_of(pairs)));
        }
        let min_revolutions = roles
            .iter()
            .filter_map(|rl| {
                records
                    .iter()
                    .flat_map(|r| r.members.iter().filter(|m| role(&m.member) == *rl))
                    .map(|m| m.revolutions)
                    .min()
                    .map(|n| (rl.clone(), n))
            })
            .collect();
        Reference {
            source: source.into(),
            stats,
            min_revolutions,
            ..Default::default()
        }
    }
}

/// [`Stat::of_trend`] of (value, record SNR) pairs.
fn trend_of(pairs: impl Iterator<Item = (f64, f64)>) -> Stat {
    let (v, snr): (Vec<f64>, Vec<f64>) = pairs.unzip();
    Stat::of_trend(&v, &snr)
}

/// The role of a member label: its kind (`sun`, `planet`, `ring`, `pinion`, `gear`), and
/// for a member of a multi-stage gearbox (a label with a stage prefix) `multistage.<kind>`.
///
/// Why multi-stage members are a role of their own: their spectra carry the other stages'
/// mesh lines and the intermodulation of those with this stage's rates (measured: healthy
/// dds at 2600 r/min and 35 dB has lines at 2·fm₁ − (f_shaft2 − fc) on the stage-3 sun's
/// fault lattice, −log₁₀ p up to 300), a structure single-stage sets do not have. Pooled, the
/// multi-stage spread hides a fault in a single-stage member.
///
/// ```
/// use gearscope::diagnose::role;
/// assert_eq!(role("stage2.pinion"), "multistage.pinion");
/// assert_eq!(role("sun"), "sun");
/// ```
pub fn role(member: &str) -> String {
    match member.rsplit_once('.') {
        Some((_, kind)) => format!("multistage.{kind}"),
        None => member.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prediction_p_value_matches_student_t_by_hand() {
        // n = 5 values 1..5: mean 3, sd √2.5; x = 3 + 2·√2.5·√1.2 → t = 2, dof 4.
        let s = Stat::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!((s.mean - 3.0).abs() < 1e-12 && (s.sd - 2.5f64.sqrt()).abs() < 1e-12);
        let x = 3.0 + 2.0 * 2.5f64.sqrt() * 1.2f64.sqrt();
        // P(T_4 > 2) = 0.058058 (tables; scipy.stats.t.sf(2, 4) = 0.0580582).
        assert!((s.p_upper(x) - 0.0580582).abs() < 1e-6, "{}", s.p_upper(x));
        assert_eq!(Stat::of(&[1.0]).p_upper(9.0), 1.0);
    }

    #[test]
    fn a_clamped_p_value_baseline_keeps_the_null_spread() {
        // Four baseline segments whose family is below the noise: p ≈ 1 in each, so z sits
        // at the clamp −Φ⁻¹(0.999) = −3.0902 with no spread.
        let z0 = probit_of_log10_p(0.0);
        assert!((z0 + 3.090_232).abs() < 1e-5, "{z0}");
        let base = Stat::of(&[z0; 4]);
        assert_eq!(base.sd, 0.0);
        // A record at p = 0.03 — a 1-in-33 draw when p is uniform (the feature's null) —
        // must not be a family-level finding (α = 0.01 over 15 local tests).
        let z = probit_of_log10_p(0.03f64.log10());
        let floored = base.floored(min_sd("sideband"));
        assert!(floored.p_upper(z) > 0.01 / 15.0, "{}", floored.p_upper(z));
        // With the plain floor it would have been (the defect this guards against).
        assert!(base.floored(MIN_SD).p_upper(z) < 1e-4);
        // t by hand: (z − z0) / (1 · √(1 + 1/4)).
        let t = (z - z0) / 1.25f64.sqrt();
        assert!((floored.t(z) - t).abs() < 1e-12);
        assert_eq!(min_sd("fm4"), MIN_SD);
    }
}
