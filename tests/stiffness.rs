//! Mesh-stiffness oracles C1–C5 (`shared/reference/oracles.md`).

use gearscope::gearbox::preset;
use gearscope::sim::stiffness::*;

const SPM: usize = 200;

fn c1(fillet: bool) -> GearPair {
    let a = 20f64.to_radians();
    let mut p = GearPair::new(
        Gear::external("pinion", 19, 3.2e-3, a),
        Gear::external("gear", 48, 3.2e-3, a),
        0.016,
    )
    .unwrap();
    p.fillet_foundation = fillet;
    p
}

fn crack(member: &str, q_mm: f64, deg: f64) -> ToothFault {
    format!("crack:member={member},depth={q_mm}mm,angle={deg}deg,tooth=0")
        .parse()
        .unwrap()
}

fn min_where(k: &MeshStiffness, pairs: u8) -> f64 {
    k.k.iter()
        .zip(&k.pairs_in_contact)
        .filter(|(_, &n)| n == pairs)
        .map(|(v, _)| *v)
        .fold(f64::INFINITY, f64::min)
}

fn max_where(k: &MeshStiffness, pairs: u8) -> f64 {
    k.k.iter()
        .zip(&k.pairs_in_contact)
        .filter(|(_, &n)| n == pairs)
        .map(|(v, _)| *v)
        .fold(0.0, f64::max)
}

#[test]
fn c1_h_values_without_fillet() {
    // Oracle C1 (d) [H]: εα = 1.6456, single min 5.80e8, double max 1.055e9, mean 8.86e8 N/m.
    // [H] numbers are regression values from an independent implementation: 2 %.
    let k = mesh_stiffness(&c1(false), &[], SPM).unwrap();
    assert!(
        (k.contact_ratio - 1.6456).abs() < 2e-4,
        "{}",
        k.contact_ratio
    );
    let rel = |got: f64, want: f64| (got / want - 1.0).abs();
    assert!(rel(min_where(&k, 1), 5.80e8) < 0.02, "{}", min_where(&k, 1));
    assert!(
        rel(max_where(&k, 2), 1.055e9) < 0.02,
        "{}",
        max_where(&k, 2)
    );
    assert!(rel(k.mean, 8.86e8) < 0.02, "{}", k.mean);
}

#[test]
fn c1_hertz_value() {
    // Oracle C1 [D]: k_h = πEL/(4(1 − ν²)) = 2.8557e9 N/m for L = 16 mm.
    let kh = 1.0 / potential_energy::hertz_compliance(&Material::default(), 0.016);
    assert!((kh / 2.8557e9 - 1.0).abs() < 1e-4);
}

#[test]
fn c1_pinion_gear_symmetry() {
    // Oracle C1 (b): swapping the gears gives the same pair stiffness. The sampling grid is
    // mirrored, so compare the curve statistics at a fine step.
    let p = c1(true);
    let a = mesh_stiffness(&p, &[], 1000).unwrap();
    let b = mesh_stiffness(&p.swapped().unwrap(), &[], 1000).unwrap();
    assert!((a.contact_ratio - b.contact_ratio).abs() < 1e-12);
    for (x, y) in [(a.mean, b.mean), (a.min, b.min), (a.max, b.max)] {
        assert!((x / y - 1.0).abs() < 2e-3, "{x} vs {y}");
    }
    // Exactly at mirrored contact points: pair stiffness of one single-contact position.
    let l = p.line_of_action();
    let s = 0.5 * (l.start + l.end);
    let m = Material::default();
    let c = |g: &Gear, roll: f64| {
        potential_energy::external_tooth_compliance(
            g,
            &m,
            0.016,
            roll / g.base_radius(),
            Default::default(),
            true,
        )
        .unwrap()
        .total()
    };
    let fwd = c(&p.gear1, s) + c(&p.gear2, p.gear2_roll(s));
    let q = p.swapped().unwrap();
    let s2 = q.line_of_action().tangent_length - s;
    let rev = c(&q.gear1, s2) + c(&q.gear2, q.gear2_roll(s2));
    assert!((fwd / rev - 1.0).abs() < 1e-12);
}

#[test]
fn c1_double_contact_fraction() {
    // Oracle C1 (c): double-contact fraction = εα − 1 (to one sample).
    for p in [c1(false), xiao(MeshKind::SunPlanet)] {
        let k = mesh_stiffness(&p, &[], SPM).unwrap();
        let f = k.pairs_in_contact.iter().filter(|&&n| n == 2).count() as f64 / k.k.len() as f64;
        assert!(
            (f - (k.contact_ratio - 1.0)).abs() <= 1.0 / SPM as f64,
            "{f}"
        );
        assert!(k.pairs_in_contact.iter().all(|&n| n == 1 || n == 2));
    }
}

#[test]
fn c2_fillet_lowers_tvms_everywhere() {
    let a = mesh_stiffness(&c1(false), &[], SPM).unwrap();
    let b = mesh_stiffness(&c1(true), &[], SPM).unwrap();
    assert!(a.k.iter().zip(&b.k).all(|(x, y)| y < x));
}

#[test]
fn c3_zero_depth_is_healthy_exactly() {
    let h = mesh_stiffness(&c1(true), &[], SPM).unwrap();
    let c = mesh_stiffness(&c1(true), &[crack("pinion", 0.0, 45.0)], SPM).unwrap();
    assert!(
        h.k == c.k,
        "q = 0 must reproduce the healthy curve bit for bit"
    );
}

#[test]
fn c3_monotonic_in_depth_and_local_to_the_cracked_tooth() {
    let p = c1(true);
    let h = mesh_stiffness(&p, &[], SPM).unwrap();
    let mut last = h.k.clone();
    for i in 1..=12 {
        let q = 0.25 * i as f64;
        let c = mesh_stiffness(&p, &[crack("pinion", q, 45.0)], SPM).unwrap();
        assert!(c.k.iter().zip(&last).all(|(x, y)| x <= y), "q = {q}");
        // Non-zero only while the cracked tooth is in contact: εα·SPM samples per revolution.
        let n = c.cracked_in_contact.iter().filter(|&&b| b).count() as f64;
        assert!((n - c.contact_ratio * SPM as f64).abs() <= 1.0);
        for ((kf, kh), &on) in c.k.iter().zip(&h.k).zip(&c.cracked_in_contact) {
            if on {
                assert!(kf < kh);
            } else {
                assert_eq!(kf, kh);
            }
        }
        // Largest relative reduction in single contact: the engagement-mean reduction of
        // single-contact samples exceeds that of double-contact samples.
        let mean_red = |pairs: u8| {
            let v: Vec<f64> = (0..c.k.len())
                .filter(|&i| c.cracked_in_contact[i] && c.pairs_in_contact[i] == pairs)
                .map(|i| 1.0 - c.k[i] / h.k[i])
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        assert!(mean_red(1) > mean_red(2), "q = {q}");
        let (imax, _) =
            c.k.iter()
                .zip(&h.k)
                .map(|(f, h)| 1.0 - f / h)
                .enumerate()
                .fold((0, 0.0), |b, (i, r)| if r > b.1 { (i, r) } else { b });
        // Observed (and consistent with the C3 [H] max column): the single largest relative
        // drop sits at the end of the engagement, cracked tooth at its tip in double contact.
        assert!(c.cracked_in_contact[imax]);
        last = c.k;
    }
}

#[test]
fn c3_h_table_19_tooth_pinion_45deg() {
    // Oracle C3 [H] (no fillet, C1 pair): q → (max, engagement-mean) reduction in %.
    // Loose: ±15 % relative or ±0.3 points.
    let p = c1(false);
    let h = mesh_stiffness(&p, &[], SPM).unwrap();
    for (q, max, avg) in [
        (0.5, 1.6, 0.8),
        (1.0, 4.3, 2.1),
        (2.0, 11.9, 5.5),
        (3.0, 21.4, 10.0),
    ] {
        let c = mesh_stiffness(&p, &[crack("pinion", q, 45.0)], SPM).unwrap();
        let r = StiffnessReduction::between(&h, &c).unwrap();
        let close = |got: f64, want: f64| (got - want).abs() < (0.15 * want).max(0.3);
        assert!(close(r.max_pct, max), "q={q}: max {}", r.max_pct);
        assert!(
            close(r.engaged_mean_pct, avg),
            "q={q}: avg {}",
            r.engaged_mean_pct
        );
    }
}

#[test]
fn c3_crack_past_centreline_is_an_error() {
    // xiao2020 sun: h_r = r_b sin α2 ≈ 2.10 mm; q = 2.5 mm at 60° gives q sin υ = 2.17 mm.
    let p = xiao(MeshKind::SunPlanet);
    let e = mesh_stiffness(&p, &[crack("sun", 2.5, 60.0)], SPM).unwrap_err();
    assert!(e.to_string().contains("centreline"), "{e}");
    assert!(mesh_stiffness(&p, &[crack("sun", 1.8, 60.0)], SPM).is_ok());
}

#[test]
fn c3_ring_crack_lowers_planet_ring_stiffness() {
    let p = xiao(MeshKind::PlanetRing);
    let h = mesh_stiffness(&p, &[], 50).unwrap();
    let c = mesh_stiffness(&p, &[crack("ring", 1.0, 45.0)], 50).unwrap();
    assert_eq!(c.span_mesh_cycles, 71);
    let r = StiffnessReduction::between(&h, &c).unwrap();
    assert!(r.max_pct > 0.1 && r.max_pct < 20.0, "{r:?}");
}

#[test]
fn c4_iso_6336_sanity_band() {
    // Oracle C4 [M]: q′ = 0.04723 + 0.15551/z1 + 0.25791/z2 (x = 0), c′ = 0.8/q′,
    // c_γα = c′(0.75 εα + 0.25) in N/(mm·µm); × L (mm) × 1e6 → N/m. Factor-3 band.
    let (z1, z2) = (19.0, 48.0);
    let qp = 0.04723 + 0.15551 / z1 + 0.25791 / z2;
    for fillet in [false, true] {
        let k = mesh_stiffness(&c1(fillet), &[], SPM).unwrap();
        let iso = 0.8 / qp * (0.75 * k.contact_ratio + 0.25) * 16.0 * 1e6;
        let ratio = k.mean / iso;
        assert!(ratio > 1.0 / 3.0 && ratio < 3.0, "fillet {fillet}: {ratio}");
    }
}

#[test]
fn c5_wear_zero_is_healthy_and_monotonic() {
    for (mesh, member) in [
        (MeshKind::SunPlanet, "planet"),
        (MeshKind::PlanetRing, "ring"),
    ] {
        let p = xiao(mesh);
        let h = mesh_stiffness(&p, &[], 100).unwrap();
        let w0: ToothFault = format!("wear:member={member},depth=0mm").parse().unwrap();
        let z = mesh_stiffness(&p, &[w0], 100).unwrap();
        assert_eq!(StiffnessReduction::between(&h, &z).unwrap().max_pct, 0.0);
        let mut last_mean = h.mean;
        let mut last = mesh_stiffness(&p, &[], 100).unwrap();
        for d in [0.1, 0.2, 0.3] {
            let f: ToothFault = format!("wear:member={member},depth={d}mm").parse().unwrap();
            let k = mesh_stiffness(&p, &[f], 100).unwrap();
            assert!(k.mean < last_mean);
            assert!(k
                .angle_mesh_cycles
                .iter()
                .zip(&k.k)
                .all(|(&a, &v)| v <= last.k_at(a) * (1.0 + 1e-12)));
            // Backlash: Δj_t = (h_w1 + h_w2)/cos α_wt ≥ 0 and bounded by 2·depth/cos α.
            let bl = k.mean_backlash_increase();
            assert!(bl > 0.0 && bl < 2.0 * d * 1e-3 / k.working_pressure_angle_rad.cos());
            last_mean = k.mean;
            last = k;
        }
    }
}

#[test]
fn c5_wear_profile_vanishes_at_pitch_point() {
    let p = xiao(MeshKind::SunPlanet);
    for side in [Side::Gear1, Side::Gear2] {
        let w = WearProfile::archard(&p, side, 0.2e-3).unwrap();
        assert_eq!(w.depth_at(w.pitch_roll_m), 0.0);
        assert!(w.depth_at(w.roll_min_m) > 0.0 && w.depth_at(w.roll_max_m) > 0.0);
    }
    // The separation (TE component) is zero when the single pair in contact is at the pitch
    // point.
    let f: ToothFault = "wear:member=planet,depth=0.2mm".parse().unwrap();
    let k = mesh_stiffness(&p, &[f], 1000).unwrap();
    assert!(
        k.wear_separation_m
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            < 1e-6 * 0.2e-3 * 1e3
    );
}

fn xiao(mesh: MeshKind) -> GearPair {
    GearPair::from_gearbox(&preset("xiao2020").unwrap(), 1, mesh, DEFAULT_FACE_WIDTH_M).unwrap()
}

#[test]
fn xiao2020_pairs_and_identity() {
    // DIGEST §1: sun 28 / planet 20 / ring 71, m = 2.25 mm, 20°, standard centre distances.
    let sp = xiao(MeshKind::SunPlanet);
    let (m, a) = (2.25e-3, 20f64.to_radians());
    let ext = |z: f64| ((m * z / 2.0 + m).powi(2) - (m * z / 2.0 * a.cos()).powi(2)).sqrt();
    let eps_sp =
        (ext(28.0) + ext(20.0) - m * 24.0 * a.sin()) / (std::f64::consts::PI * m * a.cos());
    assert!((sp.contact_ratio() - eps_sp).abs() < 1e-12);
    let pr = xiao(MeshKind::PlanetRing);
    let ring = ((m * 35.5 - m).powi(2) - (m * 35.5 * a.cos()).powi(2)).sqrt();
    let eps_pr = (ext(20.0) - ring + m * 25.5 * a.sin()) / (std::f64::consts::PI * m * a.cos());
    assert!((pr.contact_ratio() - eps_pr).abs() < 1e-12);
    let k = mesh_stiffness(&sp, &[], 50).unwrap();
    assert_eq!(k.span_mesh_cycles, 28);
    // Fig. 4 of the paper shows single-mesh stiffness ~3–9e8 N/m: order-of-magnitude check.
    assert!(k.mean > 1e8 && k.mean < 1e9);
}

#[test]
fn k_at_is_periodic_and_interpolates() {
    let k = mesh_stiffness(&c1(true), &[crack("pinion", 1.0, 45.0)], 20).unwrap();
    for i in [0, 7, 100, k.k.len() - 1] {
        assert!((k.k_at(i as f64 / 20.0) - k.k[i]).abs() < 1e-6 * k.k[i]);
        let th = i as f64 / 20.0;
        assert!((k.k_at(th + 19.0) - k.k_at(th)).abs() < 1e-6 * k.k[i]);
        assert!((k.k_at(th - 19.0) - k.k_at(th)).abs() < 1e-6 * k.k[i]);
    }
    let mid = k.k_at(0.025);
    assert!((mid - 0.5 * (k.k[0] + k.k[1])).abs() < 1e-6 * mid);
}

#[test]
fn bad_faults_are_named() {
    let p = c1(true);
    let e = mesh_stiffness(&p, &[crack("sun", 1.0, 45.0)], SPM)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sun") && e.contains("pinion"), "{e}");
    let f: ToothFault = "crack:member=gear,depth=1mm,angle=45deg,tooth=48"
        .parse()
        .unwrap();
    let e = mesh_stiffness(&p, &[f], SPM).unwrap_err().to_string();
    assert!(e.contains("48"), "{e}");
    assert!(mesh_stiffness(&p, &[], 2).is_err());
}

#[test]
fn rectangular_wave_from_contact_ratio() {
    // DIGEST §4: rectangular wave from εα, first 5 harmonics.
    let k = mesh_stiffness(&c1(false), &[], SPM).unwrap();
    let w = RectangularWave::new(min_where(&k, 1), max_where(&k, 2), k.contact_ratio).unwrap();
    assert_eq!(w.harmonics, 5);
    assert!((w.mean() / k.mean - 1.0).abs() < 0.1);
}
