//! Tooth compliances by the potential-energy method (oracles C1, C2).
//!
//! External teeth: the Yang & Lin (1987) / Tian (2004) non-uniform cantilever from the base
//! circle, with α the integration variable from the contact point (−α1) to the base circle
//! (α2); E Young's modulus, ν Poisson's ratio, L face width, T the section thickness
//! (2h healthy, see [`super::crack`] and [`super::wear`] for the modified sections):
//!
//! ```text
//! h(α)   = r_b [sin α + (α2 − α) cos α]                 half-thickness
//! dx     = r_b (α2 − α) cos α dα
//! M/F    = r_b {1 + cos α1 [(α2 − α) sin α − cos α]}
//! 1/k_b  = ∫ 12 (M/F)² dx / (E L T³)        → 3{…}²(α2−α)cos α / (2EL[…]³) dα  when T = 2h
//! 1/k_s  = ∫ 2.4(1+ν) cos²α1 dx / (E L T)   → 1.2(1+ν)(α2−α)cos α cos²α1 / (EL[…]) dα
//! 1/k_a  = ∫ sin²α1 dx / (E L T)            → (α2−α)cos α sin²α1 / (2EL[…]) dα
//! 1/k_h  = 4(1 − ν²)/(π E L)                (Hertz, both gears of the same material)
//! α1     = t_c − α2,   t_c = contact roll angle = tan(contact pressure angle)
//! ```
//!
//! Integrals: adaptive 8-point Gauss–Legendre, relative accuracy 1e-9, split at every
//! discontinuity of the section (crack boundary, wear kinks).
//!
//! Internal (ring) teeth: **rack approximation**. The ring tooth is treated as the
//! straight-sided trapezoidal tooth of the basic rack (the Z → ∞ limit of the involute,
//! the limit the internal tooth tends to, and the common simplification for ring teeth in
//! lumped planetary models), clamped at the ring's root circle and loaded at the contact
//! height y_c = r_f − r_c at the constant rack pressure angle α0:
//!
//! ```text
//! h(y)  = s/2 + (d − y) tan α0       s/2 = m(π/4 + x tan α0),  d = r_f − r (dedendum)
//! M/F   = cos α0 (y_c − y) − sin α0 h(y_c),   dx = dy,   y ∈ [0, y_c]
//! ```
//!
//! with the same three energy integrands. A real internal tooth is thicker at its root than
//! the rack (concave flank), so this slightly underestimates the ring tooth's stiffness; the
//! ring tooth is the stiffest member of a planet–ring pair either way. The Sainsot fillet
//! term is fitted for external gears only and is not applied to the ring (rigid rim).
//!
//! Fillet foundation (oracle C2, Sainsot, Velex & Duverger 2004):
//!
//! ```text
//! 1/k_f = cos²α_m/(E L) · { L*(u_f/S_f)² + M*(u_f/S_f) + P*(1 + Q* tan²α_m) }
//! X*    = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F,     h_f = r_f / r_int
//! α_m   = α1,   u_f = r_b/cos α1 − r_f,   S_f = 2 r_f θ_f,
//! θ_f   = α2 if r_f ≤ r_b, else the involute half-angle at r_f
//! ```

use super::crack::{cracked_thickness, RootCrack};
use super::geometry::{inv, Gear, GearKind, Material};
use super::quadrature::integrate;
use super::wear::WearProfile;
use crate::{Error, Result};

const RTOL: f64 = 1e-9;

/// Hertz contact compliance `1/k_h = 4(1 − ν²)/(π E L)`, m/N (`face_width_m` in m).
pub fn hertz_compliance(material: &Material, face_width_m: f64) -> f64 {
    4.0 * (1.0 - material.poisson_ratio.powi(2))
        / (std::f64::consts::PI * material.youngs_modulus_pa * face_width_m)
}

/// The compliances of one tooth at one contact position, m/N.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ToothCompliance {
    /// Bending 1/k_b.
    pub bending: f64,
    /// Shear 1/k_s.
    pub shear: f64,
    /// Axial compression 1/k_a.
    pub axial: f64,
    /// Fillet foundation 1/k_f (0 when not modelled).
    pub fillet: f64,
}

impl ToothCompliance {
    /// Sum of the four compliances, m/N.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.fillet
    }
}

/// Local modifications of a tooth: a root crack and/or flank wear.
#[derive(Debug, Clone, Copy, Default)]
pub struct ToothState<'a> {
    /// Root crack on this tooth.
    pub crack: Option<&'a RootCrack>,
    /// Wear of this tooth's loaded flank.
    pub wear: Option<&'a WearProfile>,
}

/// Sainsot coefficients `[L*, M*, P*, Q*]` at `h_f = r_f/r_int` and `θ_f` (rad) (oracle C2).
pub fn sainsot_coefficients(h_f: f64, theta_f: f64) -> [f64; 4] {
    const T: [[f64; 6]; 4] = [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [
            -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
        ],
    ];
    let mut out = [0.0; 4];
    for (o, c) in out.iter_mut().zip(T.iter()) {
        *o = c[0] / theta_f.powi(2)
            + c[1] * h_f * h_f
            + c[2] * h_f / theta_f
            + c[3] / theta_f
            + c[4] * h_f
            + c[5];
    }
    out
}

/// Root half-angle θ_f of an external gear, rad (see module docs).
pub fn root_half_angle(gear: &Gear) -> f64 {
    let (rf, rb) = (gear.root_radius(), gear.base_radius());
    if rf <= rb {
        gear.half_base_angle()
    } else {
        gear.half_base_angle() - inv((rb / rf).acos())
    }
}

/// Sainsot fillet-foundation compliance of an external tooth loaded at roll angle `t_c`
/// (rad), m/N (module docs formula). `face_width_m` in m.
pub fn fillet_compliance(gear: &Gear, material: &Material, face_width_m: f64, t_c: f64) -> f64 {
    let a1 = t_c - gear.half_base_angle();
    let rf = gear.root_radius();
    let theta_f = root_half_angle(gear);
    let h_f = rf / gear.fillet_inner_radius();
    let u_f = gear.base_radius() / a1.cos() - rf;
    let s_f = 2.0 * rf * theta_f;
    let [l, m, p, q] = sainsot_coefficients(h_f, theta_f);
    let r = u_f / s_f;
    a1.cos().powi(2) / (material.youngs_modulus_pa * face_width_m)
        * (l * r * r + m * r + p * (1.0 + q * a1.tan().powi(2)))
}

/// Validates the faults and drops zero-size ones, so that q = 0 and zero wear reproduce the
/// healthy integrals exactly (same panels, same nodes).
fn exact_zero<'a>(
    state: ToothState<'a>,
    _gear: &Gear,
    check: impl Fn(&RootCrack) -> Result<f64>,
) -> Result<ToothState<'a>> {
    if let Some(c) = state.crack {
        check(c)?;
    }
    Ok(ToothState {
        crack: state.crack.filter(|c| c.penetration() > 0.0),
        wear: state.wear.filter(|w| w.depth_m > 0.0),
    })
}

fn thickness_error(gear: &Gear) -> Error {
    Error::invalid(
        "wear depth",
        format!("removes the whole section of a {} tooth", gear.name),
    )
}

/// Bending, shear and axial compliances of an external involute tooth loaded at roll angle
/// `t_c` (rad) on its own profile, with optional crack/wear; plus the fillet term when
/// `fillet` is true. m/N.
///
/// # Errors
/// [`Error::InvalidParameter`] if the contact is not on the involute (`t_c ≤ 0`), the crack is
/// out of model ([`RootCrack::effective_root_half_thickness`]) or the wear removes a section.
pub fn external_tooth_compliance(
    gear: &Gear,
    material: &Material,
    face_width_m: f64,
    t_c: f64,
    state: ToothState<'_>,
    fillet: bool,
) -> Result<ToothCompliance> {
    let state = exact_zero(state, gear, |c| {
        c.effective_root_half_thickness(gear.base_radius() * gear.half_base_angle().sin())
    })?;
    if gear.kind != GearKind::External {
        return Err(Error::invalid(
            "gear",
            "external_tooth_compliance needs an external gear",
        ));
    }
    if t_c.is_nan() || t_c <= 0.0 {
        return Err(Error::invalid(
            "contact",
            format!("roll angle {t_c} rad is below the base circle"),
        ));
    }
    let (e, nu, l) = (
        material.youngs_modulus_pa,
        material.poisson_ratio,
        face_width_m,
    );
    let rb = gear.base_radius();
    let a2 = gear.half_base_angle();
    let a1 = t_c - a2;
    let lo = -a1;
    let h = |a: f64| rb * (a.sin() + (a2 - a) * a.cos());
    let h_q = match state.crack {
        Some(c) => Some(c.effective_root_half_thickness(rb * a2.sin())?),
        None => None,
    };
    // Breakpoints in α.
    let mut cuts = vec![lo, a2];
    if let Some(hq) = h_q {
        // h rises monotonically from the contact (α < 0) to α = 0; find h(α_q) = h_q there.
        if lo < 0.0 && h(lo) < hq {
            let (mut x0, mut x1) = (lo, 0.0f64);
            for _ in 0..200 {
                let xm = 0.5 * (x0 + x1);
                if h(xm) < hq {
                    x0 = xm
                } else {
                    x1 = xm
                }
            }
            cuts.push(0.5 * (x0 + x1));
        }
    }
    if let Some(w) = state.wear {
        for r in w.breakpoints() {
            cuts.push(a2 - r / rb);
        }
    }
    cuts.retain(|&c| c >= lo && c <= a2);
    cuts.sort_by(|x, y| x.total_cmp(y));
    cuts.dedup();
    let (ca, sa) = (a1.cos(), a1.sin());
    let wear_at = |a: f64| state.wear.map_or(0.0, |w| w.depth_at(rb * (a2 - a)));
    let sections = |a: f64| {
        let hh = h(a);
        let hw = wear_at(a);
        let t_bs = h_q.map_or(2.0 * hh, |q| cracked_thickness(hh, q)) - hw;
        let t_a = 2.0 * hh - hw;
        (t_bs, t_a)
    };
    let mut out = ToothCompliance::default();
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        // Evaluate inside the panel so the section rule of the panel applies at its ends too.
        let mid = |x: f64| x.clamp(a + 1e-15 * (b - a), b - 1e-15 * (b - a));
        out.bending += integrate(
            |x| {
                let x = mid(x);
                let (t, _) = sections(x);
                let m = rb * (1.0 + ca * ((a2 - x) * x.sin() - x.cos()));
                12.0 * m * m * rb * (a2 - x) * x.cos() / (e * l * t.powi(3))
            },
            a,
            b,
            RTOL,
        );
        out.shear += integrate(
            |x| {
                let x = mid(x);
                let (t, _) = sections(x);
                2.4 * (1.0 + nu) * ca * ca * rb * (a2 - x) * x.cos() / (e * l * t)
            },
            a,
            b,
            RTOL,
        );
        out.axial += integrate(
            |x| {
                let x = mid(x);
                let (_, t) = sections(x);
                sa * sa * rb * (a2 - x) * x.cos() / (e * l * t)
            },
            a,
            b,
            RTOL,
        );
    }
    if !(out.bending.is_finite() && out.shear.is_finite() && out.axial.is_finite())
        || out.bending < 0.0
    {
        return Err(thickness_error(gear));
    }
    if state.wear.is_some() {
        // A worn section of non-positive thickness makes an integrand change sign or blow up.
        let n = 64;
        for i in 0..=n {
            let x = lo + (a2 - lo) * i as f64 / n as f64;
            let (t, ta) = sections(x);
            if t <= 0.0 || ta <= 0.0 {
                return Err(thickness_error(gear));
            }
        }
    }
    if fillet {
        out.fillet = fillet_compliance(gear, material, face_width_m, t_c);
    }
    Ok(out)
}

/// Bending, shear and axial compliances of an internal (ring) tooth in the rack
/// approximation (module docs), loaded at radius `r_c` (m) on the ring. m/N. No fillet term.
///
/// # Errors
/// [`Error::InvalidParameter`] if `r_c` is outside the ring's tooth (tip to root), the crack
/// is out of model or the wear removes a section.
pub fn internal_tooth_compliance(
    gear: &Gear,
    material: &Material,
    face_width_m: f64,
    r_c: f64,
    state: ToothState<'_>,
) -> Result<ToothCompliance> {
    let h_root = gear.half_pitch_thickness()
        + (gear.root_radius() - gear.pitch_radius()) * gear.pressure_angle_rad.tan();
    let state = exact_zero(state, gear, |c| c.effective_root_half_thickness(h_root))?;
    if gear.kind != GearKind::Internal {
        return Err(Error::invalid(
            "gear",
            "internal_tooth_compliance needs a ring gear",
        ));
    }
    let (rf, ra) = (gear.root_radius(), gear.tip_radius());
    if !(r_c >= ra - 1e-12 && r_c <= rf) {
        return Err(Error::invalid(
            "contact",
            format!("radius {r_c} m is not on the ring tooth ({ra}..{rf} m)"),
        ));
    }
    let (e, nu, l) = (
        material.youngs_modulus_pa,
        material.poisson_ratio,
        face_width_m,
    );
    let a0 = gear.pressure_angle_rad;
    let (ca, sa, ta) = (a0.cos(), a0.sin(), a0.tan());
    let d = rf - gear.pitch_radius();
    let s2 = gear.half_pitch_thickness();
    let h = |y: f64| s2 + (d - y) * ta;
    let yc = rf - r_c;
    let hc = h(yc);
    let h_q = match state.crack {
        Some(c) => Some(c.effective_root_half_thickness(h(0.0))?),
        None => None,
    };
    let rb = gear.base_radius();
    let roll = |y: f64| ((rf - y).powi(2) - rb * rb).max(0.0).sqrt();
    let mut cuts = vec![0.0, yc];
    if let Some(c) = state.crack {
        cuts.push(c.penetration() / ta);
    }
    if let Some(w) = state.wear {
        for r in w.breakpoints() {
            cuts.push(rf - (r * r + rb * rb).sqrt());
        }
    }
    cuts.retain(|&c| (0.0..=yc).contains(&c));
    cuts.sort_by(|x, y| x.total_cmp(y));
    cuts.dedup();
    let sections = |y: f64| {
        let hh = h(y);
        let hw = state.wear.map_or(0.0, |w| w.depth_at(roll(y)));
        (
            h_q.map_or(2.0 * hh, |q| cracked_thickness(hh, q)) - hw,
            2.0 * hh - hw,
        )
    };
    let mut out = ToothCompliance::default();
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = |x: f64| x.clamp(a + 1e-15 * (b - a), b - 1e-15 * (b - a));
        out.bending += integrate(
            |y| {
                let y = mid(y);
                let (t, _) = sections(y);
                let m = ca * (yc - y) - sa * hc;
                12.0 * m * m / (e * l * t.powi(3))
            },
            a,
            b,
            RTOL,
        );
        out.shear += integrate(
            |y| 2.4 * (1.0 + nu) * ca * ca / (e * l * sections(mid(y)).0),
            a,
            b,
            RTOL,
        );
        out.axial += integrate(|y| sa * sa / (e * l * sections(mid(y)).1), a, b, RTOL);
    }
    if state.wear.is_some() {
        let n = 64;
        for i in 0..=n {
            let (t, t2) = sections(yc * i as f64 / n as f64);
            if t <= 0.0 || t2 <= 0.0 {
                return Err(thickness_error(gear));
            }
        }
    }
    if !(out.bending.is_finite() && out.shear.is_finite() && out.axial.is_finite()) {
        return Err(thickness_error(gear));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pinion() -> Gear {
        Gear::external("pinion", 19, 3.2e-3, 20f64.to_radians())
    }

    #[test]
    fn hertz_value_c1() {
        // Oracle C1 [D]: k_h = 2.8557e9 N/m for L = 16 mm.
        let k = 1.0 / hertz_compliance(&Material::default(), 0.016);
        assert!((k / 2.8557e9 - 1.0).abs() < 1e-4, "{k}");
    }

    #[test]
    fn integrand_limits_at_base_circle() {
        // Oracle C1 (a): contact at the base circle (α1 = −α2, t_c → 0) gives zero
        // bending, shear and axial compliance (empty integration interval).
        let g = pinion();
        let c = external_tooth_compliance(
            &g,
            &Material::default(),
            0.016,
            1e-12,
            ToothState::default(),
            false,
        )
        .unwrap();
        assert!(
            c.bending.abs() < 1e-25 && c.shear.abs() < 1e-20 && c.axial.abs() < 1e-20,
            "{c:?}"
        );
    }

    #[test]
    fn compliance_grows_towards_the_tip() {
        let g = pinion();
        let m = Material::default();
        let mut last = 0.0;
        for i in 1..10 {
            let t = 0.1 + 0.05 * i as f64;
            let c =
                external_tooth_compliance(&g, &m, 0.016, t, ToothState::default(), true).unwrap();
            assert!(c.total() > last);
            last = c.total();
        }
    }

    #[test]
    fn sainsot_polynomial_by_hand() {
        // Oracle C2: X* = A/θ² + B h² + C h/θ + D/θ + E h + F at h_f = 1.5, θ_f = 0.1.
        let (h, t) = (1.5f64, 0.1f64);
        let l = -5.574e-5 / (t * t) - 1.9986e-3 * h * h - 2.3015e-4 * h / t
            + 4.7702e-3 / t
            + 0.0271 * h
            + 6.8045;
        let got = sainsot_coefficients(h, t);
        assert!((got[0] - l).abs() < 1e-12);
        // Hand arithmetic: −0.005574 − 0.00449685 − 0.00345225 + 0.047702 + 0.04065 + 6.8045
        assert!((got[0] - 6.87932890).abs() < 1e-7, "{}", got[0]);
        // Q*: −0.0062042 + 0.020450025 − 0.0061446 + 0.078297 − 0.2208 + 0.6904
        assert!((got[3] - 0.55599822).abs() < 1e-7, "{}", got[3]);
    }
}
