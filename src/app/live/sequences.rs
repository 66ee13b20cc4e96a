//! Input sequences in the live simulation: the list the app edits (steps,
//! doublets and chirps on a motor or an axis, [`crate::physics::sequences`]),
//! and flying it open loop from trim, each compared configuration on its
//! own trim, until the last sequence ends; then the motors go back to trim.

use serde::Serialize;

use crate::app::error::AppError;
use crate::app::live::{LiveSim, DT_S};
use crate::formats::scenario::{SequenceTables, MAX_SEQUENCES};
use crate::physics::run::RunSpec;
use crate::physics::sequences::{Sequence, SequenceDrive};

/// The longest a sequence may run in the app, s (start plus duration).
pub const MAX_SEQUENCE_END_S: f64 = 60.0;

/// A sequence list being flown.
#[derive(Clone, Debug)]
pub struct SequencePlay {
    /// The main flight's step at the start.
    start_step: u64,
    /// The run holding the sequences (at the app's step).
    run: RunSpec,
    /// The main vehicle's trim speeds and its drive.
    base_rpm: Vec<f64>,
    drive: Option<SequenceDrive>,
    /// Each ghost's trim and drive (None: it cannot fly them, it holds its trim).
    ghosts: Vec<Option<(Vec<f64>, Option<SequenceDrive>)>>,
    /// When the last sequence ends, s after the start.
    pub duration_s: f64,
}

/// `getState().sequences`: the list (with the scenario file's keys) and the play.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SequencesState {
    pub tables: SequenceTables,
    /// How many sequences are listed.
    pub count: usize,
    /// While they are flown: the time since they started, s.
    pub playing_s: Option<f64>,
    /// While they are flown: when the play ends, s after its start.
    pub playing_until_s: Option<f64>,
}

/// Checks a list for a vehicle of `motors` motors, naming `sequences[i]` and the key.
pub fn check_sequences(list: &[Sequence], motors: usize) -> Result<(), AppError> {
    if list.len() > MAX_SEQUENCES {
        return Err(AppError::field(
            "sequences",
            format!("at most {MAX_SEQUENCES}, got {}", list.len()),
        ));
    }
    for (i, s) in list.iter().enumerate() {
        s.validate(&format!("sequences[{i}]"), motors, DT_S)?;
        if s.end_s() > MAX_SEQUENCE_END_S {
            return Err(AppError::field(
                format!("sequences[{i}].duration_s"),
                format!(
                    "it ends at {:.3} s; in the app a sequence ends by {MAX_SEQUENCE_END_S} s",
                    s.end_s()
                ),
            ));
        }
    }
    Ok(())
}

/// The list a share link, `setConfig`, the session or a lesson step gives
/// (the scenario file's tables under `prefix`), checked for a vehicle of
/// `motors` motors; errors name `prefix.doublets[i].key`.
pub fn read_sequences(
    tables: &SequenceTables,
    prefix: &str,
    motors: usize,
) -> Result<Vec<Sequence>, AppError> {
    let list = tables.to_sequences(prefix, motors, DT_S)?;
    check_sequences(&list, motors)?;
    Ok(list)
}

impl LiveSim {
    /// Replaces the list (checked; a refused one keeps the list as it was).
    /// A list being flown stops first.
    pub fn set_sequences(&mut self, list: Vec<Sequence>) -> Result<(), AppError> {
        check_sequences(&list, self.vehicle().motors.len())?;
        self.cancel_sequences();
        self.sequences = list;
        Ok(())
    }

    /// The list being flown, if any.
    pub fn sequence_play(&self) -> Option<&SequencePlay> {
        self.sequence_play.as_ref()
    }

    /// Seconds since the play started (None when none is flown).
    pub fn sequence_time_s(&self) -> Option<f64> {
        let p = self.sequence_play.as_ref()?;
        Some(self.main.step_index().saturating_sub(p.start_step) as f64 * DT_S)
    }

    /// `getState().sequences`.
    pub fn sequences_state(&self) -> SequencesState {
        SequencesState {
            tables: SequenceTables::from_sequences(&self.sequences),
            count: self.sequences.len(),
            playing_s: self.sequence_time_s(),
            playing_until_s: self.sequence_play.as_ref().map(|p| p.duration_s),
        }
    }

    /// Flies the list open loop from rest at trim until its last sequence
    /// ends (said in [`LiveSim::info`]); a list the model refuses is said
    /// in [`LiveSim::notice`] and nothing changes.
    pub fn fly_sequences(&mut self) {
        if let Err(e) = self.try_fly_sequences() {
            self.notice = Some(format!("cannot fly the sequences: {e}"));
        }
    }

    fn try_fly_sequences(&mut self) -> Result<(), AppError> {
        if self.sequences.is_empty() {
            return Err(AppError::field(
                "sequences",
                "the list is empty: add a step, a doublet or a chirp",
            ));
        }
        check_sequences(&self.sequences, self.vehicle().motors.len())?;
        let base_rpm = self.main.trim().map_err(Clone::clone)?.to_vec();
        let duration_s = self
            .sequences
            .iter()
            .map(Sequence::end_s)
            .fold(0.0, f64::max);
        let run = RunSpec {
            sequences: self.sequences.clone(),
            ..RunSpec::hover(duration_s)
        };
        debug_assert_eq!(run.dt_s, DT_S);
        let drive = run.sequence_drive(self.vehicle(), self.environment(), &base_rpm)?;
        let was_stabilised = self.stabilised();
        self.set_stabilised(false)?;
        self.back_to_trim();
        let ghosts = self
            .ghosts
            .iter()
            .map(|g| {
                let trim = g.flight.trim().ok()?.to_vec();
                let d = run
                    .sequence_drive(g.flight.vehicle(), g.flight.environment(), &trim)
                    .ok()?;
                Some((trim, d))
            })
            .collect();
        self.sequence_play = Some(SequencePlay {
            start_step: self.main.step_index(),
            run,
            base_rpm,
            drive,
            ghosts,
            duration_s,
        });
        self.sequence_peaks_rad_s = Some([0.0; 3]);
        self.paused = false;
        self.info = Some(format!(
            "sequences: {} flown open loop from trim for {duration_s:.3} s, then the trim speeds{}",
            self.sequences.len(),
            if was_stabilised {
                "; stabilised flight is off"
            } else {
                ""
            }
        ));
        self.refresh_outputs();
        Ok(())
    }

    /// The inputs of the next step while a list is flown (main and ghosts);
    /// false when none is.
    pub(super) fn fill_sequence_inputs(&mut self) -> bool {
        let Some(p) = &self.sequence_play else {
            return false;
        };
        let k = self.main.step_index().saturating_sub(p.start_step);
        self.main.set_inputs(|inputs| {
            p.run
                .inputs_with_sequences_at(k, &p.base_rpm, p.drive.as_ref(), inputs)
        });
        for (g, play) in self.ghosts.iter_mut().zip(&p.ghosts) {
            match play {
                Some((trim, drive)) => g.flight.set_inputs(|inputs| {
                    p.run
                        .inputs_with_sequences_at(k, trim, drive.as_ref(), inputs)
                }),
                None => {
                    if let Ok(t) = g.flight.trim().map(<[f64]>::to_vec) {
                        g.flight.set_rpm(t);
                    }
                }
            }
        }
        true
    }

    /// After a step: a list that has run its time ends at the trim speeds.
    pub(super) fn sequences_after_step(&mut self) {
        let Some(t) = self.sequence_time_s() else {
            return;
        };
        let Some(p) = &self.sequence_play else {
            return;
        };
        if let Some(peaks) = &mut self.sequence_peaks_rad_s {
            let w = self.main.state().rate_body_rad_s.to_array();
            for (peak, w) in peaks.iter_mut().zip(w) {
                *peak = peak.max(w.abs());
            }
        }
        if t + 1e-9 >= p.duration_s {
            let until = p.duration_s;
            self.cancel_sequences();
            self.info = Some(format!(
                "sequences: ended at {until:.3} s; the motors are back at the trim speeds"
            ));
        }
    }

    /// Stops a list being flown: the commands go back to the trim speeds it started from.
    pub(super) fn cancel_sequences(&mut self) {
        if let Some(p) = self.sequence_play.take() {
            self.config.set_rpm_commands(&p.base_rpm);
        }
    }
}
