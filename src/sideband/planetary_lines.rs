//! The healthy fixed-sensor line set of a planetary stage (oracles.md B3; McFadden & Smith
//! 1985).

use serde::Serialize;

use crate::gearbox::PlanetaryKinematics;
use crate::{Error, Result};

/// One candidate line l·fm + k·|fc| of a planetary stage seen by a housing-fixed sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExpectedLine {
    /// Mesh harmonic l (≥ 1).
    pub l: u32,
    /// Carrier-order offset k.
    pub k: i32,
    /// Frequency l·fm + k·|fc|, Hz.
    pub hz: f64,
    /// Whether a healthy set shows this line.
    pub expected: bool,
}

/// The B3 line rule of one planetary stage, to classify measured lines.
///
/// ```text
/// line (l, k) at f = l·fm + k·|fc|     (= (l·Zr + k)·|fc| with the ring fixed)
/// equal spacing:   expected ⇔ N | (l·Zr + k)
/// unequal spacing: every k expected
/// ```
///
/// The rule follows from summing N identical planet signals g(θc + ψn) whose ring-mesh
/// phase is Zr·ψn: Σn e^{i(k + l·Zr)ψn} vanishes unless N | (k + l·Zr). It holds for any
/// fixed member with `|fc|` the carrier's absolute (housing-frame) speed; with the carrier
/// fixed (`fc = 0`) all lines of harmonic l collapse onto l·fm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanetaryLineModel {
    /// Mesh frequency fm, Hz.
    pub mesh_hz: f64,
    /// Carrier absolute speed |fc|, Hz.
    pub carrier_hz: f64,
    /// Ring teeth Zr.
    pub ring_teeth: u32,
    /// Number of planets N.
    pub planets: u32,
    /// Equal planet spacing.
    pub equal_spacing: bool,
}

impl PlanetaryLineModel {
    /// The model of `stage` with ring teeth `zr`, `n` planets, equal or unequal spacing.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error) naming `zr` or `n` when zero.
    ///
    /// ```
    /// use gearscope::gearbox::{preset, Kinematics, StageKinematics};
    /// use gearscope::sideband::PlanetaryLineModel;
    /// let k = Kinematics::compute(&preset("xiao2020").unwrap(), 1000.0 / 60.0).unwrap();
    /// let StageKinematics::Planetary(p) = &k.stages[0] else { panic!() };
    /// let m = PlanetaryLineModel::new(p, 71, 3, true).unwrap();
    /// assert!(m.is_expected(1, 1) && !m.is_expected(1, 0));
    /// assert!((m.hz(1, 1) - 339.394).abs() < 1e-3);
    /// ```
    pub fn new(
        stage: &PlanetaryKinematics,
        zr: u32,
        n: u32,
        equal: bool,
    ) -> Result<PlanetaryLineModel> {
        if zr == 0 {
            return Err(Error::invalid("zr", "ring teeth must be ≥ 1"));
        }
        if n == 0 {
            return Err(Error::invalid("n", "number of planets must be ≥ 1"));
        }
        Ok(PlanetaryLineModel {
            mesh_hz: stage.mesh_hz,
            carrier_hz: stage.carrier_hz.abs(),
            ring_teeth: zr,
            planets: n,
            equal_spacing: equal,
        })
    }

    /// Whether line (l, k) is expected in a healthy signal (see the type docs).
    pub fn is_expected(&self, l: u32, k: i32) -> bool {
        !self.equal_spacing
            || (l as i64 * self.ring_teeth as i64 + k as i64).rem_euclid(self.planets as i64) == 0
    }

    /// Frequency l·fm + k·|fc|, Hz.
    pub fn hz(&self, l: u32, k: i32) -> f64 {
        l as f64 * self.mesh_hz + k as f64 * self.carrier_hz
    }

    /// Classifies a measured line near harmonic l: the nearest carrier-order offset
    /// k = round((f − l·fm)/|fc|) and whether it is expected. A line farther than `tol_hz`
    /// from every l·fm + k·|fc| is not part of the healthy set (unexpected). `None` for
    /// `fc = 0` (star arrangement: no planet-pass lines).
    pub fn classify(&self, l: u32, hz: f64, tol_hz: f64) -> Option<(i32, bool)> {
        if !(self.carrier_hz.is_finite() && self.carrier_hz > 0.0 && hz.is_finite()) {
            return None;
        }
        let kf = ((hz - l as f64 * self.mesh_hz) / self.carrier_hz).round();
        if kf.abs() > i32::MAX as f64 {
            return None;
        }
        let k = kf as i32;
        let on_grid = (hz - self.hz(l, k)).abs() <= tol_hz;
        Some((k, on_grid && self.is_expected(l, k)))
    }
}

/// The healthy fixed-sensor line set of a planetary stage: every (l, k) with
/// `1 ≤ l ≤ l_max`, `|k| ≤ k_max`, its frequency and whether it is expected.
///
/// ```text
/// f(l, k) = l·fm + k·|fc|;   expected ⇔ N | (l·Zr + k)   (equal spacing; unequal: all k)
/// ```
///
/// Reference: oracles.md B3 (McFadden & Smith 1985, Inalpolat & Kahraman 2009).
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `zr`, `n` or `l_max` when zero.
///
/// ```
/// use gearscope::gearbox::{preset, Kinematics, StageKinematics};
/// use gearscope::sideband::expected_lines;
/// let k = Kinematics::compute(&preset("xiao2020").unwrap(), 1000.0 / 60.0).unwrap();
/// let StageKinematics::Planetary(p) = &k.stages[0] else { panic!() };
/// let lines = expected_lines(p, 71, 3, true, 1, 3).unwrap();
/// let fm = lines.iter().find(|x| x.k == 0).unwrap();
/// assert!(!fm.expected && (fm.hz - 334.680).abs() < 1e-3);
/// ```
pub fn expected_lines(
    stage: &PlanetaryKinematics,
    zr: u32,
    n: u32,
    equal: bool,
    l_max: u32,
    k_max: u32,
) -> Result<Vec<ExpectedLine>> {
    if l_max == 0 {
        return Err(Error::invalid("l_max", "must be ≥ 1"));
    }
    let m = PlanetaryLineModel::new(stage, zr, n, equal)?;
    let km = k_max.min(i32::MAX as u32) as i32;
    Ok((1..=l_max)
        .flat_map(|l| {
            (-km..=km).map(move |k| ExpectedLine {
                l,
                k,
                hz: m.hz(l, k),
                expected: m.is_expected(l, k),
            })
        })
        .collect())
}

/// The dominant expected line of harmonic l and its partner on the other side of l·fm
/// (oracles.md B3): the smallest |k| with N | (l·Zr + k) (the upper one on a tie), and its
/// partner `k − N` (k > 0), `k + N` (k < 0) or `−N` (k = 0, in-phase meshes).
///
/// ```text
/// r = l·Zr mod N;  k_dom = −r if r ≤ N/2 (strictly less on a tie→upper) else N − r
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`](crate::Error) naming `n` when zero.
///
/// ```
/// use gearscope::sideband::dominant_sidebands;
/// assert_eq!(dominant_sidebands(71, 3, 1).unwrap(), (1, -2)); // 72·fc and 69·fc
/// assert_eq!(dominant_sidebands(228, 5, 2).unwrap(), (-1, 4)); // 455·fc
/// ```
pub fn dominant_sidebands(zr: u32, n: u32, l: u32) -> Result<(i32, i32)> {
    if n == 0 {
        return Err(Error::invalid("n", "number of planets must be ≥ 1"));
    }
    let n = n as i64;
    let r = (l as i64 * zr as i64).rem_euclid(n);
    let k = if r == 0 {
        0
    } else if n - r <= r {
        n - r
    } else {
        -r
    };
    let partner = if k > 0 {
        k - n
    } else if k < 0 {
        k + n
    } else {
        -n
    };
    Ok((k as i32, partner as i32))
}
