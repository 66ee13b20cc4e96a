//! The recent frames' update + paint times, as egui's demo app keeps them.

use std::collections::VecDeque;

/// How many frames the figures cover.
const FRAMES_KEPT: usize = 600;

/// Frame-time figures (update plus paint), ms: `window.tiltlab.frameStats()`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct FrameStats {
    /// Frames the figures cover (the last 600 at most).
    pub frames: usize,
    pub median_ms: f64,
    pub p95_ms: f64,
    pub max_ms: f64,
    /// Frames drawn since the start.
    pub frames_drawn: u64,
}

/// The last [`FRAMES_KEPT`] frame times.
#[derive(Default)]
pub struct FrameHistory {
    frame_ms: VecDeque<f64>,
}

impl FrameHistory {
    /// Adds one frame's update + paint time, ms.
    pub fn push(&mut self, ms: f64) {
        self.frame_ms.push_back(ms);
        while self.frame_ms.len() > FRAMES_KEPT {
            self.frame_ms.pop_front();
        }
    }

    /// Median, p95 and max of the kept frames.
    pub fn stats(&self, frames_drawn: u64) -> FrameStats {
        let mut v: Vec<f64> = self.frame_ms.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        let Some(&max_ms) = v.last() else {
            return FrameStats {
                frames_drawn,
                ..FrameStats::default()
            };
        };
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        FrameStats {
            frames: v.len(),
            median_ms: q(0.5),
            p95_ms: q(0.95),
            max_ms,
            frames_drawn,
        }
    }
}
