//! The app's editable configuration: what the sliders set. It is plain data
//! (serde) so it can be saved, restored, shared and set from JavaScript, and it
//! turns into a physics [`Vehicle`] through one checked conversion.

use serde::{Deserialize, Serialize};

use crate::app::error::AppError;
use crate::physics::presets::{
    Preset, ARM_M, INERTIA_KG_M2, MASS_KG, MOTOR_LAYOUT, ROTOR_INERTIA_KG_M2,
};
use crate::physics::vehicle::{Environment, Motor, Options, Spin, Vehicle, MAX_TILT_DEG};
use crate::physics::ModelError;

/// One motor's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    /// `[beta_x, beta_y]`, deg (MODEL.md signs).
    pub tilt_deg: [f64; 2],
    /// Seen from above; `"cw"` or `"ccw"` in JSON.
    pub spin: Spin,
    /// Command offset from the base speed, rpm.
    pub delta_rpm: f64,
}

/// Everything the panels edit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiveConfig {
    /// The preset whose tilts and spins these are, or None (`"custom"` in JSON).
    #[serde(with = "preset_or_custom")]
    pub preset: Option<Preset>,
    pub mass_kg: f64,
    pub inertia_kg_m2: [f64; 3],
    /// Arm length in x and in y, m (motor i sits at the paper's layout times this).
    pub arm_m: f64,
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

impl<'de> Deserialize<'de> for OptionsConfig {
    /// The wind, then every other key read as [`Options`] (which refuses
    /// unknown keys, naming them).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Value {
            Number(f64),
            Vector([f64; 3]),
        }
        let map = std::collections::BTreeMap::<String, Value>::deserialize(d)?;
        let mut wind_nav_m_s = [0.0; 3];
        let mut rest = Vec::new();
        for (key, value) in map {
            match (key.as_str(), value) {
                ("wind_nav_m_s", Value::Vector(w)) => wind_nav_m_s = w,
                ("wind_nav_m_s", Value::Number(_)) => {
                    return Err(D::Error::custom(
                        "wind_nav_m_s: expected [north, east, down] in m/s",
                    ))
                }
                (_, Value::Number(x)) => rest.push((key, x)),
                (_, Value::Vector(_)) => {
                    return Err(D::Error::custom(format!("{key}: expected a number")))
                }
            }
        }
        let model = Options::deserialize(serde::de::value::MapDeserializer::<
            _,
            serde::de::value::Error,
        >::new(rest.into_iter()))
        .map_err(D::Error::custom)?;
        Ok(Self {
            model,
            wind_nav_m_s,
        })
    }
}

/// A preset, or `custom` (a configuration of no preset), as `setConfig` takes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresetChoice {
    Preset(Preset),
    Custom,
}

impl<'de> Deserialize<'de> for PresetChoice {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(preset_or_custom::deserialize(d)?.map_or(Self::Custom, Self::Preset))
    }
}

/// `preset` in JSON: a preset's key, or `"custom"` for none.
mod preset_or_custom {
    use serde::{Deserialize, Deserializer, Serializer};

    use crate::physics::presets::Preset;

    const CUSTOM: &str = "custom";

    pub fn serialize<S: Serializer>(p: &Option<Preset>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(p.map_or(CUSTOM, Preset::key))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Preset>, D::Error> {
        let key = std::borrow::Cow::<'de, str>::deserialize(d)?;
        if key == CUSTOM {
            return Ok(None);
        }
        key.parse()
            .map(Some)
            .map_err(|e| serde::de::Error::custom(format!("{e} or \"{CUSTOM}\"")))
    }
}

impl LiveConfig {
    /// A preset on the Table 1 vehicle, commands at zero (press Trim to hover).
    pub fn preset(p: Preset) -> Self {
        let tilts = p.tilts_deg();
        Self {
            preset: Some(p),
            mass_kg: MASS_KG,
            inertia_kg_m2: INERTIA_KG_M2,
            arm_m: ARM_M,
            base_rpm: 0.0,
            motors: MOTOR_LAYOUT
                .iter()
                .zip(tilts)
                .map(|(&(_, spin), tilt_deg)| MotorConfig {
                    tilt_deg,
                    spin,
                    delta_rpm: 0.0,
                })
                .collect(),
            options: OptionsConfig::default(),
        }
    }

    /// Sets tilts and spins to a preset's, keeping mass, inertia and commands.
    pub fn apply_preset(&mut self, p: Preset) {
        let fresh = Self::preset(p);
        for (m, f) in self.motors.iter_mut().zip(fresh.motors) {
            m.tilt_deg = f.tilt_deg;
            m.spin = f.spin;
        }
        self.preset = Some(p);
    }

    /// After an edit: `custom` unless the tilts (within 1e-9 deg, so an
    /// imported geometry's rounding still counts) and spins equal a preset's.
    pub fn classify(&mut self) {
        self.preset = Preset::ALL.into_iter().find(|&p| {
            let f = Self::preset(p);
            f.motors.iter().zip(&self.motors).all(|(a, b)| {
                (0..2).all(|k| (a.tilt_deg[k] - b.tilt_deg[k]).abs() <= 1e-9) && a.spin == b.spin
            })
        });
    }

    /// The preset's key, or `custom`.
    pub fn preset_key(&self) -> &'static str {
        self.preset.map_or("custom", Preset::key)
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
        if self.motors.len() != MOTOR_LAYOUT.len() {
            return Err(ModelError::invalid(
                "motors",
                format!(
                    "the app flies {} motors, got {}",
                    MOTOR_LAYOUT.len(),
                    self.motors.len()
                ),
            ));
        }
        crate::physics::error::positive("arm_m", self.arm_m)?;
        if self.arm_m > 5.0 {
            return Err(ModelError::invalid(
                "arm_m",
                format!("must be at most 5 m, got {}", self.arm_m),
            ));
        }
        crate::physics::error::finite("base_rpm", self.base_rpm)?;
        let prop = crate::formats::propeller_csv::apc_9x45mr();
        let mut motors = Vec::new();
        for (i, (m, &(p, _))) in self.motors.iter().zip(MOTOR_LAYOUT.iter()).enumerate() {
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
            motors.push(Motor {
                position_body_m: glam::DVec3::new(p[0] * self.arm_m, p[1] * self.arm_m, 0.0),
                tilt_x_rad: m.tilt_deg[0].to_radians(),
                tilt_y_rad: m.tilt_deg[1].to_radians(),
                spin: m.spin,
                propeller: prop.clone(),
                state: crate::physics::MotorState::Working,
                servo: None,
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
}

/// A partial update, as `window.tiltlab.setConfig(json)` takes it. Every
/// field is optional; unknown fields are refused.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigPatch {
    /// A preset's key (its tilts and spins), or `"custom"` (no change).
    pub preset: Option<PresetChoice>,
    /// Per-motor `[beta_x, beta_y]`, deg.
    pub tilt_deg: Option<Vec<[f64; 2]>>,
    /// Per-motor speed commands, rpm.
    pub rpm: Option<Vec<f64>>,
    pub base_rpm: Option<f64>,
    pub spin: Option<Vec<Spin>>,
    pub mass_kg: Option<f64>,
    pub inertia_kg_m2: Option<[f64; 3]>,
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
        if let Some(PresetChoice::Preset(preset)) = self.preset {
            config.apply_preset(preset);
        }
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
            config.arm_m = a;
        }
        if let Some(o) = &self.options {
            config.options = o.clone();
            config.to_environment()?;
        }
        if self.tilt_deg.is_some() || self.spin.is_some() {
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
    /// A configuration from a scenario file, when the app can fly it
    /// (four motors on the paper's layout, any tilts, spins and speeds).
    pub fn from_scenario(sc: &crate::physics::run::Scenario) -> Result<LiveConfig, AppError> {
        let v = &sc.vehicle;
        let arm = crate::physics::presets::paper_layout_arm_m(v)?;
        let mut config = LiveConfig::preset(Preset::Normal);
        config.mass_kg = v.mass_kg;
        config.inertia_kg_m2 = v.inertia_kg_m2.to_array();
        config.arm_m = arm;
        for (c, m) in config.motors.iter_mut().zip(&v.motors) {
            c.tilt_deg = m.tilt_deg();
            c.spin = m.spin;
        }
        config.options = OptionsConfig {
            model: v.options,
            wind_nav_m_s: sc.environment.wind_nav_m_s.to_array(),
        };
        match &sc.run.base_rpm {
            crate::physics::run::BaseRpm::Values(r) => config.set_rpm_commands(r),
            crate::physics::run::BaseRpm::Trim => {
                let t = crate::physics::trim::trim(v, &sc.environment)
                    .map_err(|e| AppError::field("run.base_rpm", format!("\"trim\", but {e}")))?;
                config.set_rpm_commands(&t.rpm);
            }
        }
        config.classify();
        config.to_vehicle()?;
        Ok(config)
    }
}
