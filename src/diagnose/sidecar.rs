//! Machine and speed from a recording's own metadata: the simulator's JSON sidecar
//! (`file.json` beside `file.wav`) and the RPM variable of a CWRU-style `.mat` file.

use std::path::Path;

use crate::gearbox::Gearbox;
use crate::io::Recording;

/// What a recording says about itself.
#[derive(Debug, Clone, Default)]
pub struct SelfDescription {
    /// The gearbox (sidecar `gearbox_description`).
    pub gearbox: Option<Gearbox>,
    /// Input speed, r/min (sidecar `rpm`, or a `…RPM` metadata variable).
    pub rpm: Option<f64>,
    /// Channel names (sidecar `channels`), e.g. `housing_accel`, `tach`.
    pub channels: Vec<String>,
    /// Where the gearbox came from (`gearbox from …`), when it did.
    pub gearbox_note: Option<String>,
    /// Where the speed came from (`rpm from …`), when it did.
    pub rpm_note: Option<String>,
}

/// Reads the sidecar beside `path` (if any) and the recording's numeric metadata. Only the
/// machine description and the speed are taken — never a label or fault field, which the
/// diagnosis must not see.
pub fn self_description(path: &Path, rec: &Recording) -> SelfDescription {
    let mut d = SelfDescription::default();
    let side = path.with_extension("json");
    if side != path {
        if let Ok(text) = std::fs::read_to_string(&side) {
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) {
                if let Some(g) = v
                    .get("gearbox_description")
                    .and_then(|g| serde_json::from_value::<Gearbox>(g.clone()).ok())
                {
                    d.gearbox = Some(g);
                    d.gearbox_note = Some(format!("gearbox from {}", side.display()));
                }
                if let Some(c) = v.get("channels").and_then(|c| c.as_array()) {
                    d.channels = c
                        .iter()
                        .filter_map(|n| n.as_str().map(String::from))
                        .collect();
                }
                if let Some(r) = v.get("rpm").and_then(|r| r.as_f64()) {
                    d.rpm = Some(r);
                    d.rpm_note = Some(format!("rpm from {}", side.display()));
                }
            }
        }
    }
    if d.rpm.is_none() {
        if let Some((k, v)) = rec
            .metadata
            .iter()
            .find(|(k, v)| k.to_ascii_uppercase().ends_with("RPM") && v.is_finite() && *v > 0.0)
        {
            d.rpm = Some(*v);
            d.rpm_note = Some(format!("rpm from metadata `{k}`"));
        }
    }
    d
}
