//! [`RevolutionWeights`]: how the revolutions of a time-synchronous average are weighted.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

use crate::Error;

/// The weight each averaged revolution gets in a time-synchronous average
/// ([`time_synchronous_average_weighted`](super::time_synchronous_average_weighted)).
///
/// A TSA of R whole revolutions is a comb filter (McFadden 1987): a line δ orders off an
/// integer order of the target shaft passes with the weights' transform at δ,
///
/// ```text
/// G(δ) = Σ_r w_r e^{i2πδr} / Σ_r w_r          r = 0 … R−1
/// Uniform  |G| = |sin πRδ / (R sin πδ)|        rectangular window: −13 dB first sidelobe, −6 dB/octave
/// Hann     w_r = sin²(π(r + ½)/R)              −31 dB first sidelobe, −18 dB/octave (Harris 1978)
/// ```
///
/// The taper's main lobe is twice as wide (±2/R orders instead of ±1/R): a line within
/// 2/R orders of an order of the target passes more with Hann weights (R = 10, δ = 0.1:
/// uniform 0, Hann 0.5), one farther away far less (R = 25: δ = 0.3, 0.049 against 0.0008;
/// δ = 0.5, 0.040 against 0.0003). So the taper helps when the averaged record holds many
/// revolutions against the spacing of the lines to keep out.
///
/// What passes of such a line is a tone at a non-integer order inside one revolution, whose
/// periodic extension jumps at the revolution's seam (angle 0). Once the mesh harmonics and
/// their first sidebands are removed, as for FM4 and NA4, the rest of that jump is an impulse
/// at angle 0: in a planetary gearbox the strongest lines beside a sun's or planet's mesh
/// harmonics are the planet-pass sidebands, which are not synchronous with that gear, so a
/// healthy sun's or planet's difference signal peaks at the seam. Measured (simulated healthy
/// planetary sets at 32–48 dB, 9 records): sun and planet FM4 4.8–15.8 with uniform weights,
/// the peak within 5 % of the seam in 17 of 18; 2.3–3.3 with Hann weights, where a Gaussian
/// residual gives 3.
///
/// A waveform synchronous with the target (its teeth, a cracked tooth's impact) is the same in
/// every revolution and passes unchanged with any weights. The price of the taper is noise:
/// the noise left in the average is σ·√(Σw²)/Σw, σ/√R for uniform weights and ≈ √1.5 as much
/// for Hann weights (their equivalent noise bandwidth, 1.5 bins).
///
/// References: P. D. McFadden, "A revised model for the extraction of periodic waveforms by
/// time domain averaging", MSSP 1(1):83–95, 1987; F. J. Harris, "On the use of windows for
/// harmonic analysis with the discrete Fourier transform", Proc. IEEE 66(1):51–83, 1978.
///
/// ```
/// use gearscope::tsa::RevolutionWeights;
/// let w = RevolutionWeights::Hann;
/// // R = 4: sin²(π/8), sin²(3π/8), sin²(5π/8), sin²(7π/8) = 0.146, 0.854, 0.854, 0.146.
/// assert!((w.weight(0, 4) - 0.1464466).abs() < 1e-6);
/// assert!((w.weight(1, 4) - 0.8535534).abs() < 1e-6);
/// // Noise gain √(Σw²)/Σw against 1/√R: √1.5 for large R.
/// let r = 1000;
/// assert!((w.noise_gain(r) * (r as f64).sqrt() - 1.5f64.sqrt()).abs() < 1e-3);
/// assert_eq!("hann".parse::<RevolutionWeights>().unwrap(), w);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RevolutionWeights {
    /// Every revolution weighs 1: the textbook TSA (MATLAB `tsa`).
    #[default]
    Uniform,
    /// Revolution r of R weighs sin²(π(r + ½)/R): leakage of non-synchronous lines more than
    /// 2/R orders off cut from −13 dB to −31 dB at the first sidelobe, for √1.5 more noise.
    Hann,
}

impl RevolutionWeights {
    /// The weight of revolution `r` of `revs` (0 ≤ r < revs).
    pub fn weight(self, r: usize, revs: usize) -> f64 {
        match self {
            RevolutionWeights::Uniform => 1.0,
            RevolutionWeights::Hann => (std::f64::consts::PI * (r as f64 + 0.5) / revs as f64)
                .sin()
                .powi(2),
        }
    }

    /// √(Σw²)/Σw over `revs` revolutions: the RMS noise left in the average per unit of
    /// per-revolution noise (1/√R for uniform weights).
    pub fn noise_gain(self, revs: usize) -> f64 {
        match self {
            RevolutionWeights::Uniform => 1.0 / (revs as f64).sqrt(),
            RevolutionWeights::Hann => {
                let (s, s2) = (0..revs)
                    .map(|r| self.weight(r, revs))
                    .fold((0.0, 0.0), |(s, s2), w| (s + w, s2 + w * w));
                s2.sqrt() / s
            }
        }
    }

    /// Lower-case name: `uniform`, `hann`.
    pub fn name(self) -> &'static str {
        match self {
            RevolutionWeights::Uniform => "uniform",
            RevolutionWeights::Hann => "hann",
        }
    }
}

impl fmt::Display for RevolutionWeights {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RevolutionWeights {
    type Err = Error;

    /// Parses `uniform` or `hann` (case-insensitive).
    ///
    /// # Errors
    /// [`Error::Unknown`] listing the known names.
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim().to_ascii_lowercase().as_str() {
            "uniform" | "rectangular" | "boxcar" => Ok(RevolutionWeights::Uniform),
            "hann" | "hanning" => Ok(RevolutionWeights::Hann),
            _ => Err(Error::Unknown {
                kind: "revolution weights".into(),
                name: s.into(),
                known: "uniform, hann".into(),
            }),
        }
    }
}
