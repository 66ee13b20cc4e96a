//! Input sequences (issue 10, section 3): each shape against its formula,
//! a motor channel moves exactly that motor's speed, an axis channel makes
//! the asked moment (or thrust) and nothing else to first order, and bad
//! values are refused by name.

use glam::DVec3;
use tiltlab::physics::mixer::{mix, MixRequest};
use tiltlab::physics::moments::moment_parts;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, Pulse};
use tiltlab::physics::sequences::{Channel, DriveAxis, Sequence, SequenceDrive, Shape};
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, ModelError, State};

use crate::common::{run, scenario};

const DT: f64 = 0.001;

fn apc() -> tiltlab::physics::Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

fn seq(shape: Shape, channel: Channel, start_s: f64, duration_s: f64, amplitude: f64) -> Sequence {
    Sequence {
        shape,
        channel,
        start_s,
        duration_s,
        amplitude,
    }
}

#[test]
fn a_step_holds_its_amplitude_over_the_pulse_window() {
    // Decimal times on purpose: 0.06 s at 1 ms must be 60 steps, as a pulse counts them.
    let s = seq(Shape::Step, Channel::Motor(0), 0.03, 0.06, 250.0);
    let pulse = Pulse {
        start_s: 0.03,
        duration_s: 0.06,
        value: (),
    };
    let mut held = 0;
    for k in 0..200 {
        let v = s.value_at_step(k, DT);
        assert_eq!(v != 0.0, pulse.active(k, DT), "step {k}");
        if v != 0.0 {
            assert_eq!(v, 250.0);
            held += 1;
        }
    }
    assert_eq!(held, 60);
    assert_eq!(s.value_at_offset(-1e-9), 0.0);
    assert_eq!(s.value_at_offset(0.0), 250.0);
    assert_eq!(s.value_at_offset(0.06), 0.0);
}

#[test]
fn a_doublet_is_plus_then_minus_and_averages_to_zero() {
    let s = seq(
        Shape::Doublet,
        Channel::Axis(DriveAxis::Yaw),
        0.5,
        0.2,
        0.01,
    );
    let values: Vec<f64> = (0..1000).map(|k| s.value_at_step(k, DT)).collect();
    let on: Vec<(usize, f64)> = values
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, v)| *v != 0.0)
        .collect();
    assert_eq!(on.len(), 200);
    assert_eq!(on[0].0, 500);
    assert!(on[..100].iter().all(|(_, v)| *v == 0.01));
    assert!(on[100..].iter().all(|(_, v)| *v == -0.01));
    let sum: f64 = on.iter().map(|(_, v)| v).sum();
    assert!(sum.abs() < 1e-15, "{sum}");
    assert_eq!(s.value_at_offset(0.099), 0.01);
    assert_eq!(s.value_at_offset(0.1), -0.01);
}

#[test]
fn a_chirp_follows_its_formula_and_sweeps_from_start_to_end_frequency() {
    let (f0, f1, t_len, a) = (0.5, 8.0, 4.0, 300.0);
    let s = seq(
        Shape::Chirp {
            start_hz: f0,
            end_hz: f1,
        },
        Channel::Motor(2),
        1.0,
        t_len,
        a,
    );
    // The formula, written out independently of the code.
    for k in 1000..5000u64 {
        let tau = k as f64 * DT - 1.0;
        let want = a
            * (2.0 * std::f64::consts::PI * (f0 * tau + (f1 - f0) * tau * tau / (2.0 * t_len)))
                .sin();
        let got = s.value_at_step(k, DT);
        assert!((got - want).abs() <= 1e-9 * a, "step {k}: {got} vs {want}");
    }
    assert_eq!(s.value_at_step(999, DT), 0.0);
    assert_eq!(s.value_at_step(5000, DT), 0.0);
    // Zero crossings: the phase runs (f0 + f1) / 2 * T cycles, two crossings each.
    let crossings = |from: u64, to: u64| {
        (from..to)
            .filter(|k| s.value_at_step(*k, DT).signum() != s.value_at_step(k + 1, DT).signum())
            .count() as f64
    };
    let cycles = 0.5 * (f0 + f1) * t_len;
    let all = crossings(1001, 4999);
    assert!(
        (all - 2.0 * cycles).abs() <= 2.0,
        "{all} crossings for {cycles} cycles"
    );
    // Instantaneous frequency: near the end about f1, near the start about f0.
    // Over the last 0.5 s the mean frequency is f0 + (f1 - f0) 3.75 / 4.
    let last_half_s = crossings(4500, 4999) / 2.0 / 0.5;
    let mean_last = f0 + (f1 - f0) * 3.75 / 4.0;
    assert!(
        (last_half_s - mean_last).abs() < 1.01,
        "{last_half_s} Hz at the end"
    );
    let first_s = crossings(1001, 3000) / 2.0 / 2.0;
    let mean_first = f0 + (f1 - f0) * 0.25;
    assert!(
        (first_s - mean_first).abs() < 0.6,
        "{first_s} Hz over the first half"
    );
}

#[test]
fn a_motor_sequence_moves_that_motor_only() {
    let env = Environment::default();
    let v = Preset::VTail.vehicle(&apc());
    let t = trim(&v, &env).unwrap();
    let mut sc = scenario(v, env, 1.0, DT, BaseRpm::Values(t.rpm.clone()));
    let d = seq(Shape::Doublet, Channel::Motor(2), 0.2, 0.3, 400.0);
    sc.run.sequences = vec![d];
    let records = run(&sc);
    for r in &records {
        let k = (r.t_s / DT).round() as u64;
        for (i, m) in r.motors.iter().enumerate() {
            let want = if i == 2 {
                t.rpm[i] + d.value_at_step(k, DT)
            } else {
                t.rpm[i]
            };
            assert_eq!(m.rpm.to_bits(), want.to_bits(), "motor {i} at {} s", r.t_s);
        }
    }
    // The same run is bit-identical the second time.
    let again = run(&sc);
    assert_eq!(records, again);
}

/// An axis step on every preset, checked in the full model: the asked
/// change of its axis within `tol` of the amplitude, the others within it too.
fn check_axis_steps(prop: &tiltlab::physics::Propeller, tol: f64) {
    let env = Environment::default();
    for preset in Preset::ALL {
        let v = preset.vehicle(prop);
        let t = trim(&v, &env).unwrap();
        let base = moment_parts(
            &v,
            &env,
            &State::default(),
            &t.rpm,
            DVec3::ZERO,
            DVec3::ZERO,
        )
        .unwrap();
        for (axis, amount) in [
            (DriveAxis::Roll, 0.02),
            (DriveAxis::Pitch, -0.02),
            (DriveAxis::Yaw, 0.01),
            (DriveAxis::Thrust, 0.5),
        ] {
            let s = seq(Shape::Step, Channel::Axis(axis), 0.0, 1.0, amount);
            let drive = SequenceDrive::new(&v, &env, &t.rpm, &[s], "run.sequences").unwrap();
            let mut rpm = t.rpm.clone();
            drive.apply(&[s], 0, DT, &mut rpm);
            let p =
                moment_parts(&v, &env, &State::default(), &rpm, DVec3::ZERO, DVec3::ZERO).unwrap();
            let dm = p.total_n_m - base.total_n_m;
            // Thrust up is -z in body axes.
            let d_thrust = -(p.force_body_n.z - base.force_body_n.z);
            let want_m = match axis {
                DriveAxis::Roll => DVec3::new(amount, 0.0, 0.0),
                DriveAxis::Pitch => DVec3::new(0.0, amount, 0.0),
                DriveAxis::Yaw => DVec3::new(0.0, 0.0, amount),
                DriveAxis::Thrust => DVec3::ZERO,
            };
            let want_t = if axis == DriveAxis::Thrust {
                amount
            } else {
                0.0
            };
            let tol_m = tol * amount.abs();
            assert!(
                (dm - want_m).abs().max_element() < tol_m,
                "{preset} {axis}: moment {dm} vs {want_m}"
            );
            // A moment's thrust change is second order; allow 10 N per N m of it.
            let tol_t = if axis == DriveAxis::Thrust {
                tol_m
            } else {
                10.0 * tol_m
            };
            assert!(
                (d_thrust - want_t).abs() < tol_t,
                "{preset} {axis}: thrust {d_thrust} vs {want_t}"
            );
            // It is the mixer's allocation: a moment step gives the mixer's speeds.
            if axis != DriveAxis::Thrust {
                let m = mix(
                    &v,
                    &env,
                    &t.rpm,
                    &MixRequest {
                        moment_body_n_m: want_m,
                        thrust_n: None,
                        max_rpm: 20_000.0,
                    },
                )
                .unwrap();
                for (a, b) in rpm.iter().zip(&m.rpm) {
                    assert!(
                        (a - b).abs() <= 1e-12 * b,
                        "{preset} {axis}: {a} vs mixer {b}"
                    );
                }
            }
        }
    }
}

#[test]
fn an_axis_sequence_makes_the_asked_moment_and_nothing_else() {
    // Constant coefficients: exact to first order (0.2 % at these amplitudes).
    check_axis_steps(&crate::common::constant_prop(), 2e-3);
    // The APC table's torque-to-thrust ratio changes with rpm, which the
    // allocation (as the controller's and the mixer's) holds at its trim value:
    // a drag-torque yaw comes out about 4 % short (tests/physics/mixer.rs).
    check_axis_steps(&apc(), 0.05);
}

#[test]
fn bad_sequences_are_refused_by_name() {
    let cases: [(Sequence, &str); 5] = [
        (
            seq(Shape::Step, Channel::Motor(4), 0.0, 1.0, 1.0),
            "x.motor",
        ),
        (
            seq(Shape::Step, Channel::Motor(0), 0.0, 0.0, 1.0),
            "x.duration_s",
        ),
        (
            seq(Shape::Doublet, Channel::Motor(0), -1.0, 1.0, 1.0),
            "x.start_s",
        ),
        (
            seq(
                Shape::Step,
                Channel::Axis(DriveAxis::Yaw),
                0.0,
                1.0,
                f64::NAN,
            ),
            "x.amplitude_n_m",
        ),
        (
            seq(
                Shape::Chirp {
                    start_hz: 1.0,
                    end_hz: 600.0,
                },
                Channel::Motor(0),
                0.0,
                1.0,
                1.0,
            ),
            "x.end_hz",
        ),
    ];
    for (s, field) in cases {
        match s.validate("x", 4, DT) {
            Err(ModelError::Invalid { field: f, .. }) => assert_eq!(f, field, "{s:?}"),
            other => panic!("{s:?}: {other:?}"),
        }
    }
}

#[test]
fn a_run_refuses_an_axis_the_motors_cannot_move() {
    // A single motor cannot make a roll moment on its own.
    let env = Environment::default();
    let mut v = Preset::Normal.vehicle(&apc());
    v.motors.truncate(1);
    v.motors[0].position_body_m = DVec3::ZERO;
    let mut sc = scenario(v, env, 0.1, DT, BaseRpm::Values(vec![5000.0]));
    sc.run.sequences = vec![seq(
        Shape::Step,
        Channel::Axis(DriveAxis::Roll),
        0.0,
        0.05,
        0.01,
    )];
    match sc.run_collect(1) {
        Err(ModelError::Invalid { field, .. }) => assert_eq!(field, "run.sequences[0].axis"),
        other => panic!("{other:?}"),
    }
}
