//! The live plots: one [`TimePlot`] per quantity over the history window,
//! each with its legend above the data (click an entry to hide its line), its
//! own y range fitted to the lines shown, and a lock for that range.

use std::collections::{BTreeMap, BTreeSet, VecDeque};

use egui::{Color32, RichText};
use egui_plot::{Line, LineStyle, Plot, PlotPoints};

use crate::app::live::{LiveSim, Sample};

/// Line colours by quantity for this configuration (roll, pitch, yaw; M1..M4, then again).
pub const PLOT_COLOURS: [Color32; 4] = [
    Color32::from_rgb(230, 90, 80),
    Color32::from_rgb(90, 170, 250),
    Color32::from_rgb(110, 200, 110),
    Color32::from_rgb(240, 180, 60),
];

/// One colour per compared configuration (ghost `i`), in the plots and the 3D view.
pub const GHOST_COLOURS: [Color32; 4] = [
    Color32::from_rgb(200, 120, 255),
    Color32::from_rgb(255, 130, 200),
    Color32::from_rgb(80, 220, 220),
    Color32::from_rgb(200, 200, 90),
];

/// Ghost `i`'s colour.
pub fn ghost_colour(i: usize) -> Color32 {
    GHOST_COLOURS[i % GHOST_COLOURS.len()]
}

/// A compared configuration's line style for quantity `k` (roll, pitch, yaw):
/// its colour says which configuration, the style which quantity.
fn ghost_style(k: usize) -> LineStyle {
    match k {
        0 => LineStyle::dashed_loose(),
        1 => LineStyle::dotted_dense(),
        _ => LineStyle::dashed_dense(),
    }
}

/// What the reader chose per plot: hidden lines and locked y ranges (kept in
/// egui's memory for the session).
#[derive(Clone, Debug, Default)]
struct PlotChoices {
    /// Hidden entries, as "plot id/entry name".
    hidden: BTreeSet<String>,
    /// Locked y ranges by plot id.
    locked: BTreeMap<&'static str, [f64; 2]>,
}

/// A compared configuration's history and whether it still flies.
pub struct GhostLines<'a> {
    pub label: &'a str,
    pub history: &'a VecDeque<Sample>,
    pub stopped: bool,
}

/// The live plots under the 3D view: angles and rates (compared
/// configurations in their own colours), per-motor thrust, J and axial airspeed.
/// `height`: the panel's height, the plots' share of it.
pub fn plots_ui(ui: &mut egui::Ui, live: &LiveSim, height: f32) {
    let h = live.history();
    let n = live.vehicle().motors.len();
    let link = egui::Id::unique("tiltlab-plots");
    let choices_id = egui::Id::unique("tiltlab-plot-choices");
    let mut choices: PlotChoices = ui.data(|d| d.get_temp(choices_id)).unwrap_or_default();
    // Two rows, each plot under its legend: a plot takes what its row
    // leaves after its legend (one line or, when narrow, two), so that the
    // content fits the panel.
    let line_h = ui.text_style_height(&egui::TextStyle::Body) + 2.0 * ui.spacing().item_spacing.y;
    let note_h = if live.ghosts.is_empty() { 0.0 } else { line_h };
    let height = ((height - note_h) / 2.0 - 8.0).max(90.0);
    let ghosts: Vec<GhostLines<'_>> = live
        .ghosts
        .iter()
        .map(|g| GhostLines {
            label: g.label.as_str(),
            history: &g.history,
            stopped: g.stopped.is_some(),
        })
        .collect();
    let motors = || (1..=n).map(|i| format!("M{i}")).collect::<Vec<_>>();
    let axes = |names: [&str; 3]| names.map(String::from).to_vec();
    if !ghosts.is_empty() {
        ui.label(
            RichText::new(
                "Solid: this configuration. Compared ones in their own colour: \
                 dashed roll φ / p, dotted pitch θ / q, short-dashed yaw ψ / r.",
            )
            .weak(),
        );
    }
    ui.columns(2, |cols| {
        TimePlot::new(
            "angles",
            "angles °",
            axes(["roll φ", "pitch θ", "yaw ψ"]),
            3.0,
            &|s, k| s.euler_rad[k],
        )
        .angles()
        .hint("Euler angles (Z-Y-X), drawn continuous across ±180°; degrees here, rad in files and the API")
        .no_time_label()
        .show(&mut cols[0], h, &ghosts, link, height + 10.0, &mut choices);
        TimePlot::new(
            "rates",
            "body rates °/s",
            axes(["p", "q", "r"]),
            6.0,
            &|s, k| s.rate_rad_s[k].to_degrees(),
        )
        .hint("body rates p, q, r about body x, y, z; deg/s here, rad/s in files and the API")
        .no_time_label()
        .show(&mut cols[1], h, &ghosts, link, height + 10.0, &mut choices);
    });
    ui.columns(3, |cols| {
        // Samples from before a motor was added have no value for it: NaN, a gap.
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        TimePlot::new("thrust", "thrust N", motors(), 0.0, &|s, i| {
            at(&s.thrust_n, i)
        })
        .starting_at_zero()
        .show(&mut cols[0], h, &[], link, height, &mut choices);
        TimePlot::new("j", "J", motors(), 0.02, &|s, i| at(&s.j, i))
            .hint("J = V / (n D): advance ratio, the axial airspeed over tip speed per turn")
            .show(&mut cols[1], h, &[], link, height, &mut choices);
        TimePlot::new("vaxial", "V axial m/s", motors(), 0.1, &|s, i| {
            at(&s.v_axial_m_s, i)
        })
        .hint("V axial: the airspeed of the motor's hub along its thrust axis, m/s")
        .show(&mut cols[2], h, &[], link, height, &mut choices);
    });
    ui.data_mut(|d| d.insert_temp(choices_id, choices));
}

/// One line to draw: name, points, colour, style, and whether it counts for the y range.
type DrawnLine = (String, Vec<[f64; 2]>, Color32, LineStyle, bool);

/// One live plot: a line per name, value `k` of each history sample against time.
struct TimePlot<'a> {
    id: &'static str,
    /// The quantity and its unit, at the head of the legend.
    title: &'static str,
    names: Vec<String>,
    /// The y range always includes +-this (0: just zero), so rounding noise is not magnified.
    y_half_range: f64,
    value: &'a dyn Fn(&Sample, usize) -> f64,
    /// Angles in rad, drawn continuous (unwrapped across +-180°) and in degrees.
    angles: bool,
    /// The y range starts at zero (magnitudes such as thrust).
    from_zero: bool,
    /// What the quantity is, on the plot's legend.
    hint: Option<&'static str>,
    /// Label the time axis (the lower row; the rows share it).
    time_label: bool,
}

/// Unwraps an angle series (rad) into a continuous one, in degrees.
fn unwrap_deg(points: &mut [[f64; 2]]) {
    let tau = std::f64::consts::TAU;
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for p in points {
        let raw = p[1];
        if let Some(q) = prev {
            let d = raw - q;
            offset -= tau * (d / tau).round();
        }
        prev = Some(raw);
        p[1] = (raw + offset).to_degrees();
    }
}

/// The y range that shows `lines` (with 8 % margin), always including
/// `[-half, half]` (or `[0, half]` when `from_zero`).
pub fn fit_y<'p>(
    lines: impl IntoIterator<Item = &'p [[f64; 2]]>,
    half: f64,
    from_zero: bool,
) -> [f64; 2] {
    let (mut lo, mut hi) = (if from_zero { 0.0 } else { -half }, half);
    for p in lines.into_iter().flatten() {
        if p[1].is_finite() {
            lo = lo.min(p[1]);
            hi = hi.max(p[1]);
        }
    }
    if hi - lo < 1e-9 {
        hi = lo + 1.0;
    }
    let m = 0.08 * (hi - lo);
    [if from_zero && lo >= 0.0 { 0.0 } else { lo - m }, hi + m]
}

/// A round step (1, 2 or 5 times a power of ten) giving about three y ticks over `range`,
/// far enough apart that egui_plot labels them, so that every plot has labelled ticks.
pub fn nice_step(range: f64) -> f64 {
    if !(range.is_finite() && range > 0.0) {
        return 1.0;
    }
    let raw = range / 3.0;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let k = if norm < 1.5 {
        1.0
    } else if norm < 3.5 {
        2.0
    } else if norm < 7.5 {
        5.0
    } else {
        10.0
    };
    k * mag
}

thread_local! {
    /// [`TimePlot::series`]'s buffer (the UI runs on one thread).
    static SERIES_SCRATCH: std::cell::RefCell<Vec<[f64; 2]>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

impl<'a> TimePlot<'a> {
    fn new(
        id: &'static str,
        title: &'static str,
        names: Vec<String>,
        y_half_range: f64,
        value: &'a dyn Fn(&Sample, usize) -> f64,
    ) -> Self {
        Self {
            id,
            title,
            names,
            y_half_range,
            value,
            angles: false,
            from_zero: false,
            hint: None,
            time_label: true,
        }
    }

    /// The values are angles in rad: drawn continuous and in degrees.
    fn angles(mut self) -> Self {
        self.angles = true;
        self
    }

    /// No time-axis label (the plot below has it).
    fn no_time_label(mut self) -> Self {
        self.time_label = false;
        self
    }

    /// The y axis starts at zero.
    fn starting_at_zero(mut self) -> Self {
        self.from_zero = true;
        self
    }

    /// What the plotted symbol means (a tooltip on each legend entry).
    fn hint(mut self, hint: &'static str) -> Self {
        self.hint = Some(hint);
        self
    }

    /// One line's points: value `k` of every sample against time (angles
    /// unwrapped first), decimated to `buckets` lows and highs. The whole
    /// history (thousands of samples, for each of a dozen lines a frame) is
    /// gathered in one buffer kept from line to line and frame to frame;
    /// only the decimated points, a few hundred, are a new allocation.
    fn series(&self, samples: &VecDeque<Sample>, buckets: usize, k: usize) -> Vec<[f64; 2]> {
        SERIES_SCRATCH.with_borrow_mut(|points| {
            points.clear();
            points.extend(samples.iter().map(|s| [s.t_s, (self.value)(s, k)]));
            if self.angles {
                unwrap_deg(points);
            }
            crate::plot_lines::min_max(points, buckets)
        })
    }

    /// The legend row (a toggle per line and per compared configuration, the
    /// y lock), then the plot: this configuration solid, each compared one
    /// in its colour; the y range fitted to the lines shown, leaving out a
    /// compared configuration that stopped (its values may be far off).
    fn show(
        self,
        ui: &mut egui::Ui,
        history: &VecDeque<Sample>,
        ghosts: &[GhostLines<'_>],
        link: egui::Id,
        height: f32,
        choices: &mut PlotChoices,
    ) {
        let key = |name: &str| format!("{}/{name}", self.id);
        let mut toggle =
            |ui: &mut egui::Ui, name: &str, mark: &str, colour: Color32, hint: &str| {
                let k = key(name);
                let shown = !choices.hidden.contains(&k);
                let text = RichText::new(format!("{mark} {name}")).color(if shown {
                    colour
                } else {
                    Color32::from_gray(110)
                });
                if ui
                    .add(egui::Label::new(text).sense(egui::Sense::click()))
                    .on_hover_text(hint)
                    .clicked()
                {
                    if shown {
                        choices.hidden.insert(k);
                    } else {
                        choices.hidden.remove(&k);
                    }
                }
            };
        let row_h = height;
        let line_hint = match self.hint {
            Some(h) => format!("{h}. Click to hide or show this line."),
            None => "Click to hide or show this line.".to_owned(),
        };
        let legend = ui.horizontal_wrapped(|ui| {
            ui.spacing_mut().item_spacing.x = 6.0;
            let title = ui.label(RichText::new(self.title).strong());
            if let Some(h) = self.hint {
                title.on_hover_text(h);
            }
            for (k, name) in self.names.iter().enumerate() {
                toggle(
                    ui,
                    name,
                    "―",
                    PLOT_COLOURS[k % PLOT_COLOURS.len()],
                    &line_hint,
                );
            }
            for (i, g) in ghosts.iter().enumerate() {
                let hint = if g.stopped {
                    "compared configuration (stopped: left out of the y range); click to hide"
                } else {
                    "compared configuration; click to hide or show its lines"
                };
                toggle(ui, g.label, "- -", ghost_colour(i), hint);
            }
            let locked = choices.locked.contains_key(self.id);
            if ui
                .add(egui::Button::selectable(
                    locked,
                    RichText::new("lock y").small(),
                ))
                .on_hover_text("keep this plot's y range as it is now (off: fit the lines shown)")
                .clicked()
            {
                if locked {
                    choices.locked.remove(self.id);
                } else {
                    // The range shown now: filled in below from this frame's fit.
                    choices.locked.insert(self.id, [f64::NAN; 2]);
                }
            }
        });
        let height =
            (row_h - legend.response.rect.height() - ui.spacing().item_spacing.y).max(50.0);
        // About one point every two pixel columns, keeping every peak.
        let buckets = crate::plot_lines::buckets_for(ui.available_width() - 28.0);
        let mut lines: Vec<DrawnLine> = Vec::new();
        for (k, name) in self.names.iter().enumerate() {
            if !choices.hidden.contains(&key(name)) {
                let colour = PLOT_COLOURS[k % PLOT_COLOURS.len()];
                lines.push((
                    name.clone(),
                    self.series(history, buckets, k),
                    colour,
                    LineStyle::Solid,
                    true,
                ));
            }
            for (i, g) in ghosts.iter().enumerate() {
                if !choices.hidden.contains(&key(g.label)) {
                    lines.push((
                        format!("{} {name}", g.label),
                        self.series(g.history, buckets, k),
                        ghost_colour(i),
                        ghost_style(k),
                        !g.stopped,
                    ));
                }
            }
        }
        let fitted = fit_y(
            lines.iter().filter(|l| l.4).map(|l| l.1.as_slice()),
            self.y_half_range,
            self.from_zero,
        );
        let y = match choices.locked.get_mut(self.id) {
            Some(r) if r[0].is_nan() => {
                *r = fitted;
                fitted
            }
            Some(r) => *r,
            None => fitted,
        };
        // A quarter of a pixel's worth of value: flat stretches (a hover's
        // last-bit noise) drawn as one segment each.
        let tolerance = 0.25 * (y[1] - y[0]) / f64::from(height);
        for line in &mut lines {
            line.1 = crate::plot_lines::without_flat_runs(std::mem::take(&mut line.1), tolerance);
        }
        // No fill of the plot's own (the window's clear shows, see
        // `style::BACKGROUND`): only egui_plot's edge, drawn after the plot.
        let response = Plot::new(self.id)
            .show_background(false)
            .height(height)
            .auto_bounds([true, false])
            .allow_zoom([true, false])
            .allow_drag([true, false])
            .link_axis(link, [true, false])
            .y_axis_min_width(28.0)
            .y_grid_spacer(egui_plot::uniform_grid_spacer(|g| {
                let step = nice_step(g.bounds.1 - g.bounds.0);
                [step / 5.0, step, step * 5.0]
            }))
            .x_axis_label(if self.time_label { "t (s)" } else { "" })
            .show(ui, |p| {
                p.set_plot_bounds_y(y[0]..=y[1]);
                for (name, points, colour, style, _) in lines {
                    p.line(
                        Line::new(name, PlotPoints::from(points))
                            .color(colour)
                            .style(style),
                    );
                }
            });
        let edge = ui.visuals().widgets.noninteractive.bg_stroke;
        let frame = *response.transform.frame();
        let inside = egui::StrokeKind::Inside;
        ui.painter()
            .add(egui::epaint::RectShape::stroke(frame, 2, edge, inside));
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_angle_that_wraps_is_drawn_continuous_in_degrees() {
        let pi = std::f64::consts::PI;
        let mut p = [
            [0.0, pi - 0.1],
            [1.0, -pi + 0.1],
            [2.0, -pi + 0.3],
            [3.0, pi - 0.2],
        ];
        super::unwrap_deg(&mut p);
        let want = [180.0 - 5.73, 180.0 + 5.73, 180.0 + 17.19, 180.0 - 11.46];
        for (got, want) in p.iter().zip(want) {
            assert!((got[1] - want).abs() < 0.01, "{got:?} vs {want}");
        }
    }

    #[test]
    fn the_tick_step_is_round_and_gives_two_to_seven_ticks() {
        for range in [0.013, 0.2, 1.0, 6.6, 7.3, 45.0, 360.0, 1234.5] {
            let step = super::nice_step(range);
            let ticks = range / step;
            assert!(
                (2.0..=7.0).contains(&ticks),
                "{range}: step {step}, {ticks} ticks"
            );
            let mantissa = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                "{step} is not round"
            );
        }
        assert_eq!(super::nice_step(f64::NAN), 1.0);
        assert_eq!(super::nice_step(0.0), 1.0);
    }

    #[test]
    fn the_fitted_range_holds_every_line_and_the_minimum_span() {
        let a = [[0.0, 2.0], [1.0, 5.0]];
        let b = [[0.0, -1.0], [1.0, f64::NAN]];
        let [lo, hi] = super::fit_y([&a[..], &b[..]], 0.5, false);
        assert!(lo < -1.0 && hi > 5.0, "{lo} {hi}");
        assert!(hi - lo < 6.0 * 1.2, "margin too wide: {lo} {hi}");
        // Nothing but flat noise: at least the minimum span, never zero height.
        let flat = [[0.0, 1e-12], [1.0, -1e-12]];
        let [lo, hi] = super::fit_y([&flat[..]], 3.0, false);
        assert!(lo <= -3.0 && hi >= 3.0);
        // Thrust: from zero.
        let t = [[0.0, 2.9], [1.0, 3.0]];
        let [lo, hi] = super::fit_y([&t[..]], 0.0, true);
        assert_eq!(lo, 0.0);
        assert!(hi > 3.0);
    }
}
