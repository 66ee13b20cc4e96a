//! The live simulation behind the app: the main [`Flight`] and the compared
//! ones (ghosts) paced to real time, the manual motor commands, replayed
//! manoeuvres and the pilot's sticks. No egui in here; the embedding API's
//! patch and state are in [`api`].

pub mod api;
pub mod flight;
mod history;
mod manoeuvre;
mod mixer;
mod sequences;

use crate::app::config::LiveConfig;
use crate::app::error::AppError;
use crate::physics::control::{Controller, Gains, Sticks};
use crate::physics::presets::Preset;
use crate::physics::{Environment, MotorOutput, State, Vehicle};

pub use api::PeakReport;
pub use flight::{Flight, Sample, DT_S, HISTORY_S, SAMPLE_EVERY_STEPS};
pub use manoeuvre::{Manoeuvre, ManoeuvreResult, PresetPeak, MAX_DISTANCE_M, WATCH_AFTER_INPUT_S};
pub use mixer::{MixerInput, MixerState, MAX_MIX_DURATION_S};
pub use sequences::{
    check_sequences, read_sequences, SequencePlay, SequencesState, MAX_SEQUENCE_END_S,
};

/// Most simulated time one frame may catch up on; beyond it the lag is
/// dropped and counted in [`LiveSim::behind_s`] (shown in the app). One
/// second: a browser rendering in software presents a frame every 100 to
/// 300 ms when the machine is busy, and catching up a second of flight takes
/// about a millisecond of physics, so only a stalled tab (hidden, or a frame
/// longer than a second) drops time.
pub const MAX_CATCH_UP_S: f64 = 1.0;

/// How long (simulated) a "fell behind" notice stays, s.
pub const BEHIND_NOTICE_S: f64 = 3.0;

/// The most configurations compared beside the main one.
pub const MAX_GHOSTS: usize = 2;

/// A configuration flown beside the main one from the same inputs (compare mode).
pub struct Ghost {
    /// What it is (a preset's label, or "snapshot").
    pub label: String,
    /// Its preset, when it is one (a manoeuvre then flies the paper's variant).
    pub preset: Option<Preset>,
    /// The vehicle as added (a manoeuvre may fly a variant of it).
    base_vehicle: Vehicle,
    pub flight: Flight,
}

impl std::ops::Deref for Ghost {
    type Target = Flight;

    fn deref(&self) -> &Flight {
        &self.flight
    }
}

/// The live simulation.
pub struct LiveSim {
    pub config: LiveConfig,
    /// Configuration edits to undo and redo.
    pub history: history::ConfigHistory,
    /// Propeller tables being fetched, and what waits for them.
    pub tables: crate::app::tables::TableFetches,
    pub paused: bool,
    /// 0.1 .. 4.
    pub time_scale: f64,
    /// The vehicle flown.
    pub main: Flight,
    accumulator_s: f64,
    /// Simulated time dropped because frames came too slowly, s.
    pub behind_s: f64,
    manoeuvre: Option<Manoeuvre>,
    pub last_peak: Option<PeakReport>,
    /// The last finished manoeuvre's result card.
    pub result: Option<ManoeuvreResult>,
    /// Why free flight was paused (tumbled, or too far away); "back to trim" clears it.
    pub runaway: Option<String>,
    /// A visible notice (divergence, refused input).
    pub notice: Option<String>,
    /// What the app just did on its own, said (a preset trimmed, what a manoeuvre set).
    pub info: Option<String>,
    steps_total: u64,
    /// The stabilising controller's gains (kept while it is off).
    pub gains: Gains,
    /// Whether the controller flies the vehicles (false: direct motor commands).
    stabilised: bool,
    /// The pilot's sticks (keyboard, gamepad, on-screen), read by the controller.
    pub sticks: Sticks,
    /// How many 1 ms steps the Step button (and the `.` key) advances.
    pub step_steps: u64,
    /// When simulated time was last dropped (frames too slow), s of flight.
    behind_at_s: Option<f64>,
    /// How much was dropped then, s.
    behind_last_s: f64,
    /// Configurations flown beside this one (compare mode).
    pub ghosts: Vec<Ghost>,
    /// The mixer's request (a body moment and thrust) and its flight.
    pub mixer: MixerInput,
    /// The input sequences listed (edited through [`LiveSim::set_sequences`] or in place, then checked on flying).
    pub sequences: Vec<crate::physics::sequences::Sequence>,
    sequence_play: Option<SequencePlay>,
    /// The peak |p|, |q|, |r| of the last sequences flown (or flying), rad/s.
    pub sequence_peaks_rad_s: Option<[f64; 3]>,
}

impl LiveSim {
    /// A preset, trimmed and hovering.
    pub fn new(preset: Preset) -> Self {
        let config = LiveConfig::preset(preset);
        let mut s = Self::from_config(config).unwrap_or_else(|_| unreachable!("presets are valid"));
        s.trim();
        s.reset();
        s
    }

    /// Starts from a configuration (checked).
    pub fn from_config(config: LiveConfig) -> Result<Self, AppError> {
        let vehicle = config.to_vehicle()?;
        let env = config.to_environment()?;
        let main = Flight::new(vehicle, env)?;
        let mut s = Self {
            config,
            paused: false,
            time_scale: 1.0,
            main,
            accumulator_s: 0.0,
            behind_s: 0.0,
            manoeuvre: None,
            last_peak: None,
            result: None,
            runaway: None,
            notice: None,
            info: None,
            steps_total: 0,
            gains: Gains::default(),
            stabilised: false,
            sticks: Sticks::default(),
            step_steps: 1,
            behind_at_s: None,
            behind_last_s: 0.0,
            ghosts: Vec::new(),
            mixer: MixerInput::default(),
            sequences: Vec::new(),
            sequence_play: None,
            sequence_peaks_rad_s: None,
            history: history::ConfigHistory::default(),
            tables: crate::app::tables::TableFetches::default(),
        };
        s.reset();
        Ok(s)
    }

    pub fn vehicle(&self) -> &Vehicle {
        self.main.vehicle()
    }

    pub fn environment(&self) -> &Environment {
        self.main.environment()
    }

    pub fn state(&self) -> &State {
        self.main.state()
    }

    pub fn t_s(&self) -> f64 {
        self.main.t_s()
    }

    pub fn steps_total(&self) -> u64 {
        self.steps_total
    }

    /// Each motor's output at the current state.
    pub fn motor_outputs(&self) -> Vec<MotorOutput> {
        self.main.motor_outputs()
    }

    /// The plot history of the main vehicle.
    pub fn history(&self) -> &std::collections::VecDeque<Sample> {
        &self.main.history
    }

    /// The manoeuvre in progress (or finished and held), if any.
    pub fn manoeuvre(&self) -> Option<&Manoeuvre> {
        self.manoeuvre.as_ref()
    }

    /// Back to rest at the origin; history and trail cleared (ghosts too).
    /// A manoeuvre in progress ends and gives back the configuration it changed.
    pub fn reset(&mut self) {
        self.cancel_mix();
        self.cancel_sequences();
        if let Some(m) = self.manoeuvre.take() {
            self.restore_after(m);
        }
        self.runaway = None;
        let rpm = self.config.rpm_commands();
        self.main.reset(&rpm);
        for g in &mut self.ghosts {
            let trim = g.flight.trim().map(<[f64]>::to_vec).unwrap_or_default();
            g.flight.reset(&trim);
        }
        self.accumulator_s = 0.0;
        self.manoeuvre = None;
        self.notice = None;
        self.refresh_outputs();
    }

    /// Sets the commands to the trim of the current vehicle (reports when none exists).
    pub fn trim(&mut self) {
        match self.main.trim_solution() {
            Ok(t) => {
                let t = t.clone();
                // The servo angles the trim solved become the motors' tilts.
                if let Some(c) = self.config.with_solved_servos(&t) {
                    if let Err(e) = self.set_config(c) {
                        self.notice = Some(e.to_string());
                        return;
                    }
                }
                self.config.set_rpm_commands(&t.rpm);
                self.notice = None;
                self.refresh_outputs();
            }
            Err(e) => self.notice = Some(e.to_string()),
        }
    }

    /// Applies an edited configuration; the physics sees it from the next step.
    /// A configuration the model refuses leaves the current one in place.
    pub fn set_config(&mut self, config: LiveConfig) -> Result<(), AppError> {
        let vehicle = config.to_vehicle()?;
        let env = config.to_environment()?;
        // Check both before changing either, so a refusal changes nothing.
        crate::physics::Simulator::new(vehicle.clone(), env, DT_S)?;
        let was_stabilised = self.main.controller().is_some();
        let mut lost = None;
        if let Err(e) = self.main.set_environment(env) {
            lost = Some(e);
        }
        if let Err(e) = self.main.set_vehicle(vehicle) {
            lost = Some(e);
        }
        for g in &mut self.ghosts {
            if let Err(e) = g.flight.set_environment(env) {
                g.flight.stopped = Some(format!("the new environment: {e}"));
            }
        }
        self.config = config;
        if let (true, Some(e)) = (was_stabilised, lost) {
            // The allocation follows the new geometry; one it cannot fly drops to direct commands.
            self.set_stabilised(false)?;
            self.notice = Some(format!("stabilised flight off: {e}"));
        }
        self.refresh_outputs();
        Ok(())
    }

    /// Whether the stabilising controller flies the vehicle.
    pub fn stabilised(&self) -> bool {
        self.stabilised
    }

    /// The controller, when stabilised (for its status).
    pub fn controller(&self) -> Option<&Controller> {
        self.main.controller()
    }

    /// Turns the stabilising controller on or off. On, it takes over from the
    /// motor sliders (and stops a manoeuvre replay); a geometry it cannot fly
    /// is refused with the reason and direct commands stay. A ghost the
    /// controller cannot fly keeps its trim commands and says so.
    pub fn set_stabilised(&mut self, on: bool) -> Result<(), AppError> {
        if on {
            self.cancel_mix();
            self.cancel_sequences();
            if let Some(m) = self.manoeuvre.take() {
                self.restore_after(m);
            }
        }
        if !on {
            if self.stabilised {
                // Hand back to the sliders at the speeds the controller last used.
                let rpm = self.main.motor_rpm().to_vec();
                self.config.set_rpm_commands(&rpm);
            }
            self.stabilised = false;
            self.main.set_controller(None)?;
            for g in &mut self.ghosts {
                g.flight.set_controller(None)?;
            }
            return Ok(());
        }
        self.main.set_controller(Some(&self.gains))?;
        self.stabilised = true;
        for g in &mut self.ghosts {
            if let Err(e) = g.flight.set_controller(Some(&self.gains)) {
                g.flight.stopped = Some(format!("cannot fly stabilised: {e}"));
            }
        }
        Ok(())
    }

    /// Replaces the controller's gains (checked; the integrators are kept).
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), AppError> {
        gains.validate("controller")?;
        self.gains = gains;
        if let Err(e) = self.main.set_gains(&self.gains) {
            self.stabilised = false;
            self.main.set_controller(None)?;
            self.notice = Some(format!("stabilised flight off: {e}"));
        }
        for g in &mut self.ghosts {
            if let Err(e) = g.flight.set_gains(&self.gains) {
                g.flight.stopped = Some(format!("the new gains: {e}"));
            }
        }
        Ok(())
    }

    /// Flies these presets beside the vehicle (replacing any compared ones),
    /// each on the paper's propeller table.
    pub fn compare_presets(&mut self, presets: &[Preset]) -> Result<(), AppError> {
        self.ghosts.clear();
        let prop = crate::formats::propeller_csv::apc_9x45mr();
        for p in presets {
            self.add_ghost(p.label(), Some(*p), p.vehicle(&prop))?;
        }
        Ok(())
    }

    /// Flies `vehicle` beside the main configuration (at most [`MAX_GHOSTS`]).
    pub fn add_ghost(
        &mut self,
        label: &str,
        preset: Option<Preset>,
        vehicle: Vehicle,
    ) -> Result<(), AppError> {
        if self.ghosts.len() >= MAX_GHOSTS {
            return Err(AppError::field(
                "compare",
                format!("at most {MAX_GHOSTS} configurations beside this one"),
            ));
        }
        let mut flight = Flight::new(vehicle.clone(), *self.environment())
            .map_err(|e| AppError::from(e).context(label))?;
        if let Err(e) = flight.trim() {
            return Err(AppError::from(e.clone()).context(label));
        }
        if self.stabilised {
            flight
                .set_controller(Some(&self.gains))
                .map_err(|e| AppError::from(e).context(label))?;
        }
        self.ghosts.push(Ghost {
            label: label.to_owned(),
            preset,
            base_vehicle: vehicle,
            flight,
        });
        self.reset();
        Ok(())
    }

    /// Stops comparing with ghost `i`.
    pub fn remove_ghost(&mut self, i: usize) {
        if i < self.ghosts.len() {
            self.ghosts.remove(i);
        }
    }

    /// Re-evaluates the motors at the current state and commands (for display).
    fn refresh_outputs(&mut self) {
        self.fill_inputs(false);
        self.main.refresh();
    }

    /// The inputs of the next step of every flight: the manoeuvre on each
    /// one's own trim; the same sticks under each one's controller; or the
    /// main commands, and for a ghost their offsets from the main trim on
    /// its own trim. `control` runs the controllers (once per step); without
    /// it their last commands are kept (for display).
    fn fill_inputs(&mut self, control: bool) {
        let k = self.main.step_index();
        let setpoint = self.sticks.setpoint(&self.gains);
        let direct = self.config.rpm_commands();
        if self.manoeuvre.is_none() && self.fill_sequence_inputs() {
            return;
        }
        match &self.manoeuvre {
            Some(m) => self
                .main
                .set_inputs(|inputs| m.run.inputs_at(k, &m.base_rpm, inputs)),
            None if self.stabilised => {
                if control || self.main.commands().len() != direct.len() {
                    self.main.control(&setpoint);
                }
            }
            None => self.main.set_rpm(direct.iter().copied()),
        }
        if !control {
            return;
        }
        let offsets: Vec<f64> = match self.main.trim() {
            Ok(t) => direct.iter().zip(t).map(|(c, t)| c - t).collect(),
            Err(_) => vec![],
        };
        for g in &mut self.ghosts {
            let Ok(trim) = g.flight.trim().map(<[f64]>::to_vec) else {
                continue;
            };
            match &self.manoeuvre {
                Some(m) => g
                    .flight
                    .set_inputs(|inputs| m.run.inputs_at(k, &trim, inputs)),
                None if self.stabilised && g.flight.control(&setpoint) => {}
                None => g.flight.set_rpm(
                    trim.iter()
                        .enumerate()
                        .map(|(i, t)| t + offsets.get(i).copied().unwrap_or(0.0)),
                ),
            }
        }
    }

    /// One physics step. A diverging step is undone, the run paused and a
    /// notice set; a diverging ghost stops with its message, the main run goes on.
    pub fn step_once(&mut self) {
        self.fill_inputs(true);
        for g in &mut self.ghosts {
            if let Err(e) = g.flight.step() {
                // The ghost stops; the reason stays in `stopped` (shown in its
                // row and in getState()) and the main run goes on.
                debug_assert_eq!(g.flight.stopped, Some(e.to_string()));
            }
        }
        if let Err(e) = self.main.step() {
            self.main.stopped = None;
            self.paused = true;
            self.notice = Some(format!("{e}. Press Reset."));
            return;
        }
        self.steps_total += 1;
        self.after_step();
    }

    /// Pauses and advances `n` steps (the Step button).
    pub fn step(&mut self, n: u64) {
        self.paused = true;
        for _ in 0..n {
            self.step_once();
        }
        self.refresh_outputs();
    }

    /// The simulated time dropped lately (within [`BEHIND_NOTICE_S`] of
    /// flight), s, for a passing notice; None when the app keeps up.
    pub fn recently_behind(&self) -> Option<f64> {
        let at = self.behind_at_s?;
        (self.t_s() - at < BEHIND_NOTICE_S).then_some(self.behind_last_s)
    }

    /// Advances by a frame's wall time: `time_scale * wall_dt` of simulated
    /// time in whole steps. Returns the steps taken.
    pub fn advance(&mut self, wall_dt_s: f64) -> u64 {
        if self.paused || !wall_dt_s.is_finite() || wall_dt_s <= 0.0 {
            return 0;
        }
        self.accumulator_s += wall_dt_s * self.time_scale;
        if self.accumulator_s > MAX_CATCH_UP_S {
            let dropped = self.accumulator_s - MAX_CATCH_UP_S;
            self.behind_s += dropped;
            self.behind_last_s = match self.behind_at_s {
                Some(t) if self.t_s() - t < BEHIND_NOTICE_S => self.behind_last_s + dropped,
                _ => dropped,
            };
            self.behind_at_s = Some(self.t_s());
            self.accumulator_s = MAX_CATCH_UP_S;
        }
        // Whole steps in the accumulated time; the 1e-6 step tolerance keeps
        // decimal frame times (0.1 s = 100 steps) from losing a step to rounding.
        let due = (self.accumulator_s / DT_S + 1e-6).floor() as u64;
        self.accumulator_s = (self.accumulator_s - due as f64 * DT_S).max(0.0);
        let mut steps = 0;
        while steps < due && !self.paused {
            self.step_once();
            steps += 1;
        }
        self.refresh_outputs();
        steps
    }
}
