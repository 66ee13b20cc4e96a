//! The app's one error type: what it refused or could not do, said in one
//! line that names the field or the place (`sticks[2]: must be within
//! -1..=1, got 3`, `share link: motors[0].tilt_deg[1]: ...`).

use std::fmt;

use crate::formats::FormatError;
use crate::physics::ModelError;

/// Why the app refused something or could not do it.
#[derive(Clone, Debug, PartialEq)]
pub enum AppError {
    /// The model refused a value or a run (its field named).
    Model(ModelError),
    /// A file or text could not be read (its place named).
    Format(FormatError),
    /// A value the app itself refused, named by its field (`sticks[2]`, `compare`).
    Field { field: String, message: String },
    /// What the browser or the file system could not do (the page URL, a download).
    Platform(String),
    /// One of the above, with where it came from (`share link`, a ghost's label).
    In {
        source_name: String,
        inner: Box<AppError>,
    },
}

impl AppError {
    /// A value refused, named by its field.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Field {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Says where the error came from.
    pub fn context(self, source_name: impl Into<String>) -> Self {
        Self::In {
            source_name: source_name.into(),
            inner: Box::new(self),
        }
    }
}

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Model(e) => e.fmt(f),
            Self::Format(e) => e.fmt(f),
            Self::Field { field, message } => write!(f, "{field}: {message}"),
            Self::Platform(m) => f.write_str(m),
            Self::In { source_name, inner } => write!(f, "{source_name}: {inner}"),
        }
    }
}

impl std::error::Error for AppError {}

impl From<ModelError> for AppError {
    fn from(e: ModelError) -> Self {
        Self::Model(e)
    }
}

impl From<FormatError> for AppError {
    fn from(e: FormatError) -> Self {
        Self::Format(e)
    }
}
