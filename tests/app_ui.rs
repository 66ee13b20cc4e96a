//! The whole app, headless (egui_kittest on wgpu): moving a tilt slider the
//! way a user (or a screen reader) does reaches the physics on the next step,
//! the preset buttons switch configurations, and the rendered app shows the
//! 3D view's thrust arrows.
#![cfg(all(feature = "viewer", not(target_arch = "wasm32")))]

mod gpu;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use tiltlab::app::{AppOptions, TiltlabApp};

fn harness() -> Harness<'static, TiltlabApp> {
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
    assert_eq!(h.state().live.config.preset, "vtail");
    let before = h.state().live.vehicle().motors[0].thrust_dir_body();
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "M1 βx°")
        .set_value_accesskit(20.0);
    h.step();
    h.step();
    let app = h.state();
    assert_eq!(app.live.config.motors[0].tilt_deg[0], 20.0);
    assert_eq!(app.live.config.preset, "custom");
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
    assert_eq!(h.state().live.config.preset, "dihedral");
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
    h.get_by_label("Control effectiveness").click();
    h.step();
    h.step();
    h.get_by_label_contains("rank 4 of 4");
    h.get_by_label_contains("authority at trim");
    // M1's thrust moment about roll per newton: -r_y = -0.2 N m/N, shown in the grid.
    h.get_by_label("-0.200");
}
