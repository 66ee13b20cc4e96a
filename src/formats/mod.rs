//! Reading and writing files and text: scenario TOML, APC PER3 and propeller
//! CSV tables, PX4 parameters, flight-log and bench CSV, the run CSV.
//!
//! Depends on the physics core only. Every error is a [`FormatError`] that
//! names the file, line, column and key path it is about, where it knows them.

pub mod ardupilot;
pub mod bench_csv;
pub mod error;
pub mod flight_log;
pub mod per3;
pub mod propeller_csv;
pub mod propeller_library;
pub mod px4;
pub mod uiuc;
// Shared CSV pieces (lines, header, numbers, comments).
pub mod run_csv;
pub mod scenario;
pub mod text;

pub use error::FormatError;
