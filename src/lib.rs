//! # gearscope — gearbox fault diagnosis
//!
//! Simulate gearbox vibration from dynamic models, process measured or simulated
//! accelerations, and label each recording healthy, cracked or worn with the evidence behind
//! the label.
//!
//! ## Architecture (table of contents)
//!
//! | module | concept | status |
//! |---|---|---|
//! | [`error`] | the one error type, [`Error`], and [`Result`] | foundation |
//! | [`units`] | physical [`Unit`]s and accelerometer [`Sensitivity`] | foundation |
//! | [`signal`] | [`Signal`]: samples + `fs` + unit, validated | foundation |
//! | [`io`] | readers (WAV, CSV/TSV, MATLAB v5) into a multi-channel [`io::Recording`]; atomic writers | foundation |
//! | [`gearbox`] | gearbox descriptions (TOML), presets, kinematics, bearing frequencies | foundation |
//! | [`spectral`] | windows, FFT planner, amplitude spectrum, PSD, `welch`, zoom spectrum, peaks | foundation |
//! | [`random`] | seedable xoshiro256** generator for simulated noise | foundation |
//! | [`linalg`] | dense linear algebra (generalized symmetric eigenproblem) over nalgebra | foundation |
//! | [`sim`] | lumped-parameter simulator: planetary model and modes, mesh stiffness, bearing stiffness, RK4 dynamics, fixed sensor, [`sim::simulate`] | issue 3 |
//! | [`order`] | tach, order tracking; on this branch only [`order::AngleSignal`] | in progress (issue 4) |
//! | [`tsa`] | time-synchronous average of any shaft, regular / residual / difference signals, planetary vibration separation | issue 4 |
//! | [`indicators`] | RMS, crest factor, kurtosis, FM0, FM4, M6A, M8A, NA4, NB4, energy ratio | issue 4 |
//! | `sideband`, `envelope` | sideband families, planetary line model, SER, envelope, kurtogram | planned (issue 5) |
//! | [`filter`] | Butterworth design (`butter`, second-order sections), `sosfilt`, zero-phase `sosfiltfilt` | issue 5 |
//! | [`envelope`] | `hilbert`, envelope spectrum, fast kurtogram, bearing fault bands with evidence and significance | issue 5 |
//! | [`random`] | [`random::Rng`]: seeded xoshiro256++ with uniform and normal draws | foundation |
//! | [`sim`] | lumped-parameter simulator: planetary model and modes ([`sim::planetary`]), mesh stiffness ([`sim::stiffness`]); bearings, dynamics to come | in progress (issue 3) |
//! | `order`, `tsa`, `indicators` | tach, order tracking, time-synchronous averaging, FM4/NA4… | planned (issue 4) |
//! | [`sideband`] | sideband families with significance, planetary expected-line model (B3), SER | issue 5 |
//! | [`order`] | tach pulses and repair, speed without a tach, shaft angle, resampling to angle, order spectrum, RPM–order map | issue 4 |
//! | [`random`] | [`random::Rng`]: seeded xoshiro256** with normals, for simulations and tests | foundation |
//! | `tsa`, `indicators` | time-synchronous averaging, FM4/NA4… | planned (issue 4) |
//! | `sideband`, `envelope` | sideband families, planetary line model, SER, envelope, kurtogram | planned (issue 5) |
//! | `sysid` | MISO ARX, order selection, Tustin d2c/c2d, path responses | planned (issue 6) |
//! | [`linalg`] | dense linear algebra (generalized symmetric eigenproblem, least squares) over nalgebra | foundation |
//! | [`random`] | deterministic seeded generator ([`random::Rng`]: xoshiro256**, normals) | foundation |
//! | [`sysid`] | MISO ARX, order selection, validation, Tustin d2c/c2d, path responses, H1/H2 | done (issue 6) |
//! | `diagnose` | healthy / cracked / worn labels with evidence, validation harness | planned (issue 7) |
//!
//! The binary `gearscope` (feature `cli`, on by default) is a thin shell over this library;
//! the library never depends on clap or anyhow.
//!
//! ## Conventions
//! * Frequencies in Hz, speeds in r/min at the CLI and Hz (rev/s) in the library unless a
//!   name says otherwise (`rpm`), angles in radians unless suffixed `_deg`.
//! * FFTs are unnormalised (as RustFFT/realfft); every spectrum function documents its scaling.
//! * scipy.signal names and keywords where scipy has the concept (`welch`, `fs`, `nperseg`,
//!   `noverlap`, `nfft`, `detrend`, `scaling`, `average`).
#![deny(missing_docs)]
#![doc(test(attr(deny(warnings))))]

pub mod envelope;
pub mod error;
pub mod filter;
pub mod gearbox;
pub mod indicators;
pub mod io;
pub mod linalg;
pub mod order;
pub mod random;
pub mod sideband;
pub mod signal;
pub mod sim;
pub mod spectral;
pub mod sysid;
pub mod tsa;
pub mod units;

pub use error::{Error, Result};
pub use signal::Signal;
pub use units::{Sensitivity, Unit};
