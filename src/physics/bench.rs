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
    let vehicle = Preset::VTail.apc_vehicle();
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
    let mut fly = |steps: u64| {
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
    fly(min_steps.min(200_000) / 4 + 1);
    let start = clock_s();
    let mut steps = 0;
    loop {
        let batch = (min_steps / 4).max(10_000);
        fly(batch);
        steps += batch;
        let elapsed = clock_s() - start;
        if steps >= min_steps && elapsed >= 1.0 {
            return steps as f64 / elapsed;
        }
    }
}
