//! The tilt sweep: authority and hover power against the characteristic tilt.

use egui::RichText;

use crate::app::panels::RED;
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::physics::control::DEFAULT_MAX_RPM;
use crate::physics::presets::Preset;
use crate::studies::sweep::{self, SweepPoint};

/// A computed tilt sweep, kept until the next one.
pub struct SweepResult {
    pub preset: Preset,
    pub points: Vec<SweepPoint>,
    pub failed: usize,
}

/// The tilt-sweep panel.
#[derive(Default)]
pub struct SweepPanel {
    /// The last sweep shown.
    pub result: Option<SweepResult>,
}

impl SweepPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.label(
            RichText::new(
                "Authority (largest moment both ways at trim, motors within 0..10000 rpm) \
                 and hover power against the characteristic tilt, one trim per angle.",
            )
            .small(),
        );
        ui.horizontal_wrapped(|ui| {
            for p in [Preset::VTail, Preset::Dihedral] {
                if ui.button(format!("sweep {} 0..45°", p.label())).clicked() {
                    let tilts: Vec<f64> = (0..=45).map(f64::from).collect();
                    let all = sweep::tilt_sweep(p, &tilts, DEFAULT_MAX_RPM, 0);
                    let failed = all.iter().filter(|r| r.is_err()).count();
                    self.result = Some(SweepResult {
                        preset: p,
                        points: all.into_iter().filter_map(Result::ok).collect(),
                        failed,
                    });
                }
            }
        });
        let Some(sw) = &self.result else { return };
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
}
