//! Lumped-parameter gearbox simulator (table of contents).
//!
//! | module | concept |
//! |---|---|
//! | [`bearing`] | ball-bearing radial stiffness by Hertz contact vs cage angle |
//! | [`planetary`] | translational–torsional planetary model: parameters, matrices, modes |
//! | [`stiffness`] | time-varying mesh stiffness: potential-energy method, root crack, wear, Fourier and rectangular-wave stiffness |

pub mod bearing;
pub mod planetary;
pub mod stiffness;
