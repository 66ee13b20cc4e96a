//! The 3D scene as plain geometry: triangles (lit) and lines (unlit) in
//! render coordinates, built from the physics state every frame. Nothing here
//! touches the GPU, so the geometry is tested as numbers.

use glam::{DVec3, Quat, Vec3};

use crate::app::view::camera::render_from_nav;
use crate::physics::{MotorOutput, Spin, State, Vehicle};

/// One vertex: position, normal (zero for unlit), linear RGBA colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 4],
}

/// Colours of the scene (linear RGB, as the shader writes them).
pub mod colors {
    pub const BODY: [f32; 4] = [0.20, 0.22, 0.26, 1.0];
    pub const ARM: [f32; 4] = [0.32, 0.34, 0.38, 1.0];
    /// Clockwise rotors: orange.
    pub const ROTOR_CW: [f32; 4] = [0.95, 0.45, 0.08, 1.0];
    /// Counter-clockwise rotors: teal.
    pub const ROTOR_CCW: [f32; 4] = [0.05, 0.60, 0.65, 1.0];
    /// Per-motor thrust arrows: yellow.
    pub const THRUST: [f32; 4] = [1.0, 0.85, 0.0, 1.0];
    /// The resultant force: magenta.
    pub const RESULTANT: [f32; 4] = [0.85, 0.10, 0.85, 1.0];
    /// Drag-torque vectors: light blue.
    pub const DRAG_TORQUE: [f32; 4] = [0.35, 0.65, 1.0, 1.0];
    pub const AXIS_X: [f32; 4] = [0.9, 0.1, 0.1, 1.0];
    pub const AXIS_Y: [f32; 4] = [0.1, 0.8, 0.1, 1.0];
    pub const AXIS_Z: [f32; 4] = [0.1, 0.3, 0.95, 1.0];
    pub const GRID: [f32; 4] = [0.45, 0.47, 0.5, 1.0];
    pub const TRAIL: [f32; 4] = [0.95, 0.95, 0.95, 1.0];
    /// The nose marker: red, ahead of the body.
    pub const NOSE: [f32; 4] = [0.95, 0.15, 0.15, 1.0];
}

/// What to draw, and the arrow scales.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SceneOptions {
    /// Arrow length per newton of thrust, m/N.
    pub thrust_scale_m_per_n: f32,
    /// Resultant-force arrow length per newton, m/N.
    pub resultant_scale_m_per_n: f32,
    /// Drag-torque arrow length per N m, m/(N m).
    pub torque_scale_m_per_n_m: f32,
    pub show_drag_torque: bool,
    /// Each motor's thrust as its lift (along up) and sideways parts.
    pub show_lift_split: bool,
    /// The moment parts about the centre of gravity, per mechanism and body axis.
    pub show_moment_parts: bool,
    /// Moment-part arrow length per N m, m/(N m).
    pub moment_scale_m_per_n_m: f32,
    /// The yaw ledger over the view: each motor's yaw by mechanism.
    pub show_yaw_ledger: bool,
    pub show_axes: bool,
    pub show_grid: bool,
    pub show_trail: bool,
    /// Compare mode: ghosts beside the vehicle (true) or where they fly (false).
    pub ghosts_side_by_side: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            thrust_scale_m_per_n: 0.06,
            resultant_scale_m_per_n: 0.025,
            torque_scale_m_per_n_m: 3.0,
            show_drag_torque: false,
            show_lift_split: false,
            show_moment_parts: false,
            moment_scale_m_per_n_m: 2.0,
            show_yaw_ledger: false,
            show_axes: true,
            show_grid: true,
            show_trail: true,
            ghosts_side_by_side: true,
        }
    }
}

/// Geometry of one frame.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub triangles: Vec<Vertex>,
    pub lines: Vec<Vertex>,
    /// Motor number labels: (render position, text).
    pub labels: Vec<(Vec3, String)>,
    /// Where each thrust arrow starts and ends (render coordinates), for tests and overlays.
    pub thrust_arrows: Vec<(Vec3, Vec3)>,
    /// Each motor's thrust split, when shown: (start, the lift arrow's tip,
    /// the sideways arrow's tip, which is the thrust arrow's tip).
    pub lift_arrows: Vec<(Vec3, Vec3, Vec3)>,
    /// The moment-part arrows, when shown: (name, start, tip).
    pub moment_arrows: Vec<(String, Vec3, Vec3)>,
}

/// The vehicle's pose in render coordinates.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    pub position: Vec3,
    /// Rotates body vectors (already in render axes) into render coordinates.
    rotation: Quat,
}

/// Render axes of a body (FRD) vector, before the attitude: x fwd -> -z, y right -> +x, z down -> -y.
fn render_axes(v_body: DVec3) -> Vec3 {
    render_from_nav(v_body)
}

impl Pose {
    pub fn from_state(s: &State) -> Self {
        // render_from_nav is a fixed rotation M, so world_from_body in render
        // axes is M q M^-1: conjugate the quaternion's vector part by M.
        let q = s.nav_from_body;
        let v = render_from_nav(DVec3::new(q.x, q.y, q.z));
        Self {
            position: render_from_nav(s.position_nav_m),
            rotation: Quat::from_xyzw(v.x, v.y, v.z, q.w as f32).normalize(),
        }
    }

    /// A body-frame point (m) in render coordinates.
    pub fn point(&self, p_body: DVec3) -> Vec3 {
        self.position + self.rotation * render_axes(p_body)
    }

    /// A body-frame direction in render coordinates.
    pub fn dir(&self, d_body: DVec3) -> Vec3 {
        self.rotation * render_axes(d_body)
    }
}

impl Mesh {
    fn tri(&mut self, a: Vec3, b: Vec3, c: Vec3, color: [f32; 4]) {
        let n = (b - a).cross(c - a).normalize_or_zero();
        let n = if n == Vec3::ZERO { Vec3::Y } else { n };
        for p in [a, b, c] {
            self.triangles.push(Vertex {
                position: p.into(),
                normal: n.into(),
                color,
            });
        }
    }

    fn quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, color: [f32; 4]) {
        self.tri(a, b, c, color);
        self.tri(a, c, d, color);
    }

    pub fn line(&mut self, a: Vec3, b: Vec3, color: [f32; 4]) {
        for p in [a, b] {
            self.lines.push(Vertex {
                position: p.into(),
                normal: [0.0; 3],
                color,
            });
        }
    }

    /// Two unit vectors perpendicular to `axis` and to each other.
    fn basis(axis: Vec3) -> (Vec3, Vec3) {
        let a = axis.normalize_or_zero();
        let helper = if a.y.abs() < 0.9 { Vec3::Y } else { Vec3::X };
        let u = a.cross(helper).normalize_or_zero();
        (u, a.cross(u))
    }

    /// A closed cylinder from `a` to `b`.
    pub fn cylinder(&mut self, a: Vec3, b: Vec3, radius: f32, segments: usize, color: [f32; 4]) {
        let (u, v) = Self::basis(b - a);
        let ring = |k: usize| {
            let t = k as f32 / segments as f32 * std::f32::consts::TAU;
            radius * (t.cos() * u + t.sin() * v)
        };
        for k in 0..segments {
            let (r0, r1) = (ring(k), ring(k + 1));
            self.quad(a + r0, a + r1, b + r1, b + r0, color);
            self.tri(a, a + r1, a + r0, color);
            self.tri(b, b + r0, b + r1, color);
        }
    }

    /// A cone with its base centred on `base` and its point at `tip`.
    pub fn cone(&mut self, base: Vec3, tip: Vec3, radius: f32, segments: usize, color: [f32; 4]) {
        let (u, v) = Self::basis(tip - base);
        for k in 0..segments {
            let t0 = k as f32 / segments as f32 * std::f32::consts::TAU;
            let t1 = (k + 1) as f32 / segments as f32 * std::f32::consts::TAU;
            let r0 = radius * (t0.cos() * u + t0.sin() * v);
            let r1 = radius * (t1.cos() * u + t1.sin() * v);
            self.tri(base + r0, base + r1, tip, color);
            self.tri(base, base + r1, base + r0, color);
        }
    }

    /// An arrow from `from` to `to`: shaft plus a head a fifth of the length (at most 6 cm).
    pub fn arrow(&mut self, from: Vec3, to: Vec3, radius: f32, color: [f32; 4]) {
        let len = (to - from).length();
        if !(len > 1e-4) {
            return;
        }
        let dir = (to - from) / len;
        let head = (0.25 * len).min(0.06);
        let neck = to - dir * head;
        self.cylinder(from, neck, radius, 10, color);
        self.cone(neck, to, radius * 2.6, 12, color);
    }

    /// A box with half extents `h` along the pose's body axes, centred on a body point.
    fn body_box(&mut self, pose: &Pose, centre_body: DVec3, h: DVec3, color: [f32; 4]) {
        let c = |sx: f64, sy: f64, sz: f64| {
            pose.point(centre_body + DVec3::new(sx * h.x, sy * h.y, sz * h.z))
        };
        let faces = [
            [
                c(1., -1., -1.),
                c(1., 1., -1.),
                c(1., 1., 1.),
                c(1., -1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(-1., -1., -1.),
                c(-1., -1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(-1., 1., -1.),
                c(1., 1., -1.),
                c(1., -1., -1.),
                c(-1., -1., -1.),
            ],
            [
                c(-1., -1., 1.),
                c(1., -1., 1.),
                c(1., 1., 1.),
                c(-1., 1., 1.),
            ],
            [
                c(-1., 1., 1.),
                c(1., 1., 1.),
                c(1., 1., -1.),
                c(-1., 1., -1.),
            ],
            [
                c(-1., -1., -1.),
                c(1., -1., -1.),
                c(1., -1., 1.),
                c(-1., -1., 1.),
            ],
        ];
        for [a, b, cc, d] in faces {
            self.quad(a, b, cc, d, color);
        }
    }
}

/// Builds the vehicle: body, arms, tilted rotor discs with spin marks,
/// thrust arrows, the resultant force, optional drag-torque vectors and axes.
pub fn add_vehicle(
    mesh: &mut Mesh,
    vehicle: &Vehicle,
    state: &State,
    outputs: &[MotorOutput],
    opts: &SceneOptions,
    ghost: Option<[f32; 4]>,
) {
    let pose = Pose::from_state(state);
    let tint = |c: [f32; 4]| ghost.unwrap_or(c);
    let ghost = ghost.is_some();
    mesh.body_box(
        &pose,
        DVec3::ZERO,
        DVec3::new(0.06, 0.04, 0.02),
        tint(colors::BODY),
    );
    let mut resultant = DVec3::ZERO;
    for (i, m) in vehicle.motors.iter().enumerate() {
        let hub = m.position_body_m;
        // Arm: a thin box from the centre to the hub.
        let mid = hub * 0.5;
        let len = hub.length();
        if len > 1e-6 {
            let along = hub / len;
            let side = DVec3::new(-along.y, along.x, 0.0);
            let c = |t: f64, s: f64, z: f64| {
                pose.point(mid + along * (t * len * 0.5) + side * s + DVec3::new(0.0, 0.0, z))
            };
            let (w, h) = (0.008, 0.006);
            let corners = [
                c(-1., -w, -h),
                c(1., -w, -h),
                c(1., w, -h),
                c(-1., w, -h),
                c(-1., -w, h),
                c(1., -w, h),
                c(1., w, h),
                c(-1., w, h),
            ];
            let idx = [
                [0, 1, 2, 3],
                [7, 6, 5, 4],
                [0, 4, 5, 1],
                [1, 5, 6, 2],
                [2, 6, 7, 3],
                [3, 7, 4, 0],
            ];
            for f in idx {
                mesh.quad(
                    corners[f[0]],
                    corners[f[1]],
                    corners[f[2]],
                    corners[f[3]],
                    tint(colors::ARM),
                );
            }
        }
        let d = m.thrust_dir_body();
        let hub_r = pose.point(hub);
        let axis_r = pose.dir(d);
        let disc_r = (0.5 * m.propeller.diameter_m) as f32;
        let rotor = match m.spin {
            Spin::Cw => colors::ROTOR_CW,
            Spin::Ccw => colors::ROTOR_CCW,
        };
        // Motor can and a thin disc, both along the tilted axis.
        mesh.cylinder(
            hub_r - axis_r * 0.02,
            hub_r + axis_r * 0.012,
            0.014,
            12,
            tint(colors::ARM),
        );
        let disc_c = disc_centre(&pose, m);
        let mut disc = rotor;
        disc[3] = 0.55;
        mesh.cylinder(disc_c, disc_c + axis_r * 0.003, disc_r, 32, tint(disc));
        // Spin mark: an arc with a head, turning the way the rotor turns seen
        // from above (along -d in the body is "down"; seen from the thrust side).
        let (u, v) = Mesh::basis(axis_r);
        let sign = match m.spin {
            Spin::Ccw => 1.0,
            Spin::Cw => -1.0,
        };
        // Counter-clockwise seen from above means positive rotation about the up axis (render +d).
        let r_arc = disc_r * 0.75;
        let lift = axis_r * 0.006;
        let pt = |t: f32| disc_c + lift + r_arc * (t.cos() * u + t.sin() * v);
        let n_seg = 16;
        for k in 0..n_seg {
            let t0 = sign * k as f32 / n_seg as f32 * 2.2;
            let t1 = sign * (k + 1) as f32 / n_seg as f32 * 2.2;
            mesh.line(pt(t0), pt(t1), tint(rotor));
        }
        let end = sign * 2.2;
        let tip = pt(end);
        let back = pt(end - sign * 0.25);
        let radial = (tip - disc_c - lift).normalize_or_zero() * 0.02;
        mesh.line(tip, back + radial, tint(rotor));
        mesh.line(tip, back - radial, tint(rotor));

        let thrust = outputs.get(i).map_or(0.0, |o| o.thrust_n);
        resultant += thrust * d;
        let from = disc_c;
        let to = from + axis_r * (thrust as f32 * opts.thrust_scale_m_per_n);
        if !ghost {
            mesh.arrow(from, to, 0.006, colors::THRUST);
            mesh.thrust_arrows.push((from, to));
            mesh.labels
                .push((hub_r + axis_r * -0.05, format!("M{}", i + 1)));
        }
        if opts.show_drag_torque && !ghost {
            // The drag-torque reaction on the body, -s Q d.
            let q = outputs.get(i).map_or(0.0, |o| o.torque_n_m);
            let t = -m.spin.sign() * q * d;
            let t_r = pose.dir(t) * opts.torque_scale_m_per_n_m;
            mesh.arrow(hub_r, hub_r + t_r, 0.004, colors::DRAG_TORQUE);
        }
    }
    let centre = pose.point(DVec3::ZERO);
    // The nose: a red cone ahead of the body along +x, on every vehicle
    // (a ghost's in its colour), so the front is never in doubt.
    let nose_from = pose.point(DVec3::new(0.035, 0.0, 0.0));
    let nose_to = pose.point(DVec3::new(0.085, 0.0, 0.0));
    mesh.arrow(nose_from, nose_to, 0.012, tint(colors::NOSE));
    if !ghost {
        if !opts.show_axes {
            // With the body axes on, "x fwd" names the front.
            mesh.labels
                .push((pose.point(DVec3::new(0.11, 0.0, -0.02)), "nose".to_owned()));
        }
        let f = pose.dir(resultant) * opts.resultant_scale_m_per_n;
        mesh.arrow(centre, centre + f, 0.008, colors::RESULTANT);
    }
    if opts.show_axes && !ghost {
        for (axis, color, name) in [
            (DVec3::X, colors::AXIS_X, "x fwd"),
            (DVec3::Y, colors::AXIS_Y, "y right"),
            (DVec3::Z, colors::AXIS_Z, "z down"),
        ] {
            let tip = centre + pose.dir(axis) * 0.12;
            mesh.arrow(centre, tip, 0.003, color);
            mesh.labels
                .push((centre + pose.dir(axis) * 0.15, name.to_owned()));
        }
    }
}

/// The centre of motor `m`'s rotor disc (where its thrust arrow starts), render coordinates.
pub fn disc_centre(pose: &Pose, m: &crate::physics::Motor) -> Vec3 {
    pose.point(m.position_body_m) + pose.dir(m.thrust_dir_body()) * 0.016
}

/// A square ground grid at nav z = 0 (render y = 0), `half` m each way, every `step` m,
/// centred on the nearest grid point below `around`.
pub fn add_grid(mesh: &mut Mesh, around: Vec3, half: f32, step: f32) {
    let cx = (around.x / step).round() * step;
    let cz = (around.z / step).round() * step;
    let n = (half / step).round() as i32;
    for k in -n..=n {
        let o = k as f32 * step;
        mesh.line(
            Vec3::new(cx + o, 0.0, cz - half),
            Vec3::new(cx + o, 0.0, cz + half),
            colors::GRID,
        );
        mesh.line(
            Vec3::new(cx - half, 0.0, cz + o),
            Vec3::new(cx + half, 0.0, cz + o),
            colors::GRID,
        );
    }
}

/// The flight path: consecutive nav positions joined by lines.
pub fn add_trail(mesh: &mut Mesh, points_nav: impl IntoIterator<Item = DVec3>) {
    let mut prev: Option<Vec3> = None;
    for p in points_nav {
        let r = render_from_nav(p);
        if let Some(q) = prev {
            mesh.line(q, r, colors::TRAIL);
        }
        prev = Some(r);
    }
}
