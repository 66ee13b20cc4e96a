//! Reader for APC's PER3 performance files (`PER3_*.dat`).
//!
//! A file is a text header followed by blocks, each headed `PROP RPM = N`
//! and holding rows whose columns begin `V(mph) J Pe Ct Cp ...` (15 columns
//! in the 2022 files, 8 in older ones). Only J, Ct and Cp are taken, unchanged.
//! Some blocks end with a row of V and J only (past zero thrust); it has no
//! coefficients and is skipped. Any other short or non-numeric row is an error.

use crate::formats::FormatError;
use crate::physics::error::ModelError;
use crate::physics::propeller::{PropellerTable, RpmBlock};

/// Parses PER3 bytes. `source` names the file in error messages.
/// A block being read: (rpm, header line, rows of (J, CT, CP)).
type OpenBlock = Option<(f64, usize, Vec<(f64, f64, f64)>)>;

pub fn parse_per3(bytes: &[u8], source: &str) -> Result<PropellerTable, FormatError> {
    let err = |line: usize, message: String| FormatError::line(source, line, message);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        err(line, "not valid UTF-8 text".into())
    })?;
    let mut blocks: Vec<RpmBlock> = Vec::new();
    let mut current: OpenBlock = None;
    let finish = |cur: OpenBlock, blocks: &mut Vec<RpmBlock>| -> Result<(), FormatError> {
        if let Some((rpm, line, rows)) = cur {
            if rows.is_empty() {
                return Err(err(
                    line,
                    format!("block `PROP RPM = {rpm}` has no data rows"),
                ));
            }
            let block = RpmBlock::new(rpm, rows, source).map_err(|e| match e {
                ModelError::PropellerData { message, .. } => err(line, message),
                other => other.into(),
            })?;
            blocks.push(block);
        }
        Ok(())
    };
    for (idx, raw) in text.lines().enumerate() {
        let line_no = idx + 1;
        let line = raw.trim();
        if let Some(rest) = line.strip_prefix("PROP RPM") {
            let value = rest
                .trim_start()
                .strip_prefix('=')
                .map(str::trim)
                .unwrap_or("");
            let rpm: f64 = value.parse().map_err(|_| {
                err(
                    line_no,
                    format!("`PROP RPM` value is not a number: `{value}`"),
                )
            })?;
            if !(rpm.is_finite() && rpm > 0.0) {
                return Err(err(
                    line_no,
                    format!("`PROP RPM` must be positive and finite, got {value}"),
                ));
            }
            finish(current.take(), &mut blocks)?;
            current = Some((rpm, line_no, Vec::new()));
            continue;
        }
        let tokens: Vec<&str> = line.split_whitespace().collect();
        // A data row starts with a number (V in mph); headers and units do not.
        let starts_numeric = tokens
            .first()
            .is_some_and(|t| t.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.'));
        if !starts_numeric {
            continue;
        }
        // Lines before the first block are the file's title (`9x4.5MR ...`).
        let Some((_, _, rows)) = current.as_mut() else {
            continue;
        };
        // APC ends some blocks with a row of V and J alone, past zero thrust: no coefficients.
        if tokens.len() == 2 {
            continue;
        }
        if tokens.len() < 5 {
            return Err(err(
                line_no,
                format!(
                    "expected at least 5 columns (V J Pe Ct Cp), got {}",
                    tokens.len()
                ),
            ));
        }
        let cell = |k: usize, name: &str| -> Result<f64, FormatError> {
            let x: f64 = tokens[k].parse().map_err(|_| {
                err(
                    line_no,
                    format!("column {name}: not a number: `{}`", tokens[k]),
                )
            })?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(err(
                    line_no,
                    format!("column {name}: must be finite, got `{}`", tokens[k]),
                ))
            }
        };
        let j = cell(1, "J")?;
        let ct = cell(3, "Ct")?;
        let cp = cell(4, "Cp")?;
        rows.push((j, ct, cp));
    }
    finish(current.take(), &mut blocks)?;
    Ok(PropellerTable::new(blocks, source)?)
}
