//! The paper's validation workflow (Section III): a bench calibration, a
//! flight log, and the log's motor commands replayed through the simulator
//! to compare its attitude with the logged one.
//!
//! **Bench calibration CSV** (`--calibration`): `#` lines are comments; the
//! header is `throttle_pct,thrust_n` (or `throttle_pct,thrust_g` for a scale
//! that reads grams), then one row per bench point with throttle strictly
//! increasing within 0..=100 % and thrust not negative. Between points the
//! thrust is interpolated linearly (below the first point, linearly to 0 N at
//! 0 %; above the last, held). Thrust becomes motor speed through the
//! propeller's static CT: `rpm = 60 sqrt(F / (CT rho D^4))` (the paper's
//! "PWM -> thrust measured on a bench, thrust -> rpm through the propeller data").
//!
//! **Flight log CSV**: `#` comments, a header, then rows. Columns: `t_s`
//! (strictly increasing, s); per motor i = 1..N one of `rpm_i`,
//! `throttle_i_pct` (0..100) or `pwm_i_us` (1000..2000 us, taken as
//! `throttle = (pwm - 1000) / 10` %), all motors the same kind; optional
//! measured `roll_rad`, `pitch_rad`, `yaw_rad` (Z-Y-X Euler angles, as in the
//! simulator). Throttle and PWM need a calibration. Each row's command is
//! held until the next row (zero-order hold, as the logger sampled it).
//!
//! **Corrections** (the paper's tuning): a global rpm scale (the paper used
//! 0.70), a per-motor rpm scale (its motor 2 ran 4.5 % fast) and a per-motor
//! change of arm length in the x-y plane, m.
//!
//! The replay starts from the scenario's initial state, with the logged
//! angles of the first row where given, and reports the largest
//! `|simulated - measured|` per angle over the logged rows (yaw wrapped to
//! +-pi), as in the paper's Fig. 3.

use glam::DVec3;

use crate::formats::bench_csv::Calibration;
use crate::formats::flight_log::{
    pwm_us_from_throttle, throttle_from_pwm_us, CommandKind, FlightLog, LogRow,
};
use crate::physics::dynamics::{euler_from_quat, quat_from_euler, State};
use crate::physics::error::ModelError;
use crate::physics::run::Scenario;
use crate::physics::sim::{Inputs, Simulator};
use crate::physics::trim::rpm_for_static_thrust;
use crate::physics::vehicle::Vehicle;
use crate::physics::PerAxis;

// ------------------------------------------------------------ replay

/// The paper's model corrections.
#[derive(Clone, Debug, PartialEq)]
pub struct Corrections {
    /// Every motor's speed is multiplied by this (the paper: 0.70).
    pub rpm_scale: f64,
    /// Per-motor speed factors (the paper: motor 2 at 1.045); empty = all 1.
    pub motor_rpm_scale: Vec<f64>,
    /// Per-motor change of arm length in the x-y plane, m; empty = none.
    pub arm_delta_m: Vec<f64>,
}

impl Default for Corrections {
    fn default() -> Self {
        Self {
            rpm_scale: 1.0,
            motor_rpm_scale: Vec::new(),
            arm_delta_m: Vec::new(),
        }
    }
}

impl Corrections {
    /// Checks the corrections against a vehicle of `n` motors; errors name the option.
    pub fn validate(&self, n: usize) -> Result<(), ModelError> {
        crate::physics::error::positive("rpm_scale", self.rpm_scale)?;
        if self.rpm_scale > 10.0 {
            return Err(ModelError::invalid("rpm_scale", "must be at most 10"));
        }
        for (name, v) in [
            ("motor_rpm_scale", &self.motor_rpm_scale),
            ("arm_delta_m", &self.arm_delta_m),
        ] {
            if !v.is_empty() && v.len() != n {
                return Err(ModelError::invalid(
                    name,
                    format!("needs one value per motor ({n}), got {}", v.len()),
                ));
            }
        }
        for (i, s) in self.motor_rpm_scale.iter().enumerate() {
            crate::physics::error::positive(&format!("motor_rpm_scale[{i}]"), *s)?;
            if *s > 10.0 {
                return Err(ModelError::invalid(
                    format!("motor_rpm_scale[{i}]"),
                    "must be at most 10",
                ));
            }
        }
        for (i, d) in self.arm_delta_m.iter().enumerate() {
            crate::physics::error::finite(&format!("arm_delta_m[{i}]"), *d)?;
            if d.abs() > 1.0 {
                return Err(ModelError::invalid(
                    format!("arm_delta_m[{i}]"),
                    "must be within +-1 m",
                ));
            }
        }
        Ok(())
    }

    /// The vehicle with its arms lengthened by `arm_delta_m` (radially in x-y).
    pub fn apply_to_vehicle(&self, vehicle: &Vehicle) -> Vehicle {
        let mut v = vehicle.clone();
        for (m, d) in v.motors.iter_mut().zip(&self.arm_delta_m) {
            let r = m.position_body_m;
            let xy = DVec3::new(r.x, r.y, 0.0);
            let len = xy.length();
            if len > 0.0 {
                m.position_body_m = r + xy * (d / len);
            }
        }
        v
    }

    /// The factor on motor `i`'s speed.
    pub fn rpm_factor(&self, i: usize) -> f64 {
        self.rpm_scale * self.motor_rpm_scale.get(i).copied().unwrap_or(1.0)
    }
}

/// One replayed row: time, simulated and measured angles, the speeds used.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayRow {
    pub t_s: f64,
    pub simulated_rad: [f64; 3],
    pub measured_rad: [Option<f64>; 3],
    pub rpm: Vec<f64>,
}

/// The largest divergence of one angle over a replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Divergence {
    /// The largest |simulated - measured|, rad.
    pub rad: f64,
    /// When it was largest, s.
    pub at_s: f64,
}

/// The replay's result.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySummary {
    /// Largest divergence per Euler angle (None where the log has no such column).
    pub max_divergence: PerAxis<Option<Divergence>>,
    pub rows: usize,
    pub duration_s: f64,
    /// Set when the simulation diverged before the log's end (compared up to there).
    pub stopped: Option<String>,
}

impl serde::Serialize for ReplaySummary {
    /// The flat JSON of `tiltlab replay --json`: `max_divergence_roll_rad`,
    /// `at_roll_s`, ... for each angle (null where not logged), `rows`,
    /// `duration_s`, `stopped`.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(9))?;
        for (axis, d) in self.max_divergence.iter() {
            m.serialize_entry(&format!("max_divergence_{axis}_rad"), &d.map(|d| d.rad))?;
        }
        for (axis, d) in self.max_divergence.iter() {
            m.serialize_entry(&format!("at_{axis}_s"), &d.map(|d| d.at_s))?;
        }
        m.serialize_entry("rows", &self.rows)?;
        m.serialize_entry("duration_s", &self.duration_s)?;
        m.serialize_entry("stopped", &self.stopped)?;
        m.end()
    }
}

/// The log's motor speeds, rpm (with the corrections' factors), row by row.
pub fn log_rpm(
    log: &FlightLog,
    scenario: &Scenario,
    calibration: Option<&Calibration>,
    corrections: &Corrections,
) -> Result<Vec<Vec<f64>>, ModelError> {
    let motors = &scenario.vehicle.motors;
    if log.motors != motors.len() {
        return Err(ModelError::invalid(
            "log",
            format!(
                "has {} motor columns; the scenario's vehicle has {} motors",
                log.motors,
                motors.len()
            ),
        ));
    }
    if log.kind != CommandKind::Rpm && calibration.is_none() {
        return Err(ModelError::invalid(
            "calibration",
            "the log gives throttle or PWM; a bench calibration (--calibration BENCH.csv) turns it into thrust and rpm",
        ));
    }
    let rho = scenario.environment.air_density_kg_m3;
    Ok(log
        .rows
        .iter()
        .map(|r| {
            r.commands
                .iter()
                .zip(motors)
                .enumerate()
                .map(|(i, (c, m))| {
                    let rpm = match (log.kind, calibration) {
                        (CommandKind::Rpm, _) => *c,
                        (CommandKind::ThrottlePct, Some(cal)) => {
                            rpm_for_static_thrust(&m.propeller, rho, cal.thrust_n(*c))
                        }
                        (CommandKind::PwmUs, Some(cal)) => rpm_for_static_thrust(
                            &m.propeller,
                            rho,
                            cal.thrust_n(throttle_from_pwm_us(*c)),
                        ),
                        (_, None) => 0.0,
                    };
                    rpm * corrections.rpm_factor(i)
                })
                .collect()
        })
        .collect())
}

fn wrap_pi(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// Replays `log` through `scenario`'s vehicle at its `run.dt_s` (the run's
/// duration and inputs are not used) and compares the attitude row by row.
pub fn replay(
    log: &FlightLog,
    scenario: &Scenario,
    calibration: Option<&Calibration>,
    corrections: &Corrections,
) -> Result<(Vec<ReplayRow>, ReplaySummary), ModelError> {
    corrections.validate(scenario.vehicle.motors.len())?;
    let rpm_rows = log_rpm(log, scenario, calibration, corrections)?;
    let vehicle = corrections.apply_to_vehicle(&scenario.vehicle);
    let dt = scenario.run.dt_s;
    let t0 = log.rows[0].t_s;
    let t_end = log.rows[log.rows.len() - 1].t_s;
    let steps = ((t_end - t0) / dt).round();
    if steps > crate::physics::run::MAX_STEPS as f64 {
        return Err(ModelError::invalid(
            "log",
            format!(
                "{} s at dt = {dt} s is more than {} steps",
                t_end - t0,
                crate::physics::run::MAX_STEPS
            ),
        ));
    }
    let mut sim = Simulator::new(vehicle, scenario.environment, dt)?;
    let mut initial: State = scenario.initial;
    let first = &log.rows[0];
    if first.measured_rad.iter().any(Option::is_some) {
        let e = euler_from_quat(initial.nav_from_body);
        let a = |k: usize, d: f64| first.measured_rad[k].unwrap_or(d);
        initial.nav_from_body = quat_from_euler(a(0, e.roll), a(1, e.pitch), a(2, e.yaw));
    }
    sim.reset(initial, &rpm_rows[0]);
    let mut out = Vec::with_capacity(log.rows.len());
    let mut inputs = Inputs::default();
    let mut stopped = None;
    let mut k: u64 = 0;
    'rows: for (row_i, row) in log.rows.iter().enumerate() {
        // Step until the simulator reaches this row's time, holding the previous row's command.
        let target = ((row.t_s - t0) / dt - 1e-9).ceil().max(0.0) as u64;
        while k < target {
            let held = &rpm_rows[row_i.saturating_sub(1)];
            inputs.rpm.clear();
            inputs.rpm.extend_from_slice(held);
            if let Err(e) = sim.step(&inputs) {
                stopped = Some(e.to_string());
                break 'rows;
            }
            k += 1;
        }
        let e = sim.state().euler_rad();
        out.push(ReplayRow {
            t_s: row.t_s,
            simulated_rad: [e.roll, e.pitch, e.yaw],
            measured_rad: row.measured_rad,
            rpm: rpm_rows[row_i].clone(),
        });
    }
    let mut max: [Option<(f64, f64)>; 3] = [None; 3];
    for r in &out {
        for a in 0..3 {
            if let Some(m) = r.measured_rad[a] {
                let mut d = r.simulated_rad[a] - m;
                if a == 2 {
                    d = wrap_pi(d);
                }
                let d = d.abs();
                if max[a].is_none_or(|(best, _)| d > best) {
                    max[a] = Some((d, r.t_s));
                }
            }
        }
    }
    let summary = ReplaySummary {
        max_divergence: PerAxis::from_fn(|a| {
            max[a.index()].map(|(rad, at_s)| Divergence { rad, at_s })
        }),
        rows: out.len(),
        duration_s: t_end - t0,
        stopped,
    };
    Ok((out, summary))
}

// ------------------------------------------------------------ shipped example

/// The made-up ESC of the shipped example: motor speed proportional to throttle, rpm per %.
pub const EXAMPLE_RPM_PER_PCT: f64 = 100.0;
/// The example log's sample period, s (100 Hz, a logger's rate).
pub const EXAMPLE_LOG_PERIOD_S: f64 = 0.01;
/// The example "real" vehicle's motor 2 runs this much fast (as the paper found).
pub const EXAMPLE_MOTOR2_FACTOR: f64 = 1.045;
/// The example "real" vehicle's arms are this much longer than the model's, m.
pub const EXAMPLE_ARM_DELTA_M: f64 = 0.003;

/// The shipped validation example, generated by this code (see [`example`]).
pub struct Example {
    /// The model: the V-tail preset (APC table), as a scenario file.
    pub scenario_toml: String,
    /// Bench table at 10 %..100 % throttle.
    pub bench_csv: String,
    /// A flight whose vehicle is exactly the model: replays to zero divergence.
    pub log_exact_csv: String,
    /// A flight whose vehicle has motor 2 at +4.5 % rpm and arms 3 mm longer:
    /// diverges unless the same corrections are given.
    pub log_mismatch_csv: String,
}

/// Generates the example: the bench table of a made-up ESC (speed
/// [`EXAMPLE_RPM_PER_PCT`] x throttle, thrust from the propeller's static
/// CT), and 6 s of V-tail flight under the stabilising controller with a
/// roll doublet and a yaw turn, logged at 100 Hz as PWM with the attitude.
/// The controller runs at the log's rate so that each logged command is
/// exactly what the vehicle flew for that 10 ms.
pub fn example() -> Result<Example, ModelError> {
    use crate::physics::control::{Controller, Gains, Setpoint};
    use crate::physics::presets::Preset;
    use crate::physics::run::RunSpec;
    let vehicle = Preset::VTail.vehicle(&crate::formats::propeller_csv::apc_9x45mr());
    let env = crate::physics::Environment::default();
    let rho = env.air_density_kg_m3;
    let prop = &vehicle.motors[0].propeller;
    let bench = Calibration {
        points: (1..=10)
            .map(|k| {
                let t = 10.0 * k as f64;
                (t, prop.static_thrust_n(rho, EXAMPLE_RPM_PER_PCT * t))
            })
            .collect(),
    };
    let scenario = Scenario {
        name: "validation-vtail".into(),
        vehicle: vehicle.clone(),
        environment: env,
        initial: State::default(),
        controller: None,
        run: RunSpec::hover(6.0),
    };
    let fly = |truth: &Corrections| -> Result<FlightLog, ModelError> {
        let real = truth.apply_to_vehicle(&vehicle);
        let mut c = Controller::new(&vehicle, &env, Gains::default())?;
        let mut sim = Simulator::new(real, env, 0.001)?;
        sim.reset(State::default(), &c.trim_rpm());
        c.reset(sim.state());
        let per_row = (EXAMPLE_LOG_PERIOD_S / 0.001).round() as u64;
        let mut rows = Vec::new();
        let mut inputs = Inputs::default();
        for r in 0..=600u64 {
            let t = r as f64 * EXAMPLE_LOG_PERIOD_S;
            let sp = Setpoint {
                roll_rad: if (1.0..1.5).contains(&t) {
                    0.2
                } else if (1.5..2.0).contains(&t) {
                    -0.2
                } else {
                    0.0
                },
                yaw_rate_rad_s: if (3.0..4.0).contains(&t) { 0.8 } else { 0.0 },
                ..Default::default()
            };
            let cmd = c.update(sim.state(), &sp, EXAMPLE_LOG_PERIOD_S).to_vec();
            // The logged PWM is what the flight controller sent; the real motors
            // turn at that speed times the truth's factors.
            let pwm: Vec<f64> = cmd
                .iter()
                .map(|rpm| {
                    let throttle = bench.throttle_pct(prop.static_thrust_n(rho, *rpm));
                    pwm_us_from_throttle(throttle)
                })
                .collect();
            let e = sim.state().euler_rad();
            rows.push(LogRow {
                t_s: t,
                commands: pwm.clone(),
                measured_rad: [Some(e.roll), Some(e.pitch), Some(e.yaw)],
            });
            // What the model makes of the logged PWM, times the truth's factors.
            inputs.rpm = pwm
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    rpm_for_static_thrust(prop, rho, bench.thrust_n(throttle_from_pwm_us(*p)))
                        * truth.rpm_factor(i)
                })
                .collect();
            if r < 600 {
                for _ in 0..per_row {
                    sim.step(&inputs)?;
                }
            }
        }
        Ok(FlightLog {
            kind: CommandKind::PwmUs,
            motors: 4,
            has_measured: [true; 3],
            rows,
        })
    };
    let exact = fly(&Corrections::default())?;
    let mismatch = fly(&Corrections {
        rpm_scale: 1.0,
        motor_rpm_scale: vec![1.0, EXAMPLE_MOTOR2_FACTOR, 1.0, 1.0],
        arm_delta_m: vec![EXAMPLE_ARM_DELTA_M; 4],
    })?;
    let note = "Generated by `tiltlab replay-example` (src/studies/replay.rs), not measured.";
    Ok(Example {
        scenario_toml: format!("# {note}\n{}", crate::formats::scenario::ScenarioFile::from_scenario(&scenario).to_toml()),
        bench_csv: bench.to_csv(&format!(
            "{note}\nA made-up ESC: motor speed = {EXAMPLE_RPM_PER_PCT} rpm per % throttle; thrust from the APC 9x4.5MR static CT at rho = {rho}."
        )),
        log_exact_csv: exact.to_csv(&format!(
            "{note}\nV-tail under the stabilising controller at 100 Hz: roll doublet at 1-2 s, yaw turn at 3-4 s.\nThe flying vehicle is exactly the model: the replay gives zero divergence."
        )),
        log_mismatch_csv: mismatch.to_csv(&format!(
            "{note}\nAs the exact log, but the flying vehicle's motor 2 turns {EXAMPLE_MOTOR2_FACTOR} x faster and its arms are {EXAMPLE_ARM_DELTA_M} m longer.\nReplay with --motor-rpm-scale 1,{EXAMPLE_MOTOR2_FACTOR},1,1 --arm-delta-mm 3,3,3,3 for zero divergence."
        )),
    })
}
