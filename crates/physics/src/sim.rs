//! Fixed-step RK4 integration with zero-order-held inputs (MODEL.md, "Rigid body").

use glam::DVec3;

use crate::dynamics::{Deriv, Held, Model, MotorOutput, State, Wrench};
use crate::error::ModelError;
use crate::kernel::{self, KDeriv, KState};
use crate::vehicle::{Environment, Vehicle};

/// Divergence limits: a run whose state passes one of these stops with a message.
pub mod limits {
    /// Largest distance from the origin, m.
    pub const POSITION_M: f64 = 1.0e5;
    /// Largest speed, m/s.
    pub const SPEED_M_S: f64 = 1.0e3;
    /// Largest body rate magnitude, rad/s (about 160 rev/s).
    pub const RATE_RAD_S: f64 = 1.0e3;
}

/// What drives the vehicle over one step, sampled at its start and held.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Commanded speed per motor, rpm.
    pub rpm: Vec<f64>,
    /// Disturbance force, body axes, N.
    pub force_dist_body_n: DVec3,
    /// Disturbance torque, body axes, N m.
    pub torque_dist_body_n_m: DVec3,
}

/// Most motors whose held commands [`Simulator`] remembers (see its `hold`).
const HELD_COMMANDS: usize = 8;

/// One recorded instant: the state and each motor's output there.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    pub t_s: f64,
    pub state: State,
    pub motors: Vec<MotorOutput>,
}

/// A vehicle in flight, stepped at a fixed dt.
#[derive(Clone, Debug)]
pub struct Simulator {
    vehicle: Vehicle,
    env: Environment,
    pub(crate) model: Model,
    dt_s: f64,
    step_index: u64,
    /// The state now, `states[now]`, and the one before it: where
    /// `outputs_at_before`, the state the last step started at, where
    /// [`Self::motor_outputs`] finds each motor's output when asked (with
    /// `held` as that step held it), so that a step does not write them. A
    /// step writes its new state over the older one and flips `now`
    /// (the state it started at is not copied).
    states: [State; 2],
    now: bool,
    outputs_at_before: bool,
    /// Actual motor speeds, rpm (they lag the command when a motor time constant is set).
    motor_rpm: Vec<f64>,
    pub(crate) held: Held,
    /// Each motor's output where `outputs_at_before` is not set (after
    /// [`Self::evaluate`], or kept when the vehicle changed).
    outputs: Vec<MotorOutput>,
    /// The speed commands (rpm, as bits) that `held` was last found for, and
    /// whether that still stands: with no motor lag the same commands give
    /// the same speeds, so [`Self::hold`] need not look again. Kept for up
    /// to [`HELD_COMMANDS`] motors, in place (no pointer to follow in a
    /// batch's step); cleared by anything that changes the speeds or the model.
    held_command_bits: [u64; HELD_COMMANDS],
    held_command_current: bool,
    /// The widest SIMD instructions this CPU has (found once), for the
    /// packed step; AVX2, where it has it.
    arch: pulp::Arch,
    #[cfg(target_arch = "x86_64")]
    avx: Option<pulp::x86::V3>,
}

/// [`crate::packed::step`] compiled for an instruction set: AVX2 by
/// [`crate::pack::Avx`] where the CPU has it, else the array layout
/// ([`crate::pack::Portable`]) for what pulp dispatches to (SSE2; wasm
/// SIMD in the browser). None fuses a multiply and an add, so all give the
/// same bits.
struct PackedStep<'a, K> {
    k: K,
    body: &'a kernel::Body<f64>,
    held: &'a Held,
    s0: &'a State,
    dt_s: f64,
}

impl<K: crate::pack::Pack> PackedStep<'_, K> {
    #[inline(always)]
    fn run(self) -> Option<State> {
        let dist = (self.held.force_dist_body_n, self.held.torque_dist_body_n_m);
        crate::packed::step(
            self.k,
            self.body,
            &self.held.fused.packed,
            self.s0,
            dist,
            self.dt_s,
        )
    }
}

impl<K: crate::pack::Pack> pulp::WithSimd for PackedStep<'_, K> {
    type Output = Option<State>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        self.run()
    }
}

impl Simulator {
    /// A simulator at rest at the origin; checks the vehicle, environment and dt.
    pub fn new(vehicle: Vehicle, env: Environment, dt_s: f64) -> Result<Self, ModelError> {
        vehicle.validate()?;
        env.validate()?;
        crate::error::positive("run.dt_s", dt_s)?;
        if dt_s > 1.0 {
            return Err(ModelError::invalid(
                "run.dt_s",
                format!("must be at most 1 s, got {dt_s}"),
            ));
        }
        let model = Model::new(&vehicle, &env);
        let n = vehicle.motors.len();
        Ok(Self {
            vehicle,
            env,
            model,
            dt_s,
            step_index: 0,
            states: [State::default(); 2],
            now: false,
            outputs_at_before: false,
            motor_rpm: vec![0.0; n],
            held: Held::default(),
            outputs: vec![MotorOutput::default(); n],
            held_command_bits: [0; HELD_COMMANDS],
            held_command_current: false,
            arch: pulp::Arch::new(),
            #[cfg(target_arch = "x86_64")]
            avx: pulp::x86::V3::try_new(),
        })
    }

    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// Replaces the vehicle (a slider moved) keeping the state; it acts from the next step.
    pub fn set_vehicle(&mut self, vehicle: Vehicle) -> Result<(), ModelError> {
        vehicle.validate()?;
        let n = vehicle.motors.len();
        self.keep_outputs();
        self.model = Model::new(&vehicle, &self.env);
        self.held = Held::default();
        self.held_command_current = false;
        self.vehicle = vehicle;
        self.motor_rpm.resize(n, 0.0);
        self.outputs.resize(n, MotorOutput::default());
        Ok(())
    }

    /// Replaces the environment, keeping the state.
    pub fn set_environment(&mut self, env: Environment) -> Result<(), ModelError> {
        env.validate()?;
        self.keep_outputs();
        self.model = Model::new(&self.vehicle, &env);
        self.held = Held::default();
        self.held_command_current = false;
        self.env = env;
        Ok(())
    }

    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Simulated time, `step_index * dt`, s.
    pub fn t_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    pub fn step_index(&self) -> u64 {
        self.step_index
    }

    pub fn state(&self) -> &State {
        &self.states[usize::from(self.now)]
    }

    /// The state the last step started at, where the last step's motor
    /// outputs are found ([`Self::motor_outputs`]); `None` before any step,
    /// or after [`Self::evaluate`] or a change of vehicle or environment.
    pub fn last_step_start(&self) -> Option<&State> {
        self.outputs_at_before
            .then(|| &self.states[usize::from(!self.now)])
    }

    /// Sets the state and motor speeds (for a reset or a scenario's initial condition).
    pub fn reset(&mut self, state: State, motor_rpm: &[f64]) {
        self.states[usize::from(self.now)] = state;
        self.step_index = 0;
        self.held_command_current = false;
        for ((dst, src), m) in self
            .motor_rpm
            .iter_mut()
            .zip(motor_rpm)
            .zip(&self.vehicle.motors)
        {
            *dst = m.state.speed_rpm(*src);
        }
    }

    /// Sets the state, the step count (so the time) and the motor speeds: a
    /// copy of another simulation of the same vehicle at that instant (the
    /// app's present mode shows another tab's flight this way).
    pub fn mirror(&mut self, state: State, step_index: u64, motor_rpm: &[f64]) {
        self.reset(state, motor_rpm);
        self.step_index = step_index;
    }

    /// Replaces the state, keeping time and motor speeds (undoing a failed step).
    pub fn set_state(&mut self, state: State) {
        self.states[usize::from(self.now)] = state;
    }

    /// Each motor's output at the start of the last step (or at the state
    /// of the last [`Self::evaluate`]): found when asked, from the state the
    /// step started at and what it held, by the same per-motor terms as the
    /// step's first RK4 stage (so the same bits as if the step had written them).
    pub fn motor_outputs(&self) -> Vec<MotorOutput> {
        let mut out = Vec::new();
        self.motor_outputs_into(&mut out);
        out
    }

    /// [`Self::motor_outputs`] into `out` (replacing what it held).
    pub fn motor_outputs_into(&self, out: &mut Vec<MotorOutput>) {
        out.clear();
        match self.last_step_start() {
            Some(s) => {
                out.resize(self.outputs.len(), MotorOutput::default());
                self.model.outputs_at(s, &self.held, out);
            }
            None => out.extend_from_slice(&self.outputs),
        }
    }

    /// Finds the last step's outputs now and keeps them (before what they
    /// depend on, the model or what was held, changes).
    fn keep_outputs(&mut self) {
        if self.outputs_at_before {
            self.outputs_at_before = false;
            let s = &self.states[usize::from(!self.now)];
            self.model.outputs_at(s, &self.held, &mut self.outputs);
        }
    }

    /// The actual motor speeds, rpm.
    pub fn motor_rpm(&self) -> &[f64] {
        &self.motor_rpm
    }

    /// Holds `inputs` for the next step: the motor speeds they command and
    /// what those speeds give ([`Model::hold`]), and the disturbances.
    #[inline]
    pub(crate) fn hold(&mut self, inputs: &Inputs) {
        // Set only with no motor lag (below), and cleared when the vehicle changes.
        if self.held_command_current && self.same_commands(&inputs.rpm) {
            // What the full path would do with these commands.
            self.held.force_dist_body_n = inputs.force_dist_body_n;
            self.held.torque_dist_body_n_m = inputs.torque_dist_body_n_m;
            return;
        }
        self.hold_anew(inputs);
    }

    /// Whether `rpm` commands every motor, bit for bit, what `held` was found for.
    #[inline]
    fn same_commands(&self, rpm: &[f64]) -> bool {
        rpm.get(..self.motor_rpm.len()).is_some_and(|rpm| {
            rpm.iter()
                .zip(&self.held_command_bits)
                .all(|(r, b)| r.to_bits() == *b)
        })
    }

    /// [`Self::hold`] when the commands changed (or may have).
    fn hold_anew(&mut self, inputs: &Inputs) {
        let n = self.motor_rpm.len();
        if inputs.rpm.len() < n {
            // Missing commands mean a stopped motor.
            let mut rpm = inputs.rpm.clone();
            rpm.resize(n, 0.0);
            return self.hold(&Inputs {
                rpm,
                ..inputs.clone()
            });
        }
        let tau = self.vehicle.options.motor_time_constant_s;
        if tau <= 0.0 {
            for ((rpm, cmd), m) in self
                .motor_rpm
                .iter_mut()
                .zip(&inputs.rpm)
                .zip(&self.vehicle.motors)
            {
                *rpm = m.state.speed_rpm(*cmd);
            }
        }
        self.model.hold(
            &self.motor_rpm,
            inputs.force_dist_body_n,
            inputs.torque_dist_body_n_m,
            &mut self.held,
        );
        for (b, r) in self.held_command_bits.iter_mut().zip(&inputs.rpm) {
            *b = r.to_bits();
        }
        self.held_command_current = tau <= 0.0 && n <= HELD_COMMANDS;
    }

    /// Evaluates the motors at the current state under `inputs` without stepping,
    /// and returns the total motor wrench in body axes.
    pub fn evaluate(&mut self, inputs: &Inputs) -> Wrench {
        self.hold(inputs);
        self.outputs_at_before = false;
        let s = *self.state();
        let air_body = s.nav_from_body.inverse() * (s.velocity_nav_m_s - self.env.wind_nav_m_s);
        self.model
            .motor_wrench(&self.held, air_body, s.rate_body_rad_s, &mut self.outputs)
    }

    /// Advances one fixed step with classic RK4, inputs held over the step,
    /// then renormalises the attitude quaternion.
    pub fn step(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        self.hold(inputs);
        if self.held.fused_current && self.held.fused.usable {
            // Every stage by the fused map, x, y and z side by side: the
            // same bits as the stages below, where every J stays on its piece.
            if let Some(s) = self.packed_step() {
                return self.finish_step(s, inputs);
            }
        }
        self.step_by_stages(inputs)
    }

    /// [`Self::step`] by the kernel's four stages, after [`Self::hold`]:
    /// the first stage moves each motor to the table's piece around its J.
    pub(crate) fn step_by_stages(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        let dt = self.dt_s;
        let s0 = *self.state();
        let ks0 = KState::from(s0);
        let stage = |d: &Deriv, k: f64| State::from(kernel::advanced(&ks0, &KDeriv::from(*d), k));
        let k1 = self.model.derivative_first(&s0, &mut self.held);
        let k2 = self
            .model
            .derivative_quiet(&stage(&k1, 0.5 * dt), &self.held);
        let k3 = self
            .model
            .derivative_quiet(&stage(&k2, 0.5 * dt), &self.held);
        let k4 = self.model.derivative_quiet(&stage(&k3, dt), &self.held);
        let k = [k1, k2, k3, k4].map(KDeriv::from);
        let s = State::from(kernel::rk4_sum(&ks0, k.each_ref(), dt / 6.0));
        self.finish_step(s, inputs)
    }

    /// [`crate::packed::step`] from the current state by `k`'s
    /// instructions (not compiled for them), after [`Self::hold`].
    #[cfg(test)]
    pub(crate) fn packed_step_by<K: crate::pack::Pack>(&self, k: K) -> Option<State> {
        self.packed_by(k).run()
    }

    /// The packed step from the current state by `k`.
    #[inline(always)]
    fn packed_by<K>(&self, k: K) -> PackedStep<'_, K> {
        PackedStep {
            k,
            body: &self.model.body,
            held: &self.held,
            s0: self.state(),
            dt_s: self.dt_s,
        }
    }

    /// The step by [`crate::packed`], or `None` where a J leaves its piece
    /// (call after [`Self::hold`], with a current fused map that applies).
    #[inline]
    pub(crate) fn packed_step(&self) -> Option<State> {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.avx {
            let step = self.packed_by(crate::pack::Avx(v3));
            return v3.vectorize(
                #[inline(always)]
                || step.run(),
            );
        }
        self.arch.dispatch(self.packed_by(crate::pack::Portable))
    }

    /// Ends a step at the new state `s` (from [`Self::step`]): the motor
    /// lag, the step count, the checks.
    pub(crate) fn finish_step(&mut self, s: State, inputs: &Inputs) -> Result<(), ModelError> {
        self.advance_to(s, inputs);
        // The batch's side-by-side test first (about a third of the full
        // check's instructions): a yes means the full check passes; a no
        // runs it, for its message.
        if kernel::within_limits(&KState::from(s)) {
            Ok(())
        } else {
            self.check()
        }
    }

    /// [`Self::finish_step`] without the checks: the motor lag, the step
    /// count, the state the step started at (where [`Self::motor_outputs`]
    /// finds its outputs) and the new state (the batched simulator checks its lanes side
    /// by side, [`crate::kernel::within_limits`], and calls [`Self::check`]
    /// only for a lane that may fail).
    pub(crate) fn advance_to(&mut self, s: State, inputs: &Inputs) {
        let dt = self.dt_s;
        // First-order motor lag, exact for a command held over the step.
        let tau = self.vehicle.options.motor_time_constant_s;
        if tau > 0.0 {
            let a = (-dt / tau).exp();
            for ((rpm, cmd), m) in self
                .motor_rpm
                .iter_mut()
                .zip(&inputs.rpm)
                .zip(&self.vehicle.motors)
            {
                let cmd = m.state.speed_rpm(*cmd).max(0.0);
                *rpm = cmd + (*rpm - cmd) * a;
            }
        }
        self.step_index += 1;
        self.now = !self.now;
        self.states[usize::from(self.now)] = s;
        self.outputs_at_before = true;
    }

    /// Stops a run whose state is non-finite or past [`limits`].
    pub(crate) fn check(&self) -> Result<(), ModelError> {
        let s = self.state();
        let t_s = self.t_s();
        let fail = |message: String| Err(ModelError::Diverged { t_s, message });
        if !s.is_finite() {
            return fail("the state is no longer finite (NaN or infinity)".into());
        }
        if s.position_nav_m.length_squared() > limits::POSITION_M * limits::POSITION_M {
            return fail(format!("position left the {} m limit", limits::POSITION_M));
        }
        if s.velocity_nav_m_s.length_squared() > limits::SPEED_M_S * limits::SPEED_M_S {
            return fail(format!("speed passed the {} m/s limit", limits::SPEED_M_S));
        }
        if s.rate_body_rad_s.length_squared() > limits::RATE_RAD_S * limits::RATE_RAD_S {
            return fail(format!(
                "body rate passed the {} rad/s limit (the vehicle tumbles)",
                limits::RATE_RAD_S
            ));
        }
        Ok(())
    }
}
