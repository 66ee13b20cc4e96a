//! The embedding API's side of the live simulation: `setConfig` patches,
//! `getState()` (a [`LiveState`], serialised), and the scenario download.

use crate::app::tables::Waiting;
use serde::Serialize;

use crate::app::config::ConfigPatch;
use crate::app::error::AppError;
use crate::app::live::{LiveSim, ManoeuvreResult, DT_S, MAX_GHOSTS};
use crate::physics::control::Sticks;
use crate::physics::run::{BaseRpm, RunSpec, Scenario};
use crate::physics::State;
use crate::physics::{Axis, Spin};

/// The result of a finished manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PeakReport {
    pub experiment: &'static str,
    /// The body axis: `roll` (rate p), `pitch` (q) or `yaw` (r).
    pub axis: Axis,
    pub peak_rate_rad_s: f64,
}

/// `getState().manoeuvre`: the manoeuvre flown, whether its watch window is
/// over, and its peak rate so far.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ManoeuvreState {
    pub name: &'static str,
    pub done: bool,
    pub peak_rate_rad_s: f64,
}

/// A compared configuration in `getState().ghosts`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GhostState {
    pub label: String,
    /// Z-Y-X Euler angles, rad.
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// Yaw rate about body z, rad/s.
    pub r: f64,
    /// Why it stopped, if it did.
    pub stopped: Option<String>,
}

/// `window.tiltlab.getState()`: the live simulation as the page sees it.
/// Angles in rad, rates in rad/s, SI units; `tilt_deg` in degrees.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LiveState {
    /// Simulated time, s.
    pub t: f64,
    /// Z-Y-X Euler angles, rad.
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// Body rates about x, y, z, rad/s.
    pub p: f64,
    pub q: f64,
    pub r: f64,
    pub position_nav_m: [f64; 3],
    pub velocity_nav_m_s: [f64; 3],
    /// Per motor: speed, rpm.
    pub rpm: Vec<f64>,
    /// Per motor: the commanded speed, rpm.
    pub rpm_command: Vec<f64>,
    /// Per motor: `[beta_x, beta_y]`, deg.
    pub tilt_deg: Vec<[f64; 2]>,
    /// Per motor: `"cw"` or `"ccw"`.
    pub spin: Vec<Spin>,
    /// Per motor: thrust, N.
    pub thrust_n: Vec<f64>,
    /// Per motor: the unit thrust direction in body axes.
    pub thrust_dir_body: Vec<[f64; 3]>,
    /// Per motor: advance ratio.
    pub j: Vec<f64>,
    /// Per motor: axial airspeed through the disc, m/s.
    pub v_axial_m_s: Vec<f64>,
    /// `normal`, `dihedral`, `vtail` or `custom`.
    pub preset: &'static str,
    pub mass_kg: f64,
    pub paused: bool,
    pub time_scale: f64,
    /// Simulated time dropped because frames came too slowly, s.
    pub behind_s: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// The graphics backend (`gl`, `browserwebgpu`, `vulkan`, ...).
    pub backend: String,
    /// The manoeuvre being replayed or held when done, if any.
    pub manoeuvre: Option<ManoeuvreState>,
    pub last_peak: Option<PeakReport>,
    /// The last finished manoeuvre's result card.
    pub result: Option<ManoeuvreResult>,
    /// Why free flight was paused (tumbled, flown off), if it was.
    pub runaway: Option<String>,
    /// A refusal or failure, said.
    pub notice: Option<String>,
    /// What the app did on its own, said (a preset trimmed, what a manoeuvre set).
    pub info: Option<String>,
    pub stabilised: bool,
    /// `[roll, pitch, yaw, throttle]`, each in -1..=1.
    pub sticks: [f64; 4],
    pub ghosts: Vec<GhostState>,
    /// Where each body moment comes from now, N m: per axis (`roll`, `pitch`,
    /// `yaw`), `per_motor` (`thrust_lever`, `drag_torque`, `gyroscopic`),
    /// `other` (disturbance and rotor drag) and `total` (physics::moments).
    pub moment_parts: Option<crate::physics::PerAxis<crate::physics::moments::AxisParts>>,
    /// The yaw ledger the 3D view can show: each motor's yaw by mechanism
    /// (`drag_torque_n_m`, `side_force_n_m`, `gyroscopic_n_m`, `sum_n_m`),
    /// the tilted and upright motors summed apart, and the total, N m.
    pub yaw_ledger: Option<crate::physics::moments::YawLedger>,
    /// The mixer's request and the speeds that make it at trim (None without a trim).
    pub mixer: Option<crate::app::live::MixerState>,
    /// The input sequences listed (the scenario file's tables) and their play.
    pub sequences: crate::app::live::SequencesState,
    /// Every motor as the configuration holds it (the scenario file's keys).
    pub motors: Vec<MotorView>,
    /// The available control authority index at hover (Du et al. 2015) of
    /// the vehicle with its failed motors out, at the app's 10000 rpm.
    pub acai: Option<AcaiView>,
    /// The hover speeds of the current vehicle, rpm (None where it has no trim).
    pub trim_rpm: Option<Vec<f64>>,
    /// Propeller tables being fetched (the web build's, when first chosen);
    /// what asked for them waits.
    pub fetching: Vec<&'static str>,
}

/// One motor in `getState().motors`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotorView {
    pub position_m: [f64; 3],
    pub tilt_deg: [f64; 2],
    pub spin: Spin,
    pub propeller: String,
    pub failed: bool,
    pub stuck_rpm: Option<f64>,
    pub servo: Option<crate::physics::Servo>,
}

/// `getState().acai`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AcaiView {
    pub acai: f64,
    pub controllable: bool,
    pub rank: usize,
}

impl LiveSim {
    /// The state the embedding API reports.
    pub fn live_state(&self, backend: &str) -> LiveState {
        let s = self.state();
        let e = s.euler_rad();
        let out = self.motor_outputs();
        let parts = self.main.moment_parts().ok();
        LiveState {
            t: self.t_s(),
            roll: e.roll,
            pitch: e.pitch,
            yaw: e.yaw,
            p: s.rate_body_rad_s.x,
            q: s.rate_body_rad_s.y,
            r: s.rate_body_rad_s.z,
            position_nav_m: s.position_nav_m.to_array(),
            velocity_nav_m_s: s.velocity_nav_m_s.to_array(),
            rpm: out.iter().map(|o| o.rpm).collect(),
            rpm_command: self.config.rpm_commands(),
            tilt_deg: self.config.motors.iter().map(|m| m.tilt_deg).collect(),
            spin: self.config.motors.iter().map(|m| m.spin).collect(),
            thrust_n: out.iter().map(|o| o.thrust_n).collect(),
            thrust_dir_body: self
                .vehicle()
                .motors
                .iter()
                .map(|m| m.thrust_dir_body().to_array())
                .collect(),
            j: out.iter().map(|o| o.j).collect(),
            v_axial_m_s: out.iter().map(|o| o.v_axial_m_s).collect(),
            motors: self
                .config
                .motors
                .iter()
                .map(|m| MotorView {
                    position_m: m.position_m,
                    tilt_deg: m.tilt_deg,
                    spin: m.spin,
                    propeller: m.propeller.clone(),
                    failed: m.failed,
                    stuck_rpm: m.stuck_rpm,
                    servo: m.servo,
                })
                .collect(),
            trim_rpm: self.main.trim().ok().map(<[f64]>::to_vec),
            fetching: self.tables.in_flight(),
            acai: {
                let v = self.vehicle();
                let env = self.environment();
                crate::physics::acai::acai_of(
                    v,
                    env,
                    crate::physics::control::DEFAULT_MAX_RPM,
                    &vec![true; v.motors.len()],
                )
                .ok()
                .map(|a| AcaiView {
                    acai: a.acai,
                    controllable: a.controllable,
                    rank: a.rank,
                })
            },
            preset: self.config.preset_key(),
            mass_kg: self.config.mass_kg,
            paused: self.paused,
            time_scale: self.time_scale,
            behind_s: self.behind_s,
            steps: self.steps_total(),
            backend: backend.to_owned(),
            manoeuvre: self.manoeuvre().map(|m| ManoeuvreState {
                name: m.experiment.key(),
                done: m.done,
                peak_rate_rad_s: m.peak_rate_rad_s,
            }),
            last_peak: self.last_peak,
            result: self.result.clone(),
            runaway: self.runaway.clone(),
            notice: self.notice.clone(),
            info: self.info.clone(),
            stabilised: self.stabilised(),
            sticks: [
                self.sticks.roll,
                self.sticks.pitch,
                self.sticks.yaw,
                self.sticks.throttle,
            ],
            moment_parts: parts.as_ref().map(|p| p.by_axis()),
            yaw_ledger: parts
                .as_ref()
                .map(|p| crate::physics::moments::YawLedger::new(self.vehicle(), p)),
            mixer: self.mixer_state(),
            sequences: self.sequences_state(),
            ghosts: self
                .ghosts
                .iter()
                .map(|g| {
                    let e = g.state().euler_rad();
                    GhostState {
                        label: g.label.clone(),
                        roll: e.roll,
                        pitch: e.pitch,
                        yaw: e.yaw,
                        r: g.state().rate_body_rad_s.z,
                        stopped: g.stopped.clone(),
                    }
                })
                .collect(),
        }
    }

    /// `window.tiltlab.getState()` as JSON.
    pub fn state_json(&self, backend: &str) -> String {
        // A struct of numbers, strings and options: serialising cannot fail.
        serde_json::to_string(&self.live_state(backend))
            .unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// Applies a JSON patch (the embedding API), atomically.
    pub fn apply_patch_json(&mut self, json: &str) -> Result<(), AppError> {
        let patch = ConfigPatch::from_json(json)?;
        let mut config = self.config.clone();
        patch.apply_to(&mut config)?;
        let missing = crate::app::tables::missing_for(&config);
        if self.tables.defer(&missing, Waiting::Patch(json.to_owned())) {
            return Ok(());
        }
        let sticks = match patch.sticks {
            Some(st) => {
                for (k, v) in st.iter().enumerate() {
                    if !(v.is_finite() && (-1.0..=1.0).contains(v)) {
                        return Err(AppError::field(
                            format!("sticks[{k}]"),
                            format!("must be within -1..=1, got {v}"),
                        ));
                    }
                }
                Some(Sticks {
                    roll: st[0],
                    pitch: st[1],
                    yaw: st[2],
                    throttle: st[3],
                })
            }
            None => None,
        };
        let sequences = match &patch.sequences {
            Some(t) => Some(super::read_sequences(
                t,
                "sequences",
                config.to_vehicle()?.motors.len(),
            )?),
            None => None,
        };
        if let Some(presets) = &patch.compare {
            if presets.len() > MAX_GHOSTS {
                return Err(AppError::field(
                    "compare",
                    format!("at most {MAX_GHOSTS} presets, got {}", presets.len()),
                ));
            }
        }
        self.set_config(config)?;
        if patch.trim == Some(true) {
            self.trim();
        }
        if let Some(s) = sticks {
            self.sticks = s;
        }
        if let Some(presets) = patch.compare {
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
        if let Some(list) = sequences {
            self.set_sequences(list)?;
        }
        if patch.fly_sequences == Some(true) {
            self.fly_sequences();
        }
        Ok(())
    }

    /// The current configuration as a scenario file (10 s at the current commands).
    pub fn scenario_toml(&self) -> Result<String, AppError> {
        let sc = Scenario {
            name: format!("tiltlab-{}", self.config.preset_key()),
            vehicle: self.vehicle().clone(),
            environment: *self.environment(),
            initial: State::default(),
            controller: None,
            run: RunSpec {
                base_rpm: BaseRpm::Values(self.config.rpm_commands()),
                sequences: self.sequences.clone(),
                // Long enough for every sequence and a second after it.
                ..RunSpec::hover(
                    self.sequences
                        .iter()
                        .map(|s| s.end_s() + 1.0)
                        .fold(10.0, f64::max),
                )
            },
        };
        debug_assert_eq!(sc.run.dt_s, DT_S);
        let text = crate::formats::scenario::ScenarioFile::from_scenario(&sc).to_toml();
        // Check it reads back before offering it.
        crate::formats::scenario::ScenarioFile::from_toml(&text)
            .and_then(|f| f.to_scenario(None))?;
        Ok(text)
    }
}
