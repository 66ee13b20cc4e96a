//! The one error type of the formats layer.

use std::fmt;

use crate::physics::ModelError;

/// A file or text that could not be read: where (file, line, column, key
/// path, each where known) and what is wrong.
///
/// Displayed as `FILE: line L: column `C`: KEY: MESSAGE`, leaving out the parts
/// it does not know, so a user reads one line that points at the place.
#[derive(Clone, Debug, PartialEq)]
pub struct FormatError {
    /// The file or source name (`scenario.toml`, `share link`), if known.
    pub file: Option<String>,
    /// The 1-based line, if known (0: the file as a whole).
    pub line: Option<usize>,
    /// The CSV column name, if the error is about one cell.
    pub column: Option<String>,
    /// The key path (`motors[1].tilt_deg[0]`), if the error is about one value.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl std::error::Error for FormatError {}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{file}: ")?;
        }
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        if let Some(column) = &self.column {
            write!(f, "column `{column}`: ")?;
        }
        if let Some(key) = &self.key {
            write!(f, "{key}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl FormatError {
    /// An error about the value at key path `key`.
    pub fn key(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: None,
            line: None,
            column: None,
            key: Some(key.into()),
            message: message.into(),
        }
    }

    /// An error on line `line` of `file`.
    pub fn line(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: Some(file.to_owned()),
            line: Some(line),
            column: None,
            key: None,
            message: message.into(),
        }
    }

    /// An error in the cell of column `column` on line `line` of `file`.
    pub fn cell(file: &str, line: usize, column: &str, message: impl Into<String>) -> Self {
        Self {
            column: Some(column.to_owned()),
            ..Self::line(file, line, message)
        }
    }

    /// The same error, said of `file` (kept if it already names one).
    pub fn in_file(mut self, file: impl Into<String>) -> Self {
        if self.file.is_none() {
            self.file = Some(file.into());
        }
        self
    }
}

impl From<ModelError> for FormatError {
    /// A value the model refused: its field is the key path.
    fn from(e: ModelError) -> Self {
        match e {
            ModelError::Invalid { field, message } => Self::key(field, message),
            ModelError::PropellerData {
                source_name,
                line,
                message,
            } => Self::line(&source_name, line, message),
            other => Self {
                file: None,
                line: None,
                column: None,
                key: None,
                message: other.to_string(),
            },
        }
    }
}
