//! Trim holds: at the computed trim speeds the vehicle neither moves nor
//! turns. With constant coefficients the trimmed wrench cancels to rounding
//! (about 1e-15 N on 10 N), so any drift is integration round-off: far below
//! the 1e-6 m the issue allows over 1 s.

use crate::common;

use common::*;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::BaseRpm;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, ModelError};

#[test]
fn constant_coefficient_hover_drifts_less_than_a_micrometre_in_one_second() {
    for preset in Preset::ALL {
        let sc = scenario(
            preset.vehicle(&constant_prop()),
            Environment::default(),
            1.0,
            0.001,
            BaseRpm::Trim,
        );
        let records = run(&sc);
        let last = records.last().unwrap();
        let drift = last.state.position_nav_m.length();
        assert!(drift < 1e-6, "{preset:?}: drift {drift} m");
        assert!(
            last.state.rate_body_rad_s.length() < 1e-9,
            "{preset:?}: rates {:?}",
            last.state.rate_body_rad_s
        );
    }
}

#[test]
fn table_trim_cancels_weight_and_moments() {
    let env = Environment::default();
    for preset in Preset::ALL {
        let v = preset.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
        let t = trim(&v, &env).unwrap();
        let weight = v.mass_kg * env.gravity_m_s2;
        assert!(
            t.force_residual_n < 1e-9 * weight,
            "{preset:?} force residual {}",
            t.force_residual_n
        );
        assert!(
            t.moment_residual_n_m < 1e-9 * weight,
            "{preset:?} moment residual {}",
            t.moment_residual_n_m
        );
        // Hover speed from first principles: F = CT rho n^2 D^4 with the static CT of the table
        // (about 0.1155 near 5000 rpm) gives about 5250 rpm for a quarter of 1.2 kg.
        for rpm in &t.rpm {
            assert!((4500.0..6500.0).contains(rpm), "{preset:?}: {rpm} rpm");
        }
    }
}

#[test]
fn normal_and_dihedral_trim_equal_speeds_vtail_needs_faster_rear_motors() {
    let env = Environment::default();
    let n = trim(
        &Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        &env,
    )
    .unwrap()
    .rpm;
    assert!(n.iter().all(|r| (r - n[0]).abs() < 1e-6));
    let d = trim(
        &Preset::Dihedral.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        &env,
    )
    .unwrap()
    .rpm;
    assert!(d.iter().all(|r| (r - d[0]).abs() < 1e-6));
    // Tilted axes lose cos(tilt) of their thrust upward, so the dihedral spins faster.
    assert!(d[0] > n[0]);
    let v = trim(
        &Preset::VTail.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        &env,
    )
    .unwrap()
    .rpm;
    assert!((v[1] - v[3]).abs() < 1e-6 && (v[0] - v[2]).abs() < 1e-6);
    assert!(v[1] > v[0], "rear {} should exceed front {}", v[1], v[0]);
}

#[test]
fn no_trim_is_reported_when_the_axes_cannot_cancel_a_side_force() {
    // Every axis leans forward 20 deg: the net thrust always has a forward part.
    let mut v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    for m in &mut v.motors {
        m.tilt_y_rad = 20f64.to_radians();
    }
    match trim(&v, &Environment::default()) {
        Err(ModelError::NoTrim(msg)) => assert!(msg.contains("cannot cancel"), "{msg}"),
        other => panic!("expected NoTrim, got {other:?}"),
    }
}

#[test]
fn propellers_without_thrust_have_no_trim_and_say_so_at_once() {
    // CT = 0 gives no hover speed; the solver used to spin forever on the
    // infinite speeds (nalgebra's SVD of a matrix that is not finite).
    let v = Preset::Normal.vehicle(&flywheel_prop());
    match trim(&v, &Environment::default()) {
        Err(ModelError::NoTrim(msg)) => {
            assert!(msg.contains("motor 1's propeller makes no thrust"), "{msg}")
        }
        other => panic!("expected NoTrim, got {other:?}"),
    }
}

#[test]
fn single_motor_off_centre_has_no_trim() {
    let mut v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    v.motors.truncate(1);
    assert!(matches!(
        trim(&v, &Environment::default()),
        Err(ModelError::NoTrim(_))
    ));
}
