//! The paper's Table 1 vehicle and its three configurations (MODEL.md, "Presets").

use glam::DVec3;

use crate::error::ModelError;
use crate::names::{named_impls, Named};
use crate::propeller::Propeller;
use crate::vehicle::{Motor, Options, Spin, Vehicle};

/// Table 1: vehicle mass, kg (1.5 kg for the V-tail in the yaw test).
pub const MASS_KG: f64 = 1.2;
/// The V-tail's mass in the paper's yaw test, kg.
pub const VTAIL_YAW_MASS_KG: f64 = 1.5;
/// Table 1: body inertia diagonal, kg m^2.
pub const INERTIA_KG_M2: [f64; 3] = [0.0125, 0.0125, 0.0215];
/// Table 1: motor and propeller inertia, kg m^2.
pub const ROTOR_INERTIA_KG_M2: f64 = 4e-5;
/// Table 1: arm length in x and in y, m.
pub const ARM_M: f64 = 0.2;
/// Dihedral preset: every axis leans this far toward the centre about both body axes, deg.
pub const DIHEDRAL_TILT_DEG: f64 = 14.0;
/// V-tail preset: rear axes lean this far toward each other about body x, deg.
pub const VTAIL_TILT_DEG: f64 = 30.0;

/// One of the paper's configurations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    Normal,
    Dihedral,
    VTail,
}

impl Named for Preset {
    const WHAT: &'static str = "preset";
    const ALL: &'static [Self] = &Preset::ALL;

    fn key(self) -> &'static str {
        match self {
            Preset::Normal => "normal",
            Preset::Dihedral => "dihedral",
            Preset::VTail => "vtail",
        }
    }

    fn aliases(self) -> &'static [&'static str] {
        match self {
            Preset::VTail => &["v-tail"],
            _ => &[],
        }
    }
}

named_impls!(Preset);

impl Preset {
    pub const ALL: [Preset; 3] = [Preset::Normal, Preset::Dihedral, Preset::VTail];

    /// The CLI and scenario name: `normal`, `dihedral`, `vtail`.
    pub fn key(self) -> &'static str {
        Named::key(self)
    }

    /// A name for people: "Normal", "Dihedral", "V-tail".
    pub fn label(self) -> &'static str {
        match self {
            Preset::Normal => "Normal",
            Preset::Dihedral => "Dihedral",
            Preset::VTail => "V-tail",
        }
    }

    /// Parses a key (also accepts `v-tail`); `str::parse` gives the error.
    pub fn from_key(key: &str) -> Option<Self> {
        key.parse().ok()
    }

    /// The tilts `[beta_x, beta_y]` (deg) of each motor, in paper order M1..M4.
    pub fn tilts_deg(self) -> [[f64; 2]; 4] {
        let mut tilts = [[0.0; 2]; 4];
        for (i, t) in tilts.iter_mut().enumerate() {
            let p = MOTOR_LAYOUT[i].0;
            *t = match self {
                Preset::Normal => [0.0, 0.0],
                // beta_x = -sign(y) 14, beta_y = -sign(x) 14: toward the centre.
                Preset::Dihedral => [
                    -p[1].signum() * DIHEDRAL_TILT_DEG,
                    -p[0].signum() * DIHEDRAL_TILT_DEG,
                ],
                Preset::VTail => match i {
                    1 => [VTAIL_TILT_DEG, 0.0],  // M2 rear-left leans right
                    3 => [-VTAIL_TILT_DEG, 0.0], // M4 rear-right leans left
                    _ => [0.0, 0.0],
                },
            };
        }
        tilts
    }

    /// The Table 1 vehicle in this configuration with the given propeller.
    pub fn vehicle(self, propeller: &Propeller) -> Vehicle {
        let tilts = self.tilts_deg();
        let motors = MOTOR_LAYOUT
            .iter()
            .zip(tilts)
            .map(|(&(p, spin), [bx, by])| Motor {
                position_body_m: DVec3::new(p[0] * ARM_M, p[1] * ARM_M, 0.0),
                tilt_x_rad: bx.to_radians(),
                tilt_y_rad: by.to_radians(),
                spin,
                propeller: propeller.clone(),
                state: Default::default(),
                servo: None,
            })
            .collect();
        Vehicle {
            mass_kg: MASS_KG,
            inertia_kg_m2: DVec3::from_array(INERTIA_KG_M2),
            rotor_inertia_kg_m2: ROTOR_INERTIA_KG_M2,
            motors,
            options: Options::default(),
        }
    }
}

/// The arm length of a vehicle whose motors sit on the paper's square
/// layout ([`MOTOR_LAYOUT`], in its order), or why they do not: the app's
/// configuration holds only that layout. Errors name the field.
pub fn paper_layout_arm_m(vehicle: &Vehicle) -> Result<f64, ModelError> {
    if vehicle.motors.len() != MOTOR_LAYOUT.len() {
        return Err(ModelError::invalid(
            "motors",
            format!(
                "the app flies {} motors on the paper's layout, this one has {}",
                MOTOR_LAYOUT.len(),
                vehicle.motors.len()
            ),
        ));
    }
    let arm = vehicle.motors[0].position_body_m.x.abs();
    for (i, (m, (p, _))) in vehicle.motors.iter().zip(MOTOR_LAYOUT.iter()).enumerate() {
        let want = DVec3::new(p[0] * arm, p[1] * arm, 0.0);
        if (m.position_body_m - want).length() > 1e-9 {
            return Err(ModelError::invalid(
                format!("motors[{i}].position_m"),
                format!("the app needs the paper's square layout (arm {arm} m)"),
            ));
        }
    }
    Ok(arm)
}

/// Paper motor order: (unit position (x, y) in arms, spin). M1 front-right,
/// M2 rear-left, M3 front-left, M4 rear-right; M1, M2 clockwise, M3, M4 counter-clockwise.
pub const MOTOR_LAYOUT: [([f64; 2], Spin); 4] = [
    ([1.0, 1.0], Spin::Cw),
    ([-1.0, -1.0], Spin::Cw),
    ([1.0, -1.0], Spin::Ccw),
    ([-1.0, 1.0], Spin::Ccw),
];
