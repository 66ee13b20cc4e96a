//! Left-right mirror symmetry. Reflecting the vehicle in its x-z plane
//! (y -> -y for every motor, beta_x -> -beta_x, every spin reversed) and
//! flying the same per-motor speeds must give the mirrored flight: y, roll,
//! yaw, p and r change sign while x, z, pitch and q stay. Both flights do the
//! same arithmetic on mirrored numbers, so they agree to rounding; we allow
//! 1e-9 (rad, m) over 3 s of an asymmetric V-tail manoeuvre.

use crate::common;

use common::*;
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, Pulse};
use tiltlab::physics::{Environment, Vehicle};

fn mirrored(v: &Vehicle) -> Vehicle {
    let mut m = v.clone();
    for motor in &mut m.motors {
        motor.position_body_m.y = -motor.position_body_m.y;
        motor.tilt_x_rad = -motor.tilt_x_rad;
        motor.spin = motor.spin.reversed();
    }
    m
}

#[test]
fn mirrored_vtail_gives_mirrored_roll_and_yaw() {
    let v = Preset::VTail.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let base = BaseRpm::Values(vec![5200.0, 5700.0, 5190.0, 5690.0]);
    let mut a = scenario(v.clone(), Environment::default(), 3.0, 0.001, base.clone());
    a.run.steps.push(Pulse {
        start_s: 0.5,
        duration_s: 0.06,
        value: vec![300.0, -200.0, 100.0, 50.0],
    });
    let mut b = a.clone();
    b.vehicle = mirrored(&v);
    let ra = run(&a);
    let rb = run(&b);
    let mut moved = 0.0f64;
    for (x, y) in ra.iter().zip(&rb) {
        let (ea, eb) = (x.state.euler_rad(), y.state.euler_rad());
        let (wa, wb) = (x.state.rate_body_rad_s, y.state.rate_body_rad_s);
        let (pa, pb) = (x.state.position_nav_m, y.state.position_nav_m);
        for (p, q) in [
            (ea.roll, -eb.roll),
            (ea.pitch, eb.pitch),
            (ea.yaw, -eb.yaw),
            (wa.x, -wb.x),
            (wa.y, wb.y),
            (wa.z, -wb.z),
            (pa.x, pb.x),
            (pa.y, -pb.y),
            (pa.z, pb.z),
        ] {
            assert!((p - q).abs() < 1e-9, "t = {}: {p} vs {q}", x.t_s);
        }
        moved = moved.max(ea.roll.abs()).max(ea.yaw.abs());
    }
    assert!(
        moved > 0.05,
        "the manoeuvre must actually roll and yaw (max {moved})"
    );
}
