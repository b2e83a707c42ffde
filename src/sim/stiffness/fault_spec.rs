//! Tooth faults and their text form (`--fault SPEC`).
//!
//! ```text
//! crack:member=sun,depth=1.8mm,angle=60deg,tooth=0     root crack (tooth defaults to 0)
//! wear:member=planet,depth=0.2mm                       distributed wear on every tooth
//! ```
//!
//! Lengths take `m`, `mm`, `um`/`µm`; angles `deg`/`°` or `rad`. A unit is required.

use super::crack::RootCrack;
use crate::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// A fault on one member of a gear pair.
#[derive(Debug, Clone, PartialEq)]
pub enum ToothFault {
    /// A root crack on tooth `tooth` (0-based; tooth 0 enters the mesh at angle 0).
    Crack {
        /// Member name (`sun`, `planet`, `ring`, `driver`, `driven`, …).
        member: String,
        /// Tooth index, 0-based.
        tooth: u32,
        /// Crack geometry.
        crack: RootCrack,
    },
    /// Archard-shaped distributed wear of maximum depth `depth_m` (m) on every tooth's loaded
    /// flank (see [`super::wear`]).
    Wear {
        /// Member name.
        member: String,
        /// Maximum wear depth, m.
        depth_m: f64,
    },
}

impl ToothFault {
    /// The member the fault is on.
    pub fn member(&self) -> &str {
        match self {
            ToothFault::Crack { member, .. } | ToothFault::Wear { member, .. } => member,
        }
    }
}

fn length(key: &str, v: &str) -> Result<f64> {
    let v = v.trim();
    let (num, scale) = if let Some(n) = v.strip_suffix("mm") {
        (n, 1e-3)
    } else if let Some(n) = v.strip_suffix("um").or_else(|| v.strip_suffix("µm")) {
        (n, 1e-6)
    } else if let Some(n) = v.strip_suffix('m') {
        (n, 1.0)
    } else {
        return Err(Error::invalid(
            format!("fault `{key}`"),
            format!("`{v}` needs a length unit (m, mm, um), e.g. 1.8mm"),
        ));
    };
    let x: f64 = num.trim().parse().map_err(|_| {
        Error::invalid(
            format!("fault `{key}`"),
            format!("`{v}` is not a number with a unit"),
        )
    })?;
    Ok(x * scale)
}

fn angle(key: &str, v: &str) -> Result<f64> {
    let v = v.trim();
    let (num, deg) = if let Some(n) = v.strip_suffix("deg").or_else(|| v.strip_suffix('°')) {
        (n, true)
    } else if let Some(n) = v.strip_suffix("rad") {
        (n, false)
    } else {
        return Err(Error::invalid(
            format!("fault `{key}`"),
            format!("`{v}` needs an angle unit (deg, rad), e.g. 60deg"),
        ));
    };
    let x: f64 = num.trim().parse().map_err(|_| {
        Error::invalid(
            format!("fault `{key}`"),
            format!("`{v}` is not a number with a unit"),
        )
    })?;
    Ok(if deg { x.to_radians() } else { x })
}

impl FromStr for ToothFault {
    type Err = Error;

    /// Parses the module-level grammar.
    ///
    /// # Errors
    /// [`Error::Unknown`] for an unknown fault kind; [`Error::InvalidParameter`] naming the
    /// key for an unknown, repeated, missing or malformed key.
    fn from_str(s: &str) -> Result<Self> {
        let (kind, rest) = s.split_once(':').unwrap_or((s, ""));
        let kind = kind.trim().to_ascii_lowercase();
        let known: &[&str] = match kind.as_str() {
            "crack" => &["member", "depth", "angle", "tooth"],
            "wear" => &["member", "depth"],
            _ => {
                return Err(Error::Unknown {
                    kind: "fault kind".into(),
                    name: kind,
                    known: "crack, wear".into(),
                })
            }
        };
        let mut kv: Vec<(String, String)> = Vec::new();
        for part in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (k, v) = part
                .split_once('=')
                .ok_or_else(|| Error::invalid(format!("fault `{part}`"), "expected key=value"))?;
            let k = k.trim().to_ascii_lowercase();
            if !known.contains(&k.as_str()) {
                return Err(Error::invalid(
                    format!("fault key `{k}`"),
                    format!("unknown for {kind}; known: {}", known.join(", ")),
                ));
            }
            if kv.iter().any(|(a, _)| *a == k) {
                return Err(Error::invalid(format!("fault key `{k}`"), "given twice"));
            }
            kv.push((k, v.trim().to_string()));
        }
        let get = |k: &str| kv.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str());
        let req = |k: &str| {
            get(k).ok_or_else(|| {
                Error::invalid(format!("fault key `{k}`"), format!("required for {kind}"))
            })
        };
        let member = req("member")?.to_ascii_lowercase();
        let depth = length("depth", req("depth")?)?;
        if kind == "crack" {
            let a = angle("angle", req("angle")?)?;
            let tooth = match get("tooth") {
                None => 0,
                Some(t) => t.parse().map_err(|_| {
                    Error::invalid(
                        "fault key `tooth`",
                        format!("`{t}` is not a tooth index ≥ 0"),
                    )
                })?,
            };
            Ok(ToothFault::Crack {
                member,
                tooth,
                crack: RootCrack {
                    depth_m: depth,
                    angle_rad: a,
                },
            })
        } else {
            Ok(ToothFault::Wear {
                member,
                depth_m: depth,
            })
        }
    }
}

/// Up to 6 decimals, trailing zeros trimmed (1.8000000000000003 → "1.8").
fn short(x: f64) -> String {
    crate::text::decimal(x)
}

impl fmt::Display for ToothFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ToothFault::Crack {
                member,
                tooth,
                crack,
            } => write!(
                f,
                "crack:member={member},depth={}mm,angle={}deg,tooth={tooth}",
                short(crack.depth_m * 1e3),
                short(crack.angle_rad.to_degrees())
            ),
            ToothFault::Wear { member, depth_m } => {
                write!(f, "wear:member={member},depth={}mm", short(depth_m * 1e3))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_kinds_and_round_trips() {
        let c: ToothFault = "crack:member=sun,depth=1.8mm,angle=60deg,tooth=3"
            .parse()
            .unwrap();
        match &c {
            ToothFault::Crack {
                member,
                tooth,
                crack,
            } => {
                assert_eq!(member, "sun");
                assert_eq!(*tooth, 3);
                assert!((crack.depth_m - 1.8e-3).abs() < 1e-15);
                assert!((crack.angle_rad - 60f64.to_radians()).abs() < 1e-15);
            }
            _ => panic!(),
        }
        assert_eq!(
            c.to_string(),
            "crack:member=sun,depth=1.8mm,angle=60deg,tooth=3"
        );
        let w: ToothFault = "wear:member=planet,depth=200um".parse().unwrap();
        assert_eq!(
            w,
            ToothFault::Wear {
                member: "planet".into(),
                depth_m: 200.0 * 1e-6
            }
        );
    }

    #[test]
    fn errors_name_the_bad_key() {
        let e = |s: &str| s.parse::<ToothFault>().unwrap_err().to_string();
        assert!(e("crack:member=sun,depth=1mm,angle=1rad,size=2").contains("`size`"));
        assert!(e("crack:member=sun,depth=1,angle=1rad").contains("`depth`"));
        assert!(e("crack:member=sun,depth=1mm").contains("`angle`"));
        assert!(e("pit:member=sun").contains("pit"));
        assert!(e("wear:member=sun,depth=1mm,depth=2mm").contains("twice"));
        assert!(e("crack:member=sun,depth=1mm,angle=1rad,tooth=-1").contains("`tooth`"));
    }
}
