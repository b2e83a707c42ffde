//! Mass, gyroscopic, centripetal, bearing and mesh matrices of the planetary model.
//!
//! Equation of motion in the carrier-fixed frame (Lin & Parker 1999; Cooley & Parker 2012;
//! DIGEST §1 / Xiao et al. 2020 eqs 1–6; oracles.md A1, A6):
//!
//! ```text
//! M q̈ + Ωc G q̇ + [K_b + K_m(t) − Ωc² K_Ω] q = T + F
//! q = [x_c, y_c, u_c, x_r, y_r, u_r, x_s, y_s, u_s, ζ₁, η₁, u₁, …, ζ_N, η_N, u_N]   (3(N+3) DOF)
//! ```
//!
//! u_j = r_j θ_j; ζn, ηn are planet n's radial and tangential displacements in the carrier
//! frame. With ψsn = ψn − αs and ψrn = ψn + αr the mesh deflections (compression positive)
//! and planet-bearing deflections are (oracles.md A1; these reproduce the published tables):
//!
//! ```text
//! δsn = −x_s sinψsn + y_s cosψsn + u_s − ζn sinαs − ηn cosαs + un
//! δrn = −x_r sinψrn + y_r cosψrn + u_r + ζn sinαr − ηn cosαr − un
//! radial:     x_c cosψn + y_c sinψn − ζn
//! tangential: −x_c sinψn + y_c cosψn + u_c − ηn
//! V = ½Σ k_sn δsn² + ½Σ k_rn δrn² + ½Σ k_p(radial² + tangential²)
//!   + ½Σ_{j=c,r,s}(k_jx x_j² + k_jy y_j² + k_ju u_j²)
//! M    = diag(m, m, I/r²) per body
//! G_j  = [[0, −2m_j, 0], [2m_j, 0, 0], [0, 0, 0]]   (skew-symmetric)
//! K_Ωj = diag(m_j, m_j, 0)                          (positive semidefinite)
//! K_m  = Σn k_sn·δ_sn δ_snᵀ + k_rn·δ_rn δ_rnᵀ     (δ as coefficient vectors)
//! ```
//!
//! Note: DIGEST §1 transcribes Xiao et al.'s ring mesh with `− ζn sinαr`; this module follows
//! oracles.md A1 (`+ ζn sinαr`), the convention verified against Lin & Parker's tables.
//!
//! The dynamics need only the sparse deflection vectors ([`MeshVector`], six non-zeros each) to
//! apply the mesh forces f = −k(t)·(δ·q + e)·δ at every step without rebuilding K_m.

use super::params::PlanetaryParams;
use crate::linalg::DMatrix;
use crate::{Error, Result};

/// A body of the model, for indexing the coordinate vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    /// The carrier (coordinates 0, 1, 2).
    Carrier,
    /// The ring (3, 4, 5).
    Ring,
    /// The sun (6, 7, 8).
    Sun,
    /// Planet n, 0-based (9 + 3n, …).
    Planet(usize),
}

impl Body {
    /// Index of the body's first coordinate (x or ζ); +1 is y or η, +2 is u.
    pub fn offset(self) -> usize {
        match self {
            Body::Carrier => 0,
            Body::Ring => 3,
            Body::Sun => 6,
            Body::Planet(n) => 9 + 3 * n,
        }
    }
}

/// A sparse coefficient vector with six non-zeros: `δ·q = Σ_i val[i]·q[idx[i]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshVector {
    /// Coordinate indices.
    pub idx: [usize; 6],
    /// Coefficients (dimensionless).
    pub val: [f64; 6],
}

impl MeshVector {
    /// The deflection δ·q, in the units of q (m).
    ///
    /// # Panics
    /// If `q` is shorter than the model's DOF count.
    pub fn dot(&self, q: &[f64]) -> f64 {
        self.idx
            .iter()
            .zip(&self.val)
            .map(|(&i, &v)| v * q[i])
            .sum()
    }

    /// `f += s·δ` (e.g. s = −k·δ·q for the mesh force on every coordinate).
    ///
    /// # Panics
    /// If `f` is shorter than the model's DOF count.
    pub fn add_scaled_to(&self, f: &mut [f64], s: f64) {
        for (&i, &v) in self.idx.iter().zip(&self.val) {
            f[i] += s * v;
        }
    }

    /// `out += k·δ δᵀ`.
    fn add_outer(&self, out: &mut DMatrix<f64>, k: f64) {
        for (&i, &a) in self.idx.iter().zip(&self.val) {
            for (&j, &b) in self.idx.iter().zip(&self.val) {
                out[(i, j)] += k * a * b;
            }
        }
    }
}

/// The assembled constant matrices and mesh vectors of a [`PlanetaryParams`] model.
#[derive(Debug, Clone)]
pub struct PlanetaryMatrices {
    n: usize,
    mass: DMatrix<f64>,
    gyro: DMatrix<f64>,
    centripetal: DMatrix<f64>,
    bearing: DMatrix<f64>,
    sun_mesh: Vec<MeshVector>,
    ring_mesh: Vec<MeshVector>,
    k_sp: f64,
    k_rp: f64,
}

impl PlanetaryMatrices {
    /// Assembles M, G, K_Ω, K_b and the mesh vectors (module docs) from validated parameters.
    ///
    /// # Errors
    /// As [`PlanetaryParams::validate`].
    pub fn new(p: &PlanetaryParams) -> Result<Self> {
        p.validate()?;
        let n = p.planets();
        let dof = p.dof();
        let mut mass = DMatrix::zeros(dof, dof);
        let mut gyro = DMatrix::zeros(dof, dof);
        let mut centripetal = DMatrix::zeros(dof, dof);
        let mut bearing = DMatrix::zeros(dof, dof);
        let mut body = |o: usize, m: f64, i: f64| {
            mass[(o, o)] = m;
            mass[(o + 1, o + 1)] = m;
            mass[(o + 2, o + 2)] = i;
            gyro[(o, o + 1)] = -2.0 * m;
            gyro[(o + 1, o)] = 2.0 * m;
            centripetal[(o, o)] = m;
            centripetal[(o + 1, o + 1)] = m;
        };
        for (b, c) in [
            (Body::Carrier, &p.carrier),
            (Body::Ring, &p.ring),
            (Body::Sun, &p.sun),
        ] {
            body(b.offset(), c.mass_kg, c.inertia_kg);
        }
        for k in 0..n {
            body(
                Body::Planet(k).offset(),
                p.planet.mass_kg,
                p.planet.inertia_kg,
            );
        }
        for (b, c) in [
            (Body::Carrier, &p.carrier),
            (Body::Ring, &p.ring),
            (Body::Sun, &p.sun),
        ] {
            let o = b.offset();
            bearing[(o, o)] += c.k_x;
            bearing[(o + 1, o + 1)] += c.k_y;
            bearing[(o + 2, o + 2)] += c.k_u;
        }
        let (c, r, s) = (
            Body::Carrier.offset(),
            Body::Ring.offset(),
            Body::Sun.offset(),
        );
        let (sa_s, ca_s) = p.alpha_s.sin_cos();
        let (sa_r, ca_r) = p.alpha_r.sin_cos();
        let mut sun_mesh = Vec::with_capacity(n);
        let mut ring_mesh = Vec::with_capacity(n);
        for (k, &psi) in p.planet_angles.iter().enumerate() {
            let o = Body::Planet(k).offset();
            let (sps, cps) = (psi - p.alpha_s).sin_cos();
            let (spr, cpr) = (psi + p.alpha_r).sin_cos();
            sun_mesh.push(MeshVector {
                idx: [s, s + 1, s + 2, o, o + 1, o + 2],
                val: [-sps, cps, 1.0, -sa_s, -ca_s, 1.0],
            });
            ring_mesh.push(MeshVector {
                idx: [r, r + 1, r + 2, o, o + 1, o + 2],
                val: [-spr, cpr, 1.0, sa_r, -ca_r, -1.0],
            });
            let (sp, cp) = psi.sin_cos();
            let radial = MeshVector {
                idx: [c, c + 1, c + 2, o, o + 1, o + 2],
                val: [cp, sp, 0.0, -1.0, 0.0, 0.0],
            };
            let tangential = MeshVector {
                idx: [c, c + 1, c + 2, o, o + 1, o + 2],
                val: [-sp, cp, 1.0, 0.0, -1.0, 0.0],
            };
            radial.add_outer(&mut bearing, p.planet.k_p);
            tangential.add_outer(&mut bearing, p.planet.k_p);
        }
        Ok(PlanetaryMatrices {
            n,
            mass,
            gyro,
            centripetal,
            bearing,
            sun_mesh,
            ring_mesh,
            k_sp: p.k_sp,
            k_rp: p.k_rp,
        })
    }

    /// Number of planets N.
    pub fn planets(&self) -> usize {
        self.n
    }

    /// Number of degrees of freedom, 3(N + 3).
    pub fn dof(&self) -> usize {
        3 * (self.n + 3)
    }

    /// Mass matrix M = diag(m, m, I/r²) per body, kg.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// Gyroscopic matrix G (skew-symmetric, kg; multiply by Ωc in rad/s).
    pub fn gyroscopic(&self) -> &DMatrix<f64> {
        &self.gyro
    }

    /// Centripetal matrix K_Ω = diag(m, m, 0) per body (kg; multiply by Ωc²).
    pub fn centripetal(&self) -> &DMatrix<f64> {
        &self.centripetal
    }

    /// Bearing stiffness K_b (central supports and planet bearings), N/m.
    pub fn bearing_stiffness(&self) -> &DMatrix<f64> {
        &self.bearing
    }

    /// Sun–planet mesh deflection vectors δ_sn, one per planet.
    pub fn sun_mesh_vectors(&self) -> &[MeshVector] {
        &self.sun_mesh
    }

    /// Ring–planet mesh deflection vectors δ_rn, one per planet.
    pub fn ring_mesh_vectors(&self) -> &[MeshVector] {
        &self.ring_mesh
    }

    /// Mesh stiffness `K_m = Σn k_sp[n]·δ_sn δ_snᵀ + k_rp[n]·δ_rn δ_rnᵀ`, N/m, for per-planet
    /// mesh stiffness values (N/m, e.g. time-varying), written into `out` (overwritten; no
    /// allocation, so it can be called every time step).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`] if `k_sp` or `k_rp` does not have N entries or `out` is not
    /// dof × dof.
    pub fn mesh_stiffness_into(
        &self,
        k_sp: &[f64],
        k_rp: &[f64],
        out: &mut DMatrix<f64>,
    ) -> Result<()> {
        for (what, len) in [
            ("k_sp per planet", k_sp.len()),
            ("k_rp per planet", k_rp.len()),
        ] {
            if len != self.n {
                return Err(Error::LengthMismatch {
                    what: what.into(),
                    expected: self.n,
                    got: len,
                });
            }
        }
        if out.shape() != (self.dof(), self.dof()) {
            return Err(Error::LengthMismatch {
                what: "mesh stiffness output rows".into(),
                expected: self.dof(),
                got: out.nrows(),
            });
        }
        out.fill(0.0);
        for (v, &k) in self.sun_mesh.iter().zip(k_sp) {
            v.add_outer(out, k);
        }
        for (v, &k) in self.ring_mesh.iter().zip(k_rp) {
            v.add_outer(out, k);
        }
        Ok(())
    }

    /// K_m for per-planet mesh stiffness values (see [`PlanetaryMatrices::mesh_stiffness_into`]).
    ///
    /// # Errors
    /// As [`PlanetaryMatrices::mesh_stiffness_into`].
    pub fn mesh_stiffness(&self, k_sp: &[f64], k_rp: &[f64]) -> Result<DMatrix<f64>> {
        let mut out = DMatrix::zeros(self.dof(), self.dof());
        self.mesh_stiffness_into(k_sp, k_rp, &mut out)?;
        Ok(out)
    }

    /// K_b + K_m with the mean mesh stiffness k_sp, k_rp of the parameters at every mesh, N/m.
    pub fn mean_stiffness(&self) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(self.dof(), self.dof());
        for v in &self.sun_mesh {
            v.add_outer(&mut k, self.k_sp);
        }
        for v in &self.ring_mesh {
            v.add_outer(&mut k, self.k_rp);
        }
        k + &self.bearing
    }

    /// K_b + K_m(mean) − Ωc² K_Ω, N/m, for carrier speed `omega_c` in rad/s.
    pub fn effective_stiffness(&self, omega_c: f64) -> DMatrix<f64> {
        self.mean_stiffness() - &self.centripetal * (omega_c * omega_c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesh_vectors_reproduce_the_assembled_mesh_stiffness() {
        let p = PlanetaryParams::lin_parker_1999(4);
        let m = PlanetaryMatrices::new(&p).unwrap();
        let ks = [1e8, 2e8, 3e8, 4e8];
        let kr = [5e8, 6e8, 7e8, 8e8];
        let km = m.mesh_stiffness(&ks, &kr).unwrap();
        let q: Vec<f64> = (0..m.dof())
            .map(|i| ((i * 7 + 3) % 11) as f64 - 5.0)
            .collect();
        // Force from K_m q equals the sum of −k δ (δ·q) over the meshes.
        let mut f = vec![0.0; m.dof()];
        for (v, k) in m.sun_mesh_vectors().iter().zip(ks) {
            v.add_scaled_to(&mut f, k * v.dot(&q));
        }
        for (v, k) in m.ring_mesh_vectors().iter().zip(kr) {
            v.add_scaled_to(&mut f, k * v.dot(&q));
        }
        let kq = &km * crate::linalg::DVector::from_column_slice(&q);
        for i in 0..m.dof() {
            assert!((kq[i] - f[i]).abs() <= 1e-6 * kq.amax(), "{i}");
        }
        assert!(m.mesh_stiffness(&ks[..3], &kr).is_err());
    }
}
