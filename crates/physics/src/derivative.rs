//! The state derivative the integrator uses (MODEL.md, "Rigid body"), by
//! the per-motor terms ([`Model::derivative_impl`], the reference, which a
//! moment breakdown sees term by term) or, inside a step, by the motors'
//! fused map ([`crate::fused`]) where it holds. The arithmetic
//! after the motors (airspeed, rigid body) is [`crate::kernel`]'s,
//! which the batched simulator shares.

use glam::DVec3;

use crate::dynamics::{Deriv, Held, Model, MotorOutput, Outputs, Quiet, Sink, State, Wrench};
use crate::kernel::{self, Body, KDeriv, KState, Rotation};
use crate::lanes::V3;

impl Model {
    /// The derivative at the start of a step (the first RK4 stage): moves
    /// each motor to the table's piece around its J here if it left it,
    /// rebuilds the fused map if a speed or a piece changed, and uses it if
    /// every J is on its piece (else the per-motor terms). Each motor's
    /// output there is [`Self::outputs_at`]'s, found only when asked.
    #[inline]
    pub fn derivative_first(&self, s: &State, held: &mut Held) -> Deriv {
        let ks = KState::from(*s);
        let body = &self.body;
        let (body_from_nav, air) = kernel::body_air(&ks, body.wind_nav_m_s);
        let (air_body, w) = (DVec3::from(air), s.rate_body_rad_s);
        let mut motors = None;
        if held.fused_current {
            motors = held.fused.wrench(air_body, w);
        }
        if motors.is_none() {
            self.update_segments_at(air_body, w, held);
            if !held.fused_current {
                let mut fused = std::mem::take(&mut held.fused);
                fused.rebuild(self, held);
                held.fused = fused;
                held.fused_current = true;
            }
            motors = held.fused.wrench(air_body, w);
        }
        let motors = match motors {
            Some(m) => m,
            None => self.motor_wrench_impl(held, air_body, w, &mut Quiet),
        };
        self.rigid_body(&ks, body, &body_from_nav, air, motors, held, &mut Quiet)
    }

    /// Each motor's output at state `s` under `held` (after the first stage
    /// of a step from `s`, [`Self::derivative_first`], has set its pieces):
    /// the per-motor terms at the body airspeed the stage found, so the
    /// outputs of the model the step used, bit for bit.
    pub(crate) fn outputs_at(&self, s: &State, held: &Held, outputs: &mut [MotorOutput]) {
        let (_, air) = kernel::body_air(&KState::from(*s), self.body.wind_nav_m_s);
        self.motor_wrench_impl(held, air.into(), s.rate_body_rad_s, &mut Outputs(outputs));
    }

    /// The derivative without the per-motor outputs (inner RK4 stages), by
    /// the fused map where it holds (call after [`Self::derivative_first`]).
    #[inline]
    pub fn derivative_quiet(&self, s: &State, held: &Held) -> Deriv {
        let ks = KState::from(*s);
        let body = &self.body;
        let (body_from_nav, air) = kernel::body_air(&ks, body.wind_nav_m_s);
        let (air_body, w) = (DVec3::from(air), s.rate_body_rad_s);
        let fused = if held.fused_current {
            held.fused.wrench(air_body, w)
        } else {
            None
        };
        let motors = match fused {
            Some(m) => m,
            None => self.motor_wrench_impl(held, air_body, w, &mut Quiet),
        };
        self.rigid_body(&ks, body, &body_from_nav, air, motors, held, &mut Quiet)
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
        let ks = KState::from(*s);
        let body = &self.body;
        let (body_from_nav, air) = kernel::body_air(&ks, body.wind_nav_m_s);
        let motors = self.motor_wrench_impl(held, air.into(), s.rate_body_rad_s, sink);
        self.rigid_body(&ks, body, &body_from_nav, air, motors, held, sink)
    }

    /// The derivative of a state given its attitude matrix, body airspeed and
    /// the motors' wrench: disturbances added, then [`kernel::rigid_body`];
    /// `sink` sees the body's whole wrench.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn rigid_body<S: Sink>(
        &self,
        s: &KState<f64>,
        body: &Body<f64>,
        body_from_nav: &Rotation<f64>,
        air_body: V3<f64>,
        motors: Wrench,
        held: &Held,
        sink: &mut S,
    ) -> Deriv {
        let force = motors.force_body_n + held.force_dist_body_n;
        let moment = motors.moment_body_n_m + held.torque_dist_body_n_m;
        let (d, force) = kernel::rigid_body(
            s,
            body,
            body_from_nav,
            air_body,
            force.into(),
            moment.into(),
        );
        sink.body(Wrench {
            force_body_n: force.into(),
            moment_body_n_m: moment,
        });
        d.into()
    }
}

impl From<State> for KState<f64> {
    #[inline(always)]
    fn from(s: State) -> Self {
        Self {
            position_nav_m: s.position_nav_m.into(),
            velocity_nav_m_s: s.velocity_nav_m_s.into(),
            nav_from_body: s.nav_from_body.into(),
            rate_body_rad_s: s.rate_body_rad_s.into(),
        }
    }
}

impl From<KState<f64>> for State {
    #[inline(always)]
    fn from(s: KState<f64>) -> Self {
        Self {
            position_nav_m: s.position_nav_m.into(),
            velocity_nav_m_s: s.velocity_nav_m_s.into(),
            nav_from_body: s.nav_from_body.into(),
            rate_body_rad_s: s.rate_body_rad_s.into(),
        }
    }
}

impl From<KDeriv<f64>> for Deriv {
    #[inline(always)]
    fn from(d: KDeriv<f64>) -> Self {
        Self {
            d_position: d.d_position.into(),
            d_velocity: d.d_velocity.into(),
            d_attitude: d.d_attitude.into(),
            d_rate: d.d_rate.into(),
        }
    }
}

impl From<Deriv> for KDeriv<f64> {
    #[inline(always)]
    fn from(d: Deriv) -> Self {
        Self {
            d_position: d.d_position.into(),
            d_velocity: d.d_velocity.into(),
            d_attitude: d.d_attitude.into(),
            d_rate: d.d_rate.into(),
        }
    }
}
