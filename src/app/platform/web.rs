//! The browser: the page URL, downloads, dropped files and gamepads.

use wasm_bindgen::{JsCast, JsValue};

use crate::app::error::AppError;
use crate::app::DroppedFiles;
use crate::physics::control::Sticks;

/// A link to this page that opens `fragment`.
pub fn page_link(fragment: &str) -> String {
    match web_sys::window() {
        Some(w) => {
            let loc = w.location();
            format!(
                "{}{}#{fragment}",
                loc.origin().unwrap_or_default(),
                loc.pathname().unwrap_or_default()
            )
        }
        None => format!("#{fragment}"),
    }
}

/// The page URL's fragment without its `#`, as the browser holds it.
pub fn read_fragment() -> Option<String> {
    let h = web_sys::window()?.location().hash().ok()?;
    Some(h.strip_prefix('#').unwrap_or(&h).to_owned())
}

/// Present mode: opens this page again as a follower (`?follow`) in a new window.
pub fn open_follower() -> Result<(), AppError> {
    let w = web_sys::window().ok_or_else(|| AppError::Platform("no window".into()))?;
    let loc = w.location();
    let url = format!(
        "{}{}?follow{}",
        loc.origin().unwrap_or_default(),
        loc.pathname().unwrap_or_default(),
        loc.hash().unwrap_or_default()
    );
    match w.open_with_url_and_target(&url, "_blank") {
        Ok(Some(_)) => Ok(()),
        Ok(None) => Err(AppError::Platform(
            "the browser blocked the new window; open this page with ?follow in another window"
                .into(),
        )),
        Err(e) => Err(AppError::Platform(format!(
            "could not open a window: {e:?}"
        ))),
    }
}

/// Sets the page URL's fragment without a new history entry.
pub fn write_fragment(fragment: &str) -> Result<(), AppError> {
    let failed = |e: JsValue| AppError::Platform(format!("could not update the page URL: {e:?}"));
    let history = web_sys::window()
        .ok_or_else(|| AppError::Platform("no window".into()))?
        .history()
        .map_err(failed)?;
    history
        .replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}")))
        .map_err(failed)
}

/// Offers `text` as a download named `name`.
pub fn download(name: &str, text: &str) -> Result<String, AppError> {
    let a = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.create_element("a").ok())
        .and_then(|e| e.dyn_into::<web_sys::HtmlAnchorElement>().ok())
        .ok_or_else(|| AppError::Platform("the page cannot offer a download".into()))?;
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
    Ok(format!("downloaded {name}"))
}

/// Reads a dropped file's bytes (asynchronously) into `slot`, then wakes the app.
pub fn read_dropped(
    file: egui::DroppedFileHandle,
    name: String,
    slot: &DroppedFiles,
    ctx: &egui::Context,
) {
    let slot = slot.clone();
    let ctx = ctx.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let bytes = file.bytes_async().await.map_err(AppError::Platform);
        slot.lock().map(|mut v| v.push((name, bytes))).ok();
        ctx.request_repaint();
    });
}

/// The first connected gamepad's sticks (standard mapping, mode 2: left
/// stick yaw and throttle, right stick roll and pitch; pushed forward is
/// pitch down and throttle up), with a small dead zone.
pub fn gamepad_sticks() -> Option<Sticks> {
    use wasm_bindgen::JsValue;
    // Read through Reflect, so that anything the browser (or a test) hands
    // back is checked rather than trusted to be a Gamepad.
    let get = |o: &JsValue, k: &str| js_sys::Reflect::get(o, &JsValue::from_str(k)).ok();
    let pads = web_sys::window()?.navigator().get_gamepads().ok()?;
    for pad in pads.iter() {
        if !pad.is_object() || get(&pad, "connected").and_then(|c| c.as_bool()) != Some(true) {
            continue;
        }
        let Some(axes) = get(&pad, "axes").filter(js_sys::Array::is_array) else {
            continue;
        };
        let axes = js_sys::Array::from(&axes);
        if axes.length() < 4 {
            continue;
        }
        let a = |k: u32| {
            let v = axes.get(k).as_f64().unwrap_or(0.0);
            if v.is_finite() && v.abs() > 0.06 {
                v.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        };
        return Some(Sticks {
            yaw: a(0),
            throttle: -a(1),
            roll: a(2),
            pitch: a(3),
        });
    }
    None
}

/// In the browser the page's own file chooser is used; nothing is drawn.
pub struct FilePicker;

impl FilePicker {
    /// Opens the browser's file chooser (scenario .toml or CSV); the chosen
    /// file is read asynchronously into `slot`, as a dropped one is.
    pub fn open(slot: &DroppedFiles, ctx: &egui::Context) -> Result<Option<Self>, AppError> {
        use wasm_bindgen::closure::Closure;
        let failed = |e: JsValue| AppError::Platform(format!("no file chooser: {e:?}"));
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| AppError::Platform("no document".into()))?;
        let input = document
            .create_element("input")
            .map_err(failed)?
            .dyn_into::<web_sys::HtmlInputElement>()
            .map_err(|_| AppError::Platform("no file input".into()))?;
        input.set_type("file");
        input.set_accept(".toml,.csv,text/csv,text/plain");
        // In the page (hidden) while it is open, as browsers and tools expect.
        input.set_hidden(true);
        if let Some(body) = document.body() {
            body.append_child(&input).map_err(failed)?;
        }
        let slot = slot.clone();
        let ctx = ctx.clone();
        let target = input.clone();
        let on_change = Closure::once_into_js(move || {
            target.remove();
            let Some(file) = target.files().and_then(|f| f.get(0)) else {
                return;
            };
            let name = file.name();
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text())
                    .await
                    .map_err(|e| AppError::Platform(format!("{name}: {e:?}")))
                    .and_then(|t| {
                        t.as_string()
                            .ok_or_else(|| AppError::Platform(format!("{name}: not text")))
                    })
                    .map(String::into_bytes);
                slot.lock().map(|mut v| v.push((name, text))).ok();
                ctx.request_repaint();
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
        Ok(None)
    }

    /// Never drawn in the browser.
    pub fn ui(&mut self, _ctx: &egui::Context, _slot: &DroppedFiles) -> bool {
        false
    }
}

/// Fetches `path` (relative to the page) as text, then calls `done`.
pub fn fetch_text(path: &'static str, done: impl FnOnce(Result<String, String>) + 'static) {
    use wasm_bindgen_futures::JsFuture;
    wasm_bindgen_futures::spawn_local(async move {
        let js = |e: JsValue| format!("{e:?}");
        let result = async {
            let w = web_sys::window().ok_or("no window")?;
            let resp = JsFuture::from(w.fetch_with_str(path)).await.map_err(js)?;
            let resp: web_sys::Response = resp.dyn_into().map_err(js)?;
            if !resp.ok() {
                return Err(format!("HTTP {} {}", resp.status(), resp.status_text()));
            }
            let text = JsFuture::from(resp.text().map_err(js)?).await.map_err(js)?;
            text.as_string().ok_or_else(|| "not text".to_owned())
        }
        .await;
        done(result);
    });
}
