//! Time-domain translational–torsional planetary model (Lin & Parker family; DIGEST §1).
//!
//! ## Equation of motion (carrier frame, oracles.md A1/A6; DIGEST §1 eqs 1–6)
//! ```text
//! M q̈ + (Ωc G + C_b) q̇ + (K_b − Ωc² K_Ω) q + Σ_meshes f_m(t) v_m = F
//! f_m = k_m(φ_m(t)) · dz(δ_m, b_m) + c_m · δ̇_m · [in contact],     δ_m = v_m·q − e_m(t)
//! dz(δ, b) = δ (δ > 0),  0 (−b ≤ δ ≤ 0),  δ + b (δ < −b)     one-sided contact with backlash b
//! ```
//! q = [x_c, y_c, u_c, x_r, y_r, u_r, x_s, y_s, u_s, ζ₁, η₁, u₁, …] (m; u = r_b θ), v_m the
//! mesh deflection vectors of [`PlanetaryMatrices`] (sun meshes δ_sn, ring meshes δ_rn).
//!
//! ## Mesh phases (oracles.md B1, physical form)
//! The mesh stiffness table of a pair is indexed by the mesh angle φ in mesh cycles (tooth
//! pair n engages sun/planet tooth n mod Z). For planet n at carrier angle ψn:
//! ```text
//! sun mesh:  φ_sn(t) = fm·t − Zs·ψn/2π      (a sun tooth reaches planet n later by ψn of relative rotation)
//! ring mesh: φ_rn(t) = fm·t + Zr·ψn/2π      (planet n sits Zr·ψn/2π ring teeth further on)
//! ```
//! so each planet's contribution is a function of its own carrier angle, as the fixed-sensor
//! rule (B3) assumes. A planet's tooth meets the ring half a planet revolution after it meets
//! the sun: planet-faulted ring tables are offset by Zp/2 mesh cycles.
//!
//! ## Loads, supports and damping (our modelling choices, documented)
//! * Input torque T on the sun: F_us = T / r_bs. The ring is held by its torsional stiffness
//!   k_ru; the carrier is held by the load coupling `load_torsional_n_per_m` (the output shaft
//!   and brake, in translational units at the planet-centre radius), which removes the
//!   rigid-body mode. Only `fixed = ring, input = sun` stages are supported.
//! * Mesh damping c_m = 2 ζ_m √(k̄_m m_eq), m_eq = (1/m_a + 1/m_b)⁻¹ of the two gears'
//!   I/r² (ζ_m = 0.05 default); bearing damping is stiffness-proportional, C_b = β K_b with
//!   β = 2 ζ_b / ω₁ (ω₁ the lowest non-zero natural frequency, ζ_b = 0.02 default).
//! * Healthy backlash `backlash_m` per mesh (normal, along the line of action); wear adds its
//!   mean no-load separation (oracles.md C5, Δj_n = h_w1 + h_w2) and its separation profile
//!   as a transmission error e_m(t).
//!
//! ## Integration
//! Fixed-step RK4 ([`super::rk4`]) from the static equilibrium under mean stiffness, with a
//! step `h ≤ 0.5/ω_max` (ω_max the highest natural frequency at mean stiffness) that divides
//! the output sample interval.

use super::rk4::OdeSystem;
use crate::linalg::{generalized_symmetric_eigen, DMatrix};
use crate::sim::planetary::{MeshVector, PlanetaryMatrices, PlanetaryParams};
use crate::sim::stiffness::MeshStiffness;
use crate::{Error, Result};
use std::sync::Arc;

/// How one mesh's stiffness varies with its mesh angle.
#[derive(Debug, Clone)]
pub enum StiffnessCurve {
    /// A sampled potential-energy curve (healthy, cracked or worn).
    Table(Arc<MeshStiffness>),
    /// A Fourier series in the mesh angle (e.g. the helicopter fit of DIGEST §3).
    Fourier(crate::sim::stiffness::FourierStiffness),
    /// A rectangular wave from the contact ratio (DIGEST §4).
    Rectangular(crate::sim::stiffness::RectangularWave),
    /// A constant stiffness, N/m.
    Constant(f64),
}

impl StiffnessCurve {
    /// k at mesh angle `phase` (mesh cycles), N/m.
    pub fn k_at(&self, phase: f64) -> f64 {
        match self {
            StiffnessCurve::Table(t) => t.k_at(phase),
            StiffnessCurve::Fourier(f) => f.k_at(phase),
            StiffnessCurve::Rectangular(r) => r.k_at(phase),
            StiffnessCurve::Constant(k) => *k,
        }
    }

    /// The wear separation (transmission error) at `phase`, m; 0 unless a worn table.
    pub fn error_at(&self, phase: f64) -> f64 {
        match self {
            StiffnessCurve::Table(t) => t.wear_separation_at(phase),
            _ => 0.0,
        }
    }

    /// Mean stiffness over the curve's period, N/m.
    pub fn mean(&self) -> f64 {
        match self {
            StiffnessCurve::Table(t) => t.mean,
            StiffnessCurve::Fourier(f) => f.mean,
            StiffnessCurve::Rectangular(r) => r.mean(),
            StiffnessCurve::Constant(k) => *k,
        }
    }

    /// Mean wear separation, m (0 unless a worn table).
    pub fn mean_error(&self) -> f64 {
        match self {
            StiffnessCurve::Table(t) => {
                t.wear_separation_m.iter().sum::<f64>() / t.wear_separation_m.len().max(1) as f64
            }
            _ => 0.0,
        }
    }
}

/// A periodic modulation of one mesh (misalignment, DIGEST §3; see [`crate::sim::simulate()`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshModulation {
    /// Face load factor K_Hβ = 1 + (mismatch / 2δ̄) (≤ 2), else √(2·mismatch/δ̄), from a face
    /// mismatch amplitude `tilt_mismatch_m`·|cos(2π f t + phase)|; stiffness is divided by it.
    pub tilt_mismatch_m: f64,
    /// Eccentricity e (m): transmission error e·sin(2π f t + phase + offset_angle) and a
    /// centre-distance stiffness change k(1 − (e/m)·cos(2π f t + phase)).
    pub eccentricity_m: f64,
    /// Module, m (for the centre-distance sensitivity).
    pub module_m: f64,
    /// Angle added to the eccentricity's transmission-error phase (the mesh's pressure-angle
    /// orientation), rad.
    pub offset_angle: f64,
    /// Modulation frequency (the misaligned shaft relative to the carrier), Hz.
    pub frequency_hz: f64,
    /// Phase of this mesh (−ψn: the planet's position), rad.
    pub phase: f64,
    /// Mean elastic deflection of the mesh δ̄ = F̄/k̄, m.
    pub mean_deflection_m: f64,
}

impl MeshModulation {
    fn apply(&self, t: f64, k: f64, e: f64) -> (f64, f64) {
        if self.tilt_mismatch_m == 0.0 && self.eccentricity_m == 0.0 {
            return (k, e);
        }
        let arg = 2.0 * std::f64::consts::PI * self.frequency_hz * t + self.phase;
        let mut k = k;
        let mut e = e;
        if self.tilt_mismatch_m > 0.0 {
            // ISO 6336-1 face load factor with mismatch F_βy = b·|γ_n(t)|.
            let f = self.tilt_mismatch_m * arg.cos().abs();
            let x = f / (2.0 * self.mean_deflection_m.max(1e-12));
            let khb = if x <= 1.0 { 1.0 + x } else { (4.0 * x).sqrt() };
            k /= khb;
        }
        if self.eccentricity_m > 0.0 {
            k *= 1.0 - self.eccentricity_m / self.module_m * arg.cos();
            e += self.eccentricity_m * (arg + self.offset_angle).sin();
        }
        (k, e)
    }
}

/// One mesh of the model.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Deflection vector δ = v·q.
    pub v: MeshVector,
    /// Stiffness vs mesh angle.
    pub curve: StiffnessCurve,
    /// Mesh angle at t = 0, mesh cycles.
    pub phase0: f64,
    /// Mesh frequency fm, Hz (mesh cycles per second).
    pub mesh_hz: f64,
    /// Viscous damping c, N·s/m.
    pub damping: f64,
    /// Backlash b (normal, along the line of action), m.
    pub backlash: f64,
    /// Misalignment modulation.
    pub modulation: MeshModulation,
    /// True when the curve carries a wear transmission error.
    pub worn: bool,
}

impl Mesh {
    /// Stiffness (N/m) and transmission error (m) at time `t`.
    pub fn state_at(&self, t: f64) -> (f64, f64) {
        let phi = self.phase0 + self.mesh_hz * t;
        let k = self.curve.k_at(phi);
        let e = if self.worn {
            self.curve.error_at(phi)
        } else {
            0.0
        };
        self.modulation.apply(t, k, e)
    }

    /// Contact force (N, positive in compression) for deflection `delta` (m), rate `ddelta`
    /// (m/s) and stiffness `k`.
    pub fn force(&self, k: f64, delta: f64, ddelta: f64) -> f64 {
        if delta > 0.0 {
            k * delta + self.damping * ddelta
        } else if delta < -self.backlash {
            k * (delta + self.backlash) + self.damping * ddelta
        } else {
            0.0
        }
    }
}

/// The linear part of the model,
/// ```text
/// −(K_b − Ωc² K_Ω) q − (Ωc G + β K_b) q̇  =  −K_b (q + β q̇) + Ωc² K_Ω q − Ωc G q̇
/// ```
/// with K_b in compressed-row form (≈ 90 of 324 entries for N = 3: bearings couple only a
/// planet with the carrier), K_Ω diagonal and G a set of x–y pairs, so one sparse product
/// serves both stiffness and damping.
#[derive(Debug, Clone, Default)]
struct LinearOperator {
    dof: usize,
    row_start: Vec<u32>,
    cols: Vec<u32>,
    vals: Vec<f64>,
    beta: f64,
    /// Ωc²·(K_Ω)_ii.
    centripetal: Vec<f64>,
    /// (i, j, Ωc·G_ij) for the non-zero gyroscopic entries.
    gyro: Vec<(u32, u32, f64)>,
    /// Scratch for q + β q̇.
    z: Vec<f64>,
    /// Structure-aware form of K_b, used instead of the CSR product when it reproduces K_b.
    structured: Option<BearingStructure>,
}

/// K_b as the model builds it (module docs of [`crate::sim::planetary`]): a diagonal for the
/// central supports plus, per planet n, the planet bearing k_p(r rᵀ + t tᵀ) with
/// r = (cosψn, sinψn, 0 | −1, 0, 0) and t = (−sinψn, cosψn, 1 | 0, −1, 0) on
/// (x_c, y_c, u_c | ζn, ηn, un). Applying it this way costs ≈ 12 flops per planet and no
/// index loads, against ≈ 4N + 3 stored entries per carrier row in CSR form.
#[derive(Debug, Clone)]
struct BearingStructure {
    /// Diagonal part (central supports; 0 on planet coordinates).
    diag: Vec<f64>,
    /// Planet-bearing stiffness k_p, N/m.
    k_p: f64,
    /// (cosψn, sinψn) per planet.
    planets: Vec<(f64, f64)>,
}

impl BearingStructure {
    /// out[i] = (K_b z)[i].
    #[inline]
    fn mul(&self, z: &[f64], out: &mut [f64]) {
        let n = self.diag.len();
        assert!(z.len() >= n && out.len() >= n && n == 9 + 3 * self.planets.len());
        for ((o, d), zi) in out.iter_mut().zip(&self.diag).zip(z) {
            *o = d * zi;
        }
        let (zx, zy, zu) = (z[0], z[1], z[2]);
        let (mut fx, mut fy, mut fu) = (0.0, 0.0, 0.0);
        for (k, &(c, s)) in self.planets.iter().enumerate() {
            let o = 9 + 3 * k;
            let kr = self.k_p * (c * zx + s * zy - z[o]);
            let kt = self.k_p * (-s * zx + c * zy + zu - z[o + 1]);
            fx += c * kr - s * kt;
            fy += s * kr + c * kt;
            fu += kt;
            out[o] -= kr;
            out[o + 1] -= kt;
        }
        out[0] += fx;
        out[1] += fy;
        out[2] += fu;
    }

    /// The structure for `params`, if it reproduces `kb` (every column, to 1e-12 of the
    /// largest entry); `None` otherwise, and the CSR product is used.
    fn for_params(params: &PlanetaryParams, kb: &DMatrix<f64>) -> Option<BearingStructure> {
        let dof = kb.nrows();
        if dof != 9 + 3 * params.planets() {
            return None;
        }
        let mut diag = vec![0.0; dof];
        for (o, b) in [(0, &params.carrier), (3, &params.ring), (6, &params.sun)] {
            diag[o] = b.k_x;
            diag[o + 1] = b.k_y;
            diag[o + 2] = b.k_u;
        }
        let st = BearingStructure {
            diag,
            k_p: params.planet.k_p,
            planets: params
                .planet_angles
                .iter()
                .map(|p| (p.cos(), p.sin()))
                .collect(),
        };
        let scale = kb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (mut e, mut col) = (vec![0.0; dof], vec![0.0; dof]);
        for j in 0..dof {
            e.iter_mut().for_each(|v| *v = 0.0);
            e[j] = 1.0;
            st.mul(&e, &mut col);
            if (0..dof).any(|i| (col[i] - kb[(i, j)]).abs() > 1e-12 * scale) {
                return None;
            }
        }
        Some(st)
    }
}

impl LinearOperator {
    fn new(
        params: &PlanetaryParams,
        kb: &DMatrix<f64>,
        k_omega: &DMatrix<f64>,
        g: &DMatrix<f64>,
        omega_c: f64,
        beta: f64,
    ) -> LinearOperator {
        let dof = kb.nrows();
        let mut op = LinearOperator {
            dof,
            row_start: vec![0],
            beta,
            centripetal: (0..dof)
                .map(|i| omega_c * omega_c * k_omega[(i, i)])
                .collect(),
            z: vec![0.0; dof],
            structured: BearingStructure::for_params(params, kb),
            ..Default::default()
        };
        for i in 0..dof {
            for j in 0..dof {
                if kb[(i, j)] != 0.0 {
                    op.cols.push(j as u32);
                    op.vals.push(kb[(i, j)]);
                }
                if g[(i, j)] != 0.0 && omega_c != 0.0 {
                    op.gyro.push((i as u32, j as u32, omega_c * g[(i, j)]));
                }
            }
            op.row_start.push(op.cols.len() as u32);
        }
        op
    }

    /// The effective stiffness entry (K_b − Ωc² K_Ω)_ij.
    fn k(&self, i: usize, j: usize) -> f64 {
        let (a, b) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
        let kb = (a..b)
            .find(|&p| self.cols[p] as usize == j)
            .map_or(0.0, |p| self.vals[p]);
        kb - if i == j { self.centripetal[i] } else { 0.0 }
    }

    /// out = force − (K_b − Ωc² K_Ω) q − (Ωc G + β K_b) q̇, with y = [q, q̇] (forces in N;
    /// written in one pass rather than copying `force` first).
    #[inline]
    fn force_minus(&mut self, force: &[f64], y: &[f64], out: &mut [f64]) {
        let n = self.dof;
        assert!(y.len() >= 2 * n && out.len() >= n && force.len() >= n);
        let (q, qd) = y.split_at(n);
        for ((z, a), b) in self.z.iter_mut().zip(q).zip(qd) {
            *z = a + self.beta * b;
        }
        if let Some(st) = &self.structured {
            // out = force − (K_b z − Ωc² K_Ω q) − Ωc G q̇ (z = q + β q̇), K_b z on the stack.
            let mut kz = [0.0; 64];
            if n <= kz.len() {
                st.mul(&self.z, &mut kz[..n]);
                for i in 0..n {
                    out[i] = force[i] - (kz[i] - self.centripetal[i] * q[i]);
                }
                for &(i, j, v) in &self.gyro {
                    out[i as usize] -= v * qd[j as usize];
                }
                return;
            }
        }
        let z = &self.z;
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let (a, b) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
            let mut acc = -self.centripetal[i] * q[i];
            for (c, v) in self.cols[a..b].iter().zip(&self.vals[a..b]) {
                // SAFETY: every column index was built < dof (see `new`) and z.len() == dof.
                acc += v * unsafe { *z.get_unchecked(*c as usize) };
            }
            *o = force[i] - acc;
        }
        for &(i, j, v) in &self.gyro {
            out[i as usize] -= v * qd[j as usize];
        }
    }
}

/// Everything needed to build a [`PlanetaryModel`].
#[derive(Debug, Clone)]
pub struct PlanetaryModelSpec {
    /// Lumped parameters (masses, supports, pressure angles, planet angles, Ωc).
    pub params: PlanetaryParams,
    /// Sun base radius r_bs, m (torque → force).
    pub sun_base_radius_m: f64,
    /// Input torque on the sun, N·m.
    pub input_torque_nm: f64,
    /// Carrier load coupling (translational units), N/m.
    pub load_torsional_n_per_m: f64,
    /// Sun-mesh stiffness curve per planet.
    pub sun_curves: Vec<StiffnessCurve>,
    /// Ring-mesh stiffness curve per planet.
    pub ring_curves: Vec<StiffnessCurve>,
    /// Mesh angle at t = 0 of each sun mesh, mesh cycles.
    pub sun_phase0: Vec<f64>,
    /// Mesh angle at t = 0 of each ring mesh, mesh cycles.
    pub ring_phase0: Vec<f64>,
    /// Mesh frequency, Hz.
    pub mesh_hz: f64,
    /// Healthy backlash per mesh, m.
    pub backlash_m: f64,
    /// Mesh damping ratio ζ_m.
    pub mesh_damping_ratio: f64,
    /// Bearing damping ratio ζ_b (at the lowest mode).
    pub bearing_damping_ratio: f64,
    /// Misalignment modulation per sun mesh.
    pub sun_modulation: Vec<MeshModulation>,
}

/// The assembled time-domain model: an [`OdeSystem`] with state y = [q, q̇].
#[derive(Debug, Clone)]
pub struct PlanetaryModel {
    dof: usize,
    inv_mass: Vec<f64>,
    linear: LinearOperator,
    force: Vec<f64>,
    /// Sun meshes then ring meshes (2N).
    pub meshes: Vec<Mesh>,
    omega_max: f64,
    omega_min: f64,
    work: Vec<f64>,
    /// Contact force of every mesh at the last [`OdeSystem::rhs`] call, N.
    last_forces: Vec<f64>,
    /// Stiffness and transmission error of every mesh at the times `cache_t` (two slots).
    cache: [Vec<(f64, f64)>; 2],
    cache_t: [f64; 2],
    /// The slot the next cache miss overwrites (the older one).
    cache_next: usize,
}

impl PlanetaryModel {
    /// Assembles the model.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for inconsistent curve counts or bad parameters;
    /// [`Error::Numerical`] if the mean-stiffness eigenproblem fails.
    pub fn new(spec: &PlanetaryModelSpec) -> Result<PlanetaryModel> {
        let mut params = spec.params.clone();
        let n = params.planets();
        for (name, len) in [
            ("sun mesh curves", spec.sun_curves.len()),
            ("ring mesh curves", spec.ring_curves.len()),
            ("sun mesh phases", spec.sun_phase0.len()),
            ("ring mesh phases", spec.ring_phase0.len()),
            ("sun mesh modulations", spec.sun_modulation.len()),
        ] {
            if len != n {
                return Err(Error::LengthMismatch {
                    what: name.into(),
                    expected: n,
                    got: len,
                });
            }
        }
        for (name, v) in [
            ("input torque", spec.input_torque_nm),
            ("sun base radius", spec.sun_base_radius_m),
            ("load coupling stiffness", spec.load_torsional_n_per_m),
            ("mesh frequency", spec.mesh_hz),
        ] {
            if !v.is_finite() || v < 0.0 || (v == 0.0 && name != "input torque") {
                return Err(Error::invalid(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
        if params.carrier.k_u == 0.0 {
            params.carrier.k_u = spec.load_torsional_n_per_m;
        }
        let mean = |c: &[StiffnessCurve]| c.iter().map(|c| c.mean()).sum::<f64>() / n as f64;
        params.k_sp = mean(&spec.sun_curves);
        params.k_rp = mean(&spec.ring_curves);
        let mats = PlanetaryMatrices::new(&params)?;
        let dof = mats.dof();
        let omega_c = params.carrier_speed;
        // Natural frequencies at mean stiffness (for the step and the damping constant).
        let (lambda, _) =
            generalized_symmetric_eigen(&mats.effective_stiffness(omega_c), mats.mass())?;
        let omegas: Vec<f64> = lambda.iter().map(|l| l.max(0.0).sqrt()).collect();
        let omega_max = omegas.iter().cloned().fold(0.0, f64::max);
        let omega_min = omegas
            .iter()
            .cloned()
            .filter(|w| *w > 1e-3 * omega_max)
            .fold(f64::INFINITY, f64::min);
        let beta = 2.0 * spec.bearing_damping_ratio / omega_min;
        let mass_diag: Vec<f64> = (0..dof).map(|i| mats.mass()[(i, i)]).collect();
        let inv_mass = mass_diag.iter().map(|m| 1.0 / m).collect();

        let mut force = vec![0.0; dof];
        let sun_u = crate::sim::planetary::Body::Sun.offset() + 2;
        force[sun_u] = spec.input_torque_nm / spec.sun_base_radius_m;

        let meq = |a: f64, b: f64| 1.0 / (1.0 / a + 1.0 / b);
        let m_s = params.sun.inertia_kg;
        let m_r = params.ring.inertia_kg;
        let m_p = params.planet.inertia_kg;
        let no_modulation = vec![MeshModulation::default(); n];
        let mut meshes = Vec::with_capacity(2 * n);
        for (vectors, curves, phases, modulation, m_central) in [
            (
                mats.sun_mesh_vectors(),
                &spec.sun_curves,
                &spec.sun_phase0,
                &spec.sun_modulation,
                m_s,
            ),
            (
                mats.ring_mesh_vectors(),
                &spec.ring_curves,
                &spec.ring_phase0,
                &no_modulation,
                m_r,
            ),
        ] {
            for (k, v) in vectors.iter().enumerate() {
                let curve = &curves[k];
                meshes.push(Mesh {
                    v: *v,
                    curve: curve.clone(),
                    phase0: phases[k],
                    mesh_hz: spec.mesh_hz,
                    damping: 2.0
                        * spec.mesh_damping_ratio
                        * (curve.mean() * meq(m_central, m_p)).sqrt(),
                    backlash: spec.backlash_m + curve.mean_error(),
                    modulation: modulation[k],
                    worn: curve.mean_error() > 0.0,
                });
            }
        }
        if meshes.iter().any(|m| m.v.idx.iter().any(|&i| i >= dof)) {
            return Err(Error::Internal("mesh vector index out of range".into()));
        }
        Ok(PlanetaryModel {
            dof,
            inv_mass,
            linear: LinearOperator::new(
                &params,
                mats.bearing_stiffness(),
                mats.centripetal(),
                mats.gyroscopic(),
                omega_c,
                beta,
            ),
            force,
            meshes,
            omega_max,
            omega_min,
            work: vec![0.0; dof],
            last_forces: vec![0.0; 2 * n],
            cache: [vec![(0.0, 0.0); 2 * n], vec![(0.0, 0.0); 2 * n]],
            cache_t: [f64::NAN; 2],
            cache_next: 0,
        })
    }

    /// Number of generalised coordinates, 3(N + 3).
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Highest and lowest non-zero natural angular frequencies at mean stiffness, rad/s.
    pub fn omega_range(&self) -> (f64, f64) {
        (self.omega_min, self.omega_max)
    }

    /// The largest RK4 step that divides `output_dt` and keeps ω_max·h ≤ `max_omega_h`, s,
    /// with the number of steps per output sample. RK4 is stable for ω h < 2.78 on the
    /// imaginary axis; at ω h = 2 the highest mode is numerically damped (|R| = 0.74 per step)
    /// while lines below ω h = 0.4 (3 kHz at 51.2 kHz output) keep their amplitude to 1e-5
    /// per step.
    pub fn stable_step(&self, output_dt: f64, max_omega_h: f64) -> (f64, usize) {
        let sub = ((output_dt * self.omega_max / max_omega_h).ceil() as usize).max(1);
        (output_dt / sub as f64, sub)
    }

    /// The static deflection under the constant loads with every mesh at its mean stiffness
    /// and no transmission error: the initial state of a run (q̇ = 0).
    ///
    /// # Errors
    /// [`Error::Numerical`] if the mean stiffness matrix is singular.
    pub fn static_equilibrium(&self) -> Result<Vec<f64>> {
        let n = self.dof;
        let mut k = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                k[(i, j)] += self.linear.k(i, j);
            }
        }
        for m in &self.meshes {
            let kbar = m.curve.mean();
            for (&i, &a) in m.v.idx.iter().zip(&m.v.val) {
                for (&j, &b) in m.v.idx.iter().zip(&m.v.val) {
                    k[(i, j)] += kbar * a * b;
                }
            }
        }
        let f = crate::linalg::DVector::from_vec(self.force.clone());
        let q = k.lu().solve(&f).ok_or_else(|| Error::Numerical {
            what: "planetary static equilibrium".into(),
            reason: "the mean stiffness matrix is singular (is a member unsupported?)".into(),
        })?;
        let mut y = vec![0.0; 2 * n];
        y[..n].copy_from_slice(q.as_slice());
        Ok(y)
    }

    /// Contact force of every mesh (N; sun meshes then ring meshes) at the state of the last
    /// [`OdeSystem::rhs`] call.
    pub fn last_mesh_forces(&self) -> &[f64] {
        &self.last_forces
    }
}

impl OdeSystem for PlanetaryModel {
    fn dim(&self) -> usize {
        2 * self.dof
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.dof;
        let (q, qd) = y.split_at(n);
        let (dq, dqd) = dy.split_at_mut(n);
        dq.copy_from_slice(qd);
        let f = &mut self.work;
        self.linear.force_minus(&self.force, y, f);
        // The RK4 stages repeat t + h/2 and t + h, and the dense-output midpoint revisits
        // t + h/2 after t + h: the stiffness tables are read once per distinct time, with the
        // two most recent times cached (slot `cache_next` is the older one, replaced next).
        let slot = if t == self.cache_t[0] {
            0
        } else if t == self.cache_t[1] {
            1
        } else {
            let s = self.cache_next;
            for (c, m) in self.cache[s].iter_mut().zip(&self.meshes) {
                *c = m.state_at(t);
            }
            self.cache_t[s] = t;
            self.cache_next = 1 - s;
            s
        };
        assert!(q.len() >= n && qd.len() >= n && f.len() >= n);
        for ((m, &(k, e)), out) in self
            .meshes
            .iter()
            .zip(&self.cache[slot])
            .zip(self.last_forces.iter_mut())
        {
            let (mut d, mut dd) = (0.0, 0.0);
            for (&i, &v) in m.v.idx.iter().zip(&m.v.val) {
                // SAFETY: mesh-vector indices are < dof (checked in `new`); lengths asserted above.
                unsafe {
                    d += v * *q.get_unchecked(i);
                    dd += v * *qd.get_unchecked(i);
                }
            }
            let fm = m.force(k, d - e, dd);
            *out = fm;
            if fm != 0.0 {
                for (&i, &v) in m.v.idx.iter().zip(&m.v.val) {
                    // SAFETY: as above.
                    unsafe { *f.get_unchecked_mut(i) -= fm * v };
                }
            }
        }
        for i in 0..n {
            dqd[i] = f[i] * self.inv_mass[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearbox::preset;
    use crate::random::Rng;

    /// The structure-aware K_b product against the dense matrices of [`PlanetaryMatrices`]
    /// (an independent computation): out = F − (K_b − Ωc² K_Ω) q − (Ωc G + β K_b) q̇, F = 0.
    #[test]
    fn structured_linear_operator_matches_the_dense_matrices() {
        for (name, n) in [("xiao2020", 3usize), ("dds", 4)] {
            let g = preset(name).unwrap();
            let stage = g
                .stages
                .iter()
                .position(|s| matches!(s, crate::gearbox::Stage::Planetary(_)))
                .unwrap();
            let mut p = PlanetaryParams::from_gearbox(&g, stage).unwrap();
            p.carrier_speed = 17.0;
            p.carrier.k_u = 1e8;
            assert_eq!(p.planets(), n);
            let m = PlanetaryMatrices::new(&p).unwrap();
            let (beta, w) = (3e-5, p.carrier_speed);
            let mut op = LinearOperator::new(
                &p,
                m.bearing_stiffness(),
                m.centripetal(),
                m.gyroscopic(),
                w,
                beta,
            );
            assert!(op.structured.is_some(), "{name}: structure not recognised");
            let dof = m.dof();
            let mut rng = Rng::new(5);
            let y: Vec<f64> = (0..2 * dof).map(|_| rng.normal() * 1e-5).collect();
            let q = crate::linalg::DVector::from_column_slice(&y[..dof]);
            let qd = crate::linalg::DVector::from_column_slice(&y[dof..]);
            let kb = m.bearing_stiffness();
            let want =
                -(kb - m.centripetal() * (w * w)) * &q - (m.gyroscopic() * w + kb * beta) * &qd;
            let mut out = vec![0.0; dof];
            op.force_minus(&vec![0.0; dof], &y, &mut out);
            let scale = want.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..dof {
                assert!(
                    (out[i] - want[i]).abs() <= 1e-12 * scale,
                    "{name} row {i}: {} vs {}",
                    out[i],
                    want[i]
                );
            }
            // A K_b the structure does not describe falls back to CSR (same result).
            let mut kb2 = kb.clone();
            kb2[(3, 6)] += 1e6;
            kb2[(6, 3)] += 1e6;
            let op2 = LinearOperator::new(&p, &kb2, m.centripetal(), m.gyroscopic(), w, beta);
            assert!(op2.structured.is_none());
        }
    }
}
