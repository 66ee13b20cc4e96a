//! Four vehicles side by side in one AVX2 register ([`Y4`]), for the
//! batched simulator on CPUs that have AVX2 but not AVX-512 (found at run
//! time).
//!
//! As [`crate::lanes512`] is for AVX-512: explicit operations through
//! pulp's token (no unsafe code), every operation the IEEE one lane by
//! lane and none fused (no FMA), so each lane's bits are those of `f64`.
//! Masks are bits (a comparison's sign bits, `movemask`), as AVX-512's
//! are. The same four lanes as arrays of f64 compiled for AVX2 ran at
//! about half the rate (the compiler kept them in memory); eight lanes in
//! two registers, as AVX-512 takes sixteen, spilled AVX2's sixteen
//! registers and were slower than one (docs/perf-notes.md).

use std::arch::x86_64::{__m256d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ, _CMP_NEQ_UQ};
use std::ops::{Add, Mul, Neg, Sub};

use pulp::x86::V3;

use crate::lane_io::LaneIo;
use crate::lanes::Lane;
use crate::lanes_pair::{bit_masks, register_lanes};

/// Four f64 in one AVX register, with the token that proves the CPU has
/// AVX2.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Y4 {
    v: __m256d,
    simd: V3,
}

impl Y4 {
    #[inline(always)]
    fn with(self, v: __m256d) -> Self {
        Self { v, simd: self.simd }
    }

    /// A comparison's result (all bits set where yes) as bits.
    #[inline(always)]
    fn to_bits(self, m: __m256d) -> u8 {
        self.simd.avx._mm256_movemask_pd(m) as u8
    }
}

impl Add for Y4 {
    type Output = Self;
    #[inline(always)]
    fn add(self, r: Self) -> Self {
        self.with(self.simd.avx._mm256_add_pd(self.v, r.v))
    }
}

impl Sub for Y4 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, r: Self) -> Self {
        self.with(self.simd.avx._mm256_sub_pd(self.v, r.v))
    }
}

impl Mul for Y4 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, r: Self) -> Self {
        self.with(self.simd.avx._mm256_mul_pd(self.v, r.v))
    }
}

impl Neg for Y4 {
    type Output = Self;
    /// The sign bit flipped, as `-x` does (NaN and zero included).
    #[inline(always)]
    fn neg(self) -> Self {
        let a = self.simd.avx;
        self.with(a._mm256_xor_pd(self.v, a._mm256_set1_pd(-0.0)))
    }
}

impl Lane for Y4 {
    /// Bit `l` for lane `l`.
    type Mask = u8;
    #[inline(always)]
    fn like(self, x: f64) -> Self {
        self.with(self.simd.avx._mm256_set1_pd(x))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.with(self.simd.avx._mm256_sqrt_pd(self.v))
    }
    #[inline(always)]
    fn div(self, r: Self) -> Self {
        self.with(self.simd.avx._mm256_div_pd(self.v, r.v))
    }
    #[inline(always)]
    fn within(self, lo: Self, hi: Self) -> u8 {
        let a = self.simd.avx;
        self.to_bits(a._mm256_and_pd(
            a._mm256_cmp_pd::<_CMP_GE_OQ>(self.v, lo.v),
            a._mm256_cmp_pd::<_CMP_LE_OQ>(self.v, hi.v),
        ))
    }
    #[inline(always)]
    fn all() -> u8 {
        0b1111
    }
    bit_masks!(u8);
    /// The bits made a vector mask again (each lane's bit tested), then a
    /// blend. Only body drag takes it.
    #[inline(always)]
    fn select(m: u8, a: Self, b: Self) -> Self {
        let (x, x2) = (a.simd.avx, a.simd.avx2);
        let bit = x._mm256_set_epi64x(8, 4, 2, 1);
        let set = x2._mm256_cmpeq_epi64(
            x2._mm256_and_si256(x._mm256_set1_epi64x(i64::from(m)), bit),
            bit,
        );
        a.with(x._mm256_blendv_pd(b.v, a.v, x._mm256_castsi256_pd(set)))
    }
    /// As [`crate::lanes::Lanes`]'s: the ceiling above it, the floor below.
    #[inline(always)]
    fn clamp_between(self, floor: Self, ceil: Self) -> Self {
        let a = self.simd.avx;
        let capped = a._mm256_blendv_pd(
            self.v,
            ceil.v,
            a._mm256_cmp_pd::<_CMP_GT_OQ>(self.v, ceil.v),
        );
        self.with(a._mm256_blendv_pd(
            capped,
            floor.v,
            a._mm256_cmp_pd::<_CMP_LT_OQ>(self.v, floor.v),
        ))
    }
    /// `x != 0`, true for NaN as in Rust (unordered or not equal).
    #[inline(always)]
    fn nonzero(self) -> u8 {
        let a = self.simd.avx;
        self.to_bits(a._mm256_cmp_pd::<_CMP_NEQ_UQ>(self.v, a._mm256_setzero_pd()))
    }
}

register_lanes!(Y4, __m256d, 4);

impl Y4 {
    /// Zero in every lane.
    pub fn zero(simd: V3) -> Self {
        Self {
            v: simd.avx._mm256_setzero_pd(),
            simd,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes_pair::{check_each_lane_gives_the_bits_of_f64, Pair};

    #[test]
    fn each_lane_gives_the_bits_of_f64() {
        let Some(simd) = V3::try_new() else {
            eprintln!("this CPU has no AVX2: nothing to check");
            return;
        };
        check_each_lane_gives_the_bits_of_f64(Y4::zero(simd));
        // Two of them, as AVX-512's sixteen lanes are two registers: the
        // masks' halves of four bits.
        check_each_lane_gives_the_bits_of_f64(Pair::both(Y4::zero(simd)));
    }
}
