//! Control effectiveness: how each motor's thrust change moves the body wrench.
//!
//! At an operating point (J = 0, the given speeds) motor i contributes
//! `F_i d_i` of force and `F_i (r_i x d_i) - s_i k_i F_i d_i` of moment, with
//! `k_i = CP_i D / (2 pi CT_i)` the torque-to-thrust ratio (eq. 17). Column i
//! of the 6 x N effectiveness matrix is therefore `[d_i; r_i x d_i - s_i k_i d_i]`
//! (force rows Fx, Fy, Fz, then moment rows L, M, N, all body axes).

use nalgebra::DMatrix;

use crate::physics::vehicle::Vehicle;

/// The 6 x N effectiveness matrix (N per N of thrust; N m per N) at speeds `rpm`.
pub fn matrix(vehicle: &Vehicle, rpm: &[f64]) -> DMatrix<f64> {
    let n = vehicle.motors.len();
    let mut a = DMatrix::zeros(6, n);
    for (i, m) in vehicle.motors.iter().enumerate() {
        let c = m
            .propeller
            .static_coefficients(rpm.get(i).copied().unwrap_or(0.0));
        let k = c.cp * m.propeller.diameter_m / (std::f64::consts::TAU * c.ct);
        let d = m.thrust_dir_body();
        let moment = m.position_body_m.cross(d) - m.spin.sign() * k * d;
        for r in 0..3 {
            a[(r, i)] = d[r];
            a[(r + 3, i)] = moment[r];
        }
    }
    a
}
