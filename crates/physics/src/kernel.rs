//! The integrator's arithmetic, written once for one vehicle (`f64`) and for
//! several side by side ([`Lanes`](crate::lanes::Lanes), the batched
//! simulator): the body airspeed, the motors' fused map
//! ([`crate::fused`]), the rigid body (MODEL.md, "Rigid body":
//! eqs. 5, 6, 20-22 and 27, body drag and disturbances), the RK4 stage
//! update and the RK4 sum. [`crate::sim::Simulator`] and
//! [`crate::batch::BatchSimulator`] both step through these
//! functions, so a lane of a batch gives the one-vehicle simulator's bits.

use crate::lane_io::{put3, LaneIo};
use crate::lanes::{Lane, M3, Q4, V3};

/// One motor's part of the fused map: its wrench is affine in its clamped J
/// (see [`crate::fused`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct MotorMap<T> {
    /// Unit thrust direction d (body).
    pub dir_body: V3<T>,
    /// r x d (body), m.
    pub r_cross_d: V3<T>,
    /// 1 / (n D), or 0 at standstill.
    pub inv_n_d: T,
    /// The piece the map holds on: J from `j_lo` to `j_hi`, linear in
    /// `x = clamp(J, j_floor, j_ceil)`.
    pub j_lo: T,
    pub j_hi: T,
    pub j_floor: T,
    pub j_ceil: T,
    /// The force per unit x, N.
    pub force_per_j_n: V3<T>,
    /// The moment per unit x, N m.
    pub moment_per_j_n_m: V3<T>,
}

impl<T: Lane> MotorMap<T> {
    /// Every number zero (a motor that is not there), made as `like` is.
    #[inline]
    pub fn zero(like: T) -> Self {
        let z = like.like(0.0);
        let z3 = V3::new(z, z, z);
        Self {
            dir_body: z3,
            r_cross_d: z3,
            inv_n_d: z,
            j_lo: z,
            j_hi: z,
            j_floor: z,
            j_ceil: z,
            force_per_j_n: z3,
            moment_per_j_n_m: z3,
        }
    }
    /// The motor's axial airspeed V, m/s, and advance ratio J at a body
    /// airspeed and rates: `V = (v_b + w x r - wind_b) . d` with
    /// `(w x r) . d = w . (r x d)` (eq. 12, corrected), `J = V / (n D)` (eq. 7).
    #[inline(always)]
    pub fn advance_ratio(&self, air_body_m_s: V3<T>, rate_body_rad_s: V3<T>) -> (T, T) {
        let v_axial = air_body_m_s.dot(self.dir_body) + rate_body_rad_s.dot(self.r_cross_d);
        (v_axial, v_axial * self.inv_n_d)
    }
}

impl<T: LaneIo> MotorMap<T> {
    /// Writes one motor's map into lane `l` (the batch's lanes are
    /// vehicles; the packed step's are motors).
    pub fn put_lane(&mut self, l: usize, m: &MotorMap<f64>) {
        put3(&mut self.dir_body, l, m.dir_body);
        put3(&mut self.r_cross_d, l, m.r_cross_d);
        self.inv_n_d.set(l, m.inv_n_d);
        self.j_lo.set(l, m.j_lo);
        self.j_hi.set(l, m.j_hi);
        self.j_floor.set(l, m.j_floor);
        self.j_ceil.set(l, m.j_ceil);
        put3(&mut self.force_per_j_n, l, m.force_per_j_n);
        put3(&mut self.moment_per_j_n_m, l, m.moment_per_j_n_m);
    }
}

/// The fused map's constant part.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MotorSum<T> {
    /// The motors' wrench at x = 0 on every motor and w = 0, body.
    pub force0_body_n: V3<T>,
    pub moment0_body_n_m: V3<T>,
    /// The rotors' total angular momentum, body, kg m^2/s.
    pub momentum_body: V3<T>,
}

/// The body's constants (one vehicle's [`crate::dynamics::Model`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Body<T> {
    pub inv_mass_per_kg: T,
    pub inertia_kg_m2: V3<T>,
    pub inv_inertia: V3<T>,
    pub gravity_m_s2: T,
    pub wind_nav_m_s: V3<T>,
    pub drag_linear: T,
    pub drag_quadratic: T,
}

/// The state ([`crate::dynamics::State`]) in lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KState<T> {
    pub position_nav_m: V3<T>,
    pub velocity_nav_m_s: V3<T>,
    pub nav_from_body: Q4<T>,
    pub rate_body_rad_s: V3<T>,
}

/// The state's time derivative in lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KDeriv<T> {
    pub d_position: V3<T>,
    pub d_velocity: V3<T>,
    pub d_attitude: Q4<T>,
    pub d_rate: V3<T>,
}

/// The attitude `body_from_nav` of a state and its body airspeed, m/s.
/// The rotation is that of the normalised quaternion: a stage state's is
/// not unit (MODEL.md, "Rigid body"), and a non-unit one would scale the
/// airspeed and the thrust's push by `|q|^2`.
#[inline(always)]
pub(crate) fn body_air<T: Lane>(s: &KState<T>, wind_nav_m_s: V3<T>) -> (Rotation<T>, V3<T>) {
    let body_from_nav = Rotation::body_from_nav(s.nav_from_body);
    let air = body_from_nav.in_body_axes(s.velocity_nav_m_s - wind_nav_m_s);
    (body_from_nav, air)
}

/// The motors' wrench `(force, moment)`, body, by the fused map, and
/// whether every motor's J is on its piece there (where not, the wrench is
/// not the model's and the caller takes the per-motor terms).
#[inline(always)]
pub(crate) fn fused_wrench<T: Lane>(
    sum: &MotorSum<T>,
    motors: &[MotorMap<T>],
    air_body_m_s: V3<T>,
    rate_body_rad_s: V3<T>,
) -> (V3<T>, V3<T>, T::Mask) {
    let mut force = sum.force0_body_n;
    let mut moment = sum.moment0_body_n_m;
    let mut inside = T::all();
    for f in motors {
        let (_, j) = f.advance_ratio(air_body_m_s, rate_body_rad_s);
        inside = T::and(inside, j.within(f.j_lo, f.j_hi));
        let x = j.clamp_between(f.j_floor, f.j_ceil);
        force = force + f.force_per_j_n.scale(x);
        moment = moment + f.moment_per_j_n_m.scale(x);
    }
    // -w x h summed over the rotors (eqs. 24-26, corrected).
    moment = moment - rate_body_rad_s.cross(sum.momentum_body);
    (force, moment, inside)
}

/// [`fused_wrench`] with the motor count a constant for the common frames
/// (4, 6 and 8 motors), so that the loop over the motors is unrolled (in
/// lanes, through a loop, LLVM carried the force and moment sums from motor
/// to motor as separate f64s, taken apart and put together again for every
/// motor); any other count loops.
#[inline(always)]
pub(crate) fn fused_wrench_unrolled<T: Lane>(
    sum: &MotorSum<T>,
    motors: &[MotorMap<T>],
    air_body_m_s: V3<T>,
    rate_body_rad_s: V3<T>,
) -> (V3<T>, V3<T>, T::Mask) {
    if let Ok(m) = <&[MotorMap<T>; 4]>::try_from(motors) {
        return fused_wrench(sum, m, air_body_m_s, rate_body_rad_s);
    }
    if let Ok(m) = <&[MotorMap<T>; 6]>::try_from(motors) {
        return fused_wrench(sum, m, air_body_m_s, rate_body_rad_s);
    }
    if let Ok(m) = <&[MotorMap<T>; 8]>::try_from(motors) {
        return fused_wrench(sum, m, air_body_m_s, rate_body_rad_s);
    }
    fused_wrench(sum, motors, air_body_m_s, rate_body_rad_s)
}

/// The derivative of a state given its attitude matrix, body airspeed and
/// the body's whole wrench less body drag (motors and disturbances): body
/// drag added, then eqs. 5, 6, 20-22 and 27. Returns the derivative and the
/// body's whole force (drag included), N.
#[inline(always)]
pub(crate) fn rigid_body<T: Lane>(
    s: &KState<T>,
    body: &Body<T>,
    body_from_nav: &Rotation<T>,
    air_body: V3<T>,
    force_body_n: V3<T>,
    moment_body_n_m: V3<T>,
) -> (KDeriv<T>, V3<T>) {
    let q = s.nav_from_body;
    let w = s.rate_body_rad_s;
    let mut force = force_body_n;
    let has_drag = T::or(body.drag_linear.nonzero(), body.drag_quadratic.nonzero());
    if T::any(has_drag) {
        // Body drag acts at the centre of gravity: a force, no moment.
        let k = body.drag_linear + body.drag_quadratic * air_body.length();
        let dragged = force - air_body.scale(k);
        force = V3::new(
            T::select(has_drag, dragged.x, force.x),
            T::select(has_drag, dragged.y, force.y),
            T::select(has_drag, dragged.z, force.z),
        );
    }
    let zero = w.x.like(0.0);
    let accel_nav = body_from_nav.in_nav_axes(force.scale(body.inv_mass_per_kg))
        + V3::new(zero, zero, body.gravity_m_s2);
    let iw = body.inertia_kg_m2.times(w);
    let d_rate = (moment_body_n_m - w.cross(iw)).times(body.inv_inertia);
    let deriv = KDeriv {
        d_position: s.velocity_nav_m_s,
        d_velocity: accel_nav,
        d_attitude: half_product_with_rate(q, w),
        d_rate,
    };
    (deriv, force)
}

/// `0.5 q (0, w)`, the attitude rate (MODEL.md, "Rigid body"): glam's
/// quaternion product written out with the zero scalar part of `(0, w)`
/// dropped (its products are exact zeros, so the sums are the same).
#[inline(always)]
fn half_product_with_rate<T: Lane>(q: Q4<T>, w: V3<T>) -> Q4<T> {
    let (x0, y0, z0, w0) = (q.x, q.y, q.z, q.w);
    let (x1, y1, z1) = (w.x, w.y, w.z);
    Q4 {
        x: w0 * x1 + y0 * z1 - z0 * y1,
        y: w0 * y1 - x0 * z1 + z0 * x1,
        z: w0 * z1 + x0 * y1 - y0 * x1,
        w: -(x0 * x1) - y0 * y1 - z0 * z1,
    }
    .scale(x1.like(0.5))
}

/// `s + k d`, an RK4 stage's state.
#[inline(always)]
pub(crate) fn advanced<T: Lane>(s: &KState<T>, d: &KDeriv<T>, k: T) -> KState<T> {
    KState {
        position_nav_m: s.position_nav_m + d.d_position.scale(k),
        velocity_nav_m_s: s.velocity_nav_m_s + d.d_velocity.scale(k),
        nav_from_body: s.nav_from_body + d.d_attitude.scale(k),
        rate_body_rad_s: s.rate_body_rad_s + d.d_rate.scale(k),
    }
}

/// The RK4 step `s0 + (k1 + 2 k2 + 2 k3 + k4) dt / 6` (`sixth` = dt / 6),
/// the attitude quaternion renormalised.
#[inline(always)]
pub(crate) fn rk4_sum<T: Lane>(s0: &KState<T>, k: [&KDeriv<T>; 4], sixth: T) -> KState<T> {
    let two = sixth.like(2.0);
    let v = |f: fn(&KDeriv<T>) -> V3<T>| {
        (f(k[0]) + f(k[1]).scale(two) + f(k[2]).scale(two) + f(k[3])).scale(sixth)
    };
    let q = (k[0].d_attitude + k[1].d_attitude.scale(two) + k[2].d_attitude.scale(two))
        + k[3].d_attitude;
    KState {
        position_nav_m: s0.position_nav_m + v(|d| d.d_position),
        velocity_nav_m_s: s0.velocity_nav_m_s + v(|d| d.d_velocity),
        nav_from_body: (s0.nav_from_body + q.scale(sixth)).normalize(),
        rate_body_rad_s: s0.rate_body_rad_s + v(|d| d.d_rate),
    }
}

/// Yes where a state is certainly finite and inside the divergence limits
/// ([`crate::sim::limits`]), so that [`crate::sim::Simulator`]'s check
/// passes there: the squared position, speed and rate as its check finds
/// them (a non-finite component makes them infinite or NaN, and NaN
/// compares as no) and a finite attitude (each component within +-f64::MAX).
/// A no is not a failure: the caller runs the full check for that lane.
#[inline(always)]
pub(crate) fn within_limits<T: Lane>(s: &KState<T>) -> T::Mask {
    use crate::sim::limits;
    let below = |x: T, limit: f64| x.within(x.like(f64::NEG_INFINITY), x.like(limit * limit));
    let position = below(s.position_nav_m.dot(s.position_nav_m), limits::POSITION_M);
    let speed = below(
        s.velocity_nav_m_s.dot(s.velocity_nav_m_s),
        limits::SPEED_M_S,
    );
    let rate = below(s.rate_body_rad_s.dot(s.rate_body_rad_s), limits::RATE_RAD_S);
    let q = s.nav_from_body;
    let finite = |x: T| x.within(x.like(-f64::MAX), x.like(f64::MAX));
    let attitude = T::and(
        T::and(finite(q.x), finite(q.y)),
        T::and(finite(q.z), finite(q.w)),
    );
    T::and(T::and(position, speed), T::and(rate, attitude))
}

/// The rotation `body_from_nav` of an RK4 stage's quaternion q, which is
/// not unit (MODEL.md: rotate with the normalised stage quaternion): the
/// homogeneous matrix `|q|^2 R(q / |q|)` (transposed) and `1 / |q|^2`,
/// applied as `(M v) / |q|^2`, so that the one division runs beside the
/// product instead of before it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rotation<T> {
    body_from_nav_scaled: M3<T>,
    inv_norm2: T,
}

impl<T: Lane> Rotation<T> {
    /// `body_from_nav` of the stage quaternion `nav_from_body`.
    #[inline(always)]
    pub fn body_from_nav(nav_from_body: Q4<T>) -> Self {
        let n2 = nav_from_body.norm2();
        Self {
            body_from_nav_scaled: M3::from_quat_homogeneous(nav_from_body, n2).transpose(),
            inv_norm2: n2.like(1.0).div(n2),
        }
    }
    /// A navigation-frame vector in body axes.
    #[inline(always)]
    pub fn in_body_axes(&self, v_nav: V3<T>) -> V3<T> {
        self.body_from_nav_scaled
            .mul_vec(v_nav)
            .scale(self.inv_norm2)
    }
    /// A body-frame vector in navigation axes.
    #[inline(always)]
    pub fn in_nav_axes(&self, v_body: V3<T>) -> V3<T> {
        self.body_from_nav_scaled
            .transpose()
            .mul_vec(v_body)
            .scale(self.inv_norm2)
    }
}

#[cfg(test)]
mod tests {
    use glam::{DMat3, DQuat, DVec3};

    use super::*;

    /// `within_limits` says yes only where the simulator's own check passes,
    /// lane by lane, and yes on ordinary states.
    #[test]
    fn within_limits_says_yes_only_where_the_check_passes() {
        use crate::dynamics::State;
        use crate::lanes::Lanes;
        use crate::sim::limits;
        let passes = |s: &State| {
            s.is_finite()
                && s.position_nav_m.length_squared() <= limits::POSITION_M * limits::POSITION_M
                && s.velocity_nav_m_s.length_squared() <= limits::SPEED_M_S * limits::SPEED_M_S
                && s.rate_body_rad_s.length_squared() <= limits::RATE_RAD_S * limits::RATE_RAD_S
        };
        let p = limits::POSITION_M;
        let edge = (p * p / 3.0).sqrt();
        let odd = [
            0.0,
            1.0,
            -3.5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            p,
            p * (1.0 + 1e-15),
            edge,
            -edge * (1.0 + 1e-16),
            limits::SPEED_M_S,
            limits::RATE_RAD_S * 1.000_001,
            1e200,
        ];
        let mut states = Vec::new();
        for (i, &a) in odd.iter().enumerate() {
            for (k, &b) in odd.iter().enumerate() {
                let mut s = State::default();
                match (i + k) % 4 {
                    0 => s.position_nav_m = DVec3::new(a, b, edge),
                    1 => s.velocity_nav_m_s = DVec3::new(b, a, 0.5 * a),
                    2 => s.rate_body_rad_s = DVec3::new(a, 1.0, b),
                    _ => s.nav_from_body = DQuat::from_xyzw(a, b, 0.5, 0.5),
                }
                states.push(s);
            }
        }
        let mut yes = 0;
        for chunk in states.chunks(4) {
            let mut lanes = KState {
                position_nav_m: V3::splat(DVec3::ZERO, Lanes::splat(0.0)),
                velocity_nav_m_s: V3::splat(DVec3::ZERO, Lanes::splat(0.0)),
                nav_from_body: Q4 {
                    x: Lanes([0.0; 4]),
                    y: Lanes([0.0; 4]),
                    z: Lanes([0.0; 4]),
                    w: Lanes([1.0; 4]),
                },
                rate_body_rad_s: V3::splat(DVec3::ZERO, Lanes::splat(0.0)),
            };
            for (l, s) in chunk.iter().enumerate() {
                let put = |v: &mut V3<Lanes<4>>, x: DVec3| {
                    (v.x.0[l], v.y.0[l], v.z.0[l]) = (x.x, x.y, x.z);
                };
                put(&mut lanes.position_nav_m, s.position_nav_m);
                put(&mut lanes.velocity_nav_m_s, s.velocity_nav_m_s);
                put(&mut lanes.rate_body_rad_s, s.rate_body_rad_s);
                let q = s.nav_from_body;
                let a = &mut lanes.nav_from_body;
                (a.x.0[l], a.y.0[l], a.z.0[l], a.w.0[l]) = (q.x, q.y, q.z, q.w);
            }
            let mask = within_limits(&lanes);
            for (l, s) in chunk.iter().enumerate() {
                let one = within_limits(&KState::from(*s));
                assert_eq!(one, mask[l] != 0, "{s:?}");
                assert_eq!(one, passes(s), "{s:?}");
                yes += usize::from(one);
            }
        }
        assert!(
            yes > 20 && yes < states.len() - 20,
            "{yes} of {}",
            states.len()
        );
    }

    #[test]
    fn a_stage_rotation_is_that_of_the_normalised_quaternion() {
        let q = DQuat::from_xyzw(0.3, -0.5, 0.2, 0.9) * 1.000_000_3;
        let a = DVec3::new(1.5, -2.25e-3, 7.0e2);
        let b = DVec3::new(-0.1, 3.3, 1.0 / 3.0);
        // A stage quaternion far from unit rotates as its normalised self.
        for k in [1.0, 1.37, 0.61] {
            let stage = Rotation::<f64>::body_from_nav((q * k).into());
            let unit = DMat3::from_quat(q.normalize());
            let got = DVec3::from(stage.in_body_axes(a.into()));
            let want = unit.transpose() * a;
            assert!(
                (got - want).length() <= 1e-14 * a.length(),
                "{k}: {got} {want}"
            );
            let got = DVec3::from(stage.in_nav_axes(b.into()));
            assert!(
                (got - unit * b).length() <= 1e-14 * b.length(),
                "{k}: {got}"
            );
        }
    }
}
