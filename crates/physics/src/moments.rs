//! Where each moment comes from: the body moment taken apart per motor and
//! per mechanism, each motor's thrust split into lift and a sideways part,
//! and what a tilt costs in lift and hover power.
//!
//! The parts are the very terms the integrator sums (the dynamics model's
//! per-motor terms, MODEL.md "Motors"): for motor i the thrust lever
//! `r_i x (F_i d_i)`, the drag-torque reaction `-s_i Q_i d_i` and the
//! gyroscopic moment `-w x h_i` with `h_i = I_mot s_i 2 pi n_i d_i`. The rest
//! (`other`) is the disturbance torque plus the rotor-drag moments `r_i x f_i`
//! (an option, off in the paper). Body drag acts at the centre of gravity and
//! gives no moment. `total` is the moment the rigid body receives in
//! `I dw/dt = M - w x (I w)`.

use glam::DVec3;
use serde::{Serialize, Serializer};

use crate::axes::{Axis, PerAxis};
use crate::dynamics::{Held, Model, MotorTerms, Sink, State, Wrench};
use crate::effectiveness::static_power_w;
use crate::error::ModelError;
use crate::sim::{Inputs, Simulator};
use crate::trim::trim;
use crate::vehicle::{Environment, Vehicle};

/// Writes a vector as `[x, y, z]`.
fn vec3<S: Serializer>(v: &DVec3, s: S) -> Result<S::Ok, S::Error> {
    v.to_array().serialize(s)
}

/// One motor's moment on the body by mechanism, body axes, N m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct MotorMomentParts {
    /// `r x (F d)`: the thrust's lever about the centre of gravity.
    #[serde(serialize_with = "vec3")]
    pub thrust_lever_n_m: DVec3,
    /// `-s Q d`: the reaction to the propeller's drag torque, along the tilted axis.
    #[serde(serialize_with = "vec3")]
    pub drag_torque_n_m: DVec3,
    /// `-w x h`: the gyroscopic moment of this rotor (zero when the body does not turn).
    #[serde(serialize_with = "vec3")]
    pub gyroscopic_n_m: DVec3,
}

impl MotorMomentParts {
    /// The three mechanisms together, N m.
    pub fn sum(&self) -> DVec3 {
        self.thrust_lever_n_m + self.drag_torque_n_m + self.gyroscopic_n_m
    }
}

/// One motor's thrust split along the navigation frame's up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ThrustSplit {
    /// Thrust magnitude `F`, N.
    pub thrust_n: f64,
    /// The part along the navigation frame's up (`-z_n`), N (negative when it pushes down).
    pub lift_n: f64,
    /// Magnitude of the part across the up direction, N.
    pub sideways_n: f64,
    /// The part across the up direction, body axes, N.
    #[serde(serialize_with = "vec3")]
    pub sideways_body_n: DVec3,
}

/// The body moment taken apart (see the module documentation). Every vector is
/// in body axes (x roll, y pitch, z yaw).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MomentParts {
    /// Per motor, in the vehicle's motor order.
    pub per_motor: Vec<MotorMomentParts>,
    /// Each motor's thrust split into lift and the sideways part.
    pub thrust: Vec<ThrustSplit>,
    /// The disturbance torque, N m.
    #[serde(serialize_with = "vec3")]
    pub disturbance_n_m: DVec3,
    /// The rotor-drag moments of all motors, N m (zero unless the option is on).
    #[serde(serialize_with = "vec3")]
    pub rotor_drag_n_m: DVec3,
    /// Everything that is not a motor's thrust lever, drag torque or
    /// gyroscopic moment: `disturbance + rotor_drag`, N m.
    #[serde(serialize_with = "vec3")]
    pub other_n_m: DVec3,
    /// The moment the body receives, N m: the sum of every part.
    #[serde(serialize_with = "vec3")]
    pub total_n_m: DVec3,
    /// The force the body receives (motors, disturbance, drag; not gravity), N.
    #[serde(serialize_with = "vec3")]
    pub force_body_n: DVec3,
    /// The angular acceleration `dw/dt = I^-1 (M - w x I w)`, rad/s^2.
    #[serde(serialize_with = "vec3")]
    pub angular_accel_body_rad_s2: DVec3,
}

/// One axis of [`MomentParts`] (the app's `getState().moment_parts`), N m.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AxisParts {
    pub per_motor: Vec<MechanismParts>,
    /// Disturbance plus rotor drag.
    pub other: f64,
    pub disturbance: f64,
    pub rotor_drag: f64,
    pub total: f64,
}

/// One motor's moment about one axis, by mechanism, N m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct MechanismParts {
    pub thrust_lever: f64,
    pub drag_torque: f64,
    pub gyroscopic: f64,
}

impl MomentParts {
    /// Per axis, per motor, per mechanism: `{roll: {per_motor: [{thrust_lever,
    /// drag_torque, gyroscopic}], other, disturbance, rotor_drag, total}, pitch, yaw}`.
    pub fn by_axis(&self) -> PerAxis<AxisParts> {
        PerAxis::from_fn(|a: Axis| AxisParts {
            per_motor: self
                .per_motor
                .iter()
                .map(|p| MechanismParts {
                    thrust_lever: a.of(p.thrust_lever_n_m),
                    drag_torque: a.of(p.drag_torque_n_m),
                    gyroscopic: a.of(p.gyroscopic_n_m),
                })
                .collect(),
            other: a.of(self.other_n_m),
            disturbance: a.of(self.disturbance_n_m),
            rotor_drag: a.of(self.rotor_drag_n_m),
            total: a.of(self.total_n_m),
        })
    }

    /// The sum of the thrust lever, drag torque and gyroscopic parts over all motors, N m.
    pub fn motors_n_m(&self) -> DVec3 {
        self.per_motor.iter().map(MotorMomentParts::sum).sum()
    }
}

/// Keeps every motor's terms and the body's wrench as the model sums them.
#[derive(Default)]
struct Recorder {
    terms: Vec<MotorTerms>,
    body: Wrench,
}

impl Sink for Recorder {
    fn motor(&mut self, _i: usize, terms: &MotorTerms) {
        self.terms.push(*terms);
    }

    fn body(&mut self, wrench: Wrench) {
        self.body = wrench;
    }
}

/// The moment breakdown of `vehicle` in `env` at `state` with the motors at
/// `rpm` (actual speeds; missing ones are stopped) and the given disturbance,
/// evaluated by the integrator's own derivative (as at the start of a step).
pub fn moment_parts(
    vehicle: &Vehicle,
    env: &Environment,
    state: &State,
    rpm: &[f64],
    force_dist_body_n: DVec3,
    torque_dist_body_n_m: DVec3,
) -> Result<MomentParts, ModelError> {
    vehicle.validate()?;
    env.validate()?;
    let mut speeds = rpm.to_vec();
    speeds.resize(vehicle.motors.len(), 0.0);
    Ok(parts(
        &Model::new(vehicle, env),
        state,
        &speeds,
        force_dist_body_n,
        torque_dist_body_n_m,
    ))
}

fn parts(
    model: &Model,
    state: &State,
    rpm: &[f64],
    force_dist_body_n: DVec3,
    torque_dist_body_n_m: DVec3,
) -> MomentParts {
    let mut held = Held::default();
    model.hold(rpm, force_dist_body_n, torque_dist_body_n_m, &mut held);
    model.update_segments(state, &mut held);
    let mut rec = Recorder::default();
    let d = model.derivative_impl(state, &held, &mut rec);
    let up_body = state.nav_from_body.inverse() * DVec3::NEG_Z;
    let rotor_drag_n_m = rec.terms.iter().map(|t| t.rotor_drag_n_m).sum();
    MomentParts {
        per_motor: rec
            .terms
            .iter()
            .map(|t| MotorMomentParts {
                thrust_lever_n_m: t.thrust_lever_n_m,
                drag_torque_n_m: t.drag_torque_n_m,
                gyroscopic_n_m: t.gyroscopic_n_m,
            })
            .collect(),
        thrust: rec
            .terms
            .iter()
            .map(|t| {
                let lift_n = t.thrust_body_n.dot(up_body);
                let sideways_body_n = t.thrust_body_n - lift_n * up_body;
                ThrustSplit {
                    thrust_n: t.output.thrust_n,
                    lift_n,
                    sideways_n: sideways_body_n.length(),
                    sideways_body_n,
                }
            })
            .collect(),
        disturbance_n_m: torque_dist_body_n_m,
        rotor_drag_n_m,
        other_n_m: torque_dist_body_n_m + rotor_drag_n_m,
        total_n_m: rec.body.moment_body_n_m,
        force_body_n: rec.body.force_body_n,
        angular_accel_body_rad_s2: d.d_rate,
    }
}

impl Simulator {
    /// The moment breakdown at the current state under `inputs` (held as
    /// [`Simulator::evaluate`] holds them: with a motor lag, the actual speeds).
    pub fn moment_parts(&mut self, inputs: &Inputs) -> MomentParts {
        self.evaluate(inputs);
        let model = Model::new(self.vehicle(), self.environment());
        parts(
            &model,
            self.state(),
            self.motor_rpm(),
            inputs.force_dist_body_n,
            inputs.torque_dist_body_n_m,
        )
    }
}

/// What the tilt of the motors costs in hover (see [`tilt_cost`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TiltCost {
    /// Sum of the motors' thrust magnitudes at trim, N.
    pub total_thrust_n: f64,
    /// Sum of their lift (along up), N: the weight.
    pub lift_n: f64,
    /// Thrust that does not lift: `sum |F| - lift`, N.
    pub lift_lost_n: f64,
    /// Shaft power at trim, W (static coefficients).
    pub hover_power_w: f64,
    /// The same vehicle with every tilt set to 0, at its own trim, W.
    pub untilted_hover_power_w: f64,
    /// `hover_power_w - untilted_hover_power_w`, W.
    pub extra_power_w: f64,
}

/// The cost of tilt: the vehicle is trimmed (level, at rest, calm air) and
/// evaluated by the full model; the same vehicle with every tilt set to 0 is
/// trimmed for the comparison. Fails when either has no trim.
pub fn tilt_cost(vehicle: &Vehicle, env: &Environment) -> Result<TiltCost, ModelError> {
    let calm = Environment {
        wind_nav_m_s: DVec3::ZERO,
        ..*env
    };
    let t = trim(vehicle, &calm)?;
    let p = moment_parts(
        vehicle,
        &calm,
        &State::default(),
        &t.rpm,
        DVec3::ZERO,
        DVec3::ZERO,
    )?;
    let total_thrust_n: f64 = p.thrust.iter().map(|s| s.thrust_n).sum();
    let lift_n: f64 = p.thrust.iter().map(|s| s.lift_n).sum();
    let mut flat = vehicle.clone();
    for m in &mut flat.motors {
        m.tilt_x_rad = 0.0;
        m.tilt_y_rad = 0.0;
    }
    let flat_trim = trim(&flat, &calm).map_err(|e| {
        ModelError::NoTrim(format!(
            "the same vehicle with every tilt at 0, for comparison: {e}"
        ))
    })?;
    let rho = calm.air_density_kg_m3;
    let hover_power_w = static_power_w(vehicle, rho, &t.rpm);
    let untilted_hover_power_w = static_power_w(&flat, rho, &flat_trim.rpm);
    Ok(TiltCost {
        total_thrust_n,
        lift_n,
        lift_lost_n: total_thrust_n - lift_n,
        hover_power_w,
        untilted_hover_power_w,
        extra_power_w: hover_power_w - untilted_hover_power_w,
    })
}

/// One motor's (or a group's) yaw moment by mechanism, about body z, N m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct YawEntry {
    /// The drag-torque reaction's yaw part (`-s Q d_z`): every motor has it.
    pub drag_torque_n_m: f64,
    /// The thrust lever's yaw part (`F (r_x d_y - r_y d_x)`): only a motor
    /// whose axis leans sideways has it (its side force on its lever arm).
    pub side_force_n_m: f64,
    /// The gyroscopic yaw part.
    pub gyroscopic_n_m: f64,
    /// The three together.
    pub sum_n_m: f64,
}

impl YawEntry {
    fn of(p: &MotorMomentParts) -> Self {
        let (drag, side, gyro) = (
            p.drag_torque_n_m.z,
            p.thrust_lever_n_m.z,
            p.gyroscopic_n_m.z,
        );
        Self {
            drag_torque_n_m: drag,
            side_force_n_m: side,
            gyroscopic_n_m: gyro,
            sum_n_m: drag + side + gyro,
        }
    }

    fn add(self, o: Self) -> Self {
        Self {
            drag_torque_n_m: self.drag_torque_n_m + o.drag_torque_n_m,
            side_force_n_m: self.side_force_n_m + o.side_force_n_m,
            gyroscopic_n_m: self.gyroscopic_n_m + o.gyroscopic_n_m,
            sum_n_m: self.sum_n_m + o.sum_n_m,
        }
    }
}

/// The yaw "ledger": where the yaw moment comes from, motor by motor, with
/// the tilted motors (a V-tail's rear pair) and the upright ones summed
/// apart. On the V-tail the rear motors' side-force yaw adds to their
/// drag-torque yaw: that is why it turns faster than a flat quad.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct YawLedger {
    /// Per motor, in the vehicle's motor order.
    pub motors: Vec<YawEntry>,
    /// Whether each motor's axis leans off the body's z axis.
    pub tilted: Vec<bool>,
    /// The tilted motors together.
    pub tilted_sum: YawEntry,
    /// The upright motors together.
    pub upright_sum: YawEntry,
    /// Disturbance and rotor drag, about z, N m.
    pub other_n_m: f64,
    /// The yaw moment the body receives, N m.
    pub total_n_m: f64,
}

impl YawLedger {
    /// The ledger of `parts`, for `vehicle` (which motors lean).
    pub fn new(vehicle: &Vehicle, parts: &MomentParts) -> Self {
        let motors: Vec<YawEntry> = parts.per_motor.iter().map(YawEntry::of).collect();
        let tilted: Vec<bool> = vehicle
            .motors
            .iter()
            .map(|m| {
                let d = m.thrust_dir_body();
                d.x.hypot(d.y) > 1e-9
            })
            .collect();
        let sum = |lean: bool| {
            motors
                .iter()
                .zip(&tilted)
                .filter(|(_, &t)| t == lean)
                .fold(YawEntry::default(), |acc, (e, _)| acc.add(*e))
        };
        Self {
            tilted_sum: sum(true),
            upright_sum: sum(false),
            motors,
            tilted,
            other_n_m: parts.other_n_m.z,
            total_n_m: parts.total_n_m.z,
        }
    }
}
