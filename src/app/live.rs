//! The live simulation behind the app: a fixed-step physics core paced to
//! real time, the manual motor commands, replayed manoeuvres, a history for
//! the plots, and the JSON the embedding API returns. No egui in here.

use std::collections::VecDeque;

use glam::DVec3;
use serde::Serialize;

use crate::app::config::{ConfigPatch, LiveConfig};
use crate::physics::experiments::{self, Experiment, PEAK_WINDOW_S};
use crate::physics::presets::{Preset, VTAIL_YAW_MASS_KG};
use crate::physics::scenario::RunSpec;
use crate::physics::trim::trim;
use crate::physics::{Environment, Inputs, MotorOutput, Simulator, State, Vehicle};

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
        let sim =
            Simulator::new(vehicle, Environment::default(), DT_S).map_err(|e| e.to_string())?;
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
        };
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

    /// Back to rest at the origin; history and trail cleared.
    pub fn reset(&mut self) {
        let rpm = self.config.rpm_commands();
        self.sim.reset(State::default(), &rpm);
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
        self.sim.set_vehicle(vehicle).map_err(|e| e.to_string())?;
        self.config = config;
        self.refresh_outputs();
        Ok(())
    }

    /// Re-evaluates the motors at the current state and commands (for display).
    fn refresh_outputs(&mut self) {
        self.fill_inputs();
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
        let sc = experiments::scenario(
            Preset::Normal,
            experiment,
            &crate::physics::Propeller::apc_9x45mr(),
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

    fn fill_inputs(&mut self) {
        let k = self.sim.step_index();
        match &self.manoeuvre {
            Some(m) => m.run.inputs_at(k, &m.base_rpm, &mut self.inputs),
            None => {
                self.inputs.rpm = self.config.rpm_commands();
                self.inputs.force_dist_body_n = DVec3::ZERO;
                self.inputs.torque_dist_body_n_m = DVec3::ZERO;
            }
        }
    }

    /// One physics step. A diverging step is undone, the run paused and a notice set.
    pub fn step_once(&mut self) {
        self.fill_inputs();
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
        }
        if k.is_multiple_of(TRAIL_EVERY_STEPS) {
            self.trail.push_back(self.sim.state().position_nav_m);
            while self.trail.len() > TRAIL_POINTS {
                self.trail.pop_front();
            }
        }
    }

    fn record(&mut self) {
        let s = self.sim.state();
        let out = self.sim.motor_outputs();
        self.history.push_back(Sample {
            t_s: self.sim.t_s(),
            euler_rad: s.euler_rad().to_array(),
            rate_rad_s: s.rate_body_rad_s.to_array(),
            thrust_n: out.iter().map(|o| o.thrust_n).collect(),
            j: out.iter().map(|o| o.j).collect(),
            v_axial_m_s: out.iter().map(|o| o.v_axial_m_s).collect(),
        });
        let cutoff = self.sim.t_s() - HISTORY_S;
        while self.history.front().is_some_and(|f| f.t_s < cutoff) {
            self.history.pop_front();
        }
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
        let sc = crate::physics::scenario::Scenario {
            name: format!("tiltlab-{}", self.config.preset),
            vehicle: self.sim.vehicle().clone(),
            environment: *self.sim.environment(),
            initial: State::default(),
            controller: None,
            run: RunSpec {
                duration_s: 10.0,
                dt_s: DT_S,
                base_rpm: crate::physics::scenario::BaseRpm::Values(self.config.rpm_commands()),
                steps: vec![],
                disturbances: vec![],
                setpoints: vec![],
            },
        };
        let text = sc.to_file().to_toml();
        // Check it reads back before offering it.
        crate::physics::scenario::ScenarioFile::from_toml(&text)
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
        })
    }
}
