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
    /// What the sidecar holds but could not be used, each with the reason (a file that does
    /// not parse, a `gearbox_description` that is not a valid gearbox, an `rpm` that is not a
    /// positive number, `channels` that are not names). Without these a broken sidecar was
    /// ignored in silence: a truncated one sent a simulated record to blind mode, whose
    /// refusal did not mention the sidecar at all.
    pub problems: Vec<String>,
}

/// Reads the sidecar beside `path` (if any) and the recording's numeric metadata. Only the
/// machine description and the speed are taken — never a label or fault field, which the
/// diagnosis must not see.
pub fn self_description(path: &Path, rec: &Recording) -> SelfDescription {
    let mut d = SelfDescription::default();
    let side = path.with_extension("json");
    if side != path {
        read_sidecar(&side, &mut d);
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

/// The sidecar's gearbox, speed and channel names into `d`; what is there but unusable into
/// `d.problems`. A missing sidecar is no problem.
fn read_sidecar(side: &Path, d: &mut SelfDescription) {
    let name = side.display();
    let text = match std::fs::read_to_string(side) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return,
        Err(e) => {
            d.problems
                .push(format!("sidecar {name} not read ({e}): not used"));
            return;
        }
    };
    let v = match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(v) => v,
        Err(e) => {
            d.problems
                .push(format!("sidecar {name} does not parse ({e}): not used"));
            return;
        }
    };
    if let Some(g) = v.get("gearbox_description") {
        match serde_json::from_value::<Gearbox>(g.clone())
            .map_err(|e| e.to_string())
            .and_then(|g| g.validate().map(|_| g).map_err(|e| e.to_string()))
        {
            Ok(g) => {
                d.gearbox = Some(g);
                d.gearbox_note = Some(format!("gearbox from {name}"));
            }
            Err(e) => d.problems.push(format!(
                "sidecar {name}: `gearbox_description` is not a valid gearbox ({e}): not used"
            )),
        }
    }
    if let Some(c) = v.get("channels") {
        match c.as_array().and_then(|a| {
            a.iter()
                .map(|n| n.as_str().map(String::from))
                .collect::<Option<Vec<String>>>()
        }) {
            Some(names) => d.channels = names,
            None => d.problems.push(format!(
                "sidecar {name}: `channels` is not a list of names: not used"
            )),
        }
    }
    if let Some(r) = v.get("rpm") {
        match r.as_f64() {
            Some(x) if x.is_finite() && x > 0.0 => {
                d.rpm = Some(x);
                d.rpm_note = Some(format!("rpm from {name}"));
            }
            _ => d.problems.push(format!(
                "sidecar {name}: `rpm` is {r}, not a positive number of r/min: not used"
            )),
        }
    }
}
