//! Time-synchronous averaging (TSA) for any shaft of a gearbox, the regular / residual /
//! difference signals of a gear, and planetary vibration separation.
//!
//! The input is an [`AngleSignal`](crate::order::AngleSignal): a signal resampled uniformly in
//! the tach shaft's angle by order tracking, so speed variations are already removed. The
//! target shaft's speed ratio to the tach shaft comes from
//! [`Kinematics`](crate::gearbox::Kinematics) (`shaft.hz / input_hz`, or
//! `carrier_hz / sun_hz` …).
//!
//! ## Choices
//! * **Angle-domain averaging with exact-angle interpolation** (not an order-domain comb):
//!   revolutions of a shaft other than the tach shaft do not fall on sample boundaries, so each
//!   revolution is interpolated at its exact angles with an interpolating cubic B-spline
//!   (flat pass band, O(n)); see [`time_synchronous_average`].
//! * **Regular / residual / difference signals in the order domain**, on the FFT of one
//!   period of the TSA (exact, no filter transients); see [`gear_signals`].
//! * **Planetary separation** by McFadden's windowed, tooth-position-mapped averaging at exact
//!   angles (same interpolator); see [`separate_planetary`].
//! * The cubic B-spline lives in `interp.rs` (crate-internal) until order tracking provides
//!   a shared one.
//!
//! ## Contents
//!
//! | file | concept |
//! |---|---|
//! | `average.rs` | [`time_synchronous_average`], [`time_synchronous_average_weighted`], [`Tsa`] |
//! | `weights.rs` | [`RevolutionWeights`]: uniform or Hann-weighted revolutions (leakage of non-synchronous lines) |
//! | `gear_signals.rs` | [`gear_signals`], [`GearSignalParams`], [`GearSignals`] |
//! | `planetary.rs` | [`separate_planetary`], [`PlanetaryLayout`], [`SeparationParams`], [`PlanetWindow`], [`PlanetarySeparation`] |
//! | `interp.rs` | interpolating cubic B-spline (internal) |
//! | `order_domain.rs` | FFT of one period, synthesis, analytic signal, periodic decimation (internal) |

mod average;
mod gear_signals;
pub(crate) mod interp;
pub(crate) mod order_domain;
mod planetary;
mod weights;

pub(crate) use average::{
    synchronous_residual_cached, time_synchronous_average_and_hann_cached,
    time_synchronous_average_cached, time_synchronous_average_with_residual_cached, whole_density,
    SplineCache,
};
pub use average::{
    time_synchronous_average, time_synchronous_average_weighted,
    time_synchronous_average_weighted_with, time_synchronous_average_with, Tsa,
};
pub(crate) use gear_signals::check_gear;
pub use gear_signals::{gear_signals, gear_signals_with, GearSignalParams, GearSignals};
pub use planetary::{
    separate_planetary, separate_planetary_with, PlanetWindow, PlanetaryLayout,
    PlanetarySeparation, SeparationParams,
};
pub use weights::RevolutionWeights;
