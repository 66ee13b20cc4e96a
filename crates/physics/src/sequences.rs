//! Input sequences: steps, doublets and chirps on one channel, either one
//! motor's speed (rpm) or one body axis through the mixer's allocation
//! (roll, pitch or yaw moment in N m; total upward thrust in N).
//!
//! With `tau = t - start_s` inside the window `0 <= tau < duration_s`
//! (`T`), amplitude `A`:
//! - step: `A`;
//! - doublet: `+A` for `tau < T/2`, `-A` after (its mean over the window is zero);
//! - chirp: `A sin(2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)))`, a linear sweep
//!   whose instantaneous frequency goes from `f0` at the start to `f1` at the end.
//!
//! Outside the window the value is 0. On a run at step `dt` the value is held
//! over each step (MODEL.md zero-order hold) and taken at `t = k dt`; the
//! window is counted in steps as [`crate::run::Pulse`] counts it.
//!
//! An axis channel is mixed about the run's base speeds (the trim, or the
//! speeds given): the minimum-norm change of each motor's thrust that makes
//! the asked change of that axis and none of the other three
//! ([`crate::effectiveness::allocation`], the controller's and the
//! mixer's allocation), turned into speed through the static CT. A motor
//! channel adds its value to the motor's speed.

use crate::effectiveness::allocation;
use crate::error::{finite, positive, ModelError};
use crate::names::{named_impls, Named};
use crate::propeller::Propeller;
use crate::trim::rpm_for_static_thrust;
use crate::vehicle::{Environment, Vehicle};

/// A sequence's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Step,
    Doublet,
    /// A linear chirp from `start_hz` to `end_hz`.
    Chirp {
        start_hz: f64,
        end_hz: f64,
    },
}

impl Shape {
    /// Its name in files and links: `step`, `doublet`, `chirp`.
    pub fn key(self) -> &'static str {
        match self {
            Shape::Step => "step",
            Shape::Doublet => "doublet",
            Shape::Chirp { .. } => "chirp",
        }
    }
}

/// A body axis a sequence drives through the allocation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveAxis {
    Roll,
    Pitch,
    Yaw,
    /// Total thrust along body -z (up at hover).
    Thrust,
}

impl Named for DriveAxis {
    const WHAT: &'static str = "axis";
    const ALL: &'static [Self] = &[
        DriveAxis::Roll,
        DriveAxis::Pitch,
        DriveAxis::Yaw,
        DriveAxis::Thrust,
    ];

    fn key(self) -> &'static str {
        match self {
            DriveAxis::Roll => "roll",
            DriveAxis::Pitch => "pitch",
            DriveAxis::Yaw => "yaw",
            DriveAxis::Thrust => "thrust",
        }
    }
}

named_impls!(DriveAxis);

impl DriveAxis {
    /// The allocation's column: 0 for Fz (thrust), 1..3 for L, M, N.
    fn column(self) -> usize {
        match self {
            DriveAxis::Thrust => 0,
            DriveAxis::Roll => 1,
            DriveAxis::Pitch => 2,
            DriveAxis::Yaw => 3,
        }
    }

    /// The amplitude's unit.
    pub fn unit(self) -> &'static str {
        match self {
            DriveAxis::Thrust => "N",
            _ => "N m",
        }
    }
}

/// What a sequence drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// Motor `i` (0-based) speed, rpm.
    Motor(usize),
    /// A body axis through the allocation.
    Axis(DriveAxis),
}

impl Channel {
    /// The amplitude's unit: rpm, N m or N.
    pub fn unit(self) -> &'static str {
        match self {
            Channel::Motor(_) => "rpm",
            Channel::Axis(a) => a.unit(),
        }
    }

    /// The amplitude's key in files and links: `amplitude_rpm`, `amplitude_n_m`, `amplitude_n`.
    pub fn amplitude_key(self) -> &'static str {
        match self {
            Channel::Motor(_) => "amplitude_rpm",
            Channel::Axis(DriveAxis::Thrust) => "amplitude_n",
            Channel::Axis(_) => "amplitude_n_m",
        }
    }

    /// `motor 3` (1-based, as the app and files number motors) or `yaw`.
    pub fn label(self) -> String {
        match self {
            Channel::Motor(i) => format!("motor {}", i + 1),
            Channel::Axis(a) => a.key().to_owned(),
        }
    }
}

/// One input sequence (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sequence {
    pub shape: Shape,
    pub channel: Channel,
    pub start_s: f64,
    pub duration_s: f64,
    /// In the channel's unit: rpm, N m or N.
    pub amplitude: f64,
}

/// The largest amplitude taken (rpm, N m or N), as for the file's rpm steps.
pub const MAX_AMPLITUDE: f64 = 1.0e6;

/// The most a chirp's frequency may be, as a fraction of the sampling rate
/// `1/dt` (half of it is the Nyquist frequency).
pub const MAX_CHIRP_FRACTION_OF_RATE: f64 = 0.5;

impl Sequence {
    /// When it ends, s.
    pub fn end_s(&self) -> f64 {
        self.start_s + self.duration_s
    }

    /// Checks every value against a vehicle of `motors` motors flown at
    /// `dt_s`, naming `field.key` of the bad one.
    pub fn validate(&self, field: &str, motors: usize, dt_s: f64) -> Result<(), ModelError> {
        let start = finite(|| format!("{field}.start_s"), self.start_s)?;
        if start < 0.0 {
            return Err(ModelError::invalid(
                format!("{field}.start_s"),
                format!("must not be negative, got {start}"),
            ));
        }
        positive(|| format!("{field}.duration_s"), self.duration_s)?;
        let amplitude_key = format!("{field}.{}", self.channel.amplitude_key());
        let a = finite(&amplitude_key, self.amplitude)?;
        if a.abs() > MAX_AMPLITUDE {
            return Err(ModelError::invalid(
                amplitude_key,
                format!("must be within +-{MAX_AMPLITUDE:e}, got {a}"),
            ));
        }
        if let Channel::Motor(i) = self.channel {
            if i >= motors {
                return Err(ModelError::invalid(
                    format!("{field}.motor"),
                    format!("motor {} of {motors} (motors are numbered from 1)", i + 1),
                ));
            }
        }
        if let Shape::Chirp { start_hz, end_hz } = self.shape {
            let most = MAX_CHIRP_FRACTION_OF_RATE / dt_s;
            for (key, f) in [("start_hz", start_hz), ("end_hz", end_hz)] {
                let f = finite(|| format!("{field}.{key}"), f)?;
                if !(0.0..=most).contains(&f) {
                    return Err(ModelError::invalid(
                        format!("{field}.{key}"),
                        format!("{f} Hz; must be within 0..={most} Hz (half the rate of steps of {dt_s} s)"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The shape's value at `tau_s` after the start (0 outside `[0, duration)`).
    pub fn value_at_offset(&self, tau_s: f64) -> f64 {
        if !(0.0..self.duration_s).contains(&tau_s) {
            return 0.0;
        }
        self.shape_value(tau_s, tau_s < 0.5 * self.duration_s)
    }

    /// The value held on step `k` of a run at `dt_s`.
    pub fn value_at_step(&self, k: u64, dt_s: f64) -> f64 {
        let step_of = |t: f64| (t / dt_s - 1e-9).ceil();
        let kf = k as f64;
        if kf < step_of(self.start_s) || kf >= step_of(self.end_s()) {
            return 0.0;
        }
        let tau_s = (kf * dt_s - self.start_s).max(0.0);
        let first_half = kf < step_of(self.start_s + 0.5 * self.duration_s);
        self.shape_value(tau_s, first_half)
    }

    fn shape_value(&self, tau_s: f64, first_half: bool) -> f64 {
        let a = self.amplitude;
        match self.shape {
            Shape::Step => a,
            Shape::Doublet if first_half => a,
            Shape::Doublet => -a,
            Shape::Chirp { start_hz, end_hz } => {
                let phase = start_hz * tau_s
                    + (end_hz - start_hz) * tau_s * tau_s / (2.0 * self.duration_s);
                a * (std::f64::consts::TAU * phase).sin()
            }
        }
    }
}

/// The sequences of a run made into motor speeds: the allocation's thrust
/// change per unit of each axis, taken once at the run's base speeds.
#[derive(Clone, Debug)]
pub struct SequenceDrive {
    /// Per axis (Fz, L, M, N column order): each motor's thrust change per unit, N.
    per_unit_n: [Vec<f64>; 4],
    propellers: Vec<Propeller>,
    rho_kg_m3: f64,
}

impl SequenceDrive {
    /// Mixes about `base_rpm`. An axis sequence about an axis the motors
    /// cannot move on their own is refused, naming `field[i].axis`.
    pub fn new(
        vehicle: &Vehicle,
        env: &Environment,
        base_rpm: &[f64],
        sequences: &[Sequence],
        field: &str,
    ) -> Result<Self, ModelError> {
        let alloc = allocation(vehicle, base_rpm);
        let n = vehicle.motors.len();
        let per_unit_n = [0, 1, 2, 3].map(|c| {
            // Column 0 is per N of Fz (body z, down); thrust up is -Fz.
            let sign = if c == 0 { -1.0 } else { 1.0 };
            (0..n)
                .map(|i| sign * alloc.pinv[(i, c)])
                .collect::<Vec<f64>>()
        });
        let achieved = &alloc.control * &alloc.pinv;
        for (i, s) in sequences.iter().enumerate() {
            if let Channel::Axis(a) = s.channel {
                let col = a.column();
                let missed = (0..4).any(|r| {
                    let want = if r == col { 1.0 } else { 0.0 };
                    (achieved[(r, col)] - want).abs() > 1e-6
                });
                if missed {
                    return Err(ModelError::invalid(
                        format!("{field}[{i}].axis"),
                        format!("the motors cannot make {a} on its own at these speeds"),
                    ));
                }
            }
        }
        Ok(Self {
            per_unit_n,
            propellers: vehicle.motors.iter().map(|m| m.propeller.clone()).collect(),
            rho_kg_m3: env.air_density_kg_m3,
        })
    }

    /// Adds the sequences' values on step `k` to the speeds `rpm`: the axis
    /// channels as thrust changes (a motor's thrust stays at least 0), then
    /// the motor channels in rpm. A speed no sequence changes keeps its bits.
    pub fn apply(&self, sequences: &[Sequence], k: u64, dt_s: f64, rpm: &mut [f64]) {
        let mut axis = [0.0; 4];
        let mut any_axis = false;
        for s in sequences {
            if let Channel::Axis(a) = s.channel {
                let v = s.value_at_step(k, dt_s);
                if v != 0.0 {
                    axis[a.column()] += v;
                    any_axis = true;
                }
            }
        }
        if any_axis {
            for (i, r) in rpm.iter_mut().enumerate() {
                let d_n: f64 = (0..4).map(|c| self.per_unit_n[c][i] * axis[c]).sum();
                if d_n == 0.0 {
                    continue;
                }
                let p = &self.propellers[i];
                let f = p.static_thrust_n(self.rho_kg_m3, *r) + d_n;
                *r = rpm_for_static_thrust(p, self.rho_kg_m3, f.max(0.0));
            }
        }
        for s in sequences {
            if let Channel::Motor(i) = s.channel {
                if let Some(r) = rpm.get_mut(i) {
                    *r += s.value_at_step(k, dt_s);
                }
            }
        }
    }

    /// Each motor's thrust change per unit of `axis`, N per N m (or per N).
    pub fn thrust_per_unit_n(&self, axis: DriveAxis) -> &[f64] {
        &self.per_unit_n[axis.column()]
    }
}
