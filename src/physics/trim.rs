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

use nalgebra::DVector;

use crate::physics::dynamics::{Held, Model, MotorOutput};
use crate::physics::error::ModelError;
use crate::physics::propeller::Propeller;
use crate::physics::vehicle::{Environment, Vehicle};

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
}

/// Residual tolerance relative to the weight (force) and weight x arm (moment).
const RELATIVE_TOLERANCE: f64 = 1e-9;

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

/// Finds the trim of `vehicle` in `env`.
pub fn trim(vehicle: &Vehicle, env: &Environment) -> Result<Trim, ModelError> {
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

    // Start with k_i at a typical hover speed.
    let mut rpm: Vec<f64> = vehicle
        .motors
        .iter()
        .map(|m| rpm_for_static_thrust(&m.propeller, rho, weight_n / n as f64))
        .collect();
    let mut thrust = vec![0.0; n];
    for _ in 0..50 {
        let a = crate::physics::effectiveness::matrix(vehicle, &rpm);
        let svd = a.clone().svd(true, true);
        let f = svd
            .solve(&target, 1e-12)
            .map_err(|e| ModelError::NoTrim(format!("linear solve failed: {e}")))?;
        let residual = &a * &f - &target;
        let force_res = residual.rows(0, 3).amax();
        let moment_res = residual.rows(3, 3).amax();
        if force_res > 1e-6 * weight_n || moment_res > 1e-6 * weight_n * arm_m {
            return Err(ModelError::NoTrim(format!(
                "the motors cannot cancel the weight and every moment at once \
                 (least-squares residual {force_res:.3e} N, {moment_res:.3e} N m); \
                 change tilts, positions or spins"
            )));
        }
        if let Some(i) = (0..n).find(|&i| f[i] < -1e-9 * weight_n) {
            return Err(ModelError::NoTrim(format!(
                "motor {} would need negative thrust ({:.4} N)",
                i + 1,
                f[i]
            )));
        }
        let next: Vec<f64> = vehicle
            .motors
            .iter()
            .enumerate()
            .map(|(i, m)| rpm_for_static_thrust(&m.propeller, rho, f[i].max(0.0)))
            .collect();
        let settled = next
            .iter()
            .zip(&rpm)
            .all(|(a, b)| (a - b).abs() <= 1e-10 * a.abs().max(1.0));
        rpm = next;
        thrust = f.iter().copied().collect();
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
    })
}
