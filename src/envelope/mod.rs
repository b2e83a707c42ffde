//! Envelope analysis for bearing diagnostics: analytic signal, envelope spectrum, fast
//! kurtogram, and bearing fault bands with an evidence score and significance.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `hilbert.rs` | [`hilbert`] (scipy.signal.hilbert), [`envelope`] |
//! | `spectrum.rs` | [`EnvelopeParams`], [`band_limit`], [`envelope_spectrum`] |
//! | `baseband.rs` | [`envelope_spectrum_to`]: the envelope spectrum up to `max_hz` from a decimated baseband analytic signal, band-pass in the frequency domain ([`BandFilter`], [`band_limit_circular`]) |
//! | `fault_bands.rs` | [`FaultKind`], [`FaultFamily`], [`bearing_fault_families`] |
//! | `evidence.rs` | [`EvidenceParams`], [`line_evidence`] (reusable for any line family), [`line_mask`], [`shaft_rates`], [`fault_evidence`] |
//! | `kurtogram.rs` | [`fast_kurtogram`], [`Kurtogram`] (Antoni 2007) |
//! | `prewhiten.rs` | [`cepstral_prewhitening`]: unit-magnitude spectrum, phase kept (discrete tones lose their dominance) |

mod baseband;
mod evidence;
mod fault_bands;
mod hilbert;
mod kurtogram;
mod prewhiten;
mod spectrum;

pub use baseband::{
    band_limit_circular, envelope_spectrum_to, envelope_spectrum_to_using,
    envelope_spectrum_to_with, BandFilter,
};
pub use evidence::{
    fault_evidence, fault_evidence_masked, line_evidence, line_mask, shaft_rates, EvidenceParams,
    FaultEvidence, LineEvidence,
};
pub(crate) use evidence::{line_evidence_peak, ln_chi2_sf_even, strongest_first};
pub use fault_bands::{bearing_fault_families, FaultFamily, FaultKind, FaultLine, FAULT_HARMONICS};
pub use hilbert::{envelope, envelope_with, hilbert, hilbert_with};
pub use kurtogram::{fast_kurtogram, Kurtogram};
pub use prewhiten::{cepstral_prewhitening, cepstral_prewhitening_with};
pub use spectrum::{band_limit, envelope_spectrum, envelope_spectrum_with, EnvelopeParams};
