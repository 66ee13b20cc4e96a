//! Errors of the physics layer. Each names the field it is about.

use thiserror::Error;

/// A rejected model input or a run the model could not carry on.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A value outside what the model accepts; `field` names it (a scenario key path).
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },

    /// A propeller data file that could not be read.
    #[error("{source_name}: line {line}: {message}")]
    PropellerData {
        source_name: String,
        line: usize,
        message: String,
    },

    /// No set of motor speeds holds this vehicle level and still.
    #[error("no trim: {0}")]
    NoTrim(String),

    /// The state turned non-finite or left the documented envelope.
    #[error("run stopped at t = {t_s} s: {message}")]
    Diverged { t_s: f64, message: String },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A field's name for an error message: the name, or a closure that makes
/// it, called only when a value is refused (a vehicle's check names dozens
/// of fields, and making each name every time took a sixth of a sweep's
/// trims and analyses).
pub trait FieldName {
    fn name(self) -> String;
}

impl FieldName for &str {
    fn name(self) -> String {
        self.to_owned()
    }
}

impl FieldName for &String {
    fn name(self) -> String {
        self.clone()
    }
}

impl<F: FnOnce() -> String> FieldName for F {
    fn name(self) -> String {
        self()
    }
}

/// Checks that `value` is finite, naming `field` otherwise.
pub fn finite(field: impl FieldName, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::invalid(
            field.name(),
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(field: impl FieldName, value: f64) -> Result<f64, ModelError> {
    if value > 0.0 && value.is_finite() {
        return Ok(value);
    }
    let field = field.name();
    finite(&field, value)?;
    Err(ModelError::invalid(
        field,
        format!("must be greater than zero, got {value}"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// However a field's name is given, a refused value's error names it,
    /// and an accepted one never makes the name.
    #[test]
    fn a_refused_value_names_its_field() {
        let (i, k) = (2, 1);
        let e = finite(|| format!("motors[{i}].position_m[{k}]"), f64::NAN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "motors[2].position_m[1]: must be a finite number, got NaN"
        );
        let e = positive(&String::from("a.b"), f64::INFINITY).unwrap_err();
        assert_eq!(e.to_string(), "a.b: must be a finite number, got inf");
        let e = positive(|| "m".to_owned(), -0.0).unwrap_err();
        assert_eq!(e.to_string(), "m: must be greater than zero, got -0");
        let unnamed = || -> String { panic!("an accepted value made its field's name") };
        assert_eq!(finite(unnamed, 1.5), Ok(1.5));
        assert_eq!(positive(unnamed, 2.5), Ok(2.5));
        // A vehicle's check names the motor and the axis.
        let prop = crate::Propeller::constant(0.2286, 0.115, 0.045).unwrap();
        let mut v = crate::presets::Preset::VTail.vehicle(&prop);
        v.motors[3].tilt_y_rad = f64::NAN;
        assert_eq!(
            v.validate().unwrap_err().to_string(),
            "motors[3].tilt_deg[1]: must be a finite number, got NaN"
        );
    }
}
