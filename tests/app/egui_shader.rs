//! egui's fragment shader as Tiltlab's patched egui-wgpu compiles it
//! (vendor/egui-wgpu/PATCH.md): without kittest's predictable filtering the
//! shader has only the hardware sample (no uniform branch into four
//! `textureLoad`s, which software rasterisers run for every fragment), it
//! validates, and it draws what egui's own shader draws.

use eframe::egui_wgpu::{self, RendererOptions};

use crate::gpu;

fn validate(src: &str) {
    let module =
        naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(src)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap();
}

#[test]
fn the_app_shader_samples_with_the_hardware_only() {
    let app = egui_wgpu::shader_source(&RendererOptions::default());
    let kittest = egui_wgpu::shader_source(&RendererOptions::PREDICTABLE);
    validate(&app);
    validate(&kittest);
    assert!(!app.contains("textureLoad"), "{app}");
    assert!(
        kittest.contains("textureLoad"),
        "kittest keeps egui's own shader"
    );
    // Only the sampling function differs: both entry points and the dithering stay.
    for s in [
        "fn fs_main_linear_framebuffer",
        "fn fs_main_gamma_framebuffer",
        "dither_interleaved(",
        "textureSample(r_tex_color",
    ] {
        assert!(app.contains(s), "{s}");
    }
    assert!(app.len() < kittest.len());
}

/// A frame with text, filled and stroked shapes and a linearly filtered
/// image drawn at a fractional scale, through a renderer with `options`.
fn draw(options: RendererOptions) -> gpu::Image {
    let ctx = egui::Context::default();
    let (w, h) = (320_u32, 200_u32);
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(w as f32, h as f32),
        )),
        ..Default::default()
    };
    let image = egui::ColorImage::new(
        [8, 8],
        (0..64_u8)
            .map(|i| egui::Color32::from_gray(i * 4))
            .collect(),
    );
    let mut texture = None;
    let out = ctx.run_ui(input, |ui| {
        let tex = texture.get_or_insert_with(|| {
            ui.ctx()
                .load_texture("ramp", image.clone(), egui::TextureOptions::LINEAR)
        });
        ui.heading("Tilt the motors");
        ui.label("M1 βx° 12.5, thrust 3.21 N");
        ui.add(egui::Image::new((tex.id(), egui::vec2(97.0, 61.0))));
        ui.painter().circle_filled(
            egui::pos2(250.0, 60.0),
            23.5,
            egui::Color32::from_rgb(200, 120, 40),
        );
        ui.painter().line_segment(
            [egui::pos2(200.0, 150.0), egui::pos2(310.0, 190.0)],
            egui::Stroke::new(1.5, egui::Color32::LIGHT_BLUE),
        );
    });
    let mut out = out;
    let prims = ctx.tessellate(std::mem::take(&mut out.shapes), out.pixels_per_point);
    gpu::render_egui(
        &prims,
        &mut out.textures_delta,
        out.pixels_per_point,
        (w, h),
        options,
    )
}

#[test]
fn the_app_shader_draws_what_egui_shader_draws() {
    let app = draw(RendererOptions {
        dithering: false,
        ..RendererOptions::default()
    });
    let kittest = draw(RendererOptions::PREDICTABLE);
    let bg = app.px(0, 199);
    let drawn = app
        .rgba
        .chunks_exact(4)
        .filter(|p| p[..3] != bg[..3])
        .count();
    assert!(
        drawn > 3000,
        "the frame shows text, image and shapes: {drawn} pixels"
    );
    let (mut max, mut sum) = (0_i32, 0_i64);
    for (a, b) in app.rgba.iter().zip(&kittest.rgba) {
        let d = (i32::from(*a) - i32::from(*b)).abs();
        max = max.max(d);
        sum += i64::from(d);
    }
    let mean = sum as f64 / app.rgba.len() as f64;
    // Hardware and manual bilinear filtering round differently, nothing more.
    assert!(max <= 8 && mean < 0.05, "max {max}, mean {mean}");
}
