//! Time-varying mesh stiffness of one gear pair (oracle C1 combination rule).
//!
//! ```text
//! k_pair(s) = 1 / (1/k_h + Σ_{gears} (1/k_b + 1/k_s + 1/k_a + 1/k_f))   series, one tooth pair
//! k(θ)      = Σ_{pairs in contact} k_pair                               pairs in parallel
//! pair n in contact  ⇔  0 ≤ θ − n < εα,   contact at s = s_start + (θ − n) p_b
//! ```
//!
//! θ is the mesh angle in mesh cycles (one cycle = one base pitch of travel along the line of
//! action). Tooth pair n engages tooth `n mod z1` of gear 1 with tooth `n mod z2` of gear 2.
//! The curve spans one revolution of the faulted gear (lcm of the tooth counts if both gears
//! carry faults; gear 1 when healthy), so a cracked tooth shows once per revolution, during
//! εα mesh cycles.

use super::fault_spec::ToothFault;
use super::geometry::{GearKind, GearPair, Side};
use super::potential_energy::{
    external_tooth_compliance, hertz_compliance, internal_tooth_compliance, ToothState,
};
use super::wear::WearProfile;
use crate::{Error, Result};

/// A sampled mesh-stiffness curve over one revolution of the faulted gear.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshStiffness {
    /// Mesh angle of each sample, mesh cycles (`i / samples_per_mesh`).
    pub angle_mesh_cycles: Vec<f64>,
    /// Mesh stiffness, N/m.
    pub k: Vec<f64>,
    /// Number of tooth pairs in contact at each sample.
    pub pairs_in_contact: Vec<u8>,
    /// True where a cracked tooth is in contact.
    pub cracked_in_contact: Vec<bool>,
    /// No-load separation from wear along the line of action, m: the smallest `h_w1 + h_w2`
    /// over the pairs in contact (the transmission-error component the wear adds).
    pub wear_separation_m: Vec<f64>,
    /// Mean of `k`, N/m.
    pub mean: f64,
    /// Minimum of `k`, N/m.
    pub min: f64,
    /// Maximum of `k`, N/m.
    pub max: f64,
    /// Transverse contact ratio εα.
    pub contact_ratio: f64,
    /// Working pressure angle α_w, rad.
    pub working_pressure_angle_rad: f64,
    /// Period of the curve, mesh cycles (teeth of the gear whose revolution it spans).
    pub span_mesh_cycles: usize,
    /// Samples per mesh cycle.
    pub samples_per_mesh: usize,
}

impl MeshStiffness {
    /// Stiffness at mesh phase `mesh_phase` (mesh cycles, any real; periodic with
    /// `span_mesh_cycles`), N/m, by linear interpolation of the table. O(1).
    pub fn k_at(&self, mesh_phase: f64) -> f64 {
        self.sample(&self.k, mesh_phase)
    }

    /// No-load wear separation at mesh phase `mesh_phase` (mesh cycles), m — the
    /// transmission-error component of wear, interpolated like [`MeshStiffness::k_at`].
    pub fn wear_separation_at(&self, mesh_phase: f64) -> f64 {
        self.sample(&self.wear_separation_m, mesh_phase)
    }

    /// Periodic linear interpolation of a per-sample table. Hot in the time integration:
    /// written with integer arithmetic only (baseline x86-64 has no floor instruction, and
    /// `rem_euclid`/`floor` become library calls).
    fn sample(&self, v: &[f64], mesh_phase: f64) -> f64 {
        let n = v.len() as i64;
        let x = mesh_phase * self.samples_per_mesh as f64;
        let mut i = x as i64; // truncation toward zero
        if (i as f64) > x {
            i -= 1; // floor for negative x
        }
        let f = x - i as f64;
        // Power-of-two tables (a one-cycle band-limited table has 8192 samples): a mask
        // instead of a 64-bit division.
        let i0 = if n & (n - 1) == 0 {
            (i & (n - 1)) as usize
        } else {
            i.rem_euclid(n) as usize
        };
        if f < 1e-9 {
            // On a sample (up to rounding of the phase): return it exactly.
            return v[i0];
        }
        let i1 = if i0 + 1 == v.len() { 0 } else { i0 + 1 };
        if f > 1.0 - 1e-9 {
            return v[i1];
        }
        v[i0] * (1.0 - f) + v[i1] * f
    }

    /// The curve with its content above mesh harmonic `max_harmonic` removed, resampled to
    /// `out_samples_per_mesh` samples per mesh cycle by Fourier (zero-padding) interpolation.
    /// `k`, `wear_separation_m` and mean/min/max are updated; the pairs/cracked flags are
    /// re-sampled by nearest neighbour.
    ///
    /// Why: the potential-energy curve jumps where the number of pairs in contact changes, so
    /// its harmonics decay only as 1/n, and linear interpolation of a coarse table adds images
    /// at multiples of the table rate. A simulated signal sampled at `fs` would fold both back
    /// into the band (a real acquisition has an analogue anti-alias filter, and real contact
    /// transitions are smoothed by tooth deflection and tip relief). Truncating below the
    /// output Nyquist frequency and interpolating a fine, band-limited table removes them at the
    /// source. The table itself carries at most `samples_per_mesh/2 − 1` harmonics.
    ///
    /// ```text
    /// K[m] = Σ_i k[i] e^{−j2πmi/L},  L = span·spm;  keep |m| ≤ H·span,  H = min(max_harmonic, spm/2 − 1)
    /// k'[i'] = (1/L) Σ_m K[m] e^{+j2πmi'/L'},  L' = span·out_spm
    /// ```
    pub fn band_limited(&self, max_harmonic: f64, out_samples_per_mesh: usize) -> MeshStiffness {
        use rustfft::num_complex::Complex;
        let span = self.span_mesh_cycles;
        let h = max_harmonic
            .min(self.samples_per_mesh as f64 / 2.0 - 1.0)
            .max(0.0);
        let keep = (h * span as f64).floor() as usize;
        let out_spm = out_samples_per_mesh.max(self.samples_per_mesh);
        let (n, n_out) = (self.k.len(), span * out_spm);
        let mut planner = crate::spectral::Planner::new();
        let mut resample = |v: &[f64]| -> Vec<f64> {
            let mut buf: Vec<Complex<f64>> = v.iter().map(|&x| Complex::new(x, 0.0)).collect();
            planner.complex_forward(n).process(&mut buf);
            let mut out = vec![Complex::new(0.0, 0.0); n_out];
            for m in 0..=keep.min(n / 2) {
                out[m] = buf[m];
                if m > 0 {
                    out[n_out - m] = buf[n - m];
                }
            }
            planner.complex_inverse(n_out).process(&mut out);
            out.iter().map(|c| c.re / n as f64).collect()
        };
        let mut out = self.clone();
        out.k = resample(&self.k);
        out.wear_separation_m = if self.wear_separation_m.iter().any(|&w| w != 0.0) {
            resample(&self.wear_separation_m)
        } else {
            vec![0.0; n_out]
        };
        let nearest = |i: usize| (i * self.samples_per_mesh + out_spm / 2) / out_spm % n;
        out.pairs_in_contact = (0..n_out)
            .map(|i| self.pairs_in_contact[nearest(i)])
            .collect();
        out.cracked_in_contact = (0..n_out)
            .map(|i| self.cracked_in_contact[nearest(i)])
            .collect();
        out.angle_mesh_cycles = (0..n_out).map(|i| i as f64 / out_spm as f64).collect();
        out.samples_per_mesh = out_spm;
        out.min = out.k.iter().cloned().fold(f64::INFINITY, f64::min);
        out.max = out.k.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        out.mean = out.k.iter().sum::<f64>() / n_out as f64;
        out
    }

    /// The same curve over its shortest exact period: the smallest divisor d of
    /// `span_mesh_cycles` such that every per-sample table (`k`, `wear_separation_m`,
    /// `pairs_in_contact`, `cracked_in_contact`) repeats bit for bit after d mesh cycles.
    ///
    /// A curve without a crack is periodic in one mesh cycle (distributed wear is the same on
    /// every tooth, so every tooth pair gives the same compliance at the same contact
    /// position), while [`mesh_stiffness`] spans a full revolution of gear 1. The shorter table
    /// describes the same function of the mesh angle: [`MeshStiffness::k_at`] is unchanged at
    /// every angle, and [`MeshStiffness::band_limited`] keeps the same harmonics (a curve with
    /// period d has DFT lines only at multiples of span/d), with d·spm-point instead of
    /// span·spm-point transforms and a table that stays in cache during the time integration.
    /// `mean`, `min` and `max` are recomputed from the shorter table (equal up to summation
    /// rounding).
    ///
    /// ```
    /// use gearscope::sim::stiffness::{mesh_stiffness, Gear, GearPair};
    /// let a = 20f64.to_radians();
    /// let pair = GearPair::new(
    ///     Gear::external("pinion", 19, 3.2e-3, a),
    ///     Gear::external("gear", 48, 3.2e-3, a),
    ///     0.016,
    /// ).unwrap();
    /// let k = mesh_stiffness(&pair, &[], 64).unwrap();
    /// let p = k.shortest_period();
    /// assert_eq!((k.span_mesh_cycles, p.span_mesh_cycles), (19, 1));
    /// assert_eq!(p.k_at(7.3), k.k_at(7.3));
    /// ```
    pub fn shortest_period(&self) -> MeshStiffness {
        let spm = self.samples_per_mesh;
        let span = self.span_mesh_cycles;
        let n = self.k.len();
        if n != span * spm {
            return self.clone();
        }
        let repeats = |d: usize| {
            let p = d * spm;
            (p..n).all(|i| {
                self.k[i].to_bits() == self.k[i % p].to_bits()
                    && self.wear_separation_m[i].to_bits()
                        == self.wear_separation_m[i % p].to_bits()
                    && self.pairs_in_contact[i] == self.pairs_in_contact[i % p]
                    && self.cracked_in_contact[i] == self.cracked_in_contact[i % p]
            })
        };
        let Some(d) = (1..span).find(|&d| span.is_multiple_of(d) && repeats(d)) else {
            return self.clone();
        };
        let p = d * spm;
        let mut out = self.clone();
        out.k.truncate(p);
        out.wear_separation_m.truncate(p);
        out.pairs_in_contact.truncate(p);
        out.cracked_in_contact.truncate(p);
        out.angle_mesh_cycles.truncate(p);
        out.span_mesh_cycles = d;
        out.min = out.k.iter().cloned().fold(f64::INFINITY, f64::min);
        out.max = out.k.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        out.mean = out.k.iter().sum::<f64>() / p as f64;
        out
    }

    /// Mean transverse backlash increase from wear over the curve, m (C5):
    /// `mean(h_w1 + h_w2) / cos α_w`.
    pub fn mean_backlash_increase(&self) -> f64 {
        let m = self.wear_separation_m.iter().sum::<f64>() / self.wear_separation_m.len() as f64;
        m / self.working_pressure_angle_rad.cos()
    }
}

/// Stiffness loss of a faulty curve against the healthy one (same pair and sampling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessReduction {
    /// Largest relative reduction `max(1 − k_f/k_h)`, %.
    pub max_pct: f64,
    /// Reduction of the mean stiffness `1 − mean k_f / mean k_h`, %.
    pub mean_pct: f64,
    /// Mean of `1 − k_f/k_h` over the samples where a cracked tooth is in contact (over all
    /// samples when no crack), %.
    pub engaged_mean_pct: f64,
}

impl StiffnessReduction {
    /// Compares `faulty` with `healthy`, sample by sample at the faulty curve's angles
    /// (`healthy` is evaluated with [`MeshStiffness::k_at`], so its span may differ: a healthy
    /// curve is periodic in one mesh cycle).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the two curves have different `samples_per_mesh`.
    pub fn between(healthy: &MeshStiffness, faulty: &MeshStiffness) -> Result<Self> {
        if healthy.samples_per_mesh != faulty.samples_per_mesh {
            return Err(Error::invalid(
                "samples per mesh",
                format!(
                    "healthy has {}, faulty {}; compare curves sampled alike",
                    healthy.samples_per_mesh, faulty.samples_per_mesh
                ),
            ));
        }
        let r: Vec<f64> = faulty
            .angle_mesh_cycles
            .iter()
            .zip(&faulty.k)
            .map(|(&a, f)| 1.0 - f / healthy.k_at(a))
            .collect();
        let hmean = faulty
            .angle_mesh_cycles
            .iter()
            .map(|&a| healthy.k_at(a))
            .sum::<f64>()
            / faulty.k.len() as f64;
        let max = r.iter().cloned().fold(0.0, f64::max);
        let engaged: Vec<f64> = r
            .iter()
            .zip(&faulty.cracked_in_contact)
            .filter(|(_, &c)| c)
            .map(|(x, _)| *x)
            .collect();
        let em = if engaged.is_empty() {
            r.iter().sum::<f64>() / r.len() as f64
        } else {
            engaged.iter().sum::<f64>() / engaged.len() as f64
        };
        Ok(StiffnessReduction {
            max_pct: 100.0 * max,
            mean_pct: 100.0 * (1.0 - faulty.mean / hmean),
            engaged_mean_pct: 100.0 * em,
        })
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn side_of(pair: &GearPair, member: &str) -> Result<Side> {
    let m = member.to_ascii_lowercase();
    let alias = |n: &str, side: Side| -> bool {
        n == pair.gear(side).name
            || matches!(
                (n, side),
                ("pinion" | "gear1", Side::Gear1) | ("gear" | "wheel" | "gear2", Side::Gear2)
            )
    };
    if alias(&m, Side::Gear1) {
        Ok(Side::Gear1)
    } else if alias(&m, Side::Gear2) {
        Ok(Side::Gear2)
    } else {
        Err(Error::Unknown {
            kind: "member".into(),
            name: member.into(),
            known: format!("{}, {}", pair.gear1.name, pair.gear2.name),
        })
    }
}

/// Most samples per mesh cycle [`mesh_stiffness`] computes (2¹⁶): the stiffness changes on
/// the scale of a tooth pair's entry and exit, which 2¹⁶ samples resolve to 1.5·10⁻⁵ of a
/// cycle; each sample is a quadrature over the tooth, so a mistyped count would run without
/// end.
pub const MAX_SAMPLES_PER_MESH: usize = 1 << 16;

/// Mesh stiffness of `pair` with `faults`, `samples_per_mesh` samples per mesh cycle.
///
/// Cost: tooth compliances are tabulated once per contact position (healthy/worn teeth per
/// gear, plus one table per cracked tooth), so the total work is
/// O(εα · samples_per_mesh · quadrature) + O(span · samples_per_mesh).
///
/// # Errors
/// [`Error::InvalidParameter`] for `samples_per_mesh` < 4 or > [`MAX_SAMPLES_PER_MESH`] (or a
/// curve over its span longer than [`crate::error::MAX_ELEMENTS`]), an invalid pair, a crack tooth index
/// ≥ z, two wear faults on one member, a crack out of model or wear removing a section;
/// [`Error::Unknown`] for a member that is not in the pair.
///
/// ```
/// use gearscope::sim::stiffness::{mesh_stiffness, Gear, GearPair};
/// let a = 20f64.to_radians();
/// let pair = GearPair::new(
///     Gear::external("pinion", 19, 3.2e-3, a),
///     Gear::external("gear", 48, 3.2e-3, a),
///     0.016,
/// ).unwrap();
/// let k = mesh_stiffness(&pair, &[], 100).unwrap();
/// assert!((k.contact_ratio - 1.6456).abs() < 1e-3);
/// // Fillet foundation on by default: ≈ 3.0e8 N/m (8.87e8 without it, oracle C1 [H]).
/// assert!(k.mean > 2e8 && k.mean < 4e8);
/// ```
pub fn mesh_stiffness(
    pair: &GearPair,
    faults: &[ToothFault],
    samples_per_mesh: usize,
) -> Result<MeshStiffness> {
    if samples_per_mesh < 4 {
        return Err(Error::invalid(
            "samples per mesh",
            format!("need at least 4, got {samples_per_mesh}"),
        ));
    }
    if samples_per_mesh > MAX_SAMPLES_PER_MESH {
        // (each sample is a quadrature over the contact: 10¹² samples ran without end)
        return Err(Error::invalid(
            "samples per mesh",
            format!(
                "at most {MAX_SAMPLES_PER_MESH} (2^16), which resolve the curve to 10⁻⁵ of a \
                 mesh cycle, got {samples_per_mesh}"
            ),
        ));
    }
    pair.validate()?;
    let z = [pair.gear1.teeth as usize, pair.gear2.teeth as usize];
    let idx = |s: Side| match s {
        Side::Gear1 => 0,
        Side::Gear2 => 1,
    };
    let mut wear: [Option<WearProfile>; 2] = [None, None];
    let mut cracks: Vec<(usize, usize, super::crack::RootCrack)> = Vec::new();
    let mut faulted = [false, false];
    for f in faults {
        let side = side_of(pair, f.member())?;
        let i = idx(side);
        faulted[i] = true;
        match f {
            ToothFault::Wear { depth_m, member } => {
                if wear[i].is_some() {
                    return Err(Error::invalid(
                        format!("wear on {member}"),
                        "given twice; give one depth per member",
                    ));
                }
                wear[i] = Some(WearProfile::archard(pair, side, *depth_m)?);
            }
            ToothFault::Crack {
                member,
                tooth,
                crack,
            } => {
                if *tooth as usize >= z[i] {
                    return Err(Error::invalid(
                        format!("crack tooth on {member}"),
                        format!("{tooth} is not in 0..{}", z[i]),
                    ));
                }
                cracks.push((i, *tooth as usize, *crack));
            }
        }
    }
    let span = match faulted {
        [true, true] => z[0] / gcd(z[0], z[1]) * z[1],
        [false, true] => z[1],
        _ => z[0],
    };
    crate::error::check_elements(
        "samples per mesh",
        span as f64 * samples_per_mesh as f64,
        "the stiffness curve over its span",
    )?;
    let loa = pair.line_of_action();
    let eps = pair.contact_ratio();
    let spm = samples_per_mesh;
    // Positions j = 0..nj (j/spm < εα).
    let nj = ((eps * spm as f64).ceil() as usize).max(1);
    let nj = (0..nj + 1)
        .take_while(|&j| (j as f64) < eps * spm as f64)
        .count();
    let s_of = |j: usize| loa.start + j as f64 / spm as f64 * loa.base_pitch;
    let (mat, l) = (&pair.material, pair.face_width_m);
    let tooth = |side: usize, s: f64, state: ToothState<'_>| -> Result<f64> {
        if side == 0 {
            let g = &pair.gear1;
            Ok(external_tooth_compliance(
                g,
                mat,
                l,
                s / g.base_radius(),
                state,
                pair.fillet_foundation,
            )?
            .total())
        } else {
            let g = &pair.gear2;
            let roll = pair.gear2_roll(s);
            match g.kind {
                GearKind::External => Ok(external_tooth_compliance(
                    g,
                    mat,
                    l,
                    roll / g.base_radius(),
                    state,
                    pair.fillet_foundation,
                )?
                .total()),
                GearKind::Internal => {
                    let r_c = (roll * roll + g.base_radius().powi(2)).sqrt();
                    Ok(internal_tooth_compliance(g, mat, l, r_c, state)?.total())
                }
            }
        }
    };
    let mut base = [vec![0.0; nj], vec![0.0; nj]];
    let mut sep = vec![0.0; nj];
    for j in 0..nj {
        let s = s_of(j);
        for (side, b) in base.iter_mut().enumerate() {
            b[j] = tooth(
                side,
                s,
                ToothState {
                    crack: None,
                    wear: wear[side].as_ref(),
                },
            )?;
        }
        sep[j] = wear[0].map_or(0.0, |w| w.depth_at(s))
            + wear[1].map_or(0.0, |w| w.depth_at(pair.gear2_roll(s)));
    }
    let mut crack_tables: Vec<(usize, usize, Vec<f64>)> = Vec::new();
    for (side, t, c) in &cracks {
        let mut v = vec![0.0; nj];
        for (j, vj) in v.iter_mut().enumerate() {
            *vj = tooth(
                *side,
                s_of(j),
                ToothState {
                    crack: Some(c),
                    wear: wear[*side].as_ref(),
                },
            )?;
        }
        crack_tables.push((*side, *t, v));
    }
    let ch = hertz_compliance(mat, l);
    let total = span * spm;
    let mut out = MeshStiffness {
        angle_mesh_cycles: Vec::with_capacity(total),
        k: Vec::with_capacity(total),
        pairs_in_contact: Vec::with_capacity(total),
        cracked_in_contact: Vec::with_capacity(total),
        wear_separation_m: Vec::with_capacity(total),
        mean: 0.0,
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        contact_ratio: eps,
        working_pressure_angle_rad: pair.working_pressure_angle(),
        span_mesh_cycles: span,
        samples_per_mesh: spm,
    };
    for i in 0..total {
        let mut k = 0.0;
        let mut pairs = 0u8;
        let mut cracked = false;
        let mut e = f64::INFINITY;
        let cycle = (i / spm) as i64;
        let mut n = cycle;
        loop {
            let j = i as i64 - n * spm as i64;
            if j as usize >= nj {
                break;
            }
            let j = j as usize;
            let teeth = [
                n.rem_euclid(z[0] as i64) as usize,
                n.rem_euclid(z[1] as i64) as usize,
            ];
            let mut c = ch;
            for side in 0..2 {
                let hit = crack_tables
                    .iter()
                    .find(|(s, t, _)| *s == side && *t == teeth[side]);
                c += match hit {
                    Some((_, _, v)) => {
                        cracked = true;
                        v[j]
                    }
                    None => base[side][j],
                };
            }
            k += 1.0 / c;
            pairs += 1;
            e = e.min(sep[j]);
            n -= 1;
        }
        out.angle_mesh_cycles.push(i as f64 / spm as f64);
        out.k.push(k);
        out.pairs_in_contact.push(pairs);
        out.cracked_in_contact.push(cracked);
        out.wear_separation_m
            .push(if e.is_finite() { e } else { 0.0 });
        out.min = out.min.min(k);
        out.max = out.max.max(k);
        out.mean += k;
    }
    out.mean /= total as f64;
    Ok(out)
}
