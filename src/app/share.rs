//! Share links: the configuration as the page URL's fragment
//! (`#config=` and the percent-encoded JSON of [`LiveConfig`]), and what a
//! prepared demo needs beside it (`&view=`, the JSON of [`ShareView`]: the
//! flight mode, the compared presets, the camera, the open sections).

use crate::app::config::LiveConfig;
use crate::app::error::AppError;
use crate::app::live::MAX_GHOSTS;
use crate::app::sections::SECTIONS;
use crate::app::view::camera::OrbitCamera;
use crate::physics::presets::Preset;

/// What a share link carries beside the configuration. Every field is
/// optional in the link; a link without `&view=` (older links) keeps them.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShareView {
    /// Stabilised flight (the controller and the sticks) instead of direct motor commands.
    pub stabilised: bool,
    /// Presets flown beside the configuration (compare mode).
    pub compare: Vec<Preset>,
    /// The 3D view's camera.
    pub camera: Option<OrbitCamera>,
    /// The side panel's open sections, by their headers.
    pub open_panels: Vec<String>,
    /// The input sequences, with the scenario file's tables and keys.
    #[serde(skip_serializing_if = "crate::formats::scenario::SequenceTables::is_empty")]
    pub sequences: crate::formats::scenario::SequenceTables,
}

impl ShareView {
    /// Checks every field, naming the bad one.
    pub fn check(&self) -> Result<(), AppError> {
        if self.compare.len() > MAX_GHOSTS {
            return Err(link_error(format!(
                "view.compare: at most {MAX_GHOSTS} presets, got {}",
                self.compare.len()
            )));
        }
        if let Some(c) = &self.camera {
            let values = [
                ("target[0]", c.target[0]),
                ("target[1]", c.target[1]),
                ("target[2]", c.target[2]),
                ("yaw_rad", c.yaw_rad),
                ("pitch_rad", c.pitch_rad),
                ("distance_m", c.distance_m),
                ("fov_y_rad", c.fov_y_rad),
            ];
            for (name, v) in values {
                if !v.is_finite() || v.abs() > 1.0e4 {
                    return Err(link_error(format!(
                        "view.camera.{name}: must be a finite number within 1e4, got {v}"
                    )));
                }
            }
            if !(0.2..=200.0).contains(&c.distance_m) {
                return Err(link_error(format!(
                    "view.camera.distance_m: must be within 0.2..=200 m, got {}",
                    c.distance_m
                )));
            }
            if !(0.1..=2.5).contains(&c.fov_y_rad) {
                return Err(link_error(format!(
                    "view.camera.fov_y_rad: must be within 0.1..=2.5 rad, got {}",
                    c.fov_y_rad
                )));
            }
        }
        for (i, p) in self.open_panels.iter().enumerate() {
            if !SECTIONS.contains(&p.as_str()) {
                return Err(link_error(format!(
                    "view.open_panels[{i}]: unknown section `{}`; known: {}",
                    p.chars().take(60).collect::<String>(),
                    SECTIONS.join(", ")
                )));
            }
        }
        Ok(())
    }

    /// The `&view=` part of a fragment, when there is one, checked.
    pub fn from_fragment(fragment: &str) -> Result<Option<ShareView>, AppError> {
        let f = fragment.strip_prefix('#').unwrap_or(fragment);
        if f.len() > MAX_FRAGMENT_BYTES {
            return Err(link_error(format!(
                "longer than {MAX_FRAGMENT_BYTES} bytes"
            )));
        }
        let Some((_, rest)) = f.split_once('&') else {
            return Ok(None);
        };
        let Some(encoded) = rest.strip_prefix("view=") else {
            return Err(link_error("expected `&view=...` after the configuration"));
        };
        let json = percent_decode(encoded)?;
        let mut de = serde_json::Deserializer::from_str(&json);
        let view: ShareView = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            link_error(format!(
                "view{}: {}",
                if path == "." {
                    String::new()
                } else {
                    format!(".{path}")
                },
                e.into_inner()
            ))
        })?;
        view.check()?;
        Ok(Some(view))
    }

    /// `config=...&view=...`: the configuration's fragment with this view.
    pub fn fragment(&self, config: &LiveConfig) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        format!("{}&view={}", config.to_fragment(), percent_encode(&json))
    }
}

/// Longest share fragment accepted, bytes.
pub const MAX_FRAGMENT_BYTES: usize = 16 * 1024;

fn percent_encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len() * 3 / 2);
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// An error in a share link (`share link: ...`).
fn link_error(message: impl Into<String>) -> AppError {
    AppError::field("share link", message)
}

fn percent_decode(s: &str) -> Result<String, AppError> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .ok_or_else(|| link_error(format!("cut-off escape at byte {i}")))?;
            let hex = std::str::from_utf8(hex)
                .map_err(|_| link_error(format!("bad escape at byte {i}")))?;
            out.push(
                u8::from_str_radix(hex, 16)
                    .map_err(|_| link_error(format!("bad escape `%{hex}` at byte {i}")))?,
            );
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| link_error("not UTF-8 text"))
}

impl LiveConfig {
    /// The page URL fragment that restores this configuration (without `#`).
    pub fn to_fragment(&self) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        format!("config={}", percent_encode(&json))
    }

    /// Reads a URL fragment (with or without `#`). `Ok(None)` when it holds no
    /// configuration; an error names what is wrong, and nothing is applied.
    pub fn from_fragment(fragment: &str) -> Result<Option<LiveConfig>, AppError> {
        let f = fragment.strip_prefix('#').unwrap_or(fragment);
        if f.is_empty() {
            return Ok(None);
        }
        if f.len() > MAX_FRAGMENT_BYTES {
            return Err(link_error(format!(
                "longer than {MAX_FRAGMENT_BYTES} bytes"
            )));
        }
        let Some(encoded) = f.strip_prefix("config=") else {
            return Err(link_error("expected `#config=...`"));
        };
        // What follows `&` is the view (ShareView::from_fragment reads it).
        let encoded = encoded.split_once('&').map_or(encoded, |(c, _)| c);
        let json = percent_decode(encoded)?;
        let mut de = serde_json::Deserializer::from_str(&json);
        let config: LiveConfig = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            link_error(format!(
                "{}: {}",
                if path == "." { "config".into() } else { path },
                e.into_inner()
            ))
        })?;
        config
            .to_vehicle()
            .map_err(|e| AppError::from(e).context("share link"))?;
        Ok(Some(config))
    }
}
