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
                    // Small: six columns fit the panel's default width.
                    ui.label(
                        RichText::new(format!("{:+.3}", a[(r, i)]))
                            .monospace()
                            .size(11.0),
                    );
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

/// The available control authority index (Du, Quan, Yang and Cai, JGCD
/// 38(5), 2015) at hover, with "what if this motor were out" toggles (for
/// the analysis only: the flight is unchanged), and the attainable roll and
/// pitch moments at hover thrust and zero yaw moment.
pub fn acai_ui(ui: &mut egui::Ui, live: &LiveSim) {
    use crate::physics::acai;
    let v = live.vehicle();
    let env = live.environment();
    let n = v.motors.len();
    let id = egui::Id::unique("tiltlab-acai-out");
    let mut out: Vec<bool> = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    out.resize(n, false);
    ui.horizontal_wrapped(|ui| {
        ui.label("what if out:").on_hover_text(
            "for this analysis only: the motor makes no thrust in the attainable set; the flight is unchanged",
        );
        for (i, o) in out.iter_mut().enumerate() {
            ui.checkbox(o, format!("M{}", i + 1));
        }
    });
    let working: Vec<bool> = out.iter().map(|o| !o).collect();
    ui.data_mut(|d| d.insert_temp(id, out));
    let max_rpm = crate::physics::control::DEFAULT_MAX_RPM;
    let set = match acai::attainable_set_of(v, env, max_rpm, &working) {
        Ok(s) => s,
        Err(e) => {
            ui.colored_label(Color32::from_rgb(230, 80, 60), e.to_string());
            return;
        }
    };
    let hover = acai::hover_point(v, env);
    let a = set.acai(hover);
    let verdict = if a.controllable {
        RichText::new(format!("ACAI {:.4}: controllable at hover", a.acai))
            .color(Color32::from_rgb(120, 200, 140))
    } else {
        RichText::new(format!("ACAI {:.4}: not controllable at hover", a.acai))
            .color(Color32::from_rgb(230, 80, 60))
    };
    ui.label(verdict.strong()).on_hover_text(
        "the distance from the hover point (m g, 0, 0, 0) to the edge of what the working \
         motors can make (total thrust N, roll, pitch, yaw moment N m), each motor's thrust \
         within 0 .. its thrust at 10000 rpm; positive inside (Du, Quan, Yang, Cai 2015)",
    );
    if let Some(w) = a.weakest_direction {
        ui.label(format!(
            "weakest direction (T, L, M, N): ({:+.2}, {:+.2}, {:+.2}, {:+.2}); rank {}",
            w[0], w[1], w[2], w[3], a.rank
        ));
    }
    let slice = set.roll_pitch_slice(hover[0], 0.0);
    let has_area = slice.len() >= 3;
    ui.label("roll and pitch moments it can make at hover thrust, zero yaw (N m); + is hover");
    egui_plot::Plot::new("acai-slice")
        .height(170.0)
        .data_aspect(1.0)
        .x_axis_label("L roll N m")
        .y_axis_label("M pitch N m")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |p| {
            if has_area {
                p.polygon(
                    egui_plot::Polygon::new("attainable", egui_plot::PlotPoints::from(slice))
                        .fill_color(Color32::from_rgba_unmultiplied(90, 170, 250, 40))
                        .stroke(egui::Stroke::new(1.5, Color32::from_rgb(90, 170, 250))),
                );
            }
            p.points(
                egui_plot::Points::new("hover", vec![[0.0, 0.0]])
                    .radius(4.0)
                    .color(Color32::WHITE),
            );
        });
    if !has_area {
        ui.label("(no area: at hover thrust with zero yaw moment the motors cannot make any roll and pitch both ways)");
    }
}
