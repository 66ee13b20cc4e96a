//! Hairlines drawn as the pixels they show (issue 13 part 5).
//!
//! egui anti-aliases every stroke with a feathered edge: a horizontal or
//! vertical line one pixel wide becomes a strip three pixels wide with end
//! caps, whose outer vertices are transparent. egui snaps such a line's
//! centre to a pixel centre, so the neighbouring pixels' centres lie exactly
//! on the transparent edges: they are rasterised and blended with nothing.
//! On a GPU that costs nothing. On a software rasteriser (SwiftShader under
//! a browser without a GPU, lavapipe natively) a frame's time is mostly what
//! its small triangles cover, written or not, and the plots' grid lines and
//! the panels' separators were a third of the pixels egui asked for
//! (`tests/app/overdraw.rs`).
//!
//! [`hairlines_to_rects`] replaces each such line, after the frame's layout,
//! by the one-pixel-wide rectangle of exactly the pixels the feathered line
//! paints in full, in its colour. The picture is the same pixel for pixel
//! (`tests/app/crisp.rs` renders egui_plot grids, separators and hairlines
//! both ways at 100 % and 200 %); slanted lines, and lines that are not
//! exactly one pixel wide (a 1 pt line at 125 %), are left to egui.

use egui::emath::GuiRounding;
use egui::epaint::{ClippedShape, Color32, Mesh, Pos2, Rect, Shape, Stroke, WHITE_UV};

/// Replaces the hairlines of `layer` (see the module's text); returns how
/// many it replaced.
pub fn hairlines_to_rects(ctx: &egui::Context, layer: egui::LayerId) -> usize {
    let ppp = ctx.pixels_per_point();
    let options = ctx.tessellation_options(|o| *o);
    if !options.feathering
        || options.feathering_size_in_pixels != 1.0
        || !options.round_line_segments_to_pixels
    {
        return 0;
    }
    let mut replaced = 0;
    ctx.graphics_mut(|g| {
        let Some(list) = g.get_mut(layer) else {
            return;
        };
        for i in 0..list.next_idx().0 {
            list.mutate_shape(egui::layers::ShapeIdx(i), |c: &mut ClippedShape| {
                replaced += replace(&mut c.shape, ppp);
            });
        }
    });
    replaced
}

fn replace(shape: &mut Shape, ppp: f32) -> usize {
    match shape {
        Shape::Vec(shapes) => shapes.iter_mut().map(|s| replace(s, ppp)).sum(),
        Shape::LineSegment { points, stroke } => match hairline_rect(*points, *stroke, ppp) {
            Some(rect) => {
                let mut mesh = Mesh::default();
                mesh.add_colored_rect(rect, stroke.color);
                debug_assert!(mesh.vertices.iter().all(|v| v.uv == WHITE_UV));
                *shape = Shape::Mesh(mesh.into());
                1
            }
            None => 0,
        },
        _ => 0,
    }
}

/// The rectangle (points) of the pixels that egui's tessellator paints in
/// full for the line segment `points`, when that is all it paints: a
/// horizontal or vertical line exactly one pixel wide, in one colour. Its
/// rounding is the tessellator's (`Tessellator::tessellate_line_segment`
/// with one pixel of feathering): the centre to a pixel centre, each end a
/// quarter pixel inwards and then to a pixel centre; the strip runs between
/// the two end centres, and its caps fade to nothing within a pixel beyond
/// them, so the pixels painted are those whose centres lie from one end to
/// the other.
fn hairline_rect(points: [Pos2; 2], stroke: Stroke, ppp: f32) -> Option<Rect> {
    if stroke.width * ppp != 1.0 || stroke.color == Color32::TRANSPARENT {
        return None;
    }
    let [a, b] = points;
    if !(a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite()) {
        return None;
    }
    let vertical = a.x == b.x && a.y != b.y;
    let horizontal = a.y == b.y && a.x != b.x;
    if !(vertical || horizontal) {
        return None;
    }
    // Across and along the line: x and y for a vertical one, y and x for a
    // horizontal one.
    let turn = |p: Pos2| if vertical { p } else { egui::pos2(p.y, p.x) };
    let [a, b] = points.map(turn);
    let mut across = a.x;
    stroke.round_center_to_pixel(ppp, &mut across);
    let (quarter, half) = (0.25 / ppp, 0.5 / ppp);
    let start = (a.y.min(b.y) + quarter).round_to_pixel_center(ppp);
    let end = (a.y.max(b.y) - quarter).round_to_pixel_center(ppp);
    if start >= end {
        return None;
    }
    let min = turn(egui::pos2(across - half, start - half));
    let max = turn(egui::pos2(across + half, end + half));
    Some(Rect::from_min_max(min, max))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Rect {
        Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1))
    }

    #[test]
    fn a_vertical_hairline_is_its_pixel_column_from_end_centre_to_end_centre() {
        let s = Stroke::new(1.0, Color32::WHITE);
        let r = hairline_rect([egui::pos2(10.3, 2.0), egui::pos2(10.3, 7.9)], s, 1.0).unwrap();
        // Centre 10.5; ends 2.25 -> 2.5 and 7.65 -> 7.5: rows 2 to 7.
        assert_eq!(r, rect(10.0, 2.0, 11.0, 8.0));
        // Reversed ends give the same pixels.
        let back = hairline_rect([egui::pos2(10.3, 7.9), egui::pos2(10.3, 2.0)], s, 1.0);
        assert_eq!(back, Some(r));
    }

    #[test]
    fn a_horizontal_hairline_is_its_pixel_row() {
        let s = Stroke::new(1.0, Color32::WHITE);
        let r = hairline_rect([egui::pos2(30.9, 4.6), egui::pos2(3.0, 4.6)], s, 1.0).unwrap();
        // Centre 4.5; ends 3.25 -> 3.5 and 30.65 -> 30.5: columns 3 to 30.
        assert_eq!(r, rect(3.0, 4.0, 31.0, 5.0));
        // At 200 %, half a point wide: one pixel, ends a quarter pixel in.
        let thin = Stroke::new(0.5, Color32::WHITE);
        let r = hairline_rect([egui::pos2(3.0, 4.6), egui::pos2(30.9, 4.6)], thin, 2.0).unwrap();
        assert_eq!(r, rect(3.0, 4.5, 31.0, 5.0));
        // Shorter than a pixel once its ends are rounded: left to egui.
        assert!(hairline_rect([egui::pos2(1.0, 4.6), egui::pos2(1.1, 4.6)], s, 1.0).is_none());
    }

    #[test]
    fn only_one_pixel_wide_axis_lines_are_replaced() {
        let one = Stroke::new(1.0, Color32::WHITE);
        let (p, q) = (egui::pos2(1.0, 1.0), egui::pos2(40.0, 1.0));
        assert!(hairline_rect([p, q], one, 1.0).is_some());
        assert!(
            hairline_rect([p, egui::pos2(40.0, 2.0)], one, 1.0).is_none(),
            "slanted"
        );
        assert!(hairline_rect([p, q], Stroke::new(1.5, Color32::WHITE), 1.0).is_none());
        assert!(
            hairline_rect([p, q], one, 1.25).is_none(),
            "1.25 px at 125 %"
        );
        assert!(hairline_rect([p, q], Stroke::new(0.5, Color32::WHITE), 2.0).is_some());
        assert!(hairline_rect([p, p], one, 1.0).is_none(), "a point");
        assert!(hairline_rect([p, q], Stroke::new(1.0, Color32::TRANSPARENT), 1.0).is_none());
        let nan = egui::pos2(f32::NAN, 1.0);
        assert!(hairline_rect([nan, q], one, 1.0).is_none());
    }
}
