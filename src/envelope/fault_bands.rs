//! [`bearing_fault_families`]: the envelope-spectrum lines each bearing fault produces.

use serde::{Deserialize, Serialize};

use crate::gearbox::Kinematics;

/// The kind of a local rolling-bearing fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum FaultKind {
    /// Outer race (fixed): impacts at BPFO, unmodulated.
    Bpfo,
    /// Inner race (rotating with the shaft): impacts at BPFI, amplitude-modulated at the shaft
    /// rate as the fault passes through the load zone.
    Bpfi,
    /// Rolling element: impacts on both races at 2·BSF, modulated at the cage rate FTF.
    Bsf,
    /// Cage: lines at FTF and harmonics.
    Ftf,
}

impl FaultKind {
    /// Short name: `BPFO`, `BPFI`, `BSF`, `FTF`.
    pub fn name(&self) -> &'static str {
        match self {
            FaultKind::Bpfo => "BPFO",
            FaultKind::Bpfi => "BPFI",
            FaultKind::Bsf => "BSF",
            FaultKind::Ftf => "FTF",
        }
    }
}

/// One expected line of a fault family: `harmonic · f_fault + sideband · f_mod`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultLine {
    /// Label, e.g. `BPFI 2 −1`.
    pub label: String,
    /// Expected frequency, Hz.
    pub hz: f64,
    /// Harmonic number of the fault frequency (≥ 1).
    pub harmonic: u32,
    /// Sideband order (0 = the harmonic itself).
    pub sideband: i32,
}

/// The lines of one fault of one bearing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultFamily {
    /// Bearing label (name or `bearing k`).
    pub bearing: String,
    /// Fault kind.
    pub kind: FaultKind,
    /// The family's fundamental, Hz: BPFO, BPFI, 2·BSF or FTF.
    pub fundamental_hz: f64,
    /// The modulation (sideband spacing), Hz: shaft rate for BPFI, FTF for BSF, 0 otherwise.
    pub modulation_hz: f64,
    /// Expected lines, harmonic by harmonic, sidebands in increasing frequency.
    pub lines: Vec<FaultLine>,
}

/// Harmonics of every family.
pub const FAULT_HARMONICS: u32 = 3;

/// The envelope-spectrum fault families of every bearing of a gearbox at the speeds in `k`.
///
/// ```text
/// BPFO:  h·BPFO,                       h = 1…3    (outer race fixed: no modulation)
/// BPFI:  h·BPFI + s·f_r,  s = −2…2,    h = 1…3    (load-zone modulation at the shaft rate)
/// BSF:   h·2BSF + s·FTF,  s = −1…1,    h = 1…3    (a ball defect strikes both races once per
///                                                 spin; the ball moves through the load zone
///                                                 with the cage)
/// FTF:   h·FTF,                        h = 1…3
/// ```
///
/// Frequencies from [`crate::gearbox::BearingFrequencies`] (oracles.md D1). Physical basis:
/// Randall & Antoni, "Rolling element bearing diagnostics — a tutorial", MSSP 25 (2011)
/// 485–520, §2.1 and Fig. 3.
///
/// # Example
/// ```
/// use gearscope::envelope::{bearing_fault_families, FaultKind};
/// use gearscope::gearbox::{preset, Kinematics};
/// let k = Kinematics::compute(&preset("6205").unwrap(), 1797.0 / 60.0).unwrap();
/// let f = bearing_fault_families(&k);
/// assert_eq!(f.len(), 4);
/// let bpfi = f.iter().find(|f| f.kind == FaultKind::Bpfi).unwrap();
/// assert_eq!(bpfi.lines.len(), 15);
/// assert!((bpfi.fundamental_hz / 162.19 - 1.0).abs() < 1e-4); // CWRU table
/// assert!((bpfi.lines[0].hz - (162.186 - 2.0 * 29.95)).abs() < 1e-2);
/// ```
pub fn bearing_fault_families(k: &Kinematics) -> Vec<FaultFamily> {
    let mut out = Vec::new();
    for b in &k.bearings {
        let f = b.frequencies;
        let fams = [
            (FaultKind::Bpfo, f.bpfo, 0.0, 0),
            (FaultKind::Bpfi, f.bpfi, f.shaft_hz, 2),
            (FaultKind::Bsf, 2.0 * f.bsf, f.ftf, 1),
            (FaultKind::Ftf, f.ftf, 0.0, 0),
        ];
        for (kind, f0, fm, ns) in fams {
            let mut lines = Vec::new();
            for h in 1..=FAULT_HARMONICS {
                for s in -ns..=ns {
                    let hz = h as f64 * f0 + s as f64 * fm;
                    if hz <= 0.0 {
                        continue;
                    }
                    let label = match s {
                        0 => format!("{} {h}", kind.name()),
                        s => format!("{} {h} {s:+}", kind.name()),
                    };
                    lines.push(FaultLine {
                        label,
                        hz,
                        harmonic: h,
                        sideband: s,
                    });
                }
            }
            out.push(FaultFamily {
                bearing: b.name.clone(),
                kind,
                fundamental_hz: f0,
                modulation_hz: fm,
                lines,
            });
        }
    }
    out
}
