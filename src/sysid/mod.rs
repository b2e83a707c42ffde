//! System identification of transfer paths: multi-input single-output ARX models, order
//! selection, validation, continuous time by the (inverse) Tustin transform, and path
//! frequency responses against nonparametric H1/H2 estimates.
//!
//! The workflow of the multistage-gearbox wear paper (`../shared/seeds/DIGEST.md` §2): mesh
//! contact forces as inputs, one housing acceleration as output →
//! [`fit`] an ARX model (or [`select_order`] first) → [`validate`] it → each path
//! [`ArxModel::path`] → [`d2c`] → [`freqs`] / [`freqz`], and [`contributions`] to see which
//! source feeds which spectral line. MATLAB: `arx`, `selstruc`/`aic`, `compare`, `resid`,
//! `d2c(…,'tustin')`, `bode`, `tfestimate`.
//!
//! ## For MATLAB / scipy users
//!
//! | MATLAB / scipy | gearscope | difference |
//! |---|---|---|
//! | `arx(data, [na nb nk])` | [`fit`]`(&ArxParams, inputs, output)` | no initial-condition estimation; t₀ = max lag |
//! | `aic`, `fpe`, `selstruc` | [`select_order`], [`SelectionTable::best`] | AIC/BIC in N·ln V form |
//! | `compare` (fit %) | [`fit_percent`], [`validate`] | — |
//! | `resid` | [`residual_autocorrelation`], [`residual_cross_correlation`] | adds Ljung–Box / χ² p-values |
//! | `d2c(sys,'tustin')` | [`d2c`] | no d2c in scipy or python-control |
//! | `cont2discrete(…,'bilinear')`, `c2d(…,'tustin')` | [`c2d`] | optional prewarp |
//! | `freqz(b, a, worN, fs)` / `freqs(b, a, worN)` | [`freqz`] / [`freqs`] | frequencies in Hz |
//! | `tfestimate` (H1/H2), `mscohere` | [`h1_h2`], [`h1_multi`] | multiple-input H1 |
//! | `numpy.roots` | [`roots`] | — |
//! | `scipy.signal.decimate(…, ftype='fir')` | [`decimate`] | same filter |
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `arx.rs` | [`ArxParams`], [`fit`], [`ArxModel`] (predict, simulate, path) |
//! | `preprocess.rs` | [`decimate`] (anti-alias FIR), trend removal |
//! | `selection.rs` | [`SelectionGrid`], [`select_order`], [`SelectionTable`], [`Criterion`] |
//! | `validation.rs` | [`fit_percent`], [`Correlation`], residual tests, [`validate`] |
//! | `tustin.rs` | [`ContinuousTf`], [`DiscreteTf`], [`c2d`], [`d2c`], poles/zeros/stability |
//! | `response.rs` | [`freqz`], [`freqs`], [`h1_h2`], [`h1_multi`], [`contributions`] |
//! | `poly.rs` | polynomial products, evaluation, [`roots`] |

mod arx;
mod poly;
mod preprocess;
mod response;
mod selection;
mod tustin;
mod validation;

pub use arx::{fit, ArxModel, ArxParams};
pub use poly::roots;
pub use preprocess::decimate;
pub use response::{
    contributions, freqs, freqz, h1_h2, h1_multi, Contributions, FrequencyResponse,
    MultiInputResponse, NonparametricResponse,
};
pub use selection::{select_order, Criterion, SelectionGrid, SelectionRow, SelectionTable};
pub use tustin::{bilinear_constant, c2d, d2c, ContinuousTf, DiscreteTf};
pub use validation::{
    fit_percent, residual_autocorrelation, residual_cross_correlation, validate, Correlation,
    ValidationReport, Z99,
};
