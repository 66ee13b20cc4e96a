//! The flight-model core: one rigid body with tiltable motors (MODEL.md).
//!
//! Everything here is f64 and SI units; names carry units and frames
//! (`thrust_n`, `rate_body_rad_s`, `world_from_body`). A crate of its own
//! (`tiltlab-physics`, re-exported as `tiltlab::physics`): it depends on no
//! UI, GPU or web crate and on nothing of the rest of Tiltlab (formats,
//! studies, app, cli), which the compiler now enforces, so it builds and
//! tests with the viewer off; and the web build can optimise it for speed
//! while the app is optimised for size (Cargo's profiles are per crate).
//!
//! Frames: navigation n is NED (x north, y east, z down, gravity `+g` on z);
//! body b is FRD (x forward, y right, z down) with its origin at the centre
//! of gravity. Attitude is the unit quaternion `nav_from_body`.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Loops over several per-motor arrays at once read clearer indexed.
#![allow(clippy::needless_range_loop)]

pub mod acai;
pub mod axes;
pub mod batch;
mod batch_group;
pub mod control;
mod derivative;
pub mod dynamics;
pub mod effectiveness;
pub mod error;
mod flight;
pub mod frames;
pub(crate) mod fused;
pub(crate) mod kernel;
pub(crate) mod lane_io;
pub(crate) mod lanes;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes256;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes512;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes_pair;
pub mod mixer;
pub mod moments;
pub mod names;
pub(crate) mod pack;
pub(crate) mod packed;
pub mod presets;
pub mod propeller;
pub mod run;
mod run_batch;
pub mod sequences;
pub mod sim;
pub mod trim;
pub mod vehicle;

pub use axes::{Axis, PerAxis};
pub use batch::BatchSimulator;
pub use dynamics::{MotorOutput, State, Wrench};
pub use error::ModelError;
pub use propeller::{Coefficients, Propeller, PropellerTable};
pub use run::{RunOutcome, RunSpec, Scenario};
pub use sim::{Inputs, Simulator, StepRecord};
pub use vehicle::{Environment, Motor, MotorState, Servo, Spin, Vehicle};
