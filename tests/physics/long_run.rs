//! Long runs never produce NaN: each preset flies uncontrolled from trim; a
//! run either completes or ends at the documented divergence guard with its
//! message, and no non-finite state is ever accepted. CI flies 120 s per
//! preset; `tiltlab longrun` flies the full hour (figures in the README).
//! Under the stabilising controller every preset holds level for the whole
//! run (`tiltlab longrun --controller` for the hour).

use tiltlab::physics::presets::Preset;
use tiltlab::studies::bench::long_run;

#[test]
fn presets_fly_from_trim_without_nan() {
    for p in Preset::ALL {
        let r = long_run(p, 120.0, false);
        assert!(!r.non_finite_seen, "{r:?}");
        match &r.stopped {
            None => assert!((r.simulated_s - 120.0).abs() < 1e-6, "{r:?}"),
            Some(msg) => assert!(msg.contains("run stopped at t ="), "{r:?}"),
        }
    }
}

#[test]
fn presets_hold_attitude_under_the_controller() {
    for p in Preset::ALL {
        let r = long_run(p, 120.0, true);
        assert!(r.stopped.is_none() && !r.non_finite_seen, "{r:?}");
        assert!((r.simulated_s - 120.0).abs() < 1e-6, "{r:?}");
        // The start upset (0.05 rad/s) leans it well under a degree, and the
        // height and heading loops keep it within a metre of where it began.
        assert!(r.max_lean_rad < 1f64.to_radians(), "{r:?}");
        assert!(r.max_drift_m < 1.0, "{r:?}");
    }
}
