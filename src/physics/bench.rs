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

/// The outcome of a long uncontrolled run from trim.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LongRun {
    pub preset: &'static str,
    pub requested_s: f64,
    /// Simulated time reached, s.
    pub simulated_s: f64,
    /// Why it ended early: the divergence guard's message (the trim of an
    /// uncontrolled vehicle is an unstable equilibrium for some presets).
    pub stopped: Option<String>,
    /// Whether any recorded state was non-finite (must never be true).
    pub non_finite_seen: bool,
    pub steps: u64,
}

/// Flies `preset` (APC table) from trim for `duration_s` at dt = 1 ms with no
/// input, checking every state; ends at the divergence guard if it trips.
pub fn long_run(preset: Preset, duration_s: f64) -> LongRun {
    let env = Environment::default();
    let vehicle = preset.apc_vehicle();
    let mut out = LongRun {
        preset: preset.key(),
        requested_s: duration_s,
        simulated_s: 0.0,
        stopped: None,
        non_finite_seen: false,
        steps: 0,
    };
    let t = match trim(&vehicle, &env) {
        Ok(t) => t,
        Err(e) => {
            out.stopped = Some(e.to_string());
            return out;
        }
    };
    let Ok(mut sim) = Simulator::new(vehicle, env, 0.001) else {
        return out;
    };
    sim.reset(State::default(), &t.rpm);
    let inputs = Inputs {
        rpm: t.rpm,
        ..Default::default()
    };
    let n = (duration_s / 0.001).round() as u64;
    for _ in 0..n {
        let r = sim.step(&inputs);
        if !sim.state().is_finite() {
            // The guard stops the run on this step; it is never drawn or written.
            out.non_finite_seen = r.is_ok();
        }
        if let Err(e) = r {
            out.stopped = Some(e.to_string());
            break;
        }
        out.steps += 1;
    }
    out.simulated_s = out.steps as f64 * 0.001;
    out
}
