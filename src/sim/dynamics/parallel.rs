//! Fixed-axis spur pair: pinion and gear on flexible bearings (4 DOF, Kahraman & Singh 1991
//! style translational–torsional pair along the line of action).
//!
//! ```text
//! q = [y_p, u_p, y_g, u_g]        y: bearing translation along the line of action (m)
//!                                 u = r_b·θ: rotation in translational units (m)
//! δ = y_p + u_p − y_g + u_g − e(t)                      mesh deflection (both rotations
//!                                                       counted positive in the sense that
//!                                                       compresses the mesh)
//! M q̈ + C q̇ + K_b q + f_m(t) v = F,   v = [1, 1, −1, 1],   F = [0, T/r_bp, 0, 0]
//! f_m = k(φ(t))·dz(δ, b) + c_m δ̇                        as the planetary meshes
//! ```
//! Supports: bearing stiffness k_b on y_p and y_g, damping 2 ζ_b √(k_b m); the gear is held
//! by a load coupling k_load on u_g (the next stage and the brake), so the pair has no
//! rigid-body mode. Masses are steel discs of the pitch diameter and face width
//! (I/r_b² = m/(2 cos²α)), unless the caller overrides them.

use super::planetary::{Mesh, MeshModulation, StiffnessCurve};
use super::rk4::OdeSystem;
use crate::sim::planetary::MeshVector;
use crate::{Error, Result};

/// Parameters of a [`ParallelModel`].
#[derive(Debug, Clone)]
pub struct ParallelSpec {
    /// Pinion mass, kg, and I/r_b², kg.
    pub pinion: (f64, f64),
    /// Gear mass, kg, and I/r_b², kg.
    pub gear: (f64, f64),
    /// Bearing stiffness (both shafts), N/m.
    pub bearing_n_per_m: f64,
    /// Load coupling on the gear rotation, N/m.
    pub load_n_per_m: f64,
    /// Pinion torque / pinion base radius, N.
    pub mesh_force_n: f64,
    /// Mesh stiffness curve.
    pub curve: StiffnessCurve,
    /// Mesh frequency, Hz.
    pub mesh_hz: f64,
    /// Backlash, m.
    pub backlash_m: f64,
    /// Mesh damping ratio.
    pub mesh_damping_ratio: f64,
    /// Bearing damping ratio.
    pub bearing_damping_ratio: f64,
}

/// The 4-DOF pair as an [`OdeSystem`] with state y = [q, q̇].
#[derive(Debug, Clone)]
pub struct ParallelModel {
    inv_mass: [f64; 4],
    k_diag: [f64; 4],
    c_diag: [f64; 4],
    force: [f64; 4],
    /// The mesh.
    pub mesh: Mesh,
    omega_max: f64,
    last_force: f64,
}

impl ParallelModel {
    /// Builds the model.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive mass, stiffness or frequency.
    pub fn new(s: &ParallelSpec) -> Result<ParallelModel> {
        for (name, v) in [
            ("pinion mass", s.pinion.0),
            ("pinion inertia", s.pinion.1),
            ("gear mass", s.gear.0),
            ("gear inertia", s.gear.1),
            ("bearing stiffness", s.bearing_n_per_m),
            ("load coupling", s.load_n_per_m),
            ("mesh frequency", s.mesh_hz),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    name,
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
        let m = [s.pinion.0, s.pinion.1, s.gear.0, s.gear.1];
        let kbar = s.curve.mean();
        let k_diag = [s.bearing_n_per_m, 0.0, s.bearing_n_per_m, s.load_n_per_m];
        let c_diag = [
            2.0 * s.bearing_damping_ratio * (s.bearing_n_per_m * m[0]).sqrt(),
            0.0,
            2.0 * s.bearing_damping_ratio * (s.bearing_n_per_m * m[2]).sqrt(),
            2.0 * s.bearing_damping_ratio * (s.load_n_per_m * m[3]).sqrt(),
        ];
        let m_eq = 1.0 / (1.0 / m[1] + 1.0 / m[3]);
        let mesh = Mesh {
            v: MeshVector {
                idx: [0, 1, 2, 3, 0, 0],
                val: [1.0, 1.0, -1.0, 1.0, 0.0, 0.0],
            },
            curve: s.curve.clone(),
            phase0: 0.0,
            mesh_hz: s.mesh_hz,
            damping: 2.0 * s.mesh_damping_ratio * (kbar * m_eq).sqrt(),
            backlash: s.backlash_m + s.curve.mean_error(),
            modulation: MeshModulation::default(),
            worn: s.curve.mean_error() > 0.0,
        };
        // Highest natural frequency bound: every spring on its lightest mass.
        let kmax = kbar.max(s.bearing_n_per_m).max(s.load_n_per_m) * 4.0;
        let mmin = m.iter().cloned().fold(f64::INFINITY, f64::min);
        Ok(ParallelModel {
            inv_mass: m.map(|v| 1.0 / v),
            k_diag,
            c_diag,
            force: [0.0, s.mesh_force_n, 0.0, 0.0],
            mesh,
            omega_max: (kmax / mmin).sqrt(),
            last_force: 0.0,
        })
    }

    /// An upper bound of the highest natural angular frequency, rad/s (Gershgorin-style).
    pub fn omega_max(&self) -> f64 {
        self.omega_max
    }

    /// Static deflection under the mean mesh stiffness (initial state, q̇ = 0).
    pub fn static_equilibrium(&self) -> Vec<f64> {
        // Mean mesh force = pinion force; bearings carry it, the load coupling reacts it.
        let f = self.force[1];
        let k = self.mesh.curve.mean();
        let y_p = -f / self.k_diag[0];
        let y_g = f / self.k_diag[2];
        let u_g = -f / self.k_diag[3];
        // δ = y_p + u_p − y_g + u_g = f/k.
        let u_p = f / k - y_p + y_g - u_g;
        vec![y_p, u_p, y_g, u_g, 0.0, 0.0, 0.0, 0.0]
    }

    /// Force the pair's bearings put on the housing along the line of action, N, at state `y`.
    pub fn housing_force(&self, y: &[f64]) -> f64 {
        self.k_diag[0] * y[0]
            + self.c_diag[0] * y[4]
            + self.k_diag[2] * y[2]
            + self.c_diag[2] * y[6]
    }

    /// Mesh force at the last [`OdeSystem::rhs`] call, N.
    pub fn last_mesh_force(&self) -> f64 {
        self.last_force
    }
}

impl OdeSystem for ParallelModel {
    fn dim(&self) -> usize {
        8
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (q, qd) = y.split_at(4);
        let (k, e) = self.mesh.state_at(t);
        let d = q[0] + q[1] - q[2] + q[3];
        let dd = qd[0] + qd[1] - qd[2] + qd[3];
        let fm = self.mesh.force(k, d - e, dd);
        self.last_force = fm;
        let v = [1.0, 1.0, -1.0, 1.0];
        for i in 0..4 {
            dy[i] = qd[i];
            let f = self.force[i] - self.k_diag[i] * q[i] - self.c_diag[i] * qd[i] - fm * v[i];
            dy[4 + i] = f * self.inv_mass[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::dynamics::Rk4;

    /// With constant mesh stiffness the static equilibrium is a fixed point: the mean mesh
    /// force equals the applied pinion force (force balance on u_p).
    #[test]
    fn static_equilibrium_is_a_fixed_point() {
        let m = ParallelModel::new(&ParallelSpec {
            pinion: (0.5, 0.3),
            gear: (2.0, 1.2),
            bearing_n_per_m: 2e8,
            load_n_per_m: 1e8,
            mesh_force_n: 800.0,
            curve: StiffnessCurve::Constant(3e8),
            mesh_hz: 500.0,
            backlash_m: 1e-4,
            mesh_damping_ratio: 0.05,
            bearing_damping_ratio: 0.02,
        })
        .unwrap();
        let mut model = m.clone();
        let mut y = m.static_equilibrium();
        let mut rk = Rk4::new(8);
        for i in 0..1000 {
            rk.step(&mut model, i as f64 * 1e-6, 1e-6, &mut y);
        }
        assert!(
            (model.last_mesh_force() / 800.0 - 1.0).abs() < 1e-9,
            "{}",
            model.last_mesh_force()
        );
        assert!(y[4..].iter().all(|v| v.abs() < 1e-9));
    }
}
