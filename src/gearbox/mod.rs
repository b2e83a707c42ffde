//! Gearbox descriptions and their kinematics.
//!
//! * [`description`]: the TOML format ([`Gearbox`], [`Stage`], [`BearingSpec`]) and its validation;
//! * [`presets`]: the built-in gearboxes of the seed papers, with sources;
//! * [`kinematics`]: shaft speeds, mesh, carrier, planet-pass and local-fault frequencies;
//! * [`bearing`]: rolling-bearing FTF, BPFO, BPFI, BSF.

pub mod bearing;
pub mod description;
pub mod kinematics;
pub mod presets;

pub use bearing::BearingFrequencies;
pub use description::{
    BearingSpec, DoublePlanetaryStage, Gearbox, Lumped, Member, ParallelStage, PlanetaryStage,
    Stage,
};
pub use kinematics::{
    BearingKinematics, Kinematics, Line, ParallelKinematics, Phasing, PlanetRow,
    PlanetaryKinematics, ShaftSpeed, StageKinematics,
};
pub use presets::{load, preset, preset_names, preset_toml};
