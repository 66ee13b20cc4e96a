//! `window.tiltlab.setConfig(json)`: a partial update of the configuration.

use serde::Deserialize;

use crate::app::config::{LiveConfig, MotorConfig, OptionsConfig};
use crate::app::error::AppError;
use crate::app::wire::preset_or_custom;
use crate::physics::frames::VehiclePreset;
use crate::physics::presets::Preset;
use crate::physics::vehicle::{Servo, Spin};

/// A preset, or `custom` (a configuration of no preset), as `setConfig` takes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresetChoice {
    Preset(VehiclePreset),
    Custom,
}

impl<'de> Deserialize<'de> for PresetChoice {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(preset_or_custom::deserialize(d)?.map_or(Self::Custom, Self::Preset))
    }
}

/// One motor of `setConfig({motors: [...]})`, with the scenario file's keys.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorPatch {
    pub position_m: [f64; 3],
    #[serde(default)]
    pub tilt_deg: [f64; 2],
    pub spin: Spin,
    #[serde(default)]
    pub failed: bool,
    #[serde(default)]
    pub stuck_rpm: Option<f64>,
    #[serde(default)]
    pub servo: Option<Servo>,
    /// A shipped table, `apc-SIZE` (default the paper's `apc-9x4.5mr`).
    #[serde(default)]
    pub propeller: Option<String>,
}

/// A partial update, as `window.tiltlab.setConfig(json)` takes it. Every
/// field is optional; unknown fields are refused.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigPatch {
    /// A preset's key (the paper's three or a frame), or `"custom"` (no change).
    pub preset: Option<PresetChoice>,
    /// Replaces every motor (commands at the base speed).
    pub motors: Option<Vec<MotorPatch>>,
    /// Every motor's propeller, a shipped table (`apc-SIZE`).
    pub propeller: Option<String>,
    /// Per-motor `[beta_x, beta_y]`, deg.
    pub tilt_deg: Option<Vec<[f64; 2]>>,
    /// Per-motor speed commands, rpm.
    pub rpm: Option<Vec<f64>>,
    pub base_rpm: Option<f64>,
    pub spin: Option<Vec<Spin>>,
    /// Per-motor: `true` fails the motor, `false` makes it work again (a
    /// stuck motor too).
    pub failed: Option<Vec<bool>>,
    pub mass_kg: Option<f64>,
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// The paper's arm (x and y offset of its motors), m: scales every
    /// position so that the farthest motor sits `arm_m sqrt 2` away.
    pub arm_m: Option<f64>,
    pub paused: Option<bool>,
    pub time_scale: Option<f64>,
    /// `true`: hold the trim speeds.
    pub trim: Option<bool>,
    /// `true`: fly under the stabilising controller; `false`: direct motor commands.
    pub stabilised: Option<bool>,
    /// Stick positions `[roll, pitch, yaw, throttle]`, each in -1..=1.
    pub sticks: Option<[f64; 4]>,
    /// Presets to fly beside this configuration (compare mode; replaces the ghosts, at most 2).
    pub compare: Option<Vec<Preset>>,
    /// Options beyond the paper (replaces them all).
    pub options: Option<OptionsConfig>,
    /// The input sequences (replaces the list), with the scenario file's
    /// tables and keys: `{"doublets": [{"axis": "yaw", "start_s": 0.5, ...}]}`.
    pub sequences: Option<crate::formats::scenario::SequenceTables>,
    /// `true`: fly the input sequences (after the rest of the patch).
    pub fly_sequences: Option<bool>,
    /// `true`: back to rest at the origin (after the rest of the patch).
    pub reset: Option<bool>,
}

impl ConfigPatch {
    /// Parses JSON, naming the field of any error.
    pub fn from_json(text: &str) -> Result<Self, AppError> {
        let mut de = serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." { "config".into() } else { path };
            AppError::field(field, e.into_inner().to_string())
        })
    }

    /// Applies the configuration part to `config` (a copy is checked by the caller).
    pub fn apply_to(&self, config: &mut LiveConfig) -> Result<(), AppError> {
        if let Some(PresetChoice::Preset(preset)) = self.preset {
            config.apply_preset(preset);
        }
        if let Some(motors) = &self.motors {
            let max = crate::app::config::MAX_APP_MOTORS;
            if motors.is_empty() || motors.len() > max {
                return Err(AppError::field(
                    "motors",
                    format!("needs 1 to {max} motors, got {}", motors.len()),
                ));
            }
            for (i, m) in motors.iter().enumerate() {
                if let Some(p) = &m.propeller {
                    check_propeller(&format!("motors[{i}].propeller"), p)?;
                }
            }
            config.motors = motors
                .iter()
                .map(|m| MotorConfig {
                    position_m: m.position_m,
                    tilt_deg: m.tilt_deg,
                    spin: m.spin,
                    delta_rpm: 0.0,
                    failed: m.failed,
                    stuck_rpm: m.stuck_rpm,
                    servo: m.servo,
                    propeller: m
                        .propeller
                        .clone()
                        .unwrap_or_else(crate::app::config::default_propeller),
                })
                .collect();
        }
        if let Some(p) = &self.propeller {
            check_propeller("propeller", p)?;
            for m in &mut config.motors {
                m.propeller.clone_from(p);
            }
        }
        let n = config.motors.len();
        let check_len = |field: &str, len: usize| {
            if len == n {
                Ok(())
            } else {
                Err(AppError::field(
                    field,
                    format!("needs {n} values, got {len}"),
                ))
            }
        };
        if let Some(t) = &self.tilt_deg {
            check_len("tilt_deg", t.len())?;
            for (m, t) in config.motors.iter_mut().zip(t) {
                m.tilt_deg = *t;
            }
        }
        if let Some(s) = &self.spin {
            check_len("spin", s.len())?;
            for (m, s) in config.motors.iter_mut().zip(s) {
                m.spin = *s;
            }
        }
        if let Some(f) = &self.failed {
            check_len("failed", f.len())?;
            // Either way the motor is no longer stuck: failed, or working again.
            for (m, f) in config.motors.iter_mut().zip(f) {
                m.failed = *f;
                m.stuck_rpm = None;
            }
        }
        if let Some(b) = self.base_rpm {
            config.base_rpm = b;
        }
        if let Some(r) = &self.rpm {
            check_len("rpm", r.len())?;
            for (k, x) in r.iter().enumerate() {
                if !x.is_finite() || *x < 0.0 || *x > 100_000.0 {
                    return Err(AppError::field(
                        format!("rpm[{k}]"),
                        format!("must be within 0..100000, got {x}"),
                    ));
                }
            }
            config.set_rpm_commands(r);
        }
        if let Some(m) = self.mass_kg {
            config.mass_kg = m;
        }
        if let Some(i) = self.inertia_kg_m2 {
            config.inertia_kg_m2 = i;
        }
        if let Some(a) = self.arm_m {
            if !(a.is_finite() && a > 0.0 && a <= 5.0) {
                return Err(AppError::field(
                    "arm_m",
                    format!("must be within 0..5 m, got {a}"),
                ));
            }
            config.set_radius_m(a * std::f64::consts::SQRT_2);
        }
        if let Some(o) = &self.options {
            config.options = o.clone();
            config.to_environment()?;
        }
        if self.tilt_deg.is_some()
            || self.spin.is_some()
            || self.motors.is_some()
            || self.arm_m.is_some()
        {
            config.classify();
        }
        if let Some(t) = self.time_scale {
            if !(0.1..=4.0).contains(&t) {
                return Err(AppError::field(
                    "time_scale",
                    format!("must be within 0.1..4, got {t}"),
                ));
            }
        }
        Ok(())
    }
}

impl LiveConfig {
    /// This configuration with the servo angles a trim solved as the servo
    /// motors' tilts (`None` when the trim solved no servo).
    pub fn with_solved_servos(&self, trim: &crate::physics::trim::Trim) -> Option<LiveConfig> {
        if !trim.solved_servos {
            return None;
        }
        let mut c = self.clone();
        for (m, tilt) in c.motors.iter_mut().zip(&trim.tilt_deg) {
            if m.servo.is_some() {
                m.tilt_deg = *tilt;
            }
        }
        Some(c)
    }
}

/// A propeller id must name a shipped table (`field` names it in the error).
fn check_propeller(field: &str, id: &str) -> Result<(), AppError> {
    if crate::formats::propeller_library::entry(id).is_some() {
        return Ok(());
    }
    Err(AppError::field(
        field,
        format!(
            "unknown propeller table `{}`; known: {}",
            id.chars().take(40).collect::<String>(),
            crate::formats::propeller_library::known_ids()
        ),
    ))
}
