//! One vehicle in flight: its simulator, its controller when stabilised, the
//! inputs of the next step, its trim, and its history and trail. The main
//! vehicle and every compared configuration (ghost) are each a [`Flight`],
//! with one reset and one step.

use std::collections::VecDeque;

use glam::DVec3;

use crate::physics::control::{Controller, Gains, Setpoint};
use crate::physics::trim::trim;
use crate::physics::{Environment, Inputs, ModelError, MotorOutput, Simulator, State, Vehicle};

/// Fixed physics step, s (MODEL.md default).
pub const DT_S: f64 = 0.001;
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

/// One vehicle in flight.
pub struct Flight {
    sim: Simulator,
    controller: Option<Controller>,
    /// The inputs of the next step (commands and disturbances).
    inputs: Inputs,
    /// The trim of the vehicle, or why it has none.
    trim: Result<crate::physics::trim::Trim, ModelError>,
    pub history: VecDeque<Sample>,
    pub trail: VecDeque<DVec3>,
    /// Set when a step diverged: the step was undone and the flight stopped.
    pub stopped: Option<String>,
}

impl Flight {
    /// `vehicle` at rest at the origin, its trim solved (a vehicle with no
    /// trim still flies on the commands it is given; [`Self::trim`] says why).
    pub fn new(vehicle: Vehicle, env: Environment) -> Result<Self, ModelError> {
        let sim = Simulator::new(vehicle, env, DT_S)?;
        let n = sim.vehicle().motors.len();
        let mut f = Self {
            trim: trim(sim.vehicle(), sim.environment()),
            sim,
            controller: None,
            inputs: Inputs {
                rpm: vec![0.0; n],
                ..Default::default()
            },
            history: VecDeque::new(),
            trail: VecDeque::new(),
            stopped: None,
        };
        f.reset(&vec![0.0; n]);
        Ok(f)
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

    pub fn step_index(&self) -> u64 {
        self.sim.step_index()
    }

    /// Each motor's output at the current state and inputs.
    pub fn motor_outputs(&self) -> Vec<MotorOutput> {
        self.sim.motor_outputs()
    }

    /// Where each body moment comes from now: per motor and mechanism, from
    /// the integrator's own terms, at the current speeds and disturbance.
    pub fn moment_parts(&self) -> Result<crate::physics::moments::MomentParts, ModelError> {
        crate::physics::moments::moment_parts(
            self.sim.vehicle(),
            self.sim.environment(),
            self.sim.state(),
            self.sim.motor_rpm(),
            self.inputs.force_dist_body_n,
            self.inputs.torque_dist_body_n_m,
        )
    }

    /// The motor speeds, rpm (after the motor lag, where that option is on).
    pub fn motor_rpm(&self) -> &[f64] {
        self.sim.motor_rpm()
    }

    /// The trim speeds, or why there are none.
    pub fn trim(&self) -> Result<&[f64], &ModelError> {
        self.trim.as_ref().map(|t| t.rpm.as_slice())
    }

    /// The whole trim solution: with the servo angles and hover attitude
    /// where it solved them.
    pub fn trim_solution(&self) -> Result<&crate::physics::trim::Trim, &ModelError> {
        self.trim.as_ref()
    }

    /// Where the vehicle rests: at the origin, level, or at the hover
    /// attitude a servo trim solved.
    pub fn rest_state(&self) -> State {
        match &self.trim {
            Ok(t) if t.solved_servos => State {
                nav_from_body: t.attitude(0.0),
                ..State::default()
            },
            _ => State::default(),
        }
    }

    /// The controller, when stabilised.
    pub fn controller(&self) -> Option<&Controller> {
        self.controller.as_ref()
    }

    /// Replaces the vehicle (the state is kept); the trim is solved again and
    /// a controller rebuilt for it. A vehicle the model refuses changes nothing;
    /// one the controller cannot fly drops the controller and says why.
    pub fn set_vehicle(&mut self, vehicle: Vehicle) -> Result<(), ModelError> {
        let recount = vehicle.motors.len() != self.sim.vehicle().motors.len();
        self.sim.set_vehicle(vehicle)?;
        if recount {
            // Per-motor history of another motor count would not line up.
            self.history.clear();
        }
        self.trim = trim(self.sim.vehicle(), self.sim.environment());
        self.rebuild_controller()
    }

    /// Replaces the environment (the trim and the controller follow it).
    pub fn set_environment(&mut self, env: Environment) -> Result<(), ModelError> {
        if env == *self.sim.environment() {
            return Ok(());
        }
        self.sim.set_environment(env)?;
        self.trim = trim(self.sim.vehicle(), self.sim.environment());
        self.rebuild_controller()
    }

    /// Flies under the controller with `gains` (None: direct commands). A
    /// geometry the controller cannot fly is refused and direct commands stay.
    pub fn set_controller(&mut self, gains: Option<&Gains>) -> Result<(), ModelError> {
        self.controller = match gains {
            None => None,
            Some(g) => {
                let mut c = Controller::new(self.sim.vehicle(), self.sim.environment(), g.clone())?;
                c.reset(self.sim.state());
                Some(c)
            }
        };
        Ok(())
    }

    /// New gains for the controller, if there is one (its integrators kept).
    pub fn set_gains(&mut self, gains: &Gains) -> Result<(), ModelError> {
        match &mut self.controller {
            Some(c) if c.gains().max_rpm == gains.max_rpm => c.set_gains(gains.clone()),
            Some(_) => self.set_controller(Some(gains)),
            None => Ok(()),
        }
    }

    fn rebuild_controller(&mut self) -> Result<(), ModelError> {
        let Some(gains) = self.controller.as_ref().map(|c| c.gains().clone()) else {
            return Ok(());
        };
        self.set_controller(Some(&gains)).inspect_err(|_| {
            self.controller = None;
        })
    }

    /// Back to rest at the origin on speeds `rpm`; history, trail and a stop cleared.
    pub fn reset(&mut self, rpm: &[f64]) {
        let rest = self.rest_state();
        self.sim.reset(rest, rpm);
        if let Some(c) = &mut self.controller {
            c.reset(&rest);
        }
        self.history.clear();
        self.trail.clear();
        self.stopped = None;
        self.set_rpm(rpm.iter().copied());
        self.sim.evaluate(&self.inputs);
        self.record();
    }

    /// Sets the next step's commands (disturbances off).
    pub fn set_rpm(&mut self, rpm: impl IntoIterator<Item = f64>) {
        self.inputs.rpm.clear();
        self.inputs.rpm.extend(rpm);
        self.inputs.force_dist_body_n = DVec3::ZERO;
        self.inputs.torque_dist_body_n_m = DVec3::ZERO;
    }

    /// Sets the next step's inputs through `fill` (a manoeuvre's run spec).
    pub fn set_inputs(&mut self, fill: impl FnOnce(&mut Inputs)) {
        fill(&mut self.inputs);
    }

    /// The next step's commands from the controller flying `setpoint`; false
    /// when there is no controller (the commands are left as they are).
    pub fn control(&mut self, setpoint: &Setpoint) -> bool {
        let Some(c) = &mut self.controller else {
            return false;
        };
        let rpm = c.update(self.sim.state(), setpoint, DT_S);
        self.inputs.rpm.clear();
        self.inputs.rpm.extend_from_slice(rpm);
        self.inputs.force_dist_body_n = DVec3::ZERO;
        self.inputs.torque_dist_body_n_m = DVec3::ZERO;
        true
    }

    /// The commands of the next step, rpm.
    pub fn commands(&self) -> &[f64] {
        &self.inputs.rpm
    }

    /// Re-evaluates the motors at the current state and inputs (for display).
    pub fn refresh(&mut self) {
        self.sim.evaluate(&self.inputs);
    }

    /// Shows another flight's instant (present mode): its state, time and
    /// motor speeds, recorded in the history and the trail.
    pub fn mirror(&mut self, state: State, step_index: u64, motor_rpm: &[f64]) {
        if step_index < self.sim.step_index() {
            // The other flight went back in time (a reset): start afresh.
            self.history.clear();
            self.trail.clear();
        }
        self.sim.mirror(state, step_index, motor_rpm);
        self.inputs.rpm = motor_rpm.to_vec();
        self.refresh();
        self.record();
        self.trail.push_back(state.position_nav_m);
        while self.trail.len() > TRAIL_POINTS {
            self.trail.pop_front();
        }
    }

    /// One physics step on the current inputs, then the history and trail.
    /// A step that diverges is undone and the flight stops with the reason.
    pub fn step(&mut self) -> Result<(), ModelError> {
        if self.stopped.is_some() {
            return Ok(());
        }
        let before = *self.sim.state();
        if let Err(e) = self.sim.step(&self.inputs) {
            self.sim.set_state(before);
            self.stopped = Some(e.to_string());
            return Err(e);
        }
        let k = self.sim.step_index();
        if k.is_multiple_of(SAMPLE_EVERY_STEPS) {
            self.refresh();
            self.record();
        }
        if k.is_multiple_of(TRAIL_EVERY_STEPS) {
            self.trail.push_back(self.sim.state().position_nav_m);
            while self.trail.len() > TRAIL_POINTS {
                self.trail.pop_front();
            }
        }
        Ok(())
    }

    fn record(&mut self) {
        let s = self.sim.state();
        let out = self.sim.motor_outputs();
        let sample = Sample {
            t_s: self.sim.t_s(),
            euler_rad: s.euler_rad().to_array(),
            rate_rad_s: s.rate_body_rad_s.to_array(),
            thrust_n: out.iter().map(|o| o.thrust_n).collect(),
            j: out.iter().map(|o| o.j).collect(),
            v_axial_m_s: out.iter().map(|o| o.v_axial_m_s).collect(),
        };
        let cutoff = sample.t_s - HISTORY_S;
        self.history.push_back(sample);
        while self.history.front().is_some_and(|f| f.t_s < cutoff) {
            self.history.pop_front();
        }
    }
}
