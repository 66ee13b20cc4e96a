//! Available control authority index (ACAI): can the motors still hold a
//! hover, and with how much to spare?
//!
//! Du, Quan, Yang and Cai, "Controllability Analysis for Multirotor Helicopter
//! Rotor Degradation and Failure", Journal of Guidance, Control, and Dynamics
//! 38(5), 2015. With each working motor's thrust `f_i` within `[0, f_max,i]`,
//! the attainable controls `u = (T, L, M, N)` (total upward thrust, N; roll,
//! pitch and yaw moment, N m) form the zonotope `Omega = sum_i b_i [0, f_max,i]`,
//! `b_i` being motor i's column of the control effectiveness per N of thrust
//! (upward component `-d_z` and the moment `r x d - s k d` of
//! [`effectiveness::column`]). ACAI is the signed distance from the hover point
//! `u_g = (m g, 0, 0, 0)` to the boundary of `Omega`: positive inside, zero on
//! the boundary, minus the distance to `Omega` outside. A set of rank below 4
//! has no interior, so a hover point in it has ACAI 0 (the paper's
//! convention: every point of a flat set is a boundary point). The vehicle is
//! controllable at hover when ACAI > 0.
//!
//! Exact computation: in 4-D every facet of a zonotope is normal to three
//! independent generators, so for each triple the generalised cross product
//! gives a normal `n`, the support `sum_i max(0, n.g_i)` and
//! `sum_i min(0, n.g_i)` the two parallel facet offsets, and inside the set the
//! distance to the boundary is the least facet margin. Outside it (or in a
//! flat set) the distance is that to the nearest point of `Omega`, a
//! box-constrained least-squares problem solved by coordinate descent.

use glam::DVec3;
use nalgebra::DMatrix;

use crate::effectiveness;
use crate::error::{finite, positive, ModelError};
use crate::trim::rpm_for_static_thrust;
use crate::vehicle::{Environment, Spin, Vehicle};

/// A point of control space: (upward thrust N, roll L, pitch M, yaw N moment N m).
pub type Control = [f64; 4];

/// One rotor as ACAI sees it (the explicit description, independent of any
/// propeller model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotor {
    /// Hub position in the body frame (FRD), m.
    pub position_body_m: DVec3,
    /// Thrust direction in the body frame (normalised here).
    pub thrust_dir_body: DVec3,
    pub spin: Spin,
    /// Drag torque per thrust `k = Q / T`, m.
    pub torque_to_thrust_m: f64,
    /// The largest thrust, N (the smallest is 0).
    pub max_thrust_n: f64,
    /// A failed rotor makes no thrust: it adds nothing to the set.
    pub working: bool,
}

impl Rotor {
    /// Its control per N of thrust: `(-d_z, r x d - s k d)`.
    pub fn generator(&self) -> Control {
        let d = self.thrust_dir_body / self.thrust_dir_body.length();
        let (f, m) = effectiveness::column(
            self.position_body_m,
            d,
            self.spin.sign(),
            self.torque_to_thrust_m,
        );
        [-f.z, m.x, m.y, m.z]
    }
}

/// A pair of parallel supporting hyperplanes `lower <= n.u <= upper`, `n` unit.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Facet {
    normal: Control,
    upper: f64,
    lower: f64,
}

/// The attainable set `Omega`: a zonotope in (T, L, M, N).
#[derive(Clone, Debug, PartialEq)]
pub struct AttainableSet {
    /// The segments `b_i f_max,i` of the working rotors with a non-zero thrust range.
    pub segments: Vec<Control>,
    /// Dimension of the set (rank of the segments), 0 to 4.
    pub rank: usize,
    facets: Vec<Facet>,
    /// Sum of the segments' lengths: the scale for tolerances.
    scale: f64,
}

/// The index and what it says.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Acai {
    /// Signed distance from the hover point to the boundary (N and N m mixed, as in the paper).
    pub acai: f64,
    /// ACAI > 0: every direction of control has some authority left at hover.
    pub controllable: bool,
    /// Rank of the attainable set (4 for a set with an interior).
    pub rank: usize,
    /// Unit direction (T, L, M, N) of least authority: the outward normal of
    /// the nearest facet inside, the way from the set to the hover point
    /// outside; `None` when there is none to give (no working motor).
    pub weakest_direction: Option<Control>,
    /// The hover point `(m g, 0, 0, 0)`.
    pub hover: Control,
}

fn dot(a: &Control, b: &Control) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &Control) -> f64 {
    dot(a, a).sqrt()
}

fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// The generalised cross product of three vectors of R^4 (orthogonal to all three).
fn cross4(a: &Control, b: &Control, c: &Control) -> Control {
    let minor = |skip: usize| {
        let rows: Vec<usize> = (0..4).filter(|r| *r != skip).collect();
        det3([
            [a[rows[0]], b[rows[0]], c[rows[0]]],
            [a[rows[1]], b[rows[1]], c[rows[1]]],
            [a[rows[2]], b[rows[2]], c[rows[2]]],
        ])
    };
    [minor(0), -minor(1), minor(2), -minor(3)]
}

impl AttainableSet {
    /// The set of `rotors`, each checked (`rotors[i].max_thrust_n`, ...).
    pub fn new(rotors: &[Rotor]) -> Result<Self, ModelError> {
        let mut segments = Vec::new();
        for (i, r) in rotors.iter().enumerate() {
            for (k, v) in r.position_body_m.to_array().iter().enumerate() {
                finite(|| format!("rotors[{i}].position_body_m[{k}]"), *v)?;
            }
            let len = r.thrust_dir_body.length();
            if !(len.is_finite() && len > 0.0) {
                return Err(ModelError::invalid(
                    format!("rotors[{i}].thrust_dir_body"),
                    "must be a finite, non-zero vector",
                ));
            }
            finite(
                || format!("rotors[{i}].torque_to_thrust_m"),
                r.torque_to_thrust_m,
            )?;
            let f_max = finite(|| format!("rotors[{i}].max_thrust_n"), r.max_thrust_n)?;
            if f_max < 0.0 {
                return Err(ModelError::invalid(
                    format!("rotors[{i}].max_thrust_n"),
                    format!("must not be negative, got {f_max}"),
                ));
            }
            if r.working && f_max > 0.0 {
                segments.push(r.generator().map(|x| x * f_max));
            }
        }
        Ok(Self::from_segments(segments))
    }

    fn from_segments(segments: Vec<Control>) -> Self {
        let scale = segments.iter().map(norm).sum::<f64>();
        let rank = if segments.is_empty() {
            0
        } else {
            let m = DMatrix::from_fn(4, segments.len(), |r, c| segments[c][r]);
            effectiveness::pseudo_inverse_wide(&m).1
        };
        let mut facets = Vec::new();
        let n = segments.len();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let c = cross4(&segments[i], &segments[j], &segments[k]);
                    let len = norm(&c);
                    let size = norm(&segments[i]) * norm(&segments[j]) * norm(&segments[k]);
                    // Dependent triples span no facet (any direction would still bound the set).
                    if !(len > 1e-12 * size) {
                        continue;
                    }
                    let normal = c.map(|x| x / len);
                    let (mut upper, mut lower) = (0.0, 0.0);
                    for g in &segments {
                        let p = dot(&normal, g);
                        if p > 0.0 {
                            upper += p;
                        } else {
                            lower += p;
                        }
                    }
                    facets.push(Facet {
                        normal,
                        upper,
                        lower,
                    });
                }
            }
        }
        Self {
            segments,
            rank,
            facets,
            scale,
        }
    }

    /// The least facet margin at `u` and its outward normal (rank-4 sets only).
    fn least_margin(&self, u: &Control) -> Option<(f64, Control)> {
        let mut best: Option<(f64, Control)> = None;
        for f in &self.facets {
            let p = dot(&f.normal, u);
            for (margin, dir) in [(f.upper - p, f.normal), (p - f.lower, f.normal.map(|x| -x))] {
                if best.is_none_or(|(b, _)| margin < b) {
                    best = Some((margin, dir));
                }
            }
        }
        best
    }

    /// The point of the set nearest to `u` (coordinate descent on the thrust fractions).
    pub fn nearest_point(&self, u: &Control) -> Control {
        let m = self.segments.len();
        let mut w = vec![0.5; m];
        let mut y = [0.0; 4];
        for g in &self.segments {
            for r in 0..4 {
                y[r] += 0.5 * g[r];
            }
        }
        let len2: Vec<f64> = self.segments.iter().map(|g| dot(g, g)).collect();
        for _ in 0..200_000 {
            let mut moved = 0.0_f64;
            for i in 0..m {
                let g = &self.segments[i];
                let resid = [y[0] - u[0], y[1] - u[1], y[2] - u[2], y[3] - u[3]];
                let next = (w[i] - dot(g, &resid) / len2[i]).clamp(0.0, 1.0);
                let step = next - w[i];
                if step != 0.0 {
                    for r in 0..4 {
                        y[r] += step * g[r];
                    }
                    w[i] = next;
                    moved = moved.max(step.abs());
                }
            }
            if moved <= 1e-15 {
                break;
            }
        }
        y
    }

    /// Signed distance from `u` to the boundary (positive inside) and the
    /// direction of least authority (see [`Acai::weakest_direction`]).
    pub fn signed_distance(&self, u: &Control) -> (f64, Option<Control>) {
        let tol = 1e-12 * self.scale.max(norm(u)).max(1.0);
        let facet = if self.rank == 4 {
            self.least_margin(u)
        } else {
            None
        };
        if let Some((margin, dir)) = facet {
            if margin > tol {
                return (margin, Some(dir));
            }
        }
        let p = self.nearest_point(u);
        let away = [u[0] - p[0], u[1] - p[1], u[2] - p[2], u[3] - p[3]];
        let dist = norm(&away);
        if dist > tol {
            return (-dist, Some(away.map(|x| x / dist)));
        }
        // On the boundary, or inside a flat set.
        let dir = match facet {
            Some((_, dir)) => Some(dir),
            None => self.flat_normal(),
        };
        (0.0, dir)
    }

    /// A unit direction orthogonal to every segment (sets of rank below 4).
    fn flat_normal(&self) -> Option<Control> {
        if self.segments.is_empty() {
            return None;
        }
        let m = DMatrix::from_fn(4, self.segments.len(), |r, c| self.segments[c][r]);
        // The eigenvector of the least eigenvalue of the segments' Gram matrix.
        let eig = nalgebra::SymmetricEigen::new(&m * m.transpose());
        let k = eig.eigenvalues.imin();
        let v = eig.eigenvectors.column(k);
        Some([v[0], v[1], v[2], v[3]])
    }

    /// The index at hover point `hover`.
    pub fn acai(&self, hover: Control) -> Acai {
        let (acai, weakest_direction) = self.signed_distance(&hover);
        Acai {
            acai,
            controllable: acai > 0.0,
            rank: self.rank,
            weakest_direction,
            hover,
        }
    }

    /// The roll-pitch moments attainable at upward thrust `thrust_n` and yaw
    /// moment `yaw_n_m`: the slice of the set by that plane, a convex polygon
    /// of (L, M) vertices in N m, counter-clockwise. Empty when the plane
    /// misses the set or the set has no interior (rank below 4).
    pub fn roll_pitch_slice(&self, thrust_n: f64, yaw_n_m: f64) -> Vec<[f64; 2]> {
        if self.rank < 4 {
            return Vec::new();
        }
        let r = self.scale + 1.0;
        let mut poly = vec![[-r, -r], [r, -r], [r, r], [-r, r]];
        let tol = 1e-12 * self.scale.max(1.0);
        for f in &self.facets {
            let [nt, nl, nm, nn] = f.normal;
            let fixed = nt * thrust_n + nn * yaw_n_m;
            for (a, b, c) in [(nl, nm, f.upper - fixed), (-nl, -nm, fixed - f.lower)] {
                if a.hypot(b) <= 1e-12 {
                    if c < -tol {
                        return Vec::new();
                    }
                    continue;
                }
                poly = clip(&poly, a, b, c);
                if poly.is_empty() {
                    return poly;
                }
            }
        }
        poly.dedup_by(|p, q| (p[0] - q[0]).hypot(p[1] - q[1]) <= tol);
        if poly.len() > 1
            && (poly[0][0] - poly[poly.len() - 1][0]).hypot(poly[0][1] - poly[poly.len() - 1][1])
                <= tol
        {
            poly.pop();
        }
        poly
    }
}

/// Sutherland-Hodgman: the part of polygon `poly` with `a x + b y <= c`.
fn clip(poly: &[[f64; 2]], a: f64, b: f64, c: f64) -> Vec<[f64; 2]> {
    let side = |p: &[f64; 2]| a * p[0] + b * p[1] - c;
    let mut out = Vec::with_capacity(poly.len() + 1);
    for (k, p) in poly.iter().enumerate() {
        let q = &poly[(k + 1) % poly.len()];
        let (sp, sq) = (side(p), side(q));
        if sp <= 0.0 {
            out.push(*p);
        }
        if (sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0) {
            let t = sp / (sp - sq);
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}

/// The hover point `(m g, 0, 0, 0)` of a vehicle, less what its stuck
/// motors make at their held speed: what the working motors must supply.
pub fn hover_point(vehicle: &Vehicle, env: &Environment) -> Control {
    let mut u = [vehicle.mass_kg * env.gravity_m_s2, 0.0, 0.0, 0.0];
    let rho = env.air_density_kg_m3;
    for m in &vehicle.motors {
        if let crate::vehicle::MotorState::Stuck { rpm } = m.state {
            let held = Rotor {
                position_body_m: m.position_body_m,
                thrust_dir_body: m.thrust_dir_body(),
                spin: m.spin,
                torque_to_thrust_m: m.propeller.torque_to_thrust_m(rpm),
                max_thrust_n: 0.0,
                working: false,
            };
            let thrust_n = m.propeller.static_thrust_n(rho, rpm);
            for (x, g) in u.iter_mut().zip(held.generator()) {
                *x -= thrust_n * g;
            }
        }
    }
    u
}

/// The rotors of `vehicle`: thrust limit = static thrust at `max_rpm`,
/// torque-to-thrust ratio at the speed where the working motors share the
/// weight equally; `working[i]` false for a motor taken out for the
/// analysis (a motor failed or stuck in the vehicle is out as well).
pub fn rotors_of(
    vehicle: &Vehicle,
    env: &Environment,
    max_rpm: f64,
    working: &[bool],
) -> Result<Vec<Rotor>, ModelError> {
    vehicle.validate()?;
    env.validate()?;
    positive("max_rpm", max_rpm)?;
    if working.len() != vehicle.motors.len() {
        return Err(ModelError::invalid(
            "working",
            format!(
                "needs one entry per motor ({}), got {}",
                vehicle.motors.len(),
                working.len()
            ),
        ));
    }
    let rho = env.air_density_kg_m3;
    let n_working = working
        .iter()
        .zip(&vehicle.motors)
        .filter(|(w, m)| **w && m.state.is_working())
        .count()
        .max(1);
    let share_n = vehicle.mass_kg * env.gravity_m_s2 / n_working as f64;
    Ok(vehicle
        .motors
        .iter()
        .zip(working)
        .map(|(m, w)| {
            let hover_rpm = rpm_for_static_thrust(&m.propeller, rho, share_n);
            Rotor {
                position_body_m: m.position_body_m,
                thrust_dir_body: m.thrust_dir_body(),
                spin: m.spin,
                torque_to_thrust_m: m.propeller.torque_to_thrust_m(hover_rpm),
                max_thrust_n: m.propeller.static_thrust_n(rho, max_rpm),
                working: *w && m.state.is_working(),
            }
        })
        .collect())
}

/// The attainable set of `vehicle` (see [`rotors_of`]).
pub fn attainable_set_of(
    vehicle: &Vehicle,
    env: &Environment,
    max_rpm: f64,
    working: &[bool],
) -> Result<AttainableSet, ModelError> {
    AttainableSet::new(&rotors_of(vehicle, env, max_rpm, working)?)
}

/// ACAI of `vehicle` at hover with motors `working` limited to `max_rpm`.
pub fn acai_of(
    vehicle: &Vehicle,
    env: &Environment,
    max_rpm: f64,
    working: &[bool],
) -> Result<Acai, ModelError> {
    Ok(attainable_set_of(vehicle, env, max_rpm, working)?.acai(hover_point(vehicle, env)))
}
