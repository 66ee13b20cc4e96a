//! Configuration edits and openings, and undo and redo of the edits
//! (Ctrl+Z, Ctrl+Shift+Z and the geometry section's buttons). Only edits
//! made through [`LiveSim::edit_config`] are kept: a manoeuvre giving its
//! settings back or a lesson step setting a vehicle are not edits of the
//! user's. Either waits, where the web build has not got a propeller table
//! the configuration names, until it has been fetched.

use crate::app::config::LiveConfig;
use crate::app::error::AppError;
use crate::app::live::LiveSim;
use crate::app::tables::{missing_for, Waiting};

/// How many edits undo remembers.
pub const MAX_UNDO: usize = 100;

/// The configurations before (undo) and after (redo) the current one.
#[derive(Clone, Debug, Default)]
pub struct ConfigHistory {
    undo: Vec<LiveConfig>,
    redo: Vec<LiveConfig>,
}

impl ConfigHistory {
    /// Remembers `before` as the state an undo returns to; clears redo.
    pub fn push(&mut self, before: LiveConfig) {
        if self.undo.last() != Some(&before) {
            self.undo.push(before);
            if self.undo.len() > MAX_UNDO {
                self.undo.remove(0);
            }
        }
        self.redo.clear();
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
}

impl LiveSim {
    /// Applies an edit of the user's, remembered for undo. A refused edit
    /// changes nothing (the configuration and the history are kept).
    pub fn edit_config(&mut self, config: LiveConfig) -> Result<(), AppError> {
        if config == self.config {
            return Ok(());
        }
        for m in &config.motors {
            self.tables.retry(&m.propeller);
        }
        if self
            .tables
            .defer(&missing_for(&config), Waiting::Edit(config.clone()))
        {
            return Ok(());
        }
        let before = self.config.clone();
        self.set_config(config)?;
        self.history.push(before);
        Ok(())
    }

    /// Replaces the configuration as a whole (a share link, a file, a saved
    /// session) and flies it from rest. The time scale, the controller gains,
    /// the flight mode (where the controller can fly the new geometry) and
    /// the compared configurations stay. A refused one changes nothing.
    pub fn open(&mut self, config: LiveConfig) -> Result<(), AppError> {
        if self
            .tables
            .defer(&missing_for(&config), Waiting::Open(config.clone()))
        {
            return Ok(());
        }
        self.set_config(config)?;
        self.reset();
        Ok(())
    }

    /// Space runs and pauses, `.` steps, Ctrl+Z undoes and Ctrl+Shift+Z
    /// redoes a configuration edit (outside text fields).
    pub fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        self.undo_redo_keys(ctx);
        let (space, period) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::Period),
            )
        });
        if space {
            self.paused = !self.paused;
        }
        if period {
            self.step(self.step_steps);
        }
    }

    /// Ctrl+Z undoes, Ctrl+Shift+Z redoes (Cmd on a Mac).
    pub fn undo_redo_keys(&mut self, ctx: &egui::Context) {
        let (undo, redo) = ctx.input_mut(|i| {
            // The longer chord first: Ctrl+Z would match Ctrl+Shift+Z too.
            let redo = i.consume_key(
                egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
                egui::Key::Z,
            );
            (i.consume_key(egui::Modifiers::COMMAND, egui::Key::Z), redo)
        });
        if undo {
            self.undo();
        }
        if redo {
            self.redo();
        }
    }

    /// Back to the configuration before the last edit (false: nothing to undo).
    pub fn undo(&mut self) -> bool {
        let Some(before) = self.history.undo.pop() else {
            return false;
        };
        let now = self.config.clone();
        match self.set_config(before.clone()) {
            Ok(()) => {
                self.history.redo.push(now);
                true
            }
            Err(e) => {
                // Refused: it stays to undo (nothing of the history is lost).
                self.history.undo.push(before);
                self.notice = Some(format!("undo: {e}"));
                false
            }
        }
    }

    /// The edit undone last, again (false: nothing to redo).
    pub fn redo(&mut self) -> bool {
        let Some(after) = self.history.redo.pop() else {
            return false;
        };
        let now = self.config.clone();
        match self.set_config(after.clone()) {
            Ok(()) => {
                self.history.undo.push(now);
                true
            }
            Err(e) => {
                self.history.redo.push(after);
                self.notice = Some(format!("redo: {e}"));
                false
            }
        }
    }
}
