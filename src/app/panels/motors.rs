//! Motor speeds for tweaking: each motor's offset from its trim speed, with
//! the speed and thrust it makes now beside it, and fine adjustment.

use egui::RichText;

use crate::app::config::LiveConfig;
use crate::app::live::LiveSim;
use crate::app::panels::{fine_slider, help, RED};
use crate::app::sections::Sections;

/// The "Motor speeds" section; true when `config`'s commands changed.
pub fn motor_speeds_ui(
    ui: &mut egui::Ui,
    live: &mut LiveSim,
    config: &mut LiveConfig,
    sections: &mut Sections,
) -> bool {
    let mut changed = false;
    let stabilised = live.stabilised();
    sections.show(ui, "Motor speeds", false, |ui| {
        if stabilised {
            help(ui, "The controller commands the motors now.");
            ui.disable();
        }
        help(
            ui,
            "Offsets from each motor's trim speed (0: hover, level and still). \
             Hold Shift while dragging for a tenth of the speed.",
        );
        if ui.button("Trim (hover level and still)").clicked() {
            live.trim();
            *config = live.config.clone();
        }
        let now: Vec<crate::physics::MotorOutput> = live.motor_outputs();
        let reading = |ui: &mut egui::Ui, i: usize| {
            if let Some(o) = now.get(i) {
                // One piece: it goes under the slider whole when the row is full.
                ui.add(
                    egui::Label::new(
                        RichText::new(format!("{:.0} rpm  {:.2} N", o.rpm, o.thrust_n))
                            .monospace()
                            .weak(),
                    )
                    .wrap_mode(egui::TextWrapMode::Extend),
                )
                .on_hover_text(format!(
                    "M{} now: {:.0} rpm, thrust {:.3} N; J {:.3} (advance ratio V/(nD)), \
                     CT {:.4} (thrust coefficient T/(ρ n² D⁴)), CP {:.4} \
                     (power coefficient P/(ρ n³ D⁵)); n in rev/s, D the diameter in m",
                    i + 1,
                    o.rpm,
                    o.thrust_n,
                    o.j,
                    o.ct,
                    o.cp
                ));
            }
        };
        match live.main.trim() {
            Ok(trim) => {
                let trim = trim.to_vec();
                let commands = config.rpm_commands();
                let mut offsets: Vec<f64> =
                    commands.iter().zip(&trim).map(|(c, t)| c - t).collect();
                let mut all = offsets.iter().sum::<f64>() / offsets.len().max(1) as f64;
                let all_before = all;
                let mut moved = fine_slider(ui, &mut all, -3000.0..=3000.0, "all Δrpm")
                    .on_hover_text("every motor's offset from trim together")
                    .changed();
                if moved {
                    for o in &mut offsets {
                        *o += all - all_before;
                    }
                }
                // Wrapped: the reading goes under its slider in a narrow panel.
                for (i, o) in offsets.iter_mut().enumerate() {
                    ui.horizontal_wrapped(|ui| {
                        moved |= fine_slider(ui, o, -3000.0..=3000.0, format!("M{} Δrpm", i + 1))
                            .on_hover_text(format!(
                                "M{}'s offset from its trim speed, {:.0} rpm",
                                i + 1,
                                trim[i]
                            ))
                            .changed();
                        reading(ui, i);
                    });
                }
                if moved {
                    let rpm: Vec<f64> = trim
                        .iter()
                        .zip(&offsets)
                        .map(|(t, o)| (t + o).max(0.0))
                        .collect();
                    config.set_rpm_commands(&rpm);
                    changed = true;
                }
            }
            Err(e) => {
                ui.colored_label(RED, format!("no trim ({e}): speeds from the base"));
                changed |=
                    fine_slider(ui, &mut config.base_rpm, 0.0..=12000.0, "base rpm").changed();
                for (i, m) in config.motors.iter_mut().enumerate() {
                    ui.horizontal_wrapped(|ui| {
                        changed |= fine_slider(
                            ui,
                            &mut m.delta_rpm,
                            -3000.0..=3000.0,
                            format!("M{} Δrpm", i + 1),
                        )
                        .changed();
                        reading(ui, i);
                    });
                }
            }
        }
    });
    changed
}
