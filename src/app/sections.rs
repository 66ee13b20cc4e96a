//! The side panel's collapsing sections, by name: which are open now (for a
//! share link), and opening a link's set once.

use std::collections::BTreeSet;

/// Every section a share link may name, as its header reads.
pub const SECTIONS: [&str; 13] = [
    "Flight mode",
    "Manoeuvres (paper, from trim)",
    "Motor speeds",
    "Tilts and spins",
    "Vehicle",
    "Control effectiveness",
    "Why it turns (moment parts)",
    "Mixer (moment to motor speeds)",
    "Compare configurations",
    "Tilt sweep",
    "Validation replay (flight log)",
    "View",
    "Share and keep",
];

/// Which sections are open, and a set to open on the next frame.
#[derive(Clone, Debug, Default)]
pub struct Sections {
    open: BTreeSet<&'static str>,
    pending: Option<BTreeSet<String>>,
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
        let r = header.show(ui, add);
        if r.openness > 0.5 {
            self.open.insert(name);
        } else {
            self.open.remove(name);
        }
        r.body_returned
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
