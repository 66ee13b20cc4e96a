//! The stabilising controller (physics::control): it levels every preset
//! from an upset, tracks attitude and yaw-rate setpoints, allocates exactly
//! what the effectiveness matrix says when nothing saturates, gives attitude
//! priority over yaw when the motors run out, and rejects bad gains by name.

use crate::common;

use tiltlab::physics::control::{Controller, Gains, Mode, Setpoint, Sticks};
use tiltlab::physics::dynamics::quat_from_euler;
use tiltlab::physics::effectiveness;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, Pulse};
use tiltlab::physics::{Environment, Inputs, Propeller, Simulator, State, StepRecord, Vehicle};

const DT: f64 = 0.001;

/// Flies `vehicle` under the controller for `duration_s`, the setpoint given per time.
fn fly(
    vehicle: &Vehicle,
    initial: State,
    gains: Gains,
    duration_s: f64,
    setpoint: impl Fn(f64) -> Setpoint,
) -> (Vec<StepRecord>, Controller) {
    let env = Environment::default();
    let mut c = Controller::new(vehicle, &env, gains).unwrap();
    c.reset(&initial);
    let mut sim = Simulator::new(vehicle.clone(), env, DT).unwrap();
    sim.reset(initial, &c.trim_rpm());
    let mut out = Vec::new();
    let n = (duration_s / DT).round() as u64;
    for k in 0..n {
        let t = k as f64 * DT;
        let rpm = c.update(sim.state(), &setpoint(t), DT).to_vec();
        let inputs = Inputs {
            rpm,
            ..Default::default()
        };
        sim.step(&inputs).unwrap();
        out.push(StepRecord {
            t_s: sim.t_s(),
            state: *sim.state(),
            motors: vec![],
        });
    }
    (out, c)
}

fn prop() -> Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

#[test]
fn every_preset_levels_itself_from_an_upset() {
    let initial = State {
        nav_from_body: quat_from_euler(0.3, -0.2, 0.5),
        rate_body_rad_s: glam::DVec3::new(1.0, -0.5, 0.8),
        ..Default::default()
    };
    for p in Preset::ALL {
        let v = p.vehicle(&prop());
        let (rec, _) = fly(&v, initial, Gains::default(), 4.0, |_| Setpoint::default());
        let last = rec.last().unwrap().state;
        let e = last.euler_rad();
        assert!(e.roll.abs() < 0.2f64.to_radians(), "{p:?} roll {e:?}");
        assert!(e.pitch.abs() < 0.2f64.to_radians(), "{p:?} pitch {e:?}");
        // The heading held is the one at the start (0.5 rad), not zero.
        assert!((e.yaw - 0.5).abs() < 0.5f64.to_radians(), "{p:?} yaw {e:?}");
        assert!(last.rate_body_rad_s.length() < 1e-2, "{p:?} {last:?}");
        // Height holds: the climb loop brings the vertical speed back to zero.
        assert!(last.velocity_nav_m_s.z.abs() < 0.02, "{p:?} {last:?}");
    }
}

#[test]
fn vtail_tracks_a_roll_setpoint_without_large_overshoot() {
    let v = Preset::VTail.vehicle(&prop());
    let target = 15f64.to_radians();
    // Held for 0.6 s: a held lean accelerates the vehicle sideways, and the
    // V-tail's rear rotors then see an axial airspeed that rolls it back
    // (the sideslip grows without bound, so no rate integrator holds a lean
    // exactly for ever; that is physics, not the controller).
    let (rec, _) = fly(&v, State::default(), Gains::default(), 2.0, |t| Setpoint {
        roll_rad: if t < 0.6 { target } else { 0.0 },
        ..Default::default()
    });
    let roll: Vec<f64> = rec.iter().map(|r| r.state.euler_rad().roll).collect();
    let peak = roll[..600].iter().copied().fold(f64::MIN, f64::max);
    // First-order attitude loop at 6 1/s over a faster rate loop: 95 % after
    // 0.5 s (1 - e^-3), and only a small overshoot.
    let at = roll[599];
    assert!((at - target).abs() < 0.05 * target, "roll at 0.6 s {at}");
    assert!(peak < 1.05 * target, "overshoot: peak {peak} for {target}");
    // Released, it comes back level.
    assert!(
        roll.last().unwrap().abs() < 0.3f64.to_radians(),
        "final {}",
        roll.last().unwrap()
    );
    // Pitch is not disturbed by the roll manoeuvre by more than a degree.
    let pitch_max = rec
        .iter()
        .map(|r| r.state.euler_rad().pitch.abs())
        .fold(0.0, f64::max);
    assert!(pitch_max < 1f64.to_radians(), "pitch coupling {pitch_max}");
}

#[test]
fn yaw_rate_setpoint_is_tracked_by_vtail_and_normal() {
    for p in [Preset::Normal, Preset::VTail] {
        let v = p.vehicle(&prop());
        let want = 60f64.to_radians();
        let (rec, _) = fly(&v, State::default(), Gains::default(), 4.0, |_| Setpoint {
            yaw_rate_rad_s: want,
            ..Default::default()
        });
        let last = rec.last().unwrap().state;
        // The yaw rate in navigation axes is r / cos(pitch) cos(roll) ~ r when level.
        let r = last.rate_body_rad_s.z;
        assert!(
            (r - want).abs() < 0.02 * want,
            "{p:?} yaw rate {r} for {want}"
        );
        let e = last.euler_rad();
        assert!(
            e.roll.abs() < 1f64.to_radians() && e.pitch.abs() < 1f64.to_radians(),
            "{p:?} {e:?}"
        );
    }
}

#[test]
fn allocation_gives_exactly_the_requested_moment_when_unsaturated() {
    // The thrust change the controller commands, mapped back through the
    // effectiveness matrix at trim, is the moment it asked for (first order).
    let env = Environment::default();
    for p in Preset::ALL {
        let v = p.vehicle(&prop());
        let mut c = Controller::new(&v, &env, Gains::default()).unwrap();
        let trim_rpm = c.trim_rpm();
        let s = State {
            rate_body_rad_s: glam::DVec3::new(0.02, -0.01, 0.015),
            ..Default::default()
        };
        c.reset(&s);
        let rpm = c.update(&s, &Setpoint::default(), DT).to_vec();
        let st = *c.status();
        assert_eq!(st.roll_pitch_share, 1.0);
        assert_eq!(st.yaw_share, 1.0);
        let a = effectiveness::matrix(&v, &trim_rpm);
        let rho = env.air_density_kg_m3;
        let df: Vec<f64> = v
            .motors
            .iter()
            .zip(rpm.iter().zip(&trim_rpm))
            .map(|(m, (r, r0))| {
                m.propeller.static_thrust_n(rho, *r) - m.propeller.static_thrust_n(rho, *r0)
            })
            .collect();
        let moment: Vec<f64> = (3..6)
            .map(|row| (0..v.motors.len()).map(|i| a[(row, i)] * df[i]).sum())
            .collect();
        let want = st.moment_body_n_m.to_array();
        for k in 0..3 {
            assert!(
                (moment[k] - want[k]).abs() < 1e-3 * want[k].abs().max(1e-4),
                "{p:?} axis {k}: {moment:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn attitude_wins_over_yaw_when_the_motors_saturate() {
    // A yaw-rate step with a yaw gain far beyond what the motors can give
    // while a roll angle is asked: the yaw part is cut back for as long as
    // it does not fit, and roll settles as fast as without any yaw request.
    let v = Preset::VTail.vehicle(&prop());
    let gains = Gains {
        rate_p_per_s: [25.0, 25.0, 5000.0],
        max_rate_deg_s: [220.0, 220.0, 90.0],
        ..Gains::default()
    };
    let target = 10f64.to_radians();
    let env = Environment::default();
    let mut c = Controller::new(&v, &env, gains).unwrap();
    let mut sim = Simulator::new(v.clone(), env, DT).unwrap();
    sim.reset(State::default(), &c.trim_rpm());
    let sp = Setpoint {
        roll_rad: target,
        yaw_rate_rad_s: 90f64.to_radians(),
        ..Default::default()
    };
    let mut min_yaw_share: f64 = 1.0;
    let mut roll_at_600ms = 0.0;
    for k in 0..3000 {
        let rpm = c.update(sim.state(), &sp, DT).to_vec();
        min_yaw_share = min_yaw_share.min(c.status().yaw_share);
        assert_eq!(c.status().roll_pitch_share, 1.0, "step {k}");
        sim.step(&Inputs {
            rpm,
            ..Default::default()
        })
        .unwrap();
        if k == 599 {
            roll_at_600ms = sim.state().euler_rad().roll;
        }
    }
    assert!(
        min_yaw_share < 0.2,
        "the yaw request never saturated: {min_yaw_share}"
    );
    // Close to the test without yaw (5 %): within 15 % after 0.6 s while the
    // body spins up to 90 deg/s (holding a roll angle while yawing needs
    // body rates p, q that turn with the heading), and within 1 deg at 3 s.
    assert!(
        (roll_at_600ms - target).abs() < 0.15 * target,
        "{roll_at_600ms}"
    );
    let s = sim.state();
    assert!(
        (s.euler_rad().roll - target).abs() < 1f64.to_radians(),
        "{s:?}"
    );
    assert!(
        (s.rate_body_rad_s.z - 90f64.to_radians()).abs() < 0.05,
        "{s:?}"
    );
}

#[test]
fn rate_mode_holds_the_attitude_when_the_sticks_are_released() {
    // The normal quad: a dihedral or V-tail frame sliding sideways gets a
    // restoring roll moment from its tilted rotors, which is physics a rate
    // loop is not meant to hide.
    let v = Preset::Normal.vehicle(&prop());
    let gains = Gains {
        mode: Mode::Rate,
        ..Gains::default()
    };
    let g2 = gains.clone();
    // Roll right at half stick for 0.2 s, then let go.
    let (rec, _) = fly(&v, State::default(), gains, 2.0, move |t| {
        let sticks = Sticks {
            roll: if t < 0.2 { 0.5 } else { 0.0 },
            ..Default::default()
        };
        sticks.setpoint(&g2)
    });
    let at_release = rec[400].state.euler_rad().roll;
    let last = rec.last().unwrap().state.euler_rad().roll;
    // 110 deg/s for 0.2 s is about 22 deg; it stays near where it was left.
    assert!(at_release > 15f64.to_radians(), "{at_release}");
    assert!(
        (last - at_release).abs() < 1f64.to_radians(),
        "{at_release} -> {last}"
    );
}

#[test]
fn bad_gains_are_refused_by_name() {
    let v = Preset::Normal.vehicle(&prop());
    let env = Environment::default();
    let cases: [(Gains, &str); 4] = [
        (
            Gains {
                rate_p_per_s: [f64::NAN, 1.0, 1.0],
                ..Gains::default()
            },
            "controller.rate_p_per_s[0]",
        ),
        (
            Gains {
                attitude_p_per_s: [1.0, -1.0, 1.0],
                ..Gains::default()
            },
            "controller.attitude_p_per_s[1]",
        ),
        (
            Gains {
                max_tilt_deg: 90.0,
                ..Gains::default()
            },
            "controller.max_tilt_deg",
        ),
        (
            Gains {
                max_rpm: 1000.0,
                ..Gains::default()
            },
            "controller.max_rpm",
        ),
    ];
    for (g, field) in cases {
        let e = Controller::new(&v, &env, g).unwrap_err().to_string();
        assert!(e.starts_with(field), "{e} should name {field}");
    }
}

#[test]
fn a_geometry_without_yaw_authority_is_refused() {
    // All four spins the same and no tilt: drag torques cannot be differenced
    // into a yaw moment, so the effectiveness rank is 3.
    let mut v = Preset::Normal.vehicle(&prop());
    for m in &mut v.motors {
        m.spin = tiltlab::physics::Spin::Cw;
    }
    let e = Controller::new(&v, &Environment::default(), Gains::default());
    // Such a vehicle has no trim either (its drag torques add up); whichever
    // is found first, the message names the controller.
    let msg = e.unwrap_err().to_string();
    assert!(msg.starts_with("controller:"), "{msg}");
}

#[test]
fn scenario_with_controller_holds_the_vtail_level_where_open_loop_diverges() {
    let v = Preset::VTail.vehicle(&prop());
    let mut sc = common::scenario(v, Environment::default(), 30.0, DT, BaseRpm::Trim);
    sc.initial.rate_body_rad_s = glam::DVec3::new(0.05, 0.0, 0.0);
    // Open loop the small roll rate grows into a tumble or a large lean.
    let (open, _) = sc.run_collect(100).unwrap();
    let open_lean = open
        .iter()
        .map(|r| r.state.euler_rad().roll.abs())
        .fold(0.0, f64::max);
    assert!(open_lean > 0.5, "open loop lean {open_lean}");
    sc.controller = Some(Gains::default());
    sc.run.setpoints.push(Pulse {
        start_s: 10.0,
        duration_s: 2.0,
        value: Setpoint {
            climb_m_s: 1.0,
            ..Default::default()
        },
    });
    let (rec, outcome) = sc.run_collect(100).unwrap();
    assert!(outcome.stopped.is_none());
    let lean = rec
        .iter()
        .map(|r| {
            r.state
                .euler_rad()
                .roll
                .abs()
                .max(r.state.euler_rad().pitch.abs())
        })
        .fold(0.0, f64::max);
    assert!(lean < 0.5f64.to_radians(), "closed loop lean {lean}");
    // The 2 s climb at 1 m/s lifts it about 2 m (NED: z falls).
    let z_end = rec.last().unwrap().state.position_nav_m.z;
    assert!((z_end + 2.0).abs() < 0.15, "height change {z_end}");
}

#[test]
fn at_full_throttle_the_collective_gives_way_to_roll() {
    // A 10 m/s climb request with motors limited to 7000 rpm saturates the
    // collective; the roll-and-pitch request is still given in full at every
    // step (the collective moves down just enough to leave room), and the
    // roll setpoint is reached while it climbs. (Without that, the motor at
    // its limit would leave no room and roll would get nothing.)
    let v = Preset::VTail.vehicle(&prop());
    let gains = Gains {
        max_climb_m_s: 10.0,
        max_rpm: 7000.0,
        ..Gains::default()
    };
    let env = Environment::default();
    let mut c = Controller::new(&v, &env, gains).unwrap();
    let mut sim = Simulator::new(v.clone(), env, DT).unwrap();
    sim.reset(State::default(), &c.trim_rpm());
    let target = 10f64.to_radians();
    let sp = Setpoint {
        roll_rad: target,
        climb_m_s: 10.0,
        ..Default::default()
    };
    let mut peak_roll: f64 = 0.0;
    let mut saturated_collective = false;
    for k in 0..600 {
        let rpm = c.update(sim.state(), &sp, DT).to_vec();
        assert_eq!(
            c.status().roll_pitch_share,
            1.0,
            "step {k}: {:?}",
            c.status()
        );
        saturated_collective |= rpm.iter().any(|r| (r - 7000.0).abs() < 1e-6);
        sim.step(&Inputs {
            rpm,
            ..Default::default()
        })
        .unwrap();
        peak_roll = peak_roll.max(sim.state().euler_rad().roll);
    }
    assert!(
        saturated_collective,
        "the climb never reached the rpm limit"
    );
    assert!(peak_roll > 0.85 * target, "peak roll {peak_roll}");
    assert!(-sim.state().velocity_nav_m_s.z > 1.0, "it climbs");
}
