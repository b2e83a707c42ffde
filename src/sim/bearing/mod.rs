//! Ball-bearing radial stiffness by Hertz contact, with ball weight and centrifugal force,
//! varying with the cage angle at the ball-pass rate (xiao2020 §3 eqs 7–10; oracles.md D2–D4).
//!
//! | file | concept |
//! |---|---|
//! | [`hertz`] | elliptic integrals (AGM), exact ellipticity, contact constant K, series K_n (D3) |
//! | [`ball_bearing`] | [`BallBearing`]: geometry, groove curvatures, clearance, material, from a `[[bearing]]` |
//! | [`load`] | [`load_distribution`]: static ball loads and stiffness matrix under F_r (D4, eq. 7) |
//! | [`stiffness`] | [`bearing_stiffness`] → [`BearingStiffness`] over one ball-pass period (D2) |
//!
//! **The xiao2020 bearing.** The preset's bearing (80 × 40 × 18, 9 balls of 12 mm, pitch
//! 60 mm) with the default groove curvatures 0.52/0.52 and steel gives K_n = 1.137×10¹⁰
//! N/m^1.5 and, with zero clearance, k_r ≈ 1.55×10⁸ N/m at 2 kN (±0.2 % over the cage
//! angle), k_r ∝ F_r^{1/3}; the sun's weight (7.85 N) gives only 2.5×10⁷ N/m. The paper's
//! Fig. 3 (3.43–3.51×10⁸ N/m, 2.3 % peak to peak) is not reproducible from its data (no load,
//! groove radii or clearance are given). In this model its mean needs F_r ≈ 22.6 kN at zero
//! clearance (then the ripple is only 0.43 %), and mean and ripple together need F_r ≈ 24 kN
//! with a radial clearance of ≈ 160 µm (3.422–3.503×10⁸ N/m). Both are implausible: the load
//! exceeds the static rating of a 40 × 80 × 18 deep-groove bearing (C₀ ≈ 19 kN for a 6208) and
//! is far above what a 0.8 kg sun under 30 N·m puts on its bearing, and 160 µm is about five
//! times a C3 clearance. The preset's constant 3.47×10⁸ N/m is therefore kept as the paper's
//! value, not derived (tests/bearing.rs `xiao2020_bearing_versus_the_papers_fig_3`).
//!
//! References: Harris & Kotzalas, *Rolling Bearing Analysis* (5th ed., 2007) chs 6–7;
//! Hamrock & Dowson 1981; Sunnersjö, *J. Sound Vib.* 58 (1978) 363–373; Xiao, Cao & Yu,
//! *Math. Probl. Eng.* 2020, 3185624, §3.

pub mod ball_bearing;
pub mod hertz;
pub mod load;
pub mod stiffness;

pub use ball_bearing::BallBearing;
pub use hertz::HertzContact;
pub use load::{load_distribution, LoadCase, LoadDistribution};
pub use stiffness::{bearing_stiffness, BearingStiffness};
