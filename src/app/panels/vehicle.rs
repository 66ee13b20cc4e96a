//! The configuration panels: run controls, presets, the paper's manoeuvres,
//! motor speeds, tilts and spins, the vehicle and the options beyond the paper.

use egui::{Color32, RichText};

use crate::app::live::{LiveSim, WATCH_AFTER_INPUT_S};
use crate::app::panels::{fine_slider, help, KEEP, RED};
use crate::app::sections::Sections;

/// The two tilt angles of a motor: their symbol and what they mean.
const TILTS: [(&str, &str); 2] = [
    (
        "βx",
        "βx: the motor's tilt about body x, deg; positive leans its thrust toward +y (right)",
    ),
    (
        "βy",
        "βy: the motor's tilt about body y, deg; positive leans its thrust toward +x (forward)",
    ),
];

/// The colour of what the app says it did.
const INFO: Color32 = Color32::from_rgb(120, 200, 140);
use crate::physics::frames::{Frame, VehiclePreset};
use crate::physics::presets::Preset;
use crate::physics::Spin;
use crate::studies::experiments::Experiment;

/// Title, run / pause / step / reset, time scale, time, and notices.
pub fn run_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    ui.heading("Tiltlab");
    ui.label(RichText::new("Tilted-motor quadcopter, live").weak());
    ui.separator();

    ui.horizontal_wrapped(|ui| {
        let label = if live.paused { "Run" } else { "Pause" };
        if ui.button(label).clicked() {
            live.paused = !live.paused;
        }
        if ui
            .button("Step")
            .on_hover_text(format!(
                "pause and advance {} ms (key: .); Space runs and pauses",
                live.step_steps
            ))
            .clicked()
        {
            live.step(live.step_steps);
        }
        for n in [1, 10, 100] {
            if ui
                .selectable_label(live.step_steps == n, format!("{n} ms"))
                .on_hover_text("how far Step advances")
                .clicked()
            {
                live.step_steps = n;
            }
        }
        if ui
            .button("Reset to trim")
            .on_hover_text("back to rest at the origin, every motor at its trim speed")
            .clicked()
        {
            live.back_to_trim();
        }
    });
    ui.add(
        egui::Slider::new(&mut live.time_scale, 0.1..=4.0)
            .logarithmic(true)
            .text("time scale")
            .suffix("x"),
    );
    ui.label(format!("t = {:.3} s", live.t_s()));
    if let Some(n) = &live.notice {
        ui.colored_label(RED, n);
    }
    if let Some(n) = &live.info {
        ui.label(RichText::new(n).color(INFO));
    }
    ui.separator();
}

/// One click on a preset: one of the paper's three (its tilts and spins;
/// mass, inertia and commands kept) or a frame beyond the paper (the whole
/// vehicle), then trim.
pub fn preset_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    let mut config = live.config.clone();
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        ui.label("Preset");
        for p in Preset::ALL {
            let p = VehiclePreset::Paper(p);
            if ui
                .selectable_label(config.preset == Some(p), p.label())
                .clicked()
            {
                config.apply_preset(p);
                changed = true;
            }
        }
        let frame = match config.preset {
            Some(VehiclePreset::Frame(f)) => f.label(),
            Some(VehiclePreset::Paper(_)) => "more frames",
            None => "custom",
        };
        egui::ComboBox::new("frame-presets", "frames")
            .selected_text(frame)
            .show_ui(ui, |ui| {
                for f in Frame::ALL {
                    let p = VehiclePreset::Frame(f);
                    if ui
                        .selectable_label(config.preset == Some(p), f.label())
                        .on_hover_text(f.describe())
                        .clicked()
                    {
                        config.apply_preset(p);
                        changed = true;
                    }
                }
            })
            .response
            .on_hover_text("frames beyond the paper: hexa, octo, Y6, tricopter, fully actuated");
    });
    if changed {
        let label = config.preset.map_or("custom", VehiclePreset::label);
        match live.set_config(config) {
            Ok(()) => {
                live.back_to_trim();
                live.info = Some(match live.main.trim() {
                    Ok(t) => format!(
                        "{label}: trimmed to {} rpm (hover, level and still)",
                        t.iter()
                            .map(|r| format!("{r:.0}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    Err(e) => format!("{label}: no trim ({e})"),
                });
            }
            Err(e) => live.notice = Some(e.to_string()),
        }
    }
}

/// The paper's manoeuvres, replayed from trim, and the last peak rate.
pub fn manoeuvres_ui(ui: &mut egui::Ui, live: &mut LiveSim, sections: &mut Sections) {
    sections.show(ui, "Manoeuvres (paper, from trim)", false, |ui| {
        help(
            ui,
            format!(
                "Each flies from trim and stops {WATCH_AFTER_INPUT_S} s after its input; \
                 what it sets is given back afterwards."
            ),
        );
        ui.horizontal_wrapped(|ui| {
            for e in Experiment::MANOEUVRES {
                if ui.button(e.key()).clicked() {
                    live.start_manoeuvre(e);
                }
            }
        });
        if let Some(m) = live.manoeuvre() {
            let e = m.experiment;
            ui.label(if m.done {
                format!("{e}: done at t = {:.2} s, held", m.end_s())
            } else {
                format!(
                    "replaying {e} (input at {} s, until {:.2} s)",
                    e.input_start_s(),
                    m.end_s()
                )
            });
        }
        if let Some(p) = live.last_peak {
            let axis = format!("{} ({})", p.axis.rate_symbol(), p.axis);
            ui.label(
                RichText::new(format!("peak |{axis}| = {:.4} rad/s", p.peak_rate_rad_s)).strong(),
            );
        }
    });
}

/// Motor speeds, tilts and spins, the vehicle and its options.
pub fn edit_ui(ui: &mut egui::Ui, live: &mut LiveSim, sections: &mut Sections) {
    let mut config = live.config.clone();
    let mut changed = false;
    changed |= crate::app::panels::motors::motor_speeds_ui(ui, live, &mut config, sections);
    sections.show(ui, "Tilts and spins", true, |ui| {
            for (i, m) in config.motors.iter_mut().enumerate() {
                ui.horizontal(|ui| {
                    ui.label(format!("M{}", i + 1));
                    for spin in [Spin::Cw, Spin::Ccw] {
                        if ui
                            .selectable_label(m.spin == spin, spin.as_str())
                            .on_hover_text(
                                "spin seen from above: cw clockwise (orange disc), ccw counter-clockwise (teal)",
                            )
                            .clicked()
                            && m.spin != spin
                        {
                            m.spin = spin;
                            changed = true;
                        }
                    }
                });
                for (tilt, (name, hint)) in m.tilt_deg.iter_mut().zip(TILTS) {
                    changed |= fine_slider(ui, tilt, -45.0..=45.0, format!("M{} {name}°", i + 1))
                        .on_hover_text(format!("{hint}; hold Shift for fine adjustment"))
                        .changed();
                }
            }
        });
    sections.show(ui, "Vehicle", false, |ui| {
        changed |= ui
            .add(egui::Slider::new(&mut config.mass_kg, 0.2..=5.0).text("mass kg").clamping(KEEP))
            .changed();
        for (k, axis) in ["Ixx", "Iyy", "Izz"].iter().enumerate() {
            changed |= ui
                .add(
                    egui::Slider::new(&mut config.inertia_kg_m2[k], 0.001..=0.1)
                        .logarithmic(true)
                        .clamping(KEEP)
                        .text(format!("{axis} kg m²")),
                )
                .changed();
        }
        let mut radius = config.radius_m();
        if ui
            .add(egui::Slider::new(&mut radius, 0.05..=1.0).text("size m").clamping(KEEP))
            .on_hover_text("the farthest motor's distance from the centre of gravity; scales every motor's position")
            .changed()
        {
            config.set_radius_m(radius);
            changed = true;
        }
        egui::CollapsingHeader::new("Options beyond the paper")
            .id_salt("options")
            .show(ui, |ui| {
                ui.label(RichText::new("All off in the presets, as in the paper.").small());
                let o = &mut config.options;
                let mut slider = |ui: &mut egui::Ui,
                                  v: &mut f64,
                                  r: std::ops::RangeInclusive<f64>,
                                  text: &str,
                                  hint: &str| {
                    changed |= ui
                        .add(egui::Slider::new(v, r).text(text).clamping(KEEP))
                        .on_hover_text(hint)
                        .changed();
                };
                slider(
                    ui,
                    &mut o.model.motor_time_constant_s,
                    0.0..=0.2,
                    "motor lag τ s",
                    "first-order lag: d(rpm)/dt = (command - rpm) / τ",
                );
                slider(
                    ui,
                    &mut o.model.drag_linear_n_per_m_s,
                    0.0..=1.0,
                    "body drag N/(m/s)",
                    "F = -(k1 + k2 |v|) v on the body airspeed v",
                );
                slider(
                    ui,
                    &mut o.model.drag_quadratic_n_per_m2_s2,
                    0.0..=0.2,
                    "body drag N/(m/s)²",
                    "F = -(k1 + k2 |v|) v on the body airspeed v",
                );
                slider(
                    ui,
                    &mut o.model.rotor_drag_n_per_m_s_per_rev_s,
                    0.0..=0.005,
                    "rotor drag N/(m/s)/(rev/s)",
                    "each rotor: F = -c n v_perp at its hub, v_perp the airspeed across its axis",
                );
                for (k, axis) in ["north", "east", "down"].iter().enumerate() {
                    slider(
                        ui,
                        &mut o.wind_nav_m_s[k],
                        -10.0..=10.0,
                        &format!("wind {axis} m/s"),
                        "steady wind; J uses the airspeed, not the ground speed",
                    );
                }
            });
    });
    if changed {
        config.classify();
        if let Err(e) = live.set_config(config) {
            live.notice = Some(e.to_string());
        }
    }
}

/// Why free flight paused (tumbled, flown off), over the 3D view, with the
/// way back. A window, so the side panel does not move when it comes.
pub fn runaway_card(ctx: &egui::Context, live: &mut LiveSim) {
    let Some(why) = live.runaway.clone() else {
        return;
    };
    egui::Window::new("Paused")
        .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, 12.0))
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            ui.colored_label(RED, format!("{why}."));
            if ui
                .button("Back to trim")
                .on_hover_text("back to rest at the origin, every motor at its trim speed")
                .clicked()
            {
                live.back_to_trim();
            }
        });
}

/// The result card of a finished manoeuvre, over the 3D view: the peak
/// rate, the same manoeuvre on each preset from its own trim, the ratio to
/// the normal quad, and what to do next.
pub fn result_card(ctx: &egui::Context, live: &mut LiveSim) {
    let Some(r) = live.result.clone() else {
        return;
    };
    let mut open = true;
    egui::Window::new("Manoeuvre result")
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 12.0))
        .collapsible(false)
        .resizable(false)
        .open(&mut open)
        .show(ctx, |ui| {
            let axis = format!("{} ({})", r.axis.rate_symbol(), r.axis);
            let ratio = r
                .ratio_to_normal()
                .map_or(String::new(), |x| format!(", {x:.1}x normal"));
            ui.label(
                RichText::new(format!(
                    "{} {}: peak |{axis}| {:.3} rad/s{ratio}",
                    r.flown, r.experiment, r.peak_rate_rad_s
                ))
                .strong(),
            );
            ui.label(
                RichText::new(
                    "The same manoeuvre on each preset, from its own trim (the paper's comparison):",
                )
                .small(),
            );
            egui::Grid::new("result-presets").show(ui, |ui| {
                for p in &r.presets {
                    ui.label(p.preset.label());
                    match (p.peak_rate_rad_s, &p.failed) {
                        (Some(x), _) => ui.label(format!("{x:.3} rad/s")),
                        (None, e) => ui.colored_label(RED, e.as_deref().unwrap_or("not flown")),
                    };
                    ui.end_row();
                }
            });
            ui.horizontal(|ui| {
                if ui.button("Fly it again").clicked() {
                    live.start_manoeuvre(r.experiment);
                }
                if ui
                    .button("Keep flying")
                    .on_hover_text("your configuration comes back and the flight goes on")
                    .clicked()
                {
                    live.keep_flying();
                    live.result = None;
                }
            });
        });
    if !open {
        live.result = None;
    }
}
