//! The Tiltlab app in a native window.

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Tiltlab")
            .with_inner_size([1280.0, 800.0]),
        depth_buffer: 32,
        ..Default::default()
    };
    eframe::run_native(
        "Tiltlab",
        options,
        Box::new(|cc| {
            Ok(Box::new(tiltlab::app::TiltlabApp::new(
                cc,
                tiltlab::app::AppOptions::default(),
            )))
        }),
    )
}
