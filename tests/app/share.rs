//! Sharing and keeping work: the URL fragment restores a configuration, a
//! malformed link is refused by name and changes nothing, a scenario file
//! opens in the app; the fragment and the embedding API's JSON are fuzzed.

use proptest::prelude::*;
use tiltlab::app::config::LiveConfig;
use tiltlab::app::live::LiveSim;
use tiltlab::physics::presets::Preset;

#[test]
fn the_fragment_round_trips_a_configuration() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(r#"{"tilt_deg": [[1,2],[33,-4],[0,0],[-30,5]], "mass_kg": 1.7}"#)
        .unwrap();
    let frag = live.config.to_fragment();
    assert!(frag.starts_with("config=") && !frag.contains(' ') && !frag.contains('#'));
    let back = LiveConfig::from_fragment(&format!("#{frag}"))
        .unwrap()
        .unwrap();
    assert_eq!(back, live.config);
    assert_eq!(LiveConfig::from_fragment("").unwrap(), None);
    assert_eq!(LiveConfig::from_fragment("#").unwrap(), None);
}

#[test]
fn malformed_links_are_refused_by_name() {
    let good = LiveConfig::preset(Preset::Dihedral).to_fragment();
    for (frag, needle) in [
        ("#other=1".to_owned(), "expected"),
        ("#config=%7B".to_owned(), "share link"),
        ("#config=%ZZ".to_owned(), "escape"),
        ("#config=%E2%28".to_owned(), "UTF-8"),
        (good.replace("14.0", "95.0"), "tilt_deg"),
        (good.replace("1.2", "-1.2"), "mass_kg"),
        (good.replace("%22cw%22", "%22up%22"), "spin"),
        (format!("#config={}", "A".repeat(20000)), "longer"),
    ] {
        let err = LiveConfig::from_fragment(&frag).unwrap_err().to_string();
        assert!(err.contains(needle), "{frag:.60}: `{err}` lacks `{needle}`");
    }
}

#[test]
fn a_scenario_file_opens_in_the_app() {
    let text = std::process::Command::new(env!("CARGO_BIN_EXE_tiltlab"))
        .args(["scenario", "dihedral", "pitch"])
        .output()
        .unwrap()
        .stdout;
    let sc =
        tiltlab::formats::scenario::ScenarioFile::from_toml(std::str::from_utf8(&text).unwrap())
            .unwrap()
            .to_scenario(None)
            .unwrap();
    let config = LiveConfig::from_scenario(&sc).unwrap();
    assert_eq!(config.preset.map_or("custom", |p| p.key()), "dihedral");
    let hexa = tiltlab::formats::scenario::ScenarioFile::from_toml(include_str!(
        "../../scenarios/hexa_motor_failure.toml"
    ))
    .unwrap()
    .to_scenario(None)
    .unwrap();
    // Any vehicle opens as written, up to 16 motors.
    let c = LiveConfig::from_scenario(&hexa).unwrap();
    assert_eq!(c.motors.len(), 6);
    assert_eq!(c.motors[1].position_m, [0.0, 0.282842712475, 0.0]);
    let mut seven = hexa.clone();
    let mut extra = seven.vehicle.motors[0].clone();
    extra.position_body_m = glam::DVec3::new(0.05, 0.3, -0.02);
    seven.vehicle.motors.push(extra);
    let c = LiveConfig::from_scenario(&seven).unwrap();
    assert_eq!(c.motors.len(), 7);
    assert_eq!(c.motors[6].position_m, [0.05, 0.3, -0.02]);
    assert_eq!(c.preset, None);
    let mut many = hexa.clone();
    while many.vehicle.motors.len() < 17 {
        many.vehicle.motors.push(many.vehicle.motors[0].clone());
    }
    let e = LiveConfig::from_scenario(&many).unwrap_err().to_string();
    assert!(e.starts_with("motors: the app flies 1 to 16 motors"), "{e}");
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn fragments_never_panic(s in ".{0,300}") {
        if let Err(e) = LiveConfig::from_fragment(&s) {
            prop_assert!(e.to_string().starts_with("share link"), "{e}");
        }
        if let Err(e) = tiltlab::app::share::ShareView::from_fragment(&s) {
            prop_assert!(e.to_string().starts_with("share link"), "{e}");
        }
    }

    #[test]
    fn mutated_views_never_panic(k in 0usize..400, c in any::<char>()) {
        use tiltlab::app::share::ShareView;
        let sequences = tiltlab::formats::scenario::SequenceTables::from_sequences(&[tiltlab::physics::sequences::Sequence {
            shape: tiltlab::physics::sequences::Shape::Chirp { start_hz: 1.0, end_hz: 4.0 },
            channel: tiltlab::physics::sequences::Channel::Motor(2),
            start_s: 0.5,
            duration_s: 1.0,
            amplitude: 80.0,
        }]);
        let view = ShareView { stabilised: true, compare: vec![Preset::Normal], camera: Some(Default::default()), open_panels: vec!["View".into()], sequences };
        let good = view.fragment(&LiveConfig::preset(Preset::VTail));
        let mut chars: Vec<char> = good.chars().collect();
        let k = k % chars.len();
        chars[k] = c;
        let s: String = chars.into_iter().collect();
        if let Ok(Some(v)) = ShareView::from_fragment(&s) {
            prop_assert!(v.check().is_ok());
        }
    }

    #[test]
    fn mutated_fragments_never_panic(k in 0usize..400, c in any::<char>()) {
        let good = LiveConfig::preset(Preset::VTail).to_fragment();
        let mut chars: Vec<char> = good.chars().collect();
        let k = k % chars.len();
        chars[k] = c;
        let s: String = chars.into_iter().collect();
        if let Ok(Some(cfg)) = LiveConfig::from_fragment(&s) {
            prop_assert!(cfg.to_vehicle().is_ok());
        }
    }

    #[test]
    fn set_config_json_never_panics(json in r#"\{("(tilt_deg|rpm|mass_kg|preset|paused|time_scale|spin|arm_m|base_rpm|inertia_kg_m2|trim|propeller|failed)": (-?[0-9]{1,4}(\.[0-9])?|1e308|NaN|"[a-z]{0,6}"|\[[-0-9., \[\]]{0,40}\]|true|null),? ?){0,4}\}"#) {
        let mut live = LiveSim::new(Preset::Normal);
        let before = live.config.clone();
        match live.apply_patch_json(&json) {
            Ok(()) => prop_assert!(live.vehicle().validate().is_ok()),
            Err(e) => {
                prop_assert!(e.to_string().contains(':'), "{e}");
                prop_assert_eq!(&live.config, &before);
            }
        }
    }
}

/// Links written by the build before the configuration's names became enums
/// (`tests/data/share_links_v1.txt`, captured from commit b0866f7; they carry
/// `arm_m` and no motor positions): each still opens, to the same
/// configuration, and its link written now (with positions) opens to it too.
#[test]
fn share_links_from_the_previous_build_still_open() {
    use tiltlab::physics::presets::Preset;
    let links: Vec<&str> = include_str!("../data/share_links_v1.txt").lines().collect();
    assert_eq!(links.len(), 4);
    for (link, preset) in links.iter().zip(Preset::ALL) {
        let c = LiveConfig::from_fragment(link).unwrap().unwrap();
        assert_eq!(
            c.preset,
            Some(tiltlab::physics::frames::VehiclePreset::Paper(preset))
        );
        assert_eq!(c.base_rpm, 5200.0);
        assert_eq!(c.motors, LiveConfig::preset(preset).motors);
        let again = LiveConfig::from_fragment(&c.to_fragment())
            .unwrap()
            .unwrap();
        assert_eq!(again, c);
    }
    let c = LiveConfig::from_fragment(links[3]).unwrap().unwrap();
    assert_eq!(c.preset, None);
    assert_eq!(c.motors[1].tilt_deg, [12.5, -3.0]);
    assert_eq!(c.motors[2].spin, tiltlab::physics::Spin::Cw);
    assert_eq!(c.mass_kg, 1.37);
    assert_eq!(c.options.model.motor_time_constant_s, 0.02);
    assert_eq!(c.options.model.rotor_drag_n_per_m_s_per_rev_s, 0.001);
    assert_eq!(c.options.wind_nav_m_s, [1.0, -2.0, 0.5]);
    assert_eq!(c.rpm_commands(), vec![5100.0, 5400.5, 5000.0, 5600.25]);
    // Its arm_m of 0.23 m puts the motors at the paper's layout times 0.23.
    assert_eq!(c.motors[1].position_m, [-0.23, -0.23, 0.0]);
    assert_eq!(
        LiveConfig::from_fragment(&c.to_fragment())
            .unwrap()
            .unwrap(),
        c
    );
}

/// The options object is one flat JSON object whose unknown keys are refused by name.
#[test]
fn unknown_option_keys_are_refused_by_name() {
    let mut c = LiveConfig::preset(Preset::VTail);
    c.options.model.drag_linear_n_per_m_s = 0.5;
    let json = serde_json::to_string(&c).unwrap();
    assert!(
        json.contains("\"options\":{\"motor_time_constant_s\":0.0,\"drag_linear_n_per_m_s\":0.5")
    );
    let bad = json.replace("\"drag_linear_n_per_m_s\"", "\"drag_lineer\"");
    let e = LiveConfig::from_fragment(&format!("config={}", bad.replace('"', "%22")))
        .unwrap_err()
        .to_string();
    assert!(e.contains("options") && e.contains("drag_lineer"), "{e}");
    let bad = json.replace("\"wind_nav_m_s\":[0.0,0.0,0.0]", "\"wind_nav_m_s\":3");
    let e = LiveConfig::from_fragment(&format!("config={}", bad.replace('"', "%22")))
        .unwrap_err()
        .to_string();
    assert!(e.contains("wind_nav_m_s"), "{e}");
}

#[test]
fn the_view_part_round_trips_and_old_links_have_none() {
    use tiltlab::app::share::ShareView;
    use tiltlab::app::view::camera::OrbitCamera;
    let config = LiveConfig::preset(Preset::VTail);
    let view = ShareView {
        stabilised: true,
        compare: vec![Preset::Normal, Preset::Dihedral],
        camera: Some(OrbitCamera {
            yaw_rad: 1.25,
            distance_m: 3.5,
            ..OrbitCamera::default()
        }),
        open_panels: vec!["Flight mode".into(), "Compare configurations".into()],
        sequences: tiltlab::formats::scenario::SequenceTables::from_sequences(&[
            tiltlab::physics::sequences::Sequence {
                shape: tiltlab::physics::sequences::Shape::Doublet,
                channel: tiltlab::physics::sequences::Channel::Axis(
                    tiltlab::physics::sequences::DriveAxis::Pitch,
                ),
                start_s: 0.25,
                duration_s: 0.5,
                amplitude: -0.02,
            },
        ]),
    };
    let frag = view.fragment(&config);
    assert!(frag.starts_with(&config.to_fragment()));
    assert_eq!(ShareView::from_fragment(&frag).unwrap(), Some(view));
    // The configuration part reads the same with or without the view.
    assert_eq!(
        LiveConfig::from_fragment(&frag).unwrap(),
        Some(config.clone())
    );
    assert_eq!(
        ShareView::from_fragment(&config.to_fragment()).unwrap(),
        None
    );
}

#[test]
fn a_hostile_view_is_refused_by_name() {
    use tiltlab::app::share::ShareView;
    let base = LiveConfig::preset(Preset::Normal).to_fragment();
    let enc = |json: &str| {
        json.bytes()
            .map(|b| format!("%{b:02X}"))
            .collect::<String>()
    };
    for (json, field) in [
        (
            r#"{"compare":["normal","dihedral","vtail"]}"#,
            "view.compare",
        ),
        (r#"{"open_panels":["<script>"]}"#, "view.open_panels[0]"),
        (
            r#"{"camera":{"target":[0,0,0],"yaw_rad":0,"pitch_rad":0,"distance_m":0,"fov_y_rad":0.7,"follow":true}}"#,
            "view.camera.distance_m",
        ),
        (
            r#"{"camera":{"target":[1e30,0,0],"yaw_rad":0,"pitch_rad":0,"distance_m":2,"fov_y_rad":0.7,"follow":true}}"#,
            "view.camera.target[0]",
        ),
        (r#"{"stabilised":"yes"}"#, "view.stabilised"),
        (
            r#"{"sequences":{"doublets":[{"axis":"sideways","start_s":0,"duration_s":1,"amplitude_n_m":1}]}}"#,
            "view.sequences.doublets[0].axis",
        ),
        (r#"{"zoom":2}"#, "view"),
    ] {
        let e = ShareView::from_fragment(&format!("{base}&view={}", enc(json)))
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{json}: {e}");
    }
    let e = ShareView::from_fragment(&format!("{base}&other=1"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("&view="), "{e}");
}

/// The saved session is stored by eframe as RON: every kind of
/// configuration (options, a frame, failed, stuck, servo and propeller
/// motors) must come back from it as it was, or a reload starts fresh.
#[test]
fn configurations_round_trip_through_the_session_format() {
    let mut live = LiveSim::new(Preset::VTail);
    live.apply_patch_json(r#"{"tilt_deg": [[0,0],[17,0],[0,0],[-17,0]]}"#)
        .unwrap();
    let mut configs = vec![live.config.clone()];
    live.apply_patch_json(r#"{"preset": "tricopter", "trim": true, "options": {"motor_time_constant_s": 0.02, "wind_nav_m_s": [1, 0, 0]}}"#)
        .unwrap();
    live.apply_patch_json(r#"{"propeller": "apc-10x4.7sf", "failed": [false, false, true]}"#)
        .unwrap();
    configs.push(live.config.clone());
    let mut stuck = LiveConfig::preset(Preset::Normal);
    stuck.motors[1].stuck_rpm = Some(5100.0);
    configs.push(stuck);
    for c in configs {
        let text = ron::ser::to_string(&c).unwrap();
        let back: LiveConfig = ron::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
        assert_eq!(back, c, "{text}");
    }
}
