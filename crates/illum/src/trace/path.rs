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
use crate::shade::{
    RayCount, Shading, Surface, Traced, direct_lighting, environment, power_heuristic,
};
use crate::spectrum::Spectrum;

/// The radiance arriving along the camera ray, −d.
pub fn radiance(
    scene: &Scene,
    shading: &Shading,
    ray: &Ray,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> Spectrum {
    let mut path = Path::new(*ray);
    for depth in 1..=scene.settings.trace.max_depth {
        let Some((it, wo)) = arrive(scene, shading, &mut path, depth, rays) else {
            break;
        };
        if !scatter(scene, shading, &mut path, &it, wo, depth, sampler, rays) {
            break;
        }
    }
    path.l
}

/// A path between two segments.
pub(super) struct Path {
    /// The radiance gathered so far.
    pub l: Spectrum,
    /// The throughput β.
    pub beta: Spectrum,
    /// The next segment's ray.
    pub ray: Ray,
    /// Where the last vertex was and the density of the BRDF sample that
    /// left it, when emission found now must be weighted against light
    /// sampling there (None: the camera or a delta bounce).
    pub previous: Option<(Vec3, f32)>,
}

impl Path {
    pub fn new(ray: Ray) -> Self {
        Self {
            l: Spectrum::BLACK,
            beta: Spectrum::WHITE,
            ray,
            previous: None,
        }
    }
}

/// Traces segment `depth` of the path and adds the emission (or the
/// environment's radiance) it finds; returns the surface point and wo there,
/// unless the path ends: nothing hit, the last segment, or a one-sided
/// surface seen from behind.
#[inline(always)]
pub(super) fn arrive(
    scene: &Scene,
    shading: &Shading,
    path: &mut Path,
    depth: u32,
    rays: &mut RayCount,
) -> Option<(Interaction, Vec3)> {
    rays.0 += 1;
    let wi = path.ray.d.normalize();
    let Some(it) = scene.intersect(&path.ray, f32::INFINITY) else {
        if let Some((j, sky)) = environment(scene, shading) {
            let w = path.previous.map_or(1.0, |(p, pdf)| {
                power_heuristic(
                    pdf,
                    shading.lights[j as usize].pdf_li(p, wi, Reached::Infinity),
                )
            });
            path.l += path.beta * sky.radiance(wi) * w;
        }
        return None;
    };
    let wo = -wi;
    let material = &shading.materials[it.material as usize];
    let front = it.ng.dot(wo) > 0.0;
    if front && !material.emission.is_black() {
        let w = emission_weight(scene, shading, &it, wi, path.previous);
        path.l += path.beta * material.emission * w;
    }
    // The end of the path, or a one-sided surface from behind.
    let end = depth == scene.settings.trace.max_depth || (!front && !material.two_sided);
    (!end).then_some((it, wo))
}

/// Scatters the path at `it` (seen from wo): next-event estimation, the
/// BRDF sample that gives the next ray, and from `rr_depth` on Russian
/// roulette; whether the path goes on.
#[allow(clippy::too_many_arguments)]
pub(super) fn scatter(
    scene: &Scene,
    shading: &Shading,
    path: &mut Path,
    it: &Interaction,
    wo: Vec3,
    depth: u32,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> bool {
    let surface = Surface::new(shading, it, wo);
    let delta = surface.model.is_delta();
    let (direct, _) = direct_lighting(scene, shading, &Traced, &surface, 1, !delta, sampler, rays);
    path.l += path.beta * direct;
    let Some(s) = surface.model.sample(surface.wo_local, sampler.next_2d()) else {
        return false;
    };
    let next = surface.frame.to_world(s.wi);
    if next.dot(surface.ng) <= 0.0 || s.f.is_black() {
        return false;
    }
    path.beta *= s.f * (s.wi.z / s.pdf);
    path.previous = (!delta).then_some((it.p, s.pdf));
    if !survives_roulette(scene, path, depth, sampler) {
        return false;
    }
    path.ray = surface.spawn(next);
    true
}

/// Russian roulette from `rr_depth` segments on: the path goes on with
/// probability q = min(max β, 0.95), β divided by q.
pub(super) fn survives_roulette(
    scene: &Scene,
    path: &mut Path,
    depth: u32,
    sampler: &mut PixelSampler,
) -> bool {
    if depth >= scene.settings.trace.rr_depth {
        let q = path.beta.max_component().min(0.95);
        if sampler.next_1d() >= q {
            return false;
        }
        path.beta = path.beta / q;
    }
    true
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
