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

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec3;

use crate::dynamics::{Held, Model, PropModel, Wrench};
use crate::kernel::{self, MotorMap, MotorSum};
use crate::lanes::V3;
use crate::packed::PackedMotors;
use crate::propeller::LinearSegment;

/// Where the next map's [`FusedMotors::id`] comes from.
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// The motors' wrench as an affine map of their J (see the module docs).
#[derive(Clone, Debug)]
pub(crate) struct FusedMotors {
    pub(crate) motors: Vec<MotorMap<f64>>,
    pub(crate) sum: MotorSum<f64>,
    /// False when the map does not apply (rotor drag on, or not built yet).
    pub(crate) usable: bool,
    /// Unique to each build of a map in this process (0: never built), so
    /// that a copy of it (the batched simulator's lanes) knows when it is stale.
    pub(crate) id: u64,
    /// The same map laid out for the one-vehicle step ([`crate::packed`]).
    pub(crate) packed: PackedMotors,
}

impl Default for FusedMotors {
    fn default() -> Self {
        let zero = V3::from(DVec3::ZERO);
        Self {
            motors: Vec::new(),
            sum: MotorSum {
                force0_body_n: zero,
                moment0_body_n_m: zero,
                momentum_body: zero,
            },
            usable: false,
            id: 0,
            packed: PackedMotors::default(),
        }
    }
}

impl FusedMotors {
    /// Rebuilds the map from the held speeds and pieces of `held`.
    pub(crate) fn rebuild(&mut self, model: &Model, held: &Held) {
        self.motors.clear();
        self.id = NEXT_ID.fetch_add(1, Ordering::Relaxed);
        let mut force0 = DVec3::ZERO;
        let mut moment0 = DVec3::ZERO;
        let mut momentum = DVec3::ZERO;
        self.usable = model.rotor_drag == 0.0 && held.motors.len() == model.motors.len();
        if self.usable {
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
                force0 += f0 * m.dir_body;
                moment0 += f0 * m.r_cross_d - (s * q0) * m.dir_body;
                momentum += h.momentum_body;
                self.motors.push(MotorMap {
                    dir_body: m.dir_body.into(),
                    r_cross_d: m.r_cross_d.into(),
                    inv_n_d: h.inv_n_d,
                    j_lo: seg.j_lo,
                    j_hi: seg.j_hi,
                    j_floor: seg.j_floor,
                    j_ceil: seg.j_ceil,
                    force_per_j_n: (f1 * m.dir_body).into(),
                    moment_per_j_n_m: (f1 * m.r_cross_d - (s * q1) * m.dir_body).into(),
                });
            }
        }
        self.sum = MotorSum {
            force0_body_n: force0.into(),
            moment0_body_n_m: moment0.into(),
            momentum_body: momentum.into(),
        };
        self.packed.rebuild(&self.motors, &self.sum);
    }

    /// The motors' wrench at body airspeed `air_body_m_s` and rates
    /// `rate_body_rad_s`, or `None` when the map does not hold there (a J off
    /// its piece, or not finite).
    #[inline(always)]
    pub(crate) fn wrench(&self, air_body_m_s: DVec3, rate_body_rad_s: DVec3) -> Option<Wrench> {
        if !self.usable {
            return None;
        }
        let (force, moment, inside) = kernel::fused_wrench_unrolled(
            &self.sum,
            &self.motors,
            air_body_m_s.into(),
            rate_body_rad_s.into(),
        );
        inside.then_some(Wrench {
            force_body_n: force.into(),
            moment_body_n_m: moment.into(),
        })
    }
}

#[cfg(test)]
#[path = "fused_tests.rs"]
mod tests;
