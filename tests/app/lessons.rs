//! The lessons played the way a student plays them: every shipped lesson
//! from its first step to its last (answer, run, reveal, next), in the live
//! simulation and in the whole app (kittest); the reveal's numbers are the
//! core's (the V-tail's yaw ratio is `tiltlab paper`'s); bad links and steps
//! are refused by name.

use tiltlab::app::lessons::{parse_link, Lessons, Phase};
use tiltlab::app::live::LiveSim;
use tiltlab::app::sections::Sections;
use tiltlab::app::view::camera::OrbitCamera;
use tiltlab::physics::presets::Preset;
use tiltlab::studies::experiments::{self, Experiment};
use tiltlab::studies::lessons::placeholders;

/// Plays step `s` of the open lesson: answers with the model's choice, runs
/// the action, flies until the reveal.
fn play_step(lessons: &mut Lessons, live: &mut LiveSim, camera: &mut OrbitCamera) {
    let (_, _, step) = lessons.current().unwrap();
    let step = step.clone();
    if let Some(p) = &step.predict {
        lessons.set_answer(p.answer);
    }
    if step.action.is_some() || step.predict.is_some() {
        lessons.run(live, camera);
    }
    for _ in 0..100 {
        if lessons.phase != Phase::Running {
            break;
        }
        live.step(100);
        lessons.after_frame(live);
    }
    if step.reveal.is_some() {
        assert_eq!(lessons.phase, Phase::Revealed, "{}", step.title);
        // Every placeholder of the reveal has its number.
        for p in placeholders(step.reveal.as_deref().unwrap()).unwrap() {
            let v = lessons.values.get(&p.key).copied();
            assert!(
                v.is_some_and(f64::is_finite),
                "{}: {{{}}} = {v:?}",
                step.title,
                p.key
            );
        }
    }
}

#[test]
fn every_shipped_lesson_plays_to_its_end_with_the_cores_numbers() {
    let mut lessons = Lessons::default();
    assert!(lessons.all.len() >= 6, "{}", lessons.all.len());
    let mut live = LiveSim::new(Preset::VTail);
    let mut sections = Sections::default();
    let mut camera = OrbitCamera::default();
    let ids: Vec<String> = lessons.all.iter().map(|l| l.id.clone()).collect();
    for id in &ids {
        let steps = lessons.all[lessons.find(id).unwrap()].steps.len();
        for s in 0..steps {
            lessons.go(id, s, &mut live, &mut sections).unwrap();
            play_step(&mut lessons, &mut live, &mut camera);
            assert!(
                live.notice.is_none(),
                "{id} step {}: {:?}",
                s + 1,
                live.notice
            );
        }
        assert!(lessons.progress.finished.contains(id));
    }
}

#[test]
fn the_vtail_lesson_reveals_the_papers_yaw_ratio_and_the_predictions_hold() {
    let mut lessons = Lessons::default();
    let mut live = LiveSim::new(Preset::Normal);
    let mut sections = Sections::default();
    let mut camera = OrbitCamera::default();
    lessons
        .go("vtail-yaw", 1, &mut live, &mut sections)
        .unwrap();
    assert!(sections.is_locked("Tilts and spins"));
    play_step(&mut lessons, &mut live, &mut camera);
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let peak = |p: Preset| {
        let (records, _) = experiments::run(p, Experiment::Yaw, &prop).unwrap();
        experiments::manoeuvre_peak_rate(Experiment::Yaw, &records)
    };
    let (vtail, normal) = (peak(Preset::VTail), peak(Preset::Normal));
    let v = &lessons.values;
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(v["peak_rate_rad_s"], vtail) < 1e-9,
        "{} vs {vtail}",
        v["peak_rate_rad_s"]
    );
    assert!(rel(v["preset_peak_rad_s:normal"], normal) < 1e-12);
    assert!(rel(v["ratio_to_preset:normal"], vtail / normal) < 1e-9);
    // The prediction's answer: about five times.
    assert!((4.0..7.0).contains(&v["ratio_to_preset:normal"]));

    // The gyroscopic lesson's answers: none on the plain quad, a small one on the V-tail.
    lessons
        .go("gyroscopic", 1, &mut live, &mut sections)
        .unwrap();
    play_step(&mut lessons, &mut live, &mut camera);
    assert!(
        lessons.values["peak_gyroscopic_n_m"] < 1e-9,
        "{:?}",
        lessons.values
    );
    lessons
        .go("gyroscopic", 2, &mut live, &mut sections)
        .unwrap();
    play_step(&mut lessons, &mut live, &mut camera);
    let g = lessons.values["peak_gyroscopic_n_m"];
    assert!(g > 1e-6 && g < 0.03, "V-tail gyroscopic peak {g}");
    // The V-tail does not only roll when rolled; the cost of tilt is about 12 %.
    lessons
        .go("vtail-controller", 0, &mut live, &mut sections)
        .unwrap();
    play_step(&mut lessons, &mut live, &mut camera);
    assert!(lessons.values["peak_cross_rate_rad_s"] > 0.3 * lessons.values["peak_rate_rad_s"]);
    lessons
        .go("cost-of-tilt", 0, &mut live, &mut sections)
        .unwrap();
    play_step(&mut lessons, &mut live, &mut camera);
    assert!(
        (10.0..14.0).contains(&lessons.values["extra_power_pct"]),
        "{:?}",
        lessons.values
    );
    lessons
        .go("cost-of-tilt", 1, &mut live, &mut sections)
        .unwrap();
    play_step(&mut lessons, &mut live, &mut camera);
    assert!(lessons.values["extra_power_pct"] < 12.0);
}

#[test]
fn bad_lesson_links_and_steps_are_refused_by_name() {
    assert_eq!(parse_link("#config=abc").unwrap(), None);
    assert_eq!(
        parse_link("#lesson=vtail-yaw&step=2").unwrap(),
        Some(("vtail-yaw".into(), 2))
    );
    assert_eq!(
        parse_link("lesson=dihedral").unwrap(),
        Some(("dihedral".into(), 1))
    );
    for (bad, names) in [
        ("#lesson=vtail-yaw&step=0", "step"),
        ("#lesson=vtail-yaw&step=x", "step"),
        ("#lesson=<script>", "lesson"),
        ("#lesson=vtail-yaw&zzz", "lesson link"),
    ] {
        let e = parse_link(bad).expect_err(bad).to_string();
        assert!(e.contains(names), "{bad}: {e}");
    }
    let mut lessons = Lessons::default();
    let mut live = LiveSim::new(Preset::VTail);
    let before = live.config.clone();
    let mut sections = Sections::default();
    let e = lessons
        .go("nope", 0, &mut live, &mut sections)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lesson") && e.contains("vtail-yaw"), "{e}");
    let e = lessons
        .go("vtail-yaw", 99, &mut live, &mut sections)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lesson step"), "{e}");
    assert_eq!(live.config, before, "nothing changed");
    assert!(lessons.open.is_none());
}

#[cfg(not(target_arch = "wasm32"))]
mod app {
    use egui_kittest::kittest::Queryable;

    use crate::app_ui::harness;

    /// The whole app: the menu's Lessons list, each lesson started from it,
    /// every step answered by clicking, run with "Run it", revealed, then Next.
    #[test]
    fn kittest_walks_every_lesson_from_the_list_to_the_last_step() {
        let mut h = harness();
        h.step();
        h.get_by_label("Start exploring").click();
        h.step();
        let titles: Vec<String> = h
            .state()
            .lessons
            .all
            .iter()
            .map(|l| l.title.clone())
            .collect();
        for title in titles {
            h.get_by_label("Lessons").click();
            h.run_steps(2);
            h.get_by_label(&format!("Start: {title}")).click_accesskit();
            h.run_steps(2);
            let steps = h.state().lessons.current().unwrap().0.steps.len();
            for s in 0..steps {
                let step = h.state().lessons.current().unwrap().2.clone();
                if let Some(p) = &step.predict {
                    h.get_by_label(&p.choices[p.answer]).click_accesskit();
                    h.run_steps(2);
                }
                let button = if step.action.is_some() {
                    "Run it"
                } else {
                    "Show me"
                };
                if step.action.is_some() || step.predict.is_some() {
                    h.get_by_label(button).click_accesskit();
                    h.run_steps(2);
                    // Fast-forward the flight (a manoeuvre is 4 s of simulated time).
                    h.state_mut().live.step(5000);
                    h.run_steps(3);
                }
                if step.reveal.is_some() {
                    assert_eq!(
                        h.state().lessons.phase,
                        tiltlab::app::lessons::Phase::Revealed,
                        "{title} step {}",
                        s + 1
                    );
                    if step.predict.is_some() {
                        assert!(h
                            .query_by_label("You predicted what the model gives.")
                            .is_some());
                    }
                }
                let next = if s + 1 < steps { "Next" } else { "Finish" };
                h.get_by_label(next).click_accesskit();
                h.run_steps(2);
                assert!(
                    h.state().live.notice.is_none(),
                    "{title}: {:?}",
                    h.state().live.notice
                );
            }
            assert!(
                h.state().lessons.current().is_none(),
                "Finish closes the lesson"
            );
            // Finish opens the list again: close it.
            h.state_mut().lessons.list_open = false;
            h.run_steps(1);
        }
        assert_eq!(
            h.state().lessons.progress.finished.len(),
            h.state().lessons.all.len()
        );
    }
}

#[test]
fn a_scenario_step_flies_its_vehicle_and_options_from_trim() {
    let mut lessons = Lessons::default();
    let mut live = LiveSim::new(Preset::VTail);
    let mut sections = Sections::default();
    let mut camera = OrbitCamera::default();
    lessons
        .go("plain-quad-yaw", 3, &mut live, &mut sections)
        .unwrap();
    // The step's scenario: the plain quad with a 50 ms motor lag, at its trim.
    assert_eq!(live.config.options.model.motor_time_constant_s, 0.05);
    assert_eq!(live.vehicle().motors[1].tilt_deg(), [0.0, 0.0]);
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.config.rpm_commands(), trim);
    play_step(&mut lessons, &mut live, &mut camera);
    // The lag delays the yaw but not its end: the angular impulse is the
    // same and nothing damps yaw (the reveal says so).
    let ratio = lessons.values["ratio_to_preset:normal"];
    assert!((ratio - 1.0).abs() < 0.01, "{ratio}");
    let prop = tiltlab::formats::propeller_csv::apc_9x45mr();
    let (ideal, _) = experiments::run(Preset::Normal, Experiment::Yaw, &prop).unwrap();
    assert_eq!(
        lessons.values["preset_peak_rad_s:normal"],
        experiments::manoeuvre_peak_rate(Experiment::Yaw, &ideal)
    );
    // Later: at the end of the pulse the lagged quad turns clearly slower.
    let (_, _, step) = lessons.current().unwrap();
    let mut lagged =
        tiltlab::studies::lessons::step_scenario(step.scenario.as_deref().unwrap()).unwrap();
    lagged.run = experiments::scenario(Preset::Normal, Experiment::Yaw, &prop).run;
    let (lag, _) = lagged.run_collect(1).unwrap();
    let end = Experiment::Yaw.input_start_s() + Experiment::Yaw.input_duration_s();
    let r_at = |rs: &[tiltlab::physics::StepRecord]| {
        rs.iter()
            .find(|r| (r.t_s - end).abs() < 1e-9)
            .unwrap()
            .state
            .rate_body_rad_s
            .z
            .abs()
    };
    assert!(
        r_at(&lag) < 0.8 * r_at(&ideal),
        "{} vs {}",
        r_at(&lag),
        r_at(&ideal)
    );
}
