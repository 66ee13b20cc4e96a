//! Numbers that are one f64 or several vehicles' f64 side by side, and the
//! 3-vectors, quaternions and matrices the integrator needs, written once
//! for both ([`crate::kernel`] is generic over [`Lane`]).
//!
//! Every operation is the one glam does, in glam's order (`dot` is
//! `(x x' + y y') + z z'`, a matrix times a vector sums its columns left to
//! right, and so on), and none is fused (no `mul_add`): an f64 through these
//! types gives the same bits as through glam, and each lane of a [`Lanes`]
//! the same bits as that lane alone, on every machine.

use std::ops::{Add, Mul, Neg, Sub};

use glam::{DQuat, DVec3};

/// One number per vehicle: `f64` (one vehicle), [`Lanes`] (several), or
/// AVX-512 or AVX2 registers ([`crate::lanes512`], [`crate::lanes256`]).
pub(crate) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// A yes or no per vehicle.
    type Mask: Copy;
    /// `x` for every vehicle, made as `self` is made (a register type
    /// carries the proof that the CPU has its instructions, so a new number
    /// is made from one that exists).
    fn like(self, x: f64) -> Self;
    fn sqrt(self) -> Self;
    fn div(self, rhs: Self) -> Self;
    /// `lo <= self <= hi` (false where any is NaN).
    fn within(self, lo: Self, hi: Self) -> Self::Mask;
    /// Yes for every vehicle.
    fn all() -> Self::Mask;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn any(m: Self::Mask) -> bool;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `clamp(self, floor, ceil)` by comparisons, as
    /// [`crate::propeller::clamp_j`] (a zero keeps its sign).
    fn clamp_between(self, floor: Self, ceil: Self) -> Self;
    /// Each vehicle's `x != 0`.
    fn nonzero(self) -> Self::Mask;
    /// Vehicle `l`'s answer in a mask.
    fn yes(m: Self::Mask, l: usize) -> bool;
    /// The mask as bits, bit `l` for vehicle `l` (at most 32 vehicles).
    fn bits(m: Self::Mask) -> u32;
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn div(self, rhs: Self) -> Self {
        self / rhs
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> bool {
        self >= lo && self <= hi
    }
    #[inline(always)]
    fn all() -> bool {
        true
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn clamp_between(self, floor: Self, ceil: Self) -> Self {
        crate::propeller::clamp_j(self, floor, ceil)
    }
    #[inline(always)]
    fn nonzero(self) -> bool {
        self != 0.0
    }
    #[inline(always)]
    fn yes(m: bool, _l: usize) -> bool {
        m
    }
    #[inline(always)]
    fn bits(m: bool) -> u32 {
        u32::from(m)
    }
}

/// `L` vehicles' numbers side by side; every operation is lane by lane
/// (the compiler turns the loops into SIMD instructions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Lanes<L> {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Self([x; L])
    }
    #[inline(always)]
    fn map2(self, rhs: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for (o, r) in out.iter_mut().zip(rhs.0) {
            *o = f(*o, r);
        }
        Self(out)
    }
}

impl<const L: usize> Add for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        self.map2(rhs, |a, b| a + b)
    }
}

impl<const L: usize> Sub for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        self.map2(rhs, |a, b| a - b)
    }
}

impl<const L: usize> Mul for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        self.map2(rhs, |a, b| a * b)
    }
}

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut out = self.0;
        for o in &mut out {
            *o = -*o;
        }
        Self(out)
    }
}

/// All bits set where a lane's answer is yes, none where no: the pattern a
/// SIMD comparison leaves, so that masks stay in vector registers.
#[inline(always)]
fn mask_of(yes: bool) -> u64 {
    if yes {
        u64::MAX
    } else {
        0
    }
}

/// `a` where the mask `m` is set, else `b`, by bits (a blend).
#[inline(always)]
fn blend(m: u64, a: f64, b: f64) -> f64 {
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

impl<const L: usize> Lane for Lanes<L> {
    /// Per lane, all bits set for yes, none for no (see [`mask_of`]).
    type Mask = [u64; L];
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        Self([x; L])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let mut out = self.0;
        for o in &mut out {
            *o = o.sqrt();
        }
        Self(out)
    }
    #[inline(always)]
    fn div(self, rhs: Self) -> Self {
        self.map2(rhs, |a, b| a / b)
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> [u64; L] {
        let mut m = [0; L];
        for (i, m) in m.iter_mut().enumerate() {
            *m = mask_of(self.0[i] >= lo.0[i]) & mask_of(self.0[i] <= hi.0[i]);
        }
        m
    }
    #[inline(always)]
    fn all() -> [u64; L] {
        [u64::MAX; L]
    }
    #[inline(always)]
    fn and(a: [u64; L], b: [u64; L]) -> [u64; L] {
        let mut m = a;
        for (m, b) in m.iter_mut().zip(b) {
            *m &= b;
        }
        m
    }
    #[inline(always)]
    fn or(a: [u64; L], b: [u64; L]) -> [u64; L] {
        let mut m = a;
        for (m, b) in m.iter_mut().zip(b) {
            *m |= b;
        }
        m
    }
    #[inline(always)]
    fn any(m: [u64; L]) -> bool {
        m.iter().fold(0, |a, b| a | b) != 0
    }
    #[inline(always)]
    fn select(m: [u64; L], a: Self, b: Self) -> Self {
        let mut out = b.0;
        for (i, o) in out.iter_mut().enumerate() {
            *o = blend(m[i], a.0[i], *o);
        }
        Self(out)
    }
    /// [`crate::propeller::clamp_j`] lane by lane, written as two blends
    /// (the same result: below the floor the floor, above the ceiling the
    /// ceiling, else `self` with its sign, NaN included).
    #[inline(always)]
    fn clamp_between(self, floor: Self, ceil: Self) -> Self {
        let mut out = self.0;
        for (i, o) in out.iter_mut().enumerate() {
            let (j, lo, hi) = (*o, floor.0[i], ceil.0[i]);
            *o = blend(mask_of(j < lo), lo, blend(mask_of(j > hi), hi, j));
        }
        Self(out)
    }
    #[inline(always)]
    fn nonzero(self) -> [u64; L] {
        let mut m = [0; L];
        for (m, x) in m.iter_mut().zip(self.0) {
            *m = mask_of(x != 0.0);
        }
        m
    }
    #[inline(always)]
    fn yes(m: [u64; L], l: usize) -> bool {
        m[l] != 0
    }
    #[inline(always)]
    fn bits(m: [u64; L]) -> u32 {
        (0..L).fold(0, |b, l| b | (u32::from(m[l] != 0) << l))
    }
}

/// A 3-vector of lanes (glam's `DVec3` when `T` is `f64`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct V3<T> {
    pub x: T,
    pub y: T,
    pub z: T,
}

impl<T: Lane> V3<T> {
    #[inline(always)]
    pub fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }
    /// `v` for every vehicle, made as `like` is.
    #[inline(always)]
    pub fn splat(v: DVec3, like: T) -> Self {
        Self::new(like.like(v.x), like.like(v.y), like.like(v.z))
    }
    #[inline(always)]
    pub fn dot(self, r: Self) -> T {
        (self.x * r.x) + (self.y * r.y) + (self.z * r.z)
    }
    #[inline(always)]
    pub fn cross(self, r: Self) -> Self {
        Self::new(
            self.y * r.z - r.y * self.z,
            self.z * r.x - r.z * self.x,
            self.x * r.y - r.x * self.y,
        )
    }
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        Self::new(self.x * k, self.y * k, self.z * k)
    }
    /// Lane-wise product (glam's `DVec3 * DVec3`).
    #[inline(always)]
    pub fn times(self, r: Self) -> Self {
        Self::new(self.x * r.x, self.y * r.y, self.z * r.z)
    }
    #[inline(always)]
    pub fn length(self) -> T {
        self.dot(self).sqrt()
    }
}

impl<T: Lane> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Self::new(self.x + r.x, self.y + r.y, self.z + r.z)
    }
}

impl<T: Lane> Sub for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        Self::new(self.x - r.x, self.y - r.y, self.z - r.z)
    }
}

impl From<DVec3> for V3<f64> {
    #[inline(always)]
    fn from(v: DVec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<V3<f64>> for DVec3 {
    #[inline(always)]
    fn from(v: V3<f64>) -> Self {
        DVec3::new(v.x, v.y, v.z)
    }
}

/// A quaternion of lanes as its four components (glam's `DQuat` for `f64`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Q4<T> {
    pub x: T,
    pub y: T,
    pub z: T,
    pub w: T,
}

impl<T: Lane> Q4<T> {
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        Self {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
            w: self.w * k,
        }
    }
    /// glam's `DQuat::normalize`: `q * (1 / sqrt(q . q))`.
    #[inline(always)]
    pub fn normalize(self) -> Self {
        self.scale(self.w.like(1.0).div(self.norm2().sqrt()))
    }
    /// `q . q`, glam's `length_squared` (in its order).
    #[inline(always)]
    pub fn norm2(self) -> T {
        (self.x * self.x) + (self.y * self.y) + (self.z * self.z) + (self.w * self.w)
    }
}

impl<T: Lane> Add for Q4<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Self {
            x: self.x + r.x,
            y: self.y + r.y,
            z: self.z + r.z,
            w: self.w + r.w,
        }
    }
}

impl From<DQuat> for Q4<f64> {
    #[inline(always)]
    fn from(q: DQuat) -> Self {
        Self {
            x: q.x,
            y: q.y,
            z: q.z,
            w: q.w,
        }
    }
}

impl From<Q4<f64>> for DQuat {
    #[inline(always)]
    fn from(q: Q4<f64>) -> Self {
        DQuat::from_xyzw(q.x, q.y, q.z, q.w)
    }
}

/// A 3x3 matrix by columns (glam's `DMat3`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct M3<T> {
    pub x_axis: V3<T>,
    pub y_axis: V3<T>,
    pub z_axis: V3<T>,
}

impl<T: Lane> M3<T> {
    /// glam's `DMat3::from_quat` (the rotation of a unit quaternion).
    #[inline(always)]
    #[cfg(test)]
    pub fn from_quat(q: Q4<T>) -> Self {
        Self::from_quat_homogeneous(q, q.w.like(1.0))
    }
    /// `|q|^2` times the rotation of `q / |q|`, for any `q` (`norm2` is
    /// `|q|^2`): glam's formula with its 1 replaced by `|q|^2` (every entry
    /// a quadratic form in q). Divided by `|q|^2` it rotates as the
    /// normalised quaternion, without a square root, and the division can
    /// wait for the product ([`Rotation`](crate::kernel::Rotation)).
    #[inline(always)]
    pub fn from_quat_homogeneous(q: Q4<T>, norm2: T) -> Self {
        let x2 = q.x + q.x;
        let y2 = q.y + q.y;
        let z2 = q.z + q.z;
        let xx = q.x * x2;
        let xy = q.x * y2;
        let xz = q.x * z2;
        let yy = q.y * y2;
        let yz = q.y * z2;
        let zz = q.z * z2;
        let wx = q.w * x2;
        let wy = q.w * y2;
        let wz = q.w * z2;
        Self {
            x_axis: V3::new(norm2 - (yy + zz), xy + wz, xz - wy),
            y_axis: V3::new(xy - wz, norm2 - (xx + zz), yz + wx),
            z_axis: V3::new(xz + wy, yz - wx, norm2 - (xx + yy)),
        }
    }
    #[inline(always)]
    pub fn transpose(&self) -> Self {
        Self {
            x_axis: V3::new(self.x_axis.x, self.y_axis.x, self.z_axis.x),
            y_axis: V3::new(self.x_axis.y, self.y_axis.y, self.z_axis.y),
            z_axis: V3::new(self.x_axis.z, self.y_axis.z, self.z_axis.z),
        }
    }
    /// glam's `DMat3 * DVec3`: the columns weighted and summed left to right.
    #[inline(always)]
    pub fn mul_vec(&self, v: V3<T>) -> V3<T> {
        let mut res = self.x_axis.scale(v.x);
        res = res + self.y_axis.scale(v.y);
        res + self.z_axis.scale(v.z)
    }
}

#[cfg(test)]
#[path = "lanes_tests.rs"]
mod tests;
