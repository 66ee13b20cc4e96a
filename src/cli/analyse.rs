//! `tiltlab analyse`: can a scenario's vehicle hover, and with how much
//! authority to spare: trim, rank, per-axis authority, ACAI, hover power and
//! the maximum thrust-to-weight, also with motors out.
//!
//! A motor out (`--motor-out`) is failed on a copy of the vehicle, as the
//! file's own `failed = true` would: the trim spreads the weight over the
//! working motors (0 rpm for the failed ones) and ACAI leaves it out.
//! Where the trim solved servo angles (a tricopter's tail), the authority
//! and ACAI are those of the vehicle at those angles.

use std::path::PathBuf;

use tiltlab::physics::acai::{self, Control};
use tiltlab::physics::axes::{Axis, PerAxis};
use tiltlab::physics::control::DEFAULT_MAX_RPM;
use tiltlab::physics::effectiveness;
use tiltlab::physics::trim::{rpm_for_static_thrust, trim};
use tiltlab::physics::{Environment, MotorState, Vehicle};

/// `tiltlab analyse`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario TOML giving the vehicle and environment (its run is not used).
    pub scenario: PathBuf,
    /// Highest motor speed, rpm: each motor's thrust limit is its static thrust there.
    #[arg(long, default_value_t = DEFAULT_MAX_RPM)]
    pub max_rpm: f64,
    /// A failed motor (1-based); repeat for more.
    #[arg(long = "motor-out")]
    pub motor_out: Vec<usize>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What `analyse` finds (the JSON output, key for key).
#[derive(Debug, serde::Serialize)]
pub struct Analysis {
    pub scenario: String,
    pub motors: usize,
    /// The failed motors, 1-based, ascending.
    pub motors_out: Vec<usize>,
    pub max_rpm: f64,
    /// Trim speed per motor (0 for a motor out), rpm; null when there is no trim.
    pub trim_rpm: Option<Vec<f64>>,
    /// Trim thrust per motor, N; null when there is no trim.
    pub trim_thrust_n: Option<Vec<f64>>,
    /// Why there is no trim; null when there is one.
    pub trim_error: Option<String>,
    /// Largest force residual: of the full model at the trim, or of the
    /// least-squares thrusts (effectiveness at the hover speed) without one, N.
    pub trim_residual_force_n: f64,
    /// Largest moment residual, likewise, N m.
    pub trim_residual_moment_n_m: f64,
    /// Every motor's `[beta_x, beta_y]` at the trim, deg, where the trim
    /// solved servo angles; null where it solved speeds only.
    pub solved_tilt_deg: Option<Vec<[f64; 2]>>,
    /// The hover attitude `[roll, pitch]` the servo trim solved, deg; null otherwise.
    pub solved_attitude_deg: Option<[f64; 2]>,
    /// Rank of the [Fz; L; M; N] effectiveness of the working motors.
    pub rank: usize,
    /// Per-axis authority at the trim (effectiveness::authority), N m; null without trim.
    pub authority_n_m: Option<PerAxis<f64>>,
    /// Axes the working motors cannot move independently.
    pub uncontrollable: Vec<Axis>,
    /// ACAI (Du et al. 2015), N / N m.
    pub acai: f64,
    pub controllable: bool,
    pub verdict: String,
    /// Unit (T, L, M, N) direction of least authority.
    pub weakest_direction: Option<Control>,
    /// Shaft power at the trim, W; null without trim.
    pub hover_power_w: Option<f64>,
    /// Largest upward thrust of the working motors over the weight.
    pub thrust_to_weight: f64,
    /// Attainable (roll, pitch) moments at hover thrust and zero yaw, polygon vertices, N m.
    pub roll_pitch_slice_n_m: Vec<[f64; 2]>,
}

/// Thrusts solving [F; M] = [0, 0, -m g; 0] in the least-squares sense at
/// the hover speed, and their largest force and moment residuals.
fn least_squares_residual(v: &Vehicle, env: &Environment) -> (f64, f64) {
    let weight_n = v.mass_kg * env.gravity_m_s2;
    if v.motors.is_empty() {
        return (weight_n, 0.0);
    }
    let share_n = weight_n / v.motors.len() as f64;
    let rpm: Vec<f64> = v
        .motors
        .iter()
        .map(|m| rpm_for_static_thrust(&m.propeller, env.air_density_kg_m3, share_n))
        .collect();
    let a = effectiveness::matrix(v, &rpm);
    if !a.iter().all(|x| x.is_finite()) {
        // A propeller with no static thrust has no hover speed (and nalgebra's
        // SVD never ends on a matrix that is not finite): nothing is cancelled.
        return (weight_n, 0.0);
    }
    let mut target = nalgebra::DVector::zeros(6);
    target[2] = -weight_n;
    match a.clone().svd(true, true).solve(&target, 1e-12) {
        Ok(f) => {
            let r = &a * &f - &target;
            (r.rows(0, 3).amax(), r.rows(3, 3).amax())
        }
        Err(_) => (weight_n, 0.0),
    }
}

/// `--max-rpm` as given, refused unless a positive finite number (analyse,
/// sweep, mix).
pub fn check_max_rpm(max_rpm: f64) -> Result<f64, String> {
    if max_rpm.is_finite() && max_rpm > 0.0 {
        Ok(max_rpm)
    } else {
        Err(format!(
            "--max-rpm: must be a positive number, got {max_rpm}"
        ))
    }
}

/// Analyses the scenario file of `args`.
pub fn analyse(args: &Args) -> Result<Analysis, String> {
    check_max_rpm(args.max_rpm)?;
    let sc = tiltlab::formats::scenario::load(&args.scenario).map_err(|e| e.to_string())?;
    let (vehicle, env) = (&sc.vehicle, &sc.environment);
    let n = vehicle.motors.len();
    let mut motors_out = args.motor_out.clone();
    motors_out.sort_unstable();
    motors_out.dedup();
    if let Some(bad) = motors_out.iter().find(|k| **k == 0 || **k > n) {
        return Err(format!(
            "--motor-out: motor {bad} does not exist (motors are numbered 1 to {n})"
        ));
    }
    analyse_vehicle(
        &args.scenario.display().to_string(),
        vehicle,
        env,
        args.max_rpm,
        &motors_out,
        true,
    )
}

/// The analysis of `vehicle` in `env` with `motors_out` (1-based, sorted,
/// existing) failed; `slice`: whether to compute the roll-pitch slice (empty
/// otherwise). `tiltlab sweep` calls this for every point of its grid.
pub fn analyse_vehicle(
    scenario: &str,
    vehicle: &Vehicle,
    env: &Environment,
    max_rpm: f64,
    motors_out: &[usize],
    slice: bool,
) -> Result<Analysis, String> {
    let n = vehicle.motors.len();
    // A motor out is failed on a copy of the vehicle (besides any the file fails or sticks).
    let mut flying = vehicle.clone();
    for k in motors_out {
        flying.motors[k - 1].state = MotorState::Failed;
    }
    let trimmed = trim(&flying, env).map_err(|e| e.to_string());
    // ACAI and the authority at the solved servo angles where the trim solved them.
    if let Ok(t) = &trimmed {
        flying = t.vehicle(&flying);
    }
    let working = vec![true; n];
    let set =
        acai::attainable_set_of(&flying, env, max_rpm, &working).map_err(|e| e.to_string())?;
    let index = set.acai(acai::hover_point(&flying, env));
    let weight_n = vehicle.mass_kg * env.gravity_m_s2;
    let lift_n: f64 = set.segments.iter().map(|g| g[0].max(0.0)).sum();

    let (mut trim_rpm, mut trim_thrust_n, mut trim_error) = (None, None, None);
    let (mut authority_n_m, mut hover_power_w, mut uncontrollable) = (None, None, Vec::new());
    let (mut solved_tilt_deg, mut solved_attitude_deg) = (None, None);
    let (res_f, res_m) = match &trimmed {
        Ok(t) => {
            let a = effectiveness::authority(&flying, env.air_density_kg_m3, &t.rpm, max_rpm);
            authority_n_m = Some(a.moment_n_m);
            uncontrollable = a.uncontrollable;
            hover_power_w = Some(effectiveness::static_power_w(
                &flying,
                env.air_density_kg_m3,
                &t.rpm,
            ));
            trim_rpm = Some(t.rpm.clone());
            trim_thrust_n = Some(t.thrust_n.clone());
            if t.solved_servos {
                solved_tilt_deg = Some(t.tilt_deg.clone());
                solved_attitude_deg = Some([t.roll_rad.to_degrees(), t.pitch_rad.to_degrees()]);
            }
            (t.force_residual_n, t.moment_residual_n_m)
        }
        Err(e) => {
            trim_error = Some(e.clone());
            least_squares_residual(&flying, env)
        }
    };
    let verdict = if index.controllable {
        format!("controllable at hover (ACAI {:.4} > 0)", index.acai)
    } else if index.rank < 4 {
        format!(
            "not controllable at hover: the working motors span only {} of the 4 axes (thrust, roll, pitch, yaw); ACAI {:.4}",
            index.rank, index.acai
        )
    } else {
        format!(
            "not controllable at hover: ACAI {:.4} <= 0 (the hover point is on or outside the attainable set)",
            index.acai
        )
    };
    let verdict = if flying.motors.iter().any(|m| m.servo.is_some()) {
        format!(
            "{verdict}; thrust only, after Du et al.: what the servos add (a tricopter yaws with its tail servo) is not in this set"
        )
    } else {
        verdict
    };
    Ok(Analysis {
        scenario: scenario.to_owned(),
        motors: n,
        motors_out: motors_out.to_vec(),
        max_rpm,
        trim_rpm,
        trim_thrust_n,
        trim_error,
        trim_residual_force_n: res_f,
        trim_residual_moment_n_m: res_m,
        solved_tilt_deg,
        solved_attitude_deg,
        rank: index.rank,
        authority_n_m,
        uncontrollable,
        acai: index.acai,
        controllable: index.controllable,
        verdict,
        weakest_direction: index.weakest_direction,
        hover_power_w,
        thrust_to_weight: lift_n / weight_n,
        roll_pitch_slice_n_m: if slice {
            set.roll_pitch_slice(weight_n, 0.0)
        } else {
            Vec::new()
        },
    })
}

fn list(values: &[f64], digits: usize) -> String {
    values
        .iter()
        .map(|v| format!("{v:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The human-readable report.
pub fn report(a: &Analysis) -> Vec<String> {
    let out = if a.motors_out.is_empty() {
        "none".to_owned()
    } else {
        a.motors_out
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lines = vec![format!(
        "{}: {} motors, motors out: {out}, speed limit {} rpm",
        a.scenario, a.motors, a.max_rpm
    )];
    match (&a.trim_rpm, &a.trim_error) {
        (Some(rpm), _) => lines.push(format!("trim: {} rpm", list(rpm, 1))),
        (None, e) => lines.push(format!(
            "trim: none: {}; residual {:.3e} N, {:.3e} N m",
            e.as_deref().unwrap_or("unknown"),
            a.trim_residual_force_n,
            a.trim_residual_moment_n_m
        )),
    }
    match (&a.solved_tilt_deg, &a.solved_attitude_deg) {
        (Some(t), Some(att)) => {
            let tilts: Vec<String> = t
                .iter()
                .enumerate()
                .map(|(i, [bx, by])| format!("M{} [{bx:.3}, {by:.3}]", i + 1))
                .collect();
            lines.push(format!(
                "solved tilts (beta_x, beta_y deg): {}",
                tilts.join(", ")
            ));
            lines.push(format!(
                "solved hover attitude: roll {:.3} deg, pitch {:.3} deg",
                att[0], att[1]
            ));
        }
        _ => lines.push(
            "solved tilts: none (no servo to solve; the trim solves motor speeds)".to_owned(),
        ),
    }
    lines.push(format!("rank: {} of 4 (thrust, roll, pitch, yaw)", a.rank));
    if let Some(au) = &a.authority_n_m {
        lines.push(format!(
            "authority at trim: roll {:.4} N m, pitch {:.4} N m, yaw {:.4} N m",
            au.roll, au.pitch, au.yaw
        ));
    }
    if !a.uncontrollable.is_empty() {
        let axes: Vec<String> = a.uncontrollable.iter().map(|x| x.to_string()).collect();
        lines.push(format!("uncontrollable axes: {}", axes.join(", ")));
    }
    lines.push(format!("ACAI: {:.6}", a.acai));
    lines.push(format!("verdict: {}", a.verdict));
    if let Some(d) = &a.weakest_direction {
        lines.push(format!("weakest direction (T, L, M, N): ({})", list(d, 4)));
    }
    if let Some(p) = a.hover_power_w {
        lines.push(format!("hover power: {p:.2} W"));
    }
    lines.push(format!("max thrust-to-weight: {:.3}", a.thrust_to_weight));
    lines
}
