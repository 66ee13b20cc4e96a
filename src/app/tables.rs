//! Propeller tables fetched when first needed. The web build embeds only the
//! presets' APC 9x4.5MR (the page stays small); choosing another library
//! propeller, opening a scenario file, share link or saved session that
//! names one, or a `setConfig` that does, fetches its table first
//! (`assets/propellers/apc_SIZE.csv`), then carries out what asked for it.
//! Natively every table is built in and nothing waits.

use std::collections::BTreeSet;
use std::sync::{Arc, Mutex};

use crate::app::config::LiveConfig;
use crate::formats::propeller_library::{self, Entry};

/// Something that waits for tables, carried out when they have arrived.
#[derive(Clone, Debug)]
pub enum Waiting {
    /// A configuration edit (undoable).
    Edit(LiveConfig),
    /// A configuration opened from rest.
    Open(LiveConfig),
    /// A `setConfig` patch, as JSON.
    Patch(String),
    /// A share link's fragment.
    Fragment(String),
    /// A scenario file's name and text.
    Scenario { name: String, text: String },
    /// The saved session, as JSON (written back as it is while it waits).
    Session(String),
}

/// A fetch's outcome: the table's id and its CSV text, or why not.
type Arrived = Vec<(&'static str, Result<String, String>)>;

/// The tables being fetched and what waits for them.
#[derive(Default)]
pub struct TableFetches {
    in_flight: BTreeSet<&'static str>,
    arrived: Arc<Mutex<Arrived>>,
    waiting: Vec<Waiting>,
    /// Tables whose fetch failed: not fetched again until asked ([`Self::retry`]).
    failed: BTreeSet<&'static str>,
    /// Woken when a fetch ends (the app may be idle).
    pub ctx: Option<egui::Context>,
}

/// The library tables `ids` name that this build has not got yet.
pub fn missing<'a>(ids: impl IntoIterator<Item = &'a str>) -> Vec<&'static Entry> {
    let mut out: Vec<&'static Entry> = Vec::new();
    for id in ids {
        if let Some(e) = propeller_library::entry(id) {
            if propeller_library::get(id).is_err() && !out.iter().any(|o| o.id == e.id) {
                out.push(e);
            }
        }
    }
    out
}

/// The library tables a configuration's motors turn that are not here yet.
pub fn missing_for(config: &LiveConfig) -> Vec<&'static Entry> {
    missing(config.motors.iter().map(|m| m.propeller.as_str()))
}

/// The library tables a text (a scenario file, a link) names that are not
/// here yet (a mention in a comment fetches one too: harmless).
pub fn missing_in(text: &str) -> Vec<&'static Entry> {
    missing(
        propeller_library::ENTRIES
            .iter()
            .map(|e| e.id)
            .filter(|id| text.contains(id)),
    )
}

impl TableFetches {
    /// The ids being fetched.
    pub fn in_flight(&self) -> Vec<&'static str> {
        self.in_flight.iter().copied().collect()
    }

    /// Lets a table whose fetch failed be fetched again (the user chose it again).
    pub fn retry(&mut self, id: &str) {
        self.failed.retain(|f| *f != id);
    }

    /// The saved session waiting for its tables, if one is.
    pub fn waiting_session(&self) -> Option<&str> {
        self.waiting.iter().find_map(|w| match w {
            Waiting::Session(s) => Some(s.as_str()),
            _ => None,
        })
    }

    /// Fetches `tables` and keeps `then` until they are here. False (and
    /// nothing kept) when none is missing: carry it out now.
    pub fn defer(&mut self, tables: &[&'static Entry], then: Waiting) -> bool {
        let tables: Vec<_> = tables
            .iter()
            .filter(|e| !self.failed.contains(e.id))
            .collect();
        if tables.is_empty() {
            return false;
        }
        for e in tables {
            if self.in_flight.insert(e.id) {
                let arrived = self.arrived.clone();
                let ctx = self.ctx.clone();
                let id = e.id;
                crate::app::platform::fetch_text(e.csv_path, move |text| {
                    if let Ok(mut a) = arrived.lock() {
                        a.push((id, text));
                    }
                    if let Some(ctx) = ctx {
                        ctx.request_repaint();
                    }
                });
            }
        }
        self.waiting.push(then);
        true
    }

    /// Takes in the tables that arrived (registering each with the library)
    /// and, once nothing is in flight, hands back what waited, in order, with
    /// the errors of tables that could not be read (each names its file).
    pub fn poll(&mut self) -> (Vec<Waiting>, Vec<String>) {
        let arrived: Arrived = self
            .arrived
            .lock()
            .map(|mut a| std::mem::take(&mut *a))
            .unwrap_or_default();
        let mut errors = Vec::new();
        for (id, text) in arrived {
            self.in_flight.remove(id);
            let path = propeller_library::entry(id).map_or(id, |e| e.csv_path);
            let result = text
                .map_err(|e| format!("{path}: {e}"))
                .and_then(|t| propeller_library::register(id, &t).map_err(|e| e.to_string()));
            if let Err(e) = result {
                self.failed.insert(id);
                errors.push(e);
            }
        }
        if !self.in_flight.is_empty() {
            return (Vec::new(), errors);
        }
        (std::mem::take(&mut self.waiting), errors)
    }
}
