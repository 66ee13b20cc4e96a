//! The shipped propeller library: APC's computed tables for twelve
//! propellers, named `apc-SIZE` (SIZE the name in the PER3 file's title line,
//! lower case: `apc-10x4.7sf`), each derived from APC's PER3 file by
//! `tiltlab propeller convert` with the values unchanged
//! (`assets/propellers/README.md` names each source and its SHA-256).
//!
//! Natively every table is embedded. The web build embeds only the
//! 9x4.5MR (the presets' propeller); the app fetches the others
//! (`Entry::csv_path`, relative to the site root) and hands the text to
//! [`parse`] or [`register`].

use std::sync::{Arc, OnceLock};

use crate::formats::propeller_csv::{self, APC_9X45MR_KEY};
use crate::formats::FormatError;
use crate::physics::propeller::{Propeller, PropellerKind, PropellerTable};

/// One propeller of the library.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// The scenario key, `apc-SIZE`.
    pub id: &'static str,
    /// The name in APC's title line (`10x4.7SF`).
    pub name: &'static str,
    /// Diameter from the name, in.
    pub diameter_in: f64,
    /// `diameter_in` x 0.0254, m (the default `diameter_m`).
    pub diameter_m: f64,
    /// The table, relative to the repository (and the site) root.
    pub csv_path: &'static str,
    /// The APC file it was converted from, relative to the repository root.
    pub source_path: &'static str,
    /// Where the data comes from.
    pub source: &'static str,
}

const APC: &str = "APC Propellers PER3 performance data, v2022-0915, simulated 09/22/2022 \
                   (computed by APC's blade-element code, not measured)";

macro_rules! entry {
    ($id:literal, $name:literal, $inches:literal, $metres:literal, $source_file:literal) => {
        Entry {
            id: concat!("apc-", $id),
            name: $name,
            diameter_in: $inches,
            diameter_m: $metres,
            csv_path: concat!("assets/propellers/apc_", $id, ".csv"),
            source_path: concat!("assets/propellers/source/", $source_file),
            source: APC,
        }
    };
}

/// Every propeller of the library, smallest first.
pub const ENTRIES: &[Entry] = &[
    entry!("5x4.5e", "5x4.5E", 5.0, 0.127, "PER3_5x45E.dat"),
    entry!("5x4.6e", "5x4.6E", 5.0, 0.127, "PER3_5x46E.dat"),
    entry!("7x4e", "7x4E", 7.0, 0.1778, "PER3_7x4E.dat"),
    entry!("8x4.5mr", "8x4.5MR", 8.0, 0.2032, "PER3_8x45MR.dat"),
    entry!(
        "9x4.5mr",
        "9x4.5MR",
        9.0,
        0.2286,
        "APC_PER3_9x45MR_v2022.dat"
    ),
    entry!("9x4.7sf", "9x4.7SF", 9.0, 0.2286, "PER3_9x47SF.dat"),
    entry!("10x4.5mr", "10x4.5MR", 10.0, 0.254, "PER3_10x45MR.dat"),
    entry!("10x4.7sf", "10x4.7SF", 10.0, 0.254, "PER3_10x47SF.dat"),
    entry!("11x4.5mr", "11x4.5MR", 11.0, 0.2794, "PER3_11x45MR.dat"),
    entry!("12x4.5mr", "12x4.5MR", 12.0, 0.3048, "PER3_12x45MR.dat"),
    entry!("13x4.5mr", "13x4.5MR", 13.0, 0.3302, "PER3_13x45MR.dat"),
    entry!("13x6.5e", "13x6.5E", 13.0, 0.3302, "PER3_13x65E.dat"),
];

/// The ids, in [`ENTRIES`] order.
pub fn ids() -> impl Iterator<Item = &'static str> {
    ENTRIES.iter().map(|e| e.id)
}

/// The ids as one line for messages: `` `apc-5x4.5e`, `apc-5x4.6e`, ... ``.
pub fn known_ids() -> String {
    ids()
        .map(|id| format!("`{id}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The entry of `id`, if the library has it.
pub fn entry(id: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.id == id)
}

fn index(id: &str) -> Option<usize> {
    ENTRIES.iter().position(|e| e.id == id)
}

/// The table's CSV text where this build embeds it (natively all; on the web only the 9x4.5MR).
pub fn embedded_csv(id: &str) -> Option<&'static str> {
    match id {
        APC_9X45MR_KEY => Some(propeller_csv::APC_9X45MR_CSV),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-5x4.5e" => Some(include_str!("../../assets/propellers/apc_5x4.5e.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-5x4.6e" => Some(include_str!("../../assets/propellers/apc_5x4.6e.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-7x4e" => Some(include_str!("../../assets/propellers/apc_7x4e.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-8x4.5mr" => Some(include_str!("../../assets/propellers/apc_8x4.5mr.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-9x4.7sf" => Some(include_str!("../../assets/propellers/apc_9x4.7sf.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-10x4.5mr" => Some(include_str!("../../assets/propellers/apc_10x4.5mr.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-10x4.7sf" => Some(include_str!("../../assets/propellers/apc_10x4.7sf.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-11x4.5mr" => Some(include_str!("../../assets/propellers/apc_11x4.5mr.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-12x4.5mr" => Some(include_str!("../../assets/propellers/apc_12x4.5mr.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-13x4.5mr" => Some(include_str!("../../assets/propellers/apc_13x4.5mr.csv")),
        #[cfg(not(target_arch = "wasm32"))]
        "apc-13x6.5e" => Some(include_str!("../../assets/propellers/apc_13x6.5e.csv")),
        _ => None,
    }
}

/// Tables parsed once, by [`ENTRIES`] index (from the embedded text or [`register`]).
static TABLES: [OnceLock<Arc<PropellerTable>>; 12] = [const { OnceLock::new() }; 12];

fn unknown(id: &str) -> FormatError {
    FormatError::key(
        "data",
        format!("unknown propeller table `{id}`; known: {}", known_ids()),
    )
}

fn propeller(entry: &Entry, table: Arc<PropellerTable>) -> Propeller {
    Propeller {
        name: entry.id.to_owned(),
        diameter_m: entry.diameter_m,
        kind: PropellerKind::Table(table),
    }
}

/// Parses the table of `id` from `csv_text` (a fetched `Entry::csv_path`);
/// errors name that path and the line. The diameter is the entry's.
pub fn parse(id: &str, csv_text: &str) -> Result<Propeller, FormatError> {
    let e = entry(id).ok_or_else(|| unknown(id))?;
    let table = propeller_csv::read(csv_text, e.csv_path)?;
    Ok(propeller(e, Arc::new(table)))
}

/// Parses `csv_text` as in [`parse`] and keeps it, so that [`get`] (and
/// scenario files naming `id`) find it from then on, also where it is not
/// embedded. A table already kept stays.
pub fn register(id: &str, csv_text: &str) -> Result<Propeller, FormatError> {
    let p = parse(id, csv_text)?;
    let k = index(id).ok_or_else(|| unknown(id))?;
    if let PropellerKind::Table(t) = &p.kind {
        let kept = TABLES[k].get_or_init(|| t.clone());
        return Ok(propeller(&ENTRIES[k], kept.clone()));
    }
    Ok(p)
}

/// The propeller `id`, with its table from this build or from [`register`].
pub fn get(id: &str) -> Result<Propeller, FormatError> {
    if id == APC_9X45MR_KEY {
        return Ok(propeller_csv::apc_9x45mr());
    }
    let k = index(id).ok_or_else(|| unknown(id))?;
    let e = &ENTRIES[k];
    if let Some(t) = TABLES[k].get() {
        return Ok(propeller(e, t.clone()));
    }
    let text = embedded_csv(id).ok_or_else(|| {
        FormatError::key(
            "data",
            format!(
                "propeller table `{id}` is not built into this version; fetch `{}` first",
                e.csv_path
            ),
        )
    })?;
    let table = propeller_csv::read(text, e.csv_path)?;
    let kept = TABLES[k].get_or_init(|| Arc::new(table));
    Ok(propeller(e, kept.clone()))
}
