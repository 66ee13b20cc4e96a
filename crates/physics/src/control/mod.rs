//! A stabilising controller: attitude and rate loops, with the motor
//! thrusts allocated through the control-effectiveness matrix.
//!
//! The paper could not fly its V-tail ("this configuration needs a special
//! control circuit"). This controller is that circuit, kept as small as a
//! flight controller's inner loops:
//!
//! 1. **Attitude loop** (attitude mode): the setpoint attitude is
//!    `q_sp = q(roll_sp, pitch_sp, psi_sp)`, with the heading `psi_sp`
//!    integrated from the yaw-rate setpoint. The tilt is corrected first (the
//!    reduced attitude: the shortest rotation taking the body z axis onto the
//!    setpoint's), and only the fraction `K_att,yaw / K_att,roll` of the
//!    remaining heading error is asked for, so yaw never takes from roll and
//!    pitch ([`prioritise_tilt`]). The error quaternion `q_e = q^-1 q_d`
//!    (shortest way round) gives the body-axis error vector `e = 2 vec(q_e)`
//!    (rad for small errors), and the rate setpoint is
//!    `w_sp = K_att e + [0, 0, r_sp]`, clamped to the rate limits.
//!    In rate mode the roll and pitch rates come from the setpoint directly.
//! 2. **Rate loop**: with `e_w = w_sp - w`, the wanted angular acceleration
//!    is `a = K_p e_w + K_i integral(e_w) - K_d dw/dt` (derivative on the
//!    measurement, so a setpoint step does not kick), and the wanted moment is
//!    `tau = I a + w x (I w)` (the rigid body's own gyroscopic term fed forward).
//! 3. **Climb loop**: with the climb rate `c = -v_down`, the wanted vertical
//!    acceleration is `a_up = K_c (c_sp - c) + K_ci integral(c_sp - c)`, and the
//!    collective is `T = m (g + a_up) / (cos(roll) cos(pitch))` (the tilt
//!    factor bounded below by 0.5).
//! 4. **Allocation**: `f = (T / m g) f_trim + P [0, tau]`, with `f_trim` the
//!    trim thrusts (which already cancel every moment, the V-tail's drag
//!    torques included) and `P` the pseudo-inverse of the [Fz; L; M; N] rows of
//!    the effectiveness matrix at trim ([`crate::effectiveness`]).
//!    **Saturation**: each motor's thrust is bounded by 0 and its static
//!    thrust at `max_rpm`. The collective is scaled back until it fits, and
//!    moved further (down near full throttle, up near zero) where that leaves
//!    room for the whole roll-and-pitch request; then the roll-and-pitch part
//!    is scaled by the largest factor in [0, 1] that keeps every motor within
//!    bounds, then the yaw part likewise, so attitude wins over collective and
//!    yaw, as in PX4's mixer. While an axis is cut back its integrator holds
//!    (anti-windup).
//! 5. Thrust to speed through the static CT: `rpm_i = 60 sqrt(f_i / (CT rho D^4))`.
//!
//! The controller runs once per simulation step, so a run stays deterministic.

use glam::{DQuat, DVec3};
use nalgebra::DMatrix;

use crate::dynamics::{euler_from_quat, quat_from_euler, State};
use crate::error::ModelError;
use crate::trim::{rpm_for_static_thrust, trim};
use crate::vehicle::{Environment, Vehicle};

mod gains;
pub use gains::{Gains, Mode, Setpoint, Sticks};

/// The default highest motor speed a controller may command, rpm.
pub const DEFAULT_MAX_RPM: f64 = 10_000.0;

/// How far the held heading may run ahead of the actual one, rad.
pub const MAX_HEADING_LEAD_RAD: f64 = 0.35;

/// What the last update did, for display.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Status {
    /// The rate setpoint, body, rad/s.
    pub rate_setpoint_body_rad_s: DVec3,
    /// The moment asked of the motors, body, N m.
    pub moment_body_n_m: DVec3,
    /// Collective thrust asked, N.
    pub collective_n: f64,
    /// The share of the roll-and-pitch and of the yaw request the motors could give (1 = all).
    pub roll_pitch_share: f64,
    pub yaw_share: f64,
}

/// The controller with its integrators.
#[derive(Clone, Debug)]
pub struct Controller {
    gains: Gains,
    mass_kg: f64,
    gravity_m_s2: f64,
    inertia_kg_m2: DVec3,
    rho_kg_m3: f64,
    propellers: Vec<crate::Propeller>,
    /// Trim thrust per motor, N.
    trim_thrust_n: Vec<f64>,
    /// Thrust at `max_rpm` per motor, N.
    max_thrust_n: Vec<f64>,
    /// Pseudo-inverse columns for L, M, N: thrust change per N m, one row per motor.
    alloc: Vec<[f64; 3]>,
    rate_integral: DVec3,
    climb_integral: f64,
    heading_rad: f64,
    last_rate: Option<DVec3>,
    status: Status,
    rpm: Vec<f64>,
}

impl Controller {
    /// A controller for `vehicle` in `env`: finds its trim and the allocation.
    /// Fails (naming `controller`) when the motors cannot move roll, pitch and
    /// yaw independently or the vehicle has no trim.
    pub fn new(vehicle: &Vehicle, env: &Environment, gains: Gains) -> Result<Self, ModelError> {
        gains.validate("controller")?;
        let t = trim(vehicle, env).map_err(|e| {
            ModelError::invalid("controller", format!("needs a trim to fly about: {e}"))
        })?;
        let rho = env.air_density_kg_m3;
        let a = crate::effectiveness::matrix(vehicle, &t.rpm);
        let n = vehicle.motors.len();
        let c = DMatrix::from_fn(4, n, |r, k| a[(r + 2, k)]);
        let svd = c.clone().svd(true, true);
        let tol = 1e-9 * svd.singular_values.max().max(1e-300);
        let pinv = svd
            .pseudo_inverse(tol)
            .map_err(|e| ModelError::invalid("controller", format!("allocation failed: {e}")))?;
        // Each axis must really be reachable on its own.
        let achieved = &c * &pinv;
        for (axis, name) in ["roll", "pitch", "yaw"].iter().enumerate() {
            let col = achieved.column(axis + 1);
            let ok = (0..4).all(|r| {
                let want = if r == axis + 1 { 1.0 } else { 0.0 };
                (col[r] - want).abs() < 1e-6
            });
            if !ok {
                return Err(ModelError::invalid(
                    "controller",
                    format!("the {} motors cannot make a {name} moment on its own (effectiveness rank below 4); change tilts, positions or spins", if vehicle.working().iter().all(|w| *w) { "" } else { "working " }),
                ));
            }
        }
        let max_thrust_n: Vec<f64> = vehicle
            .motors
            .iter()
            .map(|m| m.propeller.static_thrust_n(rho, gains.max_rpm))
            .collect();
        if let Some(i) = (0..n)
            .find(|&i| vehicle.motors[i].state.is_working() && t.thrust_n[i] > max_thrust_n[i])
        {
            return Err(ModelError::invalid(
                "controller.max_rpm",
                format!(
                    "motor {} needs {:.0} rpm to hover, above the limit of {} rpm",
                    i + 1,
                    t.rpm[i],
                    gains.max_rpm
                ),
            ));
        }
        // A failed or stuck motor's row is exactly zero (the pseudo-inverse
        // leaves rounding there, which would read as a motor at its limit).
        let alloc = (0..n)
            .map(|i| {
                if vehicle.motors[i].state.is_working() {
                    [pinv[(i, 1)], pinv[(i, 2)], pinv[(i, 3)]]
                } else {
                    [0.0; 3]
                }
            })
            .collect();
        Ok(Self {
            mass_kg: vehicle.mass_kg,
            gravity_m_s2: env.gravity_m_s2,
            inertia_kg_m2: vehicle.inertia_kg_m2,
            rho_kg_m3: rho,
            propellers: vehicle.motors.iter().map(|m| m.propeller.clone()).collect(),
            trim_thrust_n: t.thrust_n,
            max_thrust_n,
            alloc,
            rate_integral: DVec3::ZERO,
            climb_integral: 0.0,
            heading_rad: 0.0,
            last_rate: None,
            status: Status::default(),
            rpm: t.rpm,
            gains,
        })
    }

    /// Rebuilds the trim and allocation for `vehicle` (a motor failed,
    /// stuck or came back), keeping the integrators and the heading held.
    /// On an error nothing changes.
    pub fn reallocate(&mut self, vehicle: &Vehicle, env: &Environment) -> Result<(), ModelError> {
        let fresh = Self::new(vehicle, env, self.gains.clone())?;
        *self = Self {
            rate_integral: self.rate_integral,
            climb_integral: self.climb_integral,
            heading_rad: self.heading_rad,
            last_rate: self.last_rate,
            status: self.status,
            ..fresh
        };
        Ok(())
    }

    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// Replaces the gains (checked), keeping the integrators.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), ModelError> {
        gains.validate("controller")?;
        self.gains = gains;
        Ok(())
    }

    /// Clears the integrators and takes the current heading as the one to hold.
    pub fn reset(&mut self, state: &State) {
        self.rate_integral = DVec3::ZERO;
        self.climb_integral = 0.0;
        self.heading_rad = euler_from_quat(state.nav_from_body).yaw;
        self.last_rate = None;
    }

    /// The trim speeds the allocation works about, rpm.
    pub fn trim_rpm(&self) -> Vec<f64> {
        self.trim_thrust_n
            .iter()
            .zip(&self.propellers)
            .map(|(f, p)| rpm_for_static_thrust(p, self.rho_kg_m3, *f))
            .collect()
    }

    pub fn status(&self) -> &Status {
        &self.status
    }

    /// The heading being held, rad.
    pub fn heading_rad(&self) -> f64 {
        self.heading_rad
    }

    /// One control update over a step of `dt_s`: returns the motor speed commands, rpm.
    pub fn update(&mut self, state: &State, sp: &Setpoint, dt_s: f64) -> &[f64] {
        let g = &self.gains;
        let w = state.rate_body_rad_s;
        let q = state.nav_from_body;
        let clean = |x: f64| if x.is_finite() { x } else { 0.0 };
        let rate_limit = DVec3::from_array(g.max_rate_deg_s.map(f64::to_radians));
        let yaw_rate_sp = clean(sp.yaw_rate_rad_s).clamp(-rate_limit.z, rate_limit.z);

        // 1. Attitude loop.
        let mut rate_sp = match g.mode {
            Mode::Attitude => {
                let tilt = g.max_tilt_deg.to_radians();
                // The heading setpoint runs ahead of the vehicle by at most
                // MAX_HEADING_LEAD_RAD: a yaw the motors cannot follow then
                // never grows into a large error that would mix into roll
                // and pitch through the quaternion error.
                let yaw = euler_from_quat(q).yaw;
                let lead = wrap_pi(self.heading_rad + yaw_rate_sp * dt_s - yaw)
                    .clamp(-MAX_HEADING_LEAD_RAD, MAX_HEADING_LEAD_RAD);
                self.heading_rad = wrap_pi(yaw + lead);
                let q_sp = quat_from_euler(
                    clean(sp.roll_rad).clamp(-tilt, tilt),
                    clean(sp.pitch_rad).clamp(-tilt, tilt),
                    self.heading_rad,
                );
                let att = g.attitude_p_per_s;
                let yaw_weight = if att[0] > 0.0 {
                    (att[2] / att[0]).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let qd = prioritise_tilt(q, q_sp, yaw_weight);
                let mut qe: DQuat = q.inverse() * qd;
                if qe.w < 0.0 {
                    qe = -qe;
                }
                let e = 2.0 * DVec3::new(qe.x, qe.y, qe.z);
                DVec3::from_array(g.attitude_p_per_s) * e + DVec3::new(0.0, 0.0, yaw_rate_sp)
            }
            Mode::Rate => {
                self.heading_rad = euler_from_quat(q).yaw;
                DVec3::new(
                    clean(sp.roll_rate_rad_s),
                    clean(sp.pitch_rate_rad_s),
                    yaw_rate_sp,
                )
            }
        };
        rate_sp = rate_sp.clamp(-rate_limit, rate_limit);

        // 2. Rate loop.
        let e_w = rate_sp - w;
        let d_rate = match self.last_rate {
            Some(last) if dt_s > 0.0 => (w - last) / dt_s,
            _ => DVec3::ZERO,
        };
        self.last_rate = Some(w);
        let accel = DVec3::from_array(g.rate_p_per_s) * e_w
            + DVec3::from_array(g.rate_i_per_s2) * self.rate_integral
            - DVec3::from_array(g.rate_d) * d_rate;
        let inertia = self.inertia_kg_m2;
        let tau = inertia * accel + w.cross(inertia * w);

        // 3. Climb loop.
        let climb = -state.velocity_nav_m_s.z;
        let climb_sp = clean(sp.climb_m_s).clamp(-g.max_climb_m_s, g.max_climb_m_s);
        let e_c = climb_sp - climb;
        let a_up = g.climb_p_per_s * e_c + g.climb_i_per_s2 * self.climb_integral;
        let eul = euler_from_quat(q);
        let tilt_factor = (eul.roll.cos() * eul.pitch.cos()).max(0.5);
        let weight_n = self.mass_kg * self.gravity_m_s2;
        let collective_n = (self.mass_kg * (self.gravity_m_s2 + a_up) / tilt_factor).max(0.0);

        // 4. Allocation with saturation: collective, then roll and pitch, then yaw.
        let n = self.trim_thrust_n.len();
        let mut scale = if weight_n > 0.0 {
            collective_n / weight_n
        } else {
            1.0
        };
        for i in 0..n {
            if self.trim_thrust_n[i] > 0.0 {
                scale = scale.min(self.max_thrust_n[i] / self.trim_thrust_n[i]);
            }
        }
        let d_rp: Vec<f64> = self
            .alloc
            .iter()
            .map(|a| a[0] * tau.x + a[1] * tau.y)
            .collect();
        // Roll and pitch before the collective: near full (or zero) throttle
        // the collective moves just enough to leave room for the whole
        // roll-and-pitch request, where some collective can.
        let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
        for i in 0..n {
            let t = self.trim_thrust_n[i];
            if t > 0.0 {
                hi = hi.min((self.max_thrust_n[i] - d_rp[i]) / t);
                lo = lo.max(-d_rp[i] / t);
            }
        }
        if lo <= hi {
            scale = scale.clamp(lo, hi);
        }
        let mut f: Vec<f64> = self.trim_thrust_n.iter().map(|t| t * scale).collect();
        let d_y: Vec<f64> = self.alloc.iter().map(|a| a[2] * tau.z).collect();
        let s_rp = reach(&f, &d_rp, &self.max_thrust_n);
        for i in 0..n {
            f[i] += s_rp * d_rp[i];
        }
        let s_y = reach(&f, &d_y, &self.max_thrust_n);
        for i in 0..n {
            f[i] = (f[i] + s_y * d_y[i]).clamp(0.0, self.max_thrust_n[i]);
        }

        // Integrate only the axes that were not cut back (anti-windup).
        if dt_s > 0.0 {
            let mut di = e_w * dt_s;
            if s_rp < 1.0 {
                di.x = 0.0;
                di.y = 0.0;
            }
            if s_y < 1.0 {
                di.z = 0.0;
            }
            self.rate_integral =
                (self.rate_integral + di).clamp(DVec3::splat(-1.0), DVec3::splat(1.0));
            if scale * weight_n >= collective_n - 1e-12 {
                self.climb_integral = (self.climb_integral + e_c * dt_s).clamp(-10.0, 10.0);
            }
        }
        self.status = Status {
            rate_setpoint_body_rad_s: rate_sp,
            moment_body_n_m: tau,
            collective_n,
            roll_pitch_share: s_rp,
            yaw_share: s_y,
        };

        // 5. Thrust to speed.
        for i in 0..n {
            self.rpm[i] = rpm_for_static_thrust(&self.propellers[i], self.rho_kg_m3, f[i]);
        }
        &self.rpm
    }
}

/// The largest `t` in [0, 1] with `0 <= f + t d <= max` for every motor
/// (`f` itself is within bounds).
fn reach(f: &[f64], d: &[f64], max: &[f64]) -> f64 {
    let mut t: f64 = 1.0;
    for i in 0..f.len() {
        if d[i] > 1e-15 {
            t = t.min((max[i] - f[i]) / d[i]);
        } else if d[i] < -1e-15 {
            t = t.min(f[i] / -d[i]);
        }
    }
    // Rounding when a bound was met exactly (the collective moved to leave
    // just enough room) is not a saturation.
    if t > 1.0 - 1e-9 {
        1.0
    } else {
        t.max(0.0)
    }
}

/// The setpoint attitude with the tilt correction first (Brescianini's
/// reduced attitude, as PX4 does it): the shortest rotation that brings the
/// body z axis onto the setpoint's, then only `yaw_weight` of the remaining
/// rotation about that axis. A large heading error then never takes from roll
/// and pitch, and yaw is corrected at its own (usually lower) gain.
fn prioritise_tilt(q: DQuat, q_sp: DQuat, yaw_weight: f64) -> DQuat {
    let z = q * DVec3::Z;
    let z_sp = q_sp * DVec3::Z;
    let red = DQuat::from_rotation_arc(z.normalize(), z_sp.normalize()) * q;
    if !red.is_finite() {
        return q_sp;
    }
    let mut mix = red.inverse() * q_sp;
    if mix.w < 0.0 {
        mix = -mix;
    }
    // `mix` is a rotation about body z only (up to rounding).
    let w = mix.w.clamp(-1.0, 1.0);
    let zc = mix.z.clamp(-1.0, 1.0);
    let half = yaw_weight * zc.atan2(w);
    (red * DQuat::from_xyzw(0.0, 0.0, half.sin(), half.cos())).normalize()
}

fn wrap_pi(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = (a + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI;
    if w.is_finite() {
        w
    } else {
        0.0
    }
}
