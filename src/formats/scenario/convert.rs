//! The scenario file's types to the model's and back: every value checked,
//! every error naming its key path.

use std::path::Path;

use glam::DVec3;

use super::*;
use crate::formats::FormatError;
use crate::physics::control::Setpoint;
use crate::physics::dynamics::{quat_from_euler, State};
use crate::physics::error::finite;
use crate::physics::run::{
    BaseRpm, Disturbance, FailureEvent, Pulse, RunSpec, Scenario, MAX_STEPS,
};
use crate::physics::vehicle::{Environment, Motor, MotorState, Vehicle};

pub(super) fn invalid(field: impl Into<String>, message: impl Into<String>) -> FormatError {
    FormatError::key(field, message)
}

fn vec3(field: &str, v: [f64; 3]) -> Result<DVec3, FormatError> {
    for (k, x) in v.iter().enumerate() {
        finite(&format!("{field}[{k}]"), *x)?;
    }
    Ok(DVec3::from_array(v))
}

fn non_negative(field: &str, v: f64) -> Result<f64, FormatError> {
    finite(field, v)?;
    if v < 0.0 {
        return Err(invalid(field, format!("must not be negative, got {v}")));
    }
    Ok(v)
}

impl ScenarioFile {
    /// Checks every value and builds the scenario.
    pub fn to_scenario(&self, base_dir: Option<&Path>) -> Result<Scenario, FormatError> {
        let v = &self.vehicle;
        let default_prop = propeller_from_file(&self.propeller, "propeller", base_dir)?;
        if self.motors.is_empty() {
            return Err(invalid("motors", "a vehicle needs at least one motor"));
        }
        if self.motors.len() > crate::physics::vehicle::MAX_MOTORS {
            return Err(invalid(
                "motors",
                format!(
                    "at most {} motors, got {}",
                    crate::physics::vehicle::MAX_MOTORS,
                    self.motors.len()
                ),
            ));
        }
        let mut motors = Vec::with_capacity(self.motors.len());
        for (i, m) in self.motors.iter().enumerate() {
            let propeller = match &m.propeller {
                Some(p) => propeller_from_file(p, &format!("motors[{i}].propeller"), base_dir)?,
                None => default_prop.clone(),
            };
            for (k, t) in m.tilt_deg.iter().enumerate() {
                finite(&format!("motors[{i}].tilt_deg[{k}]"), *t)?;
            }
            let state = match (m.failed, m.stuck_rpm) {
                (false, None) => MotorState::Working,
                (true, None) => MotorState::Failed,
                (false, Some(rpm)) => MotorState::Stuck { rpm },
                (true, Some(_)) => {
                    return Err(invalid(
                        format!("motors[{i}].stuck_rpm"),
                        "a motor is failed or stuck, not both (remove failed or stuck_rpm)",
                    ))
                }
            };
            motors.push(Motor {
                position_body_m: vec3(&format!("motors[{i}].position_m"), m.position_m)?,
                tilt_x_rad: m.tilt_deg[0].to_radians(),
                tilt_y_rad: m.tilt_deg[1].to_radians(),
                spin: m.spin,
                propeller,
                state,
                servo: m.servo,
            });
        }
        let vehicle = Vehicle {
            mass_kg: v.mass_kg,
            inertia_kg_m2: DVec3::from_array(v.inertia_kg_m2),
            rotor_inertia_kg_m2: v.rotor_inertia_kg_m2,
            motors,
            options: self.options,
        };
        vehicle.validate()?;
        let e = &self.environment;
        let environment = Environment {
            air_density_kg_m3: e.air_density_kg_m3,
            gravity_m_s2: e.gravity_m_s2,
            wind_nav_m_s: vec3("environment.wind_nav_m_s", e.wind_nav_m_s)?,
        };
        environment.validate()?;
        let initial = match &self.initial {
            None => State::default(),
            Some(i) => {
                let eul = vec3("initial.euler_deg", i.euler_deg)?;
                State {
                    position_nav_m: vec3("initial.position_nav_m", i.position_nav_m)?,
                    velocity_nav_m_s: vec3("initial.velocity_nav_m_s", i.velocity_nav_m_s)?,
                    nav_from_body: quat_from_euler(
                        eul.x.to_radians(),
                        eul.y.to_radians(),
                        eul.z.to_radians(),
                    ),
                    rate_body_rad_s: vec3("initial.rate_body_rad_s", i.rate_body_rad_s)?,
                }
            }
        };
        let run = self.run_spec(vehicle.motors.len())?;
        if let Some(g) = &self.controller {
            g.validate("controller")?;
        } else if !run.setpoints.is_empty() {
            return Err(invalid(
                "run.setpoints",
                "setpoints need a [controller] table (the run is open loop without one)",
            ));
        }
        Ok(Scenario {
            name: self.name.clone().unwrap_or_else(|| "scenario".into()),
            vehicle,
            environment,
            initial,
            controller: self.controller.clone(),
            run,
        })
    }

    fn run_spec(&self, n: usize) -> Result<RunSpec, FormatError> {
        let r = &self.run;
        crate::physics::error::positive("run.duration_s", r.duration_s)?;
        crate::physics::error::positive("run.dt_s", r.dt_s)?;
        if r.dt_s > r.duration_s {
            return Err(invalid(
                "run.dt_s",
                format!(
                    "must not exceed run.duration_s ({} s), got {}",
                    r.duration_s, r.dt_s
                ),
            ));
        }
        if r.dt_s > 0.1 {
            return Err(invalid(
                "run.dt_s",
                format!("must be at most 0.1 s for a stable RK4, got {}", r.dt_s),
            ));
        }
        let steps = (r.duration_s / r.dt_s).round();
        if steps > MAX_STEPS as f64 {
            return Err(invalid(
                "run.duration_s",
                format!("the run would take {steps:.0} steps; at most {MAX_STEPS} (raise dt_s or shorten the run)"),
            ));
        }
        let base_rpm = match &r.base_rpm {
            BaseRpmFile::Word(w) if w == "trim" => BaseRpm::Trim,
            BaseRpmFile::Word(w) => {
                return Err(invalid(
                    "run.base_rpm",
                    format!("must be an array of rpm or \"trim\", got \"{w}\""),
                ))
            }
            BaseRpmFile::Values(v) => {
                if v.len() != n {
                    return Err(invalid(
                        "run.base_rpm",
                        format!("needs one value per motor ({n}), got {}", v.len()),
                    ));
                }
                for (k, x) in v.iter().enumerate() {
                    let field = format!("run.base_rpm[{k}]");
                    non_negative(&field, *x)?;
                    if *x > 1.0e6 {
                        return Err(invalid(field, format!("must be at most 1e6 rpm, got {x}")));
                    }
                }
                BaseRpm::Values(v.clone())
            }
        };
        let mut steps_out = Vec::new();
        let mut channel_steps = Vec::new();
        for (i, s) in r.steps.iter().enumerate() {
            let f = format!("run.steps[{i}]");
            non_negative(&format!("{f}.start_s"), s.start_s)?;
            non_negative(&format!("{f}.duration_s"), s.duration_s)?;
            let delta = match &s.delta_rpm {
                Some(d) if SequenceTables::is_all_motor_step(s) => d,
                _ => {
                    // On one motor or axis: an input sequence (its row index kept for errors).
                    channel_steps.push((i, s.clone()));
                    continue;
                }
            };
            if delta.len() != n {
                return Err(invalid(
                    format!("{f}.delta_rpm"),
                    format!("needs one value per motor ({n}), got {}", delta.len()),
                ));
            }
            for (k, x) in delta.iter().enumerate() {
                let field = format!("{f}.delta_rpm[{k}]");
                finite(&field, *x)?;
                if x.abs() > 1.0e6 {
                    return Err(invalid(field, format!("must be within +-1e6 rpm, got {x}")));
                }
            }
            steps_out.push(Pulse {
                start_s: s.start_s,
                duration_s: s.duration_s,
                value: delta.clone(),
            });
        }
        let mut sequences = Vec::new();
        for (i, row) in &channel_steps {
            let f = format!("run.steps[{i}]");
            sequences.push(row.to_sequence(Table::Steps, &f, n, r.dt_s)?);
        }
        let shaped = SequenceTables {
            steps: vec![],
            doublets: r.doublets.clone(),
            chirps: r.chirps.clone(),
        };
        sequences.extend(shaped.to_sequences("run", n, r.dt_s)?);
        if sequences.len() > MAX_SEQUENCES {
            return Err(invalid(
                "run",
                format!(
                    "at most {MAX_SEQUENCES} input sequences, got {}",
                    sequences.len()
                ),
            ));
        }
        let mut dist = Vec::new();
        for (i, d) in r.disturbances.iter().enumerate() {
            let f = format!("run.disturbances[{i}]");
            non_negative(&format!("{f}.start_s"), d.start_s)?;
            non_negative(&format!("{f}.duration_s"), d.duration_s)?;
            dist.push(Pulse {
                start_s: d.start_s,
                duration_s: d.duration_s,
                value: Disturbance {
                    torque_body_n_m: vec3(&format!("{f}.torque_body_n_m"), d.torque_body_n_m)?,
                    force_body_n: vec3(&format!("{f}.force_body_n"), d.force_body_n)?,
                },
            });
        }
        let mut setpoints = Vec::new();
        for (i, p) in r.setpoints.iter().enumerate() {
            let f = format!("run.setpoints[{i}]");
            non_negative(&format!("{f}.start_s"), p.start_s)?;
            non_negative(&format!("{f}.duration_s"), p.duration_s)?;
            for (k, v) in [
                ("roll_deg", p.roll_deg),
                ("pitch_deg", p.pitch_deg),
                ("roll_rate_deg_s", p.roll_rate_deg_s),
                ("pitch_rate_deg_s", p.pitch_rate_deg_s),
                ("yaw_rate_deg_s", p.yaw_rate_deg_s),
                ("climb_m_s", p.climb_m_s),
            ] {
                let field = format!("{f}.{k}");
                finite(&field, v)?;
                if v.abs() > 1.0e4 {
                    return Err(invalid(field, format!("must be within +-1e4, got {v}")));
                }
            }
            setpoints.push(Pulse {
                start_s: p.start_s,
                duration_s: p.duration_s,
                value: Setpoint {
                    roll_rad: p.roll_deg.to_radians(),
                    pitch_rad: p.pitch_deg.to_radians(),
                    roll_rate_rad_s: p.roll_rate_deg_s.to_radians(),
                    pitch_rate_rad_s: p.pitch_rate_deg_s.to_radians(),
                    yaw_rate_rad_s: p.yaw_rate_deg_s.to_radians(),
                    climb_m_s: p.climb_m_s,
                },
            });
        }
        let mut failures = Vec::new();
        for (i, f) in r.failures.iter().enumerate() {
            let field = format!("run.failures[{i}]");
            non_negative(&format!("{field}.start_s"), f.start_s)?;
            if f.motor == 0 || f.motor > n {
                return Err(invalid(
                    format!("{field}.motor"),
                    format!("must be a motor number 1..{n} (1-based), got {}", f.motor),
                ));
            }
            let state = match (f.failed, f.stuck_rpm) {
                (Some(true), None) => MotorState::Failed,
                (Some(false), None) => MotorState::Working,
                (None, Some(rpm)) => MotorState::Stuck { rpm },
                (None, None) => {
                    return Err(invalid(
                        field,
                        "needs failed = true, failed = false (working again) or stuck_rpm",
                    ))
                }
                (Some(_), Some(_)) => {
                    return Err(invalid(
                        format!("{field}.stuck_rpm"),
                        "give failed or stuck_rpm, not both",
                    ))
                }
            };
            let event = FailureEvent {
                start_s: f.start_s,
                motor: f.motor - 1,
                state,
            };
            event.validate(&field, n)?;
            failures.push(event);
        }
        Ok(RunSpec {
            failures,
            duration_s: r.duration_s,
            dt_s: r.dt_s,
            base_rpm,
            steps: steps_out,
            disturbances: dist,
            setpoints,
            sequences,
        })
    }
}

impl ScenarioFile {
    /// The file form of this scenario.
    pub fn from_scenario(sc: &Scenario) -> ScenarioFile {
        let first = sc
            .vehicle
            .motors
            .first()
            .map(|m| propeller_to_file(&m.propeller));
        let default_prop = first.unwrap_or_default();
        let motors = sc
            .vehicle
            .motors
            .iter()
            .map(|m| {
                let p = propeller_to_file(&m.propeller);
                MotorFile {
                    position_m: m.position_body_m.to_array(),
                    tilt_deg: m.tilt_deg(),
                    spin: m.spin,
                    propeller: (p != default_prop).then_some(p),
                    servo: m.servo,
                    failed: m.state == MotorState::Failed,
                    stuck_rpm: match m.state {
                        MotorState::Stuck { rpm } => Some(rpm),
                        _ => None,
                    },
                }
            })
            .collect();
        let tables = SequenceTables::from_sequences(&sc.run.sequences);
        let init = &sc.initial;
        let eul = init.euler_rad();
        let initial = (*init != State::default()).then(|| InitialFile {
            position_nav_m: init.position_nav_m.to_array(),
            velocity_nav_m_s: init.velocity_nav_m_s.to_array(),
            euler_deg: [
                eul.roll.to_degrees(),
                eul.pitch.to_degrees(),
                eul.yaw.to_degrees(),
            ],
            rate_body_rad_s: init.rate_body_rad_s.to_array(),
        });
        ScenarioFile {
            name: Some(sc.name.clone()),
            vehicle: VehicleFile {
                mass_kg: sc.vehicle.mass_kg,
                inertia_kg_m2: sc.vehicle.inertia_kg_m2.to_array(),
                rotor_inertia_kg_m2: sc.vehicle.rotor_inertia_kg_m2,
            },
            environment: EnvironmentFile {
                air_density_kg_m3: sc.environment.air_density_kg_m3,
                gravity_m_s2: sc.environment.gravity_m_s2,
                wind_nav_m_s: sc.environment.wind_nav_m_s.to_array(),
            },
            propeller: default_prop,
            motors,
            options: sc.vehicle.options,
            initial,
            controller: sc.controller.clone(),
            run: RunFile {
                duration_s: sc.run.duration_s,
                dt_s: sc.run.dt_s,
                base_rpm: match &sc.run.base_rpm {
                    BaseRpm::Trim => BaseRpmFile::Word("trim".into()),
                    BaseRpm::Values(v) => BaseRpmFile::Values(v.clone()),
                },
                steps: sc
                    .run
                    .steps
                    .iter()
                    .map(|s| StepFile {
                        start_s: s.start_s,
                        duration_s: s.duration_s,
                        delta_rpm: Some(s.value.clone()),
                        ..Default::default()
                    })
                    .chain(tables.steps)
                    .collect(),
                doublets: tables.doublets,
                chirps: tables.chirps,
                disturbances: sc
                    .run
                    .disturbances
                    .iter()
                    .map(|d| DisturbanceFile {
                        start_s: d.start_s,
                        duration_s: d.duration_s,
                        torque_body_n_m: d.value.torque_body_n_m.to_array(),
                        force_body_n: d.value.force_body_n.to_array(),
                    })
                    .collect(),
                setpoints: sc
                    .run
                    .setpoints
                    .iter()
                    .map(|p| SetpointFile {
                        start_s: p.start_s,
                        duration_s: p.duration_s,
                        roll_deg: p.value.roll_rad.to_degrees(),
                        pitch_deg: p.value.pitch_rad.to_degrees(),
                        roll_rate_deg_s: p.value.roll_rate_rad_s.to_degrees(),
                        pitch_rate_deg_s: p.value.pitch_rate_rad_s.to_degrees(),
                        yaw_rate_deg_s: p.value.yaw_rate_rad_s.to_degrees(),
                        climb_m_s: p.value.climb_m_s,
                    })
                    .collect(),
                failures: sc
                    .run
                    .failures
                    .iter()
                    .map(|f| FailureFile {
                        start_s: f.start_s,
                        motor: f.motor + 1,
                        failed: match f.state {
                            MotorState::Working => Some(false),
                            MotorState::Failed => Some(true),
                            MotorState::Stuck { .. } => None,
                        },
                        stuck_rpm: match f.state {
                            MotorState::Stuck { rpm } => Some(rpm),
                            _ => None,
                        },
                    })
                    .collect(),
            },
        }
    }
}
