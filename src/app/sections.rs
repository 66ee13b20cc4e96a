//! The side panel's collapsing sections, by name: which are open now (for a
//! share link), and opening a link's set once.

use std::collections::BTreeSet;

/// Every section a share link or a lesson may name, as its header reads
/// (the list lives with the lesson format, which checks names without the app).
pub use crate::studies::lessons::SECTION_NAMES as SECTIONS;

/// Which sections are open, and a set to open on the next frame.
#[derive(Clone, Debug, Default)]
pub struct Sections {
    open: BTreeSet<&'static str>,
    pending: Option<BTreeSet<String>>,
    /// Sections a lesson's step shows but locks (their controls disabled).
    locked: BTreeSet<String>,
    /// The right edge of the side panel's content this frame: each
    /// section's body is held to it, so that a row too wide in one section
    /// (which egui lets widen its parent) does not widen the sections after it.
    pub content_right: Option<f32>,
}

impl Sections {
    /// A collapsing section named `name` (one of [`SECTIONS`]); its body's
    /// result when open.
    pub fn show<R>(
        &mut self,
        ui: &mut egui::Ui,
        name: &'static str,
        default_open: bool,
        add: impl FnOnce(&mut egui::Ui) -> R,
    ) -> Option<R> {
        self.show_header(
            ui,
            egui::CollapsingHeader::new(name),
            name,
            default_open,
            add,
        )
    }

    /// As [`Self::show`], for a header built by the caller (its own id salt).
    pub fn show_header<R>(
        &mut self,
        ui: &mut egui::Ui,
        header: egui::CollapsingHeader,
        name: &'static str,
        default_open: bool,
        add: impl FnOnce(&mut egui::Ui) -> R,
    ) -> Option<R> {
        debug_assert!(SECTIONS.contains(&name), "{name} is not in SECTIONS");
        let mut header = header.default_open(default_open);
        if let Some(p) = &self.pending {
            header = header.open(Some(p.contains(name)));
        }
        let locked = self.locked.contains(name);
        let right = self.content_right;
        let r = header.show(ui, |ui| {
            if let Some(right) = right {
                ui.set_max_width((right - ui.max_rect().left()).max(40.0));
            }
            if locked {
                ui.label(
                    egui::RichText::new("locked by the lesson's step")
                        .small()
                        .weak(),
                );
                ui.disable();
            }
            add(ui)
        });
        if r.openness > 0.5 {
            self.open.insert(name);
        } else {
            self.open.remove(name);
        }
        r.body_returned
    }

    /// Locks these sections (and unlocks the others).
    pub fn set_locked(&mut self, names: &[String]) {
        self.locked = names.iter().cloned().collect();
    }

    /// Whether a section is locked.
    pub fn is_locked(&self, name: &str) -> bool {
        self.locked.contains(name)
    }

    /// The sections open in the last frame, in [`SECTIONS`] order.
    pub fn open_now(&self) -> Vec<String> {
        SECTIONS
            .iter()
            .filter(|s| self.open.contains(*s))
            .map(|s| (*s).to_owned())
            .collect()
    }

    /// Opens these sections (and closes the others) on the next frame.
    pub fn set_open(&mut self, names: &[String]) {
        self.pending = Some(names.iter().cloned().collect());
    }

    /// Call after the side panel: a requested set applies to one frame.
    pub fn end_frame(&mut self) {
        self.pending = None;
    }
}
