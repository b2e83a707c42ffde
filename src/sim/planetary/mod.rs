//! Translational–torsional lumped-parameter model of a simple planetary stage
//! (Lin & Parker 1999; Cooley & Parker 2012; DIGEST §1; oracles.md A1–A6).
//!
//! * [`params`]: [`PlanetaryParams`], the per-body masses, inertias and stiffnesses, with the
//!   published example systems and the construction from a [`crate::gearbox::Gearbox`];
//! * [`matrices`]: [`PlanetaryMatrices`], M, G, K_Ω, K_b, K_m and the mesh deflection vectors;
//! * [`modes`]: [`modal_analysis`] (natural frequencies, mode types, multiplicities) and
//!   [`gyroscopic_frequencies`] (carrier-speed dependence).

pub mod matrices;
pub mod modes;
pub mod params;

pub use matrices::{Body, MeshVector, PlanetaryMatrices};
pub use modes::{gyroscopic_frequencies, modal_analysis, Mode, ModeGroup, ModeKind, Modes};
pub use params::{equal_spacing, CentralBody, PlanetBody, PlanetaryParams};
