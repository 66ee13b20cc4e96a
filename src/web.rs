//! The browser entry point: starts eframe's web runner on the page's canvas
//! and exposes the embedding API (`window.tiltlab`, wired up in index.html).

use wasm_bindgen::prelude::*;

use crate::app::{AppOptions, TiltlabApp};

/// The handle JavaScript holds.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
    /// `controls()`: the last frame's controls (for the browser tests).
    controls: crate::web_controls::Controls,
}

impl WebHandle {
    /// The running app, or an error for JavaScript when it is not running (or has panicked).
    fn app(&self) -> Result<core::cell::RefMut<'_, TiltlabApp>, JsValue> {
        self.runner
            .app_mut::<TiltlabApp>()
            .ok_or_else(|| JsValue::from_str("the app is not running"))
    }
}

#[wasm_bindgen]
impl WebHandle {
    /// Installs the panic hook and logging; call once.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Self {
        eframe::WebLogger::init(log::LevelFilter::Warn).ok();
        Self {
            runner: eframe::WebRunner::new(),
            controls: crate::web_controls::Controls::new(),
        }
    }

    /// Starts the app on a canvas.
    #[wasm_bindgen]
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        let options = eframe::WebOptions {
            depth_buffer: 32,
            ..Default::default()
        };
        let controls = self.controls.clone();
        self.runner
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    controls.install(&cc.egui_ctx);
                    Ok(Box::new(TiltlabApp::new(cc, AppOptions::default())))
                }),
            )
            .await
    }

    /// `window.tiltlab.getState()` as a JSON string.
    #[wasm_bindgen(js_name = getState)]
    pub fn get_state(&self) -> Result<String, JsValue> {
        let app = self.app()?;
        Ok(app.state_json())
    }

    /// `window.tiltlab.setConfig(json)`: a partial configuration; throws with
    /// a message naming the field when it is refused (nothing is changed then).
    #[wasm_bindgen(js_name = setConfig)]
    pub fn set_config(&self, json: &str) -> Result<(), JsValue> {
        let mut app = self.app()?;
        let result = app.live.apply_patch_json(json);
        app.request_repaint();
        result.map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// Opens a share link's fragment (the page calls this on `hashchange`, so
    /// a link pasted into the address bar opens even while paused); a
    /// malformed one is refused with a notice and changes nothing.
    #[wasm_bindgen(js_name = openFragment)]
    pub fn open_fragment(&self, fragment: &str) -> Result<(), JsValue> {
        let mut app = self.app()?;
        app.open_fragment(fragment.strip_prefix('#').unwrap_or(fragment));
        app.request_repaint();
        Ok(())
    }

    /// `window.tiltlab.frameStats()` as a JSON string.
    #[wasm_bindgen(js_name = frameStats)]
    pub fn frame_stats(&self) -> Result<String, JsValue> {
        let app = self.app()?;
        serde_json::to_string(&app.frame_stats()).map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// `window.tiltlab.resetFrameStats()`: frameStats() then covers the frames from now.
    #[wasm_bindgen(js_name = resetFrameStats)]
    pub fn reset_frame_stats(&self) -> Result<(), JsValue> {
        self.app()?.reset_frame_stats();
        Ok(())
    }

    /// Replays one of the paper's manoeuvres from trim: `yaw`, `pitch`, `roll` or `disturbance`.
    #[wasm_bindgen(js_name = startManoeuvre)]
    pub fn start_manoeuvre(&self, name: &str) -> Result<(), JsValue> {
        use crate::studies::experiments::Experiment;
        let e = name
            .parse::<Experiment>()
            .map_err(|e| e.to_string())
            .and_then(|e| match e {
                Experiment::Hover => Err("hover is no manoeuvre".to_owned()),
                e => Ok(e),
            })
            .map_err(|e| JsValue::from_str(&format!("manoeuvre: {e}")))?;
        let mut app = self.app()?;
        app.live.start_manoeuvre(e);
        app.request_repaint();
        Ok(())
    }

    /// The scenario TOML of the current configuration.
    #[wasm_bindgen(js_name = scenarioToml)]
    pub fn scenario_toml(&self) -> Result<String, JsValue> {
        let app = self.app()?;
        app.live
            .scenario_toml()
            .map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// `window.tiltlab.controls()` as a JSON string: every control of the
    /// last frame (role, label, section path, rect in CSS pixels of the
    /// canvas, state). The first call switches egui's AccessKit tree on, so
    /// the list is empty until the next frame; each call asks for a frame.
    #[wasm_bindgen]
    pub fn controls(&self) -> Result<String, JsValue> {
        // Not while the app is borrowed or gone.
        drop(self.app()?);
        Ok(self.controls.json())
    }

    /// Opens or closes the welcome (Help > Welcome; `?`).
    #[wasm_bindgen(js_name = showHelp)]
    pub fn show_help(&self, open: bool) -> Result<(), JsValue> {
        let mut app = self.app()?;
        app.help.open = open;
        app.request_repaint();
        Ok(())
    }

    /// The share link "Copy share link" copies (configuration, flight mode,
    /// compared presets, camera, open sections).
    #[wasm_bindgen(js_name = shareLink)]
    pub fn share_link(&self) -> Result<String, JsValue> {
        Ok(self.app()?.share_link())
    }

    /// `window.tiltlab.lesson()` as JSON: `{id, step, steps, answered, phase,
    /// values, lessons}` (step 1-based; id null when no lesson is open).
    #[wasm_bindgen]
    pub fn lesson(&self) -> Result<String, JsValue> {
        serde_json::to_string(&self.app()?.lessons.state())
            .map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// `window.tiltlab.lessonGo(id, step)`: opens lesson `id` at `step`
    /// (1-based); throws naming what is wrong (nothing changes then).
    #[wasm_bindgen(js_name = lessonGo)]
    pub fn lesson_go(&self, id: &str, step: usize) -> Result<(), JsValue> {
        let mut app = self.app()?;
        let result = app.lesson_go(id, step);
        app.request_repaint();
        result.map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// Present mode: what this tab sends its followers, as JSON (a [`crate::app::present::PresentFrame`]).
    #[wasm_bindgen(js_name = presentFrame)]
    pub fn present_frame(&self) -> Result<String, JsValue> {
        serde_json::to_string(&self.app()?.present_frame())
            .map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// Present mode: shows another tab's frame; throws naming what is wrong.
    #[wasm_bindgen]
    pub fn follow(&self, json: &str) -> Result<(), JsValue> {
        let frame: crate::app::present::PresentFrame = serde_json::from_str(json)
            .map_err(|e| JsValue::from_str(&format!("present frame: {e}")))?;
        let mut app = self.app()?;
        let result = app.follow(frame);
        app.request_repaint();
        result.map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// Whether this tab follows another (present mode).
    #[wasm_bindgen]
    pub fn following(&self) -> Result<bool, JsValue> {
        Ok(self.app()?.following())
    }

    /// Where the last frame put the side panel, the 3D view and the plots, as JSON.
    #[wasm_bindgen]
    pub fn layout(&self) -> Result<String, JsValue> {
        serde_json::to_string(&self.app()?.layout).map_err(|e| JsValue::from_str(&e.to_string()))
    }

    /// Asks for a new frame (the tests' check that frames keep coming).
    #[wasm_bindgen(js_name = requestRepaint)]
    pub fn request_repaint(&self) -> Result<(), JsValue> {
        self.app()?.request_repaint();
        Ok(())
    }

    #[wasm_bindgen(js_name = hasPanicked)]
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    #[wasm_bindgen(js_name = panicMessage)]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }

    /// Runs one physics benchmark in this build (steps per second, V-tail, table propeller).
    #[wasm_bindgen(js_name = benchStepsPerSecond)]
    pub fn bench_steps_per_second(steps: u32) -> f64 {
        crate::studies::bench::steps_per_second(steps as u64, &|| js_sys::Date::now() / 1e3)
    }
}

impl Default for WebHandle {
    fn default() -> Self {
        Self::new()
    }
}
