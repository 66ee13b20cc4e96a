//! Present mode in the whole app (two harnesses standing for two tabs): the
//! follower shows the presenter's configuration, flight, camera and lesson
//! step, does not fly on its own, and refuses a frame with NaN by name.

use crate::app_ui::harness;
use tiltlab::studies::experiments::Experiment;

#[test]
fn a_follower_shows_the_presenters_flight_and_lesson_and_does_not_fly_alone() {
    let mut lead = harness();
    let mut follower = harness();
    lead.step();
    follower.step();
    lead.state_mut().live.start_manoeuvre(Experiment::Yaw);
    lead.state_mut().live.step(1300);
    lead.state_mut().camera.yaw_rad = 1.0;
    let frame = lead.state().present_frame();
    follower.state_mut().follow(frame).unwrap();
    follower.run_steps(3);
    let (a, b) = (lead.state(), follower.state());
    assert!(b.following() && !a.following());
    assert_eq!(a.live.config, b.live.config);
    assert_eq!(a.live.t_s(), b.live.t_s());
    assert_eq!(a.live.state(), b.live.state());
    assert_eq!(b.camera.yaw_rad, 1.0);
    // It does not fly on its own: frames pass, its time stays.
    let t = follower.state().live.t_s();
    follower.run_steps(5);
    assert_eq!(follower.state().live.t_s(), t);

    // A lesson step follows, and so does leaving the lesson.
    lead.state_mut().lesson_go("vtail-yaw", 2).unwrap();
    let frame = lead.state().present_frame();
    follower.state_mut().follow(frame).unwrap();
    let s = follower.state().lessons.state();
    assert_eq!((s.id.as_deref(), s.step), (Some("vtail-yaw"), 2));
    assert_eq!(follower.state().live.config, lead.state().live.config);
    let sections = lead.state().lessons.state();
    assert_eq!(sections.step, 2);
    {
        let app = lead.state_mut();
        app.lessons.open = None;
    }
    let frame = lead.state().present_frame();
    follower.state_mut().follow(frame).unwrap();
    assert_eq!(follower.state().lessons.state().id, None);

    // A frame with NaN is refused by name, and nothing of it is shown.
    let mut bad = lead.state().present_frame();
    bad.rate_body_rad_s[1] = f64::NAN;
    let before = *follower.state().live.state();
    let e = follower.state_mut().follow(bad).unwrap_err().to_string();
    assert!(e.contains("present frame"), "{e}");
    assert_eq!(*follower.state().live.state(), before);
}
