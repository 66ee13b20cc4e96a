//! Sixteen vehicles side by side in two AVX-512 registers ([`Z16`]), for
//! the batched simulator on CPUs that have AVX-512 (found at run time).
//!
//! Written with explicit AVX-512 operations, through pulp's token, which
//! proves the CPU has them (each number carries it; it takes no space), so
//! no unsafe code: as arrays of eight f64 the compiler split each vector
//! operation into pieces and shuffled them together again. Two registers
//! rather than one, because the step is bound by its chain of dependent
//! operations, not by how many there are: two vehicles' chains side by
//! side nearly doubled the vehicles stepped per second. Every operation is
//! the IEEE one lane by lane, none fused, so each lane's bits are those of
//! `f64` ([`crate::lanes`]).

use std::arch::x86_64::{__m512d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ};
use std::ops::{Add, Mul, Neg, Sub};

use pulp::x86::V4;

use crate::lane_io::LaneIo;
use crate::lanes::Lane;

/// Eight f64 in one AVX-512 register, with the token that proves the CPU
/// has AVX-512.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Z8 {
    v: __m512d,
    simd: V4,
}

impl Z8 {
    #[inline(always)]
    fn with(self, v: __m512d) -> Self {
        Self { v, simd: self.simd }
    }
}

impl Add for Z8 {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        self.with(self.simd.avx512f._mm512_add_pd(self.v, r.v))
    }
}

impl Sub for Z8 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        self.with(self.simd.avx512f._mm512_sub_pd(self.v, r.v))
    }
}

impl Mul for Z8 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        self.with(self.simd.avx512f._mm512_mul_pd(self.v, r.v))
    }
}

impl Neg for Z8 {
    type Output = Self;
    /// The sign bit flipped, as `-x` does (NaN and zero included).
    #[inline(always)]
    fn neg(self) -> Self {
        let f = self.simd.avx512f;
        let bits = f._mm512_xor_si512(f._mm512_castpd_si512(self.v), f._mm512_set1_epi64(i64::MIN));
        self.with(f._mm512_castsi512_pd(bits))
    }
}

impl Lane for Z8 {
    /// Bit `l` for lane `l`.
    type Mask = u8;
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        self.with(self.simd.avx512f._mm512_set1_pd(x))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.with(self.simd.avx512f._mm512_sqrt_pd(self.v))
    }
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        self.with(self.simd.avx512f._mm512_div_pd(self.v, r.v))
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> u8 {
        let f = self.simd.avx512f;
        f._mm512_cmp_pd_mask::<_CMP_GE_OQ>(self.v, lo.v)
            & f._mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.v, hi.v)
    }
    #[inline(always)]
    fn all() -> u8 {
        u8::MAX
    }
    #[inline(always)]
    fn and(a: u8, b: u8) -> u8 {
        a & b
    }
    #[inline(always)]
    fn or(a: u8, b: u8) -> u8 {
        a | b
    }
    #[inline(always)]
    fn any(m: u8) -> bool {
        m != 0
    }
    #[inline(always)]
    fn select(m: u8, a: Self, b: Self) -> Self {
        a.with(a.simd.avx512f._mm512_mask_blend_pd(m, b.v, a.v))
    }
    /// As [`crate::lanes::Lanes`]'s: the ceiling above it, the floor below.
    #[inline(always)]
    fn clamp_between(self, floor: Self, ceil: Self) -> Self {
        let f = self.simd.avx512f;
        let above = f._mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.v, ceil.v);
        let below = f._mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.v, floor.v);
        let capped = f._mm512_mask_blend_pd(above, self.v, ceil.v);
        self.with(f._mm512_mask_blend_pd(below, capped, floor.v))
    }
    /// `x != 0`, true for NaN as in Rust (unordered or not equal).
    #[inline(always)]
    fn nonzero(self) -> u8 {
        let f = self.simd.avx512f;
        f._mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(self.v, f._mm512_setzero_pd())
    }
    #[inline(always)]
    fn yes(m: u8, l: usize) -> bool {
        m & (1 << l) != 0
    }
    #[inline(always)]
    fn bits(m: u8) -> u32 {
        u32::from(m)
    }
}

impl LaneIo for Z8 {
    const N: usize = 8;
    /// Read and written in place (a whole register's copy changed in one
    /// lane and read back as a whole stalled on every write).
    #[inline(always)]
    fn get(&self, l: usize) -> f64 {
        pulp::bytemuck::cast_ref::<__m512d, [f64; 8]>(&self.v)[l]
    }
    #[inline(always)]
    fn set(&mut self, l: usize, x: f64) {
        pulp::bytemuck::cast_mut::<__m512d, [f64; 8]>(&mut self.v)[l] = x;
    }
}

/// Sixteen f64 in two AVX-512 registers: lanes 0 to 7, then 8 to 15.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Z16(Z8, Z8);

impl Z16 {
    /// Zero in every lane.
    pub fn zero(simd: V4) -> Self {
        let z = Z8 {
            v: simd.avx512f._mm512_setzero_pd(),
            simd,
        };
        Self(z, z)
    }
}

impl Add for Z16 {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        Self(self.0 + r.0, self.1 + r.1)
    }
}

impl Sub for Z16 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        Self(self.0 - r.0, self.1 - r.1)
    }
}

impl Mul for Z16 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        Self(self.0 * r.0, self.1 * r.1)
    }
}

impl Neg for Z16 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(-self.0, -self.1)
    }
}

/// Both halves' masks: bits 0 to 7, then 8 to 15.
#[inline(always)]
fn join(lo: u8, hi: u8) -> u16 {
    u16::from(lo) | (u16::from(hi) << 8)
}

/// A mask's two halves.
#[inline(always)]
fn halves(m: u16) -> (u8, u8) {
    let [lo, hi] = m.to_le_bytes();
    (lo, hi)
}

impl Lane for Z16 {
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
        join(self.0.within(lo.0, hi.0), self.1.within(lo.1, hi.1))
    }
    #[inline(always)]
    fn all() -> u16 {
        u16::MAX
    }
    #[inline(always)]
    fn and(a: u16, b: u16) -> u16 {
        a & b
    }
    #[inline(always)]
    fn or(a: u16, b: u16) -> u16 {
        a | b
    }
    #[inline(always)]
    fn any(m: u16) -> bool {
        m != 0
    }
    #[inline(always)]
    fn select(m: u16, a: Self, b: Self) -> Self {
        let (lo, hi) = halves(m);
        Self(Z8::select(lo, a.0, b.0), Z8::select(hi, a.1, b.1))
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
        join(self.0.nonzero(), self.1.nonzero())
    }
    #[inline(always)]
    fn yes(m: u16, l: usize) -> bool {
        m & (1 << l) != 0
    }
    #[inline(always)]
    fn bits(m: u16) -> u32 {
        u32::from(m)
    }
}

impl LaneIo for Z16 {
    const N: usize = 16;
    #[inline(always)]
    fn get(&self, l: usize) -> f64 {
        if l < 8 {
            self.0.get(l)
        } else {
            self.1.get(l - 8)
        }
    }
    #[inline(always)]
    fn set(&mut self, l: usize, x: f64) {
        if l < 8 {
            self.0.set(l, x);
        } else {
            self.1.set(l - 8, x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sixteen lanes from an array (each written on its own).
    fn z16(simd: V4, x: [f64; 16]) -> Z16 {
        let mut z = Z16::zero(simd);
        for (l, x) in x.iter().enumerate() {
            z.set(l, *x);
        }
        z
    }

    fn lanes(z: Z16) -> [f64; 16] {
        std::array::from_fn(|l| z.get(l))
    }

    fn mask(m: u16) -> [bool; 16] {
        std::array::from_fn(|l| Z16::yes(m, l))
    }

    #[test]
    fn each_lane_gives_the_bits_of_f64() {
        let Some(simd) = V4::try_new() else {
            eprintln!("this CPU has no AVX-512: nothing to check");
            return;
        };
        let a = [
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
        let b: [f64; 16] = std::array::from_fn(|l| a[(l * 7 + 3) % 16] * 0.75 - 0.125);
        let (za, zb) = (z16(simd, a), z16(simd, b));
        let same = |got: [f64; 16], want: &dyn Fn(f64, f64) -> f64, what: &str| {
            for l in 0..16 {
                let w = want(a[l], b[l]);
                assert_eq!(
                    got[l].to_bits(),
                    w.to_bits(),
                    "{what}, lane {l}: {} {}",
                    a[l],
                    b[l]
                );
            }
        };
        same(lanes(za + zb), &|x, y| x + y, "+");
        same(lanes(za - zb), &|x, y| x - y, "-");
        same(lanes(za * zb), &|x, y| x * y, "*");
        same(lanes(za.div(zb)), &|x, y| x / y, "/");
        same(lanes(za.sqrt()), &|x, _| x.sqrt(), "sqrt");
        same(lanes(-za), &|x, _| -x, "neg");
        same(lanes(za.like(2.5)), &|_, _| 2.5, "like");
        let (lo, hi) = (z16(simd, [-1.0; 16]), z16(simd, [1.0; 16]));
        same(
            lanes(za.clamp_between(lo, hi)),
            &|x, _| crate::propeller::clamp_j(x, -1.0, 1.0),
            "clamp",
        );
        let inside = za.within(lo, hi);
        let nonzero = za.nonzero();
        for l in 0..16 {
            assert_eq!(
                mask(inside)[l],
                (-1.0..=1.0).contains(&a[l]),
                "within, lane {l}"
            );
            assert_eq!(mask(nonzero)[l], a[l] != 0.0, "nonzero, lane {l}");
        }
        same(
            lanes(Z16::select(inside, za, zb)),
            &|x, y| if (-1.0..=1.0).contains(&x) { x } else { y },
            "select",
        );
        assert!(Z16::any(inside) && !Z16::any(Z16::and(inside, !inside)));
        assert_eq!(Z16::or(inside, nonzero), inside | nonzero);
        assert!(mask(Z16::all()).iter().all(|m| *m));
    }
}
