//! `tiltlab ardupilot export`: the script of a scenario's mix, and a bad
//! file refused by key (the factors themselves: tests/formats/ardupilot.rs).

use crate::{bin, stdout_ok, tmp};

#[test]
fn the_cli_writes_the_script_and_refuses_a_bad_file_by_name() {
    let lua = String::from_utf8(stdout_ok(bin().args([
        "ardupilot",
        "export",
        "scenarios/vtail_sequences.toml",
    ])))
    .unwrap();
    assert_eq!(
        lua.matches("MotorsMatrix:add_motor_raw(").count(),
        4,
        "{lua}"
    );
    assert!(lua.contains("FRAME_CLASS = 15"));
    assert!(
        lua.contains("motors:set_frame_string(\"vtail-sequences\")"),
        "{lua}"
    );
    let bad = tmp("bad-ardupilot.toml");
    let text = std::fs::read_to_string("scenarios/vtail_sequences.toml")
        .unwrap()
        .replace("mass_kg = 1.2", "mass_kg = 0.0");
    std::fs::write(&bad, text).unwrap();
    let out = bin()
        .args(["ardupilot", "export"])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("vehicle.mass_kg"), "{err}");
}
