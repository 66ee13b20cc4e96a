//! One vehicle's RK4 step with x, y and z side by side in one vector of four
//! f64 (the fourth unused, or a quaternion's w), and the motors' advance
//! ratios four motors side by side: the step [`crate::kernel`] takes for
//! one vehicle, in fewer instructions.
//!
//! Every number is found by the same operations, on the same operands, in
//! the same order as [`crate::kernel`] finds it for `f64` (each function
//! below names the one it follows), so a step here gives the bits of the
//! kernel's step, on every machine (`fused_tests.rs`, and the byte-for-byte
//! replay logs). Only the layout differs: `(x, y, z)` in lanes 0 to 2, so
//! that `a + b` of two vectors is one instruction instead of three. Where
//! the kernel subtracts, the lanes may add the negated product instead: in
//! IEEE arithmetic `a - b` is `a + (-b)` and `-(a b)` is `(-a) b`, exactly.
//!
//! The vectors are [`crate::pack`]'s: AVX's 256-bit registers where the
//! CPU has AVX2, else four f64 in an array.
//!
//! The step holds only where the kernel's step would use the fused map at
//! all four stages (every motor's J on its piece). Where any stage finds a
//! J off its piece, [`step`] returns `None` and the simulator takes the
//! step by the kernel (which moves the pieces): the same result as if this
//! path did not exist.

use glam::{DQuat, DVec3};

use crate::dynamics::State;
use crate::kernel::{Body, MotorMap, MotorSum};
use crate::lanes::{Lanes, V3};
use crate::pack::Pack;

/// Four f64 as stored: a vector's x, y, z (and an unused 0), a
/// quaternion's x, y, z, w, or four motors' numbers.
type P = Lanes<4>;

/// Motors whose J one vector holds.
const MOTORS_PER_CHUNK: usize = 4;

/// `Q4::norm2`: `((x x + y y) + z z) + w w`.
#[inline(always)]
fn norm2([x, y, z, w]: [f64; 4]) -> f64 {
    (x * x) + (y * y) + (z * z) + (w * w)
}

#[inline(always)]
fn from_v3(v: V3<f64>) -> P {
    Lanes([v.x, v.y, v.z, 0.0])
}

/// The motors' fused map ([`crate::fused::FusedMotors`]) laid out for
/// [`step`]: the terms of J four motors side by side, each motor's wrench
/// per unit J and the constant part with x, y and z side by side.
#[derive(Clone, Debug)]
pub(crate) struct PackedMotors {
    chunks: Vec<Chunk>,
    force0_body_n: P,
    moment0_body_n_m: P,
    momentum_body: P,
}

/// Up to four motors.
#[derive(Clone, Debug)]
struct Chunk {
    /// Their J's terms and pieces, a lane per motor (a missing motor's lanes
    /// are zero: its J is then 0, on a piece from 0 to 0). The fields per
    /// unit J are not used (`per_j` holds them, x, y and z side by side).
    map: MotorMap<P>,
    /// Each motor's force and moment per unit J.
    per_j: [(P, P); MOTORS_PER_CHUNK],
    /// How many of the four lanes are motors.
    len: usize,
    /// Whether every motor's piece lies between its floor and ceiling, so
    /// that a J on its piece is its own clamp.
    interior: bool,
}

impl Default for PackedMotors {
    fn default() -> Self {
        let zero = Lanes([0.0; 4]);
        Self {
            chunks: Vec::new(),
            force0_body_n: zero,
            moment0_body_n_m: zero,
            momentum_body: zero,
        }
    }
}

impl PackedMotors {
    /// The layout of a fused map's motors and sum.
    pub(crate) fn rebuild(&mut self, motors: &[MotorMap<f64>], sum: &MotorSum<f64>) {
        self.chunks.clear();
        let zero = Lanes([0.0; 4]);
        for group in motors.chunks(MOTORS_PER_CHUNK) {
            let mut c = Chunk {
                map: MotorMap::zero(zero),
                per_j: [(zero, zero); MOTORS_PER_CHUNK],
                len: group.len(),
                interior: group
                    .iter()
                    .all(|m| m.j_lo >= m.j_floor && m.j_hi <= m.j_ceil),
            };
            for (l, m) in group.iter().enumerate() {
                c.map.put_lane(l, m);
                c.per_j[l] = (from_v3(m.force_per_j_n), from_v3(m.moment_per_j_n_m));
            }
            self.chunks.push(c);
        }
        self.force0_body_n = from_v3(sum.force0_body_n);
        self.moment0_body_n_m = from_v3(sum.moment0_body_n_m);
        self.momentum_body = from_v3(sum.momentum_body);
    }
}

/// A state with each vector in one vector of four.
#[derive(Clone, Copy)]
struct PState<V> {
    position: V,
    velocity: V,
    attitude: V,
    rate: V,
}

/// Its time derivative.
#[derive(Clone, Copy)]
struct PDeriv<V> {
    d_position: V,
    d_velocity: V,
    d_attitude: V,
    d_rate: V,
}

/// The body's constants.
struct PBody<V> {
    inv_mass_per_kg: f64,
    inertia_kg_m2: V,
    inv_inertia: V,
    gravity_nav_m_s2: V,
    wind_nav_m_s: V,
    drag_linear: f64,
    drag_quadratic: f64,
}

/// [`crate::kernel::Rotation`]: the rows and columns of `|q|^2 R(q / |q|)`
/// (`M3::from_quat_homogeneous`) and `1 / |q|^2`.
struct PRotation<V> {
    /// Columns of the homogeneous `nav_from_body` matrix.
    cols: [V; 3],
    /// Its rows (the columns of `body_from_nav`).
    rows: [V; 3],
    inv_norm2: f64,
}

impl<V: Copy> PRotation<V> {
    #[inline(always)]
    fn body_from_nav<K: Pack<V = V>>(k: K, q: V) -> Self {
        let [x, y, z, w] = k.get(q);
        // `Q4::norm2`, then `M3::from_quat_homogeneous`'s products and sums,
        // three at a time.
        let n2 = norm2([x, y, z, w]);
        let q2 = k.add(q, q);
        let [_, y2, z2, _] = k.get(q2);
        let [xx, yy, zz, _] = k.get(k.mul(q, q2));
        let cross = k.mul(k.set([x, x, y, 0.0]), k.set([y2, z2, z2, 0.0]));
        let wq = k.get(k.mul(k.lane::<3>(q), q2));
        let wq = k.set([wq[2], wq[1], wq[0], 0.0]);
        // (xy + wz, xz + wy, yz + wx) and (xy - wz, xz - wy, yz - wx).
        let [p0, p1, p2, _] = k.get(k.add(cross, wq));
        let [m0, m1, m2, _] = k.get(k.sub(cross, wq));
        let diag = k.add(k.set([yy, xx, xx, 0.0]), k.set([zz, zz, yy, 0.0]));
        let [d0, d1, d2, _] = k.get(k.sub(k.splat(n2), diag));
        let (c0, c1, c2) = ([d0, p0, m1], [m0, d1, p2], [p1, m2, d2]);
        let col = |c: [f64; 3]| k.set([c[0], c[1], c[2], 0.0]);
        let row = |r: usize| k.set([c0[r], c1[r], c2[r], 0.0]);
        Self {
            cols: [col(c0), col(c1), col(c2)],
            rows: [row(0), row(1), row(2)],
            inv_norm2: 1.0 / n2,
        }
    }

    /// `M3::mul_vec` of the columns `m`, scaled by `1 / |q|^2`.
    #[inline(always)]
    fn apply<K: Pack<V = V>>(k: K, m: &[V; 3], v: V, inv_norm2: f64) -> V {
        let res = k.mul(m[0], k.lane::<0>(v));
        let res = k.add(res, k.mul(m[1], k.lane::<1>(v)));
        k.scale(k.add(res, k.mul(m[2], k.lane::<2>(v))), inv_norm2)
    }
}

/// [`crate::kernel::fused_wrench`]: the motors' force and moment, body, or
/// `None` where a motor's J is off its piece.
#[inline(always)]
fn fused_wrench<K: Pack>(k: K, m: &PackedMotors, air: K::V, rate: K::V) -> Option<(K::V, K::V)> {
    let air3 = [k.lane::<0>(air), k.lane::<1>(air), k.lane::<2>(air)];
    let rate3 = [k.lane::<0>(rate), k.lane::<1>(rate), k.lane::<2>(rate)];
    // `V3::dot` of a vector splatted and four motors' vectors.
    let dot = |a: &[K::V; 3], b: &V3<P>| {
        let xy = k.add(k.mul(a[0], k.load(&b.x)), k.mul(a[1], k.load(&b.y)));
        k.add(xy, k.mul(a[2], k.load(&b.z)))
    };
    let mut force = k.load(&m.force0_body_n);
    let mut moment = k.load(&m.moment0_body_n_m);
    let mut inside = true;
    for c in &m.chunks {
        let map = &c.map;
        // `MotorMap::advance_ratio`, `within` and `clamp_between`.
        let v_axial = k.add(dot(&air3, &map.dir_body), dot(&rate3, &map.r_cross_d));
        let j = k.mul(v_axial, k.load(&map.inv_n_d));
        inside &= k.all(k.within(j, k.load(&map.j_lo), k.load(&map.j_hi)));
        // Where J is on an interior piece it is its own clamp, bit for bit
        // (and where it is off its piece the wrench is not used).
        let x = if c.interior {
            j
        } else {
            k.clamp(j, k.load(&map.j_floor), k.load(&map.j_ceil))
        };
        let xs = [
            k.lane::<0>(x),
            k.lane::<1>(x),
            k.lane::<2>(x),
            k.lane::<3>(x),
        ];
        for ((f, t), xi) in c.per_j.iter().zip(xs).take(c.len) {
            force = k.add(force, k.mul(k.load(f), xi));
            moment = k.add(moment, k.mul(k.load(t), xi));
        }
    }
    if !inside {
        return None;
    }
    // -w x h summed over the rotors.
    let gyro = k.cross(rate, k.load(&m.momentum_body));
    Some((force, k.sub(moment, gyro)))
}

/// One stage's derivative: [`crate::derivative`]'s `derivative_quiet` by
/// the fused map (`kernel::body_air`, the map, the disturbances, then
/// `kernel::rigid_body`).
#[inline(always)]
fn derivative<K: Pack>(
    k: K,
    s: &PState<K::V>,
    body: &PBody<K::V>,
    motors: &PackedMotors,
    dist: (K::V, K::V),
) -> Option<PDeriv<K::V>> {
    let rot = PRotation::body_from_nav(k, s.attitude);
    let air = PRotation::apply(
        k,
        &rot.rows,
        k.sub(s.velocity, body.wind_nav_m_s),
        rot.inv_norm2,
    );
    let w = s.rate;
    let (force, moment) = fused_wrench(k, motors, air, w)?;
    let mut force = k.add(force, dist.0);
    let moment = k.add(moment, dist.1);
    if body.drag_linear != 0.0 || body.drag_quadratic != 0.0 {
        let drag = body.drag_linear + body.drag_quadratic * k.dot(air, air).sqrt();
        force = k.sub(force, k.scale(air, drag));
    }
    let specific = k.scale(force, body.inv_mass_per_kg);
    let d_velocity = k.add(
        PRotation::apply(k, &rot.cols, specific, rot.inv_norm2),
        body.gravity_nav_m_s2,
    );
    let iw = k.mul(body.inertia_kg_m2, w);
    let d_rate = k.mul(k.sub(moment, k.cross(w, iw)), body.inv_inertia);
    Some(PDeriv {
        d_position: s.velocity,
        d_velocity,
        d_attitude: half_product_with_rate(k, s.attitude, w),
        d_rate,
    })
}

/// `kernel::half_product_with_rate`, `0.5 q (0, w)`: its four sums of three
/// products, each lane one component, the subtracted products negated.
#[inline(always)]
fn half_product_with_rate<K: Pack>(k: K, q: K::V, w: K::V) -> K::V {
    let [x0, y0, z0, w0] = k.get(q);
    let [x1, y1, z1, _] = k.get(w);
    let a = k.mul(k.set([w0, w0, w0, -x0]), k.set([x1, y1, z1, x1]));
    let b = k.mul(k.set([y0, -x0, x0, -y0]), k.set([z1, z1, y1, y1]));
    let c = k.mul(k.set([-z0, z0, -y0, -z0]), k.set([y1, x1, x1, z1]));
    k.scale(k.add(k.add(a, b), c), 0.5)
}

/// `kernel::advanced`: `s + h d`.
#[inline(always)]
fn advanced<K: Pack>(k: K, s: &PState<K::V>, d: &PDeriv<K::V>, h: f64) -> PState<K::V> {
    let h = k.splat(h);
    PState {
        position: k.add(s.position, k.mul(d.d_position, h)),
        velocity: k.add(s.velocity, k.mul(d.d_velocity, h)),
        attitude: k.add(s.attitude, k.mul(d.d_attitude, h)),
        rate: k.add(s.rate, k.mul(d.d_rate, h)),
    }
}

/// One RK4 step from `s0` over `dt_s` under the fused map `motors` and the
/// disturbances (body, N and N m): `Simulator::step`'s stages and
/// `kernel::rk4_sum`, or `None` where a stage finds a J off its piece.
#[inline(always)]
pub(crate) fn step<K: Pack>(
    k: K,
    body: &Body<f64>,
    motors: &PackedMotors,
    s0: &State,
    dist: (DVec3, DVec3),
    dt_s: f64,
) -> Option<State> {
    let body = PBody {
        inv_mass_per_kg: body.inv_mass_per_kg,
        inertia_kg_m2: k.load(&from_v3(body.inertia_kg_m2)),
        inv_inertia: k.load(&from_v3(body.inv_inertia)),
        gravity_nav_m_s2: k.set([0.0, 0.0, body.gravity_m_s2, 0.0]),
        wind_nav_m_s: k.load(&from_v3(body.wind_nav_m_s)),
        drag_linear: body.drag_linear,
        drag_quadratic: body.drag_quadratic,
    };
    let dist = (k.v3(dist.0), k.v3(dist.1));
    let q = s0.nav_from_body;
    let s = PState {
        position: k.v3(s0.position_nav_m),
        velocity: k.v3(s0.velocity_nav_m_s),
        attitude: k.set([q.x, q.y, q.z, q.w]),
        rate: k.v3(s0.rate_body_rad_s),
    };
    let half = 0.5 * dt_s;
    let k1 = derivative(k, &s, &body, motors, dist)?;
    let k2 = derivative(k, &advanced(k, &s, &k1, half), &body, motors, dist)?;
    let k3 = derivative(k, &advanced(k, &s, &k2, half), &body, motors, dist)?;
    let k4 = derivative(k, &advanced(k, &s, &k3, dt_s), &body, motors, dist)?;
    let (two, sixth) = (k.splat(2.0), dt_s / 6.0);
    let sum = |f: fn(&PDeriv<K::V>) -> K::V| {
        let s = k.add(k.add(f(&k1), k.mul(f(&k2), two)), k.mul(f(&k3), two));
        k.add(s, f(&k4))
    };
    let along = |x: K::V, f: fn(&PDeriv<K::V>) -> K::V| k.get(k.add(x, k.scale(sum(f), sixth)));
    let [x, y, z, w] = along(s.attitude, |d| d.d_attitude);
    // `Q4::normalize`: `q (1 / sqrt(q . q))`.
    let inv = 1.0 / norm2([x, y, z, w]).sqrt();
    let vec = |a: [f64; 4]| DVec3::new(a[0], a[1], a[2]);
    Some(State {
        position_nav_m: vec(along(s.position, |d| d.d_position)),
        velocity_nav_m_s: vec(along(s.velocity, |d| d.d_velocity)),
        nav_from_body: DQuat::from_xyzw(x * inv, y * inv, z * inv, w * inv),
        rate_body_rad_s: vec(along(s.rate, |d| d.d_rate)),
    })
}
