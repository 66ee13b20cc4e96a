//! The stepping benchmark shared by `tiltlab bench` and the browser build.

use crate::physics::dynamics::State;
use crate::physics::presets::Preset;
use crate::physics::sim::{Inputs, Simulator};
use crate::physics::trim::trim;
use crate::physics::vehicle::Environment;

/// RK4 steps per second for the Table 1 V-tail with the APC table at dt = 1 ms,
/// on one thread: at least `min_steps` steps and at least 1 s by `clock_s`
/// (any monotonic clock in seconds). Flights restart from trim every 2 s so the
/// uncontrolled V-tail never diverges.
pub fn steps_per_second(min_steps: u64, clock_s: &dyn Fn() -> f64) -> f64 {
    let env = Environment::default();
    let vehicle = Preset::VTail.vehicle(&crate::formats::propeller_csv::apc_9x45mr());
    let Ok(t) = trim(&vehicle, &env) else {
        return f64::NAN;
    };
    let Ok(mut sim) = Simulator::new(vehicle, env, 0.001) else {
        return f64::NAN;
    };
    let inputs = Inputs {
        rpm: t.rpm.clone(),
        ..Default::default()
    };
    let fly = |steps: u64| {
        let mut done = 0;
        while done < steps {
            sim.reset(State::default(), &t.rpm);
            let n = (steps - done).min(2000);
            for _ in 0..n {
                if sim.step(&inputs).is_err() {
                    break;
                }
            }
            done += n;
        }
    };
    per_second(min_steps, 1, clock_s, fly)
}

/// Vehicle-steps per second of the batched simulator
/// ([`crate::physics::BatchSimulator`]) on one thread: `vehicles` Table 1
/// V-tails (APC table, dt = 1 ms), each with its own rear tilt (0 to 10 deg,
/// each trimmed), at least `min_steps` vehicle-steps and 1 s by `clock_s`.
/// Flights restart from trim every 2 s, as in [`steps_per_second`].
pub fn batch_steps_per_second(vehicles: usize, min_steps: u64, clock_s: &dyn Fn() -> f64) -> f64 {
    let env = Environment::default();
    let prop = crate::formats::propeller_csv::apc_9x45mr();
    let mut sims = Vec::new();
    let mut inputs = Vec::new();
    for i in 0..vehicles.max(1) {
        let mut vehicle = Preset::VTail.vehicle(&prop);
        let tilt = (10.0 * i as f64 / vehicles.max(2) as f64).to_radians();
        vehicle.motors[1].tilt_x_rad += tilt;
        vehicle.motors[3].tilt_x_rad -= tilt;
        let Ok(t) = trim(&vehicle, &env) else {
            return f64::NAN;
        };
        let Ok(sim) = Simulator::new(vehicle, env, 0.001) else {
            return f64::NAN;
        };
        sims.push(sim);
        inputs.push(Inputs {
            rpm: t.rpm,
            ..Default::default()
        });
    }
    let n = sims.len() as u64;
    let mut batch = crate::physics::BatchSimulator::new(sims);
    let fly = |steps: u64| {
        let mut done = 0;
        while done < steps {
            for (i, ins) in inputs.iter().enumerate() {
                batch.sim_mut(i).reset(State::default(), &ins.rpm);
            }
            let k = (steps - done).min(2000);
            for _ in 0..k {
                batch.step(&inputs);
            }
            done += k;
        }
    };
    per_second(min_steps, n, clock_s, fly)
}

/// Steps per second of `fly(k)`, which advances each of `vehicles` vehicles
/// `k` steps: a warm-up, then at least `min_steps` vehicle-steps and 1 s by `clock_s`.
fn per_second(
    min_steps: u64,
    vehicles: u64,
    clock_s: &dyn Fn() -> f64,
    mut fly: impl FnMut(u64),
) -> f64 {
    fly((min_steps.min(200_000) / 4 / vehicles).max(1));
    let start = clock_s();
    let mut steps = 0;
    loop {
        let k = (min_steps / 4 / vehicles).max(2000);
        fly(k);
        steps += k * vehicles;
        let elapsed = clock_s() - start;
        if steps >= min_steps && elapsed >= 1.0 {
            return steps as f64 / elapsed;
        }
    }
}

/// The outcome of a long run from trim, uncontrolled or under the controller.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LongRun {
    pub preset: &'static str,
    /// Whether the stabilising controller held the attitude (level, heading kept).
    pub controlled: bool,
    pub requested_s: f64,
    /// Simulated time reached, s.
    pub simulated_s: f64,
    /// Why it ended early: the divergence guard's message (the trim of an
    /// uncontrolled vehicle is an unstable equilibrium for some presets).
    pub stopped: Option<String>,
    /// Whether any recorded state was non-finite (must never be true).
    pub non_finite_seen: bool,
    /// Largest |roll| or |pitch| seen, rad.
    pub max_lean_rad: f64,
    /// Largest distance from the start point, m.
    pub max_drift_m: f64,
    pub steps: u64,
}

/// The body rate a long run starts with, rad/s: a small upset so that the
/// controlled runs have something to hold against.
pub const LONG_RUN_INITIAL_RATE_RAD_S: [f64; 3] = [0.05, -0.03, 0.02];

/// Flies `preset` (APC table) from trim for `duration_s` at dt = 1 ms,
/// checking every state; ends at the divergence guard if it trips.
/// Uncontrolled, the motors hold their trim speeds; `controlled`, the
/// stabilising controller (default gains) holds level attitude and height
/// after the start upset [`LONG_RUN_INITIAL_RATE_RAD_S`].
pub fn long_run(preset: Preset, duration_s: f64, controlled: bool) -> LongRun {
    let env = Environment::default();
    let vehicle = preset.vehicle(&crate::formats::propeller_csv::apc_9x45mr());
    let mut out = LongRun {
        preset: preset.key(),
        controlled,
        requested_s: duration_s,
        simulated_s: 0.0,
        stopped: None,
        non_finite_seen: false,
        max_lean_rad: 0.0,
        max_drift_m: 0.0,
        steps: 0,
    };
    let t = match trim(&vehicle, &env) {
        Ok(t) => t,
        Err(e) => {
            out.stopped = Some(e.to_string());
            return out;
        }
    };
    let mut controller = None;
    if controlled {
        match crate::physics::control::Controller::new(&vehicle, &env, Default::default()) {
            Ok(c) => controller = Some(c),
            Err(e) => {
                out.stopped = Some(e.to_string());
                return out;
            }
        }
    }
    let Ok(mut sim) = Simulator::new(vehicle, env, 0.001) else {
        return out;
    };
    let initial = State {
        rate_body_rad_s: glam::DVec3::from_array(LONG_RUN_INITIAL_RATE_RAD_S),
        ..State::default()
    };
    sim.reset(
        if controlled {
            initial
        } else {
            State::default()
        },
        &t.rpm,
    );
    if let Some(c) = &mut controller {
        c.reset(sim.state());
    }
    let mut inputs = Inputs {
        rpm: t.rpm,
        ..Default::default()
    };
    let setpoint = crate::physics::control::Setpoint::default();
    let n = (duration_s / 0.001).round() as u64;
    for _ in 0..n {
        if let Some(c) = &mut controller {
            inputs
                .rpm
                .copy_from_slice(c.update(sim.state(), &setpoint, 0.001));
        }
        let r = sim.step(&inputs);
        if !sim.state().is_finite() {
            // The guard stops the run on this step; it is never drawn or written.
            out.non_finite_seen = r.is_ok();
        }
        if let Err(e) = r {
            out.stopped = Some(e.to_string());
            break;
        }
        let s = sim.state();
        let e = s.euler_rad();
        out.max_lean_rad = out.max_lean_rad.max(e.roll.abs()).max(e.pitch.abs());
        out.max_drift_m = out.max_drift_m.max(s.position_nav_m.length());
        out.steps += 1;
    }
    out.simulated_s = out.steps as f64 * 0.001;
    out
}
