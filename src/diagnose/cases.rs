//! Random simulated cases for validation and calibration: healthy, cracked or worn, at random
//! severity, speed, load, SNR and geometry.
//!
//! Geometry is drawn from the simulator-ready presets (`xiao2020`, `dds`, `helicopter`) and
//! from random valid single-stage planetary sets (ring fixed, sun input, equally spaced
//! planets: Zr = Zs + 2Zp, (Zs + Zr)/N integer, neighbouring planets clear:
//! (Zp + 2) < (Zs + Zp)·sin(π/N); Lin & Parker 1999 / oracles.md D1), with the lumped
//! parameters derived from the module (`PlanetaryParams::from_gearbox`).
//!
//! Severity ranges (DIGEST §1–2): root-crack depth 0.3–1.0 module at 45–70°; distributed
//! wear 0.03–0.2 module (≈ 0.05–0.3 mm at 1.5 mm, DIGEST §2 "medium" to "severe").

use serde::Serialize;

use crate::gearbox::{preset, Gearbox, Member, PlanetaryStage, Stage};
use crate::random::Rng;
use crate::sim::stiffness::{GearPair, MeshKind};
use crate::sim::{Fault, SimulationConfig};
use crate::{Error, Result};

/// The truth of one simulated case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseTruth {
    /// Case index.
    pub index: usize,
    /// Seed of the simulation.
    pub seed: u64,
    /// Gearbox name.
    pub gearbox: String,
    /// `healthy`, `cracked` or `worn`.
    pub label: String,
    /// Faulty member (`sun`, `planet`, `ring`), empty when healthy.
    pub member: String,
    /// Fault specification (`--fault` form), empty when healthy.
    pub fault: String,
    /// Input speed, r/min.
    pub rpm: f64,
    /// Input torque, N·m.
    pub torque_nm: f64,
    /// SNR, dB.
    pub snr_db: f64,
}

/// Where the case geometries come from.
#[derive(Debug, Clone, PartialEq)]
pub enum GeometryPool {
    /// Presets and random planetary sets (the default).
    Mixed,
    /// Only this gearbox.
    Fixed(Gearbox),
}

/// Nominal input speed range of a preset, r/min (around the papers' operating points).
fn rpm_range(name: &str) -> (f64, f64) {
    match name {
        "dds" => (1800.0, 3000.0),
        "helicopter" => (900.0, 1500.0),
        _ => (600.0, 2400.0),
    }
}

fn random_planetary(rng: &mut Rng) -> Gearbox {
    loop {
        let n = 3 + (rng.next_u64() % 3) as u32; // 3..5
        let zs = 15 + (rng.next_u64() % 26) as u32; // 15..40
        let zp = 15 + (rng.next_u64() % 26) as u32;
        let zr = zs + 2 * zp;
        let clear = (zp as f64 + 2.0) < (zs + zp) as f64 * (std::f64::consts::PI / n as f64).sin();
        if !(zs + zr).is_multiple_of(n) || !clear {
            continue;
        }
        let module = [1.5, 2.0, 2.5, 3.0][(rng.next_u64() % 4) as usize];
        let g = Gearbox {
            name: format!("planetary-{zs}-{zp}-{zr}x{n}"),
            source: Some("random valid planetary set (gearscope validate)".into()),
            stages: vec![Stage::Planetary(PlanetaryStage {
                sun: zs,
                planet: zp,
                ring: zr,
                planets: n,
                fixed: Member::Ring,
                input: Member::Sun,
                planet_angles_deg: None,
                module_mm: Some(module),
                pressure_angle_deg: Some(20.0),
                face_width_mm: Some(10.0 * module),
                lumped: None,
            })],
            bearings: Vec::new(),
        };
        // Both meshes must be valid involute pairs (no interference, contact ratio ≥ 1).
        let ok = [MeshKind::SunPlanet, MeshKind::PlanetRing]
            .iter()
            .all(|&k| GearPair::from_gearbox(&g, 1, k, 10.0 * module * 1e-3).is_ok());
        if ok {
            return g;
        }
    }
}

fn module_mm(g: &Gearbox) -> f64 {
    crate::sim::operating_point::planetary_module_mm(g).unwrap_or(2.0)
}

/// The carrier-relative rate of the slowest averaging period, per input Hz.
fn slowest_order(g: &Gearbox) -> Result<f64> {
    let m = super::gear_members(g)?;
    Ok(m.iter()
        .map(|m| m.period_order)
        .fold(f64::INFINITY, f64::min))
}

/// Draws case `index` of a run seeded by `seed`: the label cycles healthy / cracked / worn so
/// that the classes are balanced; everything else is random. Returns the simulation config
/// and the truth.
///
/// The record lasts long enough for 10 periods of the slowest member (1–6 s).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `snr` for a bad range.
pub fn draw_case(
    seed: u64,
    index: usize,
    snr_db: (f64, f64),
    pool: &GeometryPool,
) -> Result<(SimulationConfig, CaseTruth)> {
    if !(snr_db.0.is_finite() && snr_db.1.is_finite() && snr_db.0 <= snr_db.1) {
        return Err(Error::invalid(
            "snr",
            format!("need a finite range lo ≤ hi, got {snr_db:?}"),
        ));
    }
    let case_seed = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(index as u64);
    let mut rng = Rng::new(case_seed);
    let g = match pool {
        GeometryPool::Fixed(g) => g.clone(),
        GeometryPool::Mixed => match rng.next_u64() % 4 {
            0 => preset("xiao2020")?,
            1 => preset("dds")?,
            2 => preset("helicopter")?,
            _ => random_planetary(&mut rng),
        },
    };
    let (lo, hi) = rpm_range(&g.name);
    let rpm = lo + (hi - lo) * rng.uniform();
    let module = module_mm(&g) * 1e-3;
    let label = ["healthy", "cracked", "worn"][index % 3];
    let member = ["sun", "planet", "ring"][(rng.next_u64() % 3) as usize];
    let fault = match label {
        "cracked" => Some(Fault::Crack {
            member: member.into(),
            depth_m: module * (0.3 + 0.7 * rng.uniform()),
            angle_rad: (45.0 + 25.0 * rng.uniform()).to_radians(),
            tooth: 0,
        }),
        "worn" => Some(Fault::Wear {
            member: member.into(),
            depth_m: module * (0.03 + 0.17 * rng.uniform()),
        }),
        _ => None,
    };
    let snr = snr_db.0 + (snr_db.1 - snr_db.0) * rng.uniform();
    let mut cfg = SimulationConfig::new(g.clone());
    cfg.rpm = rpm;
    // Load: 0.3–1.5 of the nominal input torque.
    cfg.torque_nm = crate::sim::nominal_torque_nm(&g) * (0.3 + 1.2 * rng.uniform());
    let slow_hz = slowest_order(&g)? * rpm / 60.0;
    cfg.duration_s = (10.0 / slow_hz).clamp(1.0, 6.0);
    cfg.fs = 25_600.0;
    cfg.faults = fault.iter().cloned().collect();
    cfg.snr_db = Some(snr);
    cfg.seed = case_seed;
    let truth = CaseTruth {
        index,
        seed: case_seed,
        gearbox: g.name.clone(),
        label: label.into(),
        member: if fault.is_some() {
            member.into()
        } else {
            String::new()
        },
        fault: fault.map(|f| f.to_string()).unwrap_or_default(),
        rpm,
        torque_nm: cfg.torque_nm,
        snr_db: snr,
    };
    Ok((cfg, truth))
}
