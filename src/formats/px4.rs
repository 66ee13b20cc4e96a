//! PX4 control-allocation geometry: export a vehicle as `CA_ROTOR*`
//! parameters and import them back.
//!
//! PX4 uses the same body frame as Tiltlab (FRD). For rotor n (0-based):
//! `CA_ROTORn_PX/PY/PZ` is the position (m), `CA_ROTORn_AX/AY/AZ` the thrust
//! axis (PX4 normalises it; an untilted rotor is (0, 0, -1)), and
//! `CA_ROTORn_KM` the moment coefficient, torque = KM x thrust, positive for a
//! counter-clockwise rotor seen from above and negative for clockwise. PX4's
//! effectiveness is `moment = r x a - KM a` per unit thrust, which is
//! Tiltlab's `r x d - s T_q d` with `KM = s T_q`, `T_q = CP D / (2 pi CT)`.
//! The file written is QGroundControl's parameter format
//! (`vehicle-id component-id name value type`, tab separated).

use std::collections::BTreeMap;

use glam::DVec3;

use crate::formats::FormatError;
use crate::physics::presets::Preset;
use crate::physics::run::{RunSpec, Scenario};
use crate::physics::vehicle::{Spin, Vehicle};
use crate::physics::{Environment, State};

/// How long the imported scenario hovers, s (as `tiltlab scenario PRESET hover`).
pub const HOVER_RUN_S: f64 = 2.0;

/// One rotor as PX4 describes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Px4Rotor {
    pub position_m: DVec3,
    /// Thrust axis (not necessarily unit length).
    pub axis: DVec3,
    pub km: f64,
}

/// The rotors of `vehicle` at motor speeds `rpm`, one per motor (KM, the
/// torque-to-thrust ratio, depends on CT and CP there).
pub fn rotors(vehicle: &Vehicle, rpm: &[f64]) -> Result<Vec<Px4Rotor>, FormatError> {
    if rpm.len() != vehicle.motors.len() {
        return Err(FormatError::key(
            "rpm",
            format!(
                "KM needs one speed per motor: {} motors, {} speeds",
                vehicle.motors.len(),
                rpm.len()
            ),
        ));
    }
    Ok(vehicle
        .motors
        .iter()
        .zip(rpm)
        .map(|(m, &rpm)| {
            let tq = m.propeller.torque_to_thrust_m(rpm);
            Px4Rotor {
                position_m: m.position_body_m,
                axis: m.thrust_dir_body(),
                km: m.spin.sign() * tq,
            }
        })
        .collect())
}

/// QGroundControl parameter file text for `rotors`.
pub fn export_params(rotors: &[Px4Rotor], comment: &str) -> String {
    let mut out = String::new();
    out.push_str("# Onboard parameters (PX4 control allocation), written by tiltlab px4 export\n");
    for line in comment.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str("#\n# Vehicle-Id\tComponent-Id\tName\tValue\tType\n");
    out.push_str("1\t1\tCA_AIRFRAME\t0\t6\n");
    out.push_str(&format!("1\t1\tCA_ROTOR_COUNT\t{}\t6\n", rotors.len()));
    for (n, r) in rotors.iter().enumerate() {
        for (name, v) in [
            ("PX", r.position_m.x),
            ("PY", r.position_m.y),
            ("PZ", r.position_m.z),
            ("AX", r.axis.x),
            ("AY", r.axis.y),
            ("AZ", r.axis.z),
            ("KM", r.km),
        ] {
            out.push_str(&format!("1\t1\tCA_ROTOR{n}_{name}\t{v}\t9\n"));
        }
    }
    out
}

fn bad(line: usize, message: String) -> FormatError {
    FormatError {
        file: None,
        line: None,
        column: None,
        key: Some(format!("line {line}")),
        message,
    }
}

/// Parses PX4 parameters: QGroundControl files, `param set NAME VALUE`
/// lines, or `NAME VALUE` / `NAME=VALUE` pairs. Unknown parameters are ignored.
pub fn parse_params(text: &str) -> Result<BTreeMap<String, f64>, FormatError> {
    let mut params = BTreeMap::new();
    for (idx, raw) in text.lines().enumerate() {
        let line_no = idx + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let tokens: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == '=' || c == ',')
            .filter(|t| !t.is_empty())
            .collect();
        let (name, value) = match tokens.as_slice() {
            ["param", "set", name, value, ..] => (*name, *value),
            [_, _, name, value, ..] if name.starts_with("CA_") => (*name, *value),
            [name, value] => (*name, *value),
            _ => return Err(bad(line_no, format!("cannot read `{line}` as a parameter"))),
        };
        if !name.starts_with("CA_") {
            continue;
        }
        let v: f64 = value
            .parse()
            .map_err(|_| bad(line_no, format!("{name}: not a number: `{value}`")))?;
        if !v.is_finite() {
            return Err(bad(
                line_no,
                format!("{name}: must be finite, got `{value}`"),
            ));
        }
        params.insert(name.to_owned(), v);
    }
    Ok(params)
}

/// The rotors described by parsed parameters.
pub fn rotors_from_params(params: &BTreeMap<String, f64>) -> Result<Vec<Px4Rotor>, FormatError> {
    let field = |name: String| FormatError::key(name, "missing");
    let count = *params
        .get("CA_ROTOR_COUNT")
        .ok_or_else(|| field("CA_ROTOR_COUNT".into()))?;
    if !(count >= 1.0
        && count <= crate::physics::vehicle::MAX_MOTORS as f64
        && count.fract() == 0.0)
    {
        return Err(FormatError::key(
            "CA_ROTOR_COUNT",
            format!(
                "must be a whole number from 1 to {}, got {count}",
                crate::physics::vehicle::MAX_MOTORS
            ),
        ));
    }
    let mut rotors = Vec::new();
    for n in 0..count as usize {
        let get = |s: &str| params.get(&format!("CA_ROTOR{n}_{s}")).copied();
        let need = |s: &str| get(s).ok_or_else(|| field(format!("CA_ROTOR{n}_{s}")));
        let position_m = DVec3::new(need("PX")?, need("PY")?, get("PZ").unwrap_or(0.0));
        // PX4's defaults for an unset axis and moment coefficient.
        let axis = DVec3::new(
            get("AX").unwrap_or(0.0),
            get("AY").unwrap_or(0.0),
            get("AZ").unwrap_or(-1.0),
        );
        let km = get("KM").unwrap_or(0.05);
        if !(axis.z < 0.0) {
            return Err(FormatError::key(
                format!("CA_ROTOR{n}_AZ"),
                format!("the thrust axis must point up (negative z), got {}", axis.z),
            ));
        }
        rotors.push(Px4Rotor {
            position_m,
            axis,
            km,
        });
    }
    Ok(rotors)
}

/// Tilts (`beta_x`, `beta_y`, rad) and spin of a PX4 rotor: the inverse of
/// `d = normalize(tan beta_y, tan beta_x, -1)`.
pub fn tilt_and_spin(r: &Px4Rotor) -> (f64, f64, Spin) {
    let up = -r.axis.z;
    let beta_x = (r.axis.y / up).atan();
    let beta_y = (r.axis.x / up).atan();
    let spin = if r.km >= 0.0 { Spin::Ccw } else { Spin::Cw };
    (beta_x, beta_y, spin)
}

/// A scenario from a PX4 parameter file: the geometry and spins from PX4,
/// the paper's Table 1 mass and inertia, the APC 9x4.5MR table, from trim.
pub fn scenario_from_params(text: &str) -> Result<Scenario, FormatError> {
    let params = parse_params(text)?;
    let rotors = rotors_from_params(&params)?;
    let prop = crate::formats::propeller_csv::apc_9x45mr();
    let mut sc = Scenario {
        name: "px4-import".into(),
        vehicle: Preset::Normal.vehicle(&prop),
        environment: Environment::default(),
        initial: State::default(),
        controller: None,
        run: RunSpec::hover(HOVER_RUN_S),
    };
    sc.vehicle.motors = rotors
        .iter()
        .map(|r| {
            let (bx, by, spin) = tilt_and_spin(r);
            crate::physics::Motor {
                position_body_m: r.position_m,
                tilt_x_rad: bx,
                tilt_y_rad: by,
                spin,
                propeller: prop.clone(),
                state: Default::default(),
                servo: None,
            }
        })
        .collect();
    sc.vehicle.validate()?;
    Ok(sc)
}
