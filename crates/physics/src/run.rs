//! A scenario: a vehicle, its environment, an initial state and a run with
//! inputs (rpm pulses, disturbances, controller setpoints), and the run loop
//! that flies it. The file form (TOML) is in `crate::formats::scenario`.

use glam::DVec3;

use crate::control::{Gains, Setpoint};
use crate::dynamics::State;
use crate::error::ModelError;
use crate::flight::Flight;
use crate::sequences::{Sequence, SequenceDrive};
use crate::sim::{Inputs, StepRecord};
use crate::trim::trim;
use crate::vehicle::{Environment, MotorState, Vehicle};

/// The most steps one run may take (over 27 hours at 1 ms).
pub const MAX_STEPS: u64 = 100_000_000;

/// Where a run's base motor speeds come from.
#[derive(Clone, Debug, PartialEq)]
pub enum BaseRpm {
    /// The computed trim (level and still).
    Trim,
    /// Given per motor, rpm.
    Values(Vec<f64>),
}

/// A pulse held on the steps k with `first_step <= k < end_step`
/// (`start_s <= k dt < start_s + duration_s`, MODEL.md zero-order hold).
#[derive(Clone, Debug, PartialEq)]
pub struct Pulse<T> {
    pub start_s: f64,
    pub duration_s: f64,
    pub value: T,
}

impl<T> Pulse<T> {
    /// Whether the pulse acts on step `k` of a run at `dt_s`. Times are
    /// compared in steps with a 1e-9 step tolerance, so that a pulse of 0.06 s
    /// at dt = 1 ms covers exactly 60 steps despite decimal rounding.
    pub fn active(&self, k: u64, dt_s: f64) -> bool {
        let (first, end) = self.window(dt_s);
        let k = k as f64;
        first <= k && k < end
    }

    /// The steps it acts on, `first <= k < end` (as [`Self::active`] compares them).
    pub(crate) fn window(&self, dt_s: f64) -> (f64, f64) {
        let first = (self.start_s / dt_s - 1e-9).ceil();
        let end = ((self.start_s + self.duration_s) / dt_s - 1e-9).ceil();
        (first, end)
    }
}

/// A disturbance in body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Disturbance {
    pub torque_body_n_m: DVec3,
    pub force_body_n: DVec3,
}

/// The run part of a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    pub duration_s: f64,
    pub dt_s: f64,
    pub base_rpm: BaseRpm,
    pub steps: Vec<Pulse<Vec<f64>>>,
    pub disturbances: Vec<Pulse<Disturbance>>,
    pub setpoints: Vec<Pulse<Setpoint>>,
    /// Steps, doublets and chirps on one motor or one axis ([`crate::sequences`]).
    pub sequences: Vec<Sequence>,
    /// Motors that fail, stick or recover during the run, in any order.
    pub failures: Vec<FailureEvent>,
}

/// From `start_s` on, motor `motor` (0-based) is in `state`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailureEvent {
    pub start_s: f64,
    pub motor: usize,
    pub state: MotorState,
}

impl FailureEvent {
    /// The first step it acts on (the same rounding as [`Pulse::active`]).
    pub fn first_step(&self, dt_s: f64) -> u64 {
        (self.start_s / dt_s - 1e-9).ceil().max(0.0) as u64
    }

    /// Checks it against a vehicle of `motors` motors, naming `field`.
    pub fn validate(&self, field: &str, motors: usize) -> Result<(), ModelError> {
        crate::error::finite(|| format!("{field}.start_s"), self.start_s)?;
        if self.start_s < 0.0 {
            return Err(ModelError::invalid(
                format!("{field}.start_s"),
                "must not be negative",
            ));
        }
        if self.motor >= motors {
            return Err(ModelError::invalid(
                format!("{field}.motor"),
                format!("must be a motor number 1..{motors}, got {}", self.motor + 1),
            ));
        }
        if let MotorState::Stuck { rpm } = self.state {
            let r = crate::error::finite(|| format!("{field}.stuck_rpm"), rpm)?;
            if !(0.0..=crate::vehicle::MAX_STUCK_RPM).contains(&r) {
                return Err(ModelError::invalid(
                    format!("{field}.stuck_rpm"),
                    format!(
                        "must be within 0..{} rpm, got {r}",
                        crate::vehicle::MAX_STUCK_RPM
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl RunSpec {
    /// A run of `duration_s` at 1 ms from trim with no inputs.
    pub fn hover(duration_s: f64) -> Self {
        Self {
            duration_s,
            dt_s: 0.001,
            base_rpm: BaseRpm::Trim,
            steps: vec![],
            disturbances: vec![],
            setpoints: vec![],
            sequences: vec![],
            failures: vec![],
        }
    }

    /// Checks the input sequences for a vehicle of `motors` motors, naming
    /// `run.sequences[i]` and the key.
    pub fn validate_sequences(&self, motors: usize) -> Result<(), ModelError> {
        for (i, s) in self.sequences.iter().enumerate() {
            s.validate(&format!("run.sequences[{i}]"), motors, self.dt_s)?;
        }
        Ok(())
    }

    /// The drive that turns the sequences into speeds about `base_rpm`
    /// (None when the run has none).
    pub fn sequence_drive(
        &self,
        vehicle: &Vehicle,
        env: &Environment,
        base_rpm: &[f64],
    ) -> Result<Option<SequenceDrive>, ModelError> {
        if self.sequences.is_empty() {
            return Ok(None);
        }
        self.validate_sequences(vehicle.motors.len())?;
        SequenceDrive::new(vehicle, env, base_rpm, &self.sequences, "run.sequences").map(Some)
    }

    /// [`RunSpec::inputs_at`] and then the sequences through `drive`.
    pub fn inputs_with_sequences_at(
        &self,
        k: u64,
        base_rpm: &[f64],
        drive: Option<&SequenceDrive>,
        inputs: &mut Inputs,
    ) {
        self.inputs_at(k, base_rpm, inputs);
        if let Some(d) = drive {
            d.apply(&self.sequences, k, self.dt_s, &mut inputs.rpm);
        }
    }

    /// Number of steps, `round(duration / dt)`.
    pub fn step_count(&self) -> u64 {
        (self.duration_s / self.dt_s).round() as u64
    }

    /// Adds the rpm steps active on step `k` to `inputs.rpm`.
    fn add_steps(&self, k: u64, inputs: &mut Inputs) {
        for s in &self.steps {
            if s.active(k, self.dt_s) {
                for (r, d) in inputs.rpm.iter_mut().zip(&s.value) {
                    *r += d;
                }
            }
        }
    }

    /// The controller setpoint of step `k`: the sum of the active setpoints.
    pub fn setpoint_at(&self, k: u64) -> Setpoint {
        let mut sp = Setpoint::default();
        for p in &self.setpoints {
            if p.active(k, self.dt_s) {
                let v = &p.value;
                sp.roll_rad += v.roll_rad;
                sp.pitch_rad += v.pitch_rad;
                sp.roll_rate_rad_s += v.roll_rate_rad_s;
                sp.pitch_rate_rad_s += v.pitch_rate_rad_s;
                sp.yaw_rate_rad_s += v.yaw_rate_rad_s;
                sp.climb_m_s += v.climb_m_s;
            }
        }
        sp
    }

    /// The inputs of step `k` over base speeds `base_rpm`.
    pub fn inputs_at(&self, k: u64, base_rpm: &[f64], inputs: &mut Inputs) {
        inputs.rpm.clear();
        inputs.rpm.extend_from_slice(base_rpm);
        self.add_steps(k, inputs);
        inputs.force_dist_body_n = DVec3::ZERO;
        inputs.torque_dist_body_n_m = DVec3::ZERO;
        for d in &self.disturbances {
            if d.active(k, self.dt_s) {
                inputs.force_dist_body_n += d.value.force_body_n;
                inputs.torque_dist_body_n_m += d.value.torque_body_n_m;
            }
        }
    }
}

/// A complete, checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub vehicle: Vehicle,
    pub environment: Environment,
    pub initial: State,
    /// Flies under the stabilising controller with these gains when set.
    pub controller: Option<Gains>,
    pub run: RunSpec,
}

/// A finished (or stopped) run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    /// The base speeds used (the trim where asked), rpm.
    pub base_rpm: Vec<f64>,
    /// Records written.
    pub records: u64,
    /// Set when the run stopped early (divergence); the records up to then stand.
    pub stopped: Option<ModelError>,
    /// What happened on the way that a reader should know: a motor failed
    /// and whether the controller could spread its work over the others.
    pub notes: Vec<String>,
}

impl Scenario {
    /// The base speeds: the given values, or the trim.
    pub fn base_rpm(&self) -> Result<Vec<f64>, ModelError> {
        match &self.run.base_rpm {
            BaseRpm::Values(v) => Ok(v.clone()),
            BaseRpm::Trim => Ok(trim(&self.vehicle, &self.environment)?.rpm),
        }
    }

    /// What is flown: the vehicle, the initial state and the base speeds.
    /// From a trim that solved servo angles and a hover attitude, the
    /// vehicle carries those angles and the initial state that roll and
    /// pitch (its heading kept).
    pub fn trimmed(&self) -> Result<(Vehicle, State, Vec<f64>), ModelError> {
        match &self.run.base_rpm {
            BaseRpm::Values(v) => Ok((self.vehicle.clone(), self.initial, v.clone())),
            BaseRpm::Trim => {
                let t = trim(&self.vehicle, &self.environment)?;
                let mut initial = self.initial;
                if t.solved_servos {
                    let yaw = crate::dynamics::euler_from_quat(initial.nav_from_body).yaw;
                    initial.nav_from_body = t.attitude(yaw);
                }
                Ok((t.vehicle(&self.vehicle), initial, t.rpm))
            }
        }
    }

    /// Runs the scenario, handing every `every`-th record (t = 0 first, the
    /// last step included) to `sink`. A divergence ends the run with the
    /// records so far and is reported in [`RunOutcome::stopped`].
    ///
    /// One `Result`: an input the model refuses (no trim, a controller it
    /// cannot build) or the sink's own error ends it with `Err`; a divergence
    /// is part of the outcome. [`Scenario::run_batch`] flies many scenarios
    /// this way side by side, with the same records.
    pub fn run<E: From<ModelError>>(
        &self,
        every: u64,
        mut sink: impl FnMut(&StepRecord) -> Result<(), E>,
    ) -> Result<RunOutcome, E> {
        let (mut flight, mut sim) = Flight::start(self, every)?;
        let mut inputs = Inputs::default();
        for k in 0..=flight.n_steps {
            flight.prepare(k, &mut sim, &mut inputs)?;
            let before = *sim.state();
            if k < flight.n_steps {
                if let Err(e) = sim.step(&inputs) {
                    flight.stopped = Some(e);
                }
            } else {
                sim.evaluate(&inputs);
            }
            if flight.due(k) {
                flight.record(k, &before, &sim, true, &mut sink)?;
            }
            if flight.stopped.is_some() {
                break;
            }
        }
        Ok(flight.outcome())
    }

    /// Runs and collects every `every`-th record.
    pub fn run_collect(&self, every: u64) -> Result<(Vec<StepRecord>, RunOutcome), ModelError> {
        let mut records = Vec::new();
        let outcome = self.run(every, |r| {
            records.push(r.clone());
            Ok::<(), ModelError>(())
        })?;
        Ok((records, outcome))
    }
}
