//! Hertz point contact of a ball on a raceway: complete elliptic integrals, ellipticity and
//! the load–deflection constant K of `Q = K·δ^{3/2}` (oracles.md D3).
//!
//! ```text
//! curvature sums    1/R_x, 1/R_y (rolling and transverse planes), Σρ = 1/R_x + 1/R_y, R = 1/Σρ
//! curvature diff.   F(ρ) = (1/R_x − 1/R_y)/Σρ            (Harris's F(ρ); R_y ≥ R_x)
//! ellipticity κ     F(ρ) = 1 − 2/(κ² − 1)·(𝒦(m)/ℰ(m) − 1),   m = 1 − 1/κ²
//! contact constant  K = π·√(2/9)·κ·E′·√(ℰR/𝒦³)  N/m^1.5,   E′ = E/(1 − ν²)
//! series (in, out)  K_n = [K_i^{−2/3} + K_o^{−2/3}]^{−3/2}
//! ```
//!
//! 𝒦 and ℰ are the complete elliptic integrals of the first and second kind with parameter m
//! (scipy's `ellipk(m)`, `ellipe(m)`), computed here by the arithmetic–geometric mean
//! (Abramowitz & Stegun 17.6), which converges quadratically to machine precision in ≤ 8
//! steps for the m < 1 − 10⁻¹² that bearing contacts need; the ellipticity equation is solved
//! exactly by bisection in ln κ. Both are a few lines, so no special-function crate is pulled
//! in. The Hamrock–Brewe (1983) closed forms are kept as a cross-check.
//!
//! References: Harris & Kotzalas, *Rolling Bearing Analysis* (5th ed., 2007) ch. 6;
//! Hamrock & Dowson, *Ball Bearing Lubrication* (1981); Hamrock & Brewe, *J. Lubr. Technol.*
//! 105 (1983) 171–177; ISO/TS 16281.

use crate::{Error, Result};

/// The complete elliptic integrals (𝒦(m), ℰ(m)) of the first and second kind, parameter
/// `m = k²` in [0, 1), by the arithmetic–geometric mean.
///
/// ```text
/// a₀ = 1, b₀ = √(1 − m), c₀ = √m;  a_{n+1} = (a_n + b_n)/2, b_{n+1} = √(a_n b_n), c_{n+1} = (a_n − b_n)/2
/// 𝒦 = π/(2 a_∞),   ℰ = 𝒦·(1 − Σ_{n≥0} 2^{n−1} c_n²)
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] (`m`) unless `0 ≤ m < 1`.
///
/// ```
/// use gearscope::sim::bearing::hertz::ellipk_ellipe;
/// let (k, e) = ellipk_ellipe(0.5).unwrap();
/// // scipy.special.ellipk(0.5), ellipe(0.5)
/// assert!((k - 1.854_074_677_301_372).abs() < 1e-14);
/// assert!((e - 1.350_643_881_047_675_5).abs() < 1e-14);
/// ```
pub fn ellipk_ellipe(m: f64) -> Result<(f64, f64)> {
    if !(m.is_finite() && (0.0..1.0).contains(&m)) {
        return Err(Error::invalid("m", format!("must be in [0, 1), got {m}")));
    }
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut c = m.sqrt();
    let mut sum = 0.5 * m;
    let mut power = 0.5;
    for _ in 0..64 {
        let an = 0.5 * (a + b);
        // c_{n+1} = (a_n − b_n)/2 = c_n²/(4 a_{n+1}), free of the cancellation in a_n − b_n
        c = c * c / (4.0 * an);
        b = (a * b).sqrt();
        a = an;
        power *= 2.0;
        let term = power * c * c;
        sum += term;
        if term <= 1e-18 * sum.max(f64::MIN_POSITIVE) || c == 0.0 {
            break;
        }
    }
    let k = std::f64::consts::PI / (2.0 * a);
    Ok((k, k * (1.0 - sum)))
}

/// The ellipticity of a Hertz contact and its two elliptic integrals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipticity {
    /// κ = a/b ≥ 1, semi-axis ratio of the contact ellipse (transverse / rolling).
    pub kappa: f64,
    /// 𝒦(m), complete elliptic integral of the first kind, m = 1 − 1/κ².
    pub ellipk: f64,
    /// ℰ(m), complete elliptic integral of the second kind.
    pub ellipe: f64,
}

fn ellipticity_residual(ln_kappa: f64, f_rho: f64) -> f64 {
    let k2 = (2.0 * ln_kappa).exp();
    let m = 1.0 - 1.0 / k2;
    // m < 1 holds for κ ≤ 1e4 (the bracket); ellipk_ellipe cannot fail here.
    let (kk, ee) = ellipk_ellipe(m).unwrap_or((f64::NAN, f64::NAN));
    1.0 - 2.0 / (k2 - 1.0) * (kk / ee - 1.0) - f_rho
}

/// The exact ellipticity κ for a curvature difference F(ρ) ∈ [0, 1): the root of
///
/// ```text
/// F(ρ) = 1 − 2/(κ² − 1)·(𝒦(m)/ℰ(m) − 1),   m = 1 − 1/κ²
/// ```
///
/// by bisection in ln κ on [0, ln 10⁴] to full precision (κ ≤ 10⁴ covers R_y/R_x up to
/// ~10⁶). F(ρ) = 0 (sphere on sphere) gives κ = 1, 𝒦 = ℰ = π/2.
///
/// # Errors
/// [`Error::InvalidParameter`] (`f_rho`) unless 0 ≤ F(ρ) < 1 and the root lies in the bracket.
///
/// ```
/// use gearscope::sim::bearing::hertz::ellipticity;
/// // R_y/R_x = 20: F(ρ) = 19/21; scipy brentq on the same equation gives κ = 6.928680964357236
/// let e = ellipticity(19.0 / 21.0).unwrap();
/// assert!((e.kappa - 6.928_680_964_357_236).abs() < 1e-10);
/// ```
pub fn ellipticity(f_rho: f64) -> Result<Ellipticity> {
    if !(f_rho.is_finite() && (0.0..1.0).contains(&f_rho)) {
        return Err(Error::invalid(
            "f_rho",
            format!("curvature difference must be in [0, 1), got {f_rho}"),
        ));
    }
    if f_rho < 1e-12 {
        let h = std::f64::consts::FRAC_PI_2;
        return Ok(Ellipticity {
            kappa: 1.0,
            ellipk: h,
            ellipe: h,
        });
    }
    let (mut lo, mut hi) = (1e-9_f64, 1e4_f64.ln());
    if ellipticity_residual(hi, f_rho) < 0.0 {
        return Err(Error::invalid(
            "f_rho",
            format!("curvature difference {f_rho} needs an ellipticity above 1e4"),
        ));
    }
    while hi - lo > 1e-15 * hi {
        let mid = 0.5 * (lo + hi);
        if ellipticity_residual(mid, f_rho) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let kappa = (0.5 * (lo + hi)).exp();
    let (ellipk, ellipe) = ellipk_ellipe(1.0 - 1.0 / (kappa * kappa))?;
    Ok(Ellipticity {
        kappa,
        ellipk,
        ellipe,
    })
}

/// The Hamrock–Brewe (1983) closed-form approximations for effective radii `r_x`, `r_y` (m;
/// the larger is taken as R_y), accurate to a few per cent (a cross-check of [`ellipticity`]:
/// κ within 4 % for 1.5 ≤ R_y/R_x ≤ 60, worst near both ends; 𝒦, ℰ within 1 %).
///
/// ```text
/// κ ≈ 1.0339 (R_y/R_x)^0.636,  ℰ ≈ 1.0003 + 0.5968 R_x/R_y,  𝒦 ≈ 1.5277 + 0.6023 ln(R_y/R_x)
/// ```
///
/// # Errors
/// [`Error::InvalidParameter`] (`r_x` / `r_y`) unless both are finite and > 0.
///
/// ```
/// use gearscope::sim::bearing::hertz::{ellipticity, ellipticity_hamrock_brewe};
/// let (rx, ry) = (1.0, 20.0);
/// let approx = ellipticity_hamrock_brewe(rx, ry).unwrap();
/// let exact = ellipticity((1.0 / rx - 1.0 / ry) / (1.0 / rx + 1.0 / ry)).unwrap();
/// assert!((approx.kappa / exact.kappa - 1.0).abs() < 0.03);
/// ```
pub fn ellipticity_hamrock_brewe(r_x: f64, r_y: f64) -> Result<Ellipticity> {
    for (name, v) in [("r_x", r_x), ("r_y", r_y)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::invalid(
                name,
                format!("must be finite and > 0, got {v}"),
            ));
        }
    }
    let ratio = r_x.max(r_y) / r_x.min(r_y);
    Ok(Ellipticity {
        kappa: 1.0339 * ratio.powf(0.636),
        ellipe: 1.0003 + 0.5968 / ratio,
        ellipk: 1.5277 + 0.6023 * ratio.ln(),
    })
}

/// One Hertz point contact: its curvature data, ellipticity and constant K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Curvature sum in the rolling plane 1/R_x, 1/m.
    pub inv_r_x: f64,
    /// Curvature sum in the transverse plane 1/R_y, 1/m.
    pub inv_r_y: f64,
    /// Σρ = 1/R_x + 1/R_y, 1/m.
    pub sum_rho: f64,
    /// Curvature difference F(ρ) = |1/R_x − 1/R_y|/Σρ.
    pub f_rho: f64,
    /// Exact ellipticity and elliptic integrals.
    pub ellipticity: Ellipticity,
    /// Contact constant K of `Q = K δ^{3/2}`, N/m^1.5.
    pub k: f64,
}

impl HertzContact {
    /// The contact of two bodies with curvature sums `inv_r_x`, `inv_r_y` (1/m, both > 0 for
    /// a ball in a conforming groove) and effective modulus `e_eff` = E/(1 − ν²) (Pa, equal
    /// materials).
    ///
    /// ```text
    /// K = π·√(2/9)·κ·E′·√(ℰ/(Σρ·𝒦³))
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `inv_r_x`, `inv_r_y` or `e_eff` unless finite and > 0.
    ///
    /// ```
    /// use gearscope::sim::bearing::hertz::HertzContact;
    /// // two equal steel spheres of radius 10 mm: κ = 1 and K = (4/3)·E*·√(R_eff) with
    /// // E* = E′/2 and R_eff = 5 mm (Johnson, Contact Mechanics §4.2)
    /// let e_eff = 2.0e11 / (1.0 - 0.09);
    /// let c = HertzContact::from_curvatures(200.0, 200.0, e_eff).unwrap();
    /// let johnson = 4.0 / 3.0 * (e_eff / 2.0) * 0.005_f64.sqrt();
    /// assert!((c.k / johnson - 1.0).abs() < 1e-12);
    /// ```
    pub fn from_curvatures(inv_r_x: f64, inv_r_y: f64, e_eff: f64) -> Result<HertzContact> {
        for (name, v) in [("inv_r_x", inv_r_x), ("inv_r_y", inv_r_y), ("e_eff", e_eff)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
        let sum_rho = inv_r_x + inv_r_y;
        let f_rho = (inv_r_x - inv_r_y).abs() / sum_rho;
        let el = ellipticity(f_rho)?;
        let k = std::f64::consts::PI
            * (2.0_f64 / 9.0).sqrt()
            * el.kappa
            * e_eff
            * (el.ellipe / (sum_rho * el.ellipk.powi(3))).sqrt();
        Ok(HertzContact {
            inv_r_x,
            inv_r_y,
            sum_rho,
            f_rho,
            ellipticity: el,
            k,
        })
    }
}

/// Series combination of the inner and outer contacts of one ball (same load through both):
///
/// ```text
/// δ = (Q/K_i)^{2/3} + (Q/K_o)^{2/3} = (Q/K_n)^{2/3}  ⇒  K_n = [K_i^{−2/3} + K_o^{−2/3}]^{−3/2}
/// ```
///
/// ```
/// let k = gearscope::sim::bearing::hertz::series_stiffness(1e10, 1e10);
/// assert!((k / (1e10 / 2f64.powf(1.5)) - 1.0).abs() < 1e-12);
/// ```
pub fn series_stiffness(k_inner: f64, k_outer: f64) -> f64 {
    (k_inner.powf(-2.0 / 3.0) + k_outer.powf(-2.0 / 3.0)).powf(-1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_at_known_points() {
        let (k, e) = ellipk_ellipe(0.0).unwrap();
        assert!((k - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((e - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // scipy.special.ellipk(0.99), ellipe(0.99)
        let (k, e) = ellipk_ellipe(0.99).unwrap();
        assert!((k - 3.695_637_362_989_874_7).abs() < 1e-13, "{k}");
        assert!((e - 1.015_993_545_025_224).abs() < 1e-13, "{e}");
        // Legendre's relation with m' = 1 − m: E K' + E' K − K K' = π/2
        let m = 0.3;
        let (k1, e1) = ellipk_ellipe(m).unwrap();
        let (k2, e2) = ellipk_ellipe(1.0 - m).unwrap();
        assert!((e1 * k2 + e2 * k1 - k1 * k2 - std::f64::consts::FRAC_PI_2).abs() < 1e-14);
        assert!(ellipk_ellipe(1.0).is_err() && ellipk_ellipe(-0.1).is_err());
    }

    #[test]
    fn exact_ellipticity_satisfies_its_equation_and_matches_hamrock_brewe() {
        for ratio in [1.5, 5.0, 20.0, 60.0] {
            let f = (ratio - 1.0) / (ratio + 1.0);
            let e = ellipticity(f).unwrap();
            let m = 1.0 - 1.0 / (e.kappa * e.kappa);
            let lhs = 1.0 - 2.0 / (e.kappa * e.kappa - 1.0) * (e.ellipk / e.ellipe - 1.0);
            assert!((lhs - f).abs() < 1e-12, "ratio {ratio}");
            let (k, _) = ellipk_ellipe(m).unwrap();
            assert_eq!(k, e.ellipk);
            let hb = ellipticity_hamrock_brewe(1.0, ratio).unwrap();
            // scipy (brentq + ellipk/ellipe) gives κ errors +2.1 %, −0.44 %, +0.30 %, +3.9 %
            // for these ratios, 𝒦 and ℰ errors below 1 %
            assert!((hb.kappa / e.kappa - 1.0).abs() < 0.045, "ratio {ratio}");
            assert!((hb.ellipk / e.ellipk - 1.0).abs() < 0.011, "ratio {ratio}");
            assert!((hb.ellipe / e.ellipe - 1.0).abs() < 0.006, "ratio {ratio}");
        }
        assert!(ellipticity(1.0).is_err() && ellipticity(f64::NAN).is_err());
    }
}
