//! What a first-time user meets: a manoeuvre ends with a result (the
//! paper's comparison, live) and gives back what it changed; free flight
//! stops before it runs away; a preset trims and says so; the motor
//! sliders read from trim.

use tiltlab::app::live::{LiveSim, MAX_DISTANCE_M, WATCH_AFTER_INPUT_S};
use tiltlab::physics::presets::{Preset, VTAIL_YAW_MASS_KG};
use tiltlab::studies::experiments::{self, manoeuvre_peak_rate, Experiment};

fn fly_until_done(live: &mut LiveSim) {
    for _ in 0..200 {
        if live.manoeuvre().is_some_and(|m| m.done) {
            return;
        }
        live.advance(0.1);
    }
    panic!("the manoeuvre did not end: t = {}", live.t_s());
}

#[test]
fn a_manoeuvre_ends_3_s_after_its_input_with_the_papers_comparison() {
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let mut live = LiveSim::new(Preset::VTail);
    live.config.mass_kg = 1.3;
    live.set_config(live.config.clone()).unwrap();
    live.start_manoeuvre(Experiment::Yaw);
    // It says what it set.
    let info = live.info.clone().unwrap();
    assert!(
        info.contains("1.5 kg") && info.contains("yours: 1.3 kg"),
        "{info}"
    );
    assert_eq!(live.config.mass_kg, VTAIL_YAW_MASS_KG);
    fly_until_done(&mut live);
    let e = Experiment::Yaw;
    let end = e.input_start_s() + e.input_duration_s() + WATCH_AFTER_INPUT_S;
    assert!((live.t_s() - end).abs() < 1e-9, "{}", live.t_s());
    assert!(live.paused);
    // Held: more frames do not move it.
    let held = *live.state();
    live.advance(0.5);
    assert_eq!(*live.state(), held);
    let r = live.result.clone().expect("a result card");
    // Every preset's peak is the CLI's, from its own trim; the flown one matches its own.
    for p in &r.presets {
        let (records, _) = experiments::run(p.preset, e, &prop).unwrap();
        let cli = manoeuvre_peak_rate(e, &records);
        assert_eq!(p.peak_rate_rad_s, Some(cli), "{:?}", p.preset);
        assert_eq!(p.failed, None);
    }
    assert_eq!(Some(r.peak_rate_rad_s), r.presets[2].peak_rate_rad_s);
    let ratio = r.ratio_to_normal().unwrap();
    let paper = experiments::PaperRatios::from_peaks(|p, e| {
        manoeuvre_peak_rate(e, &experiments::run(p, e, &prop).unwrap().0)
    });
    assert_eq!(ratio, paper.yaw_rate_ratio_vtail_normal);
    assert!(ratio > 4.0, "{ratio}");
    let state = serde_json::to_value(live.live_state("test")).unwrap();
    assert_eq!(state["manoeuvre"]["name"], "yaw");
    assert_eq!(state["manoeuvre"]["done"], true);
    assert_eq!(
        state["manoeuvre"]["peak_rate_rad_s"].as_f64(),
        Some(r.peak_rate_rad_s)
    );
    // Keep flying: the user's mass comes back, the flight goes on from where it was.
    live.keep_flying();
    assert_eq!(live.config.mass_kg, 1.3);
    assert!(!live.paused && live.manoeuvre().is_none());
    assert_eq!(*live.state(), held);
}

#[test]
fn flying_it_again_starts_from_the_users_configuration() {
    let mut live = LiveSim::new(Preset::VTail);
    live.config.mass_kg = 1.25;
    live.set_config(live.config.clone()).unwrap();
    live.start_manoeuvre(Experiment::Yaw);
    fly_until_done(&mut live);
    let first = live.result.clone().unwrap().peak_rate_rad_s;
    live.start_manoeuvre(Experiment::Yaw);
    assert_eq!(live.t_s(), 0.0);
    fly_until_done(&mut live);
    assert_eq!(live.result.clone().unwrap().peak_rate_rad_s, first);
    // Reset in the middle of one gives the configuration back too.
    live.start_manoeuvre(Experiment::Yaw);
    live.advance(0.5);
    live.reset();
    assert_eq!(live.config.mass_kg, 1.25);
    assert!(live.manoeuvre().is_none());
}

#[test]
fn free_flight_pauses_once_tumbled_or_flown_off() {
    // Open loop, one motor far off trim: it flips.
    let mut live = LiveSim::new(Preset::Normal);
    live.apply_patch_json(r#"{"rpm": [7000, 4000, 4000, 4000]}"#)
        .unwrap();
    for _ in 0..100 {
        live.advance(0.1);
        if live.paused {
            break;
        }
    }
    assert!(live.paused, "t = {}", live.t_s());
    let why = live.runaway.clone().unwrap();
    assert!(why.contains("tumbled"), "{why}");
    live.back_to_trim();
    assert!(live.runaway.is_none() && live.t_s() == 0.0);
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.config.rpm_commands(), trim);
    // Level but blown away: it stops at 50 m.
    let mut live = LiveSim::new(Preset::Normal);
    // Body drag in a 30 m/s wind pushes it sideways, level (the drag acts at the centre of gravity).
    live.apply_patch_json(
        r#"{"options": {"drag_linear_n_per_m_s": 0.5, "wind_nav_m_s": [30, 0, 0]}}"#,
    )
    .unwrap();
    for _ in 0..200 {
        live.advance(0.1);
        if live.paused {
            break;
        }
    }
    let why = live.runaway.clone().expect("stopped");
    assert!(why.contains("m from where it started"), "{why}");
    assert!(live.state().position_nav_m.length() > MAX_DISTANCE_M);
    assert!(live.state().position_nav_m.length() < MAX_DISTANCE_M + 1.0);
}

#[test]
fn falling_behind_is_a_passing_notice() {
    let mut live = LiveSim::new(Preset::Normal);
    assert_eq!(live.recently_behind(), None);
    live.advance(2.0);
    let dropped = live.recently_behind().unwrap();
    assert!((dropped - (2.0 - tiltlab::app::live::MAX_CATCH_UP_S)).abs() < 1e-9);
    // Frames that keep up: it goes once 3 s of flight have passed since.
    for _ in 0..100 {
        live.advance(0.016);
    }
    assert!(live.t_s() > 2.0 && live.t_s() < 3.0, "t = {}", live.t_s());
    assert!(live.recently_behind().is_some());
    for _ in 0..100 {
        live.advance(0.016);
    }
    assert_eq!(live.recently_behind(), None, "t = {}", live.t_s());
    // The total stays counted.
    assert!((live.behind_s - dropped).abs() < 1e-9);
}
