//! Scenario files (TOML): a vehicle, its environment and a run with inputs.
//!
//! The file types mirror the TOML one to one and reject unknown keys; the
//! conversion to the model's types checks every value and names its key path.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::formats::FormatError;
use crate::physics::control::Gains;
use crate::physics::run::Scenario;
use crate::physics::vehicle::{Options, Spin};

mod convert;
mod propeller;
mod sequences;
pub use propeller::{propeller_from_file, propeller_to_file};
pub use sequences::{SequenceFile, SequenceTables, Table, MAX_SEQUENCES};

/// A `[[run.steps]]` row (see [`SequenceFile`]).
pub type StepFile = SequenceFile;

// ---------------------------------------------------------------- file types

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub vehicle: VehicleFile,
    #[serde(default)]
    pub environment: EnvironmentFile,
    pub propeller: PropellerFile,
    pub motors: Vec<MotorFile>,
    #[serde(default, skip_serializing_if = "Options::is_off")]
    pub options: Options,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialFile>,
    /// The stabilising controller's gains; present = the run flies under it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<Gains>,
    pub run: RunFile,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    pub mass_kg: f64,
    pub inertia_kg_m2: [f64; 3],
    pub rotor_inertia_kg_m2: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentFile {
    #[serde(default = "default_rho")]
    pub air_density_kg_m3: f64,
    #[serde(default = "default_g")]
    pub gravity_m_s2: f64,
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub wind_nav_m_s: [f64; 3],
}

fn default_rho() -> f64 {
    1.225
}
fn default_g() -> f64 {
    9.81
}
fn is_zero3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

impl Default for EnvironmentFile {
    fn default() -> Self {
        Self {
            air_density_kg_m3: default_rho(),
            gravity_m_s2: default_g(),
            wind_nav_m_s: [0.0; 3],
        }
    }
}

/// `data = "apc-9x4.5mr"` (shipped), `file = "path"` (PER3 `.dat` or CSV), or `ct` and `cp`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PropellerFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ct: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cp: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotorFile {
    pub position_m: [f64; 3],
    #[serde(default)]
    pub tilt_deg: [f64; 2],
    pub spin: Spin,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propeller: Option<PropellerFile>,
    /// The tilt angle a servo sets (`"beta_x"` or `"beta_y"`): trim solves it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo: Option<crate::physics::vehicle::Servo>,
    /// Failed from the start: speed 0, no thrust, no torque.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub failed: bool,
    /// Stuck from the start at this speed, rpm, whatever the command.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stuck_rpm: Option<f64>,
}

/// A timed motor failure under `[[run.failures]]`: from `start_s` motor
/// `motor` (1-based) is failed (`failed = true`), working again
/// (`failed = false`) or stuck (`stuck_rpm = 5200`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FailureFile {
    pub start_s: f64,
    pub motor: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failed: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stuck_rpm: Option<f64>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    #[serde(default)]
    pub position_nav_m: [f64; 3],
    #[serde(default)]
    pub velocity_nav_m_s: [f64; 3],
    /// Roll, pitch, yaw in degrees.
    #[serde(default)]
    pub euler_deg: [f64; 3],
    #[serde(default)]
    pub rate_body_rad_s: [f64; 3],
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum BaseRpmFile {
    Values(Vec<f64>),
    Word(String),
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    pub duration_s: f64,
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    pub base_rpm: BaseRpmFile,
    /// Steps: on every motor (`delta_rpm`), or on one motor or axis.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub doublets: Vec<SequenceFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub chirps: Vec<SequenceFile>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub disturbances: Vec<DisturbanceFile>,
    /// Controller setpoints (only with a `[controller]` table); overlapping ones add.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub setpoints: Vec<SetpointFile>,
    /// Motors that fail, stick or recover during the run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<FailureFile>,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SetpointFile {
    pub start_s: f64,
    pub duration_s: f64,
    #[serde(default)]
    pub roll_deg: f64,
    #[serde(default)]
    pub pitch_deg: f64,
    #[serde(default)]
    pub roll_rate_deg_s: f64,
    #[serde(default)]
    pub pitch_rate_deg_s: f64,
    #[serde(default)]
    pub yaw_rate_deg_s: f64,
    #[serde(default)]
    pub climb_m_s: f64,
}

fn default_dt() -> f64 {
    0.001
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceFile {
    pub start_s: f64,
    pub duration_s: f64,
    #[serde(default)]
    pub torque_body_n_m: [f64; 3],
    #[serde(default)]
    pub force_body_n: [f64; 3],
}

impl ScenarioFile {
    /// Parses TOML text, naming the key path of any error.
    pub fn from_toml(text: &str) -> Result<Self, FormatError> {
        crate::formats::text::from_toml(text, "scenario")
    }

    /// Writes TOML that [`ScenarioFile::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        // Serialising plain structs of numbers and strings cannot fail.
        toml::to_string(self).unwrap_or_else(|e| format!("# could not write TOML: {e}\n"))
    }
}

/// Reads and checks a scenario file; errors name the file and the key.
pub fn load(path: &Path) -> Result<Scenario, FormatError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| FormatError {
        file: Some(file.clone()),
        line: None,
        column: None,
        key: None,
        message: e.to_string(),
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| FormatError {
        file: Some(file.clone()),
        line: None,
        column: None,
        key: None,
        message: format!("not valid UTF-8 (byte {})", e.valid_up_to()),
    })?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    ScenarioFile::from_toml(text)
        .and_then(|f| f.to_scenario(Some(dir)))
        .map_err(|e| e.in_file(file))
}
