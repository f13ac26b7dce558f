//! Four f32 lanes in one SSE register: the three vertices of a triangle
//! (and a fourth, padding lane) transformed and combined at once by the
//! ray–triangle test. Every operation is exactly IEEE, lane by lane, so a
//! lane holds the bits the same scalar operation gives. On x86-64 the
//! lanes are an `__m128` (SSE is part of the baseline instruction set);
//! elsewhere a plain array (also built for the tests on x86-64, which
//! check both against the scalar operations).

#[cfg(target_arch = "x86_64")]
pub use sse::F4;

#[cfg(not(target_arch = "x86_64"))]
pub use portable::F4;

#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
pub use avx::F4x2;

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
pub use pair::F4x2;

use std::ops::{Add, Mul, Sub};

/// `Add`, `Sub` and `Mul` for a lane type, each from the expression that
/// combines the lanes of `a` and `b`.
macro_rules! lane_ops {
    ($t:ty, |$a:ident, $b:ident| { $($op:ident::$f:ident => $body:expr),+ $(,)? }) => {
        $(
            impl $op for $t {
                type Output = Self;
                #[inline(always)]
                fn $f(self, $b: Self) -> Self {
                    let $a = self;
                    $body
                }
            }
        )+
    };
}

/// The lane operations the triangle test is written in, the same for one
/// triangle's lanes ([`F4`]) and two's ([`F4x2`]).
pub trait Lanes: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// v in every lane.
    fn splat(v: f32) -> Self;
    /// (a1, a2, a0, a3) in every four lanes: each of the first three lanes
    /// takes the next one's value.
    fn next(self) -> Self;
    /// (a2, a0, a1, a3) in every four lanes: each of the first three lanes
    /// takes the previous one's value.
    fn previous(self) -> Self;
}

/// Two sets of four lanes (the vertices of two triangles, tested
/// together): the operations of [`F4`] on both halves at once; comparisons
/// give the first half's lanes as bits 0–3 and the second's as bits 4–7.
/// One AVX register where the build targets AVX2 (x86-64-v3, the default
/// here), else two [`F4`].
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
mod avx {
    use std::arch::x86_64::*;
    use std::ops::{Add, Mul, Sub};

    use super::{F4, Lanes};

    #[derive(Clone, Copy)]
    pub struct F4x2(__m256);

    // SAFETY (every `unsafe` in this module): the build targets AVX2, so
    // the processor has it.
    impl F4x2 {
        #[inline(always)]
        pub fn load(a: &[f32; 4], b: &[f32; 4]) -> Self {
            Self(unsafe { _mm256_loadu2_m128(b.as_ptr(), a.as_ptr()) })
        }

        /// Half k (0 or 1).
        #[inline(always)]
        pub fn half(self, k: usize) -> F4 {
            let h = if k == 0 {
                unsafe { _mm256_castps256_ps128(self.0) }
            } else {
                unsafe { _mm256_extractf128_ps::<1>(self.0) }
            };
            F4::from_register(h)
        }

        /// The lanes where self < o, as bits (NaN compares false).
        #[inline(always)]
        pub fn lt(self, o: Self) -> u32 {
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0)) as u32 }
        }

        /// The lanes where self > o, as bits (NaN compares false).
        #[inline(always)]
        pub fn gt(self, o: Self) -> u32 {
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(self.0, o.0)) as u32 }
        }

        /// The lanes where self == o, as bits (NaN compares false).
        #[inline(always)]
        pub fn eq(self, o: Self) -> u32 {
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0)) as u32 }
        }
    }

    impl Lanes for F4x2 {
        #[inline(always)]
        fn splat(v: f32) -> Self {
            Self(unsafe { _mm256_set1_ps(v) })
        }

        #[inline(always)]
        fn next(self) -> Self {
            Self(unsafe { _mm256_permute_ps::<0b11_00_10_01>(self.0) })
        }

        #[inline(always)]
        fn previous(self) -> Self {
            Self(unsafe { _mm256_permute_ps::<0b11_01_00_10>(self.0) })
        }
    }

    lane_ops!(F4x2, |a, b| {
        Add::add => Self(unsafe { _mm256_add_ps(a.0, b.0) }),
        Sub::sub => Self(unsafe { _mm256_sub_ps(a.0, b.0) }),
        Mul::mul => Self(unsafe { _mm256_mul_ps(a.0, b.0) }),
    });
}

/// [`F4x2`] as two [`F4`].
#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "avx2"))))]
mod pair {
    use std::ops::{Add, Mul, Sub};

    use super::{F4, Lanes};

    #[derive(Clone, Copy)]
    pub struct F4x2([F4; 2]);

    impl F4x2 {
        #[inline(always)]
        pub fn load(a: &[f32; 4], b: &[f32; 4]) -> Self {
            Self([F4::load(a), F4::load(b)])
        }

        /// Half k (0 or 1).
        #[inline(always)]
        pub fn half(self, k: usize) -> F4 {
            self.0[k]
        }

        #[inline(always)]
        pub fn lt(self, o: Self) -> u32 {
            self.0[0].lt(o.0[0]) | self.0[1].lt(o.0[1]) << 4
        }

        #[inline(always)]
        pub fn gt(self, o: Self) -> u32 {
            self.0[0].gt(o.0[0]) | self.0[1].gt(o.0[1]) << 4
        }

        #[inline(always)]
        pub fn eq(self, o: Self) -> u32 {
            self.0[0].eq(o.0[0]) | self.0[1].eq(o.0[1]) << 4
        }
    }

    impl Lanes for F4x2 {
        #[inline(always)]
        fn splat(v: f32) -> Self {
            Self([F4::splat(v); 2])
        }

        #[inline(always)]
        fn next(self) -> Self {
            Self(self.0.map(F4::next))
        }

        #[inline(always)]
        fn previous(self) -> Self {
            Self(self.0.map(F4::previous))
        }
    }

    lane_ops!(F4x2, |a, b| {
        Add::add => Self([a.0[0] + b.0[0], a.0[1] + b.0[1]]),
        Sub::sub => Self([a.0[0] - b.0[0], a.0[1] - b.0[1]]),
        Mul::mul => Self([a.0[0] * b.0[0], a.0[1] * b.0[1]]),
    });
}

#[cfg(target_arch = "x86_64")]
mod sse {
    use std::arch::x86_64::*;
    use std::ops::{Add, Mul, Sub};

    use super::Lanes;

    #[derive(Clone, Copy)]
    pub struct F4(__m128);

    // SAFETY (every `unsafe` in this module, besides the pointers below):
    // SSE is part of every x86-64 processor.
    impl F4 {
        /// The lanes of an SSE register.
        #[cfg_attr(not(target_feature = "avx2"), allow(dead_code))]
        #[inline(always)]
        pub(super) fn from_register(v: __m128) -> Self {
            Self(v)
        }

        #[inline(always)]
        pub fn load(v: &[f32; 4]) -> Self {
            // SAFETY: `v` holds four f32 values.
            Self(unsafe { _mm_loadu_ps(v.as_ptr()) })
        }

        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            let mut a = [0.0; 4];
            // SAFETY: `a` holds four f32 values.
            unsafe { _mm_storeu_ps(a.as_mut_ptr(), self.0) };
            a
        }

        /// Lane 0.
        #[inline(always)]
        pub fn first(self) -> f32 {
            unsafe { _mm_cvtss_f32(self.0) }
        }

        /// |a| per lane.
        #[inline(always)]
        pub fn abs(self) -> Self {
            Self(unsafe { _mm_andnot_ps(_mm_set1_ps(-0.0), self.0) })
        }

        /// The larger of the two per lane (for numbers; with a NaN, `o`).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            Self(unsafe { _mm_max_ps(self.0, o.0) })
        }

        /// The lanes where self < o, as bits (NaN compares false).
        #[inline(always)]
        pub fn lt(self, o: Self) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmplt_ps(self.0, o.0)) as u32 }
        }

        /// The lanes where self > o, as bits (NaN compares false).
        #[inline(always)]
        pub fn gt(self, o: Self) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmpgt_ps(self.0, o.0)) as u32 }
        }

        /// The lanes where self == o, as bits (NaN compares false).
        #[inline(always)]
        pub fn eq(self, o: Self) -> u32 {
            unsafe { _mm_movemask_ps(_mm_cmpeq_ps(self.0, o.0)) as u32 }
        }
    }

    impl Lanes for F4 {
        #[inline(always)]
        fn splat(v: f32) -> Self {
            Self(unsafe { _mm_set1_ps(v) })
        }

        #[inline(always)]
        fn next(self) -> Self {
            Self(unsafe { _mm_shuffle_ps::<0b11_00_10_01>(self.0, self.0) })
        }

        #[inline(always)]
        fn previous(self) -> Self {
            Self(unsafe { _mm_shuffle_ps::<0b11_01_00_10>(self.0, self.0) })
        }
    }

    lane_ops!(F4, |a, b| {
        Add::add => Self(unsafe { _mm_add_ps(a.0, b.0) }),
        Sub::sub => Self(unsafe { _mm_sub_ps(a.0, b.0) }),
        Mul::mul => Self(unsafe { _mm_mul_ps(a.0, b.0) }),
    });
}

#[cfg(any(test, not(target_arch = "x86_64")))]
mod portable {
    use std::ops::{Add, Mul, Sub};

    use super::Lanes;

    #[derive(Clone, Copy)]
    pub struct F4([f32; 4]);

    /// The lanes of the `f` comparison that hold, as bits 0–3.
    fn mask(a: [f32; 4], b: [f32; 4], f: impl Fn(f32, f32) -> bool) -> u32 {
        (0..4).fold(0, |m, i| m | (f(a[i], b[i]) as u32) << i)
    }

    impl F4 {
        #[inline(always)]
        pub fn load(v: &[f32; 4]) -> Self {
            Self(*v)
        }

        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            self.0
        }

        /// Lane 0.
        #[inline(always)]
        pub fn first(self) -> f32 {
            self.0[0]
        }

        /// |a| per lane.
        #[inline(always)]
        pub fn abs(self) -> Self {
            Self(self.0.map(f32::abs))
        }

        /// The larger of the two per lane (for numbers; with a NaN, `o`).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            Self(std::array::from_fn(|i| {
                if self.0[i] > o.0[i] {
                    self.0[i]
                } else {
                    o.0[i]
                }
            }))
        }

        /// The lanes where self < o, as bits (NaN compares false).
        #[inline(always)]
        pub fn lt(self, o: Self) -> u32 {
            mask(self.0, o.0, |a, b| a < b)
        }

        /// The lanes where self > o, as bits (NaN compares false).
        #[inline(always)]
        pub fn gt(self, o: Self) -> u32 {
            mask(self.0, o.0, |a, b| a > b)
        }

        /// The lanes where self == o, as bits (NaN compares false).
        #[inline(always)]
        pub fn eq(self, o: Self) -> u32 {
            mask(self.0, o.0, |a, b| a == b)
        }
    }

    impl Lanes for F4 {
        #[inline(always)]
        fn splat(v: f32) -> Self {
            Self([v; 4])
        }

        #[inline(always)]
        fn next(self) -> Self {
            let a = self.0;
            Self([a[1], a[2], a[0], a[3]])
        }

        #[inline(always)]
        fn previous(self) -> Self {
            let a = self.0;
            Self([a[2], a[0], a[1], a[3]])
        }
    }

    lane_ops!(F4, |a, b| {
        Add::add => Self(std::array::from_fn(|i| a.0[i] + b.0[i])),
        Sub::sub => Self(std::array::from_fn(|i| a.0[i] - b.0[i])),
        Mul::mul => Self(std::array::from_fn(|i| a.0[i] * b.0[i])),
    });
}

#[cfg(test)]
mod tests {
    use super::Lanes;

    /// A test of one implementation of the lanes against the scalar
    /// operations, bit for bit.
    macro_rules! lanes_test {
        ($name:ident, $lanes:ty) => {
            #[test]
            fn $name() {
                type F4 = $lanes;
                let a = [1.5f32, -0.0, f32::NAN, 3.0e-39];
                let b = [0.1f32, 0.0, 2.0, -7.25];
                let (x, y) = (F4::load(&a), F4::load(&b));
                let bits = |v: [f32; 4]| v.map(f32::to_bits);
                for (got, op) in [
                    (
                        (x + y).to_array(),
                        (|p: f32, q: f32| p + q) as fn(f32, f32) -> f32,
                    ),
                    ((x - y).to_array(), |p, q| p - q),
                    ((x * y).to_array(), |p, q| p * q),
                ] {
                    assert_eq!(bits(got), bits(std::array::from_fn(|i| op(a[i], b[i]))));
                }
                assert_eq!(bits(F4::splat(2.5).to_array()), bits([2.5; 4]));
                assert_eq!(bits(y.abs().to_array()), bits(b.map(f32::abs)));
                assert_eq!(x.first().to_bits(), a[0].to_bits());
                // The larger number; with a NaN in a lane, the second operand.
                assert_eq!(bits(x.max(y).to_array()), bits([1.5, 0.0, 2.0, 3.0e-39]));
                assert_eq!(bits(x.next().to_array()), bits([a[1], a[2], a[0], a[3]]));
                assert_eq!(
                    bits(x.previous().to_array()),
                    bits([a[2], a[0], a[1], a[3]])
                );
                // 1.5 > 0.1; −0 == 0; NaN compares false; 3e-39 > −7.25.
                assert_eq!(x.lt(y), 0b0000);
                assert_eq!(x.gt(y), 0b1001);
                assert_eq!(x.eq(y), 0b0010);
                assert_eq!(y.lt(x), 0b1001);
            }
        };
    }

    /// A test of one implementation of [`super::F4x2`]: each half gives
    /// what [`super::F4`] gives, bit for bit.
    macro_rules! pair_test {
        ($name:ident, $pair:ty) => {
            #[test]
            fn $name() {
                use super::F4;
                type P = $pair;
                let a = [1.5f32, -0.0, f32::NAN, 3.0e-39];
                let b = [0.1f32, 0.0, 2.0, -7.25];
                let c = [-2.0f32, 5.0, 0.0, f32::INFINITY];
                let (x, y) = (P::load(&a, &c), P::load(&b, &a));
                let (xs, ys) = ([F4::load(&a), F4::load(&c)], [F4::load(&b), F4::load(&a)]);
                let bits = |v: F4| v.to_array().map(f32::to_bits);
                for k in 0..2 {
                    let (p, q) = (xs[k], ys[k]);
                    assert_eq!(bits((x + y).half(k)), bits(p + q));
                    assert_eq!(bits((x - y).half(k)), bits(p - q));
                    assert_eq!(bits((x * y).half(k)), bits(p * q));
                    assert_eq!(bits(x.next().half(k)), bits(p.next()));
                    assert_eq!(bits(x.previous().half(k)), bits(p.previous()));
                    assert_eq!(bits(P::splat(2.5).half(k)), bits(F4::splat(2.5)));
                    assert_eq!(x.lt(y) >> (4 * k) & 15, p.lt(q));
                    assert_eq!(x.gt(y) >> (4 * k) & 15, p.gt(q));
                    assert_eq!(x.eq(y) >> (4 * k) & 15, p.eq(q));
                }
            }
        };
    }

    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    pair_test!(avx_pairs_give_the_lanes_bits, super::avx::F4x2);
    pair_test!(paired_lanes_give_the_lanes_bits, super::pair::F4x2);

    #[cfg(target_arch = "x86_64")]
    lanes_test!(sse_lanes_give_the_scalar_operations_bits, super::sse::F4);
    lanes_test!(
        portable_lanes_give_the_scalar_operations_bits,
        super::portable::F4
    );
}
