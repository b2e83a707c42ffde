//! How numbers are written for people: in notes, fault specifications and tables.

/// `x` with at most 6 decimals and no trailing zeros, as a person writes it: a rate derived
/// from printed time stamps (`20000.0000000022` → `20000`), a depth parsed from text
/// (`1.8000000000000003` → `1.8`), a 16-bit rail (`0.000244140625` → `0.000244`).
///
/// ```
/// use gearscope::text::decimal;
/// assert_eq!(decimal(20000.0000000022), "20000");
/// assert_eq!(decimal(1.8000000000000003), "1.8");
/// assert_eq!(decimal(-31.500579833984375), "-31.50058");
/// assert_eq!(decimal(8.0 / 32768.0), "0.000244");
/// // Beyond 10¹⁵, and below 10⁻⁶ (which 6 decimals would write as 0), exponent form
/// // (a mistyped `--rpm 1e300` or `1e-300`).
/// assert_eq!(decimal(6e301), "6e301");
/// assert_eq!(decimal(1e-300), "1e-300");
/// assert_eq!(decimal(0.0), "0");
/// ```
pub fn decimal(x: f64) -> String {
    if x.abs() >= 1e15 || (x != 0.0 && x.abs() < 1e-6) {
        return format!("{x:e}");
    }
    let s = format!("{x:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
