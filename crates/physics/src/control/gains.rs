//! What the controller is told: its mode and gains (checked by name), the
//! setpoint, and the pilot's sticks.

use serde::{Deserialize, Serialize};

use crate::control::DEFAULT_MAX_RPM;
use crate::error::{finite, ModelError};

/// How the sticks are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Roll and pitch sticks command angles; the vehicle levels itself when released.
    #[default]
    Attitude,
    /// Roll and pitch sticks command body rates (acro); released, it holds its attitude.
    Rate,
}

/// The controller's gains and limits. Every field is editable in the app and
/// in a scenario's `[controller]` table; all are per axis (roll, pitch, yaw).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    pub mode: Mode,
    /// Attitude loop: rate setpoint per radian of attitude error, 1/s.
    pub attitude_p_per_s: [f64; 3],
    /// Rate loop, proportional: angular acceleration per rad/s of rate error, 1/s.
    pub rate_p_per_s: [f64; 3],
    /// Rate loop, integral: angular acceleration per rad of integrated rate error, 1/s^2.
    pub rate_i_per_s2: [f64; 3],
    /// Rate loop, derivative on the measured rate (angular acceleration per rad/s^2), s^0.
    pub rate_d: [f64; 3],
    /// Climb loop, proportional: vertical acceleration per m/s of climb-rate error, 1/s.
    pub climb_p_per_s: f64,
    /// Climb loop, integral, 1/s^2.
    pub climb_i_per_s2: f64,
    /// Largest roll and pitch setpoint in attitude mode, deg.
    pub max_tilt_deg: f64,
    /// Largest rate setpoint per axis, deg/s (also what a full stick asks in rate mode).
    pub max_rate_deg_s: [f64; 3],
    /// Largest climb or sink rate a full throttle stick asks, m/s.
    pub max_climb_m_s: f64,
    /// Highest motor speed the allocation may use, rpm.
    pub max_rpm: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            mode: Mode::Attitude,
            attitude_p_per_s: [6.0, 6.0, 3.0],
            rate_p_per_s: [25.0, 25.0, 12.0],
            rate_i_per_s2: [40.0, 40.0, 10.0],
            rate_d: [0.0, 0.0, 0.0],
            climb_p_per_s: 3.0,
            climb_i_per_s2: 1.0,
            max_tilt_deg: 30.0,
            max_rate_deg_s: [220.0, 220.0, 120.0],
            max_climb_m_s: 2.0,
            max_rpm: DEFAULT_MAX_RPM,
        }
    }
}

impl Gains {
    /// Checks every gain and limit; errors name the key under `prefix` (e.g. `controller`).
    pub fn validate(&self, prefix: &str) -> Result<(), ModelError> {
        let non_negative = |name: &str, v: f64| -> Result<(), ModelError> {
            let field = format!("{prefix}.{name}");
            finite(&field, v)?;
            if v < 0.0 {
                return Err(ModelError::invalid(
                    field,
                    format!("must not be negative, got {v}"),
                ));
            }
            if v > 1.0e6 {
                return Err(ModelError::invalid(
                    field,
                    format!("must be at most 1e6, got {v}"),
                ));
            }
            Ok(())
        };
        for (name, v) in [
            ("attitude_p_per_s", self.attitude_p_per_s),
            ("rate_p_per_s", self.rate_p_per_s),
            ("rate_i_per_s2", self.rate_i_per_s2),
            ("rate_d", self.rate_d),
            ("max_rate_deg_s", self.max_rate_deg_s),
        ] {
            for (k, x) in v.iter().enumerate() {
                non_negative(&format!("{name}[{k}]"), *x)?;
            }
        }
        non_negative("climb_p_per_s", self.climb_p_per_s)?;
        non_negative("climb_i_per_s2", self.climb_i_per_s2)?;
        non_negative("max_climb_m_s", self.max_climb_m_s)?;
        non_negative("max_tilt_deg", self.max_tilt_deg)?;
        if self.max_tilt_deg > 80.0 {
            return Err(ModelError::invalid(
                format!("{prefix}.max_tilt_deg"),
                format!("must be at most 80 deg, got {}", self.max_tilt_deg),
            ));
        }
        crate::error::positive(&format!("{prefix}.max_rpm"), self.max_rpm)?;
        non_negative("max_rpm", self.max_rpm)?;
        Ok(())
    }
}

/// What the pilot asks for, in physical units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoint {
    /// Roll and pitch angles (attitude mode), rad.
    pub roll_rad: f64,
    pub pitch_rad: f64,
    /// Roll and pitch rates (rate mode), rad/s.
    pub roll_rate_rad_s: f64,
    pub pitch_rate_rad_s: f64,
    /// Yaw rate (both modes), rad/s.
    pub yaw_rate_rad_s: f64,
    /// Climb rate, up positive, m/s.
    pub climb_m_s: f64,
}

/// Stick positions, each in [-1, 1]: roll right, pitch nose up, yaw right, throttle up
/// (centred throttle holds the height).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sticks {
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    pub throttle: f64,
}

impl Sticks {
    /// The setpoint these sticks ask for under `gains` (values clamped to [-1, 1], NaN as 0).
    pub fn setpoint(&self, gains: &Gains) -> Setpoint {
        let c = |x: f64| {
            if x.is_finite() {
                x.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        };
        let tilt = gains.max_tilt_deg.to_radians();
        let rate = gains.max_rate_deg_s.map(f64::to_radians);
        Setpoint {
            roll_rad: c(self.roll) * tilt,
            pitch_rad: c(self.pitch) * tilt,
            roll_rate_rad_s: c(self.roll) * rate[0],
            pitch_rate_rad_s: c(self.pitch) * rate[1],
            yaw_rate_rad_s: c(self.yaw) * rate[2],
            climb_m_s: c(self.throttle) * gains.max_climb_m_s,
        }
    }
}
