//! The configuration as share links, saved sessions and `setConfig` carry
//! it, with what older links left out filled in: motors without positions
//! (the paper's square layout at the link's `arm_m`), the options as one
//! flat object, the preset as a key or `"custom"`.

use serde::Deserialize;

use crate::app::config::{LiveConfig, MotorConfig, OptionsConfig};
use crate::physics::frames::VehiclePreset;
use crate::physics::presets::{ARM_M, MOTOR_LAYOUT};
use crate::physics::vehicle::{Options, Servo, Spin};

/// A motor as links and sessions carry it: links made before positions
/// were editable have none (the paper's layout at the link's `arm_m`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MotorWire {
    // Read as the bare array it is written as (RON, eframe's session
    // format, wants `Some(..)` around an `Option`).
    #[serde(default, deserialize_with = "present")]
    position_m: Option<[f64; 3]>,
    tilt_deg: [f64; 2],
    spin: Spin,
    #[serde(default)]
    delta_rpm: f64,
    #[serde(default)]
    failed: bool,
    #[serde(default)]
    stuck_rpm: Option<f64>,
    #[serde(default)]
    servo: Option<Servo>,
    #[serde(default = "crate::app::config::default_propeller")]
    propeller: String,
}

/// Marks a motor read without a position (filled in from the layout by [`LiveConfig`]).
const NO_POSITION: f64 = f64::MAX;

impl TryFrom<MotorWire> for MotorConfig {
    type Error = String;
    fn try_from(w: MotorWire) -> Result<Self, String> {
        Ok(Self {
            position_m: w.position_m.unwrap_or([NO_POSITION; 3]),
            tilt_deg: w.tilt_deg,
            spin: w.spin,
            delta_rpm: w.delta_rpm,
            failed: w.failed,
            stuck_rpm: w.stuck_rpm,
            servo: w.servo,
            propeller: w.propeller,
        })
    }
}

/// A configuration as links and sessions carry it: older ones give `arm_m`
/// and motors without positions (the paper's square layout at that arm).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LiveConfigWire {
    #[serde(with = "preset_or_custom")]
    preset: Option<VehiclePreset>,
    mass_kg: f64,
    inertia_kg_m2: [f64; 3],
    #[serde(default)]
    arm_m: Option<f64>,
    base_rpm: f64,
    motors: Vec<MotorConfig>,
    #[serde(default)]
    options: OptionsConfig,
}

impl TryFrom<LiveConfigWire> for LiveConfig {
    type Error = String;
    fn try_from(w: LiveConfigWire) -> Result<Self, String> {
        let arm = w.arm_m.unwrap_or(ARM_M);
        let mut motors = w.motors;
        for (i, m) in motors.iter_mut().enumerate() {
            if m.position_m[0].to_bits() == NO_POSITION.to_bits() {
                let Some((p, _)) = MOTOR_LAYOUT.get(i) else {
                    return Err(format!(
                        "motors[{i}].position_m: needed beyond the paper's four motors"
                    ));
                };
                m.position_m = [p[0] * arm, p[1] * arm, 0.0];
            }
        }
        Ok(Self {
            preset: w.preset,
            mass_kg: w.mass_kg,
            inertia_kg_m2: w.inertia_kg_m2,
            base_rpm: w.base_rpm,
            motors,
            options: w.options,
        })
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

/// `preset` in JSON: a preset's key, or `"custom"` for none.
pub(crate) mod preset_or_custom {
    use serde::{Deserialize, Deserializer, Serializer};

    use crate::physics::frames::VehiclePreset;

    const CUSTOM: &str = "custom";

    pub fn serialize<S: Serializer>(p: &Option<VehiclePreset>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(p.map_or(CUSTOM, VehiclePreset::key))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<VehiclePreset>, D::Error> {
        let key = std::borrow::Cow::<'de, str>::deserialize(d)?;
        if key == CUSTOM {
            return Ok(None);
        }
        key.parse()
            .map(Some)
            .map_err(|e| serde::de::Error::custom(format!("{e} or \"{CUSTOM}\"")))
    }
}

/// A value that is there (its key given): `Some` of it.
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(d).map(Some)
}
