//! The vehicle: a rigid body with any number of tiltable motors.

use glam::DVec3;

use crate::error::{finite, positive, ModelError};
use crate::names::{named_impls, Named};
use crate::propeller::Propeller;

/// Spin direction seen from above (looking down the body z axis).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Spin {
    /// Counter-clockwise seen from above, `s = +1`.
    Ccw,
    /// Clockwise seen from above, `s = -1`.
    Cw,
}

impl Spin {
    /// The sign `s` of MODEL.md: +1 counter-clockwise, -1 clockwise.
    pub fn sign(self) -> f64 {
        match self {
            Spin::Ccw => 1.0,
            Spin::Cw => -1.0,
        }
    }

    /// The other direction.
    pub fn reversed(self) -> Self {
        match self {
            Spin::Ccw => Spin::Cw,
            Spin::Cw => Spin::Ccw,
        }
    }

    /// `"cw"` or `"ccw"`, as in scenario files.
    pub fn as_str(self) -> &'static str {
        self.key()
    }
}

impl Named for Spin {
    const WHAT: &'static str = "spin";
    const ALL: &'static [Self] = &[Spin::Cw, Spin::Ccw];

    fn key(self) -> &'static str {
        match self {
            Spin::Ccw => "ccw",
            Spin::Cw => "cw",
        }
    }
}

named_impls!(Spin);

/// Tilts at or beyond this magnitude are rejected: `tan` grows without bound at 90 deg.
pub const MAX_TILT_DEG: f64 = 89.0;

/// One motor with its propeller.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// Hub position in the body frame, m.
    pub position_body_m: DVec3,
    /// Tilt about body x (`beta_x`, leans thrust toward +y when positive), rad.
    pub tilt_x_rad: f64,
    /// Tilt about body y (`beta_y`, leans thrust toward +x when positive), rad.
    pub tilt_y_rad: f64,
    /// Spin direction seen from above.
    pub spin: Spin,
    /// The propeller it turns.
    pub propeller: Propeller,
    /// Working, failed (speed 0) or stuck (held at a speed).
    pub state: MotorState,
    /// The tilt angle a servo sets, which trim may solve; None: fixed tilts.
    pub servo: Option<Servo>,
}

/// The tilt angle a servo moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Servo {
    /// `beta_x`: leans the thrust sideways (a tricopter's tail).
    BetaX,
    /// `beta_y`: leans the thrust forward and back.
    BetaY,
}

impl Named for Servo {
    const WHAT: &'static str = "servo";
    const ALL: &'static [Self] = &[Servo::BetaX, Servo::BetaY];

    fn key(self) -> &'static str {
        match self {
            Servo::BetaX => "beta_x",
            Servo::BetaY => "beta_y",
        }
    }
}

named_impls!(Servo);

/// What a motor does with its speed command.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum MotorState {
    /// Follows its command.
    #[default]
    Working,
    /// Stopped: speed 0 whatever the command, so no thrust and no torque.
    Failed,
    /// Held at this speed (rpm) whatever the command.
    Stuck { rpm: f64 },
}

impl MotorState {
    /// The speed the motor is driven at for a command of `command_rpm`.
    pub fn speed_rpm(self, command_rpm: f64) -> f64 {
        match self {
            MotorState::Working => command_rpm,
            MotorState::Failed => 0.0,
            MotorState::Stuck { rpm } => rpm,
        }
    }

    /// Whether the command reaches the motor (a controller can use it).
    pub fn is_working(self) -> bool {
        self == MotorState::Working
    }
}

impl Motor {
    /// Unit thrust direction in the body frame,
    /// `d = normalize(tan beta_y, tan beta_x, -1)` (MODEL.md, "Motors").
    pub fn thrust_dir_body(&self) -> DVec3 {
        thrust_dir_body(self.tilt_x_rad, self.tilt_y_rad)
    }

    /// Tilts as `[beta_x, beta_y]` in degrees.
    pub fn tilt_deg(&self) -> [f64; 2] {
        [self.tilt_x_rad.to_degrees(), self.tilt_y_rad.to_degrees()]
    }
}

/// `normalize(tan beta_y, tan beta_x, -1)`: the pyramid decomposition of the
/// paper's eqs. (18)-(19) with its signs made explicit.
pub fn thrust_dir_body(tilt_x_rad: f64, tilt_y_rad: f64) -> DVec3 {
    let v = DVec3::new(tilt_y_rad.tan(), tilt_x_rad.tan(), -1.0);
    v / v.length()
}

/// Air and gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    pub air_density_kg_m3: f64,
    pub gravity_m_s2: f64,
    /// Steady wind in the navigation frame, m/s (zero in the paper).
    pub wind_nav_m_s: DVec3,
}

impl Default for Environment {
    /// The paper's Table 1: rho = 1.225 kg/m^3, g = 9.81 m/s^2, no wind.
    fn default() -> Self {
        Self {
            air_density_kg_m3: 1.225,
            gravity_m_s2: 9.81,
            wind_nav_m_s: DVec3::ZERO,
        }
    }
}

/// Optional effects beyond the paper; all off in the paper presets. The
/// scenario file's `[options]` table and the app's options are this struct.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// First-order motor lag time constant, s (0 = the speed follows the command at once).
    pub motor_time_constant_s: f64,
    /// Linear body drag coefficient, N per (m/s), on the airspeed in body axes.
    pub drag_linear_n_per_m_s: f64,
    /// Quadratic body drag coefficient, N per (m/s)^2.
    pub drag_quadratic_n_per_m2_s2: f64,
    /// Rotor drag (the in-plane "H-force" of a rotor in edgewise flow): each
    /// motor adds `-c n v_perp` at its hub, with `n` its speed in rev/s and
    /// `v_perp` the hub's airspeed across the rotor axis; N per (m/s) per (rev/s).
    pub rotor_drag_n_per_m_s_per_rev_s: f64,
}

/// The rigid body and its motors.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    pub mass_kg: f64,
    /// Diagonal of the body inertia tensor about the centre of gravity, kg m^2.
    pub inertia_kg_m2: DVec3,
    /// Inertia of one motor's rotor and propeller about its axis, kg m^2.
    pub rotor_inertia_kg_m2: f64,
    pub motors: Vec<Motor>,
    pub options: Options,
}

/// The highest speed a stuck motor may be held at, rpm.
pub const MAX_STUCK_RPM: f64 = 100_000.0;

/// The most motors a vehicle may have; far above any real frame, it bounds work per step.
pub const MAX_MOTORS: usize = 64;

impl Vehicle {
    /// Whether each motor takes its command (not failed, not stuck).
    pub fn working(&self) -> Vec<bool> {
        self.motors.iter().map(|m| m.state.is_working()).collect()
    }

    /// Checks every field, naming the first bad one with its scenario key path.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("vehicle.mass_kg", self.mass_kg)?;
        for (k, v) in self.inertia_kg_m2.to_array().iter().enumerate() {
            positive(|| format!("vehicle.inertia_kg_m2[{k}]"), *v)?;
        }
        finite("vehicle.rotor_inertia_kg_m2", self.rotor_inertia_kg_m2)?;
        if self.rotor_inertia_kg_m2 < 0.0 {
            return Err(ModelError::invalid(
                "vehicle.rotor_inertia_kg_m2",
                "must not be negative",
            ));
        }
        if self.motors.is_empty() {
            return Err(ModelError::invalid(
                "motors",
                "a vehicle needs at least one motor",
            ));
        }
        if self.motors.len() > MAX_MOTORS {
            return Err(ModelError::invalid(
                "motors",
                format!("at most {MAX_MOTORS} motors, got {}", self.motors.len()),
            ));
        }
        for (i, m) in self.motors.iter().enumerate() {
            for (k, v) in m.position_body_m.to_array().iter().enumerate() {
                let x = finite(|| format!("motors[{i}].position_m[{k}]"), *v)?;
                if x.abs() > 100.0 {
                    return Err(ModelError::invalid(
                        format!("motors[{i}].position_m[{k}]"),
                        format!("must be within 100 m of the centre of gravity, got {x}"),
                    ));
                }
            }
            for (k, v) in [m.tilt_x_rad, m.tilt_y_rad].iter().enumerate() {
                let deg = finite(|| format!("motors[{i}].tilt_deg[{k}]"), *v)?.to_degrees();
                if deg.abs() > MAX_TILT_DEG {
                    return Err(ModelError::invalid(
                        format!("motors[{i}].tilt_deg[{k}]"),
                        format!("must be within +-{MAX_TILT_DEG} deg, got {deg}"),
                    ));
                }
            }
            positive(
                || format!("motors[{i}].propeller.diameter_m"),
                m.propeller.diameter_m,
            )?;
            if let MotorState::Stuck { rpm } = m.state {
                let r = finite(|| format!("motors[{i}].stuck_rpm"), rpm)?;
                if !(0.0..=MAX_STUCK_RPM).contains(&r) {
                    return Err(ModelError::invalid(
                        format!("motors[{i}].stuck_rpm"),
                        format!("must be within 0..{MAX_STUCK_RPM} rpm, got {r}"),
                    ));
                }
            }
        }
        let o = &self.options;
        for (name, v) in [
            ("options.motor_time_constant_s", o.motor_time_constant_s),
            ("options.drag_linear_n_per_m_s", o.drag_linear_n_per_m_s),
            (
                "options.drag_quadratic_n_per_m2_s2",
                o.drag_quadratic_n_per_m2_s2,
            ),
            (
                "options.rotor_drag_n_per_m_s_per_rev_s",
                o.rotor_drag_n_per_m_s_per_rev_s,
            ),
        ] {
            if !(finite(name, v)? >= 0.0) {
                return Err(ModelError::invalid(name, "must not be negative"));
            }
        }
        Ok(())
    }
}

impl Options {
    /// Whether every option is off (the paper's model).
    pub fn is_off(&self) -> bool {
        *self == Self::default()
    }
}

impl Environment {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("environment.air_density_kg_m3", self.air_density_kg_m3)?;
        finite("environment.gravity_m_s2", self.gravity_m_s2)?;
        if self.gravity_m_s2 < 0.0 {
            return Err(ModelError::invalid(
                "environment.gravity_m_s2",
                "must not be negative",
            ));
        }
        for (k, v) in self.wind_nav_m_s.to_array().iter().enumerate() {
            finite(|| format!("environment.wind_nav_m_s[{k}]"), *v)?;
        }
        Ok(())
    }
}
