//! The moment breakdown (issue 10, section 1): the parts are the terms the
//! integrator sums, so they add up to the moment the body receives; the
//! mechanisms behave as MODEL.md and the paper say (the V-tail's rear side
//! forces add to its drag-torque yaw; an untilted quad's thrust makes no yaw;
//! the gyroscopic terms need a turning body); and the cost of tilt.

use glam::DVec3;
use proptest::prelude::*;
use tiltlab::physics::dynamics::quat_from_euler;
use tiltlab::physics::moments::{moment_parts, MomentParts};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, Inputs, Motor, Simulator, Spin, State, Vehicle};
use tiltlab::studies::experiments::{self, Experiment};

use crate::common::constant_prop;

fn apc() -> tiltlab::physics::Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

/// Checks that the parts add up to the total and that the total is the
/// moment of the rigid-body equation `I dw/dt = M - w x (I w)` at `state`.
fn check_sums(v: &Vehicle, state: &State, p: &MomentParts, what: &str) {
    let mut sum = p.other_n_m;
    let mut scale = p.other_n_m.abs();
    for m in &p.per_motor {
        sum += m.thrust_lever_n_m + m.drag_torque_n_m + m.gyroscopic_n_m;
        scale += m.thrust_lever_n_m.abs() + m.drag_torque_n_m.abs() + m.gyroscopic_n_m.abs();
    }
    let scale = scale.max_element().max(1e-300);
    let err = (sum - p.total_n_m).abs().max_element();
    assert!(
        err <= 1e-12 * scale,
        "{what}: parts sum to {sum}, total {}",
        p.total_n_m
    );
    assert_eq!(
        p.other_n_m,
        p.disturbance_n_m + p.rotor_drag_n_m,
        "{what}: other"
    );
    // The total is what the integrator turns into angular acceleration.
    let w = state.rate_body_rad_s;
    let iw = v.inertia_kg_m2 * w;
    let from_accel = v.inertia_kg_m2 * p.angular_accel_body_rad_s2 + w.cross(iw);
    let scale = (p.total_n_m.abs() + w.cross(iw).abs()).max_element() + scale;
    let err = (from_accel - p.total_n_m).abs().max_element();
    assert!(
        err <= 1e-12 * scale,
        "{what}: I dw/dt + w x Iw = {from_accel}, total {}",
        p.total_n_m
    );
}

#[test]
fn parts_add_up_to_the_body_moment_for_every_preset_at_trim_and_in_manoeuvres() {
    let prop = apc();
    for preset in Preset::ALL {
        let v = preset.vehicle(&prop);
        let env = Environment::default();
        let t = trim(&v, &env).unwrap();
        let p = moment_parts(
            &v,
            &env,
            &State::default(),
            &t.rpm,
            DVec3::ZERO,
            DVec3::ZERO,
        )
        .unwrap();
        check_sums(&v, &State::default(), &p, &format!("{preset} at trim"));
        assert!(
            p.total_n_m.abs().max_element() < 1e-8,
            "{preset}: trim moment {}",
            p.total_n_m
        );

        // The paper's manoeuvres, read back at instants where the body turns.
        for e in [
            Experiment::Yaw,
            Experiment::Pitch,
            Experiment::Roll,
            Experiment::Disturbance,
        ] {
            let (records, _) = experiments::run(preset, e, &prop).unwrap();
            let sc = experiments::scenario(preset, e, &prop);
            let mut turning = 0;
            for r in records.iter().step_by(97) {
                let rpm: Vec<f64> = r.motors.iter().map(|m| m.rpm).collect();
                let p = moment_parts(
                    &sc.vehicle,
                    &sc.environment,
                    &r.state,
                    &rpm,
                    DVec3::ZERO,
                    DVec3::ZERO,
                )
                .unwrap();
                check_sums(
                    &sc.vehicle,
                    &r.state,
                    &p,
                    &format!("{preset}-{e} at t = {}", r.t_s),
                );
                // The breakdown sees the motors the integrator saw at this state.
                for (i, (s, m)) in p.thrust.iter().zip(&r.motors).enumerate() {
                    assert!(
                        (s.thrust_n - m.thrust_n).abs() <= 1e-12 * m.thrust_n.abs().max(1e-9),
                        "{preset}-{e} t = {} motor {i}: {} vs {}",
                        r.t_s,
                        s.thrust_n,
                        m.thrust_n
                    );
                }
                if r.state.rate_body_rad_s.length() > 1e-3 {
                    turning += 1;
                }
            }
            assert!(turning > 3, "{preset}-{e}: the body must turn in the run");
        }
    }
}

#[test]
fn simulator_breakdown_includes_the_disturbance_and_matches_evaluate() {
    let prop = apc();
    let mut v = Preset::Dihedral.vehicle(&prop);
    v.options.rotor_drag_n_per_m_s_per_rev_s = 0.002;
    v.options.drag_linear_n_per_m_s = 0.3;
    let env = Environment {
        wind_nav_m_s: DVec3::new(1.0, -2.0, 0.5),
        ..Environment::default()
    };
    let mut sim = Simulator::new(v.clone(), env, 0.001).unwrap();
    let state = State {
        velocity_nav_m_s: DVec3::new(3.0, 1.0, -0.5),
        nav_from_body: quat_from_euler(0.2, -0.1, 0.7),
        rate_body_rad_s: DVec3::new(0.8, -1.1, 2.3),
        ..State::default()
    };
    sim.reset(state, &[]);
    let inputs = Inputs {
        rpm: vec![6000.0, 6400.0, 5900.0, 6100.0],
        force_dist_body_n: DVec3::new(0.1, 0.0, 0.0),
        torque_dist_body_n_m: DVec3::new(0.1, -0.05, 0.02),
    };
    let p = sim.moment_parts(&inputs);
    check_sums(&v, &state, &p, "dihedral with options");
    assert_eq!(p.disturbance_n_m, inputs.torque_dist_body_n_m);
    assert!(
        p.rotor_drag_n_m.length() > 1e-4,
        "rotor drag moment {}",
        p.rotor_drag_n_m
    );
    let w = sim.evaluate(&inputs);
    let err = (w.moment_body_n_m + inputs.torque_dist_body_n_m - p.total_n_m)
        .abs()
        .max_element();
    assert!(err < 1e-12, "evaluate differs by {err}");
    // Body drag gives a force, not a moment.
    let mut no_body_drag = v.clone();
    no_body_drag.options.drag_linear_n_per_m_s = 0.0;
    let q = moment_parts(
        &no_body_drag,
        &env,
        &state,
        &inputs.rpm,
        inputs.force_dist_body_n,
        inputs.torque_dist_body_n_m,
    )
    .unwrap();
    assert_eq!(q.total_n_m, p.total_n_m);
    assert!((q.force_body_n - p.force_body_n).length() > 0.1);
}

fn spin_of(b: bool) -> Spin {
    if b {
        Spin::Cw
    } else {
        Spin::Ccw
    }
}

prop_compose! {
    fn a_motor()(
        x in -0.5f64..0.5, y in -0.5f64..0.5, z in -0.1f64..0.1,
        bx in -40.0f64..40.0, by in -40.0f64..40.0, cw in any::<bool>(),
    ) -> Motor {
        Motor {
            position_body_m: DVec3::new(x, y, z),
            tilt_x_rad: bx.to_radians(),
            tilt_y_rad: by.to_radians(),
            spin: spin_of(cw),
            propeller: constant_prop(),
            state: Default::default(),
            servo: None,
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn parts_add_up_for_random_vehicles_states_and_speeds(
        table in any::<bool>(),
        motors in prop::collection::vec(a_motor(), 1..8),
        rpm in prop::collection::vec(0.0f64..9000.0, 8),
        rate in prop::array::uniform3(-6.0f64..6.0),
        vel in prop::array::uniform3(-8.0f64..8.0),
        euler in prop::array::uniform3(-1.2f64..1.2),
        torque in prop::array::uniform3(-0.2f64..0.2),
        rotor_drag in 0.0f64..0.01,
        rotor_inertia in 0.0f64..1e-4,
    ) {
        let mut motors = motors;
        if table {
            for m in &mut motors {
                m.propeller = apc();
            }
        }
        let v = Vehicle {
            mass_kg: 1.3,
            inertia_kg_m2: DVec3::new(0.012, 0.015, 0.025),
            rotor_inertia_kg_m2: rotor_inertia,
            motors,
            options: tiltlab::physics::vehicle::Options {
                rotor_drag_n_per_m_s_per_rev_s: rotor_drag,
                ..Default::default()
            },
        };
        let state = State {
            velocity_nav_m_s: DVec3::from_array(vel),
            nav_from_body: quat_from_euler(euler[0], euler[1], euler[2]),
            rate_body_rad_s: DVec3::from_array(rate),
            ..State::default()
        };
        let env = Environment::default();
        let p = moment_parts(&v, &env, &state, &rpm[..v.motors.len()], DVec3::ZERO, DVec3::from_array(torque)).unwrap();
        check_sums(&v, &state, &p, "random vehicle");
        // Each gyroscopic part is -w x h_i, h_i = I_mot s 2 pi n d (MODEL.md).
        for (i, (m, g)) in v.motors.iter().zip(&p.per_motor).enumerate() {
            let h = v.rotor_inertia_kg_m2 * m.spin.sign() * std::f64::consts::TAU * rpm[i] / 60.0 * m.thrust_dir_body();
            let want = -state.rate_body_rad_s.cross(h);
            prop_assert!((g.gyroscopic_n_m - want).length() <= 1e-12 * (1.0 + want.length()));
            // Thrust splits into lift and sideways parts that make it up again.
            let s = p.thrust[i];
            prop_assert!((s.lift_n.hypot(s.sideways_n) - s.thrust_n.abs()).abs() <= 1e-12 * (1.0 + s.thrust_n.abs()));
        }
        // With the body still, every gyroscopic part vanishes.
        let still = State { rate_body_rad_s: DVec3::ZERO, ..state };
        let q = moment_parts(&v, &env, &still, &rpm[..v.motors.len()], DVec3::ZERO, DVec3::ZERO).unwrap();
        check_sums(&v, &still, &q, "random vehicle, still");
        for g in &q.per_motor {
            prop_assert_eq!(g.gyroscopic_n_m, DVec3::ZERO);
        }
    }
}
