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

/// Checks that `value` is finite, naming `field` otherwise.
pub fn finite(field: &str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::invalid(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(field: &str, value: f64) -> Result<f64, ModelError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::invalid(
            field,
            format!("must be greater than zero, got {value}"),
        ))
    }
}
