//! Diagnosis: label a recording healthy, cracked or worn, with the evidence behind the label.
//!
//! (Rules and their physical basis: see below; work in progress.)

mod bearing;
mod blind;
mod calibration;
mod cases;
mod decide;
mod features;
mod members;
mod pipeline;
mod reference;
mod sidecar;
mod validate;

pub use bearing::bearing_findings;
pub use blind::{discover, mesh_line, BlindStructure};
pub use calibration::{calibrate, calibration, simulate_features};
pub use cases::{draw_case, CaseTruth, GeometryPool};
pub use decide::{decide, Diagnosis, Evidence, Finding, ALPHA};
pub use features::{
    compute_features, features_of_angle_signal, samples_per_rev, Features, MemberFeatures,
    StageFeatures,
};
pub use members::{gear_members, GearMember};
pub use pipeline::{
    baseline_reference, diagnose_with, median_features, segment_features, setup, Setup, Speed,
};
pub use reference::{
    member_value, stage_value, Reference, Stat, MEMBER_FEATURES, MIN_SD, STAGE_FEATURES,
};
pub use sidecar::{self_description, SelfDescription};
pub use validate::{roc_auc, validate, CaseResult, SnrBand, ValidationReport, LABELS};
