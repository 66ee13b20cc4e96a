//! The frames beyond the paper: each trims, symmetric frames trim to equal
//! speeds, the tilted hexa is fully actuated, the tricopter hovers still at
//! its solved tail angle and bank, and the CG-aft quad loads its rear motors.

use tiltlab::formats::propeller_csv::apc_9x45mr;
use tiltlab::physics::acai::acai_of;
use tiltlab::physics::effectiveness;
use tiltlab::physics::frames::{tilt_about_arm_deg, Frame, VehiclePreset};
use tiltlab::physics::run::BaseRpm;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, Spin};

use crate::common;

#[test]
fn every_frame_trims_with_the_weight_carried_and_no_moment() {
    let env = Environment::default();
    for f in Frame::ALL {
        let v = f.vehicle(&apc_9x45mr());
        let t = trim(&v, &env).unwrap_or_else(|e| panic!("{f}: {e}"));
        let weight = v.mass_kg * env.gravity_m_s2;
        assert!(t.force_residual_n < 1e-6 * weight, "{f}: {t:?}");
        assert!(t.moment_residual_n_m < 1e-6 * weight, "{f}: {t:?}");
        assert!(
            t.rpm.iter().all(|r| *r > 3000.0 && *r < 8000.0),
            "{f}: {t:?}"
        );
        // Every motor count carries the paper's load per motor.
        assert!(
            (v.mass_kg - 0.3 * v.motors.len() as f64).abs() < 1e-12,
            "{f}"
        );
    }
}

#[test]
fn symmetric_frames_trim_to_equal_speeds() {
    for f in [
        Frame::QuadPlus,
        Frame::HexaX,
        Frame::HexaXPpnnpn,
        Frame::OctoX,
        Frame::Y6,
        Frame::HexaTilted,
    ] {
        let t = trim(&f.vehicle(&apc_9x45mr()), &Environment::default()).unwrap();
        let first = t.rpm[0];
        for r in &t.rpm {
            assert!((r - first).abs() < 1e-6 * first, "{f}: {:?}", t.rpm);
        }
    }
}

#[test]
fn the_cg_aft_quad_loads_its_rear_motors_by_the_lever_rule() {
    let v = Frame::QuadCgAft.vehicle(&apc_9x45mr());
    let t = trim(&v, &Environment::default()).unwrap();
    // Front motors sit at x = 0.23 m, rear at x = -0.17 m from the CG:
    // moments about y balance when F_front 0.23 = F_rear 0.17.
    let (front, rear) = (t.thrust_n[0] + t.thrust_n[2], t.thrust_n[1] + t.thrust_n[3]);
    assert!((front * 0.23 - rear * 0.17).abs() < 1e-9, "{front} {rear}");
    assert!(t.rpm[1] > t.rpm[0]);
}

#[test]
fn tilting_about_the_arm_leans_the_thrust_across_the_arm() {
    for a in [0.0, 30.0, 90.0, 150.0, 270.0] {
        let [bx, by] = tilt_about_arm_deg(a, 30.0);
        let d = tiltlab::physics::vehicle::thrust_dir_body(bx.to_radians(), by.to_radians());
        let arm = glam::DVec3::new(a.to_radians().cos(), a.to_radians().sin(), 0.0);
        assert!(d.dot(arm).abs() < 1e-12, "azimuth {a}: {d:?}");
        assert!(
            (d.z + 30f64.to_radians().cos()).abs() < 1e-12,
            "azimuth {a}: {d:?}"
        );
    }
}

#[test]
fn the_tilted_hexa_is_fully_actuated_and_the_flat_one_is_not() {
    let env = Environment::default();
    for (f, rank) in [(Frame::HexaTilted, 6), (Frame::HexaX, 4)] {
        let v = f.vehicle(&apc_9x45mr());
        let t = trim(&v, &env).unwrap();
        let a = effectiveness::matrix(&v, &t.rpm);
        assert_eq!(a.rank(1e-9), rank, "{f}");
    }
}

#[test]
fn hexa_acai_drops_to_zero_with_a_motor_out_for_pnpnpn_but_not_always_for_ppnnpn() {
    // Du et al. 2015: PNPNPN loses controllability with any one motor out;
    // PPNNPN keeps it for some.
    let env = Environment::default();
    let out = |f: Frame, k: usize| {
        let v = f.vehicle(&apc_9x45mr());
        let mut working = vec![true; 6];
        working[k] = false;
        acai_of(&v, &env, 10_000.0, &working).unwrap().acai
    };
    for k in 0..6 {
        assert!(out(Frame::HexaX, k) <= 1e-9, "PNPNPN, M{} out", k + 1);
    }
    assert!(
        (0..6).any(|k| out(Frame::HexaXPpnnpn, k) > 1e-3),
        "PPNNPN keeps some authority with one motor out"
    );
}

#[test]
fn the_tricopter_hovers_five_seconds_still_at_its_solved_tail_angle_and_bank() {
    let v = Frame::Tricopter.vehicle(&apc_9x45mr());
    assert_eq!(v.motors[1].servo, Some(tiltlab::physics::Servo::BetaX));
    let env = Environment::default();
    let t = trim(&v, &env).unwrap();
    assert!(t.solved_servos);
    let tail_deg = t.tilt_deg[1][0];
    assert!(tail_deg.abs() > 0.5 && tail_deg.abs() < 10.0, "{tail_deg}");
    assert!(
        t.roll_rad.abs() > 1e-3,
        "it banks against the tail's side force"
    );
    // Flown from the scenario's trim: the run starts at the solved angle and bank.
    let sc = common::scenario(v, env, 5.0, 0.001, BaseRpm::Trim);
    let records = common::run(&sc);
    for r in &records {
        assert!(
            r.state.rate_body_rad_s.length() < 1e-6,
            "t = {}: rate {:?}",
            r.t_s,
            r.state.rate_body_rad_s
        );
        assert!(
            r.state.velocity_nav_m_s.length() < 1e-5,
            "t = {}: speed {:?}",
            r.t_s,
            r.state.velocity_nav_m_s
        );
    }
}

#[test]
fn the_tricopter_without_its_servo_has_no_trim_and_says_why() {
    let mut v = Frame::Tricopter.vehicle(&apc_9x45mr());
    v.motors[1].servo = None;
    let e = trim(&v, &Environment::default()).unwrap_err().to_string();
    assert!(e.contains("cannot cancel"), "{e}");
}

#[test]
fn preset_keys_parse_back_and_unknown_ones_list_the_choices() {
    for p in VehiclePreset::all() {
        assert_eq!(p.key().parse::<VehiclePreset>().unwrap(), p);
    }
    let e = "hexa-y".parse::<VehiclePreset>().unwrap_err();
    assert!(e.contains("hexa-x-ppnnpn") && e.contains("vtail"), "{e}");
}

#[test]
fn y6_pairs_spin_opposite_on_each_arm() {
    let v = Frame::Y6.vehicle(&apc_9x45mr());
    for pair in v.motors.chunks(2) {
        let (up, down) = (&pair[0], &pair[1]);
        assert!((up.position_body_m.truncate() - down.position_body_m.truncate()).length() < 1e-12);
        assert!(up.position_body_m.z < down.position_body_m.z, "upper is -z");
        assert_ne!(up.spin, down.spin);
        assert_eq!(up.spin, Spin::Ccw);
    }
}
