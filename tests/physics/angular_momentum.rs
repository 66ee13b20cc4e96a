//! A torque-free body keeps its world-frame angular momentum. With spinning
//! rotors the conserved quantity is the total `L_n = R (I w + h)`: the model's
//! gyroscopic moment `-w x h` is exactly what makes d/dt L_n vanish
//! (`d/dt (R (I w + h)) = R (w x (I w + h) + I dw/dt) = 0` with
//! `I dw/dt = -w x (I w) - w x h`). RK4 at dt = 1 ms on rates of order
//! 1 rad/s has a local error of order (w dt)^5 ~ 1e-15, so over 10 s (1e4
//! steps) the drift stays near 1e-11 relative; we allow 1e-9.

use crate::common;

use common::*;
use glam::DVec3;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::BaseRpm;
use tiltlab::physics::{Environment, State};

fn world_momentum(s: &State, inertia: DVec3, h_body: DVec3) -> DVec3 {
    s.nav_from_body * (inertia * s.rate_body_rad_s + h_body)
}

#[test]
fn tumbling_body_without_rotors_conserves_world_angular_momentum() {
    let mut v = Preset::Normal.vehicle(&flywheel_prop());
    v.inertia_kg_m2 = DVec3::new(0.0125, 0.018, 0.0215); // three distinct axes: a real tumble
    v.rotor_inertia_kg_m2 = 0.0;
    let env = Environment {
        gravity_m_s2: 0.0,
        ..Default::default()
    };
    let mut sc = scenario(v.clone(), env, 10.0, 0.001, BaseRpm::Values(vec![0.0; 4]));
    sc.initial.rate_body_rad_s = DVec3::new(0.3, 2.0, 0.2); // near the unstable middle axis
    let records = run(&sc);
    let l0 = world_momentum(&records[0].state, v.inertia_kg_m2, DVec3::ZERO);
    let mut max_rel = 0.0f64;
    for r in &records {
        let l = world_momentum(&r.state, v.inertia_kg_m2, DVec3::ZERO);
        max_rel = max_rel.max((l - l0).length() / l0.length());
    }
    assert!(max_rel < 1e-9, "relative drift {max_rel}");
    // The body really tumbled (the rate vector moved in the body).
    let w_end = records.last().unwrap().state.rate_body_rad_s;
    assert!((w_end - sc.initial.rate_body_rad_s).length() > 0.1);
}

#[test]
fn spinning_rotors_conserve_total_angular_momentum_through_the_gyroscopic_moment() {
    let v = Preset::VTail.vehicle(&flywheel_prop());
    let env = Environment {
        gravity_m_s2: 0.0,
        ..Default::default()
    };
    let rpm = vec![6000.0, 7000.0, 5000.0, 6500.0];
    let mut sc = scenario(v.clone(), env, 10.0, 0.001, BaseRpm::Values(rpm.clone()));
    sc.initial.rate_body_rad_s = DVec3::new(0.5, -0.4, 0.3);
    // Rotor angular momentum in the body: h_i = I_mot s_i (2 pi n_i) d_i.
    let h: DVec3 = v
        .motors
        .iter()
        .zip(&rpm)
        .map(|(m, r)| {
            v.rotor_inertia_kg_m2
                * m.spin.sign()
                * std::f64::consts::TAU
                * (r / 60.0)
                * m.thrust_dir_body()
        })
        .sum();
    let records = run(&sc);
    let l0 = world_momentum(&records[0].state, v.inertia_kg_m2, h);
    let mut max_rel = 0.0f64;
    for r in &records {
        max_rel =
            max_rel.max((world_momentum(&r.state, v.inertia_kg_m2, h) - l0).length() / l0.length());
    }
    assert!(max_rel < 1e-9, "relative drift {max_rel}");
    // Without the rotor term the body momentum alone is not conserved: the gyroscopic coupling acts.
    let body_only_drift =
        (world_momentum(&records.last().unwrap().state, v.inertia_kg_m2, DVec3::ZERO)
            - world_momentum(&records[0].state, v.inertia_kg_m2, DVec3::ZERO))
        .length();
    assert!(
        body_only_drift > 1e-4,
        "gyroscopic exchange too small: {body_only_drift}"
    );
}
