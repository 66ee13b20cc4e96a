//! The state derivative the integrator uses (MODEL.md, "Rigid body"), by
//! the per-motor terms ([`Model::derivative_impl`], the reference, which a
//! moment breakdown sees term by term) or, inside a step, by the motors'
//! fused map ([`crate::physics::fused`]) where it holds.

use glam::{DMat3, DQuat, DVec3};

use crate::physics::dynamics::{
    Deriv, Held, Model, MotorOutput, Outputs, Quiet, Sink, State, Wrench,
};

impl Model {
    /// The derivative at the start of a step (the first RK4 stage), writing
    /// each motor's output: moves each motor to the table's piece around its
    /// J here if it left it, rebuilds the fused map if a speed or a piece
    /// changed, and uses it if every J is on its piece (else the per-motor terms).
    #[inline]
    pub fn derivative_first(
        &self,
        s: &State,
        held: &mut Held,
        outputs: &mut [MotorOutput],
    ) -> Deriv {
        let body_from_nav = DMat3::from_quat(s.nav_from_body).transpose();
        let air_body = body_from_nav * (s.velocity_nav_m_s - self.wind_nav_m_s);
        let w = s.rate_body_rad_s;
        let mut motors = None;
        if held.fused_current {
            motors = held.fused.wrench::<true>(self, held, air_body, w, outputs);
        }
        if motors.is_none() {
            self.update_segments_at(air_body, w, held);
            if !held.fused_current {
                let mut fused = std::mem::take(&mut held.fused);
                fused.rebuild(self, held);
                held.fused = fused;
                held.fused_current = true;
            }
            motors = held.fused.wrench::<true>(self, held, air_body, w, outputs);
        }
        let motors = match motors {
            Some(m) => m,
            None => self.motor_wrench_impl(held, air_body, w, &mut Outputs(outputs)),
        };
        self.rigid_body(s, &body_from_nav, air_body, motors, held, &mut Quiet)
    }

    /// The derivative without the per-motor outputs (inner RK4 stages), by
    /// the fused map where it holds (call after [`Self::derivative_first`]).
    #[inline]
    pub fn derivative_quiet(&self, s: &State, held: &Held) -> Deriv {
        let body_from_nav = DMat3::from_quat(s.nav_from_body).transpose();
        let air_body = body_from_nav * (s.velocity_nav_m_s - self.wind_nav_m_s);
        let w = s.rate_body_rad_s;
        let fused = if held.fused_current {
            held.fused.wrench::<false>(self, held, air_body, w, &mut [])
        } else {
            None
        };
        let motors = match fused {
            Some(m) => m,
            None => self.motor_wrench_impl(held, air_body, w, &mut Quiet),
        };
        self.rigid_body(s, &body_from_nav, air_body, motors, held, &mut Quiet)
    }

    /// The derivative at `s` by the per-motor terms only (no fused map), writing each motor's output.
    #[cfg(test)]
    pub(crate) fn derivative_reference(
        &self,
        s: &State,
        held: &Held,
        outputs: &mut [MotorOutput],
    ) -> Deriv {
        self.derivative_impl(s, held, &mut Outputs(outputs))
    }

    /// The state derivative, showing `sink` every motor's terms and the body's wrench.
    #[inline(always)]
    pub(crate) fn derivative_impl<S: Sink>(&self, s: &State, held: &Held, sink: &mut S) -> Deriv {
        let q = s.nav_from_body;
        let body_from_nav = DMat3::from_quat(q).transpose();
        let air_body = body_from_nav * (s.velocity_nav_m_s - self.wind_nav_m_s);
        let w = s.rate_body_rad_s;
        let motors = self.motor_wrench_impl(held, air_body, w, sink);
        self.rigid_body(s, &body_from_nav, air_body, motors, held, sink)
    }

    /// The derivative of a state given its attitude matrix, body airspeed and
    /// the motors' wrench: disturbances and body drag added, then eqs. 5, 6,
    /// 20-22 and 27; `sink` sees the body's whole wrench.
    #[inline(always)]
    fn rigid_body<S: Sink>(
        &self,
        s: &State,
        body_from_nav: &DMat3,
        air_body: DVec3,
        motors: Wrench,
        held: &Held,
        sink: &mut S,
    ) -> Deriv {
        let q = s.nav_from_body;
        let w = s.rate_body_rad_s;
        let mut force_body = motors.force_body_n + held.force_dist_body_n;
        if self.drag_linear != 0.0 || self.drag_quadratic != 0.0 {
            // Body drag acts at the centre of gravity: a force, no moment.
            force_body -= (self.drag_linear + self.drag_quadratic * air_body.length()) * air_body;
        }
        let moment_body = motors.moment_body_n_m + held.torque_dist_body_n_m;
        sink.body(Wrench {
            force_body_n: force_body,
            moment_body_n_m: moment_body,
        });
        let accel_nav = body_from_nav.transpose() * (force_body * self.inv_mass_per_kg)
            + DVec3::new(0.0, 0.0, self.gravity_m_s2);
        let iw = self.inertia_kg_m2 * w;
        let d_rate = (moment_body - w.cross(iw)) * self.inv_inertia;
        let d_attitude = half_product_with_rate(q, w);
        Deriv {
            d_position: s.velocity_nav_m_s,
            d_velocity: accel_nav,
            d_attitude,
            d_rate,
        }
    }
}

/// `0.5 q (0, w)`, the attitude rate (MODEL.md, "Rigid body"): glam's
/// quaternion product written out with the zero scalar part of `(0, w)`
/// dropped (its products are exact zeros, so the sums are the same).
#[inline(always)]
fn half_product_with_rate(q: DQuat, w: DVec3) -> DQuat {
    let (x0, y0, z0, w0) = (q.x, q.y, q.z, q.w);
    let (x1, y1, z1) = (w.x, w.y, w.z);
    DQuat::from_xyzw(
        w0 * x1 + y0 * z1 - z0 * y1,
        w0 * y1 - x0 * z1 + z0 * x1,
        w0 * z1 + x0 * y1 - y0 * x1,
        -(x0 * x1) - y0 * y1 - z0 * z1,
    ) * 0.5
}
