//! Any vehicle in the app: the frame presets, the top view's drag with
//! snap and mirroring, undo and redo, motor rows (add, duplicate, remove,
//! fail), ACAI following a failure, setConfig's motors, and the tricopter's
//! servo trim. Driven the way a user does (kittest, accesskit actions and
//! pointer drags).

use egui_kittest::kittest::Queryable;

use crate::app_ui::harness;

type H = egui_kittest::Harness<'static, tiltlab::app::TiltlabApp>;

/// A few frames (the app repaints while the physics runs, so it never idles).
fn settle(h: &mut H) {
    for _ in 0..3 {
        h.step();
    }
}

fn open_geometry(h: &mut H) {
    h.get_by_label("Frame geometry (top view)")
        .click_accesskit();
    settle(h);
}

fn choose_frame(h: &mut H, label: &str) {
    h.get_by_label("frames").click_accesskit();
    settle(h);
    h.get_by_label(label).click_accesskit();
    settle(h);
}

#[test]
fn a_frame_preset_opens_with_its_motors_trimmed_and_its_acai() {
    let mut h = harness();
    settle(&mut h);
    choose_frame(&mut h, "Hexa X");
    let live = &h.state().live;
    assert_eq!(live.config.preset_key(), "hexa-x");
    assert_eq!(live.vehicle().motors.len(), 6);
    let state = live.live_state("test");
    assert_eq!(state.motors.len(), 6);
    assert_eq!(state.rpm.len(), 6);
    let trim = live.main.trim().unwrap().to_vec();
    assert_eq!(live.config.rpm_commands(), trim);
    let acai = state.acai.unwrap();
    assert!(acai.controllable && acai.acai > 0.1, "{acai:?}");
}

#[test]
fn failing_a_hexa_motor_from_its_row_updates_acai_and_the_verdict() {
    let mut h = harness();
    settle(&mut h);
    choose_frame(&mut h, "Hexa X");
    open_geometry(&mut h);
    let before = h.state().live.live_state("t").acai.unwrap();
    // The first "failed" box is M1's.
    h.get_all_by_label("failed")
        .next()
        .unwrap()
        .click_accesskit();
    settle(&mut h);
    let live = &h.state().live;
    assert!(live.config.motors[0].failed);
    assert_eq!(
        live.vehicle().motors[0].state,
        tiltlab::physics::MotorState::Failed
    );
    let after = live.live_state("t").acai.unwrap();
    assert!(
        before.controllable && !after.controllable,
        "{before:?} {after:?}"
    );
    // The section's ACAI line says so too.
    h.get_by_label("Control effectiveness").click_accesskit();
    settle(&mut h);
    h.get_by_label_contains("not controllable at hover");
    // Undo restores the motor.
    h.get_by_label("Undo").click_accesskit();
    settle(&mut h);
    assert!(!h.state().live.config.motors[0].failed);
    h.get_by_label("Redo").click_accesskit();
    settle(&mut h);
    assert!(h.state().live.config.motors[0].failed);
}

#[test]
fn dragging_a_motor_in_the_top_view_moves_it_with_a_5_mm_snap_and_its_mirror() {
    let mut h = harness();
    settle(&mut h);
    // The paper's V-tail: M1 front-right (0.2, 0.2), M4 rear-right... the
    // left-right partner of M1 (0.2, 0.2) is M3 (0.2, -0.2).
    open_geometry(&mut h);
    h.get_by_label("mirror left-right").click_accesskit();
    settle(&mut h);
    h.get_by_label("M1 in the top view").scroll_to_me();
    settle(&mut h);
    let handle = h.get_by_label("M1 in the top view");
    let start = handle.rect().center();
    assert!(start.y < 790.0, "the handle is on the screen: {start:?}");
    handle.hover();
    settle(&mut h);
    h.drag_at(start);
    settle(&mut h);
    // Right 20 px and up 10 px: further right (+y) and forward (+x).
    for k in 1..=4 {
        h.hover_at(start + egui::vec2(5.0 * k as f32, -2.5 * k as f32));
        settle(&mut h);
    }
    h.drop_at(start + egui::vec2(20.0, -10.0));
    settle(&mut h);
    let m = h.state().live.config.motors.clone();
    assert!(m[0].position_m[1] > 0.2 + 0.01, "{:?}", m[0].position_m);
    assert!(m[0].position_m[0] > 0.2, "{:?}", m[0].position_m);
    for x in &m[0].position_m[..2] {
        let mm = x * 1000.0;
        assert!((mm - (mm / 5.0).round() * 5.0).abs() < 1e-6, "{mm} mm");
    }
    // Its mirror image follows; the others stay.
    assert_eq!(m[2].position_m[0], m[0].position_m[0]);
    assert_eq!(m[2].position_m[1], -m[0].position_m[1]);
    assert_eq!(m[1].position_m, [-0.2, -0.2, 0.0]);
    // The physics follows at once.
    let v = h.state().live.vehicle().motors[0].position_body_m;
    assert_eq!(v.to_array(), m[0].position_m);
    // One drag is one undo.
    h.get_by_label("Undo").click_accesskit();
    settle(&mut h);
    assert_eq!(h.state().live.config.motors[0].position_m, [0.2, 0.2, 0.0]);
    assert_eq!(h.state().live.config.motors[2].position_m, [0.2, -0.2, 0.0]);
}

#[test]
fn motors_are_added_duplicated_and_removed_from_their_rows() {
    let mut h = harness();
    settle(&mut h);
    open_geometry(&mut h);
    h.get_by_label("Add motor").click_accesskit();
    settle(&mut h);
    assert_eq!(h.state().live.vehicle().motors.len(), 5);
    assert_eq!(h.state().live.config.preset_key(), "custom");
    h.get_all_by_label("Duplicate")
        .next()
        .unwrap()
        .click_accesskit();
    settle(&mut h);
    let m = &h.state().live.config.motors;
    assert_eq!(m.len(), 6);
    assert_eq!(m[1].position_m, [0.2, 0.25, 0.0]);
    h.get_all_by_label("Remove")
        .nth(1)
        .unwrap()
        .click_accesskit();
    settle(&mut h);
    h.get_all_by_label("Remove")
        .nth(4)
        .unwrap()
        .click_accesskit();
    settle(&mut h);
    assert_eq!(h.state().live.vehicle().motors.len(), 4);
    // Back on the paper's V-tail exactly.
    assert_eq!(h.state().live.config.preset_key(), "vtail");
    // Ctrl+Z undoes the last removal.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut h);
    assert_eq!(h.state().live.vehicle().motors.len(), 5);
}

#[test]
fn set_config_motors_replaces_the_vehicle_and_get_state_reports_each_motor() {
    let mut h = harness();
    settle(&mut h);
    let json = r#"{"motors": [
        {"position_m": [0.25, 0.0, 0.0], "spin": "cw"},
        {"position_m": [0.0, 0.25, 0.0], "spin": "ccw"},
        {"position_m": [-0.25, 0.0, 0.0], "spin": "cw", "failed": true},
        {"position_m": [0.0, -0.25, 0.0], "spin": "ccw", "tilt_deg": [0.0, 5.0]},
        {"position_m": [0.1, 0.1, -0.05], "spin": "cw", "stuck_rpm": 3000.0}
    ], "trim": true}"#;
    h.state_mut().live.apply_patch_json(json).unwrap();
    settle(&mut h);
    let s = h.state().live.live_state("t");
    assert_eq!(s.motors.len(), 5);
    assert_eq!(s.motors[4].position_m, [0.1, 0.1, -0.05]);
    assert!(s.motors[2].failed);
    assert_eq!(s.motors[4].stuck_rpm, Some(3000.0));
    assert_eq!(s.motors[3].tilt_deg, [0.0, 5.0]);
    assert_eq!(s.rpm.len(), 5);
    // A bad one is refused by name and changes nothing.
    let before = h.state().live.config.clone();
    for (bad, field) in [
        (r#"{"motors": []}"#, "motors"),
        (
            r#"{"motors": [{"position_m": [1e9, 0, 0], "spin": "cw"}]}"#,
            "motors[0].position_m[0]",
        ),
        (
            r#"{"motors": [{"position_m": [0, 0, 0], "spin": "up"}]}"#,
            "motors[0].spin",
        ),
        (
            r#"{"motors": [{"position_m": [0, 0, 0], "spin": "cw", "propeller": "apc-99x9"}]}"#,
            "motors[0].propeller",
        ),
        (r#"{"failed": [true]}"#, "failed"),
    ] {
        let e = h
            .state_mut()
            .live
            .apply_patch_json(bad)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(field), "{bad}: {e}");
        assert_eq!(h.state().live.config, before, "{bad}");
    }
}

#[test]
fn the_tricopter_trims_its_tail_servo_and_rests_banked_at_the_solved_attitude() {
    let mut h = harness();
    settle(&mut h);
    choose_frame(&mut h, "Tricopter");
    let live = &h.state().live;
    assert_eq!(live.config.preset_key(), "tricopter");
    let tail = live.config.motors[1].tilt_deg[0];
    assert!(tail.abs() > 0.5 && tail.abs() < 10.0, "tail {tail}");
    let e = live.state().euler_rad();
    assert!(e.roll.abs() > 1e-3, "banked: {e:?}");
    // The geometry section says what the trim solved.
    open_geometry(&mut h);
    let said = format!(
        "; M2 servo βx {tail:.2}° (solved); hovers at roll {:.2}°",
        e.roll.to_degrees()
    );
    h.get_by_label_contains(&said);
    // It hovers still there (open loop, a second).
    h.state_mut().live.paused = false;
    for _ in 0..10 {
        h.state_mut().live.advance(0.1);
    }
    let s = h.state().live.state();
    assert!(s.rate_body_rad_s.length() < 1e-4, "{:?}", s.rate_body_rad_s);
    assert!(
        s.velocity_nav_m_s.length() < 1e-3,
        "{:?}",
        s.velocity_nav_m_s
    );
}

/// A vehicle beyond the sliders' ranges (a 2 m, 8 kg frame with 60 deg
/// tilts, from a file or a link) is kept as it is while the sections show
/// their sliders, and when another slider of the same section is moved:
/// only what the user drags is clamped.
#[test]
fn values_beyond_a_sliders_range_are_not_clamped_by_showing_it() {
    let mut h = harness();
    settle(&mut h);
    let mut big = h.state().live.config.clone();
    big.set_radius_m(2.0);
    big.mass_kg = 8.0;
    big.motors[1].tilt_deg = [60.0, 0.0];
    h.state_mut().live.open(big.clone()).unwrap();
    let names: Vec<String> = tiltlab::app::sections::SECTIONS
        .iter()
        .map(|s| s.to_string())
        .collect();
    h.state_mut().sections.set_open(&names);
    settle(&mut h);
    // The sliders show the values as they are.
    let shown = format!("{:?}", h.get_all_by_label("mass kg").next().unwrap());
    assert!(shown.contains("numeric_value: 8.0"), "{shown}");
    // Another slider of the Vehicle section and of the tilts moved.
    h.get_all_by_label("Ixx kg m²")
        .next()
        .unwrap()
        .set_value_accesskit(0.02);
    settle(&mut h);
    h.get_all_by_label("M1 βx°")
        .next()
        .unwrap()
        .set_value_accesskit(5.0);
    settle(&mut h);
    let now = &h.state().live.config;
    assert_eq!(now.inertia_kg_m2[0], 0.02, "the edit went in");
    assert_eq!(now.motors[0].tilt_deg[0], 5.0, "the edit went in");
    assert_eq!(now.mass_kg, 8.0);
    assert_eq!(now.motors[1].tilt_deg, [60.0, 0.0]);
    assert!((now.radius_m() - 2.0).abs() < 1e-9, "{}", now.radius_m());
}

/// `setConfig({failed: [...]})`: `true` fails a motor, `false` makes it
/// work again, a stuck one too.
#[test]
fn set_config_failed_false_makes_a_stuck_motor_work_again() {
    let mut live = tiltlab::app::live::LiveSim::new(tiltlab::physics::presets::Preset::Normal);
    let mut c = live.config.clone();
    c.motors[2].stuck_rpm = Some(5200.0);
    live.open(c).unwrap();
    assert_eq!(
        live.vehicle().motors[2].state,
        tiltlab::physics::MotorState::Stuck { rpm: 5200.0 }
    );
    live.apply_patch_json(r#"{"failed": [true, false, false, false]}"#)
        .unwrap();
    assert!(live.config.motors[0].failed);
    assert_eq!(live.config.motors[2].stuck_rpm, None);
    assert!(live.vehicle().motors[2].state == tiltlab::physics::MotorState::Working);
}
