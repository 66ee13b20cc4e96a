//! What a frame asks a rasteriser to fill (issue 13 part 5). On a machine
//! without a GPU (SwiftShader under headless Chromium, lavapipe natively) a
//! frame's time is mostly the fragments egui's triangles cover, so the
//! default window's tessellated frame is measured here: its triangles and the
//! pixels they cover, clipped to their clip rectangles, counted once per
//! triangle that covers them ("layers": 1.0 is every pixel of the window
//! filled once). Deterministic, so it can hold a budget that a frame-rate
//! benchmark cannot.

use egui::epaint::{ClippedPrimitive, Primitive};
use egui::{Pos2, Rect};

use crate::app_ui::harness;

/// One clip edge: how far inside it a point is, and where a segment crosses it.
type ClipEdge = (fn(Pos2, Rect) -> f32, fn(Pos2, Pos2, Rect) -> Pos2);

/// Area of the part of triangle `t` inside `clip` (Sutherland-Hodgman).
pub fn clipped_area(t: [Pos2; 3], clip: Rect) -> f32 {
    let mut poly: Vec<Pos2> = t.to_vec();
    let edges: [ClipEdge; 4] = [
        (|p, r| p.x - r.min.x, |a, b, r| cut_x(a, b, r.min.x)),
        (|p, r| r.max.x - p.x, |a, b, r| cut_x(a, b, r.max.x)),
        (|p, r| p.y - r.min.y, |a, b, r| cut_y(a, b, r.min.y)),
        (|p, r| r.max.y - p.y, |a, b, r| cut_y(a, b, r.max.y)),
    ];
    for (inside, cut) in edges {
        let mut out = Vec::with_capacity(poly.len() + 2);
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (ia, ib) = (inside(a, clip) >= 0.0, inside(b, clip) >= 0.0);
            if ia {
                out.push(a);
            }
            if ia != ib {
                out.push(cut(a, b, clip));
            }
        }
        poly = out;
        if poly.len() < 3 {
            return 0.0;
        }
    }
    let mut twice = 0.0;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        twice += a.x * b.y - b.x * a.y;
    }
    0.5 * twice.abs()
}

fn cut_x(a: Pos2, b: Pos2, x: f32) -> Pos2 {
    let s = (x - a.x) / (b.x - a.x);
    egui::pos2(x, a.y + s * (b.y - a.y))
}

fn cut_y(a: Pos2, b: Pos2, y: f32) -> Pos2 {
    let s = (y - a.y) / (b.y - a.y);
    egui::pos2(a.x + s * (b.x - a.x), y)
}

/// One frame's load on the rasteriser, per region of the window.
#[derive(Debug, Default)]
pub struct Fill {
    pub triangles: usize,
    /// Covered area in window areas.
    pub layers: f32,
    /// Covered area per region (menu, side panel, view, plots), each in
    /// that region's own areas.
    pub region_layers: [f32; 4],
    pub region_triangles: [usize; 4],
    pub callbacks: usize,
}

/// The fill of the tessellated frame `prims` in a window of `size` points,
/// split by the app's layout rectangles (CSS pixels, zoom 1).
pub fn fill(prims: &[ClippedPrimitive], size: egui::Vec2, layout: &tiltlab::app::Layout) -> Fill {
    let rect = |r: [f32; 4]| Rect::from_min_max(egui::pos2(r[0], r[1]), egui::pos2(r[2], r[3]));
    let side = rect(layout.side_panel);
    let view = rect(layout.view);
    let plots = rect(layout.plots);
    let menu = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(size.x, side.min.y));
    let regions = [menu, side, view, plots];
    let mut area = [0.0_f32; 4];
    let mut f = Fill::default();
    let mut total = 0.0;
    for p in prims {
        match &p.primitive {
            Primitive::Mesh(mesh) => {
                for tri in mesh.indices.chunks_exact(3) {
                    let t = [0, 1, 2].map(|k| mesh.vertices[tri[k] as usize].pos);
                    let a = clipped_area(t, p.clip_rect);
                    total += a;
                    let c = egui::pos2(
                        (t[0].x + t[1].x + t[2].x) / 3.0,
                        (t[0].y + t[1].y + t[2].y) / 3.0,
                    );
                    if let Some(k) = regions.iter().position(|r| r.contains(c)) {
                        area[k] += a;
                        f.region_triangles[k] += 1;
                    }
                    f.triangles += 1;
                }
            }
            Primitive::Callback(_) => f.callbacks += 1,
        }
    }
    f.layers = total / (size.x * size.y);
    for k in 0..4 {
        f.region_layers[k] = area[k] / regions[k].area().max(1.0);
    }
    f
}

#[test]
fn the_default_frame_fills_the_window_about_once() {
    let mut h = harness();
    h.state_mut().help.open = false;
    h.run_steps(4);
    // Some flight, so the plots have their lines.
    h.state_mut().live.step(4000);
    h.run_steps(4);
    let out = h.output().clone();
    let prims = h.ctx.tessellate(out.shapes, out.pixels_per_point);
    let f = fill(&prims, egui::vec2(1280.0, 800.0), &h.state().layout);
    eprintln!("{f:?}");
    assert_eq!(f.callbacks, 1, "the 3D view is one paint callback");
    // Measured at 8,570 triangles, 2,034 of them in the plots (a hover's
    // lines, each flat run one segment; 14,946 and 8,377 before that). Before
    // the plot lines were reduced to each pixel column's extremes the plots
    // alone tessellated to 27,997 triangles, which cost SwiftShader about
    // 20 ms a frame; these budgets leave room for a few more widgets, not
    // for a return to that.
    assert!(f.triangles < 11_000, "{} triangles: {f:?}", f.triangles);
    assert!(
        f.region_triangles[3] < 4_000,
        "plots: {} triangles: {f:?}",
        f.region_triangles[3]
    );
    // Nothing paints the window's background but the frame's clear
    // (`style::BACKGROUND`): no panel fill, no plot fill (egui_plot's
    // `show_background` off), and the 3D view has no background of its own.
    // 0.145 layers, from 1.34 with those fills (menu 1.08, side panel 1.25,
    // view 1.03, plots 1.79; 0.10, 0.26, 0.03 and 0.80 with the plots' fill
    // kept; then 0.10, 0.26, 0.03 and 0.21). The hairlines (grid lines,
    // separators) drawn as the pixels they show (`app::crisp`): 0.123 layers,
    // 0.08, 0.25, 0.03 and 0.15.
    assert!(f.layers < 0.3, "{} layers: {f:?}", f.layers);
    assert!(
        f.region_layers[3] < 0.18,
        "the plots' grid lines are feathered again: {f:?}"
    );
    // No region is painted over more than about half (a full-window layer
    // costs SwiftShader about 6 to 10 ms).
    for (k, l) in f.region_layers.iter().enumerate() {
        assert!(
            *l < 0.5,
            "region {k} ({}) has {l} layers: {f:?}",
            ["menu", "side", "view", "plots"][k]
        );
    }
}
