use glam::Vec3;

/// γ_n = n ε / (1 − n ε), the bound on the relative error of n rounded
/// floating-point operations (ε = 2⁻²⁴, half an ulp of 1 in f32).
pub const fn gamma(n: i32) -> f32 {
    let e = f32::EPSILON * 0.5;
    (n as f32 * e) / (1.0 - n as f32 * e)
}

/// The point p = b₀ p₀ + b₁ p₁ + b₂ p₂ of the triangle (p₀, p₁, p₂) at
/// barycentric weights b, and the bound γ₇ (|b₀ p₀| + |b₁ p₁| + |b₂ p₂|) on
/// the error of each of its components (pbrt 3rd ed. §3.9.4): a hit point
/// recomputed from the surface rather than o + t·d.
#[inline(always)]
pub fn barycentric_point(p: [Vec3; 3], b: [f32; 3]) -> (Vec3, Vec3) {
    let ([p0, p1, p2], [b0, b1, b2]) = (p, b);
    let point = b0 * p0 + b1 * p1 + b2 * p2;
    let error = gamma(7) * ((b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs());
    (point, error)
}

/// Moves a ray origin `p` off the surface it lies on, so that the new ray
/// cannot hit that surface again (no shadow acne) while staying as close as
/// the arithmetic allows (no light leaking through thin gaps).
///
/// `p_error` bounds the absolute error of each component of `p`; `n` is the
/// geometric normal on the side the ray leaves into. The point is moved along
/// n by d = |n| · p_error, the distance at which the error box no longer
/// reaches the surface's plane, then rounded one more ulp away (Pharr, Jakob
/// and Humphreys, "Physically Based Rendering", 3rd ed., §3.9).
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let offset = d * n;
    let o = p + offset;
    let step = |o: f32, offset: f32| ulp_step(o, (offset > 0.0) as i32 - (offset < 0.0) as i32);
    Vec3::new(
        step(o.x, offset.x),
        step(o.y, offset.y),
        step(o.z, offset.z),
    )
}

/// x moved `step` (−1, 0 or 1) ulps towards +∞, without branches (the
/// offset's signs follow the normal, which no branch predictor can
/// follow): on the f32 values ordered as integers, where both zeros are 0.
/// As `next_up` and `next_down` for finite x, except that −0 stepped by 0
/// and −min stepped up come out as +0 (equal values); infinities and NaN
/// stay as they are.
#[inline(always)]
fn ulp_step(x: f32, step: i32) -> f32 {
    // An involution between the bits of an f32 and its rank.
    let order = |b: i32| if b >= 0 { b } else { i32::MIN.wrapping_sub(b) };
    let stepped = f32::from_bits(order(order(x.to_bits() as i32).wrapping_add(step)) as u32);
    if x.is_finite() { stepped } else { x }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_of_one_ulp_is_next_up_and_next_down() {
        for x in [
            1.0f32,
            -1.0,
            3.5e-3,
            -7.25e8,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            f32::MAX,
            0.0,
            -0.0,
        ] {
            if x != -1e-45 {
                assert_eq!(ulp_step(x, 1).to_bits(), x.next_up().to_bits(), "{x:e} up");
            }
            assert_eq!(
                ulp_step(x, -1).to_bits(),
                x.next_down().to_bits(),
                "{x:e} down"
            );
            assert_eq!(ulp_step(x, 0), x);
        }
        // The one difference: from −min up, +0 where next_up gives −0.
        assert_eq!(ulp_step(-1e-45, 1).to_bits(), 0);
        assert_eq!(ulp_step(f32::INFINITY, 1), f32::INFINITY);
        assert!(ulp_step(f32::NAN, -1).is_nan());
    }

    #[test]
    fn offset_leaves_the_error_box_on_the_side_of_the_normal() {
        let n = Vec3::new(0.3, -0.8, 0.52).normalize();
        for p in [
            Vec3::ZERO,
            Vec3::new(1e4, -2e4, 3.5),
            Vec3::new(-555.0, 548.8, 1e-3),
        ] {
            let err = gamma(7) * p.abs() + Vec3::splat(1e-9);
            let q = offset_ray_origin(p, err, n);
            // Every corner of the error box around p stays behind the plane
            // through q with normal n.
            for corner in 0..8 {
                let s = Vec3::new(
                    if corner & 1 == 0 { -1.0 } else { 1.0 },
                    if corner & 2 == 0 { -1.0 } else { 1.0 },
                    if corner & 4 == 0 { -1.0 } else { 1.0 },
                );
                // (The farthest corner lies on that plane exactly, up to rounding.)
                let d = n.abs().dot(err);
                assert!(
                    (q - (p + s * err)).dot(n) >= -1e-3 * d,
                    "offset of {p} too small"
                );
            }
            // And the offset is tiny: a few error bounds.
            assert!((q - p).length() <= 4.0 * err.length() + 1e-6 * (1.0 + p.length()) * 1e-3);
        }
    }
}
