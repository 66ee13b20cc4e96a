//! PX4 geometry export and import: the round trip keeps positions, tilts and
//! spins, for the three presets and for random geometries; bad parameter
//! files are refused by name.

use std::process::Command;

use proptest::prelude::*;
use tiltlab::formats::px4::{
    export_params, parse_params, rotors, rotors_from_params, tilt_and_spin,
};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::{Spin, Vehicle};

fn round_trip(v: &Vehicle) -> Vec<(glam::DVec3, f64, f64, Spin)> {
    let text = export_params(&rotors(v, &[5000.0; 64][..v.motors.len()]).unwrap(), "test");
    let back = rotors_from_params(&parse_params(&text).unwrap()).unwrap();
    back.iter()
        .map(|r| {
            let (bx, by, s) = tilt_and_spin(r);
            (r.position_m, bx, by, s)
        })
        .collect()
}

fn check(v: &Vehicle) {
    let back = round_trip(v);
    assert_eq!(back.len(), v.motors.len());
    for (m, (p, bx, by, s)) in v.motors.iter().zip(back) {
        assert!((m.position_body_m - p).length() < 1e-12);
        assert!(
            (m.tilt_x_rad - bx).abs() < 1e-12 && (m.tilt_y_rad - by).abs() < 1e-12,
            "{} {} vs {bx} {by}",
            m.tilt_x_rad,
            m.tilt_y_rad
        );
        assert_eq!(m.spin, s);
    }
}

#[test]
fn presets_round_trip() {
    for p in Preset::ALL {
        check(&p.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()));
    }
}

#[test]
fn px4_sign_conventions() {
    // An untilted counter-clockwise rotor: axis (0, 0, -1), KM > 0 (PX4: positive for CCW).
    let v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let r = rotors(&v, &[5000.0; 4]).unwrap();
    assert_eq!(r[2].axis.to_array(), [0.0, 0.0, -1.0]);
    assert!(r[2].km > 0.0 && r[0].km < 0.0);
    // KM is the torque-to-thrust ratio CP D / (2 pi CT): about 0.014 m for this propeller.
    assert!((r[2].km - 0.0453 * 0.2286 / (std::f64::consts::TAU * 0.1150)).abs() < 1e-12);
    // The V-tail's M2 leans right: +y axis component.
    let r = rotors(
        &Preset::VTail.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        &[5000.0; 4],
    )
    .unwrap();
    assert!(r[1].axis.y > 0.49 && r[3].axis.y < -0.49);
    // One speed per motor, or no KM: refused by name rather than guessed.
    let e = rotors(&v, &[5000.0; 3]).unwrap_err().to_string();
    assert!(e.starts_with("rpm: KM needs one speed per motor"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn random_geometries_round_trip(
        motors in proptest::collection::vec((-0.5f64..0.5, -0.5f64..0.5, -0.1f64..0.1, -60f64..60.0, -60f64..60.0, any::<bool>()), 1..9)
    ) {
        let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
        let mut v = Preset::Normal.vehicle(&prop);
        v.motors = motors.iter().map(|&(x, y, z, bx, by, cw)| tiltlab::physics::Motor {
            position_body_m: glam::DVec3::new(x, y, z),
            tilt_x_rad: bx.to_radians(),
            tilt_y_rad: by.to_radians(),
            spin: if cw { Spin::Cw } else { Spin::Ccw },
            propeller: prop.clone(),
            state: Default::default(),
            servo: None,
        }).collect();
        check(&v);
    }
}

#[test]
fn the_cli_round_trip_keeps_geometry() {
    let dir = std::env::temp_dir().join(format!("tiltlab-px4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_tiltlab");
    let sc = Command::new(bin)
        .args(["scenario", "dihedral", "hover"])
        .output()
        .unwrap();
    std::fs::write(dir.join("d.toml"), &sc.stdout).unwrap();
    let params = Command::new(bin)
        .args(["px4", "export"])
        .arg(dir.join("d.toml"))
        .output()
        .unwrap();
    assert!(params.status.success());
    std::fs::write(dir.join("d.params"), &params.stdout).unwrap();
    let back = Command::new(bin)
        .args(["px4", "import"])
        .arg(dir.join("d.params"))
        .output()
        .unwrap();
    assert!(
        back.status.success(),
        "{}",
        String::from_utf8_lossy(&back.stderr)
    );
    let back = tiltlab::formats::scenario::ScenarioFile::from_toml(
        &String::from_utf8(back.stdout).unwrap(),
    )
    .unwrap()
    .to_scenario(None)
    .unwrap();
    let orig = Preset::Dihedral.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    for (a, b) in orig.motors.iter().zip(&back.vehicle.motors) {
        assert!((a.position_body_m - b.position_body_m).length() < 1e-12);
        assert!(
            (a.tilt_x_rad - b.tilt_x_rad).abs() < 1e-12
                && (a.tilt_y_rad - b.tilt_y_rad).abs() < 1e-12
        );
        assert_eq!(a.spin, b.spin);
    }
}

#[test]
fn bad_parameter_files_name_the_parameter() {
    let e = rotors_from_params(
        &parse_params("CA_ROTOR_COUNT 2\nCA_ROTOR0_PX 0.1\nCA_ROTOR0_PY 0.1\n").unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("CA_ROTOR1_PX"), "{e}");
    let e = parse_params("1\t1\tCA_ROTOR0_PX\tabc\t9\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("CA_ROTOR0_PX") && e.contains("line 1"), "{e}");
    let e = rotors_from_params(
        &parse_params("CA_ROTOR_COUNT 1\nCA_ROTOR0_PX 0\nCA_ROTOR0_PY 0\nCA_ROTOR0_AZ 1\n")
            .unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("CA_ROTOR0_AZ"), "{e}");
    let e = rotors_from_params(&parse_params("CA_ROTOR_COUNT 1e9\n").unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("CA_ROTOR_COUNT"), "{e}");
    assert!(parse_params("param set CA_ROTOR_COUNT nan\n").is_err());
}
