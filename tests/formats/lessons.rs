//! Lesson files (`tiltlab::studies::lessons`): every shipped lesson reads and
//! checks; what is wrong in a bad one is named by step and key; placeholders
//! are read and filled as documented.

use tiltlab::studies::lessons::{fill, placeholders, shipped, Lesson, SHIPPED};

#[test]
fn every_shipped_lesson_reads_and_checks() {
    assert!(SHIPPED.len() >= 6);
    let mut ids = Vec::new();
    for (file, l) in SHIPPED.iter().zip(shipped()) {
        let l = l.unwrap_or_else(|e| panic!("{}: {e}", file.0));
        l.check().unwrap_or_else(|e| panic!("{}: {e}", file.0));
        assert!(!ids.contains(&l.id), "{}: id {} twice", file.0, l.id);
        assert_eq!(
            format!("{}.toml", l.id),
            file.0,
            "the file is named by its id"
        );
        ids.push(l.id.clone());
        // Every prediction is asked before an action or a reveal of its own.
        for s in &l.steps {
            if let Some(p) = &s.predict {
                assert!(p.answer < p.choices.len());
                assert!(s.reveal.is_some());
            }
        }
    }
}

const GOOD: &str = r#"
id = "t"
title = "T"
summary = "s"

[[step]]
title = "one"
text = "hello"
preset = "vtail"
open = ["Why it turns (moment parts)"]
action = { manoeuvre = "yaw" }
reveal = "peak {peak_rate_rad_s}, {ratio_to_preset:normal} x"

[step.predict]
question = "q"
choices = ["a", "b"]
answer = 1
"#;

fn refused(text: &str) -> String {
    Lesson::from_toml(text)
        .and_then(|l| l.check().map(|()| l))
        .expect_err("refused")
        .to_string()
}

#[test]
fn a_bad_lesson_is_refused_naming_the_step_and_the_key() {
    Lesson::from_toml(GOOD).unwrap().check().unwrap();
    for (from, to, names) in [
        ("answer = 1", "answer = 2", "step[0].predict.answer"),
        (
            "choices = [\"a\", \"b\"]",
            "choices = [\"a\"]",
            "step[0].predict.choices",
        ),
        ("preset = \"vtail\"", "preset = \"mars\"", "step[0].preset"),
        (
            "\"Why it turns (moment parts)\"",
            "\"Nowhere\"",
            "step[0].open",
        ),
        ("{peak_rate_rad_s}", "{peak_rate}", "step[0].reveal"),
        (
            "{ratio_to_preset:normal}",
            "{ratio_to_preset}",
            "step[0].reveal",
        ),
        (
            "manoeuvre = \"yaw\"",
            "manoeuvre = \"hover\"",
            "step[0].action.manoeuvre",
        ),
        (
            "manoeuvre = \"yaw\"",
            "time_scale = 9.0",
            "step[0].action.time_scale",
        ),
        ("id = \"t\"", "id = \"a b\"", "id"),
        (
            "text = \"hello\"",
            "text = \"hello\"\ncolour = 3",
            "step[0]",
        ),
    ] {
        let e = refused(&GOOD.replace(from, to));
        assert!(e.contains(names), "{from} -> {to}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    // A manoeuvre's number in a step that flies none.
    let e = refused(&GOOD.replace(
        "action = { manoeuvre = \"yaw\" }",
        "action = { camera = \"top\" }",
    ));
    assert!(
        e.contains("step[0].reveal") && e.contains("manoeuvre"),
        "{e}"
    );
}

#[test]
fn a_steps_input_sequences_are_checked_by_key() {
    let seq = |action: &str, reveal: &str| {
        GOOD.replace("action = { manoeuvre = \"yaw\" }", action)
            .replace("peak {peak_rate_rad_s}, {ratio_to_preset:normal} x", reveal)
    };
    let good = seq(
        r#"action = { sequences = { doublets = [{ axis = "yaw", start_s = 0.2, duration_s = 0.4, amplitude_n_m = 0.01 }] } }"#,
        "yaw {sequence_peak_yaw_rate_rad_s}",
    );
    let l = Lesson::from_toml(&good).unwrap();
    l.check().unwrap();
    let t = l.steps[0]
        .action
        .as_ref()
        .unwrap()
        .sequences
        .as_ref()
        .unwrap();
    assert_eq!(t.doublets.len(), 1);
    for (from, to, names) in [
        (
            "axis = \"yaw\", start_s = 0.2, duration_s = 0.4, amplitude_n_m = 0.01",
            "motor = 5, start_s = 0.2, duration_s = 0.4, amplitude_rpm = 10.0",
            "step[0].action.sequences.doublets[0].motor",
        ),
        (
            "amplitude_n_m = 0.01",
            "amplitude_rpm = 10.0",
            "step[0].action.sequences.doublets[0].amplitude_rpm",
        ),
        (
            "duration_s = 0.4",
            "duration_s = -1.0",
            "step[0].action.sequences.doublets[0].duration_s",
        ),
        (
            "doublets = [",
            "chirps = [",
            "step[0].action.sequences.chirps[0].start_hz",
        ),
        (
            "sequences = {",
            "manoeuvre = \"yaw\", sequences = {",
            "step[0].action.sequences",
        ),
    ] {
        let e = refused(&good.replace(from, to));
        assert!(e.contains(names), "{from} -> {to}: {e}");
    }
    // A sequence's number in a step that flies none.
    let e = refused(&seq(
        "action = { camera = \"top\" }",
        "yaw {sequence_peak_yaw_rate_rad_s}",
    ));
    assert!(
        e.contains("step[0].reveal") && e.contains("action.sequences"),
        "{e}"
    );
}

#[test]
fn a_steps_scenario_vehicle_is_checked_as_a_scenario_file() {
    let shipped = shipped();
    let quad = shipped
        .iter()
        .flatten()
        .find(|l| l.id == "plain-quad-yaw")
        .unwrap();
    let step = quad.steps.iter().find(|s| s.scenario.is_some()).unwrap();
    let text = step.scenario.clone().unwrap();
    let sc = tiltlab::studies::lessons::step_scenario(&text).unwrap();
    assert_eq!(sc.vehicle.options.motor_time_constant_s, 0.05);
    let lesson_with = |scenario: &str, extra: &str| {
        format!(
            "id = \"t\"\ntitle = \"T\"\nsummary = \"s\"\n\n[[step]]\ntitle = \"one\"\ntext = \"x\"\n{extra}scenario = '''\n{scenario}\n'''\n"
        )
    };
    Lesson::from_toml(&lesson_with(&text, ""))
        .unwrap()
        .check()
        .unwrap();
    for (scenario, extra, names) in [
        (
            text.replace("mass_kg = 1.2", "mass_kg = -1.0"),
            "",
            "step[0].scenario: vehicle.mass_kg",
        ),
        (text.clone(), "preset = \"vtail\"\n", "step[0].scenario"),
        (
            text.replace(
                "[[motors]]\nposition_m = [-0.2, 0.2, 0.0]\nspin = \"ccw\"",
                "",
            ),
            "",
            "step[0].scenario: motors",
        ),
        (
            text.replace("data = \"apc-9x4.5mr\"", "data = \"apc-1x1\""),
            "",
            "step[0].scenario: propeller.data",
        ),
    ] {
        let e = refused(&lesson_with(&scenario, extra));
        assert!(e.contains(names), "{names}: {e}");
    }
}

#[test]
fn placeholders_are_read_and_filled() {
    let p = placeholders("a {peak_rate_rad_s} b {ratio_to_preset:normal} c").unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p[1].key, "ratio_to_preset:normal");
    assert_eq!(p[1].preset, Some(tiltlab::physics::presets::Preset::Normal));
    let text = fill(
        "peak {peak_rate_rad_s}, {ratio_to_preset:normal} x, {lift_lost_n}",
        |p| match p.quantity.name {
            "peak_rate_rad_s" => Some(0.952_002_9),
            "ratio_to_preset" => Some(5.5278),
            _ => None,
        },
    );
    assert_eq!(text, "peak 0.952, 5.53 x, (not flown yet)");
    assert!(placeholders("{unclosed").is_err());
}
