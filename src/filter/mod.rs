//! IIR filtering: Butterworth design as second-order sections and zero-phase filtering, with
//! scipy.signal names and conventions.
//!
//! ## For scipy users
//!
//! | scipy | gearscope | difference |
//! |---|---|---|
//! | `butter(N, Wn, btype, fs=fs, output='sos')` | [`butter`]`(N, &Wn, BType, fs)` | digital only; `fs` required (Hz) |
//! | `sosfilt(sos, x)` | [`sosfilt`] | 1-D only |
//! | `sosfilt(sos, x, zi=zi)` | [`sosfilt_with_zi`] | returns `(y, zf)` |
//! | `sosfilt_zi(sos)` | [`sosfilt_zi`] | — |
//! | `sosfiltfilt(sos, x, padtype, padlen)` | [`sosfiltfilt`] / [`sosfiltfilt_with`] | too-short input is [`Error::TooShort`](crate::Error::TooShort) |
//! | `sosfreqz(sos, worN, fs=fs)` | [`Sos::frequency_response`] | one frequency per call |
//!
//! `decimate` is not provided yet: the CWRU 48 kHz record is analysed at its own rate.
//!
//! ## Implementation
//! Sections run as transposed direct form II, exactly as scipy's `_sosfilt` (same operation
//! order per sample, so results agree to rounding). For speed the cascade is processed over
//! the whole buffer in tight loops, four sections per pass: on x86-64 with AVX2 + FMA as the
//! four lanes of one vector, skewed by one sample per section (a wavefront, so the four
//! recursions advance with one vector multiply–add chain per sample; fused multiply–adds
//! round once per product–sum), otherwise as four scalar recursions interleaved in one loop.
//! No per-sample allocation; the backward pass of [`sosfiltfilt`] runs in place from the end
//! of the buffer, and its edge padding lives in two short buffers beside the output.
//! Design follows scipy 1.17 `iirfilter` step by step (analog prototype poles `buttap`,
//! prewarping, `lp2lp/lp2hp/lp2bp/lp2bs_zpk`, `bilinear_zpk`, `zpk2sos(pairing='nearest')`),
//! so the sections and their order equal scipy's; tested against scipy 1.17.1 fixtures.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `sos.rs` | [`Sos`]: validated second-order sections, frequency response |
//! | `zpk.rs` | zeros/poles/gain transforms and `zpk2sos` (internal) |
//! | `butter.rs` | [`BType`], [`butter`] |
//! | `sosfilt.rs` | [`sosfilt`], [`sosfilt_with_zi`], [`sosfilt_zi`] |
//! | `sosfiltfilt.rs` | [`PadType`], [`sosfiltfilt`], [`sosfiltfilt_with`] |

mod butter;
mod sos;
mod sosfilt;
mod sosfiltfilt;
mod zpk;

pub use butter::{butter, BType};
pub(crate) use sos::PowerGain;
pub use sos::Sos;
pub use sosfilt::{sosfilt, sosfilt_with_zi, sosfilt_zi};
pub(crate) use sosfiltfilt::sosfiltfilt_into;
pub use sosfiltfilt::{sosfiltfilt, sosfiltfilt_with, PadType};
