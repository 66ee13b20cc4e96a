//! `tiltlab bench`: RK4 steps per second (one thread) and a 10,000-run tilt sweep.

use std::time::Instant;

use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, Pulse};
use tiltlab::studies::experiments::{self, Experiment};

/// Runs in the sweep.
pub const SWEEP_RUNS: usize = 10_000;

pub fn run(json: bool, threads: Option<usize>) -> Result<(), String> {
    let clock = Instant::now();
    let steps_per_s =
        tiltlab::studies::bench::steps_per_second(5_000_000, &|| clock.elapsed().as_secs_f64());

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
        let v = serde_json::json!({
            "steps_per_s": steps_per_s,
            "ns_per_step": 1e9 / steps_per_s,
            "sweep_s": sweep_s,
            "sweep_runs": SWEEP_RUNS,
            "sweep_steps_per_run": 500,
            "sweep_threads": threads_n,
            "sweep_checksum_peak_yaw_rate_rad_s": peaks.iter().sum::<f64>(),
        });
        outln!("{v}");
    } else {
        outln!("RK4, V-tail, APC 9x4.5MR table, dt 1 ms, one thread:");
        outln!(
            "  {:.2} million steps/s ({:.1} ns per step)",
            steps_per_s / 1e6,
            1e9 / steps_per_s
        );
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
/// run with the yaw pulse at 0.1 s; returns each run's peak yaw rate.
pub fn sweep_runs(threads: usize) -> Result<Vec<f64>, String> {
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let results = tiltlab::studies::sweep::map_indexed(SWEEP_RUNS, threads, |i| {
        let tilt_deg = 45.0 * i as f64 / (SWEEP_RUNS - 1) as f64;
        let mut sc = experiments::scenario(Preset::VTail, Experiment::Yaw, &prop);
        sc.vehicle.motors[1].tilt_x_rad = tilt_deg.to_radians();
        sc.vehicle.motors[3].tilt_x_rad = -tilt_deg.to_radians();
        sc.run.duration_s = 0.5;
        sc.run.base_rpm = BaseRpm::Trim;
        sc.run.steps = vec![Pulse {
            start_s: 0.1,
            duration_s: 0.06,
            value: vec![1000.0, 1000.0, -1000.0, -1000.0],
        }];
        let mut peak = 0.0f64;
        sc.run(1, |r| {
            peak = peak.max(r.state.rate_body_rad_s.z.abs());
            Ok::<(), tiltlab::physics::ModelError>(())
        })
        .map(|_| peak)
        .map_err(|e| format!("sweep run {i} (tilt {tilt_deg} deg): {e}"))
    });
    results.into_iter().collect()
}
