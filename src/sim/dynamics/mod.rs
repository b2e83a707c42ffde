//! Time integration of the lumped-parameter models.
//!
//! | module | concept |
//! |---|---|
//! | [`rk4`] | fixed-step classical Runge–Kutta over an [`rk4::OdeSystem`] |
//! | [`parallel`] | the fixed-axis spur pair (pinion, gear, bearings) in the time domain |
//! | [`planetary`] | the N-planet translational–torsional model in the time domain |

pub mod parallel;
pub mod planetary;
pub mod rk4;

pub use parallel::{ParallelModel, ParallelSpec};
pub use planetary::{Mesh, MeshModulation, PlanetaryModel, PlanetaryModelSpec, StiffnessCurve};
pub use rk4::{OdeSystem, Rk4};
