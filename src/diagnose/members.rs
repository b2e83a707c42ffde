//! The gears of a gearbox that can carry a tooth fault, with the periods and rates, in orders
//! of the input shaft, at which a fault on each shows itself.

use serde::Serialize;

use crate::gearbox::{Gearbox, Kinematics, StageKinematics};
use crate::Result;

/// One toothed member and where its faults appear, in **orders of the input shaft** (cycles
/// per input revolution), so the same description holds at any speed.
///
/// | member | `teeth` Z | `period_order` (averaging period) | `fault_order` (local-fault impacts, fixed frame) |
/// |---|---|---|---|
/// | sun | Zs | \|fs − fc\| | \|fs\|: the cracked tooth passes a fixed sensor once per absolute turn (sidebands fm ± n·fs, DIGEST §1; McFadden & Smith 1985), lines at k·fs ± j·fc |
/// | planet | Zp | \|fp − fc\| (planet relative to its carrier) | 2·\|fp − fc\| (one tooth meets sun and ring), lines ± j·fc |
/// | ring | Zr | \|fr − fc\| | N·\|fr − fc\| |
/// | pinion, gear | Z | shaft rate f | f |
///
/// In one averaging period each member meshes `teeth` times, so its mesh order in the TSA is
/// Z (DIGEST §1, oracles.md F1/F2; McFadden & Smith 1985 for the planetary rates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearMember {
    /// Stage index (0-based, in the gearbox's power-flow order).
    pub stage: usize,
    /// `sun`, `planet`, `ring`, `pinion` (driver) or `gear` (driven).
    pub member: String,
    /// Teeth.
    pub teeth: u32,
    /// Rate of the averaging period, orders of the input shaft.
    pub period_order: f64,
    /// Rate of a local fault's impacts in the fixed frame, orders of the input shaft.
    pub fault_order: f64,
    /// Mesh frequency of the stage, orders of the input shaft.
    pub mesh_order: f64,
    /// Amplitude modulation of a fault's lines seen by a fixed sensor, orders (the carrier
    /// rate for sun and planet faults, which the planet-pass window modulates: lines at
    /// k·fault ± j·fc; `None` otherwise).
    pub modulation_order: Option<f64>,
}

impl GearMember {
    /// Display name: `sun`, or `stage2.pinion` when the gearbox has more than one stage.
    pub fn label(&self, stages: usize) -> String {
        if stages > 1 {
            format!("stage{}.{}", self.stage + 1, self.member)
        } else {
            self.member.clone()
        }
    }
}

/// Every toothed member of `g` (a planetary stage gives sun, planet, ring; a parallel stage
/// pinion and gear; a double-planet stage sun and ring). A fixed ring is included (its teeth
/// pass the planets at N·fc).
///
/// # Errors
/// Those of [`Kinematics::compute`] (an invalid gearbox).
///
/// ```
/// use gearscope::diagnose::gear_members;
/// use gearscope::gearbox::preset;
/// let m = gear_members(&preset("xiao2020").unwrap()).unwrap();
/// let sun = m.iter().find(|m| m.member == "sun").unwrap();
/// // Zs = 28, Zr = 71, ring fixed: fc = 28/99 of the input, sun relative rate 71/99.
/// assert!((sun.period_order - 71.0 / 99.0).abs() < 1e-12);
/// assert!((sun.mesh_order / sun.period_order - 28.0).abs() < 1e-9);
/// ```
pub fn gear_members(g: &Gearbox) -> Result<Vec<GearMember>> {
    let k = Kinematics::compute(g, 1.0)?;
    let mut out = Vec::new();
    for st in &k.stages {
        match st {
            StageKinematics::Parallel(p) => {
                let stage = p.stage.saturating_sub(1);
                for (member, f) in [("pinion", p.driver_hz), ("gear", p.driven_hz)] {
                    let f = f.abs();
                    out.push(GearMember {
                        stage,
                        member: member.into(),
                        teeth: (p.mesh_hz / f).round() as u32,
                        period_order: f,
                        fault_order: f,
                        mesh_order: p.mesh_hz,
                        modulation_order: None,
                    });
                }
            }
            StageKinematics::Planetary(p) => {
                let stage = p.stage.saturating_sub(1);
                let n = p.planets as f64;
                let sun_rel = (p.sun_hz - p.carrier_hz).abs();
                let ring_rel = (p.ring_hz - p.carrier_hz).abs();
                let fc = p.carrier_hz.abs();
                let mut push = |member: &str, rel: f64, fault: f64, modulated: bool| {
                    if rel > 0.0 && rel.is_finite() {
                        out.push(GearMember {
                            stage,
                            member: member.into(),
                            teeth: (p.mesh_hz / rel).round() as u32,
                            period_order: rel,
                            fault_order: fault,
                            mesh_order: p.mesh_hz,
                            modulation_order: (modulated && fc > 0.0).then_some(fc),
                        });
                    }
                };
                push("sun", sun_rel, p.sun_hz.abs(), true);
                if p.planet_rows.len() == 1 {
                    let rel = p.planet_rows[0].relative_hz.abs();
                    push("planet", rel, 2.0 * rel, true);
                }
                push("ring", ring_rel, n * ring_rel, false);
            }
        }
    }
    Ok(out)
}

/// The bearing rates of `k` — FTF, BPFO, BPFI, BSF and the bearing's shaft rate of every
/// `[[bearing]]` — in orders of the input shaft. Healthy lines are modulated at these rates
/// (a Hertzian bearing's stiffness varies with the cage angle; DIGEST §1: healthy fm ± f_b), so
/// the non-synchronous excess ([`super::nonsync_excess`]) masks them. Empty when the input
/// rate is not positive.
///
/// ```
/// use gearscope::diagnose::bearing_orders;
/// use gearscope::gearbox::{preset, Kinematics};
/// let k = Kinematics::compute(&preset("6205").unwrap(), 1797.0 / 60.0).unwrap();
/// let o = bearing_orders(&k);
/// // BPFO of a 6205 is 3.585 orders of its shaft (oracles.md D1: 107.36 Hz at 29.95 Hz).
/// assert!((o[1] - 107.364 / (1797.0 / 60.0)).abs() < 1e-3);
/// ```
pub fn bearing_orders(k: &Kinematics) -> Vec<f64> {
    if k.input_hz.is_nan() || k.input_hz <= 0.0 {
        return Vec::new();
    }
    k.bearings
        .iter()
        .flat_map(|b| {
            let f = &b.frequencies;
            [f.ftf, f.bpfo, f.bpfi, f.bsf, f.shaft_hz]
        })
        .map(|hz| hz / k.input_hz)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gearbox::preset;

    #[test]
    fn dds_members_have_integer_mesh_orders() {
        // oracles.md F1 (dds at 2400 r/min): fm = 101.5 Hz for the planetary stage, 40 Hz input.
        let m = gear_members(&preset("dds").unwrap()).unwrap();
        for g in &m {
            let z = g.mesh_order / g.period_order;
            assert!((z - g.teeth as f64).abs() < 1e-6, "{g:?}");
        }
        let ring = m.iter().find(|g| g.member == "ring").unwrap();
        assert!((ring.mesh_order * 40.0 - 101.5).abs() < 1e-3);
    }
}
