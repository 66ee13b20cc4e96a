//! ArduPilot's scripted custom frames: a Lua script that sets the motor mix
//! from the effectiveness matrix ([`crate::physics::effectiveness::matrix`]).
//!
//! The matrix frame (`FRAME_CLASS = 15`, "Scripting Matrix") takes
//! `MotorsMatrix:add_motor_raw(motor_from_0, roll, pitch, yaw, test_order)`
//! and `MotorsMatrix:set_throttle_factor(motor_from_0, throttle)`, then
//! `MotorsMatrix:init(n)`, which scales each axis so that its largest
//! |factor| is 0.5 and the largest throttle factor is 1
//! (`AP_MotorsMatrix::normalise_rpy_factors`). The factors are written
//! already so scaled, which that scaling leaves as they are.
//!
//! A motor's factors are its column of the effectiveness matrix: roll, pitch
//! and yaw from the moment rows L, M, N (thrust lever and drag torque, so a
//! tilted motor's side force on its lever counts), throttle from the upward
//! force -Fz. The signs agree with ArduPilot's: a positive factor speeds the
//! motor up for a positive command (roll right, nose up, yaw right); its
//! built-in QUAD X has the left motors +0.5 in roll, the front ones +0.5 in
//! pitch and the counter-clockwise ones +0.5 in yaw (`AP_MotorsMatrix.cpp`).
//!
//! A vehicle whose effectiveness has rank 6 (it can push sideways and forward
//! without tilting) gets the 6DoF scripting frame (`FRAME_CLASS = 16`):
//! `Motors_6DoF:add_motor(motor_from_0, roll, pitch, yaw, throttle, forward,
//! right, reversible, test_order)`, which uses its factors as written; roll,
//! pitch and yaw are scaled to 0.5 as above and throttle, forward and right
//! to 1 (each axis on its own).

use crate::physics::effectiveness::matrix;
use crate::physics::error::ModelError;
use crate::physics::vehicle::Vehicle;

/// One motor's mix, ArduPilot's scale and signs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorFactors {
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    pub throttle: f64,
    /// Along body x (forward) and body y (right); used by the 6DoF frame only.
    pub forward: f64,
    pub right: f64,
}

/// Which scripted frame the vehicle needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// `FRAME_CLASS = 15`.
    Matrix,
    /// `FRAME_CLASS = 16` (rank-6 vehicles).
    SixDof,
}

impl Frame {
    pub fn frame_class(self) -> u8 {
        match self {
            Frame::Matrix => 15,
            Frame::SixDof => 16,
        }
    }
}

/// A vehicle's ArduPilot frame: which one, and each motor's factors.
#[derive(Clone, Debug, PartialEq)]
pub struct ArdupilotFrame {
    pub frame: Frame,
    pub motors: Vec<MotorFactors>,
    /// Rank of the 6 x N effectiveness matrix.
    pub rank: usize,
}

/// ArduPilot's most motors in one frame (`AP_MOTORS_MAX_NUM_MOTORS`).
pub const MAX_MOTORS: usize = 32;

/// Scales `v` so that its largest magnitude is `to` (all zero stays zero).
fn scale_to(v: &mut [f64], to: f64) {
    let most = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if most > 0.0 {
        for x in v {
            *x *= to / most;
        }
    }
}

/// The frame of `vehicle` with its drag-torque ratios taken at `rpm`.
pub fn frame(vehicle: &Vehicle, rpm: &[f64]) -> Result<ArdupilotFrame, ModelError> {
    vehicle.validate()?;
    let n = vehicle.motors.len();
    if n > MAX_MOTORS {
        return Err(ModelError::invalid(
            "motors",
            format!("ArduPilot mixes at most {MAX_MOTORS} motors, this vehicle has {n}"),
        ));
    }
    let a = matrix(vehicle, rpm);
    let rank = a.rank(1e-9 * a.amax().max(1e-300));
    let row = |r: usize, sign: f64| (0..n).map(|i| sign * a[(r, i)]).collect::<Vec<f64>>();
    let (mut fwd, mut right, mut up) = (row(0, 1.0), row(1, 1.0), row(2, -1.0));
    let (mut roll, mut pitch, mut yaw) = (row(3, 1.0), row(4, 1.0), row(5, 1.0));
    for v in [&mut roll, &mut pitch, &mut yaw] {
        scale_to(v, 0.5);
    }
    for v in [&mut up, &mut fwd, &mut right] {
        scale_to(v, 1.0);
    }
    let motors = (0..n)
        .map(|i| MotorFactors {
            roll: roll[i],
            pitch: pitch[i],
            yaw: yaw[i],
            throttle: up[i],
            forward: fwd[i],
            right: right[i],
        })
        .collect();
    Ok(ArdupilotFrame {
        frame: if rank >= 6 {
            Frame::SixDof
        } else {
            Frame::Matrix
        },
        motors,
        rank,
    })
}

/// Appends one line.
fn line(s: &mut String, text: String) {
    s.push_str(&text);
    s.push('\n');
}

/// `f` with 6 decimals and no negative zero.
fn num(f: f64) -> String {
    let s = format!("{f:.6}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0.000000".into()
    } else {
        s
    }
}

impl ArdupilotFrame {
    /// The Lua script; `name` is the frame's name in ArduPilot's messages
    /// (quotes and control characters dropped), `source` a comment line.
    pub fn to_lua(&self, name: &str, source: &str) -> String {
        let name: String = name
            .chars()
            .filter(|c| !c.is_control() && *c != '"' && *c != '\\')
            .take(40)
            .collect();
        let source: String = source.chars().filter(|c| !c.is_control()).collect();
        let n = self.motors.len();
        let mut s = String::new();
        line(
            &mut s,
            format!("-- ArduPilot scripted frame written by Tiltlab {source}"),
        );
        line(
            &mut s,
            format!(
                "-- Set FRAME_CLASS = {} ({}), SCR_ENABLE = 1, and put this file in APM/scripts.",
                self.frame.frame_class(),
                match self.frame {
                    Frame::Matrix => "Scripting Matrix",
                    Frame::SixDof => "6DoF Scripting",
                }
            ),
        );
        line(&mut s, "-- Motor numbers from 0 (ArduPilot's Motor1 is Tiltlab's M1); factors from the effectiveness matrix,".to_owned());
        line(
            &mut s,
            format!(
                "-- roll/pitch/yaw scaled to 0.5 per axis{}.",
                match self.frame {
                    Frame::Matrix => ", throttle to 1, as MotorsMatrix:init does",
                    Frame::SixDof =>
                        "; throttle, forward and right to 1 (6DoF uses them as written)",
                }
            ),
        );
        line(&mut s, format!("-- Effectiveness rank {}.", self.rank));
        match self.frame {
            Frame::Matrix => {
                for (i, m) in self.motors.iter().enumerate() {
                    line(
                        &mut s,
                        format!(
                            "MotorsMatrix:add_motor_raw({i}, {}, {}, {}, {})",
                            num(m.roll),
                            num(m.pitch),
                            num(m.yaw),
                            i + 1
                        ),
                    );
                }
                for (i, m) in self.motors.iter().enumerate() {
                    if (m.throttle - 1.0).abs() > 1e-12 {
                        line(
                            &mut s,
                            format!(
                                "MotorsMatrix:set_throttle_factor({i}, {})",
                                num(m.throttle.max(0.0))
                            ),
                        );
                    }
                }
                line(
                    &mut s,
                    format!("assert(MotorsMatrix:init({n}), \"Failed to init MotorsMatrix\")"),
                );
            }
            Frame::SixDof => {
                for (i, m) in self.motors.iter().enumerate() {
                    line(
                        &mut s,
                        format!(
                            "Motors_6DoF:add_motor({i}, {}, {}, {}, {}, {}, {}, false, {})",
                            num(m.roll),
                            num(m.pitch),
                            num(m.yaw),
                            num(m.throttle),
                            num(m.forward),
                            num(m.right),
                            i + 1
                        ),
                    );
                }
                line(
                    &mut s,
                    format!("assert(Motors_6DoF:init({n}), \"unable to set up {n} motors\")"),
                );
            }
        }
        line(&mut s, format!("motors:set_frame_string(\"{name}\")"));
        s
    }
}
