//! Files and text: scenario TOML, the fuzzed parsers, PX4 parameters and
//! flight-log replay, one test binary.
#![allow(clippy::unwrap_used)]

mod ardupilot;
mod fuzz_parsers;
mod lessons;
mod propeller_library;
// Runs the `tiltlab` binary (CARGO_BIN_EXE_tiltlab needs its `cli` feature).
#[cfg(feature = "cli")]
mod px4;
mod replay;
mod scenario_files;
mod uiuc;
