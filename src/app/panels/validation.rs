//! The validation replay (the paper's Section III): a dropped or example
//! flight log and bench table, the paper's corrections, and the divergence.

use egui::RichText;
use egui_plot::{Line, Plot, PlotPoints};

use crate::app::error::AppError;
use crate::app::live::LiveSim;

use crate::app::panels::{help, RED};
use crate::app::Action;

/// The validation replay in the app: a dropped (or example) flight log and
/// bench table, the paper's corrections, and the result.
pub struct ValidationPanel {
    pub log: Option<(String, crate::formats::flight_log::FlightLog)>,
    pub calibration: Option<(String, crate::formats::bench_csv::Calibration)>,
    pub rpm_scale: f64,
    pub motor_rpm_scale: [f64; 4],
    pub arm_delta_mm: [f64; 4],
    pub result: Option<Result<ValidationResult, AppError>>,
    /// The scenario of the vehicle the loaded log was flown on, when known (the example's).
    pub log_vehicle: Option<String>,
    /// The result window is open.
    pub shown: bool,
}

pub struct ValidationResult {
    pub rows: Vec<crate::studies::replay::ReplayRow>,
    pub summary: crate::studies::replay::ReplaySummary,
}

impl Default for ValidationPanel {
    fn default() -> Self {
        Self {
            log: None,
            calibration: None,
            rpm_scale: 1.0,
            motor_rpm_scale: [1.0; 4],
            arm_delta_mm: [0.0; 4],
            result: None,
            log_vehicle: None,
            shown: false,
        }
    }
}

/// What a dropped CSV is, by its header: a bench table, a flight log, or neither.
pub enum DroppedCsv {
    Bench(crate::formats::bench_csv::Calibration),
    Log(crate::formats::flight_log::FlightLog),
}

/// Reads a dropped CSV as a bench table (`throttle_pct,...`) or a flight log (`t_s,...`).
pub fn read_dropped_csv(name: &str, text: &str) -> Result<DroppedCsv, AppError> {
    use crate::formats::bench_csv::Calibration;
    use crate::formats::flight_log::FlightLog;
    let header = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if header.starts_with("throttle_pct") {
        Ok(DroppedCsv::Bench(Calibration::from_csv(text, name)?))
    } else if header.starts_with("t_s") {
        Ok(DroppedCsv::Log(FlightLog::from_csv(text, name)?))
    } else {
        Err(AppError::field(
            name,
            "a CSV here is a flight log (header `t_s,...`) or a bench table (`throttle_pct,...`)",
        ))
    }
}

impl ValidationPanel {
    /// Takes a dropped CSV as the log or the bench table (by its header).
    pub fn open_csv(&mut self, name: &str, text: &str) -> Result<(), AppError> {
        self.result = None;
        match read_dropped_csv(name, text)? {
            DroppedCsv::Bench(c) => self.calibration = Some((name.to_owned(), c)),
            DroppedCsv::Log(l) => {
                self.log = Some((name.to_owned(), l));
                self.log_vehicle = None;
            }
        }
        Ok(())
    }

    /// Replays the loaded log through the current vehicle (studies::replay).
    pub fn run(&mut self, live: &LiveSim) {
        use crate::physics::run::{RunSpec, Scenario};
        use crate::studies::replay::{self, Corrections};
        let v = &*self;
        let Some((_, log)) = &v.log else {
            self.result = Some(Err(AppError::field(
                "flight log",
                "drop a flight-log CSV first (or load the example)",
            )));
            return;
        };
        let sc = Scenario {
            name: "app".into(),
            vehicle: live.vehicle().clone(),
            environment: *live.environment(),
            initial: crate::physics::State::default(),
            controller: None,
            run: RunSpec {
                dt_s: crate::app::live::DT_S,
                ..RunSpec::hover(1.0)
            },
        };
        let corrections = Corrections {
            rpm_scale: v.rpm_scale,
            // The corrections' four rows are the paper's motors; others get none.
            motor_rpm_scale: (0..sc.vehicle.motors.len())
                .map(|i| v.motor_rpm_scale.get(i).copied().unwrap_or(1.0))
                .collect(),
            arm_delta_m: (0..sc.vehicle.motors.len())
                .map(|i| v.arm_delta_mm.get(i).map_or(0.0, |mm| mm * 1e-3))
                .collect(),
        };
        let result = replay::replay(log, &sc, v.calibration.as_ref().map(|c| &c.1), &corrections)
            .map(|(rows, summary)| ValidationResult { rows, summary })
            .map_err(AppError::from);
        self.result = Some(result);
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, live: &mut LiveSim, actions: &mut Vec<Action>) {
        help(
            ui,
            "The paper's Section III: a flight-log CSV (t_s, rpm_i | throttle_i_pct | \
             pwm_i_us, roll_rad, pitch_rad, yaw_rad) and, for throttle or PWM, a bench CSV \
             (throttle_pct, thrust_n): drop them onto the window or open them here. The log's \
             commands fly the active vehicle and its attitude is compared with the logged one.",
        );
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("Open a file…")
                .on_hover_text("a flight log or bench CSV (or a scenario .toml, which opens as the configuration)")
                .clicked()
            {
                actions.push(Action::PickFile);
            }
            if ui
                .button("Load the example")
                .on_hover_text(
                    "V-tail, motor 2 fast, arms 3 mm long: generated by the model, as \
                     assets/validation/log_mismatch.csv and bench.csv",
                )
                .clicked()
            {
                match crate::studies::replay::example() {
                    Ok(ex) => {
                        let opened = self
                            .open_csv("log_mismatch.csv", &ex.log_mismatch_csv)
                            .and_then(|()| self.open_csv("bench.csv", &ex.bench_csv));
                        match opened {
                            Ok(()) => self.log_vehicle = Some(ex.scenario_toml),
                            Err(e) => live.notice = Some(e.to_string()),
                        }
                    }
                    Err(e) => live.notice = Some(e.to_string()),
                }
            }
        });
        let v = &mut *self;
        ui.label(match &v.log {
            Some((n, l)) => format!("log: {n} ({} rows, {} motors)", l.rows.len(), l.motors),
            None => "log: none".into(),
        });
        ui.label(match &v.calibration {
            Some((n, c)) => format!("bench: {n} ({} points)", c.points.len()),
            None => "bench: none".into(),
        });
        // Does the log fit the active vehicle?
        if let Some((_, log)) = &v.log {
            let n = live.vehicle().motors.len();
            if log.motors != n {
                ui.colored_label(
                    RED,
                    format!("the log has {} motors, the active vehicle {n}", log.motors),
                );
            }
        }
        if let Some(toml) = &v.log_vehicle {
            let own = crate::formats::scenario::ScenarioFile::from_toml(toml)
                .and_then(|f| f.to_scenario(None));
            let same = own
                .as_ref()
                .is_ok_and(|sc| same_airframe(&sc.vehicle, live.vehicle()));
            if !same {
                ui.colored_label(
                    RED,
                    "this log was flown on the example's V-tail, not on the active vehicle: \
                     the replay would show the difference of the two vehicles",
                );
                if ui.button("Load the log's vehicle").clicked() {
                    actions.push(Action::OpenScenario {
                        source: "the example log's vehicle".into(),
                        scenario: Box::new(own.map_err(AppError::from)),
                    });
                }
            }
        }
        ui.add(egui::Slider::new(&mut v.rpm_scale, 0.5..=1.5).text("rpm scale (all)"));
        // Wrapped: four fields and the label are wider than a narrow panel.
        ui.horizontal_wrapped(|ui| {
            ui.label("rpm scale per motor");
            for x in &mut v.motor_rpm_scale {
                ui.add(egui::DragValue::new(x).speed(0.001).range(0.5..=1.5));
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("arm change mm");
            for x in &mut v.arm_delta_mm {
                ui.add(egui::DragValue::new(x).speed(0.1).range(-50.0..=50.0));
            }
        });
        if ui
            .button("Replay")
            .on_hover_text("pauses the live simulation and shows the replay in a window")
            .clicked()
        {
            self.run(live);
            live.paused = true;
            self.shown = true;
        }
        if let Some(Err(e)) = &self.result {
            ui.colored_label(RED, e.to_string());
        }
    }

    /// The replay's result in its own window over the 3D view: the largest
    /// divergence per axis and a plot of measured (dashed) against simulated (solid).
    pub fn result_window(&mut self, ctx: &egui::Context) {
        let Some(Ok(r)) = &self.result else {
            return;
        };
        if !self.shown {
            return;
        }
        let mut open = true;
        // Over the 3D view at the right, clear of the side panel's controls.
        let corner = ctx.content_rect().right_top() + egui::vec2(-12.0, 40.0);
        egui::Window::new("Validation replay")
            .open(&mut open)
            .pivot(egui::Align2::RIGHT_TOP)
            .default_pos(corner)
            .default_size([520.0, 400.0])
            .resizable(true)
            .show(ctx, |ui| {
                let s = &r.summary;
                help(
                    ui,
                    "The live simulation is paused while this is shown (Run or Space goes on).",
                );
                ui.horizontal_wrapped(|ui| {
                    ui.label(RichText::new("largest divergence").strong());
                    for (axis, d) in s.max_divergence.iter() {
                        ui.label(match d {
                            Some(d) => format!("{axis}: {:.4} rad at {:.2} s", d.rad, d.at_s),
                            None => format!("{axis}: not logged"),
                        });
                    }
                });
                if let Some(stop) = &s.stopped {
                    ui.colored_label(RED, stop);
                }
                ui.horizontal_wrapped(|ui| {
                    for (k, name) in ["roll", "pitch", "yaw"].iter().enumerate() {
                        ui.label(
                            RichText::new(format!("― {name}"))
                                .color(crate::app::panels::plots::PLOT_COLOURS[k]),
                        );
                    }
                    ui.label(RichText::new("solid: simulated · dashed: measured (the log)").weak());
                });
                let height = (ui.available_height() - 8.0).max(200.0);
                Plot::new("validation")
                    .height(height)
                    .x_axis_label("t (s)")
                    .y_axis_label("rad")
                    .show(ui, |p| {
                        for k in 0..3 {
                            let colour = crate::app::panels::plots::PLOT_COLOURS[k];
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
                            p.line(Line::new("simulated", PlotPoints::from(sim)).color(colour));
                            p.line(
                                Line::new("measured", PlotPoints::from(meas))
                                    .color(colour)
                                    .width(2.0)
                                    .style(egui_plot::LineStyle::dashed_dense()),
                            );
                        }
                    });
            });
        if !open {
            self.shown = false;
        }
    }
}

/// Same geometry, spins and mass (the propeller and options aside).
fn same_airframe(a: &crate::physics::Vehicle, b: &crate::physics::Vehicle) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs()));
    a.motors.len() == b.motors.len()
        && close(a.mass_kg, b.mass_kg)
        && a.motors.iter().zip(&b.motors).all(|(m, n)| {
            m.spin == n.spin
                && close(m.tilt_x_rad, n.tilt_x_rad)
                && close(m.tilt_y_rad, n.tilt_y_rad)
                && (m.position_body_m - n.position_body_m).length() < 1e-9
        })
}
