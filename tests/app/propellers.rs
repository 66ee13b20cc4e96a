//! The propeller library in the app: a propeller chosen for every motor or
//! for one changes the vehicle and its trim; the choice travels in share
//! links, scenario files and `setConfig`; names outside the library and
//! propellers the app cannot fly are refused by name, keeping the
//! configuration. The propellers section's combo boxes are pressed.

use egui_kittest::kittest::Queryable;
use tiltlab::app::config::LiveConfig;
use tiltlab::app::live::LiveSim;
use tiltlab::formats::scenario::ScenarioFile;
use tiltlab::physics::presets::Preset;

use crate::app_ui::harness;

/// A few frames (the app repaints while the physics runs, so it never idles).
fn settle(h: &mut egui_kittest::Harness<'static, tiltlab::app::TiltlabApp>) {
    for _ in 0..3 {
        h.step();
    }
}

fn trim_rpm(live: &LiveSim) -> Vec<f64> {
    live.main.trim().unwrap().to_vec()
}

#[test]
fn a_bigger_propeller_for_every_motor_hovers_slower() {
    let mut live = LiveSim::new(Preset::Normal);
    let before = trim_rpm(&live);
    live.apply_patch_json(r#"{"propeller": "apc-10x4.7sf"}"#)
        .unwrap();
    assert!(live
        .config
        .motors
        .iter()
        .all(|m| m.propeller == "apc-10x4.7sf"));
    for m in &live.vehicle().motors {
        assert_eq!(m.propeller.name, "apc-10x4.7sf");
        assert_eq!(m.propeller.diameter_m, 0.254);
    }
    let after = trim_rpm(&live);
    // The same thrust from a larger disc takes fewer revolutions.
    for (b, a) in before.iter().zip(&after) {
        assert!(*a < 0.95 * b, "10x4.7SF trim {a} rpm, 9x4.5MR {b} rpm");
    }
    // The state the page reads says which propeller each motor turns.
    let state = live.live_state("test");
    assert!(state.motors.iter().all(|m| m.propeller == "apc-10x4.7sf"));
    assert_eq!(state.trim_rpm.as_deref(), Some(after.as_slice()));
    assert!(
        state.fetching.is_empty(),
        "natively every table is built in"
    );
}

#[test]
fn one_motor_on_another_propeller_breaks_the_symmetric_trim() {
    let mut live = LiveSim::new(Preset::Normal);
    let mut motors: Vec<serde_json::Value> = live
        .config
        .motors
        .iter()
        .map(|m| {
            serde_json::json!({"position_m": m.position_m, "tilt_deg": m.tilt_deg, "spin": m.spin})
        })
        .collect();
    motors[2]["propeller"] = "apc-8x4.5mr".into();
    live.apply_patch_json(&serde_json::json!({ "motors": motors }).to_string())
        .unwrap();
    assert_eq!(live.vehicle().motors[2].propeller.name, "apc-8x4.5mr");
    assert_eq!(live.vehicle().motors[0].propeller.name, "apc-9x4.5mr");
    let t = trim_rpm(&live);
    // The smaller propeller must turn faster than the others to hold its corner.
    assert!(t[2] > t[0] * 1.05, "{t:?}");
}

#[test]
fn unknown_propellers_are_refused_by_name_and_change_nothing() {
    let mut live = LiveSim::new(Preset::VTail);
    let before = live.config.clone();
    for (json, field) in [
        (r#"{"propeller": "apc-99x1"}"#, "propeller"),
        (r#"{"propeller": 7}"#, "propeller"),
        (
            r#"{"motors": [{"position_m": [0,0,0], "spin": "cw", "propeller": "../../etc/passwd"}]}"#,
            "motors[0].propeller",
        ),
    ] {
        let e = live.apply_patch_json(json).unwrap_err().to_string();
        assert!(e.starts_with(field), "{json}: {e}");
        assert_eq!(live.config, before);
    }
    // A link naming an unknown table is refused by name.
    let frag = live.config.to_fragment();
    let mut c = LiveConfig::from_fragment(&frag).unwrap().unwrap();
    c.motors[1].propeller = "apc-nope".into();
    let e = c.to_vehicle().unwrap_err().to_string();
    assert!(e.starts_with("motors[1].propeller"), "{e}");
    assert!(live.open(c).is_err());
    assert_eq!(live.config, before);
}

#[test]
fn the_propeller_travels_in_links_and_scenario_files() {
    let mut live = LiveSim::new(Preset::Dihedral);
    live.apply_patch_json(r#"{"propeller": "apc-13x6.5e"}"#)
        .unwrap();
    let back = LiveConfig::from_fragment(&live.config.to_fragment())
        .unwrap()
        .unwrap();
    assert_eq!(back, live.config);
    // The default propeller is left out of links (old links stay short and still open).
    let plain = LiveConfig::preset(Preset::Dihedral).to_fragment();
    assert!(!plain.contains("propeller"), "{plain}");
    // Scenario file out and in again.
    let toml = live.scenario_toml().unwrap();
    assert!(toml.contains("apc-13x6.5e"), "{toml}");
    let sc = ScenarioFile::from_toml(&toml)
        .unwrap()
        .to_scenario(None)
        .unwrap();
    let opened = LiveConfig::from_scenario(&sc).unwrap();
    assert!(opened.motors.iter().all(|m| m.propeller == "apc-13x6.5e"));
}

#[test]
fn propellers_the_app_cannot_fly_are_refused_by_name() {
    let base = include_str!("../../scenarios/hexa_motor_failure.toml");
    let sc = ScenarioFile::from_toml(base)
        .unwrap()
        .to_scenario(None)
        .unwrap();
    // Constant coefficients.
    let mut constant = sc.clone();
    constant.vehicle.motors[0].propeller =
        tiltlab::physics::propeller::Propeller::constant(0.2, 0.1, 0.05).unwrap();
    let e = LiveConfig::from_scenario(&constant)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("motors[0].propeller"), "{e}");
    // A library table at another diameter.
    let mut wider = sc.clone();
    wider.vehicle.motors[3].propeller.diameter_m = 0.3;
    let e = LiveConfig::from_scenario(&wider).unwrap_err().to_string();
    assert!(e.starts_with("motors[3].propeller.diameter_m"), "{e}");
}

#[test]
fn the_propellers_section_sets_one_motor_or_all() {
    let mut h = harness();
    settle(&mut h);
    h.get_by_label("Propellers (CT, CP)").click_accesskit();
    settle(&mut h);
    // Every motor (the default): the vehicle stays symmetric and trims.
    h.get_by_label("propeller").click_accesskit();
    settle(&mut h);
    h.get_by_label("9x4.7SF, 0.2286 m").click_accesskit();
    settle(&mut h);
    let live = &h.state().live;
    assert!(live
        .config
        .motors
        .iter()
        .all(|m| m.propeller == "apc-9x4.7sf"));
    assert_eq!(
        live.config.preset_key(),
        "custom",
        "another propeller is not the paper's vehicle"
    );
    // The commands follow the new trim.
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.config.rpm_commands(), trim);
    // UIUC measured this one: the section says the dots are measured.
    h.get_by_label_contains("dots: measured by UIUC");
    // One motor.
    h.get_by_label("motors").click_accesskit();
    settle(&mut h);
    // The popup's entry (motor rows elsewhere are labelled M2 too).
    h.get_all_by_label("M2").last().unwrap().click_accesskit();
    settle(&mut h);
    h.get_by_label("propeller").click_accesskit();
    settle(&mut h);
    h.get_by_label("10x4.5MR, 0.254 m").click_accesskit();
    settle(&mut h);
    let props: Vec<String> = h
        .state()
        .live
        .config
        .motors
        .iter()
        .map(|m| m.propeller.clone())
        .collect();
    assert_eq!(
        props,
        ["apc-9x4.7sf", "apc-10x4.5mr", "apc-9x4.7sf", "apc-9x4.7sf"]
    );
    // Undo takes the choice back.
    h.state_mut().live.undo();
    assert!(h
        .state()
        .live
        .config
        .motors
        .iter()
        .all(|m| m.propeller == "apc-9x4.7sf"));
}
