//! Built-in gearbox presets, each with its source (../shared/seeds/DIGEST.md,
//! ../shared/reference/oracles.md). The TOML texts live in `src/gearbox/presets/` and are
//! compiled in, so `gearscope gearbox show NAME` prints exactly what is parsed.
//!
//! | name | what | source |
//! |---|---|---|
//! | `xiao2020` | planetary 28/20/71 × 3, ring fixed, module 2.25, 9 × 12 mm ball bearing | DIGEST §1 |
//! | `dds` | parallel 29/100, 36/90, planetary 28/36/100 × 4 | DIGEST §2, oracles G2 |
//! | `helicopter` | planetary 62/83/228 × 5, module 8 | DIGEST §3, oracles G3 |
//! | `two-speed` | double-planet low gear, carrier held (tooth counts ours) | DIGEST §4 |
//! | `lin-parker-1999` | the modal example (tooth counts ours) | oracles A1 |
//! | `6205` | one shaft with the CWRU drive-end bearing, no gears | oracles D1 |

use super::Gearbox;
use crate::{Error, Result};
use std::path::Path;

const PRESETS: &[(&str, &str)] = &[
    ("xiao2020", include_str!("presets/xiao2020.toml")),
    ("dds", include_str!("presets/dds.toml")),
    ("helicopter", include_str!("presets/helicopter.toml")),
    ("two-speed", include_str!("presets/two-speed.toml")),
    (
        "lin-parker-1999",
        include_str!("presets/lin-parker-1999.toml"),
    ),
    ("6205", include_str!("presets/6205.toml")),
];

/// Names of the built-in presets, in documentation order.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

fn unknown(name: &str) -> Error {
    Error::Unknown {
        kind: "gearbox preset".into(),
        name: name.into(),
        known: preset_names().join(", "),
    }
}

/// The TOML text of a preset (with its source comments).
///
/// # Errors
/// [`Error::Unknown`] listing the presets.
pub fn preset_toml(name: &str) -> Result<&'static str> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .ok_or_else(|| unknown(name))
}

/// A preset, parsed and validated.
///
/// # Errors
/// [`Error::Unknown`] listing the presets.
///
/// ```
/// let g = gearscope::gearbox::preset("dds").unwrap();
/// assert_eq!(g.stages.len(), 3);
/// ```
pub fn preset(name: &str) -> Result<Gearbox> {
    Gearbox::from_toml_str(preset_toml(name)?, name)
}

/// Resolves a `--gearbox` argument: a path to a TOML file if one exists (or the argument ends
/// in `.toml`), otherwise a preset name.
///
/// # Errors
/// [`Error::Io`]/[`Error::Format`] for a bad file, [`Error::Unknown`] for an unknown preset.
pub fn load(spec: &str) -> Result<Gearbox> {
    let p = Path::new(spec);
    if p.is_file() || spec.ends_with(".toml") {
        Gearbox::from_file(p)
    } else {
        preset(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_parses_and_validates() {
        for n in preset_names() {
            let g = preset(n).unwrap_or_else(|e| panic!("{n}: {e}"));
            assert_eq!(g.name, n);
        }
        assert!(matches!(preset("nope"), Err(Error::Unknown { .. })));
    }
}
