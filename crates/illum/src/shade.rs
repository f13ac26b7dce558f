//! The local illumination model, the one function every renderer shades with:
//!
//! L_o(wo) = r_a · I_a + Σ_lights f_r(wi, wo) · E_i · cos θ_i · V_i
//!
//! with r_a the material's ambient reflectance, I_a the ambient light, E_i
//! the irradiance light i delivers at normal incidence from wi, θ_i the angle
//! between wi and the shading normal N, and V_i ∈ {0, 1} its visibility (a
//! shadow ray from the surface to the light). Lights with area enter through
//! their radiance L: E_i cos θ_i becomes ∫ L cos θ_i dω, estimated by light
//! and BRDF sampling combined ([`local_illumination`]).

use glam::{Vec2, Vec3};

use crate::brdf::{Brdf, Model};
use crate::geometry::{Frame, Ray, offset_ray_origin};
use crate::lanes::Lane;
use crate::light::{AmbientLight, EnvironmentLight, Light, LightSample, Reached, Source};
use crate::sampling::PixelSampler;
use crate::scene::{Interaction, Material, Scene};
use crate::spectrum::Spectrum;

/// What the local model needs besides the geometry: the materials, the
/// lights and the ambient term — the scene's own (RGB mode) or specialized
/// to a camera sample's wavelengths (`crate::spectral`).
#[derive(Clone, Copy)]
pub struct Shading<'a> {
    pub materials: &'a [Material],
    pub lights: &'a [Source],
    pub ambient: &'a AmbientLight,
}

/// How the visibility term V of a light sample is found.
pub trait Visibility {
    /// Whether V is found by tracing rays through the scene; then BRDF
    /// samples are traced too, for multiple importance sampling, else
    /// lights are sampled only.
    const TRACED: bool;

    /// V ∈ {0, 1} for the sample `ls` of light `light` (an index into
    /// [`Shading::lights`]) seen from `surface`.
    fn visible(
        &self,
        scene: &Scene,
        surface: &Surface,
        light: usize,
        ls: &LightSample,
        rays: &mut RayCount,
    ) -> bool;
}

/// V by shadow rays through the scene's BVH.
#[derive(Clone, Copy, Debug)]
pub struct Traced;

impl Visibility for Traced {
    const TRACED: bool = true;

    #[inline(always)]
    fn visible(
        &self,
        scene: &Scene,
        surface: &Surface,
        _: usize,
        ls: &LightSample,
        rays: &mut RayCount,
    ) -> bool {
        visible(scene, surface, ls.wi, ls.distance, rays)
    }
}

/// V = 1: no shadows (the rasterizer without shadow maps).
#[derive(Clone, Copy, Debug)]
pub struct Unshadowed;

impl Visibility for Unshadowed {
    const TRACED: bool = false;

    #[inline(always)]
    fn visible(&self, _: &Scene, _: &Surface, _: usize, _: &LightSample, _: &mut RayCount) -> bool {
        true
    }
}

impl<'a> Shading<'a> {
    /// The scene's materials and lights as they are.
    pub fn of(scene: &'a Scene) -> Self {
        Self {
            materials: &scene.materials,
            lights: &scene.lights,
            ambient: &scene.ambient,
        }
    }
}

/// [`Visibility::TRACED`] of `visibility`.
fn traced<V: Visibility>(_: &V) -> bool {
    V::TRACED
}

/// Shadow rays stop this fraction short of the light, so that a light on a
/// surface is not shadowed by that surface.
pub(crate) const SHADOW_END: f32 = 1.0 - 1e-4;

/// Counts the rays a shading computation traced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCount(pub u64);

/// Whether `surface` sees the light `distance` away along the unit
/// direction `wi` (V = 1), on the side of its normal `ng`; `distance` may
/// be ∞ (a light at infinity).
pub fn visible(
    scene: &Scene,
    surface: &Surface,
    wi: Vec3,
    distance: f32,
    rays: &mut RayCount,
) -> bool {
    rays.0 += 1;
    !scene.occluded(&surface.spawn(wi), distance * SHADOW_END)
}

/// L_o towards `wo` (unit, world space, pointing away from the surface).
///
/// Delta lights (point, directional, spot) are sampled once. A light with
/// area (and the environment) is sampled with `light_samples` stratified
/// points; with `mis`, as many BRDF samples are drawn and each strategy's
/// estimate is weighted by the power heuristic (Veach 1997), so that glossy
/// surfaces under large lights stay free of fireflies:
///
/// L ≈ 1/N Σ_k w_l f L cos θ / p_l + 1/N Σ_k w_f f L cos θ / p_f,
/// w_l = p_l² / (p_l² + p_f²), w_f = p_f² / (p_l² + p_f²).
///
/// Surfaces are two-sided here: seen from behind, both normals are flipped
/// towards the viewer. Light arriving from below the geometric surface
/// (N_g · wi ≤ 0) does not count, whatever the shading normal says.
pub fn local_illumination(
    scene: &Scene,
    shading: &Shading,
    visibility: &impl Visibility,
    it: &Interaction,
    wo: Vec3,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> Spectrum {
    if !shading.materials[it.material as usize].two_sided && it.ng.dot(wo) < 0.0 {
        return Spectrum::BLACK; // a one-sided surface seen from behind
    }
    let surface = Surface::new(shading, it, wo);
    let mis = traced(visibility) && scene.settings.mis && !surface.model.is_delta();
    let ambient = shading
        .ambient
        .reflected(surface.model.ambient_reflectance());
    let n = scene.settings.light_samples;
    let (direct, any_area) =
        direct_lighting(scene, shading, visibility, &surface, n, mis, sampler, rays);
    let mut l = ambient + direct;
    if mis && any_area {
        l += brdf_sampled_emission(scene, shading, &surface, sampler, rays);
    }
    l
}

/// Σ_lights f_r · E cos θ · V over the delta lights (one sample each) and,
/// over the area and environment lights, `n` stratified samples of
/// f_r · L cos θ · V / p, weighted by the power heuristic against BRDF
/// sampling if `mis`; and whether there was any light with extent.
#[allow(clippy::too_many_arguments)]
pub fn direct_lighting(
    scene: &Scene,
    shading: &Shading,
    visibility: &impl Visibility,
    surface: &Surface,
    n: u32,
    mis: bool,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> (Spectrum, bool) {
    let it = surface.it;
    let mut l = Spectrum::BLACK;
    let mut any_area = false;
    let visible = |i: usize, ls: &LightSample, rays: &mut RayCount| {
        visibility.visible(scene, surface, i, ls, rays)
    };
    for (i, light) in shading.lights.iter().enumerate() {
        if light.is_delta() {
            // One direction, no random numbers needed.
            if let Some(ls) = light.sample_li(it.p, Vec2::ZERO) {
                l += light_term(surface, &ls, 1, false, || visible(i, &ls, rays));
            }
        } else {
            any_area = true;
            for u in sampler.stratified_2d(n) {
                if let Some(ls) = light.sample_li(it.p, u) {
                    l += light_term(surface, &ls, n, mis, || visible(i, &ls, rays));
                }
            }
        }
    }
    (l, any_area)
}

/// A shaded point as the local model sees it.
#[derive(Clone, Copy)]
pub struct Surface<'a> {
    pub it: &'a Interaction,
    /// The geometric and shading normals, both turned towards the viewer:
    /// surfaces are two-sided.
    pub ng: Vec3,
    pub ns: Vec3,
    /// The shading frame (z = ns) and wo in it.
    pub frame: Frame,
    pub wo_local: Vec3,
    pub model: &'a Model,
}

impl<'a> Surface<'a> {
    pub fn new(shading: &Shading<'a>, it: &'a Interaction, wo: Vec3) -> Self {
        let (ng, ns) = if it.ng.dot(wo) < 0.0 {
            (-it.ng, -it.ns)
        } else {
            (it.ng, it.ns)
        };
        let frame = Frame::from_normal(ns);
        Self {
            it,
            ng,
            ns,
            frame,
            wo_local: frame.to_local(wo),
            model: &shading.materials[it.material as usize].model,
        }
    }

    /// A ray leaving the surface on the viewer's side in direction `wi`
    /// (which need not test the surface's triangle).
    pub fn spawn(&self, wi: Vec3) -> Ray {
        let o = offset_ray_origin(self.it.p, self.it.p_error, self.ng);
        Ray::leaving(o, wi, self.it.triangle)
    }
}

/// One light sample's term f_r · value · cos θ / (pdf · count), weighted
/// against BRDF sampling if `weighted`, if the light is `visible` (asked
/// last, since it may trace a ray).
#[inline(always)]
fn light_term(
    surface: &Surface,
    ls: &LightSample,
    count: u32,
    weighted: bool,
    visible: impl FnOnce() -> bool,
) -> Spectrum {
    let cos = surface.ns.dot(ls.wi);
    let value = [ls.value.r, ls.value.g, ls.value.b];
    if !arrives(cos, surface.ng.dot(ls.wi), value) {
        return Spectrum::BLACK;
    }
    let wi_local = surface.frame.to_local(ls.wi);
    let f = surface.model.eval(wi_local, surface.wo_local);
    if f.is_black() {
        return Spectrum::BLACK;
    }
    let w = if weighted {
        power_heuristic(ls.pdf, surface.model.pdf(surface.wo_local, wi_local))
    } else {
        1.0
    };
    if !visible() {
        return Spectrum::BLACK;
    }
    let channels = |s: Spectrum| [s.r, s.g, s.b];
    let [r, g, b] = sample_term(
        channels(f),
        channels(ls.value),
        cos,
        w,
        ls.pdf,
        count as f32,
    );
    Spectrum::new(r, g, b)
}

/// Whether a light sample arriving along wi can add anything: from above
/// the shading and the geometric surface (cos θ = N·wi > 0, N_g·wi > 0)
/// with a value that is not black. (The negation of the ways to fail, so
/// that a NaN decides as in [`light_term`].) For any lanes.
#[inline(always)]
pub fn arrives<L: Lane>(cos: L, cos_g: L, value: [L; 3]) -> L::Mask {
    let zero = L::splat(0.0);
    L::not(L::or(L::or(cos.le(zero), cos_g.le(zero)), black(value)))
}

/// Whether all three channels are 0, for any lanes.
#[inline(always)]
pub fn black<L: Lane>(c: [L; 3]) -> L::Mask {
    let zero = L::splat(0.0);
    L::and(L::and(c[0].eq(zero), c[1].eq(zero)), c[2].eq(zero))
}

/// One light sample's term f_r · value · cos θ · w / (pdf · count) per
/// channel (w: its multiple-importance weight), for any lanes.
#[inline(always)]
pub fn sample_term<L: Lane>(f: [L; 3], value: [L; 3], cos: L, w: L, pdf: L, count: f32) -> [L; 3] {
    let k = cos * w / (pdf * L::splat(count));
    [
        f[0] * value[0] * k,
        f[1] * value[1] * k,
        f[2] * value[2] * k,
    ]
}

/// The BRDF-sampling half of the MIS estimate: n directions drawn from f_r,
/// each ray followed to the emitter it reaches (area lights from their front
/// side), weighted by the power heuristic against the light's own sampling.
fn brdf_sampled_emission(
    scene: &Scene,
    shading: &Shading,
    surface: &Surface,
    sampler: &mut PixelSampler,
    rays: &mut RayCount,
) -> Spectrum {
    let n = scene.settings.light_samples;
    let mut l = Spectrum::BLACK;
    for u in sampler.stratified_2d(n) {
        let Some(s) = surface.model.sample(surface.wo_local, u) else {
            continue;
        };
        let wi = surface.frame.to_world(s.wi);
        if wi.dot(surface.ng) <= 0.0 || s.f.is_black() {
            continue;
        }
        rays.0 += 1;
        let (light, le, reached) = match scene.intersect(&surface.spawn(wi), f32::INFINITY) {
            Some(hit) => {
                let Some(light) = scene.emitters[hit.object as usize] else {
                    continue;
                };
                if hit.ng.dot(wi) >= 0.0 {
                    continue; // the back of a one-sided emitter
                }
                let le = shading.materials[hit.material as usize].emission;
                let reached = Reached::Surface {
                    point: hit.p,
                    normal: hit.ng,
                };
                (light, le, reached)
            }
            None => match environment(scene, shading) {
                Some((light, sky)) => (light, sky.radiance(wi), Reached::Infinity),
                None => continue,
            },
        };
        let pdf_light = shading.lights[light as usize].pdf_li(surface.it.p, wi, reached);
        let w = power_heuristic(s.pdf, pdf_light);
        l += s.f * le * (s.wi.z * w / (s.pdf * n as f32));
    }
    l
}

/// The scene's environment light in `shading`, with its index.
pub fn environment<'a>(
    scene: &Scene,
    shading: &Shading<'a>,
) -> Option<(u32, &'a EnvironmentLight)> {
    let i = scene.environment?;
    match &shading.lights[i as usize] {
        Source::Environment(e) => Some((i, e)),
        _ => unreachable!("scene.environment indexes the environment light"),
    }
}

/// The power heuristic with β = 2 for one sample of each strategy:
/// w_a = p_a² / (p_a² + p_b²) (1 where p_a = ∞, 0 where both are 0), for
/// any lanes.
#[inline(always)]
pub fn power_heuristic<L: Lane>(pdf_a: L, pdf_b: L) -> L {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    let (zero, one) = (L::splat(0.0), L::splat(1.0));
    let w = L::select((a + b).eq(zero), zero, a / (a + b));
    L::select(a.eq(L::splat(f32::INFINITY)), one, w)
}
