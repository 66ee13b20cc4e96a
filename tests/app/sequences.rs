//! Input sequences in the app (issue 10, section 3): the list flies open
//! loop from trim exactly as the scenario run flies it, ends at the trim
//! speeds, rides in getState, setConfig, share links and scenario files, and
//! is edited from its panel; a bad one is refused by name and the list stays.

use tiltlab::app::live::{LiveSim, DT_S};
use tiltlab::formats::scenario::{ScenarioFile, SequenceTables};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::run::{BaseRpm, RunSpec, Scenario};
use tiltlab::physics::sequences::{Channel, DriveAxis, Sequence, Shape};
use tiltlab::physics::State;

fn yaw_doublet() -> Sequence {
    Sequence {
        shape: Shape::Doublet,
        channel: Channel::Axis(DriveAxis::Yaw),
        start_s: 0.1,
        duration_s: 0.4,
        amplitude: 0.01,
    }
}

fn chirp_on_motor_2() -> Sequence {
    Sequence {
        shape: Shape::Chirp {
            start_hz: 1.0,
            end_hz: 6.0,
        },
        channel: Channel::Motor(1),
        start_s: 0.2,
        duration_s: 0.5,
        amplitude: 150.0,
    }
}

/// The live vehicle with `list` as a scenario from the speeds `trim`, for `duration_s`.
fn as_scenario(live: &LiveSim, trim: &[f64], list: Vec<Sequence>, duration_s: f64) -> Scenario {
    Scenario {
        name: "app".into(),
        vehicle: live.vehicle().clone(),
        environment: *live.environment(),
        initial: State::default(),
        controller: None,
        run: RunSpec {
            base_rpm: BaseRpm::Values(trim.to_vec()),
            sequences: list,
            ..RunSpec::hover(duration_s)
        },
    }
}

#[test]
fn flying_the_list_is_the_scenario_run_bit_for_bit_then_trim() {
    let mut live = LiveSim::new(Preset::VTail);
    let list = vec![yaw_doublet(), chirp_on_motor_2()];
    live.set_sequences(list.clone()).unwrap();
    live.fly_sequences();
    assert!(live.notice.is_none(), "{:?}", live.notice);
    assert!(live.info.as_deref().unwrap().contains("sequences"));
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.sequence_play().unwrap().duration_s, 0.7);
    // The same vehicle and list as a scenario, flown by the core's run loop.
    let sc = as_scenario(&live, &trim, list, 0.6);
    let (records, _) = sc.run_collect(1).unwrap();
    for _ in 0..600 {
        live.step_once();
    }
    let last = records.last().unwrap();
    assert_eq!(live.t_s(), last.t_s);
    assert_eq!(*live.state(), last.state, "the app's flight is the run's");
    // At 0.7 s the list ends: the commands are the trim speeds again.
    for _ in 0..101 {
        live.step_once();
    }
    assert!(live.sequence_play().is_none());
    assert_eq!(live.config.rpm_commands(), trim);
    assert!(live.info.as_deref().unwrap().contains("ended"));
    // The doublet yawed one way, then braked: the yaw rate turned over.
    assert!(records.iter().any(|r| r.state.rate_body_rad_s.z > 1e-3));
}

#[test]
fn reset_or_the_controller_stops_the_list() {
    let mut live = LiveSim::new(Preset::Normal);
    live.set_sequences(vec![yaw_doublet()]).unwrap();
    live.fly_sequences();
    live.advance(0.1);
    assert!(live.sequence_play().is_some());
    live.reset();
    assert!(live.sequence_play().is_none());
    live.fly_sequences();
    live.set_stabilised(true).unwrap();
    assert!(live.sequence_play().is_none());
    assert!(live.stabilised());
    // Flying the list again is open loop, and says so.
    live.fly_sequences();
    assert!(!live.stabilised());
    assert!(live
        .info
        .as_deref()
        .unwrap()
        .contains("stabilised flight is off"));
}

#[test]
fn bad_lists_are_refused_by_name_and_the_list_stays() {
    let mut live = LiveSim::new(Preset::VTail);
    live.set_sequences(vec![yaw_doublet()]).unwrap();
    let cases = [
        (
            Sequence {
                channel: Channel::Motor(7),
                ..yaw_doublet()
            },
            "sequences[0].motor",
        ),
        (
            Sequence {
                amplitude: f64::NAN,
                ..yaw_doublet()
            },
            "sequences[0].amplitude_n_m",
        ),
        (
            Sequence {
                duration_s: 100.0,
                ..yaw_doublet()
            },
            "sequences[0].duration_s",
        ),
    ];
    for (bad, field) in cases {
        let e = live.set_sequences(vec![bad]).unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
        assert_eq!(live.sequences, vec![yaw_doublet()]);
    }
    // The embedding API: a bad table is refused as a whole, naming the key.
    let before = live.config.clone();
    let e = live
        .apply_patch_json(r#"{"mass_kg": 2.0, "sequences": {"chirps": [{"motor": 1, "start_s": 0, "duration_s": 1, "amplitude_rpm": 10, "start_hz": 1}]}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sequences.chirps[0].end_hz"), "{e}");
    assert_eq!(live.config, before);
    assert_eq!(live.sequences, vec![yaw_doublet()]);
    // An empty list is said, not flown.
    live.set_sequences(vec![]).unwrap();
    live.fly_sequences();
    assert!(live.notice.take().unwrap().contains("empty"));
}

#[test]
fn the_list_rides_in_get_state_set_config_and_scenario_files() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(
        r#"{"sequences": {"doublets": [{"axis": "yaw", "start_s": 0.1, "duration_s": 0.4, "amplitude_n_m": 0.01}],
            "chirps": [{"motor": 2, "start_s": 0.2, "duration_s": 0.5, "amplitude_rpm": 150, "start_hz": 1, "end_hz": 6}]},
            "fly_sequences": true}"#,
    )
    .unwrap();
    assert_eq!(live.sequences, vec![yaw_doublet(), chirp_on_motor_2()]);
    assert!(live.sequence_play().is_some());
    let j = serde_json::to_value(live.live_state("test")).unwrap();
    assert_eq!(j["sequences"]["count"], 2);
    assert_eq!(j["sequences"]["tables"]["doublets"][0]["axis"], "yaw");
    assert_eq!(j["sequences"]["tables"]["chirps"][0]["motor"], 2);
    assert_eq!(j["sequences"]["playing_until_s"], 0.7);
    // Saved as a scenario, the list is in its tables and reads back the same.
    let text = live.scenario_toml().unwrap();
    assert!(
        text.contains("[[run.doublets]]") && text.contains("[[run.chirps]]"),
        "{text}"
    );
    let sc = ScenarioFile::from_toml(&text)
        .and_then(|f| f.to_scenario(None))
        .unwrap();
    assert_eq!(sc.run.sequences, live.sequences);
    assert!(sc.run.duration_s >= 1.7);
    let t = SequenceTables::from_sequences(&live.sequences);
    assert_eq!(t.to_sequences("x", 4, DT_S).unwrap(), live.sequences);
}

#[cfg(not(target_arch = "wasm32"))]
mod panel {
    use egui_kittest::kittest::Queryable;

    use crate::app_ui::harness;
    use tiltlab::physics::sequences::{Channel, DriveAxis, Shape};

    #[test]
    fn the_panel_adds_edits_draws_flies_and_removes() {
        let mut h = harness();
        h.step();
        h.get_by_label("Tilts and spins").click();
        h.step();
        h.get_by_label("Input sequences").click();
        h.step();
        for add in ["Add step", "Add doublet", "Add chirp"] {
            h.get_by_label(add).click_accesskit();
            h.step();
        }
        let list = h.state().live.sequences.clone();
        assert_eq!(list.len(), 3, "{:?}", h.state().live.notice);
        assert_eq!(list[0].shape, Shape::Step);
        assert_eq!(list[1].shape, Shape::Doublet);
        assert!(matches!(list[2].shape, Shape::Chirp { .. }));
        assert_eq!(list[0].channel, Channel::Axis(DriveAxis::Yaw));
        // The chirp's frequencies have their own fields.
        assert!(h.query_all_by_label("Hz at the end").count() >= 1);
        // A field typed into (as a screen reader sets it) changes that row only.
        h.query_all_by_role_and_label(egui::accesskit::Role::SpinButton, "amplitude")
            .next()
            .unwrap()
            .set_value_accesskit(0.02);
        h.step();
        h.step();
        let edited = h.state().live.sequences.clone();
        assert_eq!(edited[0].amplitude, 0.02);
        assert_eq!(edited[1..], list[1..]);
        let list = edited;
        // Drawn: the shapes and the motor speeds they make.
        h.get_by_label_contains("the motor speed changes they make");
        h.get_by_label("Fly sequences from trim").click_accesskit();
        h.step();
        assert!(
            h.state().live.sequence_play().is_some(),
            "{:?}",
            h.state().live.notice
        );
        h.state_mut().live.advance(0.2);
        h.step();
        h.get_by_label_contains("flying:");
        // Remove the first; the others stay in order.
        h.query_all_by_label("Remove")
            .next()
            .unwrap()
            .click_accesskit();
        h.step();
        let after = h.state().live.sequences.clone();
        assert_eq!(after, list[1..].to_vec());
        h.get_by_label("Clear the list").click_accesskit();
        h.step();
        assert!(h.state().live.sequences.is_empty());
    }

    #[test]
    fn a_share_link_carries_the_list_and_a_bad_one_changes_nothing() {
        let mut h = harness();
        h.step();
        h.state_mut()
            .live
            .set_sequences(vec![super::yaw_doublet(), super::chirp_on_motor_2()])
            .unwrap();
        let link = h.state().share_link();
        let fragment = link
            .split_once('#')
            .map_or(link.as_str(), |(_, f)| f)
            .to_owned();
        h.state_mut().live.set_sequences(vec![]).unwrap();
        h.state_mut().open_fragment(&fragment);
        h.step();
        assert_eq!(
            h.state().live.sequences,
            vec![super::yaw_doublet(), super::chirp_on_motor_2()],
            "{:?}",
            h.state().live.notice
        );
        // Motor 9 of 4: refused as a whole, naming the key; nothing changes.
        let bad = fragment.replace("%22motor%22%3A2", "%22motor%22%3A9");
        assert_ne!(bad, fragment, "{fragment}");
        let config = h.state().live.config.clone();
        h.state_mut().open_fragment(&bad);
        let notice = h.state_mut().live.notice.take().unwrap();
        assert!(
            notice.contains("view.sequences.chirps[0].motor"),
            "{notice}"
        );
        assert_eq!(h.state().live.config, config);
        assert_eq!(h.state().live.sequences.len(), 2);
    }
}

#[test]
fn the_vtail_lessons_doublet_step_reveals_the_runs_peaks_and_its_answer_holds() {
    use tiltlab::app::lessons::{Lessons, Phase};
    use tiltlab::app::sections::Sections;
    use tiltlab::app::view::camera::OrbitCamera;
    let mut lessons = Lessons::default();
    let mut live = LiveSim::new(Preset::Normal);
    let mut sections = Sections::default();
    let mut camera = OrbitCamera::default();
    lessons
        .go("vtail-yaw", 3, &mut live, &mut sections)
        .unwrap();
    let (_, _, step) = lessons.current().unwrap();
    let answer = step.predict.as_ref().unwrap().answer;
    lessons.set_answer(answer);
    lessons.run(&mut live, &mut camera);
    assert_eq!(lessons.phase, Phase::Running, "{:?}", live.notice);
    let list = live.sequences.clone();
    assert_eq!(list.len(), 1);
    let trim = live.main.trim().unwrap().to_vec();
    // The same doublet through the core's run loop, from the same trim.
    let sc = as_scenario(&live, &trim, list.clone(), list[0].end_s());
    let (records, _) = sc.run_collect(1).unwrap();
    let peak = |i: usize| {
        records
            .iter()
            .map(|r| r.state.rate_body_rad_s[i].abs())
            .fold(0.0, f64::max)
    };
    for _ in 0..10 {
        live.step(100);
        lessons.after_frame(&live);
    }
    assert_eq!(lessons.phase, Phase::Revealed);
    let v = &lessons.values;
    assert_eq!(v["sequence_peak_yaw_rate_rad_s"], peak(2));
    assert_eq!(v["sequence_peak_roll_rate_rad_s"], peak(0));
    // Mostly yaw; the roll is the tilted rotors' gyroscopic moment as the body
    // yaws (eight times smaller without rotor inertia), as the reveal says.
    let peaks = [peak(0), peak(1), peak(2)];
    assert!(
        peaks[2] > 3.0 * peaks[0] && peaks[0] > 5.0 * peaks[1],
        "{peaks:?}"
    );
    let mut still = sc.clone();
    still.vehicle.rotor_inertia_kg_m2 = 0.0;
    let (no_gyro, _) = still.run_collect(1).unwrap();
    let roll_no_gyro = no_gyro
        .iter()
        .map(|r| r.state.rate_body_rad_s.x.abs())
        .fold(0.0, f64::max);
    assert!(
        roll_no_gyro < 0.25 * peaks[0],
        "{roll_no_gyro} vs {}",
        peaks[0]
    );
    // The model's answer: all four motors change, the two spins in opposite directions.
    let first = records.iter().find(|r| r.t_s > 0.2 + 1e-9).unwrap();
    let d: Vec<f64> = first
        .motors
        .iter()
        .zip(&trim)
        .map(|(m, t)| m.rpm - t)
        .collect();
    let spins = live
        .vehicle()
        .motors
        .iter()
        .map(|m| m.spin)
        .collect::<Vec<_>>();
    for (i, di) in d.iter().enumerate() {
        assert!(di.abs() > 5.0, "motor {} changes: {d:?}", i + 1);
        for (j, dj) in d.iter().enumerate() {
            assert_eq!(
                spins[i] == spins[j],
                di.signum() == dj.signum(),
                "{d:?} {spins:?}"
            );
        }
    }
    assert_eq!(answer, 1);
}
