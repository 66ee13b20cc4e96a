//! The side panel's width as the user chose it, kept through changes of the
//! window's size and of the UI scale.
//!
//! egui keeps a panel's last width and clamps it to the panel's range: a
//! window made narrow (or a UI scale of 200 %, which halves the window in
//! points) clamps the panel, and the clamped width is then kept when the
//! window is wide again. The user's own width (the default, or the last one
//! they dragged the edge to) is remembered here and given back whenever the
//! range allows it again.

/// The side panel's width the user chose (points, egui's unit).
#[derive(Clone, Debug, Default)]
pub struct PanelWidth {
    /// The width the user chose: the first frame's, then each one they
    /// dragged the edge to.
    chosen_pt: Option<f32>,
    /// The last frame's range maximum and width, to tell a drag of the edge
    /// (same range, other width) from a clamp (other range).
    last: Option<(f32, f32)>,
}

impl PanelWidth {
    /// The exact width to show the panel at this frame, when the range
    /// changed and the user's width fits it better than the kept one does.
    pub fn restore(&self, range_max_pt: f32, range_min_pt: f32) -> Option<f32> {
        let (last_max, last_width) = self.last?;
        let chosen = self.chosen_pt?;
        let want = chosen.clamp(range_min_pt, range_max_pt);
        let changed = (range_max_pt - last_max).abs() > 0.5;
        (changed && (want - last_width).abs() > 0.5).then_some(want)
    }

    /// Notes the width the panel was shown at, with the range it had.
    pub fn shown(&mut self, range_max_pt: f32, width_pt: f32) {
        let same_range = self
            .last
            .is_some_and(|(max, _)| (max - range_max_pt).abs() <= 0.5);
        let moved = self
            .last
            .is_some_and(|(_, width)| (width - width_pt).abs() > 0.5);
        if self.chosen_pt.is_none() || (same_range && moved) {
            self.chosen_pt = Some(width_pt);
        }
        self.last = Some((range_max_pt, width_pt));
    }
}

#[cfg(test)]
mod tests {
    use super::PanelWidth;

    #[test]
    fn a_clamped_width_comes_back_when_the_window_is_wide_again() {
        let mut w = PanelWidth::default();
        // 960 px at 100 %: 310 (max 432).
        assert_eq!(w.restore(432.0, 200.0), None);
        w.shown(432.0, 310.0);
        w.shown(432.0, 310.0);
        // 200 %: 480 pt, max 216; egui clamps it itself.
        assert_eq!(w.restore(216.0, 200.0), Some(216.0));
        w.shown(216.0, 216.0);
        // Back at 100 %: the user's 310 again, not the clamped 216.
        assert_eq!(w.restore(432.0, 200.0), Some(310.0));
        w.shown(432.0, 310.0);
        assert_eq!(w.restore(432.0, 200.0), None);
    }

    #[test]
    fn a_drag_of_the_edge_is_the_new_choice() {
        let mut w = PanelWidth::default();
        w.shown(432.0, 310.0);
        w.shown(432.0, 380.0);
        w.shown(300.0, 300.0);
        assert_eq!(w.restore(432.0, 200.0), Some(380.0));
    }
}
