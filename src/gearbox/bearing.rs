//! Rolling-element bearing characteristic frequencies (oracles.md D1).
//!
//! Inner ring rotating with the shaft at `f_r`, outer ring fixed, `n` elements of diameter
//! `d` on pitch diameter `D`, contact angle `φ`:
//!
//! ```text
//! FTF  = f_r/2 · (1 − (d/D) cos φ)          cage (fundamental train) frequency
//! BPFO = n·f_r/2 · (1 − (d/D) cos φ)        ball-pass frequency, outer race
//! BPFI = n·f_r/2 · (1 + (d/D) cos φ)        ball-pass frequency, inner race
//! BSF  = D/(2d) · f_r · (1 − (d/D)² cos² φ) ball spin frequency (CWRU tabulates 2·BSF)
//! ```
//!
//! References: Randall & Antoni, *MSSP* 25 (2011) 485–520; MathWorks `bearingFaultBands`.

use super::BearingSpec;
use serde::Serialize;

/// The characteristic frequencies of one bearing at one shaft speed (Hz).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BearingFrequencies {
    /// Shaft (inner-ring) frequency f_r, Hz.
    pub shaft_hz: f64,
    /// Cage frequency, Hz.
    pub ftf: f64,
    /// Ball-pass frequency, outer race, Hz.
    pub bpfo: f64,
    /// Ball-pass frequency, inner race, Hz.
    pub bpfi: f64,
    /// Ball spin frequency, Hz.
    pub bsf: f64,
}

impl BearingSpec {
    /// Characteristic frequencies at inner-ring frequency `shaft_hz` (Hz; the sign is ignored).
    ///
    /// ```
    /// // SKF 6205 at 1797 r/min (oracles.md D1): BPFO 107.364 Hz, BPFI 162.186 Hz.
    /// let g = gearscope::gearbox::preset("6205").unwrap();
    /// let f = g.bearings[0].frequencies(1797.0 / 60.0);
    /// assert!((f.bpfo / 107.364 - 1.0).abs() < 1e-4);
    /// assert!((f.bpfi / 162.186 - 1.0).abs() < 1e-4);
    /// ```
    pub fn frequencies(&self, shaft_hz: f64) -> BearingFrequencies {
        let fr = shaft_hz.abs();
        let n = self.balls as f64;
        let ratio = self.ball_diameter_mm / self.pitch_diameter_mm
            * self.contact_angle_deg.to_radians().cos();
        BearingFrequencies {
            shaft_hz: fr,
            ftf: fr / 2.0 * (1.0 - ratio),
            bpfo: n * fr / 2.0 * (1.0 - ratio),
            bpfi: n * fr / 2.0 * (1.0 + ratio),
            bsf: self.pitch_diameter_mm / (2.0 * self.ball_diameter_mm)
                * fr
                * (1.0 - ratio * ratio),
        }
    }
}
