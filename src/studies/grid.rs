//! Grids of one to three parameters of a vehicle (`tiltlab sweep --param`).
//!
//! A parameter is `NAME=VALUES`:
//!
//! - `motors.SEL.tilt_x_deg`, `motors.SEL.tilt_y_deg`: a motor's tilt
//!   (`tilt_deg[0]`, `tilt_deg[1]` of its `[[motors]]` table), deg;
//! - `motors.SEL.position_m.x` (`.y`, `.z`): a motor's hub position, m;
//! - `arm_length_m`: every motor's distance from the centre of gravity in
//!   the x-y plane (each keeps its direction and height), m;
//! - `mass_kg`: the vehicle's mass, kg;
//! - `max_rpm`: the highest motor speed the authority and ACAI may use, rpm.
//!
//! `SEL` is a motor number (1-based), several joined by `,` or `+` (a group
//! set together: `motors.2,4.tilt_x_deg`), or `all`. `VALUES` is
//! `START:STOP:COUNT` (COUNT evenly spaced values from START to STOP, both
//! included, as numpy's `linspace`), or a list `V1,V2,...`, or one value.
//!
//! The grid is the cartesian product in row-major order: the first
//! parameter varies slowest, the last fastest (nested loops in the order
//! given). Parameters are applied to the vehicle in the order given.

use crate::physics::vehicle::{Vehicle, MAX_TILT_DEG};

/// The most rows a grid may have.
pub const MAX_ROWS: u64 = 1_000_000_000;

/// What a parameter sets.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// `tilt_deg[axis]` (0: x, 1: y) of these motors (0-based).
    Tilt {
        motors: Vec<usize>,
        axis: usize,
    },
    /// `position_m[axis]` of these motors (0-based).
    Position {
        motors: Vec<usize>,
        axis: usize,
    },
    ArmLength,
    Mass,
    MaxRpm,
}

/// One swept parameter: its column name, what it sets and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The canonical name, the output column (`motors.1+3.tilt_x_deg`).
    pub name: String,
    pub target: Target,
    pub values: Vec<f64>,
}

/// Parses `START:STOP:COUNT`, `V1,V2,...` or `V`.
fn parse_values(name: &str, text: &str) -> Result<Vec<f64>, String> {
    let num = |s: &str| -> Result<f64, String> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| format!("--param {name}: `{s}` is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("--param {name}: {v} is not a finite number"))
        }
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(format!(
                "--param {name}: expected START:STOP:COUNT, got `{text}`"
            ));
        }
        let (a, b) = (num(parts[0])?, num(parts[1])?);
        let count: u64 = parts[2].trim().parse().map_err(|_| {
            format!(
                "--param {name}: COUNT must be a whole number of values, got `{}`",
                parts[2]
            )
        })?;
        if count == 0 || count > MAX_ROWS {
            return Err(format!(
                "--param {name}: COUNT must be within 1..{MAX_ROWS}, got {count}"
            ));
        }
        if count == 1 && a != b {
            return Err(format!(
                "--param {name}: COUNT 1 needs START = STOP, got `{text}`"
            ));
        }
        let n = count as usize;
        Ok((0..n)
            .map(|k| {
                if k + 1 == n {
                    b
                } else {
                    a + (b - a) * (k as f64 / (n - 1) as f64)
                }
            })
            .collect())
    } else {
        text.split(',').map(num).collect()
    }
}

/// Parses the motor selection `SEL` of a vehicle with `motors` motors (0-based out).
fn parse_motors(name: &str, sel: &str, motors: usize) -> Result<Vec<usize>, String> {
    if sel == "all" {
        return Ok((0..motors).collect());
    }
    let mut out = Vec::new();
    for s in sel.split([',', '+']) {
        let k: usize = s.trim().parse().map_err(|_| {
            format!("--param {name}: `{s}` is not a motor number (1 to {motors}, or `all`)")
        })?;
        if k == 0 || k > motors {
            return Err(format!(
                "--param {name}: motor {k} does not exist (motors are numbered 1 to {motors})"
            ));
        }
        if out.contains(&(k - 1)) {
            return Err(format!("--param {name}: motor {k} is named twice"));
        }
        out.push(k - 1);
    }
    Ok(out)
}

/// Parses one `--param NAME=VALUES` for `vehicle`, checking every value.
pub fn parse_param(text: &str, vehicle: &Vehicle) -> Result<Param, String> {
    let (name, values) = text
        .split_once('=')
        .ok_or_else(|| format!("--param: expected NAME=VALUES, got `{text}`"))?;
    let name = name.trim();
    let n = vehicle.motors.len();
    let unknown = || {
        format!(
            "--param: unknown parameter `{name}`: use motors.N.tilt_x_deg, motors.N.tilt_y_deg, \
             motors.N.position_m.x (.y, .z), arm_length_m, mass_kg or max_rpm"
        )
    };
    let (target, canonical) = match name {
        "arm_length_m" => (Target::ArmLength, name.to_owned()),
        "mass_kg" => (Target::Mass, name.to_owned()),
        "max_rpm" => (Target::MaxRpm, name.to_owned()),
        _ => {
            let rest = name.strip_prefix("motors.").ok_or_else(unknown)?;
            let (sel, field) = rest.split_once('.').ok_or_else(unknown)?;
            let target = match field {
                "tilt_x_deg" | "tilt_y_deg" => Target::Tilt {
                    motors: Vec::new(),
                    axis: usize::from(field == "tilt_y_deg"),
                },
                "position_m.x" | "position_m.y" | "position_m.z" => Target::Position {
                    motors: Vec::new(),
                    axis: ["position_m.x", "position_m.y", "position_m.z"]
                        .iter()
                        .position(|f| *f == field)
                        .unwrap_or(0),
                },
                _ => return Err(unknown()),
            };
            let motors = parse_motors(name, sel, n)?;
            let list: Vec<String> = motors.iter().map(|k| (k + 1).to_string()).collect();
            let canonical = format!("motors.{}.{field}", list.join("+"));
            let target = match target {
                Target::Tilt { axis, .. } => Target::Tilt { motors, axis },
                Target::Position { axis, .. } => Target::Position { motors, axis },
                t => t,
            };
            (target, canonical)
        }
    };
    let values = parse_values(name, values)?;
    for v in &values {
        let bad = |why: &str| Err(format!("--param {name}: {v} {why}"));
        match &target {
            Target::Tilt { .. } if v.abs() > MAX_TILT_DEG => {
                return bad(&format!(
                    "deg is beyond the +-{MAX_TILT_DEG} deg a motor may tilt"
                ))
            }
            Target::Position { .. } if v.abs() > 100.0 => {
                return bad("m is more than 100 m from the centre of gravity")
            }
            Target::ArmLength if !(*v > 0.0 && *v <= 100.0) => {
                return bad("m: an arm length must be within (0, 100] m")
            }
            Target::Mass if *v <= 0.0 => return bad("kg: the mass must be positive"),
            Target::MaxRpm if *v <= 0.0 => return bad("rpm: the speed limit must be positive"),
            _ => {}
        }
    }
    if target == Target::ArmLength {
        if let Some(k) = vehicle
            .motors
            .iter()
            .position(|m| m.position_body_m.truncate().length() == 0.0)
        {
            return Err(format!(
                "--param {name}: motor {} sits on the vertical axis through the centre of gravity, so it has no arm direction to scale",
                k + 1
            ));
        }
    }
    Ok(Param {
        name: canonical,
        target,
        values,
    })
}

/// The grid of `params`: 1 to 3 of them, no name twice.
#[derive(Clone, Debug)]
pub struct Grid {
    pub params: Vec<Param>,
}

impl Grid {
    /// Parses the `--param`s for `vehicle`.
    pub fn parse(texts: &[String], vehicle: &Vehicle) -> Result<Self, String> {
        if texts.is_empty() || texts.len() > 3 {
            return Err(format!(
                "--param: give one to three parameters, got {}",
                texts.len()
            ));
        }
        let params = texts
            .iter()
            .map(|t| parse_param(t, vehicle))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, p) in params.iter().enumerate() {
            if params[..i].iter().any(|q| q.name == p.name) {
                return Err(format!("--param {}: given twice", p.name));
            }
        }
        let grid = Self { params };
        if grid.rows() > MAX_ROWS {
            return Err(format!(
                "--param: the grid has {} rows; at most {MAX_ROWS}",
                grid.rows()
            ));
        }
        Ok(grid)
    }

    /// How many points (rows) the grid has.
    pub fn rows(&self) -> u64 {
        self.params
            .iter()
            .map(|p| p.values.len() as u64)
            .fold(1u64, u64::saturating_mul)
    }

    /// The parameter values of row `row` (the last parameter varies fastest).
    pub fn point(&self, row: u64) -> Vec<f64> {
        let mut rest = row;
        let mut out = vec![0.0; self.params.len()];
        for (k, p) in self.params.iter().enumerate().rev() {
            let n = p.values.len() as u64;
            out[k] = p.values[(rest % n) as usize];
            rest /= n;
        }
        out
    }

    /// `vehicle` and `max_rpm` with the values `point` (of [`Grid::point`]) set.
    pub fn apply(&self, vehicle: &Vehicle, max_rpm: f64, point: &[f64]) -> (Vehicle, f64) {
        let mut v = vehicle.clone();
        let mut rpm = max_rpm;
        for (p, x) in self.params.iter().zip(point) {
            match &p.target {
                Target::Tilt { motors, axis } => {
                    for k in motors {
                        let m = &mut v.motors[*k];
                        *(if *axis == 0 {
                            &mut m.tilt_x_rad
                        } else {
                            &mut m.tilt_y_rad
                        }) = x.to_radians();
                    }
                }
                Target::Position { motors, axis } => {
                    for k in motors {
                        v.motors[*k].position_body_m[*axis] = *x;
                    }
                }
                Target::ArmLength => {
                    for m in &mut v.motors {
                        let r = m.position_body_m.truncate();
                        let xy = r * (*x / r.length());
                        m.position_body_m.x = xy.x;
                        m.position_body_m.y = xy.y;
                    }
                }
                Target::Mass => v.mass_kg = *x,
                Target::MaxRpm => rpm = *x,
            }
        }
        (v, rpm)
    }
}

/// Rows `[start, end)` of the `k`-th (1-based) of `n` contiguous, equal (to
/// one row) parts of `rows` rows.
pub fn shard_range(rows: u64, k: u64, n: u64) -> (u64, u64) {
    let at = |j: u64| ((u128::from(rows) * u128::from(j)) / u128::from(n)) as u64;
    (at(k - 1), at(k))
}

/// Parses `--shard K/N` (1 <= K <= N).
pub fn parse_shard(text: &str) -> Result<(u64, u64), String> {
    let bad = || format!("--shard: expected K/N with 1 <= K <= N (K is 1-based), got `{text}`");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: u64 = k.trim().parse().map_err(|_| bad())?;
    let n: u64 = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}
