//! Two registers' lanes as one lane type ([`Pair`]): sixteen lanes in two
//! AVX-512 registers ([`crate::lanes512`]).
//!
//! Two registers rather than one, because the batch's step is bound by its
//! chain of dependent operations, not by how many there are: two groups of
//! vehicles' chains side by side fill each other's gaps (on AVX-512, with
//! 32 registers, the second register gave about 30 % more vehicle-steps a
//! second; on AVX2, with 16, two spilled and were slower than one). Every
//! operation is its halves' operation, so each lane's bits are its half's.

use std::ops::{Add, Mul, Neg, Sub};

use crate::lane_io::LaneIo;
use crate::lanes::Lane;

/// The mask operations of a lane type whose masks are bits (bit `l` for
/// lane `l`), in its `impl Lane`: `and`, `or`, `any`, `yes`, `bits`.
macro_rules! bit_masks {
    ($m:ty) => {
        #[inline(always)]
        fn and(a: $m, b: $m) -> $m {
            a & b
        }
        #[inline(always)]
        fn or(a: $m, b: $m) -> $m {
            a | b
        }
        #[inline(always)]
        fn any(m: $m) -> bool {
            m != 0
        }
        #[inline(always)]
        fn yes(m: $m, l: usize) -> bool {
            m & (1 << l) != 0
        }
        #[inline(always)]
        fn bits(m: $m) -> u32 {
            u32::from(m)
        }
    };
}
pub(crate) use bit_masks;

/// `impl LaneIo` of a register type whose register is its field `v`, of
/// type `$reg` holding `$n` f64: each lane read and written in place (a
/// whole register's copy changed in one lane and read back as a whole
/// stalled on every write, store forwarding failing).
macro_rules! register_lanes {
    ($ty:ty, $reg:ty, $n:literal) => {
        impl LaneIo for $ty {
            const N: usize = $n;
            #[inline(always)]
            fn get(&self, l: usize) -> f64 {
                pulp::bytemuck::cast_ref::<$reg, [f64; $n]>(&self.v)[l]
            }
            #[inline(always)]
            fn set(&mut self, l: usize, x: f64) {
                pulp::bytemuck::cast_mut::<$reg, [f64; $n]>(&mut self.v)[l] = x;
            }
        }
    };
}
pub(crate) use register_lanes;

/// One register's lanes, its masks as bits (bit `l` for lane `l`, at most
/// eight lanes).
pub(crate) trait Half: LaneIo + Lane<Mask = u8> {}

impl<H: LaneIo + Lane<Mask = u8>> Half for H {}

/// Lanes `0..H::N` in the first register, `H::N..2 H::N` in the second.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pair<H>(pub(crate) H, pub(crate) H);

impl<H: Half> Pair<H> {
    /// Both halves `h`.
    pub(crate) fn both(h: H) -> Self {
        Self(h, h)
    }
}

impl<H: Half> Add for Pair<H> {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Self(self.0 + r.0, self.1 + r.1)
    }
}

impl<H: Half> Sub for Pair<H> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        Self(self.0 - r.0, self.1 - r.1)
    }
}

impl<H: Half> Mul for Pair<H> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        Self(self.0 * r.0, self.1 * r.1)
    }
}

impl<H: Half> Neg for Pair<H> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(-self.0, -self.1)
    }
}

/// Both halves' masks: the first half's bits, then the second's.
#[inline(always)]
fn join<H: Half>(lo: u8, hi: u8) -> u16 {
    u16::from(lo) | (u16::from(hi) << H::N)
}

/// A mask's two halves.
#[inline(always)]
fn halves<H: Half>(m: u16) -> (u8, u8) {
    let low = (1u16 << H::N) - 1;
    ((m & low) as u8, (m >> H::N) as u8)
}

impl<H: Half> Lane for Pair<H> {
    /// Bit `l` for lane `l`.
    type Mask = u16;
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        Self(self.0.like(x), self.1.like(x))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        Self(self.0.div(r.0), self.1.div(r.1))
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> u16 {
        join::<H>(self.0.within(lo.0, hi.0), self.1.within(lo.1, hi.1))
    }
    #[inline(always)]
    fn all() -> u16 {
        join::<H>(H::all(), H::all())
    }
    bit_masks!(u16);
    #[inline(always)]
    fn select(m: u16, a: Self, b: Self) -> Self {
        let (lo, hi) = halves::<H>(m);
        Self(H::select(lo, a.0, b.0), H::select(hi, a.1, b.1))
    }
    #[inline(always)]
    fn clamp_between(self, floor: Self, ceil: Self) -> Self {
        Self(
            self.0.clamp_between(floor.0, ceil.0),
            self.1.clamp_between(floor.1, ceil.1),
        )
    }
    #[inline(always)]
    fn nonzero(self) -> u16 {
        join::<H>(self.0.nonzero(), self.1.nonzero())
    }
}

impl<H: Half> LaneIo for Pair<H> {
    const N: usize = 2 * H::N;
    #[inline(always)]
    fn get(&self, l: usize) -> f64 {
        if l < H::N {
            self.0.get(l)
        } else {
            self.1.get(l - H::N)
        }
    }
    #[inline(always)]
    fn set(&mut self, l: usize, x: f64) {
        if l < H::N {
            self.0.set(l, x);
        } else {
            self.1.set(l - H::N, x);
        }
    }
}

/// Checks every lane operation of `T`, a zero of which is `zero`, against
/// `f64` lane by lane, bit for bit (NaN, infinities, zeros of both signs
/// and subnormals among the operands). For the register types' tests.
#[cfg(test)]
pub(crate) fn check_each_lane_gives_the_bits_of_f64<T: LaneIo>(zero: T) {
    let n = T::N;
    let pool = [
        0.1,
        -3.0,
        1e300,
        f64::NAN,
        -0.0,
        0.0,
        f64::INFINITY,
        -1.5,
        2.5e-310,
        7.0,
        1.0,
        -1.0,
        0.5,
        -0.5,
        3.25,
        f64::NEG_INFINITY,
    ];
    let of = |x: &dyn Fn(usize) -> f64| {
        let mut z = zero;
        for l in 0..n {
            z.set(l, x(l));
        }
        z
    };
    let a: Vec<f64> = (0..n).map(|l| pool[(l * 5 + 1) % 16]).collect();
    let b: Vec<f64> = (0..n)
        .map(|l| pool[(l * 7 + 3) % 16] * 0.75 - 0.125)
        .collect();
    let (za, zb) = (of(&|l| a[l]), of(&|l| b[l]));
    let same = |got: T, want: &dyn Fn(f64, f64) -> f64, what: &str| {
        for l in 0..n {
            let w = want(a[l], b[l]);
            assert_eq!(
                got.get(l).to_bits(),
                w.to_bits(),
                "{what}, lane {l} of {n}: {} {}",
                a[l],
                b[l]
            );
        }
    };
    same(za + zb, &|x, y| x + y, "+");
    same(za - zb, &|x, y| x - y, "-");
    same(za * zb, &|x, y| x * y, "*");
    same(za.div(zb), &|x, y| x / y, "/");
    same(za.sqrt(), &|x, _| x.sqrt(), "sqrt");
    same(-za, &|x, _| -x, "neg");
    same(za.like(2.5), &|_, _| 2.5, "like");
    let (lo, hi) = (of(&|_| -1.0), of(&|_| 1.0));
    same(
        za.clamp_between(lo, hi),
        &|x, _| crate::propeller::clamp_j(x, -1.0, 1.0),
        "clamp",
    );
    let inside = za.within(lo, hi);
    let nonzero = za.nonzero();
    let either = T::or(inside, nonzero);
    let both = T::and(inside, nonzero);
    let mut bits = 0;
    for l in 0..n {
        let (i, z) = ((-1.0..=1.0).contains(&a[l]), a[l] != 0.0);
        assert_eq!(T::yes(inside, l), i, "within, lane {l} of {n}");
        assert_eq!(T::yes(nonzero, l), z, "nonzero, lane {l} of {n}");
        assert_eq!(T::yes(either, l), i || z, "or, lane {l} of {n}");
        assert_eq!(T::yes(both, l), i && z, "and, lane {l} of {n}");
        assert!(T::yes(T::all(), l), "all, lane {l} of {n}");
        bits |= u32::from(i) << l;
    }
    assert_eq!(T::bits(inside), bits, "bits");
    assert_eq!(T::bits(T::all()), (1u32 << n) - 1, "all's bits");
    assert!(T::any(inside) && !T::any(T::and(inside, T::within(za, hi, lo))));
    same(
        T::select(inside, za, zb),
        &|x, y| if (-1.0..=1.0).contains(&x) { x } else { y },
        "select",
    );
}
