//! Planetary natural frequencies and mode types against OUTSIDE truth:
//! ../shared/reference/oracles.md A2 (Lin & Parker 1999 tables), A3 (mode-type rules), A4
//! (torsional planet frequency), A5 (Cooley & Parker 2012 table), A6 (gyroscopic checks) and
//! B2 (mode excitation by mesh-harmonic phasing). Expected values are the published or derived
//! numbers, never this crate's output, except the [H]-tagged A6 split which is a regression
//! check with a loose tolerance.

use gearscope::linalg::{generalized_symmetric_eigen, DMatrix, DVector};
use gearscope::sim::planetary::{
    gyroscopic_frequencies, modal_analysis, ModeKind, Modes, PlanetaryMatrices, PlanetaryParams,
};
use std::f64::consts::PI;

fn assert_rel(got: f64, want: f64, rtol: f64, what: &str) -> f64 {
    let e = if want == 0.0 {
        got.abs()
    } else {
        ((got - want) / want).abs()
    };
    assert!(
        e <= rtol || (want == 0.0 && got.abs() < 1e-3),
        "{what}: got {got}, want {want} (rtol {rtol})"
    );
    if want == 0.0 {
        0.0
    } else {
        e
    }
}

/// Groups of `kind` as (frequency, multiplicity), ascending.
fn groups(m: &Modes, kind: ModeKind) -> Vec<(f64, usize)> {
    m.groups
        .iter()
        .filter(|g| g.kind == kind)
        .map(|g| (g.frequency_hz, g.multiplicity))
        .collect()
}

/// Compares a model's groups of one kind with a published list (all of multiplicity `mult`),
/// returns the max relative error.
fn check_kind(m: &Modes, kind: ModeKind, want: &[f64], mult: usize, rtol: f64, what: &str) -> f64 {
    let got = groups(m, kind);
    assert_eq!(
        got.len(),
        want.len(),
        "{what} {kind:?}: {got:?} vs {want:?}"
    );
    let mut worst = 0.0f64;
    for ((f, k), &w) in got.iter().zip(want) {
        assert_eq!(*k, mult, "{what} {kind:?} {w} Hz multiplicity");
        worst = worst.max(assert_rel(*f, w, rtol, &format!("{what} {kind:?}")));
    }
    worst
}

/// Frequencies of a group equal to 1e-8 relative (oracles.md A2 "pairs cluster").
fn check_clusters(m: &Modes) {
    for g in &m.groups {
        if g.multiplicity > 1 && g.frequency_hz > 0.0 {
            assert!(
                g.spread < 1e-8,
                "group at {} Hz spread {}",
                g.frequency_hz,
                g.spread
            );
        }
    }
}

/// oracles.md A2: Lin & Parker 1999 frequencies (Hz) for N = 3, 4, 5.
#[test]
fn lin_parker_1999_frequencies_a2() {
    let planet = [1808.2, 5963.8, 6981.7];
    let cases: [(usize, [f64; 6], [f64; 6]); 3] = [
        (
            3,
            [0.0, 1475.7, 1930.3, 2658.3, 7462.8, 11775.3],
            [743.2, 1102.4, 1896.0, 2276.4, 6986.3, 9647.9],
        ),
        (
            4,
            [0.0, 1536.6, 1970.6, 2625.7, 7773.6, 13071.1],
            [727.0, 1091.0, 1892.8, 2342.5, 7189.9, 10437.6],
        ),
        (
            5,
            [0.0, 1567.4, 2006.1, 2614.8, 8065.4, 14253.1],
            [710.0, 1072.0, 1888.1, 2425.3, 7382.4, 11172.3],
        ),
    ];
    for (n, rot, tra) in cases {
        let m = modal_analysis(&PlanetaryParams::lin_parker_1999(n)).unwrap();
        let what = format!("LP99 N={n}");
        let mut worst = check_kind(&m, ModeKind::Rotational, &rot, 1, 1e-3, &what);
        worst = worst.max(check_kind(
            &m,
            ModeKind::Translational,
            &tra,
            2,
            1e-3,
            &what,
        ));
        if n > 3 {
            worst = worst.max(check_kind(
                &m,
                ModeKind::Planet,
                &planet,
                n - 3,
                1e-3,
                &what,
            ));
        } else {
            assert!(groups(&m, ModeKind::Planet).is_empty());
        }
        assert!(groups(&m, ModeKind::Mixed).is_empty());
        check_clusters(&m);
        eprintln!("{what}: max relative error {worst:.2e}");
    }
}

/// The single-planet 3×3 block of oracles.md A3, computed here independently.
fn single_planet_frequencies(p: &PlanetaryParams) -> Vec<f64> {
    let (ss, cs) = p.alpha_s.sin_cos();
    let (sr, cr) = p.alpha_r.sin_cos();
    let vs = [-ss, -cs, 1.0];
    let vr = [sr, -cr, -1.0];
    let kp = DMatrix::from_fn(3, 3, |i, j| {
        let bearing = if i == j && i < 2 { p.planet.k_p } else { 0.0 };
        bearing + p.k_sp * vs[i] * vs[j] + p.k_rp * vr[i] * vr[j]
    });
    let mp = DMatrix::from_diagonal(&DVector::from_vec(vec![
        p.planet.mass_kg,
        p.planet.mass_kg,
        p.planet.inertia_kg,
    ]));
    let (lam, _) = generalized_symmetric_eigen(&kp, &mp).unwrap();
    lam.iter().map(|l| l.sqrt() / (2.0 * PI)).collect()
}

/// oracles.md A3: counts 6 / 6 (×2) / 3 (×(N−3)) for N = 3…6, and planet modes equal to the
/// single-planet block (1808.18, 5963.76, 6981.71 Hz for the A1 system).
#[test]
fn mode_type_counts_and_planet_block_a3() {
    for base in [
        PlanetaryParams::lin_parker_1999 as fn(usize) -> PlanetaryParams,
        PlanetaryParams::cooley_parker_2012,
    ] {
        let block = single_planet_frequencies(&base(3));
        for n in 3..=6 {
            let p = base(n);
            let m = modal_analysis(&p).unwrap();
            assert_eq!(m.modes.len(), 3 * n + 9);
            let rot = groups(&m, ModeKind::Rotational);
            let tra = groups(&m, ModeKind::Translational);
            let pl = groups(&m, ModeKind::Planet);
            assert_eq!(rot.len(), 6, "N={n} {rot:?}");
            assert!(rot.iter().all(|g| g.1 == 1));
            assert_eq!(tra.len(), 6, "N={n} {tra:?}");
            assert!(tra.iter().all(|g| g.1 == 2));
            if n == 3 {
                assert!(pl.is_empty());
            } else {
                assert_eq!(pl.len(), 3, "N={n} {pl:?}");
                for ((f, k), want) in pl.iter().zip(&block) {
                    assert_eq!(*k, n - 3);
                    assert_rel(*f, *want, 1e-9, &format!("planet mode N={n}"));
                }
            }
            check_clusters(&m);
        }
    }
    let block = single_planet_frequencies(&PlanetaryParams::lin_parker_1999(4));
    for (f, want) in block.iter().zip([1808.18, 5963.76, 6981.71]) {
        assert_rel(*f, want, 1e-5, "A3 block [V]");
    }
}

/// oracles.md A4 [D]: the purely torsional reduction has a planet mode of multiplicity N − 1
/// at √((k_sp + k_rp)/(I_p/r_p²))/2π = 6444.0 Hz (A1 values) and one rigid-body mode (ring
/// held, sun and carrier free). The reduction is built here: translations of the central
/// members and ζn are removed and the planet bearings are rigid (ηn = u_c), i.e.
/// q = T·[u_c, u_r, u_s, u_1 … u_N], K_t = Tᵀ K T, M_t = Tᵀ M T (N + 3 DOF).
#[test]
fn torsional_reduction_planet_frequency_a4() {
    for n in [3, 4, 5] {
        let p = PlanetaryParams::lin_parker_1999(n);
        let mats = PlanetaryMatrices::new(&p).unwrap();
        let dof = mats.dof();
        let mut t = DMatrix::zeros(dof, n + 3);
        for b in 0..n + 3 {
            t[(3 * b + 2, b)] = 1.0; // u of every body
        }
        for k in 0..n {
            t[(9 + 3 * k + 1, 0)] = 1.0; // η_k = u_c
        }
        let kt = t.transpose() * mats.mean_stiffness() * &t;
        let mt = t.transpose() * mats.mass() * &t;
        let (lam, _) = generalized_symmetric_eigen(&kt, &mt).unwrap();
        let f: Vec<f64> = lam.iter().map(|l| l.max(0.0).sqrt() / (2.0 * PI)).collect();
        let hits = f
            .iter()
            .filter(|&&x| ((x - 6444.0) / 6444.0).abs() < 1e-4)
            .count();
        assert_eq!(hits, n - 1, "N={n}: {f:?}");
        assert!(f[0] < 1e-3, "rigid-body mode: {f:?}");
        assert!(f[1] > 1.0, "only one rigid-body mode: {f:?}");
    }
}

/// oracles.md A5: Cooley & Parker 2012, dimensionless ω/√(k_p/m_p), N = 3, 4, 5.
#[test]
fn cooley_parker_2012_frequencies_a5() {
    let planet = [0.9617, 4.320, 5.672];
    let cases: [(usize, [f64; 6], [f64; 6]); 3] = [
        (
            3,
            [0.9296, 1.090, 1.358, 1.931, 5.566, 7.741],
            [0.7432, 1.018, 1.265, 1.487, 4.976, 6.282],
        ),
        (
            4,
            [0.9077, 1.046, 1.317, 2.013, 5.809, 8.383],
            [0.7199, 1.001, 1.317, 1.481, 5.153, 6.488],
        ),
        (
            5,
            [0.8802, 1.019, 1.281, 2.090, 6.030, 8.986],
            [0.6992, 0.9863, 1.344, 1.496, 5.317, 6.693],
        ),
    ];
    for (n, rot, tra) in cases {
        let p = PlanetaryParams::cooley_parker_2012(n);
        let w_ref = (p.planet.k_p / p.planet.mass_kg).sqrt();
        let hz = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| x * w_ref / (2.0 * PI)).collect() };
        let m = modal_analysis(&p).unwrap();
        let what = format!("CP12 N={n}");
        let mut worst = check_kind(&m, ModeKind::Rotational, &hz(&rot), 1, 1e-3, &what);
        worst = worst.max(check_kind(
            &m,
            ModeKind::Translational,
            &hz(&tra),
            2,
            1e-3,
            &what,
        ));
        if n > 3 {
            worst = worst.max(check_kind(
                &m,
                ModeKind::Planet,
                &hz(&planet),
                n - 3,
                1e-3,
                &what,
            ));
        }
        check_clusters(&m);
        eprintln!("{what}: max relative error {worst:.2e}");
    }
}

/// oracles.md A6 [D]: G skew-symmetric, K_Ω diagonal PSD, M and K symmetric.
#[test]
fn gyroscopic_matrices_structure_a6() {
    for n in [3, 4, 5] {
        let mats = PlanetaryMatrices::new(&PlanetaryParams::lin_parker_1999(n)).unwrap();
        let g = mats.gyroscopic();
        assert_eq!((g + g.transpose()).amax(), 0.0);
        assert!(g.amax() > 0.0);
        let ko = mats.centripetal();
        for i in 0..mats.dof() {
            for j in 0..mats.dof() {
                if i != j {
                    assert_eq!(ko[(i, j)], 0.0);
                }
            }
            assert!(ko[(i, i)] >= 0.0);
        }
        let k = mats.mean_stiffness();
        assert!((&k - k.transpose()).amax() <= 1e-12 * k.amax());
    }
}

/// oracles.md A6: at Ωc = 0 the quadratic problem reduces to A2; [H] at Ωc = 2π·20 rad/s the
/// lowest translational pair of the A1 system (N = 4) splits to ≈ 708.8 / 745.6 Hz and the
/// rotational mode at 1536.5 Hz stays put (regression, loose tolerance).
#[test]
fn carrier_speed_splits_translational_pairs_a6() {
    let mut p = PlanetaryParams::lin_parker_1999(4);
    let f0 = modal_analysis(&p).unwrap().frequencies();
    let g0 = gyroscopic_frequencies(&p).unwrap();
    assert_eq!(f0.len(), g0.len());
    for (a, b) in f0.iter().zip(&g0) {
        assert!((a - b).abs() <= 1e-6 * a.max(1.0), "{a} vs {b}");
    }
    p.carrier_speed = 2.0 * PI * 20.0;
    let f = gyroscopic_frequencies(&p).unwrap();
    assert_rel(f[1], 708.8, 2e-3, "split low");
    assert_rel(f[2], 745.6, 2e-3, "split high");
    assert!(f.iter().any(|x| ((x - 1536.5) / 1536.5).abs() < 1e-3));
    p.carrier_speed = 2.0 * PI * 100.0;
    let f = gyroscopic_frequencies(&p).unwrap();
    assert_rel(f[1], 634.0, 2e-3, "split low at 100 Hz");
    assert_rel(f[2], 817.9, 2e-3, "split high at 100 Hz");
}

/// Unequal spacing: M and K stay symmetric, K is PSD with the single rigid-body mode, and
/// every translational pair splits (no group of multiplicity 2 is left; rotational and
/// translational types mix).
///
/// The planet modes, however, survive: for identical planets a motion with every planet in
/// the single-planet shape φ, scaled by c_n, loads the central members only through
/// Σc_n, Σc_n cos ψn and Σc_n sin ψn, so N − 3 independent planet modes remain at the
/// single-planet-block frequencies whatever the angles [D, derived here]. Only non-identical
/// planets would break that degeneracy.
#[test]
fn unequal_spacing_splits_pairs_but_keeps_planet_modes() {
    let deg = |v: &[f64]| -> Vec<f64> { v.iter().map(|d: &f64| d.to_radians()).collect() };
    for angles in [
        deg(&[0.0, 85.0, 180.0, 275.0]),
        deg(&[0.0, 70.0, 144.0, 220.0, 290.0]),
    ] {
        let n = angles.len();
        let mut p = PlanetaryParams::lin_parker_1999(n);
        p.planet_angles = angles;
        let mats = PlanetaryMatrices::new(&p).unwrap();
        let k = mats.mean_stiffness();
        assert!((&k - k.transpose()).amax() <= 1e-12 * k.amax());
        let (lam, _) = generalized_symmetric_eigen(&k, mats.mass()).unwrap();
        assert!(lam[0].abs() < 1e-6 * lam[lam.len() - 1]);
        assert!(lam[1] > 0.0, "PSD with one rigid-body mode");
        let m = modal_analysis(&p).unwrap();
        assert!(m.count(ModeKind::Translational) == 0, "{:?}", m.groups);
        assert!(m.count(ModeKind::Mixed) >= 12, "{:?}", m.groups);
        for g in &m.groups {
            if g.kind != ModeKind::Planet {
                assert_eq!(g.multiplicity, 1, "{g:?}");
            }
        }
        let pl = groups(&m, ModeKind::Planet);
        let block = single_planet_frequencies(&p);
        assert_eq!(pl.len(), 3, "{pl:?}");
        for ((f, mult), want) in pl.iter().zip(&block) {
            assert_eq!(*mult, n - 3);
            assert_rel(*f, *want, 1e-9, "planet mode, unequal spacing");
        }
    }
}

/// oracles.md B2 on the A1 model: with mesh excitation of the same shape at every mesh,
/// phased γsn = Zs ψn/2π, γrn = −Zr ψn/2π (mod 1) at harmonic l, the modal force vanishes
/// (< 1e-9 relative) on every mode type that r = (l·Zs) mod N excludes.
#[test]
fn mesh_phasing_excites_only_the_predicted_mode_types_b2() {
    // Tooth counts of the lin-parker-1999 preset (26/34/94; N = 3, 4, 5 equally spaced) and
    // of the helicopter stage (62/228, N = 5, oracles.md G3).
    for (zs, zr, n) in [
        (26u32, 94u32, 3usize),
        (26, 94, 4),
        (26, 94, 5),
        (62, 228, 5),
    ] {
        let p = PlanetaryParams::lin_parker_1999(n);
        let mats = PlanetaryMatrices::new(&p).unwrap();
        let modes = modal_analysis(&p).unwrap();
        for l in 1..=2 * n as u32 {
            // Complex force amplitude F = Σ k e^{i2πlγ} δ (transmission error of unit amplitude).
            let dof = mats.dof();
            let (mut fr, mut fi) = (vec![0.0; dof], vec![0.0; dof]);
            for k in 0..n {
                let psi = p.planet_angles[k];
                let gs = 2.0 * PI * l as f64 * (zs as f64 * psi / (2.0 * PI));
                let gr = -2.0 * PI * l as f64 * (zr as f64 * psi / (2.0 * PI));
                let vs = mats.sun_mesh_vectors()[k];
                let vr = mats.ring_mesh_vectors()[k];
                vs.add_scaled_to(&mut fr, p.k_sp * gs.cos());
                vs.add_scaled_to(&mut fi, p.k_sp * gs.sin());
                vr.add_scaled_to(&mut fr, p.k_rp * gr.cos());
                vr.add_scaled_to(&mut fi, p.k_rp * gr.sin());
            }
            let r = (l * zs) as usize % n;
            let allowed = if r == 0 {
                ModeKind::Rotational
            } else if r == 1 || r == n - 1 {
                ModeKind::Translational
            } else {
                ModeKind::Planet
            };
            let proj: Vec<f64> = modes
                .modes
                .iter()
                .map(|m| {
                    let a: f64 = m.shape.iter().zip(&fr).map(|(x, f)| x * f).sum();
                    let b: f64 = m.shape.iter().zip(&fi).map(|(x, f)| x * f).sum();
                    a.hypot(b)
                })
                .collect();
            let big = proj.iter().cloned().fold(0.0, f64::max);
            assert!(big > 0.0);
            for (m, q) in modes.modes.iter().zip(&proj) {
                if m.kind != allowed {
                    assert!(
                        *q < 1e-9 * big,
                        "Zs={zs} N={n} l={l} r={r}: {:?} mode at {} Hz excited ({q:e} vs {big:e})",
                        m.kind,
                        m.frequency_hz
                    );
                }
            }
        }
    }
}

/// The lin-parker-1999 preset's `[stage.lumped]` table reproduces A2 for N = 3, 4, 5 through
/// Gearbox::with_planets and PlanetaryParams::from_gearbox.
#[test]
fn lin_parker_preset_through_the_gearbox_path() {
    let g = gearscope::gearbox::preset("lin-parker-1999").unwrap();
    for (n, lowest_translational) in [(3, 743.2), (4, 727.0), (5, 710.0)] {
        let p = PlanetaryParams::from_gearbox(&g.with_planets(n).unwrap(), 0).unwrap();
        let m = modal_analysis(&p).unwrap();
        let t = groups(&m, ModeKind::Translational);
        assert_rel(t[0].0, lowest_translational, 1e-3, "preset");
    }
}

/// The xiao2020 preset builds a valid model with 18 DOF, a rigid-body mode, and LP99 structure.
#[test]
fn xiao2020_preset_builds() {
    let g = gearscope::gearbox::preset("xiao2020").unwrap();
    let p = PlanetaryParams::from_gearbox(&g, 0).unwrap();
    assert_eq!(p.dof(), 18);
    assert_eq!(p.sun.mass_kg, 0.8);
    let m = modal_analysis(&p).unwrap();
    assert_eq!(m.modes[0].frequency_hz, 0.0);
    assert_eq!(m.count(ModeKind::Rotational), 6);
    assert_eq!(m.count(ModeKind::Translational), 6);
}

/// `[stage.lumped]` values are validated with the key named; unknown keys are rejected.
#[test]
fn lumped_table_validation_names_the_key() {
    use gearscope::gearbox::Gearbox;
    let base = "name = \"x\"\n[[stage]]\nkind = \"planetary\"\nsun = 26\nplanet = 34\nring = 94\nplanets = 3\n\
                module_mm = 2.0\n[stage.lumped]\n";
    for (line, key) in [
        ("sun_mass_kg = -1.0\n", "sun_mass_kg"),
        ("ring_mesh_n_per_m = 0.0\n", "ring_mesh_n_per_m"),
        ("carrier_bearing_n_per_m = nan\n", "carrier_bearing_n_per_m"),
    ] {
        let e = Gearbox::from_toml_str(&format!("{base}{line}"), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "`{e}` should name {key}");
    }
    let e = Gearbox::from_toml_str(&format!("{base}sun_mas_kg = 1.0\n"), "t").unwrap_err();
    assert!(e.to_string().contains("sun_mas_kg"), "{e}");
    // Zero torsional stiffness is allowed (free member).
    let g = Gearbox::from_toml_str(&format!("{base}sun_torsional_n_per_m = 0.0\n"), "t").unwrap();
    let p = PlanetaryParams::from_gearbox(&g, 0).unwrap();
    assert_eq!(p.sun.k_u, 0.0);
}
