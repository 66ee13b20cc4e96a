//! The mixer: from the moment you want to the motor speeds it takes (the
//! controller's allocation at trim, physics::mixer), which motors saturate,
//! how much of the request fits, and flying it from trim.

use egui::{Color32, RichText};

use crate::app::live::{LiveSim, MAX_MIX_DURATION_S};
use crate::app::panels::moments::motor_colour;
use crate::app::panels::{help, RED};
use crate::physics::control::DEFAULT_MAX_RPM;
use crate::physics::effectiveness;
use crate::physics::Axis;

/// The wanted moment and thrust, the speeds that make it, and "Fly it".
pub fn mixer_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    help(
        ui,
        "Ask for a body moment and a total thrust; the mixer gives the motor speeds that make \
         it about the trim (the pseudo-inverse the controller allocates with).",
    );
    let trim = match live.main.trim() {
        Ok(t) => t.to_vec(),
        Err(e) => {
            ui.colored_label(RED, format!("no trim to mix about: {e}"));
            return;
        }
    };
    let v = live.vehicle();
    let env = live.environment();
    let authority =
        effectiveness::authority(v, env.air_density_kg_m3, &trim, DEFAULT_MAX_RPM).moment_n_m;
    let weight_n = v.mass_kg * env.gravity_m_s2;
    for axis in Axis::ALL {
        let k = axis.index();
        // Twice the authority, so saturation can be asked for; at least 0.01 N m.
        let reach = (2.0 * authority[axis]).max(0.01);
        let value = &mut live.mixer.moment_body_n_m[k];
        ui.add(
            egui::Slider::new(value, -reach..=reach)
                .clamping(egui::SliderClamping::Never)
                .max_decimals(4)
                .text(format!("{axis} {}, N m", ["L", "M", "N"][k])),
        )
        .on_hover_text(format!(
            "the moment about body {} you want; the authority at trim is ±{:.3} N m",
            ["x", "y", "z"][k],
            authority[axis]
        ));
    }
    // The checkbox and the slider on rows of their own: the panel stays narrow.
    {
        let mut hover = live.mixer.thrust_n.is_none();
        if ui
            .checkbox(&mut hover, "hover thrust")
            .on_hover_text("ticked: the total thrust is the weight m g")
            .changed()
        {
            live.mixer.thrust_n = (!hover).then_some(weight_n);
        }
        if let Some(t) = &mut live.mixer.thrust_n {
            ui.add(
                egui::Slider::new(t, 0.0..=3.0 * weight_n)
                    .max_decimals(3)
                    .text("thrust, N"),
            );
        } else {
            ui.label(RichText::new(format!("{weight_n:.3} N")).weak());
        }
    }
    let mixed = match live.mix() {
        Ok(m) => m,
        Err(e) => {
            ui.colored_label(RED, e.to_string());
            return;
        }
    };
    egui::Grid::new("mixer-answer").striped(true).show(ui, |ui| {
        for h in ["", "rpm", "trim", "change", ""] {
            ui.label(RichText::new(h).small());
        }
        ui.end_row();
        for i in 0..mixed.rpm.len() {
            ui.label(RichText::new(format!("M{}", i + 1)).color(motor_colour(i)));
            ui.monospace(format!("{:.0}", mixed.rpm[i]));
            ui.monospace(format!("{:.0}", mixed.trim_rpm[i]));
            ui.monospace(format!("{:+.0}", mixed.rpm[i] - mixed.trim_rpm[i]));
            if mixed.saturated[i] {
                ui.colored_label(RED, "at a limit").on_hover_text(format!(
                    "the allocation wants {:.3} N, outside 0 .. the thrust at {DEFAULT_MAX_RPM:.0} rpm",
                    mixed.wanted_thrust_n[i]
                ));
            } else {
                ui.label("");
            }
            ui.end_row();
        }
    });
    let got = mixed.moment_body_n_m;
    ui.label(format!(
        "these speeds make L {:+.4}, M {:+.4}, N {:+.4} N m",
        got.x, got.y, got.z
    ))
    .on_hover_text(
        "evaluated by the full model at hover, so it includes what the linear mix leaves out",
    );
    let fits = if mixed.fraction >= 1.0 - 1e-12 {
        RichText::new("all of the request fits within the motors' limits")
            .color(Color32::from_rgb(120, 200, 140))
    } else {
        RichText::new(format!(
            "{:.0} % of the request fits; {:.0} % is left over",
            100.0 * mixed.fraction,
            100.0 * (1.0 - mixed.fraction)
        ))
        .color(RED)
    };
    ui.label(fits);
    if !mixed.uncontrollable.is_empty() {
        ui.colored_label(
            RED,
            format!(
                "the motors cannot move {} on their own",
                mixed
                    .uncontrollable
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
    }
    ui.horizontal_wrapped(|ui| {
        ui.add(
            egui::Slider::new(&mut live.mixer.duration_s, 0.05..=MAX_MIX_DURATION_S)
                .text("s, then trim")
                .max_decimals(2),
        );
        if ui
            .button("Fly it from trim")
            .on_hover_text(
                "rest at trim, these speeds open loop for the duration, then the trim speeds again",
            )
            .clicked()
        {
            live.fly_mix();
        }
        if ui.button("Zero the request").clicked() {
            live.mixer.moment_body_n_m = [0.0; 3];
            live.mixer.thrust_n = None;
        }
    });
    if let Some(t) = live.mixer.flying_until_s() {
        ui.label(format!("flying the mixed speeds until t = {t:.2} s"));
    }
}
