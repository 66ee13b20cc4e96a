//! The batched simulator: every lane gives its own one-vehicle simulator's
//! bits (states, motor speeds and outputs, the step and message of a
//! divergence), whatever the lanes hold and however many there are.

use glam::DVec3;
use tiltlab::formats::propeller_csv::apc_9x45mr;
use tiltlab::physics::batch::Instructions;
use tiltlab::physics::frames::Frame;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{BatchSimulator, Environment, Inputs, Simulator, State, Vehicle};

use crate::common::constant_prop;

/// A mix of vehicles: every preset, tilted variants (enough four-motor
/// vehicles in a row to fill a group of sixteen lanes), a constant propeller,
/// rotor drag (never on the fused map), body drag with motor lag and wind,
/// a hexacopter (another motor count, so another group), an octocopter and
/// a tricopter, and a lane that diverges.
fn fleet() -> Vec<(Vehicle, Environment, State)> {
    let apc = apc_9x45mr();
    let calm = Environment::default();
    let mut out: Vec<(Vehicle, Environment, State)> = Preset::ALL
        .iter()
        .map(|p| (p.vehicle(&apc), calm, State::default()))
        .collect();
    for k in 0..14 {
        let mut tilted = Preset::VTail.vehicle(&apc);
        let tilt = 0.5 - 0.07 * k as f64;
        tilted.motors[1].tilt_x_rad = tilt;
        tilted.motors[3].tilt_x_rad = -tilt;
        out.push((tilted, calm, State::default()));
    }
    out.push((
        Preset::Normal.vehicle(&constant_prop()),
        calm,
        State::default(),
    ));
    let mut rotor_drag = Preset::Normal.vehicle(&apc);
    rotor_drag.options.rotor_drag_n_per_m_s_per_rev_s = 2e-3;
    out.push((rotor_drag, calm, State::default()));
    let mut dragged = Preset::Normal.vehicle(&apc);
    dragged.options.drag_linear_n_per_m_s = 0.05;
    dragged.options.drag_quadratic_n_per_m2_s2 = 0.01;
    dragged.options.motor_time_constant_s = 0.03;
    let windy = Environment {
        wind_nav_m_s: DVec3::new(4.0, -2.0, 0.5),
        ..calm
    };
    out.push((dragged, windy, State::default()));
    let mut hexa = Preset::Normal.vehicle(&apc);
    let (m0, m1) = (hexa.motors[0].clone(), hexa.motors[1].clone());
    hexa.motors.push(m0);
    hexa.motors.push(m1);
    hexa.motors[4].position_body_m = DVec3::new(0.0, 0.3, 0.0);
    hexa.motors[5].position_body_m = DVec3::new(0.0, -0.3, 0.0);
    hexa.mass_kg *= 1.5;
    out.push((hexa.clone(), calm, State::default()));
    out.push((hexa, windy, State::default()));
    // Eight motors and three (the batch unrolls its motor loop for 4, 6 and
    // 8 motors and loops for any other count).
    for frame in [Frame::OctoX, Frame::Tricopter] {
        out.push((frame.vehicle(&apc), windy, State::default()));
    }
    // Falling at nearly the speed limit: it diverges within a few dozen steps.
    let falling = State {
        velocity_nav_m_s: DVec3::new(0.0, 0.0, 999.9),
        ..State::default()
    };
    out.push((Preset::Normal.vehicle(&apc), calm, falling));
    out
}

/// Lane `i`'s inputs at step `k`: its trim speeds (or a fixed hover-ish
/// speed) moved every 40 steps and a slowly turning disturbance torque, so
/// that speeds, held table pieces and fused maps change along the run.
fn inputs(base: &[f64], i: usize, k: u64) -> Inputs {
    let phase = (k / 40) as f64 + i as f64;
    Inputs {
        rpm: base
            .iter()
            .enumerate()
            .map(|(m, r)| r + 400.0 * (phase * 0.7 + m as f64).sin())
            .collect(),
        force_dist_body_n: DVec3::new(0.2 * (phase * 0.3).cos(), 0.0, 0.0),
        torque_dist_body_n_m: DVec3::new(0.0, 0.01 * (k as f64 * 1e-3).sin(), 0.005),
    }
}

/// Every way this CPU can step a batch's groups (sixteen lanes with
/// AVX-512, four in an AVX2 register, four in arrays on any CPU): the batch
/// as this CPU runs it and as other CPUs do.
fn paths() -> Vec<Instructions> {
    let p: Vec<Instructions> = Instructions::ALL
        .into_iter()
        .filter(|i| i.available())
        .collect();
    eprintln!("batch paths on this CPU: {p:?}");
    p
}

/// A batch of `sims` stepped by `path`.
fn batch_of(sims: Vec<Simulator>, path: Instructions) -> BatchSimulator {
    let b = BatchSimulator::with_instructions(sims, path).unwrap_or_else(|_| panic!("{path:?}"));
    assert_eq!(b.instructions(), path);
    assert_eq!(b.group_lanes(), path.lanes());
    b
}

#[test]
fn every_lane_gives_its_own_simulators_bits() {
    let paths = paths();
    let best = BatchSimulator::new(Vec::new());
    assert_eq!(best.instructions(), paths[0], "the fastest this CPU has");
    assert_eq!(best.group_lanes(), tiltlab::physics::batch::lanes());
    assert!(paths.contains(&Instructions::Portable), "on any CPU");
    for path in paths {
        lanes_give_their_simulators_bits(path);
    }
}

fn lanes_give_their_simulators_bits(path: Instructions) {
    let fleet = fleet();
    let mut base = Vec::new();
    let mut sims = Vec::new();
    for (v, env, s0) in &fleet {
        let rpm = trim(v, env).map_or_else(|_| vec![6000.0; v.motors.len()], |t| t.rpm);
        let mut sim = Simulator::new(v.clone(), *env, 0.001).unwrap();
        sim.reset(*s0, &rpm);
        base.push(rpm);
        sims.push(sim);
    }
    let mut alone = sims.clone();
    let mut batch = batch_of(sims, path);
    let mut alone_err = vec![None; alone.len()];
    let mut stopped_at = vec![None; alone.len()];
    let steps = 1500;
    for k in 0..steps {
        let ins: Vec<Inputs> = (0..alone.len()).map(|i| inputs(&base[i], i, k)).collect();
        // Outputs (found when asked) compared on every third step, lane 1's on every fifth.
        let want: Vec<bool> = (0..alone.len())
            .map(|i| k % if i == 1 { 5 } else { 3 } == 0)
            .collect();
        for i in batch.step(&ins) {
            stopped_at[i] = Some(k);
        }
        for (i, sim) in alone.iter_mut().enumerate() {
            if alone_err[i].is_some() {
                continue;
            }
            if let Err(e) = sim.step(&ins[i]) {
                alone_err[i] = Some((k, e));
            }
            let b = batch.sim(i);
            assert_eq!(bits(b.state()), bits(sim.state()), "lane {i}, step {k}");
            assert_eq!(b.motor_rpm(), sim.motor_rpm(), "lane {i}, step {k}");
            assert_eq!(b.step_index(), sim.step_index());
            if want[i] {
                assert_eq!(b.motor_outputs(), sim.motor_outputs(), "lane {i}, step {k}");
            }
        }
    }
    for i in 0..alone.len() {
        let want = alone_err[i].as_ref();
        assert_eq!(stopped_at[i], want.map(|(k, _)| *k), "lane {i}");
        assert_eq!(batch.stopped(i), want.map(|(_, e)| e), "lane {i}");
    }
    let last = alone.len() - 1;
    assert!(
        batch.stopped(last).is_some(),
        "the falling lane must diverge"
    );
    assert!(
        (0..last).all(|i| batch.stopped(i).is_none()),
        "only the falling lane diverges: {:?}",
        (0..last).map(|i| batch.stopped(i)).collect::<Vec<_>>()
    );
}

#[test]
fn a_lane_changed_mid_run_is_followed() {
    for path in paths() {
        changed_lane_is_followed(path);
    }
}

fn changed_lane_is_followed(path: Instructions) {
    // Lane 0's vehicle changes (a motor fails) and lane 1 is reset half-way:
    // the batch's copies follow, and both still equal their simulators.
    let apc = apc_9x45mr();
    let env = Environment::default();
    let v = Preset::Normal.vehicle(&apc);
    let rpm = trim(&v, &env).unwrap().rpm;
    let make = || {
        let mut s = Simulator::new(v.clone(), env, 0.001).unwrap();
        s.reset(State::default(), &rpm);
        s
    };
    let mut alone = vec![make(), make(), make()];
    let mut batch = batch_of(alone.clone(), path);
    let ins = Inputs {
        rpm: rpm.clone(),
        ..Default::default()
    };
    let ins = vec![ins; 3];
    for k in 0..600 {
        if k == 300 {
            let mut failed = v.clone();
            failed.motors[2].state = tiltlab::physics::MotorState::Failed;
            alone[0].set_vehicle(failed.clone()).unwrap();
            batch.sim_mut(0).set_vehicle(failed).unwrap();
            let upset = State {
                rate_body_rad_s: DVec3::new(0.3, -0.2, 0.1),
                ..State::default()
            };
            alone[1].reset(upset, &rpm);
            batch.sim_mut(1).reset(upset, &rpm);
        }
        assert!(batch.step(&ins).is_empty());
        for (i, sim) in alone.iter_mut().enumerate() {
            sim.step(&ins[i]).unwrap();
            assert_eq!(
                bits(batch.sim(i).state()),
                bits(sim.state()),
                "lane {i}, step {k}"
            );
        }
    }
    // The failed motor made a difference (the test would pass vacuously otherwise).
    assert!(alone[0].state().rate_body_rad_s.length() > 1e-3);
}

fn bits(s: &State) -> [u64; 13] {
    let v = [
        s.position_nav_m.to_array(),
        s.velocity_nav_m_s.to_array(),
        s.rate_body_rad_s.to_array(),
    ];
    let q = s.nav_from_body;
    let mut out = [0; 13];
    for (o, x) in out
        .iter_mut()
        .zip(v.iter().flatten().chain(&[q.x, q.y, q.z, q.w]))
    {
        *o = x.to_bits();
    }
    out
}

/// Runs of every kind: the paper's manoeuvres on every preset, the shipped
/// lessons (controller, sequences), a hexa under the controller losing a
/// motor, another dt, a run that diverges and one that cannot start.
fn scenarios() -> Vec<tiltlab::physics::Scenario> {
    use tiltlab::physics::run::{BaseRpm, FailureEvent};
    use tiltlab::studies::experiments::{scenario, Experiment};
    let apc = apc_9x45mr();
    let mut out = Vec::new();
    for p in Preset::ALL {
        for e in Experiment::ALL {
            let mut sc = scenario(p, e, &apc);
            sc.run.duration_s = sc.run.duration_s.min(1.3);
            out.push(sc);
        }
    }
    let validation = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/validation/vtail.toml");
    out.push(tiltlab::formats::scenario::load(std::path::Path::new(validation)).unwrap());
    let mut controlled = scenario(Preset::VTail, Experiment::Roll, &apc);
    controlled.controller = Some(tiltlab::physics::control::Gains::default());
    controlled.run.duration_s = 1.2;
    out.push(controlled);
    let mut swept = scenario(Preset::Normal, Experiment::Hover, &apc);
    swept.run.duration_s = 0.8;
    swept.run.sequences = vec![tiltlab::physics::sequences::Sequence {
        shape: tiltlab::physics::sequences::Shape::Step,
        channel: tiltlab::physics::sequences::Channel::Axis(
            tiltlab::physics::sequences::DriveAxis::Yaw,
        ),
        start_s: 0.2,
        duration_s: 0.3,
        amplitude: 0.02,
    }];
    out.push(swept);
    let env = Environment::default();
    let hexa = Frame::HexaXPpnnpn.vehicle(&apc);
    let mut sc = crate::common::scenario(hexa, env, 1.0, 0.001, BaseRpm::Trim);
    sc.controller = Some(tiltlab::physics::control::Gains::default());
    sc.run.failures.push(FailureEvent {
        start_s: 0.3,
        motor: 0,
        state: tiltlab::physics::MotorState::Failed,
    });
    out.push(sc);
    let mut coarse = scenario(Preset::VTail, Experiment::Yaw, &apc);
    coarse.run.dt_s = 0.0025;
    coarse.run.duration_s = 1.2;
    out.push(coarse);
    let mut falling = scenario(Preset::Normal, Experiment::Hover, &apc);
    falling.initial.velocity_nav_m_s = DVec3::new(0.0, 0.0, 999.5);
    falling.run.base_rpm = BaseRpm::Values(vec![3000.0; 4]);
    out.push(falling);
    // Propellers that make no thrust: no trim.
    let no_trim = scenario(
        Preset::Normal,
        Experiment::Hover,
        &crate::common::flywheel_prop(),
    );
    out.push(no_trim);
    out
}

#[test]
fn a_batch_of_runs_gives_each_run_its_own_records_and_outcome() {
    let scenarios = scenarios();
    for motors in [true, false] {
        let mut got = vec![Vec::new(); scenarios.len()];
        let outcomes = tiltlab::physics::Scenario::run_batch(&scenarios, 3, motors, |i, r| {
            got[i].push(r.clone());
            Ok::<(), tiltlab::physics::ModelError>(())
        });
        for (i, sc) in scenarios.iter().enumerate() {
            let alone = sc.run_collect(3);
            match (&alone, &outcomes[i]) {
                (Ok((records, outcome)), Ok(batched)) => {
                    assert_eq!(batched, outcome, "run {i} ({})", sc.name);
                    assert_eq!(got[i].len(), records.len(), "run {i}");
                    for (a, b) in got[i].iter().zip(records) {
                        assert_eq!(a.t_s, b.t_s);
                        assert_eq!(bits(&a.state), bits(&b.state), "run {i} at {} s", a.t_s);
                        if motors {
                            assert_eq!(a.motors, b.motors, "run {i} at {} s", a.t_s);
                        } else {
                            assert!(a.motors.is_empty());
                        }
                    }
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "run {i}"),
                (a, b) => panic!("run {i}: alone {a:?}, batched {b:?}"),
            }
        }
        // The mix is what it claims: one run diverges, one cannot start.
        let n = scenarios.len();
        assert!(matches!(&outcomes[n - 2], Ok(o) if o.stopped.is_some()));
        assert!(outcomes[n - 1].is_err());
    }
}

/// A simulator keeps its held speeds while the commands stay bit for bit
/// the same: the same states, speeds and outputs as one that finds them
/// again every step (changing its environment to the same one clears what
/// it held), through changing commands, a -0 after a 0, missing commands,
/// a failed and a stuck motor, motor lag and a reset.
#[test]
fn held_speeds_are_kept_only_while_the_commands_stay_the_same() {
    let apc = apc_9x45mr();
    let env = Environment::default();
    let mut v = Preset::VTail.vehicle(&apc);
    v.motors[2].state = tiltlab::physics::MotorState::Stuck { rpm: 5500.0 };
    let rpm = trim(&Preset::VTail.vehicle(&apc), &env).unwrap().rpm;
    let mut lagged = v.clone();
    lagged.options.motor_time_constant_s = 0.02;
    for vehicle in [v.clone(), lagged] {
        let mut kept = Simulator::new(vehicle.clone(), env, 0.001).unwrap();
        kept.reset(State::default(), &rpm);
        let mut fresh = kept.clone();
        for k in 0..700u64 {
            let mut cmd = rpm.clone();
            match k / 50 {
                0 | 1 => {}
                2 => cmd[0] += 300.0,
                3 => cmd[1] = 0.0,
                4 => cmd[1] = -0.0,
                5 => cmd.truncate(3),
                6 => cmd[3] = f64::NAN,
                _ => cmd[0] -= 250.0 * ((k / 20) % 3) as f64,
            }
            if k == 600 {
                let up = State {
                    rate_body_rad_s: DVec3::new(0.1, 0.0, -0.1),
                    ..State::default()
                };
                kept.reset(up, &rpm);
                fresh.reset(up, &rpm);
            }
            let ins = Inputs {
                rpm: cmd,
                ..Default::default()
            };
            fresh.set_environment(env).unwrap();
            let a = kept.step(&ins);
            let b = fresh.step(&ins);
            assert_eq!(a, b, "step {k}");
            assert_eq!(bits(kept.state()), bits(fresh.state()), "step {k}");
            let speed_bits = |s: &Simulator| {
                s.motor_rpm()
                    .iter()
                    .map(|r| r.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(speed_bits(&kept), speed_bits(&fresh), "step {k}");
            assert_eq!(kept.motor_outputs(), fresh.motor_outputs(), "step {k}");
            if vehicle.options.motor_time_constant_s == 0.0 && (k == 199 || k == 249) {
                // Without lag a command of 0 reaches the motor as 0 and
                // then -0 as -0 (equal as numbers, not as bits).
                assert_eq!(kept.motor_rpm()[1].is_sign_negative(), k == 249);
            }
            if a.is_err() {
                kept.reset(State::default(), &rpm);
                fresh.reset(State::default(), &rpm);
            }
        }
    }
}
