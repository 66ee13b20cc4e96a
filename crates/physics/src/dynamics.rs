//! Forces, moments and the state derivative (MODEL.md, "Motors" and "Rigid body").

use std::f64::consts::TAU;

use glam::{DQuat, DVec3};

use crate::axes::PerAxis;
use crate::fused::FusedMotors;
use crate::kernel::Body;

use crate::propeller::{Coefficients, LinearSegment, PropellerKind, PropellerTable, RpmBracket};
use crate::vehicle::{Environment, Vehicle};

/// The rigid body's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Centre-of-gravity position in the navigation frame (NED), m.
    pub position_nav_m: DVec3,
    /// Velocity in the navigation frame, m/s.
    pub velocity_nav_m_s: DVec3,
    /// Attitude, body to navigation: `v_nav = nav_from_body * v_body`.
    pub nav_from_body: DQuat,
    /// Body rates (p, q, r) about body x, y, z, rad/s.
    pub rate_body_rad_s: DVec3,
}

impl Default for State {
    /// At rest, level, at the origin.
    fn default() -> Self {
        Self {
            position_nav_m: DVec3::ZERO,
            velocity_nav_m_s: DVec3::ZERO,
            nav_from_body: DQuat::IDENTITY,
            rate_body_rad_s: DVec3::ZERO,
        }
    }
}

impl State {
    /// Euler angles (roll phi, pitch theta, yaw psi), aerospace Z-Y-X, rad.
    pub fn euler_rad(&self) -> PerAxis<f64> {
        euler_from_quat(self.nav_from_body)
    }

    /// Velocity in body axes, m/s.
    pub fn velocity_body_m_s(&self) -> DVec3 {
        self.nav_from_body.inverse() * self.velocity_nav_m_s
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.position_nav_m.is_finite()
            && self.velocity_nav_m_s.is_finite()
            && self.nav_from_body.is_finite()
            && self.rate_body_rad_s.is_finite()
    }
}

/// Roll, pitch, yaw (Z-Y-X) of a body-to-navigation quaternion, rad.
pub fn euler_from_quat(q: DQuat) -> PerAxis<f64> {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    PerAxis { roll, pitch, yaw }
}

/// The body-to-navigation quaternion of Euler angles (roll, pitch, yaw), rad.
pub fn quat_from_euler(roll: f64, pitch: f64, yaw: f64) -> DQuat {
    DQuat::from_rotation_z(yaw) * DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll)
}

/// What one motor does at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorOutput {
    pub rpm: f64,
    /// Advance ratio J = V / (n D).
    pub j: f64,
    pub ct: f64,
    pub cp: f64,
    /// Thrust magnitude along the motor axis, N.
    pub thrust_n: f64,
    /// Shaft (drag) torque magnitude, N m.
    pub torque_n_m: f64,
    /// Airspeed along the thrust axis, m/s (positive when climbing along it).
    pub v_axial_m_s: f64,
    /// True when J fell below the tabulated data (flagged, edge held).
    pub below_data: bool,
}

/// A force and a moment, both in body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    pub force_body_n: DVec3,
    pub moment_body_n_m: DVec3,
}

/// Per-motor constants of one vehicle, found once when it is built.
#[derive(Clone, Debug)]
pub(crate) struct MotorModel {
    /// Unit thrust direction d (body).
    pub dir_body: DVec3,
    /// r x d, so that the thrust moment is `F (r x d)` and `(w x r) . d = w . (r x d)`.
    pub r_cross_d: DVec3,
    /// Spin sign s.
    pub spin_sign: f64,
    pub diameter_m: f64,
    /// rho D^4, so that F = CT n^2 rho D^4 (eq. 8).
    pub thrust_factor: f64,
    /// rho D^5 / (2 pi), so that Q = CP n^2 rho D^5 / (2 pi) (eqs. 9, 10, 15).
    pub torque_factor: f64,
    /// I_mot s 2 pi: the rotor's angular momentum is `h = h_factor n d`.
    pub h_factor: f64,
    /// Hub position, body, m (for rotor drag).
    pub position_body_m: DVec3,
    pub prop: PropModel,
}

#[derive(Clone, Debug)]
pub(crate) enum PropModel {
    Table(std::sync::Arc<PropellerTable>),
    Constant { ct: f64, cp: f64 },
}

/// What is held over one step for one motor (the speed is zero-order held).
#[derive(Clone, Copy, Debug)]
pub(crate) struct MotorHeld {
    pub rpm: f64,
    /// n^2, (rev/s)^2.
    pub n_sq: f64,
    /// 1 / (n D), or 0 at standstill (J is then reported as 0).
    pub inv_n_d: f64,
    pub bracket: RpmBracket,
    /// The table's linear piece around this step's starting J (see [`LinearSegment`]).
    pub segment: LinearSegment,
    /// The rotor's angular momentum `h = I_mot s 2 pi n d`, body, kg m^2/s.
    pub momentum_body: DVec3,
}

/// The vehicle compiled for fast evaluation.
#[derive(Clone, Debug)]
pub(crate) struct Model {
    pub motors: Vec<MotorModel>,
    /// The rigid body's constants as the integrator's kernel takes them
    /// (1 / mass, inertia and its inverse, gravity, wind, body drag), found
    /// once so that no stage copies them together.
    pub body: Body<f64>,
    pub rotor_drag: f64,
}

/// The held inputs of one step.
#[derive(Clone, Debug, Default)]
pub(crate) struct Held {
    pub motors: Vec<MotorHeld>,
    pub force_dist_body_n: DVec3,
    pub torque_dist_body_n_m: DVec3,
    /// The motors' wrench as a map of their J, for these speeds and pieces.
    pub fused: FusedMotors,
    /// Whether `fused` matches `motors` (false after a speed or a piece changed).
    pub fused_current: bool,
}

/// Time derivative of [`State`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Deriv {
    pub d_position: DVec3,
    pub d_velocity: DVec3,
    pub d_attitude: DQuat,
    pub d_rate: DVec3,
}

impl Model {
    pub fn new(vehicle: &Vehicle, env: &Environment) -> Self {
        let rho = env.air_density_kg_m3;
        let motors = vehicle
            .motors
            .iter()
            .map(|m| {
                let d = m.thrust_dir_body();
                let dia = m.propeller.diameter_m;
                let d4 = dia * dia * dia * dia;
                MotorModel {
                    dir_body: d,
                    r_cross_d: m.position_body_m.cross(d),
                    spin_sign: m.spin.sign(),
                    diameter_m: dia,
                    thrust_factor: rho * d4,
                    torque_factor: rho * d4 * dia / TAU,
                    h_factor: vehicle.rotor_inertia_kg_m2 * m.spin.sign() * TAU,
                    position_body_m: m.position_body_m,
                    prop: match &m.propeller.kind {
                        PropellerKind::Table(t) => PropModel::Table(t.clone()),
                        PropellerKind::Constant { ct, cp } => {
                            PropModel::Constant { ct: *ct, cp: *cp }
                        }
                    },
                }
            })
            .collect();
        Self {
            motors,
            body: Body {
                // 1 / mass: a multiply per stage instead of three divisions.
                inv_mass_per_kg: vehicle.mass_kg.recip(),
                inertia_kg_m2: vehicle.inertia_kg_m2.into(),
                inv_inertia: vehicle.inertia_kg_m2.recip().into(),
                gravity_m_s2: env.gravity_m_s2,
                wind_nav_m_s: env.wind_nav_m_s.into(),
                drag_linear: vehicle.options.drag_linear_n_per_m_s,
                drag_quadratic: vehicle.options.drag_quadratic_n_per_m2_s2,
            },
            rotor_drag: vehicle.options.rotor_drag_n_per_m_s_per_rev_s,
        }
    }

    /// Fills `held` for motor speeds `rpm` (negative speeds are taken as 0).
    pub fn hold(&self, rpm: &[f64], force_dist: DVec3, torque_dist: DVec3, held: &mut Held) {
        held.force_dist_body_n = force_dist;
        held.torque_dist_body_n_m = torque_dist;
        // The speeds usually stay the same from one step to the next: keep what was found.
        let same = held.motors.len() == self.motors.len()
            && held
                .motors
                .iter()
                .zip(rpm)
                .all(|(h, &r)| h.rpm == if r > 0.0 { r } else { 0.0 });
        if same {
            return;
        }
        held.motors.clear();
        held.fused_current = false;
        for (m, &r) in self.motors.iter().zip(rpm) {
            let rpm = if r > 0.0 { r } else { 0.0 };
            let n = rpm / 60.0;
            let bracket = match &m.prop {
                PropModel::Table(t) => t.bracket(rpm),
                PropModel::Constant { .. } => RpmBracket::default(),
            };
            held.motors.push(MotorHeld {
                rpm,
                n_sq: n * n,
                inv_n_d: if n > 0.0 {
                    1.0 / (n * m.diameter_m)
                } else {
                    0.0
                },
                bracket,
                segment: LinearSegment::EMPTY,
                momentum_body: (m.h_factor * n) * m.dir_body,
            });
        }
    }

    /// Finds each table motor's linear piece around its J at state `s` (call
    /// after [`Self::hold`], once per step).
    pub fn update_segments(&self, s: &State, held: &mut Held) {
        let air_body =
            s.nav_from_body.inverse() * (s.velocity_nav_m_s - DVec3::from(self.body.wind_nav_m_s));
        self.update_segments_at(air_body, s.rate_body_rad_s, held);
    }

    /// [`Self::update_segments`] at a body airspeed and rates.
    pub(crate) fn update_segments_at(&self, air_body: DVec3, rate_body: DVec3, held: &mut Held) {
        for (m, h) in self.motors.iter().zip(held.motors.iter_mut()) {
            let j = (air_body.dot(m.dir_body) + rate_body.dot(m.r_cross_d)) * h.inv_n_d;
            let seg = &h.segment;
            if j >= seg.j_lo && j <= seg.j_hi {
                continue;
            }
            h.segment = match &m.prop {
                PropModel::Table(t) => t.segment(h.bracket, j),
                PropModel::Constant { .. } => LinearSegment::EMPTY,
            };
            held.fused_current = false;
        }
    }

    /// One motor's force and moment at a state given by its body airspeed and
    /// rates, split by mechanism. Every wrench of the model is the sum of these
    /// (see [`Self::motor_wrench`]), so a breakdown of the moment takes them as they are.
    /// `ROTOR_DRAG` is whether the rotor-drag option is on (its terms are zero otherwise).
    #[inline(always)]
    pub(crate) fn motor_terms<const ROTOR_DRAG: bool>(
        &self,
        m: &MotorModel,
        h: &MotorHeld,
        air_body_m_s: DVec3,
        rate_body_rad_s: DVec3,
    ) -> MotorTerms {
        // V = (v_b + w x r - wind_b) . d, with (w x r) . d = w . (r x d)  (eq. 12, corrected).
        let v_axial = air_body_m_s.dot(m.dir_body) + rate_body_rad_s.dot(m.r_cross_d);
        let j = v_axial * h.inv_n_d; // eq. 7
        let seg = &h.segment;
        let c = match &m.prop {
            PropModel::Table(_) if j >= seg.j_lo && j <= seg.j_hi => seg.at(j),
            PropModel::Table(t) => t.at_bracket(h.bracket, j),
            PropModel::Constant { ct, cp } => Coefficients {
                ct: *ct,
                cp: *cp,
                below_data: false,
            },
        };
        let output = Self::motor_output(m, h, v_axial, j, c);
        let thrust = output.thrust_n;
        let torque = output.torque_n_m;
        let (rotor_drag_body_n, rotor_drag_n_m) = if ROTOR_DRAG {
            // Rotor drag: -c n v_perp at the hub, v the hub's airspeed (option, off in the paper).
            let v_hub = air_body_m_s + rate_body_rad_s.cross(m.position_body_m);
            let v_perp = v_hub - v_hub.dot(m.dir_body) * m.dir_body;
            let f = (-self.rotor_drag * h.rpm / 60.0) * v_perp;
            (f, m.position_body_m.cross(f))
        } else {
            (DVec3::ZERO, DVec3::ZERO)
        };
        MotorTerms {
            output,
            thrust_body_n: thrust * m.dir_body,
            // r x (F d) = F (r x d); the paper's eq. 23 prints it with wrong signs.
            thrust_lever_n_m: thrust * m.r_cross_d,
            // -s Q d: the drag-torque reaction along the tilted axis.
            drag_torque_n_m: -(m.spin_sign * torque) * m.dir_body,
            // -w x h, h this rotor's angular momentum (eqs. 24-26, corrected).
            gyroscopic_n_m: -rate_body_rad_s.cross(h.momentum_body),
            rotor_drag_body_n,
            rotor_drag_n_m,
        }
    }

    /// One motor's output at axial airspeed `v_axial`, advance ratio `j` and
    /// coefficients `c` there: thrust (eq. 8) and shaft torque (eqs. 9, 10, 15).
    #[inline(always)]
    pub(crate) fn motor_output(
        m: &MotorModel,
        h: &MotorHeld,
        v_axial: f64,
        j: f64,
        c: Coefficients,
    ) -> MotorOutput {
        MotorOutput {
            rpm: h.rpm,
            j,
            ct: c.ct,
            cp: c.cp,
            thrust_n: c.ct * h.n_sq * m.thrust_factor,
            torque_n_m: c.cp * h.n_sq * m.torque_factor,
            v_axial_m_s: v_axial,
            below_data: c.below_data && h.rpm > 0.0,
        }
    }

    /// Body-frame wrench of all motors (thrust, drag torque, gyroscopic,
    /// rotor drag) at a state given by its body airspeed and rates, writing
    /// each motor's output.
    #[inline(always)]
    pub fn motor_wrench(
        &self,
        held: &Held,
        air_body_m_s: DVec3,
        rate_body_rad_s: DVec3,
        outputs: &mut [MotorOutput],
    ) -> Wrench {
        self.motor_wrench_impl(held, air_body_m_s, rate_body_rad_s, &mut Outputs(outputs))
    }

    /// The sum of [`Self::motor_terms`] over the motors, each motor's terms shown to `sink`.
    #[inline(always)]
    pub(crate) fn motor_wrench_impl<S: Sink>(
        &self,
        held: &Held,
        air_body_m_s: DVec3,
        rate_body_rad_s: DVec3,
        sink: &mut S,
    ) -> Wrench {
        if self.rotor_drag != 0.0 {
            self.sum_terms::<true, S>(held, air_body_m_s, rate_body_rad_s, sink)
        } else {
            self.sum_terms::<false, S>(held, air_body_m_s, rate_body_rad_s, sink)
        }
    }

    #[inline(always)]
    fn sum_terms<const ROTOR_DRAG: bool, S: Sink>(
        &self,
        held: &Held,
        air_body_m_s: DVec3,
        rate_body_rad_s: DVec3,
        sink: &mut S,
    ) -> Wrench {
        let mut force = DVec3::ZERO;
        let mut moment = DVec3::ZERO;
        for (i, (m, h)) in self.motors.iter().zip(&held.motors).enumerate() {
            let t = self.motor_terms::<ROTOR_DRAG>(m, h, air_body_m_s, rate_body_rad_s);
            force += t.thrust_body_n;
            moment += t.thrust_lever_n_m + t.drag_torque_n_m + t.gyroscopic_n_m;
            if ROTOR_DRAG {
                force += t.rotor_drag_body_n;
                moment += t.rotor_drag_n_m;
            }
            sink.motor(i, &t);
        }
        Wrench {
            force_body_n: force,
            moment_body_n_m: moment,
        }
    }
}

/// One motor's force and moment at one instant, by mechanism, body axes
/// (MODEL.md, "Motors": `r x (F d) - s Q d - w x h`, and rotor drag).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct MotorTerms {
    pub output: MotorOutput,
    /// Thrust force `F d`, N.
    pub thrust_body_n: DVec3,
    /// Thrust moment `r x (F d)`, N m.
    pub thrust_lever_n_m: DVec3,
    /// Drag-torque reaction `-s Q d`, N m.
    pub drag_torque_n_m: DVec3,
    /// Gyroscopic moment `-w x h`, N m.
    pub gyroscopic_n_m: DVec3,
    /// Rotor drag force at the hub (option), N, and its moment `r x f`, N m.
    pub rotor_drag_body_n: DVec3,
    pub rotor_drag_n_m: DVec3,
}

/// What sees the parts of a wrench as the model sums them.
pub(crate) trait Sink {
    /// Motor `i`'s terms.
    fn motor(&mut self, i: usize, terms: &MotorTerms);
    /// The body's whole wrench (motors, disturbances, body drag), the one the integrator uses.
    fn body(&mut self, _wrench: Wrench) {}
}

/// Sees nothing (the inner RK4 stages).
pub(crate) struct Quiet;

impl Sink for Quiet {
    #[inline(always)]
    fn motor(&mut self, _i: usize, _terms: &MotorTerms) {}
}

/// Writes each motor's output.
pub(crate) struct Outputs<'a>(pub &'a mut [MotorOutput]);

impl Sink for Outputs<'_> {
    #[inline(always)]
    fn motor(&mut self, i: usize, terms: &MotorTerms) {
        if let Some(out) = self.0.get_mut(i) {
            *out = terms.output;
        }
    }
}
