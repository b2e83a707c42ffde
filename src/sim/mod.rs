//! Lumped-parameter gearbox simulator (table of contents).
//!
//! | module | concept |
//! |---|---|
//! | [`bearing`] | ball-bearing radial stiffness by Hertz contact vs cage angle |
//! | [`planetary`] | translational–torsional planetary model: parameters, matrices, modes |
//! | [`dynamics`] | time integration (RK4) of the planetary model |
//! | [`operating_point`] | the nominal input torque of a gearbox (the papers' operating points) |
//! | [`sensor`] | the fixed housing accelerometer: planet-pass window, structural resonance, noise, tach |
//! | [`simulate`](mod@simulate) | a simulated recording with its ground truth |
//! | [`stiffness`] | time-varying mesh stiffness: potential-energy method, root crack, wear, Fourier and rectangular-wave stiffness |

pub mod bearing;
pub mod decimate;
pub mod dynamics;
pub mod operating_point;
pub mod planetary;
pub mod sensor;
pub mod simulate;
pub mod stiffness;

pub use operating_point::nominal_torque_nm;
pub use simulate::{
    simulate, Fault, GroundTruth, Simulation, SimulationConfig, MAX_INTERNAL_SAMPLES, SNR_LIMIT_DB,
};
