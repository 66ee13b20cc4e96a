//! Reading and writing one vehicle's numbers in a batch's lanes: the lane
//! types a group is stored in ([`LaneIo`]), and one lane of the 3-vectors,
//! quaternions, states and derivatives made of them.

use glam::DVec3;

use crate::dynamics::State;
use crate::kernel::{KDeriv, KState};
use crate::lanes::{Lane, Lanes, Q4, V3};

/// A lane type that a batch's group is stored in, `N` vehicles side by
/// side, with each vehicle's number read and written on its own.
pub(crate) trait LaneIo: Lane {
    /// Vehicles side by side.
    const N: usize;
    fn get(&self, l: usize) -> f64;
    fn set(&mut self, l: usize, x: f64);
}

impl<const L: usize> LaneIo for Lanes<L> {
    const N: usize = L;
    #[inline(always)]
    fn get(&self, l: usize) -> f64 {
        self.0[l]
    }
    #[inline(always)]
    fn set(&mut self, l: usize, x: f64) {
        self.0[l] = x;
    }
}

#[inline(always)]
pub(crate) fn put3<T: LaneIo>(dst: &mut V3<T>, l: usize, v: V3<f64>) {
    dst.x.set(l, v.x);
    dst.y.set(l, v.y);
    dst.z.set(l, v.z);
}

#[inline(always)]
pub(crate) fn get3<T: LaneIo>(v: &V3<T>, l: usize) -> V3<f64> {
    V3::new(v.x.get(l), v.y.get(l), v.z.get(l))
}

#[inline(always)]
fn put4<T: LaneIo>(dst: &mut Q4<T>, l: usize, q: Q4<f64>) {
    dst.x.set(l, q.x);
    dst.y.set(l, q.y);
    dst.z.set(l, q.z);
    dst.w.set(l, q.w);
}

#[inline(always)]
fn get4<T: LaneIo>(q: &Q4<T>, l: usize) -> Q4<f64> {
    Q4 {
        x: q.x.get(l),
        y: q.y.get(l),
        z: q.z.get(l),
        w: q.w.get(l),
    }
}

/// `s` in every lane, made as `like` is.
pub(crate) fn splat_state<T: LaneIo>(s: &State, like: T) -> KState<T> {
    let v = |v: DVec3| V3::splat(v, like);
    let q = s.nav_from_body;
    KState {
        position_nav_m: v(s.position_nav_m),
        velocity_nav_m_s: v(s.velocity_nav_m_s),
        nav_from_body: Q4 {
            x: like.like(q.x),
            y: like.like(q.y),
            z: like.like(q.z),
            w: like.like(q.w),
        },
        rate_body_rad_s: v(s.rate_body_rad_s),
    }
}

#[inline(always)]
pub(crate) fn put_state<T: LaneIo>(dst: &mut KState<T>, l: usize, s: &KState<f64>) {
    put3(&mut dst.position_nav_m, l, s.position_nav_m);
    put3(&mut dst.velocity_nav_m_s, l, s.velocity_nav_m_s);
    put4(&mut dst.nav_from_body, l, s.nav_from_body);
    put3(&mut dst.rate_body_rad_s, l, s.rate_body_rad_s);
}

#[inline(always)]
pub(crate) fn lane_state<T: LaneIo>(s: &KState<T>, l: usize) -> KState<f64> {
    KState {
        position_nav_m: get3(&s.position_nav_m, l),
        velocity_nav_m_s: get3(&s.velocity_nav_m_s, l),
        nav_from_body: get4(&s.nav_from_body, l),
        rate_body_rad_s: get3(&s.rate_body_rad_s, l),
    }
}

#[inline(always)]
pub(crate) fn put_deriv<T: LaneIo>(dst: &mut KDeriv<T>, l: usize, d: &KDeriv<f64>) {
    put3(&mut dst.d_position, l, d.d_position);
    put3(&mut dst.d_velocity, l, d.d_velocity);
    put4(&mut dst.d_attitude, l, d.d_attitude);
    put3(&mut dst.d_rate, l, d.d_rate);
}
