//! The native window: files in the working directory, no page URL, no gamepad.

use crate::app::error::AppError;
use crate::app::DroppedFiles;
use crate::physics::control::Sticks;

/// A link that opens `fragment` (natively, the fragment alone).
pub fn page_link(fragment: &str) -> String {
    format!("#{fragment}")
}

/// Natively there is no page URL.
pub fn read_fragment() -> Option<String> {
    None
}

/// Natively there is no page URL to write.
pub fn write_fragment(_fragment: &str) -> Result<(), AppError> {
    Ok(())
}

/// Writes `text` to `name` in the working directory.
pub fn download(name: &str, text: &str) -> Result<String, AppError> {
    std::fs::write(name, text)
        .map(|()| format!("wrote {name}"))
        .map_err(|e| AppError::Platform(format!("{name}: {e}")))
}

/// Reads a dropped file's bytes into `slot`.
pub fn read_dropped(
    file: egui::DroppedFileHandle,
    name: String,
    slot: &DroppedFiles,
    _ctx: &egui::Context,
) {
    let bytes = file.bytes().map_err(AppError::Platform);
    slot.lock().map(|mut v| v.push((name, bytes))).ok();
}

/// Natively no gamepad is read (the keyboard and the on-screen sticks fly).
pub fn gamepad_sticks() -> Option<Sticks> {
    None
}
