//! The mixer in the live simulation: a wanted body moment and total thrust,
//! the motor speeds that make it at trim (physics::mixer, the controller's
//! allocation), and flying them open loop from trim for a while.

use serde::Serialize;

use crate::app::live::LiveSim;
use crate::physics::control::DEFAULT_MAX_RPM;
use crate::physics::mixer::{mix, Mix, MixRequest};
use crate::physics::ModelError;

/// The longest a mixed input may be flown, s.
pub const MAX_MIX_DURATION_S: f64 = 5.0;

/// What the mixer is asked for, and whether it is being flown.
#[derive(Clone, Debug, PartialEq)]
pub struct MixerInput {
    /// Wanted moment about body x, y, z (roll, pitch, yaw), N m.
    pub moment_body_n_m: [f64; 3],
    /// Wanted total thrust, N; `None`: the hover thrust (m g).
    pub thrust_n: Option<f64>,
    /// How long "Fly it" holds the mixed speeds, s.
    pub duration_s: f64,
    /// While flying: when the input ends (simulated s) and the trim speeds it goes back to.
    flying: Option<(f64, Vec<f64>)>,
}

impl Default for MixerInput {
    fn default() -> Self {
        Self {
            moment_body_n_m: [0.0; 3],
            thrust_n: None,
            duration_s: 0.5,
            flying: None,
        }
    }
}

impl MixerInput {
    /// When the input being flown ends, s (None when none is).
    pub fn flying_until_s(&self) -> Option<f64> {
        self.flying.as_ref().map(|(t, _)| *t)
    }
}

/// `getState().mixer`: the request and the speeds that make it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MixerState {
    /// The requested moment (body x, y, z), N m, and total thrust, N.
    pub request_moment_n_m: [f64; 3],
    pub request_thrust_n: f64,
    /// The speeds the mixer gives, rpm (per motor).
    pub rpm: Vec<f64>,
    /// The moment those speeds make in the full model at hover, N m.
    pub moment_n_m: [f64; 3],
    /// Per motor: at 0 or the speed limit.
    pub saturated: Vec<bool>,
    /// How much of the request fits (1: all of it).
    pub fraction: f64,
    pub duration_s: f64,
    /// While a mixed input is flown: when it ends, s.
    pub flying_until_s: Option<f64>,
}

impl LiveSim {
    /// The motor speeds for the mixer's request, about the current trim.
    pub fn mix(&self) -> Result<Mix, ModelError> {
        let trim = self.main.trim().map_err(Clone::clone)?;
        let [l, m, n] = self.mixer.moment_body_n_m;
        mix(
            self.vehicle(),
            self.environment(),
            trim,
            &MixRequest {
                moment_body_n_m: glam::DVec3::new(l, m, n),
                thrust_n: self.mixer.thrust_n,
                max_rpm: DEFAULT_MAX_RPM,
            },
        )
    }

    /// The mixer as `getState()` reports it (None when there is no trim to mix about).
    pub fn mixer_state(&self) -> Option<MixerState> {
        let m = self.mix().ok()?;
        Some(MixerState {
            request_moment_n_m: m.requested_moment_body_n_m.to_array(),
            request_thrust_n: m.requested_thrust_n,
            rpm: m.rpm,
            moment_n_m: m.moment_body_n_m.to_array(),
            saturated: m.saturated,
            fraction: m.fraction,
            duration_s: self.mixer.duration_s,
            flying_until_s: self.mixer.flying_until_s(),
        })
    }

    /// Flies the mixed speeds open loop from rest at trim for
    /// `mixer.duration_s`, then goes back to the trim speeds (and says so).
    pub fn fly_mix(&mut self) {
        let duration_s = self.mixer.duration_s;
        if !(duration_s.is_finite() && duration_s > 0.0 && duration_s <= MAX_MIX_DURATION_S) {
            self.notice = Some(format!(
                "mixer.duration_s: {duration_s} s; it must be above 0 and at most {MAX_MIX_DURATION_S} s"
            ));
            return;
        }
        let mixed = match self.mix() {
            Ok(m) => m,
            Err(e) => {
                self.notice = Some(format!("cannot fly the mixer's request: {e}"));
                return;
            }
        };
        let was_stabilised = self.stabilised();
        if let Err(e) = self.set_stabilised(false) {
            self.notice = Some(e.to_string());
            return;
        }
        self.back_to_trim();
        self.config.set_rpm_commands(&mixed.rpm);
        self.refresh_outputs();
        let end_s = self.t_s() + duration_s;
        self.mixer.flying = Some((end_s, mixed.trim_rpm.clone()));
        self.paused = false;
        self.info = Some(format!(
            "mixer: the mixed speeds ({} rpm) from trim for {duration_s} s, then the trim speeds{}",
            mixed
                .rpm
                .iter()
                .map(|r| format!("{r:.0}"))
                .collect::<Vec<_>>()
                .join(", "),
            if was_stabilised {
                "; open loop, so stabilised flight is off"
            } else {
                ""
            }
        ));
    }

    /// After a step: a mixed input that has run its time goes back to trim.
    pub(super) fn mixer_after_step(&mut self) {
        let Some((end_s, _)) = &self.mixer.flying else {
            return;
        };
        if self.t_s() + 1e-9 < *end_s {
            return;
        }
        if let Some((end_s, trim)) = self.mixer.flying.take() {
            self.config.set_rpm_commands(&trim);
            self.info = Some(format!(
                "mixer: the input ended at {end_s:.3} s; the motors are back at the trim speeds"
            ));
        }
    }

    /// Stops a mixed input being flown (Reset, a manoeuvre, the controller):
    /// the commands go back to the trim speeds it started from.
    pub(super) fn cancel_mix(&mut self) {
        if let Some((_, trim)) = self.mixer.flying.take() {
            self.config.set_rpm_commands(&trim);
        }
    }
}
