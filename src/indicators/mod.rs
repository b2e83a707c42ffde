//! Gear condition indicators: RMS, peak, crest factor, kurtosis, FM0, FM4, M6A, M8A, NA4, NB4
//! and the energy ratio, computed on a TSA and its regular / residual / difference signals
//! ([`crate::tsa::gear_signals`]).
//!
//! ## Definitions
//!
//! `a` = TSA (N samples, one revolution), `y` = regular, `r` = residual, `d` = difference
//! signal, `s` = envelope of the TSA band-passed about the mesh fundamental, `A_l` = amplitude
//! of mesh harmonic l, `m_k(x) = (1/N) Σ (x_i − x̄)^k`, `v̄` = mean variance over a baseline of
//! M records.
//!
//! ```text
//! RMS   = √((1/N) Σ a_i²)                   peak = max|a_i|            CF = peak / RMS
//! K     = m_4(a) / m_2(a)²                  (non-excess, 3 for Gaussian, 1.5 for a sine)
//! FM0   = (max a − min a) / Σ_l A_l
//! FM4   = m_4(d) / m_2(d)²                  M6A = m_6(d) / m_2(d)³     M8A = m_8(d) / m_2(d)⁴
//! NA4   = m_4(r) / v̄_r²                     NB4 = m_4(s) / v̄_s²
//! ER    = RMS(d) / RMS(y)
//! ```
//!
//! Gaussian values: K = FM4 = NA4 (one-record ensemble) = 3, M6A = 15, M8A = 105. The sampling
//! standard deviation of the kurtosis of N Gaussian samples is ≈ √(24/N).
//!
//! The NB4 band-pass and Hilbert transform are done in the order domain of the periodic TSA
//! (ideal mask, one-sided spectrum; exact for a periodic signal), with the FFTs of
//! [`crate::spectral::Planner`]; no `envelope` module is needed.
//!
//! References: J. J. Zakrajsek, D. P. Townsend, H. J. Decker, "An analysis of gear fault
//! detection methods as applied to pitting fatigue failure data", NASA TM-105950 (1993);
//! J. J. Zakrajsek, "An investigation of gear mesh failure prediction techniques", NASA
//! TM-102340 (1989) (NA4); H. J. Decker, R. F. Handschuh, J. J. Zakrajsek, NASA TM-106511 (1994)
//! (NA4*); M. Lebold, K. McClintic, R. Campbell, C. Byington, K. Maynard, "Review of vibration
//! analysis methods for gearbox diagnostics and prognostics", Proc. 54th MFPT (2000);
//! R. M. Stewart, Univ. Southampton ISVR report MHM/R/10/77 (1977) (FM0, FM4).
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `moments.rs` | [`rms`], [`peak`], [`crest_factor`], [`kurtosis`], [`fm4`], [`m6a`], [`m8a`] |
//! | `gear.rs` | [`fm0`], [`energy_ratio`], [`nb4_envelope`] |
//! | `baseline.rs` | [`Na4Baseline`], [`na4`], [`nb4`] |
//! | `report.rs` | [`Indicators`], [`IndicatorParams`], [`RunEnsemble`] |

mod baseline;
mod gear;
mod moments;
mod report;

pub use baseline::{na4, nb4, Na4Baseline};
pub use gear::{default_nb4_half_width, energy_ratio, fm0, nb4_envelope, nb4_envelope_with};
pub use moments::{crest_factor, fm4, kurtosis, m6a, m8a, peak, rms};
pub use report::{IndicatorParams, Indicators, RunEnsemble};
