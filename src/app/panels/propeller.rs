//! The propellers section: choose a library propeller for every motor or for
//! one, and see its CT(J) and CP(J) at the motor's speed now, with each
//! motor's operating point moving live. For the two Slow Flyers UIUC
//! measured, the measured points sit beside APC's computed curve.

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points};

use crate::app::live::LiveSim;
use crate::app::panels::help;
use crate::formats::propeller_library::{self, ENTRIES};

const CT_COLOUR: Color32 = Color32::from_rgb(90, 170, 255);
const CP_COLOUR: Color32 = Color32::from_rgb(255, 170, 60);

/// The section's body.
pub fn propeller_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    help(
        ui,
        "Every motor's thrust and drag torque come from its propeller's table at the motor's \
         own advance ratio J = V/(nD). Choose a propeller for all motors or for one.",
    );
    let n = live.config.motors.len();
    let which_id = egui::Id::unique("tiltlab-propeller-motor");
    // 0: all motors; i + 1: motor i.
    let mut which: usize = ui.data(|d| d.get_temp(which_id)).unwrap_or(0);
    if which > n {
        which = 0;
    }
    let shown = which.saturating_sub(1);
    let current = live.config.motors[shown].propeller.clone();
    let mut picked = None;
    ui.horizontal_wrapped(|ui| {
        // Tall enough for every entry without a scroll bar (16 motors and "all").
        egui::ComboBox::new("propeller-motors", "motors")
            .height(400.0)
            .selected_text(match which {
                0 => "all".to_owned(),
                i => format!("M{i}"),
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut which, 0, "all");
                for i in 0..n {
                    ui.selectable_value(&mut which, i + 1, format!("M{}", i + 1));
                }
            })
            .response
            .on_hover_text("which motors the propeller below is for");
        egui::ComboBox::new("propeller-table", "propeller")
            .height(400.0)
            .selected_text(label(&current))
            .show_ui(ui, |ui| {
                for e in ENTRIES {
                    let r = ui
                        .selectable_label(current == e.id, label(e.id))
                        .on_hover_text(format!("`{}`, {} m; {}", e.id, e.diameter_m, e.source));
                    if r.clicked() {
                        picked = Some(e.id);
                    }
                }
            })
            .response
            .on_hover_text("APC's computed table (the scenario file's `data = \"apc-SIZE\"`)");
    });
    ui.data_mut(|d| d.insert_temp(which_id, which));
    if let Some(id) = picked {
        let mut c = live.config.clone();
        for (i, m) in c.motors.iter_mut().enumerate() {
            if which == 0 || which == i + 1 {
                m.propeller = id.to_owned();
            }
        }
        crate::app::panels::geometry::edit(live, c, true);
    }
    let fetching = live.tables.in_flight();
    if !fetching.is_empty() {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(format!("fetching {}…", fetching.join(", ")));
        });
    }
    curves_ui(ui, live, shown);
}

/// A propeller's name and diameter (`10x4.7SF, 0.254 m`).
fn label(id: &str) -> String {
    match propeller_library::entry(id) {
        Some(e) => format!("{}, {} m", e.name, e.diameter_m),
        None => id.to_owned(),
    }
}

/// CT(J) and CP(J) of motor `shown`'s propeller at its speed now, every
/// motor on that propeller at its operating point, and UIUC's measured
/// sweep nearest that speed where there is one.
fn curves_ui(ui: &mut egui::Ui, live: &LiveSim, shown: usize) {
    let vehicle = live.vehicle();
    let Some(motor) = vehicle.motors.get(shown) else {
        return;
    };
    let out = live.motor_outputs();
    let prop = &motor.propeller;
    let rpm_now = out.get(shown).map_or(0.0, |o| o.rpm);
    // A stopped motor is drawn at the base speed (the table needs one).
    let rpm = if rpm_now > 100.0 {
        rpm_now
    } else {
        live.config.base_rpm.max(1000.0)
    };
    let same: Vec<usize> = (0..vehicle.motors.len())
        .filter(|&i| vehicle.motors[i].propeller.name == prop.name)
        .collect();
    let j_max = same
        .iter()
        .filter_map(|&i| out.get(i).map(|o| o.j))
        .fold(0.8_f64, |a, j| a.max(1.2 * j))
        .min(3.0);
    let curve = |pick: fn(&crate::physics::propeller::Coefficients) -> f64| -> Vec<[f64; 2]> {
        (0..=80)
            .map(|k| {
                let j = j_max * f64::from(k) / 80.0;
                [j, pick(&prop.coefficients(j, rpm))]
            })
            .collect()
    };
    let measured = crate::formats::uiuc::measured(&prop.name).and_then(Result::ok);
    let sweep = measured.as_ref().and_then(|m| {
        m.sweeps
            .iter()
            .min_by(|a, b| (a.rpm - rpm).abs().total_cmp(&(b.rpm - rpm).abs()))
    });
    let o = out.get(shown);
    ui.label(
        RichText::new(format!(
            "M{}: {:.0} rpm, J {:.3}, CT {:.4}, CP {:.4}",
            shown + 1,
            rpm_now,
            o.map_or(0.0, |o| o.j),
            o.map_or(0.0, |o| o.ct),
            o.map_or(0.0, |o| o.cp)
        ))
        .monospace(),
    );
    ui.label(
        RichText::new(match (&measured, sweep) {
            (Some(_), Some(s)) => format!(
                "lines: computed by APC at {rpm:.0} rpm; dots: measured by UIUC at about {:.0} rpm \
                 ({}), J = 0 from its static test",
                s.rpm,
                s.file.rsplit('/').next().unwrap_or(s.file)
            ),
            _ => format!("computed by APC at {rpm:.0} rpm (no measurements shipped for this one)"),
        })
        .small()
        .weak(),
    );
    Plot::new("propeller-curves")
        .height(170.0)
        .legend(Legend::default())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("J")
        .show(ui, |p| {
            p.line(
                Line::new("CT computed (APC)", PlotPoints::from(curve(|c| c.ct))).color(CT_COLOUR),
            );
            p.line(
                Line::new("CP computed (APC)", PlotPoints::from(curve(|c| c.cp))).color(CP_COLOUR),
            );
            if let (Some(m), Some(s)) = (&measured, sweep) {
                let near_static = m
                    .static_points
                    .iter()
                    .min_by(|a, b| (a[0] - rpm).abs().total_cmp(&(b[0] - rpm).abs()));
                let pts = |k: usize| -> Vec<[f64; 2]> {
                    near_static
                        .map(|r| [0.0, r[k]])
                        .into_iter()
                        .chain(s.points.iter().map(|r| [r[0], r[k]]))
                        .collect()
                };
                p.points(
                    Points::new("CT measured (UIUC)", pts(1))
                        .radius(2.5)
                        .color(CT_COLOUR.gamma_multiply(0.7)),
                );
                p.points(
                    Points::new("CP measured (UIUC)", pts(2))
                        .radius(2.5)
                        .color(CP_COLOUR.gamma_multiply(0.7)),
                );
            }
            let ops = |k: fn(&crate::physics::dynamics::MotorOutput) -> f64| -> Vec<[f64; 2]> {
                same.iter()
                    .filter_map(|&i| out.get(i))
                    .map(|o| [o.j, k(o)])
                    .collect()
            };
            p.points(
                Points::new("operating points (each motor)", ops(|o| o.ct))
                    .radius(4.5)
                    .color(Color32::WHITE),
            );
            p.points(
                Points::new("", ops(|o| o.cp))
                    .radius(4.5)
                    .color(Color32::WHITE),
            );
        });
}
