//! The nominal operating point of a gearbox: the input torque it is designed to carry.

use crate::gearbox::{Gearbox, Stage};

/// Module of the first planetary stage that gives one, mm.
pub fn planetary_module_mm(g: &Gearbox) -> Option<f64> {
    g.stages.iter().find_map(|s| match s {
        Stage::Planetary(p) => p.module_mm,
        _ => None,
    })
}

/// Nominal input-shaft torque of `g`, N·m: the papers' operating points for the presets,
/// converted to the input shaft by lossless power flow (T_in = T_out·f_out/f_in) — xiao2020
/// 30 N·m on the sun (DIGEST §1); dds 300 N·m on the carrier at 1.015 Hz for a 40 Hz input
/// (DIGEST §2): 7.61 N·m; helicopter 87 643.66 N·m main-rotor torque on the carrier at
/// 258.155 r/min for a 1207.5 r/min sun (DIGEST §3): 18 737 N·m — and, for any other
/// gearbox, 30 N·m scaled with the module² (tooth bending capacity) from xiao2020's 2.25 mm
/// (the first planetary stage's module; 2 mm when none is given). The presets are matched
/// by name.
///
/// Why it matters: a set far below its design load only rattles in its backlash (measured:
/// the helicopter at 117 N·m loses contact on every mesh, healthy; at 30 N·m, `simulate`'s
/// former default, its sun offsets were labelled worn), and one far above it is out of the
/// papers' range (dds at 30 N·m: 4× its design point).
///
/// ```
/// use gearscope::gearbox::preset;
/// use gearscope::sim::nominal_torque_nm;
/// // DIGEST §3: 87 643.66 N·m at 258.155 r/min on the carrier, 1207.5 r/min on the sun.
/// let t = nominal_torque_nm(&preset("helicopter").unwrap());
/// assert!((t - 87_643.66 * 258.155 / 1207.5).abs() < 1e-9);
/// assert!((t - 18_737.0).abs() < 1.0);
/// assert_eq!(nominal_torque_nm(&preset("xiao2020").unwrap()), 30.0);
/// ```
pub fn nominal_torque_nm(g: &Gearbox) -> f64 {
    match g.name.as_str() {
        "xiao2020" => 30.0,
        "dds" => 300.0 * 1.015 / 40.0,
        "helicopter" => 87_643.66 * 258.155 / 1207.5,
        _ => {
            let module_m = planetary_module_mm(g).unwrap_or(2.0) * 1e-3;
            30.0 * (module_m / 2.25e-3).powi(2)
        }
    }
}
