//! The Blinn–Phong highlight (Blinn 1977): ⟨N·H⟩^m with the half vector
//! H = normalize(L + V), in place of Phong's ⟨R·V⟩^m.
//!
//! Course form: f = r_d + r_s ⟨N·H⟩^m / (N·L).
//! Normalized form: f = ρ_d/π + ρ_s (m+8)/(8π) ⟨N·H⟩^m: reciprocal, but the
//! usual normalization factor is an approximation: the lobe's albedo at
//! normal incidence is 1.024 for m = 1, peaks at 1.075 near m = 10 and falls
//! to 1.018 at m = 100 and 1.002 at m = 1000, so with ρ_d + ρ_s = 1 the
//! model reflects up to 7.5% more than it receives and does not count as
//! physical.
//!
//! Sampling draws H from the density (m+1)/(2π) cos^m θ_H and reflects V
//! about it: p(L) = p(H) / (4 V·H).
//!
//! The model itself is [`super::Phong`] with [`super::phong::Highlight::HalfVector`];
//! its parameters are Phong's ([`SPEC`]).

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

use super::lobe::{phong_lobe, phong_lobe_pdf, reflect_about};
use crate::lanes::Lane;
use crate::params::Spec;

/// `model = "blinn-phong"`.
pub const SPEC: Spec = Spec {
    name: "blinn-phong",
    meaning: "Blinn–Phong: a diffuse term plus the lobe ⟨N·H⟩^m",
    params: super::phong::PARAMS,
};

/// ⟨N·H⟩^m from N·L, N·V and L·V (both on the upper side): H = (L + V)/|L + V|
/// with |L + V|² = 2 + 2 L·V, so N·H = (N·L + N·V)/√(2 + 2 L·V).
#[inline(always)]
pub fn lobe<L: Lane>(cos_i: L, cos_o: L, cos_io: L, m: f32) -> L {
    let n_h = (cos_i + cos_o) / (L::splat(2.0) + L::splat(2.0) * cos_io).sqrt();
    n_h.min(L::splat(1.0)).pow(m)
}

/// (m + 8) / (8π).
pub fn normalization(m: f32) -> f32 {
    (m + 8.0) / (8.0 * PI)
}

/// L drawn by sampling H about N.
pub fn sample(wo: Vec3, m: f32, u: Vec2) -> Vec3 {
    let h = phong_lobe(Vec3::Z, m, u);
    reflect_about(wo, h)
}

/// The density of [`sample`].
pub fn pdf(wo: Vec3, wi: Vec3, m: f32) -> f32 {
    let Some(h) = (wi + wo).try_normalize() else {
        return 0.0;
    };
    let vh = wo.dot(h);
    if vh <= 0.0 {
        0.0
    } else {
        phong_lobe_pdf(Vec3::Z, m, h) / (4.0 * vh)
    }
}
