//! Platform code, one module per target: the page URL, downloads, dropped
//! files and gamepads in the browser; files in the working directory natively.
//! Everything else in the app is the same on both.

#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(not(target_arch = "wasm32"))]
pub use native::*;
#[cfg(target_arch = "wasm32")]
pub use web::*;
