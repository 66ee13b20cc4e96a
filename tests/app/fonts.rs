//! The app's text font is egui's Ubuntu Light with its hinting programs
//! dropped (scripts/fonts.sh): it must cover exactly the characters of the
//! source font with the same advance widths, carry no TrueType hinting
//! tables, and cover every character the app's own texts use.

use std::collections::BTreeSet;

use egui::epaint::text::{Fonts, TextOptions};
use egui::{FontData, FontDefinitions, FontFamily, FontId};

const SHIPPED: &str = "assets/fonts/Ubuntu-Light-unhinted.ttf";
const SOURCE: &str = "assets/fonts/source/Ubuntu-Light.ttf";

fn read(path: &str) -> Vec<u8> {
    std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap()
}

/// The table tags of a TrueType file (its table directory: a 12-byte
/// header, then 16 bytes a table starting with the tag).
fn table_tags(ttf: &[u8]) -> BTreeSet<String> {
    let count = u16::from_be_bytes([ttf[4], ttf[5]]) as usize;
    (0..count)
        .map(|i| String::from_utf8_lossy(&ttf[12 + 16 * i..16 + 16 * i]).into_owned())
        .collect()
}

/// egui's fonts with only this one font.
fn fonts_of(bytes: Vec<u8>) -> Fonts {
    let mut defs = FontDefinitions::empty();
    defs.font_data
        .insert("f".into(), std::sync::Arc::new(FontData::from_owned(bytes)));
    defs.families
        .insert(FontFamily::Proportional, vec!["f".into()]);
    Fonts::new(TextOptions::default(), defs)
}

fn characters(fonts: &mut Fonts) -> BTreeSet<char> {
    fonts
        .with_pixels_per_point(1.0)
        .characters(&FontFamily::Proportional)
        .keys()
        .copied()
        .collect()
}

#[test]
fn shipped_font_has_every_glyph_and_width_of_the_source_and_no_hinting_programs() {
    let shipped = read(SHIPPED);
    let source = read(SOURCE);
    let tags = table_tags(&shipped);
    for kept in ["glyf", "cmap", "hmtx", "GPOS", "GSUB"] {
        assert!(
            tags.contains(kept),
            "{SHIPPED} lost its {kept} table: {tags:?}"
        );
    }
    for dropped in ["fpgm", "prep", "cvt ", "hdmx", "VDMX"] {
        assert!(
            !tags.contains(dropped),
            "{SHIPPED} still has the hinting table {dropped:?}"
        );
        assert!(
            table_tags(&source).contains(dropped),
            "{SOURCE} should be the hinted original (no {dropped:?})"
        );
    }
    assert!(
        shipped.len() * 2 < source.len(),
        "{} vs {} bytes",
        shipped.len(),
        source.len()
    );

    let mut a = fonts_of(source);
    let mut b = fonts_of(shipped);
    let chars = characters(&mut a);
    assert!(chars.len() > 1000, "{} characters", chars.len());
    assert_eq!(
        chars,
        characters(&mut b),
        "the two fonts cover different characters"
    );
    let id = FontId::proportional(14.0);
    let (mut va, mut vb) = (a.with_pixels_per_point(1.0), b.with_pixels_per_point(1.0));
    for c in chars {
        let (wa, wb) = (va.glyph_width(&id, c), vb.glyph_width(&id, c));
        assert_eq!(
            wa, wb,
            "{c:?} (U+{:04X}) is {wa} wide in the source, {wb} shipped",
            c as u32
        );
    }
}

/// Every non-ASCII character in the app's sources and lessons (labels, help,
/// units such as deg, superscripts, Greek symbols) has a glyph in the app's fonts.
#[test]
fn the_apps_fonts_cover_every_character_its_texts_use() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut used = BTreeSet::new();
    let mut dirs = vec![root.join("src/app"), root.join("assets/lessons")];
    let mut files = vec![root.join("src/studies/lessons.rs")];
    while let Some(dir) = dirs.pop() {
        for e in std::fs::read_dir(&dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p
                .extension()
                .is_some_and(|x| x == "rs" || x == "toml" || x == "md")
            {
                files.push(p);
            }
        }
    }
    for f in &files {
        used.extend(
            std::fs::read_to_string(f)
                .unwrap()
                .chars()
                .filter(|c| !c.is_ascii()),
        );
    }
    assert!(used.contains(&'°') && used.contains(&'β'), "{used:?}");
    let mut fonts = Fonts::new(TextOptions::default(), tiltlab::app::style::fonts());
    let mut view = fonts.with_pixels_per_point(1.0);
    let id = FontId::proportional(14.0);
    let missing: String = used.iter().filter(|&&c| !view.has_glyph(&id, c)).collect();
    assert!(
        missing.is_empty(),
        "no glyph for {missing:?} in the app's fonts"
    );
}
