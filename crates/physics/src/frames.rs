//! Frames beyond the paper: the usual multirotor layouts, a fully actuated
//! hexarotor, a tricopter with a tilting tail and a quad with its centre of
//! gravity aft. Each carries the paper's per-motor load (0.3 kg per 9-inch
//! motor), so every one hovers near the paper's speeds on the same propeller.
//!
//! Body axes are MODEL.md's (x forward, y right, z down). A motor at
//! azimuth `a` (from +x toward +y, so clockwise seen from above) and radius
//! `R` sits at `(R cos a, R sin a, 0)`. Motors are numbered clockwise seen
//! from above from the first one named; the README lists each layout.

use glam::DVec3;

use crate::names::{named_impls, Named};
use crate::presets::{Preset, INERTIA_KG_M2, MASS_KG, ROTOR_INERTIA_KG_M2};
use crate::propeller::Propeller;
use crate::vehicle::{Motor, MotorState, Options, Servo, Spin, Vehicle};

/// The distance of the paper's motors from the centre, `0.2 sqrt 2` m.
pub const PAPER_RADIUS_M: f64 = 0.282_842_712_474_619;
/// The octocopter's radius, m: 9-inch propellers 0.268 m apart.
pub const OCTO_RADIUS_M: f64 = 0.35;
/// Mass per motor, kg (the paper's 1.2 kg over four motors).
pub const MASS_PER_MOTOR_KG: f64 = MASS_KG / 4.0;
/// The Y6's upper and lower motors sit this far above and below the arm, m.
pub const Y6_HALF_GAP_M: f64 = 0.04;
/// The fully actuated hexarotor's tilt about each arm, alternating sign, deg.
pub const HEXA_TILT_DEG: f64 = 30.0;
/// How far the quad-cg-aft's centre of gravity sits behind the geometric centre, m.
pub const CG_AFT_M: f64 = 0.03;

/// A frame beyond the paper's three presets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    QuadPlus,
    HexaX,
    HexaXPpnnpn,
    OctoX,
    Y6,
    Tricopter,
    HexaTilted,
    QuadCgAft,
}

impl Named for Frame {
    const WHAT: &'static str = "frame";
    const ALL: &'static [Self] = &Frame::ALL;

    fn key(self) -> &'static str {
        match self {
            Frame::QuadPlus => "quad-plus",
            Frame::HexaX => "hexa-x",
            Frame::HexaXPpnnpn => "hexa-x-ppnnpn",
            Frame::OctoX => "octo-x",
            Frame::Y6 => "y6",
            Frame::Tricopter => "tricopter",
            Frame::HexaTilted => "hexa-tilted",
            Frame::QuadCgAft => "quad-cg-aft",
        }
    }
}

named_impls!(Frame);

/// One motor of a frame: azimuth (deg), radius (m), height z (m), tilts
/// `[beta_x, beta_y]` (deg), spin.
struct Place {
    azimuth_deg: f64,
    radius_m: f64,
    z_m: f64,
    tilt_deg: [f64; 2],
    spin: Spin,
}

fn flat(azimuth_deg: f64, radius_m: f64, spin: Spin) -> Place {
    Place {
        azimuth_deg,
        radius_m,
        z_m: 0.0,
        tilt_deg: [0.0, 0.0],
        spin,
    }
}

/// `[beta_x, beta_y]` that tilt a motor at azimuth `a` by `gamma` about its
/// own arm: the thrust `(0, 0, -1)` turned about `(cos a, sin a, 0)` is
/// `(-sin a sin g, cos a sin g, -cos g)`, and MODEL.md's direction is
/// `normalize(tan beta_y, tan beta_x, -1)`.
pub fn tilt_about_arm_deg(azimuth_deg: f64, gamma_deg: f64) -> [f64; 2] {
    let (a, g) = (azimuth_deg.to_radians(), gamma_deg.to_radians());
    [
        (a.cos() * g.tan()).atan().to_degrees(),
        (-a.sin() * g.tan()).atan().to_degrees(),
    ]
}

/// Rounds to 1e-12 (m, kg, kg m^2), so that the files written from a frame
/// read `0.0` and `1.8`, not `1.7e-17` and `1.7999999999999998`.
fn tidy(x: f64) -> f64 {
    // Adding 0.0 turns -0.0 into 0.0.
    (x * 1e12).round() / 1e12 + 0.0
}

const P: Spin = Spin::Ccw;
const N: Spin = Spin::Cw;

impl Frame {
    pub const ALL: [Frame; 8] = [
        Frame::QuadPlus,
        Frame::HexaX,
        Frame::HexaXPpnnpn,
        Frame::OctoX,
        Frame::Y6,
        Frame::Tricopter,
        Frame::HexaTilted,
        Frame::QuadCgAft,
    ];

    /// A name for people.
    pub fn label(self) -> &'static str {
        match self {
            Frame::QuadPlus => "Quad +",
            Frame::HexaX => "Hexa X",
            Frame::HexaXPpnnpn => "Hexa X (PPNNPN)",
            Frame::OctoX => "Octo X",
            Frame::Y6 => "Y6",
            Frame::Tricopter => "Tricopter",
            Frame::HexaTilted => "Hexa, tilted arms",
            Frame::QuadCgAft => "Quad, CG 3 cm aft",
        }
    }

    /// One line: the layout and where it comes from.
    pub fn describe(self) -> &'static str {
        match self {
            Frame::QuadPlus => "four motors on the body axes (front, right, back, left), front and back clockwise: PX4's and ArduPilot's quad +",
            Frame::HexaX => "six motors every 60 deg from 30 deg, spins alternating (PNPNPN): the usual hexa X; Du et al. 2015 show it loses controllability with any motor out",
            Frame::HexaXPpnnpn => "the hexa X with spins PPNNPN, which Du et al. 2015 show stays controllable with some single motors out",
            Frame::OctoX => "eight motors every 45 deg from 22.5 deg at 0.35 m, spins alternating",
            Frame::Y6 => "three arms (front-right, back, front-left), a motor above and one below each, upper counter-clockwise and lower clockwise; the lower rotor's loss in the upper's wake is not modelled",
            Frame::Tricopter => "two front motors of opposite spin and a tail motor on a servo that tilts it sideways (beta_x): trim solves the tail angle and the slight bank",
            Frame::HexaTilted => "a hexa X with each motor tilted 30 deg about its own arm, alternately + and -: six independent axes (effectiveness rank 6), fully actuated",
            Frame::QuadCgAft => "the paper's normal quad with its centre of gravity 3 cm behind the geometric centre: the rear motors carry more",
        }
    }

    fn places(self) -> Vec<Place> {
        let r = PAPER_RADIUS_M;
        let ring = |n: usize, first_deg: f64, radius_m: f64, spins: &[Spin]| {
            (0..n)
                .map(|i| flat(first_deg + 360.0 * i as f64 / n as f64, radius_m, spins[i]))
                .collect::<Vec<_>>()
        };
        match self {
            // M1 front, M2 right, M3 back, M4 left.
            Frame::QuadPlus => ring(4, 0.0, r, &[N, P, N, P]),
            Frame::HexaX => ring(6, 30.0, r, &[P, N, P, N, P, N]),
            Frame::HexaXPpnnpn => ring(6, 30.0, r, &[P, P, N, N, P, N]),
            Frame::OctoX => ring(8, 22.5, OCTO_RADIUS_M, &[P, N, P, N, P, N, P, N]),
            Frame::Y6 => [60.0, 180.0, 300.0]
                .iter()
                .flat_map(|&a| {
                    [(-Y6_HALF_GAP_M, P), (Y6_HALF_GAP_M, N)].map(|(z_m, spin)| Place {
                        z_m,
                        ..flat(a, r, spin)
                    })
                })
                .collect(),
            // M1 front-right, M2 tail, M3 front-left.
            Frame::Tricopter => vec![flat(60.0, r, P), flat(180.0, r, P), flat(300.0, r, N)],
            Frame::HexaTilted => ring(6, 30.0, r, &[P, N, P, N, P, N])
                .into_iter()
                .enumerate()
                .map(|(i, p)| {
                    let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                    Place {
                        tilt_deg: tilt_about_arm_deg(p.azimuth_deg, sign * HEXA_TILT_DEG),
                        ..p
                    }
                })
                .collect(),
            Frame::QuadCgAft => unreachable!("built from the paper's preset"),
        }
    }

    /// The frame's vehicle with `propeller` on every motor.
    pub fn vehicle(self, propeller: &Propeller) -> Vehicle {
        if self == Frame::QuadCgAft {
            let mut v = Preset::Normal.vehicle(propeller);
            for m in &mut v.motors {
                // Positions are from the centre of gravity: the frame sits forward of it.
                m.position_body_m.x += CG_AFT_M;
            }
            return v;
        }
        let places = self.places();
        let n = places.len() as f64;
        let radius_m = places.iter().map(|p| p.radius_m).fold(0.0, f64::max);
        // The paper's inertia, scaled with the motor count and the radius squared.
        let scale = n / 4.0 * (radius_m / PAPER_RADIUS_M).powi(2);
        let motors = places
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let a = p.azimuth_deg.to_radians();
                Motor {
                    position_body_m: DVec3::new(
                        tidy(p.radius_m * a.cos()),
                        tidy(p.radius_m * a.sin()),
                        p.z_m,
                    ),
                    tilt_x_rad: p.tilt_deg[0].to_radians(),
                    tilt_y_rad: p.tilt_deg[1].to_radians(),
                    spin: p.spin,
                    propeller: propeller.clone(),
                    state: MotorState::Working,
                    servo: (self == Frame::Tricopter && i == 1).then_some(Servo::BetaX),
                }
            })
            .collect();
        Vehicle {
            mass_kg: tidy(MASS_PER_MOTOR_KG * n),
            inertia_kg_m2: DVec3::from_array(INERTIA_KG_M2.map(|i| tidy(i * scale))),
            rotor_inertia_kg_m2: ROTOR_INERTIA_KG_M2,
            motors,
            options: Options::default(),
        }
    }

    /// Whether the paper's manoeuvres (rpm pulses on M1..M4 in the paper's
    /// order) mean on it what they mean on the paper's quad.
    pub fn has_paper_layout(self) -> bool {
        self == Frame::QuadCgAft
    }
}

/// Any built-in vehicle: one of the paper's presets or a frame beyond it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VehiclePreset {
    Paper(Preset),
    Frame(Frame),
}

impl VehiclePreset {
    /// Every built-in vehicle, the paper's first.
    pub fn all() -> Vec<VehiclePreset> {
        Preset::ALL
            .into_iter()
            .map(VehiclePreset::Paper)
            .chain(Frame::ALL.into_iter().map(VehiclePreset::Frame))
            .collect()
    }

    pub fn key(self) -> &'static str {
        match self {
            VehiclePreset::Paper(p) => p.key(),
            VehiclePreset::Frame(f) => Named::key(f),
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            VehiclePreset::Paper(p) => p.label(),
            VehiclePreset::Frame(f) => f.label(),
        }
    }

    pub fn vehicle(self, propeller: &Propeller) -> Vehicle {
        match self {
            VehiclePreset::Paper(p) => p.vehicle(propeller),
            VehiclePreset::Frame(f) => f.vehicle(propeller),
        }
    }

    /// The paper's preset, if it is one.
    pub fn paper(self) -> Option<Preset> {
        match self {
            VehiclePreset::Paper(p) => Some(p),
            VehiclePreset::Frame(_) => None,
        }
    }
}

impl std::str::FromStr for VehiclePreset {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Ok(p) = s.parse::<Preset>() {
            return Ok(VehiclePreset::Paper(p));
        }
        if let Ok(f) = s.parse::<Frame>() {
            return Ok(VehiclePreset::Frame(f));
        }
        let keys: Vec<&str> = VehiclePreset::all().iter().map(|p| p.key()).collect();
        Err(format!(
            "unknown preset \"{s}\"; expected one of {}",
            keys.join(", ")
        ))
    }
}

impl std::fmt::Display for VehiclePreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl serde::Serialize for VehiclePreset {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.key())
    }
}

impl<'de> serde::Deserialize<'de> for VehiclePreset {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = std::borrow::Cow::<'de, str>::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}
