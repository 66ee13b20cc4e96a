//! The live plots: one [`TimePlot`] per quantity over the history window.

use egui::Color32;
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::app::live::{LiveSim, Sample};

/// The live plots under the 3D view: angles and rates (compared
/// configurations dashed), per-motor thrust, J and axial airspeed.
pub fn plots_ui(ui: &mut egui::Ui, live: &LiveSim) {
    let h = live.history();
    let n = live.vehicle().motors.len();
    let link = egui::Id::unique("tiltlab-plots");
    let height = ((ui.available_height() - 20.0) / 2.0).max(80.0);
    let ghosts: Vec<(&str, &std::collections::VecDeque<Sample>)> = live
        .ghosts
        .iter()
        .map(|g| (g.label.as_str(), &g.history))
        .collect();
    let plot = |ui: &mut egui::Ui, p: TimePlot<'_>| p.show(ui, h, &[], link, height);
    let plot_ghosts = |ui: &mut egui::Ui, p: TimePlot<'_>| p.show(ui, h, &ghosts, link, height);
    let motors = |unit: &str| (1..=n).map(|i| format!("M{i} {unit}")).collect::<Vec<_>>();
    let axes = |names: [&str; 3]| names.map(String::from).to_vec();
    ui.columns(2, |cols| {
        plot_ghosts(
            &mut cols[0],
            TimePlot::new(
                "angles",
                axes(["roll φ °", "pitch θ °", "yaw ψ °"]),
                3.0,
                &|s, k| s.euler_rad[k],
            )
            .angles(),
        );
        plot_ghosts(
            &mut cols[1],
            TimePlot::new(
                "rates",
                axes(["p °/s", "q °/s", "r °/s"]),
                6.0,
                &|s, k| s.rate_rad_s[k].to_degrees(),
            ),
        );
    });
    ui.columns(3, |cols| {
        plot(
            &mut cols[0],
            TimePlot::new("thrust", motors("thrust N"), 0.0, &|s, i| s.thrust_n[i]),
        );
        plot(
            &mut cols[1],
            TimePlot::new("j", motors("J"), 0.02, &|s, i| s.j[i]),
        );
        plot(
            &mut cols[2],
            TimePlot::new("vaxial", motors("V axial m/s"), 0.1, &|s, i| {
                s.v_axial_m_s[i]
            }),
        );
    });
}

/// Line colours by quantity (a ghost's line takes its quantity's colour, dashed).
pub const PLOT_COLOURS: [Color32; 4] = [
    Color32::from_rgb(230, 90, 80),
    Color32::from_rgb(90, 170, 250),
    Color32::from_rgb(110, 200, 110),
    Color32::from_rgb(240, 180, 60),
];

/// One live plot: a line per name, value `k` of each history sample against time.
struct TimePlot<'a> {
    id: &'static str,
    names: Vec<String>,
    /// The y range always includes +-this (0: just zero), so rounding noise is not magnified.
    y_half_range: f64,
    value: &'a dyn Fn(&Sample, usize) -> f64,
    /// Angles in rad, drawn continuous (unwrapped across +-180°) and in degrees.
    angles: bool,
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

impl<'a> TimePlot<'a> {
    fn new(
        id: &'static str,
        names: Vec<String>,
        y_half_range: f64,
        value: &'a dyn Fn(&Sample, usize) -> f64,
    ) -> Self {
        Self {
            id,
            names,
            y_half_range,
            value,
            angles: false,
        }
    }

    /// The values are angles in rad: drawn continuous and in degrees.
    fn angles(mut self) -> Self {
        self.angles = true;
        self
    }

    /// One line's points: every `stride`-th sample's value `k` against time.
    fn series(
        &self,
        samples: &std::collections::VecDeque<Sample>,
        stride: usize,
        k: usize,
    ) -> Vec<[f64; 2]> {
        let mut points: Vec<[f64; 2]> = samples
            .iter()
            .step_by(stride)
            .map(|s| [s.t_s, (self.value)(s, k)])
            .collect();
        if self.angles {
            unwrap_deg(&mut points);
        }
        points
    }

    /// Draws the main history solid and each ghost's dashed, in the same colour per quantity.
    fn show(
        self,
        ui: &mut egui::Ui,
        history: &std::collections::VecDeque<Sample>,
        ghosts: &[(&str, &std::collections::VecDeque<Sample>)],
        link: egui::Id,
        height: f32,
    ) {
        // At most about 400 points a line: one per pixel or more for a plot a third of the
        // window wide, and half the tessellation of 800 (the frame budget on software GL).
        let stride = history.len().div_ceil(400).max(1);
        Plot::new(self.id)
            .height(height)
            .include_y(-self.y_half_range)
            .include_y(self.y_half_range)
            .legend(Legend::default())
            .link_axis(link, [true, false])
            .x_axis_label(if self.angles {
                "t (s); degrees here, rad in files and the API"
            } else {
                "t (s)"
            })
            .show(ui, |p| {
                for (k, name) in self.names.iter().enumerate() {
                    let points = self.series(history, stride, k);
                    let colour = PLOT_COLOURS[k % PLOT_COLOURS.len()];
                    p.line(Line::new(name.clone(), PlotPoints::from(points)).color(colour));
                    for (g, gh) in ghosts {
                        let points = self.series(gh, stride, k);
                        // Named by the ghost alone: one legend entry (and toggle) per ghost.
                        p.line(
                            Line::new(format!("{g} (dashed)"), PlotPoints::from(points))
                                .color(colour.gamma_multiply(0.7))
                                .style(egui_plot::LineStyle::dashed_loose()),
                        );
                    }
                }
            });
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
}
