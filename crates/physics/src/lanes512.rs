//! Sixteen vehicles side by side in two AVX-512 registers ([`Z16`]), for
//! the batched simulator on CPUs that have AVX-512 (found at run time).
//!
//! Written with explicit AVX-512 operations, through pulp's token, which
//! proves the CPU has them (each number carries it; it takes no space), so
//! no unsafe code: as arrays of eight f64 the compiler split each vector
//! operation into pieces and shuffled them together again. Two registers
//! rather than one ([`crate::lanes_pair`]). Every operation is the IEEE
//! one lane by lane, none fused, so each lane's bits are those of `f64`
//! ([`crate::lanes`]).

use std::arch::x86_64::{__m512d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ};
use std::ops::{Add, Mul, Neg, Sub};

use pulp::x86::V4;

use crate::lane_io::LaneIo;
use crate::lanes::Lane;
use crate::lanes_pair::{bit_masks, register_lanes, Pair};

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
    bit_masks!(u8);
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
}

register_lanes!(Z8, __m512d, 8);

/// Sixteen f64 in two AVX-512 registers: lanes 0 to 7, then 8 to 15.
pub(crate) type Z16 = Pair<Z8>;

impl Z16 {
    /// Zero in every lane.
    pub fn zero(simd: V4) -> Self {
        Pair::both(Z8 {
            v: simd.avx512f._mm512_setzero_pd(),
            simd,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes_pair::check_each_lane_gives_the_bits_of_f64;

    #[test]
    fn each_lane_gives_the_bits_of_f64() {
        let Some(simd) = V4::try_new() else {
            eprintln!("this CPU has no AVX-512: nothing to check");
            return;
        };
        check_each_lane_gives_the_bits_of_f64(Z16::zero(simd));
        check_each_lane_gives_the_bits_of_f64(Z16::zero(simd).0);
    }
}
