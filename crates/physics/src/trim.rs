//! Trim: the motor speeds that hold a vehicle level and still.
//!
//! At rest every motor sees J = 0, so its thrust is `F_i = CT_i rho n_i^2 D^4`
//! and its drag torque `Q_i = k_i F_i` with `k_i = CP_i D / (2 pi CT_i)`
//! (eq. 17). The body wrench is then linear in the thrusts, `W = A F` with
//! column `a_i = [d_i; r_i x d_i - s_i k_i d_i]`, and trim asks
//! `A F = [0, 0, -m g, 0, 0, 0]`. We solve it in the least-squares sense
//! (minimum norm where several solutions exist), map thrust to rpm through
//! the static CT, update `k_i` at those speeds and repeat until the speeds
//! settle. Trim exists when the residual vanishes and every thrust is positive.
//!
//! A vehicle with servo motors (`Motor::servo`) whose level trim fails is
//! trimmed once more with those tilt angles and the hover attitude (roll and
//! pitch) as unknowns too: Gauss-Newton on the full model's wrench at rest
//! with gravity in body axes ([`servo_trim`]). The tricopter's tail tilts
//! until its side force cancels the unbalanced drag torque, and the vehicle
//! banks until gravity cancels that side force.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::{quat_from_euler, Held, Model, MotorOutput};
use crate::error::ModelError;
use crate::propeller::Propeller;
use crate::vehicle::{Environment, Servo, Vehicle, MAX_TILT_DEG};

/// A trim solution.
#[derive(Clone, Debug, PartialEq)]
pub struct Trim {
    /// Speed of each motor, rpm.
    pub rpm: Vec<f64>,
    /// Thrust of each motor, N.
    pub thrust_n: Vec<f64>,
    /// Largest force residual of the full model at these speeds, N.
    pub force_residual_n: f64,
    /// Largest moment residual, N m.
    pub moment_residual_n_m: f64,
    /// Each motor's `[beta_x, beta_y]`, deg: the vehicle's own, with the
    /// servo angles the trim solved in place of theirs.
    pub tilt_deg: Vec<[f64; 2]>,
    /// Whether the servo angles or the attitude were solved (not just speeds).
    pub solved_servos: bool,
    /// The hover attitude, rad (0 for a level trim).
    pub roll_rad: f64,
    pub pitch_rad: f64,
}

impl Trim {
    /// `vehicle` with the trim's tilt angles.
    pub fn vehicle(&self, vehicle: &Vehicle) -> Vehicle {
        let mut v = vehicle.clone();
        for (m, t) in v.motors.iter_mut().zip(&self.tilt_deg) {
            m.tilt_x_rad = t[0].to_radians();
            m.tilt_y_rad = t[1].to_radians();
        }
        v
    }

    /// The hover attitude with heading `yaw_rad`.
    pub fn attitude(&self, yaw_rad: f64) -> glam::DQuat {
        quat_from_euler(self.roll_rad, self.pitch_rad, yaw_rad)
    }
}

/// Residual tolerance relative to the weight (force) and weight x arm (moment).
const RELATIVE_TOLERANCE: f64 = 1e-9;

/// "with motor 3 failed and motor 5 stuck at 5200 rpm, " (empty when all work).
fn failure_words(vehicle: &Vehicle) -> String {
    use crate::vehicle::MotorState;
    let words: Vec<String> = vehicle
        .motors
        .iter()
        .enumerate()
        .filter_map(|(i, m)| match m.state {
            MotorState::Working => None,
            MotorState::Failed => Some(format!("motor {} failed", i + 1)),
            MotorState::Stuck { rpm } => Some(format!("motor {} stuck at {rpm} rpm", i + 1)),
        })
        .collect();
    if words.is_empty() {
        String::new()
    } else {
        format!("with {}, ", words.join(" and "))
    }
}

/// rpm at which a propeller makes `thrust_n` statically (J = 0).
pub fn rpm_for_static_thrust(prop: &Propeller, rho: f64, thrust_n: f64) -> f64 {
    if thrust_n <= 0.0 {
        return 0.0;
    }
    let d4 = prop.diameter_m.powi(4);
    // CT changes slowly with rpm, so the fixed point rpm = 60 sqrt(F / (CT rho D^4)) converges fast.
    let mut rpm = 60.0 * (thrust_n / (0.12 * rho * d4)).sqrt();
    for _ in 0..100 {
        let ct = prop.static_coefficients(rpm).ct;
        let next = 60.0 * (thrust_n / (ct * rho * d4)).sqrt();
        if (next - rpm).abs() <= 1e-12 * rpm {
            return next;
        }
        rpm = next;
    }
    rpm
}

/// Finds the trim of `vehicle` in `env`: level with the tilts as they are,
/// or, for a vehicle with servo motors, with the servo angles and the
/// attitude solved too.
pub fn trim(vehicle: &Vehicle, env: &Environment) -> Result<Trim, ModelError> {
    let level = level_trim(vehicle, env);
    if level.is_ok() || vehicle.motors.iter().all(|m| m.servo.is_none()) {
        return level;
    }
    let start = vehicle.clone();
    servo_trim(&start, env).map_err(|e| match (level, e) {
        (Err(ModelError::NoTrim(l)), ModelError::NoTrim(s)) => {
            ModelError::NoTrim(format!("{l}; with the servos and the attitude free: {s}"))
        }
        (_, e) => e,
    })
}

/// The trim with the vehicle's tilts as they are, level.
fn level_trim(vehicle: &Vehicle, env: &Environment) -> Result<Trim, ModelError> {
    vehicle.validate()?;
    env.validate()?;
    let n = vehicle.motors.len();
    let rho = env.air_density_kg_m3;
    let weight_n = vehicle.mass_kg * env.gravity_m_s2;
    let mut target = DVector::zeros(6);
    target[2] = -weight_n;
    let arm_m = vehicle
        .motors
        .iter()
        .map(|m| m.position_body_m.length())
        .fold(0.0, f64::max)
        .max(1e-3);

    // Failed and stuck motors hold their speed; the working ones are solved for.
    let working = vehicle.working();
    let n_working = working.iter().filter(|w| **w).count();
    if n_working == 0 {
        return Err(ModelError::NoTrim(
            "every motor is failed or stuck: no speed is left to trim".into(),
        ));
    }
    let held_thrust_n: Vec<f64> = vehicle
        .motors
        .iter()
        .map(|m| {
            let r = m.state.speed_rpm(0.0);
            m.propeller.static_thrust_n(rho, r)
        })
        .collect();
    let lost = failure_words(vehicle);
    // Start with k_i at a typical hover speed.
    let mut rpm: Vec<f64> = vehicle
        .motors
        .iter()
        .map(|m| {
            let share = rpm_for_static_thrust(&m.propeller, rho, weight_n / n_working as f64);
            m.state.speed_rpm(share)
        })
        .collect();
    if let Some(i) = (0..n).find(|&i| working[i] && !rpm[i].is_finite()) {
        return Err(ModelError::NoTrim(format!(
            "{lost}motor {}'s propeller makes no thrust at rest (CT <= 0 at every speed): \
             no speed holds the weight",
            i + 1
        )));
    }
    let mut thrust = vec![0.0; n];
    for _ in 0..50 {
        // Columns of failed and stuck motors are zero here: their commands move nothing.
        let a = crate::effectiveness::matrix(vehicle, &rpm);
        if !a.iter().all(|x| x.is_finite()) {
            // nalgebra's SVD never ends on a matrix that is not finite.
            return Err(ModelError::NoTrim(format!(
                "{lost}the motors' effect is not finite at speeds {rpm:?} rpm"
            )));
        }
        let mut rhs = target.clone();
        for (i, m) in vehicle.motors.iter().enumerate() {
            if !working[i] && held_thrust_n[i] > 0.0 {
                let k = m.propeller.torque_to_thrust_m(rpm[i]);
                let (d, moment) = crate::effectiveness::column(
                    m.position_body_m,
                    m.thrust_dir_body(),
                    m.spin.sign(),
                    k,
                );
                for r in 0..3 {
                    rhs[r] -= held_thrust_n[i] * d[r];
                    rhs[r + 3] -= held_thrust_n[i] * moment[r];
                }
            }
        }
        let svd = a.clone().svd(true, true);
        let f = svd
            .solve(&rhs, 1e-12)
            .map_err(|e| ModelError::NoTrim(format!("linear solve failed: {e}")))?;
        let residual = &a * &f - &rhs;
        let force_res = residual.rows(0, 3).amax();
        let moment_res = residual.rows(3, 3).amax();
        if force_res > 1e-6 * weight_n || moment_res > 1e-6 * weight_n * arm_m {
            return Err(ModelError::NoTrim(format!(
                "{lost}the motors cannot cancel the weight and every moment at once \
                 (least-squares residual {force_res:.3e} N, {moment_res:.3e} N m); \
                 change tilts, positions or spins"
            )));
        }
        if let Some(i) = (0..n).find(|&i| working[i] && f[i] < -1e-9 * weight_n) {
            return Err(ModelError::NoTrim(format!(
                "{lost}motor {} would need negative thrust ({:.4} N)",
                i + 1,
                f[i]
            )));
        }
        let next: Vec<f64> = vehicle
            .motors
            .iter()
            .enumerate()
            .map(|(i, m)| {
                if working[i] {
                    rpm_for_static_thrust(&m.propeller, rho, f[i].max(0.0))
                } else {
                    m.state.speed_rpm(0.0)
                }
            })
            .collect();
        let settled = next
            .iter()
            .zip(&rpm)
            .all(|(a, b)| (a - b).abs() <= 1e-10 * a.abs().max(1.0));
        rpm = next;
        thrust = (0..n)
            .map(|i| if working[i] { f[i] } else { held_thrust_n[i] })
            .collect();
        if settled {
            break;
        }
    }

    // Check with the full model at rest.
    let model = Model::new(vehicle, env);
    let mut held = Held::default();
    model.hold(&rpm, Default::default(), Default::default(), &mut held);
    let mut outs = vec![MotorOutput::default(); n];
    let w = model.motor_wrench(&held, Default::default(), Default::default(), &mut outs);
    let force = w.force_body_n + glam::DVec3::new(0.0, 0.0, weight_n);
    let force_residual_n = force.abs().max_element();
    let moment_residual_n_m = w.moment_body_n_m.abs().max_element();
    if force_residual_n > 1e3 * RELATIVE_TOLERANCE * weight_n.max(1e-9)
        || moment_residual_n_m > 1e3 * RELATIVE_TOLERANCE * weight_n.max(1e-9) * arm_m
    {
        return Err(ModelError::NoTrim(format!(
            "the speeds did not settle (residual {force_residual_n:.3e} N, {moment_residual_n_m:.3e} N m)"
        )));
    }
    Ok(Trim {
        rpm,
        thrust_n: thrust,
        force_residual_n,
        moment_residual_n_m,
        tilt_deg: vehicle.motors.iter().map(|m| m.tilt_deg()).collect(),
        solved_servos: false,
        roll_rad: 0.0,
        pitch_rad: 0.0,
    })
}

/// The unknowns of [`servo_trim`]: working motors' thrusts (N), servo
/// angles (rad), then roll and pitch (rad).
struct ServoProblem<'a> {
    vehicle: &'a Vehicle,
    env: &'a Environment,
    thrust_of: Vec<usize>,
    servo_of: Vec<(usize, Servo)>,
    weight_n: f64,
    arm_m: f64,
}

impl ServoProblem<'_> {
    fn unknowns(&self) -> usize {
        self.thrust_of.len() + self.servo_of.len() + 2
    }

    /// The vehicle, speeds and attitude of `x`.
    fn unpack(&self, x: &DVector<f64>) -> (Vehicle, Vec<f64>, f64, f64) {
        let rho = self.env.air_density_kg_m3;
        let mut v = self.vehicle.clone();
        let nf = self.thrust_of.len();
        for (j, &(i, axis)) in self.servo_of.iter().enumerate() {
            match axis {
                Servo::BetaX => v.motors[i].tilt_x_rad = x[nf + j],
                Servo::BetaY => v.motors[i].tilt_y_rad = x[nf + j],
            }
        }
        let mut rpm: Vec<f64> = v.motors.iter().map(|m| m.state.speed_rpm(0.0)).collect();
        for (j, &i) in self.thrust_of.iter().enumerate() {
            rpm[i] = rpm_for_static_thrust(&v.motors[i].propeller, rho, x[j].max(0.0));
        }
        let k = self.unknowns();
        (v, rpm, x[k - 2], x[k - 1])
    }

    /// The net wrench at rest (motors and gravity, body axes), scaled by the
    /// weight and by weight x arm.
    fn residual(&self, x: &DVector<f64>) -> DVector<f64> {
        let (v, rpm, roll, pitch) = self.unpack(x);
        let model = Model::new(&v, self.env);
        let mut held = Held::default();
        model.hold(&rpm, Default::default(), Default::default(), &mut held);
        let mut outs = vec![MotorOutput::default(); v.motors.len()];
        let w = model.motor_wrench(&held, Default::default(), Default::default(), &mut outs);
        let q = quat_from_euler(roll, pitch, 0.0);
        let gravity_body = q.inverse() * glam::DVec3::new(0.0, 0.0, self.weight_n);
        let f = w.force_body_n + gravity_body;
        let m = w.moment_body_n_m;
        let (a, b) = (self.weight_n, self.weight_n * self.arm_m);
        DVector::from_vec(vec![f.x / a, f.y / a, f.z / a, m.x / b, m.y / b, m.z / b])
    }
}

/// Trims a vehicle with servo motors: thrusts, servo angles and the hover
/// attitude such that the full model's net wrench at rest vanishes.
/// Gauss-Newton with a central-difference Jacobian and minimum-norm steps.
pub fn servo_trim(vehicle: &Vehicle, env: &Environment) -> Result<Trim, ModelError> {
    vehicle.validate()?;
    env.validate()?;
    let weight_n = vehicle.mass_kg * env.gravity_m_s2;
    let p = ServoProblem {
        vehicle,
        env,
        thrust_of: (0..vehicle.motors.len())
            .filter(|&i| vehicle.motors[i].state.is_working())
            .collect(),
        servo_of: vehicle
            .motors
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.servo.map(|s| (i, s)))
            .collect(),
        weight_n,
        arm_m: vehicle
            .motors
            .iter()
            .map(|m| m.position_body_m.length())
            .fold(0.0, f64::max)
            .max(1e-3),
    };
    let k = p.unknowns();
    let nf = p.thrust_of.len();
    if nf == 0 {
        return Err(ModelError::NoTrim(
            "every motor is failed or stuck: no speed is left to trim".into(),
        ));
    }
    let mut x = DVector::zeros(k);
    for j in 0..nf {
        x[j] = weight_n / nf as f64;
    }
    for (j, &(i, axis)) in p.servo_of.iter().enumerate() {
        let m = &vehicle.motors[i];
        x[nf + j] = match axis {
            Servo::BetaX => m.tilt_x_rad,
            Servo::BetaY => m.tilt_y_rad,
        };
    }
    let max_tilt = MAX_TILT_DEG.to_radians();
    let mut r = p.residual(&x);
    if !r.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NoTrim(
            "the wrench at rest is not finite for this vehicle".into(),
        ));
    }
    for _ in 0..100 {
        if r.amax() < 1e-14 {
            break;
        }
        let mut jac = DMatrix::zeros(6, k);
        for c in 0..k {
            let h = if c < nf { 1e-6 * weight_n } else { 1e-7 };
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[c] += h;
            xm[c] -= h;
            let d = (p.residual(&xp) - p.residual(&xm)) / (2.0 * h);
            jac.set_column(c, &d);
        }
        // A Jacobian that is not finite (values at the edge of f64) has no
        // step; an SVD that does not converge in its iteration budget neither.
        if !jac.iter().all(|x| x.is_finite()) {
            break;
        }
        let Some(svd) = jac.try_svd(true, true, 1e-15, 1000) else {
            break;
        };
        let step = svd
            .solve(&(-&r), 1e-12)
            .map_err(|e| ModelError::NoTrim(format!("linear solve failed: {e}")))?;
        // Halve the step until the residual falls (or give up on this direction).
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut xn = &x + &step * t;
            for c in nf..k {
                xn[c] = xn[c].clamp(-max_tilt, max_tilt);
            }
            let rn = p.residual(&xn);
            if rn.norm() < r.norm() {
                x = xn;
                r = rn;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    let force_res = r.rows(0, 3).amax() * weight_n;
    let moment_res = r.rows(3, 3).amax() * weight_n * p.arm_m;
    if force_res > 1e-9 * weight_n || moment_res > 1e-9 * weight_n * p.arm_m {
        return Err(ModelError::NoTrim(format!(
            "no servo angles and attitude cancel the weight and every moment \
             (residual {force_res:.3e} N, {moment_res:.3e} N m)"
        )));
    }
    if let Some(j) = (0..nf).find(|&j| x[j] < -1e-9 * weight_n) {
        return Err(ModelError::NoTrim(format!(
            "motor {} would need negative thrust ({:.4} N)",
            p.thrust_of[j] + 1,
            x[j]
        )));
    }
    let (v, rpm, roll_rad, pitch_rad) = p.unpack(&x);
    let rho = env.air_density_kg_m3;
    Ok(Trim {
        thrust_n: v
            .motors
            .iter()
            .zip(&rpm)
            .map(|(m, r)| m.propeller.static_thrust_n(rho, *r))
            .collect(),
        rpm,
        force_residual_n: force_res,
        moment_residual_n_m: moment_res,
        tilt_deg: v.motors.iter().map(|m| m.tilt_deg()).collect(),
        solved_servos: true,
        roll_rad,
        pitch_rad,
    })
}
