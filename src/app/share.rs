//! Share links: the configuration as the page URL's fragment
//! (`#config=` and the percent-encoded JSON of [`LiveConfig`]).

use crate::app::config::LiveConfig;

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

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .ok_or_else(|| format!("share link: cut-off escape at byte {i}"))?;
            let hex = std::str::from_utf8(hex)
                .map_err(|_| format!("share link: bad escape at byte {i}"))?;
            out.push(
                u8::from_str_radix(hex, 16)
                    .map_err(|_| format!("share link: bad escape `%{hex}` at byte {i}"))?,
            );
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "share link: not UTF-8 text".to_owned())
}

impl LiveConfig {
    /// The page URL fragment that restores this configuration (without `#`).
    pub fn to_fragment(&self) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        format!("config={}", percent_encode(&json))
    }

    /// Reads a URL fragment (with or without `#`). `Ok(None)` when it holds no
    /// configuration; an error names what is wrong, and nothing is applied.
    pub fn from_fragment(fragment: &str) -> Result<Option<LiveConfig>, String> {
        let f = fragment.strip_prefix('#').unwrap_or(fragment);
        if f.is_empty() {
            return Ok(None);
        }
        if f.len() > MAX_FRAGMENT_BYTES {
            return Err(format!(
                "share link: longer than {MAX_FRAGMENT_BYTES} bytes"
            ));
        }
        let Some(encoded) = f.strip_prefix("config=") else {
            return Err("share link: expected `#config=...`".into());
        };
        let json = percent_decode(encoded)?;
        let mut de = serde_json::Deserializer::from_str(&json);
        let config: LiveConfig = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            format!(
                "share link: {}: {}",
                if path == "." { "config".into() } else { path },
                e.into_inner()
            )
        })?;
        config
            .to_vehicle()
            .map_err(|e| format!("share link: {e}"))?;
        Ok(Some(config))
    }
}
