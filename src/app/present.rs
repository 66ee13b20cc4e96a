//! Present mode: a second tab or window of the same browser follows the
//! first (for a projector while the teacher drives from a laptop). The
//! presenting tab sends a [`PresentFrame`] ten times a second over a
//! BroadcastChannel (web/tiltlab_page.js) once a follower has said hello;
//! the follower shows it: the same configuration, flight mode, flight (state,
//! time and motor speeds), camera, open sections and lesson step. A follower
//! does not fly on its own.

use serde::{Deserialize, Serialize};

use crate::app::config::LiveConfig;
use crate::app::error::AppError;
use crate::app::view::camera::OrbitCamera;
use crate::app::TiltlabApp;
use crate::physics::State;

/// One instant of the presenting tab.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresentFrame {
    pub config: LiveConfig,
    pub stabilised: bool,
    /// The open lesson and its step (0-based).
    pub lesson: Option<(String, usize)>,
    pub camera: OrbitCamera,
    pub open_sections: Vec<String>,
    /// The flight's time in steps.
    pub step_index: u64,
    pub position_nav_m: [f64; 3],
    pub velocity_nav_m_s: [f64; 3],
    /// `nav_from_body` as `[x, y, z, w]`.
    pub nav_from_body: [f64; 4],
    pub rate_body_rad_s: [f64; 3],
    pub motor_rpm: Vec<f64>,
}

impl TiltlabApp {
    /// What this tab sends its followers.
    pub fn present_frame(&self) -> PresentFrame {
        let s = self.live.state();
        PresentFrame {
            config: self.live.config.clone(),
            stabilised: self.live.stabilised(),
            lesson: self
                .lessons
                .open
                .map(|(l, step)| (self.lessons.all[l].id.clone(), step)),
            camera: self.camera,
            open_sections: self.sections.open_now(),
            step_index: self.live.main.step_index(),
            position_nav_m: s.position_nav_m.to_array(),
            velocity_nav_m_s: s.velocity_nav_m_s.to_array(),
            nav_from_body: s.nav_from_body.to_array(),
            rate_body_rad_s: s.rate_body_rad_s.to_array(),
            motor_rpm: self.live.motor_outputs().iter().map(|o| o.rpm).collect(),
        }
    }

    /// Shows the presenting tab's instant; this tab stops flying on its own.
    /// A frame the app refuses (a configuration it cannot fly, NaN) is an
    /// error naming the field, and the frame is not shown.
    pub fn follow(&mut self, f: PresentFrame) -> Result<(), AppError> {
        let finite = f
            .position_nav_m
            .iter()
            .chain(&f.velocity_nav_m_s)
            .chain(&f.nav_from_body)
            .chain(&f.rate_body_rad_s)
            .chain(&f.motor_rpm)
            .all(|x| x.is_finite());
        if !finite {
            return Err(AppError::field(
                "present frame",
                "a state value is not finite",
            ));
        }
        let q = f.nav_from_body;
        let q = glam::DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
        if !(q.length() > 0.5) {
            return Err(AppError::field(
                "present frame: nav_from_body",
                "not a rotation",
            ));
        }
        // Exactly the presenter's when it is a unit quaternion (it is, sent as is).
        let q = if (q.length() - 1.0).abs() > 1e-9 {
            q.normalize()
        } else {
            q
        };
        let state = State {
            position_nav_m: f.position_nav_m.into(),
            velocity_nav_m_s: f.velocity_nav_m_s.into(),
            nav_from_body: q,
            rate_body_rad_s: f.rate_body_rad_s.into(),
        };
        self.following = true;
        self.help.open = false;
        self.live.paused = true;
        if f.config != self.live.config {
            self.live.set_config(f.config)?;
        }
        if f.stabilised != self.live.stabilised() {
            self.live.set_stabilised(f.stabilised)?;
        }
        let here = self
            .lessons
            .open
            .map(|(l, s)| (self.lessons.all[l].id.clone(), s));
        if here != f.lesson {
            match &f.lesson {
                Some((id, step)) => {
                    self.lessons
                        .go(id, *step, &mut self.live, &mut self.sections)?
                }
                None => self.lessons.close(&mut self.sections),
            }
        }
        self.camera = f.camera;
        if self.sections.open_now() != f.open_sections {
            self.sections.set_open(&f.open_sections);
        }
        self.live.main.mirror(state, f.step_index, &f.motor_rpm);
        Ok(())
    }

    /// Whether this tab follows another (present mode).
    pub fn following(&self) -> bool {
        self.following
    }
}

/// A one-line banner over a follower's 3D view.
pub fn banner(painter: &egui::Painter, rect: egui::Rect) {
    painter.text(
        rect.center_top() + egui::vec2(0.0, 44.0),
        egui::Align2::CENTER_TOP,
        "present mode: following another tab of this browser (it drives; close this window to stop)",
        egui::FontId::proportional(14.0),
        egui::Color32::from_rgb(120, 200, 250),
    );
}
