//! Flight mode: direct motor commands or stabilised flight, with the pilot's
//! sticks (keyboard, gamepad, on-screen pads) and the controller's gains.

use egui::{Color32, RichText};

use crate::app::live::LiveSim;
use crate::app::platform;
use crate::physics::control::{Gains, Mode, Sticks};

/// Where the sticks come from this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StickInput {
    /// The on-screen pads (set while dragged, centred when let go).
    pub pads: Sticks,
    /// Whether any source moved a stick last frame (so releasing it recentres).
    pub active: bool,
}

/// The flight-mode panel and the pilot's stick sources.
#[derive(Default)]
pub struct FlightPanel {
    pub sticks: StickInput,
}

impl FlightPanel {
    /// Reads keyboard, gamepad and the on-screen pads into the pilot's sticks.
    /// Only a source in use writes them, so sticks set through the embedding
    /// API stay until a person takes over.
    pub fn read_sticks(&mut self, ctx: &egui::Context, live: &mut LiveSim) {
        let mut s = self.sticks.pads;
        if !ctx.egui_wants_keyboard_input() {
            use egui::Key;
            ctx.input(|i| {
                let axis = |neg: &[Key], pos: &[Key]| {
                    let d = |keys: &[Key]| keys.iter().any(|k| i.key_down(*k)) as i32 as f64;
                    let full = if i.modifiers.shift { 1.0 } else { 0.5 };
                    (d(pos) - d(neg)) * full
                };
                s.roll += axis(&[Key::A, Key::ArrowLeft], &[Key::D, Key::ArrowRight]);
                s.pitch += axis(&[Key::W, Key::ArrowUp], &[Key::S, Key::ArrowDown]);
                s.yaw += axis(&[Key::Q], &[Key::E]);
                s.throttle += axis(&[Key::F], &[Key::R]);
            });
            // The keys fly only under the controller: say so when they are pressed.
            let flight_key = ctx.input(|i| {
                [
                    Key::W,
                    Key::A,
                    Key::S,
                    Key::D,
                    Key::Q,
                    Key::E,
                    Key::R,
                    Key::F,
                ]
                .iter()
                .any(|k| i.key_pressed(*k))
            });
            if flight_key && !live.stabilised() {
                live.info = Some(
                    "W/A/S/D, Q/E and R/F fly the vehicle in stabilised mode: choose \
                     \"stabilised\" under Flight mode (the motor sliders drive it now)"
                        .into(),
                );
            }
        }
        if let Some(g) = platform::gamepad_sticks() {
            s.roll += g.roll;
            s.pitch += g.pitch;
            s.yaw += g.yaw;
            s.throttle += g.throttle;
        }
        let c = |x: f64| x.clamp(-1.0, 1.0);
        let s = Sticks {
            roll: c(s.roll),
            pitch: c(s.pitch),
            yaw: c(s.yaw),
            throttle: c(s.throttle),
        };
        let moved = s != Sticks::default();
        if moved || self.sticks.active {
            live.sticks = s;
        }
        self.sticks.active = moved;
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, live: &mut LiveSim) {
        let stab = live.stabilised();
        ui.horizontal_wrapped(|ui| {
            if ui.radio(!stab, "direct motor commands").clicked() && stab {
                // Turning the controller off cannot fail: the sliders take over.
                if let Err(e) = live.set_stabilised(false) {
                    live.notice = Some(e.to_string());
                }
            }
            if ui
                .radio(stab, "stabilised")
                .on_hover_text("attitude and rate loops fly the vehicle; the sticks ask for angles (or rates), yaw rate and climb rate")
                .clicked()
                && !stab
            {
                if let Err(e) = live.set_stabilised(true) {
                    live.notice = Some(format!("cannot fly stabilised: {e}"));
                }
            }
        });
        if !live.stabilised() {
            ui.label(
                RichText::new("The motor sliders drive the motors; nothing holds the attitude.")
                    .small()
                    .weak(),
            );
            return;
        }
        ui.label(
            RichText::new(
                "Keys: W/S pitch, A/D roll, Q/E yaw, R/F climb/sink (shift: full stick); \
                 a gamepad's left stick yaws and climbs, its right stick rolls and pitches.",
            )
            .small(),
        );
        ui.horizontal(|ui| {
            let pads = &mut self.sticks.pads;
            let shown = live.sticks;
            stick_pad(
                ui,
                "yaw / climb",
                &mut pads.yaw,
                &mut pads.throttle,
                (shown.yaw, shown.throttle),
                false,
            );
            // Pushed up (forward) is nose down.
            stick_pad(
                ui,
                "roll / pitch",
                &mut pads.roll,
                &mut pads.pitch,
                (shown.roll, shown.pitch),
                true,
            );
        });
        if let Some(c) = live.controller() {
            let st = c.status();
            ui.label(format!(
                "collective {:.2} N · roll/pitch given {:.0} % · yaw given {:.0} %",
                st.collective_n,
                100.0 * st.roll_pitch_share,
                100.0 * st.yaw_share
            ));
            if st.yaw_share < 1.0 || st.roll_pitch_share < 1.0 {
                ui.colored_label(
                    Color32::from_rgb(230, 160, 0),
                    "motors saturated: attitude has priority over yaw",
                );
            }
        }
        egui::CollapsingHeader::new("Controller gains")
            .id_salt("gains")
            .show(ui, |ui| gains_ui(ui, live));
    }
}

fn gains_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    let mut g = live.gains.clone();
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label("sticks command");
        changed |= ui
            .radio_value(&mut g.mode, Mode::Attitude, "angles")
            .changed();
        changed |= ui.radio_value(&mut g.mode, Mode::Rate, "rates").changed();
    });
    // The per-axis gains: (name, meaning, values for roll, pitch, yaw, drag speed).
    let rows: [(&str, &str, &mut [f64; 3], f64); 5] = [
        (
            "attitude P 1/s",
            "rate setpoint per rad of attitude error",
            &mut g.attitude_p_per_s,
            0.1,
        ),
        (
            "rate P 1/s",
            "angular acceleration per rad/s of rate error",
            &mut g.rate_p_per_s,
            0.2,
        ),
        (
            "rate I 1/s²",
            "angular acceleration per rad of integrated rate error",
            &mut g.rate_i_per_s2,
            0.2,
        ),
        (
            "rate D",
            "angular acceleration per rad/s² of measured rate change",
            &mut g.rate_d,
            0.01,
        ),
        (
            "max rate °/s",
            "rate limit per axis; full stick in rate mode, full yaw stick in both",
            &mut g.max_rate_deg_s,
            1.0,
        ),
    ];
    // Each gain's name on its own row and its three values (roll, pitch,
    // yaw) under it, sharing the panel's width: a drag to a large gain does
    // not widen the row past the panel's edge.
    let gap = ui.spacing().item_spacing.x;
    let value_w = ((ui.available_width() - 2.0 * gap) / 3.0).clamp(40.0, 90.0);
    let value_h = ui.spacing().interact_size.y;
    ui.horizontal(|ui| {
        for axis in crate::physics::Axis::ALL {
            ui.add_sized(
                [value_w, value_h],
                egui::Label::new(RichText::new(axis.to_string()).weak()),
            )
            .on_hover_text(format!(
                "the {axis} axis: body {}",
                ["x", "y", "z"][axis.index()]
            ));
        }
    });
    for (label, hint, v, speed) in rows {
        ui.label(label).on_hover_text(hint);
        ui.horizontal(|ui| {
            for (x, axis) in v.iter_mut().zip(crate::physics::Axis::ALL) {
                changed |= ui
                    .add_sized(
                        [value_w, value_h],
                        egui::DragValue::new(x).speed(speed).range(0.0..=1.0e4),
                    )
                    .on_hover_text(format!("{label}, {axis}: {hint}"))
                    .changed();
            }
        });
    }
    let mut one =
        |ui: &mut egui::Ui, label: &str, v: &mut f64, range: std::ops::RangeInclusive<f64>| {
            changed |= ui
                .add(
                    egui::Slider::new(v, range)
                        .text(label)
                        .clamping(crate::app::panels::KEEP),
                )
                .changed();
        };
    one(ui, "climb P 1/s", &mut g.climb_p_per_s, 0.0..=20.0);
    one(ui, "climb I 1/s²", &mut g.climb_i_per_s2, 0.0..=20.0);
    one(ui, "max tilt °", &mut g.max_tilt_deg, 0.0..=80.0);
    one(ui, "max climb m/s", &mut g.max_climb_m_s, 0.0..=10.0);
    one(ui, "max rpm", &mut g.max_rpm, 1000.0..=30000.0);
    ui.horizontal(|ui| {
        if ui.button("defaults").clicked() {
            g = Gains::default();
            changed = true;
        }
        ui.label(
            RichText::new("equations: README, \"Controller\"")
                .small()
                .weak(),
        );
    });
    if changed {
        if let Err(e) = live.set_gains(g) {
            live.notice = Some(e.to_string());
        }
    }
}

/// A square stick pad: drag to move (x right, y up; `invert_y`: up is
/// negative), let go to centre. `shown` is where the stick is (from any source).
fn stick_pad(
    ui: &mut egui::Ui,
    label: &str,
    x: &mut f64,
    y: &mut f64,
    shown: (f64, f64),
    invert_y: bool,
) {
    let flip = if invert_y { -1.0 } else { 1.0 };
    ui.vertical(|ui| {
        let size = egui::vec2(110.0, 110.0);
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::drag());
        if let (true, Some(p)) = (response.dragged(), response.interact_pointer_pos()) {
            let d = (p - rect.center()) / (0.5 * size.x);
            *x = (d.x as f64).clamp(-1.0, 1.0);
            *y = (-flip * d.y as f64).clamp(-1.0, 1.0);
        } else {
            *x = 0.0;
            *y = 0.0;
        }
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 8.0, Color32::from_gray(40));
        painter.line_segment(
            [rect.center_top(), rect.center_bottom()],
            egui::Stroke::new(1.0, Color32::from_gray(70)),
        );
        painter.line_segment(
            [rect.left_center(), rect.right_center()],
            egui::Stroke::new(1.0, Color32::from_gray(70)),
        );
        let knob = rect.center()
            + egui::vec2(shown.0 as f32, (-flip * shown.1) as f32) * (0.5 * size.x - 10.0);
        painter.circle_filled(knob, 9.0, Color32::from_rgb(90, 170, 250));
        ui.label(RichText::new(label).small());
    });
}
