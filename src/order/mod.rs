//! Order tracking: tach pulses, shaft angle, resampling to uniform angle.
//!
//! On this branch only [`AngleSignal`], the type the time-synchronous average consumes, is
//! defined; the tach processing and the resampler arrive with the `order` branch.
//!
//! | file | concept |
//! |---|---|
//! | `angle_signal.rs` | [`AngleSignal`]: a signal uniformly sampled in shaft angle |

mod angle_signal;

pub use angle_signal::AngleSignal;
