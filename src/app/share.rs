//! Share links: the configuration as the page URL's fragment
//! (`#config=` and the percent-encoded JSON of [`LiveConfig`]).

use crate::app::config::LiveConfig;
use crate::app::error::AppError;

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
