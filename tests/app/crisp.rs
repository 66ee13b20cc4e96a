//! The hairlines egui would feather, drawn as the pixels they show
//! (`tiltlab::app::crisp`): the picture stays the same pixel for pixel, with
//! fewer pixels covered (issue 13 part 5).

use eframe::egui_wgpu::RendererOptions;
use egui::epaint::{ClippedPrimitive, Primitive};

use tiltlab::app::crisp::hairlines_to_rects;

use crate::gpu;

/// A frame of an egui_plot grid, separators and hairlines at fractional
/// positions, both ways round, in colours with alpha; no panel fills, so
/// that what it covers is mostly lines. `crisp`: with the hairlines replaced.
fn frame(ppp: f32, crisp: bool) -> (Vec<ClippedPrimitive>, egui::FullOutput, usize) {
    let ctx = egui::Context::default();
    ctx.set_pixels_per_point(ppp);
    let (w, h) = (400.0 / ppp, 300.0 / ppp);
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(w, h),
        )),
        ..Default::default()
    };
    let mut replaced = 0;
    let mut run = |input: egui::RawInput| {
        ctx.run_ui(input, |ui| {
            egui::Panel::left("side")
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    ui.label("Tilts");
                    ui.separator();
                    ui.label("Speeds");
                    ui.separator();
                    let p = ui.painter();
                    let mut x = 3.37_f32;
                    for k in 0..24_u8 {
                        let f = f32::from(k);
                        let c = egui::Color32::from_rgba_unmultiplied(200, 150 + k, 90, 40 + 9 * k);
                        let width = 1.0 / ppp;
                        x += 1.73 + 0.11 * f;
                        let (a, b) = (
                            egui::pos2(x, 60.0 + 0.37 * f),
                            egui::pos2(x, 120.2 - 0.61 * f),
                        );
                        let (a, b) = if k % 2 == 0 { (a, b) } else { (b, a) };
                        p.line_segment([a, b], egui::Stroke::new(width, c));
                        let y = 125.0 + 2.29 * f;
                        p.line_segment(
                            [egui::pos2(2.6 + 0.3 * f, y), egui::pos2(90.3 - 0.7 * f, y)],
                            egui::Stroke::new(width, c),
                        );
                    }
                });
            egui::CentralPanel::no_frame().show(ui, |ui| {
                egui_plot::Plot::new("grid")
                    .show_background(false)
                    .height(0.9 * ui.available_height())
                    .show(ui, |plot| {
                        let points: Vec<[f64; 2]> = (0..200)
                            .map(|i| {
                                let t = f64::from(i) * 0.013;
                                [t, (3.1 * t).sin() * 1.7]
                            })
                            .collect();
                        plot.line(egui_plot::Line::new("a line", points));
                    });
            });
            if crisp {
                replaced = hairlines_to_rects(ui.ctx(), egui::LayerId::background());
            }
        })
    };
    // Twice: the plot's bounds settle on the second frame.
    let mut first = run(input.clone());
    let mut out = run(input);
    // The font atlas came with the first frame.
    for (id, mut deltas) in std::mem::take(&mut first.textures_delta.set) {
        let later = out.textures_delta.set.remove(&id).unwrap_or_default();
        deltas.extend(later);
        out.textures_delta.set.insert(id, deltas);
    }
    first.textures_delta.clear();
    let prims = ctx.tessellate(std::mem::take(&mut out.shapes), out.pixels_per_point);
    (prims, out, replaced)
}

fn render(prims: &[ClippedPrimitive], out: &mut egui::FullOutput) -> gpu::Image {
    let options = RendererOptions::default();
    let ppp = out.pixels_per_point;
    gpu::render_egui(prims, &mut out.textures_delta, ppp, (400, 300), options)
}

/// Pixels the triangles of `prims` cover, clipped, counted once per triangle.
fn covered(prims: &[ClippedPrimitive]) -> f32 {
    let mut total = 0.0;
    for p in prims {
        if let Primitive::Mesh(m) = &p.primitive {
            for t in m.indices.chunks_exact(3) {
                let v = [0, 1, 2].map(|k| m.vertices[t[k] as usize].pos);
                total += crate::overdraw::clipped_area(v, p.clip_rect);
            }
        }
    }
    total
}

#[test]
fn hairlines_as_rectangles_draw_the_same_pixels() {
    for ppp in [1.0, 2.0] {
        let (feathered, mut out_a, none) = frame(ppp, false);
        let (crisp, mut out_b, replaced) = frame(ppp, true);
        assert_eq!(none, 0);
        // 48 painter hairlines, two separators and the plot's grid lines.
        // The 48 painter hairlines; at 100 % also the separators and the
        // plot's grid lines (one point wide, so two pixels at 200 %: left to egui).
        let want = if ppp == 1.0 { 51 } else { 48 };
        assert!(replaced >= want, "{ppp}: {replaced} replaced");
        let a = render(&feathered, &mut out_a);
        let b = render(&crisp, &mut out_b);
        let bg = a.px(399, 299);
        let drawn = a.rgba.chunks_exact(4).filter(|p| p[..3] != bg[..3]).count();
        assert!(drawn > 5000, "{ppp}: the frame shows lines: {drawn} pixels");
        let differ = a
            .rgba
            .chunks_exact(4)
            .zip(b.rgba.chunks_exact(4))
            .filter(|(p, q)| p != q)
            .count();
        if differ != 0 {
            let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
            a.save(&dir.join(format!("crisp-feathered-{ppp}.png")));
            b.save(&dir.join(format!("crisp-rects-{ppp}.png")));
        }
        assert_eq!(differ, 0, "{ppp}: {differ} pixels differ");
        let (before, after) = (covered(&feathered), covered(&crisp));
        assert!(
            after < 0.8 * before,
            "{ppp}: covered {before} px before, {after} after"
        );
        eprintln!("ppp {ppp}: {replaced} hairlines, covered {before:.0} -> {after:.0} px");
    }
}
