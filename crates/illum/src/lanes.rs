//! Lanes: one formula written once, evaluated for one value (`f32`) or for
//! eight at a time ([`F8`]).
//!
//! The rasterizer shades many points with the same material and lights
//! (every pixel of a Phong-shaded tile, every vertex for Gouraud, every
//! polygon for flat shading). The models whose formula depends only on
//! cosines (Lambert, Phong, Blinn–Phong) and the delta lights are written
//! over a [`Lane`], so that the scalar renderers and the eight-wide
//! rasterizer path run the same code. [`F8`] is a plain array whose
//! element-wise loops the compiler turns into SIMD instructions; every
//! operation is exactly IEEE (no fused multiply-add, no fast-math), so the
//! result does not depend on the instruction set the loops compile to.
//! Only [`Lane::pow`] differs between the two: `f32::powf` for one value;
//! for eight, repeated squaring for an integer exponent and a polynomial
//! exp2(m log2 x) otherwise, both within about m units in the last place.

use std::ops::{Add, Div, Mul, Neg, Sub};

use glam::Vec3;

/// A number type of one or several lanes.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A per-lane condition.
    type Mask: Copy;

    fn splat(v: f32) -> Self;
    fn max(self, other: Self) -> Self;
    fn min(self, other: Self) -> Self;
    fn sqrt(self) -> Self;
    /// x^m for x ≥ 0 (0^m = 0 for m > 0, x^0 = 1).
    fn pow(self, m: f32) -> Self;
    fn abs(self) -> Self;
    /// self > other, per lane.
    fn gt(self, other: Self) -> Self::Mask;
    /// self ≤ other, per lane.
    fn le(self, other: Self) -> Self::Mask;
    /// self = other, per lane.
    fn eq(self, other: Self) -> Self::Mask;
    /// Neither NaN nor ±∞, per lane.
    fn is_finite(self) -> Self::Mask;
    /// Both conditions, per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Either condition, per lane.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// The opposite condition, per lane.
    fn not(a: Self::Mask) -> Self::Mask;
    /// `a` where the mask holds, else `b`.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

impl Lane for f32 {
    type Mask = bool;

    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f32::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f32::min(self, other)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn pow(self, m: f32) -> Self {
        self.powf(m)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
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
    fn not(a: bool) -> bool {
        !a
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
}

/// Eight f32 lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F8(pub [f32; 8]);

/// The number of lanes of [`F8`].
pub const WIDTH: usize = 8;

impl F8 {
    // Plain index loops (not array::map or from_fn, which the optimizer
    // does not always see through) so that each compiles to vector code.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f32) -> Self {
        let mut r = [0.0; WIDTH];
        for (i, v) in r.iter_mut().enumerate() {
            *v = f(i);
        }
        Self(r)
    }

    /// The first eight values of `v`.
    #[inline(always)]
    pub fn load(v: &[f32]) -> Self {
        let mut r = [0.0; WIDTH];
        r.copy_from_slice(&v[..WIDTH]);
        Self(r)
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut r = self.0;
        for v in &mut r {
            *v = f(*v);
        }
        Self(r)
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut r = self.0;
        for (v, b) in r.iter_mut().zip(o.0) {
            *v = f(*v, b);
        }
        Self(r)
    }

    /// −1 where `f` holds for the lanes of self and o, else 0.
    #[inline(always)]
    fn compare(self, o: Self, f: impl Fn(f32, f32) -> bool) -> M8 {
        let mut r = [0; WIDTH];
        for (i, v) in r.iter_mut().enumerate() {
            *v = -(f(self.0[i], o.0[i]) as i32);
        }
        r
    }

    /// Whether the condition holds in lane i.
    #[inline(always)]
    pub fn lane(mask: M8, i: usize) -> bool {
        mask[i] != 0
    }
}

macro_rules! f8_op {
    ($trait:ident, $fn:ident, $op:tt) => {
        impl $trait for F8 {
            type Output = Self;
            #[inline(always)]
            fn $fn(self, o: Self) -> Self {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
f8_op!(Add, add, +);
f8_op!(Sub, sub, -);
f8_op!(Mul, mul, *);
f8_op!(Div, div, /);

impl Neg for F8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

/// Eight 32-bit integers (exact fixed-point arithmetic in lanes, and
/// per-lane conditions: −1 where one holds, 0 elsewhere).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct I8(pub [i32; WIDTH]);

impl I8 {
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> i32) -> Self {
        let mut r = [0; WIDTH];
        for (i, v) in r.iter_mut().enumerate() {
            *v = f(i);
        }
        Self(r)
    }

    #[inline(always)]
    pub fn splat(v: i32) -> Self {
        Self([v; WIDTH])
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(i32, i32) -> i32) -> Self {
        let mut r = self.0;
        for (v, b) in r.iter_mut().zip(o.0) {
            *v = f(*v, b);
        }
        Self(r)
    }

    /// The sums modulo 2^32.
    #[inline(always)]
    pub fn wrapping_add(self, o: Self) -> Self {
        self.zip(o, i32::wrapping_add)
    }

    #[inline(always)]
    pub fn or(self, o: Self) -> Self {
        self.zip(o, |a, b| a | b)
    }

    #[inline(always)]
    pub fn and(self, o: Self) -> Self {
        self.zip(o, |a, b| a & b)
    }

    /// The condition "≥ 0" per lane.
    #[inline(always)]
    pub fn non_negative(self) -> Self {
        self.zip(self, |a, _| -((a >= 0) as i32))
    }

    /// The condition "self < o" per lane.
    #[inline(always)]
    pub fn less_than(self, o: Self) -> Self {
        self.zip(o, |a, b| -((a < b) as i32))
    }

    /// `a` where `mask` holds, else `b`.
    #[inline(always)]
    pub fn select(mask: Self, a: Self, b: Self) -> Self {
        Self::from_fn(|i| (a.0[i] & mask.0[i]) | (b.0[i] & !mask.0[i]))
    }

    /// Whether every lane is 0 (as a condition: holds nowhere).
    #[inline(always)]
    pub fn none(self) -> bool {
        self.0.iter().fold(0, |a, &v| a | v) == 0
    }
}

/// A condition per lane of [`F8`]: all bits set (−1) where it holds, 0
/// elsewhere (the form vector comparisons produce).
pub type M8 = [i32; WIDTH];

impl Lane for F8 {
    type Mask = M8;

    #[inline(always)]
    fn splat(v: f32) -> Self {
        Self([v; WIDTH])
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // Written as a comparison (not f32::max) so that it compiles to one
        // vector instruction; the operands here are never NaN.
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }
    #[inline(always)]
    fn pow(self, m: f32) -> Self {
        if m.fract() == 0.0 && (1.0..=65536.0).contains(&m) {
            // An integer exponent (the course's m usually is): by squaring,
            // within a few units in the last place. Every factor below
            // 2^−63 counts as 0, so that no product is subnormal (subnormal
            // arithmetic is very slow); what that drops is below 2^−63.
            let tiny = F8::splat(f32::from_bits(0x2000_0000)); // 2^−63
            let zero = F8::splat(0.0);
            let flush = |x: F8| F8::select(x.gt(tiny), x, zero);
            let mut base = flush(self);
            let (mut e, mut r) = (m as u32, F8::splat(1.0));
            while e > 0 {
                if e & 1 == 1 {
                    r = flush(r * base);
                }
                e >>= 1;
                if e > 0 {
                    base = flush(base * base);
                }
            }
            r
        } else {
            self.map(|x| pow(x, m))
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f32::abs)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M8 {
        self.compare(o, |a, b| a > b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M8 {
        self.compare(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M8 {
        self.compare(o, |a, b| a == b)
    }
    #[inline(always)]
    fn is_finite(self) -> M8 {
        self.compare(self, |a, _| a.is_finite())
    }
    #[inline(always)]
    fn and(a: M8, b: M8) -> M8 {
        let mut r = a;
        for (v, b) in r.iter_mut().zip(b) {
            *v &= b;
        }
        r
    }
    #[inline(always)]
    fn or(a: M8, b: M8) -> M8 {
        let mut r = a;
        for (v, b) in r.iter_mut().zip(b) {
            *v |= b;
        }
        r
    }
    #[inline(always)]
    fn not(a: M8) -> M8 {
        let mut r = a;
        for v in &mut r {
            *v = !*v;
        }
        r
    }
    #[inline(always)]
    fn select(mask: M8, a: Self, b: Self) -> Self {
        Self::from_fn(|i| if mask[i] != 0 { a.0[i] } else { b.0[i] })
    }
}

/// log2 x for a normal x > 0: x = 2^e · s with s ∈ [√½, √2), and
/// ln s = 2 atanh t = 2 (t + t³/3 + … + t⁹/9), t = (s − 1)/(s + 1), |t| ≤ 0.172
/// (truncation error below 1e-9).
#[inline(always)]
fn log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut s = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let big = s > std::f32::consts::SQRT_2;
    s = if big { 0.5 * s } else { s };
    e += big as i32;
    let t = (s - 1.0) / (s + 1.0);
    let t2 = t * t;
    let series = 1.0 + t2 * (1.0 / 3.0 + t2 * (1.0 / 5.0 + t2 * (1.0 / 7.0 + t2 * (1.0 / 9.0))));
    e as f32 + (2.0 * std::f32::consts::LOG2_E) * t * series
}

/// 2^y for y ∈ [−126, 128): y = n + f with n an integer and |f| ≤ ½, and
/// 2^f = e^z, z = f ln 2, by its Taylor polynomial to z⁷ (error below 3e-9).
#[inline(always)]
fn exp2(y: f32) -> f32 {
    let y = y.clamp(-126.0, 127.0);
    // n = round(y) by adding 1.5·2^23, which leaves n in the low mantissa
    // bits (no float-to-integer conversion, which would not vectorize).
    const MAGIC: f32 = 12_582_912.0;
    let t = y + MAGIC;
    let n = t.to_bits() as i32 - MAGIC.to_bits() as i32;
    let z = (y - (t - MAGIC)) * std::f32::consts::LN_2;
    let p = 1.0
        + z * (1.0
            + z * (1.0 / 2.0
                + z * (1.0 / 6.0
                    + z * (1.0 / 24.0
                        + z * (1.0 / 120.0 + z * (1.0 / 720.0 + z * (1.0 / 5040.0)))))));
    p * f32::from_bits(((n + 127) as u32) << 23)
}

/// x^m for x ≥ 0 as exp2(m log2 x), branch-free: 0 for x below the
/// smallest normal f32 when m > 0, 1 when m = 0.
#[inline(always)]
pub fn pow(x: f32, m: f32) -> f32 {
    let y = m * log2(x.max(f32::MIN_POSITIVE));
    let v = if y < -126.0 { 0.0 } else { exp2(y) };
    if m == 0.0 {
        1.0
    } else if x < f32::MIN_POSITIVE {
        0.0
    } else {
        v
    }
}

/// A 3-vector of lanes (for one lane, a [`Vec3`] in other clothes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3<L> {
    pub x: L,
    pub y: L,
    pub z: L,
}

impl<L: Lane> V3<L> {
    #[inline(always)]
    pub fn splat(v: Vec3) -> Self {
        Self {
            x: L::splat(v.x),
            y: L::splat(v.y),
            z: L::splat(v.z),
        }
    }

    #[inline(always)]
    pub fn dot(self, o: Self) -> L {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub fn scale(self, s: L) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

/// Each component divided by `s`.
impl<L: Lane> Div<L> for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, s: L) -> Self {
        Self {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
}

impl<L: Lane> Add for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl<L: Lane> Neg for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.scale(L::splat(-1.0))
    }
}

impl<L: Lane> Sub for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

impl From<Vec3> for V3<f32> {
    #[inline(always)]
    fn from(v: Vec3) -> Self {
        Self {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<V3<f32>> for Vec3 {
    #[inline(always)]
    fn from(v: V3<f32>) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl<L> From<[L; 3]> for V3<L> {
    #[inline(always)]
    fn from([x, y, z]: [L; 3]) -> Self {
        Self { x, y, z }
    }
}

impl V3<F8> {
    /// Lane i.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(self.x.0[i], self.y.0[i], self.z.0[i])
    }

    /// Sets lane i.
    #[inline(always)]
    pub fn set_lane(&mut self, i: usize, v: Vec3) {
        (self.x.0[i], self.y.0[i], self.z.0[i]) = (v.x, v.y, v.z);
    }

    /// Lane i from `f(i)`.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> Vec3) -> Self {
        let mut v = [Vec3::ZERO; WIDTH];
        for (i, v) in v.iter_mut().enumerate() {
            *v = f(i);
        }
        Self {
            x: F8::from_fn(|i| v[i].x),
            y: F8::from_fn(|i| v[i].y),
            z: F8::from_fn(|i| v[i].z),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow_agrees_with_double_precision() {
        // Against f64::powf over the bases and exponents the models use.
        // m log2 x carries log2's f32 rounding times m, so the relative
        // error grows with |m log2 x|: 4e-6 down to results of 1e-6, 2e-5
        // down to 1e-30.
        let (mut worst, mut worst_tiny): (f64, f64) = (0.0, 0.0);
        for m in [0.5f32, 1.0, 2.0, 5.0, 32.0, 100.0, 1000.0, 10000.0] {
            for i in 0..=4000 {
                let x = i as f32 / 4000.0;
                let want = (x as f64).powf(m as f64);
                let got = pow(x, m) as f64;
                let error = (got - want).abs() / want;
                if want > 1e-6 {
                    worst = worst.max(error);
                } else if want > 1e-30 {
                    worst_tiny = worst_tiny.max(error);
                } else {
                    assert!(got < 1e-29, "{x}^{m} = {got}, want {want}");
                }
            }
        }
        assert!(worst < 4e-6, "worst relative error {worst}");
        assert!(worst_tiny < 2e-5, "worst relative error {worst_tiny}");
    }

    #[test]
    fn eight_lane_pow_agrees_with_double_precision() {
        // Integer exponents go by squaring, the others by exp2(m log2 x);
        // either way the rounding error grows with m, to about m ε.
        for m in [1.0f32, 2.0, 7.5, 32.0, 100.0, 1000.0] {
            let tolerance = (m as f64 + 32.0) * f32::EPSILON as f64;
            for i in 0..500 {
                let x = F8::from_fn(|k| (i * 8 + k) as f32 / 4000.0);
                let got = x.pow(m);
                for k in 0..WIDTH {
                    let want = (x.0[k] as f64).powf(m as f64);
                    let got = got.0[k] as f64;
                    if want > 1e-6 {
                        let error = (got - want).abs() / want;
                        assert!(error < tolerance, "{}^{m}: {got} vs {want}", x.0[k]);
                    } else {
                        assert!(got <= 1.001e-6, "{}^{m}: {got} vs {want}", x.0[k]);
                    }
                }
            }
        }
    }

    #[test]
    fn pow_edge_cases() {
        assert_eq!(pow(0.0, 32.0), 0.0);
        assert_eq!(pow(0.0, 0.0), 1.0);
        assert_eq!(pow(0.3, 0.0), 1.0);
        assert_eq!(pow(1.0, 1e4), 1.0);
        assert_eq!(pow(1e-39, 2.0), 0.0); // subnormal base
        assert!((pow(2.0, 10.0) - 1024.0).abs() < 1e-3);
    }

    #[test]
    fn eight_lanes_compute_what_one_lane_computes() {
        let a = F8::from_fn(|i| i as f32 * 0.37 - 1.0);
        let b = F8::from_fn(|i| 2.5 - i as f32 * 0.61);
        let r = (a * b + a / b - b).max(a).sqrt();
        for i in 0..WIDTH {
            let (x, y) = (a.0[i], b.0[i]);
            let want = (x * y + x / y - y).max(x).sqrt();
            assert_eq!(r.0[i].to_bits(), want.to_bits(), "lane {i}");
        }
        let m = a.gt(b);
        let s = F8::select(m, a, b);
        for i in 0..WIDTH {
            assert_eq!(s.0[i], if a.0[i] > b.0[i] { a.0[i] } else { b.0[i] });
        }
    }
}
