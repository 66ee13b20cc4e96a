//! The layers hold: the physics imports nothing above it, formats nothing
//! from the studies or the front ends, no source file is over 500 lines;
//! and the pieces every layer shares (the enums' names, the formats' error,
//! the sweeps' threads) behave as documented.

use std::path::Path;

use tiltlab::formats::FormatError;
use tiltlab::physics::names::{known, parse, Named};
use tiltlab::physics::presets::Preset;
use tiltlab::physics::{Axis, Spin};
use tiltlab::studies::experiments::Experiment;

/// Every `.rs` file under `dir`, with its text.
fn sources(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push((
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

fn src(layer: &str) -> Vec<(String, String)> {
    sources(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("src")
            .join(layer),
    )
}

/// Lines of `text` that use `crate::LAYER` (comments and doc comments aside).
fn uses(text: &str, layers: &[&str]) -> Vec<String> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .filter(|l| {
            layers
                .iter()
                .any(|layer| l.contains(&format!("crate::{layer}")))
        })
        .map(str::to_owned)
        .collect()
}

/// The physics crate's sources (crates/physics/src).
fn physics_src() -> Vec<(String, String)> {
    sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/physics/src"))
}

#[test]
fn physics_imports_nothing_above_it() {
    // A crate of its own, so it cannot name Tiltlab's other layers; what is
    // checked here: its manifest lists no UI, GPU or web crate, and no
    // source names one.
    let manifest = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/physics/Cargo.toml"),
    )
    .unwrap();
    let deps = manifest.split("[dependencies]").nth(1).unwrap();
    for name in [
        "tiltlab",
        "egui",
        "eframe",
        "wgpu",
        "winit",
        "wasm-bindgen",
        "web-sys",
    ] {
        assert!(
            !deps.lines().any(|l| l.trim_start().starts_with(name)),
            "the physics crate depends on {name}"
        );
    }
    let files = physics_src();
    assert!(files.len() >= 10, "found {} files", files.len());
    for (path, text) in files {
        let bad = uses(&text, &["formats", "studies", "app", "cli", "web"]);
        assert!(bad.is_empty(), "{path} reaches up: {bad:?}");
        assert!(
            !text.contains("egui") && !text.contains("wgpu") && !text.contains("wasm_bindgen"),
            "{path} uses a UI, GPU or web crate"
        );
    }
}

#[test]
fn formats_import_only_the_physics() {
    for (path, text) in src("formats") {
        let bad = uses(&text, &["studies", "app", "cli", "web"]);
        assert!(bad.is_empty(), "{path} reaches up: {bad:?}");
    }
    for (path, text) in src("studies") {
        let bad = uses(&text, &["app", "cli", "web"]);
        assert!(bad.is_empty(), "{path} reaches up: {bad:?}");
    }
}

#[test]
fn no_source_file_is_over_500_lines() {
    for (path, text) in sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
        .into_iter()
        .chain(physics_src())
    {
        let n = text.lines().count();
        assert!(n <= 500, "{path} has {n} lines");
    }
}

fn names_round_trip<T>()
where
    T: Named
        + std::fmt::Debug
        + serde::Serialize
        + serde::de::DeserializeOwned
        + std::str::FromStr<Err = tiltlab::physics::names::UnknownName>,
{
    for &v in T::ALL {
        assert_eq!(v.key().parse::<T>().unwrap(), v);
        assert_eq!(v.key().to_ascii_uppercase().parse::<T>().unwrap(), v);
        let json = serde_json::to_string(&v).unwrap();
        assert_eq!(json, format!("\"{}\"", v.key()));
        assert_eq!(serde_json::from_str::<T>(&json).unwrap(), v);
    }
    let e = "banana".parse::<T>().unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("unknown {} \"banana\" ({})", T::WHAT, known::<T>())
    );
    for &v in T::ALL {
        assert!(e.known.contains(v.key()));
    }
    let e = serde_json::from_str::<T>("\"banana\"")
        .unwrap_err()
        .to_string();
    assert!(e.contains(&known::<T>()), "{e}");
}

#[test]
fn every_named_enum_has_one_list_and_one_message() {
    names_round_trip::<Spin>();
    names_round_trip::<Preset>();
    names_round_trip::<Experiment>();
    names_round_trip::<Axis>();
    assert_eq!(known::<Preset>(), "normal, dihedral, vtail");
    assert_eq!(
        known::<Experiment>(),
        "hover, yaw, pitch, roll, disturbance"
    );
    assert_eq!(parse::<Preset>("V-Tail").unwrap(), Preset::VTail);
    // An overlong name is cut in the message.
    let e = "x".repeat(1000).parse::<Spin>().unwrap_err();
    assert!(e.to_string().len() < 100, "{e}");
}

#[test]
fn a_format_error_names_where() {
    let e = FormatError::cell("log.csv", 7, "pwm_2_us", "must be finite, got NaN");
    assert_eq!(
        e.to_string(),
        "log.csv: line 7: column `pwm_2_us`: must be finite, got NaN"
    );
    let e = FormatError::key("motors[1].tilt_deg[0]", "must be within +-89 deg, got 90")
        .in_file("s.toml");
    assert_eq!(
        e.to_string(),
        "s.toml: motors[1].tilt_deg[0]: must be within +-89 deg, got 90"
    );
    // A model refusal keeps its field as the key path.
    let e: FormatError = tiltlab::physics::error::positive("vehicle.mass_kg", 0.0)
        .unwrap_err()
        .into();
    assert_eq!(e.key.as_deref(), Some("vehicle.mass_kg"));
    assert!(e
        .to_string()
        .starts_with("vehicle.mass_kg: must be greater than zero"));
}

#[test]
fn sweeps_give_the_same_bits_on_any_number_of_threads() {
    let f = |i: usize| {
        // Enough floating point that a reordering would show.
        (0..200).fold(i as f64 * 0.1, |a, k| (a * 1.000_001 + k as f64).sin())
    };
    let one = tiltlab::studies::sweep::map_indexed(1000, 1, f);
    for threads in [0, 2, 3, 7] {
        let many = tiltlab::studies::sweep::map_indexed(1000, threads, f);
        assert_eq!(
            one.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            many.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            "{threads} threads"
        );
    }
    assert_eq!(one.len(), 1000);
    assert!(tiltlab::studies::sweep::map_indexed(0, 2, f).is_empty());
}
