//! RK4 is fourth order: halving dt cuts the global error about 16 times.
//! The test flies a tumbling V-tail on constant-coefficient propellers
//! (smooth right-hand side; the table's piecewise-linear data would break the
//! smoothness the order needs) with constant inputs, compares the state after
//! 2 s at dt = 8, 4 and 2 ms with a dt = 0.25 ms reference, and expects each
//! ratio within 16 +- 25 % (the leading-term estimate is only asymptotic).

use crate::common;

use common::*;
use glam::DVec3;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::BaseRpm;
use tiltlab::physics::{Environment, State};

fn end_state(dt: f64) -> State {
    let v = Preset::VTail.vehicle(&constant_prop());
    let mut sc = scenario(
        v,
        Environment::default(),
        2.0,
        dt,
        BaseRpm::Values(vec![5600.0, 6600.0, 5400.0, 6300.0]),
    );
    sc.initial.rate_body_rad_s = DVec3::new(1.0, -0.5, 2.0);
    run(&sc).last().unwrap().state
}

fn error(a: &State, b: &State) -> f64 {
    (a.position_nav_m - b.position_nav_m).length()
        + (a.velocity_nav_m_s - b.velocity_nav_m_s).length()
        + (a.rate_body_rad_s - b.rate_body_rad_s).length()
        + (a.nav_from_body - b.nav_from_body).length()
}

#[test]
fn global_error_falls_about_sixteen_times_per_halving() {
    let reference = end_state(0.00025);
    let e: Vec<f64> = [0.008, 0.004, 0.002]
        .iter()
        .map(|&dt| error(&end_state(dt), &reference))
        .collect();
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((12.0..20.0).contains(&ratio), "errors {e:?}, ratio {ratio}");
    }
}
