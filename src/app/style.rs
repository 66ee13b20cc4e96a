//! The app's look: one font, text sizes readable on a projector at 100 %.

use std::sync::Arc;

/// Fonts and text sizes for the whole app; no animations (the tests step frames).
pub fn apply(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Dark);
    ctx.set_fonts(fonts());
    let mut style = (*ctx.global_style()).clone();
    style.animation_time = 0.0;
    use egui::{FontFamily::Proportional, FontId, TextStyle};
    for (text_style, size) in [
        (TextStyle::Small, 11.5),
        (TextStyle::Body, 13.5),
        (TextStyle::Button, 13.5),
        (TextStyle::Heading, 19.0),
    ] {
        style
            .text_styles
            .insert(text_style, FontId::new(size, Proportional));
    }
    style.text_styles.insert(
        TextStyle::Monospace,
        FontId::new(12.5, egui::FontFamily::Monospace),
    );
    // Weak (explanatory) text a clear grey, not egui's 60 % of the text colour.
    style.visuals.weak_text_color = Some(egui::Color32::from_gray(175));
    style.visuals.panel_fill = BACKGROUND;
    ctx.set_global_style(style);
}

/// One text font (egui's Ubuntu Light with its TrueType hinting programs
/// dropped, `scripts/fonts.sh`: every glyph, metric and kerning pair kept,
/// egui's autohinter hints it) plus egui's small icon font. egui's full
/// default set adds emoji and monospace fonts worth about 1 MB to the web
/// download; the app needs neither.
pub fn fonts() -> egui::FontDefinitions {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "ubuntu-light".into(),
        Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/Ubuntu-Light-unhinted.ttf"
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

/// The window's one background colour: the panels', the 3D view's and the
/// plots'. eframe clears each frame to it ([`clear_color`]) and nothing
/// paints it again: on a machine without a GPU (SwiftShader, lavapipe) every
/// pixel a frame covers costs, and the 3D view's own background and the
/// plots' darker fill were 0.7 of the window (issue 13 part 5; docs/perf-notes.md).
pub const BACKGROUND: egui::Color32 = egui::Color32::from_rgb(24, 26, 32);

/// The frame of the menu bar, the side panel and the plots' panel: egui's
/// own, without its fill. The frame is cleared to the panels' colour
/// ([`clear_color`]) before egui draws, so a fill would paint the same pixels
/// again: on a machine without a GPU (SwiftShader, lavapipe) every pixel a
/// frame covers costs, and these fills were 0.6 of the window's area, each
/// pixel blended and textured (issue 13 part 5).
pub fn panel_frame(style: &egui::Style) -> egui::Frame {
    egui::Frame::side_top_panel(style).fill(egui::Color32::TRANSPARENT)
}

/// What eframe clears each frame to: the panels' fill ([`BACKGROUND`]), opaque.
pub fn clear_color(visuals: &egui::Visuals) -> [f32; 4] {
    visuals.panel_fill.to_opaque().to_normalized_gamma_f32()
}
