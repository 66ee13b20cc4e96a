//! PX4 geometry out (control-allocation parameters) and in (a pasted file).

use egui::RichText;

use crate::app::error::AppError;
use crate::app::live::LiveSim;
use crate::app::Action;
use crate::formats::px4;

/// The PX4 panel: its paste box.
#[derive(Default)]
pub struct Px4Panel {
    /// PX4 parameters pasted for import.
    pub paste: String,
}

impl Px4Panel {
    pub fn ui(&mut self, ui: &mut egui::Ui, live: &LiveSim, actions: &mut Vec<Action>) {
        ui.label(
            RichText::new(
                "PX4 numbers rotors from 0: CA_ROTOR0 is Tiltlab's M1, CA_ROTOR1 is M2, and so on.",
            )
            .small(),
        );
        if ui
            .button("Download PX4 parameters")
            .on_hover_text(
                "CA_ROTOR_COUNT, CA_ROTORn_PX/PY/PZ, AX/AY/AZ, KM (QGroundControl .params)",
            )
            .clicked()
        {
            let rpm = live.config.rpm_commands();
            actions.push(match px4::rotors(live.vehicle(), &rpm) {
                Ok(rotors) => Action::Download {
                    name: "tiltlab-px4.params".into(),
                    text: px4::export_params(
                        &rotors,
                        "from the Tiltlab app (KM at the current commands)",
                    ),
                },
                Err(e) => Action::Notice(AppError::from(e).context("PX4 parameters")),
            });
        }
        if ui
            .button("Download ArduPilot frame script")
            .on_hover_text(
                "a Lua script for ArduPilot's scripted frame (FRAME_CLASS 15, or 16 when the \
                 vehicle can push sideways on its own): each motor's roll, pitch, yaw and \
                 throttle factors from the effectiveness matrix",
            )
            .clicked()
        {
            let rpm = live.config.rpm_commands();
            actions.push(
                match crate::formats::ardupilot::frame(live.vehicle(), &rpm) {
                    Ok(f) => Action::Download {
                        name: "tiltlab-ardupilot-frame.lua".into(),
                        text: f.to_lua(
                            &format!("Tiltlab {}", live.config.preset_key()),
                            "from the Tiltlab app (drag torque at the current commands)",
                        ),
                    },
                    Err(e) => Action::Notice(AppError::from(e).context("ArduPilot frame")),
                },
            );
        }
        ui.add(
            egui::TextEdit::multiline(&mut self.paste)
                .hint_text("paste PX4 parameters (CA_ROTOR*) here")
                .desired_rows(3)
                .desired_width(f32::INFINITY),
        );
        if ui.button("Import pasted PX4 parameters").clicked() {
            actions.push(Action::OpenScenario {
                source: "PX4 parameters".into(),
                scenario: Box::new(px4::scenario_from_params(&self.paste).map_err(AppError::from)),
            });
        }
    }
}
