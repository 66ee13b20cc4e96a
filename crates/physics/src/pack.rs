//! Four f64 side by side, for [`crate::packed`]'s step: AVX's 256-bit
//! registers where the CPU has AVX2 ([`Avx`], found at run time), else four
//! f64 in an array ([`Portable`], which the compiler vectorises as it can:
//! SSE2, wasm SIMD). The AVX one is written with explicit AVX operations:
//! as arrays, the compiler drops a vector's unused fourth lane and splits
//! each operation into a pair and a single.

use glam::DVec3;

use crate::lanes::Lanes;

/// The operations the step needs on four f64 side by side, lane by lane
/// unless named otherwise; none fuses a multiply and an add.
pub(crate) trait Pack: Copy {
    type V: Copy;
    type M: Copy;
    fn splat(self, x: f64) -> Self::V;
    fn set(self, a: [f64; 4]) -> Self::V;
    fn get(self, v: Self::V) -> [f64; 4];
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// Lane `I` in every lane.
    fn lane<const I: usize>(self, v: Self::V) -> Self::V;
    /// `(y, z, x, _)`.
    fn yzx(self, v: Self::V) -> Self::V;
    /// `(z, x, y, _)`.
    fn zxy(self, v: Self::V) -> Self::V;
    /// `lo <= j <= hi` (false where any is NaN).
    fn within(self, j: Self::V, lo: Self::V, hi: Self::V) -> Self::M;
    /// Whether every lane says yes.
    fn all(self, m: Self::M) -> bool;
    /// `propeller::clamp_j`: below `lo` `lo`, above `hi` `hi`, else `j`.
    fn clamp(self, j: Self::V, lo: Self::V, hi: Self::V) -> Self::V;

    #[inline(always)]
    fn load(self, p: &Lanes<4>) -> Self::V {
        self.set(p.0)
    }
    #[inline(always)]
    fn v3(self, v: DVec3) -> Self::V {
        self.set([v.x, v.y, v.z, 0.0])
    }
    /// [`V3::cross`]: `(a.y b.z - b.y a.z, ...)`.
    #[inline(always)]
    fn cross(self, a: Self::V, b: Self::V) -> Self::V {
        let l = self.mul(self.yzx(a), self.zxy(b));
        self.sub(l, self.mul(self.yzx(b), self.zxy(a)))
    }
    /// [`V3::dot`]: `(x x' + y y') + z z'`.
    #[inline(always)]
    fn dot(self, a: Self::V, b: Self::V) -> f64 {
        let [x, y, z, _] = self.get(self.mul(a, b));
        (x + y) + z
    }
    /// `a * k` for the scalar `k`.
    #[inline(always)]
    fn scale(self, a: Self::V, k: f64) -> Self::V {
        self.mul(a, self.splat(k))
    }
}

/// Four f64 in an array, lane by lane (what the compiler makes of it).
#[derive(Clone, Copy)]
pub(crate) struct Portable;

impl Pack for Portable {
    type V = [f64; 4];
    type M = [bool; 4];
    #[inline(always)]
    fn splat(self, x: f64) -> [f64; 4] {
        [x; 4]
    }
    #[inline(always)]
    fn set(self, a: [f64; 4]) -> [f64; 4] {
        a
    }
    #[inline(always)]
    fn get(self, v: [f64; 4]) -> [f64; 4] {
        v
    }
    #[inline(always)]
    fn add(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| a[i] + b[i])
    }
    #[inline(always)]
    fn sub(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| a[i] - b[i])
    }
    #[inline(always)]
    fn mul(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| a[i] * b[i])
    }
    #[inline(always)]
    fn lane<const I: usize>(self, v: [f64; 4]) -> [f64; 4] {
        [v[I]; 4]
    }
    #[inline(always)]
    fn yzx(self, v: [f64; 4]) -> [f64; 4] {
        [v[1], v[2], v[0], v[3]]
    }
    #[inline(always)]
    fn zxy(self, v: [f64; 4]) -> [f64; 4] {
        [v[2], v[0], v[1], v[3]]
    }
    #[inline(always)]
    fn within(self, j: [f64; 4], lo: [f64; 4], hi: [f64; 4]) -> [bool; 4] {
        std::array::from_fn(|i| j[i] >= lo[i] && j[i] <= hi[i])
    }
    #[inline(always)]
    fn all(self, m: [bool; 4]) -> bool {
        m.iter().all(|m| *m)
    }
    #[inline(always)]
    fn clamp(self, j: [f64; 4], lo: [f64; 4], hi: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|i| crate::propeller::clamp_j(j[i], lo[i], hi[i]))
    }
}

/// AVX's 256-bit registers (only where the CPU has AVX2: the token is
/// pulp's proof that it does).
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(crate) struct Avx(pub(crate) pulp::x86::V3);

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::{__m256d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ};

    use super::{Avx, Pack};

    /// `permute4x64`'s immediate for lanes `(a, b, c, d)`.
    const fn order(a: i32, b: i32, c: i32, d: i32) -> i32 {
        a | (b << 2) | (c << 4) | (d << 6)
    }

    impl Pack for Avx {
        type V = __m256d;
        type M = __m256d;
        #[inline(always)]
        fn splat(self, x: f64) -> __m256d {
            self.0.avx._mm256_set1_pd(x)
        }
        #[inline(always)]
        fn set(self, a: [f64; 4]) -> __m256d {
            pulp::cast(a)
        }
        #[inline(always)]
        fn get(self, v: __m256d) -> [f64; 4] {
            pulp::cast(v)
        }
        #[inline(always)]
        fn add(self, a: __m256d, b: __m256d) -> __m256d {
            self.0.avx._mm256_add_pd(a, b)
        }
        #[inline(always)]
        fn sub(self, a: __m256d, b: __m256d) -> __m256d {
            self.0.avx._mm256_sub_pd(a, b)
        }
        #[inline(always)]
        fn mul(self, a: __m256d, b: __m256d) -> __m256d {
            self.0.avx._mm256_mul_pd(a, b)
        }
        #[inline(always)]
        fn lane<const I: usize>(self, v: __m256d) -> __m256d {
            let a = self.0.avx2;
            match I {
                0 => a._mm256_permute4x64_pd::<{ order(0, 0, 0, 0) }>(v),
                1 => a._mm256_permute4x64_pd::<{ order(1, 1, 1, 1) }>(v),
                2 => a._mm256_permute4x64_pd::<{ order(2, 2, 2, 2) }>(v),
                _ => a._mm256_permute4x64_pd::<{ order(3, 3, 3, 3) }>(v),
            }
        }
        #[inline(always)]
        fn yzx(self, v: __m256d) -> __m256d {
            self.0
                .avx2
                ._mm256_permute4x64_pd::<{ order(1, 2, 0, 3) }>(v)
        }
        #[inline(always)]
        fn zxy(self, v: __m256d) -> __m256d {
            self.0
                .avx2
                ._mm256_permute4x64_pd::<{ order(2, 0, 1, 3) }>(v)
        }
        #[inline(always)]
        fn within(self, j: __m256d, lo: __m256d, hi: __m256d) -> __m256d {
            let a = self.0.avx;
            a._mm256_and_pd(
                a._mm256_cmp_pd::<_CMP_GE_OQ>(j, lo),
                a._mm256_cmp_pd::<_CMP_LE_OQ>(j, hi),
            )
        }
        #[inline(always)]
        fn all(self, m: __m256d) -> bool {
            self.0.avx._mm256_movemask_pd(m) == 0b1111
        }
        #[inline(always)]
        fn clamp(self, j: __m256d, lo: __m256d, hi: __m256d) -> __m256d {
            let a = self.0.avx;
            let below_ceiling = a._mm256_blendv_pd(j, hi, a._mm256_cmp_pd::<_CMP_GT_OQ>(j, hi));
            a._mm256_blendv_pd(below_ceiling, lo, a._mm256_cmp_pd::<_CMP_LT_OQ>(j, lo))
        }
    }
}
