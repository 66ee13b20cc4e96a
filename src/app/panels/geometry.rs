//! "Frame geometry (top view)": every motor seen from above, where it sits,
//! its number, spin and the horizontal part of its thrust direction. Drag a
//! motor to move it (5 mm snap; Shift for free), with optional left-right
//! and front-back mirroring; right-click or double-click fails or restores
//! it. Below, one row per motor: position, failed, stuck, duplicate, remove;
//! add a motor; undo and redo (also Ctrl+Z, Ctrl+Shift+Z).

use egui::{Color32, Pos2, Rect, RichText, Sense, Stroke, Vec2};

use crate::app::config::{LiveConfig, MotorConfig, MAX_APP_MOTORS, MAX_POSITION_M};
use crate::app::live::LiveSim;
use crate::app::panels::help;
use crate::physics::vehicle::thrust_dir_body;
use crate::physics::Spin;

/// The snap of a dragged motor, m.
pub const SNAP_M: f64 = 0.005;
/// Two motors within this of each other's mirror image are mirror partners, m.
const PARTNER_M: f64 = 1e-3;
/// The disc drawn for each propeller: the 9x4.5MR's radius, m.
const DISC_RADIUS_M: f64 = 0.1143;

const CW: Color32 = Color32::from_rgb(242, 115, 20);
const CCW: Color32 = Color32::from_rgb(13, 153, 166);
const FAILED: Color32 = Color32::from_gray(110);

/// What a drag in progress started from.
#[derive(Clone, Debug)]
struct Drag {
    motor: usize,
    start_m: Vec<[f64; 3]>,
    moved_px: Vec2,
}

/// Mirroring, kept between frames.
#[derive(Clone, Copy, Debug, Default)]
struct Mirror {
    left_right: bool,
    front_back: bool,
}

/// Rounds to the snap.
fn snap(x: f64) -> f64 {
    (x / SNAP_M).round() * SNAP_M + 0.0
}

/// The partners of motor `i` under the mirroring (by the positions a drag started from).
fn partners(start: &[[f64; 3]], i: usize, mirror: Mirror) -> Vec<(usize, [f64; 2])> {
    let p = start[i];
    let mut signs = Vec::new();
    if mirror.left_right {
        signs.push([1.0, -1.0]);
    }
    if mirror.front_back {
        signs.push([-1.0, 1.0]);
    }
    if mirror.left_right && mirror.front_back {
        signs.push([-1.0, -1.0]);
    }
    signs
        .into_iter()
        .filter_map(|s| {
            let want = [s[0] * p[0], s[1] * p[1], p[2]];
            (0..start.len())
                .find(|&j| {
                    j != i
                        && (0..3).all(|k| (start[j][k] - want[k]).abs() <= PARTNER_M)
                        // A motor on the mirror line is its own image.
                        && (0..2).any(|k| (want[k] - p[k]).abs() > PARTNER_M)
                })
                .map(|j| (j, s))
        })
        .collect()
}

/// Applies an edit of the vehicle (undoable when `remember`) and sets the
/// commands to the new vehicle's trim where one exists, so the vehicle
/// hovers on as it is reshaped.
pub fn edit(live: &mut LiveSim, mut config: LiveConfig, remember: bool) {
    config.classify();
    let done = if remember {
        live.edit_config(config)
    } else {
        live.set_config(config)
    };
    match done {
        Ok(()) => {
            if let Ok(t) = live.main.trim() {
                let t = t.to_vec();
                live.config.set_rpm_commands(&t);
            }
        }
        Err(e) => live.notice = Some(e.to_string()),
    }
}

/// What the trim of this geometry is: the hover speeds, and where a servo
/// trim solved them, the servo angles and the hover attitude; or why there
/// is none (with the residual), in red.
fn trim_line(ui: &mut egui::Ui, live: &LiveSim) {
    let text = match live.main.trim_solution() {
        Ok(t) => {
            let rpm: Vec<String> = t.rpm.iter().map(|r| format!("{r:.0}")).collect();
            let mut line = format!("trim: {} rpm", rpm.join(", "));
            if t.solved_servos {
                for (i, m) in live.config.motors.iter().enumerate() {
                    if let (Some(servo), Some(tilt)) = (m.servo, t.tilt_deg.get(i)) {
                        let (name, k) = match servo {
                            crate::physics::Servo::BetaX => ("βx", 0),
                            crate::physics::Servo::BetaY => ("βy", 1),
                        };
                        line += &format!("; M{} servo {name} {:.2}° (solved)", i + 1, tilt[k]);
                    }
                }
                line += &format!(
                    "; hovers at roll {:.2}°, pitch {:.2}° (solved)",
                    t.roll_rad.to_degrees(),
                    t.pitch_rad.to_degrees()
                );
            }
            RichText::new(line).small()
        }
        Err(e) => RichText::new(format!("no trim: {e}"))
            .small()
            .color(crate::app::panels::RED),
    };
    ui.add(egui::Label::new(text).wrap());
}

/// The section's body.
pub fn geometry_ui(ui: &mut egui::Ui, live: &mut LiveSim) {
    help(
        ui,
        "Seen from above, front up. Drag a motor (5 mm snap, hold Shift for free); \
         right-click or double-click one to fail or restore it.",
    );
    trim_line(ui, live);
    let mirror_id = egui::Id::unique("tiltlab-mirror");
    let mut mirror: Mirror = ui.data(|d| d.get_temp(mirror_id)).unwrap_or_default();
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut mirror.left_right, "mirror left-right");
        ui.checkbox(&mut mirror.front_back, "mirror front-back");
    });
    ui.data_mut(|d| d.insert_temp(mirror_id, mirror));
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(live.history.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("the last configuration edit (Ctrl+Z)")
            .clicked()
        {
            live.undo();
        }
        if ui
            .add_enabled(live.history.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("the edit undone last (Ctrl+Shift+Z)")
            .clicked()
        {
            live.redo();
        }
    });
    top_view(ui, live, mirror);
    motor_rows(ui, live);
}

fn top_view(ui: &mut egui::Ui, live: &mut LiveSim, mirror: Mirror) {
    let side = ui.available_width().clamp(120.0, 300.0);
    let (rect, _) = ui.allocate_exact_size(Vec2::splat(side), Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, Color32::from_gray(28));
    let config = live.config.clone();
    let reach_m = config
        .motors
        .iter()
        .map(|m| m.position_m[0].hypot(m.position_m[1]))
        .fold(0.1, f64::max)
        + DISC_RADIUS_M;
    let px_per_m = (f64::from(side) / 2.0 - 6.0) / reach_m;
    let c = rect.center();
    let to_screen = |p: [f64; 3]| {
        Pos2::new(
            c.x + (p[1] * px_per_m) as f32,
            c.y - (p[0] * px_per_m) as f32,
        )
    };
    // Body axes: x forward (up the screen), y right.
    let grid = Stroke::new(1.0, Color32::from_gray(70));
    painter.line_segment([rect.center_top(), rect.center_bottom()], grid);
    painter.line_segment([rect.left_center(), rect.right_center()], grid);
    painter.text(
        rect.center_top() + Vec2::new(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        "front (x)",
        egui::FontId::proportional(11.0),
        Color32::from_gray(160),
    );
    painter.text(
        rect.right_center() + Vec2::new(-2.0, 4.0),
        egui::Align2::RIGHT_TOP,
        "right (y)",
        egui::FontId::proportional(11.0),
        Color32::from_gray(160),
    );
    let disc_px = (DISC_RADIUS_M * px_per_m) as f32;
    for (i, m) in config.motors.iter().enumerate() {
        let p = to_screen(m.position_m);
        let colour = if m.failed {
            FAILED
        } else if m.spin == Spin::Cw {
            CW
        } else {
            CCW
        };
        painter.line_segment([c, p], Stroke::new(2.0, Color32::from_gray(90)));
        painter.circle_stroke(p, disc_px, Stroke::new(1.5, colour));
        // The spin: a mark at the disc's edge, ahead in the turning direction.
        let turn = if m.spin == Spin::Cw { 1.0 } else { -1.0 };
        let a = 0.6f32;
        let mark = p + Vec2::new(a.cos() * turn, -a.sin()) * disc_px;
        painter.circle_filled(mark, 2.5, colour);
        // The horizontal part of the thrust direction (its length: sin of the lean).
        let d = thrust_dir_body(m.tilt_deg[0].to_radians(), m.tilt_deg[1].to_radians());
        let lean = Vec2::new(d.y as f32, -d.x as f32) * 2.0 * disc_px;
        if lean.length() > 0.5 {
            painter.arrow(p, lean, Stroke::new(2.0, Color32::from_rgb(255, 217, 0)));
        }
        if m.failed {
            let k = 6.0;
            let s = Stroke::new(2.0, Color32::from_rgb(230, 80, 60));
            painter.line_segment([p + Vec2::new(-k, -k), p + Vec2::new(k, k)], s);
            painter.line_segment([p + Vec2::new(-k, k), p + Vec2::new(k, -k)], s);
        }
        painter.text(
            p + Vec2::new(0.0, -disc_px - 2.0),
            egui::Align2::CENTER_BOTTOM,
            format!("M{}", i + 1),
            egui::FontId::proportional(12.0),
            Color32::WHITE,
        );
    }
    // Handles last, so that they sit over every disc.
    let drag_id = egui::Id::unique("tiltlab-top-view-drag");
    for (i, m) in config.motors.iter().enumerate() {
        let p = to_screen(m.position_m);
        let handle = Rect::from_center_size(p, Vec2::splat(16.0)).intersect(rect);
        let label = format!("M{} in the top view", i + 1);
        let resp = ui
            .interact(handle, drag_id.with(i), Sense::click_and_drag())
            .on_hover_text(format!(
                "M{}: drag to move ({} mm snap, Shift for free); right-click or double-click to {} it",
                i + 1,
                SNAP_M * 1000.0,
                if m.failed { "restore" } else { "fail" }
            ));
        resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, ui.is_enabled(), &label));
        ui.painter()
            .circle_filled(p, 4.0, Color32::from_rgba_unmultiplied(255, 255, 255, 180));
        if resp.drag_started() {
            let start_m = config.motors.iter().map(|m| m.position_m).collect();
            ui.data_mut(|d| {
                d.insert_temp(
                    drag_id,
                    Drag {
                        motor: i,
                        start_m,
                        moved_px: Vec2::ZERO,
                    },
                )
            });
            live.history.push(live.config.clone());
        }
        if resp.dragged() {
            let drag: Option<Drag> = ui.data(|d| d.get_temp(drag_id));
            if let Some(mut drag) = drag.filter(|d| d.motor == i) {
                drag.moved_px += resp.drag_delta();
                let free = ui.input(|inp| inp.modifiers.shift);
                let s = drag.start_m[i];
                let mut x = s[0] - f64::from(drag.moved_px.y) / px_per_m;
                let mut y = s[1] + f64::from(drag.moved_px.x) / px_per_m;
                if !free {
                    x = snap(x);
                    y = snap(y);
                }
                let (x, y) = (
                    x.clamp(-MAX_POSITION_M, MAX_POSITION_M),
                    y.clamp(-MAX_POSITION_M, MAX_POSITION_M),
                );
                let mut c2 = live.config.clone();
                c2.motors[i].position_m[0] = x;
                c2.motors[i].position_m[1] = y;
                for (j, sign) in partners(&drag.start_m, i, mirror) {
                    c2.motors[j].position_m[0] = sign[0] * x;
                    c2.motors[j].position_m[1] = sign[1] * y;
                }
                ui.data_mut(|d| d.insert_temp(drag_id, drag));
                edit(live, c2, false);
            }
        }
        if resp.secondary_clicked() || resp.double_clicked() {
            let mut c2 = live.config.clone();
            let m = &mut c2.motors[i];
            m.failed = !m.failed;
            m.stuck_rpm = None;
            edit(live, c2, true);
        }
    }
}

fn motor_rows(ui: &mut egui::Ui, live: &mut LiveSim) {
    let mut config = live.config.clone();
    let before = config.clone();
    let n = config.motors.len();
    let mut remove = None;
    let mut duplicate = None;
    let rpm_now: Vec<f64> = live.main.motor_rpm().to_vec();
    for (i, m) in config.motors.iter_mut().enumerate() {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(format!("M{}", i + 1)).strong());
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                ui.add(
                    egui::DragValue::new(&mut m.position_m[k])
                        .speed(0.001)
                        .range(-MAX_POSITION_M..=MAX_POSITION_M)
                        .max_decimals(3)
                        .prefix(format!("{axis} "))
                        .suffix(" m"),
                )
                .on_hover_text(format!(
                    "M{} position along body {axis} from the centre of gravity \
                     (x forward, y right, z down), m",
                    i + 1
                ));
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.add_space(24.0);
            if ui
                .checkbox(&mut m.failed, "failed")
                .on_hover_text("stopped: no thrust, no torque, whatever the command")
                .changed()
                && m.failed
            {
                m.stuck_rpm = None;
            }
            let mut stuck = m.stuck_rpm.is_some();
            if ui
                .checkbox(&mut stuck, "stuck")
                .on_hover_text(
                    "held at a speed whatever the command (set below; starts at its speed now)",
                )
                .changed()
            {
                m.stuck_rpm = stuck.then(|| rpm_now.get(i).copied().unwrap_or(0.0).round());
                if stuck {
                    m.failed = false;
                }
            }
            if let Some(r) = &mut m.stuck_rpm {
                ui.add(
                    egui::DragValue::new(r)
                        .speed(10.0)
                        .range(0.0..=crate::physics::vehicle::MAX_STUCK_RPM)
                        .suffix(" rpm"),
                );
            }
            if ui
                .add_enabled(n < MAX_APP_MOTORS, egui::Button::new("Duplicate"))
                .on_hover_text("a copy of this motor beside it (5 cm to the right)")
                .clicked()
            {
                duplicate = Some(i);
            }
            if ui
                .add_enabled(n > 1, egui::Button::new("Remove"))
                .on_hover_text("take this motor off the frame")
                .clicked()
            {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = duplicate {
        let mut m = config.motors[i].clone();
        m.position_m[1] = (m.position_m[1] + 0.05).min(MAX_POSITION_M);
        config.motors.insert(i + 1, m);
    }
    if let Some(i) = remove {
        config.motors.remove(i);
    }
    if ui
        .add_enabled(n < MAX_APP_MOTORS, egui::Button::new("Add motor"))
        .on_hover_text(format!(
            "a new motor at the front, upright, spinning against the last one (at most {MAX_APP_MOTORS})"
        ))
        .clicked()
    {
        let spin = config.motors.last().map_or(Spin::Cw, |m| m.spin.reversed());
        let propeller = config
            .motors
            .last()
            .map_or_else(crate::app::config::default_propeller, |m| {
                m.propeller.clone()
            });
        config.motors.push(MotorConfig {
            position_m: [0.15, 0.0, 0.0],
            tilt_deg: [0.0, 0.0],
            spin,
            delta_rpm: 0.0,
            failed: false,
            stuck_rpm: None,
            servo: None,
            propeller,
        });
    }
    if config != before {
        edit(live, config, true);
    }
}
