//! Tiltlab: what tilting a quadcopter's motors does to its flight.
//!
//! Layers, each depending only on those before it:
//! [`physics`] (the one flight-model core, no UI, GPU or web dependency),
//! [`formats`] (files and text), [`studies`] (what is computed from runs),
//! then the app (feature `viewer`), the CLI and the browser entry point.

// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Loops over several per-motor arrays at once read clearer indexed.
#![allow(clippy::needless_range_loop)]

pub mod formats;
/// The flight-model core: the `tiltlab-physics` crate (crates/physics).
pub use tiltlab_physics as physics;
pub mod plot_lines;
pub mod studies;

#[cfg(feature = "viewer")]
pub mod app;

#[cfg(all(feature = "viewer", target_arch = "wasm32"))]
mod web;

#[cfg(all(feature = "viewer", target_arch = "wasm32"))]
mod web_controls;

#[cfg(all(feature = "viewer", target_arch = "wasm32"))]
pub use web::WebHandle;

#[cfg(feature = "viewer")]
pub use eframe::egui;
