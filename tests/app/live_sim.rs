//! The app's live simulation: fixed steps paced to real time, time scale,
//! pause and single step, visible lag, manoeuvre replays that match the
//! CLI's experiments exactly, and the embedding API's checks.

use tiltlab::app::live::{LiveSim, MAX_CATCH_UP_S};
use tiltlab::physics::presets::Preset;
use tiltlab::studies::experiments::{self, manoeuvre_peak_rate, Experiment};

#[test]
fn wall_time_is_paced_into_whole_fixed_steps() {
    let mut live = LiveSim::new(Preset::Normal);
    assert_eq!(live.advance(0.1), 100);
    live.time_scale = 4.0;
    assert_eq!(live.advance(0.05), 200);
    live.time_scale = 0.1;
    let mut steps = 0;
    for _ in 0..100 {
        steps += live.advance(0.016);
    }
    // 100 frames of 16 ms at 0.1x: 0.16 s of simulated time.
    assert!((159..=160).contains(&steps), "{steps}");
    assert!((live.t_s() - 0.46).abs() < 0.0015, "{}", live.t_s());
    assert_eq!(live.behind_s, 0.0);
}

#[test]
fn a_slow_frame_is_shown_as_lag_not_hidden() {
    let mut live = LiveSim::new(Preset::Normal);
    let steps = live.advance(2.0);
    assert_eq!(steps, (MAX_CATCH_UP_S * 1000.0).round() as u64);
    assert!((live.behind_s - (2.0 - MAX_CATCH_UP_S)).abs() < 1e-9);
}

#[test]
fn pause_and_single_step() {
    let mut live = LiveSim::new(Preset::Normal);
    live.paused = true;
    assert_eq!(live.advance(1.0), 0);
    live.step_once();
    assert_eq!(live.steps_total(), 1);
    assert!((live.t_s() - 0.001).abs() < 1e-12);
    live.reset();
    assert_eq!(live.t_s(), 0.0);
}

#[test]
fn replayed_manoeuvres_match_the_paper_runs_exactly() {
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    for (preset, e) in [
        (Preset::VTail, Experiment::Yaw),
        (Preset::Normal, Experiment::Pitch),
        (Preset::Dihedral, Experiment::Disturbance),
    ] {
        let mut live = LiveSim::new(preset);
        live.start_manoeuvre(e);
        while live.last_peak.is_none() {
            live.advance(0.1);
        }
        let (records, _) = experiments::run(preset, e, &prop).unwrap();
        let cli = manoeuvre_peak_rate(e, &records);
        let app = live.last_peak.unwrap().peak_rate_rad_s;
        assert_eq!(app, cli, "{preset:?} {e:?}");
    }
}

#[test]
fn set_config_changes_tilts_and_refuses_bad_input_without_losing_the_config() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(r#"{"tilt_deg": [[0,0],[20,0],[0,0],[-20,0]]}"#)
        .unwrap();
    let s = serde_json::to_value(live.live_state("test")).unwrap();
    let d = s["thrust_dir_body"][1].as_array().unwrap();
    assert!((d[1].as_f64().unwrap() - 20f64.to_radians().sin()).abs() < 1e-12);
    assert_eq!(s["preset"], "custom");
    let before = live.config.clone();
    for (json, field) in [
        (
            r#"{"tilt_deg": [[0,0],[90,0],[0,0],[0,0]]}"#,
            "motors[1].tilt_deg[0]",
        ),
        (r#"{"tilt_deg": [[0,0]]}"#, "tilt_deg"),
        (r#"{"rpm": [1, 2, 3, -4]}"#, "rpm[3]"),
        (r#"{"mass_kg": 0}"#, "vehicle.mass_kg"),
        (r#"{"mass_kg": "heavy"}"#, "mass_kg"),
        (r#"{"preset": "hexa"}"#, "preset"),
        (r#"{"colour": 1}"#, "colour"),
        (r#"{"time_scale": 40}"#, "time_scale"),
        ("not json", "config"),
    ] {
        let err = live.apply_patch_json(json).unwrap_err().to_string();
        assert!(err.contains(field), "{json}: `{err}` does not name {field}");
        assert_eq!(live.config, before, "{json} changed the configuration");
    }
}

#[test]
fn get_state_reports_the_documented_fields() {
    let mut live = LiveSim::new(Preset::Dihedral);
    live.advance(0.05);
    let s = serde_json::to_value(live.live_state("vulkan")).unwrap();
    for key in [
        "t", "roll", "pitch", "yaw", "p", "q", "r", "rpm", "tilt_deg", "thrust_n", "preset",
        "backend",
    ] {
        assert!(!s[key].is_null(), "missing {key}");
    }
    assert_eq!(s["rpm"].as_array().unwrap().len(), 4);
    assert!((s["t"].as_f64().unwrap() - 0.05).abs() < 1e-9);
    // Trimmed hover: the thrusts hold the weight up.
    let thrust: f64 = s["thrust_n"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .sum();
    assert!(thrust * 14f64.to_radians().cos() > 1.2 * 9.81 * 0.99);
}

#[test]
fn the_downloadable_scenario_reads_back() {
    let live = LiveSim::new(Preset::VTail);
    let text = live.scenario_toml().unwrap();
    let sc = tiltlab::formats::scenario::ScenarioFile::from_toml(&text)
        .unwrap()
        .to_scenario(None)
        .unwrap();
    assert_eq!(&sc.vehicle, live.vehicle());
}

#[test]
fn ghosts_replay_a_manoeuvre_exactly_as_the_cli_runs_their_preset() {
    // Compare mode: a V-tail with the normal and dihedral quads beside it;
    // the yaw manoeuvre flies each on its own trim, so every ghost's state
    // equals the CLI's run of its own preset, bit for bit.
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let mut live = LiveSim::new(Preset::VTail);
    for p in [Preset::Normal, Preset::Dihedral] {
        live.add_ghost(
            p.label(),
            Some(p),
            p.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        )
        .unwrap();
    }
    assert!(live
        .add_ghost(
            "third",
            None,
            Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr())
        )
        .is_err());
    live.start_manoeuvre(Experiment::Yaw);
    let n = 1500;
    for _ in 0..n {
        live.step_once();
    }
    for (g, p) in live.ghosts.iter().zip([Preset::Normal, Preset::Dihedral]) {
        let (records, _) = experiments::run(p, Experiment::Yaw, &prop).unwrap();
        assert_eq!(*g.state(), records[n].state, "{p:?}");
        assert!(g.stopped.is_none());
        assert!(!g.history.is_empty());
    }
    let (records, _) = experiments::run(Preset::VTail, Experiment::Yaw, &prop).unwrap();
    assert_eq!(*live.state(), records[n].state);
}

#[test]
fn ghosts_take_the_same_offsets_from_their_own_trim_in_direct_mode() {
    let mut live = LiveSim::new(Preset::VTail);
    live.add_ghost(
        "Normal",
        Some(Preset::Normal),
        Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
    )
    .unwrap();
    // +200 rpm on M1 of the main vehicle: the ghost's M1 runs 200 rpm over its trim.
    let mut config = live.config.clone();
    config.motors[0].delta_rpm += 200.0;
    live.set_config(config).unwrap();
    live.step_once();
    let trim = tiltlab::physics::trim::trim(
        &Preset::Normal.vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr()),
        &Default::default(),
    )
    .unwrap()
    .rpm;
    let g = &live.ghosts[0];
    assert!(
        (g.motor_outputs()[0].rpm - (trim[0] + 200.0)).abs() < 1e-6,
        "{:?}",
        g.motor_outputs()[0]
    );
    assert!((g.motor_outputs()[1].rpm - trim[1]).abs() < 1e-6);
}

#[test]
fn stabilised_flight_follows_the_sticks_and_levels_when_they_are_released() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(r#"{"stabilised": true, "sticks": [0.5, 0, 0, 0]}"#)
        .unwrap();
    assert!(live.stabilised());
    for _ in 0..10 {
        live.advance(0.1);
    }
    // Half roll stick asks for half the 30 deg tilt limit.
    let roll = live.state().euler_rad().roll;
    assert!(
        (roll - 15f64.to_radians()).abs() < 1f64.to_radians(),
        "{roll}"
    );
    live.apply_patch_json(r#"{"sticks": [0, 0, 0, 0]}"#)
        .unwrap();
    for _ in 0..20 {
        live.advance(0.1);
    }
    let e = live.state().euler_rad();
    assert!(
        e.roll.abs() < 0.5f64.to_radians() && e.pitch.abs() < 0.5f64.to_radians(),
        "{e:?}"
    );
    let s = serde_json::to_value(live.live_state("test")).unwrap();
    assert_eq!(s["stabilised"], true);
    // Bad sticks are refused by name; the flight goes on.
    let err = live
        .apply_patch_json(r#"{"sticks": [2, 0, 0, 0]}"#)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("sticks[0]"), "{err}");
    // A geometry the controller cannot fly (all spins the same) turns it off with a notice.
    let mut config = live.config.clone();
    for m in &mut config.motors {
        m.spin = tiltlab::physics::Spin::Cw;
    }
    live.set_config(config).unwrap();
    assert!(!live.stabilised());
    assert!(
        live.notice
            .as_deref()
            .unwrap_or("")
            .contains("stabilised flight off"),
        "{:?}",
        live.notice
    );
}

#[test]
fn compare_through_the_embedding_api() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(r#"{"compare": ["normal", "dihedral"]}"#)
        .unwrap();
    let s = serde_json::to_value(live.live_state("test")).unwrap();
    let labels: Vec<&str> = s["ghosts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["Normal", "Dihedral"]);
    let e = live
        .apply_patch_json(r#"{"compare": ["normal", "hexa"]}"#)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("compare[1]: unknown preset"), "{e}");
    assert_eq!(live.ghosts.len(), 2, "a refused patch keeps the ghosts");
    live.apply_patch_json(r#"{"compare": []}"#).unwrap();
    assert!(live.ghosts.is_empty());
}
