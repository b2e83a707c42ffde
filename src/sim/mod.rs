//! Lumped-parameter gearbox simulator (table of contents).
//!
//! | module | concept |
//! |---|---|
//! | [`planetary`] | translational–torsional planetary model: parameters, matrices, modes |
//! | [`stiffness`] | time-varying mesh stiffness: potential-energy method, root crack, wear, Fourier and rectangular-wave stiffness |

pub mod planetary;
pub mod stiffness;
