//! Run-time CPU feature checks for the few hot loops compiled twice, and for the IIR
//! filter's hand-written AVX2 wavefront (internal).
//!
//! Why: the default x86-64 target has SSE2 only: two `f64` per vector, and no packed
//! conversion between `f64` and 64-bit integers, so loops that index by a computed position
//! (the cubic spline's taps, the angle-to-time walk of order tracking) run one value at a
//! time. Compiled for AVX2 (x86 CPUs since 2013–2015) the same loops run four wide. The loop
//! bodies are the same source compiled twice (`#[target_feature]`), chosen at run time: the
//! same IEEE operations in the same order (Rust never contracts `a·b + c` into an FMA), so
//! the results are bit-identical on every CPU — checked by the diagnosis and calibration
//! md5s, by `committed_calibration_regenerates_bit_exactly`, and per loop by a test that
//! runs both.
//!
//! The loops: the cubic spline's row evaluation (`tsa::interp`, every TSA and the
//! resampling to angle), the angle-to-time run solver of order tracking (`order::angle`),
//! the TSA's Welford pass (`tsa::average`) and the amplitude spectrum's magnitudes
//! (`spectral::amplitude`). Measured on the 60 s bench record (perf samples at 4 kHz,
//! one core): spline 233 → 159, run solver 98 → 41 with AVX2; AVX-512 DQ/VL (packed
//! `f64 ↔ i64`) gave 152 and 29, not worth a third version. Wall time −4…7 %. The
//! kurtogram's complex FIR loop gained nothing compiled for AVX-512 (131 → 147 samples)
//! and stays portable.

/// Whether this CPU has AVX2 and FMA (the hand-written wavefront of `filter::sosfilt`, whose
/// explicit FMA intrinsics are its own arithmetic, tested against the direct form to 1e-12).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// Whether this CPU has AVX2 (the feature of the `*_avx2` loop versions). Cached by the
/// standard library after the first call.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}
