//! Control effectiveness: how each motor's thrust change moves the body wrench.
//!
//! At an operating point (J = 0, the given speeds) motor i contributes
//! `F_i d_i` of force and `F_i (r_i x d_i) - s_i k_i F_i d_i` of moment, with
//! `k_i = CP_i D / (2 pi CT_i)` the torque-to-thrust ratio (eq. 17). Column i
//! of the 6 x N effectiveness matrix is therefore `[d_i; r_i x d_i - s_i k_i d_i]`
//! (force rows Fx, Fy, Fz, then moment rows L, M, N, all body axes).

use glam::DVec3;
use nalgebra::DMatrix;

use crate::axes::{Axis, PerAxis};
use crate::vehicle::Vehicle;

/// The 6 x N effectiveness matrix (N per N of thrust; N m per N) at speeds `rpm`.
/// A failed or stuck motor's column is zero: its command moves nothing, so
/// every allocation built on this matrix spreads the work over the working motors.
pub fn matrix(vehicle: &Vehicle, rpm: &[f64]) -> DMatrix<f64> {
    let n = vehicle.motors.len();
    let mut a = DMatrix::zeros(6, n);
    for (i, m) in vehicle.motors.iter().enumerate() {
        if !m.state.is_working() {
            continue;
        }
        let k = m
            .propeller
            .torque_to_thrust_m(rpm.get(i).copied().unwrap_or(0.0));
        let (d, moment) = column(m.position_body_m, m.thrust_dir_body(), m.spin.sign(), k);
        for r in 0..3 {
            a[(r, i)] = d[r];
            a[(r + 3, i)] = moment[r];
        }
    }
    a
}

/// One motor's column of the effectiveness matrix, per N of thrust: the
/// force `d` and the moment `r x d - s k d` (N m per N), for a motor at
/// `position_body_m` with unit thrust direction `thrust_dir_body`, spin sign
/// `s` and torque-to-thrust ratio `k` (m).
pub fn column(
    position_body_m: DVec3,
    thrust_dir_body: DVec3,
    spin_sign: f64,
    torque_to_thrust_m: f64,
) -> (DVec3, DVec3) {
    let d = thrust_dir_body;
    (
        d,
        position_body_m.cross(d) - spin_sign * torque_to_thrust_m * d,
    )
}

/// Control authority of a geometry at its trim.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Authority {
    /// The largest roll, pitch and yaw moment (N m) the motors can add in
    /// both directions while holding the vertical force and the other two
    /// moments, each motor between 0 and `max_rpm` (see [`authority`]).
    pub moment_n_m: PerAxis<f64>,
    /// Rank of the 4 x N block [Fz; L; M; N] of the effectiveness matrix.
    pub rank: usize,
    /// Axes the motors cannot move independently (empty when rank is 4).
    pub uncontrollable: Vec<Axis>,
}

/// Rows Fz, L, M, N of the effectiveness matrix.
const CONTROL_ROWS: [usize; 4] = [2, 3, 4, 5];

/// The pseudo-inverse allocation at an operating point: thrust changes from
/// a wanted change of [Fz; L; M; N] (see [`allocation`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    /// The 4 x N block [Fz; L; M; N] of the effectiveness matrix.
    pub control: DMatrix<f64>,
    /// Its pseudo-inverse, N x 4: column 0 per N of Fz, columns 1..3 per N m of L, M, N.
    pub pinv: DMatrix<f64>,
    /// Rank of `control`.
    pub rank: usize,
    /// Axes whose unit moment the allocation cannot make on its own.
    pub uncontrollable: Vec<Axis>,
}

impl Allocation {
    /// The minimum-norm thrust change per motor that makes `moment_n_m` (L, M, N)
    /// and no change of Fz (exactly so where the axes are controllable), N.
    pub fn thrust_for_moment(&self, moment_n_m: [f64; 3]) -> Vec<f64> {
        let n = self.pinv.nrows();
        (0..n)
            .map(|i| (0..3).map(|k| self.pinv[(i, k + 1)] * moment_n_m[k]).sum())
            .collect()
    }
}

/// The allocation a pseudo-inverse controller uses at speeds `rpm`: the
/// pseudo-inverse of the [Fz; L; M; N] rows of [`matrix`] ([`pseudo_inverse_wide`]). An axis is uncontrollable when the
/// allocated thrusts for its unit moment miss any of the four targets by more
/// than 1e-6.
pub fn allocation(vehicle: &Vehicle, rpm: &[f64]) -> Allocation {
    let a = matrix(vehicle, rpm);
    let n = vehicle.motors.len();
    let c = DMatrix::from_fn(4, n, |r, k| a[(CONTROL_ROWS[r], k)]);
    // Not nalgebra's SVD: see pseudo_inverse_wide (a hexa's near-equal
    // roll and pitch singular values cost it 1e-2 there).
    let (pinv, rank) = pseudo_inverse_wide(&c);
    let achieved = &c * &pinv;
    let uncontrollable = Axis::ALL
        .into_iter()
        .filter(|axis| {
            let col = achieved.column(axis.index() + 1);
            (0..4).any(|r| {
                let want = if r == axis.index() + 1 { 1.0 } else { 0.0 };
                (col[r] - want).abs() > 1e-6
            })
        })
        .collect();
    Allocation {
        control: c,
        pinv,
        rank,
        uncontrollable,
    }
}

/// Authority about roll, pitch and yaw at speeds `trim_rpm`, with every motor
/// limited to thrusts between 0 and its thrust at `max_rpm` (static CT).
///
/// For each axis the thrust change is the minimum-norm one (pseudo-inverse of
/// the [Fz; L; M; N] block, [`allocation`]) that makes a unit moment about
/// that axis and none about the others or in Fz; it is scaled up until a
/// motor reaches a limit, in the positive and in the negative direction, and
/// the smaller of the two is the authority. This is the allocation a
/// pseudo-inverse controller uses.
pub fn authority(vehicle: &Vehicle, rho_kg_m3: f64, trim_rpm: &[f64], max_rpm: f64) -> Authority {
    let alloc = allocation(vehicle, trim_rpm);
    let n = vehicle.motors.len();
    let thrust = |m: &crate::vehicle::Motor, rpm: f64| m.propeller.static_thrust_n(rho_kg_m3, rpm);
    let f_trim: Vec<f64> = vehicle
        .motors
        .iter()
        .zip(trim_rpm)
        .map(|(m, r)| thrust(m, *r))
        .collect();
    let f_max: Vec<f64> = vehicle.motors.iter().map(|m| thrust(m, max_rpm)).collect();
    let mut moment_n_m = PerAxis::default();
    for axis in Axis::ALL {
        if alloc.uncontrollable.contains(&axis) {
            continue;
        }
        let mut unit = [0.0; 3];
        unit[axis.index()] = 1.0;
        let df = alloc.thrust_for_moment(unit);
        // Largest t >= 0 with 0 <= f_trim + t df <= f_max, and likewise for -df.
        let reach = |sign: f64| {
            (0..n).fold(f64::INFINITY, |t, i| {
                let d = sign * df[i];
                if d > 1e-15 {
                    t.min((f_max[i] - f_trim[i]) / d)
                } else if d < -1e-15 {
                    t.min(f_trim[i] / -d)
                } else {
                    t
                }
            })
        };
        moment_n_m[axis] = reach(1.0).min(reach(-1.0)).max(0.0);
    }
    Authority {
        moment_n_m,
        rank: alloc.rank,
        uncontrollable: alloc.uncontrollable,
    }
}

/// Pseudo-inverse and rank of a matrix with few rows (here 4), from the
/// symmetric eigen-decomposition of `C C^T`: `C^+ = C^T V diag(1/lambda) V^T`
/// over the eigenvalues above 1e-14 of the largest (singular values above
/// 1e-7 of the largest). nalgebra's SVD of a non-square matrix loses
/// accuracy when two singular values nearly coincide, as a hexacopter's roll
/// and pitch ones do (its pseudo-inverse was off by 1e-2 there).
pub fn pseudo_inverse_wide(c: &DMatrix<f64>) -> (DMatrix<f64>, usize) {
    let r = c.nrows();
    let eig = nalgebra::SymmetricEigen::new(c * c.transpose());
    let largest = eig.eigenvalues.iter().fold(0.0_f64, |m, l| m.max(*l));
    let mut inv = DMatrix::zeros(r, r);
    let mut rank = 0;
    for k in 0..r {
        let l = eig.eigenvalues[k];
        if l > 1e-14 * largest && l > 0.0 {
            rank += 1;
            let v = eig.eigenvectors.column(k);
            inv += (v * v.transpose()) / l;
        }
    }
    (c.transpose() * inv, rank)
}

/// Shaft power of all motors at speeds `rpm` at rest (J = 0), W: `CP rho n^3 D^5` each.
pub fn static_power_w(vehicle: &Vehicle, rho_kg_m3: f64, rpm: &[f64]) -> f64 {
    vehicle
        .motors
        .iter()
        .zip(rpm)
        .map(|(m, r)| {
            let n = r / 60.0;
            m.propeller.static_coefficients(*r).cp
                * rho_kg_m3
                * n
                * n
                * n
                * m.propeller.diameter_m.powi(5)
        })
        .sum()
}
