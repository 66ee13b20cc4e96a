//! Propeller tables as plain CSV (`rpm,j,ct,cp`, `#` comments), the format
//! `tiltlab propeller convert` writes from APC's PER3 files, and the tables
//! Tiltlab ships.

use std::sync::Arc;

use crate::formats::text::comment_block;
use crate::formats::FormatError;
use crate::physics::propeller::{Propeller, PropellerKind, PropellerTable, RpmBlock};

/// The APC 9x4.5MR table shipped with Tiltlab, derived from APC's PER3 file by
/// `tiltlab propeller convert` (see `assets/propellers/README.md`).
pub const APC_9X45MR_CSV: &str = include_str!("../../assets/propellers/apc_9x4.5mr.csv");

/// The key under which scenarios name the shipped table.
pub const APC_9X45MR_KEY: &str = "apc-9x4.5mr";

/// Diameter of the APC 9x4.5MR (9 in), m.
pub const APC_9X45MR_DIAMETER_M: f64 = 0.2286;

/// Parses a plain CSV table with header `rpm,j,ct,cp` (any row order).
pub fn read(text: &str, source: &str) -> Result<PropellerTable, FormatError> {
    let err = |line: usize, message: String| FormatError::line(source, line, message);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| err(1, format!("header: {e}")))?
        .clone();
    let want = ["rpm", "j", "ct", "cp"];
    let names: Vec<String> = headers.iter().map(|h| h.to_ascii_lowercase()).collect();
    if names.len() < 4 || names[..4] != want {
        return Err(err(
            1,
            format!(
                "header must start with `rpm,j,ct,cp`, got `{}`",
                names.join(",")
            ),
        ));
    }
    let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            err(line, e.to_string())
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        let mut v = [0.0; 4];
        for (k, name) in want.iter().enumerate() {
            let cell = record
                .get(k)
                .ok_or_else(|| err(line, format!("missing column `{name}`")))?;
            let x: f64 = cell
                .parse()
                .map_err(|_| err(line, format!("column `{name}`: not a number: `{cell}`")))?;
            if !x.is_finite() {
                return Err(err(
                    line,
                    format!("column `{name}`: must be finite, got `{cell}`"),
                ));
            }
            v[k] = x;
        }
        rows.push((v[0], v[1], v[2], v[3]));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut blocks = Vec::new();
    let mut start = 0;
    while start < rows.len() {
        let rpm = rows[start].0;
        let end = start + rows[start..].iter().take_while(|r| r.0 == rpm).count();
        let block_rows = rows[start..end].iter().map(|r| (r.1, r.2, r.3)).collect();
        blocks.push(RpmBlock::new(rpm, block_rows, source)?);
        start = end;
    }
    Ok(PropellerTable::new(blocks, source)?)
}

/// Writes the table as CSV (`rpm,j,ct,cp`), shortest round-trip decimals.
pub fn write(table: &PropellerTable, header_comment: &str) -> String {
    let mut out = comment_block(header_comment);
    out.push_str("rpm,j,ct,cp\n");
    for b in &table.blocks {
        for k in 0..b.j.len() {
            out.push_str(&format!("{},{},{},{}\n", b.rpm, b.j[k], b.ct[k], b.cp[k]));
        }
    }
    out
}

/// The shipped APC 9x4.5MR table (APC PER3 data, v2022-0915).
pub fn apc_9x45mr() -> Propeller {
    use std::sync::OnceLock;
    static TABLE: OnceLock<Arc<PropellerTable>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        // The embedded asset is checked by a test; failing here is a build defect.
        Arc::new(
            read(APC_9X45MR_CSV, "assets/propellers/apc_9x4.5mr.csv")
                .expect("shipped APC table parses"),
        )
    });
    Propeller {
        name: APC_9X45MR_KEY.into(),
        diameter_m: APC_9X45MR_DIAMETER_M,
        kind: PropellerKind::Table(table.clone()),
    }
}
