//! A normal quad's pure yaw input gives no roll or pitch. Raising the
//! diagonal pair M1, M2 and lowering M3, M4 by the same amount keeps the
//! thrust moments balanced (each pair is point-symmetric about the centre of
//! gravity) and changes only the drag-torque yaw; the run must therefore stay
//! at zero roll and pitch to rounding (1e-12 rad) while it yaws.

use crate::common;

use common::*;
use tiltlab::physics::presets::Preset;
use tiltlab::studies::experiments::{self, Experiment};

#[test]
fn normal_quad_yaw_input_gives_no_roll_or_pitch() {
    for prop in [
        tiltlab::formats::propeller_csv::apc_9x45mr(),
        constant_prop(),
    ] {
        let sc = experiments::scenario(Preset::Normal, Experiment::Yaw, &prop);
        let records = run(&sc);
        let last = records.last().unwrap();
        assert!(
            last.state.euler_rad().yaw.abs() > 0.1,
            "it must yaw: {}",
            last.state.euler_rad().yaw
        );
        for r in &records {
            let e = r.state.euler_rad();
            assert!(
                e.roll.abs() < 1e-12 && e.pitch.abs() < 1e-12,
                "t = {}: roll {} pitch {}",
                r.t_s,
                e.roll,
                e.pitch
            );
        }
    }
}
