//! The panels beyond the basics: stabilised flight (sticks, gains), compare
//! mode, the tilt sweep plot, and PX4 geometry in and out.

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::app::config::LiveConfig;
use crate::app::live::{LiveSim, MAX_GHOSTS};
use crate::app::TiltlabApp;
use crate::physics::control::{Gains, Mode, Sticks, DEFAULT_MAX_RPM};
use crate::physics::presets::Preset;
use crate::studies::sweep::{self, SweepPoint};

/// A computed tilt sweep, kept until the next one.
pub struct SweepResult {
    pub preset: Preset,
    pub points: Vec<SweepPoint>,
    pub failed: usize,
}

/// Where the sticks come from this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StickInput {
    /// The on-screen pads (set while dragged, centred when let go).
    pub pads: Sticks,
    /// Whether any source moved a stick last frame (so releasing it recentres).
    pub active: bool,
}

const RED: Color32 = Color32::from_rgb(230, 80, 60);

impl TiltlabApp {
    /// Reads keyboard, gamepad and the on-screen pads into the pilot's sticks.
    /// Only a source in use writes them, so sticks set through the embedding
    /// API stay until a person takes over.
    pub(crate) fn read_sticks(&mut self, ctx: &egui::Context) {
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
        }
        if let Some(g) = gamepad_sticks() {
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
            self.live.sticks = s;
        }
        self.sticks.active = moved;
    }

    pub(crate) fn flight_ui(&mut self, ui: &mut egui::Ui) {
        let stab = self.live.stabilised();
        ui.horizontal(|ui| {
            if ui.radio(!stab, "direct motor commands").clicked() && stab {
                let _ = self.live.set_stabilised(false);
            }
            if ui
                .radio(stab, "stabilised")
                .on_hover_text("attitude and rate loops fly the vehicle; the sticks ask for angles (or rates), yaw rate and climb rate")
                .clicked()
                && !stab
            {
                if let Err(e) = self.live.set_stabilised(true) {
                    self.live.notice = Some(format!("cannot fly stabilised: {e}"));
                }
            }
        });
        if !self.live.stabilised() {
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
            let shown = self.live.sticks;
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
        if let Some(c) = self.live.controller() {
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
            .show(ui, |ui| self.gains_ui(ui));
    }

    fn gains_ui(&mut self, ui: &mut egui::Ui) {
        let mut g = self.live.gains.clone();
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("sticks command");
            changed |= ui
                .radio_value(&mut g.mode, Mode::Attitude, "angles")
                .changed();
            changed |= ui.radio_value(&mut g.mode, Mode::Rate, "rates").changed();
        });
        let mut row3 =
            |ui: &mut egui::Ui, label: &str, hint: &str, v: &mut [f64; 3], speed: f64| {
                ui.horizontal(|ui| {
                    ui.label(label).on_hover_text(hint);
                    for x in v.iter_mut() {
                        changed |= ui
                            .add(egui::DragValue::new(x).speed(speed).range(0.0..=1.0e4))
                            .changed();
                    }
                });
            };
        row3(
            ui,
            "attitude P 1/s",
            "rate setpoint per rad of attitude error (roll, pitch, yaw)",
            &mut g.attitude_p_per_s,
            0.1,
        );
        row3(
            ui,
            "rate P 1/s",
            "angular acceleration per rad/s of rate error",
            &mut g.rate_p_per_s,
            0.2,
        );
        row3(
            ui,
            "rate I 1/s²",
            "angular acceleration per rad of integrated rate error",
            &mut g.rate_i_per_s2,
            0.2,
        );
        row3(
            ui,
            "rate D",
            "angular acceleration per rad/s² of measured rate change",
            &mut g.rate_d,
            0.01,
        );
        row3(
            ui,
            "max rate °/s",
            "rate limit per axis; full stick in rate mode, full yaw stick in both",
            &mut g.max_rate_deg_s,
            1.0,
        );
        let mut one =
            |ui: &mut egui::Ui, label: &str, v: &mut f64, range: std::ops::RangeInclusive<f64>| {
                changed |= ui.add(egui::Slider::new(v, range).text(label)).changed();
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
            if let Err(e) = self.live.set_gains(g) {
                self.live.notice = Some(e);
            }
        }
    }

    pub(crate) fn compare_ui(&mut self, ui: &mut egui::Ui) {
        ui.label(
            RichText::new(
                "Fly other configurations beside this one from the same inputs: the same \
                 offsets from each one's own trim, the same manoeuvre, or the same sticks. \
                 Their lines are dashed in the angle and rate plots.",
            )
            .small(),
        );
        let current = self.live.config.preset.clone();
        ui.horizontal_wrapped(|ui| {
            for p in Preset::ALL {
                if p.key() == current {
                    continue;
                }
                let idx = self.live.ghosts.iter().position(|g| g.preset == Some(p));
                let mut on = idx.is_some();
                if ui.checkbox(&mut on, p.label()).changed() {
                    match idx {
                        Some(i) => self.live.remove_ghost(i),
                        None => {
                            if let Err(e) = self.live.add_ghost(
                                p.label(),
                                Some(p),
                                p.vehicle(&crate::formats::propeller_csv::apc_9x45mr()),
                            ) {
                                self.live.notice = Some(e);
                            }
                        }
                    }
                }
            }
        });
        if ui
            .add_enabled(
                self.live.ghosts.len() < MAX_GHOSTS,
                egui::Button::new("Snapshot this configuration"),
            )
            .on_hover_text("keep the current vehicle as a ghost, then edit this one and compare")
            .clicked()
        {
            let v = self.live.vehicle().clone();
            let n = self
                .live
                .ghosts
                .iter()
                .filter(|g| g.preset.is_none())
                .count();
            if let Err(e) = self.live.add_ghost(&format!("snapshot {}", n + 1), None, v) {
                self.live.notice = Some(e);
            }
        }
        let mut remove = None;
        for (i, g) in self.live.ghosts.iter().enumerate() {
            ui.horizontal(|ui| {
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
            self.live.remove_ghost(i);
        }
        if !self.live.ghosts.is_empty() {
            ui.checkbox(
                &mut self.scene.ghosts_side_by_side,
                "ghosts side by side (off: overlaid)",
            );
        }
    }

    pub(crate) fn sweep_ui(&mut self, ui: &mut egui::Ui) {
        ui.label(
            RichText::new(
                "Authority (largest moment both ways at trim, motors within 0..10000 rpm) \
                 and hover power against the characteristic tilt, one trim per angle.",
            )
            .small(),
        );
        ui.horizontal(|ui| {
            for p in [Preset::VTail, Preset::Dihedral] {
                if ui.button(format!("sweep {} 0..45°", p.label())).clicked() {
                    let tilts: Vec<f64> = (0..=45).map(f64::from).collect();
                    let all = sweep::tilt_sweep(p, &tilts, DEFAULT_MAX_RPM, 0);
                    let failed = all.iter().filter(|r| r.is_err()).count();
                    self.sweep = Some(SweepResult {
                        preset: p,
                        points: all.into_iter().filter_map(Result::ok).collect(),
                        failed,
                    });
                }
            }
        });
        let Some(sw) = &self.sweep else { return };
        ui.label(format!("{} (APC 9x4.5MR)", sw.preset.label()));
        if sw.failed > 0 {
            ui.colored_label(
                RED,
                format!("{} angles have no trim and are left out", sw.failed),
            );
        }
        let pts = &sw.points;
        let line = |name: &str, f: &dyn Fn(&SweepPoint) -> f64| {
            Line::new(
                name.to_owned(),
                PlotPoints::from(pts.iter().map(|p| [p.tilt_deg, f(p)]).collect::<Vec<_>>()),
            )
        };
        Plot::new("sweep-authority")
            .height(150.0)
            .legend(Legend::default())
            .x_axis_label("tilt (deg)")
            .y_axis_label("N m")
            .include_y(0.0)
            .show(ui, |p| {
                p.line(line("roll", &|s| s.roll_authority_n_m));
                p.line(line("pitch", &|s| s.pitch_authority_n_m));
                p.line(line("yaw", &|s| s.yaw_authority_n_m));
            });
        Plot::new("sweep-power")
            .height(110.0)
            .legend(Legend::default())
            .x_axis_label("tilt (deg)")
            .y_axis_label("W")
            .show(ui, |p| p.line(line("hover power", &|s| s.hover_power_w)));
    }

    pub(crate) fn px4_ui(&mut self, ui: &mut egui::Ui) {
        use crate::formats::px4;
        if ui
            .button("Download PX4 parameters")
            .on_hover_text(
                "CA_ROTOR_COUNT, CA_ROTORn_PX/PY/PZ, AX/AY/AZ, KM (QGroundControl .params)",
            )
            .clicked()
        {
            let rpm = self.live.config.rpm_commands();
            let text = px4::export_params(
                &px4::rotors(self.live.vehicle(), &rpm),
                "from the Tiltlab app (KM at the current commands)",
            );
            self.download("tiltlab-px4.params", &text);
        }
        ui.add(
            egui::TextEdit::multiline(&mut self.px4_paste)
                .hint_text("paste PX4 parameters (CA_ROTOR*) here")
                .desired_rows(3)
                .desired_width(f32::INFINITY),
        );
        if ui.button("Import pasted PX4 parameters").clicked() {
            let result = px4::scenario_from_params(&self.px4_paste)
                .map_err(|e| e.to_string())
                .and_then(|sc| LiveConfig::from_scenario(&sc))
                .and_then(LiveSim::from_config);
            match result {
                Ok(mut live) => {
                    live.time_scale = self.live.time_scale;
                    live.trim();
                    live.reset();
                    self.live = live;
                }
                Err(e) => {
                    self.live.notice = Some(format!(
                        "PX4 parameters: {e}; kept the current configuration"
                    ))
                }
            }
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

/// The first connected gamepad's sticks (standard mapping, mode 2: left
/// stick yaw and throttle, right stick roll and pitch; pushed forward is
/// pitch down and throttle up), with a small dead zone.
#[cfg(target_arch = "wasm32")]
fn gamepad_sticks() -> Option<Sticks> {
    use wasm_bindgen::JsValue;
    // Read through Reflect, so that anything the browser (or a test) hands
    // back is checked rather than trusted to be a Gamepad.
    let get = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &JsValue::from_str(k)).ok();
    let pads = web_sys::window()?.navigator().get_gamepads().ok()?;
    for pad in pads.iter() {
        if !pad.is_object() || get(&pad, "connected").and_then(|c| c.as_bool()) != Some(true) {
            continue;
        }
        let Some(axes) = get(&pad, "axes").filter(js_sys::Array::is_array) else {
            continue;
        };
        let axes = js_sys::Array::from(&axes);
        if axes.length() < 4 {
            continue;
        }
        let a = |k: u32| {
            let v = axes.get(k).as_f64().unwrap_or(0.0);
            if v.is_finite() && v.abs() > 0.06 {
                v.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        };
        return Some(Sticks {
            yaw: a(0),
            throttle: -a(1),
            roll: a(2),
            pitch: a(3),
        });
    }
    None
}

#[cfg(not(target_arch = "wasm32"))]
fn gamepad_sticks() -> Option<Sticks> {
    None
}

/// The validation replay in the app: a dropped (or example) flight log and
/// bench table, the paper's corrections, and the result.
pub struct Validation {
    pub log: Option<(String, crate::formats::flight_log::FlightLog)>,
    pub calibration: Option<(String, crate::formats::bench_csv::Calibration)>,
    pub rpm_scale: f64,
    pub motor_rpm_scale: [f64; 4],
    pub arm_delta_mm: [f64; 4],
    pub result: Option<Result<ValidationResult, String>>,
}

pub struct ValidationResult {
    pub rows: Vec<crate::studies::replay::ReplayRow>,
    pub summary: crate::studies::replay::ReplaySummary,
}

impl Default for Validation {
    fn default() -> Self {
        Self {
            log: None,
            calibration: None,
            rpm_scale: 1.0,
            motor_rpm_scale: [1.0; 4],
            arm_delta_mm: [0.0; 4],
            result: None,
        }
    }
}

/// What a dropped CSV is, by its header: a bench table, a flight log, or neither.
pub enum DroppedCsv {
    Bench(crate::formats::bench_csv::Calibration),
    Log(crate::formats::flight_log::FlightLog),
}

/// Reads a dropped CSV as a bench table (`throttle_pct,...`) or a flight log (`t_s,...`).
pub fn read_dropped_csv(name: &str, text: &str) -> Result<DroppedCsv, String> {
    use crate::formats::bench_csv::Calibration;
    use crate::formats::flight_log::FlightLog;
    let header = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if header.starts_with("throttle_pct") {
        Calibration::from_csv(text, name)
            .map(DroppedCsv::Bench)
            .map_err(|e| e.to_string())
    } else if header.starts_with("t_s") {
        FlightLog::from_csv(text, name)
            .map(DroppedCsv::Log)
            .map_err(|e| e.to_string())
    } else {
        Err(format!(
            "{name}: a CSV here is a flight log (header `t_s,...`) or a bench table (`throttle_pct,...`)"
        ))
    }
}

impl TiltlabApp {
    pub(crate) fn open_dropped_csv(&mut self, name: &str, text: &str) {
        match read_dropped_csv(name, text) {
            Ok(DroppedCsv::Bench(c)) => self.validation.calibration = Some((name.to_owned(), c)),
            Ok(DroppedCsv::Log(l)) => self.validation.log = Some((name.to_owned(), l)),
            Err(e) => self.live.notice = Some(e),
        }
        self.validation.result = None;
    }

    /// Replays the loaded log through the current vehicle (physics::replay).
    pub fn run_validation(&mut self) {
        use crate::physics::run::{BaseRpm, RunSpec, Scenario};
        use crate::studies::replay::{self, Corrections};
        let v = &self.validation;
        let Some((_, log)) = &v.log else {
            self.validation.result = Some(Err(
                "drop a flight-log CSV first (or load the example)".into()
            ));
            return;
        };
        let sc = Scenario {
            name: "app".into(),
            vehicle: self.live.vehicle().clone(),
            environment: *self.live.environment(),
            initial: crate::physics::State::default(),
            controller: None,
            run: RunSpec {
                duration_s: 1.0,
                dt_s: crate::app::live::DT_S,
                base_rpm: BaseRpm::Trim,
                steps: vec![],
                disturbances: vec![],
                setpoints: vec![],
            },
        };
        let corrections = Corrections {
            rpm_scale: v.rpm_scale,
            motor_rpm_scale: v.motor_rpm_scale.to_vec(),
            arm_delta_m: v.arm_delta_mm.iter().map(|mm| mm * 1e-3).collect(),
        };
        let result = replay::replay(log, &sc, v.calibration.as_ref().map(|c| &c.1), &corrections)
            .map(|(rows, summary)| ValidationResult { rows, summary })
            .map_err(|e| e.to_string());
        self.validation.result = Some(result);
    }

    pub(crate) fn validation_ui(&mut self, ui: &mut egui::Ui) {
        ui.label(
            RichText::new(
                "The paper's Section III: drop a flight-log CSV (t_s, rpm_i | throttle_i_pct | \
                 pwm_i_us, roll_rad, pitch_rad, yaw_rad) and, for throttle or PWM, a bench CSV \
                 (throttle_pct, thrust_n) onto the window; the log's commands fly the current \
                 vehicle and its attitude is compared with the logged one.",
            )
            .small(),
        );
        if ui
            .button("Load the example (V-tail, motor 2 fast, arms 3 mm long)")
            .on_hover_text("generated by the model, as assets/validation/log_mismatch.csv and bench.csv; choose the V-tail preset")
            .clicked()
        {
            match crate::studies::replay::example() {
                Ok(ex) => {
                    self.open_dropped_csv("log_mismatch.csv", &ex.log_mismatch_csv);
                    self.open_dropped_csv("bench.csv", &ex.bench_csv);
                }
                Err(e) => self.live.notice = Some(e.to_string()),
            }
        }
        let v = &mut self.validation;
        ui.label(match &v.log {
            Some((n, l)) => format!("log: {n} ({} rows, {} motors)", l.rows.len(), l.motors),
            None => "log: none".into(),
        });
        ui.label(match &v.calibration {
            Some((n, c)) => format!("bench: {n} ({} points)", c.points.len()),
            None => "bench: none".into(),
        });
        ui.add(egui::Slider::new(&mut v.rpm_scale, 0.5..=1.5).text("rpm scale (all)"));
        ui.horizontal(|ui| {
            ui.label("rpm scale per motor");
            for x in &mut v.motor_rpm_scale {
                ui.add(egui::DragValue::new(x).speed(0.001).range(0.5..=1.5));
            }
        });
        ui.horizontal(|ui| {
            ui.label("arm change mm");
            for x in &mut v.arm_delta_mm {
                ui.add(egui::DragValue::new(x).speed(0.1).range(-50.0..=50.0));
            }
        });
        if ui.button("Replay").clicked() {
            self.run_validation();
        }
        match &self.validation.result {
            None => {}
            Some(Err(e)) => {
                ui.colored_label(RED, e);
            }
            Some(Ok(r)) => {
                let s = &r.summary;
                let show = |name: &str, v: Option<f64>, at: Option<f64>| match (v, at) {
                    (Some(v), Some(t)) => format!("{name}: {v:.4} rad at {t:.2} s"),
                    _ => format!("{name}: not logged"),
                };
                ui.label(RichText::new("largest divergence").strong());
                ui.label(show("roll", s.max_divergence_roll_rad, s.at_roll_s));
                ui.label(show("pitch", s.max_divergence_pitch_rad, s.at_pitch_s));
                ui.label(show("yaw", s.max_divergence_yaw_rad, s.at_yaw_s));
                if let Some(stop) = &s.stopped {
                    ui.colored_label(RED, stop);
                }
                let names = ["roll", "pitch", "yaw"];
                Plot::new("validation")
                    .height(160.0)
                    .legend(Legend::default())
                    .x_axis_label("t (s)")
                    .y_axis_label("rad")
                    .show(ui, |p| {
                        for (k, name) in names.iter().enumerate() {
                            let colour = crate::app::PLOT_COLOURS[k];
                            let sim: Vec<[f64; 2]> = r
                                .rows
                                .iter()
                                .map(|row| [row.t_s, row.simulated_rad[k]])
                                .collect();
                            let meas: Vec<[f64; 2]> = r
                                .rows
                                .iter()
                                .filter_map(|row| row.measured_rad[k].map(|m| [row.t_s, m]))
                                .collect();
                            p.line(
                                Line::new(format!("{name} simulated"), PlotPoints::from(sim))
                                    .color(colour),
                            );
                            p.line(
                                Line::new(format!("{name} measured"), PlotPoints::from(meas))
                                    .color(colour.gamma_multiply(0.7))
                                    .style(egui_plot::LineStyle::dashed_loose()),
                            );
                        }
                    });
            }
        }
    }
}
