//! The recent frames' update + paint times, as egui's demo app keeps them,
//! and the rate frames are presented at.

use std::collections::VecDeque;

/// How many frames the figures cover.
const FRAMES_KEPT: usize = 600;

/// The presented rate is counted over the frames of the last this many seconds.
const FPS_WINDOW_S: f64 = 4.0;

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
    /// Frames presented per second over the last 4 s (0 before two frames).
    pub fps: f64,
}

/// The last [`FRAMES_KEPT`] frame times.
#[derive(Default)]
pub struct FrameHistory {
    frame_ms: VecDeque<f64>,
    /// When the frames of the last [`FPS_WINDOW_S`] started, s (egui's clock).
    starts_s: VecDeque<f64>,
}

impl FrameHistory {
    /// Adds one frame's update + paint time, ms.
    pub fn push(&mut self, ms: f64) {
        self.frame_ms.push_back(ms);
        while self.frame_ms.len() > FRAMES_KEPT {
            self.frame_ms.pop_front();
        }
    }

    /// Adds one frame's start time, s (egui's input time).
    pub fn push_start(&mut self, t_s: f64) {
        // A clock that is not finite or goes back starts the count again.
        if !t_s.is_finite() || self.starts_s.back().is_some_and(|&b| t_s < b) {
            self.starts_s.clear();
        }
        if !t_s.is_finite() {
            return;
        }
        self.starts_s.push_back(t_s);
        while self
            .starts_s
            .front()
            .is_some_and(|&f| t_s - f > FPS_WINDOW_S)
        {
            self.starts_s.pop_front();
        }
    }

    /// Frames per second over the kept start times.
    fn fps(&self) -> f64 {
        match (self.starts_s.front(), self.starts_s.back()) {
            (Some(&a), Some(&b)) if b > a => (self.starts_s.len() - 1) as f64 / (b - a),
            _ => 0.0,
        }
    }

    /// Median, p95 and max of the kept frames.
    pub fn stats(&self, frames_drawn: u64) -> FrameStats {
        let mut v: Vec<f64> = self.frame_ms.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        let Some(&max_ms) = v.last() else {
            return FrameStats {
                frames_drawn,
                fps: self.fps(),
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
            fps: self.fps(),
        }
    }
}
