//! Time-varying mesh stiffness (TVMS) of spur gear pairs.
//!
//! | file | concept |
//! |---|---|
//! | [`geometry`] | involute geometry, working pressure angle, line of action, contact ratio |
//! | [`potential_energy`] | Hertz, bending, shear, axial, fillet-foundation compliances (C1, C2) |
//! | [`crack`] | root crack (C3) |
//! | [`wear`] | Archard-shaped distributed wear, backlash growth (C5) |
//! | [`fault_spec`] | [`ToothFault`] and its `crack:…` / `wear:…` text form |
//! | [`tvms`] | [`mesh_stiffness`] → [`MeshStiffness`] over one revolution |
//! | [`series`] | directly given stiffness: Fourier series (DIGEST §3), rectangular wave (§4) |
//!
//! References: Yang & Lin 1987; Tian 2004; Wu, Zuo & Parey 2008 (crack); Sainsot, Velex &
//! Duverger 2004 (fillet); Flodin & Andersson 1997 (wear). Oracles:
//! `shared/reference/oracles.md` C1–C5.

pub mod crack;
pub mod fault_spec;
pub mod geometry;
pub mod potential_energy;
mod quadrature;
pub mod series;
pub mod tvms;
pub mod wear;

pub use crack::RootCrack;
pub use fault_spec::ToothFault;
pub use geometry::{Gear, GearKind, GearPair, Material, MeshKind, Side, DEFAULT_FACE_WIDTH_M};
pub use series::{FourierStiffness, RectangularWave};
pub use tvms::{mesh_stiffness, MeshStiffness, StiffnessReduction, MAX_SAMPLES_PER_MESH};
pub use wear::WearProfile;
