//! The live control-effectiveness matrix, authority and rank.

use egui::{Color32, RichText};

use crate::app::live::LiveSim;

/// The 6 x N effectiveness matrix at the current commands, and the
/// authority within 0..10000 rpm at the trim (physics::effectiveness).
pub fn effectiveness_ui(ui: &mut egui::Ui, live: &LiveSim) {
    use crate::physics::effectiveness;
    let v = live.vehicle();
    let rpm = live.config.rpm_commands();
    let a = effectiveness::matrix(v, &rpm);
    ui.label(RichText::new("Per newton of motor thrust: body force (N) and moment (N m)").small());
    egui::Grid::new("effectiveness")
        .striped(true)
        .show(ui, |ui| {
            ui.label("");
            for i in 0..v.motors.len() {
                ui.label(format!("M{}", i + 1));
            }
            ui.end_row();
            for (r, row) in ["Fx", "Fy", "Fz", "L roll", "M pitch", "N yaw"]
                .iter()
                .enumerate()
            {
                ui.label(*row);
                for i in 0..v.motors.len() {
                    ui.monospace(format!("{:+.3}", a[(r, i)]));
                }
                ui.end_row();
            }
        });
    let env = live.environment();
    match crate::physics::trim::trim(v, env) {
        Ok(t) => {
            let au = effectiveness::authority(
                v,
                env.air_density_kg_m3,
                &t.rpm,
                crate::physics::control::DEFAULT_MAX_RPM,
            );
            ui.label(format!(
                "authority at trim (0..10000 rpm): roll {:.3}, pitch {:.3}, yaw {:.3} N m",
                au.moment_n_m.roll, au.moment_n_m.pitch, au.moment_n_m.yaw
            ));
            if au.uncontrollable.is_empty() {
                ui.label(format!("rank {} of 4 (lift, roll, pitch, yaw)", au.rank));
            } else {
                ui.colored_label(
                    Color32::from_rgb(230, 80, 60),
                    format!(
                        "rank {}: uncontrollable {}",
                        au.rank,
                        au.uncontrollable
                            .iter()
                            .map(ToString::to_string)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                );
            }
        }
        Err(e) => {
            ui.colored_label(Color32::from_rgb(230, 80, 60), e.to_string());
        }
    }
}
