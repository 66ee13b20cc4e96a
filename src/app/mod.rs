//! The interactive app (native window and browser): panels, the wgpu 3D view
//! and live plots, all driving the one physics core through [`live::LiveSim`].

pub mod camera;
pub mod config;
pub mod live;
mod panels;
pub mod render;
pub mod scene;

use std::sync::Arc;

use eframe::egui_wgpu::wgpu;
use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::physics::presets::Preset;
use crate::studies::experiments::Experiment;
use camera::{render_from_nav, OrbitCamera};
use config::LiveConfig;
use live::LiveSim;
use render::{SceneCallback, SceneRenderer};
use scene::SceneOptions;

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
            depth_format: Some(render::DEPTH_FORMAT),
            restore: true,
        }
    }
}

/// Files dropped on the window and read so far: (name, contents or error).
type DroppedFiles = Arc<std::sync::Mutex<Vec<(String, Result<Vec<u8>, String>)>>>;

/// What is saved between sessions.
#[derive(serde::Serialize, serde::Deserialize)]
struct Session {
    config: LiveConfig,
    camera: OrbitCamera,
    scene: SceneOptions,
    #[serde(default)]
    gains: crate::physics::control::Gains,
}

/// Frame-time figures (update plus paint), ms.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct FrameStats {
    pub frames: usize,
    pub median_ms: f64,
    pub p95_ms: f64,
    pub max_ms: f64,
}

/// The Tiltlab app.
pub struct TiltlabApp {
    pub live: LiveSim,
    pub camera: OrbitCamera,
    pub scene: SceneOptions,
    backend: String,
    has_renderer: bool,
    frame_ms: std::collections::VecDeque<f64>,
    last_time_s: Option<f64>,
    /// The number of frames drawn.
    pub frames: u64,
    /// The fragment last written to the page URL.
    #[allow(dead_code)]
    shared_fragment: Option<String>,
    /// The URL fragment as last read back (a different one is a link to open).
    #[allow(dead_code)]
    seen_hash: Option<String>,
    /// Dropped files read so far: (name, contents).
    dropped: DroppedFiles,
    /// The last tilt sweep shown.
    sweep: Option<panels::SweepResult>,
    /// PX4 parameters pasted for import.
    px4_paste: String,
    /// The on-screen sticks and whether a person is flying.
    sticks: panels::StickInput,
    /// The validation replay's inputs and result.
    pub validation: panels::Validation,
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
            frame_ms: Default::default(),
            last_time_s: None,
            frames: 0,
            shared_fragment: None,
            seen_hash: None,
            dropped: Default::default(),
            sweep: None,
            px4_paste: String::new(),
            sticks: Default::default(),
            validation: Default::default(),
            ctx: cc.egui_ctx.clone(),
        };
        if options.restore {
            if let Some(session) = cc
                .storage
                .and_then(|s| eframe::get_value::<Session>(s, STORAGE_KEY))
            {
                app.restore(session);
            }
        }
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        cc.egui_ctx.set_fonts(fonts());
        let mut style = (*cc.egui_ctx.global_style()).clone();
        style.animation_time = 0.0;
        cc.egui_ctx.set_global_style(style);
        app
    }

    /// Applies a share link's fragment; a malformed one is refused with a
    /// notice and the current configuration stays.
    pub fn open_fragment(&mut self, fragment: &str) {
        match LiveConfig::from_fragment(fragment) {
            Ok(Some(config)) if config == self.live.config => {}
            Ok(Some(config)) => match self.live.set_config(config) {
                Ok(()) => self.live.reset(),
                Err(e) => self.live.notice = Some(format!("share link refused: {e}")),
            },
            Ok(None) => {}
            Err(e) => self.live.notice = Some(format!("{e}; kept the current configuration")),
        }
    }

    /// Opens a dropped or chosen scenario file.
    pub fn open_scenario_text(&mut self, name: &str, text: &str) {
        let result = crate::formats::scenario::ScenarioFile::from_toml(text)
            .and_then(|f| f.to_scenario(None))
            .map_err(|e| e.to_string())
            .and_then(|sc| LiveConfig::from_scenario(&sc));
        match result.and_then(LiveSim::from_config) {
            Ok(live) => self.live = live,
            Err(e) => {
                self.live.notice = Some(format!("{name}: {e}; kept the current configuration"))
            }
        }
    }

    fn restore(&mut self, s: Session) {
        match LiveSim::from_config(s.config) {
            Ok(live) => {
                self.live = live;
                self.camera = s.camera;
                self.scene = s.scene;
                if let Err(e) = self.live.set_gains(s.gains) {
                    self.live.notice = Some(format!(
                        "saved controller gains refused ({e}); defaults used"
                    ));
                }
            }
            Err(e) => {
                self.live.notice = Some(format!(
                    "the saved session was refused ({e}); started fresh"
                ))
            }
        }
    }

    /// Asks for a new frame (after the embedding API changed something while
    /// the app was idle, e.g. paused).
    pub fn request_repaint(&self) {
        self.ctx.request_repaint();
    }

    /// Sets the PX4 paste box's text (the UI tests' way in; a person types or pastes).
    pub fn px4_paste_for_test(&mut self, text: &str) {
        self.px4_paste = text.to_owned();
    }

    /// The graphics backend in use (`vulkan`, `gl`, `browserwebgpu`, ...).
    pub fn backend(&self) -> &str {
        &self.backend
    }

    /// Median, p95 and max of the recent frames' update + paint time.
    pub fn frame_stats(&self) -> FrameStats {
        let mut v: Vec<f64> = self.frame_ms.iter().copied().collect();
        if v.is_empty() {
            return FrameStats::default();
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        FrameStats {
            frames: v.len(),
            median_ms: q(0.5),
            p95_ms: q(0.95),
            max_ms: v[v.len() - 1],
        }
    }

    /// `window.tiltlab.getState()`.
    pub fn state_json(&self) -> String {
        self.live.state_json(&self.backend).to_string()
    }

    fn controls_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Tiltlab");
        ui.label(RichText::new("Tilted-motor quadcopter, live").weak());
        ui.separator();

        ui.horizontal(|ui| {
            let label = if self.live.paused { "Run" } else { "Pause" };
            if ui.button(label).clicked() {
                self.live.paused = !self.live.paused;
            }
            if ui
                .button("Step")
                .on_hover_text("One 1 ms physics step")
                .clicked()
            {
                self.live.paused = true;
                self.live.step_once();
            }
            if ui.button("Reset").clicked() {
                self.live.reset();
            }
        });
        ui.add(
            egui::Slider::new(&mut self.live.time_scale, 0.1..=4.0)
                .logarithmic(true)
                .text("time scale")
                .suffix("x"),
        );
        ui.label(format!("t = {:.3} s", self.live.t_s()));
        if self.live.behind_s > 0.0 {
            ui.colored_label(
                Color32::from_rgb(230, 160, 0),
                format!("fell behind real time: {:.2} s dropped", self.live.behind_s),
            );
        }
        if let Some(n) = &self.live.notice {
            ui.colored_label(Color32::from_rgb(230, 80, 60), n);
        }
        ui.separator();

        let mut config = self.live.config.clone();
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("Preset");
            for p in Preset::ALL {
                if ui
                    .selectable_label(config.preset == p.key(), p.label())
                    .clicked()
                {
                    config.apply_preset(p);
                    changed = true;
                }
            }
            ui.label(
                RichText::new(if config.preset == "custom" {
                    "custom"
                } else {
                    ""
                })
                .italics(),
            );
        });

        egui::CollapsingHeader::new("Flight mode")
            .default_open(true)
            .show(ui, |ui| self.flight_ui(ui));
        ui.collapsing("Manoeuvres (paper, from trim)", |ui| {
            ui.horizontal_wrapped(|ui| {
                for e in [
                    Experiment::Yaw,
                    Experiment::Pitch,
                    Experiment::Roll,
                    Experiment::Disturbance,
                ] {
                    if ui.button(e.key()).clicked() {
                        self.live.start_manoeuvre(e);
                    }
                }
            });
            if let Some(e) = self.live.manoeuvre() {
                ui.label(format!(
                    "replaying {} (input at {} s)",
                    e.key(),
                    e.input_start_s()
                ));
            }
            if let Some(p) = self.live.last_peak {
                let axis = ["p (roll)", "q (pitch)", "r (yaw)"][p.axis];
                ui.label(
                    RichText::new(format!("peak |{axis}| = {:.4} rad/s", p.peak_rate_rad_s))
                        .strong(),
                );
            }
        });
        // The manoeuvre may have changed the configuration (trim, mass).
        if !changed {
            config = self.live.config.clone();
        }

        let stabilised = self.live.stabilised();
        ui.collapsing("Motor speeds", |ui| {
            if stabilised {
                ui.label(
                    RichText::new("The controller commands the motors now.")
                        .small()
                        .weak(),
                );
                ui.disable();
            }
            if ui.button("Trim (hover level and still)").clicked() {
                self.live.trim();
                config = self.live.config.clone();
            }
            changed |= ui
                .add(egui::Slider::new(&mut config.base_rpm, 0.0..=12000.0).text("base rpm"))
                .changed();
            for (i, m) in config.motors.iter_mut().enumerate() {
                changed |= ui
                    .add(
                        egui::Slider::new(&mut m.delta_rpm, -3000.0..=3000.0)
                            .text(format!("M{} Δrpm", i + 1)),
                    )
                    .changed();
            }
        });
        egui::CollapsingHeader::new("Tilts and spins")
            .default_open(true)
            .show(ui, |ui| {
                for (i, m) in config.motors.iter_mut().enumerate() {
                    ui.horizontal(|ui| {
                        ui.label(format!("M{}", i + 1));
                        let cw = m.spin == "cw";
                        if ui
                            .selectable_label(cw, if cw { "cw" } else { "ccw" })
                            .on_hover_text("spin seen from above; click to reverse")
                            .clicked()
                        {
                            m.spin = if cw { "ccw".into() } else { "cw".into() };
                            changed = true;
                        }
                    });
                    changed |= ui
                        .add(
                            egui::Slider::new(&mut m.tilt_deg[0], -45.0..=45.0)
                                .text(format!("M{} βx°", i + 1)),
                        )
                        .changed();
                    changed |= ui
                        .add(
                            egui::Slider::new(&mut m.tilt_deg[1], -45.0..=45.0)
                                .text(format!("M{} βy°", i + 1)),
                        )
                        .changed();
                }
            });
        ui.collapsing("Vehicle", |ui| {
            changed |= ui
                .add(egui::Slider::new(&mut config.mass_kg, 0.2..=5.0).text("mass kg"))
                .changed();
            for (k, axis) in ["Ixx", "Iyy", "Izz"].iter().enumerate() {
                changed |= ui
                    .add(
                        egui::Slider::new(&mut config.inertia_kg_m2[k], 0.001..=0.1)
                            .logarithmic(true)
                            .text(format!("{axis} kg m²")),
                    )
                    .changed();
            }
            changed |= ui
                .add(egui::Slider::new(&mut config.arm_m, 0.05..=0.5).text("arm m"))
                .changed();
            egui::CollapsingHeader::new("Options beyond the paper (off in the presets)")
                .id_salt("options")
                .show(ui, |ui| {
                    let o = &mut config.options;
                    let mut slider = |ui: &mut egui::Ui,
                                      v: &mut f64,
                                      r: std::ops::RangeInclusive<f64>,
                                      text: &str,
                                      hint: &str| {
                        changed |= ui
                            .add(egui::Slider::new(v, r).text(text))
                            .on_hover_text(hint)
                            .changed();
                    };
                    slider(
                        ui,
                        &mut o.motor_time_constant_s,
                        0.0..=0.2,
                        "motor lag τ s",
                        "first-order lag: d(rpm)/dt = (command - rpm) / τ",
                    );
                    slider(
                        ui,
                        &mut o.drag_linear_n_per_m_s,
                        0.0..=1.0,
                        "body drag N/(m/s)",
                        "F = -(k1 + k2 |v|) v on the body airspeed v",
                    );
                    slider(
                        ui,
                        &mut o.drag_quadratic_n_per_m2_s2,
                        0.0..=0.2,
                        "body drag N/(m/s)²",
                        "F = -(k1 + k2 |v|) v on the body airspeed v",
                    );
                    slider(
                        ui,
                        &mut o.rotor_drag_n_per_m_s_per_rev_s,
                        0.0..=0.005,
                        "rotor drag N/(m/s)/(rev/s)",
                        "each rotor: F = -c n v⊥ at its hub, v⊥ the airspeed across its axis",
                    );
                    for (k, axis) in ["north", "east", "down"].iter().enumerate() {
                        slider(
                            ui,
                            &mut o.wind_nav_m_s[k],
                            -10.0..=10.0,
                            &format!("wind {axis} m/s"),
                            "steady wind; J uses the airspeed, not the ground speed",
                        );
                    }
                });
        });
        if changed {
            config.classify();
            if let Err(e) = self.live.set_config(config) {
                self.live.notice = Some(e);
            }
        }
        ui.collapsing("Control effectiveness", |ui| self.effectiveness_ui(ui));
        ui.collapsing("Compare configurations", |ui| self.compare_ui(ui));
        ui.collapsing("Tilt sweep", |ui| self.sweep_ui(ui));
        ui.collapsing("Validation replay (flight log)", |ui| {
            self.validation_ui(ui)
        });
        ui.collapsing("View", |ui| {
            ui.checkbox(&mut self.camera.follow, "follow the vehicle");
            ui.checkbox(&mut self.scene.show_drag_torque, "drag-torque vectors");
            ui.checkbox(&mut self.scene.show_axes, "body axes");
            ui.checkbox(&mut self.scene.show_grid, "ground grid");
            ui.checkbox(&mut self.scene.show_trail, "flight path");
            ui.add(
                egui::Slider::new(&mut self.scene.thrust_scale_m_per_n, 0.01..=0.2)
                    .text("thrust arrow m/N"),
            );
        });
        ui.collapsing("Share and keep", |ui| {
            ui.label(RichText::new("The page URL holds the configuration; drop a scenario .toml onto the window to open it.").small());
            if ui.button("Copy share link").clicked() {
                let link = self.share_link();
                ui.ctx().copy_text(link);
            }
            if ui.button("Download scenario .toml").clicked() {
                match self.live.scenario_toml() {
                    Ok(text) => self.download("tiltlab-scenario.toml", &text),
                    Err(e) => self.live.notice = Some(e),
                }
            }
            ui.separator();
            self.px4_ui(ui);
        });
        ui.separator();
        ui.label(RichText::new(format!("backend: {}", self.backend)).weak());
        ui.label(
            RichText::new(
                "yellow: thrust per motor · magenta: resultant · orange/teal: cw/ccw rotors",
            )
            .weak()
            .small(),
        );
    }

    /// The 6 x N effectiveness matrix at the current commands, and the
    /// authority within 0..10000 rpm at the trim (physics::effectiveness).
    fn effectiveness_ui(&self, ui: &mut egui::Ui) {
        use crate::physics::effectiveness;
        let v = self.live.vehicle();
        let rpm = self.live.config.rpm_commands();
        let a = effectiveness::matrix(v, &rpm);
        ui.label(
            RichText::new("Per newton of motor thrust: body force (N) and moment (N m)").small(),
        );
        egui::Grid::new("effectiveness")
            .striped(true)
            .show(ui, |ui| {
                ui.label("");
                for i in 0..v.motors.len() {
                    ui.label(format!("M{}", i + 1));
                }
                ui.end_row();
                for (r, row) in ["Fx", "Fy", "Fz", "L roll", "M pitch", "N yaw"]
                    .iter()
                    .enumerate()
                {
                    ui.label(*row);
                    for i in 0..v.motors.len() {
                        ui.monospace(format!("{:+.3}", a[(r, i)]));
                    }
                    ui.end_row();
                }
            });
        let env = self.live.environment();
        match crate::physics::trim::trim(v, env) {
            Ok(t) => {
                let au = effectiveness::authority(
                    v,
                    env.air_density_kg_m3,
                    &t.rpm,
                    crate::physics::control::DEFAULT_MAX_RPM,
                );
                ui.label(format!(
                    "authority at trim (0..10000 rpm): roll {:.3}, pitch {:.3}, yaw {:.3} N m",
                    au.roll_n_m, au.pitch_n_m, au.yaw_n_m
                ));
                if au.uncontrollable.is_empty() {
                    ui.label(format!("rank {} of 4 (lift, roll, pitch, yaw)", au.rank));
                } else {
                    ui.colored_label(
                        Color32::from_rgb(230, 80, 60),
                        format!(
                            "rank {}: uncontrollable {}",
                            au.rank,
                            au.uncontrollable.join(", ")
                        ),
                    );
                }
            }
            Err(e) => {
                ui.colored_label(Color32::from_rgb(230, 80, 60), e.to_string());
            }
        }
    }

    fn plots_ui(&self, ui: &mut egui::Ui) {
        let h = &self.live.history;
        let n = self.live.vehicle().motors.len();
        let link = egui::Id::unique("tiltlab-plots");
        let height = ((ui.available_height() - 20.0) / 2.0).max(80.0);
        let ghosts: Vec<(&str, &std::collections::VecDeque<live::Sample>)> = self
            .live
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
                    axes(["roll φ rad", "pitch θ rad", "yaw ψ rad"]),
                    0.05,
                    &|s, k| s.euler_rad[k],
                ),
            );
            plot_ghosts(
                &mut cols[1],
                TimePlot::new(
                    "rates",
                    axes(["p rad/s", "q rad/s", "r rad/s"]),
                    0.1,
                    &|s, k| s.rate_rad_s[k],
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

    fn view_ui(&mut self, ui: &mut egui::Ui) {
        let rect = ui.available_rect_before_wrap();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let d = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) && !ui.input(|i| i.modifiers.shift) {
            self.camera.orbit(glam::Vec2::new(d.x, d.y));
        } else if response.dragged() {
            self.camera.pan(glam::Vec2::new(d.x, d.y), rect.height());
        }
        if response.hovered() {
            let (zoom, scroll) = ui.input(|i| (i.zoom_delta(), i.smooth_scroll_delta.y));
            self.camera.zoom(zoom * (scroll * 0.002).exp());
            // Two fingers: pinch zooms (zoom_delta above), moving them together pans.
            if let Some(touch) = ui.input(|i| i.multi_touch()) {
                let t = touch.translation_delta;
                self.camera.pan(glam::Vec2::new(t.x, t.y), rect.height());
            }
        }
        if response.double_clicked() {
            self.camera = OrbitCamera {
                follow: true,
                ..OrbitCamera::default()
            };
        }
        let state = *self.live.state();
        if self.camera.follow {
            self.camera.target = render_from_nav(state.position_nav_m).into();
        }
        let mesh = build_mesh(&self.live, &self.scene);
        let size = glam::Vec2::new(rect.width(), rect.height());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, Color32::from_rgb(24, 26, 32));
        if self.has_renderer {
            let view_proj = self.camera.view_proj(size.x / size.y);
            let labels: Vec<_> = mesh.labels.clone();
            painter.add(eframe::egui_wgpu::Callback::new_paint_callback(
                rect,
                SceneCallback {
                    mesh: Arc::new(mesh),
                    view_proj,
                },
            ));
            for (p, text) in labels {
                if let Some(px) = self.camera.project(p, size) {
                    painter.text(
                        rect.min + egui::vec2(px.x, px.y),
                        egui::Align2::CENTER_CENTER,
                        text,
                        egui::FontId::proportional(13.0),
                        Color32::WHITE,
                    );
                }
            }
        } else {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "no GPU renderer",
                egui::FontId::proportional(16.0),
                Color32::LIGHT_RED,
            );
        }
        let e = state.euler_rad();
        painter.text(
            rect.left_top() + egui::vec2(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            format!(
                "roll {:+.3}  pitch {:+.3}  yaw {:+.3} rad   alt {:.2} m   drag: orbit · shift-drag: pan · wheel/pinch: zoom · double-click: reset view",
                e.x, e.y, e.z, -state.position_nav_m.z
            ),
            egui::FontId::monospace(12.0),
            Color32::from_gray(210),
        );
    }
}

impl TiltlabApp {
    /// A link that restores the current configuration.
    pub fn share_link(&self) -> String {
        let fragment = self.live.config.to_fragment();
        #[cfg(target_arch = "wasm32")]
        if let Some(w) = web_sys::window() {
            let loc = w.location();
            let base = format!(
                "{}{}",
                loc.origin().unwrap_or_default(),
                loc.pathname().unwrap_or_default()
            );
            return format!("{base}#{fragment}");
        }
        format!("#{fragment}")
    }

    /// Reads files dropped on the window (asynchronously on the web) and opens them as scenarios.
    fn take_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for f in dropped {
            let name = f
                .path()
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "dropped file".into());
            #[cfg(not(target_arch = "wasm32"))]
            {
                let bytes = f.bytes();
                self.dropped.lock().map(|mut v| v.push((name, bytes))).ok();
            }
            #[cfg(target_arch = "wasm32")]
            {
                let slot = self.dropped.clone();
                let ctx = ctx.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let bytes = f.bytes_async().await;
                    slot.lock().map(|mut v| v.push((name, bytes))).ok();
                    ctx.request_repaint();
                });
            }
        }
        let ready: Vec<_> = self
            .dropped
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        for (name, bytes) in ready {
            match bytes
                .map_err(|e| e.to_string())
                .and_then(|b| String::from_utf8(b).map_err(|_| "not UTF-8 text".to_owned()))
            {
                Ok(text) if name.to_ascii_lowercase().ends_with(".csv") => {
                    self.open_dropped_csv(&name, &text)
                }
                Ok(text) => self.open_scenario_text(&name, &text),
                Err(e) => self.live.notice = Some(format!("{name}: {e}")),
            }
        }
    }

    /// Keeps the page URL and the configuration in step: a fragment the app
    /// did not write (a share link opened at start-up or pasted into the
    /// address bar) is opened, or refused with a notice; then the URL is set
    /// to the current configuration.
    #[cfg(target_arch = "wasm32")]
    fn update_fragment(&mut self) {
        use wasm_bindgen::JsValue;
        let read_hash = || {
            let h = web_sys::window()
                .and_then(|w| w.location().hash().ok())
                .unwrap_or_default();
            h.strip_prefix('#').unwrap_or(&h).to_owned()
        };
        let hash = read_hash();
        if !hash.is_empty() && self.seen_hash.as_deref() != Some(hash.as_str()) {
            self.open_fragment(&hash);
            // Whatever came of it, the URL shows the configuration now in use.
            self.shared_fragment = None;
        }
        let fragment = self.live.config.to_fragment();
        if self.shared_fragment.as_deref() != Some(fragment.as_str()) {
            if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
                let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}")));
            }
            self.shared_fragment = Some(fragment);
        }
        // As the browser holds it (it may re-encode what was written).
        self.seen_hash = Some(read_hash());
    }

    /// Offers `text` as a download (browser) or writes it to the working directory (native).
    fn download(&mut self, name: &str, text: &str) {
        #[cfg(target_arch = "wasm32")]
        {
            use wasm_bindgen::JsCast;
            let doc = web_sys::window().and_then(|w| w.document());
            let a = doc
                .as_ref()
                .and_then(|d| d.create_element("a").ok())
                .and_then(|e| e.dyn_into::<web_sys::HtmlAnchorElement>().ok());
            if let Some(a) = a {
                let encoded: String = text
                    .bytes()
                    .map(|b| {
                        if b.is_ascii_alphanumeric() {
                            (b as char).to_string()
                        } else {
                            format!("%{b:02X}")
                        }
                    })
                    .collect();
                a.set_href(&format!("data:text/plain;charset=utf-8,{encoded}"));
                a.set_download(name);
                a.click();
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        match std::fs::write(name, text) {
            Ok(()) => self.live.notice = Some(format!("wrote {name}")),
            Err(e) => self.live.notice = Some(format!("{name}: {e}")),
        }
    }
}

/// Line colours by quantity (a ghost's line takes its quantity's colour, dashed).
pub(crate) const PLOT_COLOURS: [Color32; 4] = [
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
    value: &'a dyn Fn(&live::Sample, usize) -> f64,
}

impl<'a> TimePlot<'a> {
    fn new(
        id: &'static str,
        names: Vec<String>,
        y_half_range: f64,
        value: &'a dyn Fn(&live::Sample, usize) -> f64,
    ) -> Self {
        Self {
            id,
            names,
            y_half_range,
            value,
        }
    }

    /// Draws the main history solid and each ghost's dashed, in the same colour per quantity.
    fn show(
        self,
        ui: &mut egui::Ui,
        history: &std::collections::VecDeque<live::Sample>,
        ghosts: &[(&str, &std::collections::VecDeque<live::Sample>)],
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
            .x_axis_label("t (s)")
            .show(ui, |p| {
                for (k, name) in self.names.iter().enumerate() {
                    let points: Vec<[f64; 2]> = history
                        .iter()
                        .step_by(stride)
                        .map(|s| [s.t_s, (self.value)(s, k)])
                        .collect();
                    let colour = PLOT_COLOURS[k % PLOT_COLOURS.len()];
                    p.line(Line::new(name.clone(), PlotPoints::from(points)).color(colour));
                    for (g, gh) in ghosts {
                        let points: Vec<[f64; 2]> = gh
                            .iter()
                            .step_by(stride)
                            .map(|s| [s.t_s, (self.value)(s, k)])
                            .collect();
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

/// One text font (Ubuntu Light, as egui ships it) plus egui's small icon font.
/// egui's full default set adds emoji and monospace fonts worth about 1 MB to
/// the web download; the app needs neither.
fn fonts() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "ubuntu-light".into(),
        Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/Ubuntu-Light.ttf"
        ))),
    );
    fonts.font_data.insert(
        "egui-icons".into(),
        Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/egui-icons.ttf"
        ))),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .insert(family, vec!["ubuntu-light".into(), "egui-icons".into()]);
    }
    fonts
}

/// Where ghost `i` is drawn beside the vehicle in side-by-side compare mode:
/// alternately 1.4 m east and west, further out for each pair, m (NED).
pub fn ghost_offset_nav_m(i: usize) -> glam::DVec3 {
    let side = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
    glam::DVec3::new(0.0, side * 1.4 * (1 + i / 2) as f64, 0.0)
}

/// The frame's scene geometry (vehicle, ghosts, grid, trail), shared by the app and the tests.
pub fn build_mesh(live: &LiveSim, opts: &SceneOptions) -> scene::Mesh {
    let mut mesh = scene::Mesh::default();
    let state = live.state();
    scene::add_vehicle(
        &mut mesh,
        live.vehicle(),
        state,
        live.motor_outputs(),
        opts,
        false,
    );
    for (i, g) in live.ghosts.iter().enumerate() {
        let mut s = *g.state();
        if opts.ghosts_side_by_side {
            s.position_nav_m += ghost_offset_nav_m(i);
        }
        scene::add_vehicle(&mut mesh, g.vehicle(), &s, g.motor_outputs(), opts, true);
    }
    if opts.show_grid {
        let around = render_from_nav(state.position_nav_m);
        scene::add_grid(
            &mut mesh,
            glam::Vec3::new(around.x, 0.0, around.z),
            3.0,
            0.25,
        );
    }
    if opts.show_trail {
        scene::add_trail(
            &mut mesh,
            live.trail
                .iter()
                .copied()
                .chain(std::iter::once(state.position_nav_m)),
        );
    }
    mesh
}

impl eframe::App for TiltlabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let now = ui.input(|i| i.time);
        let wall_dt = self.last_time_s.map_or(0.0, |t| (now - t).max(0.0));
        self.last_time_s = Some(now);
        self.read_sticks(ui.ctx());
        self.live.advance(wall_dt);
        if let Some(cpu) = frame.info().cpu_usage {
            self.frame_ms.push_back(cpu as f64 * 1e3);
            while self.frame_ms.len() > 600 {
                self.frame_ms.pop_front();
            }
        }
        self.frames += 1;
        self.take_dropped_files(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        self.update_fragment();

        egui::Panel::left("controls")
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls_ui(ui));
            });
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(320.0)
            .min_size(240.0)
            .show(ui, |ui| self.plots_ui(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| self.view_ui(ui));
        if !self.live.paused {
            ui.ctx().request_repaint();
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let session = Session {
            config: self.live.config.clone(),
            camera: self.camera,
            scene: self.scene,
            gains: self.live.gains.clone(),
        };
        eframe::set_value(storage, STORAGE_KEY, &session);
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
