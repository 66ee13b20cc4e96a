//! ACAI (Du, Quan, Yang, Cai, JGCR 38(5) 2015): the paper's hexacopter
//! figures, invariance under renumbering and mirroring, failures.

use glam::DVec3;
use tiltlab::formats::propeller_csv::apc_9x45mr;
use tiltlab::physics::acai::{acai_of, attainable_set_of, AttainableSet, Rotor};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::{Environment, Spin, Vehicle};

/// The paper's example: hexa X, arm 0.275 m, 6.125 N per motor, k = 0.1 m, PNPNPN.
fn paper_hexa(working: [bool; 6]) -> Vec<Rotor> {
    (0..6)
        .map(|i| {
            let a = (30.0 + 60.0 * i as f64).to_radians();
            Rotor {
                position_body_m: DVec3::new(0.275 * a.cos(), 0.275 * a.sin(), 0.0),
                thrust_dir_body: DVec3::new(0.0, 0.0, -1.0),
                spin: if i % 2 == 0 { Spin::Ccw } else { Spin::Cw },
                torque_to_thrust_m: 0.1,
                max_thrust_n: 6.125,
                working: working[i],
            }
        })
        .collect()
}

const PAPER_HOVER: [f64; 4] = [1.535 * 9.8, 0.0, 0.0, 0.0];

#[test]
fn the_papers_hexacopter_has_acai_1_4861_and_0_with_any_motor_failed() {
    let set = AttainableSet::new(&paper_hexa([true; 6])).unwrap();
    let a = set.acai(PAPER_HOVER);
    assert_eq!(a.rank, 4);
    assert!((a.acai - 1.4861).abs() < 1e-4, "ACAI {}", a.acai);
    assert!(a.controllable);
    let dir = a.weakest_direction.unwrap();
    assert!((dir.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
    for failed in 0..6 {
        let mut working = [true; 6];
        working[failed] = false;
        let a = AttainableSet::new(&paper_hexa(working))
            .unwrap()
            .acai(PAPER_HOVER);
        assert_eq!(a.rank, 4, "motor {} out", failed + 1);
        assert!(
            a.acai.abs() < 1e-4,
            "motor {} out: ACAI {}",
            failed + 1,
            a.acai
        );
        assert!(!a.controllable, "motor {} out", failed + 1);
    }
}

#[test]
fn acai_is_the_least_support_margin_over_every_direction() {
    // Inside a convex set the distance to the boundary is the least of
    // h(xi) - xi.u over unit directions xi; the facets give it exactly, so
    // no direction may give less, and some facet direction gives it.
    let rotors = paper_hexa([true; 6]);
    let set = AttainableSet::new(&rotors).unwrap();
    let a = set.acai(PAPER_HOVER);
    let mut seed = 12345_u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let support = |xi: &[f64; 4]| -> f64 {
        set.segments
            .iter()
            .map(|g| (0..4).map(|r| xi[r] * g[r]).sum::<f64>().max(0.0))
            .sum()
    };
    for _ in 0..20_000 {
        let mut xi = [rnd(), rnd(), rnd(), rnd()];
        let n = xi.iter().map(|x| x * x).sum::<f64>().sqrt();
        for x in &mut xi {
            *x /= n;
        }
        let margin = support(&xi) - xi[0] * PAPER_HOVER[0];
        assert!(margin >= a.acai - 1e-12, "{margin} < {}", a.acai);
    }
    let w = a.weakest_direction.unwrap();
    assert!((support(&w) - w[0] * PAPER_HOVER[0] - a.acai).abs() < 1e-12);
}

#[test]
fn the_roll_pitch_slice_lies_on_the_boundary_and_contains_the_acai_disc() {
    let set = AttainableSet::new(&paper_hexa([true; 6])).unwrap();
    let a = set.acai(PAPER_HOVER);
    let poly = set.roll_pitch_slice(PAPER_HOVER[0], 0.0);
    assert!(poly.len() >= 6, "{poly:?}");
    for p in &poly {
        let (d, _) = set.signed_distance(&[PAPER_HOVER[0], p[0], p[1], 0.0]);
        assert!(d.abs() < 1e-9, "vertex {p:?} at distance {d}");
    }
    // Counter-clockwise, convex, and every edge at least ACAI from the origin.
    let n = poly.len();
    for k in 0..n {
        let (p, q) = (poly[k], poly[(k + 1) % n]);
        let cross = p[0] * q[1] - p[1] * q[0];
        assert!(cross > 0.0);
        let edge = (q[0] - p[0]).hypot(q[1] - p[1]);
        assert!(cross / edge >= a.acai - 1e-9);
    }
    // Beyond the full thrust there is nothing to slice.
    assert!(set.roll_pitch_slice(6.0 * 6.125 + 1.0, 0.0).is_empty());
}

fn hexa_tilted() -> Vehicle {
    let mut v = Preset::Normal.vehicle(&apc_9x45mr());
    let m0 = v.motors[0].clone();
    v.motors = (0..6)
        .map(|i| {
            let a = (60.0 * i as f64 + 10.0).to_radians();
            let mut m = m0.clone();
            m.position_body_m = DVec3::new(0.25 * a.cos(), 0.22 * a.sin(), 0.01 * i as f64);
            m.tilt_x_rad = (7.0 * i as f64 - 12.0).to_radians();
            m.tilt_y_rad = (4.0 - 3.0 * i as f64).to_radians();
            m.spin = if i % 2 == 0 { Spin::Ccw } else { Spin::Cw };
            m
        })
        .collect();
    v.mass_kg = 1.6;
    v
}

#[test]
fn acai_does_not_change_when_the_motors_are_renumbered() {
    let env = Environment::default();
    let v = hexa_tilted();
    let working = [true, true, false, true, true, true];
    let a = acai_of(&v, &env, 10000.0, &[true; 6]).unwrap();
    let a_out = acai_of(&v, &env, 10000.0, &working).unwrap();
    let order = [4, 2, 0, 5, 1, 3];
    let mut p = v.clone();
    p.motors = order.iter().map(|&k| v.motors[k].clone()).collect();
    let w: Vec<bool> = order.iter().map(|&k| working[k]).collect();
    let b = acai_of(&p, &env, 10000.0, &[true; 6]).unwrap();
    let b_out = acai_of(&p, &env, 10000.0, &w).unwrap();
    assert!(a.acai > 0.0);
    assert!((a.acai - b.acai).abs() < 1e-12 * a.acai.abs().max(1.0));
    assert!((a_out.acai - b_out.acai).abs() < 1e-9 * a_out.acai.abs().max(1.0));
    assert_ne!(a.acai, a_out.acai);
}

#[test]
fn a_mirrored_vehicle_has_the_same_acai() {
    let env = Environment::default();
    let v = hexa_tilted();
    let mut m = v.clone();
    for motor in &mut m.motors {
        motor.position_body_m.y = -motor.position_body_m.y;
        motor.tilt_x_rad = -motor.tilt_x_rad;
        motor.spin = motor.spin.reversed();
    }
    for working in [[true; 6], [true, false, true, true, true, true]] {
        let a = acai_of(&v, &env, 9000.0, &working).unwrap();
        let b = acai_of(&m, &env, 9000.0, &working).unwrap();
        assert!(
            (a.acai - b.acai).abs() < 1e-9 * a.acai.abs().max(1.0),
            "{} vs {}",
            a.acai,
            b.acai
        );
        // The mirror flips roll and yaw in the weakest direction.
        let (da, db) = (a.weakest_direction.unwrap(), b.weakest_direction.unwrap());
        for (x, y) in [
            (da[0], db[0]),
            (da[1], -db[1]),
            (da[2], db[2]),
            (da[3], -db[3]),
        ] {
            assert!((x - y).abs() < 1e-6, "{da:?} vs {db:?}");
        }
    }
}

#[test]
fn the_papers_normal_quad_is_controllable_and_not_with_a_motor_out() {
    let env = Environment::default();
    let v = Preset::Normal.vehicle(&apc_9x45mr());
    let a = acai_of(&v, &env, 10000.0, &[true; 4]).unwrap();
    assert_eq!(a.rank, 4);
    assert!(a.controllable && a.acai > 0.0, "ACAI {}", a.acai);
    for out in 0..4 {
        let mut working = [true; 4];
        working[out] = false;
        let b = acai_of(&v, &env, 10000.0, &working).unwrap();
        assert!(
            b.acai <= 0.0 && !b.controllable,
            "motor {} out: {}",
            out + 1,
            b.acai
        );
        assert_eq!(b.rank, 3);
    }
    // Too weak a motor to lift the weight: negative, by the thrust deficit.
    let weak = acai_of(&v, &env, 3000.0, &[true; 4]).unwrap();
    let set = attainable_set_of(&v, &env, 3000.0, &[true; 4]).unwrap();
    let lift: f64 = set.segments.iter().map(|g| g[0]).sum();
    assert!((weak.acai - (lift - v.mass_kg * env.gravity_m_s2)).abs() < 1e-9);
}

#[test]
fn bad_rotor_descriptions_are_refused_by_name() {
    let mut r = paper_hexa([true; 6]);
    r[2].max_thrust_n = -1.0;
    let e = AttainableSet::new(&r).unwrap_err().to_string();
    assert!(e.contains("rotors[2].max_thrust_n"), "{e}");
    let mut r = paper_hexa([true; 6]);
    r[4].thrust_dir_body = DVec3::ZERO;
    let e = AttainableSet::new(&r).unwrap_err().to_string();
    assert!(e.contains("rotors[4].thrust_dir_body"), "{e}");
    let v = Preset::Normal.vehicle(&apc_9x45mr());
    let e = acai_of(&v, &Environment::default(), 10000.0, &[true; 3])
        .unwrap_err()
        .to_string();
    assert!(e.contains("working"), "{e}");
    let e = acai_of(&v, &Environment::default(), f64::NAN, &[true; 4])
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_rpm"), "{e}");
}
