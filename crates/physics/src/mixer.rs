//! The mixer: from a wanted body moment and total thrust to the motor speeds
//! that make it, allocated as the controller allocates
//! ([`crate::control`], step 4).
//!
//! About a trim with thrusts `f_trim` (which cancel every moment and carry
//! the weight `m g`), the wanted thrust of each motor is
//! `f = (T / m g) f_trim + P [0; L; M; N]`, with `P` the pseudo-inverse of
//! the [Fz; L; M; N] rows of the effectiveness matrix at the trim speeds
//! ([`crate::effectiveness::allocation`]). Each motor is limited to
//! thrusts between 0 and its static thrust at `max_rpm`; a motor whose
//! wanted thrust lies outside is clamped and flagged as saturated. Thrust
//! turns into speed through the static CT. The moment those speeds really
//! give is the full model's at the hover state (level, at rest, calm air),
//! not the linearisation's.
//!
//! `fraction` is the largest `s` in [0, 1] with
//! `0 <= f_trim + s (f - f_trim) <= f_max` for every motor: how much of the
//! whole request (the thrust change and the moment together, along the
//! straight line from trim in the linearisation) fits within the limits.
//! It is 1 exactly when no motor saturates; `fitted_rpm` are the speeds at
//! that `s`.

use glam::DVec3;

use crate::axes::Axis;
use crate::dynamics::State;
use crate::effectiveness::allocation;
use crate::error::{finite, positive, ModelError};
use crate::moments::moment_parts;
use crate::trim::rpm_for_static_thrust;
use crate::vehicle::{Environment, Vehicle};

/// What to mix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MixRequest {
    /// Wanted moment (L, M, N) about body x, y, z, N m.
    pub moment_body_n_m: DVec3,
    /// Wanted total thrust, N; `None` is the hover thrust `m g`.
    pub thrust_n: Option<f64>,
    /// Highest motor speed, rpm.
    pub max_rpm: f64,
}

/// The mixer's answer (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Mix {
    /// The trim speeds mixed about, rpm.
    pub trim_rpm: Vec<f64>,
    /// Each motor's speed, clamped to [0, max_rpm], rpm.
    pub rpm: Vec<f64>,
    /// Each motor's thrust the allocation wants (before clamping), N.
    pub wanted_thrust_n: Vec<f64>,
    /// Each motor's thrust after clamping, N.
    pub thrust_n: Vec<f64>,
    /// Whether each motor's wanted thrust was outside [0, thrust at max_rpm].
    pub saturated: Vec<bool>,
    /// How much of the request fits, in [0, 1].
    pub fraction: f64,
    /// The speeds at `trim + fraction * request`, rpm (all within limits).
    pub fitted_rpm: Vec<f64>,
    /// The moment `rpm` gives in the full model at hover, body, N m.
    pub moment_body_n_m: DVec3,
    /// The force `rpm` gives in the full model at hover, body, N.
    pub force_body_n: DVec3,
    /// The requested moment, N m, and total thrust, N.
    pub requested_moment_body_n_m: DVec3,
    pub requested_thrust_n: f64,
    /// Axes the motors cannot move on their own (their request is met only in the least-squares sense).
    pub uncontrollable: Vec<Axis>,
}

/// Mixes `request` about the trim speeds `trim_rpm` of `vehicle` in `env`.
/// Fails (naming the field) on a non-finite request, a non-positive
/// `max_rpm`, trim speeds of the wrong count or above `max_rpm`, or zero weight.
pub fn mix(
    vehicle: &Vehicle,
    env: &Environment,
    trim_rpm: &[f64],
    request: &MixRequest,
) -> Result<Mix, ModelError> {
    vehicle.validate()?;
    env.validate()?;
    let n = vehicle.motors.len();
    for (k, v) in request.moment_body_n_m.to_array().iter().enumerate() {
        finite(|| format!("mix.moment_n_m[{k}]"), *v)?;
    }
    let max_rpm = positive("mix.max_rpm", request.max_rpm)?;
    if trim_rpm.len() != n {
        return Err(ModelError::invalid(
            "mix.trim_rpm",
            format!("{n} motors but {} trim speeds", trim_rpm.len()),
        ));
    }
    let weight_n = vehicle.mass_kg * env.gravity_m_s2;
    if weight_n <= 0.0 {
        return Err(ModelError::invalid(
            "environment.gravity_m_s2",
            "the mixer scales the hover thrust m g, so it needs gravity above zero",
        ));
    }
    let thrust_total_n = match request.thrust_n {
        Some(t) => {
            if !(finite("mix.thrust_n", t)? >= 0.0) {
                return Err(ModelError::invalid("mix.thrust_n", "must not be negative"));
            }
            t
        }
        None => weight_n,
    };
    let rho = env.air_density_kg_m3;
    let mut f_trim = Vec::with_capacity(n);
    let mut f_max = Vec::with_capacity(n);
    for (i, (m, &r)) in vehicle.motors.iter().zip(trim_rpm).enumerate() {
        finite(|| format!("mix.trim_rpm[{i}]"), r)?;
        if r > max_rpm || r < 0.0 {
            return Err(ModelError::invalid(
                "mix.max_rpm",
                format!(
                    "motor {} hovers at {r:.0} rpm, outside 0..{max_rpm} rpm",
                    i + 1
                ),
            ));
        }
        f_trim.push(m.propeller.static_thrust_n(rho, r));
        f_max.push(m.propeller.static_thrust_n(rho, max_rpm));
    }

    let alloc = allocation(vehicle, trim_rpm);
    let d_moment = alloc.thrust_for_moment(request.moment_body_n_m.to_array());
    let scale = thrust_total_n / weight_n;
    let wanted: Vec<f64> = (0..n).map(|i| scale * f_trim[i] + d_moment[i]).collect();
    // Rounding of a request that just meets a limit is not a saturation.
    let tol = |i: usize| 1e-12 * f_max[i];
    let saturated: Vec<bool> = (0..n)
        .map(|i| wanted[i] < -tol(i) || wanted[i] > f_max[i] + tol(i))
        .collect();
    let thrust_n: Vec<f64> = (0..n).map(|i| wanted[i].clamp(0.0, f_max[i])).collect();
    let fraction = (0..n)
        .fold(1.0f64, |s, i| {
            let d = wanted[i] - f_trim[i];
            if wanted[i] > f_max[i] + tol(i) {
                s.min((f_max[i] - f_trim[i]) / d)
            } else if wanted[i] < -tol(i) {
                s.min(f_trim[i] / -d)
            } else {
                s
            }
        })
        .clamp(0.0, 1.0);
    let to_rpm = |i: usize, f: f64| {
        rpm_for_static_thrust(&vehicle.motors[i].propeller, rho, f.clamp(0.0, f_max[i]))
            .clamp(0.0, max_rpm)
    };
    let rpm: Vec<f64> = (0..n).map(|i| to_rpm(i, thrust_n[i])).collect();
    let fitted_rpm: Vec<f64> = (0..n)
        .map(|i| to_rpm(i, f_trim[i] + fraction * (wanted[i] - f_trim[i])))
        .collect();
    let calm = Environment {
        wind_nav_m_s: DVec3::ZERO,
        ..*env
    };
    let real = moment_parts(
        vehicle,
        &calm,
        &State::default(),
        &rpm,
        DVec3::ZERO,
        DVec3::ZERO,
    )?;
    Ok(Mix {
        trim_rpm: trim_rpm.to_vec(),
        rpm,
        wanted_thrust_n: wanted,
        thrust_n,
        saturated,
        fraction,
        fitted_rpm,
        moment_body_n_m: real.total_n_m,
        force_body_n: real.force_body_n,
        requested_moment_body_n_m: request.moment_body_n_m,
        requested_thrust_n: thrust_total_n,
        uncontrollable: alloc.uncontrollable,
    })
}
