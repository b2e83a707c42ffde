//! # gearscope — gearbox fault diagnosis
//!
//! Simulate gearbox vibration from dynamic models, process measured or simulated
//! accelerations, and label each recording healthy, cracked or worn with the evidence behind
//! the label.
//!
//! ## Architecture (table of contents)
//!
//! | module | concept | issue |
//! |---|---|---|
//! | [`error`] | the one error type, [`Error`], and [`Result`] | 2 |
//! | [`units`] | physical [`Unit`]s and accelerometer [`Sensitivity`] | 2 |
//! | [`text`] | numbers written for people ([`text::decimal`]) | 7 |
//! | [`signal`] | [`Signal`]: samples + `fs` + unit, validated | 2 |
//! | [`io`] | readers (WAV, CSV/TSV, MATLAB v5) into a multi-channel [`io::Recording`]; atomic writers | 2 |
//! | [`gearbox`] | gearbox descriptions (TOML), presets, kinematics, bearing frequencies | 2 |
//! | [`spectral`] | windows, FFT planner (four-step real FFT for ≥ 2²⁰ points), amplitude spectrum, PSD, `welch`, `csd`, `coherence`, zoom spectrum, peaks | 2 |
//! | [`random`] | deterministic seeded generator ([`random::Rng`]: xoshiro256**, normals) | 2 |
//! | [`linalg`] | dense linear algebra (generalized symmetric eigenproblem, least squares) over nalgebra | 2, 3, 6 |
//! | [`sim`] | simulator: mesh stiffness, bearing stiffness, planetary model and modes, RK4 dynamics, fixed sensor, [`sim::simulate()`] | 3 |
//! | [`order`] | tach pulses and repair, speed without a tach, shaft angle, resampling to angle, order spectrum, RPM–order map | 4 |
//! | [`tsa`] | time-synchronous average of any shaft, regular / residual / difference signals, planetary vibration separation | 4 |
//! | [`indicators`] | RMS, crest factor, kurtosis, FM0, FM4, M6A, M8A, NA4, NB4, energy ratio | 4 |
//! | [`filter`] | Butterworth design (`butter`, second-order sections), `sosfilt`, zero-phase `sosfiltfilt` | 5 |
//! | [`envelope`] | `hilbert`, envelope spectrum, fast kurtogram, bearing fault bands with evidence and significance | 5 |
//! | [`sideband`] | sideband families with significance, planetary expected-line model (B3), SER | 5 |
//! | [`sysid`] | MISO ARX, order selection, validation, Tustin d2c/c2d, path responses, H1/H2 | 6 |
//! | [`diagnose`] | healthy / cracked / worn labels with evidence, bearing findings, blind mode, baselines, calibration, validation harness | 7 |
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

pub(crate) mod cpu;
pub mod diagnose;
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
pub mod text;
pub mod tsa;
pub mod units;

pub use error::{Error, Result};
pub use signal::Signal;
pub use units::{Sensitivity, Unit};
