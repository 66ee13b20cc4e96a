//! The paper's manoeuvres in the app: flown from trim, watched for 3 s after
//! the input, then held with a result card (the peak rate, the same
//! manoeuvre on the other presets, the ratio to the normal quad), and the
//! configuration it changed given back. Also the guard that pauses free
//! open-loop flight once the vehicle has tumbled or flown off.

use serde::Serialize;

use crate::app::config::LiveConfig;
use crate::app::live::{LiveSim, PeakReport};
use crate::physics::presets::{Preset, VTAIL_YAW_MASS_KG};
use crate::physics::run::RunSpec;
use crate::physics::Axis;
use crate::studies::experiments::{self, Experiment, PEAK_WINDOW_S};

/// How long a manoeuvre is watched after its input ends, s (the window the
/// paper's figures plot).
pub const WATCH_AFTER_INPUT_S: f64 = 3.0;

/// Free flight pauses this far from where it started, m.
pub const MAX_DISTANCE_M: f64 = 50.0;

/// A manoeuvre being replayed, or finished and held.
#[derive(Clone, Debug)]
pub struct Manoeuvre {
    pub experiment: Experiment,
    pub(super) run: RunSpec,
    pub(super) base_rpm: Vec<f64>,
    /// The peak rate about the manoeuvre's axis so far, rad/s.
    pub peak_rate_rad_s: f64,
    /// The peak rate about the other two axes within 0.5 s of the input, rad/s.
    pub peak_cross_rate_rad_s: f64,
    /// The peak of the rotors' gyroscopic moment (all motors, vector norm)
    /// within 0.5 s of the input, N m.
    pub peak_gyroscopic_n_m: f64,
    /// Whether the watch window is over (the run is paused and held).
    pub done: bool,
    /// The configuration before the manoeuvre changed it (mass, speeds).
    restore: LiveConfig,
}

impl Manoeuvre {
    /// When the watch window ends, s.
    pub fn end_s(&self) -> f64 {
        self.experiment.input_start_s() + self.experiment.input_duration_s() + WATCH_AFTER_INPUT_S
    }
}

/// The result card of a finished manoeuvre.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ManoeuvreResult {
    pub experiment: Experiment,
    pub axis: Axis,
    /// What was flown: a preset, or `custom`.
    pub flown: &'static str,
    /// The peak |rate| about the axis within 0.5 s of the input, rad/s.
    pub peak_rate_rad_s: f64,
    /// The peak |rate| about the other two axes within 0.5 s of the input, rad/s.
    pub peak_cross_rate_rad_s: f64,
    /// The peak gyroscopic moment (vector norm over all motors) within 0.5 s
    /// of the input, N m.
    pub peak_gyroscopic_n_m: f64,
    /// The same manoeuvre on each preset, each from its own trim (the CLI's
    /// `tiltlab paper` figures).
    pub presets: Vec<PresetPeak>,
}

/// One preset's peak in a [`ManoeuvreResult`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PresetPeak {
    pub preset: Preset,
    /// The peak rate, rad/s (None when it could not be flown).
    pub peak_rate_rad_s: Option<f64>,
    /// Why it could not be flown.
    pub failed: Option<String>,
}

impl ManoeuvreResult {
    /// The peak over the normal quad's, the paper's comparison.
    pub fn ratio_to_normal(&self) -> Option<f64> {
        self.presets
            .iter()
            .find_map(|p| match (p.preset, p.peak_rate_rad_s) {
                (Preset::Normal, Some(n)) if n > 0.0 => Some(self.peak_rate_rad_s / n),
                _ => None,
            })
    }
}

/// The peak of `experiment` on `preset` from its own trim, as the CLI flies it.
fn preset_peak(preset: Preset, experiment: Experiment) -> PresetPeak {
    let prop = crate::formats::propeller_csv::apc_9x45mr();
    let stopped = match experiments::run(preset, experiment, &prop) {
        Ok((records, outcome)) => match outcome.stopped {
            None => {
                return PresetPeak {
                    preset,
                    peak_rate_rad_s: Some(experiments::manoeuvre_peak_rate(experiment, &records)),
                    failed: None,
                }
            }
            Some(e) => e,
        },
        Err(e) => e,
    };
    PresetPeak {
        preset,
        peak_rate_rad_s: None,
        failed: Some(stopped.to_string()),
    }
}

impl LiveSim {
    /// Replays one of the paper's manoeuvres from trim: rest at the origin,
    /// the trim speeds, and the paper's input at its time (MODEL.md). What it
    /// sets (the trim speeds, the paper's 1.5 kg for the V-tail's yaw test)
    /// is said in [`LiveSim::info`] and given back when it ends.
    pub fn start_manoeuvre(&mut self, experiment: Experiment) {
        // Flying it again starts from the configuration the first one found.
        let restore = match self.manoeuvre.take() {
            Some(m) => m.restore,
            None => self.config.clone(),
        };
        if let Err(e) = self.set_config(restore.clone()) {
            self.notice = Some(e.to_string());
            return;
        }
        if experiment.delta_rpm().is_some() && !self.config.on_paper_layout() {
            self.notice = Some(format!(
                "{experiment}: the paper's rpm pulses name motors M1..M4 on its square layout, \
                 which this vehicle does not have; the disturbance works on any vehicle"
            ));
            return;
        }
        let mut said = Vec::new();
        if self.config.preset == Some(crate::physics::frames::VehiclePreset::Paper(Preset::VTail))
            && experiment == Experiment::Yaw
        {
            said.push(format!(
                "the paper's yaw test flies the V-tail at {VTAIL_YAW_MASS_KG} kg (yours: {} kg)",
                restore.mass_kg
            ));
            self.config.mass_kg = VTAIL_YAW_MASS_KG;
            if let Err(e) = self.set_config(self.config.clone()) {
                self.notice = Some(e.to_string());
                return;
            }
        }
        let trimmed = match self.main.trim() {
            Ok(t) => t.to_vec(),
            Err(e) => {
                self.notice = Some(format!("cannot replay {experiment}: {e}"));
                return;
            }
        };
        said.push(format!(
            "from trim ({} rpm)",
            trimmed
                .iter()
                .map(|r| format!("{r:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        self.config.set_rpm_commands(&trimmed);
        // The paper's manoeuvres are open loop.
        if let Err(e) = self.set_stabilised(false) {
            self.notice = Some(e.to_string());
            return;
        }
        for g in &mut self.ghosts {
            let mut v = g.base_vehicle.clone();
            if g.preset == Some(Preset::VTail) && experiment == Experiment::Yaw {
                v.mass_kg = VTAIL_YAW_MASS_KG;
            }
            if let Err(e) = g.flight.set_vehicle(v) {
                g.flight.stopped = Some(format!("cannot replay {experiment}: {e}"));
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
            peak_rate_rad_s: 0.0,
            peak_cross_rate_rad_s: 0.0,
            peak_gyroscopic_n_m: 0.0,
            done: false,
            restore,
        });
        self.last_peak = None;
        self.result = None;
        self.paused = false;
        self.info = Some(format!(
            "{experiment}: {}; watched until {WATCH_AFTER_INPUT_S} s after the input, \
             then your configuration comes back",
            said.join(", ")
        ));
    }

    /// Leaves a finished manoeuvre: the configuration it changed comes back
    /// and free flight goes on from the state it ended in.
    pub fn keep_flying(&mut self) {
        if let Some(m) = self.manoeuvre.take() {
            self.restore_after(m);
        }
        self.paused = false;
    }

    /// Gives back what manoeuvre `m` changed (the configuration, the ghosts' vehicles).
    pub(super) fn restore_after(&mut self, m: Manoeuvre) {
        if let Err(e) = self.set_config(m.restore) {
            self.notice = Some(format!("could not give the configuration back: {e}"));
        }
        for g in &mut self.ghosts {
            if let Err(e) = g.flight.set_vehicle(g.base_vehicle.clone()) {
                g.flight.stopped = Some(e.to_string());
            }
        }
    }

    /// Back to rest at the trim speeds (the runaway card's button, and Reset).
    pub fn back_to_trim(&mut self) {
        self.reset();
        self.trim();
        self.reset();
    }

    /// After each main step: the manoeuvre's peak and its end, or the
    /// runaway guard in free open-loop flight.
    pub(super) fn after_step(&mut self) {
        let t = self.main.t_s();
        let Some(m) = &mut self.manoeuvre else {
            self.mixer_after_step();
            self.sequences_after_step();
            if !self.stabilised {
                self.guard_free_flight();
            }
            return;
        };
        let t0 = m.experiment.input_start_s();
        if t >= t0 && t <= t0 + PEAK_WINDOW_S + 1e-9 {
            let rate = m.experiment.axis().of(self.main.state().rate_body_rad_s);
            m.peak_rate_rad_s = m.peak_rate_rad_s.max(rate.abs());
        }
        if t >= t0 && t <= t0 + PEAK_WINDOW_S + 1e-9 {
            let w = self.main.state().rate_body_rad_s;
            let axis = m.experiment.axis();
            let cross = Axis::ALL
                .into_iter()
                .filter(|a| *a != axis)
                .map(|a| a.of(w).abs())
                .fold(0.0, f64::max);
            m.peak_cross_rate_rad_s = m.peak_cross_rate_rad_s.max(cross);
            if let Ok(parts) = self.main.moment_parts() {
                let gyro: glam::DVec3 = parts.per_motor.iter().map(|p| p.gyroscopic_n_m).sum();
                m.peak_gyroscopic_n_m = m.peak_gyroscopic_n_m.max(gyro.length());
            }
        }
        if t > t0 + PEAK_WINDOW_S && self.last_peak.is_none() {
            self.last_peak = Some(PeakReport {
                experiment: m.experiment.key(),
                axis: m.experiment.axis(),
                peak_rate_rad_s: m.peak_rate_rad_s,
            });
        }
        if !m.done && t >= m.end_s() - 1e-9 {
            m.done = true;
            self.paused = true;
            let (experiment, peak) = (m.experiment, m.peak_rate_rad_s);
            self.result = Some(ManoeuvreResult {
                experiment,
                axis: experiment.axis(),
                flown: self.config.preset_key(),
                peak_rate_rad_s: peak,
                peak_cross_rate_rad_s: m.peak_cross_rate_rad_s,
                peak_gyroscopic_n_m: m.peak_gyroscopic_n_m,
                presets: Preset::ALL
                    .into_iter()
                    .map(|preset| preset_peak(preset, experiment))
                    .collect(),
            });
        }
    }

    /// Pauses free flight once the vehicle has tumbled (its body z axis
    /// points up: roll or pitch past 90 deg) or flown [`MAX_DISTANCE_M`] away.
    fn guard_free_flight(&mut self) {
        let s = self.main.state();
        let down = s.nav_from_body * glam::DVec3::Z;
        let distance_m = s.position_nav_m.length();
        let why = if down.z < 0.0 {
            Some("the vehicle has tumbled (roll or pitch past 90°)".to_owned())
        } else if distance_m > MAX_DISTANCE_M {
            Some(format!(
                "the vehicle is {distance_m:.0} m from where it started (more than {MAX_DISTANCE_M} m)"
            ))
        } else {
            None
        };
        if let Some(why) = why {
            self.paused = true;
            self.runaway = Some(why);
        }
    }
}
