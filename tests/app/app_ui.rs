//! The whole app, headless (egui_kittest on wgpu): moving a tilt slider the
//! way a user (or a screen reader) does reaches the physics on the next step,
//! the preset buttons switch configurations, and the rendered app shows the
//! 3D view's thrust arrows.

use crate::gpu;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use tiltlab::app::{AppOptions, TiltlabApp};

pub(crate) fn harness() -> Harness<'static, TiltlabApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .with_max_steps(8)
        .wgpu()
        .build_eframe(|cc| {
            TiltlabApp::new(
                cc,
                AppOptions {
                    depth_format: None,
                    restore: false,
                },
            )
        })
}

#[test]
fn moving_a_tilt_slider_changes_the_physics() {
    let mut h = harness();
    h.step();
    assert_eq!(
        h.state().live.config.preset.map_or("custom", |p| p.key()),
        "vtail"
    );
    let before = h.state().live.vehicle().motors[0].thrust_dir_body();
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "M1 βx°")
        .set_value_accesskit(20.0);
    h.step();
    h.step();
    let app = h.state();
    assert_eq!(app.live.config.motors[0].tilt_deg[0], 20.0);
    assert_eq!(
        app.live.config.preset.map_or("custom", |p| p.key()),
        "custom"
    );
    let after = app.live.vehicle().motors[0].thrust_dir_body();
    assert!(
        (after.y - 20f64.to_radians().sin()).abs() < 1e-12,
        "{before:?} -> {after:?}"
    );
    // The sideways thrust now pushes the vehicle toward +y once time runs.
    let t0 = app.live.t_s();
    for _ in 0..3 {
        h.state_mut().live.advance(0.1);
    }
    let s = h.state().live.state();
    assert!(h.state().live.t_s() > t0 + 0.29);
    assert!(
        s.velocity_nav_m_s.y > 0.05 || s.rate_body_rad_s.length() > 0.01,
        "{s:?}"
    );
}

#[test]
fn preset_buttons_switch_the_configuration() {
    let mut h = harness();
    h.step();
    h.get_by_label("Dihedral").click();
    h.step();
    let m = &h.state().live.config.motors;
    assert_eq!(m[0].tilt_deg, [-14.0, -14.0]);
    assert_eq!(
        h.state().live.config.preset.map_or("custom", |p| p.key()),
        "dihedral"
    );
}

#[test]
fn the_rendered_app_shows_the_thrust_arrows() {
    let mut h = harness();
    h.step();
    h.step();
    let img = h.render().expect("render");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-images");
    std::fs::create_dir_all(&dir).unwrap();
    img.save(dir.join("app.png")).unwrap();
    let yellow = img.pixels().filter(|p| gpu::is_thrust_yellow(p.0)).count();
    assert!(
        yellow > 200,
        "only {yellow} thrust-yellow pixels in the app image"
    );
}

#[test]
fn the_effectiveness_panel_shows_the_rank_and_authority() {
    let mut h = harness();
    h.step();
    // Room in the panel: close the open section above.
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Control effectiveness").click();
    h.step();
    h.step();
    h.get_by_label_contains("rank 4 of 4");
    h.get_by_label_contains("authority at trim");
    // M1's thrust moment about roll per newton: -r_y = -0.2 N m/N, shown in the grid.
    h.get_by_label("-0.200");
    // The control authority index: the V-tail can hover with authority to
    // spare, and not with a motor out (a quad on three motors cannot).
    h.get_by_label_contains("controllable at hover");
    assert!(h.query_by_label_contains("not controllable").is_none());
    h.get_by_role_and_label(egui::accesskit::Role::CheckBox, "M1")
        .click();
    h.step();
    h.step();
    h.get_by_label_contains("not controllable at hover");
}

#[test]
fn stabilised_mode_flies_from_the_keyboard() {
    let mut h = harness();
    h.step();
    h.get_by_label("stabilised").click();
    h.step();
    assert!(h.state().live.stabilised());
    h.get_by_label_contains("Keys: W/S pitch");
    // Holding D rolls right at half stick (shift for full).
    h.key_down(egui::Key::D);
    h.step();
    h.step();
    assert_eq!(h.state().live.sticks.roll, 0.5);
    for _ in 0..10 {
        h.state_mut().live.advance(0.1);
    }
    let roll = h.state().live.state().euler_rad().roll;
    assert!(
        (roll - 15f64.to_radians()).abs() < 1f64.to_radians(),
        "{roll}"
    );
    // Let go: the stick centres.
    h.key_up(egui::Key::D);
    h.step();
    h.step();
    assert_eq!(h.state().live.sticks.roll, 0.0);
    // Back to direct commands: the sliders take over at the speeds last flown.
    h.get_by_label("direct motor commands").click();
    h.step();
    assert!(!h.state().live.stabilised());
}

#[test]
fn compare_and_sweep_panels_work_from_their_buttons() {
    let mut h = harness();
    h.step();
    // Room in the panel: close the open section above.
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Compare configurations").click();
    h.step();
    h.get_by_role_and_label(egui::accesskit::Role::CheckBox, "Normal")
        .click();
    h.step();
    h.step();
    let ghosts: Vec<String> = h
        .state()
        .live
        .ghosts
        .iter()
        .map(|g| g.label.clone())
        .collect();
    assert_eq!(ghosts, ["Normal"]);
    h.get_by_label_contains("ghost 1: Normal");
    // The ghost is in the frame's geometry: more triangles than the vehicle alone.
    let with = tiltlab::app::build_mesh(&h.state().live, &h.state().scene);
    h.state_mut().live.remove_ghost(0);
    let without = tiltlab::app::build_mesh(&h.state().live, &h.state().scene);
    assert!(with.triangles.len() > without.triangles.len());
    h.get_by_label("Compare configurations").click();
    h.step();
    h.get_by_label("Tilt sweep").click();
    h.step();
    h.get_by_label("sweep V-tail 0..45°").click();
    h.step();
    h.step();
    h.get_by_label_contains("V-tail (APC 9x4.5MR)");
}

#[test]
fn pasted_px4_parameters_replace_the_configuration_or_are_refused() {
    let mut h = harness();
    h.step();
    // Room in the panel: close the open section above.
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Share and keep").click();
    h.step();
    // The dihedral preset's own export, pasted back.
    let v = tiltlab::physics::presets::Preset::Dihedral
        .vehicle(&tiltlab::formats::propeller_csv::apc_9x45mr());
    let rpm = tiltlab::physics::trim::trim(&v, &Default::default())
        .unwrap()
        .rpm;
    let text = tiltlab::formats::px4::export_params(
        &tiltlab::formats::px4::rotors(&v, &rpm).unwrap(),
        "test",
    );
    h.state_mut().px4_paste_for_test(&text);
    h.get_by_label("Import pasted PX4 parameters")
        .click_accesskit();
    h.step();
    let c = &h.state().live.config;
    assert!(
        h.state().live.notice.is_none(),
        "{:?}",
        h.state().live.notice
    );
    assert_eq!(c.preset.map_or("custom", |p| p.key()), "dihedral", "{c:?}");
    assert!((c.motors[0].tilt_deg[0] + 14.0).abs() < 1e-9);
    // Garbage is refused with a message and the configuration stays.
    h.state_mut().px4_paste_for_test("CA_ROTOR_COUNT = banana");
    h.get_by_label("Import pasted PX4 parameters")
        .click_accesskit();
    h.step();
    assert_eq!(
        h.state().live.config.preset.map_or("custom", |p| p.key()),
        "dihedral"
    );
    assert!(h
        .state()
        .live
        .notice
        .as_deref()
        .unwrap_or("")
        .starts_with("PX4 parameters:"));
}

/// A file dropped onto the window, as the native integration hands it over.
#[derive(Debug)]
struct Dropped {
    path: std::path::PathBuf,
    bytes: Vec<u8>,
}

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.path
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        Ok(self.bytes.clone())
    }
}

/// The last validation replay's largest roll divergence, rad.
fn roll_divergence(h: &Harness<'static, TiltlabApp>) -> f64 {
    let result = h.state().validation.result.as_ref().expect("a replay ran");
    let r = result.as_ref().expect("the replay succeeded");
    r.summary
        .max_divergence
        .roll
        .map(|d| d.rad)
        .expect("the log has roll")
}

fn drop_file(h: &mut Harness<'static, TiltlabApp>, name: &str, bytes: &[u8]) {
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped {
            path: name.into(),
            bytes: bytes.to_vec(),
        }));
    h.step();
}

#[test]
fn dropped_flight_log_and_bench_table_replay_in_the_app() {
    let mut h = harness();
    h.step();
    h.get_by_label("Validation replay (flight log)")
        .click_accesskit();
    h.step();
    // A CSV that is neither is refused with a message.
    drop_file(&mut h, "notes.csv", b"a,b\n1,2\n");
    let notice = h.state().live.notice.clone().unwrap_or_default();
    assert!(notice.starts_with("notes.csv:"), "{notice}");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/validation");
    drop_file(
        &mut h,
        "log_exact.csv",
        &std::fs::read(dir.join("log_exact.csv")).unwrap(),
    );
    drop_file(
        &mut h,
        "bench.csv",
        &std::fs::read(dir.join("bench.csv")).unwrap(),
    );
    h.get_by_label_contains("log: log_exact.csv (601 rows, 4 motors)");
    h.get_by_label("Replay").click_accesskit();
    h.step();
    h.step();
    // The app's V-tail is the model the example was generated with: zero divergence.
    let d = roll_divergence(&h);
    assert!(d < 1e-9, "{d}");
    h.get_by_label("roll: 0.0000 rad at 0.00 s");
    // The example button loads the mismatched log; the paper-style corrections recover it.
    h.get_by_label_contains("Load the example")
        .click_accesskit();
    h.step();
    h.state_mut().run_validation();
    let d = roll_divergence(&h);
    assert!(d > 0.1, "{d}");
    h.state_mut().validation.motor_rpm_scale = [1.0, 1.045, 1.0, 1.0];
    h.state_mut().validation.arm_delta_mm = [3.0; 4];
    h.state_mut().run_validation();
    let d = roll_divergence(&h);
    assert!(d < 1e-9, "{d}");
}

#[test]
fn space_pauses_the_period_steps_and_flight_keys_say_where_they_fly() {
    let mut h = harness();
    h.step();
    assert!(!h.state().live.paused);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().live.paused);
    // Step sizes: 10 ms chosen, then `.` advances exactly 10 steps, paused.
    h.get_by_label("10 ms").click();
    h.step();
    let before = h.state().live.steps_total();
    h.key_press(egui::Key::Period);
    h.step();
    assert_eq!(h.state().live.steps_total(), before + 10);
    assert!(h.state().live.paused);
    h.get_by_label("Step").click();
    h.step();
    assert_eq!(h.state().live.steps_total(), before + 20);
    // In direct mode a flight key does nothing but say how to fly with it.
    assert!(!h.state().live.stabilised());
    h.key_press(egui::Key::W);
    h.step();
    let info = h.state().live.info.clone().unwrap_or_default();
    assert!(info.contains("stabilised"), "{info}");
    assert_eq!(h.state().live.sticks.pitch, 0.0);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(!h.state().live.paused);
}

#[test]
fn copying_the_share_link_says_so() {
    let mut h = harness();
    h.step();
    // Close the open section above, so that "Share and keep" fits in the panel.
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Share and keep").click();
    h.step();
    h.get_by_label("Copy share link").click();
    h.step();
    h.step();
    let info = h.state().live.info.clone().unwrap_or_default();
    assert_eq!(info, "share link copied to the clipboard");
    assert!(h.state().live.notice.is_none());
}

/// Hovers `node` until its tooltip shows, then returns whether a label
/// containing `text` is on screen.
fn tooltip_shows(h: &mut Harness<'static, TiltlabApp>, label: &str, text: &str) -> bool {
    // A slider's text is a second node with its label: the first one will do.
    h.get_all_by_label(label)
        .next()
        .expect("the control is there")
        .hover();
    for _ in 0..4 {
        h.step();
        if h.query_all_by_label_contains(text).next().is_some() {
            return true;
        }
    }
    false
}

#[test]
fn every_symbol_and_gain_axis_has_a_tooltip() {
    let mut h = harness();
    h.ctx.all_styles_mut(|s| s.interaction.tooltip_delay = 0.0);
    h.step();
    h.get_by_label("Start exploring").click();
    h.step();
    // Tilt symbols.
    assert!(tooltip_shows(&mut h, "M1 βx°", "tilt about body x"));
    assert!(tooltip_shows(&mut h, "M1 βy°", "tilt about body y"));
    // The plots' symbols, on their legends.
    assert!(tooltip_shows(&mut h, "J", "advance ratio"));
    assert!(tooltip_shows(
        &mut h,
        "V axial m/s",
        "along its thrust axis"
    ));
    assert!(tooltip_shows(
        &mut h,
        "angles °",
        "rad in files and the API"
    ));
    // Each motor's speed and thrust beside its slider: J, CT and CP explained.
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Motor speeds").click();
    h.step();
    h.get_all_by_label_contains(" rpm  ")
        .next()
        .expect("a motor reading")
        .hover();
    let mut found = false;
    for _ in 0..4 {
        h.step();
        found |= h
            .query_all_by_label_contains("thrust coefficient")
            .next()
            .is_some();
    }
    assert!(found, "no CT/CP tooltip on the motor reading");
    // The controller gains: each column names its axis.
    h.get_by_label("Motor speeds").click();
    h.step();
    h.get_by_label("stabilised").click();
    h.step();
    h.step();
    h.get_by_label("Controller gains").click();
    h.step();
    h.step();
    assert!(tooltip_shows(
        &mut h,
        "rate P 1/s",
        "angular acceleration per rad/s"
    ));
    for axis in ["roll", "pitch", "yaw"] {
        assert!(
            h.query_all_by_label(axis).next().is_some(),
            "no {axis} column over the gains"
        );
    }
}

#[test]
fn the_native_file_picker_opens_a_scenario_from_a_folder() {
    let mut h = harness();
    h.step();
    h.get_by_label("Start exploring").click();
    h.step();
    h.get_by_label("Tilts and spins").click();
    h.step();
    h.get_by_label("Share and keep").click();
    h.step();
    h.get_by_label("Open a file…").click();
    for _ in 0..4 {
        h.step();
    }
    // The working directory of the tests is the crate root.
    assert!(
        h.query_by_label("Cancel").is_some(),
        "the picker is open ({:?})",
        h.state().live.notice
    );
    assert!(
        h.query_by_label("Cargo.toml").is_some(),
        "the picker lists the folder"
    );
    h.get_by_label("assets/").click();
    h.step();
    h.step();
    h.get_by_label("validation/").click();
    h.step();
    h.step();
    assert!(h.query_by_label("bench.csv").is_some());
    h.get_by_label("vtail.toml").click();
    for _ in 0..3 {
        h.step();
    }
    assert!(h.query_by_label("Cancel").is_none(), "the picker closes");
    let app = h.state();
    assert!(app.live.notice.is_none(), "{:?}", app.live.notice);
    assert_eq!(
        app.live.config.preset.map_or("custom", |p| p.key()),
        "vtail"
    );
}
