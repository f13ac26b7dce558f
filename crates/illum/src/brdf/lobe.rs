//! Direction helpers shared by the models: mirror directions and the two
//! standard sampling lobes.
//!
//! - cosine-weighted hemisphere: p(ω) = cos θ / π (Malley's method);
//! - Phong lobe about an axis A: p(ω) = (n + 1)/(2π) ⟨A·ω⟩ⁿ, drawn as
//!   cos θ_A = u₁^(1/(n+1)), φ = 2π u₂ (the lobe may reach below the
//!   surface; such samples are rejected by the caller).

use std::f32::consts::{FRAC_1_PI, TAU};

use glam::{Vec2, Vec3};

use crate::geometry::{Frame, unit_circle};
use crate::lanes::Lane;

/// R: `w` mirrored about the normal N = z.
pub fn reflect(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// `w` mirrored about the unit vector `n`: 2(w·n)n − w.
pub fn reflect_about(w: Vec3, n: Vec3) -> Vec3 {
    2.0 * w.dot(n) * n - w
}

/// A direction with density cos θ / π over the upper hemisphere.
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let r = u.x.sqrt();
    let (cos_phi, sin_phi) = unit_circle(u.y);
    Vec3::new(r * cos_phi, r * sin_phi, (1.0 - u.x).max(0.0).sqrt())
}

/// The density of [`cosine_hemisphere`].
pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    cosine_pdf(w.z)
}

/// The density of [`cosine_hemisphere`] at a direction of cos θ, for any
/// lanes: max(cos θ, 0) / π.
#[inline(always)]
pub fn cosine_pdf<L: Lane>(cos_theta: L) -> L {
    cos_theta.max(L::splat(0.0)) * L::splat(FRAC_1_PI)
}

/// A direction with density (n + 1)/(2π) ⟨axis·ω⟩ⁿ about the unit `axis`.
pub fn phong_lobe(axis: Vec3, exponent: f32, u: Vec2) -> Vec3 {
    let cos = u.x.powf(1.0 / (exponent + 1.0));
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let (cos_phi, sin_phi) = unit_circle(u.y);
    Frame::from_normal(axis).to_world(Vec3::new(sin * cos_phi, sin * sin_phi, cos))
}

/// The density of [`phong_lobe`].
pub fn phong_lobe_pdf(axis: Vec3, exponent: f32, w: Vec3) -> f32 {
    let c = axis.dot(w);
    if c <= 0.0 {
        0.0
    } else {
        (exponent + 1.0) / TAU * c.powf(exponent)
    }
}

/// Draws from a two-way mixture: with probability `p` from `lobe` (given
/// `u` rescaled to [0, 1)²), otherwise from the cosine hemisphere.
pub fn mixture(p: f32, u: Vec2, lobe: impl FnOnce(Vec2) -> Vec3) -> Vec3 {
    if u.x < p {
        lobe(Vec2::new(u.x / p, u.y))
    } else {
        cosine_hemisphere(Vec2::new((u.x - p) / (1.0 - p), u.y))
    }
}
