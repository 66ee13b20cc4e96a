//! The validation workflow (studies::replay, formats::flight_log and bench_csv): bench calibration, flight-log
//! parsing, replay through the simulator and the divergence per angle.

use tiltlab::formats::bench_csv::Calibration;
use tiltlab::formats::flight_log::{throttle_from_pwm_us, CommandKind, FlightLog, LogRow};
use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::Scenario;
use tiltlab::studies::experiments::{self, Experiment};
use tiltlab::studies::replay::{self, Corrections};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/validation");

fn read(name: &str) -> String {
    std::fs::read_to_string(format!("{DIR}/{name}")).unwrap()
}

fn shipped_scenario() -> Scenario {
    ScenarioFile::from_toml(&read("vtail.toml"))
        .unwrap()
        .to_scenario(None)
        .unwrap()
}

#[test]
fn shipped_example_files_are_what_the_generator_writes() {
    // The example is derived by the project's own code; a change to the
    // model or controller must regenerate it (`tiltlab replay-example`).
    let ex = replay::example().unwrap();
    for (name, text) in [
        ("vtail.toml", &ex.scenario_toml),
        ("bench.csv", &ex.bench_csv),
        ("log_exact.csv", &ex.log_exact_csv),
        ("log_mismatch.csv", &ex.log_mismatch_csv),
    ] {
        assert!(
            read(name) == *text,
            "assets/validation/{name} is stale: run `tiltlab replay-example`"
        );
    }
}

#[test]
fn bench_table_is_the_propeller_static_thrust_at_the_made_up_esc_speeds() {
    let cal = Calibration::from_csv(&read("bench.csv"), "bench.csv").unwrap();
    assert_eq!(cal.points.len(), 10);
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    for (t, f) in &cal.points {
        let want = prop.static_thrust_n(1.225, replay::EXAMPLE_RPM_PER_PCT * t);
        assert_eq!(*f, want, "throttle {t}");
    }
    // Linear between points, and the inverse undoes it.
    let (a, b) = (cal.points[3], cal.points[4]);
    assert!((cal.thrust_n(45.0) - 0.5 * (a.1 + b.1)).abs() < 1e-12);
    for x in [3.0, 10.0, 37.5, 99.0] {
        assert!((cal.throttle_pct(cal.thrust_n(x)) - x).abs() < 1e-9, "{x}");
    }
    // Below the first point the thrust falls linearly to 0 N at 0 %.
    assert!((cal.thrust_n(5.0) - 0.5 * cal.points[0].1).abs() < 1e-12);
}

#[test]
fn grams_header_converts_to_newtons() {
    let cal = Calibration::from_csv("throttle_pct,thrust_g\n50,100\n100,300\n", "b").unwrap();
    assert!((cal.points[0].1 - 0.980665).abs() < 1e-12);
    assert_eq!(throttle_from_pwm_us(1500.0), 50.0);
}

#[test]
fn exact_log_replays_with_zero_divergence() {
    let log = FlightLog::from_csv(&read("log_exact.csv"), "log").unwrap();
    let cal = Calibration::from_csv(&read("bench.csv"), "bench").unwrap();
    assert_eq!(log.kind, CommandKind::PwmUs);
    assert_eq!(log.rows.len(), 601);
    let (_, s) = replay::replay(
        &log,
        &shipped_scenario(),
        Some(&cal),
        &Corrections::default(),
    )
    .unwrap();
    for v in [
        s.max_divergence.roll.map(|d| d.rad),
        s.max_divergence.pitch.map(|d| d.rad),
        s.max_divergence.yaw.map(|d| d.rad),
    ] {
        assert!(v.unwrap() < 1e-9, "{s:?}");
    }
    // The log is not trivial: it rolls and yaws.
    let roll_max = log
        .rows
        .iter()
        .map(|r| r.measured_rad[0].unwrap().abs())
        .fold(0.0, f64::max);
    let yaw_end = log.rows.last().unwrap().measured_rad[2].unwrap();
    assert!(
        roll_max > 0.15 && yaw_end.abs() > 0.5,
        "{roll_max} {yaw_end}"
    );
}

#[test]
fn the_papers_corrections_recover_a_mismatched_vehicle() {
    let log = FlightLog::from_csv(&read("log_mismatch.csv"), "log").unwrap();
    let cal = Calibration::from_csv(&read("bench.csv"), "bench").unwrap();
    let sc = shipped_scenario();
    let (_, plain) = replay::replay(&log, &sc, Some(&cal), &Corrections::default()).unwrap();
    assert!(
        plain.max_divergence.roll.map(|d| d.rad).unwrap() > 0.1,
        "{plain:?}"
    );
    let corrections = Corrections {
        rpm_scale: 1.0,
        motor_rpm_scale: vec![1.0, replay::EXAMPLE_MOTOR2_FACTOR, 1.0, 1.0],
        arm_delta_m: vec![replay::EXAMPLE_ARM_DELTA_M; 4],
    };
    let (_, fixed) = replay::replay(&log, &sc, Some(&cal), &corrections).unwrap();
    for v in [
        fixed.max_divergence.roll.map(|d| d.rad),
        fixed.max_divergence.pitch.map(|d| d.rad),
        fixed.max_divergence.yaw.map(|d| d.rad),
    ] {
        assert!(v.unwrap() < 1e-9, "{fixed:?}");
    }
    // Half the motor-2 correction leaves a divergence between the two over
    // the first second (later the open-loop V-tail tumbles either way).
    let half = Corrections {
        motor_rpm_scale: vec![
            1.0,
            1.0 + 0.5 * (replay::EXAMPLE_MOTOR2_FACTOR - 1.0),
            1.0,
            1.0,
        ],
        ..corrections
    };
    let early = |c: &Corrections| {
        let (rows, _) = replay::replay(&log, &sc, Some(&cal), c).unwrap();
        rows.iter()
            .filter(|r| r.t_s <= 1.0)
            .map(|r| (r.simulated_rad[0] - r.measured_rad[0].unwrap()).abs())
            .fold(0.0, f64::max)
    };
    let (d_plain, d_half) = (early(&Corrections::default()), early(&half));
    assert!(
        d_half > 1e-6 && d_half < 0.75 * d_plain,
        "{d_half} vs {d_plain}"
    );
}

#[test]
fn a_log_written_from_a_scenario_run_replays_to_zero() {
    // Independent of the example generator: the paper's V-tail yaw run,
    // logged every step as rpm with its attitude.
    let sc = experiments::scenario(
        Preset::VTail,
        Experiment::Yaw,
        &tiltlab::formats::propeller_csv::apc_9x45mr(),
    );
    let (records, _) = sc.run_collect(1).unwrap();
    let log = FlightLog {
        kind: CommandKind::Rpm,
        motors: 4,
        has_measured: [true; 3],
        rows: records
            .iter()
            .map(|r| {
                let e = r.state.euler_rad();
                LogRow {
                    t_s: r.t_s,
                    commands: r.motors.iter().map(|m| m.rpm).collect(),
                    measured_rad: [Some(e.roll), Some(e.pitch), Some(e.yaw)],
                }
            })
            .collect(),
    };
    // Through the CSV text, so the writer and parser are in the loop.
    let log = FlightLog::from_csv(&log.to_csv("from the yaw experiment"), "yaw.csv").unwrap();
    let (_, s) = replay::replay(&log, &sc, None, &Corrections::default()).unwrap();
    for v in [
        s.max_divergence.roll.map(|d| d.rad),
        s.max_divergence.pitch.map(|d| d.rad),
        s.max_divergence.yaw.map(|d| d.rad),
    ] {
        assert!(v.unwrap() < 1e-12, "{s:?}");
    }
    // An rpm scale of 0.99 makes it sink and diverge measurably.
    let (_, off) = replay::replay(
        &log,
        &sc,
        None,
        &Corrections {
            rpm_scale: 0.99,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        off.max_divergence.yaw.map(|d| d.rad).unwrap() > 1e-3,
        "{off:?}"
    );
}

#[test]
fn bad_logs_and_tables_are_refused_with_line_and_column() {
    let cases: [(&str, &str); 9] = [
        ("", "empty"),
        ("time,rpm_1\n0,1\n1,1\n", "first column must be `t_s`"),
        ("t_s,rpm_1,rpm_3\n0,1,1\n1,1,1\n", "unknown column `rpm_3`"),
        (
            "t_s,rpm_1\n0,1\n0,1\n",
            "line 3: column `t_s`: must increase",
        ),
        (
            "t_s,rpm_1\n0,NaN\n1,1\n",
            "line 2: column `rpm_1`: must be finite",
        ),
        (
            "t_s,rpm_1,roll_rad\n0,1,x\n1,1,0\n",
            "line 2: column `roll_rad`: `x` is not a number",
        ),
        (
            "t_s,rpm_1\n0,1,2\n1,1\n",
            "line 2: expected 2 columns, got 3",
        ),
        ("t_s,rpm_1,rpm_1\n0,1,1\n", "appears twice"),
        ("t_s,throttle_1_pct\n0,101\n1,1\n", "must be within 0..=100"),
    ];
    for (text, want) in cases {
        let e = FlightLog::from_csv(text, "log.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("log.csv: ") && e.contains(want),
            "{text:?}: {e}"
        );
    }
    let bench: [(&str, &str); 4] = [
        ("throttle,thrust\n", "header must be"),
        (
            "throttle_pct,thrust_n\n50,1\n40,2\n",
            "line 3: column `throttle_pct`: must increase",
        ),
        ("throttle_pct,thrust_n\n50,-1\n", "must not be negative"),
        ("throttle_pct,thrust_n\n", "no bench points"),
    ];
    for (text, want) in bench {
        let e = Calibration::from_csv(text, "bench.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("bench.csv: ") && e.contains(want),
            "{text:?}: {e}"
        );
    }
    // Replay-level checks name what is wrong.
    let sc = shipped_scenario();
    let log = FlightLog::from_csv("t_s,pwm_1_us\n0,1500\n1,1500\n", "l").unwrap();
    let e = replay::replay(&log, &sc, None, &Corrections::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("log: has 1 motor columns"), "{e}");
    let log = FlightLog::from_csv(&read("log_exact.csv"), "l").unwrap();
    let e = replay::replay(&log, &sc, None, &Corrections::default())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("calibration:"), "{e}");
    let bad = Corrections {
        motor_rpm_scale: vec![1.0, 0.0, 1.0, 1.0],
        ..Default::default()
    };
    let cal = Calibration::from_csv(&read("bench.csv"), "b").unwrap();
    let e = replay::replay(&log, &sc, Some(&cal), &bad)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("motor_rpm_scale[1]"), "{e}");
}
