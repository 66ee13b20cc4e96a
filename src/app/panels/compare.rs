//! Compare mode: presets or snapshots flown beside the vehicle from the same inputs.

use egui::RichText;

use crate::app::panels::RED;

use crate::app::live::{LiveSim, MAX_GHOSTS};
use crate::app::view::scene::SceneOptions;
use crate::physics::presets::Preset;

pub fn compare_ui(ui: &mut egui::Ui, live: &mut LiveSim, scene: &mut SceneOptions) {
    ui.label(
        RichText::new(
            "Fly other configurations beside this one from the same inputs: the same \
             offsets from each one's own trim, the same manoeuvre, or the same sticks. \
             Their lines are dashed in the angle and rate plots.",
        )
        .small(),
    );
    let current = live.config.preset.and_then(|p| p.paper());
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL {
            if Some(p) == current {
                continue;
            }
            let idx = live.ghosts.iter().position(|g| g.preset == Some(p));
            let mut on = idx.is_some();
            if ui.checkbox(&mut on, p.label()).changed() {
                match idx {
                    Some(i) => live.remove_ghost(i),
                    None => {
                        if let Err(e) = live.add_ghost(
                            p.label(),
                            Some(p),
                            p.vehicle(&crate::formats::propeller_csv::apc_9x45mr()),
                        ) {
                            live.notice = Some(e.to_string());
                        }
                    }
                }
            }
        }
    });
    if ui
        .add_enabled(
            live.ghosts.len() < MAX_GHOSTS,
            egui::Button::new("Snapshot this configuration"),
        )
        .on_hover_text("keep the current vehicle as a ghost, then edit this one and compare")
        .clicked()
    {
        let v = live.vehicle().clone();
        let n = live.ghosts.iter().filter(|g| g.preset.is_none()).count();
        if let Err(e) = live.add_ghost(&format!("snapshot {}", n + 1), None, v) {
            live.notice = Some(e.to_string());
        }
    }
    let mut remove = None;
    for (i, g) in live.ghosts.iter().enumerate() {
        ui.horizontal_wrapped(|ui| {
            ui.label(format!("ghost {}: {}", i + 1, g.label));
            if ui.small_button("remove").clicked() {
                remove = Some(i);
            }
        });
        if let Some(s) = &g.stopped {
            ui.colored_label(RED, format!("{}: {s}", g.label));
        }
    }
    if let Some(i) = remove {
        live.remove_ghost(i);
    }
    if !live.ghosts.is_empty() {
        ui.checkbox(
            &mut scene.ghosts_side_by_side,
            "ghosts side by side (off: overlaid)",
        );
    }
}
