//! Scenario files: the issue's example runs as is, bad values are refused
//! with the key named, and a printed scenario reads back to the same one.

use tiltlab::physics::experiments::{self, Experiment};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::propeller::Propeller;
use tiltlab::physics::scenario::{Scenario, ScenarioFile};

const EXAMPLE: &str = include_str!("../scenarios/issue_example.toml");

fn parse(text: &str) -> Result<Scenario, String> {
    ScenarioFile::from_toml(text)
        .and_then(|f| f.to_scenario(None))
        .map_err(|e| e.to_string())
}

fn rejected(text: &str, key: &str) {
    match parse(text) {
        Ok(_) => panic!("accepted a file that should fail on `{key}`"),
        Err(e) => assert!(e.contains(key), "error `{e}` does not name `{key}`"),
    }
}

#[test]
fn the_issue_example_runs() {
    let sc = parse(EXAMPLE).unwrap();
    assert_eq!(sc.vehicle.motors.len(), 4);
    let (records, outcome) = sc.run_collect(1).unwrap();
    assert!(outcome.stopped.is_none());
    assert_eq!(records.len(), 2001);
    // The pulse covers exactly 60 steps: t = 1.000 .. 1.059 s.
    let boosted: Vec<f64> = records
        .iter()
        .filter(|r| r.motors[0].rpm > 6000.0)
        .map(|r| r.t_s)
        .collect();
    assert_eq!(boosted.len(), 60);
    assert!((boosted[0] - 1.0).abs() < 1e-12 && (boosted[59] - 1.059).abs() < 1e-12);
}

#[test]
fn bad_values_name_their_key() {
    let sub = |from: &str, to: &str| {
        assert!(EXAMPLE.contains(from), "{from}");
        EXAMPLE.replacen(from, to, 1)
    };
    rejected(&sub("mass_kg = 1.5", "mass_kg = 0.0"), "vehicle.mass_kg");
    rejected(&sub("mass_kg = 1.5", "mass_kg = -2.0"), "vehicle.mass_kg");
    rejected(&sub("mass_kg = 1.5", "mass_kg = nan"), "vehicle.mass_kg");
    rejected(
        &sub("mass_kg = 1.5", "mass_kg = \"heavy\""),
        "vehicle.mass_kg",
    );
    rejected(
        &sub(
            "inertia_kg_m2 = [0.0125, 0.0125, 0.0215]",
            "inertia_kg_m2 = [0.0125, 0.0, 0.0215]",
        ),
        "vehicle.inertia_kg_m2[1]",
    );
    rejected(
        &sub(
            "inertia_kg_m2 = [0.0125, 0.0125, 0.0215]",
            "inertia_kg_m2 = [0.0125, 0.0125]",
        ),
        "vehicle.inertia_kg_m2",
    );
    rejected(
        &sub("tilt_deg = [30.0, 0.0]", "tilt_deg = [90.0, 0.0]"),
        "motors[1].tilt_deg[0]",
    );
    rejected(
        &sub("tilt_deg = [30.0, 0.0]", "tilt_deg = [30.0, inf]"),
        "motors[1].tilt_deg[1]",
    );
    rejected(
        &sub("spin = \"cw\"", "spin = \"sideways\""),
        "motors[0].spin",
    );
    rejected(
        &sub(
            "position_m = [0.2, 0.2, 0.0]",
            "position_m = [1e308, 0.2, 0.0]",
        ),
        "motors[0].position_m[0]",
    );
    rejected(&sub("dt_s = 0.001", "dt_s = 3.0"), "run.dt_s");
    rejected(&sub("dt_s = 0.001", "dt_s = 0.0"), "run.dt_s");
    rejected(
        &sub("duration_s = 2.0", "duration_s = -1.0"),
        "run.duration_s",
    );
    rejected(
        &sub(
            "base_rpm = [5800.0, 6350.0, 5800.0, 6350.0]",
            "base_rpm = [5800.0]",
        ),
        "run.base_rpm",
    );
    rejected(
        &sub(
            "base_rpm = [5800.0, 6350.0, 5800.0, 6350.0]",
            "base_rpm = \"hover\"",
        ),
        "run.base_rpm",
    );
    rejected(
        &sub(
            "base_rpm = [5800.0, 6350.0, 5800.0, 6350.0]",
            "base_rpm = [5800.0, -1.0, 5800.0, 6350.0]",
        ),
        "run.base_rpm[1]",
    );
    rejected(
        &sub(
            "delta_rpm = [1000.0, 1000.0, -1000.0, -1000.0]",
            "delta_rpm = [1000.0]",
        ),
        "run.steps[0].delta_rpm",
    );
    rejected(
        &sub(
            "torque_body_n_m = [0.1, 0.0, 0.0]",
            "torque_body_n_m = [nan, 0.0, 0.0]",
        ),
        "run.disturbances[0].torque_body_n_m[0]",
    );
    rejected(&sub("ct = 0.115", "ct = -0.115"), "propeller.ct");
    rejected(&sub("ct = 0.115", "data = \"apc-9x4.5mr\""), "propeller");
    rejected(
        &sub("[environment]", "[environment]\ncolour = \"blue\""),
        "environment",
    );
    rejected(
        &sub(
            "rotor_inertia_kg_m2 = 4e-5",
            "rotor_inertia_kg_m2 = 4e-5\nrotor_inertia_kg_m2 = 5e-5",
        ),
        "toml",
    );
    rejected(
        &sub("air_density_kg_m3 = 1.225", "air_density_kg_m3 = 0.0"),
        "environment.air_density_kg_m3",
    );
    // Empty motor list and thousands of motors.
    let no_motors: String = EXAMPLE.split("[[motors]]").next().unwrap().to_owned()
        + "motors = []\n[run]\nduration_s = 1.0\nbase_rpm = \"trim\"\n";
    rejected(&no_motors, "motors");
    let head = EXAMPLE.split("[[motors]]").next().unwrap();
    let many = format!(
        "{head}{}[run]\nduration_s = 1.0\nbase_rpm = \"trim\"\n",
        "[[motors]]\nposition_m = [0.1, 0.1, 0.0]\nspin = \"cw\"\n".repeat(2000)
    );
    rejected(&many, "motors");
    // A truncated file.
    rejected(&EXAMPLE[..EXAMPLE.len() / 2], "");
}

#[test]
fn the_table_propeller_is_named_by_data() {
    let text = EXAMPLE.replacen("ct = 0.115\ncp = 0.045\n", "data = \"apc-9x4.5mr\"\n", 1);
    let sc = parse(&text).unwrap();
    assert_eq!(sc.vehicle.motors[0].propeller.name, "apc-9x4.5mr");
    rejected(
        &text.replacen("data = \"apc-9x4.5mr\"\n", "data = \"apc-10x7\"\n", 1),
        "propeller.data",
    );
}

#[test]
fn printed_scenarios_read_back_identically() {
    let prop = Propeller::apc_9x45mr();
    for p in Preset::ALL {
        for e in Experiment::ALL {
            let sc = experiments::scenario(p, e, &prop);
            let text = sc.to_file().to_toml();
            let back = parse(&text).unwrap_or_else(|err| panic!("{p:?} {e:?}: {err}\n{text}"));
            assert_eq!(back, sc, "{p:?} {e:?}");
        }
    }
    let sc = parse(EXAMPLE).unwrap();
    let back = parse(&sc.to_file().to_toml()).unwrap();
    assert_eq!(back.vehicle, sc.vehicle);
    assert_eq!(back.run, sc.run);
}
