//! The app's editable configuration: what the sliders set. It is plain data
//! (serde) so it can be saved, restored, shared and set from JavaScript, and it
//! turns into a physics [`Vehicle`] through one checked conversion.

use serde::{Deserialize, Serialize};

use crate::app::error::AppError;
use crate::app::wire::preset_or_custom;
use crate::physics::frames::VehiclePreset;
use crate::physics::presets::{Preset, MOTOR_LAYOUT, ROTOR_INERTIA_KG_M2};
use crate::physics::vehicle::{
    Environment, Motor, MotorState, Options, Servo, Spin, Vehicle, MAX_TILT_DEG,
};
use crate::physics::ModelError;

/// The most motors the app edits (scenario files keep up to 64).
pub const MAX_APP_MOTORS: usize = 16;
/// How far from the centre of gravity a motor may sit in the app, m.
pub const MAX_POSITION_M: f64 = 5.0;

/// One motor's settings, with the scenario file's key names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, try_from = "crate::app::wire::MotorWire")]
pub struct MotorConfig {
    /// Hub position from the centre of gravity, body axes (x forward, y right, z down), m.
    pub position_m: [f64; 3],
    /// `[beta_x, beta_y]`, deg (MODEL.md signs).
    pub tilt_deg: [f64; 2],
    /// Seen from above; `"cw"` or `"ccw"` in JSON.
    pub spin: Spin,
    /// Command offset from the base speed, rpm.
    pub delta_rpm: f64,
    /// Stopped: no thrust, no torque, whatever the command.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub failed: bool,
    /// Held at this speed, rpm, whatever the command.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stuck_rpm: Option<f64>,
    /// The tilt a servo sets, which trim solves (`"beta_x"` or `"beta_y"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo: Option<Servo>,
    /// The library table this motor turns (`apc-SIZE`; omitted in JSON for
    /// the paper's `apc-9x4.5mr`).
    #[serde(
        default = "default_propeller",
        skip_serializing_if = "is_default_propeller"
    )]
    pub propeller: String,
}

/// The paper's propeller, every preset's.
pub fn default_propeller() -> String {
    crate::formats::propeller_csv::APC_9X45MR_KEY.to_owned()
}

fn is_default_propeller(id: &String) -> bool {
    id == crate::formats::propeller_csv::APC_9X45MR_KEY
}

impl MotorConfig {
    /// The motor's state in the model.
    pub fn state(&self) -> MotorState {
        match (self.failed, self.stuck_rpm) {
            (true, _) => MotorState::Failed,
            (false, Some(rpm)) => MotorState::Stuck { rpm },
            (false, None) => MotorState::Working,
        }
    }

    /// The settings of a model motor (no command offset).
    pub fn from_motor(m: &Motor) -> Self {
        // Degrees to 1e-9 deg: 30 deg comes back as 30, not 29.999999999999996
        // (the model keeps radians), so a file's or a preset's angles read as written.
        let deg = |x: f64| (x * 1e9).round() / 1e9 + 0.0;
        Self {
            position_m: m.position_body_m.to_array(),
            tilt_deg: m.tilt_deg().map(deg),
            spin: m.spin,
            delta_rpm: 0.0,
            failed: m.state == MotorState::Failed,
            stuck_rpm: match m.state {
                MotorState::Stuck { rpm } => Some(rpm),
                _ => None,
            },
            servo: m.servo,
            propeller: m.propeller.name.clone(),
        }
    }
}

/// Everything the panels edit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, try_from = "crate::app::wire::LiveConfigWire")]
pub struct LiveConfig {
    /// The built-in vehicle these motors are, or None (`"custom"` in JSON).
    #[serde(with = "preset_or_custom")]
    pub preset: Option<VehiclePreset>,
    pub mass_kg: f64,
    pub inertia_kg_m2: [f64; 3],
    /// Common speed command, rpm.
    pub base_rpm: f64,
    pub motors: Vec<MotorConfig>,
    /// Effects beyond the paper (all off in the presets).
    #[serde(default, skip_serializing_if = "OptionsConfig::is_off")]
    pub options: OptionsConfig,
}

/// The options beyond the paper as the app edits them: the core's
/// [`Options`] and the steady wind (in the scenario file, the wind is under
/// `[environment]`); each is documented with its equation in the README.
/// In JSON one flat object: `{"motor_time_constant_s": 0.02, "wind_nav_m_s": [1, 0, 0]}`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct OptionsConfig {
    #[serde(flatten)]
    pub model: Options,
    /// Steady wind in navigation axes (NED), m/s.
    pub wind_nav_m_s: [f64; 3],
}

impl OptionsConfig {
    pub fn is_off(&self) -> bool {
        *self == Self::default()
    }
}

pub use crate::app::patch::{ConfigPatch, MotorPatch, PresetChoice};

impl LiveConfig {
    /// One of the paper's presets on the Table 1 vehicle, commands at zero
    /// (press Trim to hover).
    pub fn preset(p: Preset) -> Self {
        Self::vehicle_preset(VehiclePreset::Paper(p))
    }

    /// Any built-in vehicle, commands at zero.
    pub fn vehicle_preset(p: VehiclePreset) -> Self {
        let v = p.vehicle(&crate::formats::propeller_csv::apc_9x45mr());
        Self {
            preset: Some(p),
            ..Self::from_vehicle(&v)
        }
    }

    /// The settings of a model vehicle (commands at zero, options kept off).
    pub fn from_vehicle(v: &Vehicle) -> Self {
        Self {
            preset: None,
            mass_kg: v.mass_kg,
            inertia_kg_m2: v.inertia_kg_m2.to_array(),
            base_rpm: 0.0,
            motors: v.motors.iter().map(MotorConfig::from_motor).collect(),
            options: OptionsConfig::default(),
        }
    }

    /// Whether the motors sit on the paper's square layout, in its order.
    pub fn on_paper_layout(&self) -> bool {
        self.motors.len() == MOTOR_LAYOUT.len() && {
            let arm = self.motors[0].position_m[0].abs();
            self.motors.iter().zip(MOTOR_LAYOUT).all(|(m, (p, _))| {
                let want = [p[0] * arm, p[1] * arm, 0.0];
                (0..3).all(|k| (m.position_m[k] - want[k]).abs() <= 1e-9)
            })
        }
    }

    /// Chooses a preset. One of the paper's on the paper's layout sets its
    /// tilts and spins and keeps the rest (mass, inertia, arm, commands), as
    /// the paper changes only those; any other replaces the vehicle (motors,
    /// mass, inertia; commands at zero), the options kept.
    pub fn apply_preset(&mut self, p: VehiclePreset) {
        let fresh = Self::vehicle_preset(p);
        match p {
            VehiclePreset::Paper(_) if self.on_paper_layout() => {
                for (m, f) in self.motors.iter_mut().zip(fresh.motors) {
                    m.tilt_deg = f.tilt_deg;
                    m.spin = f.spin;
                    m.servo = None;
                }
            }
            _ => {
                let options = std::mem::take(&mut self.options);
                *self = Self { options, ..fresh };
            }
        }
        self.preset = Some(p);
    }

    /// After an edit: `custom` unless the geometry is a preset's. The
    /// paper's presets are their tilts and spins on the paper's layout at any
    /// arm; a frame is its positions, tilts, spins and servos (within 1e-9,
    /// so an imported geometry's rounding still counts).
    pub fn classify(&mut self) {
        let near = |a: f64, b: f64| (a - b).abs() <= 1e-9;
        // A servo's own angle is the trim's to set: it does not count.
        let free = |m: &MotorConfig, k: usize| {
            matches!(
                (m.servo, k),
                (Some(Servo::BetaX), 0) | (Some(Servo::BetaY), 1)
            )
        };
        let same = |a: &MotorConfig, b: &MotorConfig, positions: bool| {
            (0..2).all(|k| free(a, k) || near(a.tilt_deg[k], b.tilt_deg[k]))
                && a.spin == b.spin
                && a.servo == b.servo
                && a.propeller == b.propeller
                && (!positions || (0..3).all(|k| near(a.position_m[k], b.position_m[k])))
        };
        let on_paper = self.on_paper_layout();
        self.preset = VehiclePreset::all().into_iter().find(|&p| {
            let f = Self::vehicle_preset(p);
            let paper = p.paper().is_some();
            f.motors.len() == self.motors.len()
                && (!paper || on_paper)
                && f.motors
                    .iter()
                    .zip(&self.motors)
                    .all(|(a, b)| same(a, b, !paper))
        });
    }

    /// The preset's key, or `custom`.
    pub fn preset_key(&self) -> &'static str {
        self.preset.map_or("custom", VehiclePreset::key)
    }

    /// The farthest motor's distance from the centre of gravity, m.
    pub fn radius_m(&self) -> f64 {
        self.motors
            .iter()
            .map(|m| glam::DVec3::from_array(m.position_m).length())
            .fold(0.0, f64::max)
    }

    /// Scales every motor position so that the farthest sits `radius_m` away.
    pub fn set_radius_m(&mut self, radius_m: f64) {
        let now = self.radius_m();
        if now > 0.0 && radius_m.is_finite() {
            let k = radius_m / now;
            for m in &mut self.motors {
                for x in &mut m.position_m {
                    *x *= k;
                }
            }
        }
    }

    /// Per-motor speed commands, rpm.
    pub fn rpm_commands(&self) -> Vec<f64> {
        self.motors
            .iter()
            .map(|m| self.base_rpm + m.delta_rpm)
            .collect()
    }

    /// Sets the commands to speeds `rpm`: the base becomes their mean.
    pub fn set_rpm_commands(&mut self, rpm: &[f64]) {
        let n = rpm.len().min(self.motors.len());
        if n == 0 {
            return;
        }
        let mean = rpm[..n].iter().sum::<f64>() / n as f64;
        self.base_rpm = mean;
        for (m, r) in self.motors.iter_mut().zip(rpm) {
            m.delta_rpm = r - mean;
        }
    }

    /// The physics vehicle, every value checked (errors name the field).
    pub fn to_vehicle(&self) -> Result<Vehicle, ModelError> {
        if self.motors.is_empty() || self.motors.len() > MAX_APP_MOTORS {
            return Err(ModelError::invalid(
                "motors",
                format!(
                    "the app flies 1 to {MAX_APP_MOTORS} motors, got {}",
                    self.motors.len()
                ),
            ));
        }
        crate::physics::error::finite("base_rpm", self.base_rpm)?;
        let mut motors = Vec::new();
        for (i, m) in self.motors.iter().enumerate() {
            let prop = crate::formats::propeller_library::get(&m.propeller)
                .map_err(|e| ModelError::invalid(format!("motors[{i}].propeller"), e.message))?;
            for (k, x) in m.position_m.iter().enumerate() {
                let field = format!("motors[{i}].position_m[{k}]");
                let x = crate::physics::error::finite(&field, *x)?;
                if x.abs() > MAX_POSITION_M {
                    return Err(ModelError::invalid(
                        field,
                        format!("must be within +-{MAX_POSITION_M} m, got {x}"),
                    ));
                }
            }
            for k in 0..2 {
                let t = crate::physics::error::finite(
                    &format!("motors[{i}].tilt_deg[{k}]"),
                    m.tilt_deg[k],
                )?;
                if t.abs() > MAX_TILT_DEG {
                    return Err(ModelError::invalid(
                        format!("motors[{i}].tilt_deg[{k}]"),
                        format!("must be within +-{MAX_TILT_DEG} deg, got {t}"),
                    ));
                }
            }
            crate::physics::error::finite(&format!("motors[{i}].delta_rpm"), m.delta_rpm)?;
            if m.failed && m.stuck_rpm.is_some() {
                return Err(ModelError::invalid(
                    format!("motors[{i}].stuck_rpm"),
                    "a motor is failed or stuck, not both",
                ));
            }
            motors.push(Motor {
                position_body_m: glam::DVec3::from_array(m.position_m),
                tilt_x_rad: m.tilt_deg[0].to_radians(),
                tilt_y_rad: m.tilt_deg[1].to_radians(),
                spin: m.spin,
                propeller: prop,
                state: m.state(),
                servo: m.servo,
            });
        }
        let v = Vehicle {
            mass_kg: self.mass_kg,
            inertia_kg_m2: glam::DVec3::from_array(self.inertia_kg_m2),
            rotor_inertia_kg_m2: ROTOR_INERTIA_KG_M2,
            motors,
            options: self.options.model,
        };
        v.validate()?;
        Ok(v)
    }

    /// The environment: standard air and gravity, and the wind option (checked).
    pub fn to_environment(&self) -> Result<Environment, ModelError> {
        let env = Environment {
            wind_nav_m_s: glam::DVec3::from_array(self.options.wind_nav_m_s),
            ..Environment::default()
        };
        env.validate()?;
        for (k, w) in self.options.wind_nav_m_s.iter().enumerate() {
            if w.abs() > 100.0 {
                return Err(ModelError::invalid(
                    format!("options.wind_nav_m_s[{k}]"),
                    format!("must be within +-100 m/s, got {w}"),
                ));
            }
        }
        Ok(env)
    }

    /// A configuration from a scenario file: its vehicle as written (every
    /// motor's position, tilts, spin, state and servo, up to
    /// [`MAX_APP_MOTORS`]), options, wind and speeds. Every motor's
    /// propeller must be a shipped table at its own diameter.
    pub fn from_scenario(sc: &crate::physics::run::Scenario) -> Result<LiveConfig, AppError> {
        let v = &sc.vehicle;
        for (i, m) in v.motors.iter().enumerate() {
            let p = &m.propeller;
            let field = format!("motors[{i}].propeller");
            match crate::formats::propeller_library::entry(&p.name) {
                Some(e) if p.diameter_m.to_bits() != e.diameter_m.to_bits() => {
                    return Err(AppError::field(
                        format!("{field}.diameter_m"),
                        format!(
                            "the app flies `{}` at its own {} m, got {} m",
                            e.id, e.diameter_m, p.diameter_m
                        ),
                    ))
                }
                Some(_) => {}
                None => {
                    return Err(AppError::field(
                        field,
                        "the app flies the shipped tables (`data = \"apc-SIZE\"`), \
                         not a table file or constant coefficients",
                    ))
                }
            }
        }
        let mut config = LiveConfig::from_vehicle(v);
        config.options = OptionsConfig {
            model: v.options,
            wind_nav_m_s: sc.environment.wind_nav_m_s.to_array(),
        };
        config.to_vehicle()?;
        match &sc.run.base_rpm {
            crate::physics::run::BaseRpm::Values(r) => config.set_rpm_commands(r),
            crate::physics::run::BaseRpm::Trim => {
                let t = crate::physics::trim::trim(v, &sc.environment)
                    .map_err(|e| AppError::field("run.base_rpm", format!("\"trim\", but {e}")))?;
                config.set_rpm_commands(&t.rpm);
                for (m, tilt) in config.motors.iter_mut().zip(&t.tilt_deg) {
                    m.tilt_deg = *tilt;
                }
            }
        }
        config.classify();
        Ok(config)
    }
}
