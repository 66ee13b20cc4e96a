//! `frameStats()`: the presented frame rate comes from when frames start.

use tiltlab::app::frame_history::FrameHistory;

#[test]
fn presented_rate_counts_frames_over_the_last_four_seconds() {
    let mut h = FrameHistory::default();
    assert_eq!(h.stats(0).fps, 0.0);
    h.push_start(5.0);
    assert_eq!(h.stats(1).fps, 0.0, "one frame gives no rate");
    // 10 frames a second for 2 s, then 30 a second for 6 s: the rate is the
    // last 4 s only.
    for i in 1..=20 {
        h.push_start(5.0 + i as f64 * 0.1);
    }
    assert!((h.stats(21).fps - 10.0).abs() < 1e-9, "{}", h.stats(21).fps);
    for i in 1..=180 {
        h.push_start(7.0 + i as f64 / 30.0);
    }
    assert!(
        (h.stats(201).fps - 30.0).abs() < 1e-6,
        "{}",
        h.stats(201).fps
    );
    // A clock that goes back (a restored tab) starts the count again.
    h.push_start(1.0);
    assert_eq!(h.stats(202).fps, 0.0);
    h.push_start(f64::NAN);
    assert_eq!(h.stats(203).fps, 0.0);
    h.push_start(2.0);
    h.push_start(2.5);
    assert!(
        (h.stats(205).fps - 2.0).abs() < 1e-9,
        "counting resumes after a NaN"
    );
}
