//! One scenario's flight under way ([`Flight`]): what [`Scenario::run`]
//! and [`Scenario::run_batch`] keep from step to step besides the
//! simulator: the inputs, the controller, the failure events and the records.

use crate::control::Controller;
use crate::dynamics::State;
use crate::error::ModelError;
use crate::run::{FailureEvent, RunOutcome, Scenario};
use crate::sequences::SequenceDrive;
use crate::sim::{Inputs, Simulator, StepRecord};
use crate::vehicle::MotorState;

/// One scenario's flight under way: what [`Scenario::run`] keeps from step
/// to step besides the simulator (which the caller steps, alone or in a
/// [`crate::batch::BatchSimulator`]).
pub(crate) struct Flight<'a> {
    sc: &'a Scenario,
    every: u64,
    pub n_steps: u64,
    base: Vec<f64>,
    drive: Option<SequenceDrive>,
    controller: Option<Controller>,
    /// Failure events by step (stable: events on the same step apply in file order).
    failures: Vec<(u64, FailureEvent)>,
    next_failure: usize,
    /// The ends of the windows of the run's rpm steps and disturbances
    /// (the steps `k` that [`crate::run::Pulse::active`] compares with
    /// them), and the step before which the inputs last written stand:
    /// the next end past that step. With no controller and no sequences, a
    /// step's inputs change only where a window opens or closes.
    edges: Vec<f64>,
    inputs_until: f64,
    record: StepRecord,
    written: u64,
    notes: Vec<String>,
    /// Why the run stopped early (a divergence), if it did.
    pub stopped: Option<ModelError>,
}

impl<'a> Flight<'a> {
    /// Checks the run, trims, and builds the simulator (reset to the initial state) and controller.
    pub fn start(sc: &'a Scenario, every: u64) -> Result<(Self, Simulator), ModelError> {
        for (i, f) in sc.run.failures.iter().enumerate() {
            f.validate(&format!("run.failures[{i}]"), sc.vehicle.motors.len())?;
        }
        let (vehicle, initial, base) = sc.trimmed()?;
        let drive = sc.run.sequence_drive(&vehicle, &sc.environment, &base)?;
        let mut sim = Simulator::new(vehicle.clone(), sc.environment, sc.run.dt_s)?;
        let mut controller = match &sc.controller {
            Some(g) => Some(Controller::new(&vehicle, &sc.environment, g.clone())?),
            None => None,
        };
        if let Some(c) = &mut controller {
            c.reset(&initial);
        }
        sim.reset(initial, &base);
        let mut failures: Vec<(u64, FailureEvent)> = sc
            .run
            .failures
            .iter()
            .map(|f| (f.first_step(sc.run.dt_s), *f))
            .collect();
        failures.sort_by_key(|(k, _)| *k);
        let flight = Self {
            sc,
            every: every.max(1),
            n_steps: sc.run.step_count(),
            base,
            drive,
            controller,
            failures,
            next_failure: 0,
            edges: (sc.run.steps.iter().map(|p| p.window(sc.run.dt_s)))
                .chain(sc.run.disturbances.iter().map(|p| p.window(sc.run.dt_s)))
                .flat_map(|(first, end)| [first, end])
                .collect(),
            inputs_until: f64::NEG_INFINITY,
            record: StepRecord {
                t_s: 0.0,
                state: initial,
                motors: Vec::new(),
            },
            written: 0,
            notes: Vec::new(),
            stopped: None,
        };
        Ok((flight, sim))
    }

    /// Applies the failure events of step `k` to `sim` and writes step
    /// `k`'s inputs into `inputs`, which holds what the last call wrote.
    pub fn prepare(
        &mut self,
        k: u64,
        sim: &mut Simulator,
        inputs: &mut Inputs,
    ) -> Result<(), ModelError> {
        self.apply_failures(k, sim)?;
        self.write_inputs(k, sim.state(), inputs);
        Ok(())
    }

    /// Whether a failure event acts on step `k` (then [`Self::apply_failures`] changes the simulator).
    pub fn failure_due(&self, k: u64) -> bool {
        self.failures
            .get(self.next_failure)
            .is_some_and(|f| f.0 <= k)
    }

    /// Applies the failure events of step `k` to `sim`.
    pub fn apply_failures(&mut self, k: u64, sim: &mut Simulator) -> Result<(), ModelError> {
        while self.failure_due(k) {
            let (_, f) = self.failures[self.next_failure];
            self.next_failure += 1;
            self.inputs_until = f64::NEG_INFINITY;
            let note = apply_failure(self.sc, &f, k, sim, self.controller.as_mut())?;
            self.notes.push(note);
        }
        Ok(())
    }

    /// Writes step `k`'s inputs into `inputs` (which holds what the last
    /// call wrote), the controller reading `state`.
    #[inline]
    pub fn write_inputs(&mut self, k: u64, state: &State, inputs: &mut Inputs) {
        // Between two ends every window's comparisons with k, and so the
        // inputs, stay as they are (a NaN end compares as never, and is
        // never the next; `inputs_until` stays -inf under a controller or
        // sequences).
        if (k as f64) < self.inputs_until {
            return;
        }
        self.write_inputs_anew(k, state, inputs);
    }

    /// [`Self::write_inputs`] where they may have changed.
    fn write_inputs_anew(&mut self, k: u64, state: &State, inputs: &mut Inputs) {
        let sc = self.sc;
        let drive = self.drive.as_ref();
        match &mut self.controller {
            None if drive.is_none() => {
                let t = k as f64;
                sc.run.inputs_at(k, &self.base, inputs);
                let later = self.edges.iter().copied().filter(|&e| e > t);
                self.inputs_until = later.fold(f64::INFINITY, f64::min);
            }
            None => sc
                .run
                .inputs_with_sequences_at(k, &self.base, drive, inputs),
            Some(c) => {
                let rpm = c.update(state, &sc.run.setpoint_at(k), sc.run.dt_s);
                sc.run.inputs_with_sequences_at(k, rpm, drive, inputs);
            }
        }
    }

    /// Whether step `k` is recorded.
    pub fn due(&self, k: u64) -> bool {
        // (Every step, mostly: no division then.)
        self.every == 1 || k.is_multiple_of(self.every) || k == self.n_steps
    }

    /// Hands `sink` step `k`'s record: the state `before` the step and, with
    /// `motors`, the motors' outputs there (as `sim` holds them).
    pub fn record<E>(
        &mut self,
        k: u64,
        before: &State,
        sim: &Simulator,
        motors: bool,
        sink: &mut impl FnMut(&StepRecord) -> Result<(), E>,
    ) -> Result<(), E> {
        self.record.t_s = k as f64 * self.sc.run.dt_s;
        self.record.state = *before;
        if motors {
            sim.motor_outputs_into(&mut self.record.motors);
        } else {
            self.record.motors.clear();
        }
        self.written += 1;
        sink(&self.record)
    }

    pub fn outcome(self) -> RunOutcome {
        RunOutcome {
            base_rpm: self.base,
            records: self.written,
            stopped: self.stopped,
            notes: self.notes,
        }
    }
}

/// Puts motor `f.motor` in its new state at step `k` and, under the
/// controller, spreads the work over the motors still working (as PX4
/// does on a motor failure). Returns what happened, in words.
fn apply_failure(
    sc: &Scenario,
    f: &FailureEvent,
    k: u64,
    sim: &mut Simulator,
    controller: Option<&mut Controller>,
) -> Result<String, ModelError> {
    let mut v = sim.vehicle().clone();
    v.motors[f.motor].state = f.state;
    sim.set_vehicle(v.clone())?;
    let what = match f.state {
        MotorState::Working => "works again".to_owned(),
        MotorState::Failed => "failed".to_owned(),
        MotorState::Stuck { rpm } => format!("stuck at {rpm} rpm"),
    };
    let mut note = format!(
        "t = {:.3} s: motor {} {what}",
        k as f64 * sc.run.dt_s,
        f.motor + 1
    );
    if let Some(c) = controller {
        match c.reallocate(&v, &sc.environment) {
            Ok(()) => note.push_str("; the controller now allocates over the working motors"),
            Err(e) => note.push_str(&format!(
                "; the controller cannot hold the attitude without it ({e}) and keeps its old allocation"
            )),
        }
    }
    Ok(note)
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::presets::Preset;
    use crate::run::{BaseRpm, Disturbance, Pulse, RunSpec};
    use crate::vehicle::Environment;

    /// The inputs a flight writes, kept from step to step where no window
    /// opens or closes, are at every step those `RunSpec::inputs_at` finds
    /// afresh: pulses that overlap, start at 0, end past the run, last no
    /// time or start between steps, a disturbance, and a failure on the way.
    #[test]
    fn kept_inputs_are_those_found_afresh() {
        let prop = crate::Propeller::constant(0.2286, 0.115, 0.045).unwrap();
        let step = |start_s, duration_s, d: f64| Pulse {
            start_s,
            duration_s,
            value: vec![d, -d, 0.5 * d, 0.0],
        };
        let push = |start_s, duration_s, x: f64| Pulse {
            start_s,
            duration_s,
            value: Disturbance {
                torque_body_n_m: DVec3::new(x, 0.0, -x),
                force_body_n: DVec3::new(0.0, x, 0.0),
            },
        };
        let sc = Scenario {
            name: "edges".into(),
            vehicle: Preset::VTail.vehicle(&prop),
            environment: Environment::default(),
            initial: State::default(),
            controller: None,
            run: RunSpec {
                duration_s: 0.2,
                dt_s: 0.001,
                base_rpm: BaseRpm::Trim,
                steps: vec![
                    step(0.0, 0.05, 30.0),
                    step(0.0305, 0.06, -45.0),
                    step(0.07, 0.0, 1000.0),
                    step(0.1, 0.06, 12.5),
                    step(0.15, 1.0, 7.0),
                ],
                disturbances: vec![push(0.0123, 0.0411, 0.01), push(0.04, 0.1, -0.02)],
                setpoints: vec![],
                sequences: vec![],
                failures: vec![FailureEvent {
                    start_s: 0.08,
                    motor: 2,
                    state: MotorState::Stuck { rpm: 4000.0 },
                }],
            },
        };
        let (mut flight, mut sim) = Flight::start(&sc, 1).unwrap();
        let (mut kept, mut fresh) = (Inputs::default(), Inputs::default());
        let mut changes = 0;
        for k in 0..=flight.n_steps {
            let before = kept.clone();
            flight.prepare(k, &mut sim, &mut kept).unwrap();
            sc.run.inputs_at(k, &flight.base, &mut fresh);
            assert_eq!(kept, fresh, "step {k}");
            changes += usize::from(kept != before);
            sim.step(&kept).unwrap();
        }
        // Every window's opening and closing inside the run changed them.
        assert!(changes >= 10, "{changes} changes");
        assert_eq!(flight.notes.len(), 1);
    }
}
