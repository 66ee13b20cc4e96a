//! What is computed from runs: the paper's experiments, the validation
//! replay, benchmarks and long runs, and sweeps over geometries.

pub mod bench;
pub mod experiments;
pub mod grid;
pub mod lessons;
pub mod quantities;
pub mod replay;
pub mod sweep;
