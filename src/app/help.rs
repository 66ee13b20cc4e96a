//! The menu bar (view scale, help) and the welcome: what a first-time user
//! reads before anything else, closed with one click and reopened from Help
//! or with `?`.

use egui::RichText;

/// UI scales the View menu offers (egui's zoom factor; the browser's own
/// zoom, Ctrl +/- there, multiplies it).
pub const UI_SCALES: [f32; 6] = [0.8, 1.0, 1.25, 1.5, 1.75, 2.0];

/// The keyboard shortcuts, as the welcome and the Help menu list them.
pub const SHORTCUTS: [(&str, &str); 7] = [
    ("Space", "run / pause"),
    (
        ".",
        "pause and step (1, 10 or 100 ms: the buttons beside Step)",
    ),
    ("?", "this help"),
    (
        "Shift + drag",
        "a slider moves a tenth as fast (fine adjustment)",
    ),
    (
        "W A S D Q E R F",
        "the sticks, in stabilised flight (Flight mode)",
    ),
    (
        "Ctrl + / Ctrl -",
        "UI scale (natively; in a browser these are the browser's zoom, which scales the app too)",
    ),
    (
        "drag / Shift-drag / wheel",
        "orbit / pan / zoom the 3D view; double-click resets it",
    ),
];

/// Whether the welcome is shown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Help {
    pub open: bool,
}

impl Help {
    /// `?` toggles the help (outside text fields).
    pub fn shortcut(&mut self, ctx: &egui::Context) {
        if !ctx.egui_wants_keyboard_input()
            // The typed character (Shift+/ on most layouts, another key on
            // others); its key event is left alone, so one press toggles once.
            && ctx.input(|i| {
                i.events
                    .iter()
                    .any(|e| matches!(e, egui::Event::Text(t) if t == "?"))
            })
        {
            self.open = !self.open;
        }
    }

    /// The menu bar: View (UI scale) and Help.
    /// The menu bar; `lessons_open` is set when "Lessons" is pressed,
    /// `present` when View > Present is.
    pub fn menu_bar(&mut self, ui: &mut egui::Ui, lessons_open: &mut bool, present: &mut bool) {
        // Menus stay open on a click (choose a scale, see it, choose again).
        let config = egui::containers::menu::MenuConfig::new()
            .close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
        egui::MenuBar::new().config(config).ui(ui, |ui| {
            ui.menu_button("View", |ui| {
                if ui
                    .button("Present: open a follower window")
                    .on_hover_text(
                        "a second window of this browser that follows this one (configuration, \
                         flight, camera, lesson step): put it on the projector and drive from here",
                    )
                    .clicked()
                {
                    *present = true;
                }
                ui.separator();
                ui.label("UI scale");
                let now = ui.ctx().zoom_factor();
                if ui.button("Reset to 100 %").clicked() {
                    ui.ctx().set_zoom_factor(1.0);
                }
                for s in UI_SCALES {
                    let label = format!("{:.0} %", s * 100.0);
                    if ui.selectable_label((now - s).abs() < 0.01, label).clicked() {
                        ui.ctx().set_zoom_factor(s);
                    }
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Welcome and shortcuts (?)").clicked() {
                    self.open = true;
                }
            });
            if ui
                .button("Lessons")
                .on_hover_text("guided lessons: why tilted motors turn the vehicle")
                .clicked()
            {
                *lessons_open = true;
            }
            ui.label(
                RichText::new(format!("UI scale {:.0} %", ui.ctx().zoom_factor() * 100.0)).weak(),
            );
        });
    }

    /// The welcome window over the 3D view: three steps and the shortcuts.
    /// The welcome; `lessons_open` is set when "Lessons" is pressed.
    pub fn window(&mut self, ctx: &egui::Context, lessons_open: &mut bool) {
        if !self.open {
            return;
        }
        // Small enough for a 1024x768 screen at 150 %: at most 40 % of the
        // width, the keys in a scroll area, the button always in view.
        let screen = ctx.content_rect();
        let width = (0.4 * screen.width()).clamp(220.0, 340.0);
        egui::Window::new("Welcome to Tiltlab")
            .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-12.0, 40.0))
            .collapsible(false)
            .resizable(false)
            .default_width(width)
            .show(ctx, |ui| {
                ui.set_max_width(width);
                ui.label(
                    "Tiltlab flies a quadcopter whose motors can be tilted, live, with the \
                     flight model of the V-tail paper. Try this:",
                );
                for (n, step) in [
                    "Pick a preset (Normal, Dihedral, V-tail): each one trims, hovering level and still.",
                    "Open \"Manoeuvres\" and press yaw: the paper's yaw input, flown from trim.",
                    "Read the result card: the peak rate, and the same manoeuvre on every preset.",
                ]
                .iter()
                .enumerate()
                {
                    ui.label(format!("{}. {step}", n + 1));
                }
                ui.horizontal_wrapped(|ui| {
                    if ui.button("Start exploring").clicked() {
                        self.open = false;
                    }
                    if ui
                        .button("Take a lesson")
                        .on_hover_text("guided lessons: predict, fly it, see the model's numbers")
                        .clicked()
                    {
                        self.open = false;
                        *lessons_open = true;
                    }
                });
                ui.add_space(4.0);
                ui.label(RichText::new("Keys").strong());
                egui::ScrollArea::vertical()
                    .max_height((0.45 * screen.height() - 60.0).max(80.0))
                    .show(ui, |ui| {
                        egui::Grid::new("shortcuts")
                            .striped(true)
                            .max_col_width(0.62 * width)
                            .show(ui, |ui| {
                                for (key, what) in SHORTCUTS {
                                    ui.label(RichText::new(key).monospace());
                                    ui.add(egui::Label::new(what).wrap());
                                    ui.end_row();
                                }
                            });
                        ui.add_space(4.0);
                        ui.label(
                            RichText::new(
                                "Hover over any symbol (βx, J, CT, a gain) for what it means. \
                                 Help > Welcome brings this back.",
                            )
                            .weak(),
                        );
                    });
            });
    }
}
