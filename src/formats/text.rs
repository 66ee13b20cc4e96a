//! Small pieces shared by the readers and writers: CSV lines and headers,
//! and TOML read with the key path of any error.

use crate::formats::FormatError;

/// The most rows a log or bench table may have.
pub const MAX_ROWS: usize = 10_000_000;

/// Non-comment, non-blank lines with their 1-based line numbers.
pub(crate) fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
}

/// The header line of a CSV: its line number, text and trimmed column names.
pub(crate) fn header<'a>(
    rows: &mut impl Iterator<Item = (usize, &'a str)>,
    source: &str,
    expected: &str,
) -> Result<(usize, &'a str, Vec<&'a str>), FormatError> {
    let (line, text) = rows.next().ok_or_else(|| {
        FormatError::line(source, 0, format!("empty: expected a header {expected}"))
    })?;
    Ok((line, text, text.split(',').map(str::trim).collect()))
}

/// A finite number in column `column` of line `line`.
pub(crate) fn number(
    source: &str,
    line: usize,
    column: &str,
    cell: &str,
) -> Result<f64, FormatError> {
    let v: f64 = cell.trim().parse().map_err(|_| {
        FormatError::cell(
            source,
            line,
            column,
            format!("`{}` is not a number", short(cell)),
        )
    })?;
    if !v.is_finite() {
        return Err(FormatError::cell(
            source,
            line,
            column,
            format!("must be finite, got {v}"),
        ));
    }
    Ok(v)
}

/// A number that reads back bit for bit, short where it can be (`1e-20`, not 22 zeros).
pub(crate) fn num(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-4 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A cell cut to 40 characters for an error message.
pub(crate) fn short(s: &str) -> String {
    let s = s.trim();
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.to_owned()
    }
}

/// `text` as CSV comment lines (`# ...`), one per line, for the top of a file.
pub fn comment_block(text: &str) -> String {
    text.lines().map(|l| format!("# {l}\n")).collect()
}

/// Text on one line (a TOML error's message spans several).
pub fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Reads TOML into `T`, an error naming its key path (`step[1].predict.answer`),
/// or `root` when it is about the document as a whole.
pub fn from_toml<T: serde::de::DeserializeOwned>(text: &str, root: &str) -> Result<T, FormatError> {
    let de = toml::Deserializer::parse(text)
        .map_err(|e| FormatError::key("toml", one_line(&e.to_string())))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." || path.is_empty() {
            root.to_owned()
        } else {
            path
        };
        FormatError::key(field, one_line(&e.into_inner().to_string()))
    })
}
