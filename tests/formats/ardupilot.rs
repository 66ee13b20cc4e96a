//! ArduPilot's scripted frame (issue 12, section 8): the paper's normal quad
//! mixes as ArduPilot's built-in QUAD X (with the paper's propellers turning
//! the other way), the V-tail's tilted pair carries more yaw, a fully
//! actuated hexarotor gets the 6DoF frame (the CLI: tests/cli/ardupilot.rs).

use glam::DVec3;
use tiltlab::formats::ardupilot::{frame, Frame};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, Spin, Vehicle};

fn apc() -> tiltlab::physics::Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

/// ArduPilot's QUAD X after `normalise_rpy_factors` (AP_MotorsMatrix.cpp:
/// motors at 45, -135, -45, 135 deg, CCW, CCW, CW, CW; roll = cos(a + 90),
/// pitch = cos(a), each axis scaled to 0.5): roll, pitch, yaw per motor.
const QUAD_X: [[f64; 3]; 4] = [
    [-0.5, 0.5, 0.5],
    [0.5, -0.5, 0.5],
    [0.5, 0.5, -0.5],
    [-0.5, -0.5, -0.5],
];

fn factors(v: &Vehicle) -> Vec<[f64; 3]> {
    let t = trim(v, &Environment::default()).unwrap();
    frame(v, &t.rpm)
        .unwrap()
        .motors
        .iter()
        .map(|m| [m.roll, m.pitch, m.yaw])
        .collect()
}

#[test]
fn the_normal_quad_mixes_as_ardupilots_quad_x() {
    let v = Preset::Normal.vehicle(&apc());
    let f = factors(&v);
    // The paper numbers the motors as ArduPilot does (front-right, rear-left,
    // front-left, rear-right) but turns each propeller the other way (M1 cw):
    // roll and pitch are QUAD X's, yaw is QUAD X's with its sign changed.
    for (got, want) in f.iter().zip(QUAD_X) {
        assert!((got[0] - want[0]).abs() < 1e-12, "{f:?}");
        assert!((got[1] - want[1]).abs() < 1e-12, "{f:?}");
        assert!((got[2] + want[2]).abs() < 1e-12, "{f:?}");
    }
    // With ArduPilot's propeller directions it is QUAD X exactly.
    let mut ap = v.clone();
    for m in &mut ap.motors {
        m.spin = match m.spin {
            Spin::Cw => Spin::Ccw,
            Spin::Ccw => Spin::Cw,
        };
    }
    for (got, want) in factors(&ap).iter().zip(QUAD_X) {
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
    let fr = frame(&v, &trim(&v, &Environment::default()).unwrap().rpm).unwrap();
    assert_eq!(fr.frame, Frame::Matrix);
    assert!(fr.motors.iter().all(|m| (m.throttle - 1.0).abs() < 1e-12));
    let lua = fr.to_lua("normal", "test");
    assert!(
        lua.contains("MotorsMatrix:add_motor_raw(0, -0.500000, 0.500000, -0.500000, 1)"),
        "{lua}"
    );
    assert!(lua.contains("assert(MotorsMatrix:init(4)"), "{lua}");
    assert!(!lua.contains("set_throttle_factor"), "{lua}");
}

#[test]
fn the_vtails_tilted_pair_carries_more_yaw_and_less_throttle() {
    let v = Preset::VTail.vehicle(&apc());
    let t = trim(&v, &Environment::default()).unwrap();
    let fr = frame(&v, &t.rpm).unwrap();
    let m = &fr.motors;
    // M2 and M4 (tilted 30 deg) carry the largest yaw: their side force on its lever.
    assert!((m[1].yaw.abs() - 0.5).abs() < 1e-12 && (m[3].yaw.abs() - 0.5).abs() < 1e-12);
    assert!(m[0].yaw.abs() < 0.2 && m[2].yaw.abs() < 0.2, "{m:?}");
    // Their throttle is cos 30 deg of the upright pair's.
    assert!((m[1].throttle - 30f64.to_radians().cos()).abs() < 1e-12);
    assert_eq!(m[0].throttle, 1.0);
    let lua = fr.to_lua("vtail", "test");
    assert!(
        lua.contains("MotorsMatrix:set_throttle_factor(1, 0.866025)"),
        "{lua}"
    );
    assert_eq!(fr.frame, Frame::Matrix);
}

#[test]
fn a_fully_actuated_hexarotor_gets_the_6dof_frame() {
    // Alternate motors tilted +-30 deg about their arms.
    let mut v = Preset::Normal.vehicle(&apc());
    let m0 = v.motors[0].clone();
    v.motors = (0..6)
        .map(|i| {
            let psi = (30.0 + 60.0 * i as f64).to_radians();
            let tilt = if i % 2 == 0 { 30f64 } else { -30f64 }.to_radians().tan();
            let mut m = m0.clone();
            m.position_body_m = DVec3::new(psi.cos(), psi.sin(), 0.0) * 0.275;
            // Thrust leans across the arm: (dx, dy) = tan(tilt) (-sin psi, cos psi).
            m.tilt_y_rad = (-tilt * psi.sin()).atan();
            m.tilt_x_rad = (tilt * psi.cos()).atan();
            m.spin = if i % 2 == 0 { Spin::Ccw } else { Spin::Cw };
            m
        })
        .collect();
    let fr = frame(&v, &[5000.0; 6]).unwrap();
    assert_eq!(fr.rank, 6);
    assert_eq!(fr.frame, Frame::SixDof);
    let lua = fr.to_lua("hexa-tilted", "test");
    assert_eq!(lua.matches("Motors_6DoF:add_motor(").count(), 6, "{lua}");
    assert!(lua.contains("Motors_6DoF:init(6)"), "{lua}");
    // Each axis is scaled to its own largest value.
    let most = |f: &dyn Fn(&tiltlab::formats::ardupilot::MotorFactors) -> f64| {
        fr.motors.iter().map(|m| f(m).abs()).fold(0.0, f64::max)
    };
    assert!((most(&|m| m.roll) - 0.5).abs() < 1e-12);
    assert!((most(&|m| m.forward) - 1.0).abs() < 1e-12);
    assert!((most(&|m| m.right) - 1.0).abs() < 1e-12);
}
