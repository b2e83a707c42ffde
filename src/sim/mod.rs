//! Lumped-parameter gearbox simulator (table of contents).
//!
//! | module | concept |
//! |---|---|
//! | [`planetary`] | translational–torsional planetary model: parameters, matrices, modes |

pub mod planetary;
