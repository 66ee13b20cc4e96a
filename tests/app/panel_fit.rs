//! The side panel fits its width: with every section open, no row of it
//! reaches past the panel's right edge (where it would be clipped, or lie
//! under the scroll bar), at the panel's default width in the window sizes
//! the layout tests use. (At the 200-point minimum some rows of buttons and
//! grids still reach past it and scroll sideways.)

use egui_kittest::kittest::{by, NodeT, Queryable};
use tiltlab::app::sections::SECTIONS;
use tiltlab::studies::experiments::Experiment;

use crate::app_ui::harness;

/// Every node of the side panel that reaches past its right edge: (label,
/// role, rect); `used`: after a session's use (a large mixer request, a
/// compared preset, the validation example, a finished manoeuvre, bars by
/// motor, stabilised flight with large gains, a tilt sweep).
fn overflowing(width: f32, height: f32, used: bool) -> (f32, Vec<String>) {
    let mut h = harness();
    h.set_size(egui::vec2(width, height));
    h.state_mut().help.open = false;
    let all: Vec<String> = SECTIONS.iter().map(|s| (*s).to_owned()).collect();
    h.state_mut().sections.set_open(&all);
    h.run_steps(6);
    if used {
        h.state_mut().live.mixer.moment_body_n_m = [0.3209, -1.3196, 0.8123];
        h.state_mut().live.start_manoeuvre(Experiment::Yaw);
        h.state_mut().live.step(4500);
        h.state_mut().live.set_stabilised(true).unwrap();
        // Gains as large as a drag makes them.
        let mut g = h.state().live.gains.clone();
        g.rate_p_per_s = [1234.5, 1234.5, 1234.5];
        h.state_mut().live.set_gains(g).unwrap();
        use egui::accesskit::Role;
        for (role, label) in [
            (Role::Button, "Load the example"),
            (Role::CheckBox, "Dihedral"),
            (Role::Button, "by motor"),
            (Role::DisclosureTriangle, "Controller gains"),
            (Role::Button, "sweep V-tail 0..45°"),
        ] {
            h.get_by_role_and_label(role, label).click_accesskit();
            h.run_steps(2);
        }
        h.run_steps(4);
    }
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
        for used in [false, true] {
            let (panel_w, out) = overflowing(w, hgt, used);
            assert!(
                out.is_empty(),
                "window {w} x {hgt}, used {used}, panel {panel_w} wide: {out:#?}"
            );
        }
    }
}
