//! Input sequences: the list (steps, doublets and chirps on a motor's speed
//! or on a body axis through the allocation), each drawn against time with
//! the motor speed changes it makes, and flying it from trim.

use egui::RichText;
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};

use crate::app::live::{LiveSim, DT_S, MAX_SEQUENCE_END_S};
use crate::app::panels::moments::motor_colour;
use crate::app::panels::{help, RED};
use crate::physics::names::Named;
use crate::physics::run::RunSpec;
use crate::physics::sequences::{Channel, DriveAxis, Sequence, Shape};

/// A legend that leaves the narrow plots readable: small text, see-through.
fn small_legend() -> Legend {
    Legend::default()
        .text_style(egui::TextStyle::Small)
        .background_alpha(0.5)
}

/// Most points drawn per line.
const MAX_POINTS: u64 = 1500;

/// The list's editor, with the drawn curves kept until the list or the trim changes.
#[derive(Default)]
pub struct SequencesPanel {
    /// (list, trim) the curves were drawn for, and per sequence and per motor the points.
    cache: Option<(Vec<Sequence>, Vec<f64>, Curves)>,
}

#[derive(Clone, Default)]
struct Curves {
    /// Per sequence: `[t, value]`.
    shapes: Vec<Vec<[f64; 2]>>,
    /// Per motor: `[t, rpm - trim]` for the whole list.
    motors: Vec<Vec<[f64; 2]>>,
    /// Why the motors' curves are missing, when they are.
    failed: Option<String>,
}

/// A sequence of `shape` with the defaults the app adds.
fn new_sequence(shape: Shape) -> Sequence {
    let (channel, amplitude) = match shape {
        Shape::Step => (Channel::Axis(DriveAxis::Yaw), 0.01),
        Shape::Doublet => (Channel::Axis(DriveAxis::Roll), 0.005),
        Shape::Chirp { .. } => (Channel::Axis(DriveAxis::Pitch), 0.005),
    };
    Sequence {
        shape,
        channel,
        start_s: 0.5,
        duration_s: if matches!(shape, Shape::Chirp { .. }) {
            4.0
        } else {
            0.4
        },
        amplitude,
    }
}

/// A typical amplitude in `channel`'s unit (when the channel changes unit).
fn typical_amplitude(channel: Channel) -> f64 {
    match channel {
        Channel::Motor(_) => 100.0,
        Channel::Axis(DriveAxis::Thrust) => 0.5,
        Channel::Axis(_) => 0.01,
    }
}

fn label(i: usize, s: &Sequence) -> String {
    format!(
        "{}: {} {}, {}",
        i + 1,
        s.shape.key(),
        s.channel.label(),
        s.channel.unit()
    )
}

impl SequencesPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, live: &mut LiveSim) {
        help(
            ui,
            "Steps, doublets and chirps on one motor's speed (rpm) or on an axis: roll, pitch, yaw \
             (N m) or thrust (N), mixed into motor speeds as the mixer does. Fly them open loop \
             from trim.",
        );
        let motors = live.vehicle().motors.len();
        let mut list = live.sequences.clone();
        // The buttons come before the rows, so that a row added or removed
        // does not renumber them (an accessibility press aims at the widget
        // id it saw in the frame before).
        ui.horizontal_wrapped(|ui| {
            for (text, shape) in [
                ("Add step", Shape::Step),
                ("Add doublet", Shape::Doublet),
                (
                    "Add chirp",
                    Shape::Chirp {
                        start_hz: 0.5,
                        end_hz: 5.0,
                    },
                ),
            ] {
                if ui.button(text).clicked() {
                    list.push(new_sequence(shape));
                }
            }
        });
        let mut fly = false;
        ui.horizontal_wrapped(|ui| {
            let some = !live.sequences.is_empty();
            fly = ui
                .add_enabled(some, egui::Button::new("Fly sequences from trim"))
                .on_hover_text(
                    "rest at trim, the list open loop until its last sequence ends, then trim",
                )
                .clicked();
            if ui
                .add_enabled(some, egui::Button::new("Clear the list"))
                .clicked()
            {
                list.clear();
            }
        });
        let now = live.sequence_time_s();
        if let (Some(t), Some(p)) = (now, live.sequence_play()) {
            ui.label(format!("flying: {t:.2} of {:.2} s", p.duration_s));
        }
        let mut remove = None;
        for (i, row) in list.iter_mut().enumerate() {
            ui.separator();
            row_ui(ui, i, row, motors, &mut remove);
        }
        if let Some(i) = remove {
            list.remove(i);
        }
        if list != live.sequences {
            if let Err(e) = live.set_sequences(list) {
                live.notice = Some(format!("{e}; kept the list as it was"));
            }
        }
        if fly {
            live.fly_sequences();
        }
        if live.sequences.is_empty() {
            return;
        }
        self.plots_ui(ui, live, now);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, live: &LiveSim, now: Option<f64>) {
        let Ok(trim) = live.main.trim().map(<[f64]>::to_vec) else {
            ui.colored_label(RED, "no trim: the motor speeds cannot be drawn");
            return;
        };
        let fresh = matches!(&self.cache, Some((l, t, _)) if *l == live.sequences && *t == trim);
        if !fresh {
            let curves = curves(live, &trim);
            self.cache = Some((live.sequences.clone(), trim, curves));
        }
        let Some((list, _, c)) = &self.cache else {
            return;
        };
        let end_s = list.iter().map(Sequence::end_s).fold(0.0, f64::max) + 0.2;
        Plot::new("sequences-shapes")
            .height(110.0)
            .legend(small_legend())
            .x_axis_label("t (s)")
            .y_axis_label("each in its unit")
            .include_x(0.0)
            .include_x(end_s)
            .show(ui, |p| {
                for (i, (s, pts)) in list.iter().zip(&c.shapes).enumerate() {
                    p.line(Line::new(label(i, s), PlotPoints::from(pts.clone())));
                }
                if let Some(t) = now {
                    p.vline(VLine::new("now", t));
                }
            });
        if let Some(why) = &c.failed {
            ui.colored_label(RED, why);
            return;
        }
        ui.label(RichText::new("the motor speed changes they make, rpm").small());
        Plot::new("sequences-motors")
            .height(110.0)
            .legend(small_legend())
            .x_axis_label("t (s)")
            .y_axis_label("rpm - trim")
            .include_x(0.0)
            .include_x(end_s)
            .show(ui, |p| {
                for (i, pts) in c.motors.iter().enumerate() {
                    p.line(
                        Line::new(format!("M{}", i + 1), PlotPoints::from(pts.clone()))
                            .color(motor_colour(i)),
                    );
                }
                if let Some(t) = now {
                    p.vline(VLine::new("now", t));
                }
            });
    }
}

/// One sequence's row: shape, channel, times, amplitude, frequencies, Remove.
fn row_ui(
    ui: &mut egui::Ui,
    i: usize,
    s: &mut Sequence,
    motors: usize,
    remove: &mut Option<usize>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("{}.", i + 1));
        // First in its row: a row's own controls come after it.
        if ui.button("Remove").clicked() {
            *remove = Some(i);
        }
        egui::ComboBox::new(("sequence-shape", i), "shape")
            .selected_text(s.shape.key())
            .show_ui(ui, |ui| {
                let chirp = match s.shape {
                    c @ Shape::Chirp { .. } => c,
                    _ => Shape::Chirp {
                        start_hz: 0.5,
                        end_hz: 5.0,
                    },
                };
                for shape in [Shape::Step, Shape::Doublet, chirp] {
                    let on = s.shape.key() == shape.key();
                    if ui.selectable_label(on, shape.key()).clicked() {
                        s.shape = shape;
                    }
                }
            });
        // Tall enough for every motor and axis without a scroll bar.
        egui::ComboBox::new(("sequence-channel", i), "on")
            .height(400.0)
            .selected_text(s.channel.label())
            .show_ui(ui, |ui| {
                let channels = (0..motors)
                    .map(Channel::Motor)
                    .chain(DriveAxis::ALL.iter().map(|a| Channel::Axis(*a)));
                for c in channels {
                    if ui.selectable_label(s.channel == c, c.label()).clicked() && s.channel != c {
                        if c.unit() != s.channel.unit() {
                            s.amplitude = typical_amplitude(c);
                        }
                        s.channel = c;
                    }
                }
            });
    });
    // Each field after its label, and labelled by it (for screen readers and the browser tests).
    ui.horizontal_wrapped(|ui| {
        let l = ui.label("start");
        ui.add(
            egui::DragValue::new(&mut s.start_s)
                .range(0.0..=MAX_SEQUENCE_END_S)
                .speed(0.01)
                .suffix(" s"),
        )
        .labelled_by(l.id);
        let l = ui.label("duration");
        ui.add(
            egui::DragValue::new(&mut s.duration_s)
                .range(DT_S..=MAX_SEQUENCE_END_S)
                .speed(0.01)
                .suffix(" s"),
        )
        .labelled_by(l.id);
    });
    ui.horizontal_wrapped(|ui| {
        let (range, speed) = match s.channel {
            Channel::Motor(_) => (3000.0, 1.0),
            Channel::Axis(DriveAxis::Thrust) => (20.0, 0.01),
            Channel::Axis(_) => (1.0, 0.0005),
        };
        let l = ui.label("amplitude");
        ui.add(
            egui::DragValue::new(&mut s.amplitude)
                .range(-range..=range)
                .speed(speed)
                .max_decimals(4)
                .suffix(format!(" {}", s.channel.unit())),
        )
        .labelled_by(l.id);
    });
    if let Shape::Chirp { start_hz, end_hz } = &mut s.shape {
        ui.horizontal_wrapped(|ui| {
            for (v, what) in [(start_hz, "Hz at the start"), (end_hz, "Hz at the end")] {
                let l = ui.label(what);
                ui.add(
                    egui::DragValue::new(v)
                        .range(0.0..=50.0)
                        .speed(0.05)
                        .max_decimals(2),
                )
                .labelled_by(l.id);
            }
        });
    }
}

/// The points to draw: each shape, and each motor's speed change from trim.
fn curves(live: &LiveSim, trim: &[f64]) -> Curves {
    let list = &live.sequences;
    let end_s = list.iter().map(Sequence::end_s).fold(0.0, f64::max) + 0.2;
    let n_steps = (end_s / DT_S).ceil() as u64;
    let every = n_steps.div_ceil(MAX_POINTS).max(1);
    let ks: Vec<u64> = (0..=n_steps).step_by(every as usize).collect();
    let t = |k: u64| k as f64 * DT_S;
    let shapes = list
        .iter()
        .map(|s| {
            ks.iter()
                .map(|&k| [t(k), s.value_at_step(k, DT_S)])
                .collect()
        })
        .collect();
    let run = RunSpec {
        sequences: list.clone(),
        ..RunSpec::hover(end_s)
    };
    let drive = match run.sequence_drive(live.vehicle(), live.environment(), trim) {
        Ok(d) => d,
        Err(e) => {
            return Curves {
                shapes,
                motors: vec![],
                failed: Some(e.to_string()),
            }
        }
    };
    let mut motors = vec![Vec::with_capacity(ks.len()); trim.len()];
    let mut inputs = crate::physics::Inputs::default();
    for &k in &ks {
        run.inputs_with_sequences_at(k, trim, drive.as_ref(), &mut inputs);
        for (i, (r, t0)) in inputs.rpm.iter().zip(trim).enumerate() {
            motors[i].push([t(k), r - t0]);
        }
    }
    Curves {
        shapes,
        motors,
        failed: None,
    }
}
