//! The orbit camera, in render coordinates.
//!
//! Render coordinates are right-handed and y-up: x east, y up, z south, so
//! that `render = (e, -d, -n)` for a navigation (NED) vector `(n, e, d)`.

use glam::{DVec3, Mat4, Vec2, Vec3};

/// Render coordinates of a navigation-frame (NED) vector.
pub fn render_from_nav(v_nav: DVec3) -> Vec3 {
    Vec3::new(v_nav.y as f32, -v_nav.z as f32, -v_nav.x as f32)
}

/// An orbit camera around a target point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrbitCamera {
    /// The point looked at, render coordinates, m.
    pub target: [f32; 3],
    /// Azimuth of the eye about the up axis, rad (0: behind the vehicle, looking north).
    pub yaw_rad: f32,
    /// Elevation of the eye, rad.
    pub pitch_rad: f32,
    pub distance_m: f32,
    pub fov_y_rad: f32,
    /// Keep the target on the vehicle.
    pub follow: bool,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: [0.0; 3],
            yaw_rad: 0.55,
            pitch_rad: 0.5,
            distance_m: 1.5,
            fov_y_rad: 45f32.to_radians(),
            follow: true,
        }
    }
}

impl OrbitCamera {
    /// Eye position, render coordinates.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vec3::from(self.target) + self.distance_m * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// Clip-from-world matrix for an aspect ratio (width / height), wgpu depth 0..1.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.eye(), Vec3::from(self.target), Vec3::Y);
        let proj = Mat4::perspective_rh(self.fov_y_rad, aspect.max(1e-3), 0.02, 500.0);
        proj * view
    }

    /// Orbits by a drag of `delta` points.
    pub fn orbit(&mut self, delta: Vec2) {
        self.yaw_rad -= delta.x * 0.008;
        self.pitch_rad = (self.pitch_rad + delta.y * 0.008).clamp(-1.45, 1.45);
    }

    /// Pans the target by a drag of `delta` points in a view `height` points tall.
    pub fn pan(&mut self, delta: Vec2, height: f32) {
        let eye = self.eye();
        let forward = (Vec3::from(self.target) - eye).normalize_or_zero();
        let right = forward.cross(Vec3::Y).normalize_or_zero();
        let up = right.cross(forward);
        let scale = 2.0 * self.distance_m * (self.fov_y_rad * 0.5).tan() / height.max(1.0);
        let t = Vec3::from(self.target) + (-delta.x * right + delta.y * up) * scale;
        self.target = t.into();
        self.follow = false;
    }

    /// Zooms by a factor (> 1 zooms in).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m / factor).clamp(0.2, 200.0);
        }
    }

    /// Projects a render-space point to pixel coordinates of a `size` viewport
    /// (origin top left); `None` behind the camera.
    pub fn project(&self, p: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.view_proj(size.x / size.y) * p.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x * 0.5 + 0.5) * size.x,
            (0.5 - ndc.y * 0.5) * size.y,
        ))
    }
}
