//! Long runs never produce NaN: each preset flies uncontrolled from trim; a
//! run either completes or ends at the documented divergence guard with its
//! message, and no non-finite state is ever accepted. CI flies 120 s per
//! preset; `tiltlab longrun` flies the full hour (figures in the README).

use tiltlab::physics::bench::long_run;
use tiltlab::physics::presets::Preset;

#[test]
fn presets_fly_from_trim_without_nan() {
    for p in Preset::ALL {
        let r = long_run(p, 120.0);
        assert!(!r.non_finite_seen, "{r:?}");
        match &r.stopped {
            None => assert!((r.simulated_s - 120.0).abs() < 1e-6, "{r:?}"),
            Some(msg) => assert!(msg.contains("run stopped at t ="), "{r:?}"),
        }
    }
}
