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

/// Present mode needs a browser (two tabs talk over a BroadcastChannel).
pub fn open_follower() -> Result<(), AppError> {
    Err(AppError::Platform(
        "present mode runs in the browser: open the web app, then View > Present".into(),
    ))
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

/// A file chooser natively: an egui window listing the scenario (.toml) and
/// CSV files of a folder, with its subfolders and the one above.
pub struct FilePicker {
    dir: std::path::PathBuf,
    entries: Vec<(String, bool)>,
    error: Option<String>,
}

impl FilePicker {
    /// Opens the chooser on the working directory.
    pub fn open(_slot: &DroppedFiles, _ctx: &egui::Context) -> Result<Option<Self>, AppError> {
        let dir = std::env::current_dir().map_err(|e| AppError::Platform(e.to_string()))?;
        let mut p = Self {
            dir,
            entries: Vec::new(),
            error: None,
        };
        p.list();
        Ok(Some(p))
    }

    fn list(&mut self) {
        self.entries.clear();
        self.error = None;
        match std::fs::read_dir(&self.dir) {
            Ok(rd) => {
                for e in rd.flatten() {
                    let name = e.file_name().to_string_lossy().into_owned();
                    let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
                    let lower = name.to_ascii_lowercase();
                    if !name.starts_with('.')
                        && (is_dir || lower.ends_with(".toml") || lower.ends_with(".csv"))
                    {
                        self.entries.push((name, is_dir));
                    }
                }
                self.entries
                    .sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
            }
            Err(e) => self.error = Some(format!("{}: {e}", self.dir.display())),
        }
    }

    /// Draws the chooser; false when it is done (a file chosen or cancelled).
    pub fn ui(&mut self, ctx: &egui::Context, slot: &DroppedFiles) -> bool {
        let mut keep = true;
        let mut go: Option<std::path::PathBuf> = None;
        egui::Window::new("Open a file")
            .collapsible(false)
            .default_size([420.0, 360.0])
            .show(ctx, |ui| {
                ui.label(format!("{}", self.dir.display()));
                ui.label("Scenario files (.toml) open as the configuration; CSV files as a flight log or bench table.");
                if let Some(e) = &self.error {
                    ui.colored_label(egui::Color32::from_rgb(230, 80, 60), e);
                }
                egui::ScrollArea::vertical().max_height(260.0).show(ui, |ui| {
                    if self.dir.parent().is_some() && ui.button(".. (the folder above)").clicked() {
                        go = self.dir.parent().map(std::path::Path::to_path_buf);
                    }
                    for (name, is_dir) in &self.entries {
                        let label = if *is_dir { format!("{name}/") } else { name.clone() };
                        if ui.selectable_label(false, label).clicked() {
                            let path = self.dir.join(name);
                            if *is_dir {
                                go = Some(path);
                            } else {
                                let bytes = std::fs::read(&path)
                                    .map_err(|e| AppError::Platform(format!("{name}: {e}")));
                                slot.lock().map(|mut v| v.push((name.clone(), bytes))).ok();
                                keep = false;
                            }
                        }
                    }
                });
                if ui.button("Cancel").clicked() {
                    keep = false;
                }
            });
        if let Some(d) = go {
            self.dir = d;
            self.list();
        }
        keep
    }
}

/// Reads `path` (relative to the repository, where the site's files come
/// from) as text, then calls `done`. Natively every propeller table is
/// built in, so the app asks for none; this keeps the two targets alike.
pub fn fetch_text(path: &'static str, done: impl FnOnce(Result<String, String>) + 'static) {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    done(std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display())));
}
