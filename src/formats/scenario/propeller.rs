//! A scenario's propeller sections to the model's propellers and back.

use std::path::Path;

use super::convert::invalid;
use super::PropellerFile;
use crate::formats::per3::parse_per3;
use crate::formats::propeller_csv;
use crate::formats::FormatError;
use crate::physics::propeller::{Propeller, PropellerKind};

/// Reads a propeller section. `base_dir` resolves `file` (None: files not allowed, as on the web).
pub fn propeller_from_file(
    p: &PropellerFile,
    field: &str,
    base_dir: Option<&Path>,
) -> Result<Propeller, FormatError> {
    let given = [
        p.data.is_some(),
        p.file.is_some(),
        p.ct.is_some() || p.cp.is_some(),
    ];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(invalid(
            field,
            "give exactly one of `data` (a shipped table), `file` (a PER3 or CSV table), or `ct` and `cp`",
        ));
    }
    if let Some(d) = p.diameter_m {
        crate::physics::error::positive(&format!("{field}.diameter_m"), d)?;
    }
    if let Some(key) = &p.data {
        // A library table (`apc-SIZE`); its diameter is the name's inches unless given.
        let mut prop = crate::formats::propeller_library::get(key).map_err(|e| FormatError {
            key: Some(format!("{field}.data")),
            ..e
        })?;
        prop.diameter_m = p.diameter_m.unwrap_or(prop.diameter_m);
        return Ok(prop);
    }
    if let Some(path) = &p.file {
        let Some(dir) = base_dir else {
            return Err(invalid(
                format!("{field}.file"),
                "files cannot be read here; use `data` or `ct`/`cp`",
            ));
        };
        let diameter_m = p
            .diameter_m
            .ok_or_else(|| invalid(format!("{field}.diameter_m"), "required with `file`"))?;
        let full = dir.join(path);
        let bytes = std::fs::read(&full).map_err(|e| {
            invalid(
                format!("{field}.file"),
                format!("cannot read {}: {e}", full.display()),
            )
        })?;
        let source = full.display().to_string();
        let table = if path.to_ascii_lowercase().ends_with(".csv") {
            let text = std::str::from_utf8(&bytes).map_err(|_| {
                invalid(
                    format!("{field}.file"),
                    format!("{source}: not valid UTF-8"),
                )
            })?;
            propeller_csv::read(text, &source)?
        } else {
            parse_per3(&bytes, &source)?
        };
        return Ok(Propeller {
            name: path.clone(),
            diameter_m,
            kind: PropellerKind::Table(std::sync::Arc::new(table)),
        });
    }
    let ct =
        p.ct.ok_or_else(|| invalid(format!("{field}.ct"), "required with `cp`"))?;
    let cp =
        p.cp.ok_or_else(|| invalid(format!("{field}.cp"), "required with `ct`"))?;
    let diameter_m = p
        .diameter_m
        .ok_or_else(|| invalid(format!("{field}.diameter_m"), "required with `ct` and `cp`"))?;
    for (k, v) in [("ct", ct), ("cp", cp)] {
        crate::physics::error::positive(&format!("{field}.{k}"), v)?;
    }
    Ok(Propeller::constant(diameter_m, ct, cp)?)
}

/// The file form of a propeller.
pub fn propeller_to_file(p: &Propeller) -> PropellerFile {
    match &p.kind {
        PropellerKind::Constant { ct, cp } => PropellerFile {
            diameter_m: Some(p.diameter_m),
            ct: Some(*ct),
            cp: Some(*cp),
            ..Default::default()
        },
        // Exact on purpose: the diameter is left out only when it is the table's
        // own, bit for bit, so that reading the file back gives the same value.
        PropellerKind::Table(_) => match crate::formats::propeller_library::entry(&p.name) {
            Some(e) => PropellerFile {
                data: Some(p.name.clone()),
                diameter_m: (p.diameter_m != e.diameter_m).then_some(p.diameter_m),
                ..Default::default()
            },
            None => PropellerFile {
                file: Some(p.name.clone()),
                diameter_m: Some(p.diameter_m),
                ..Default::default()
            },
        },
    }
}
