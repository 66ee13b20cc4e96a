//! Motor failure: a failed motor makes no thrust and no torque, trim and
//! the controller spread the work over the working motors, and timed
//! failures in a run act on their step.

use tiltlab::formats::propeller_csv::apc_9x45mr;
use tiltlab::physics::control::Gains;
use tiltlab::physics::frames::Frame;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, FailureEvent};
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, Inputs, MotorState, Simulator};

use crate::common;

#[test]
fn a_failed_motor_makes_no_thrust_and_no_torque_whatever_its_command() {
    let mut v = Preset::VTail.vehicle(&apc_9x45mr());
    v.motors[2].state = MotorState::Failed;
    let mut sim = Simulator::new(v, Environment::default(), 0.001).unwrap();
    let inputs = Inputs {
        rpm: vec![6000.0; 4],
        ..Inputs::default()
    };
    sim.evaluate(&inputs);
    let out = &sim.motor_outputs()[2];
    assert_eq!(sim.motor_rpm()[2], 0.0);
    assert_eq!(out.thrust_n, 0.0);
    assert_eq!(out.torque_n_m, 0.0);
    // The others follow their command.
    assert_eq!(sim.motor_rpm()[0], 6000.0);
    assert!(sim.motor_outputs()[0].thrust_n > 1.0);
}

#[test]
fn a_stuck_motor_holds_its_speed() {
    let mut v = Preset::Normal.vehicle(&apc_9x45mr());
    v.motors[0].state = MotorState::Stuck { rpm: 5200.0 };
    let mut sim = Simulator::new(v, Environment::default(), 0.001).unwrap();
    sim.step(&Inputs {
        rpm: vec![1000.0; 4],
        ..Inputs::default()
    })
    .unwrap();
    assert_eq!(sim.motor_rpm()[0], 5200.0);
    assert_eq!(sim.motor_rpm()[1], 1000.0);
}

#[test]
fn a_hexa_with_a_motor_failed_trims_on_the_other_five() {
    // PPNNPN: motor 1 out leaves a trim; the failed motor is at 0 rpm.
    let mut v = Frame::HexaXPpnnpn.vehicle(&apc_9x45mr());
    let env = Environment::default();
    let healthy = trim(&v, &env).unwrap();
    let mut found = false;
    for k in 0..6 {
        v.motors
            .iter_mut()
            .for_each(|m| m.state = MotorState::Working);
        v.motors[k].state = MotorState::Failed;
        if let Ok(t) = trim(&v, &env) {
            found = true;
            assert_eq!(t.rpm[k], 0.0);
            assert_eq!(t.thrust_n[k], 0.0);
            let total: f64 = t.thrust_n.iter().sum();
            let weight = v.mass_kg * env.gravity_m_s2;
            assert!(
                (total - weight).abs() < 1e-6 * weight,
                "M{} out: {total}",
                k + 1
            );
            assert!(t.rpm.iter().sum::<f64>() > healthy.rpm.iter().sum::<f64>() * 5.0 / 6.0);
        }
    }
    assert!(found, "some single failure of PPNNPN leaves a trim");
}

#[test]
fn a_quad_with_a_motor_failed_has_no_trim_and_the_message_names_it() {
    let mut v = Preset::Normal.vehicle(&apc_9x45mr());
    v.motors[1].state = MotorState::Failed;
    let e = trim(&v, &Environment::default()).unwrap_err().to_string();
    assert!(e.contains("motor 2 failed"), "{e}");
}

#[test]
fn the_controller_reallocates_when_a_hexa_motor_fails_mid_flight() {
    let env = Environment::default();
    let v = Frame::HexaXPpnnpn.vehicle(&apc_9x45mr());
    // A motor whose loss leaves a trim.
    let k = (0..6)
        .find(|&k| {
            let mut f = v.clone();
            f.motors[k].state = MotorState::Failed;
            trim(&f, &env).is_ok()
                && tiltlab::physics::control::Controller::new(&f, &env, Gains::default()).is_ok()
        })
        .expect("a survivable failure");
    let mut sc = common::scenario(v, env, 6.0, 0.001, BaseRpm::Trim);
    sc.controller = Some(Gains::default());
    sc.run.failures.push(FailureEvent {
        start_s: 1.0,
        motor: k,
        state: MotorState::Failed,
    });
    let (records, outcome) = sc.run_collect(1).unwrap();
    assert!(outcome.stopped.is_none(), "{:?}", outcome.stopped);
    assert_eq!(outcome.notes.len(), 1);
    assert!(
        outcome.notes[0].contains(&format!("motor {} failed", k + 1))
            && outcome.notes[0].contains("allocates over the working motors"),
        "{:?}",
        outcome.notes
    );
    // Before 1 s the motor turns; after, it is stopped; the vehicle stays upright and near.
    let at = |t: f64| records.iter().find(|r| (r.t_s - t).abs() < 1e-9).unwrap();
    assert!(at(0.5).motors[k].rpm > 1000.0);
    assert_eq!(at(1.5).motors[k].rpm, 0.0);
    let last = records.last().unwrap();
    let e = tiltlab::physics::dynamics::euler_from_quat(last.state.nav_from_body);
    assert!(e.roll.abs() < 0.1 && e.pitch.abs() < 0.1, "{e:?}");
    assert!(
        last.state.position_nav_m.length() < 2.0,
        "{:?}",
        last.state.position_nav_m
    );
    assert!(last.state.rate_body_rad_s.length() < 0.05);
}

#[test]
fn a_quad_motor_failure_is_reported_as_beyond_the_controller() {
    let env = Environment::default();
    let mut sc = common::scenario(
        Preset::Normal.vehicle(&apc_9x45mr()),
        env,
        1.5,
        0.001,
        BaseRpm::Trim,
    );
    sc.controller = Some(Gains::default());
    sc.run.failures.push(FailureEvent {
        start_s: 1.0,
        motor: 0,
        state: MotorState::Failed,
    });
    let (_, outcome) = sc.run_collect(10).unwrap();
    assert!(
        outcome.notes[0].contains("cannot hold the attitude"),
        "{:?}",
        outcome.notes
    );
}

#[test]
fn a_failure_naming_a_motor_that_does_not_exist_is_refused_by_name() {
    let mut sc = common::scenario(
        Preset::Normal.vehicle(&apc_9x45mr()),
        Environment::default(),
        1.0,
        0.001,
        BaseRpm::Trim,
    );
    sc.run.failures.push(FailureEvent {
        start_s: 0.5,
        motor: 4,
        state: MotorState::Failed,
    });
    let e = sc.run_collect(1).unwrap_err().to_string();
    assert!(e.contains("run.failures[0].motor"), "{e}");
}

#[test]
fn the_shipped_hexa_failure_scenario_loses_motor_1_and_still_turns_and_stops_its_yaw() {
    // Regression: the pseudo-inverse left rounding in a failed motor's
    // allocation row, which read as a motor at its limit and cut every yaw
    // command to nothing: the turn never stopped.
    let sc = tiltlab::formats::scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/hexa_motor_failure.toml"
    )))
    .unwrap();
    let (records, outcome) = sc.run_collect(10).unwrap();
    assert!(outcome.stopped.is_none());
    assert!(
        outcome.notes[0].contains("motor 1 failed"),
        "{:?}",
        outcome.notes
    );
    let at = |t: f64| records.iter().find(|r| (r.t_s - t).abs() < 1e-9).unwrap();
    assert!(at(2.5).motors[0].rpm < 1.0, "spun down with the motor lag");
    let yaw = |t: f64| tiltlab::physics::dynamics::euler_from_quat(at(t).state.nav_from_body);
    // 30 deg/s for 2 s: about 60 deg, then held.
    assert!(
        (yaw(7.0).yaw.to_degrees() - 60.0).abs() < 5.0,
        "{:?}",
        yaw(7.0)
    );
    assert!(at(7.0).state.rate_body_rad_s.z.abs() < 0.05);
    for r in &records {
        let e = tiltlab::physics::dynamics::euler_from_quat(r.state.nav_from_body);
        assert!(
            e.roll.abs() < 0.05 && e.pitch.abs() < 0.05,
            "t = {}: {e:?}",
            r.t_s
        );
    }
}
