//! The interactive app (native window and browser), in layers: the shell
//! (this file: the window layout, the session, opening configurations), the
//! live simulation ([`live`]), the panels ([`panels`]), the 3D view
//! ([`view`]) and the platform code ([`platform`]). Everything drives the one
//! physics core through [`live::LiveSim`].

pub mod config;
pub mod crisp;
pub mod error;
pub mod frame_history;
pub mod help;
pub mod lessons;
pub mod live;
mod open;
mod panel_width;
pub mod panels;
pub mod patch;
pub mod platform;
pub mod present;
pub mod sections;
pub mod share;
pub mod style;
pub mod tables;
pub mod view;
pub mod wire;

use std::sync::Arc;

use eframe::egui_wgpu::wgpu;
use egui::RichText;

use crate::physics::presets::Preset;
use crate::physics::Scenario;
use config::LiveConfig;
use error::AppError;
use frame_history::{FrameHistory, FrameStats};
use live::LiveSim;
use panels::flight::FlightPanel;
use panels::px4::Px4Panel;
use panels::sequences::SequencesPanel;
use panels::sweep::SweepPanel;
use panels::validation::ValidationPanel;
use view::camera::OrbitCamera;
use view::render::SceneRenderer;
use view::scene::SceneOptions;

pub use view::build_mesh;

/// The storage key of the saved session.
const STORAGE_KEY: &str = "tiltlab-session";

/// How the app was started.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AppOptions {
    /// Depth format of eframe's render pass (None: no depth buffer, as in kittest).
    pub depth_format: Option<wgpu::TextureFormat>,
    /// Restore the saved session from eframe's storage.
    pub restore: bool,
}

impl Default for AppOptions {
    fn default() -> Self {
        Self {
            depth_format: Some(view::render::DEPTH_FORMAT),
            restore: true,
        }
    }
}

/// Files dropped on the window and read so far: (name, contents or error).
pub type DroppedFiles = Arc<std::sync::Mutex<Vec<(String, Result<Vec<u8>, AppError>)>>>;

/// What is saved between sessions.
#[derive(serde::Serialize, serde::Deserialize)]
struct Session {
    config: LiveConfig,
    camera: OrbitCamera,
    scene: SceneOptions,
    #[serde(default)]
    gains: crate::physics::control::Gains,
    /// egui's zoom factor (View > UI scale, Ctrl +/-).
    #[serde(default)]
    ui_scale: Option<f32>,
    /// The welcome was closed once: it does not open by itself again.
    #[serde(default)]
    welcome_seen: bool,
    /// Each lesson's step reached, the answers and the lessons finished.
    #[serde(default)]
    lessons: lessons::Progress,
    /// The input sequences listed (the scenario file's tables).
    #[serde(default)]
    sequences: crate::formats::scenario::SequenceTables,
}

/// Where the last frame put the parts of the window, in CSS pixels of the
/// canvas (egui points times the zoom factor): the layout tests' measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Layout {
    /// `[x0, y0, x1, y1]` of the whole window, the side panel, the 3D view and the plots.
    pub window: [f32; 4],
    pub side_panel: [f32; 4],
    pub view: [f32; 4],
    pub plots: [f32; 4],
    /// The UI scale (egui's zoom factor).
    pub ui_scale: f32,
    pub help_open: bool,
}

/// What a panel asks the shell to do after this frame's layout.
pub enum Action {
    /// Replace the configuration with a scenario (a file, a PX4 import), or
    /// say why `source` could not be read.
    OpenScenario {
        source: String,
        scenario: Box<Result<Scenario, AppError>>,
    },
    /// Offer a file for download (browser) or write it (native).
    Download { name: String, text: String },
    /// Copy the share link to the clipboard.
    CopyShareLink,
    /// Show why something was refused.
    Notice(AppError),
    /// Open a file chooser (a scenario .toml or a CSV, read as if dropped).
    PickFile,
}

/// The Tiltlab app.
pub struct TiltlabApp {
    pub live: LiveSim,
    pub camera: OrbitCamera,
    pub scene: SceneOptions,
    backend: String,
    has_renderer: bool,
    frame_history: FrameHistory,
    last_time_s: Option<f64>,
    /// The number of frames drawn.
    pub frames: u64,
    /// The fragment last written to the page URL.
    shared_fragment: Option<String>,
    /// The URL fragment as last read back (a different one is a link to open).
    seen_hash: Option<String>,
    /// The session as last saved, JSON (see [`Self::save_if_changed`]).
    saved_session: Option<String>,
    /// Dropped files read so far: (name, contents).
    dropped: DroppedFiles,
    /// Flight mode and the pilot's sticks.
    pub flight: FlightPanel,
    /// The tilt sweep.
    pub sweep: SweepPanel,
    /// The input sequences' editor.
    pub sequences: SequencesPanel,
    /// PX4 export and import.
    pub px4: Px4Panel,
    /// The validation replay's inputs and result.
    pub validation: ValidationPanel,
    /// The native file chooser while it is open.
    picker: Option<platform::FilePicker>,
    /// The welcome and the menu bar.
    pub help: help::Help,
    /// The side panel's sections, open or closed.
    pub sections: sections::Sections,
    /// The welcome was closed once (kept with the session).
    welcome_seen: bool,
    /// Where the last frame put the panels.
    pub layout: Layout,
    /// What the panels asked for this frame.
    actions: Vec<Action>,
    /// The side panel's width the user chose, given back after a clamp.
    side_width: panel_width::PanelWidth,
    /// The lessons, the one open and the student's progress.
    pub lessons: lessons::Lessons,
    /// The lessons' Markdown layout cache.
    markdown: egui_commonmark::CommonMarkCache,
    /// This tab follows another (present mode): it does not fly on its own.
    following: bool,
    /// To wake the app up after a change from outside (the embedding API).
    ctx: egui::Context,
}

impl TiltlabApp {
    /// Creates the app, its GPU resources, and restores the last session.
    pub fn new(cc: &eframe::CreationContext<'_>, options: AppOptions) -> Self {
        let mut backend = "none".to_owned();
        let mut has_renderer = false;
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            let renderer = SceneRenderer::new(&rs.device, rs.target_format, options.depth_format);
            rs.renderer.write().callback_resources.insert(renderer);
            backend = format!("{:?}", rs.adapter.get_info().backend).to_lowercase();
            has_renderer = true;
        }
        let mut app = Self {
            live: LiveSim::new(Preset::VTail),
            camera: OrbitCamera::default(),
            scene: SceneOptions::default(),
            backend,
            has_renderer,
            frame_history: FrameHistory::default(),
            last_time_s: None,
            frames: 0,
            shared_fragment: None,
            seen_hash: None,
            saved_session: None,
            dropped: Default::default(),
            flight: FlightPanel::default(),
            sweep: SweepPanel::default(),
            sequences: SequencesPanel::default(),
            px4: Px4Panel::default(),
            validation: ValidationPanel::default(),
            picker: None,
            layout: Layout::default(),
            help: help::Help { open: true },
            sections: sections::Sections::default(),
            welcome_seen: false,
            actions: Vec::new(),
            side_width: Default::default(),
            lessons: Default::default(),
            markdown: Default::default(),
            following: false,
            ctx: cc.egui_ctx.clone(),
        };
        app.live.tables.ctx = Some(cc.egui_ctx.clone());
        if options.restore {
            if let Some(session) = cc
                .storage
                .and_then(|s| eframe::get_value::<Session>(s, STORAGE_KEY))
            {
                app.restore(session);
            }
        }
        style::apply(&cc.egui_ctx);
        app
    }

    /// Asks for a new frame (after the embedding API changed something while
    /// the app was idle, e.g. paused).
    pub fn request_repaint(&self) {
        self.ctx.request_repaint();
    }

    /// Sets the PX4 paste box's text (the UI tests' way in; a person types or pastes).
    pub fn px4_paste_for_test(&mut self, text: &str) {
        self.px4.paste = text.to_owned();
    }

    /// Replays the loaded flight log through the current vehicle.
    pub fn run_validation(&mut self) {
        self.validation.run(&self.live);
    }

    /// The graphics backend in use (`vulkan`, `gl`, `browserwebgpu`, ...).
    pub fn backend(&self) -> &str {
        &self.backend
    }

    /// Median, p95 and max of the recent frames' update + paint time.
    pub fn frame_stats(&self) -> FrameStats {
        self.frame_history.stats(self.frames)
    }

    /// Starts the frame figures afresh (a measurement over the frames from now).
    pub fn reset_frame_stats(&mut self) {
        self.frame_history = FrameHistory::default();
    }

    /// `window.tiltlab.getState()` as JSON.
    pub fn state_json(&self) -> String {
        self.live.state_json(&self.backend)
    }

    /// Carries out what the panels asked for this frame.
    fn run_actions(&mut self, ctx: &egui::Context) {
        for action in std::mem::take(&mut self.actions) {
            match action {
                Action::OpenScenario { source, scenario } => self.open_scenario(&source, *scenario),
                Action::Download { name, text } => match platform::download(&name, &text) {
                    Ok(done) => self.live.info = Some(done),
                    Err(e) => self.live.notice = Some(e.to_string()),
                },
                Action::CopyShareLink => {
                    ctx.copy_text(self.share_link());
                    self.live.info = Some("share link copied to the clipboard".into());
                }
                Action::Notice(n) => self.live.notice = Some(n.to_string()),
                Action::PickFile => match platform::FilePicker::open(&self.dropped, ctx) {
                    Ok(p) => self.picker = p,
                    Err(e) => self.live.notice = Some(e.to_string()),
                },
            }
        }
    }

    /// The side panel: every section in order.
    fn side_panel_ui(&mut self, ui: &mut egui::Ui) {
        use panels::{compare, effectiveness, vehicle};
        // Sliders narrow with the panel (egui's are 100 points), so that a
        // slider, its value and its label fit a narrow panel's row.
        ui.spacing_mut().slider_width = (ui.available_width() - 175.0).clamp(40.0, 100.0);
        self.sections.content_right = Some(ui.max_rect().right());
        let s = &mut self.sections;
        vehicle::run_ui(ui, &mut self.live);
        ui.separator();
        vehicle::preset_ui(ui, &mut self.live);
        s.show(ui, "Flight mode", true, |ui| {
            self.flight.ui(ui, &mut self.live)
        });
        vehicle::manoeuvres_ui(ui, &mut self.live, s);
        vehicle::edit_ui(ui, &mut self.live, s);
        s.show(ui, "Frame geometry (top view)", false, |ui| {
            panels::geometry::geometry_ui(ui, &mut self.live)
        });
        s.show(ui, "Propellers (CT, CP)", false, |ui| {
            panels::propeller::propeller_ui(ui, &mut self.live)
        });
        s.show(ui, "Control effectiveness", false, |ui| {
            effectiveness::effectiveness_ui(ui, &self.live);
            ui.separator();
            effectiveness::acai_ui(ui, &self.live);
        });
        s.show(ui, "Why it turns (moment parts)", false, |ui| {
            panels::moments::moments_ui(ui, &self.live)
        });
        s.show(ui, "Mixer (moment to motor speeds)", false, |ui| {
            panels::mixer::mixer_ui(ui, &mut self.live)
        });
        s.show(ui, "Input sequences", false, |ui| {
            self.sequences.ui(ui, &mut self.live)
        });
        s.show(ui, "Compare configurations", false, |ui| {
            compare::compare_ui(ui, &mut self.live, &mut self.scene)
        });
        s.show(ui, "Tilt sweep", false, |ui| self.sweep.ui(ui));
        s.show(ui, "Validation replay (flight log)", false, |ui| {
            self.validation.ui(ui, &mut self.live, &mut self.actions)
        });
        s.show(ui, "View", false, |ui| {
            panels::view_options_ui(ui, &mut self.camera, &mut self.scene)
        });
        s.show(ui, "Share and keep", false, |ui| {
            panels::share_ui(ui, &self.live, &mut self.actions);
            ui.separator();
            self.px4.ui(ui, &self.live, &mut self.actions);
        });
        s.end_frame();
        ui.separator();
        ui.label(RichText::new(format!("backend: {}", self.backend)).weak());
    }
}

impl eframe::App for TiltlabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let now = ui.input(|i| i.time);
        self.frame_history.push_start(now);
        let wall_dt = self.last_time_s.map_or(0.0, |t| (now - t).max(0.0));
        self.last_time_s = Some(now);
        self.flight.read_sticks(ui.ctx(), &mut self.live);
        self.live.shortcuts(ui.ctx());
        self.help.shortcut(ui.ctx());
        self.welcome_seen |= !self.help.open;
        if !self.following {
            self.live.advance(wall_dt);
        }
        if let Some(cpu) = frame.info().cpu_usage {
            self.frame_history.push(cpu as f64 * 1e3);
        }
        self.frames += 1;
        self.take_dropped_files(ui.ctx());
        self.poll_tables();
        let fragment_changed = self.update_fragment();
        let window = ui.max_rect();
        let mut present = false;
        egui::Panel::top("menu")
            .frame(style::panel_frame(ui.style()))
            .show(ui, |ui| {
                self.help
                    .menu_bar(ui, &mut self.lessons.list_open, &mut present)
            });
        if present {
            if let Err(e) = platform::open_follower() {
                self.live.notice = Some(e.to_string());
            }
        }
        // Resizable by its edge, never wider than 45 % of the window (the 3D
        // view keeps the rest), and not growing as sections open: the scroll
        // area takes the panel's width and wraps or clips what is wider.
        // A width clamped by a narrow window or a large UI scale comes back
        // to the user's own when the window allows it again.
        let width = ui.available_width();
        let (min, max) = (200.0_f32.min(0.45 * width), 0.45 * width);
        let mut side = egui::Panel::left("controls")
            .frame(style::panel_frame(ui.style()))
            .resizable(true)
            .default_size(310.0_f32.min(max))
            .size_range(min..=max);
        if let Some(w) = self.side_width.restore(max, min) {
            side = side.exact_size(w);
        }
        let side = side
            .show(ui, |ui| {
                // Both ways: what is wider than the panel scrolls sideways
                // instead of widening it (drag the edge to widen it).
                egui::ScrollArea::both()
                    .auto_shrink([false, false])
                    .show(ui, |ui| self.side_panel_ui(ui));
            })
            .response
            .rect;
        self.side_width.shown(max, side.width());
        let height = ui.available_height();
        let plots = egui::Panel::bottom("plots")
            .frame(style::panel_frame(ui.style()))
            .resizable(true)
            .default_size(360.0_f32.min(0.45 * height))
            .size_range(200.0_f32.min(0.3 * height)..=0.7 * height)
            .show(ui, |ui| {
                // Clipped to the panel, which then never grows with its content.
                let height = ui.available_height();
                egui::ScrollArea::vertical()
                    .id_salt("plots-scroll")
                    .auto_shrink([false, false])
                    .show(ui, |ui| panels::plots::plots_ui(ui, &self.live, height));
            })
            .response
            .rect;
        let view = egui::CentralPanel::no_frame().show(ui, |ui| {
            view::scene_ui(
                ui,
                &self.live,
                &mut self.camera,
                &self.scene,
                self.has_renderer,
            );
            if self.following {
                present::banner(ui.painter(), ui.max_rect());
            }
        });
        let z = ui.ctx().zoom_factor();
        let css = |r: egui::Rect| [r.min.x * z, r.min.y * z, r.max.x * z, r.max.y * z];
        self.layout = Layout {
            window: css(window),
            side_panel: css(side),
            view: css(view.response.rect),
            plots: css(plots),
            ui_scale: z,
            help_open: self.help.open,
        };
        panels::vehicle::result_card(ui.ctx(), &mut self.live);
        panels::vehicle::runaway_card(ui.ctx(), &mut self.live);
        self.help.window(ui.ctx(), &mut self.lessons.list_open);
        let mut c = panels::lesson::LessonCtx {
            live: &mut self.live,
            sections: &mut self.sections,
            camera: &mut self.camera,
            markdown: &mut self.markdown,
            at: egui::pos2(side.max.x + 12.0, 48.0),
        };
        panels::lesson::list_window(ui.ctx(), &mut self.lessons, &mut c);
        panels::lesson::step_window(ui.ctx(), &mut self.lessons, &mut c);
        self.validation.result_window(ui.ctx());
        if let Some(p) = &mut self.picker {
            if !p.ui(ui.ctx(), &self.dropped) {
                self.picker = None;
            }
        }
        self.run_actions(ui.ctx());
        // The panels' hairlines (grid lines, separators) as the pixels they
        // show: the same picture, a third fewer pixels for a software rasteriser.
        crisp::hairlines_to_rects(ui.ctx(), egui::LayerId::background());
        if fragment_changed || self.live.paused {
            self.save_if_changed(frame);
        }
        if !self.live.paused {
            ui.ctx().request_repaint();
        }
    }

    /// The panels' own colour: the panels draw no fill of their own (see
    /// [`style::panel_frame`]), so the frame's clear is their background.
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        style::clear_color(visuals)
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.save_session(storage);
    }

    fn auto_save_interval(&self) -> std::time::Duration {
        // Short, so an edited configuration survives a crash of the page.
        std::time::Duration::from_secs(2)
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
