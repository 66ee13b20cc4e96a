//! The options beyond the paper, each against its own equation: first-order
//! motor lag, linear and quadratic body drag, rotor drag, and a steady wind
//! (the advance ratio uses airspeed, not ground speed). All are off in the
//! presets, and off they change nothing.

use crate::common;

use glam::DVec3;
use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::BaseRpm;
use tiltlab::physics::vehicle::Options;
use tiltlab::physics::{Environment, Inputs, Simulator, State};

const DT: f64 = 0.001;

fn inputs(rpm: Vec<f64>) -> Inputs {
    Inputs {
        rpm,
        ..Default::default()
    }
}

#[test]
fn motor_lag_follows_the_first_order_step_response_exactly() {
    let mut v = Preset::Normal.vehicle(&common::constant_prop());
    let tau = 0.05;
    v.options.motor_time_constant_s = tau;
    let mut sim = Simulator::new(v, Environment::default(), DT).unwrap();
    sim.reset(State::default(), &[0.0; 4]);
    let cmd = 6000.0;
    for k in 1..=200 {
        sim.step(&inputs(vec![cmd; 4])).unwrap();
        let t = k as f64 * DT;
        let want = cmd * (1.0 - (-t / tau).exp());
        let got = sim.motor_rpm()[0];
        assert!((got - want).abs() < 1e-9 * cmd, "t {t}: {got} vs {want}");
    }
}

#[test]
fn body_drag_gives_the_terminal_speed_of_its_equation() {
    // Motors stopped, falling: m g = k1 v + k2 v^2 at the terminal speed.
    let mut v = Preset::Normal.vehicle(&common::constant_prop());
    let (k1, k2) = (0.3, 0.05);
    v.options.drag_linear_n_per_m_s = k1;
    v.options.drag_quadratic_n_per_m2_s2 = k2;
    let weight = v.mass_kg * 9.81;
    let terminal = (-k1 + (k1 * k1 + 4.0 * k2 * weight).sqrt()) / (2.0 * k2);
    let mut sim = Simulator::new(v, Environment::default(), DT).unwrap();
    sim.reset(State::default(), &[0.0; 4]);
    for _ in 0..30_000 {
        sim.step(&inputs(vec![0.0; 4])).unwrap();
    }
    let vz = sim.state().velocity_nav_m_s.z;
    assert!(
        (vz - terminal).abs() < 1e-6 * terminal,
        "{vz} vs {terminal}"
    );
}

#[test]
fn rotor_drag_opposes_the_airspeed_across_the_rotors() {
    // A level normal quad sliding along body x at 2 m/s with every rotor at
    // n rev/s: the rotor drag is -c (sum n) v, and its moments cancel.
    let mut v = Preset::Normal.vehicle(&common::constant_prop());
    let c = 0.002;
    v.options.rotor_drag_n_per_m_s_per_rev_s = c;
    let rpm = 6000.0;
    let plain = {
        let mut v0 = v.clone();
        v0.options = Options::default();
        v0
    };
    let state = State {
        velocity_nav_m_s: DVec3::new(2.0, 0.0, 0.0),
        ..Default::default()
    };
    let eval = |veh: &tiltlab::physics::Vehicle| {
        let mut sim = Simulator::new(veh.clone(), Environment::default(), DT).unwrap();
        sim.reset(state, &[rpm; 4]);
        sim.evaluate(&inputs(vec![rpm; 4]))
    };
    let (with, without) = (eval(&v), eval(&plain));
    let df = with.force_body_n - without.force_body_n;
    let want = -c * 4.0 * (rpm / 60.0) * 2.0;
    assert!((df.x - want).abs() < 1e-12, "{df:?} vs {want}");
    assert!(df.y.abs() < 1e-12 && df.z.abs() < 1e-12, "{df:?}");
    let dm = with.moment_body_n_m - without.moment_body_n_m;
    assert!(dm.length() < 1e-12, "{dm:?}");
    // Along the rotor axes (a vertical climb) there is no rotor drag.
    let climbing = State {
        velocity_nav_m_s: DVec3::new(0.0, 0.0, -2.0),
        ..Default::default()
    };
    let mut sim = Simulator::new(v.clone(), Environment::default(), DT).unwrap();
    sim.reset(climbing, &[rpm; 4]);
    let w1 = sim.evaluate(&inputs(vec![rpm; 4]));
    let mut sim = Simulator::new(plain, Environment::default(), DT).unwrap();
    sim.reset(climbing, &[rpm; 4]);
    let w0 = sim.evaluate(&inputs(vec![rpm; 4]));
    assert_eq!(w1, w0);
}

#[test]
fn wind_enters_through_airspeed_not_ground_speed() {
    // Flying with the wind at the wind's speed is still air: the advance
    // ratio is that of hover. Hovering in a head wind is not.
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let mut v = Preset::VTail.vehicle(&prop);
    v.options = Options::default();
    let wind = DVec3::new(3.0, -1.0, 0.5);
    let env = Environment {
        wind_nav_m_s: wind,
        ..Environment::default()
    };
    let rpm = [6000.0; 4];
    let j_at = |env: Environment, vel: DVec3| {
        let mut sim = Simulator::new(v.clone(), env, DT).unwrap();
        sim.reset(
            State {
                velocity_nav_m_s: vel,
                ..Default::default()
            },
            &rpm,
        );
        sim.evaluate(&inputs(rpm.to_vec()));
        sim.motor_outputs().iter().map(|o| o.j).collect::<Vec<_>>()
    };
    let still = j_at(Environment::default(), DVec3::ZERO);
    assert_eq!(j_at(env, wind), still);
    let in_wind = j_at(env, DVec3::ZERO);
    // At rest in the wind the axial airspeed is -(wind . d) per motor.
    for (i, m) in v.motors.iter().enumerate() {
        let va = -wind.dot(m.thrust_dir_body());
        let n_d = 6000.0 / 60.0 * prop.diameter_m;
        assert!((in_wind[i] - va / n_d).abs() < 1e-12, "motor {i}");
    }
}

#[test]
fn options_are_read_from_scenarios_and_checked_by_name() {
    let base = include_str!("../../scenarios/issue_example.toml");
    let text = format!(
        "{base}\n[options]\nmotor_time_constant_s = 0.03\nrotor_drag_n_per_m_s_per_rev_s = 0.001\n"
    );
    let sc = ScenarioFile::from_toml(&text)
        .unwrap()
        .to_scenario(None)
        .unwrap();
    assert_eq!(sc.vehicle.options.motor_time_constant_s, 0.03);
    assert_eq!(sc.vehicle.options.rotor_drag_n_per_m_s_per_rev_s, 0.001);
    let back = ScenarioFile::from_toml(&ScenarioFile::from_scenario(&sc).to_toml())
        .unwrap()
        .to_scenario(None)
        .unwrap();
    assert_eq!(back.vehicle.options, sc.vehicle.options);
    let bad = format!("{base}\n[options]\nrotor_drag_n_per_m_s_per_rev_s = -1\n");
    let e = ScenarioFile::from_toml(&bad)
        .and_then(|f| f.to_scenario(None))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("options.rotor_drag_n_per_m_s_per_rev_s"),
        "{e}"
    );
    // Every option off (the default) is the paper's model: a trimmed hover stays put.
    let v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    assert_eq!(v.options, Options::default());
    let sc = common::scenario(v, Environment::default(), 1.0, DT, BaseRpm::Trim);
    let recs = common::run(&sc);
    assert!(recs.last().unwrap().state.position_nav_m.length() < 1e-6);
}
