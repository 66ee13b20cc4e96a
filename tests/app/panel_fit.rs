//! The side panel fits its width: with every section open, no row of it
//! reaches past the panel's right edge (where it would be clipped, or lie
//! under the scroll bar), at the panel's default width in the window sizes
//! the layout tests use. (At the 200-point minimum some rows of buttons and
//! grids still reach past it and scroll sideways.)

use egui_kittest::kittest::{by, NodeT, Queryable};
use tiltlab::app::sections::SECTIONS;

use crate::app_ui::harness;

/// Every node of the side panel that reaches past its right edge: (label, role, rect).
fn overflowing(width: f32, height: f32) -> (f32, Vec<String>) {
    let mut h = harness();
    h.set_size(egui::vec2(width, height));
    h.state_mut().help.open = false;
    let all: Vec<String> = SECTIONS.iter().map(|s| (*s).to_owned()).collect();
    h.state_mut().sections.set_open(&all);
    h.run_steps(6);
    let panel = h.state().layout.side_panel;
    let (left, right) = (panel[0], panel[2]);
    let mut out = Vec::new();
    for node in h.query_all(by().predicate(|_| true)) {
        let Some(b) = node.accesskit_node().bounding_box() else {
            continue;
        };
        let r = egui::Rect::from_min_max(
            egui::pos2(b.x0 as f32, b.y0 as f32),
            egui::pos2(b.x1 as f32, b.y1 as f32),
        );
        // Nodes that start in the panel (the panel and its scroll area end
        // at its edge; its resize handle lies across it).
        if node.accesskit_node().role() == egui::accesskit::Role::Splitter {
            continue;
        }
        if r.min.x >= left + 1.0
            && r.min.x < right - 1.0
            && r.max.x > right + 0.5
            && r.width() < right - left
        {
            out.push(format!(
                "{:?} {:?} [{:.0}, {:.0}]",
                node.accesskit_node()
                    .label()
                    .or(node.accesskit_node().value()),
                node.accesskit_node().role(),
                r.min.x,
                r.max.x
            ));
        }
    }
    (right - left, out)
}

#[test]
fn no_row_of_the_side_panel_reaches_past_its_edge() {
    for (w, hgt) in [(1280.0, 800.0), (1024.0, 768.0), (960.0, 640.0)] {
        let (panel_w, out) = overflowing(w, hgt);
        assert!(
            out.is_empty(),
            "window {w} x {hgt}, panel {panel_w} wide: {out:#?}"
        );
    }
}
