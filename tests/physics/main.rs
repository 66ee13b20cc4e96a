//! The flight model's laws and the paper's claims, one test binary (the
//! physics core only: no viewer, no CLI).
#![allow(clippy::unwrap_used)]

mod common;

mod acai;
mod angular_momentum;
mod batch;
mod controller;
mod effectiveness;
mod failures;
mod frames;
mod layers;
mod long_run;
mod mirror_symmetry;
mod mixer;
mod moment_mechanisms;
mod moment_parts;
mod options;
mod paper_claims;
mod presets;
mod propeller_data;
mod rk4_convergence;
mod sequences;
mod trim_hover;
mod yaw_decoupling;
