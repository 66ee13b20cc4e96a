//! "Why it turns": each body moment taken apart per motor and mechanism,
//! live (physics::moments, the integrator's own terms), each motor's thrust
//! split into lift and a sideways part, and what the tilt costs in hover.

use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, HLine, LineStyle, Plot};

use crate::app::live::LiveSim;
use crate::app::panels::plots::PLOT_COLOURS;
use crate::app::panels::{help, RED};
use crate::physics::moments::{tilt_cost, AxisParts, TiltCost};
use crate::physics::Axis;

/// The mechanisms along each bar plot's x axis.
pub const MECHANISMS: [&str; 4] = ["thrust lever", "drag torque", "gyroscopic", "other"];

/// What each mechanism is, for the hover text.
const MECHANISM_HELP: [&str; 4] = [
    "r × (F d): the thrust's lever about the centre of gravity (a tilted motor's side force too)",
    "−s Q d: the reaction to the propeller's drag torque, along the motor's tilted axis",
    "−ω × h: the spinning rotor's gyroscopic moment (zero while the body does not turn)",
    "the disturbance pulse and the rotor-drag option (off in the paper)",
];

/// A motor's colour (the plots' colours, M1..M4 then again).
pub fn motor_colour(i: usize) -> Color32 {
    PLOT_COLOURS[i % PLOT_COLOURS.len()]
}

/// Each mechanism's colour in the bars.
pub const MECHANISM_COLOURS: [Color32; 4] = [
    Color32::from_rgb(240, 170, 60),
    Color32::from_rgb(80, 200, 220),
    Color32::from_rgb(200, 120, 255),
    Color32::from_gray(150),
];

/// How the bars take a moment apart.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BarView {
    /// One bar per mechanism, summed over the motors.
    #[default]
    Mechanism,
    /// One bar per motor, split by mechanism.
    Motor,
}

/// Motor `i`'s part of mechanism `k` (`k == 3`, the rest, belongs to no motor).
fn part(parts: &AxisParts, i: usize, k: usize) -> f64 {
    parts.per_motor.get(i).map_or(0.0, |m| match k {
        0 => m.thrust_lever,
        1 => m.drag_torque,
        2 => m.gyroscopic,
        _ => 0.0,
    })
}

/// Mechanism `k` summed over the motors (`k == 3`: the rest), N m.
pub fn net(parts: &AxisParts, k: usize) -> f64 {
    if k == 3 {
        parts.other
    } else {
        (0..parts.per_motor.len()).map(|i| part(parts, i, k)).sum()
    }
}

/// What makes an axis's moment, said, largest first: per mechanism
/// ("drag torque +0.0123, thrust lever +0.0040") or per motor and mechanism.
pub fn largest_parts(parts: &AxisParts, view: BarView, count: usize) -> String {
    let mut all: Vec<(String, f64)> = match view {
        BarView::Mechanism => (0..4)
            .map(|k| (MECHANISMS[k].to_owned(), net(parts, k)))
            .collect(),
        BarView::Motor => (0..parts.per_motor.len())
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .map(|(i, k)| (format!("M{} {}", i + 1, MECHANISMS[k]), part(parts, i, k)))
            .chain(std::iter::once(("other".to_owned(), parts.other)))
            .collect(),
    };
    all.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let shown: Vec<String> = all
        .iter()
        .take(count)
        .filter(|(_, v)| v.abs() > 1e-9)
        .map(|(n, v)| format!("{n} {v:+.4}"))
        .collect();
    if shown.is_empty() {
        "nothing: every part is zero".into()
    } else {
        shown.join(", ")
    }
}

/// The moment parts of the live flight, one bar plot per axis.
pub fn moments_ui(ui: &mut egui::Ui, live: &LiveSim) {
    help(
        ui,
        "Each body moment now, taken apart by mechanism; the dashed line is the total \
         the body receives. Per motor: which motor makes it.",
    );
    let parts = match live.main.moment_parts() {
        Ok(p) => p,
        Err(e) => {
            ui.colored_label(RED, e.to_string());
            return;
        }
    };
    let id = egui::Id::unique("tiltlab-moment-view");
    let mut view: BarView = ui.data(|d| d.get_temp(id)).unwrap_or_default();
    ui.horizontal_wrapped(|ui| {
        ui.label("bars:");
        ui.selectable_value(&mut view, BarView::Mechanism, "by mechanism")
            .on_hover_text("each mechanism summed over the motors");
        ui.selectable_value(&mut view, BarView::Motor, "by motor")
            .on_hover_text(
                "one bar per motor, split by mechanism (the motors' levers cancel at hover)",
            );
    });
    ui.data_mut(|d| d.insert_temp(id, view));
    ui.horizontal_wrapped(|ui| {
        for (k, m) in MECHANISMS.iter().enumerate() {
            ui.label(RichText::new(*m).color(MECHANISM_COLOURS[k]))
                .on_hover_text(MECHANISM_HELP[k]);
        }
    });
    let by_axis = parts.by_axis();
    for axis in Axis::ALL {
        let a = &by_axis[axis];
        // A fixed name above the plot (it names the plot for screen readers);
        // the live figures below it.
        ui.label(RichText::new(axis.to_string()).strong());
        axis_plot(ui, axis, a, view);
        ui.label(format!("{axis} total {:+.4} N m", a.total))
            .on_hover_text(format!(
                "the moment about body {} the rigid body receives, N m",
                ["x", "y", "z"][axis.index()]
            ));
        ui.label(RichText::new(format!("from: {}", largest_parts(a, view, 3))).small());
    }
    ui.separator();
    thrust_split_ui(ui, &parts.thrust);
    ui.separator();
    tilt_cost_ui(ui, live);
}

/// A bar's hover text.
type BarFormatter = dyn Fn(&Bar, &BarChart) -> String;

/// One axis's bars: per mechanism (net over the motors) or per motor (split
/// by mechanism, positive parts stacked up from 0 and negative down), and
/// the total as a dashed line.
fn axis_plot(ui: &mut egui::Ui, axis: Axis, a: &AxisParts, view: BarView) {
    let n = a.per_motor.len();
    let mut charts: Vec<BarChart> = Vec::new();
    let mut reach = a.total.abs();
    let slots: Vec<String> = match view {
        BarView::Mechanism => ["lever", "drag", "gyro", "other"]
            .iter()
            .map(|m| (*m).to_owned())
            .collect(),
        BarView::Motor => (1..=n)
            .map(|i| format!("M{i}"))
            .chain(std::iter::once("other".into()))
            .collect(),
    };
    let formatter = || -> Box<BarFormatter> {
        Box::new(|bar, _| format!("{}\n{:+.4} N m", bar.name, bar.value))
    };
    match view {
        BarView::Mechanism => {
            for k in 0..4 {
                let v = net(a, k);
                reach = reach.max(v.abs());
                let bar = Bar::new(k as f64, v)
                    .width(0.6)
                    .name(MECHANISMS[k])
                    .fill(MECHANISM_COLOURS[k]);
                charts.push(
                    BarChart::new(MECHANISMS[k], vec![bar])
                        .color(MECHANISM_COLOURS[k])
                        .element_formatter(formatter()),
                );
            }
        }
        BarView::Motor => {
            let (mut up, mut down) = (vec![0.0f64; n + 1], vec![0.0f64; n + 1]);
            for k in 0..4 {
                let mut bars = Vec::new();
                for slot in 0..=n {
                    let v = match (slot < n, k) {
                        (true, 3) | (false, 0..=2) => continue,
                        (true, _) => part(a, slot, k),
                        (false, _) => a.other,
                    };
                    if v == 0.0 {
                        continue;
                    }
                    let base = if v > 0.0 {
                        &mut up[slot]
                    } else {
                        &mut down[slot]
                    };
                    bars.push(
                        Bar::new(slot as f64, v)
                            .base_offset(*base)
                            .width(0.6)
                            .name(format!("{} {}", slots[slot], MECHANISMS[k]))
                            .fill(MECHANISM_COLOURS[k]),
                    );
                    *base += v;
                    reach = reach.max(base.abs());
                }
                charts.push(
                    BarChart::new(MECHANISMS[k], bars)
                        .color(MECHANISM_COLOURS[k])
                        .element_formatter(formatter()),
                );
            }
        }
    }
    // The range grows at once and shrinks slowly, so the bars do not jump.
    let id = egui::Id::unique(("tiltlab-moment-range", axis.index(), view == BarView::Motor));
    let before: f64 = ui.data(|d| d.get_temp(id)).unwrap_or(0.0);
    let half = (reach * 1.15).max(before * 0.97).max(1e-4);
    ui.data_mut(|d| d.insert_temp(id, half));
    let count = slots.len();
    // The panel's visible width (it may scroll sideways).
    let width = (ui.clip_rect().right() - ui.cursor().left() - 4.0).clamp(120.0, 420.0);
    Plot::new(("moment-bars", axis.index()))
        .width(width)
        .height(110.0)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_grid([false, true])
        .y_axis_min_width(36.0)
        .x_grid_spacer(move |_| {
            (0..count)
                .map(|k| egui_plot::GridMark {
                    value: k as f64,
                    step_size: 1.0,
                })
                .collect()
        })
        .x_axis_formatter(move |m, _| {
            let k = m.value.round();
            if (m.value - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < slots.len() {
                slots[k as usize].clone()
            } else {
                String::new()
            }
        })
        .show(ui, |p| {
            p.set_plot_bounds_x(-0.6..=(count as f64 - 0.4));
            p.set_plot_bounds_y(-half..=half);
            for c in charts {
                p.bar_chart(c);
            }
            p.hline(
                HLine::new("total", a.total)
                    .color(Color32::from_gray(235))
                    .style(LineStyle::dashed_loose())
                    .width(1.5),
            );
        });
}

/// Each motor's thrust split along the navigation frame's up.
fn thrust_split_ui(ui: &mut egui::Ui, split: &[crate::physics::moments::ThrustSplit]) {
    ui.label("Each motor's thrust: lift (along up) and sideways, N")
        .on_hover_text("up is the navigation frame's up (−z n), so the split follows the attitude");
    egui::Grid::new("thrust-split")
        .striped(true)
        .show(ui, |ui| {
            for h in ["", "thrust", "lift", "sideways"] {
                ui.label(RichText::new(h).small());
            }
            ui.end_row();
            for (i, s) in split.iter().enumerate() {
                ui.label(RichText::new(format!("M{}", i + 1)).color(motor_colour(i)));
                ui.monospace(format!("{:.3}", s.thrust_n));
                ui.monospace(format!("{:.3}", s.lift_n));
                ui.monospace(format!("{:.3}", s.sideways_n));
                ui.end_row();
            }
        });
}

/// The cost of the tilt at hover (cached per vehicle: it trims twice).
fn tilt_cost_ui(ui: &mut egui::Ui, live: &LiveSim) {
    // The configuration without its speed commands (the cost does not depend on them).
    let mut config = live.config.clone();
    config.base_rpm = 0.0;
    for m in &mut config.motors {
        m.delta_rpm = 0.0;
    }
    type Cached = (crate::app::config::LiveConfig, Result<TiltCost, String>);
    let id = egui::Id::unique("tiltlab-tilt-cost");
    let cached: Option<Cached> = ui.data(|d| d.get_temp(id));
    let cost = match cached {
        Some((c, cost)) if c == config => cost,
        _ => {
            let cost = tilt_cost(live.vehicle(), live.environment()).map_err(|e| e.to_string());
            ui.data_mut(|d| d.insert_temp(id, (config, cost.clone())));
            cost
        }
    };
    ui.label("The cost of the tilt, at hover").on_hover_text(
        "this vehicle trimmed level in calm air, against the same vehicle with every tilt at 0",
    );
    match cost {
        Ok(c) => {
            ui.label(format!(
                "thrust {:.3} N for {:.3} N of lift: {:.3} N ({:.2} %) does not lift",
                c.total_thrust_n,
                c.lift_n,
                c.lift_lost_n,
                100.0 * c.lift_lost_n / c.total_thrust_n.max(1e-12)
            ));
            ui.label(format!(
                "hover power {:.1} W, untilted {:.1} W: {:+.2} W ({:+.2} %)",
                c.hover_power_w,
                c.untilted_hover_power_w,
                c.extra_power_w,
                100.0 * c.extra_power_w / c.untilted_hover_power_w.max(1e-12)
            ));
        }
        Err(e) => {
            ui.colored_label(RED, e);
        }
    }
}
