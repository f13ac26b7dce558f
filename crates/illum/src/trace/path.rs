//! The path tracer (`renderer = "path"`): the rendering equation (Kajiya
//! 1986) by Monte Carlo,
//!
//! L_o(x, ω_o) = L_e(x, ω_o) + ∫_Ω f_r(x, ω_i, ω_o) L_i(x, ω_i) cos θ_i dω_i,
//!
//! L_i(x, ω_i) = L_o(x', −ω_i) for the first surface x' the ray from x sees
//! (the visibility term V). A path grows from the camera one segment at a
//! time; at every vertex the lights are sampled (next-event estimation,
//! with shadow rays) and the BRDF is sampled to continue the path; where
//! both strategies can find the same light (an area light or the
//! environment, a non-delta BRDF) their estimates are combined by the power
//! heuristic (Veach 1997). Delta lights are found by light sampling only,
//! the perfect mirror by BRDF sampling only. From `rr_depth` segments on,
//! Russian roulette ends a path with probability 1 − q, q = min(max β, 0.95),
//! and divides the survivors' throughput β by q (unbiased).
//!
//! `max_depth` counts path segments as Mitsuba 3 does: 1 shows only what
//! the camera sees emitting, 2 adds direct lighting, each more one bounce.
//! The ambient term is not used: interreflection replaces it.

use glam::Vec3;

use crate::brdf::Brdf;
use crate::geometry::Ray;
use crate::light::{Light, Reached};
use crate::sampling::PixelSampler;
use crate::scene::{Interaction, Scene};
use crate::shade::{RayCount, Shading, Surface, direct_lighting, environment, power_heuristic};
use crate::spectrum::Spectrum;

/// The radiance arriving along the camera ray, −d.
pub fn radiance(
    scene: &Scene,
    shading: &Shading,
    ray: &Ray,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> Spectrum {
    let settings = &scene.settings;
    let mut l = Spectrum::BLACK;
    let mut beta = Spectrum::WHITE;
    let mut ray = *ray;
    // Where the last vertex was and the density of the BRDF sample that
    // left it, when emission found now must be weighted against light
    // sampling there (None: the camera or a delta bounce).
    let mut previous: Option<(glam::Vec3, f32)> = None;
    for depth in 1..=settings.max_depth {
        rays.0 += 1;
        let wi = ray.d.normalize();
        let Some(it) = scene.intersect(&ray, f32::INFINITY) else {
            if let Some((j, sky)) = environment(scene, shading) {
                let w = previous.map_or(1.0, |(p, pdf)| {
                    power_heuristic(
                        pdf,
                        shading.lights[j as usize].pdf_li(p, wi, Reached::Infinity),
                    )
                });
                l += beta * sky.radiance(wi) * w;
            }
            break;
        };
        let wo = -wi;
        let material = &shading.materials[it.material as usize];
        let front = it.ng.dot(wo) > 0.0;
        if front && !material.emission.is_black() {
            let w = emission_weight(scene, shading, &it, wi, previous);
            l += beta * material.emission * w;
        }
        if depth == settings.max_depth || (!front && !material.two_sided) {
            break; // the end of the path, or a one-sided surface from behind
        }
        let surface = Surface::new(shading, &it, wo);
        let delta = surface.model.is_delta();
        let (direct, _) = direct_lighting(scene, shading, &surface, 1, !delta, sampler, rays);
        l += beta * direct;
        // Continue the path by sampling the BRDF.
        let Some(s) = surface.model.sample(surface.wo_local, sampler.next_2d()) else {
            break;
        };
        let next = surface.frame.to_world(s.wi);
        if next.dot(surface.ng) <= 0.0 || s.f.is_black() {
            break;
        }
        beta *= s.f * (s.wi.z / s.pdf);
        previous = (!delta).then_some((it.p, s.pdf));
        if depth >= settings.rr_depth {
            let q = beta.max_component().min(0.95);
            if sampler.next_1d() >= q {
                break;
            }
            beta = beta / q;
        }
        ray = surface.spawn(next);
    }
    l
}

/// The MIS weight of the emission a path finds at `it` along `wi`, against
/// light sampling at the vertex `previous` (its point and the density of
/// the BRDF sample that left it; None: the camera or a delta bounce).
pub(super) fn emission_weight(
    scene: &Scene,
    shading: &Shading,
    it: &Interaction,
    wi: Vec3,
    previous: Option<(Vec3, f32)>,
) -> f32 {
    match (previous, scene.emitters[it.object as usize]) {
        (Some((p, pdf)), Some(j)) => {
            let reached = Reached::Surface {
                point: it.p,
                normal: it.ng,
            };
            power_heuristic(pdf, shading.lights[j as usize].pdf_li(p, wi, reached))
        }
        _ => 1.0,
    }
}
