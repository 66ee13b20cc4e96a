//! `tiltlab bench`: RK4 steps per second (one thread) and a 10,000-run tilt sweep.

use std::time::Instant;

use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, Pulse};
use tiltlab::studies::experiments::{self, Experiment};

/// Runs in the sweep.
pub const SWEEP_RUNS: usize = 10_000;

pub fn run(json: bool, threads: Option<usize>, batch: Option<usize>) -> Result<(), String> {
    if batch == Some(0) {
        return Err("--batch: needs at least 1 vehicle".into());
    }
    let clock = Instant::now();
    let steps_per_s =
        tiltlab::studies::bench::steps_per_second(5_000_000, &|| clock.elapsed().as_secs_f64());
    let batch_steps_per_s = batch.map(|n| {
        tiltlab::studies::bench::batch_steps_per_second(n, 10_000_000, &|| {
            clock.elapsed().as_secs_f64()
        })
    });

    let threads_used = threads.unwrap_or(0);
    let start = Instant::now();
    let peaks = sweep_runs(threads_used)?;
    let sweep_s = start.elapsed().as_secs_f64();
    let cores = std::thread::available_parallelism().map_or(1, |t| t.get());
    let threads_n = if threads_used == 0 {
        cores
    } else {
        threads_used
    };
    if json {
        let mut v = serde_json::json!({
            "steps_per_s": steps_per_s,
            "ns_per_step": 1e9 / steps_per_s,
            "sweep_s": sweep_s,
            "sweep_runs": SWEEP_RUNS,
            "sweep_steps_per_run": 500,
            "sweep_threads": threads_n,
            "sweep_checksum_peak_yaw_rate_rad_s": peaks.iter().sum::<f64>(),
        });
        if let (Some(n), Some(b)) = (batch, batch_steps_per_s) {
            v["batch_vehicles"] = n.into();
            v["batch_lanes"] = tiltlab::physics::batch::lanes().into();
            v["batch_steps_per_s"] = b.into();
            v["batch_ns_per_vehicle_step"] = (1e9 / b).into();
        }
        outln!("{v}");
    } else {
        outln!("RK4, V-tail, APC 9x4.5MR table, dt 1 ms, one thread:");
        outln!(
            "  {:.2} million steps/s ({:.1} ns per step)",
            steps_per_s / 1e6,
            1e9 / steps_per_s
        );
        if let (Some(n), Some(b)) = (batch, batch_steps_per_s) {
            outln!(
                "batched, {n} vehicles side by side ({} lanes), one thread:",
                tiltlab::physics::batch::lanes()
            );
            outln!(
                "  {:.2} million vehicle-steps/s ({:.1} ns per vehicle-step)",
                b / 1e6,
                1e9 / b
            );
        }
        outln!(
            "tilt sweep: {SWEEP_RUNS} runs (rear tilt 0..45 deg, trim + 0.5 s yaw pulse) on {threads_n} threads:"
        );
        outln!(
            "  {sweep_s:.3} s ({:.1} us per run)",
            sweep_s / SWEEP_RUNS as f64 * 1e6
        );
    }
    Ok(())
}

/// The sweep: V-tail rear tilt from 0 to 45 deg, each trimmed, then a 0.5 s
/// run with the yaw pulse at 0.1 s, flown [`tiltlab::studies::sweep::FLY_BATCH`] at a time
/// side by side; returns each run's peak yaw rate.
pub fn sweep_runs(threads: usize) -> Result<Vec<f64>, String> {
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let tilt_deg = |i: usize| 45.0 * i as f64 / (SWEEP_RUNS - 1) as f64;
    let make = |i: usize| {
        let mut sc = experiments::scenario(Preset::VTail, Experiment::Yaw, &prop);
        sc.vehicle.motors[1].tilt_x_rad = tilt_deg(i).to_radians();
        sc.vehicle.motors[3].tilt_x_rad = -tilt_deg(i).to_radians();
        sc.run.duration_s = 0.5;
        sc.run.base_rpm = BaseRpm::Trim;
        sc.run.steps = vec![Pulse {
            start_s: 0.1,
            duration_s: 0.06,
            value: vec![1000.0, 1000.0, -1000.0, -1000.0],
        }];
        sc
    };
    let peak = |p: &mut f64, r: &tiltlab::physics::StepRecord| {
        *p = p.max(r.state.rate_body_rad_s.z.abs());
    };
    let results = tiltlab::studies::sweep::fly_indexed(SWEEP_RUNS, threads, make, |_| 0.0, peak);
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            r.map(|(p, _)| p)
                .map_err(|e| format!("sweep run {i} (tilt {} deg): {e}", tilt_deg(i)))
        })
        .collect()
}
