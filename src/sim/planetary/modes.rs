//! Natural frequencies and mode types of the planetary model.
//!
//! At Ωc = 0 ([`modal_analysis`]), with the mean mesh stiffness:
//!
//! ```text
//! (K_b + K_m) φ = ω² M φ,   f = ω / 2π  (Hz),   φᵀ M φ = 1
//! ```
//!
//! Each mode is classified by its central-member parts (Lin & Parker 1999; oracles.md A3),
//! measured as mass-weighted fractions of the (unit) modal kinetic-energy norm:
//!
//! ```text
//! t = √(Σ_{j=c,r,s} m_j (x_j² + y_j²)),   r = √(Σ_{j=c,r,s} (I_j/r_j²) u_j²)
//! t < tol and r < tol → planet;  t < tol → rotational;  r < tol → translational;
//! otherwise mixed (e.g. unequal planet spacing)                       tol = 1e-6
//! ```
//!
//! For equally spaced identical planets LP99 prove: 6 rotational modes (multiplicity 1),
//! 6 translational (multiplicity 2) and 3 planet modes (multiplicity N − 3).
//!
//! At Ωc ≠ 0 ([`gyroscopic_frequencies`]) the quadratic problem of oracles.md A6 is solved in
//! state space with mass-normalised coordinates y = L ᵀq (M = LLᵀ):
//!
//! ```text
//! ÿ + Ωc G̃ ẏ + K̃ y = 0,   G̃ = L⁻¹ G L⁻ᵀ,   K̃ = L⁻¹ (K_b + K_m − Ωc² K_Ω) L⁻ᵀ
//! A = [[0, ω₀ I], [−K̃/ω₀, −Ωc G̃]]   (ω₀ scales the blocks),   λ(A) = ±iω
//! ```
//!
//! The gyroscopic term splits each translational pair (Cooley & Parker 2012).

use super::matrices::PlanetaryMatrices;
use super::params::PlanetaryParams;
use crate::linalg::{complex_eigenvalues, generalized_symmetric_eigen, DMatrix};
use crate::{Error, Result};
use serde::Serialize;

/// Relative tolerance for grouping frequencies into one multiple mode.
pub const GROUP_RTOL: f64 = 1e-6;
/// Threshold on the central-member energy fractions t, r for the classification.
pub const CLASSIFY_TOL: f64 = 1e-6;

/// The type of a mode (Lin & Parker 1999).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// Central members only rotate (multiplicity 1 for equal spacing).
    Rotational,
    /// Central members only translate (multiplicity 2 for equal spacing).
    Translational,
    /// Central members at rest (multiplicity N − 3 for equal spacing).
    Planet,
    /// None of the above (unequal spacing, or a group mixing types).
    Mixed,
}

impl ModeKind {
    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            ModeKind::Rotational => "rotational",
            ModeKind::Translational => "translational",
            ModeKind::Planet => "planet",
            ModeKind::Mixed => "mixed",
        }
    }
}

/// One mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Type.
    pub kind: ModeKind,
    /// Central-member translation fraction t (module docs), dimensionless.
    pub translation: f64,
    /// Central-member rotation fraction r (module docs), dimensionless.
    pub rotation: f64,
    /// M-normalised mode shape, in the coordinate order of [`super::matrices`] (m/√kg).
    pub shape: Vec<f64>,
}

/// A group of modes with equal frequencies (relative difference ≤ [`GROUP_RTOL`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeGroup {
    /// Mean frequency of the group, Hz.
    pub frequency_hz: f64,
    /// Type shared by all members ([`ModeKind::Mixed`] if they differ).
    pub kind: ModeKind,
    /// Number of modes.
    pub multiplicity: usize,
    /// Relative spread (f_max − f_min)/f_mean (0 for a single mode or at 0 Hz).
    pub spread: f64,
    /// Index of the group's first mode in [`Modes::modes`].
    pub first: usize,
}

/// Result of [`modal_analysis`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Modes {
    /// All 3(N + 3) modes, ascending frequency.
    pub modes: Vec<Mode>,
    /// The modes grouped by equal frequency, ascending.
    pub groups: Vec<ModeGroup>,
}

impl Modes {
    /// Frequencies of all modes, Hz, ascending.
    pub fn frequencies(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }

    /// Number of groups of the given kind.
    pub fn count(&self, kind: ModeKind) -> usize {
        self.groups.iter().filter(|g| g.kind == kind).count()
    }
}

/// Eigenvalues λ = ω² within rounding of zero (|λ| ≤ 1e-12·λ_max) are rigid-body modes.
fn to_hz(lambda: f64, lambda_max: f64) -> Result<f64> {
    let floor = 1e-12 * lambda_max.abs();
    if lambda < -floor {
        return Err(Error::Numerical {
            what: "planetary modal analysis".into(),
            reason: format!(
                "negative eigenvalue {lambda:e} (rad/s)^2: the stiffness matrix is not positive semidefinite"
            ),
        });
    }
    Ok(if lambda <= floor {
        0.0
    } else {
        lambda.sqrt() / (2.0 * std::f64::consts::PI)
    })
}

fn same_frequency(a: f64, b: f64, f_max: f64) -> bool {
    (a - b).abs() <= GROUP_RTOL * a.abs().max(b.abs()) + 1e-9 * f_max
}

/// Groups ascending frequencies (with kinds) into [`ModeGroup`]s.
fn group(modes: &[Mode]) -> Vec<ModeGroup> {
    let f_max = modes.last().map_or(0.0, |m| m.frequency_hz);
    let mut groups: Vec<ModeGroup> = Vec::new();
    let mut start = 0;
    for i in 1..=modes.len() {
        if i < modes.len()
            && same_frequency(modes[i - 1].frequency_hz, modes[i].frequency_hz, f_max)
        {
            continue;
        }
        let members = &modes[start..i];
        let lo = members[0].frequency_hz;
        let hi = members[members.len() - 1].frequency_hz;
        let mean = members.iter().map(|m| m.frequency_hz).sum::<f64>() / members.len() as f64;
        let kind = if members.iter().all(|m| m.kind == members[0].kind) {
            members[0].kind
        } else {
            ModeKind::Mixed
        };
        groups.push(ModeGroup {
            frequency_hz: mean,
            kind,
            multiplicity: members.len(),
            spread: if mean > 0.0 { (hi - lo) / mean } else { 0.0 },
            first: start,
        });
        start = i;
    }
    groups
}

/// Natural frequencies and mode types at Ωc = 0 with the mean mesh stiffness (module docs).
/// `p.carrier_speed` is ignored; see [`gyroscopic_frequencies`].
///
/// # Errors
/// As [`PlanetaryParams::validate`]; [`Error::Numerical`] if the eigenproblem fails or the
/// stiffness matrix is not positive semidefinite.
///
/// # Example
/// ```
/// use gearscope::sim::planetary::{modal_analysis, ModeKind, PlanetaryParams};
/// let modes = modal_analysis(&PlanetaryParams::lin_parker_1999(4)).unwrap();
/// assert_eq!(modes.count(ModeKind::Planet), 3); // oracles.md A3
/// let f = modes.groups.iter().find(|g| g.kind == ModeKind::Planet).unwrap().frequency_hz;
/// assert!((f - 1808.2).abs() < 0.5); // oracles.md A2
/// ```
pub fn modal_analysis(p: &PlanetaryParams) -> Result<Modes> {
    let mats = PlanetaryMatrices::new(p)?;
    let (lambda, x) = generalized_symmetric_eigen(&mats.mean_stiffness(), mats.mass())?;
    let lambda_max = lambda.last().copied().unwrap_or(0.0);
    let mass = mats.mass();
    let mut modes = Vec::with_capacity(lambda.len());
    for (c, &l) in lambda.iter().enumerate() {
        let shape: Vec<f64> = x.column(c).iter().copied().collect();
        let (mut t2, mut r2) = (0.0, 0.0);
        for body in 0..3 {
            let o = 3 * body;
            t2 += mass[(o, o)] * shape[o].powi(2) + mass[(o + 1, o + 1)] * shape[o + 1].powi(2);
            r2 += mass[(o + 2, o + 2)] * shape[o + 2].powi(2);
        }
        let (t, r) = (t2.sqrt(), r2.sqrt());
        let kind = match (t < CLASSIFY_TOL, r < CLASSIFY_TOL) {
            (true, true) => ModeKind::Planet,
            (true, false) => ModeKind::Rotational,
            (false, true) => ModeKind::Translational,
            (false, false) => ModeKind::Mixed,
        };
        modes.push(Mode {
            frequency_hz: to_hz(l, lambda_max)?,
            kind,
            translation: t,
            rotation: r,
            shape,
        });
    }
    let groups = group(&modes);
    Ok(Modes { modes, groups })
}

/// Natural frequencies (Hz, ascending, 3(N + 3) values) at carrier speed
/// `p.carrier_speed` (rad/s), including the gyroscopic and centripetal terms (module docs,
/// oracles.md A6). At Ωc = 0 they equal [`modal_analysis`]'s frequencies.
///
/// Each frequency is |Im λ|/2π of a conjugate pair of state-space eigenvalues; a pair with
/// Im λ ≈ 0 (rigid body, or divergence instability at very high speed) gives 0 Hz.
///
/// # Errors
/// As [`PlanetaryParams::validate`]; [`Error::Numerical`] if the eigenvalue iteration fails.
pub fn gyroscopic_frequencies(p: &PlanetaryParams) -> Result<Vec<f64>> {
    let mats = PlanetaryMatrices::new(p)?;
    let n = mats.dof();
    let omega = p.carrier_speed;
    // Diagonal M: L = L ᵀ = √M.
    let inv_sqrt: Vec<f64> = (0..n).map(|i| 1.0 / mats.mass()[(i, i)].sqrt()).collect();
    let scale =
        |a: &DMatrix<f64>| DMatrix::from_fn(n, n, |i, j| a[(i, j)] * inv_sqrt[i] * inv_sqrt[j]);
    let k = scale(&mats.effective_stiffness(omega));
    let g = scale(mats.gyroscopic());
    let w0 = (k.diagonal().amax()).sqrt().max(1.0);
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = w0;
        for j in 0..n {
            a[(n + i, j)] = -k[(i, j)] / w0;
            a[(n + i, n + j)] = -omega * g[(i, j)];
        }
    }
    let ev = complex_eigenvalues(&a)?;
    let mut im: Vec<f64> = ev.iter().map(|z| z.1.abs()).collect();
    im.sort_by(f64::total_cmp);
    let floor = 1e-6 * im.last().copied().unwrap_or(0.0);
    Ok(im
        .chunks(2)
        .map(|c| {
            let w = c.iter().sum::<f64>() / c.len() as f64;
            if w <= floor {
                0.0
            } else {
                w / (2.0 * std::f64::consts::PI)
            }
        })
        .collect())
}
