//! The app (feature `viewer`, `required-features` in Cargo.toml): live
//! simulation, shaders, offscreen rendering and the whole UI headless, and
//! sharing; one test binary.
#![allow(clippy::unwrap_used)]

#[cfg(not(target_arch = "wasm32"))]
mod gpu;

#[cfg(not(target_arch = "wasm32"))]
mod app_ui;
#[cfg(not(target_arch = "wasm32"))]
mod crisp;
#[cfg(not(target_arch = "wasm32"))]
mod egui_shader;
mod first_use;
mod fonts;
mod frame_stats;
mod geometry;
mod lessons;
mod live_sim;
#[cfg(not(target_arch = "wasm32"))]
mod overdraw;
#[cfg(not(target_arch = "wasm32"))]
mod panel_fit;
#[cfg(not(target_arch = "wasm32"))]
mod present;
mod propellers;
#[cfg(not(target_arch = "wasm32"))]
mod render_scene;
mod sequences;
#[cfg(not(target_arch = "wasm32"))]
mod shaders;
mod teach;
// Also runs the `tiltlab` binary.
#[cfg(feature = "cli")]
mod share;
