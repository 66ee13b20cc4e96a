//! The side panel's sections and the plots, one file each. A panel that
//! keeps state between frames is a struct with its own `ui`; one that only
//! edits the live simulation is a function taking it.

pub mod compare;
pub mod effectiveness;
pub mod flight;
pub mod geometry;
pub mod lesson;
pub mod mixer;
pub mod moments;
pub mod motors;
pub mod plots;
pub mod propeller;
pub mod px4;
pub mod sequences;
pub mod sweep;
pub mod validation;
pub mod vehicle;

use egui::{Color32, RichText};

/// The colour of errors and refusals.
pub const RED: Color32 = Color32::from_rgb(230, 80, 60);

use crate::app::live::LiveSim;
use crate::app::view::camera::OrbitCamera;
use crate::app::view::scene::SceneOptions;
use crate::app::Action;

/// Explanatory text at the body size in a readable grey (not egui's small weak text).
pub fn help(ui: &mut egui::Ui, text: impl Into<String>) -> egui::Response {
    ui.label(RichText::new(text).color(Color32::from_gray(185)))
}

/// How the sliders clamp: only what the user drags or types. A value from a
/// file, a link or the saved session beyond a slider's range is kept as it
/// is (egui's default would clamp it the moment the slider is shown, and so
/// change the user's configuration without a word).
pub const KEEP: egui::SliderClamping = egui::SliderClamping::Edits;

/// A slider that moves a tenth as fast while Shift is held (fine adjustment).
pub fn fine_slider(
    ui: &mut egui::Ui,
    value: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    text: impl Into<egui::WidgetText>,
) -> egui::Response {
    let before = *value;
    let fine = ui.input(|i| i.modifiers.shift);
    let width = f64::from(ui.spacing().slider_width).max(1.0);
    let (lo, hi) = (*range.start(), *range.end());
    let mut response = ui.add(egui::Slider::new(value, range).text(text).clamping(KEEP));
    if fine && response.dragged() {
        let per_px = (hi - lo) / width;
        let fine_value = (before + f64::from(response.drag_delta().x) * per_px * 0.1).clamp(lo, hi);
        *value = fine_value;
        if fine_value != before {
            response.mark_changed();
        }
    }
    response
}

/// What the 3D view shows.
pub fn view_options_ui(ui: &mut egui::Ui, camera: &mut OrbitCamera, scene: &mut SceneOptions) {
    ui.checkbox(&mut camera.follow, "follow the vehicle");
    ui.checkbox(&mut scene.show_drag_torque, "drag-torque vectors");
    ui.checkbox(&mut scene.show_lift_split, "lift and sideways parts")
        .on_hover_text("each motor's thrust as the part along up (lift) and the part across it");
    ui.checkbox(&mut scene.show_moment_parts, "moment parts at the centre")
        .on_hover_text(
            "the body moment by mechanism (thrust lever, drag torque, gyroscopic, other) \
             and its total, as arrows along the body axes x roll, y pitch, z yaw",
        );
    ui.checkbox(&mut scene.show_yaw_ledger, "yaw ledger")
        .on_hover_text("each motor's yaw by mechanism, the tilted motors summed apart");
    ui.checkbox(&mut scene.show_axes, "body axes");
    ui.checkbox(&mut scene.show_grid, "ground grid");
    ui.checkbox(&mut scene.show_trail, "flight path");
    ui.add(egui::Slider::new(&mut scene.thrust_scale_m_per_n, 0.01..=0.2).text("thrust arrow m/N"));
    if scene.show_moment_parts {
        ui.add(
            egui::Slider::new(&mut scene.moment_scale_m_per_n_m, 0.2..=20.0)
                .logarithmic(true)
                .text("moment m/(N m)"),
        );
    }
}

/// The share link and the scenario download (the PX4 panel follows it).
pub fn share_ui(ui: &mut egui::Ui, live: &LiveSim, actions: &mut Vec<Action>) {
    ui.label(
        RichText::new(
            "The page URL holds the configuration; the copied link also holds the flight mode, \
             the compared presets, the camera and the open sections. Drop a scenario .toml onto \
             the window, or open one, to fly it.",
        )
        .small(),
    );
    ui.horizontal_wrapped(|ui| {
        if ui.button("Copy share link").clicked() {
            actions.push(Action::CopyShareLink);
        }
        if ui.button("Open a file…").clicked() {
            actions.push(Action::PickFile);
        }
    });
    if ui.button("Download scenario .toml").clicked() {
        actions.push(match live.scenario_toml() {
            Ok(text) => Action::Download {
                name: "tiltlab-scenario.toml".into(),
                text,
            },
            Err(e) => Action::Notice(e),
        });
    }
}
