//! Scenario files: the issue's example runs as is, bad values are refused
//! with the key named, and a printed scenario reads back to the same one.

use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::Scenario;
use tiltlab::studies::experiments::{self, Experiment};

const EXAMPLE: &str = include_str!("../../scenarios/issue_example.toml");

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
    let no_motors = format!(
        "{}motors = []\n[run]\nduration_s = 1.0\nbase_rpm = \"trim\"\n",
        EXAMPLE.split("[[motors]]").next().unwrap()
    );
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
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    for p in Preset::ALL {
        for e in Experiment::ALL {
            let sc = experiments::scenario(p, e, &prop);
            let text = ScenarioFile::from_scenario(&sc).to_toml();
            let back = parse(&text).unwrap_or_else(|err| panic!("{p:?} {e:?}: {err}\n{text}"));
            assert_eq!(back, sc, "{p:?} {e:?}");
        }
    }
    let sc = parse(EXAMPLE).unwrap();
    let back = parse(&ScenarioFile::from_scenario(&sc).to_toml()).unwrap();
    assert_eq!(back.vehicle, sc.vehicle);
    assert_eq!(back.run, sc.run);
}

const CONTROLLED: &str = include_str!("../../scenarios/vtail_controlled.toml");

#[test]
fn the_controlled_vtail_example_flies_its_setpoints() {
    let sc = parse(CONTROLLED).unwrap();
    assert_eq!(
        sc.controller,
        Some(Default::default()),
        "the file lists the defaults"
    );
    let (records, outcome) = sc.run_collect(10).unwrap();
    assert!(outcome.stopped.is_none());
    let at = |t: f64| {
        records
            .iter()
            .find(|r| (r.t_s - t).abs() < 1e-9)
            .unwrap()
            .state
    };
    // Rolled to 15 deg at the end of its 1 s roll setpoint, level again by 3 s.
    assert!((at(2.0).euler_rad().roll - 15f64.to_radians()).abs() < 1f64.to_radians());
    assert!(at(3.0).euler_rad().roll.abs() < 0.5f64.to_radians());
    // 45 deg/s for 2 s: a 90 deg turn (the heading runs ahead by at most 20 deg, then catches up).
    let turn = (at(5.5).euler_rad().yaw - at(3.0).euler_rad().yaw).to_degrees();
    assert!((turn - 90.0).abs() < 3.0, "turn {turn}");
    // 1 m/s for 2 s: about 2 m up (NED z falls).
    let climb = at(5.5).position_nav_m.z - records.last().unwrap().state.position_nav_m.z;
    assert!((climb - 2.0).abs() < 0.2, "climb {climb}");
    // Printed and read back, the controller and setpoints survive.
    let back = parse(&ScenarioFile::from_scenario(&sc).to_toml()).unwrap();
    assert_eq!(back.controller, sc.controller);
    assert_eq!(back.run, sc.run);
}

#[test]
fn controller_keys_are_checked_by_name() {
    let sub = |from: &str, to: &str| {
        assert!(CONTROLLED.contains(from), "{from}");
        CONTROLLED.replacen(from, to, 1)
    };
    rejected(
        &sub(
            "rate_p_per_s = [25.0, 25.0, 12.0]",
            "rate_p_per_s = [25.0, -1.0, 12.0]",
        ),
        "controller.rate_p_per_s[1]",
    );
    rejected(
        &sub("rate_p_per_s = [25.0, 25.0, 12.0]", "rate_p = 1.0"),
        "controller",
    );
    rejected(
        &sub("mode = \"attitude\"", "mode = \"acro\""),
        "controller.mode",
    );
    rejected(
        &sub("max_tilt_deg = 30.0", "max_tilt_deg = 95.0"),
        "controller.max_tilt_deg",
    );
    rejected(
        &sub("roll_deg = 15.0", "roll_deg = nan"),
        "run.setpoints[0].roll_deg",
    );
    rejected(
        &sub("roll_deg = 15.0", "roll_deg = 1e308"),
        "run.setpoints[0].roll_deg",
    );
    // Setpoints without a controller mean nothing: refused, not ignored.
    let open = CONTROLLED.replacen("[controller]", "[ignored]", 1);
    let start = open.find("[ignored]").unwrap();
    let end = open.find("[run]").unwrap();
    let open = format!("{}{}", &open[..start], &open[end..]);
    rejected(&open, "run.setpoints");
}

const SEQUENCES: &str = include_str!("../../scenarios/vtail_sequences.toml");

#[test]
fn the_sequences_example_reads_flies_and_reads_back() {
    use tiltlab::physics::sequences::{Channel, DriveAxis, Shape};
    let sc = parse(SEQUENCES).unwrap();
    let s = &sc.run.sequences;
    assert_eq!(s.len(), 3);
    // Steps first, then doublets, then chirps (the order of the tables).
    assert_eq!(s[0].shape, Shape::Step);
    assert_eq!(s[0].channel, Channel::Axis(DriveAxis::Thrust));
    assert_eq!(
        (s[0].start_s, s[0].duration_s, s[0].amplitude),
        (3.2, 0.5, 0.5)
    );
    assert_eq!(s[1].shape, Shape::Doublet);
    assert_eq!(s[1].channel, Channel::Axis(DriveAxis::Yaw));
    assert_eq!(s[1].amplitude, 0.01);
    assert_eq!(
        s[2].shape,
        Shape::Chirp {
            start_hz: 1.0,
            end_hz: 10.0
        }
    );
    // `motor = 4` in the file is the fourth motor.
    assert_eq!(s[2].channel, Channel::Motor(3));
    let (records, outcome) = sc.run_collect(1).unwrap();
    assert!(outcome.stopped.is_none());
    let at = |t: f64| records.iter().find(|r| (r.t_s - t).abs() < 1e-9).unwrap();
    // The yaw doublet turns the vehicle one way, then brakes it.
    assert!(at(0.7).state.rate_body_rad_s.z > 0.0);
    // During the chirp motor 4 leaves its trim speed by the chirp's value.
    let base = &outcome.base_rpm;
    let k = 2000;
    let want = base[3] + s[2].value_at_step(k, 0.001);
    assert_eq!(at(2.0).motors[3].rpm, want);
    // The thrust step climbs (NED z falls).
    assert!(at(3.7).state.velocity_nav_m_s.z < at(3.2).state.velocity_nav_m_s.z);
    let back = parse(&ScenarioFile::from_scenario(&sc).to_toml()).unwrap();
    assert_eq!(back.run, sc.run);
}

#[test]
fn sequence_keys_are_checked_by_name() {
    let sub = |from: &str, to: &str| {
        assert!(SEQUENCES.contains(from), "{from}");
        SEQUENCES.replacen(from, to, 1)
    };
    rejected(&sub("motor = 4", "motor = 5"), "run.chirps[0].motor");
    rejected(&sub("motor = 4", "motor = 0"), "run.chirps[0].motor");
    rejected(
        &sub("motor = 4", "motor = 4\naxis = \"yaw\""),
        "run.chirps[0].axis",
    );
    rejected(
        &sub("amplitude_rpm = 100.0", "amplitude_n_m = 0.1"),
        "run.chirps[0].amplitude_n_m",
    );
    rejected(
        &sub("amplitude_rpm = 100.0", ""),
        "run.chirps[0].amplitude_rpm",
    );
    rejected(
        &sub("end_hz = 10.0", "end_hz = 900.0"),
        "run.chirps[0].end_hz",
    );
    rejected(&sub("end_hz = 10.0", ""), "run.chirps[0].end_hz");
    rejected(
        &sub("axis = \"yaw\"", "axis = \"sideways\""),
        "run.doublets",
    );
    rejected(
        &sub(
            "amplitude_n_m = 0.01",
            "amplitude_n_m = 0.01\nstart_hz = 2.0",
        ),
        "run.doublets[0].start_hz",
    );
    rejected(
        &sub("duration_s = 0.4", "duration_s = 0.0"),
        "run.doublets[0].duration_s",
    );
    rejected(
        &sub("amplitude_n = 0.5", "amplitude_n = nan"),
        "run.steps[0].amplitude_n",
    );
    rejected(
        &sub(
            "amplitude_n = 0.5",
            "amplitude_n = 0.5\ndelta_rpm = [1.0, 2.0, 3.0, 4.0]",
        ),
        "run.steps[0].delta_rpm",
    );
}

const HEXA_FAILURE: &str = include_str!("../../scenarios/hexa_motor_failure.toml");
const TRICOPTER: &str = include_str!("../../scenarios/tricopter.toml");

#[test]
fn failure_servo_and_stuck_keys_read_and_write_back() {
    use tiltlab::physics::{MotorState, Servo};
    let sc = parse(HEXA_FAILURE).unwrap();
    assert_eq!(sc.vehicle.motors.len(), 6);
    assert_eq!(sc.run.failures.len(), 1);
    let f = sc.run.failures[0];
    // `motor = 1` in the file is the first motor.
    assert_eq!((f.start_s, f.motor, f.state), (2.0, 0, MotorState::Failed));
    let back = parse(&ScenarioFile::from_scenario(&sc).to_toml()).unwrap();
    assert_eq!(back.run, sc.run);

    let tri = parse(TRICOPTER).unwrap();
    assert_eq!(tri.vehicle.motors[1].servo, Some(Servo::BetaX));
    assert_eq!(tri.run.failures[0].state, MotorState::Stuck { rpm: 5200.0 });
    let back = parse(&ScenarioFile::from_scenario(&tri).to_toml()).unwrap();
    assert_eq!(back.vehicle, tri.vehicle);
    assert_eq!(back.run, tri.run);

    // Failed and stuck from the start, on the motors.
    let text = HEXA_FAILURE.replacen("spin = \"cw\"", "spin = \"cw\"\nfailed = true", 1);
    let text = text.replacen("spin = \"ccw\"", "spin = \"ccw\"\nstuck_rpm = 4000.0", 1);
    let sc = parse(&text).unwrap();
    assert_eq!(
        sc.vehicle.motors[0].state,
        MotorState::Stuck { rpm: 4000.0 }
    );
    assert_eq!(sc.vehicle.motors[2].state, MotorState::Failed);
    let back = parse(&ScenarioFile::from_scenario(&sc).to_toml()).unwrap();
    assert_eq!(back.vehicle, sc.vehicle);
}

#[test]
fn failure_servo_and_stuck_keys_are_checked_by_name() {
    let sub = |text: &str, from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        text.replacen(from, to, 1)
    };
    let h = HEXA_FAILURE;
    rejected(&sub(h, "motor = 1", "motor = 7"), "run.failures[0].motor");
    rejected(&sub(h, "motor = 1", "motor = 0"), "run.failures[0].motor");
    rejected(&sub(h, "failed = true", ""), "run.failures[0]");
    rejected(
        &sub(h, "failed = true", "failed = true\nstuck_rpm = 10.0"),
        "run.failures[0].stuck_rpm",
    );
    rejected(
        &sub(h, "start_s = 2.0", "start_s = -1.0"),
        "run.failures[0].start_s",
    );
    rejected(
        &sub(h, "failed = true", "failed = \"yes\""),
        "run.failures[0].failed",
    );
    let t = TRICOPTER;
    rejected(
        &sub(t, "stuck_rpm = 5200.0", "stuck_rpm = -5.0"),
        "run.failures[0].stuck_rpm",
    );
    rejected(
        &sub(t, "stuck_rpm = 5200.0", "stuck_rpm = nan"),
        "run.failures[0].stuck_rpm",
    );
    // (At a line start: the file's comment names the key too.)
    let servo = "\nservo = \"beta_x\"";
    rejected(&sub(t, servo, "\nservo = \"gamma\""), "motors[1].servo");
    rejected(
        &sub(t, servo, "\nfailed = true\nstuck_rpm = 3.0"),
        "motors[1].stuck_rpm",
    );
    rejected(&sub(t, servo, "\nstuck_rpm = 1e9"), "motors[1].stuck_rpm");
}
