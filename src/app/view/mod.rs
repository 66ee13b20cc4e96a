//! The 3D view: camera, scene geometry, the wgpu renderer and its shader.

pub mod camera;
pub mod render;
pub mod scene;
pub mod teach;

use std::sync::Arc;

use egui::Color32;

use crate::app::live::LiveSim;
use camera::{render_from_nav, OrbitCamera};
use render::SceneCallback;
use scene::SceneOptions;

/// Where ghost `i` is drawn beside the vehicle in side-by-side compare mode:
/// alternately 1.4 m east and west, further out for each pair, m (NED).
pub fn ghost_offset_nav_m(i: usize) -> glam::DVec3 {
    let side = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
    glam::DVec3::new(0.0, side * 1.4 * (1 + i / 2) as f64, 0.0)
}

/// The frame's scene geometry (vehicle, ghosts, grid, trail), shared by the app and the tests.
pub fn build_mesh(live: &LiveSim, opts: &SceneOptions) -> scene::Mesh {
    let mut mesh = scene::Mesh::default();
    let state = live.state();
    scene::add_vehicle(
        &mut mesh,
        live.vehicle(),
        state,
        &live.motor_outputs(),
        opts,
        None,
    );
    for (i, g) in live.ghosts.iter().enumerate() {
        let mut s = *g.state();
        if opts.ghosts_side_by_side {
            s.position_nav_m += ghost_offset_nav_m(i);
        }
        let c = crate::app::panels::plots::ghost_colour(i).to_normalized_gamma_f32();
        let tint = [c[0], c[1], c[2], 0.7];
        scene::add_vehicle(
            &mut mesh,
            g.vehicle(),
            &s,
            &g.motor_outputs(),
            opts,
            Some(tint),
        );
    }
    if opts.show_lift_split || opts.show_moment_parts {
        // No parts (a vehicle the model refuses) draws no teaching arrows;
        // the panels say why.
        if let Ok(parts) = live.main.moment_parts() {
            if opts.show_lift_split {
                teach::add_lift_split(&mut mesh, live.vehicle(), state, &parts, opts);
            }
            if opts.show_moment_parts {
                teach::add_moment_parts(&mut mesh, state, &parts, opts);
            }
        }
    }
    if opts.show_grid {
        let around = render_from_nav(state.position_nav_m);
        scene::add_grid(
            &mut mesh,
            glam::Vec3::new(around.x, 0.0, around.z),
            3.0,
            0.25,
        );
    }
    if opts.show_trail {
        scene::add_trail(
            &mut mesh,
            live.main
                .trail
                .iter()
                .copied()
                .chain(std::iter::once(state.position_nav_m)),
        );
    }
    mesh
}

/// The 3D view: orbit, pan and zoom with the pointer, the scene drawn by
/// the wgpu paint callback, motor labels and the attitude readout on top.
pub fn scene_ui(
    ui: &mut egui::Ui,
    live: &LiveSim,
    camera: &mut OrbitCamera,
    scene: &SceneOptions,
    has_renderer: bool,
) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let d = response.drag_delta();
    if response.dragged_by(egui::PointerButton::Primary) && !ui.input(|i| i.modifiers.shift) {
        camera.orbit(glam::Vec2::new(d.x, d.y));
    } else if response.dragged() {
        camera.pan(glam::Vec2::new(d.x, d.y), rect.height());
    }
    if response.hovered() {
        let (zoom, scroll) = ui.input(|i| (i.zoom_delta(), i.smooth_scroll_delta.y));
        camera.zoom(zoom * (scroll * 0.002).exp());
        // Two fingers: pinch zooms (zoom_delta above), moving them together pans.
        if let Some(touch) = ui.input(|i| i.multi_touch()) {
            let t = touch.translation_delta;
            camera.pan(glam::Vec2::new(t.x, t.y), rect.height());
        }
    }
    if response.double_clicked() {
        *camera = OrbitCamera {
            follow: true,
            ..OrbitCamera::default()
        };
    }
    let state = *live.state();
    if camera.follow {
        camera.target = render_from_nav(state.position_nav_m).into();
    }
    let mesh = build_mesh(live, scene);
    let size = glam::Vec2::new(rect.width(), rect.height());
    let painter = ui.painter_at(rect);
    // The view's background is the frame's clear (the window's one colour,
    // `style::BACKGROUND`): nothing here fills it.
    if has_renderer {
        let view_proj = camera.view_proj(size.x / size.y);
        let labels: Vec<_> = mesh.labels.clone();
        painter.add(eframe::egui_wgpu::Callback::new_paint_callback(
            rect,
            SceneCallback {
                mesh: Arc::new(mesh),
                view_proj,
            },
        ));
        for (p, text) in labels {
            if let Some(px) = camera.project(p, size) {
                painter.text(
                    rect.min + egui::vec2(px.x, px.y),
                    egui::Align2::CENTER_CENTER,
                    text,
                    egui::FontId::proportional(13.0),
                    Color32::WHITE,
                );
            }
        }
    } else {
        painter.text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "no GPU renderer",
            egui::FontId::proportional(16.0),
            Color32::LIGHT_RED,
        );
    }
    let e = state.euler_rad();
    painter.text(
        rect.left_top() + egui::vec2(8.0, 8.0),
        egui::Align2::LEFT_TOP,
        format!(
            "roll {:+.1}°  pitch {:+.1}°  yaw {:+.1}°   alt {:.2} m   drag: orbit · shift-drag: pan · wheel/pinch: zoom · double-click: reset view",
            e.roll.to_degrees(),
            e.pitch.to_degrees(),
            e.yaw.to_degrees(),
            -state.position_nav_m.z
        ),
        egui::FontId::monospace(12.0),
        Color32::from_gray(210),
    );
    scene_key(&painter, rect, live, scene);
    if scene.show_yaw_ledger {
        yaw_ledger(&painter, rect, live);
    }
    if let Some(dropped_s) = live.recently_behind() {
        // A passing notice over the view (it goes 3 s of flight after the
        // last drop), so the panel's layout does not move under the pointer.
        painter.text(
            rect.left_top() + egui::vec2(8.0, 26.0),
            egui::Align2::LEFT_TOP,
            format!(
                "frames came too slowly for real time: {dropped_s:.2} s of flight skipped \
                 ({:.1} s in all); the physics itself is unchanged",
                live.behind_s
            ),
            egui::FontId::proportional(13.0),
            Color32::from_rgb(230, 160, 0),
        );
    }
}

/// The yaw ledger over the view's left side, on a dark plate.
fn yaw_ledger(painter: &egui::Painter, rect: egui::Rect, live: &LiveSim) {
    let Ok(parts) = live.main.moment_parts() else {
        return;
    };
    let ledger = crate::physics::moments::YawLedger::new(live.vehicle(), &parts);
    let galley = painter.layout_no_wrap(
        teach::yaw_ledger_text(&ledger),
        egui::FontId::monospace(12.0),
        Color32::from_gray(225),
    );
    let at = rect.left_top() + egui::vec2(8.0, 48.0);
    painter.rect_filled(
        egui::Rect::from_min_size(at, galley.size()).expand(4.0),
        4.0,
        Color32::from_black_alpha(170),
    );
    painter.galley(at, galley, Color32::from_gray(225));
}

/// What the colours and lines of the 3D view mean, in its bottom-right corner.
fn scene_key(painter: &egui::Painter, rect: egui::Rect, live: &LiveSim, scene: &SceneOptions) {
    let c = |rgba: [f32; 4]| {
        let u = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        Color32::from_rgb(u(rgba[0]), u(rgba[1]), u(rgba[2]))
    };
    let mut rows: Vec<(String, Color32)> = vec![
        ("― thrust of each motor".into(), c(scene::colors::THRUST)),
        ("― resultant force".into(), c(scene::colors::RESULTANT)),
        (
            "• clockwise rotor (seen from above)".into(),
            c(scene::colors::ROTOR_CW),
        ),
        (
            "• counter-clockwise rotor".into(),
            c(scene::colors::ROTOR_CCW),
        ),
        (
            "• nose: the body's +x, forward".into(),
            c(scene::colors::NOSE),
        ),
    ];
    if scene.show_trail {
        rows.push((
            "― flight path: where the centre of gravity went (last 60 s)".into(),
            c(scene::colors::TRAIL),
        ));
    }
    if scene.show_drag_torque {
        rows.push((
            "― drag-torque reaction −s Q d".into(),
            c(scene::colors::DRAG_TORQUE),
        ));
    }
    if scene.show_lift_split {
        rows.push(("― lift: thrust along up".into(), c(teach::colors::LIFT)));
        rows.push((
            "― sideways: thrust across up (lift + sideways = thrust)".into(),
            c(teach::colors::SIDEWAYS),
        ));
    }
    if scene.show_moment_parts {
        for (name, colour) in crate::app::panels::moments::MECHANISMS
            .iter()
            .zip(crate::app::panels::moments::MECHANISM_COLOURS)
        {
            rows.push((format!("― moment: {name}, N m along a body axis"), colour));
        }
        rows.push(("― moment: total".into(), Color32::WHITE));
    }
    for (i, g) in live.ghosts.iter().enumerate() {
        rows.push((
            format!("• compared: {}", g.label),
            crate::app::panels::plots::ghost_colour(i),
        ));
    }
    let font = egui::FontId::proportional(13.0);
    let line_h = 16.0;
    for (k, (text, colour)) in rows.iter().rev().enumerate() {
        painter.text(
            rect.right_bottom() + egui::vec2(-8.0, -8.0 - line_h * k as f32),
            egui::Align2::RIGHT_BOTTOM,
            text,
            font.clone(),
            *colour,
        );
    }
}
