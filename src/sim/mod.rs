//! Lumped-parameter gearbox simulator.
//!
//! * [`stiffness`]: time-varying mesh stiffness (potential-energy method, root crack, wear,
//!   directly given Fourier and rectangular-wave stiffness).

pub mod stiffness;
