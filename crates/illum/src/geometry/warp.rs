//! Uniform numbers to points of the unit circle and the unit sphere.
//!
//! [`unit_circle`]: the point at a fraction u of a turn, (cos 2πu, sin 2πu),
//! which every sampling routine that draws an azimuth φ = 2πu needs. The
//! turn is cut into octants: u = (k + f)/8 with k ∈ {0, …, 7} and
//! f ∈ [0, 1). In octant k the angle left, θ = f·π/4 (or (1 − f)·π/4 in
//! the odd octants, which are mirror images), lies in [0, π/4], where the
//! Taylor series of sin θ to θ⁹ and of cos θ to θ¹⁰ are within 2·10⁻⁹ of
//! the exact values; the octant's symmetry (a swap of sin and cos, sign
//! flips) then places the point. No call to the math library, and no
//! rounding of 2πu (up to 2.4·10⁻⁷ of φ near a full turn) either.

use std::f32::consts::FRAC_PI_4;

use glam::{Vec2, Vec3};

/// (cos 2πu, sin 2πu) for u ∈ [0, 1), within 2·10⁻⁷ of the exact values.
#[inline]
pub fn unit_circle(u: f32) -> (f32, f32) {
    let x = 8.0 * u;
    // `as` saturates: a u outside [0, 1) (or NaN) lands in octant 0 or 7.
    let k = (x as u32).min(7);
    let f = x - k as f32;
    // The octant is random, so it is applied with bit operations, not
    // branches (the compiler turns float selects into jumps): in the odd
    // octants θ = (1 − f)·π/4 = (1 + (−f))·π/4, exactly.
    let odd = k & 1;
    let theta = FRAC_PI_4 * (odd as f32 + flip_sign(f, odd));
    let t2 = theta * theta;
    let sin = theta
        * (1.0
            + t2 * (-1.0 / 6.0
                + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let cos = 1.0
        + t2 * (-0.5
            + t2 * (1.0 / 24.0
                + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0 + t2 * (-1.0 / 3_628_800.0)))));
    // Octants 1, 2, 5, 6 measure θ from the y axis; 2–5 lie left of it,
    // 4–7 below the x axis.
    let swap = (((k + 1) >> 1) & 1).wrapping_neg();
    let (c, s) = (
        f32::from_bits((sin.to_bits() & swap) | (cos.to_bits() & !swap)),
        f32::from_bits((cos.to_bits() & swap) | (sin.to_bits() & !swap)),
    );
    (
        flip_sign(c, !((k + 6) >> 2) & 1),
        flip_sign(s, (k >> 2) & 1),
    )
}

/// −x if `bit` is 1, x if it is 0.
#[inline(always)]
fn flip_sign(x: f32, bit: u32) -> f32 {
    f32::from_bits(x.to_bits() ^ (bit << 31))
}

/// A direction uniform over the unit sphere (density 1/(4π)):
/// z = 1 − 2u₁, φ = 2πu₂.
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (c, s) = unit_circle(u.y);
    Vec3::new(r * c, r * s, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_double_precision_sine_and_cosine_over_the_turn() {
        let mut us: Vec<f32> = (0..200_000).map(|i| i as f32 / 200_000.0).collect();
        // Octant boundaries and their neighbours, and the largest u below 1.
        for k in 0..=8 {
            let b = k as f32 / 8.0;
            us.extend([b, b.next_up(), b.next_down()]);
        }
        us.push(1.0f32.next_down());
        for u in us.into_iter().filter(|u| (0.0..1.0).contains(u)) {
            let (c, s) = unit_circle(u);
            let phi = std::f64::consts::TAU * u as f64;
            let (ec, es) = (phi.cos(), phi.sin());
            assert!(
                (c as f64 - ec).abs() < 2e-7 && (s as f64 - es).abs() < 2e-7,
                "u = {u}: ({c}, {s}) against ({ec}, {es})"
            );
        }
    }

    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(unit_circle(0.0), (1.0, 0.0));
        assert_eq!(unit_circle(0.25), (0.0, 1.0));
        assert_eq!(unit_circle(0.5), (-1.0, 0.0));
        assert_eq!(unit_circle(0.75), (0.0, -1.0));
    }
}
