//! Control effectiveness against hand calculation, and the tilt sweep's
//! trends. For an untilted motor d = (0, 0, -1), so its column is
//! `[0, 0, -1; r x d - s k d] = [0, 0, -1; -r_y, r_x, s k]` with
//! `k = CP D / (2 pi CT)` at its speed.

use tiltlab::physics::effectiveness::{authority, matrix};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::trim::trim;
use tiltlab::physics::Environment;
use tiltlab::studies::sweep::tilt_sweep;

#[test]
fn normal_quad_matrix_matches_the_hand_calculation() {
    let v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let rpm = [5000.0, 5000.0, 5000.0, 5000.0];
    let a = matrix(&v, &rpm);
    // Static CT, CP at 5000 rpm from the file: 0.1150, 0.0453.
    let k = 0.0453 * 0.2286 / (std::f64::consts::TAU * 0.1150);
    let want = [
        // M1 (+0.2, +0.2) cw, M2 (-0.2, -0.2) cw, M3 (+0.2, -0.2) ccw, M4 (-0.2, +0.2) ccw
        [0.0, 0.0, -1.0, -0.2, 0.2, -k],
        [0.0, 0.0, -1.0, 0.2, -0.2, -k],
        [0.0, 0.0, -1.0, 0.2, 0.2, k],
        [0.0, 0.0, -1.0, -0.2, -0.2, k],
    ];
    for (i, col) in want.iter().enumerate() {
        for (r, w) in col.iter().enumerate() {
            assert!(
                (a[(r, i)] - w).abs() < 1e-12,
                "row {r} motor {}: {} vs {w}",
                i + 1,
                a[(r, i)]
            );
        }
    }
}

#[test]
fn normal_quad_authority_is_symmetric_and_full_rank() {
    let v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let env = Environment::default();
    let t = trim(&v, &env).unwrap();
    let a = authority(&v, env.air_density_kg_m3, &t.rpm, 10000.0);
    assert_eq!(a.rank, 4);
    assert!(a.uncontrollable.is_empty());
    assert!(
        (a.moment_n_m.roll - a.moment_n_m.pitch).abs() < 1e-9 * a.moment_n_m.roll,
        "{a:?}"
    );
    // Roll: +dF on the left pair, -dF on the right, dF limited by the trim
    // thrust (down to zero): 4 * 0.2 m * F_trim = 0.8 * m g / 4.
    let f_trim = 1.2 * 9.81 / 4.0;
    assert!((a.moment_n_m.roll - 0.8 * f_trim).abs() < 1e-6, "{a:?}");
    // Yaw: k * 4 * F_trim.
    let c = v.motors[0].propeller.static_coefficients(t.rpm[0]);
    let k = c.cp * 0.2286 / (std::f64::consts::TAU * c.ct);
    assert!(
        (a.moment_n_m.yaw - 4.0 * k * f_trim).abs() < 1e-6 * a.moment_n_m.yaw,
        "{a:?}"
    );
}

#[test]
fn collinear_motors_leave_an_axis_uncontrollable() {
    let mut v = Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    for m in &mut v.motors {
        m.position_body_m.y = 0.0; // all on the x axis: no roll moment from thrust
        m.spin = tiltlab::physics::Spin::Cw;
    }
    let a = authority(&v, 1.225, &[5000.0; 4], 10000.0);
    assert!(a.rank < 4, "{a:?}");
    assert!(!a.uncontrollable.is_empty());
}

#[test]
fn vtail_yaw_authority_grows_with_tilt_and_costs_hover_power() {
    let tilts: Vec<f64> = (0..=9).map(|k| k as f64 * 5.0).collect();
    let pts: Vec<_> = tilt_sweep(Preset::VTail, &tilts, 10000.0, 2)
        .into_iter()
        .map(|p| p.unwrap())
        .collect();
    for w in pts.windows(2) {
        assert!(
            w[1].yaw_authority_n_m > w[0].yaw_authority_n_m,
            "{} -> {}",
            w[0].yaw_authority_n_m,
            w[1].yaw_authority_n_m
        );
        assert!(w[1].hover_power_w > w[0].hover_power_w - 1e-9);
    }
    // The same sweep on one thread gives the same numbers.
    let one: Vec<_> = tilt_sweep(Preset::VTail, &tilts, 10000.0, 1)
        .into_iter()
        .map(|p| p.unwrap())
        .collect();
    assert_eq!(one, pts);
}
