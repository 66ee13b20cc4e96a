//! The live simulation behind the app: a fixed-step physics core paced to
//! real time, the manual motor commands, replayed manoeuvres, a history for
//! the plots, and the JSON the embedding API returns. No egui in here.

use std::collections::VecDeque;

use glam::DVec3;
use serde::Serialize;

use crate::app::config::{ConfigPatch, LiveConfig};
use crate::physics::control::{Controller, Gains, Sticks};
use crate::physics::presets::{Preset, VTAIL_YAW_MASS_KG};
use crate::physics::run::RunSpec;
use crate::physics::trim::trim;
use crate::physics::{Environment, Inputs, MotorOutput, Simulator, State, Vehicle};
use crate::studies::experiments::{self, Experiment, PEAK_WINDOW_S};

/// Fixed physics step, s (MODEL.md default).
pub const DT_S: f64 = 0.001;
/// Most simulated time one frame may catch up on; beyond it the lag is
/// dropped and counted in [`LiveSim::behind_s`] (shown in the app).
pub const MAX_CATCH_UP_S: f64 = 0.25;
/// Plot history: a sample every this many steps...
pub const SAMPLE_EVERY_STEPS: u64 = 5;
/// ...over this window, s.
pub const HISTORY_S: f64 = 12.0;
/// Trail: a point every this many steps, at most this many points.
const TRAIL_EVERY_STEPS: u64 = 20;
const TRAIL_POINTS: usize = 3000;

/// One plotted instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    pub euler_rad: [f64; 3],
    pub rate_rad_s: [f64; 3],
    pub thrust_n: Vec<f64>,
    pub j: Vec<f64>,
    pub v_axial_m_s: Vec<f64>,
}

/// A manoeuvre being replayed.
#[derive(Clone, Debug)]
struct Manoeuvre {
    experiment: Experiment,
    run: RunSpec,
    base_rpm: Vec<f64>,
    peak: f64,
}

/// The result of a finished manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakReport {
    pub experiment: &'static str,
    /// Body axis: 0 roll (p), 1 pitch (q), 2 yaw (r).
    pub axis: usize,
    pub peak_rate_rad_s: f64,
}

/// The most configurations compared beside the main one.
pub const MAX_GHOSTS: usize = 2;

/// A configuration flown beside the main one from the same inputs (compare mode).
pub struct Ghost {
    /// What it is (a preset's label, or "snapshot").
    pub label: String,
    /// Its preset, when it is one (a manoeuvre then flies the paper's variant).
    pub preset: Option<Preset>,
    base_vehicle: Vehicle,
    sim: Simulator,
    trim_rpm: Vec<f64>,
    controller: Option<Controller>,
    inputs: Inputs,
    pub history: VecDeque<Sample>,
    pub trail: VecDeque<DVec3>,
    /// Set when it diverged (it stops; the main run goes on).
    pub stopped: Option<String>,
}

impl Ghost {
    pub fn vehicle(&self) -> &Vehicle {
        self.sim.vehicle()
    }

    pub fn state(&self) -> &State {
        self.sim.state()
    }

    pub fn motor_outputs(&self) -> &[MotorOutput] {
        self.sim.motor_outputs()
    }
}

/// The live simulation.
pub struct LiveSim {
    pub config: LiveConfig,
    pub paused: bool,
    /// 0.1 .. 4.
    pub time_scale: f64,
    sim: Simulator,
    accumulator_s: f64,
    /// Simulated time dropped because frames came too slowly, s.
    pub behind_s: f64,
    pub history: VecDeque<Sample>,
    pub trail: VecDeque<DVec3>,
    manoeuvre: Option<Manoeuvre>,
    pub last_peak: Option<PeakReport>,
    /// A visible notice (divergence, refused input).
    pub notice: Option<String>,
    inputs: Inputs,
    steps_total: u64,
    /// The stabilising controller's gains (kept while it is off).
    pub gains: Gains,
    /// The stabilising controller when flying stabilised (None: direct motor commands).
    controller: Option<Controller>,
    /// The pilot's sticks (keyboard, gamepad, on-screen), read by the controller.
    pub sticks: Sticks,
    /// The trim of the current vehicle, when it has one.
    trim_rpm: Option<Vec<f64>>,
    /// Configurations flown beside this one (compare mode).
    pub ghosts: Vec<Ghost>,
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

    /// Starts from a saved configuration (checked).
    pub fn from_config(config: LiveConfig) -> Result<Self, String> {
        let vehicle = config.to_vehicle().map_err(|e| e.to_string())?;
        let env = config.to_environment().map_err(|e| e.to_string())?;
        let sim = Simulator::new(vehicle, env, DT_S).map_err(|e| e.to_string())?;
        let mut s = Self {
            config,
            paused: false,
            time_scale: 1.0,
            sim,
            accumulator_s: 0.0,
            behind_s: 0.0,
            history: VecDeque::new(),
            trail: VecDeque::new(),
            manoeuvre: None,
            last_peak: None,
            notice: None,
            inputs: Inputs::default(),
            steps_total: 0,
            gains: Gains::default(),
            controller: None,
            sticks: Sticks::default(),
            trim_rpm: None,
            ghosts: Vec::new(),
        };
        s.trim_rpm = trim(s.sim.vehicle(), s.sim.environment())
            .ok()
            .map(|t| t.rpm);
        s.reset();
        Ok(s)
    }

    pub fn vehicle(&self) -> &Vehicle {
        self.sim.vehicle()
    }

    pub fn environment(&self) -> &Environment {
        self.sim.environment()
    }

    pub fn state(&self) -> &State {
        self.sim.state()
    }

    pub fn t_s(&self) -> f64 {
        self.sim.t_s()
    }

    pub fn steps_total(&self) -> u64 {
        self.steps_total
    }

    /// Each motor's output at the current state.
    pub fn motor_outputs(&self) -> &[MotorOutput] {
        self.sim.motor_outputs()
    }

    /// The manoeuvre in progress, if any.
    pub fn manoeuvre(&self) -> Option<Experiment> {
        self.manoeuvre.as_ref().map(|m| m.experiment)
    }

    /// Back to rest at the origin; history and trail cleared (ghosts too).
    pub fn reset(&mut self) {
        let rpm = self.config.rpm_commands();
        self.sim.reset(State::default(), &rpm);
        if let Some(c) = &mut self.controller {
            c.reset(&State::default());
        }
        for g in &mut self.ghosts {
            g.sim.reset(State::default(), &g.trim_rpm);
            if let Some(c) = &mut g.controller {
                c.reset(&State::default());
            }
            g.history.clear();
            g.trail.clear();
            g.stopped = None;
        }
        self.history.clear();
        self.trail.clear();
        self.accumulator_s = 0.0;
        self.manoeuvre = None;
        self.notice = None;
        self.refresh_outputs();
        self.record();
    }

    /// Sets the commands to the trim of the current vehicle (reports when none exists).
    pub fn trim(&mut self) {
        match trim(self.sim.vehicle(), self.sim.environment()) {
            Ok(t) => {
                self.config.set_rpm_commands(&t.rpm);
                self.notice = None;
                self.refresh_outputs();
            }
            Err(e) => self.notice = Some(e.to_string()),
        }
    }

    /// Applies an edited configuration; the physics sees it from the next step.
    /// A configuration the model refuses leaves the current one in place.
    pub fn set_config(&mut self, config: LiveConfig) -> Result<(), String> {
        let vehicle = config.to_vehicle().map_err(|e| e.to_string())?;
        let env = config.to_environment().map_err(|e| e.to_string())?;
        self.sim.set_vehicle(vehicle).map_err(|e| e.to_string())?;
        if env != *self.sim.environment() {
            self.sim.set_environment(env).map_err(|e| e.to_string())?;
            for g in &mut self.ghosts {
                let _ = g.sim.set_environment(env);
            }
        }
        self.config = config;
        self.trim_rpm = trim(self.sim.vehicle(), self.sim.environment())
            .ok()
            .map(|t| t.rpm);
        if self.controller.is_some() {
            // The allocation follows the new geometry; one it cannot fly drops to direct commands.
            if let Err(e) = self.build_controller() {
                self.controller = None;
                self.notice = Some(format!("stabilised flight off: {e}"));
            }
        }
        self.refresh_outputs();
        Ok(())
    }

    fn build_controller(&mut self) -> Result<(), String> {
        let mut c = Controller::new(
            self.sim.vehicle(),
            self.sim.environment(),
            self.gains.clone(),
        )
        .map_err(|e| e.to_string())?;
        c.reset(self.sim.state());
        self.controller = Some(c);
        Ok(())
    }

    /// Whether the stabilising controller flies the vehicle.
    pub fn stabilised(&self) -> bool {
        self.controller.is_some()
    }

    /// The controller, when stabilised (for its status).
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    /// Turns the stabilising controller on or off. On, it takes over from the
    /// motor sliders (and stops a manoeuvre replay); a geometry it cannot fly
    /// is refused with the reason and direct commands stay.
    pub fn set_stabilised(&mut self, on: bool) -> Result<(), String> {
        if !on {
            if self.controller.take().is_some() {
                // Hand back to the sliders at the speeds the controller last used.
                let rpm: Vec<f64> = self.sim.motor_rpm().to_vec();
                self.config.set_rpm_commands(&rpm);
            }
            for g in &mut self.ghosts {
                g.controller = None;
            }
            return Ok(());
        }
        self.build_controller()?;
        self.manoeuvre = None;
        for g in &mut self.ghosts {
            g.controller =
                Controller::new(g.sim.vehicle(), g.sim.environment(), self.gains.clone())
                    .ok()
                    .map(|mut c| {
                        c.reset(g.sim.state());
                        c
                    });
        }
        Ok(())
    }

    /// Replaces the controller's gains (checked; the integrators are kept).
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), String> {
        gains.validate("controller").map_err(|e| e.to_string())?;
        let max_rpm_changed = gains.max_rpm != self.gains.max_rpm;
        self.gains = gains;
        if max_rpm_changed && self.controller.is_some() {
            if let Err(e) = self.build_controller() {
                self.controller = None;
                self.notice = Some(format!("stabilised flight off: {e}"));
            }
        } else if let Some(c) = &mut self.controller {
            c.set_gains(self.gains.clone()).map_err(|e| e.to_string())?;
        }
        for g in &mut self.ghosts {
            if let Some(c) = &mut g.controller {
                let _ = c.set_gains(self.gains.clone());
            }
        }
        Ok(())
    }

    /// Flies `vehicle` beside the main configuration (at most [`MAX_GHOSTS`]).
    pub fn add_ghost(
        &mut self,
        label: &str,
        preset: Option<Preset>,
        vehicle: Vehicle,
    ) -> Result<(), String> {
        if self.ghosts.len() >= MAX_GHOSTS {
            return Err(format!(
                "at most {MAX_GHOSTS} configurations beside this one"
            ));
        }
        let env = *self.sim.environment();
        let t = trim(&vehicle, &env).map_err(|e| format!("{label}: {e}"))?;
        let mut sim = Simulator::new(vehicle.clone(), env, DT_S).map_err(|e| e.to_string())?;
        sim.reset(State::default(), &t.rpm);
        let controller = if self.controller.is_some() {
            Some(
                Controller::new(&vehicle, &env, self.gains.clone())
                    .map_err(|e| format!("{label}: {e}"))?,
            )
        } else {
            None
        };
        let n = vehicle.motors.len();
        self.ghosts.push(Ghost {
            label: label.to_owned(),
            preset,
            base_vehicle: vehicle,
            sim,
            trim_rpm: t.rpm,
            controller,
            inputs: Inputs {
                rpm: vec![0.0; n],
                ..Default::default()
            },
            history: VecDeque::new(),
            trail: VecDeque::new(),
            stopped: None,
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

    /// The ghosts' inputs this step: the manoeuvre on each one's own trim,
    /// the same sticks under its own controller, or the main commands' offsets
    /// from the main trim on each one's own trim.
    fn fill_ghost_inputs(&mut self, k: u64) {
        if self.ghosts.is_empty() {
            // Every live step comes here: nothing to allocate without ghosts.
            return;
        }
        let main_offsets: Vec<f64> = match &self.trim_rpm {
            Some(t) => self.inputs.rpm.iter().zip(t).map(|(c, t)| c - t).collect(),
            None => vec![],
        };
        let setpoint = self.sticks.setpoint(&self.gains);
        for g in &mut self.ghosts {
            if g.stopped.is_some() {
                continue;
            }
            if let Some(m) = &self.manoeuvre {
                m.run.inputs_at(k, &g.trim_rpm, &mut g.inputs);
            } else if let (Some(c), true) = (&mut g.controller, self.controller.is_some()) {
                let rpm = c.update(g.sim.state(), &setpoint, DT_S);
                g.inputs.rpm.clear();
                g.inputs.rpm.extend_from_slice(rpm);
                g.inputs.force_dist_body_n = DVec3::ZERO;
                g.inputs.torque_dist_body_n_m = DVec3::ZERO;
            } else {
                g.inputs.rpm.clear();
                g.inputs.rpm.extend(
                    g.trim_rpm
                        .iter()
                        .enumerate()
                        .map(|(i, t)| t + main_offsets.get(i).copied().unwrap_or(0.0)),
                );
                g.inputs.force_dist_body_n = DVec3::ZERO;
                g.inputs.torque_dist_body_n_m = DVec3::ZERO;
            }
        }
    }

    /// Re-evaluates the motors at the current state and commands (for display).
    fn refresh_outputs(&mut self) {
        self.fill_inputs(false);
        self.sim.evaluate(&self.inputs);
    }

    /// Applies a JSON patch (the embedding API), atomically.
    pub fn apply_patch_json(&mut self, json: &str) -> Result<(), String> {
        let patch = ConfigPatch::from_json(json)?;
        let mut config = self.config.clone();
        patch.apply_to(&mut config)?;
        self.set_config(config)?;
        if patch.trim == Some(true) {
            self.trim();
        }
        if let Some(st) = patch.sticks {
            for (k, v) in st.iter().enumerate() {
                if !(v.is_finite() && (-1.0..=1.0).contains(v)) {
                    return Err(format!("sticks[{k}]: must be within -1..=1, got {v}"));
                }
            }
            self.sticks = Sticks {
                roll: st[0],
                pitch: st[1],
                yaw: st[2],
                throttle: st[3],
            };
        }
        if let Some(keys) = &patch.compare {
            let mut presets = Vec::new();
            for (i, k) in keys.iter().enumerate() {
                let p = Preset::from_key(k).ok_or_else(|| {
                    format!("compare[{i}]: unknown preset \"{k}\" (normal, dihedral, vtail)")
                })?;
                presets.push(p);
            }
            if presets.len() > MAX_GHOSTS {
                return Err(format!(
                    "compare: at most {MAX_GHOSTS} presets, got {}",
                    presets.len()
                ));
            }
            self.ghosts.clear();
            for p in presets {
                self.add_ghost(
                    p.label(),
                    Some(p),
                    p.vehicle(&crate::formats::propeller_csv::apc_9x45mr()),
                )?;
            }
        }
        if patch.reset == Some(true) {
            self.reset();
        }
        if let Some(on) = patch.stabilised {
            self.set_stabilised(on)?;
        }
        if let Some(p) = patch.paused {
            self.paused = p;
        }
        if let Some(t) = patch.time_scale {
            self.time_scale = t;
        }
        Ok(())
    }

    /// Replays one of the paper's manoeuvres from trim: rest at the origin,
    /// the trim speeds, and the paper's input at its time (MODEL.md).
    pub fn start_manoeuvre(&mut self, experiment: Experiment) {
        let preset = Preset::from_key(&self.config.preset);
        if preset == Some(Preset::VTail) && experiment == Experiment::Yaw {
            // The paper's V-tail yaw test flies 1.5 kg.
            self.config.mass_kg = VTAIL_YAW_MASS_KG;
            if let Err(e) = self.set_config(self.config.clone()) {
                self.notice = Some(e);
                return;
            }
        }
        let trimmed = match trim(self.sim.vehicle(), self.sim.environment()) {
            Ok(t) => t.rpm,
            Err(e) => {
                self.notice = Some(format!("cannot replay {}: {e}", experiment.key()));
                return;
            }
        };
        self.config.set_rpm_commands(&trimmed);
        // The paper's manoeuvres are open loop.
        self.controller = None;
        for g in &mut self.ghosts {
            g.controller = None;
            let mut v = g.base_vehicle.clone();
            if g.preset == Some(Preset::VTail) && experiment == Experiment::Yaw {
                v.mass_kg = VTAIL_YAW_MASS_KG;
            }
            if let (Ok(t), Ok(())) = (trim(&v, self.sim.environment()), g.sim.set_vehicle(v)) {
                g.trim_rpm = t.rpm;
            }
        }
        let sc = experiments::scenario(
            Preset::Normal,
            experiment,
            &crate::formats::propeller_csv::apc_9x45mr(),
        );
        self.reset();
        self.manoeuvre = Some(Manoeuvre {
            experiment,
            run: sc.run,
            base_rpm: trimmed,
            peak: 0.0,
        });
        self.last_peak = None;
        self.paused = false;
    }

    /// The main inputs of the next step; `control` runs the controller (once
    /// per step), else its last command is kept (for display).
    fn fill_inputs(&mut self, control: bool) {
        let k = self.sim.step_index();
        match (&self.manoeuvre, &mut self.controller) {
            (Some(m), _) => m.run.inputs_at(k, &m.base_rpm, &mut self.inputs),
            (None, Some(c)) => {
                if control || self.inputs.rpm.len() != self.sim.vehicle().motors.len() {
                    let sp = self.sticks.setpoint(&self.gains);
                    let rpm = c.update(self.sim.state(), &sp, DT_S);
                    self.inputs.rpm.clear();
                    self.inputs.rpm.extend_from_slice(rpm);
                }
                self.inputs.force_dist_body_n = DVec3::ZERO;
                self.inputs.torque_dist_body_n_m = DVec3::ZERO;
            }
            (None, None) => {
                self.inputs.rpm = self.config.rpm_commands();
                self.inputs.force_dist_body_n = DVec3::ZERO;
                self.inputs.torque_dist_body_n_m = DVec3::ZERO;
            }
        }
    }

    /// One physics step. A diverging step is undone, the run paused and a notice set.
    pub fn step_once(&mut self) {
        self.fill_inputs(true);
        let k0 = self.sim.step_index();
        self.fill_ghost_inputs(k0);
        for g in &mut self.ghosts {
            if g.stopped.is_none() {
                let before = *g.sim.state();
                if let Err(e) = g.sim.step(&g.inputs) {
                    g.sim.set_state(before);
                    g.stopped = Some(e.to_string());
                }
            }
        }
        let before = *self.sim.state();
        if let Err(e) = self.sim.step(&self.inputs) {
            self.sim.set_state(before);
            self.paused = true;
            self.notice = Some(format!("{e}. Press Reset."));
            return;
        }
        self.steps_total += 1;
        let k = self.sim.step_index();
        if let Some(m) = &mut self.manoeuvre {
            let t = self.sim.t_s();
            let t0 = m.experiment.input_start_s();
            if t >= t0 && t <= t0 + PEAK_WINDOW_S + 1e-9 {
                m.peak = m
                    .peak
                    .max(self.sim.state().rate_body_rad_s[m.experiment.axis()].abs());
            }
            if t > t0 + PEAK_WINDOW_S && self.last_peak.is_none() {
                self.last_peak = Some(PeakReport {
                    experiment: m.experiment.key(),
                    axis: m.experiment.axis(),
                    peak_rate_rad_s: m.peak,
                });
            }
        }
        if k.is_multiple_of(SAMPLE_EVERY_STEPS) {
            self.refresh_outputs();
            self.record();
            for g in &mut self.ghosts {
                if g.stopped.is_none() {
                    g.sim.evaluate(&g.inputs);
                    let t = g.sim.t_s();
                    push_sample(
                        &mut g.history,
                        sample(t, g.sim.state(), g.sim.motor_outputs()),
                    );
                }
            }
        }
        if k.is_multiple_of(TRAIL_EVERY_STEPS) {
            push_trail(&mut self.trail, self.sim.state().position_nav_m);
            for g in &mut self.ghosts {
                push_trail(&mut g.trail, g.sim.state().position_nav_m);
            }
        }
    }

    fn record(&mut self) {
        let s = sample(self.sim.t_s(), self.sim.state(), self.sim.motor_outputs());
        push_sample(&mut self.history, s);
    }

    /// Advances by a frame's wall time: `time_scale * wall_dt` of simulated
    /// time in whole steps. Returns the steps taken.
    pub fn advance(&mut self, wall_dt_s: f64) -> u64 {
        if self.paused || !wall_dt_s.is_finite() || wall_dt_s <= 0.0 {
            return 0;
        }
        self.accumulator_s += wall_dt_s * self.time_scale;
        if self.accumulator_s > MAX_CATCH_UP_S {
            self.behind_s += self.accumulator_s - MAX_CATCH_UP_S;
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

    /// The current configuration as a scenario file (10 s at the current commands).
    pub fn scenario_toml(&self) -> Result<String, String> {
        let sc = crate::physics::run::Scenario {
            name: format!("tiltlab-{}", self.config.preset),
            vehicle: self.sim.vehicle().clone(),
            environment: *self.sim.environment(),
            initial: State::default(),
            controller: None,
            run: RunSpec {
                duration_s: 10.0,
                dt_s: DT_S,
                base_rpm: crate::physics::run::BaseRpm::Values(self.config.rpm_commands()),
                steps: vec![],
                disturbances: vec![],
                setpoints: vec![],
            },
        };
        let text = crate::formats::scenario::ScenarioFile::from_scenario(&sc).to_toml();
        // Check it reads back before offering it.
        crate::formats::scenario::ScenarioFile::from_toml(&text)
            .and_then(|f| f.to_scenario(None))
            .map_err(|e| e.to_string())?;
        Ok(text)
    }

    /// `window.tiltlab.getState()`.
    pub fn state_json(&self, backend: &str) -> serde_json::Value {
        let s = self.sim.state();
        let e = s.euler_rad();
        let out = self.sim.motor_outputs();
        serde_json::json!({
            "t": self.sim.t_s(),
            "roll": e.x, "pitch": e.y, "yaw": e.z,
            "p": s.rate_body_rad_s.x, "q": s.rate_body_rad_s.y, "r": s.rate_body_rad_s.z,
            "position_nav_m": s.position_nav_m.to_array(),
            "velocity_nav_m_s": s.velocity_nav_m_s.to_array(),
            "rpm": out.iter().map(|o| o.rpm).collect::<Vec<_>>(),
            "rpm_command": self.config.rpm_commands(),
            "tilt_deg": self.config.motors.iter().map(|m| m.tilt_deg).collect::<Vec<_>>(),
            "spin": self.config.motors.iter().map(|m| m.spin.clone()).collect::<Vec<_>>(),
            "thrust_n": out.iter().map(|o| o.thrust_n).collect::<Vec<_>>(),
            "thrust_dir_body": self.sim.vehicle().motors.iter().map(|m| m.thrust_dir_body().to_array()).collect::<Vec<_>>(),
            "j": out.iter().map(|o| o.j).collect::<Vec<_>>(),
            "v_axial_m_s": out.iter().map(|o| o.v_axial_m_s).collect::<Vec<_>>(),
            "preset": self.config.preset,
            "mass_kg": self.config.mass_kg,
            "paused": self.paused,
            "time_scale": self.time_scale,
            "behind_s": self.behind_s,
            "steps": self.steps_total,
            "backend": backend,
            "manoeuvre": self.manoeuvre().map(|e| e.key()),
            "last_peak": self.last_peak,
            "notice": self.notice,
            "stabilised": self.stabilised(),
            "sticks": [self.sticks.roll, self.sticks.pitch, self.sticks.yaw, self.sticks.throttle],
            "ghosts": self.ghosts.iter().map(|g| {
                let e = g.state().euler_rad();
                serde_json::json!({
                    "label": g.label,
                    "roll": e.x, "pitch": e.y, "yaw": e.z,
                    "r": g.state().rate_body_rad_s.z,
                    "stopped": g.stopped,
                })
            }).collect::<Vec<_>>(),
        })
    }
}

fn sample(t_s: f64, s: &State, out: &[MotorOutput]) -> Sample {
    Sample {
        t_s,
        euler_rad: s.euler_rad().to_array(),
        rate_rad_s: s.rate_body_rad_s.to_array(),
        thrust_n: out.iter().map(|o| o.thrust_n).collect(),
        j: out.iter().map(|o| o.j).collect(),
        v_axial_m_s: out.iter().map(|o| o.v_axial_m_s).collect(),
    }
}

fn push_sample(history: &mut VecDeque<Sample>, s: Sample) {
    let cutoff = s.t_s - HISTORY_S;
    history.push_back(s);
    while history.front().is_some_and(|f| f.t_s < cutoff) {
        history.pop_front();
    }
}

fn push_trail(trail: &mut VecDeque<DVec3>, p: DVec3) {
    trail.push_back(p);
    while trail.len() > TRAIL_POINTS {
        trail.pop_front();
    }
}
