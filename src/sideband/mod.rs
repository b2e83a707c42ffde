//! Sideband diagnostics (issue 5, items 1–3): the healthy fixed-sensor line set of a planetary
//! stage ([`expected_lines`], oracles.md B3), sideband families around the mesh harmonics with a
//! significance under a stated noise model ([`sideband_families`]), and a documented sideband
//! energy ratio ([`sideband_energy_ratio`]).
//!
//! The noise floor and p-value machinery is [`crate::envelope::line_evidence`] (one
//! implementation for the crate); peaks are measured with [`crate::spectral::find_peaks`].
//!
//! | File | Concept |
//! |---|---|
//! | `planetary_lines.rs` | which lines (l·Zr + k)·fc a healthy planetary set shows at a fixed sensor |
//! | `families.rs` | sideband families l·fm ± n·f_mod: amplitude, SNR, p-value, asymmetry, score, expected/unexpected |
//! | `ser.rs` | sideband energy ratio with noise-floor correction |

mod families;
mod planetary_lines;
mod ser;

pub use families::{
    families_for_stage, sideband_families, sideband_families_refined_on, Family, FamilyResult,
    HarmonicResult, SidebandLine, SidebandParams, SidebandReport,
};
pub use planetary_lines::{dominant_sidebands, expected_lines, ExpectedLine, PlanetaryLineModel};
pub use ser::{sideband_energy_ratio, Ser};
