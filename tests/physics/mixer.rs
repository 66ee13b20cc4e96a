//! The mixer (issue 10, section 2): no moment at hover thrust gives the trim;
//! a small moment is met to first order by the full model; a large one
//! saturates, and `fraction` is where the straight line from trim meets the
//! limits in the linearisation.

use glam::DVec3;
use nalgebra::DVector;
use tiltlab::physics::effectiveness::allocation;
use tiltlab::physics::mixer::{mix, MixRequest};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::trim::trim;
use tiltlab::physics::{Environment, ModelError};

fn apc() -> tiltlab::physics::Propeller {
    tiltlab::formats::propeller_csv::apc_9x45mr()
}

fn request(l: f64, m: f64, n: f64) -> MixRequest {
    MixRequest {
        moment_body_n_m: DVec3::new(l, m, n),
        thrust_n: None,
        max_rpm: 10_000.0,
    }
}

#[test]
fn no_moment_at_hover_thrust_gives_the_trim() {
    let env = Environment::default();
    for preset in Preset::ALL {
        let v = preset.vehicle(&apc());
        let t = trim(&v, &env).unwrap();
        let m = mix(&v, &env, &t.rpm, &request(0.0, 0.0, 0.0)).unwrap();
        for (a, b) in m.rpm.iter().zip(&t.rpm) {
            assert!((a - b).abs() < 1e-9 * b, "{preset}: {a} vs trim {b}");
        }
        assert_eq!(m.fraction, 1.0);
        assert!(m.saturated.iter().all(|s| !s));
        assert!(
            m.moment_body_n_m.length() < 1e-8,
            "{preset}: {}",
            m.moment_body_n_m
        );
        let weight = v.mass_kg * env.gravity_m_s2;
        assert!((-m.force_body_n.z - weight).abs() < 1e-8 * weight);
        assert_eq!(m.requested_thrust_n, weight);
    }
}

/// A 0.01 N m request is met within `tol` (relative) by the full model, for
/// every preset, axis and sign.
fn check_small(prop: &tiltlab::physics::Propeller, tol: f64) -> f64 {
    let env = Environment::default();
    let mut worst: f64 = 0.0;
    for preset in Preset::ALL {
        let v = preset.vehicle(prop);
        let t = trim(&v, &env).unwrap();
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut want = DVec3::ZERO;
                want[axis] = 0.01 * sign;
                let m = mix(&v, &env, &t.rpm, &request(want.x, want.y, want.z)).unwrap();
                let err = (m.moment_body_n_m - want).length() / 0.01;
                worst = worst.max(err);
                assert!(
                    err < tol,
                    "{preset} axis {axis}: got {} for {want}",
                    m.moment_body_n_m
                );
                assert_eq!(m.fraction, 1.0);
                assert_eq!(m.rpm, m.fitted_rpm);
                // The total thrust stays the weight to first order.
                let weight = v.mass_kg * env.gravity_m_s2;
                assert!((-m.force_body_n.z - weight).abs() < 1e-3 * weight);
            }
        }
    }
    worst
}

#[test]
fn small_moments_are_met_to_first_order() {
    // Constant coefficients: the linearisation is exact to first order, the
    // rest is second order in the speed change.
    let worst_constant = check_small(&crate::common::constant_prop(), 2e-3);
    // The APC table's torque-to-thrust ratio k = CP D / (2 pi CT) changes
    // with rpm, which the effectiveness matrix (k held at trim, as the
    // controller's) leaves out: the yaw of a drag-torque-only quad comes out
    // about 4 % short. Still a few per cent.
    let worst_table = check_small(&tiltlab::formats::propeller_csv::apc_9x45mr(), 0.05);
    assert!(worst_constant < worst_table);
}

#[test]
fn more_thrust_scales_the_trim() {
    let env = Environment::default();
    let v = Preset::VTail.vehicle(&apc());
    let t = trim(&v, &env).unwrap();
    let weight = v.mass_kg * env.gravity_m_s2;
    let req = MixRequest {
        thrust_n: Some(1.2 * weight),
        ..request(0.0, 0.0, 0.0)
    };
    let m = mix(&v, &env, &t.rpm, &req).unwrap();
    for (f, f0) in m.thrust_n.iter().zip(&t.thrust_n) {
        assert!((f - 1.2 * f0).abs() < 1e-8, "{f} vs 1.2 x {f0}");
    }
    assert!((-m.force_body_n.z - 1.2 * weight).abs() < 1e-8 * weight);
    // The trim's drag torques and levers still cancel to first order.
    assert!(m.moment_body_n_m.length() < 2e-3, "{}", m.moment_body_n_m);
}

#[test]
fn a_huge_request_saturates_and_fraction_is_where_it_meets_the_limits() {
    let env = Environment::default();
    let prop = apc();
    for preset in Preset::ALL {
        let v = preset.vehicle(&prop);
        let t = trim(&v, &env).unwrap();
        let want = [0.3, -0.4, 2.0];
        let m = mix(&v, &env, &t.rpm, &request(want[0], want[1], want[2])).unwrap();
        assert!(
            m.fraction > 0.0 && m.fraction < 1.0,
            "{preset}: {}",
            m.fraction
        );
        assert!(
            m.saturated.iter().any(|s| *s),
            "{preset}: {:?}",
            m.saturated
        );
        for (i, (&r, &sat)) in m.rpm.iter().zip(&m.saturated).enumerate() {
            assert!((0.0..=10_000.0).contains(&r), "motor {i}: {r}");
            if sat {
                assert!(
                    r == 0.0 || (r - 10_000.0).abs() < 1e-6,
                    "motor {i} saturated at {r}"
                );
            }
        }
        // At the fitted speeds one motor sits on a limit and the linearised
        // wrench change is fraction x the request (no change of Fz).
        let f_max = prop.static_thrust_n(env.air_density_kg_m3, 10_000.0);
        let f_fit: Vec<f64> = m
            .fitted_rpm
            .iter()
            .map(|r| prop.static_thrust_n(env.air_density_kg_m3, *r))
            .collect();
        assert!(
            f_fit
                .iter()
                .any(|f| *f < 1e-9 || (f - f_max).abs() < 1e-9 * f_max),
            "{preset}: {f_fit:?}"
        );
        let alloc = allocation(&v, &t.rpm);
        let df = DVector::from_iterator(4, f_fit.iter().zip(&t.thrust_n).map(|(a, b)| a - b));
        let dw = &alloc.control * df;
        let target = [0.0, want[0], want[1], want[2]];
        for k in 0..4 {
            assert!(
                (dw[k] - m.fraction * target[k]).abs() < 1e-6,
                "{preset} row {k}: {} vs {}",
                dw[k],
                m.fraction * target[k]
            );
        }
    }
}

#[test]
fn bad_requests_name_the_field() {
    let env = Environment::default();
    let v = Preset::Normal.vehicle(&apc());
    let t = trim(&v, &env).unwrap();
    let field = |r: Result<_, ModelError>| match r {
        Err(ModelError::Invalid { field, .. }) => field,
        other => panic!("expected an Invalid error, got {other:?}"),
    };
    assert_eq!(
        field(mix(&v, &env, &t.rpm, &request(f64::NAN, 0.0, 0.0))),
        "mix.moment_n_m[0]"
    );
    let low = MixRequest {
        max_rpm: 3000.0,
        ..request(0.0, 0.0, 0.0)
    };
    assert_eq!(field(mix(&v, &env, &t.rpm, &low)), "mix.max_rpm");
    let neg = MixRequest {
        thrust_n: Some(-1.0),
        ..request(0.0, 0.0, 0.0)
    };
    assert_eq!(field(mix(&v, &env, &t.rpm, &neg)), "mix.thrust_n");
    assert_eq!(
        field(mix(&v, &env, &t.rpm[..3], &request(0.0, 0.0, 0.0))),
        "mix.trim_rpm"
    );
}
