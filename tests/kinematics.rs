//! Kinematics against the oracles of ../shared/reference/oracles.md (sections D1, F1, F2, G)
//! and the acceptance numbers of issue 2. Expected values are the published / derived numbers,
//! never this crate's output.

use gearscope::gearbox::{
    preset, Gearbox, Kinematics, Phasing, PlanetaryKinematics, StageKinematics,
};

fn rel(got: f64, want: f64, rtol: f64, what: &str) {
    assert!(
        ((got - want) / want).abs() <= rtol,
        "{what}: got {got}, want {want} (rtol {rtol})"
    );
}

fn kin(name: &str, rpm: f64) -> Kinematics {
    Kinematics::compute(&preset(name).unwrap(), rpm / 60.0).unwrap()
}

fn planetary(k: &Kinematics, i: usize) -> &PlanetaryKinematics {
    match &k.stages[i] {
        StageKinematics::Planetary(p) => p,
        other => panic!("stage {i} is not planetary: {other:?}"),
    }
}

/// oracles.md G2 (DIGEST §2): dds at 40 Hz motor speed.
#[test]
fn dds_at_2400_rpm_matches_g2() {
    let k = kin("dds", 2400.0);
    let StageKinematics::Parallel(s1) = &k.stages[0] else {
        panic!()
    };
    let StageKinematics::Parallel(s2) = &k.stages[1] else {
        panic!()
    };
    rel(s1.mesh_hz, 1160.0, 1e-4, "f1");
    rel(s2.mesh_hz, 417.6, 1e-4, "f2");
    let p = planetary(&k, 2);
    rel(p.sun_hz.abs(), 4.64, 1e-4, "sun");
    rel(p.carrier_hz.abs(), 1.015, 1e-4, "carrier");
    rel(p.mesh_hz, 101.5, 1e-4, "planetary mesh");
    rel(
        p.planet_rows[0].fault_one_flank_hz,
        2.8194,
        1e-4,
        "planet fault",
    );
    rel(
        p.planet_rows[0].fault_both_flanks_hz,
        5.6389,
        1e-4,
        "planet fault, both flanks",
    );
    rel(p.sun_fault_hz, 14.5, 1e-4, "sun fault");
    rel(p.ring_fault_hz, 4.06, 1e-4, "ring fault");
    // G2: planet absolute spin −1.8044 Hz (opposite to the carrier).
    rel(
        p.planet_rows[0].absolute_hz / p.carrier_hz.signum(),
        -1.8044,
        1e-4,
        "planet absolute spin",
    );
    assert_eq!(p.phasing, Phasing::InPhase, "Zr/N = 25: in phase");
    rel(p.planet_pass_hz, 4.06, 1e-4, "planet pass");
}

/// oracles.md G1: xiao2020, sun 1000 r/min, ring fixed.
#[test]
fn xiao2020_at_1000_rpm_matches_g1() {
    let k = kin("xiao2020", 1000.0);
    let p = planetary(&k, 0);
    rel(p.mesh_hz, 334.68, 1e-4, "fm");
    rel(p.carrier_hz, 4.7138, 1e-4, "fc");
    rel(p.sun_fault_hz, 35.8586, 1e-4, "sun fault");
    rel(p.ring_fault_hz, 14.1414, 1e-4, "ring fault");
    assert_eq!(p.phasing, Phasing::Sequential, "Zr/N = 23.67: sequential");
    // Bearing on the input shaft: 9 balls, d/D = 12/60 → BPFO = 4.5·fr·0.8.
    rel(
        k.bearings[0].frequencies.bpfo,
        4.5 * (1000.0 / 60.0) * 0.8,
        1e-12,
        "xiao2020 BPFO",
    );
}

/// oracles.md G3: helicopter, sun 1207.5 r/min.
#[test]
fn helicopter_at_1207_5_rpm_matches_g3() {
    let k = kin("helicopter", 1207.5);
    let p = planetary(&k, 0);
    rel(p.carrier_hz * 60.0, 258.155, 1e-4, "carrier r/min");
    rel(p.mesh_hz, 980.99, 1e-4, "fm");
    rel(p.sun_fault_hz, 79.112, 1e-4, "sun fault");
    rel(
        p.planet_rows[0].fault_one_flank_hz,
        11.819,
        1e-4,
        "planet fault",
    );
    rel(
        p.planet_rows[0].fault_both_flanks_hz,
        23.638,
        1e-4,
        "planet fault, both flanks",
    );
    rel(p.ring_fault_hz, 21.513, 1e-4, "ring fault");
    assert_eq!(p.phasing, Phasing::Sequential);
}

/// oracles.md D1: SKF 6205 at 1797 r/min.
#[test]
fn bearing_6205_at_1797_rpm_matches_d1() {
    let k = kin("6205", 1797.0);
    let f = &k.bearings[0].frequencies;
    rel(f.bpfo, 107.364, 1e-4, "BPFO");
    rel(f.bpfi, 162.186, 1e-4, "BPFI");
    rel(f.ftf, 11.929, 1e-4, "FTF");
    rel(f.bsf, 70.585, 1e-4, "BSF");
    assert!(k.stages.is_empty());
}

fn single(sun: u32, planet: u32, ring: u32, fixed: &str, input: &str) -> Gearbox {
    Gearbox::from_toml_str(
        &format!(
            "name = \"t\"\n[[stage]]\nkind = \"planetary\"\nsun = {sun}\nplanet = {planet}\nring = {ring}\n\
             planets = 4\nfixed = \"{fixed}\"\ninput = \"{input}\"\n"
        ),
        "test",
    )
    .unwrap()
}

/// oracles.md F1 (Willis): every choice of fixed member satisfies
/// (1 + Zr/Zs)·θc = θs + (Zr/Zs)·θr, and fm = Zs|ωs − ωc| = Zr|ωr − ωc|.
#[test]
fn willis_holds_for_every_fixed_member() {
    for (fixed, input) in [
        ("ring", "sun"),
        ("carrier", "sun"),
        ("sun", "ring"),
        ("ring", "carrier"),
        ("sun", "carrier"),
    ] {
        let g = single(28, 36, 100, fixed, input);
        let k = Kinematics::compute(&g, 10.0).unwrap();
        let p = planetary(&k, 0);
        let ratio = 100.0 / 28.0;
        let lhs = (1.0 + ratio) * p.carrier_hz;
        let rhs = p.sun_hz + ratio * p.ring_hz;
        assert!(
            (lhs - rhs).abs() < 1e-12,
            "{fixed}/{input}: Willis {lhs} vs {rhs}"
        );
        rel(
            p.mesh_hz,
            100.0 * (p.ring_hz - p.carrier_hz).abs(),
            1e-12,
            "fm via ring",
        );
    }
    // Carrier fixed, sun input: the ring turns backwards at Zs/Zr of the sun.
    let k = Kinematics::compute(&single(28, 36, 100, "carrier", "sun"), 10.0).unwrap();
    rel(
        planetary(&k, 0).ring_hz,
        -10.0 * 28.0 / 100.0,
        1e-12,
        "star ring speed",
    );
}

/// Double-planet set with the carrier held (two-speed low gear): the ring turns with the sun
/// at Zs/Zr, and every mesh of the train shares one mesh frequency Zs·fs.
#[test]
fn two_speed_low_gear_ratio() {
    let k = kin("two-speed", 600.0);
    let p = planetary(&k, 0);
    rel(p.ring_hz, 10.0 * 30.0 / 90.0, 1e-12, "ring");
    rel(p.mesh_hz, 30.0 * 10.0, 1e-12, "fm");
    assert_eq!(p.carrier_hz, 0.0);
    // Outer-row planet spin relative to the carrier: Zs/Zp2·fs, same sense as the sun.
    rel(
        p.planet_rows[1].relative_hz,
        30.0 / 19.0 * 10.0,
        1e-12,
        "outer planet",
    );
    rel(
        p.planet_rows[0].relative_hz,
        -30.0 / 17.0 * 10.0,
        1e-12,
        "inner planet",
    );
    // Mesh frequency is the same at every mesh: Zp2·|ωp2 − ωc| = Zr·|ωr − ωc|.
    rel(
        19.0 * p.planet_rows[1].relative_hz.abs(),
        90.0 * p.ring_hz.abs(),
        1e-12,
        "outer mesh",
    );
}

#[test]
fn bad_speed_is_rejected_naming_rpm() {
    let g = preset("dds").unwrap();
    for hz in [0.0, -1.0, f64::NAN] {
        let e = Kinematics::compute(&g, hz).unwrap_err().to_string();
        assert!(e.contains("rpm"), "{e}");
    }
}
