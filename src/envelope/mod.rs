//! Envelope analysis for bearing diagnostics: analytic signal, envelope spectrum, fast
//! kurtogram, and bearing fault bands with an evidence score and significance.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `hilbert.rs` | [`hilbert`] (scipy.signal.hilbert), [`envelope`] |
//! | `spectrum.rs` | [`EnvelopeParams`], [`band_limit`], [`envelope_spectrum`] |

mod hilbert;
mod spectrum;

pub use hilbert::{envelope, envelope_with, hilbert, hilbert_with};
pub use spectrum::{band_limit, envelope_spectrum, envelope_spectrum_with, EnvelopeParams};
