//! Spectral benchmarks (filled in by the foundation issue).
fn main() {}
