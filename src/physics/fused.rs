//! The motors' wrench as an affine map of their advance ratios, for the
//! integrator's inner loop (MODEL.md, "Motors"; the same equations as
//! [`Model::motor_terms`], regrouped).
//!
//! Within a step a motor's speed is held and its J mostly stays on one linear
//! piece of the table ([`LinearSegment`]), where `CT = ct0 + ct1 J` and
//! `CP = cp0 + cp1 J`. Thrust `F = CT n^2 rho D^4` and torque
//! `Q = CP n^2 rho D^5 / (2 pi)` are then affine in J (in J clamped to the
//! table's edge, where the edge is held), and so is each motor's force `F d`
//! and moment `F (r x d) - s Q d`; the gyroscopic moment `-w x h` sums to
//! `-w x (sum h)`. So the motors' wrench is
//! `W0 + sum_i x_i W_i - (0, w x H)`, `x_i` motor i's clamped J, with W0, W_i and H found once when a
//! speed or a piece changes, and each evaluation costs J per motor (its
//! axial airspeed, also needed to check that J is still on its piece) and a
//! multiply-add per motor. When any J leaves its piece, or the rotor-drag
//! option is on, the caller falls back to the per-motor terms.

use glam::DVec3;

use crate::physics::dynamics::{Held, Model, MotorOutput, PropModel, Wrench};
use crate::physics::propeller::{clamp_j, Coefficients, LinearSegment};

/// One motor's part of [`FusedMotors`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct FusedMotor {
    /// Unit thrust direction d (body).
    dir_body: DVec3,
    /// r x d (body), m.
    r_cross_d: DVec3,
    /// 1 / (n D), or 0 at standstill.
    inv_n_d: f64,
    /// The piece of the table the map holds on, J from `j_lo` to `j_hi`,
    /// linear in `x = clamp(J, j_floor, j_ceil)` (see [`LinearSegment`]).
    j_lo: f64,
    j_hi: f64,
    j_floor: f64,
    j_ceil: f64,
    /// The force per unit x, `(ct1 n^2 rho D^4) d`, N.
    force_per_j_n: DVec3,
    /// The moment per unit x, `(ct1 n^2 rho D^4) (r x d) - s (cp1 n^2 rho D^5 / 2 pi) d`, N m.
    moment_per_j_n_m: DVec3,
}

/// The motors' wrench as an affine map of their J (see the module docs).
#[derive(Clone, Debug, Default)]
pub(crate) struct FusedMotors {
    motors: Vec<FusedMotor>,
    /// The wrench at J = 0 on every motor's piece and w = 0, body.
    force0_body_n: DVec3,
    moment0_body_n_m: DVec3,
    /// The rotors' total angular momentum `sum h`, body, kg m^2/s.
    momentum_body: DVec3,
    /// False when the map does not apply (rotor drag on, or not built yet).
    usable: bool,
}

impl FusedMotors {
    /// Rebuilds the map from the held speeds and pieces of `held`.
    pub(crate) fn rebuild(&mut self, model: &Model, held: &Held) {
        self.motors.clear();
        self.force0_body_n = DVec3::ZERO;
        self.moment0_body_n_m = DVec3::ZERO;
        self.momentum_body = DVec3::ZERO;
        self.usable = model.rotor_drag == 0.0 && held.motors.len() == model.motors.len();
        if !self.usable {
            return;
        }
        for (m, h) in model.motors.iter().zip(&held.motors) {
            let seg = match &m.prop {
                PropModel::Table(_) => h.segment,
                PropModel::Constant { ct, cp } => LinearSegment {
                    j_lo: f64::NEG_INFINITY,
                    j_hi: f64::INFINITY,
                    ct0: *ct,
                    ct1: 0.0,
                    cp0: *cp,
                    cp1: 0.0,
                    ..LinearSegment::EMPTY
                },
            };
            let (ct0, ct1, cp0, cp1) = (seg.ct0, seg.ct1, seg.cp0, seg.cp1);
            // F = thrust_scale CT, Q = torque_scale CP (eqs. 8, 9, 10, 15).
            let thrust_scale = h.n_sq * m.thrust_factor;
            let torque_scale = h.n_sq * m.torque_factor;
            let s = m.spin_sign;
            let (f0, f1) = (ct0 * thrust_scale, ct1 * thrust_scale);
            let (q0, q1) = (cp0 * torque_scale, cp1 * torque_scale);
            self.force0_body_n += f0 * m.dir_body;
            self.moment0_body_n_m += f0 * m.r_cross_d - (s * q0) * m.dir_body;
            self.momentum_body += h.momentum_body;
            self.motors.push(FusedMotor {
                dir_body: m.dir_body,
                r_cross_d: m.r_cross_d,
                inv_n_d: h.inv_n_d,
                j_lo: seg.j_lo,
                j_hi: seg.j_hi,
                j_floor: seg.j_floor,
                j_ceil: seg.j_ceil,
                force_per_j_n: f1 * m.dir_body,
                moment_per_j_n_m: f1 * m.r_cross_d - (s * q1) * m.dir_body,
            });
        }
    }

    /// The motors' wrench at body airspeed `air_body_m_s` and rates
    /// `rate_body_rad_s`, or `None` when the map does not hold there (a J off
    /// its piece, or not finite). With `outputs`, each motor's output is
    /// written as [`Model::motor_terms`] would (only meaningful on `Some`).
    #[inline(always)]
    pub(crate) fn wrench<const OUTPUTS: bool>(
        &self,
        model: &Model,
        held: &Held,
        air_body_m_s: DVec3,
        rate_body_rad_s: DVec3,
        outputs: &mut [MotorOutput],
    ) -> Option<Wrench> {
        if !self.usable {
            return None;
        }
        let mut force = self.force0_body_n;
        let mut moment = self.moment0_body_n_m;
        let mut inside = true;
        for (i, f) in self.motors.iter().enumerate() {
            // V = (v_b + w x r - wind_b) . d (eq. 12, corrected); J = V / (n D) (eq. 7).
            let v_axial = air_body_m_s.dot(f.dir_body) + rate_body_rad_s.dot(f.r_cross_d);
            let j = v_axial * f.inv_n_d;
            inside &= j >= f.j_lo && j <= f.j_hi;
            let x = clamp_j(j, f.j_floor, f.j_ceil);
            force += x * f.force_per_j_n;
            moment += x * f.moment_per_j_n_m;
            if OUTPUTS {
                if let (Some(out), Some(m), Some(h)) =
                    (outputs.get_mut(i), model.motors.get(i), held.motors.get(i))
                {
                    let c = match &m.prop {
                        PropModel::Table(_) => h.segment.at(j),
                        PropModel::Constant { ct, cp } => Coefficients {
                            ct: *ct,
                            cp: *cp,
                            below_data: false,
                        },
                    };
                    *out = Model::motor_output(m, h, v_axial, j, c);
                }
            }
        }
        // -w x h summed over the rotors (eqs. 24-26, corrected).
        moment -= rate_body_rad_s.cross(self.momentum_body);
        inside.then_some(Wrench {
            force_body_n: force,
            moment_body_n_m: moment,
        })
    }
}

#[cfg(test)]
#[path = "fused_tests.rs"]
mod tests;
